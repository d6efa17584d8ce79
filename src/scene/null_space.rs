//! A self-motion: the joints move along the null space of the FK Jacobian while the end effector
//! stays where it is (`jacobian --null-space`).
//!
//! With x the chain's parameters (angle-axis vectors, then lengths and base where free), J the
//! exact 3 x n Jacobian of the end effector p(x) ([`crate::chain::jacobian`]) and p_0 = p(x_0),
//! every step moves x along the projection of a wanted motion v (joint K turning about the axis
//! a: v = a in joint K's three parameters, 0 elsewhere) onto the null space of J, and then
//! corrects back onto the point:
//!
//! ```text
//! predict:  x' = x + eta (I - J+ J) v / |(I - J+ J) v|        (J+ the pseudo-inverse of J(x))
//! correct:  x <- x' - J+(x) (p(x) - p_0), until |p(x) - p_0| < 1e-13 L (at most [`CORRECTIONS`] times)
//! ```
//!
//! (L the chain's length).
//!
//! The predicted step moves the tip only at second order (J (I - J+ J) = 0): its drift
//! |p(x') - p_0| is O(eta^2); the corrections are Gauss-Newton steps back to p_0, which bring
//! the residual |p(x) - p_0| down to round-off. Each frame is [`SUBSTEPS`] such steps; the
//! manifest records per frame the largest drift of its predictions and the residual it ends with.
//! A rotation vector that grows past pi is replaced by log(exp(w)), the same rotation.

use super::jacobian::{JacobianParams, singular};
use crate::chain::fk::pose_of;
use crate::chain::{Configuration, JacobianKind, Pose};
use crate::so3::{exp, log};
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector, Vector3};
use serde::Serialize;

/// Steps per frame.
pub const SUBSTEPS: usize = 8;

/// The most Gauss-Newton corrections after a predicted step.
pub const CORRECTIONS: usize = 6;

/// The corrections stop once |p - p_0| is below this many metres per metre of chain.
pub const CORRECTION_TOLERANCE: f64 = 1e-13;

/// The length |dx| of the whole self-motion in parameter space (radians for ball joints): the
/// wanted joint turns by about this much where nothing else has to give way.
pub const PATH_LENGTH: f64 = 2.0;

/// Singular values below this fraction of the largest count as zero in J+.
pub const RANK_TOLERANCE: f64 = 1e-9;

/// One frame of the self-motion.
#[derive(Clone, Debug)]
pub struct NullSpaceFrame {
    /// |dx| travelled so far.
    pub path_length: f64,
    pub config: Configuration,
    pub pose: Pose,
    /// The largest |p(x') - p_0| of this frame's predicted steps, before their corrections (0 on
    /// the first frame).
    pub drift: f64,
    /// |p(x) - p_0| at the end of the frame.
    pub residual: f64,
    /// sigma_1 >= sigma_2 >= sigma_3 of J at the frame.
    pub singular_values: [f64; 3],
    /// n - rank J.
    pub null_space_dimension: usize,
    /// The unit null-space direction the last step took, in parameter space.
    pub direction: DVector<f64>,
}

/// The whole self-motion.
#[derive(Clone, Debug)]
pub struct NullSpaceScene {
    pub params: JacobianParams,
    pub frame_count: usize,
    /// p_0, the tip that stays.
    pub target: Vector3<f64>,
    pub frames: Vec<NullSpaceFrame>,
}

/// J+ of `j` (singular values below [`RANK_TOLERANCE`] sigma_1 dropped) and the rank kept.
fn pseudo_inverse(j: &DMatrix<f64>) -> (DMatrix<f64>, usize) {
    let svd = j.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let eps = (RANK_TOLERANCE * largest).max(f64::MIN_POSITIVE);
    let rank = svd.singular_values.iter().filter(|s| **s > eps).count();
    let inverse = svd
        .pseudo_inverse(eps)
        .unwrap_or_else(|_| DMatrix::zeros(j.ncols(), j.nrows()));
    (inverse, rank)
}

