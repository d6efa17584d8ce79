//! The rotation-averaging animation: N seeded noisy estimates of one rotation (K of them
//! outliers), every chosen mean of them, the iterates of Manton's Karcher algorithm and of
//! Weiszfeld's median, and a timeline that spreads the frames over those stages. Also the noise
//! sweep: each method's error against the noise level.
//!
//! Timeline (see [`Timeline`]): the frames are split between up to four stages in the ratio
//! 2 : 3 : 3 : 2,
//!
//! | stage | shows |
//! |-------|-------|
//! | direct | the samples, the truth and the closed-form means (Euler, angle-axis, matrix, quaternion, Markley) |
//! | karcher | Manton's iterates from the matrix mean to the Karcher mean, one iterate per frame or faster |
//! | median | Weiszfeld's iterates from the matrix mean to the geodesic median |
//! | final | every mean at once, held |
//!
//! A stage whose method was not chosen is left out (the direct stage when only iterative
//! means were chosen). Inside an iterative stage of n frames over
//! K iterates, frame j shows iterate k = round((K - 1) (j / (n - 1))^p) with
//! p = max(1, ln(K - 1) / ln(n - 1)): with enough frames every iterate is held equally long
//! (p = 1); with more iterates than frames the early, large steps still get a frame each and the
//! long tail of tiny steps is sped through. With fewer frames than stages, every frame is final.

use super::row_major;
use crate::so3::average::{IterativeMean, IterativeOptions, MeanMethod, geodesic_median, karcher_mean};
use crate::so3::metrics::geodesic;
use crate::so3::sampling::{NoisySamples, noisy_samples};
use crate::{Error, Result};
use nalgebra::Rotation3;
use serde::Serialize;
use std::collections::BTreeMap;

/// The iterative means' stopping rule in this animation: tol 1e-12 rad; Karcher at most 500
/// updates, the median (linearly convergent) at most 2000.
pub fn iterative_options(method: MeanMethod) -> IterativeOptions {
    IterativeOptions {
        tol: 1e-12,
        max_iters: if method == MeanMethod::Median { 2000 } else { 500 },
    }
}

/// Whether `method` is iterative (Karcher, median): each such method gets its own stage.
pub fn is_iterative(method: MeanMethod) -> bool {
    matches!(method, MeanMethod::Karcher | MeanMethod::Median)
}

/// The means shown unless others are chosen (`mean`'s default `--methods`, the gallery): every
/// one of [`MeanMethod::all`] but Markley's, which is the matrix mean again (both minimise the
/// sum of squared chordal distances, sum ||R - R_i||_F^2 = 8 sum (1 - (q . q_i)^2)).
pub const DEFAULT_METHODS: [MeanMethod; 6] = [
    MeanMethod::Euler,
    MeanMethod::AxisAngle,
    MeanMethod::Matrix,
    MeanMethod::Quaternion,
    MeanMethod::Karcher,
    MeanMethod::Median,
];

/// What the averaging animation needs to know; validated by the CLI.
#[derive(Clone, Debug, PartialEq)]
pub struct MeanParams {
    /// The rotation being estimated.
    pub truth: Rotation3<f64>,
    /// N, the number of estimates (>= 1).
    pub samples: usize,
    /// The tangent-space standard deviation per axis, degrees (>= 0).
    pub noise_deg: f64,
    /// K <= N of the estimates are uniform on SO(3).
    pub outliers: usize,
    /// The generator's seed.
    pub seed: u64,
    /// The means to compute and draw, in drawing order, no repeats.
    pub methods: Vec<MeanMethod>,
}

impl MeanParams {
    /// The gallery's averaging example (also the golden image's): 40 estimates of the truth
    /// euler:30,-20,45 (degrees, XYZ) with 12 degrees of noise per axis, 6 of them outliers,
    /// seed 7, the [`DEFAULT_METHODS`].
    pub fn gallery_example() -> MeanParams {
        MeanParams {
            truth: crate::so3::euler::from_euler_xyz_degrees(30.0, -20.0, 45.0),
            samples: 40,
            noise_deg: 12.0,
            outliers: 6,
            seed: 7,
            methods: DEFAULT_METHODS.to_vec(),
        }
    }
}

