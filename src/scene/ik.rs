//! The inverse-kinematics animation: every chosen solver's descent from the same start, as a
//! timeline of keyframes (one per solver iteration) with geodesic in-between frames, and the
//! manifest of every number drawn.
//!
//! Two goals:
//! - a fixed target q: keyframe k of a solver is its state after step k (k = 0 is the start);
//! - a target path (a circle sampled at N points, then its first point again so the loop closes):
//!   keyframe j is the solution for sample j, solved from the solution for sample j - 1 (a warm
//!   start; sample 0 is solved from the start configuration).
//!
//! Timeline with K substeps: frame i shows keyframe a = floor(i / (K + 1)) moved a fraction
//! s = (i mod (K + 1)) / (K + 1) of the way to keyframe a + 1, every joint along the geodesic
//! R_i(s) = R_a exp(s log(R_a^T R_b)) ([`Chain::interpolate_pose`]); a moving target moves linearly.
//! With m + 1 keyframes in the longest run that is 1 + m (K + 1) frames; a run that ends earlier
//! holds its final pose. Then the final poses hold for [`HOLD_FRAMES`] frames (or, with
//! `--frames N`, for the N - (1 + m (K + 1)) frames left; fewer than 1 + m (K + 1) is refused).

use crate::Result;
use crate::chain::{
    Chain, Configuration, JointKind, Outcome, Pose, Solution, SolverKind, SolverOptions, Target, solve,
};
use crate::error::Error;
use nalgebra::Vector3;
use serde::Serialize;
use std::collections::BTreeMap;

/// Frames the final poses are held for when `--frames` is not given (half a second at 24 fps).
pub const HOLD_FRAMES: usize = 12;

/// The most frames an IK animation may have.
pub const MAX_FRAMES: usize = 100_000;

/// The largest length (metres) a setup may hold in any bone, base coordinate, target coordinate
/// or path radius: the solvers square lengths, and far larger ones overflow to an infinite residual.
pub const MAX_LENGTH: f64 = 1e12;

/// A circle the target moves along: centre, radius, in the horizontal plane z = centre.z, sampled
/// at `samples` points counter-clockwise (seen from above) from angle 0, i.e. from centre + (r, 0, 0).
#[derive(Clone, Debug, PartialEq)]
pub struct TargetCircle {
    pub center: Vector3<f64>,
    pub radius: f64,
    pub samples: usize,
}

impl TargetCircle {
    /// The sample points c + r (cos t_j, sin t_j, 0), t_j = 2 pi j / N, j = 0..N, followed by the
    /// first point again so that the animation loops.
    pub fn points(&self) -> Vec<Vector3<f64>> {
        (0..=self.samples)
            .map(|j| {
                let t = std::f64::consts::TAU * (j % self.samples) as f64 / self.samples as f64;
                self.center + Vector3::new(t.cos(), t.sin(), 0.0) * self.radius
            })
            .collect()
    }
}

/// What the end effector should reach.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A fixed target position q.
    Point(Vector3<f64>),
    /// A moving target, tracked with warm starts.
    Circle(TargetCircle),
}

/// Everything an IK animation is made from (validated by the command line).
#[derive(Clone, Debug, PartialEq)]
pub struct IkSetup {
    pub chain: Chain,
    /// The configuration every solver starts from.
    pub start: Configuration,
    pub goal: Goal,
    /// The solvers, one panel each, in this order.
    pub solvers: Vec<SolverKind>,
    /// Converged when ||p_n - q|| <= tolerance (metres).
    pub tolerance: f64,
    /// The iteration cap of each solve.
    pub max_iterations: usize,
    /// In-between frames per iteration.
    pub substeps: usize,
    /// The total frame count if given (`--frames`); otherwise automatic.
    pub frames: Option<usize>,
}

