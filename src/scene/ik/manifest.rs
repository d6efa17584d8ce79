//! manifest.json of `ik`: the chain (bones, joints, base, start rotations), the goal (the fixed
//! target or the path's samples), the timeline's parameters, per frame the keyframe, the
//! fraction toward the next and every solver's residual ||p_n - q||, and per solver its outcome,
//! its label and every recorded iteration (joint positions and angle-axis rotations, residual,
//! step length, sigma_min(J), damping, kicks), with a path's per-sample summaries. Lengths in
//! metres, angles in radians.
//!
//! With a pose target or a URDF arm it also holds: `urdf` (file, robot, base and tip links, the
//! movable joints' names), `target_pose` (the 4x4 [R_t q; 0 1], row-major), `mask`,
//! `orientation_weight`, and per solver `final` and per iteration the joint values (the movable
//! joints base to tip, rad or m; three angle-axis components per ball joint), the tip pose
//! [R_e p_n; 0 1] (4x4, row-major), `position_error` |q - p_n| and `orientation_error`
//! |log(R_e^T R_t)| over every component, and `residual` / `rotation_residual` over the masked
//! ones (what `converged` tests).

use crate::chain::{Chain, JointKind, Pose};
use nalgebra::{Rotation3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;

use super::run::solution_target;
use super::{Goal, IkScene, PoseErrors, RunStatus};

/// The rigid transform [R p; 0 1] as a row-major 4x4 array.
pub fn pose_matrix(rotation: &Rotation3<f64>, position: &Vector3<f64>) -> [[f64; 4]; 4] {
    let r = rotation.matrix();
    let mut m = [[0.0; 4]; 4];
    for (i, row) in m.iter_mut().enumerate().take(3) {
        *row = [r[(i, 0)], r[(i, 1)], r[(i, 2)], position[i]];
    }
    m[3][3] = 1.0;
    m
}

/// The joint values, tip pose and errors of `pose` (configuration `config`) against `target`.
fn pose_state(
    chain: &Chain,
    config: &crate::chain::Configuration,
    pose: &Pose,
    errors: PoseErrors,
) -> PoseState {
    PoseState {
        joint_values: chain.joint_values(config),
        tip_pose: pose_matrix(&pose.end_orientation(), &pose.end_effector()),
        position_error: errors.position_error,
        orientation_error: errors.orientation_error,
        rotation_residual: errors.rotation_residual,
    }
}

impl IkScene {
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
                        let errors = setup.goal.errors(&it.pose, &target);
                        iterations.push(IterationEntry {
                            state: pose_state(&setup.chain, &it.configuration, &it.pose, errors),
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
                    RunStatus::Stalled {
                        closest,
                        at_limit: false,
                        ..
                    } => ("stalled", Some(closest)),
                    RunStatus::Stalled {
                        closest,
                        at_limit: true,
                        ..
                    } => ("stalled-at-limit", Some(closest)),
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
                let last = run.solutions.last().expect("a run holds at least one solution");
                let last_target = solution_target(run, run.solutions.len() - 1);
                let final_errors = setup.goal.errors(&last.pose, &last_target);
                let entry = SolverEntry {
                    final_state: FinalEntry {
                        state: pose_state(&setup.chain, &last.configuration, &last.pose, final_errors),
                        residual: final_errors.residual,
                        joints_at_limits: last.joints_at_limits.clone(),
                    },
                    converged: run.status.succeeded(),
                    outcome,
                    label: run.status.label(),
                    closest_distance,
                    iteration_count: run.solutions.iter().map(|s| s.iterations).sum(),
                    iterations,
                    samples,
                };
                (self.run_key(run), entry)
            })
            .collect();
        let (target, target_path) = match &setup.goal {
            Goal::Point(q) => (Some(v(q)), None),
            Goal::Pose(p) => (Some(v(&p.target.position)), None),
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
            jacobian: self
                .jacobians
                .iter()
                .map(|j| j.name())
                .collect::<Vec<_>>()
                .join(","),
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
            target_pose: setup
                .goal
                .orientation()
                .zip(target)
                .map(|(r, q)| pose_matrix(&r, &Vector3::from(q))),
            mask: setup.goal.mask().names(),
            orientation_weight: setup.goal.orientation().map(|_| setup.goal.orientation_weight()),
            urdf: self.arm.as_ref().map(|a| UrdfEntry {
                file: a.file.clone(),
                robot: a.robot.clone(),
                base: a.base.clone(),
                tip: a.tip.clone(),
                joint_names: a.joint_names.clone(),
            }),
            warnings: self.warnings.clone(),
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
                    iteration: (!self.tracking()).then_some(f.step),
                    sample: self.tracking().then_some(f.step),
                    between: f.between(),
                    shown: self
                        .runs
                        .iter()
                        .zip(&f.solvers)
                        .map(|(r, s)| (self.run_key(r), s.keyframe))
                        .collect(),
                    residuals: self
                        .runs
                        .iter()
                        .zip(&f.solvers)
                        .map(|(r, s)| (self.run_key(r), s.residual))
                        .collect(),
                })
                .collect(),
            solvers,
        }
    }
}