/// One method's mean and its geodesic error to the truth.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodMean {
    /// The averaging method.
    pub method: MeanMethod,
    /// The mean (for an iterative method, its converged last iterate).
    pub rotation: Rotation3<f64>,
    /// d_R(truth, mean), radians.
    pub error: f64,
    /// The iterates of an iterative method.
    pub iterations: Option<IterativeMean>,
}

/// A stage of the timeline, ordered as they play.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// The samples and the closed-form means.
    Direct,
    /// Manton's iterations.
    Karcher,
    /// Weiszfeld's iterations.
    Median,
    /// Everything, held.
    Final,
}

impl Stage {
    /// The manifest name.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Direct => "direct",
            Stage::Karcher => "karcher",
            Stage::Median => "median",
            Stage::Final => "final",
        }
    }

    /// The iterative method this stage animates.
    pub fn method(self) -> Option<MeanMethod> {
        match self {
            Stage::Karcher => Some(MeanMethod::Karcher),
            Stage::Median => Some(MeanMethod::Median),
            Stage::Direct | Stage::Final => None,
        }
    }
}

/// How many frames each stage gets, in order.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Timeline {
    /// Each stage and its frame count, in playing order.
    pub stages: Vec<(Stage, usize)>,
}

impl Timeline {
    /// Splits `frames` between `stages` in the ratio 2 (direct, final) : 3 (iterative), each
    /// stage at least one frame; with fewer frames than stages, one final stage of all frames.
    pub fn new(stages: &[Stage], frames: usize) -> Self {
        if frames < stages.len() || stages.is_empty() {
            return Timeline {
                stages: vec![(Stage::Final, frames)],
            };
        }
        let weight = |s: &Stage| if s.method().is_some() { 3.0 } else { 2.0 };
        let total: f64 = stages.iter().map(weight).sum();
        let spare = (frames - stages.len()) as f64;
        let mut counts: Vec<usize> = stages
            .iter()
            .map(|s| 1 + (spare * weight(s) / total).floor() as usize)
            .collect();
        // Hand the frames lost to rounding to the last stage (the held final picture).
        let used: usize = counts.iter().sum();
        if let Some(last) = counts.last_mut() {
            *last += frames - used;
        }
        Timeline {
            stages: stages.iter().copied().zip(counts).collect(),
        }
    }

    /// The stage of frame `index` and the frame's position (j, n) inside it.
    pub fn locate(&self, index: usize) -> (Stage, usize, usize) {
        let mut start = 0;
        for &(stage, n) in &self.stages {
            if index < start + n {
                return (stage, index - start, n);
            }
            start += n;
        }
        // Past the end (or an empty timeline): the last frame of the last stage.
        let (stage, n) = self.stages.last().copied().unwrap_or((Stage::Final, 1));
        (stage, n.saturating_sub(1), n)
    }
}

/// The iterate shown at frame j of n of a stage over `iterates` iterates (see the module docs):
/// k = round((K - 1) (j / (n - 1))^p), p = max(1, ln(K - 1) / ln(n - 1)).
pub fn iterate_at(j: usize, n: usize, iterates: usize) -> usize {
    if iterates <= 1 || n <= 1 {
        return iterates.saturating_sub(1);
    }
    let last = (iterates - 1) as f64;
    let p = (last.ln() / ((n - 1) as f64).ln()).max(1.0);
    let s = j as f64 / (n - 1) as f64;
    ((last * s.powf(p)).round() as usize).min(iterates - 1)
}

/// What one frame shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeanFrame {
    /// The stage the frame belongs to.
    pub stage: Stage,
    /// In an iterative stage, the iterate shown (0 = the matrix-mean start).
    pub iteration: Option<usize>,
}

/// The averaging animation: samples, means, iterates, timeline.
#[derive(Clone, Debug)]
pub struct MeanScene {
    /// What was asked for.
    pub params: MeanParams,
    /// The seeded estimates (and which are outliers).
    pub set: NoisySamples,
    /// One entry per chosen method, in `params.methods` order.
    pub means: Vec<MethodMean>,
    /// How the frames are spent.
    pub timeline: Timeline,
}

