//! What the fast paths of [`solve`](super::solve) share (serial.rs for serial arms of hinge,
//! prismatic and fixed joints, ball.rs for chains of ball joints): the general algorithm of
//! state.rs and least_squares.rs step for step, written once over a [`FastPath`] (its points on
//! the stack, a Jacobian as its columns of m entries, column-major), and the [`Solution`] a fast
//! solve reports. A fast path supplies the arithmetic of its chains: forward kinematics and the
//! residual of a trial point, the Jacobian, the joint limits a step pushes against, the kick, a
//! restart's random draws, and what ends a solve.
//!
//! - [`run`]: state.rs's `step` and `run`: a step's proposal (none when [`stagnating`]), at a
//!   stationary point the reach check, a kick ([`MAX_KICKS`], without restarts) or a restart, else
//!   stalled; then the end by residual or the iteration cap;
//! - the steps, least_squares.rs's: Newton dx = -J^+ e by [`line_search`] (and the optimal
//!   transpose direction when that does not halve ||e||, the lower residual winning), damped least
//!   squares dx = -J^T (J J^T + lambda^2 I)^-1 e with lambda divided by 3 after an accepted trial
//!   and multiplied by 4 after a rejected one, and the transpose step [`transpose_direction`]
//!   dx = -beta J^T e, beta fixed or beta = <e, J J^T e> / ||J J^T e||^2;
//! - [`line_search`]: the first of dx, dx/2, dx/4, ... (dx scaled to at most
//!   [`MAX_NEWTON_STEP`]) that lowers ||e||;
//! - [`stagnating`]: ||e|| fell by less than [`PROGRESS_FRACTION`] over the progress window.

use nalgebra::{DVectorView, Matrix3, Rotation3, Vector3};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::chain::fk::Pose;
use crate::chain::model::{Chain, Configuration};

use super::least_squares::{LINE_SEARCH_HALVINGS, MAX_DAMPING, MAX_NEWTON_STEP, MIN_DAMPING, NO_STEP};
use super::linear::ColumnSolver;
use super::state::{LIMIT_REPORT_TOLERANCE, PROGRESS_FRACTION};
use super::{Iteration, MAX_KICKS, Outcome, Solution, SolverKind, SolverOptions, Target, TransposeStep};
use crate::so3::maps::{log, right_jacobian_inverse};

/// The most parameters a fast path takes (its buffers live on the stack).
pub(super) const MAX_PARAMETERS: usize = 24;

/// The residual at a point of a fast path (target.rs's `Residual`, on the stack): e, the masked
/// rows of [p_n - q; w log(R_t^T R_e)], its norm and its parts.
#[derive(Clone, Copy, Debug)]
pub(super) struct PointResidual {
    /// e (its first m entries).
    pub e: [f64; 6],
    /// ||e||.
    pub norm: f64,
    /// The masked position error's norm.
    pub position: f64,
    /// log(R_t^T R_e), with an orientation target.
    pub rotation: Option<Vector3<f64>>,
    /// Its masked norm.
    pub rotation_norm: Option<f64>,
}

impl PointResidual {
    /// No residual yet.
    pub const NONE: PointResidual = PointResidual {
        e: [0.0; 6],
        norm: 0.0,
        position: 0.0,
        rotation: None,
        rotation_norm: None,
    };

    /// The residual of a tip at `tip` with orientation `end` for `target`, whose mask's rows are
    /// `rows`, with orientation weight `weight`.
    #[inline]
    pub fn of(
        target: &Target,
        rows: &[usize],
        weight: f64,
        tip: &Vector3<f64>,
        end: &Rotation3<f64>,
    ) -> Self {
        let dp = tip - target.position;
        let rotation = target
            .orientation
            .as_ref()
            .map(|goal| log(&(goal.transpose() * end)));
        let dr = rotation.unwrap_or_else(Vector3::zeros) * weight;
        let mut e = [0.0; 6];
        write_column(&mut e, rows, &dp, &dr);
        let (position, rotation_norm) = if rows.len() == 6 {
            // The full mask: the mask's norms without its branches (the same sums).
            (
                sum_of_squares(&dp).sqrt(),
                rotation.map(|r| sum_of_squares(&r).sqrt()),
            )
        } else {
            (
                target.mask.position_norm(&dp),
                rotation.map(|r| target.mask.rotation_norm(&r)),
            )
        };
        PointResidual {
            e,
            norm: norm(&e[..rows.len()]),
            position,
            rotation,
            rotation_norm,
        }
    }

