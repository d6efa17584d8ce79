//! The FK Jacobian of a chain, three ways, as one joint's angle-axis vector grows.
//!
//! Joint K's angle-axis vector runs along a unit axis a, omega_K(s) = s theta_max a with s from 0
//! to 1 and theta_max = [`MAX_ANGLE_FRACTION`] pi (the principal log ends at pi); every other
//! parameter stays at the start configuration. At each step the 3 x n Jacobian of the end
//! effector p_n is computed ([`crate::chain::jacobian`]):
//!
//! ```text
//! lecture:  dp_n / d omega_i = -hat(d_i) A_i                 (d e^w / d theta = (d w^) e^w)
//! exact:    dp_n / d omega_i = -hat(d_i) A_i J_l(omega_i)     (the SO(3) left Jacobian)
//! numeric:  (p_n(x + h e_k) - p_n(x - h e_k)) / 2h            (central differences, h = 1e-6)
//! ```
//!
//! with d_i = p_n - p_i and A_i the parent frame of joint i. J_l(w) w = w, so the lecture's columns
//! agree with the exact ones along omega_i (J_lecture w = J_exact w) and at omega_i = 0; elsewhere
//! they differ by -hat(d_i) A_i (J_l - I), of size O(|omega_i|). The lecture's relative error is
//! ||J_lecture - J_exact||_F / ||J_exact||_F, of the whole Jacobian and of joint K's three columns.
//! The singular values sigma_1 >= sigma_2 >= sigma_3 of each Jacobian give the manipulability
//! ellipsoid {J u : |u| <= 1} (semi-axes sigma_i along the left singular vectors).

use super::frame_lambda;
use crate::chain::fk::pose_of;
use crate::chain::{Chain, Configuration, JacobianKind, JointKind, Pose};
use crate::{Error, Result};
use nalgebra::{DMatrix, Matrix3, Unit, Vector3};
use serde::Serialize;

/// |omega_K| ends at this fraction of pi: towards pi, where the principal log of the joint's
/// rotation is about to jump.
pub const MAX_ANGLE_FRACTION: f64 = 0.95;

/// Samples of |omega_K| for the error plot.
pub const DENSE_SAMPLES: usize = 120;

/// The three Jacobians compared, in the order the panels show them.
pub const KINDS: [JacobianKind; 3] = [
    JacobianKind::Lecture,
    JacobianKind::Exact,
    JacobianKind::CentralDifference,
];

/// What the animation varies: joint `joint`'s angle-axis vector along `axis`.
#[derive(Clone, Debug, PartialEq)]
pub struct JacobianParams {
    pub chain: Chain,
    /// Every parameter but joint K's rotation.
    pub start: Configuration,
    /// K, a ball joint of the chain (0 is at the base).
    pub joint: usize,
    pub axis: Unit<Vector3<f64>>,
}

/// The three Jacobians, the pose and the derived numbers at one |omega_K|.
#[derive(Clone, Debug)]
pub struct JacobianSample {
    /// |omega_K|, radians.
    pub angle: f64,
    pub config: Configuration,
    pub pose: Pose,
    /// Lecture, exact, numeric (as [`KINDS`]), 3 x n each.
    pub jacobians: [DMatrix<f64>; 3],
    /// sigma_1 >= sigma_2 >= sigma_3 of each Jacobian, and its left singular vectors (columns).
    pub singular: [([f64; 3], Matrix3<f64>); 3],
    /// ||J_lecture - J_exact||_F / ||J_exact||_F (0 where the exact Jacobian is zero).
    pub lecture_error: f64,
    /// The same restricted to joint K's three columns.
    pub lecture_error_joint: f64,
    /// |(J_lecture - J_exact) a| / |J_exact a| on joint K's columns: the lecture's error along
    /// omega_K, zero up to round-off.
    pub lecture_error_along: f64,
    /// max |J_numeric - J_exact|, metres per radian.
    pub numeric_error: f64,
}

impl JacobianSample {
    /// The Jacobian of `kind` (one of [`KINDS`]).
    pub fn jacobian(&self, kind: JacobianKind) -> &DMatrix<f64> {
        &self.jacobians[kind_index(kind)]
    }
}

/// Where `kind` is in [`KINDS`] (the exact one for any other).
pub fn kind_index(kind: JacobianKind) -> usize {
    KINDS.iter().position(|k| *k == kind).unwrap_or(1)
}

/// The Jacobian sweep of one joint.
#[derive(Clone, Debug)]
pub struct JacobianScene {
    pub params: JacobianParams,
    pub frame_count: usize,
    /// The first column of joint K's block in the Jacobian.
    pub joint_column: usize,
    /// |omega_K| at the last frame, radians.
    pub max_angle: f64,
    /// The plot's samples, increasing |omega_K|, both ends included.
    pub dense: Vec<JacobianSample>,
}

/// ||m||_F / ||reference||_F, 0 where both are zero.
fn relative(m: f64, reference: f64) -> f64 {
    if reference > 0.0 { m / reference } else { 0.0 }
}