/// Draws the samples of `params` and computes every chosen mean. Errors when a mean does not
/// exist (the samples are spread symmetrically) or an iteration does not converge.
fn compute(params: &MeanParams) -> Result<(NoisySamples, Vec<MethodMean>)> {
    let set = noisy_samples(
        &params.truth,
        params.samples,
        params.noise_deg.to_radians(),
        params.outliers,
        params.seed,
    )?;
    let rotations = set.rotations();
    let means = params
        .methods
        .iter()
        .map(|&method| {
            let options = iterative_options(method);
            let iterations = match method {
                MeanMethod::Karcher => Some(karcher_mean(&rotations, None, &options)?),
                MeanMethod::Median => Some(geodesic_median(&rotations, None, &options)?),
                _ => None,
            };
            let rotation = match &iterations {
                Some(it) => it.rotation,
                None => method.mean(&rotations, None, &options)?,
            };
            Ok(MethodMean {
                method,
                rotation,
                error: geodesic(&params.truth, &rotation),
                iterations,
            })
        })
        .collect::<Result<Vec<_>>>()
        .map_err(|e| Error::input(format!("mean of the samples: {e}")))?;
    Ok((set, means))
}

impl MeanScene {
    /// Samples, means and a timeline of `frames` frames.
    pub fn new(params: MeanParams, frames: usize) -> Result<Self> {
        let (set, means) = compute(&params)?;
        let stages: Vec<Stage> = [Stage::Direct, Stage::Karcher, Stage::Median, Stage::Final]
            .into_iter()
            .filter(|s| match (s, s.method()) {
                // The closed-form stage only when some closed-form mean was chosen.
                (Stage::Direct, _) => params.methods.iter().any(|m| !is_iterative(*m)),
                (_, Some(m)) => params.methods.contains(&m),
                _ => true,
            })
            .collect();
        Ok(MeanScene {
            timeline: Timeline::new(&stages, frames),
            params,
            set,
            means,
        })
    }

    /// The number of frames.
    pub fn frame_count(&self) -> usize {
        self.timeline.stages.iter().map(|(_, n)| n).sum()
    }

    /// The chosen mean of `method`, if it was chosen.
    pub fn mean_of(&self, method: MeanMethod) -> Option<&MethodMean> {
        self.means.iter().find(|m| m.method == method)
    }

    /// The state of frame `index`.
    pub fn frame(&self, index: usize) -> MeanFrame {
        let (stage, j, n) = self.timeline.locate(index);
        let iteration = stage
            .method()
            .and_then(|m| self.mean_of(m))
            .and_then(|m| m.iterations.as_ref())
            .map(|it| iterate_at(j, n, it.iterates.len()));
        MeanFrame { stage, iteration }
    }

    /// Whether `method`'s mean is on screen at `frame`: closed-form means from the start, an
    /// iterative one from its own stage on (as its current iterate during the stage).
    pub fn shows(&self, method: MeanMethod, frame: &MeanFrame) -> bool {
        match method {
            MeanMethod::Karcher => frame.stage >= Stage::Karcher,
            MeanMethod::Median => frame.stage >= Stage::Median,
            _ => true,
        }
    }

