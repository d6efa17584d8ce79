//! The Jacobian solvers: Newton / Gauss-Newton, the Jacobian transpose and damped least squares.
//!
//! All three linearise e(x + dx) ~ e(x) + J dx, with J the Jacobian of the residual:
//! the position rows are the forward-kinematics Jacobian, the orientation rows (with an orientation
//! target) w J_r(log(R_t^T R_e))^-1 J_o, because log(R_t^T R_e exp(hat d)) ~ log(R_t^T R_e) + J_r^-1 d.

use nalgebra::{DMatrix, DVector, Dyn, Matrix3, SVD};

use crate::chain::model::Parameterisation;
use crate::chain::solvers::{Candidate, Proposal, SolverState, TransposeStep};
use crate::so3::maps::right_jacobian_inverse;

/// A step shorter than this (in parameter units) counts as no step: the state is stationary.
const NO_STEP: f64 = 1e-14;

/// Newton halves its step at most this many times looking for a decrease of ||e||.
const LINE_SEARCH_HALVINGS: usize = 30;

/// Newton scales a longer step down to this length (radians / metres) before its line search.
const MAX_NEWTON_STEP: f64 = 1.0;

/// Damped least squares multiplies lambda by 4 at most until it exceeds this.
const MAX_DAMPING: f64 = 1e6;

/// The smallest lambda damped least squares goes down to.
const MIN_DAMPING: f64 = 1e-12;

/// The Jacobian of the residual e at the state's configuration (3 or 6 rows).
fn residual_jacobian(state: &SolverState<'_>) -> DMatrix<f64> {
    let with_orientation = state.residual.rotation.is_some();
    let mut jac = state.chain.jacobian_unchecked(
        &state.config,
        &state.pose,
        state.options.jacobian,
        with_orientation,
    );
    if let Some(rotation_error) = state.residual.rotation {
        let inverse = right_jacobian_inverse(&rotation_error);
        // At exactly pi the closed form of J_r^-1 is 0/0; the identity keeps the direction usable.
        let inverse = if inverse.iter().all(|c| c.is_finite()) {
            inverse
        } else {
            Matrix3::identity()
        };
        let rows = inverse * state.options.orientation_weight * jac.fixed_rows::<3>(3);
        jac.fixed_rows_mut::<3>(3).copy_from(&rows);
    }
    jac
}

/// The thin SVD J = U S V^T of the Jacobian. For the usual 3 x P position Jacobian (P >= 3) it goes
/// through the factorisation J = L Q^T (L 3 x 3 lower triangular, the columns of Q orthonormal, by
/// Gram-Schmidt on the three rows of J, each orthogonalised twice) and the SVD of the small factor:
///
/// ```text
/// L = U_L S V_L^T   =>   J = U_L S (Q V_L)^T,   so U = U_L and V = Q V_L
/// ```
///
/// Both steps are backward stable ("twice is enough" for Gram-Schmidt), so this is as accurate as a
/// direct SVD of J and several times cheaper: only a fixed-size 3 x 3 matrix is diagonalised. Other
/// shapes use the direct SVD.
fn jacobian_svd(jac: &DMatrix<f64>) -> SVD<f64, Dyn, Dyn> {
    let (rows, cols) = jac.shape();
    if rows != 3 || cols < 3 {
        return jac.clone().svd_unordered(true, true);
    }
    let (l, q) = lq_of_rows(jac);
    let small = l.svd_unordered(true, true);
    let (Some(u_l), Some(v_t_l)) = (small.u, small.v_t) else {
        return jac.clone().svd_unordered(true, true);
    };
    let u = DMatrix::from_iterator(3, 3, u_l.iter().copied());
    // V^T = (Q V_L)^T = V_L^T Q^T, row i: sum_k (V_L^T)_ik q_k.
    let v_t = DMatrix::from_fn(3, cols, |i, j| (0..3).map(|k| v_t_l[(i, k)] * q[(j, k)]).sum());
    SVD {
        u: Some(u),
        v_t: Some(v_t),
        singular_values: DVector::from_iterator(3, small.singular_values.iter().copied()),
    }
}

