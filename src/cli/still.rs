//! `--still V1,V2,...` and `--still-size WxH`, the still comparison figure of interp, winding, ik
//! and mean -> [`StillRequest`]. The values are checked against the mode's range (λ from 0 to 1,
//! iterations up to the most a run took) once the mode's scene exists ([`crate::draw::still`]).

use super::values::{parse_numbers, parse_size};
use crate::draw::still::MAX_VALUES;
use crate::{Error, Result};
use clap::Args;

// Plain comments here: clap would show a doc comment as a description.
#[derive(Args, Debug, Clone, Default)]
pub struct StillArgs {
    /// Also write DIR/still.png: one row per method or solver, one column per value (interp,
    /// winding: lambda from 0 to 1; ik, mean: iterations), e.g. --still 0,0.25,0.5,1.
    #[arg(long, allow_hyphen_values = true)]
    pub still: Option<String>,
    /// The size of still.png as WIDTHxHEIGHT (default: each cell half of --size).
    #[arg(long, allow_hyphen_values = true)]
    pub still_size: Option<String>,
}

/// The still figure asked for: its values (1 to [`MAX_VALUES`], finite) and size.
#[derive(Clone, Debug, PartialEq)]
pub struct StillRequest {
    pub values: Vec<f64>,
    pub size: Option<(u32, u32)>,
}

impl StillArgs {
    /// The request, `None` without `--still`; `--still-size` alone is refused.
    pub fn request(&self) -> Result<Option<StillRequest>> {
        let Some(values) = &self.still else {
            if let Some(size) = &self.still_size {
                return Err(Error::input(format!(
                    "--still-size {size}: sets the size of still.png; give --still V1,V2,... too"
                )));
            }
            return Ok(None);
        };
        let values = parse_numbers("--still", values, None, "--still 0,0.25,0.5,1")?;
        if values.len() > MAX_VALUES {
            return Err(Error::input(format!(
                "--still: {} values; give 1 to {MAX_VALUES}, e.g. --still 0,0.25,0.5,1",
                values.len()
            )));
        }
        let size = (self.still_size.as_deref())
            .map(|s| parse_size(s).map_err(|e| Error::input(format!("--still-size: {e}"))))
            .transpose()?;
        Ok(Some(StillRequest { values, size }))
    }

    /// Refuses `--still` for `command`, which has no still figure.
    pub fn refuse(&self, command: &str) -> Result<()> {
        if self.still.is_some() || self.still_size.is_some() {
            return Err(Error::input(format!(
                "--still: {command} has no still figure; it belongs to interp, winding, ik and mean"
            )));
        }
        Ok(())
    }
}
