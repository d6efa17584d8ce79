//! Rotations: SO(3), its Lie algebra so(3), and what the lecture does with them.
//! Pure mathematics on nalgebra: no GPU, no IO.
//!
//! | file | content |
//! |------|---------|
//! | [`maps`] | hat, vee, exp (Rodrigues), log (accurate at 0 and pi), the rotation angle, left/right Jacobians and the exact derivative of exp |
//! | [`euler`] | Euler angles R = Rx(alpha) Ry(beta) Rz(gamma) both ways, gimbal lock detection |
//! | [`direction`] | the direction and length of a vector without overflow: huge or tiny quaternions and axes |
//! | [`quat`] | unit quaternions (w, x, y, z), the double cover and its sign rules, slerp, nlerp |
//! | [`project`] | projection of a 3x3 matrix onto SO(3) by SVD, with degeneracy reports |
//! | [`geodesic`] | a geodesic as a set of rotations, the point of it nearest to a rotation (closed form on S^3) |
//! | [`interp`] | interpolation R(l) by SLERP, quaternion slerp, Euler, angle-axis, matrix, nlerp, winding, long way |
//! | [`metrics`] | the lecture's distances d_R, d_H, d_F, quaternion (literal and sign-invariant); ball slices and angle sweeps of them |
//! | [`average`] | Euler, angle-axis, matrix, quaternion, Markley, Karcher means; geodesic median |
//! | [`sampling`] | seeded noisy estimates of a rotation: tangent-space Gaussian noise, uniform outliers |
//!
//! Sign conventions at the double-cover ties: a half turn's axis (from [`log`]) and a
//! quaternion with w = 0 (from [`quat::to_quaternion`]) both have their largest-magnitude
//! component positive.

pub mod average;
pub mod direction;
pub mod euler;
pub mod geodesic;
pub mod interp;
pub mod maps;
pub mod metrics;
pub mod project;
pub mod quat;
pub mod sampling;
pub use euler::{from_euler_xyz, gimbal_lock_proximity, to_euler_xyz};
pub use geodesic::{ClosestPoint, Geodesic};
pub use interp::{Interpolation, Jump, MatrixBlend, Method};
pub use maps::{angle, checked_exp, exp, hat, left_jacobian, log, right_jacobian, vee};
pub use project::{Projection, orthogonality_error, project_to_so3};
pub use quat::{from_quaternion_wxyz, to_quaternion};