/// Removes from column `k` of `q` its components along columns 0 .. k-1 (twice), adding the
/// coefficients to row `k` of `l` when given.
fn orthogonalise_column(q: &mut DMatrix<f64>, k: usize, mut l: Option<&mut Matrix3<f64>>) {
    for _ in 0..2 {
        for j in 0..k {
            let c = q.column(j).dot(&q.column(k));
            if let Some(l) = l.as_deref_mut() {
                l[(k, j)] += c;
            }
            for i in 0..q.nrows() {
                let t = q[(i, j)];
                q[(i, k)] -= c * t;
            }
        }
    }
}

/// J = L Q^T for a 3 x P matrix J (P >= 3): L lower triangular, Q with 3 orthonormal columns. A row
/// that depends on the earlier ones (to 1e-13 of the largest entry) gets L_kk = 0 and a unit vector
/// orthogonal to the earlier columns as its column of Q, so Q stays orthonormal.
fn lq_of_rows(jac: &DMatrix<f64>) -> (Matrix3<f64>, DMatrix<f64>) {
    let p = jac.ncols();
    let negligible = 1e-13 * jac.amax();
    let mut q = DMatrix::zeros(p, 3);
    let mut l = Matrix3::zeros();
    for k in 0..3 {
        for i in 0..p {
            q[(i, k)] = jac[(k, i)];
        }
        orthogonalise_column(&mut q, k, Some(&mut l));
        let mut norm = q.column(k).norm();
        if norm > negligible && norm > 0.0 {
            l[(k, k)] = norm;
        } else {
            // Complete the basis with the coordinate axis farthest from the earlier columns.
            let axis = (0..p)
                .max_by(|&a, &b| {
                    let off = |i: usize| 1.0 - (0..k).map(|j| q[(i, j)] * q[(i, j)]).sum::<f64>();
                    off(a).total_cmp(&off(b))
                })
                .unwrap_or(0);
            q.column_mut(k).fill(0.0);
            q[(axis, k)] = 1.0;
            orthogonalise_column(&mut q, k, None);
            norm = q.column(k).norm();
        }
        q.column_mut(k).unscale_mut(norm);
    }
    (l, q)
}

/// sum_i f(sigma_i) (u_i . e) v_i over the singular triplets of J: with f(s) = 1/s the pseudo-inverse
/// J^+ e, with f(s) = s / (s^2 + lambda^2) the damped solution J^T (J J^T + lambda^2 I)^-1 e.
fn filtered_solve(
    svd: &SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    e: &DVector<f64>,
    f: impl Fn(f64) -> f64,
) -> DVector<f64> {
    let (Some(u), Some(v_t)) = (&svd.u, &svd.v_t) else {
        return DVector::zeros(0);
    };
    let mut dx = DVector::zeros(v_t.ncols());
    for (i, &sigma) in svd.singular_values.iter().enumerate() {
        let weight = f(sigma) * u.column(i).dot(e);
        if weight != 0.0 {
            for (d, v) in dx.iter_mut().zip(v_t.row(i).iter()) {
                *d += weight * v;
            }
        }
    }
    dx
}

/// The smallest and largest singular values.
fn extreme_singular_values(singular_values: &DVector<f64>) -> (f64, f64) {
    let min = singular_values.iter().copied().fold(f64::INFINITY, f64::min);
    let max = singular_values.iter().copied().fold(0.0, f64::max);
    (min, max)
}

/// The configuration after `dx` and its residual norm ||e||.
fn trial(state: &SolverState<'_>, dx: &DVector<f64>) -> Candidate {
    let parameterisation = state.options.jacobian.parameterisation();
    let (config, rotations) =
        state
            .chain
            .retract_with_rotations(&state.config, &state.rotations, dx, parameterisation);
    // On the manifold the step's tangent norm is ||dx|| itself while every |delta_i| < pi (log
    // returns delta_i), unless an extensible length was projected.
    let exact_length =
        parameterisation == Parameterisation::Manifold && !state.chain.extensible_bones() && dx.norm() < 3.0;
    Candidate::with_rotations(state, config, rotations, exact_length.then(|| dx.norm()))
}

