//! Averaging n rotations R_1 .. R_n with optional weights w_i >= 0 (the lecture's "Filtering in
//! SO(3)"): the naive means of each representation, the chordal L2 mean (projected matrix mean,
//! equal to Markley's quaternion eigenvector mean), the Frechet/Karcher mean (geodesic L2) by
//! Manton's algorithm, and the geodesic L1 median by Weiszfeld's algorithm.
//!
//! Every function normalises the weights to sum 1 (unweighted: w_i = 1 / n), so integer weights
//! give the same mean as repeating samples. Empty input, a weight count that differs from the
//! sample count, a negative or non-finite weight, a zero total weight or a non-finite rotation
//! are [`Error::input`](crate::Error::input).
//!
//! | function | minimises / computes |
//! |----------|----------------------|
//! | [`euler_mean`] | Rx(mean alpha) Ry(mean beta) Rz(mean gamma) |
//! | [`axis_angle_mean`] | exp(sum w_i log R_i), argmin sum w_i d_H(R, R_i)^2 (geometric mean) |
//! | [`matrix_mean`] | proj_SO(3)(sum w_i R_i), argmin sum w_i d_F(R, R_i)^2 (chordal L2) |
//! | [`quaternion_mean`] | normalised sum w_i q_i, signs aligned to q_1 |
//! | [`markley_mean`] | top eigenvector of sum w_i q_i q_i^T (= chordal L2) |
//! | [`karcher_mean`] | argmin sum w_i d_R(R, R_i)^2 (Frechet/Karcher), with iterates |
//! | [`geodesic_median`] | argmin sum w_i d_R(R, R_i) (L1), with iterates |

use nalgebra::{Matrix3, Matrix4, Quaternion, Rotation3, SymmetricEigen, UnitQuaternion, Vector3, Vector4};

use super::euler::{from_euler_xyz, to_euler_xyz};
use super::maps::{exp, log};
use super::project::{Projection, project_to_so3};
use super::quat::to_quaternion as canonical_quaternion;
use crate::{Error, Result};
use relative_logs::{QuaternionSamples, TangentView};
use wide::{CmpLt, f64x4};

mod relative_logs;

/// Stopping rule of the iterative means.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterativeOptions {
    /// Stop when the tangent step |r| (radians) falls below this.
    pub tol: f64,
    /// Give up, with an error, after this many updates.
    pub max_iters: usize,
}

impl Default for IterativeOptions {
    /// tol = 1e-12 rad, max_iters = 100 for the Karcher mean. The median converges linearly and
    /// may need more (see [`geodesic_median`]).
    fn default() -> Self {
        IterativeOptions {
            tol: 1e-12,
            max_iters: 100,
        }
    }
}

/// The result of an iterative mean: the estimate and how it got there, for animation.
#[derive(Clone, Debug, PartialEq)]
pub struct IterativeMean {
    /// The converged estimate, the last entry of `iterates`.
    pub rotation: Rotation3<f64>,
    /// Every estimate from the start (index 0, the projected matrix mean) to the result.
    pub iterates: Vec<Rotation3<f64>>,
    /// `step_norms[k]` = |r| of the step computed at `iterates[k]` (radians); the last is below
    /// `tol` (or zero when the median stopped at a sample by its optimality condition).
    pub step_norms: Vec<f64>,
}

impl IterativeMean {
    /// The number of updates R <- R exp(r) that were taken.
    pub fn iterations(&self) -> usize {
        self.iterates.len() - 1
    }
}

/// The averaging methods by name, for the `mean` command and its manifest (`means.<name>`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MeanMethod {
    /// [`euler_mean`].
    Euler,
    /// [`axis_angle_mean`].
    AxisAngle,
    /// [`matrix_mean`].
    Matrix,
    /// [`quaternion_mean`].
    Quaternion,
    /// [`markley_mean`].
    Markley,
    /// [`karcher_mean`].
    Karcher,
    /// [`geodesic_median`].
    Median,
}

