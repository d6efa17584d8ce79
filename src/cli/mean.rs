//! The `mean` and `metrics` subcommands: their raw arguments and their validation into
//! [`MeanJob`] and [`MetricsJob`].

use super::values::{parse_name_list, parse_rotation};
use super::{OutputOptions, flag_error};
use crate::scene::mean::MeanParams;
use crate::so3::average::MeanMethod;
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
#[command(
    after_help = "Frames: split 2:3:3:2 between the closed-form means (held), Manton's Karcher iterations, \
                  Weiszfeld's median iterations and every mean at once (held). An iteration stage shows one \
                  iterate per frame when there are enough frames, else the early steps one by one and the \
                  tail faster. With --sweep, frame i shows noise level MAXDEG * i / (frames - 1) (one frame: MAXDEG)."
)]
pub struct MeanArgs {
    /// The rotation being estimated (ROT).
    #[arg(long)]
    pub truth: String,
    /// Number of noisy estimates, 1 to 5000.
    #[arg(long, default_value_t = 40)]
    pub samples: usize,
    /// Standard deviation of the tangent-space noise per axis, degrees (>= 0).
    #[arg(long, default_value_t = 10.0, allow_negative_numbers = true)]
    pub noise: f64,
    /// How many of the estimates are outliers, uniform on SO(3) (at most --samples).
    #[arg(long, default_value_t = 0)]
    pub outliers: usize,
    /// Seed of the generator: the same seed gives the same samples.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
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
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(Error::input(format!(
                "--samples {}: give from 1 to {MAX_SAMPLES} estimates to average",
                self.samples
            )));
        }
        if !(self.noise.is_finite() && self.noise >= 0.0) {
            return Err(Error::input(format!(
                "--noise {}: the noise is a standard deviation in degrees, a finite number >= 0 (e.g. 10)",
                self.noise
            )));
        }
        if self.outliers > self.samples {
            return Err(Error::input(format!(
                "--outliers {} is more than --samples {}: at most every estimate can be an outlier",
                self.outliers, self.samples
            )));
        }
        if let Some(max) = self.sweep
            && !(max.is_finite() && max > 0.0 && max <= 180.0)
        {
            return Err(Error::input(format!(
                "--sweep {max}: give the largest noise level in degrees, above 0 and at most 180"
            )));
        }
        Ok(MeanJob {
            params: MeanParams {
                truth,
                samples: self.samples,
                noise_deg: self.noise,
                outliers: self.outliers,
                seed: self.seed,
                methods: parse_mean_methods(&self.methods)?,
            },
            sweep: self.sweep,
            output,
        })
    }
}

/// Arguments of `so3anim metrics`.
#[derive(Args, Debug)]
#[command(
    after_help = "Prints d(R1, R2) in every metric on stdout. The image (one frame unless --frames is given) \
                  shows each metric's distance from R1 over a slice of the angle-axis ball, and each metric \
                  along exp(t n), n the axis of R1, for t from 0 to 360 degrees; with --frames N a cursor \
                  moves along t."
)]
pub struct MetricsArgs {
    /// R1, also the reference of the heat maps and of the sweep (ROT).
    #[arg(long)]
    pub from: String,
    /// R2 (ROT).
    #[arg(long)]
    pub to: String,
    /// The slice of the angle-axis ball drawn as heat maps: xy, yz or zx.
    #[arg(long, default_value = "xy")]
    pub plane: String,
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
        let plane = [BallPlane::Xy, BallPlane::Yz, BallPlane::Zx]
            .into_iter()
            .find(|p| p.name().eq_ignore_ascii_case(self.plane.trim()))
            .ok_or_else(|| Error::input(format!("--plane {:?}: choose xy, yz or zx", self.plane)))?;
        if !frames_given {
            output.frames = 1;
        }
        Ok(MetricsJob {
            from: parse_rotation(&self.from, self.project).map_err(|e| flag_error("--from", e))?,
            to: parse_rotation(&self.to, self.project).map_err(|e| flag_error("--to", e))?,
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
