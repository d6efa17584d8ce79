//! Golden images of one frame of every animation mode, drawn through the library exactly as the
//! binary draws it (scene -> draw::*::draw_frame -> renderer), compared with the references in
//! tests/golden/ (see tests/golden_images/support.rs for the adapter policy and UPDATE_GOLDEN=1).
//!
//! Adding a mode (IK, rotation averaging): write a `fn NAME_frame(width, height) -> Result<DrawList>`
//! below and add one line `NAME: NAME_frame, (W, H), TOLERANCE;` to `golden_modes!`; then create
//! its reference with `UPDATE_GOLDEN=1 cargo test --test golden_images modes::NAME`, look at it, and commit
//! tests/golden/NAME_WxH.png with its .adapter.txt.

use crate::support::{self, Policy, cross_adapter, render, renderer};
use nalgebra::{Rotation3, Unit, Vector3};
use so3anim::Result;
use so3anim::chain::{Chain, SolverKind};
use so3anim::draw::DrawList;
use so3anim::draw::gimbal::GimbalDrawing;
use so3anim::draw::interp::View;
use so3anim::output::compare::{Comparison, Tolerance, compare};
use so3anim::output::golden::default_golden_dir;
use so3anim::output::png::read_rgba;
use so3anim::scene::gimbal::{EulerEnd, GimbalScene};
use so3anim::scene::ik::{Goal, IkScene, IkSetup};
use so3anim::scene::interp::InterpScene;
use so3anim::scene::mean::{MeanParams, MeanScene};
use so3anim::scene::metrics::MetricsScene;
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::interp::Method;
use so3anim::so3::metrics::BallPlane;

/// The tolerance of every mode frame: a pixel differs when a channel moves by more than 8 (3 % of
/// the range: rounding of blending and of sRGB encoding between lavapipe builds), and at most
/// 0.1 % of the pixels (230 of a 640x360 frame, the antialiased rim of a few thin lines or glyphs)
/// may differ. Tighter than `Tolerance::default` because the frames are larger; a 0.5 degree
/// change of one rotation differs in well over 1 % of the pixels (see
/// `half_a_degree_on_one_rotation_fails_the_interp_tolerance`), so this catches it.
const MODE_TOLERANCE: Tolerance = Tolerance {
    max_channel_delta: 8,
    max_differing_fraction: 0.001,
    flip_mean: None,
    block: 1,
};

/// The interp comparison of the CLI's example (`so3anim interp --from euler:10,20,30 --to
/// euler:150,-60,120`, all five default methods), frame 5 of 12 (l = 5/11): every method visibly
/// apart, the plots with their cursor, the matrix method's determinant line.
const INTERP_FROM: [f64; 3] = [10.0, 20.0, 30.0];
const INTERP_TO: [f64; 3] = [150.0, -60.0, 120.0];
const INTERP_FRAMES: usize = 12;
const INTERP_FRAME: usize = 5;

fn interp_scene(to: Rotation3<f64>) -> InterpScene {
    let [a, b, g] = INTERP_FROM;
    let methods = [
        Method::Slerp,
        Method::Euler,
        Method::AxisAngle,
        Method::Matrix,
        Method::Nlerp,
    ];
    // The angles as typed, as the binary blends them (`interp --from euler:10,20,30 ...`); an end
    // turned away from the typed one is blended from its canonical angles.
    let typed_to = (to == interp_to()).then_some(INTERP_TO);
    let typed = [Some(INTERP_FROM), typed_to].map(|e| e.map(|e| e.map(f64::to_radians)));
    InterpScene::with_euler(
        from_euler_xyz_degrees(a, b, g),
        to,
        typed,
        &methods,
        INTERP_FRAMES,
    )
}

fn interp_to() -> Rotation3<f64> {
    let [a, b, g] = INTERP_TO;
    from_euler_xyz_degrees(a, b, g)
}