/// Gauss-Newton: dx = -J^+ e with the SVD pseudo-inverse, singular values below
/// `singular_value_cutoff * sigma_max` dropped; a step longer than 1 (radian or metre) is scaled down
/// to 1, and the step is then halved until ||e|| decreases. Next to a singular J with a residual the
/// chain cannot remove (a folded or stretched chain and a target out of reach) that direction is
/// dominated by the tiny singular values and barely descends, so the optimal transpose step is
/// tried the same way too and the lower residual wins; near a solution that is the Newton step,
/// which keeps its quadratic convergence.
pub(super) fn newton_step(state: &mut SolverState<'_>) -> Proposal {
    let jac = residual_jacobian(state);
    let svd = jacobian_svd(&jac);
    let (sigma_min, sigma_max) = extreme_singular_values(&svd.singular_values);
    let cutoff = state.options.singular_value_cutoff * sigma_max;
    let e = &state.residual.vector;
    let newton = line_search(
        state,
        -filtered_solve(&svd, e, |s| if s > cutoff && s > 0.0 { 1.0 / s } else { 0.0 }),
    );
    let next = match newton {
        Some(ref c) if c.residual.norm() <= 0.5 * state.residual.norm() => newton,
        _ => {
            let gradient = line_search(state, transpose_direction(&jac, e, TransposeStep::Optimal));
            match (newton, gradient) {
                (Some(a), Some(b)) => Some(if b.residual.norm() < a.residual.norm() {
                    b
                } else {
                    a
                }),
                (a, b) => a.or(b),
            }
        }
    };
    Proposal {
        next,
        smallest_singular_value: Some(sigma_min),
        damping: None,
    }
}

/// The first of dx, dx/2, dx/4, ... (after scaling dx to at most [`MAX_NEWTON_STEP`]) that lowers
/// ||e||, or `None`.
fn line_search(state: &SolverState<'_>, mut dx: DVector<f64>) -> Option<Candidate> {
    let length = dx.norm();
    if length.is_nan() || length < NO_STEP {
        return None;
    }
    if length > MAX_NEWTON_STEP {
        dx *= MAX_NEWTON_STEP / length;
    }
    let current = state.residual.norm();
    for _ in 0..LINE_SEARCH_HALVINGS {
        let candidate = trial(state, &dx);
        if candidate.residual.norm() < current {
            return Some(candidate);
        }
        dx *= 0.5;
    }
    None
}

/// -beta J^T e with the fixed or optimal beta (0 where J J^T e = 0).
fn transpose_direction(jac: &DMatrix<f64>, e: &DVector<f64>, step: TransposeStep) -> DVector<f64> {
    let gradient = jac.transpose() * e;
    let beta = match step {
        TransposeStep::Fixed(beta) => beta,
        TransposeStep::Optimal => {
            let jjte = jac * &gradient;
            let denominator = jjte.norm_squared();
            if denominator > 0.0 {
                e.dot(&jjte) / denominator
            } else {
                0.0
            }
        }
    };
    gradient * -beta
}

/// The Jacobian transpose: dx = -beta J^T e, beta fixed or optimal (the minimiser of the linearised
/// ||e - beta J J^T e||). No line search: this is the lecture's cheap approximation of J^+.
pub(super) fn transpose_step(state: &mut SolverState<'_>) -> Proposal {
    let jac = residual_jacobian(state);
    let (sigma_min, _) = extreme_singular_values(&jacobian_svd(&jac).singular_values);
    let dx = transpose_direction(&jac, &state.residual.vector, state.options.transpose_step);
    Proposal {
        next: (dx.norm() >= NO_STEP).then(|| trial(state, &dx)),
        smallest_singular_value: Some(sigma_min),
        damping: None,
    }
}

