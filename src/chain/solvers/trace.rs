//! What a solve reports: an [`Iteration`] per recorded step (configuration, pose, residuals,
//! step length, smallest singular value of J, damping, kick and restart flags), how the solve ended
//! ([`Outcome`]: converged when the masked ||p_n - q|| <= tolerance and, with an orientation
//! target, the masked |log(R_t^T R_e)| <= rotation tolerance; unreachable; stalled, at a joint
//! limit or not; or stopped at the iteration cap) and the [`Solution`] that holds both with the
//! final configuration.

use std::fmt;

use nalgebra::Vector3;

use crate::chain::fk::Pose;
use crate::chain::model::Configuration;

use super::SolverKind;
#[cfg(doc)]
use super::SolverOptions;
#[cfg(doc)]
use crate::chain::model::Chain;

/// One recorded iteration: the state after a step (iteration 0: the start).
#[derive(Clone, Debug, PartialEq)]
pub struct Iteration {
    /// 0 for the start, k for the state after step k.
    pub index: usize,
    /// The configuration; `configuration.joint_rotations` are the joints' angle-axis rotations.
    pub configuration: Configuration,
    /// Forward kinematics of it: world positions of joint 0 (the base) .. the end effector, and
    /// every joint's world frame.
    pub pose: Pose,
    /// ||p_n - q|| over the masked components (metres).
    pub position_residual: f64,
    /// |log(R_t^T R_e)| over the masked components (radians), with an orientation target.
    pub rotation_residual: Option<f64>,
    /// The norm of the step that led here, as a tangent vector ([`Chain::tangent_difference`]).
    pub step_length: f64,
    /// The smallest singular value of the Jacobian the step was computed from (Jacobian solvers).
    pub smallest_singular_value: Option<f64>,
    /// The damping lambda the step used (damped least squares).
    pub damping: Option<f64>,
    /// Whether this step was a kick off a stationary point rather than a solver step.
    pub kicked: bool,
    /// Whether this step was a restart from a random configuration within the limits
    /// ([`SolverOptions::restarts`]).
    pub restarted: bool,
}

impl Iteration {
    /// World positions of joint 0 (base) .. joint n (end effector).
    pub fn joint_positions(&self) -> &[Vector3<f64>] {
        &self.pose.joint_positions
    }

    /// The angle-axis rotation omega_i of every joint relative to its parent frame.
    pub fn joint_rotations(&self) -> &[Vector3<f64>] {
        &self.configuration.joint_rotations
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// The residuals are within tolerance.
    Converged,
    /// The target is provably out of reach (the lecture's ball-joint chains, whose reachable set
    /// is the shell r_min <= |p_n - p_0| <= r_max): the chain ends as close as any configuration
    /// can, `closest_distance` = ||p_n - q|| there.
    Unreachable {
        /// The distance from the end effector to the target at the end (metres).
        closest_distance: f64,
    },
    /// No step lowers the error any more (a stationary point: a local minimum, or the best a
    /// geometric solver's sweep can do) and the kicks and restarts did not help, with no joint held
    /// at a limit. The target may be out of reach, but that is not proven.
    Stalled {
        /// The masked position error at the end (metres).
        closest_distance: f64,
    },
    /// No step lowers the error because joints sit at their limits and the error pulls them
    /// further out ([`Solution::joints_at_limits`] names them); kicks and restarts did not help.
    StalledAtLimit {
        /// The masked position error at the end (metres).
        closest_distance: f64,
    },
    /// [`SolverOptions::max_iterations`] steps were taken without converging.
    IterationCap,
}

impl Outcome {
    /// The manifest's word: converged, unreachable, stalled, stalled-at-limit or iteration-cap.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Converged => "converged",
            Outcome::Unreachable { .. } => "unreachable",
            Outcome::Stalled { .. } => "stalled",
            Outcome::StalledAtLimit { .. } => "stalled-at-limit",
            Outcome::IterationCap => "iteration-cap",
        }
    }

    /// The closest distance of an unreachable or stalled end.
    pub fn closest_distance(&self) -> Option<f64> {
        match *self {
            Outcome::Unreachable { closest_distance }
            | Outcome::Stalled { closest_distance }
            | Outcome::StalledAtLimit { closest_distance } => Some(closest_distance),
            Outcome::Converged | Outcome::IterationCap => None,
        }
    }
}

/// The result of a solve: how it ended, the numbers, the final configuration and the trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Which solver ran.
    pub solver: SolverKind,
    /// How it ended.
    pub outcome: Outcome,
    /// The number of steps taken (kicks included).
    pub iterations: usize,
    /// ||p_n - q|| at the end (metres).
    pub position_residual: f64,
    /// |log(R_t^T R_e)| at the end (radians), with an orientation target.
    pub rotation_residual: Option<f64>,
    /// The final configuration.
    pub configuration: Configuration,
    /// Its pose.
    pub pose: Pose,
    /// Iteration 0 (the start) .. the last; every step if [`SolverOptions::record_trace`].
    pub trace: Vec<Iteration>,
    /// The joints (indices into the chain) at a finite end of their limits at the end.
    pub joints_at_limits: Vec<usize>,
    /// How many times the solve restarted from random joint values ([`SolverOptions::restarts`]).
    pub restarts: usize,
}

impl Solution {
    /// Whether the outcome is [`Outcome::Converged`].
    pub fn converged(&self) -> bool {
        self.outcome == Outcome::Converged
    }
}

impl fmt::Display for Solution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.outcome {
            Outcome::Converged => write!(f, "{}: converged at iteration {}", self.solver, self.iterations)?,
            Outcome::Unreachable { closest_distance } => write!(
                f,
                "{}: target unreachable, closest distance {closest_distance:.6} m after {} iterations",
                self.solver, self.iterations
            )?,
            Outcome::Stalled { closest_distance } => write!(
                f,
                "{}: stalled {closest_distance:.6} m from the target after {} iterations (no step lowers the error)",
                self.solver, self.iterations
            )?,
            Outcome::StalledAtLimit { closest_distance } => write!(
                f,
                "{}: stalled at a limit (joints {:?}) {closest_distance:.6} m from the target after {} iterations",
                self.solver, self.joints_at_limits, self.iterations
            )?,
            Outcome::IterationCap => write!(
                f,
                "{}: stopped at the iteration cap {} without converging",
                self.solver, self.iterations
            )?,
        }
        write!(f, " (position residual {:.3e} m", self.position_residual)?;
        if let Some(r) = self.rotation_residual {
            write!(f, ", rotation residual {r:.3e} rad")?;
        }
        write!(f, ")")
    }
}