/// Frame `index` of the interp case in the sphere view alone (its method panels as large as the
/// image allows): what the coarse policy's test compares.
fn interp_spheres_frame(index: usize, width: u32, height: u32) -> DrawList {
    so3anim::draw::interp::draw_frame_in(&interp_scene(interp_to()), &[View::Sphere], index, width, height)
        .expect("the interp case lays out")
}

fn interp_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::interp::draw_frame(&interp_scene(interp_to()), INTERP_FRAME, width, height)
}

/// [`interp_frame`] in the dark theme (`--theme dark`): every colour through the theme.
fn interp_dark_frame(width: u32, height: u32) -> Result<DrawList> {
    use so3anim::draw::theme::{Look, Theme};
    let mut list = interp_frame(width, height)?;
    let look = Look {
        theme: Theme::Dark,
        ..Look::default()
    };
    look.apply(&mut list);
    Ok(list)
}

/// The winding animation of the gallery (identity to Rz(120 deg), one extra turn), frame 15 of 24:
/// past the first pass through R2, so the pass counters and the long trail show.
fn winding_scene() -> InterpScene {
    let methods = [Method::Slerp, Method::Winding { turns: 1 }];
    InterpScene::new(
        Rotation3::identity(),
        from_euler_xyz_degrees(0.0, 0.0, 120.0),
        &methods,
        24,
    )
}

fn winding_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::interp::draw_frame(&winding_scene(), 15, width, height)
}

/// The same winding frame in all three views (`--views sphere,ball,quaternion`): past the pass
/// through the ball's surface (a dot at the top and the bottom, the chord between them), and on
/// S^3 the path round the great circle past -q1 towards -q2, q and -q both drawn.
fn winding_views_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::interp::draw_frame_in(&winding_scene(), &View::ALL, 15, width, height)
}

/// The IK chain of the CLI's default (bones 1.0, 0.8, 0.6 from the rest pose) reaching for
/// (1.2, 0.9, 0.7) with `solvers`, `substeps` in-between frames per iteration.
fn ik_scene(solvers: &[SolverKind], substeps: usize) -> IkScene {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).expect("positive bones");
    let start = chain.rest_configuration();
    IkScene::new(IkSetup {
        chain,
        start,
        goal: Goal::Point(Vector3::new(1.2, 0.9, 0.7)),
        solvers: solvers.to_vec(),
        tolerance: 1e-9,
        max_iterations: 40,
        substeps,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Exact,
    })
    .expect("a valid IK setup")
}

/// Newton, frame 5 with 2 substeps: two thirds of the way from iteration 1 to iteration 2, so the
/// in-between pose, the ghosts and the residual cursor all show.
fn ik_newton_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::ik::draw_frame(&ik_scene(&[SolverKind::Newton], 2), 5, width, height)
}

/// The gallery's iiwa (`ik --urdf`) with DLS alone reaching its pose target, frame 20 with 2
/// substeps: two thirds of the way from iteration 6 to 7, the hinges as cylinders, limit marks,
/// the tip's frame near the target's translucent one.
fn ik_iiwa_frame(width: u32, height: u32) -> Result<DrawList> {
    let scene = so3anim::app::ik::urdf_example_scene(&[SolverKind::Dls])?;
    so3anim::draw::ik::draw_frame(&scene, 20, width, height)
}

/// Every solver in sync, frame 9 with 1 substep: the five panels mid-descent and the shared plot.
fn ik_all_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::ik::draw_frame(&ik_scene(&SolverKind::ALL, 1), 9, width, height)
}

/// The gallery's averaging example (40 samples, 12 deg noise, 6 outliers, seed 7), frame 45 of 90:
/// the median's first iterations, every mean's error bar, the zoom and the step-norm plot.
fn mean_frame(width: u32, height: u32) -> Result<DrawList> {
    so3anim::draw::mean::draw_frame(
        &MeanScene::new(MeanParams::gallery_example(), 90)?,
        45,
        width,
        height,
    )
}