impl JacobianScene {
    /// The sweep of `params` in `frame_count` frames (at least 1). Errors ([`Error::Input`]) when
    /// joint K is not a ball joint of the chain or the start does not fit it.
    pub fn new(params: JacobianParams, frame_count: usize) -> Result<Self> {
        let chain = &params.chain;
        chain.check_configuration(&params.start)?;
        match chain.joints().get(params.joint) {
            Some(JointKind::Ball) => {}
            Some(other) => {
                return Err(Error::input(format!(
                    "--joint {}: that joint is a {} joint; the animation grows a ball joint's angle-axis \
                     vector: give a ball joint's index, e.g. --joint {}",
                    params.joint,
                    other.name(),
                    first_ball(chain).map_or("0".into(), |k| k.to_string())
                )));
            }
            None => {
                return Err(Error::input(format!(
                    "--joint {}: the chain has joints 0 to {}; for example --joint 0",
                    params.joint,
                    chain.bone_count().saturating_sub(1)
                )));
            }
        }
        let joint_column = chain.joints()[..params.joint]
            .iter()
            .map(JointKind::degrees_of_freedom)
            .sum();
        let mut scene = JacobianScene {
            params,
            frame_count: frame_count.max(1),
            joint_column,
            max_angle: MAX_ANGLE_FRACTION * std::f64::consts::PI,
            dense: Vec::new(),
        };
        scene.dense = (0..=DENSE_SAMPLES)
            .map(|k| scene.sample(k as f64 / DENSE_SAMPLES as f64 * scene.max_angle))
            .collect();
        Ok(scene)
    }

    /// Everything at |omega_K| = `angle`.
    pub fn sample(&self, angle: f64) -> JacobianSample {
        let p = &self.params;
        let mut config = p.start.clone();
        config.joint_rotations[p.joint] = p.axis.into_inner() * angle;
        // The start was checked in `new`, and |omega_K| <= pi keeps the configuration valid.
        let pose = pose_of(&p.chain, &config);
        let jac = |kind| p.chain.jacobian_unchecked(&config, &pose, kind, false);
        let jacobians = [jac(KINDS[0]), jac(KINDS[1]), jac(KINDS[2])];
        let singular = [
            singular(&jacobians[0]),
            singular(&jacobians[1]),
            singular(&jacobians[2]),
        ];
        let (lecture, exact, numeric) = (&jacobians[0], &jacobians[1], &jacobians[2]);
        let k = self.joint_column;
        let block = |m: &DMatrix<f64>| m.columns(k, 3).into_owned();
        let along = |m: &DMatrix<f64>| block(m) * p.axis.into_inner();
        let diff = lecture - exact;
        JacobianSample {
            angle,
            lecture_error: relative(diff.norm(), exact.norm()),
            lecture_error_joint: relative(block(&diff).norm(), block(exact).norm()),
            lecture_error_along: relative((along(lecture) - along(exact)).norm(), along(exact).norm()),
            numeric_error: (numeric - exact).abs().max(),
            config,
            pose,
            jacobians,
            singular,
        }
    }

    /// The state of frame `index`.
    pub fn frame(&self, index: usize) -> JacobianSample {
        self.sample(frame_lambda(index, self.frame_count) * self.max_angle)
    }

    /// The name of every column of the Jacobian, in order: `joint i ωx` (ωy, ωz) for a ball
    /// joint, `joint i θ` for a hinge, `joint i d` for a slider, then `bone b length` and
    /// `base x` (y, z) where the chain has them.
    pub fn column_names(&self) -> Vec<String> {
        let chain = &self.params.chain;
        let mut names = Vec::new();
        for (i, kind) in chain.joints().iter().enumerate() {
            match kind {
                JointKind::Ball => names.extend(["ωx", "ωy", "ωz"].map(|c| format!("joint {i} {c}"))),
                JointKind::Hinge { .. } => names.push(format!("joint {i} θ")),
                JointKind::Prismatic { .. } => names.push(format!("joint {i} d")),
                JointKind::Fixed => {}
            }
        }
        if chain.extensible_bones() {
            names.extend((0..chain.bone_count()).map(|b| format!("bone {b} length")));
        }
        if chain.movable_base() {
            names.extend(["x", "y", "z"].map(|c| format!("base {c}")));
        }
        names
    }

