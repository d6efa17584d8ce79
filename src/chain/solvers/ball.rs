//! The fast path of [`solve`](super::solve) for the lecture's chains of ball joints: every joint
//! a ball joint (omega_i in R^3, R_i = exp(hat(omega_i)), three parameters), the base and the
//! bones fixed, solved by newton, dls or transpose without a trace ([`SolverOptions::record_trace`]
//! off) with the default on-manifold Jacobian ([`JacobianKind::Manifold`]). `solve` takes it by
//! itself; [`SolverState`](super::SolverState), which an animation steps, always runs the general
//! code, and so does every other chain, solver and Jacobian.
//!
//! The algorithm is that of the general code step for step: the same steps (least_squares.rs),
//! damping rule, line search, kicks, restarts (the same random draws), progress window, the
//! reachable shell's outcomes (state.rs) and linear solves (linear.rs: the Cholesky factorisation
//! of the 3 x 3 Gram matrix J J^T of a position target, the SVD near a singularity such as the
//! straight rest pose). Only the bookkeeping is specialised:
//!
//! - a point holds the local rotations R_i and, from one forward kinematics pass
//!
//! ```text
//! W_i = W_{i-1} M_i R_i,   p_0 = T_0,   p_{i+1} = p_i + W_i l_i u_i
//! ```
//!
//!   each joint's world frame W_i and position p_i, the tip p_n and its orientation R_e = W_{n-1},
//!   all on the stack;
//! - a step R_i <- R_i exp(hat(delta_i)) keeps the product; omega_i = log(R_i) (what the general
//!   code stores after every trial) is taken only for the configuration the solve returns and
//!   where a step's length must be measured, so a trial costs one exp per joint and no log;
//! - the Jacobian of the residual comes from the current point's pass, the three columns of
//!   joint i (c = 0, 1, 2)
//!
//! ```text
//! ( W_i e_c x (p_n - p_i),   w J_r^-1(log(R_t^T R_e)) R_e^T W_i e_c )
//! ```
//!
//!   with the mask's rows kept (as `least_squares::residual_jacobian`);
//! - nothing is allocated per iteration (only the SVD of a singular Jacobian allocates); the
//!   [`Solution`] (its trace: the start and the end, as without a trace) is built once at the end,
//!   with the poses of the rotations R_i, as the general code reports them.

use nalgebra::{DVectorView, Matrix3, Rotation3, Vector3};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::chain::fk::Pose;
use crate::chain::jacobian::JacobianKind;
use crate::chain::model::{Chain, Configuration, JointKind};
use crate::chain::parameters::relative_rotation;
use crate::so3::maps::{exp, log, right_jacobian_inverse};
use crate::so3::sampling::uniform_rotation;

use super::least_squares::{LINE_SEARCH_HALVINGS, MAX_DAMPING, MAX_NEWTON_STEP, MIN_DAMPING, NO_STEP};
use super::linear::ColumnSolver;
use super::state::{LIMIT_REPORT_TOLERANCE, PROGRESS_FRACTION, RESTART_CANDIDATES};
use super::{
    Iteration, KICK_ANGLE, MAX_KICKS, Outcome, Solution, SolverKind, SolverOptions, Target, TransposeStep,
};

/// The most ball joints the fast path takes (its buffers live on the stack): 24 parameters.
pub const MAX_BALL_JOINTS: usize = 8;

/// The most parameters: three per joint.
const P: usize = 3 * MAX_BALL_JOINTS;

/// Whether [`solve`](super::solve) takes the ball-joint fast path for `chain`, `kind` and `options`.
pub(super) fn applies(chain: &Chain, kind: SolverKind, options: &SolverOptions) -> bool {
    !options.record_trace
        && matches!(kind, SolverKind::Newton | SolverKind::Dls | SolverKind::Transpose)
        && options.jacobian == JacobianKind::Manifold
        && !chain.movable_base()
        && !chain.extensible_bones()
        && chain.joints().iter().all(|j| *j == JointKind::Ball)
        && (1..=MAX_BALL_JOINTS).contains(&chain.bone_count())
}

/// The chain's fixed geometry: T_0, the mounts M_i (`None` for the identity) and the bones l_i u_i.
struct BallChain {
    n: usize,
    base: Vector3<f64>,
    mounts: [Option<Rotation3<f64>>; MAX_BALL_JOINTS],
    bones: [Vector3<f64>; MAX_BALL_JOINTS],
}

