//! `so3anim compare EXPECTED.png ACTUAL.png`: the arguments of the image comparison and their
//! checks. The comparison itself is [`crate::output::compare`]; [`crate::app::compare`] runs it.

use crate::output::compare::{MAX_BLOCK, Tolerance};
use crate::{Error, Result};
use clap::Args;
use std::path::{Path, PathBuf};

/// The defaults of the tolerance options, the same as [`Tolerance::default`].
const DEFAULT_TOLERANCE: Tolerance = Tolerance {
    max_channel_delta: 8,
    max_differing_fraction: 0.002,
    flip_mean: None,
    block: 1,
};

/// Compare two images under a tolerance: exit 0 within it, 1 outside it, 2 when an input cannot
/// be read.
#[derive(Args, Debug, Clone)]
#[command(after_help = super::help::COMPARE)]
pub struct CompareArgs {
    /// The reference image (PNG, or another format the image crate reads).
    pub expected: PathBuf,
    /// The image to check against it.
    pub actual: PathBuf,
    /// Also write a diff image: expected | difference heat map | actual.
    #[arg(long, value_name = "DIFF.png")]
    pub diff: Option<PathBuf>,
    /// Per-channel difference (0-255) above which a pixel counts as differing.
    #[arg(long, value_name = "D", allow_negative_numbers = true,
          default_value_t = DEFAULT_TOLERANCE.max_channel_delta.into())]
    pub max_channel_delta: i64,
    /// Largest allowed fraction of differing pixels, in [0, 1].
    #[arg(long, value_name = "F", allow_negative_numbers = true,
          default_value_t = DEFAULT_TOLERANCE.max_differing_fraction)]
    pub max_differing_fraction: f64,
    /// Largest allowed mean FLIP error, in [0, 1]; without it FLIP is reported, not gated.
    #[arg(long, value_name = "M", allow_negative_numbers = true)]
    pub flip_mean: Option<f32>,
    /// Compare averages of NxN-pixel blocks instead of pixels (1-64): blind to antialiasing
    /// differences between GPUs, not to moved or missing objects.
    #[arg(long, value_name = "N", allow_negative_numbers = true,
          default_value_t = DEFAULT_TOLERANCE.block.into())]
    pub block: i64,
}

/// A validated comparison: two input paths, an optional diff path that is neither input, and a
/// tolerance whose ranges were checked.
#[derive(Clone, Debug, PartialEq)]
pub struct CompareJob {
    pub expected: PathBuf,
    pub actual: PathBuf,
    pub diff: Option<PathBuf>,
    pub tolerance: Tolerance,
}

/// Whether two paths name the same file: equal as given, or equal once both resolve (when they
/// exist).
fn same_file(a: &Path, b: &Path) -> bool {
    a == b
        || matches!(
            (std::fs::canonicalize(a), std::fs::canonicalize(b)),
            (Ok(x), Ok(y)) if x == y
        )
}

impl CompareArgs {
    /// Checks the tolerance ranges ([`Tolerance::validate`]) and that `--diff` would not overwrite
    /// an input; [`Error::Input`] otherwise.
    pub fn into_job(self) -> Result<CompareJob> {
        let max_channel_delta = u8::try_from(self.max_channel_delta).map_err(|_| {
            Error::input(format!(
                "--max-channel-delta {}: give a channel difference from 0 to 255",
                self.max_channel_delta
            ))
        })?;
        let block = u32::try_from(self.block).map_err(|_| {
            Error::input(format!(
                "--block {}: give a block size in pixels from 1 (pixel by pixel) to {MAX_BLOCK}",
                self.block
            ))
        })?;
        let tolerance = Tolerance {
            max_channel_delta,
            max_differing_fraction: self.max_differing_fraction,
            flip_mean: self.flip_mean,
            block,
        };
        tolerance.validate()?;
        if let Some(diff) = &self.diff {
            for (input, role) in [(&self.expected, "EXPECTED"), (&self.actual, "ACTUAL")] {
                if same_file(diff, input) {
                    return Err(Error::input(format!(
                        "--diff {} is the {role} image; give the diff image a path of its own, for \
                         example diff.png",
                        diff.display()
                    )));
                }
            }
        }
        Ok(CompareJob {
            expected: self.expected,
            actual: self.actual,
            diff: self.diff,
            tolerance,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(diff: Option<&str>) -> CompareArgs {
        CompareArgs {
            expected: "a.png".into(),
            actual: "b.png".into(),
            diff: diff.map(PathBuf::from),
            max_channel_delta: 8,
            max_differing_fraction: 0.002,
            flip_mean: None,
            block: 1,
        }
    }

    #[test]
    fn defaults_are_the_library_defaults() {
        assert_eq!(DEFAULT_TOLERANCE, Tolerance::default());
        assert_eq!(args(None).into_job().unwrap().tolerance, Tolerance::default());
    }

    #[test]
    fn out_of_range_tolerances_and_a_diff_over_an_input_are_refused() {
        let mut bad = args(None);
        bad.max_differing_fraction = 1.5;
        let err = bad.into_job().unwrap_err();
        assert!(err.to_string().contains("--max-differing-fraction"), "{err}");
        let mut bad = args(None);
        bad.flip_mean = Some(f32::NAN);
        assert_eq!(bad.into_job().unwrap_err().exit_code(), 2);
        let err = args(Some("b.png")).into_job().unwrap_err();
        assert!(err.to_string().contains("ACTUAL"), "{err}");
        assert!(args(Some("d.png")).into_job().is_ok());
        let mut bad = args(None);
        bad.block = 0;
        assert!(bad.into_job().unwrap_err().to_string().contains("--block"));
    }
}
