//! Kinematic chains, forward kinematics, Jacobians and IK solvers with traces.
//!
//! The lecture's model: a chain is an ordered set of rigid transformations given by twists
//! xi_0 = (omega_0, T_0), xi_i = (omega_i, (l_i, 0, 0)), xi_n = (0, (l_n, 0, 0)), bones along the local
//! x axis, and the end effector at e^(hat xi_0) ... e^(hat xi_n) (0, 0, 0, 1)^T. Real arms (URDF) are the
//! same product with each joint mounted by a fixed rotation, its bone along any direction, and
//! hinge, prismatic or fixed joints with limits ([`model`]).
//!
//! | file | content |
//! |------|---------|
//! | [`model`] | [`Chain`] (joint kinds, mounts, bone directions, limits, which parameters are free), [`Configuration`] |
//! | [`parameters`] | parameter vectors, steps that respect the limits, tangent differences |
//! | [`fk`] | forward kinematics ([`Pose`]: every joint's world frame) and geodesic interpolation between configurations |
//! | [`jacobian`] | the Jacobian of the end effector: the lecture's, the exact one, central differences, on the manifold |
//! | [`solvers`] | Newton, Jacobian transpose, damped least squares, CCD, FABRIK, with a trace of every iteration |
//! | [`file`](mod@file) | chains from TOML files ([`file::parse_chain_toml`], [`file::read_chain_file`]) |
//! | [`urdf`] | serial arms from URDF files ([`urdf::read_urdf_file`]): revolute, continuous, prismatic, fixed joints |

pub mod file;
pub mod fk;
pub mod jacobian;
pub mod model;
pub mod parameters;
pub mod solvers;
pub mod urdf;

pub use fk::Pose;
pub use jacobian::JacobianKind;
pub use model::{Chain, Configuration, FULL_TURN_GAP, JointKind, JointLimits, Parameterisation, Segment};
pub use solvers::{
    ComponentMask, Iteration, Outcome, Solution, SolverKind, SolverOptions, SolverState, Target,
    TransposeStep, solve,
};