    /// [`PointResidual::of`] of a position target with the rows x, y, z and no orientation: the
    /// same values (the same sums), without the mask's branches.
    #[inline]
    pub fn of_position(target: &Target, tip: &Vector3<f64>) -> Self {
        let dp = tip - target.position;
        let mut e = [0.0; 6];
        e[..3].copy_from_slice(dp.as_slice());
        PointResidual {
            e,
            norm: norm(&e[..3]),
            position: target.mask.position_norm(&dp),
            rotation: None,
            rotation_norm: None,
        }
    }

    /// Whether the position and (with an orientation target) the rotation errors are within the
    /// tolerances.
    pub fn converged(&self, options: &SolverOptions) -> bool {
        self.position <= options.tolerance
            && self.rotation_norm.is_none_or(|r| r <= options.rotation_tolerance)
    }
}

/// The rows of the residual `target`'s mask keeps (the first m of the array), and m.
pub(super) fn mask_rows(target: &Target) -> ([usize; 6], usize) {
    let mut rows = [0; 6];
    let mut m = 0;
    for row in target.mask.rows() {
        rows[m] = row;
        m += 1;
    }
    (rows, m)
}

/// w J_r^-1(r), which maps the end's orientation columns to the residual's rotation rows
/// (least_squares.rs's `residual_rows`); at exactly pi the closed form of J_r^-1 is 0/0, and the
/// identity keeps the direction usable.
pub(super) fn weighted_inverse(r: &Vector3<f64>, weight: f64) -> Matrix3<f64> {
    let inverse = right_jacobian_inverse(r);
    let inverse = if inverse.iter().all(|c| c.is_finite()) {
        inverse
    } else {
        Matrix3::identity()
    };
    inverse * weight
}

/// A Jacobian column of the residual: the rows `rows` of (linear; angular).
#[inline]
pub(super) fn write_column(
    column: &mut [f64],
    rows: &[usize],
    linear: &Vector3<f64>,
    angular: &Vector3<f64>,
) {
    if rows.len() == 6 {
        // The full mask keeps every row in order.
        column[..3].copy_from_slice(linear.as_slice());
        column[3..6].copy_from_slice(angular.as_slice());
        return;
    }
    for (slot, &row) in column.iter_mut().zip(rows) {
        *slot = if row < 3 { linear[row] } else { angular[row - 3] };
    }
}

/// A fast path's solve: three points (the current one and two trials), the residual and Jacobian
/// at the current one, and its chains' arithmetic.
pub(super) trait FastPath {
    /// P (parameters) and m (residual rows).
    fn shape(&self) -> (usize, usize);
    /// The index of the current point.
    fn current(&self) -> usize;
    /// Makes point `i` the current one.
    fn set_current(&mut self, i: usize);
    /// The residual at point `i`.
    fn residual(&self, i: usize) -> &PointResidual;
    /// Computes the Jacobian of the residual at the current point into [`FastPath::columns`].
    fn jacobian(&mut self);
    /// That Jacobian, column-major, P columns of m.
    fn columns(&self) -> &[f64];
    /// Point `into` = the current point moved by `dx` (projected into the limits), evaluated.
    fn trial(&mut self, dx: &[f64], into: usize);
    /// `solve(columns, dx)`, with the parameters held whose limits the step pushes against (the
    /// step solved again from the other columns until no more are caught, held entries 0).
    fn limited_step(&self, dx: &mut [f64], solve: impl FnMut(&[f64], &mut [f64]));
    /// Converged (or, with a known reach, as close as any configuration can get).
    fn finished(&self) -> Option<Outcome>;
    /// At a stationary point: unreachable, when the target is provably out of reach.
    fn out_of_reach(&self) -> Option<Outcome>;
    /// A spare point = the current one bent by [`KICK_ANGLE`](super::KICK_ANGLE) at every joint;
    /// its index.
    fn kick(&mut self) -> usize;
    /// A spare point = the closest of the random configurations drawn from `rng`; its index.
    fn restart(&mut self, rng: &mut StdRng) -> usize;
    /// How a solve that stalls at the current point ends: stalled, or stalled at a limit.
    fn stalled(&mut self) -> Outcome;
    /// The tangent norm of the step from the current point to point `next`.
    fn step_length(&self, next: usize) -> f64;
}