impl BallChain {
    /// `chain` with the base position and bone lengths of `config`.
    fn of(chain: &Chain, config: &Configuration) -> BallChain {
        let n = chain.bone_count();
        let mut mounts = [None; MAX_BALL_JOINTS];
        let mut bones = [Vector3::zeros(); MAX_BALL_JOINTS];
        for i in 0..n {
            mounts[i] = chain.is_mounted(i).then(|| chain.mounts()[i]);
            bones[i] = chain.bone_directions()[i].into_inner() * config.bone_lengths[i];
        }
        BallChain {
            n,
            base: config.base_translation,
            mounts,
            bones,
        }
    }
}

/// A configuration with what the solver needs of it.
#[derive(Clone, Copy)]
struct Point {
    /// R_i.
    rotations: [Rotation3<f64>; MAX_BALL_JOINTS],
    /// omega_i as the general code holds them where they are not log(R_i) (the start, a kick, a
    /// restart); after a step they are log(R_i), taken when needed.
    omegas: [Vector3<f64>; MAX_BALL_JOINTS],
    omegas_known: bool,
    /// W_i and p_i.
    frames: [Rotation3<f64>; MAX_BALL_JOINTS],
    positions: [Vector3<f64>; MAX_BALL_JOINTS],
    /// p_n.
    tip: Vector3<f64>,
    /// e: the masked rows of [p_n - q; w log(R_t^T R_e)].
    e: [f64; 6],
    /// ||e||.
    norm: f64,
    /// The masked position error's norm.
    position: f64,
    /// log(R_t^T R_e), with an orientation target.
    rotation: Option<Vector3<f64>>,
    /// Its masked norm.
    rotation_norm: Option<f64>,
}

impl Point {
    fn new() -> Point {
        Point {
            rotations: [Rotation3::identity(); MAX_BALL_JOINTS],
            omegas: [Vector3::zeros(); MAX_BALL_JOINTS],
            omegas_known: true,
            frames: [Rotation3::identity(); MAX_BALL_JOINTS],
            positions: [Vector3::zeros(); MAX_BALL_JOINTS],
            tip: Vector3::zeros(),
            e: [0.0; 6],
            norm: 0.0,
            position: 0.0,
            rotation: None,
            rotation_norm: None,
        }
    }

    /// omega_i of this point.
    fn omega(&self, i: usize) -> Vector3<f64> {
        if self.omegas_known {
            self.omegas[i]
        } else {
            log(&self.rotations[i])
        }
    }

    /// Sets omega_i and R_i = exp(hat(omega_i)) (as the general code's candidates of a
    /// configuration do).
    fn set_omegas(&mut self, n: usize, omegas: impl Fn(usize) -> Vector3<f64>) {
        for i in 0..n {
            self.omegas[i] = omegas(i);
            self.rotations[i] = exp(&self.omegas[i]);
        }
        self.omegas_known = true;
    }
}

/// ||v|| as nalgebra sums it for a `DVector` (the general code's norms, to the last bit).
fn norm(v: &[f64]) -> f64 {
    DVectorView::from_slice(v, v.len()).norm()
}

/// A solve on the fast path (the fields of [`SolverState`](super::SolverState) it needs).
struct BallSolve<'a> {
    chain: BallChain,
    kind: SolverKind,
    target: &'a Target,
    options: &'a SolverOptions,
    /// The mask's rows, m of them.
    rows: [usize; 6],
    m: usize,
    /// [r_min, r_max] of |p_n - p_0| for a position target ([`Chain::reach`]).
    reach: Option<(f64, f64)>,
    /// The current point (`points[cur]`) and two trials.
    points: [Point; 3],
    cur: usize,
    /// The Jacobian of the residual at the current point, column-major, m rows.
    jac: [f64; 6 * P],
    damping: f64,
    kicks_used: usize,
    restarts_used: usize,
    restart_rng: Option<StdRng>,
    iterations: usize,
    history: Vec<f64>,
    /// The last step taken: (step length, damping, kicked, restarted).
    last_step: (f64, Option<f64>, bool, bool),
}

/// What a fast step proposes: the point it leads to (an index into `points`) with the length of
/// the step when it is ||dx|| itself, and its damping.
struct BallProposal {
    next: Option<(usize, Option<f64>)>,
    damping: Option<f64>,
}

