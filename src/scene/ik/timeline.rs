//! The frame schedule: every solver's run laid out on one timeline. With K substeps, frame i
//! shows keyframe a = floor(i / (K + 1)) moved a fraction s = (i mod (K + 1)) / (K + 1) of the way
//! to keyframe b = a + 1, every joint along the geodesic
//!
//! ```text
//! R_i(s) = R_a exp(s log(R_a^T R_b))           (Chain::interpolate_pose)
//! q(s)   = (1 - s) q_a + s q_b                 (a moving target moves linearly)
//! ```
//!
//! With m + 1 keyframes in the longest run the timeline has 1 + m (K + 1) frames; a run that ends
//! earlier holds its final pose. Then the final poses hold for [`HOLD_FRAMES`] frames (or, with
//! `--frames N`, for the N - (1 + m (K + 1)) frames left; fewer is refused), at most
//! [`MAX_FRAMES`] in all.

use crate::Result;
use crate::chain::{Configuration, JacobianKind, Pose, Target};
use crate::error::Error;
use nalgebra::Vector3;

#[cfg(doc)]
use super::MAX_LENGTH;
use super::run::{path_run, point_run};
use super::{ArmLabels, Goal, IkSetup, PoseErrors, SolverRun};

/// Frames the final poses are held for when `--frames` is not given (half a second at 24 fps).
pub const HOLD_FRAMES: usize = 12;

/// The most frames an IK animation may have.
pub const MAX_FRAMES: usize = 100_000;

/// What one solver shows at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverFrame {
    /// The keyframe shown (or the one the frame moves away from).
    pub keyframe: usize,
    /// The fraction of the way to the next keyframe, 0 on a keyframe and once finished.
    pub fraction: f64,
    /// The joint values, interpolated between keyframes (within the limits, as both ends are).
    pub configuration: Configuration,
    /// Every joint's world frame, interpolated along the geodesic between keyframes.
    pub pose: Pose,
    /// The target at this frame.
    pub target: Vector3<f64>,
    /// ||p_n - q|| of this pose over the masked components (metres).
    pub residual: f64,
    /// Its errors against the goal: masked and whole, position and orientation.
    pub errors: PoseErrors,
    /// Whether the run has shown its final keyframe.
    pub finished: bool,
}

/// The state of one frame: the timeline position and every solver's state.
#[derive(Clone, Debug, PartialEq)]
pub struct IkFrame {
    /// Keyframe index of the timeline (clamped to the last during the hold).
    pub step: usize,
    pub fraction: f64,
    pub solvers: Vec<SolverFrame>,
}

impl IkFrame {
    /// Whether the frame lies between two keyframes of the timeline (an in-between frame:
    /// `fraction` > 0), so that at least one pose is a geodesic blend rather than an iterate.
    pub fn between(&self) -> bool {
        self.fraction > 0.0
    }
}

impl SolverFrame {
    /// Whether this solver's pose is a blend between keyframes `keyframe` and `keyframe + 1`.
    pub fn between(&self) -> bool {
        self.fraction > 0.0
    }
}

/// An IK animation: the runs and every frame's state, precomputed.
#[derive(Clone, Debug)]
pub struct IkScene {
    pub setup: IkSetup,
    pub runs: Vec<SolverRun>,
    /// 1 + m (K + 1): the frames that show every keyframe and substep.
    pub natural_frames: usize,
    pub frames: Vec<IkFrame>,
    /// The URDF arm the chain came from, if any (set by the recipe).
    pub arm: Option<ArmLabels>,
    /// What a reader of the result should know: a solver left out of `--solver all` because it
    /// cannot follow the goal, a solver's limitation on this chain ([`SolverKind::caveat`]).
    /// Printed on stderr and kept in the manifest.
    ///
    /// [`SolverKind::caveat`]: crate::chain::SolverKind::caveat
    pub warnings: Vec<String>,
    /// The Jacobians compared (`ik --jacobian exact,lecture`): one run of the solver for each,
    /// in this order; just `setup.jacobian` otherwise.
    pub jacobians: Vec<JacobianKind>,
}

