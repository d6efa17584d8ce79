//! The `se3` subcommand: its raw arguments and their validation into an [`Se3Job`]: a motion
//! between two poses (`--from`, `--to`) or the composition of two twists (`--compose XI1 XI2`).

use super::values::{POSE_EXAMPLE, parse_numbers, parse_pose};
use super::{OutputOptions, flag_error};
use crate::se3::Twist;
use crate::{Error, Result};
use clap::Args;
use nalgebra::{Isometry3, Point3, Vector3};

/// Arguments of `so3anim se3`.
#[derive(Args, Debug)]
pub struct Se3Args {
    /// The start pose T1 (l = 0), ROT@X,Y,Z (default: the identity at the origin).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "compose")]
    pub from: Option<String>,
    /// The end pose T2 (l = 1), ROT@X,Y,Z, for example axis-angle:0,0,1,120@1,0.5,0.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "compose")]
    pub to: Option<String>,
    /// Two twists WX,WY,WZ,TX,TY,TZ of the lecture's parametrisation [e^w^ t; 0 1] (w radians):
    /// shows e^XI1 e^XI2 p beside e^XI2 e^XI1 p.
    #[arg(long, num_args = 2, value_names = ["XI1", "XI2"], allow_hyphen_values = true)]
    pub compose: Option<Vec<String>>,
    /// With --compose: the point p, X,Y,Z (default 0.6,0.3,0.2).
    #[arg(long, allow_hyphen_values = true, requires = "compose")]
    pub point: Option<String>,
    /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
    #[arg(long)]
    pub project: bool,
}

/// The identity pose as a POSE.
pub const IDENTITY_POSE: &str = "rotvec:0,0,0@0,0,0";

/// An example of a good twist, quoted by every twist error.
pub const TWIST_EXAMPLE: &str = "0,0,1.5708,1,0,0";

/// The largest |omega| of a `--compose` twist, radians (two turns): the lecture's path e^(l omega^)
/// turns |omega|, and the drawing's trails follow at most that much.
pub const MAX_TWIST_ANGLE: f64 = 4.0 * std::f64::consts::PI;

/// The point p when `--point` is not given.
pub const DEFAULT_POINT: [f64; 3] = [0.6, 0.3, 0.2];

/// A rigid motion from one pose to another.
#[derive(Clone, Debug, PartialEq)]
pub struct Se3Motion {
    pub from: Isometry3<f64>,
    pub to: Isometry3<f64>,
    /// The poses as given (the default `--from` as [`IDENTITY_POSE`]).
    pub from_text: String,
    pub to_text: String,
}

/// What an `se3` command shows.
#[derive(Clone, Debug, PartialEq)]
pub enum Se3Kind {
    Motion(Se3Motion),
    /// e^xi1 e^xi2 p and e^xi2 e^xi1 p.
    Compose {
        xi1: Twist,
        xi2: Twist,
        point: Point3<f64>,
    },
}

/// A validated `se3` command.
#[derive(Clone, Debug, PartialEq)]
pub struct Se3Job {
    pub kind: Se3Kind,
    pub output: OutputOptions,
}

/// Parses a twist WX,WY,WZ,TX,TY,TZ: six finite numbers, |omega| at most [`MAX_TWIST_ANGLE`] and
/// each translation within the pose limit.
pub fn parse_twist(s: &str) -> Result<Twist> {
    let v = parse_numbers("the twist", s, Some(6), TWIST_EXAMPLE)?;
    let omega = Vector3::new(v[0], v[1], v[2]);
    if omega.norm() > MAX_TWIST_ANGLE {
        return Err(Error::input(format!(
            "the twist {s:?}: |ω| = {:e} rad is beyond two turns (4π); give ω modulo a turn, for \
             example {TWIST_EXAMPLE}",
            omega.norm()
        )));
    }
    if let Some(big) = v[3..]
        .iter()
        .find(|t| t.abs() > super::values::MAX_POSE_COORDINATE)
    {
        return Err(Error::input(format!(
            "the twist {s:?}: the translation {big:e} is beyond ±{:e}; for example {TWIST_EXAMPLE}",
            super::values::MAX_POSE_COORDINATE
        )));
    }
    Ok(Twist::new(omega, Vector3::new(v[3], v[4], v[5])))
}

impl Se3Args {
    /// Checks the poses, or the twists and the point.
    pub fn into_job(self, output: OutputOptions) -> Result<Se3Job> {
        if let Some(twists) = self.compose {
            let [a, b] = &twists[..] else {
                return Err(Error::input(format!(
                    "--compose takes two twists, e.g. --compose {TWIST_EXAMPLE} 1.5708,0,0,0.5,0,0"
                )));
            };
            let point = match &self.point {
                None => Point3::from(DEFAULT_POINT),
                Some(p) => {
                    let v = parse_numbers("--point", p, Some(3), "--point 0.6,0.3,0.2")?;
                    if let Some(big) = v.iter().find(|c| c.abs() > super::values::MAX_POSE_COORDINATE) {
                        return Err(Error::input(format!(
                            "--point {p}: the coordinate {big:e} is beyond ±{:e}; for example --point 0.6,0.3,0.2",
                            super::values::MAX_POSE_COORDINATE
                        )));
                    }
                    Point3::new(v[0], v[1], v[2])
                }
            };
            return Ok(Se3Job {
                kind: Se3Kind::Compose {
                    xi1: parse_twist(a).map_err(|e| flag_error("--compose XI1", e))?,
                    xi2: parse_twist(b).map_err(|e| flag_error("--compose XI2", e))?,
                    point,
                },
                output,
            });
        }
        let to = self.to.ok_or_else(|| {
            Error::input(format!(
                "se3 needs --to POSE, the end pose ROT@X,Y,Z, for example --to {POSE_EXAMPLE} \
                 (or --compose XI1 XI2)"
            ))
        })?;
        let from = self.from.unwrap_or_else(|| IDENTITY_POSE.to_owned());
        Ok(Se3Job {
            kind: Se3Kind::Motion(Se3Motion {
                from: parse_pose(&from, self.project).map_err(|e| flag_error("--from", e))?,
                to: parse_pose(&to, self.project).map_err(|e| flag_error("--to", e))?,
                from_text: from.trim().to_owned(),
                to_text: to.trim().to_owned(),
            }),
            output,
        })
    }
}