impl<'a> BallSolve<'a> {
    fn new(
        chain: &Chain,
        start: &Configuration,
        kind: SolverKind,
        target: &'a Target,
        options: &'a SolverOptions,
    ) -> Self {
        let mut rows = [0; 6];
        let mut m = 0;
        for row in target.mask.rows() {
            rows[m] = row;
            m += 1;
        }
        let reach = if target.orientation.is_none() && target.is_position_only() {
            chain.reach(start)
        } else {
            None
        };
        let mut solve = BallSolve {
            chain: BallChain::of(chain, start),
            kind,
            target,
            options,
            rows,
            m,
            reach,
            points: [Point::new(); 3],
            cur: 0,
            jac: [0.0; 6 * P],
            damping: options.initial_damping,
            kicks_used: 0,
            restarts_used: 0,
            restart_rng: None,
            iterations: 0,
            history: Vec::with_capacity(32),
            last_step: (0.0, None, false, false),
        };
        solve.points[0].set_omegas(solve.chain.n, |i| start.joint_rotations[i]);
        solve.evaluate(0);
        let first = solve.points[0].norm;
        solve.history.push(first);
        solve
    }

    fn p(&self) -> usize {
        3 * self.chain.n
    }

    fn current(&self) -> &Point {
        &self.points[self.cur]
    }

    /// The two points other than the current one.
    fn spare(&self) -> (usize, usize) {
        ((self.cur + 1) % 3, (self.cur + 2) % 3)
    }

    /// Forward kinematics and the residual of `self.points[i].rotations`.
    fn evaluate(&mut self, i: usize) {
        let chain = &self.chain;
        let point = &mut self.points[i];
        let mut frame = Rotation3::identity();
        let mut position = chain.base;
        for j in 0..chain.n {
            if let Some(mount) = &chain.mounts[j] {
                frame *= mount;
            }
            frame *= point.rotations[j];
            point.positions[j] = position;
            point.frames[j] = frame;
            position += frame * chain.bones[j];
        }
        point.tip = position;
        let (target, w, m) = (self.target, self.options.orientation_weight, self.m);
        let dp = position - target.position;
        let rotation = target
            .orientation
            .as_ref()
            .map(|goal| log(&(goal.transpose() * frame)));
        let dr = rotation.unwrap_or_else(Vector3::zeros) * w;
        for (slot, &row) in point.e.iter_mut().zip(&self.rows[..m]) {
            *slot = if row < 3 { dp[row] } else { dr[row - 3] };
        }
        point.norm = norm(&point.e[..m]);
        point.position = target.mask.position_norm(&dp);
        point.rotation = rotation;
        point.rotation_norm = rotation.map(|r| target.mask.rotation_norm(&r));
    }

    /// Point `into` = the current point moved by `dx` on the manifold, R_i <- R_i exp(hat(dx_i)).
    fn trial(&mut self, dx: &[f64], into: usize) {
        let n = self.chain.n;
        let (from, to) = if self.cur < into {
            let (a, b) = self.points.split_at_mut(into);
            (&a[self.cur], &mut b[0])
        } else {
            let (a, b) = self.points.split_at_mut(self.cur);
            (&b[0], &mut a[into])
        };
        for i in 0..n {
            let d = Vector3::new(dx[3 * i], dx[3 * i + 1], dx[3 * i + 2]);
            to.rotations[i] = from.rotations[i] * exp(&d);
        }
        to.omegas_known = false;
        self.evaluate(into);
    }

    /// The Jacobian of the residual at the current point into `self.jac`.
    fn jacobian(&mut self) {
        let (n, m) = (self.chain.n, self.m);
        let point = &self.points[self.cur];
        let end_t = point.frames[n - 1].transpose();
        let weighted = point.rotation.map(|r| {
            let inverse = right_jacobian_inverse(&r);
            // At exactly pi the closed form of J_r^-1 is 0/0; the identity keeps the direction usable.
            let inverse = if inverse.iter().all(|c| c.is_finite()) {
                inverse
            } else {
                Matrix3::identity()
            };
            inverse * self.options.orientation_weight
        });
        for i in 0..n {
            let frame = point.frames[i].matrix();
            let lever = point.tip - point.positions[i];
            let angular = weighted.map(|a| a * (end_t.matrix() * frame));
            for c in 0..3 {
                let linear = frame.column(c).cross(&lever);
                let k = 3 * i + c;
                let column = &mut self.jac[k * m..(k + 1) * m];
                for (slot, &row) in column.iter_mut().zip(&self.rows[..m]) {
                    *slot = if row < 3 {
                        linear[row]
                    } else {
                        angular.map_or(0.0, |a| a[(row - 3, c)])
                    };
                }
            }
        }
    }

