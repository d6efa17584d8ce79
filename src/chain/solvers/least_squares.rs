//! The Jacobian solvers: Newton / Gauss-Newton, the Jacobian transpose and damped least squares.
//!
//! All three linearise e(x + dx) ~ e(x) + J dx, with J the Jacobian of the residual:
//! the position rows are the forward-kinematics Jacobian, the orientation rows (with an orientation
//! target) w J_r(log(R_t^T R_e))^-1 J_o, because log(R_t^T R_e exp(hat d)) ~ log(R_t^T R_e) + J_r^-1 d.

use nalgebra::{DMatrix, DVector, Matrix3, SVD};

use crate::chain::fk::pose_of;
use crate::chain::model::Configuration;
use crate::chain::solvers::{Proposal, Residual, SolverState, TransposeStep};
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
            dx += v_t.row(i).transpose() * weight;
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
fn trial(state: &SolverState<'_>, dx: &DVector<f64>) -> (Configuration, f64) {
    let config = state
        .chain
        .retract(&state.config, dx, state.options.jacobian.parameterisation());
    let norm = Residual::of(&state.target, &pose_of(&config), state.options.orientation_weight).norm();
    (config, norm)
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
    let svd = jac.clone().svd_unordered(true, true);
    let (sigma_min, sigma_max) = extreme_singular_values(&svd.singular_values);
    let cutoff = state.options.singular_value_cutoff * sigma_max;
    let e = &state.residual.vector;
    let newton = line_search(
        state,
        -filtered_solve(&svd, e, |s| if s > cutoff && s > 0.0 { 1.0 / s } else { 0.0 }),
    );
    let config = match newton {
        Some((_, norm)) if norm <= 0.5 * state.residual.norm() => newton,
        _ => {
            let gradient = line_search(state, transpose_direction(&jac, e, TransposeStep::Optimal));
            match (newton, gradient) {
                (Some(a), Some(b)) => Some(if b.1 < a.1 { b } else { a }),
                (a, b) => a.or(b),
            }
        }
    };
    Proposal {
        config: config.map(|(c, _)| c),
        smallest_singular_value: Some(sigma_min),
        damping: None,
    }
}

/// The first of dx, dx/2, dx/4, ... (after scaling dx to at most [`MAX_NEWTON_STEP`]) that lowers
/// ||e||, with its ||e||; or `None`.
fn line_search(state: &SolverState<'_>, mut dx: DVector<f64>) -> Option<(Configuration, f64)> {
    let length = dx.norm();
    if length.is_nan() || length < NO_STEP {
        return None;
    }
    if length > MAX_NEWTON_STEP {
        dx *= MAX_NEWTON_STEP / length;
    }
    let current = state.residual.norm();
    for _ in 0..LINE_SEARCH_HALVINGS {
        let (candidate, norm) = trial(state, &dx);
        if norm < current {
            return Some((candidate, norm));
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
    let (sigma_min, _) = extreme_singular_values(&jac.singular_values_unordered());
    let dx = transpose_direction(&jac, &state.residual.vector, state.options.transpose_step);
    let config = (dx.norm() >= NO_STEP).then(|| {
        state
            .chain
            .retract(&state.config, &dx, state.options.jacobian.parameterisation())
    });
    Proposal {
        config,
        smallest_singular_value: Some(sigma_min),
        damping: None,
    }
}

/// Damped least squares / Levenberg-Marquardt: dx = -J^T (J J^T + lambda^2 I)^-1 e through the SVD.
/// A trial that lowers ||e|| is accepted and lambda divided by 3 (down to 1e-12); otherwise lambda is
/// multiplied by 4 and the trial repeated, up to lambda = 1e6.
pub(super) fn dls_step(state: &mut SolverState<'_>) -> Proposal {
    let svd = residual_jacobian(state).svd_unordered(true, true);
    let (sigma_min, _) = extreme_singular_values(&svd.singular_values);
    let current = state.residual.norm();
    let mut lambda = state.damping;
    while lambda <= MAX_DAMPING {
        let l2 = lambda * lambda;
        let dx = -filtered_solve(&svd, &state.residual.vector, |s| s / (s * s + l2));
        if dx.norm() < NO_STEP {
            break;
        }
        let (candidate, norm) = trial(state, &dx);
        if norm < current {
            state.damping = (lambda / 3.0).max(MIN_DAMPING);
            return Proposal {
                config: Some(candidate),
                smallest_singular_value: Some(sigma_min),
                damping: Some(lambda),
            };
        }
        lambda *= 4.0;
    }
    state.damping = state.options.initial_damping;
    Proposal {
        config: None,
        smallest_singular_value: Some(sigma_min),
        damping: Some(lambda),
    }
}
