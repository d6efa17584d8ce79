//! `so3anim bench mean`: the Karcher mean and the geodesic median of seeded noisy rotations,
//! iterations and wall time (best of several repeats, so one slow run on a busy machine does
//! not count).

use std::fmt;
use std::time::{Duration, Instant};

use nalgebra::Rotation3;

use crate::so3::average::{IterativeMean, IterativeOptions, geodesic_median, karcher_mean};
use crate::so3::sampling::noisy_samples;
use crate::{Error, Result};

/// The tangent-space standard deviation of the benchmark's samples: 30 degrees per axis.
pub const SPREAD_DEGREES: f64 = 30.0;

/// How many times each algorithm runs; the fastest run is reported.
pub const REPEATS: usize = 25;

/// The median's iteration limit: Weiszfeld converges linearly, so it gets more than the
/// Karcher mean's default.
pub const MEDIAN_MAX_ITERS: usize = 1000;

/// What `so3anim bench mean` measured.
#[derive(Clone, Debug, PartialEq)]
pub struct MeanBenchReport {
    /// How many rotations were averaged.
    pub samples: usize,
    /// The seed they were drawn with.
    pub seed: u64,
    /// Updates R <- R exp(r) of Manton's algorithm (tol 1e-12).
    pub karcher_iterations: usize,
    /// Best wall time of the Karcher mean, microseconds (start at the matrix mean included).
    pub karcher_micros: f64,
    /// Updates of Weiszfeld's algorithm (tol 1e-12).
    pub median_iterations: usize,
    /// Best wall time of the geodesic median, microseconds.
    pub median_micros: f64,
}

impl fmt::Display for MeanBenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "mean of {} rotations, {SPREAD_DEGREES} deg spread, seed {}, best of {REPEATS}:",
            self.samples, self.seed
        )?;
        writeln!(
            f,
            "  karcher  {:>4} iterations  {:>10.1} us",
            self.karcher_iterations, self.karcher_micros
        )?;
        write!(
            f,
            "  median   {:>4} iterations  {:>10.1} us",
            self.median_iterations, self.median_micros
        )
    }
}

/// Draws `samples` rotations around a fixed truth with a [`SPREAD_DEGREES`] tangent-space
/// spread from `seed`, and times [`karcher_mean`] and [`geodesic_median`] on them.
pub fn run(samples: usize, seed: u64) -> Result<MeanBenchReport> {
    if samples == 0 {
        return Err(Error::input("bench mean needs at least 1 sample"));
    }
    let truth = Rotation3::from_scaled_axis(nalgebra::Vector3::new(0.4, -0.7, 1.1));
    let rotations = noisy_samples(&truth, samples, SPREAD_DEGREES.to_radians(), 0, seed)?.rotations();
    let karcher_options = IterativeOptions::default();
    let median_options = IterativeOptions {
        max_iters: MEDIAN_MAX_ITERS,
        ..karcher_options
    };
    let (karcher, karcher_time) = best_of(|| karcher_mean(&rotations, None, &karcher_options))?;
    let (median, median_time) = best_of(|| geodesic_median(&rotations, None, &median_options))?;
    Ok(MeanBenchReport {
        samples,
        seed,
        karcher_iterations: karcher.iterations(),
        karcher_micros: karcher_time.as_secs_f64() * 1e6,
        median_iterations: median.iterations(),
        median_micros: median_time.as_secs_f64() * 1e6,
    })
}

/// Runs `f` [`REPEATS`] times; its (deterministic) result and the fastest time.
fn best_of(mut f: impl FnMut() -> Result<IterativeMean>) -> Result<(IterativeMean, Duration)> {
    let mut best = Duration::MAX;
    let mut result = None;
    for _ in 0..REPEATS {
        let start = Instant::now();
        let mean = std::hint::black_box(f()?);
        best = best.min(start.elapsed());
        result = Some(mean);
    }
    let result = result.ok_or_else(|| Error::input("no benchmark repeats ran"))?;
    Ok((result, best))
}
