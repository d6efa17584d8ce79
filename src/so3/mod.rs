//! Rotations: SO(3), its Lie algebra so(3), and what the lecture does with them.
//! Pure mathematics on nalgebra: no GPU, no IO.
//!
//! | file | content |
//! |------|---------|
//! | [`maps`] | hat, vee, exp (Rodrigues), log, the rotation angle, left/right Jacobians |

pub mod maps;

pub use maps::{angle, exp, hat, log, vee};
