//! The `jacobian` subcommand: its raw arguments and their validation into a [`JacobianJob`].
//!
//! ```text
//! so3anim jacobian [--bones L1,L2,...] [--start rest|ROT/ROT/...] [--chain FILE] [--joint K] [--axis X,Y,Z]
//! ```
//!
//! Joint K (0 at the base, default 1, or 0 for a one-joint chain) must be a ball joint; its
//! angle-axis vector grows from 0 towards pi along `--axis` (any non-zero vector, normalised;
//! default [`DEFAULT_AXIS`]) while every other joint keeps its `--start` rotation.

use super::OutputOptions;
use super::ik::{chain_and_start, parse_start};
use super::values::parse_numbers;
use crate::scene::jacobian::{JacobianParams, first_ball};
use crate::{Error, Result};
use clap::Args;
use nalgebra::{Unit, Vector3};
use std::path::PathBuf;

/// The axis of joint K's angle-axis vector when `--axis` is not given: perpendicular to the rest
/// chain's bones (along x), tilted between y and z, so the chain bends out of every plane.
pub const DEFAULT_AXIS: [f64; 3] = [0.0, 0.6, 0.8];

/// Arguments of `so3anim jacobian`.
#[derive(Args, Debug)]
pub struct JacobianArgs {
    /// Bone lengths in metres, base to tip, comma-separated (default 1.0,0.8,0.6; ball joints).
    #[arg(long, conflicts_with = "chain", allow_hyphen_values = true)]
    pub bones: Option<String>,
    /// The joints' rotations: `rest` (straight along +x, the default) or one ROT per joint
    /// separated by `/`, e.g. euler:0,0,30/euler:0,0,0/euler:0,40,0; joint K's is replaced by the
    /// growing vector (with --null-space, the self-motion starts from all of them).
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// A chain TOML file (as `ik --chain`): hinge, prismatic and fixed joints, extensible bones
    /// and a movable base add their columns.
    #[arg(long)]
    pub chain: Option<PathBuf>,
    /// K, the ball joint whose angle-axis vector grows (0 at the base; default 1).
    #[arg(long, allow_negative_numbers = true)]
    pub joint: Option<i64>,
    /// The direction X,Y,Z of joint K's angle-axis vector (normalised; default 0,0.6,0.8).
    #[arg(long, allow_hyphen_values = true)]
    pub axis: Option<String>,
    /// A self-motion instead: the joints move along the null space of the Jacobian (joint K
    /// turning about --axis, projected, then corrected back) while the end effector stays.
    #[arg(long)]
    pub null_space: bool,
}

/// A validated `jacobian` command.
#[derive(Clone, Debug, PartialEq)]
pub struct JacobianJob {
    pub params: JacobianParams,
    /// `--null-space`: the self-motion instead of the sweep.
    pub null_space: bool,
    pub output: OutputOptions,
}

/// Parses `--axis X,Y,Z`: three finite numbers, not all zero.
pub fn parse_axis(s: &str) -> Result<Unit<Vector3<f64>>> {
    let example = "--axis 0,0.6,0.8";
    let v = parse_numbers("--axis", s, Some(3), example)?;
    let a = Vector3::new(v[0], v[1], v[2]);
    // Normalised in two steps so that huge components do not overflow the norm.
    let largest = a.amax();
    if largest.is_nan() || largest <= 0.0 || !(a / largest).norm().is_finite() {
        return Err(Error::input(format!(
            "--axis {s:?}: the zero vector has no direction; give a non-zero X,Y,Z, for example {example}"
        )));
    }
    Ok(Unit::new_normalize(a / largest))
}

impl JacobianArgs {
    /// Checks every value.
    pub fn into_job(self, output: OutputOptions) -> Result<JacobianJob> {
        let (chain, default_start) = chain_and_start(self.bones.as_deref(), self.chain.as_ref())?;
        let start = match &self.start {
            Some(s) => parse_start(s, &chain, &default_start)?,
            None => default_start,
        };
        let joints = chain.bone_count();
        let joint = match self.joint {
            None if joints > 1 && chain.joints()[1] == crate::chain::JointKind::Ball => 1,
            None => first_ball(&chain).ok_or_else(|| {
                Error::input(
                    "jacobian grows a ball joint's angle-axis vector, and this chain has none: give a \
                     chain with a ball joint, e.g. --bones 1.0,0.8,0.6",
                )
            })?,
            Some(k) => usize::try_from(k).ok().filter(|k| *k < joints).ok_or_else(|| {
                Error::input(format!(
                    "--joint {k}: the chain has joints 0 to {}; for example --joint {}",
                    joints - 1,
                    joints.min(2) - 1
                ))
            })?,
        };
        let axis = match &self.axis {
            Some(a) => parse_axis(a)?,
            None => Unit::new_normalize(Vector3::from(DEFAULT_AXIS)),
        };
        Ok(JacobianJob {
            params: JacobianParams {
                chain,
                start,
                joint,
                axis,
            },
            null_space: self.null_space,
            output,
        })
    }
}