    /// The rotation `method` shows at `frame` (its current iterate during its stage) and that
    /// rotation's geodesic error to the truth (radians).
    pub fn shown_rotation(&self, mean: &MethodMean, frame: &MeanFrame) -> (Rotation3<f64>, f64) {
        match (&mean.iterations, frame.iteration) {
            (Some(it), Some(k)) if frame.stage.method() == Some(mean.method) => {
                let r = it.iterates[k];
                (r, geodesic(&self.params.truth, &r))
            }
            _ => (mean.rotation, mean.error),
        }
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> MeanManifest {
        let iterations = |method: MeanMethod| {
            self.mean_of(method)
                .and_then(|m| m.iterations.as_ref())
                .map(|it| {
                    it.iterates
                        .iter()
                        .zip(&it.step_norms)
                        .map(|(r, step)| IterationEntry {
                            rotation: row_major(r),
                            step_norm: *step,
                            error_deg: geodesic(&self.params.truth, r).to_degrees(),
                        })
                        .collect()
                })
        };
        MeanManifest {
            mode: "mean",
            width: size.0,
            height: size.1,
            truth: row_major(&self.params.truth),
            noise_deg: self.params.noise_deg,
            seed: self.params.seed,
            outlier_count: self.set.outlier_count(),
            samples: self.set.samples.iter().map(|s| row_major(&s.rotation)).collect(),
            outliers: self
                .set
                .samples
                .iter()
                .enumerate()
                .filter(|(_, s)| s.is_outlier)
                .map(|(i, _)| i)
                .collect(),
            methods: self.means.iter().map(|m| m.method.name().to_string()).collect(),
            means: self
                .means
                .iter()
                .map(|m| (m.method.name().to_string(), row_major(&m.rotation)))
                .collect(),
            errors_deg: self
                .means
                .iter()
                .map(|m| (m.method.name().to_string(), m.error.to_degrees()))
                .collect(),
            karcher_iterations: iterations(MeanMethod::Karcher),
            median_iterations: iterations(MeanMethod::Median),
            frames: (0..self.frame_count())
                .map(|i| {
                    let f = self.frame(i);
                    FrameEntry {
                        index: i,
                        stage: f.stage.name(),
                        iteration: f.iteration,
                    }
                })
                .collect(),
        }
    }
}

/// manifest.json of `mean`.
#[derive(Serialize, Debug)]
pub struct MeanManifest {
    /// "mean".
    pub mode: &'static str,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// The rotation estimated, row-major.
    pub truth: [[f64; 3]; 3],
    /// Tangent-space standard deviation per axis, degrees.
    pub noise_deg: f64,
    /// The generator's seed.
    pub seed: u64,
    /// K, how many estimates are outliers.
    pub outlier_count: usize,
    /// Every estimate, row-major.
    pub samples: Vec<[[f64; 3]; 3]>,
    /// Indices into `samples` of the outliers.
    pub outliers: Vec<usize>,
    /// The methods drawn, in order.
    pub methods: Vec<String>,
    /// Per method, its mean.
    pub means: BTreeMap<String, [[f64; 3]; 3]>,
    /// Per method, d_R(truth, mean) in degrees.
    pub errors_deg: BTreeMap<String, f64>,
    /// Manton's iterates from the matrix mean on, when karcher was chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub karcher_iterations: Option<Vec<IterationEntry>>,
    /// Weiszfeld's iterates, when median was chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub median_iterations: Option<Vec<IterationEntry>>,
    /// What each frame shows.
    pub frames: Vec<FrameEntry>,
}

/// One iterate of an iterative mean.
#[derive(Serialize, Debug)]
pub struct IterationEntry {
    /// The iterate, row-major.
    pub rotation: [[f64; 3]; 3],
    /// |r| of the step computed at this iterate, radians.
    pub step_norm: f64,
    /// d_R(truth, iterate), degrees.
    pub error_deg: f64,
}

/// What one frame shows.
#[derive(Serialize, Debug)]
pub struct FrameEntry {
    /// The frame number (frame_NNNN.png).
    pub index: usize,
    /// direct, karcher, median or final.
    pub stage: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// In an iterative stage, the index of the iterate shown.
    pub iteration: Option<usize>,
}

/// Noise levels of a sweep: `levels` from 0 to the largest.
pub const SWEEP_LEVELS: usize = 31;
/// Sample sets averaged per noise level (seeds seed, seed + 1, ...).
pub const SWEEP_TRIALS: usize = 8;

/// Each method's error against the noise level: at noise level sigma_l (degrees, evenly from 0
/// to the sweep's maximum), the mean over [`SWEEP_TRIALS`] sample sets (seeds seed + t, the same
/// at every level, so the curves are smooth in sigma) of d_R(truth, mean) in degrees. A level
/// where some trial's mean does not exist or does not converge has no value (`None`).
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseSweep {
    /// The samples' parameters (noise_deg is replaced by each level).
    pub params: MeanParams,
    /// sigma_l, degrees.
    pub levels_deg: Vec<f64>,
    /// Per method (params order), per level, the mean error in degrees.
    pub errors_deg: Vec<Vec<Option<f64>>>,
}

impl NoiseSweep {
    /// Sweeps the noise from 0 to `max_noise_deg` (> 0) over [`SWEEP_LEVELS`] levels.
    pub fn new(params: MeanParams, max_noise_deg: f64) -> Result<Self> {
        if !(max_noise_deg.is_finite() && max_noise_deg > 0.0) {
            return Err(Error::input(format!(
                "--sweep {max_noise_deg}: give the largest noise level in degrees, > 0"
            )));
        }
        let levels_deg: Vec<f64> = (0..SWEEP_LEVELS)
            .map(|l| max_noise_deg * l as f64 / (SWEEP_LEVELS - 1) as f64)
            .collect();
        let mut errors_deg = vec![vec![None; SWEEP_LEVELS]; params.methods.len()];
        for (l, &noise) in levels_deg.iter().enumerate() {
            let mut sums = vec![Some(0.0); params.methods.len()];
            for t in 0..SWEEP_TRIALS {
                let set = noisy_samples(
                    &params.truth,
                    params.samples,
                    noise.to_radians(),
                    params.outliers,
                    params.seed.wrapping_add(t as u64),
                )?;
                let rotations = set.rotations();
                for (m, &method) in params.methods.iter().enumerate() {
                    let error = method
                        .mean(&rotations, None, &iterative_options(method))
                        .ok()
                        .map(|r| geodesic(&params.truth, &r).to_degrees());
                    sums[m] = sums[m].zip(error).map(|(a, b)| a + b);
                }
            }
            for (m, sum) in sums.into_iter().enumerate() {
                errors_deg[m][l] = sum.map(|s| s / SWEEP_TRIALS as f64);
            }
        }
        Ok(NoiseSweep {
            params,
            levels_deg,
            errors_deg,
        })
    }