impl NullSpaceScene {
    /// The self-motion of `params` (joint K turning about the axis, projected) in `frame_count`
    /// frames (at least 1). Errors ([`Error::Input`]) when the start does not fit the chain, or
    /// when the wanted motion has no part in the null space (the chain cannot turn joint K
    /// without moving its tip).
    pub fn new(params: JacobianParams, frame_count: usize) -> Result<Self> {
        let frame_count = frame_count.max(1);
        let chain = &params.chain;
        chain.check_configuration(&params.start)?;
        let mut config = params.start.clone();
        let mut x = chain.parameters(&config);
        let n = x.len();
        let first_column: usize = chain.joints()[..params.joint]
            .iter()
            .map(|j| j.degrees_of_freedom())
            .sum();
        let mut wanted = DVector::zeros(n);
        wanted
            .fixed_rows_mut::<3>(first_column)
            .copy_from(&params.axis.into_inner());
        let pose = pose_of(chain, &config);
        let target = pose.end_effector();
        let tolerance = CORRECTION_TOLERANCE * params.start.bone_lengths.iter().sum::<f64>().max(1.0);
        let step = PATH_LENGTH / ((frame_count - 1).max(1) * SUBSTEPS) as f64;
        let tip_of = |c: &Configuration| pose_of(chain, c).end_effector();
        let jacobian = |c: &Configuration| {
            let p = pose_of(chain, c);
            chain.jacobian_unchecked(c, &p, JacobianKind::Exact, false)
        };
        let describe = |c: &Configuration, path_length, drift, direction: &DVector<f64>| {
            let j = jacobian(c);
            let (_, rank) = pseudo_inverse(&j);
            let pose = pose_of(chain, c);
            NullSpaceFrame {
                path_length,
                residual: (pose.end_effector() - target).norm(),
                config: c.clone(),
                pose,
                drift,
                singular_values: singular(&j).0,
                null_space_dimension: n - rank,
                direction: direction.clone(),
            }
        };
        let mut direction = DVector::zeros(n);
        let mut frames = vec![describe(&config, 0.0, 0.0, &direction)];
        let mut travelled = 0.0;
        for f in 1..frame_count {
            let mut drift: f64 = 0.0;
            for _ in 0..SUBSTEPS {
                let j = jacobian(&config);
                let (pinv, _) = pseudo_inverse(&j);
                let projected = &wanted - &pinv * (&j * &wanted);
                let size = projected.norm();
                if size.is_nan() || size <= 1e-9 * wanted.norm() {
                    return Err(Error::input(format!(
                        "--null-space: at step {f} turning joint {} about {:?} has no part in the null space \
                         of the Jacobian (the tip cannot stay while it turns); give another --axis or \
                         --joint, e.g. --joint 1 --axis 0,0.6,0.8",
                        params.joint,
                        params.axis.as_slice()
                    )));
                }
                // Keep going the same way: the projection's sign is continuous, its size is not.
                direction = projected / size;
                x += &direction * step;
                config = wrapped(chain.with_parameters_unchecked(&config, &x));
                x = chain.parameters(&config);
                drift = drift.max((tip_of(&config) - target).norm());
                for _ in 0..CORRECTIONS {
                    if (tip_of(&config) - target).norm() < tolerance {
                        break;
                    }
                    let j = jacobian(&config);
                    let (pinv, _) = pseudo_inverse(&j);
                    let error = tip_of(&config) - target;
                    x -= pinv * DVector::from_column_slice(error.as_slice());
                    config = wrapped(chain.with_parameters_unchecked(&config, &x));
                    x = chain.parameters(&config);
                }
                travelled += step;
            }
            frames.push(describe(&config, travelled, drift, &direction));
        }
        Ok(NullSpaceScene {
            params,
            frame_count,
            target,
            frames,
        })
    }

    /// The largest residual |p - p_0| over the frames.
    pub fn largest_residual(&self) -> f64 {
        self.frames.iter().map(|f| f.residual).fold(0.0, f64::max)
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> NullSpaceManifest {
        NullSpaceManifest {
            mode: "jacobian-null-space",
            width: size.0,
            height: size.1,
            convention: "x = the chain's parameters (angle-axis vectors in radians, then lengths and base \
                         where free); each step x' = x + eta (I - J+ J) v / |(I - J+ J) v| with J the exact \
                         3 x n Jacobian, then x <- x - J+ (p(x) - p0) until |p - p0| < 1e-13 L (at most 6 times); drift = the largest |p(x') - p0| \
                         of a frame's steps before their corrections, residual = |p - p0| after them",
            joint: self.params.joint,
            axis: self.params.axis.into_inner().into(),
            target: self.target.into(),
            substeps: SUBSTEPS,
            corrections: CORRECTIONS,
            path_length: PATH_LENGTH,
            largest_residual: self.largest_residual(),
            frames: self
                .frames
                .iter()
                .enumerate()
                .map(|(index, f)| NullSpaceFrameEntry {
                    index,
                    path_length: f.path_length,
                    joint_rotations: f.config.joint_rotations.iter().map(|w| (*w).into()).collect(),
                    bones: f.config.bone_lengths.clone(),
                    joint_positions: f.pose.joint_positions.iter().map(|p| (*p).into()).collect(),
                    end_effector: f.pose.end_effector().into(),
                    drift: f.drift,
                    residual: f.residual,
                    singular_values: f.singular_values,
                    null_space_dimension: f.null_space_dimension,
                    direction: f.direction.iter().copied().collect(),
                })
                .collect(),
        }
    }
}

/// `config` with every rotation vector beyond pi replaced by the same rotation's principal log.
fn wrapped(mut config: Configuration) -> Configuration {
    for w in &mut config.joint_rotations {
        if w.norm() > std::f64::consts::PI {
            *w = log(&exp(w));
        }
    }
    config
}

/// manifest.json of `jacobian --null-space`.
#[derive(Serialize)]
pub struct NullSpaceManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub convention: &'static str,
    pub joint: usize,
    pub axis: [f64; 3],
    /// p0, where the tip stays.
    pub target: [f64; 3],
    pub substeps: usize,
    pub corrections: usize,
    pub path_length: f64,
    pub largest_residual: f64,
    pub frames: Vec<NullSpaceFrameEntry>,
}

/// One frame of the self-motion.
#[derive(Serialize)]
pub struct NullSpaceFrameEntry {
    pub index: usize,
    pub path_length: f64,
    pub joint_rotations: Vec<[f64; 3]>,
    pub bones: Vec<f64>,
    pub joint_positions: Vec<[f64; 3]>,
    pub end_effector: [f64; 3],
    pub drift: f64,
    pub residual: f64,
    pub singular_values: [f64; 3],
    pub null_space_dimension: usize,
    /// The unit parameter-space direction of the frame's last step.
    pub direction: Vec<f64>,
}
