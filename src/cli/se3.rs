//! The `se3` subcommand: its raw arguments and their validation into an [`Se3Job`].

use super::values::{POSE_EXAMPLE, parse_pose};
use super::{OutputOptions, flag_error};
use crate::{Error, Result};
use clap::Args;
use nalgebra::Isometry3;

/// Arguments of `so3anim se3`.
#[derive(Args, Debug)]
pub struct Se3Args {
    /// The start pose T1 (l = 0), ROT@X,Y,Z (default: the identity at the origin).
    #[arg(long, allow_hyphen_values = true)]
    pub from: Option<String>,
    /// The end pose T2 (l = 1), ROT@X,Y,Z, for example axis-angle:0,0,1,120@1,0.5,0.
    #[arg(long, allow_hyphen_values = true)]
    pub to: Option<String>,
    /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
    #[arg(long)]
    pub project: bool,
}

/// The identity pose as a POSE.
pub const IDENTITY_POSE: &str = "rotvec:0,0,0@0,0,0";

/// A rigid motion from one pose to another.
#[derive(Clone, Debug, PartialEq)]
pub struct Se3Motion {
    pub from: Isometry3<f64>,
    pub to: Isometry3<f64>,
    /// The poses as given (the default `--from` as [`IDENTITY_POSE`]).
    pub from_text: String,
    pub to_text: String,
}

/// A validated `se3` command.
#[derive(Clone, Debug, PartialEq)]
pub struct Se3Job {
    pub motion: Se3Motion,
    pub output: OutputOptions,
}

impl Se3Args {
    /// Checks both poses.
    pub fn into_job(self, output: OutputOptions) -> Result<Se3Job> {
        let to = self.to.ok_or_else(|| {
            Error::input(format!(
                "se3 needs --to POSE, the end pose ROT@X,Y,Z, for example --to {POSE_EXAMPLE}"
            ))
        })?;
        let from = self.from.unwrap_or_else(|| IDENTITY_POSE.to_owned());
        Ok(Se3Job {
            motion: Se3Motion {
                from: parse_pose(&from, self.project).map_err(|e| flag_error("--from", e))?,
                to: parse_pose(&to, self.project).map_err(|e| flag_error("--to", e))?,
                from_text: from.trim().to_owned(),
                to_text: to.trim().to_owned(),
            },
            output,
        })
    }
}
