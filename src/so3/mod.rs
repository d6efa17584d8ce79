//! Rotations: SO(3), its Lie algebra so(3), and what the lecture does with them.
//! Pure mathematics on nalgebra: no GPU, no IO.
//!
//! | file | content |
//! |------|---------|
//! | [`maps`] | hat, vee, exp (Rodrigues), log, the rotation angle, left/right Jacobians |
//! | [`metrics`] | the lecture's distances d_R, d_H, d_F, quaternion (literal and sign-invariant); ball slices and angle sweeps of them |
//! | [`average`] | Euler, angle-axis, matrix, quaternion, Markley, Karcher means; geodesic median |
//! | [`sampling`] | seeded noisy estimates of a rotation: tangent-space Gaussian noise, uniform outliers |

pub mod average;
pub mod maps;
pub mod metrics;
pub mod sampling;

pub use maps::{angle, exp, hat, log, vee};