    /// The largest noise level, degrees.
    pub fn max_noise_deg(&self) -> f64 {
        *self.levels_deg.last().unwrap_or(&0.0)
    }

    /// The noise level shown at frame `index` of `count`: evenly from 0 to the maximum (a single
    /// frame shows the maximum).
    pub fn noise_at(&self, index: usize, count: usize) -> f64 {
        if count <= 1 {
            return self.max_noise_deg();
        }
        self.max_noise_deg() * super::frame_lambda(index, count)
    }

    /// The manifest of the sweep.
    pub fn manifest(&self, size: (u32, u32), frames: usize) -> SweepManifest {
        SweepManifest {
            mode: "mean-sweep",
            width: size.0,
            height: size.1,
            truth: row_major(&self.params.truth),
            samples: self.params.samples,
            outlier_count: self.params.outliers,
            seed: self.params.seed,
            trials: SWEEP_TRIALS,
            noise_levels_deg: self.levels_deg.clone(),
            errors_deg: self
                .params
                .methods
                .iter()
                .zip(&self.errors_deg)
                .map(|(m, e)| (m.name().to_string(), e.clone()))
                .collect(),
            frame_noise_deg: (0..frames).map(|i| self.noise_at(i, frames)).collect(),
        }
    }
}

/// manifest.json of `mean --sweep`.
#[derive(Serialize, Debug)]
pub struct SweepManifest {
    /// "mean-sweep".
    pub mode: &'static str,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// The rotation estimated, row-major.
    pub truth: [[f64; 3]; 3],
    /// N, estimates per set.
    pub samples: usize,
    /// K, outliers per set.
    pub outlier_count: usize,
    /// The seed of the first set.
    pub seed: u64,
    /// Sample sets averaged per level (seeds seed .. seed + trials - 1).
    pub trials: usize,
    /// The noise levels sigma_l, degrees.
    pub noise_levels_deg: Vec<f64>,
    /// Per method, per level, the mean geodesic error in degrees (null where a mean failed).
    pub errors_deg: BTreeMap<String, Vec<Option<f64>>>,
    /// The noise level each frame shows (its samples drawn with `seed`).
    pub frame_noise_deg: Vec<f64>,
}