/// The metrics image of the gallery's pair (150 deg about +x and about -x) in the default plane
/// (xy, the first coordinate plane that holds both log vectors): the five heat maps, the header
/// with all five distances, and the angle sweep where the log wraps.
fn metrics_frame(width: u32, height: u32) -> Result<DrawList> {
    let about_x = |deg: f64| so3anim::so3::exp(&(Vector3::x() * deg.to_radians()));
    let (r1, r2) = (about_x(150.0), about_x(-150.0));
    let plane = BallPlane::containing(&so3anim::so3::log(&r1), &so3anim::so3::log(&r2));
    let scene = MetricsScene::new(r1, r2, plane, 1, true)?;
    so3anim::draw::metrics::draw_frame(&scene, 0, width, height)
}

/// The gimbal at the lock: the gallery's path from (0, 0, 90) to (90, 180, 0) in 91 frames, frame
/// 45 = (45, 90, 45): the glowing coinciding axes, the coinciding ghosts, sigma_3 = 0 in the plot,
/// the three triples and the dial half way round.
fn gimbal_scene() -> GimbalScene {
    GimbalScene::new(
        EulerEnd::typed([0.0, 0.0, 90.0]),
        EulerEnd::typed([90.0, 180.0, 0.0]),
        91,
    )
}

fn gimbal_frame(width: u32, height: u32) -> Result<DrawList> {
    GimbalDrawing::new(gimbal_scene(), width, height).frame(45)
}

/// One golden test per mode. 640x360 rather than 320x180: at 180 pixels the layout's own panel
/// text is 3-6 px high and the check would judge unreadable smudges.
macro_rules! golden_modes {
    ($($name:ident: $draw:ident, ($w:expr, $h:expr), $tol:expr;)*) => {$(
        #[test]
        fn $name() {
            let mut r = renderer();
            let list = $draw($w, $h).unwrap_or_else(|e| panic!("{}: {e}", stringify!($name)));
            let image = render(&mut r, &list);
            support::check(&r, &format!("{}_{}x{}", stringify!($name), $w, $h), &image, &$tol);
        }
    )*};
}

/// The gallery's rigid motion (identity to 150 deg about z at (1, 0.6, 0.8)), frame 3 of 9: the
/// two bodies apart, both trails part-way, the screw axis, the distance plot's cursor.
fn se3_frame(width: u32, height: u32) -> Result<DrawList> {
    use so3anim::app::se3::{GALLERY_FROM, GALLERY_TO};
    use so3anim::cli::values::parse_pose;
    let scene = so3anim::scene::se3::Se3Scene::new(
        parse_pose(GALLERY_FROM, false)?,
        parse_pose(GALLERY_TO, false)?,
        GALLERY_FROM,
        GALLERY_TO,
        9,
    );
    so3anim::draw::se3::Se3Drawing::new(scene, width, height).frame(3)
}

/// The gallery's composition (e^xi1 e^xi2 p beside e^xi2 e^xi1 p), frame 6 of 9: half-way
/// through the second twist, acting in the first's frame.
fn se3_compose_frame(width: u32, height: u32) -> Result<DrawList> {
    let [a, b] = so3anim::app::se3::GALLERY_COMPOSE;
    let twist = so3anim::cli::se3::parse_twist;
    let point = nalgebra::Point3::from(so3anim::cli::se3::DEFAULT_POINT);
    let scene = so3anim::scene::se3_compose::ComposeScene::new(twist(a)?, twist(b)?, point, 9);
    so3anim::draw::se3::compose::ComposeDrawing::new(scene, width, height).frame(6)
}

/// The gallery's Jacobian sweep (the chain 1.0, 0.8, 0.6 from rest, joint 1 along (0, 0.6, 0.8))
/// in `frames` frames.
fn jacobian_drawing(width: u32, height: u32) -> Result<so3anim::draw::jacobian::JacobianDrawing> {
    let out = so3anim::cli::OutputOptions {
        frames: 9,
        width,
        height,
        ..Default::default()
    };
    so3anim::app::jacobian::gallery_example(&out)
}

