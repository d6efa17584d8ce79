//! Dense samples of one method's curve for trails and plot curves: an adaptive grid in l, fine
//! enough that consecutive samples are at most [`MAX_SAMPLE_STEP`] apart in SO(3) (so a trail is
//! a smooth curve on the sphere, never a chord through it) and split into continuous pieces at
//! the curve's jumps. Independent of the frame count.

use super::reference::Reference;
use crate::so3::interp::{Interpolation, JUMP_WINDOW, Jump};
use crate::so3::maps::{angle, log};
use crate::so3::metrics::geodesic;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};

/// Uniform samples of l in [0, 1] the grid starts from (more where the curve moves fast).
pub const BASE_SAMPLES: usize = 240;

/// The largest angle (radians, 1 degree) between consecutive samples of a piece; intervals that
/// turn more are halved, down to [`MIN_SAMPLE_SPACING`].
pub const MAX_SAMPLE_STEP: f64 = std::f64::consts::PI / 180.0;

/// The smallest spacing in l the grid refines to.
pub const MIN_SAMPLE_SPACING: f64 = 1e-7;

/// At most this many samples per curve (a 20-turn winding needs about 8,000).
pub const MAX_SAMPLES: usize = 50_000;

/// One dense sample: everything a trail or a plot curve shows at one l.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    pub lambda: f64,
    /// Index of the continuous piece: 0 until the first jump, then 1, ...
    pub piece: usize,
    pub rotation: Rotation3<f64>,
    /// Angular speed (rad per unit l); None where the curve is not differentiable.
    pub speed: Option<f64>,
    /// Distance (rad) to the reference geodesic as a set.
    pub distance_to_geodesic: f64,
    /// mu* - l, the signed lag along the geodesic (ahead > 0); None where undefined.
    pub slerp_lag: Option<f64>,
    /// d_R(R(l), SLERP(l)), radians.
    pub distance_to_slerp: f64,
    /// Angle turned since l = 0 (rad): the trapezoid integral of the speed (a jump adds nothing).
    pub angle_turned: f64,
    /// d_R to R1 and to R2, radians.
    pub distance_to_ends: [f64; 2],
    /// The principal log of the rotation, |w| <= pi: the point in the angle-axis ball.
    pub ball: Vector3<f64>,
    /// The unit quaternion, continuous along the curve ([`Interpolation::quaternion_at`]).
    pub quaternion: UnitQuaternion<f64>,
}

/// The adaptive grid of l for `interpolation` with its `jumps`: (l, piece) pairs, sorted. Each
/// piece is sampled up to JUMP_WINDOW of its jump ends (the one-sided limits).
pub fn grid(interpolation: &Interpolation, jumps: &[Jump]) -> Vec<(f64, usize)> {
    let mut bounds = vec![0.0];
    for jump in jumps {
        bounds.push(jump.lambda);
    }
    bounds.push(1.0);
    let mut out = Vec::new();
    for (piece, pair) in bounds.windows(2).enumerate() {
        let a = if piece == 0 {
            pair[0]
        } else {
            pair[0] + JUMP_WINDOW
        };
        let b = if piece + 2 == bounds.len() {
            pair[1]
        } else {
            pair[1] - JUMP_WINDOW
        };
        let count = ((b - a) * BASE_SAMPLES as f64).ceil().max(8.0) as usize;
        let mut piece_grid: Vec<f64> = (0..=count)
            .map(|k| a + (b - a) * k as f64 / count as f64)
            .collect();
        refine(interpolation, &mut piece_grid);
        out.extend(piece_grid.into_iter().map(|l| (l, piece)));
    }
    out
}

/// Halves every interval of `lambdas` whose ends are more than [`MAX_SAMPLE_STEP`] apart in
/// SO(3), repeatedly, until none is or the spacing reaches [`MIN_SAMPLE_SPACING`] (or the grid
/// [`MAX_SAMPLES`]).
fn refine(interpolation: &Interpolation, lambdas: &mut Vec<f64>) {
    let mut rotations: Vec<Rotation3<f64>> = lambdas.iter().map(|&l| interpolation.at(l)).collect();
    loop {
        let mut refined = Vec::with_capacity(lambdas.len() * 2);
        let mut refined_rotations = Vec::with_capacity(lambdas.len() * 2);
        let mut changed = false;
        for k in 0..lambdas.len() {
            refined.push(lambdas[k]);
            refined_rotations.push(rotations[k]);
            if k + 1 == lambdas.len() {
                break;
            }
            let (a, b) = (lambdas[k], lambdas[k + 1]);
            let step = angle(&(rotations[k].inverse() * rotations[k + 1]));
            if step > MAX_SAMPLE_STEP
                && b - a > 2.0 * MIN_SAMPLE_SPACING
                && lambdas.len() + refined.len() < MAX_SAMPLES
            {
                let mid = 0.5 * (a + b);
                refined.push(mid);
                refined_rotations.push(interpolation.at(mid));
                changed = true;
            }
        }
        *lambdas = refined;
        rotations = refined_rotations;
        if !changed {
            return;
        }
    }
}

/// The samples of `interpolation` on `grid`, measured against `reference`.
pub fn samples(interpolation: &Interpolation, reference: &Reference, grid: &[(f64, usize)]) -> Vec<Sample> {
    let (r1, r2) = (interpolation.start(), interpolation.end());
    let mut out: Vec<Sample> = Vec::with_capacity(grid.len());
    for &(lambda, piece) in grid {
        let rotation = interpolation.at(lambda);
        let speed = interpolation.angular_speed(lambda);
        let previous = out.last();
        let angle_turned = previous.map_or(0.0, |p| {
            let same_piece = p.piece == piece;
            let mean_speed = 0.5 * (p.speed.unwrap_or(0.0) + speed.unwrap_or(0.0));
            p.angle_turned
                + if same_piece {
                    mean_speed * (lambda - p.lambda)
                } else {
                    0.0
                }
        });
        let closest = reference.closest(&rotation, lambda, previous.map(|p| (p.lambda, p.slerp_lag)));
        out.push(Sample {
            lambda,
            piece,
            speed,
            distance_to_geodesic: closest.distance,
            slerp_lag: closest.lag,
            distance_to_slerp: interpolation.distance_to_slerp_at_same_lambda(lambda),
            angle_turned,
            distance_to_ends: [geodesic(&rotation, r1), geodesic(&rotation, r2)],
            ball: log(&rotation),
            quaternion: interpolation.quaternion_at(lambda),
            rotation,
        });
    }
    out
}

/// The index of the last sample with l <= `lambda` (0 if none).
pub fn last_at_or_below(samples: &[Sample], lambda: f64) -> usize {
    samples.partition_point(|s| s.lambda <= lambda).saturating_sub(1)
}
