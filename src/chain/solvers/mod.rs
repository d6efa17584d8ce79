//! Inverse kinematics: find a configuration whose end effector reaches a target, as the lecture's
//! non-linear least squares problem
//!
//! ```text
//! argmin_x || e(x) ||,   e(x) = p_n(x) - q      (+ w log(R_t^T R_e(x)) with an orientation target,
//!                                               the rows a mask selects)
//! ```
//!
//! Every solver steps an explicit [`SolverState`] one iteration at a time and records an
//! [`Iteration`] per step (configuration, joint positions, residuals, step length, smallest singular
//! value of J, damping), so that an animation can draw the descent frame by frame.
//!
//! | solver | step |
//! |--------|------|
//! | [`SolverKind::Newton`] | Gauss-Newton, dx = -J^+ e with the SVD pseudo-inverse (singular values below a cutoff dropped), halved until \|\|e\|\| decreases |
//! | [`SolverKind::Transpose`] | dx = -beta J^T e, beta fixed or the optimal beta = <e, J J^T e> / \|\|J J^T e\|\|^2 |
//! | [`SolverKind::Dls`] | damped least squares / Levenberg-Marquardt, dx = -J^T (J J^T + lambda^2 I)^-1 e, lambda adapted |
//! | [`SolverKind::Ccd`] | cyclic coordinate descent: each joint in turn, tip to base, turns the tip toward the target |
//! | [`SolverKind::Fabrik`] | forward and backward reaching on joint positions, mapped back to joint rotations |
//!
//! Where no step makes progress (a stationary point of ||e||) while the target is still missed, the
//! state decides: if the target is provably out of reach the outcome is [`Outcome::Unreachable`];
//! otherwise a few deterministic kicks (a bend of [`KICK_ANGLE`] per joint, which lifts the chain
//! off a singular configuration such as the straight rest pose with the target on its axis) and
//! the restarts asked for are tried, and then the outcome is [`Outcome::Stalled`] or, when joints
//! are held at their limits, [`Outcome::StalledAtLimit`], with the closest distance found. Joint
//! limits hold in every configuration of every trace.
//!
//! | file | content |
//! |------|---------|
//! | [`SolverKind`] (kind.rs) | the solvers by name |
//! | [`Target`] (target.rs) | what to reach, and the residual e(x) |
//! | [`SolverOptions`] (options.rs) | tolerances, the iteration cap, the start, each solver's step parameters |
//! | [`SolverState`], [`solve`] (state.rs) | step control: accept a step, kick off a stationary point, decide the end, record the trace |
//! | least_squares.rs | the Newton, transpose and DLS steps, joints held at their limits |
//! | serial.rs | the fast path of [`solve`] for serial arms of hinge, prismatic and fixed joints without a trace: the same algorithm on the stack |
//! | ball.rs | the fast path of [`solve`] for chains of ball joints (the lecture's) without a trace and with an analytic Jacobian: the same algorithm on the stack |
//! | fast.rs | what both fast paths share: the general algorithm step for step over their points (steps, line search, kicks, restarts, ends) |
//! | linear.rs | their linear solves: Cholesky of the small Gram matrix, or the SVD near a singularity |
//! | geometric.rs | the CCD and FABRIK steps |
//! | [`Iteration`], [`Outcome`], [`Solution`] (trace.rs) | what a solve reports |

mod ball;
mod fast;
mod geometric;
mod kind;
mod least_squares;
mod linear;
mod options;
mod serial;
mod state;
mod target;
mod trace;

pub use ball::MAX_BALL_JOINTS;
pub use kind::SolverKind;
pub use options::{SolverOptions, TransposeStep};
pub use serial::MAX_FAST_JOINTS;
pub use state::{KICK_ANGLE, LIMIT_REPORT_TOLERANCE, MAX_KICKS, SolverState, solve};
pub use target::{COMPONENT_NAMES, ComponentMask, Target};
pub use trace::{Iteration, Outcome, Solution};

use state::{Candidate, Proposal};