    /// Which joint (or bone) each column belongs to, for the colours: the joint index for joint
    /// and bone-length columns, `None` for the base.
    pub fn column_owners(&self) -> Vec<Option<usize>> {
        let chain = &self.params.chain;
        let mut owners = Vec::new();
        for (i, kind) in chain.joints().iter().enumerate() {
            owners.extend(std::iter::repeat_n(Some(i), kind.degrees_of_freedom()));
        }
        if chain.extensible_bones() {
            owners.extend((0..chain.bone_count()).map(Some));
        }
        if chain.movable_base() {
            owners.extend([None; 3]);
        }
        owners
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> JacobianManifest {
        let frames = (0..self.frame_count)
            .map(|i| {
                let s = self.frame(i);
                let rows = |m: &DMatrix<f64>| -> Vec<Vec<f64>> {
                    (0..m.nrows())
                        .map(|r| m.row(r).iter().copied().collect())
                        .collect()
                };
                let sv = |k: usize| s.singular[k].0;
                JacobianFrameEntry {
                    index: i,
                    angle: s.angle,
                    joint_rotations: s.config.joint_rotations.iter().map(|w| (*w).into()).collect(),
                    bones: s.config.bone_lengths.clone(),
                    joint_positions: s.pose.joint_positions.iter().map(|p| (*p).into()).collect(),
                    end_effector: s.pose.end_effector().into(),
                    jacobian: KindEntry {
                        exact: rows(&s.jacobians[1]),
                        lecture: rows(&s.jacobians[0]),
                        numeric: rows(&s.jacobians[2]),
                    },
                    lecture_relative_error: s.lecture_error,
                    lecture_relative_error_joint: s.lecture_error_joint,
                    lecture_relative_error_along_omega: s.lecture_error_along,
                    numeric_largest_difference: s.numeric_error,
                    singular_values: KindEntry {
                        exact: sv(1),
                        lecture: sv(0),
                        numeric: sv(2),
                    },
                }
            })
            .collect();
        JacobianManifest {
            mode: "jacobian",
            width: size.0,
            height: size.1,
            convention: "each Jacobian is 3 x n, row-major (rows x, y, z of the end effector), columns \
                         as `columns`; joint_rotations are angle-axis vectors in radians; \
                         lecture_relative_error = ||J_lecture - J_exact||_F / ||J_exact||_F",
            joint: self.params.joint,
            axis: self.params.axis.into_inner().into(),
            max_angle: self.max_angle,
            columns: self.column_names(),
            numeric_step: crate::chain::jacobian::CENTRAL_DIFFERENCE_STEP,
            frames,
        }
    }
}

/// The first ball joint of `chain`.
pub fn first_ball(chain: &Chain) -> Option<usize> {
    chain.joints().iter().position(|j| *j == JointKind::Ball)
}

/// The three largest singular values of a 3 x n matrix, largest first (zeros where n < 3), and
/// the matching left singular vectors as columns (completed to a right-handed basis).
pub fn singular(m: &DMatrix<f64>) -> ([f64; 3], Matrix3<f64>) {
    // J J^T = U S^2 U^T: its symmetric eigen-decomposition gives U and sigma for any n.
    let gram: Matrix3<f64> = Matrix3::from_iterator((m * m.transpose()).iter().copied());
    let eig = gram.symmetric_eigen();
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eig.eigenvalues[b].total_cmp(&eig.eigenvalues[a]));
    let sigma = order.map(|i| eig.eigenvalues[i].max(0.0).sqrt());
    let mut u = Matrix3::from_columns(&order.map(|i| eig.eigenvectors.column(i).into_owned()));
    if u.determinant() < 0.0 {
        u.set_column(2, &(-u.column(2)));
    }
    (sigma, u)
}

/// manifest.json of `jacobian`.
#[derive(Serialize)]
pub struct JacobianManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub convention: &'static str,
    /// K, the joint whose angle-axis vector grows.
    pub joint: usize,
    /// The unit axis a of omega_K = |omega_K| a.
    pub axis: [f64; 3],
    /// |omega_K| at the last frame, radians.
    pub max_angle: f64,
    /// The Jacobians' columns, in order.
    pub columns: Vec<String>,
    /// h of the numeric Jacobian's central differences.
    pub numeric_step: f64,
    pub frames: Vec<JacobianFrameEntry>,
}

/// One value per Jacobian.
#[derive(Serialize)]
pub struct KindEntry<T> {
    pub exact: T,
    pub lecture: T,
    pub numeric: T,
}

/// One frame: the configuration, the three Jacobians and their numbers.
#[derive(Serialize)]
pub struct JacobianFrameEntry {
    pub index: usize,
    /// |omega_K|, radians.
    pub angle: f64,
    pub joint_rotations: Vec<[f64; 3]>,
    pub bones: Vec<f64>,
    pub joint_positions: Vec<[f64; 3]>,
    pub end_effector: [f64; 3],
    pub jacobian: KindEntry<Vec<Vec<f64>>>,
    pub lecture_relative_error: f64,
    /// Joint K's three columns only.
    pub lecture_relative_error_joint: f64,
    /// Joint K's columns times the axis a (zero up to round-off: the lecture is exact along omega).
    pub lecture_relative_error_along_omega: f64,
    /// max |J_numeric - J_exact|.
    pub numeric_largest_difference: f64,
    /// sigma_1 >= sigma_2 >= sigma_3.
    pub singular_values: KindEntry<[f64; 3]>,
}