impl IkScene {
    /// [`IkScene::new`] with one run of the setup's single solver per Jacobian of `jacobians`
    /// (two to four, each once), side by side: how the Jacobian changes the descent. Errors
    /// ([`Error::Input`]) when the setup has several solvers, or one that uses no Jacobian.
    pub fn compared(setup: IkSetup, jacobians: &[JacobianKind]) -> Result<Self> {
        if jacobians.len() < 2 {
            let jacobian = jacobians.first().copied().unwrap_or(setup.jacobian);
            return IkScene::new(IkSetup { jacobian, ..setup });
        }
        match setup.solvers[..] {
            [solver] if solver.uses_jacobian() => {}
            _ => {
                return Err(Error::input(format!(
                    "--jacobian {}: comparing Jacobians runs one solver that uses one; give --solver \
                     newton, transpose or dls (e.g. --solver newton --jacobian exact,lecture)",
                    jacobians.iter().map(|j| j.name()).collect::<Vec<_>>().join(",")
                )));
            }
        }
        let mut scene = IkScene::with_runs(setup, jacobians)?;
        scene.jacobians = jacobians.to_vec();
        Ok(scene)
    }

    /// The key of `run` in the manifest's maps: the solver's name, and with Jacobians compared
    /// `solver/jacobian` (e.g. `newton/lecture`).
    pub fn run_key(&self, run: &SolverRun) -> String {
        if self.compares_jacobians() {
            format!("{}/{}", run.solver.name(), run.jacobian.name())
        } else {
            run.solver.name().to_string()
        }
    }

    /// Whether the runs are one solver with several Jacobians ([`IkScene::compared`]).
    pub fn compares_jacobians(&self) -> bool {
        self.jacobians.len() > 1
    }

    /// Runs every solver and lays out the timeline. Errors ([`Error::Input`]): a length beyond
    /// [`MAX_LENGTH`], a solver refusing its input, an explicit frame count below the natural
    /// length, a timeline over [`MAX_FRAMES`].
    pub fn new(setup: IkSetup) -> Result<Self> {
        let jacobian = setup.jacobian;
        IkScene::with_runs(setup, &[jacobian])
    }

    /// Every solver of `setup` run with each Jacobian of `jacobians` (solvers outer), and the
    /// timeline.
    fn with_runs(setup: IkSetup, jacobians: &[JacobianKind]) -> Result<Self> {
        setup.check()?;
        let mut runs = Vec::new();
        for &solver in &setup.solvers {
            for &jacobian in jacobians {
                let setup = IkSetup {
                    jacobian,
                    ..setup.clone()
                };
                runs.push(match &setup.goal {
                    Goal::Point(q) => point_run(&setup, solver, &Target::position(*q)),
                    Goal::Pose(p) => point_run(&setup, solver, &p.target),
                    Goal::Circle(c) => path_run(&setup, solver, c),
                }?);
            }
        }
        let last = runs.iter().map(|r| r.keyframes.len() - 1).max().unwrap_or(0);
        let per_step = setup.substeps + 1;
        let natural_frames = 1 + last * per_step;
        let frame_count = match setup.frames {
            None => natural_frames + HOLD_FRAMES,
            Some(n) if n >= natural_frames => n,
            Some(n) => {
                return Err(Error::input(format!(
                    "--frames {n} is too few: showing every iteration ({last} steps) with --substeps {} takes \
                     {natural_frames} frames; raise --frames, lower --substeps or --max-iters, or leave \
                     --frames out for {natural_frames} + {HOLD_FRAMES} frames",
                    setup.substeps
                )));
            }
        };
        if frame_count > MAX_FRAMES {
            return Err(Error::input(format!(
                "ik would take {frame_count} frames (at most {MAX_FRAMES}): lower --substeps or --max-iters"
            )));
        }
        let mut frames = Vec::with_capacity(frame_count);
        for i in 0..frame_count {
            let (step, fraction) = if i < natural_frames {
                (i / per_step, (i % per_step) as f64 / per_step as f64)
            } else {
                (last, 0.0)
            };
            let solvers = runs
                .iter()
                .map(|run| solver_frame(&setup, run, step, fraction))
                .collect::<Result<Vec<_>>>()?;
            frames.push(IkFrame {
                step,
                fraction,
                solvers,
            });
        }
        let mut warnings: Vec<String> = runs
            .iter()
            .filter_map(|run| run.solver.caveat(&setup.chain))
            .collect();
        warnings.dedup();
        let setup_jacobian = setup.jacobian;
        Ok(IkScene {
            setup,
            runs,
            natural_frames,
            frames,
            arm: None,
            warnings,
            jacobians: vec![setup_jacobian],
        })
    }

