//! What a solve aims at and how far it is from it: the [`Target`] (a position q and optionally an
//! orientation R_t) and the residual the least-squares solvers drive to zero,
//!
//! ```text
//! e(x) = p_n(x) - q                              (position target: 3 rows)
//! e(x) = [p_n(x) - q; w log(R_t^T R_e(x))]       (with an orientation target: 6 rows)
//! ```
//!
//! with p_n and R_e the end effector's position and orientation and w the orientation weight
//! (metres per radian, [`SolverOptions::orientation_weight`](super::SolverOptions)).

use nalgebra::{DVector, Rotation3, Vector3};

use crate::chain::fk::Pose;
use crate::so3::maps::log;

/// What the end effector should reach: a position q and, optionally, an orientation R_t.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// q, world coordinates (metres).
    pub position: Vector3<f64>,
    /// R_t: if given, the end effector's orientation R_e should equal it too; the residual gets the
    /// rows w log(R_t^T R_e) (beyond the lecture, which targets positions only).
    pub orientation: Option<Rotation3<f64>>,
}

impl Target {
    /// A position-only target.
    pub fn position(q: Vector3<f64>) -> Self {
        Target {
            position: q,
            orientation: None,
        }
    }

    /// A position and orientation target.
    pub fn pose(q: Vector3<f64>, orientation: Rotation3<f64>) -> Self {
        Target {
            position: q,
            orientation: Some(orientation),
        }
    }
}

/// The residual e(x) at a pose: the vector the least-squares solvers drive to zero, and its parts.
#[derive(Clone, Debug)]
pub(crate) struct Residual {
    /// e = [p_n - q; w log(R_t^T R_e)] (3 or 6 rows).
    pub vector: DVector<f64>,
    /// ||p_n - q||.
    pub position: f64,
    /// log(R_t^T R_e) with an orientation target.
    pub rotation: Option<Vector3<f64>>,
}

impl Residual {
    pub(crate) fn of(target: &Target, pose: &Pose, orientation_weight: f64) -> Residual {
        let dp = pose.end_effector() - target.position;
        match &target.orientation {
            None => Residual {
                vector: DVector::from_column_slice(dp.as_slice()),
                position: dp.norm(),
                rotation: None,
            },
            Some(goal) => {
                let dr = log(&(goal.transpose() * pose.end_orientation()));
                let mut vector = DVector::zeros(6);
                vector.fixed_rows_mut::<3>(0).copy_from(&dp);
                vector
                    .fixed_rows_mut::<3>(3)
                    .copy_from(&(dr * orientation_weight));
                Residual {
                    vector,
                    position: dp.norm(),
                    rotation: Some(dr),
                }
            }
        }
    }

    /// ||e||, the quantity the line searches and damping decisions compare.
    pub(crate) fn norm(&self) -> f64 {
        self.vector.norm()
    }
}