/// Frame 6 of 9 (|omega_1| = 0.71 pi): the lecture's arrows and ellipsoid visibly off the exact
/// ones, the numeric ones on them, the error plot's cursor two thirds along.
fn jacobian_frame(width: u32, height: u32) -> Result<DrawList> {
    jacobian_drawing(width, height)?.frame(6)
}

/// The gallery's self-motion in 9 frames, frame 5: the joints' trails and ghosts part-way, the
/// tip on p_0, the drift and residual curves with the cursor.
fn jacobian_null_space_frame(width: u32, height: u32) -> Result<DrawList> {
    let out = so3anim::cli::OutputOptions {
        frames: 9,
        width,
        height,
        ..Default::default()
    };
    so3anim::app::jacobian::gallery_null_space_example(&out)?.frame(5)
}

golden_modes! {
    interp: interp_frame, (640, 360), MODE_TOLERANCE;
    interp_dark: interp_dark_frame, (640, 360), MODE_TOLERANCE;
    winding: winding_frame, (640, 360), MODE_TOLERANCE;
    winding_views: winding_views_frame, (640, 360), MODE_TOLERANCE;
    ik_newton: ik_newton_frame, (320, 180), Tolerance::default();
    ik_all: ik_all_frame, (480, 270), Tolerance::default();
    ik_iiwa: ik_iiwa_frame, (640, 360), MODE_TOLERANCE;
    mean: mean_frame, (640, 360), MODE_TOLERANCE;
    metrics: metrics_frame, (640, 360), MODE_TOLERANCE;
    gimbal: gimbal_frame, (640, 360), MODE_TOLERANCE;
    se3: se3_frame, (640, 360), MODE_TOLERANCE;
    se3_compose: se3_compose_frame, (640, 360), MODE_TOLERANCE;
    jacobian: jacobian_frame, (640, 360), MODE_TOLERANCE;
    jacobian_null_space: jacobian_null_space_frame, (640, 360), MODE_TOLERANCE;
}

/// Proof that the jacobian's golden check can fail: the next frame (|omega_1| 0.12 pi further:
/// arrows, ellipsoids, cursor and numbers moved) is far outside the tolerance.
#[test]
fn the_next_frame_fails_the_jacobian_tolerance() {
    let mut r = renderer();
    let base = render(&mut r, &jacobian_frame(640, 360).unwrap());
    let next = render(&mut r, &jacobian_drawing(640, 360).unwrap().frame(7).unwrap());
    let c = compare(&base, &next, &MODE_TOLERANCE);
    report("jacobian frame 6 vs 7", &c);
    let d = c.differences.as_ref().expect("same size");
    assert!(
        d.differing_fraction() > 5.0 * MODE_TOLERANCE.max_differing_fraction,
        "the next frame should be far outside the tolerance:\n{c}"
    );
}

/// Proof that the gimbal's golden check can fail: the frame one step before the lock (beta 88
/// instead of 90 deg) differs from the lock frame by far more than the tolerance.
#[test]
fn two_degrees_before_the_lock_fails_the_gimbal_tolerance() {
    let mut r = renderer();
    let lock = render(&mut r, &gimbal_frame(640, 360).unwrap());
    let before = render(
        &mut r,
        &GimbalDrawing::new(gimbal_scene(), 640, 360).frame(44).unwrap(),
    );
    let c = compare(&lock, &before, &MODE_TOLERANCE);
    report("gimbal frame 45 vs 44", &c);
    let d = c.differences.as_ref().expect("same size");
    assert!(
        d.differing_fraction() > 5.0 * MODE_TOLERANCE.max_differing_fraction,
        "the step before the lock should be far outside the tolerance:\n{c}"
    );
}

/// `r` turned further by `degrees` about a fixed oblique axis.
fn turned(r: &Rotation3<f64>, degrees: f64) -> Rotation3<f64> {
    let axis = Unit::new_normalize(Vector3::new(1.0, -2.0, 0.5));
    Rotation3::from_axis_angle(&axis, degrees.to_radians()) * r
}