    /// The number of frames.
    pub fn frame_count(&self) -> usize {
        self.frames.len()
    }

    /// The number of timeline steps m (keyframes of the longest run, minus one).
    pub fn steps(&self) -> usize {
        self.runs.iter().map(|r| r.keyframes.len() - 1).max().unwrap_or(0)
    }

    /// Whether the target moves.
    pub fn tracking(&self) -> bool {
        matches!(self.setup.goal, Goal::Circle(_))
    }

    /// The end effector's positions of run `run` at frames 0 ..= `frame`, consecutive repeats
    /// dropped: the path it has drawn so far.
    pub fn effector_path(&self, run: usize, frame: usize) -> Vec<Vector3<f64>> {
        let mut path: Vec<Vector3<f64>> = Vec::new();
        for f in &self.frames[..=frame.min(self.frames.len() - 1)] {
            let p = f.solvers[run].pose.end_effector();
            if path.last().is_none_or(|last| (last - p).norm() > 1e-12) {
                path.push(p);
            }
        }
        path
    }

    /// The corners (min, max) of a box holding everything any frame draws: every joint of every
    /// frame, every target, and the base.
    pub fn bounds(&self) -> (Vector3<f64>, Vector3<f64>) {
        let mut lo = self.setup.start.base_translation;
        let mut hi = lo;
        let mut add = |p: &Vector3<f64>| {
            lo = lo.inf(p);
            hi = hi.sup(p);
        };
        for f in &self.frames {
            for s in &f.solvers {
                s.pose.joint_positions.iter().for_each(&mut add);
                add(&s.target);
            }
        }
        (lo, hi)
    }
}

/// What `run` shows at timeline position (`step`, `fraction`).
fn solver_frame(setup: &IkSetup, run: &SolverRun, step: usize, fraction: f64) -> Result<SolverFrame> {
    let last = run.keyframes.len() - 1;
    if step >= last {
        let k = &run.keyframes[last];
        return Ok(SolverFrame {
            keyframe: last,
            fraction: 0.0,
            configuration: k.configuration.clone(),
            pose: k.pose.clone(),
            target: k.target,
            residual: k.residual,
            errors: setup.goal.errors(&k.pose, &k.target),
            finished: true,
        });
    }
    let (a, b) = (&run.keyframes[step], &run.keyframes[step + 1]);
    let (configuration, pose, target) = if fraction == 0.0 {
        (a.configuration.clone(), a.pose.clone(), a.target)
    } else {
        let chain = &setup.chain;
        let configuration = chain.interpolate_configuration(&a.configuration, &b.configuration, fraction)?;
        let pose = chain.forward_kinematics(&configuration)?;
        (
            configuration,
            pose,
            a.target * (1.0 - fraction) + b.target * fraction,
        )
    };
    let errors = setup.goal.errors(&pose, &target);
    Ok(SolverFrame {
        keyframe: step,
        fraction,
        configuration,
        pose,
        target,
        residual: errors.residual,
        errors,
        finished: false,
    })
}