/// The [`FastPath`] methods `current`, `set_current` and `residual` of a solve whose points are the
/// field `points: [Point; 3]`, each with a `residual`, and whose current one is `points[cur]`.
macro_rules! point_accessors {
    () => {
        fn current(&self) -> usize {
            self.cur
        }

        fn set_current(&mut self, i: usize) {
            self.cur = i;
        }

        fn residual(&self, i: usize) -> &$crate::chain::solvers::fast::PointResidual {
            &self.points[i].residual
        }
    };
}
pub(super) use point_accessors;

/// The two points other than the current one.
fn spare(path: &impl FastPath) -> (usize, usize) {
    let cur = path.current();
    ((cur + 1) % 3, (cur + 2) % 3)
}

/// What a step proposes: the point it leads to, and its damping.
struct Proposal {
    next: Option<usize>,
    damping: Option<f64>,
}

/// The Jacobian at the current point (into the path's columns): P, m and e there.
fn linearise(path: &mut impl FastPath) -> (usize, usize, [f64; 6]) {
    path.jacobian();
    let (p, m) = path.shape();
    (p, m, path.residual(path.current()).e)
}

/// least_squares.rs's `newton_step`.
fn newton_step(path: &mut impl FastPath, cutoff: f64) -> Proposal {
    let (p, m, e) = linearise(path);
    let mut dx = [0.0; MAX_PARAMETERS];
    path.limited_step(&mut dx[..p], |cols, out| {
        ColumnSolver::new(cols, m).pseudo_inverse_into(cols, &e[..m], cutoff, out);
        out.iter_mut().for_each(|v| *v = -*v);
    });
    let (a, b) = spare(path);
    let current = path.residual(path.current()).norm;
    let newton = line_search(&mut dx[..p], current, |dx| {
        path.trial(dx, a);
        path.residual(a).norm
    });
    let next = if newton && path.residual(a).norm <= 0.5 * current {
        Some(a)
    } else {
        let mut direction = [0.0; MAX_PARAMETERS];
        path.limited_step(&mut direction[..p], |cols, out| {
            transpose_direction(cols, m, &e[..m], TransposeStep::Optimal, out);
        });
        let gradient = line_search(&mut direction[..p], current, |dx| {
            path.trial(dx, b);
            path.residual(b).norm
        });
        match (newton, gradient) {
            (true, true) => Some(if path.residual(b).norm < path.residual(a).norm {
                b
            } else {
                a
            }),
            (true, false) => Some(a),
            (false, true) => Some(b),
            (false, false) => None,
        }
    };
    Proposal { next, damping: None }
}

/// least_squares.rs's `transpose_step`.
fn transpose_step(path: &mut impl FastPath, step: TransposeStep) -> Proposal {
    let (p, m, e) = linearise(path);
    let mut dx = [0.0; MAX_PARAMETERS];
    path.limited_step(&mut dx[..p], |cols, out| {
        transpose_direction(cols, m, &e[..m], step, out)
    });
    let into = spare(path).0;
    let next = (norm(&dx[..p]) >= NO_STEP).then(|| {
        path.trial(&dx[..p], into);
        into
    });
    Proposal { next, damping: None }
}

/// least_squares.rs's `dls_step`, lambda starting at `damping` and left there for the next step.
fn dls_step(path: &mut impl FastPath, damping: &mut f64, initial_damping: f64) -> Proposal {
    let (p, m, e) = linearise(path);
    let current = path.residual(path.current()).norm;
    let mut lambda = *damping;
    let into = spare(path).0;
    let mut full = ColumnSolver::new(path.columns(), m);
    while lambda <= MAX_DAMPING {
        let mut dx = [0.0; MAX_PARAMETERS];
        path.limited_step(&mut dx[..p], |cols, out| {
            if cols.len() == p * m {
                full.damped_into(cols, &e[..m], lambda, out);
            } else {
                ColumnSolver::new(cols, m).damped_into(cols, &e[..m], lambda, out);
            }
            out.iter_mut().for_each(|v| *v = -*v);
        });
        if norm(&dx[..p]) < NO_STEP {
            break;
        }
        path.trial(&dx[..p], into);
        if path.residual(into).norm < current {
            *damping = (lambda / 3.0).max(MIN_DAMPING);
            return Proposal {
                next: Some(into),
                damping: Some(lambda),
            };
        }
        lambda *= 4.0;
    }
    *damping = initial_damping;
    Proposal {
        next: None,
        damping: Some(lambda),
    }
}