fn report(what: &str, c: &Comparison) {
    eprintln!("{what}:\n{c}");
}

/// Proof that the golden check can fail: the interp frame with its end rotation R2 turned by
/// 0.5 degrees, compared under the interp test's own tolerance, is reported as different, both
/// against a fresh render of the unchanged frame (same adapter, so always meaningful) and against
/// the committed reference when this run is on the reference adapter family.
#[test]
fn half_a_degree_on_one_rotation_fails_the_interp_tolerance() {
    let mut r = renderer();
    let (w, h) = (640, 360);
    let unchanged = render(&mut r, &interp_frame(w, h).unwrap());
    let moved_list =
        so3anim::draw::interp::draw_frame(&interp_scene(turned(&interp_to(), 0.5)), INTERP_FRAME, w, h)
            .unwrap();
    let moved = render(&mut r, &moved_list);
    let fresh = compare(&unchanged, &moved, &MODE_TOLERANCE);
    report("unchanged vs R2 turned by 0.5 deg", &fresh);
    assert!(!fresh.passed(), "a 0.5 degree change went unnoticed:\n{fresh}");
    let d = fresh.differences.expect("same size");
    assert!(
        d.differing_fraction() > 5.0 * MODE_TOLERANCE.max_differing_fraction,
        "the change should be far outside the tolerance, not at its edge:\n{fresh}"
    );
    // The unchanged frame itself is reproducible: rendering it again passes exactly.
    let again = render(&mut r, &interp_frame(w, h).unwrap());
    assert!(compare(&unchanged, &again, &Tolerance::EXACT).passed());

    let golden_dir = default_golden_dir();
    let name = "interp_640x360";
    let reference = so3anim::output::golden::reference_path(&golden_dir, name);
    let recorded = so3anim::output::golden::recorded_adapter(&golden_dir, name);
    let description = support::adapter_description(&r);
    if reference.exists() && support::policy(recorded.as_deref(), &description, false) == Policy::Reference {
        let expected = read_rgba(&reference).unwrap();
        let against_reference = compare(&expected, &moved, &MODE_TOLERANCE);
        report("reference vs R2 turned by 0.5 deg", &against_reference);
        assert!(!against_reference.passed(), "{against_reference}");
    } else {
        eprintln!(
            "golden: not on the reference adapter (or no reference yet): the 0.5 degree change was \
             checked against a fresh render only"
        );
    }
}

/// What the coarse cross-adapter policy still catches and what it lets through, measured here:
/// the same frame from two other rasterisers one machine offers, llvmpipe's GL backend (when it
/// is installed) and lavapipe without MSAA (`--msaa 1`, jagged 3D edges where the references have
/// 4x MSAA in the 3D views), passes it while failing the tight tolerance; the next
/// frame of the animation and a frame with a missing 3D panel fail it (the sphere view alone, whose
/// method panels are as large as the image allows).
#[test]
fn coarse_policy_still_catches_a_wrong_picture() {
    let coarse = cross_adapter(&MODE_TOLERANCE);
    let (w, h) = (640, 360);
    let mut r = renderer();
    let base = render(&mut r, &interp_spheres_frame(INTERP_FRAME, w, h));
    let others = [("gl", None), (support::REFERENCE_ADAPTER, Some(1))];
    for (filter, msaa) in others {
        let options = so3anim::render::RendererOptions {
            adapter: Some(filter.into()),
            msaa,
        };
        let mut other = match so3anim::render::Renderer::new(&options) {
            Ok(other)
                if other.adapter() != r.adapter() || other.antialiasing_mode() != r.antialiasing_mode() =>
            {
                other
            }
            Ok(_) => {
                eprintln!("golden: {filter:?} with MSAA {msaa:?} is what this run renders with; skipped");
                continue;
            }
            Err(e) => {
                eprintln!("golden: no {filter:?} adapter to compare with ({e}); skipped");
                continue;
            }
        };
        let description = support::adapter_description(&other);
        let what = format!(
            "{} ({})",
            description.lines().next().unwrap_or(""),
            other.antialiasing()
        );
        let image = render(&mut other, &interp_spheres_frame(INTERP_FRAME, w, h));
        let c = compare(&base, &image, &coarse);
        report(&format!("{what} under the coarse policy"), &c);
        assert!(c.passed(), "{c}");
        let tight = compare(&base, &image, &MODE_TOLERANCE);
        report(&format!("{what} under the tight tolerance"), &tight);
        assert!(
            !tight.passed(),
            "another rasteriser should fail the tight tolerance"
        );
    }

    let next = interp_spheres_frame(INTERP_FRAME + 1, w, h);
    let c = compare(&base, &render(&mut r, &next), &coarse);
    report("frame 5 vs frame 6 under the coarse policy", &c);
    assert!(!c.passed(), "{c}");

    let mut missing = interp_spheres_frame(INTERP_FRAME, w, h);
    missing.scenes.remove(2);
    let c = compare(&base, &render(&mut r, &missing), &coarse);
    report("a missing 3D panel under the coarse policy", &c);
    assert!(!c.passed(), "{c}");
}