/// One keyframe of a run: a solver state (fixed target) or a solved sample (target path).
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    pub configuration: Configuration,
    pub pose: Pose,
    /// The target q this keyframe aims at.
    pub target: Vector3<f64>,
    /// ||p_n - q|| (metres).
    pub residual: f64,
    /// Fixed target: the step norm, sigma_min(J) and damping of the step that led here.
    pub step_length: f64,
    pub smallest_singular_value: Option<f64>,
    pub damping: Option<f64>,
    /// Target path: the residual at the warm start (before solving this sample) and the
    /// iterations the solve took, and whether it converged.
    pub warm_start_residual: Option<f64>,
    pub iterations_used: Option<usize>,
    pub sample_converged: Option<bool>,
}

/// How a run ended, as its panel says it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunStatus {
    /// Converged at iteration `at`.
    Converged { at: usize },
    /// Stopped at the iteration cap `at` without converging.
    Stopped { at: usize },
    /// The target is out of reach; the chain ends `closest` metres from it after `at` iterations.
    Unreachable { at: usize, closest: f64 },
    /// Target path: `converged` of `samples` samples converged.
    Tracked { converged: usize, samples: usize },
}

impl RunStatus {
    /// The panel label: "converged at k", "stopped at k", "unreachable: closest d m" or
    /// "tracked c/N samples".
    pub fn label(&self) -> String {
        match *self {
            RunStatus::Converged { at } => format!("converged at {at}"),
            RunStatus::Stopped { at } => format!("stopped at {at}"),
            RunStatus::Unreachable { closest, .. } => format!("unreachable: closest {closest:.3} m"),
            RunStatus::Tracked { converged, samples } => format!("tracked {converged}/{samples} samples"),
        }
    }

    /// Whether the run reached its goal (every sample, for a path).
    pub fn succeeded(&self) -> bool {
        match *self {
            RunStatus::Converged { .. } => true,
            RunStatus::Tracked { converged, samples } => converged == samples,
            _ => false,
        }
    }
}

/// One solver's run: its keyframes, how it ended, and the solutions it came from.
#[derive(Clone, Debug)]
pub struct SolverRun {
    pub solver: SolverKind,
    pub keyframes: Vec<Keyframe>,
    pub status: RunStatus,
    /// One solution (fixed target) or one per path sample, with full traces.
    pub solutions: Vec<Solution>,
}

/// What one solver shows at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverFrame {
    /// The keyframe shown (or the one the frame moves away from).
    pub keyframe: usize,
    /// The fraction of the way to the next keyframe, 0 on a keyframe and once finished.
    pub fraction: f64,
    /// Every joint's world frame, interpolated along the geodesic between keyframes.
    pub pose: Pose,
    /// The target at this frame.
    pub target: Vector3<f64>,
    /// ||p_n - q|| of this pose (metres).
    pub residual: f64,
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

/// An IK animation: the runs and every frame's state, precomputed.
#[derive(Clone, Debug)]
pub struct IkScene {
    pub setup: IkSetup,
    pub runs: Vec<SolverRun>,
    /// 1 + m (K + 1): the frames that show every keyframe and substep.
    pub natural_frames: usize,
    pub frames: Vec<IkFrame>,
}

fn solver_options(setup: &IkSetup, start: &Configuration) -> SolverOptions {
    SolverOptions {
        tolerance: setup.tolerance,
        max_iterations: setup.max_iterations,
        start: Some(start.clone()),
        ..SolverOptions::default()
    }
}

/// The status of a fixed-target solve.
fn status_of(solution: &Solution) -> RunStatus {
    let at = solution.iterations;
    match solution.outcome {
        Outcome::Converged => RunStatus::Converged { at },
        Outcome::IterationCap => RunStatus::Stopped { at },
        Outcome::Unreachable { closest_distance } => RunStatus::Unreachable {
            at,
            closest: closest_distance,
        },
    }
}

