//! What an IK animation is made from: the chain, the start configuration, the [`Goal`] (a fixed
//! target q or a [`TargetCircle`] the target moves along), the solvers and the timeline's
//! parameters, as the command line validated them ([`IkSetup`]). The circle's samples are
//!
//! ```text
//! q_j = c + r (cos t_j, sin t_j, 0),   t_j = 2 pi (j mod N) / N,   j = 0 ..= N
//! ```
//!
//! (the first point again at the end, so that the loop closes). A [`PoseGoal`] is a fixed target
//! with an orientation R_t and/or a mask of the six error components (position x, y, z and
//! rotation rx, ry, rz of (q - p_n, log(R_e^T R_t))), solved with the orientation weight w (metres
//! per radian) on the rotation rows. Every length is at most [`MAX_LENGTH`].

use crate::Result;
use crate::chain::{Chain, ComponentMask, Configuration, JacobianKind, Pose, SolverKind, Target};
use crate::error::Error;
use crate::so3::log;
use nalgebra::{Rotation3, Vector3};

/// The largest length (metres) a setup may hold in any bone, base coordinate, target coordinate
/// or path radius: the solvers square lengths, and far larger ones overflow to an infinite
/// residual. The chain's own bound ([`crate::chain::model::MAX_LENGTH`]); the setup checks the
/// target and a start configuration given directly too.
pub use crate::chain::model::MAX_LENGTH;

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

/// A fixed pose target: a position q, optionally an orientation R_t, the error components that
/// count ([`Target::mask`]) and the weight w of the rotation rows (`--target-pose`, `--mask`,
/// `--orientation-weight`).
#[derive(Clone, Debug, PartialEq)]
pub struct PoseGoal {
    /// q, R_t and the mask.
    pub target: Target,
    /// w, metres per radian (> 0): the residual's rotation rows are w log(R_t^T R_e).
    pub orientation_weight: f64,
}

/// What the end effector should reach.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A fixed target position q (the lecture's target: x, y, z all count).
    Point(Vector3<f64>),
    /// A fixed target with an orientation or a mask.
    Pose(PoseGoal),
    /// A moving target, tracked with warm starts.
    Circle(TargetCircle),
}

/// How far a pose is from a goal, as the drawing and the manifest report it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseErrors {
    /// The norm of the masked position components of p_n - q (what `converged` tests), metres.
    pub residual: f64,
    /// The norm of the masked rotation components of log(R_e^T R_t), radians, with an orientation.
    pub rotation_residual: Option<f64>,
    /// |q - p_n| over all three coordinates, metres.
    pub position_error: f64,
    /// |log(R_e^T R_t)|, the whole angle between the tip's and the target's frames, radians.
    pub orientation_error: Option<f64>,
}

impl Goal {
    /// The orientation R_t of a pose target, if any.
    pub fn orientation(&self) -> Option<Rotation3<f64>> {
        match self {
            Goal::Pose(p) => p.target.orientation,
            Goal::Point(_) | Goal::Circle(_) => None,
        }
    }

    /// The error components that count: x, y, z unless a pose target masks others.
    pub fn mask(&self) -> ComponentMask {
        match self {
            Goal::Pose(p) => p.target.mask,
            Goal::Point(_) | Goal::Circle(_) => ComponentMask::POSITION,
        }
    }

    /// The weight w of the rotation rows (1 m/rad where there is no pose target).
    pub fn orientation_weight(&self) -> f64 {
        match self {
            Goal::Pose(p) => p.orientation_weight,
            Goal::Point(_) | Goal::Circle(_) => 1.0,
        }
    }

    /// What a solve aims at when the target position is `q`: q with this goal's orientation and
    /// mask.
    pub fn target_at(&self, q: Vector3<f64>) -> Target {
        match self {
            Goal::Pose(p) => Target {
                position: q,
                ..p.target.clone()
            },
            Goal::Point(_) | Goal::Circle(_) => Target::position(q),
        }
    }

    /// The errors of `pose` against target position `q` and this goal's orientation and mask.
    pub fn errors(&self, pose: &Pose, q: &Vector3<f64>) -> PoseErrors {
        let dp = pose.end_effector() - q;
        let mask = self.mask();
        let rotation = self
            .orientation()
            .map(|goal| log(&(pose.end_orientation().transpose() * goal)));
        PoseErrors {
            residual: mask.position_norm(&dp),
            rotation_residual: rotation.map(|r| mask.rotation_norm(&r)),
            position_error: dp.norm(),
            orientation_error: rotation.map(|r| r.norm()),
        }
    }
}

/// Where a URDF arm came from, for the manifest and the panels: the file, the robot's name, the
/// base and tip links and the movable joints' names base to tip (the order of the joint values).
#[derive(Clone, Debug, PartialEq)]
pub struct ArmLabels {
    pub file: String,
    pub robot: String,
    pub base: String,
    pub tip: String,
    pub joint_names: Vec<String>,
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
    /// The Jacobian of Newton, transpose and DLS (CCD and FABRIK use none): the on-manifold one
    /// by default, or the exact, the lecture's or the numerical one of the angle-axis parameters.
    pub jacobian: JacobianKind,
}

impl IkSetup {
    /// Refuses a setup without solvers or with a length beyond [`MAX_LENGTH`] (bones, base,
    /// target coordinates, path radius).
    pub(super) fn check(&self) -> Result<()> {
        if self.solvers.is_empty() {
            return Err(Error::input("ik: give at least one solver"));
        }
        let goal_lengths: Vec<f64> = match &self.goal {
            Goal::Point(q) => q.iter().copied().collect(),
            Goal::Pose(p) => p.target.position.iter().copied().collect(),
            Goal::Circle(c) => c.center.iter().copied().chain([c.radius]).collect(),
        };
        let start = &self.start;
        let largest = (start.bone_lengths.iter().chain(start.base_translation.iter()))
            .chain(&goal_lengths)
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest > MAX_LENGTH {
            return Err(Error::input(format!(
                "ik: a length of {largest:e} m is beyond {MAX_LENGTH:e} m; give the bones, base and target \
                 in a unit that keeps them below it (kilometres, say)"
            )));
        }
        Ok(())
    }
}