/// Steps `path` until the solve ends (state.rs's `step` and `run`); newton, dls, or transpose
/// for any other `kind`.
pub(super) fn run(path: &mut impl FastPath, kind: SolverKind, options: &SolverOptions) -> Run {
    // ||e|| after each step since the start, the last kick or restart (only a progress window
    // reads it).
    let keep_history = options.progress_window > 0;
    // Room for the usual attempt, so that it grows rarely.
    let mut history = Vec::with_capacity(if keep_history { 32 } else { 0 });
    if keep_history {
        history.push(path.residual(path.current()).norm);
    }
    let mut run = Run {
        kind,
        outcome: Outcome::IterationCap,
        iterations: 0,
        restarts: 0,
        last_step: (0.0, None, false, false),
    };
    let (mut damping, mut kicks_used, mut restart_rng) = (options.initial_damping, 0, None);
    if let Some(outcome) = path.finished() {
        run.outcome = outcome;
        return run;
    }
    loop {
        // A stagnating solve takes no step (state.rs's `step`).
        let proposal = if stagnating(
            &history,
            options.progress_window,
            path.residual(path.current()).norm,
        ) {
            Proposal {
                next: None,
                damping: None,
            }
        } else {
            match kind {
                SolverKind::Newton => newton_step(path, options.singular_value_cutoff),
                SolverKind::Dls => dls_step(path, &mut damping, options.initial_damping),
                _ => transpose_step(path, options.transpose_step),
            }
        };
        let (next, kicked, restarted) = match proposal.next {
            Some(next) => (next, false, false),
            None => {
                if let Some(outcome) = path.out_of_reach() {
                    run.outcome = outcome;
                    return run;
                }
                if kicks_used < MAX_KICKS && options.restarts == 0 {
                    kicks_used += 1;
                    (path.kick(), true, false)
                } else if run.restarts < options.restarts {
                    run.restarts += 1;
                    kicks_used = 0;
                    damping = options.initial_damping;
                    let rng = restart_rng.get_or_insert_with(|| StdRng::seed_from_u64(options.restart_seed));
                    (path.restart(rng), false, true)
                } else {
                    run.outcome = path.stalled();
                    return run;
                }
            }
        };
        run.iterations += 1;
        let step_length = path.step_length(next);
        path.set_current(next);
        if kicked || restarted {
            history.clear();
        }
        if keep_history {
            history.push(path.residual(next).norm);
        }
        run.last_step = (step_length, proposal.damping, kicked, restarted);
        if let Some(outcome) = path.finished() {
            run.outcome = outcome;
            return run;
        }
        if run.iterations >= options.max_iterations {
            return run;
        }
    }
}

/// v_x^2 + v_y^2 + v_z^2, summed in that order (as [`ComponentMask::position_norm`] sums a full
/// mask's squares).
///
/// [`ComponentMask::position_norm`]: crate::chain::ComponentMask::position_norm
fn sum_of_squares(v: &Vector3<f64>) -> f64 {
    v.x * v.x + v.y * v.y + v.z * v.z
}

/// ||v|| as nalgebra sums it for a `DVector` (the general code's norms).
pub(super) fn norm(v: &[f64]) -> f64 {
    DVectorView::from_slice(v, v.len()).norm()
}

/// -beta J^T e for the columns `cols` of `m` entries (one entry of `dx` per column), beta fixed or
/// optimal (0 where J J^T e = 0).
pub(super) fn transpose_direction(cols: &[f64], m: usize, e: &[f64], step: TransposeStep, dx: &mut [f64]) {
    // The three rows of a position target as a constant, so that the sums over a column unroll
    // (the same sums in the same order).
    if m == 3 {
        transpose_direction_of(cols, 3, &e[..3], step, dx);
    } else {
        transpose_direction_of(cols, m, e, step, dx);
    }
}

