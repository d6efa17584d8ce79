//! The `mean` and `metrics` subcommands: their raw arguments and their validation into
//! [`MeanJob`] and [`MetricsJob`].

use super::values::{parse_name_list, parse_rotation};
use super::{OutputOptions, count_in_range, flag_error};
use crate::error::quote_number;
use crate::scene::mean::MeanParams;
use crate::so3::average::MeanMethod;
use crate::so3::log;
use crate::so3::metrics::BallPlane;
use crate::{Error, Result};
use clap::Args;
use nalgebra::Rotation3;

/// The most samples `mean` accepts (every one is drawn as a frame).
pub const MAX_SAMPLES: usize = 5000;

/// The methods `mean` shows when `--methods` is not given: [`DEFAULT_METHODS`](crate::scene::mean::DEFAULT_METHODS) by name.
pub const DEFAULT_MEAN_METHODS: &str = "euler,axis-angle,matrix,quaternion,karcher,median";

/// Arguments of `so3anim mean`.
#[derive(Args, Debug)]
pub struct MeanArgs {
    /// The rotation being estimated (ROT).
    #[arg(long)]
    pub truth: String,
    /// Number of noisy estimates, 1 to 5000.
    #[arg(long, default_value_t = 40, allow_negative_numbers = true)]
    pub samples: i64,
    /// Standard deviation of the tangent-space noise per axis, degrees (>= 0).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub noise: f64,
    /// How many of the estimates are outliers, uniform on SO(3) (at most --samples).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub outliers: i64,
    /// Seed of the generator: the same seed gives the same samples.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub seed: i128,
    /// Comma-separated subset of euler,axis-angle,matrix,quaternion,markley,karcher,median.
    #[arg(long, default_value = DEFAULT_MEAN_METHODS)]
    pub methods: String,
    /// Instead of one sample set, sweep the noise from 0 to MAXDEG degrees: a plot of each
    /// method's error (mean of 8 seeded sets per level) against the noise, the frames moving
    /// through the levels.
    #[arg(long, value_name = "MAXDEG", allow_negative_numbers = true)]
    pub sweep: Option<f64>,
    /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
    #[arg(long)]
    pub project: bool,
}

/// A validated `mean` command.
#[derive(Clone, Debug, PartialEq)]
pub struct MeanJob {
    /// The samples and means to draw.
    pub params: MeanParams,
    /// `--sweep MAXDEG`: sweep the noise from 0 to this many degrees instead.
    pub sweep: Option<f64>,
    /// Where and how the animation is written.
    pub output: OutputOptions,
}

/// Parses a comma-separated list of averaging method names (as [`MeanMethod::name`]),
/// rejecting unknown names and repeats.
pub fn parse_mean_methods(s: &str) -> Result<Vec<MeanMethod>> {
    let known: Vec<&str> = MeanMethod::all().iter().map(|m| m.name()).collect();
    parse_name_list(
        "--methods",
        s,
        |name| {
            MeanMethod::all()
                .into_iter()
                .find(|m| m.name().eq_ignore_ascii_case(name))
                .ok_or_else(|| {
                    Error::input(format!(
                        "--methods: unknown averaging method {name:?}; choose from {}",
                        known.join(", ")
                    ))
                })
        },
        "--methods: give at least one averaging method, e.g. matrix,karcher",
    )
}

impl MeanArgs {
    /// Checks every value: 1 <= samples <= [`MAX_SAMPLES`], noise finite and >= 0,
    /// outliers <= samples, known methods, sweep maximum finite, > 0 and at most 180.
    pub fn into_job(self, output: OutputOptions) -> Result<MeanJob> {
        let truth = parse_rotation(&self.truth, self.project).map_err(|e| flag_error("--truth", e))?;
        let samples = count_in_range(
            "--samples",
            self.samples,
            1,
            MAX_SAMPLES,
            "a number of estimates to average",
        )?;
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return Err(Error::input(format!(
                "--noise {}: the noise is a standard deviation in degrees, a finite number >= 0 (e.g. 10)",
                quote_number(self.noise)
            )));
        }
        let outliers = match usize::try_from(self.outliers) {
            Ok(k) if k <= samples => k,
            Ok(k) => {
                return Err(Error::input(format!(
                    "--outliers {k} is more than --samples {samples}: at most every estimate can be an outlier"
                )));
            }
            Err(_) => {
                return Err(Error::input(format!(
                    "--outliers {}: give from 0 to --samples {samples} outliers",
                    self.outliers
                )));
            }
        };
        let seed = u64::try_from(self.seed).map_err(|_| {
            Error::input(format!(
                "--seed {}: give a whole number from 0 to {}",
                self.seed,
                u64::MAX
            ))
        })?;
        if let Some(max) = self.sweep
            && !(max.is_finite() && max > 0.0 && max <= 180.0)
        {
            return Err(Error::input(format!(
                "--sweep {}: give the largest noise level in degrees, above 0 and at most 180",
                quote_number(max)
            )));
        }
        Ok(MeanJob {
            params: MeanParams {
                truth,
                samples,
                noise_deg: self.noise,
                outliers,
                seed,
                methods: parse_mean_methods(&self.methods)?,
            },
            sweep: self.sweep,
            output,
        })
    }
}

/// Arguments of `so3anim metrics`.
#[derive(Args, Debug)]
pub struct MetricsArgs {
    /// R1, also the reference of the heat maps and of the sweep (ROT).
    #[arg(long)]
    pub from: String,
    /// R2 (ROT).
    #[arg(long)]
    pub to: String,
    /// The slice of the angle-axis ball drawn as heat maps: xy, yz or zx (default: a plane
    /// through 0 that contains log R1 and log R2, a coordinate plane where one does).
    #[arg(long)]
    pub plane: Option<String>,
    /// Accept a `matrix:` ROT that is not orthogonal by projecting it onto SO(3).
    #[arg(long)]
    pub project: bool,
}

/// A validated `metrics` command.
#[derive(Clone, Debug, PartialEq)]
pub struct MetricsJob {
    /// R1, the reference of the picture.
    pub from: Rotation3<f64>,
    /// R2.
    pub to: Rotation3<f64>,
    /// The slice of the angle-axis ball drawn as heat maps.
    pub plane: BallPlane,
    /// Where and how the picture is written.
    pub output: OutputOptions,
}

impl MetricsArgs {
    /// Checks the rotations and the plane. `frames_given` false makes it one image (the
    /// common default of many frames is for animations).
    pub fn into_job(self, mut output: OutputOptions, frames_given: bool) -> Result<MetricsJob> {
        let from = parse_rotation(&self.from, self.project).map_err(|e| flag_error("--from", e))?;
        let to = parse_rotation(&self.to, self.project).map_err(|e| flag_error("--to", e))?;
        let plane = match &self.plane {
            None => BallPlane::containing(&log(&from), &log(&to)),
            Some(name) => BallPlane::COORDINATE
                .into_iter()
                .find(|p| p.name().eq_ignore_ascii_case(name.trim()))
                .ok_or_else(|| {
                    Error::input(format!(
                        "--plane {name:?}: choose xy, yz or zx (or leave --plane out for the plane \
                         through log R1 and log R2)"
                    ))
                })?,
        };
        if !frames_given {
            output.frames = 1;
        }
        Ok(MetricsJob {
            from,
            to,
            plane,
            output,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_methods_flag_names_the_scenes_default_methods() {
        assert_eq!(
            parse_mean_methods(DEFAULT_MEAN_METHODS).unwrap(),
            crate::scene::mean::DEFAULT_METHODS
        );
    }
}