/// The run of `solver` toward a fixed target: one keyframe per trace entry.
fn point_run(setup: &IkSetup, solver: SolverKind, q: Vector3<f64>) -> Result<SolverRun> {
    let solution = solve(
        &setup.chain,
        &Target::position(q),
        solver,
        &solver_options(setup, &setup.start),
    )?;
    let keyframes = solution
        .trace
        .iter()
        .map(|it| Keyframe {
            configuration: it.configuration.clone(),
            pose: it.pose.clone(),
            target: q,
            residual: it.position_residual,
            step_length: it.step_length,
            smallest_singular_value: it.smallest_singular_value,
            damping: it.damping,
            warm_start_residual: None,
            iterations_used: None,
            sample_converged: None,
        })
        .collect();
    Ok(SolverRun {
        solver,
        keyframes,
        status: status_of(&solution),
        solutions: vec![solution],
    })
}

/// The run of `solver` along a target path: each sample solved from the previous solution.
fn path_run(setup: &IkSetup, solver: SolverKind, circle: &TargetCircle) -> Result<SolverRun> {
    let mut start = setup.start.clone();
    let mut keyframes = Vec::new();
    let mut solutions = Vec::new();
    for q in circle.points() {
        let solution = solve(
            &setup.chain,
            &Target::position(q),
            solver,
            &solver_options(setup, &start),
        )?;
        keyframes.push(Keyframe {
            configuration: solution.configuration.clone(),
            pose: solution.pose.clone(),
            target: q,
            residual: solution.position_residual,
            step_length: setup
                .chain
                .tangent_difference(&start, &solution.configuration)
                .norm(),
            smallest_singular_value: None,
            damping: None,
            warm_start_residual: Some(solution.trace[0].position_residual),
            iterations_used: Some(solution.iterations),
            sample_converged: Some(solution.converged()),
        });
        start = solution.configuration.clone();
        solutions.push(solution);
    }
    let converged = solutions.iter().filter(|s| s.converged()).count();
    Ok(SolverRun {
        solver,
        keyframes,
        status: RunStatus::Tracked {
            converged,
            samples: solutions.len(),
        },
        solutions,
    })
}