impl MeanMethod {
    /// Every method, naive ones first.
    pub fn all() -> [MeanMethod; 7] {
        [
            MeanMethod::Euler,
            MeanMethod::AxisAngle,
            MeanMethod::Matrix,
            MeanMethod::Quaternion,
            MeanMethod::Markley,
            MeanMethod::Karcher,
            MeanMethod::Median,
        ]
    }

    /// The command-line and manifest name.
    pub fn name(self) -> &'static str {
        match self {
            MeanMethod::Euler => "euler",
            MeanMethod::AxisAngle => "axis-angle",
            MeanMethod::Matrix => "matrix",
            MeanMethod::Quaternion => "quaternion",
            MeanMethod::Markley => "markley",
            MeanMethod::Karcher => "karcher",
            MeanMethod::Median => "median",
        }
    }

    /// The mean of `samples` by this method (iterative ones with `options`, iterates dropped).
    pub fn mean(
        self,
        samples: &[Rotation3<f64>],
        weights: Option<&[f64]>,
        options: &IterativeOptions,
    ) -> Result<Rotation3<f64>> {
        match self {
            MeanMethod::Euler => euler_mean(samples, weights),
            MeanMethod::AxisAngle => axis_angle_mean(samples, weights),
            MeanMethod::Matrix => matrix_mean(samples, weights),
            MeanMethod::Quaternion => quaternion_mean(samples, weights),
            MeanMethod::Markley => markley_mean(samples, weights),
            MeanMethod::Karcher => karcher_mean(samples, weights, options).map(|m| m.rotation),
            MeanMethod::Median => geodesic_median(samples, weights, options).map(|m| m.rotation),
        }
    }
}