    /// -beta J^T e, beta fixed or optimal (0 where J J^T e = 0), as least_squares.rs's
    /// `transpose_direction`.
    fn transpose_direction(&self, step: TransposeStep, dx: &mut [f64]) {
        let (m, p) = (self.m, self.p());
        let e = &self.current().e[..m];
        let cols = &self.jac[..p * m];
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
                let denominator = DVectorView::from_slice(&jjte[..m], m).norm_squared();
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

    /// The step's length when it is ||dx|| itself (least_squares.rs's `trial`: on the manifold the
    /// tangent norm of a step with every |delta_i| < pi).
    fn exact_length(dx: &[f64]) -> Option<f64> {
        let length = norm(dx);
        (length < 3.0).then_some(length)
    }

    /// The first of dx, dx/2, ... (dx scaled to at most [`MAX_NEWTON_STEP`]) that lowers ||e||,
    /// into point `into`, with its length if exact; `None` if none.
    fn line_search(&mut self, dx: &mut [f64], into: usize) -> Option<Option<f64>> {
        let length = norm(dx);
        if length.is_nan() || length < NO_STEP {
            return None;
        }
        if length > MAX_NEWTON_STEP {
            dx.iter_mut().for_each(|v| *v *= MAX_NEWTON_STEP / length);
        }
        let current = self.current().norm;
        for _ in 0..LINE_SEARCH_HALVINGS {
            self.trial(dx, into);
            if self.points[into].norm < current {
                return Some(Self::exact_length(dx));
            }
            dx.iter_mut().for_each(|v| *v *= 0.5);
        }
        None
    }

    /// least_squares.rs's `newton_step`.
    fn newton_step(&mut self) -> BallProposal {
        self.jacobian();
        let (m, p) = (self.m, self.p());
        let cutoff = self.options.singular_value_cutoff;
        let e = self.current().e;
        let mut dx = [0.0; P];
        let cols = &self.jac[..p * m];
        ColumnSolver::new(cols, m).pseudo_inverse_into(cols, &e[..m], cutoff, &mut dx[..p]);
        dx[..p].iter_mut().for_each(|v| *v = -*v);
        let (a, b) = self.spare();
        let newton = self.line_search(&mut dx[..p], a);
        let current = self.current().norm;
        let next = match newton {
            Some(length) if self.points[a].norm <= 0.5 * current => Some((a, length)),
            _ => {
                let mut direction = [0.0; P];
                self.transpose_direction(TransposeStep::Optimal, &mut direction[..p]);
                let gradient = self.line_search(&mut direction[..p], b);
                match (newton, gradient) {
                    (Some(la), Some(lb)) => Some(if self.points[b].norm < self.points[a].norm {
                        (b, lb)
                    } else {
                        (a, la)
                    }),
                    (Some(la), None) => Some((a, la)),
                    (None, Some(lb)) => Some((b, lb)),
                    (None, None) => None,
                }
            }
        };
        BallProposal { next, damping: None }
    }

    /// least_squares.rs's `transpose_step`.
    fn transpose_step(&mut self) -> BallProposal {
        self.jacobian();
        let p = self.p();
        let mut dx = [0.0; P];
        self.transpose_direction(self.options.transpose_step, &mut dx[..p]);
        let into = self.spare().0;
        let next = (norm(&dx[..p]) >= NO_STEP).then(|| {
            self.trial(&dx[..p], into);
            (into, Self::exact_length(&dx[..p]))
        });
        BallProposal { next, damping: None }
    }

    /// least_squares.rs's `dls_step`.
    fn dls_step(&mut self) -> BallProposal {
        self.jacobian();
        let (m, p) = (self.m, self.p());
        let current = self.current().norm;
        let e = self.current().e;
        let mut lambda = self.damping;
        let into = self.spare().0;
        let mut solver = ColumnSolver::new(&self.jac[..p * m], m);
        while lambda <= MAX_DAMPING {
            let mut dx = [0.0; P];
            solver.damped_into(&self.jac[..p * m], &e[..m], lambda, &mut dx[..p]);
            dx[..p].iter_mut().for_each(|v| *v = -*v);
            if norm(&dx[..p]) < NO_STEP {
                break;
            }
            self.trial(&dx[..p], into);
            if self.points[into].norm < current {
                self.damping = (lambda / 3.0).max(MIN_DAMPING);
                return BallProposal {
                    next: Some((into, Self::exact_length(&dx[..p]))),
                    damping: Some(lambda),
                };
            }
            lambda *= 4.0;
        }
        self.damping = self.options.initial_damping;
        BallProposal {
            next: None,
            damping: Some(lambda),
        }
    }

    /// The distance from the target to the reachable shell r_min <= |p_n - p_0| <= r_max, when
    /// known (state.rs's `closest_possible_distance`).
    fn closest_possible_distance(&self) -> Option<f64> {
        let (r_min, r_max) = self.reach?;
        let r = (self.target.position - self.chain.base).norm();
        Some((r - r_max).max(r_min - r).max(0.0))
    }

    /// Converged, or as close as any configuration can get (state.rs's `finished_by_residual`).
    fn finished_by_residual(&self) -> Option<Outcome> {
        let point = self.current();
        let rotation_ok = point
            .rotation_norm
            .is_none_or(|r| r <= self.options.rotation_tolerance);
        if point.position <= self.options.tolerance && rotation_ok {
            return Some(Outcome::Converged);
        }
        let closest = self.closest_possible_distance()?;
        (closest > 0.0 && point.position - closest <= self.options.tolerance).then_some(
            Outcome::Unreachable {
                closest_distance: point.position,
            },
        )
    }

    /// state.rs's `stagnating`.
    fn stagnating(&self) -> bool {
        let window = self.options.progress_window;
        if window == 0 || self.history.len() <= window {
            return false;
        }
        let before = self.history[self.history.len() - 1 - window];
        self.current().norm > (1.0 - PROGRESS_FRACTION) * before
    }

    /// A spare point = the current one with every joint bent by [`KICK_ANGLE`] about its local z
    /// axis, alternating in sign, omega_i = log(R_i exp(hat(+-KICK_ANGLE e_z))) and R_i taken
    /// again from it (state.rs's `kicked_configuration` and `Candidate::new`).
    fn kick(&mut self) -> usize {
        let into = self.spare().0;
        let from = *self.current();
        self.points[into].set_omegas(self.chain.n, |i| {
            let bend = if i % 2 == 0 { KICK_ANGLE } else { -KICK_ANGLE };
            log(&(from.rotations[i] * exp(&Vector3::new(0.0, 0.0, bend))))
        });
        self.evaluate(into);
        into
    }

    /// A spare point = the closest (lowest ||e||) of [`RESTART_CANDIDATES`] random
    /// configurations, each joint log of a uniform random rotation in joint order, as
    /// [`Chain::random_configuration`] draws them (state.rs's `restart_configuration`).
    fn restart(&mut self) -> usize {
        let seed = self.options.restart_seed;
        let mut rng = self
            .restart_rng
            .take()
            .unwrap_or_else(|| StdRng::seed_from_u64(seed));
        let (mut best, mut scratch) = self.spare();
        let mut lowest: Option<f64> = None;
        for _ in 0..RESTART_CANDIDATES {
            let mut omegas = [Vector3::zeros(); MAX_BALL_JOINTS];
            for omega in &mut omegas[..self.chain.n] {
                *omega = log(&uniform_rotation(&mut rng));
            }
            self.points[scratch].set_omegas(self.chain.n, |i| omegas[i]);
            self.evaluate(scratch);
            let error = self.points[scratch].norm;
            if lowest.is_none_or(|l| error < l) {
                lowest = Some(error);
                std::mem::swap(&mut best, &mut scratch);
            }
        }
        self.restart_rng = Some(rng);
        best
    }

    /// The pose of point `i`: p_0 .. p_n, W_0 .. W_{n-1} and W_{n-1} again, and the link origins
    /// p_0 .. p_{n-1} (`fk::pose_into` for ball joints, of the same rotations).
    fn pose(&self, i: usize) -> Pose {
        let (point, n) = (&self.points[i], self.chain.n);
        let mut joint_positions = Vec::with_capacity(n + 1);
        joint_positions.extend_from_slice(&point.positions[..n]);
        joint_positions.push(point.tip);
        let mut joint_frames = Vec::with_capacity(n + 1);
        joint_frames.extend_from_slice(&point.frames[..n]);
        joint_frames.push(point.frames[n - 1]);
        Pose {
            joint_positions,
            joint_frames,
            link_origins: point.positions[..n].to_vec(),
        }
    }

    /// The tangent norm of the step from the current point to point `next`: the norm of
    /// log(R_a^T R_b) per joint with R = exp(hat(omega)) (`Chain::tangent_difference`).
    fn measured_length(&self, next: usize) -> f64 {
        let (a, b) = (self.current(), &self.points[next]);
        let mut d = [0.0; P];
        for i in 0..self.chain.n {
            let step = relative_rotation(&a.omega(i), &b.omega(i));
            d[3 * i..3 * i + 3].copy_from_slice(step.as_slice());
        }
        norm(&d[..self.p()])
    }

    /// Steps until the solve ends (state.rs's `step` and `run`).
    fn run(&mut self) -> Outcome {
        if let Some(outcome) = self.finished_by_residual() {
            return outcome;
        }
        loop {
            let proposal = match self.kind {
                SolverKind::Newton => self.newton_step(),
                SolverKind::Dls => self.dls_step(),
                _ => self.transpose_step(),
            };
            let stagnating = self.stagnating();
            let (next, length, kicked, restarted) = match proposal.next.filter(|_| !stagnating) {
                Some((next, length)) => (next, length, false, false),
                None => {
                    let closest_distance = self.current().position;
                    if self
                        .closest_possible_distance()
                        .is_some_and(|d| d > self.options.tolerance)
                    {
                        return Outcome::Unreachable { closest_distance };
                    }
                    if self.kicks_used < MAX_KICKS && self.options.restarts == 0 {
                        self.kicks_used += 1;
                        (self.kick(), None, true, false)
                    } else if self.restarts_used < self.options.restarts {
                        self.restarts_used += 1;
                        self.kicks_used = 0;
                        self.damping = self.options.initial_damping;
                        (self.restart(), None, false, true)
                    } else {
                        return Outcome::Stalled { closest_distance };
                    }
                }
            };
            self.iterations += 1;
            let step_length = length.unwrap_or_else(|| self.measured_length(next));
            self.cur = next;
            if kicked || restarted {
                self.history.clear();
            }
            let norm = self.current().norm;
            self.history.push(norm);
            self.last_step = (step_length, proposal.damping, kicked, restarted);
            if let Some(outcome) = self.finished_by_residual() {
                return outcome;
            }
            if self.iterations >= self.options.max_iterations {
                return Outcome::IterationCap;
            }
        }
    }
}

/// Solves `target` from `start` on the fast path: [`applies`] holds, and `target` and `start` are
/// checked (state.rs's `checked_inputs`).
pub(super) fn solve(
    chain: &Chain,
    target: &Target,
    kind: SolverKind,
    options: &SolverOptions,
    start: Configuration,
) -> Solution {
    let mut fast = BallSolve::new(chain, &start, kind, target, options);
    let start_pose = fast.pose(0);
    let (first_position, first_rotation) = (fast.points[0].position, fast.points[0].rotation_norm);
    let outcome = fast.run();
    let last = fast.current();
    let mut configuration = start.clone();
    for (i, omega) in configuration.joint_rotations.iter_mut().enumerate() {
        *omega = last.omega(i);
    }
    let pose = fast.pose(fast.cur);
    let mut trace = Vec::with_capacity(2);
    trace.push(Iteration {
        index: 0,
        pose: start_pose,
        configuration: start,
        position_residual: first_position,
        rotation_residual: first_rotation,
        step_length: 0.0,
        smallest_singular_value: None,
        damping: None,
        kicked: false,
        restarted: false,
    });
    if fast.iterations > 0 {
        let (step_length, damping, kicked, restarted) = fast.last_step;
        trace.push(Iteration {
            index: fast.iterations,
            configuration: configuration.clone(),
            pose: pose.clone(),
            position_residual: last.position,
            rotation_residual: last.rotation_norm,
            step_length,
            smallest_singular_value: None,
            damping,
            kicked,
            restarted,
        });
    }
    Solution {
        solver: kind,
        outcome,
        iterations: fast.iterations,
        position_residual: last.position,
        rotation_residual: last.rotation_norm,
        joints_at_limits: chain.joints_at_limits(&configuration, LIMIT_REPORT_TOLERANCE),
        configuration,
        pose,
        trace,
        restarts: fast.restarts_used,
    }
}
