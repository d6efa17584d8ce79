//! The Jacobian solvers: Newton / Gauss-Newton, the Jacobian transpose and damped least squares.
//!
//! All three linearise e(x + dx) ~ e(x) + J dx, with J the Jacobian of the residual:
//! the position rows are the forward-kinematics Jacobian, the orientation rows (with an orientation
//! target) w J_r(log(R_t^T R_e))^-1 J_o, because log(R_t^T R_e exp(hat d)) ~ log(R_t^T R_e) + J_r^-1 d;
//! the target's mask keeps the rows it selects.
//!
//! Joint limits: every trial configuration is projected into the limits ([`Chain::retract`]
//! clamps), and a joint that sits at a limit while the step would push it further out is held
//! there: the step is recomputed from the other joints' columns of J (an active set, repeated until
//! no more joints are caught), so the other joints take up the work instead of the step being cut
//! short by the clamp. A hinge whose limits span a full turn
//! ([`JointLimits::spans_full_turn`]) has no stop: its trial angle wraps by whole turns into the
//! limits ([`JointLimits::project_angle`]) and it is never held.
//!
//! [`Chain::retract`]: crate::chain::Chain::retract
//! [`JointLimits::spans_full_turn`]: crate::chain::JointLimits::spans_full_turn
//! [`JointLimits::project_angle`]: crate::chain::JointLimits::project_angle

use nalgebra::{DMatrix, DVector, Matrix3};

use crate::chain::fk::pose_into;
use crate::chain::model::Parameterisation;
use crate::chain::solvers::{Candidate, Proposal, SolverState, TransposeStep};
use crate::so3::maps::right_jacobian_inverse;

use super::linear::{DampedSolver, pseudo_inverse_solve, smallest_singular_value};

/// A step shorter than this (in parameter units) counts as no step: the state is stationary.
pub(super) const NO_STEP: f64 = 1e-14;

/// Newton halves its step at most this many times looking for a decrease of ||e||.
pub(super) const LINE_SEARCH_HALVINGS: usize = 30;

/// Newton scales a longer step down to this length (radians / metres) before its line search.
pub(super) const MAX_NEWTON_STEP: f64 = 1.0;

/// Damped least squares multiplies lambda by 4 at most until it exceeds this.
pub(super) const MAX_DAMPING: f64 = 1e6;

/// The smallest lambda damped least squares goes down to.
pub(super) const MIN_DAMPING: f64 = 1e-12;

/// A parameter this close to a limit (relative to max(1, |limit|)) is at it.
pub(super) const AT_LIMIT: f64 = 1e-12;

/// The Jacobian of the residual e at the state's configuration: the masked rows of the 3 (or, with
/// an orientation target, 6) rows of [`residual_rows`]. Hand it back with
/// [`SolverState::keep_jacobian`] so that the next step refills its storage.
pub(super) fn residual_jacobian(state: &SolverState<'_>) -> DMatrix<f64> {
    let full = residual_rows(state);
    let mask = state.target.mask;
    if full.nrows() == mask.count() {
        return full;
    }
    let rows: Vec<usize> = mask.rows().collect();
    DMatrix::from_fn(rows.len(), full.ncols(), |i, j| full[(rows[i], j)])
}