impl IkScene {
    /// Runs every solver and lays out the timeline. Errors ([`Error::Input`]): a length beyond
    /// [`MAX_LENGTH`], a solver refusing its input, an explicit frame count below the natural
    /// length, a timeline over [`MAX_FRAMES`].
    pub fn new(setup: IkSetup) -> Result<Self> {
        if setup.solvers.is_empty() {
            return Err(Error::input("ik: give at least one solver"));
        }
        let goal_lengths: Vec<f64> = match &setup.goal {
            Goal::Point(q) => q.iter().copied().collect(),
            Goal::Circle(c) => c.center.iter().copied().chain([c.radius]).collect(),
        };
        let start = &setup.start;
        let largest = (start.bone_lengths.iter().chain(start.base_translation.iter()))
            .chain(&goal_lengths)
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest > MAX_LENGTH {
            return Err(Error::input(format!(
                "ik: a length of {largest:e} m is beyond {MAX_LENGTH:e} m; give the bones, base and target \
                 in a unit that keeps them below it (kilometres, say)"
            )));
        }
        let runs = setup
            .solvers
            .iter()
            .map(|&solver| match &setup.goal {
                Goal::Point(q) => point_run(&setup, solver, *q),
                Goal::Circle(c) => path_run(&setup, solver, c),
            })
            .collect::<Result<Vec<_>>>()?;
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
                .map(|run| solver_frame(&setup.chain, run, step, fraction))
                .collect::<Result<Vec<_>>>()?;
            frames.push(IkFrame {
                step,
                fraction,
                solvers,
            });
        }
        Ok(IkScene {
            setup,
            runs,
            natural_frames,
            frames,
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

    /// Everything drawn, as manifest.json stores it.
    pub fn manifest(&self, size: (u32, u32)) -> IkManifest {
        let setup = &self.setup;
        let v = |p: &Vector3<f64>| [p.x, p.y, p.z];
        let solvers = self
            .runs
            .iter()
            .map(|run| {
                let mut iterations = Vec::new();
                for (sample, solution) in run.solutions.iter().enumerate() {
                    let target = solution_target(run, sample);
                    for it in &solution.trace {
                        iterations.push(IterationEntry {
                            index: it.index,
                            sample: self.tracking().then_some(sample),
                            target: self.tracking().then(|| v(&target)),
                            joint_positions: it.pose.joint_positions.iter().map(v).collect(),
                            joint_rotations: it.configuration.joint_rotations.iter().map(v).collect(),
                            residual: it.position_residual,
                            step_length: it.step_length,
                            smallest_singular_value: it.smallest_singular_value,
                            damping: it.damping,
                            kicked: it.kicked,
                        });
                    }
                }
                let (outcome, closest_distance) = match run.status {
                    RunStatus::Converged { .. } => ("converged", None),
                    RunStatus::Stopped { .. } => ("iteration-cap", None),
                    RunStatus::Unreachable { closest, .. } => ("unreachable", Some(closest)),
                    RunStatus::Tracked { .. } => ("tracked", None),
                };
                let samples = self.tracking().then(|| {
                    run.keyframes
                        .iter()
                        .enumerate()
                        .map(|(j, k)| SampleEntry {
                            index: j,
                            target: v(&k.target),
                            warm_start_residual: k.warm_start_residual.unwrap_or(k.residual),
                            residual: k.residual,
                            iterations: k.iterations_used.unwrap_or(0),
                            converged: k.sample_converged.unwrap_or(false),
                        })
                        .collect()
                });
                let entry = SolverEntry {
                    converged: run.status.succeeded(),
                    outcome,
                    label: run.status.label(),
                    closest_distance,
                    iteration_count: run.solutions.iter().map(|s| s.iterations).sum(),
                    iterations,
                    samples,
                };
                (run.solver.name().to_string(), entry)
            })
            .collect();
        let (target, target_path) = match &setup.goal {
            Goal::Point(q) => (Some(v(q)), None),
            Goal::Circle(c) => (
                None,
                Some(TargetPathEntry {
                    kind: "circle",
                    center: v(&c.center),
                    radius: c.radius,
                    samples: c.samples,
                    points: c.points().iter().map(v).collect(),
                }),
            ),
        };
        IkManifest {
            mode: "ik",
            width: size.0,
            height: size.1,
            bones: setup.chain.bone_lengths().to_vec(),
            joints: setup
                .chain
                .joints()
                .iter()
                .map(|j| match j {
                    JointKind::Ball => "ball".to_string(),
                    JointKind::Hinge { axis } | JointKind::Prismatic { axis } => {
                        format!("{} [{:.6}, {:.6}, {:.6}]", j.name(), axis.x, axis.y, axis.z)
                    }
                    JointKind::Fixed => "fixed".to_string(),
                })
                .collect(),
            base: v(&setup.start.base_translation),
            start_rotations: setup.start.joint_rotations.iter().map(v).collect(),
            target,
            target_path,
            tolerance: setup.tolerance,
            max_iterations: setup.max_iterations,
            substeps: setup.substeps,
            frame_count: self.frames.len(),
            frames: self
                .frames
                .iter()
                .enumerate()
                .map(|(index, f)| FrameEntry {
                    index,
                    step: f.step,
                    fraction: f.fraction,
                    residuals: self
                        .runs
                        .iter()
                        .zip(&f.solvers)
                        .map(|(r, s)| (r.solver.name().to_string(), s.residual))
                        .collect(),
                })
                .collect(),
            solvers,
        }
    }
}

/// The target of solution `sample` of a run.
fn solution_target(run: &SolverRun, sample: usize) -> Vector3<f64> {
    run.keyframes
        .get(sample)
        .map_or_else(|| run.keyframes[0].target, |k| k.target)
}

/// What `run` shows at timeline position (`step`, `fraction`).
fn solver_frame(chain: &Chain, run: &SolverRun, step: usize, fraction: f64) -> Result<SolverFrame> {
    let last = run.keyframes.len() - 1;
    if step >= last {
        let k = &run.keyframes[last];
        return Ok(SolverFrame {
            keyframe: last,
            fraction: 0.0,
            pose: k.pose.clone(),
            target: k.target,
            residual: k.residual,
            finished: true,
        });
    }
    let (a, b) = (&run.keyframes[step], &run.keyframes[step + 1]);
    let (pose, target) = if fraction == 0.0 {
        (a.pose.clone(), a.target)
    } else {
        (
            chain.interpolate_pose(&a.configuration, &b.configuration, fraction)?,
            a.target * (1.0 - fraction) + b.target * fraction,
        )
    };
    let residual = (pose.end_effector() - target).norm();
    Ok(SolverFrame {
        keyframe: step,
        fraction,
        pose,
        target,
        residual,
        finished: false,
    })
}

/// manifest.json of `ik`.
#[derive(Serialize, Debug)]
pub struct IkManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    /// Bone lengths (metres), base to tip.
    pub bones: Vec<f64>,
    /// Joint kinds: "ball" or "hinge [x, y, z]".
    pub joints: Vec<String>,
    /// T_0, the world position of joint 0.
    pub base: [f64; 3],
    /// The start configuration's angle-axis rotation per joint (radians).
    pub start_rotations: Vec<[f64; 3]>,
    /// The fixed target q, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f64; 3]>,
    /// The moving target, if any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_path: Option<TargetPathEntry>,
    pub tolerance: f64,
    pub max_iterations: usize,
    pub substeps: usize,
    pub frame_count: usize,
    /// Per frame: the timeline keyframe, the fraction toward the next, and every solver's residual.
    pub frames: Vec<FrameEntry>,
    /// Per solver, in the order drawn.
    pub solvers: BTreeMap<String, SolverEntry>,
}

/// The moving target of `--target-path`.
#[derive(Serialize, Debug)]
pub struct TargetPathEntry {
    pub kind: &'static str,
    pub center: [f64; 3],
    pub radius: f64,
    pub samples: usize,
    /// The targets in order (the first again at the end).
    pub points: Vec<[f64; 3]>,
}

/// One frame of the timeline.
#[derive(Serialize, Debug)]
pub struct FrameEntry {
    pub index: usize,
    /// The keyframe (iteration, or path sample) the frame shows or moves away from.
    pub step: usize,
    /// The fraction of the way to the next keyframe.
    pub fraction: f64,
    /// ||p_n - q|| of each solver's pose at this frame.
    pub residuals: BTreeMap<String, f64>,
}

/// One solver's run.
#[derive(Serialize, Debug)]
pub struct SolverEntry {
    /// Converged (for a path: every sample converged).
    pub converged: bool,
    /// "converged", "iteration-cap", "unreachable" or "tracked".
    pub outcome: &'static str,
    /// The label drawn on the panel.
    pub label: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub closest_distance: Option<f64>,
    /// Steps taken (summed over samples for a path).
    pub iteration_count: usize,
    /// Every recorded iteration, start included (for a path, every sample's in order).
    pub iterations: Vec<IterationEntry>,
    /// Per path sample: the solve's summary.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub samples: Option<Vec<SampleEntry>>,
}

/// One solver iteration.
#[derive(Serialize, Debug)]
pub struct IterationEntry {
    /// 0 for the start of a solve, k after step k.
    pub index: usize,
    /// The path sample this iteration solves for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target: Option<[f64; 3]>,
    /// World positions of joint 0 (the base) .. the end effector.
    pub joint_positions: Vec<[f64; 3]>,
    /// Angle-axis rotation omega_i of every joint relative to its parent (radians).
    pub joint_rotations: Vec<[f64; 3]>,
    /// ||p_n - q|| (metres).
    pub residual: f64,
    /// The tangent norm of the step that led here.
    pub step_length: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smallest_singular_value: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damping: Option<f64>,
    /// A kick off a stationary point rather than a solver step.
    pub kicked: bool,
}

/// One path sample's solve.
#[derive(Serialize, Debug)]
pub struct SampleEntry {
    pub index: usize,
    pub target: [f64; 3],
    /// ||p_n - q|| at the warm start, before solving.
    pub warm_start_residual: f64,
    /// ||p_n - q|| after solving.
    pub residual: f64,
    pub iterations: usize,
    pub converged: bool,
}