/// The weights normalised to sum 1, after checking samples and weights.
fn normalised_weights(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Vec<f64>> {
    if samples.is_empty() {
        return Err(Error::input(
            "cannot average zero rotations: give at least one sample",
        ));
    }
    if let Some(bad) = samples
        .iter()
        .position(|r| r.matrix().iter().any(|x| !x.is_finite()))
    {
        return Err(Error::input(format!("sample {bad} has a non-finite entry")));
    }
    let n = samples.len();
    let Some(weights) = weights else {
        return Ok(vec![1.0 / n as f64; n]);
    };
    if weights.len() != n {
        return Err(Error::input(format!(
            "{} weights for {n} samples: give one weight per sample",
            weights.len()
        )));
    }
    if let Some(bad) = weights.iter().position(|w| !w.is_finite() || *w < 0.0) {
        return Err(Error::input(format!(
            "weight {bad} is {}: weights must be finite and >= 0",
            weights[bad]
        )));
    }
    let total: f64 = weights.iter().sum();
    if total <= 0.0 {
        return Err(Error::input(
            "the weights sum to zero: give at least one positive weight",
        ));
    }
    Ok(weights.iter().map(|w| w / total).collect())
}

/// The lecture's Euler-angle mean, (sum w_i alpha_i, sum w_i beta_i, sum w_i gamma_i) turned back
/// into R = Rx(alpha) Ry(beta) Rz(gamma). It depends on the frame and wraps badly: angles near
/// +-pi average to about 0. Shown as the method not to use.
pub fn euler_mean(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Rotation3<f64>> {
    let w = normalised_weights(samples, weights)?;
    let mean = samples.iter().zip(&w).fold(Vector3::zeros(), |acc, (r, wi)| {
        acc + Vector3::from(to_euler_xyz(r)) * *wi
    });
    Ok(from_euler_xyz(mean.x, mean.y, mean.z))
}

/// The geometric mean of the lecture, the average of the angle-axis vectors,
///
/// ```text
/// R = exp(sum w_i log R_i)
/// ```
///
/// the minimiser of sum w_i d_H(R, R_i)^2. Close to the Karcher mean when the mean is near I;
/// far from it when samples straddle the angle pi, where log wraps.
pub fn axis_angle_mean(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Rotation3<f64>> {
    let w = normalised_weights(samples, weights)?;
    let mean = samples
        .iter()
        .zip(&w)
        .fold(Vector3::zeros(), |acc, (r, wi)| acc + log(r) * *wi);
    Ok(exp(&mean))
}

/// The projected matrix mean (chordal L2 mean), the minimiser of sum w_i ||R - R_i||_F^2:
///
/// ```text
/// R = proj_SO(3)(M),   M = sum w_i R_i,   proj(M) = U diag(1, 1, det(U V^T)) V^T,  M = U S V^T
/// ```
///
/// Errors when M has rank below 2 (for example two rotations pi apart about one axis): then
/// every rotation in a circle minimises and there is no mean to report.
pub fn matrix_mean(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Rotation3<f64>> {
    let w = normalised_weights(samples, weights)?;
    let Projection {
        rotation,
        singular_values,
        degenerate,
        ..
    } = project_to_so3(&weighted_matrix_sum(samples, &w));
    if degenerate {
        return Err(Error::input(format!(
            "the matrix mean is not unique: the averaged matrix has singular values {:.3e}, {:.3e}, \
             {:.3e} (rank below 2); the samples are spread symmetrically",
            singular_values[0], singular_values[1], singular_values[2]
        )));
    }
    Ok(rotation)
}

/// M = sum w_i R_i.
fn weighted_matrix_sum(samples: &[Rotation3<f64>], w: &[f64]) -> Matrix3<f64> {
    samples
        .iter()
        .zip(w)
        .fold(Matrix3::zeros(), |acc, (r, wi)| acc + r.matrix() * *wi)
}

/// The lecture's quaternion mean: the normalised weighted sum of the quaternions, each sign
/// chosen so that q_i . q_1 >= 0 (q_1 the canonical quaternion of the first sample):
///
/// ```text
/// q = sum w_i s_i q_i / |sum w_i s_i q_i|,   s_i = sign(q_1 . q_i)
/// ```
///
/// The rotation does not depend on the sign of q_1. Errors when the sum vanishes.
pub fn quaternion_mean(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Rotation3<f64>> {
    let w = normalised_weights(samples, weights)?;
    let first = canonical_quaternion(&samples[0]).into_inner().coords;
    let sum = samples.iter().zip(&w).fold(Vector4::zeros(), |acc, (r, wi)| {
        let q = canonical_quaternion(r).into_inner().coords;
        let sign = if q.dot(&first) < 0.0 { -1.0 } else { 1.0 };
        acc + q * (sign * wi)
    });
    let norm = sum.norm();
    if norm <= 1e-12 {
        return Err(Error::input(
            "the sign-aligned quaternions sum to zero: their mean is undefined",
        ));
    }
    Ok(UnitQuaternion::new_unchecked(Quaternion::from(sum / norm)).to_rotation_matrix())
}

/// Markley's quaternion mean (Markley, Cheng, Crassidis, Oshman, "Averaging quaternions",
/// J. Guidance 2007), the unit eigenvector of the largest eigenvalue of
///
/// ```text
/// M = sum w_i q_i q_i^T   (4 x 4)
/// ```
///
/// which is sign-invariant and equals the chordal L2 [`matrix_mean`], since
/// ||R(p) - R(q)||_F^2 = 8 (1 - (p . q)^2). It is SciPy's `Rotation.mean()`. Errors when the top
/// eigenvalue is repeated (the mean is not unique).
pub fn markley_mean(samples: &[Rotation3<f64>], weights: Option<&[f64]>) -> Result<Rotation3<f64>> {
    let w = normalised_weights(samples, weights)?;
    let m = samples.iter().zip(&w).fold(Matrix4::zeros(), |acc, (r, wi)| {
        let q = canonical_quaternion(r).into_inner().coords;
        acc + q * q.transpose() * *wi
    });
    let eigen = SymmetricEigen::new(m);
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&i, &j| eigen.eigenvalues[j].total_cmp(&eigen.eigenvalues[i]));
    let (top, second) = (eigen.eigenvalues[order[0]], eigen.eigenvalues[order[1]]);
    if top - second < 1e-12 {
        return Err(Error::input(format!(
            "Markley's mean is not unique: the top eigenvalues {top:.3e} and {second:.3e} coincide; \
             the samples are spread symmetrically"
        )));
    }
    let q = eigen.eigenvectors.column(order[0]).into_owned();
    Ok(UnitQuaternion::from_quaternion(Quaternion::from(q)).to_rotation_matrix())
}

/// The Frechet/Karcher mean, the minimiser of the sum of squared geodesic distances
///
/// ```text
/// argmin_R sum w_i d_R(R, R_i)^2
/// ```
///
/// by Manton's algorithm (J. H. Manton, "A globally convergent numerical algorithm for computing
/// the centre of mass on compact Lie groups", ICARCV 2004), starting at the projected matrix mean:
///
/// ```text
/// r = sum w_i log(R^T R_i)      (the lecture writes the unnormalised sum; with w_i = 1/n this is
///                                the tangent-space mean, the gradient step of unit length)
/// stop if |r| < tol,  else R <- R exp(r)
/// ```
///
/// At the result the first-order condition sum w_i log(R^T R_i) = 0 holds to `tol`. Returns every
/// iterate; an error (not a silently capped answer) when `max_iters` updates did not reach
/// `tol`. Manton's step converges when the samples lie in a geodesic ball of radius below pi / 2.
pub fn karcher_mean(
    samples: &[Rotation3<f64>],
    weights: Option<&[f64]>,
    options: &IterativeOptions,
) -> Result<IterativeMean> {
    iterate_in_tangent_space("Karcher mean", samples, weights, options, |view| {
        // sum w_i log(R^T R_i), log = vector numerator / denominator.
        let (mut lanes, mut rest) = ([f64x4::ZERO; 3], Vector3::zeros());
        view.for_each(
            |p| {
                let k = p.numerator * p.weight / p.denominator;
                for (sum, v) in lanes.iter_mut().zip(&p.vector) {
                    *sum += *v * k;
                }
            },
            |p, wi| rest += p.vector * (p.numerator * wi / p.denominator),
        );
        Step::Move(Vector3::from(lanes.map(|l| l.reduce_add())) + rest)
    })
}

/// What one iteration of a tangent-space method decided.
enum Step {
    /// Take R <- R exp(step).
    Move(Vector3<f64>),
    /// R satisfies the optimality condition already (the median at a sample).
    Optimal,
}

/// The shared loop of Manton's and Weiszfeld's algorithms: start at the projected matrix mean,
/// ask `step` for the tangent update at R, stop when it is below `tol`, error after `max_iters`.
fn iterate_in_tangent_space(
    what: &str,
    samples: &[Rotation3<f64>],
    weights: Option<&[f64]>,
    options: &IterativeOptions,
    mut step: impl FnMut(&TangentView) -> Step,
) -> Result<IterativeMean> {
    if !(options.tol > 0.0 && options.tol.is_finite()) {
        return Err(Error::input(format!(
            "the tolerance must be > 0, got {}",
            options.tol
        )));
    }
    let w = normalised_weights(samples, weights)?;
    // A degenerate matrix mean still gives a rotation, a fine place to start from.
    let mut r = project_to_so3(&weighted_matrix_sum(samples, &w)).rotation;
    let quaternions = QuaternionSamples::new(samples, w);
    let mut iterates = Vec::with_capacity(16);
    let mut step_norms = Vec::with_capacity(16);
    iterates.push(r);
    loop {
        let delta = match step(&quaternions.at(&r)) {
            Step::Optimal => {
                step_norms.push(0.0);
                break;
            }
            Step::Move(delta) => delta,
        };
        let norm = delta.norm();
        step_norms.push(norm);
        if norm < options.tol {
            break;
        }
        if iterates.len() > options.max_iters {
            return Err(Error::input(format!(
                "the {what} did not converge in {} iterations: the last step was {norm:.3e} rad, \
                 above the tolerance {:.1e}; raise the iteration limit or the tolerance (samples \
                 spread over more than a hemisphere may have no unique mean)",
                options.max_iters, options.tol
            )));
        }
        r *= exp(&delta);
        iterates.push(r);
    }
    Ok(IterativeMean {
        rotation: r,
        iterates,
        step_norms,
    })
}

/// The geodesic L1 median, the minimiser of the sum of geodesic distances
///
/// ```text
/// argmin_R sum w_i d_R(R, R_i)
/// ```
///
/// by Weiszfeld's algorithm on SO(3) (Hartley, Aftab, Trumpf, "L1 rotation averaging using the
/// Weiszfeld algorithm", CVPR 2011), starting at the projected matrix mean:
///
/// ```text
/// v_i = log(R^T R_i),  d_i = |v_i|
/// r = sum w_i v_i / d_i  /  sum w_i / d_i,   R <- R exp(r),   stop if |r| < tol
/// ```
///
/// Samples within `tol` of R count as coincident with it (weight eta) and are left out of both
/// sums; then R is already optimal when |sum w_i v_i / d_i| <= eta (the subgradient contains 0),
/// and otherwise the step is shortened by (1 - eta / |sum w_i v_i / d_i|), Vardi and Zhang's
/// modification ("The multivariate L1-median and associated data depth", PNAS 2000), so the
/// iteration neither divides by zero nor sticks at a sample that is not the median. At the
/// result sum w_i v_i / d_i ~ 0. Weiszfeld converges linearly: allow a few hundred iterations
/// for tol = 1e-12.
pub fn geodesic_median(
    samples: &[Rotation3<f64>],
    weights: Option<&[f64]>,
    options: &IterativeOptions,
) -> Result<IterativeMean> {
    let coincident = options.tol;
    iterate_in_tangent_space("geodesic median", samples, weights, options, |view| {
        // log = v n / m, d_i = |log| = s n / m with s = |v|: one division r = w_i / (s n)
        // gives both w_i / d_i = m r and w_i log / d_i = v n r. A sample closer than
        // `coincident` (s n < coincident m) adds its weight to eta instead.
        let tol = f64x4::splat(coincident);
        let mut lanes = ([f64x4::ZERO; 3], f64x4::ZERO, f64x4::ZERO);
        let (mut pull, mut inverse_distances, mut eta) = (Vector3::zeros(), 0.0, 0.0);
        view.for_each(
            |p| {
                let [x, y, z] = p.vector;
                let s = (x * x + y * y + z * z).sqrt();
                let near = (s * p.numerator).cmp_lt(tol * p.denominator);
                let r = near.blend(f64x4::ZERO, p.weight / (s * p.numerator));
                let (sums, inverse, coincident_weight) = &mut lanes;
                for (sum, v) in sums.iter_mut().zip(&p.vector) {
                    *sum += *v * (p.numerator * r);
                }
                *inverse += p.denominator * r;
                *coincident_weight += near.blend(p.weight, f64x4::ZERO);
            },
            |p, wi| {
                let s = p.vector.norm();
                if s * p.numerator < coincident * p.denominator {
                    eta += wi;
                } else {
                    let r = wi / (s * p.numerator);
                    pull += p.vector * (p.numerator * r);
                    inverse_distances += p.denominator * r;
                }
            },
        );
        let (sums, inverse, coincident_weight) = lanes;
        pull += Vector3::from(sums.map(|l| l.reduce_add()));
        inverse_distances += inverse.reduce_add();
        eta += coincident_weight.reduce_add();
        if inverse_distances == 0.0 {
            return Step::Optimal; // every sample coincides with R
        }
        let weiszfeld = pull / inverse_distances;
        if eta == 0.0 {
            return Step::Move(weiszfeld);
        }
        let pull_norm = pull.norm();
        if pull_norm <= eta {
            Step::Optimal
        } else {
            Step::Move(weiszfeld * (1.0 - eta / pull_norm))
        }
    })
}