/// The position rows of the FK Jacobian and, with an orientation target, the orientation rows
/// w J_r^-1(log(R_t^T R_e)) J_o.
fn residual_rows(state: &SolverState<'_>) -> DMatrix<f64> {
    let with_orientation = state.residual.rotation.is_some();
    let mut jac = state.jacobian_buffer.replace(DMatrix::zeros(0, 0));
    state.chain.jacobian_into(
        &state.config,
        &state.pose,
        state.options.jacobian,
        with_orientation,
        &mut jac,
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

/// Whether parameter value `x` sits at an end of `limits` that `direction` (a step or a descent
/// direction) pushes against.
pub(super) fn pushes_out(x: f64, limits: &crate::chain::JointLimits, direction: f64) -> bool {
    let near = |end: f64| (x - end).abs() <= AT_LIMIT * end.abs().max(1.0);
    (direction < 0.0 && near(limits.lower)) || (direction > 0.0 && near(limits.upper))
}

/// The parameters at a limit that `direction` pushes further out.
pub(super) fn blocked_parameters(state: &SolverState<'_>, direction: &DVector<f64>) -> Vec<usize> {
    if state.parameter_limits.iter().all(Option::is_none) {
        return Vec::new();
    }
    let x = state.chain.parameters(&state.config);
    state
        .parameter_limits
        .iter()
        .enumerate()
        .filter_map(|(k, l)| {
            l.as_ref()
                .filter(|l| pushes_out(x[k], l, direction[k]))
                .map(|_| k)
        })
        .collect()
}

/// The step `solve(J)` with the joints held that sit at a limit it pushes against: the step is
/// solved again from the columns of J of the other parameters, until no more are caught; the held
/// parameters' entries are 0.
fn limited_step(
    state: &SolverState<'_>,
    jac: &DMatrix<f64>,
    mut solve: impl FnMut(&DMatrix<f64>) -> DVector<f64>,
) -> DVector<f64> {
    let mut dx = solve(jac);
    if state.parameter_limits.iter().all(Option::is_none) {
        return dx;
    }
    let x = state.chain.parameters(&state.config);
    let mut held = vec![false; dx.len()];
    loop {
        let mut caught = false;
        for (k, limits) in state.parameter_limits.iter().enumerate() {
            if let Some(l) = limits
                && !held[k]
                && pushes_out(x[k], l, dx[k])
            {
                held[k] = true;
                caught = true;
            }
        }
        if !caught {
            return dx;
        }
        let free: Vec<usize> = (0..dx.len()).filter(|&k| !held[k]).collect();
        dx.fill(0.0);
        if free.is_empty() {
            return dx;
        }
        let step = solve(&jac.select_columns(&free));
        for (&k, v) in free.iter().zip(step.iter()) {
            dx[k] = *v;
        }
    }
}

/// sigma_min(J) for the trace, computed only when every step is recorded (it costs an SVD).
fn recorded_sigma(state: &SolverState<'_>, jac: &DMatrix<f64>) -> Option<f64> {
    state.options.record_trace.then(|| smallest_singular_value(jac))
}

/// The configuration after `dx` and its residual norm ||e||.
fn trial(state: &SolverState<'_>, dx: &DVector<f64>) -> Candidate {
    let parameterisation = state.options.jacobian.parameterisation();
    let mut candidate = state.spare_candidate();
    state.chain.retract_into(
        &state.config,
        &state.rotations,
        dx,
        parameterisation,
        &mut candidate.config,
        &mut candidate.rotations,
    );
    pose_into(
        state.chain,
        &candidate.config,
        &candidate.rotations,
        &mut candidate.pose,
    );
    candidate
        .residual
        .update(&state.target, &candidate.pose, state.options.orientation_weight);
    // On the manifold the step's tangent norm is ||dx|| itself while every |delta_i| < pi (log
    // returns delta_i), unless an extensible length or a limited joint was projected.
    let exact_length = parameterisation == Parameterisation::Manifold
        && !state.chain.extensible_bones()
        && !state.chain.has_limits()
        && dx.norm() < 3.0;
    candidate.step_length = exact_length.then(|| dx.norm());
    candidate
}

/// Gauss-Newton: dx = -J^+ e with the pseudo-inverse (singular values below
/// `singular_value_cutoff * sigma_max` dropped), joints held at the limits they push against; a
/// step longer than 1 (radian or metre) is scaled down to 1, and the step is then halved until
/// ||e|| decreases. Next to a singular J with a residual the chain cannot remove (a folded or
/// stretched chain and a target out of reach) that direction is dominated by the tiny singular
/// values and barely descends, so the optimal transpose step is tried the same way too and the
/// lower residual wins; near a solution that is the Newton step, which keeps its quadratic
/// convergence.
pub(super) fn newton_step(state: &mut SolverState<'_>) -> Proposal {
    let jac = residual_jacobian(state);
    let e = &state.residual.vector;
    let cutoff = state.options.singular_value_cutoff;
    let dx = limited_step(state, &jac, |j| -pseudo_inverse_solve(j, e, cutoff));
    let newton = line_search(state, dx);
    let next = match newton {
        Some(ref c) if c.residual.norm() <= 0.5 * state.residual.norm() => newton,
        _ => {
            let direction = limited_step(state, &jac, |j| transpose_direction(j, e, TransposeStep::Optimal));
            let gradient = line_search(state, direction);
            match (newton, gradient) {
                (Some(a), Some(b)) => Some(if b.residual.norm() < a.residual.norm() {
                    state.recycle(a);
                    b
                } else {
                    state.recycle(b);
                    a
                }),
                (a, b) => a.or(b),
            }
        }
    };
    let sigma = recorded_sigma(state, &jac);
    state.keep_jacobian(jac);
    Proposal {
        next,
        smallest_singular_value: sigma,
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
        state.recycle(candidate);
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
/// ||e - beta J J^T e||), joints held at the limits it pushes against. No line search: this is the
/// lecture's cheap approximation of J^+.
pub(super) fn transpose_step(state: &mut SolverState<'_>) -> Proposal {
    let jac = residual_jacobian(state);
    let step = state.options.transpose_step;
    let dx = limited_step(state, &jac, |j| {
        transpose_direction(j, &state.residual.vector, step)
    });
    let sigma = recorded_sigma(state, &jac);
    state.keep_jacobian(jac);
    Proposal {
        next: (dx.norm() >= NO_STEP).then(|| trial(state, &dx)),
        smallest_singular_value: sigma,
        damping: None,
    }
}

/// Damped least squares / Levenberg-Marquardt: dx = -J^T (J J^T + lambda^2 I)^-1 e, joints held at
/// the limits it pushes against. A trial that lowers ||e|| is accepted and lambda divided by 3
/// (down to 1e-12); otherwise lambda is multiplied by 4 and the trial repeated, up to lambda = 1e6.
pub(super) fn dls_step(state: &mut SolverState<'_>) -> Proposal {
    let jac = residual_jacobian(state);
    let sigma = recorded_sigma(state, &jac);
    let current = state.residual.norm();
    let e = state.residual.vector.clone();
    let mut lambda = state.damping;
    let mut full = DampedSolver::new(&jac);
    while lambda <= MAX_DAMPING {
        let dx = limited_step(state, &jac, |j| {
            if j.ncols() == jac.ncols() {
                -full.solve(&e, lambda)
            } else {
                -DampedSolver::new(j).solve(&e, lambda)
            }
        });
        if dx.norm() < NO_STEP {
            break;
        }
        let candidate = trial(state, &dx);
        if candidate.residual.norm() < current {
            state.damping = (lambda / 3.0).max(MIN_DAMPING);
            drop(full);
            state.keep_jacobian(jac);
            return Proposal {
                next: Some(candidate),
                smallest_singular_value: sigma,
                damping: Some(lambda),
            };
        }
        state.recycle(candidate);
        lambda *= 4.0;
    }
    state.damping = state.options.initial_damping;
    drop(full);
    state.keep_jacobian(jac);
    Proposal {
        next: None,
        smallest_singular_value: sigma,
        damping: Some(lambda),
    }
}
