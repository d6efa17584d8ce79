//! The `gimbal` subcommand: its raw arguments and their validation into a [`GimbalJob`].

use super::values::parse_rot;
use super::{OutputOptions, flag_error};
use crate::scene::gimbal::EulerEnd;
use crate::{Error, Result};
use clap::Args;

/// Arguments of `so3anim gimbal`.
#[derive(Args, Debug)]
pub struct GimbalArgs {
    /// The start (l = 0): `euler:A,B,G` in degrees, interpolated as typed; any other ROT is
    /// converted to its canonical triple (the panel says so).
    #[arg(long, allow_hyphen_values = true)]
    pub from: String,
    /// The end (l = 1), as --from.
    #[arg(long, allow_hyphen_values = true)]
    pub to: String,
    /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
    #[arg(long)]
    pub project: bool,
}

/// A validated `gimbal` command.
#[derive(Clone, Debug, PartialEq)]
pub struct GimbalJob {
    pub from: EulerEnd,
    pub to: EulerEnd,
    pub output: OutputOptions,
}

impl GimbalArgs {
    /// Checks both ends.
    pub fn into_job(self, output: OutputOptions) -> Result<GimbalJob> {
        Ok(GimbalJob {
            from: euler_end(&self.from, self.project).map_err(|e| flag_error("--from", e))?,
            to: euler_end(&self.to, self.project).map_err(|e| flag_error("--to", e))?,
            output,
        })
    }
}

/// The largest |angle| of a typed Euler triple, in degrees (100 turns): a path across more than
/// that cannot be followed frame by frame, and far beyond it the angle rates overflow.
pub const MAX_TYPED_ANGLE_DEG: f64 = 36_000.0;

/// A ROT as an end of the Euler path: `euler:A,B,G` keeps its angles as typed
/// ([`parse_rot`]); another form is replaced by its canonical triple, remembering the text given.
pub fn euler_end(s: &str, project: bool) -> Result<EulerEnd> {
    let rot = parse_rot(s, project)?;
    match rot.euler_deg {
        Some(typed) => {
            if let Some(big) = typed.iter().find(|a| a.abs() > MAX_TYPED_ANGLE_DEG) {
                return Err(Error::input(format!(
                    "{s}: the angle {big} is beyond ±{MAX_TYPED_ANGLE_DEG}° (100 turns); give the \
                     angles modulo 360, e.g. euler:30,45,60"
                )));
            }
            Ok(EulerEnd::typed(typed))
        }
        None => Ok(EulerEnd::converted(&rot.rotation, s.trim())),
    }
}