/// [`transpose_direction`] itself.
#[inline(always)]
fn transpose_direction_of(cols: &[f64], m: usize, e: &[f64], step: TransposeStep, dx: &mut [f64]) {
    for (g, c) in dx.iter_mut().zip(cols.chunks_exact(m)) {
        *g = c.iter().zip(e).map(|(a, b)| a * b).sum();
    }
    let beta = match step {
        TransposeStep::Fixed(beta) => beta,
        TransposeStep::Optimal => {
            let mut jjte = [0.0; 6];
            for (g, c) in dx.iter().zip(cols.chunks_exact(m)) {
                for (s, v) in jjte.iter_mut().zip(c) {
                    *s += g * v;
                }
            }
            let denominator: f64 = jjte[..m].iter().map(|v| v * v).sum();
            if denominator > 0.0 {
                e.iter().zip(&jjte).map(|(a, b)| a * b).sum::<f64>() / denominator
            } else {
                0.0
            }
        }
    };
    for v in dx.iter_mut() {
        *v *= -beta;
    }
}

/// The first of dx, dx/2, dx/4, ... (dx scaled to at most [`MAX_NEWTON_STEP`] first) whose
/// `trial` (which makes the trial point and returns its ||e||) is below `current`, at most
/// [`LINE_SEARCH_HALVINGS`] of them; false if none (or dx is no step). `dx` is left the step
/// taken.
pub(super) fn line_search(dx: &mut [f64], current: f64, mut trial: impl FnMut(&[f64]) -> f64) -> bool {
    let length = norm(dx);
    if length.is_nan() || length < NO_STEP {
        return false;
    }
    if length > MAX_NEWTON_STEP {
        dx.iter_mut().for_each(|v| *v *= MAX_NEWTON_STEP / length);
    }
    for _ in 0..LINE_SEARCH_HALVINGS {
        if trial(dx) < current {
            return true;
        }
        dx.iter_mut().for_each(|v| *v *= 0.5);
    }
    false
}

/// Whether the last `window` steps of `history` (||e|| after each step since the start, a kick or
/// a restart; `norm` the current one) lowered ||e|| by less than [`PROGRESS_FRACTION`] in all.
pub(super) fn stagnating(history: &[f64], window: usize, norm: f64) -> bool {
    if window == 0 || history.len() <= window {
        return false;
    }
    let before = history[history.len() - 1 - window];
    norm > (1.0 - PROGRESS_FRACTION) * before
}

/// One end of a fast solve: the configuration, its pose, and its masked position and rotation
/// errors.
pub(super) struct End {
    pub configuration: Configuration,
    pub pose: Pose,
    pub position: f64,
    pub rotation: Option<f64>,
}

/// How a fast solve went: the last step is (step length, damping, kicked, restarted).
pub(super) struct Run {
    pub kind: SolverKind,
    pub outcome: Outcome,
    pub iterations: usize,
    pub restarts: usize,
    pub last_step: (f64, Option<f64>, bool, bool),
}

/// The [`Solution`] of a fast solve from `start` to `end`: its trace is the start and (after a
/// step) the end, as the general code keeps without a trace.
pub(super) fn solution(chain: &Chain, run: Run, start: End, end: End) -> Solution {
    let mut trace = Vec::with_capacity(2);
    trace.push(Iteration {
        index: 0,
        configuration: start.configuration,
        pose: start.pose,
        position_residual: start.position,
        rotation_residual: start.rotation,
        step_length: 0.0,
        smallest_singular_value: None,
        damping: None,
        kicked: false,
        restarted: false,
    });
    if run.iterations > 0 {
        let (step_length, damping, kicked, restarted) = run.last_step;
        trace.push(Iteration {
            index: run.iterations,
            configuration: end.configuration.clone(),
            pose: end.pose.clone(),
            position_residual: end.position,
            rotation_residual: end.rotation,
            step_length,
            smallest_singular_value: None,
            damping,
            kicked,
            restarted,
        });
    }
    Solution {
        solver: run.kind,
        outcome: run.outcome,
        iterations: run.iterations,
        position_residual: end.position,
        rotation_residual: end.rotation,
        joints_at_limits: chain.joints_at_limits(&end.configuration, LIMIT_REPORT_TOLERANCE),
        configuration: end.configuration,
        pose: end.pose,
        trace,
        restarts: run.restarts,
    }
}
