//! Every mode at any image size: a layout, or a message that names a `--size` that works (and
//! that size does work); never a panic, never a message about internal panels.

use nalgebra::Vector3;
use so3anim::chain::{Chain, SolverKind};
use so3anim::draw::animation::{
    Animation, IkAnimation, InterpAnimation, MeanAnimation, MetricsAnimation, SweepAnimation,
};
use so3anim::scene::ik::{Goal, IkScene, IkSetup};
use so3anim::scene::interp::InterpScene;
use so3anim::scene::mean::{MeanParams, MeanScene, NoiseSweep};
use so3anim::scene::metrics::MetricsScene;
use so3anim::so3::euler::from_euler_xyz_degrees as euler;
use so3anim::so3::interp::Method;
use so3anim::so3::metrics::BallPlane;

/// One scene of every layout (the IK one with one solver and with all five), computed once.
struct Scenes {
    interp: InterpScene,
    winding: InterpScene,
    ik_one: IkScene,
    ik_all: IkScene,
    mean: MeanScene,
    sweep: NoiseSweep,
    metrics: MetricsScene,
}

impl Scenes {
    fn new() -> Scenes {
        let (r1, r2) = (euler(120.0, 20.0, 60.0), euler(-100.0, -30.0, -120.0));
        let ik = |solvers: Vec<SolverKind>| {
            let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
            let start = chain.rest_configuration();
            IkScene::new(IkSetup {
                chain,
                start,
                goal: Goal::Point(Vector3::new(1.2, 0.9, 0.7)),
                solvers,
                tolerance: 1e-9,
                max_iterations: 12,
                substeps: 0,
                frames: None,
                jacobian: so3anim::chain::JacobianKind::Exact,
            })
            .unwrap()
        };
        let params = MeanParams {
            samples: 12,
            ..MeanParams::gallery_example()
        };
        Scenes {
            interp: InterpScene::new(
                r1,
                r2,
                &[
                    Method::Slerp,
                    Method::Euler,
                    Method::AxisAngle,
                    Method::Matrix,
                    Method::Nlerp,
                ],
                3,
            ),
            winding: InterpScene::new(
                euler(0.0, 0.0, 0.0),
                euler(0.0, 0.0, 120.0),
                &[Method::Slerp, Method::Winding { turns: 1 }],
                3,
            ),
            ik_one: ik(vec![SolverKind::Newton]),
            ik_all: ik(SolverKind::ALL.to_vec()),
            mean: MeanScene::new(params.clone(), 6).unwrap(),
            sweep: NoiseSweep::new(params, 30.0).unwrap(),
            metrics: MetricsScene::new(r1, r2, BallPlane::Xy, 1, true).unwrap(),
        }
    }

    /// Layout `k` (0 to 6) at `w` x `h`.
    fn animation(&self, k: usize, w: u32, h: u32) -> Box<dyn Animation> {
        match k {
            0 => Box::new(InterpAnimation::new(self.interp.clone(), "interp", w, h)),
            1 => Box::new(InterpAnimation::new(self.winding.clone(), "winding", w, h)),
            2 => Box::new(IkAnimation::new(self.ik_one.clone(), w, h)),
            3 => Box::new(IkAnimation::new(self.ik_all.clone(), w, h)),
            4 => Box::new(MeanAnimation::new(self.mean.clone(), w, h)),
            5 => Box::new(SweepAnimation::new(self.sweep.clone(), 3, w, h)),
            _ => Box::new(MetricsAnimation::new(self.metrics.clone(), w, h)),
        }
    }
}

/// The first size a "give at least WxH" message names.
fn named_size(message: &str) -> (u32, u32) {
    let (_, rest) = message
        .split_once("give at least ")
        .unwrap_or_else(|| panic!("no size named: {message}"));
    let size = rest.split_whitespace().next().unwrap();
    let (w, h) = size.split_once('x').unwrap();
    (w.parse().unwrap(), h.parse().unwrap())
}

#[test]
fn every_layout_fits_or_names_a_size_that_fits() {
    let scenes = Scenes::new();
    // Tiny, 16:9 small, portrait, and the extremes of the shape (700x16384 passes the averaging
    // and metrics layouts' minimum and still does not fit them).
    for (width, height) in [
        (64, 64),
        (320, 180),
        (360, 640),
        (64, 16384),
        (700, 16384),
        (1000, 64),
    ] {
        for k in 0..7 {
            let animation = scenes.animation(k, width, height);
            let Err(e) = animation.draw(0) else { continue };
            let message = e.to_string();
            let name = animation.name();
            assert!(
                message.starts_with(&format!("--size {width}x{height} is too small for "))
                    && !message.contains("panel"),
                "{name} at {width}x{height}: {message}"
            );
            let (w, h) = named_size(&message);
            scenes
                .animation(k, w, h)
                .draw(0)
                .unwrap_or_else(|e| panic!("{name} at the {w}x{h} that {width}x{height} named: {e}"));
        }
    }
}
