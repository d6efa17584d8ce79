//! What an animation is: validated parameters -> a sequence of frame states and a manifest of
//! every number drawn. No drawing and no IO here: [`crate::draw`] turns a frame state into a
//! DrawList, [`crate::output`] writes the manifest this module serialises.
//!
//! | file | animation |
//! |------|-----------|
//! | [`gimbal`] | Euler angles interpolated as typed: gimbal rings, the Euler-rate map's singular values, ghosts of the lost degree of freedom, the (0, 2 pi) topology |
//! | [`interp`] | interpolation comparison between two rotations; also the winding animation |
//! | [`mean`] | rotation averaging: noisy samples, every mean, Karcher and median iterations, noise sweep |
//! | [`metrics`] | the distances between two rotations, ball slices and an angle sweep per metric |
//! | [`se3`] | a rigid motion along the lecture's twist path and along the SE(3) screw |
//! | [`se3_compose`] | the lecture's twists composed in both orders, e^xi1 e^xi2 p and e^xi2 e^xi1 p |
//! | [`jacobian`] | the FK Jacobian three ways (lecture, exact, numeric) as one joint's angle-axis vector grows |
//! | [`null_space`] | a self-motion: the joints move in the Jacobian's null space, the tip stays |
//! | [`ik`] | inverse-kinematics descents (every solver, iteration by iteration) and target tracking |

pub mod gimbal;
pub mod ik;
pub mod interp;
pub mod jacobian;
pub mod mean;
pub mod metrics;
pub mod null_space;
pub mod se3;
pub mod se3_compose;

use nalgebra::{Matrix3, Rotation3};

/// A rotation matrix as the manifest stores it: row-major nested arrays, `m[row][col]`.
pub fn row_major(r: &Rotation3<f64>) -> [[f64; 3]; 3] {
    matrix_row_major(r.matrix())
}

/// Any 3x3 matrix as row-major nested arrays, `m[row][col]`.
pub fn matrix_row_major(m: &Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// The curve parameter of frame `index` out of `count`: evenly spaced from 0 to 1, both ends
/// included (a single frame shows l = 0).
pub fn frame_lambda(index: usize, count: usize) -> f64 {
    if count <= 1 {
        0.0
    } else {
        index as f64 / (count - 1) as f64
    }
}