/// Damped least squares / Levenberg-Marquardt: dx = -J^T (J J^T + lambda^2 I)^-1 e through the SVD.
/// A trial that lowers ||e|| is accepted and lambda divided by 3 (down to 1e-12); otherwise lambda is
/// multiplied by 4 and the trial repeated, up to lambda = 1e6.
pub(super) fn dls_step(state: &mut SolverState<'_>) -> Proposal {
    let svd = jacobian_svd(&residual_jacobian(state));
    let (sigma_min, _) = extreme_singular_values(&svd.singular_values);
    let current = state.residual.norm();
    let mut lambda = state.damping;
    while lambda <= MAX_DAMPING {
        let l2 = lambda * lambda;
        let dx = -filtered_solve(&svd, &state.residual.vector, |s| s / (s * s + l2));
        if dx.norm() < NO_STEP {
            break;
        }
        let candidate = trial(state, &dx);
        if candidate.residual.norm() < current {
            state.damping = (lambda / 3.0).max(MIN_DAMPING);
            return Proposal {
                next: Some(candidate),
                smallest_singular_value: Some(sigma_min),
                damping: Some(lambda),
            };
        }
        lambda *= 4.0;
    }
    state.damping = state.options.initial_damping;
    Proposal {
        next: None,
        smallest_singular_value: Some(sigma_min),
        damping: Some(lambda),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_svd_reconstructs_the_jacobian_with_orthonormal_factors() {
        // A 3 x 9 matrix with a nearly dependent row, like a nearly straight chain.
        let mut jac = DMatrix::from_fn(3, 9, |i, j| ((i * 7 + j * 3) as f64 * 0.37).sin());
        let row = jac.row(0) * 2.0 + jac.row(1) * 1e-9;
        jac.set_row(2, &row);
        let svd = jacobian_svd(&jac);
        let (u, v_t) = (svd.u.clone().unwrap(), svd.v_t.clone().unwrap());
        let rebuilt = &u * DMatrix::from_diagonal(&svd.singular_values) * &v_t;
        assert!((rebuilt - &jac).amax() < 1e-14);
        assert!((u.transpose() * &u - DMatrix::identity(3, 3)).amax() < 1e-14);
        assert!((&v_t * v_t.transpose() - DMatrix::identity(3, 3)).amax() < 1e-14);
        // The same singular values as the direct SVD, the tiny one included.
        let mut direct: Vec<f64> = jac.singular_values().iter().copied().collect();
        let mut ours: Vec<f64> = svd.singular_values.iter().copied().collect();
        direct.sort_by(f64::total_cmp);
        ours.sort_by(f64::total_cmp);
        for (a, b) in direct.iter().zip(&ours) {
            assert!((a - b).abs() < 1e-14 * direct[2], "{a} vs {b}");
        }
        assert!(ours[0] < 1e-8);
    }
}

#[cfg(test)]
mod singular_tests {
    use super::*;

    #[test]
    fn exactly_singular_jacobians_keep_orthonormal_factors() {
        // The rest pose: the x row of J is exactly zero, and a row may repeat another.
        let mut jac = DMatrix::from_fn(3, 9, |i, j| ((i * 5 + j * 2) as f64 * 0.41).cos());
        jac.row_mut(0).fill(0.0);
        let copy = jac.row(1).into_owned();
        jac.set_row(2, &copy);
        let svd = jacobian_svd(&jac);
        let (u, v_t) = (svd.u.clone().unwrap(), svd.v_t.clone().unwrap());
        assert!((&u * DMatrix::from_diagonal(&svd.singular_values) * &v_t - &jac).amax() < 1e-14);
        assert!((&v_t * v_t.transpose() - DMatrix::identity(3, 3)).amax() < 1e-14);
        let zeros = svd.singular_values.iter().filter(|&&s| s < 1e-14).count();
        assert_eq!(zeros, 2, "{}", svd.singular_values);
    }
}