/// manifest.json of `ik`.
#[derive(Serialize, Debug)]
pub struct IkManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    /// The Jacobian of Newton, transpose and DLS: manifold, exact, lecture or numeric.
    pub jacobian: String,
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
    /// With an orientation target: [R_t q; 0 1], row-major.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_pose: Option<[[f64; 4]; 4]>,
    /// The error components that count, of x, y, z, rx, ry, rz.
    pub mask: Vec<&'static str>,
    /// With an orientation target: w, metres per radian, the weight of the rotation rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_weight: Option<f64>,
    /// The URDF arm, if the chain came from one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub urdf: Option<UrdfEntry>,
    /// Solvers left out and solvers' limitations on this chain (also printed on stderr).
    pub warnings: Vec<String>,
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

/// The URDF arm of `--urdf`.
#[derive(Serialize, Debug)]
pub struct UrdfEntry {
    /// The file as given.
    pub file: String,
    /// The `<robot name>`.
    pub robot: String,
    /// The base link (the world frame).
    pub base: String,
    /// The tip link (the end effector is its origin).
    pub tip: String,
    /// The movable joints base to tip: the order of `joint_values`.
    pub joint_names: Vec<String>,
}

/// The joint values, tip pose and errors of one recorded state.
#[derive(Serialize, Debug)]
pub struct PoseState {
    /// The movable joints' values base to tip (rad or m; 3 angle-axis components per ball joint).
    pub joint_values: Vec<f64>,
    /// [R_e p_n; 0 1], row-major.
    pub tip_pose: [[f64; 4]; 4],
    /// |q - p_n| over all three coordinates (metres).
    pub position_error: f64,
    /// |log(R_e^T R_t)| (radians), with an orientation target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub orientation_error: Option<f64>,
    /// The masked components of log(R_e^T R_t), their norm (radians), with an orientation target.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rotation_residual: Option<f64>,
}

/// A solver's final state.
#[derive(Serialize, Debug)]
pub struct FinalEntry {
    #[serde(flatten)]
    pub state: PoseState,
    /// The masked ||p_n - q|| (metres).
    pub residual: f64,
    /// The joints (indices into the chain, fixed ones counted) at a finite end of their limits.
    pub joints_at_limits: Vec<usize>,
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
    /// Fixed target: the iterate the frame shows, or the last one it passed on an in-between
    /// frame (the same as `step`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub iteration: Option<usize>,
    /// Moving target: the path sample (0-based) the frame shows or last passed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sample: Option<usize>,
    /// Whether the frame lies between two keyframes (its poses are geodesic blends, not iterates,
    /// and its residuals are no iterate's).
    pub between: bool,
    /// Per solver, the keyframe it shows or last passed (a finished run holds its last).
    pub shown: BTreeMap<String, usize>,
    /// ||p_n - q|| of each solver's pose at this frame.
    pub residuals: BTreeMap<String, f64>,
}

/// One solver's run.
#[derive(Serialize, Debug)]
pub struct SolverEntry {
    /// The last state: joint values, tip pose, errors.
    #[serde(rename = "final")]
    pub final_state: FinalEntry,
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
    /// Joint values, tip pose and errors.
    #[serde(flatten)]
    pub state: PoseState,
    /// World positions of joint 0 (the base) .. the end effector.
    pub joint_positions: Vec<[f64; 3]>,
    /// Angle-axis rotation omega_i of every joint relative to its parent (radians).
    pub joint_rotations: Vec<[f64; 3]>,
    /// ||p_n - q|| over the masked components (metres).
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