/// The binary draws the same picture as the library: `so3anim interp` with the interp case's
/// arguments writes a frame 5 that `so3anim compare` finds within the interp tolerance of the
/// reference (the coarse policy's on another adapter).
#[test]
fn the_binary_renders_the_interp_reference_and_compare_accepts_it() {
    let r = renderer();
    let golden_dir = default_golden_dir();
    let name = "interp_640x360";
    let reference = so3anim::output::golden::reference_path(&golden_dir, name);
    assert!(
        reference.exists(),
        "no reference {}: run the interp test with UPDATE_GOLDEN=1",
        reference.display()
    );
    let recorded = so3anim::output::golden::recorded_adapter(&golden_dir, name);
    let description = support::adapter_description(&r);
    let tol = match support::policy(recorded.as_deref(), &description, false) {
        Policy::Reference => MODE_TOLERANCE,
        Policy::CrossAdapter => cross_adapter(&MODE_TOLERANCE),
    };
    let dir = std::env::temp_dir().join(format!("so3anim-golden-cli-{}", std::process::id()));
    let run = |args: &[&str]| {
        crate::cli_support::command(args)
            .env("SO3ANIM_ADAPTER", r.adapter().name.clone())
            .output()
            .expect("the binary runs")
    };
    let euler = |e: [f64; 3]| format!("euler:{},{},{}", e[0], e[1], e[2]);
    let (from, to) = (euler(INTERP_FROM), euler(INTERP_TO));
    let frames = INTERP_FRAMES.to_string();
    let out_dir = dir.to_string_lossy().into_owned();
    let rendered = run(&[
        "interp", "--from", &from, "--to", &to, "--frames", &frames, "--size", "640x360", "--out", &out_dir,
        "--quiet",
    ]);
    assert_eq!(
        rendered.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&rendered.stderr)
    );
    let frame = so3anim::output::png::frame_path(&dir, INTERP_FRAME);
    let (delta, fraction, block) = (
        tol.max_channel_delta.to_string(),
        tol.max_differing_fraction.to_string(),
        tol.block.to_string(),
    );
    let compared = run(&[
        "compare",
        &reference.to_string_lossy(),
        &frame.to_string_lossy(),
        "--max-channel-delta",
        &delta,
        "--max-differing-fraction",
        &fraction,
        "--block",
        &block,
    ]);
    let report = String::from_utf8_lossy(&compared.stdout);
    assert_eq!(
        compared.status.code(),
        Some(0),
        "{report}{}",
        String::from_utf8_lossy(&compared.stderr)
    );
    assert!(report.contains("PASS"), "{report}");
    let _ = std::fs::remove_dir_all(&dir);
}
