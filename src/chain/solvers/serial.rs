//! The fast path of [`solve`](super::solve) for a serial arm: hinge, prismatic and fixed joints
//! with the base and the bones fixed (every URDF arm), solved by newton, dls or transpose without
//! a trace ([`SolverOptions::record_trace`] off) and with an analytic Jacobian. `solve` takes it by
//! itself; [`SolverState`](super::SolverState), which an animation steps, always runs the general
//! code.
//!
//! The algorithm is that of the general code step for step: the same steps (least_squares.rs),
//! damping rule, line search, joints held at the limits they push against, kicks, restarts (the
//! same random draws), progress window and outcomes. Only the arithmetic is specialised:
//!
//! - the chain is compiled once per solve into a fixed rigid transform F_j = (R_j, t_j) before
//!   each movable joint j (its mount, with the bones and fixed joints since the previous movable
//!   joint folded in) and one after the last, F_tip;
//! - forward kinematics is the product T = F_0 A_0(q_0) F_1 A_1(q_1) ... F_tip, with A_j the
//!   rotation about the joint's axis a_j by theta_j or the translation d_j a_j, in 3 x 3 and 3 x 1
//!   arithmetic on the stack; the same pass keeps each joint's world axis z_j = W_j a_j and
//!   origin p_j;
//! - the Jacobian of the residual comes from that pass, column j
//!
//! ```text
//! hinge:      ( z_j x (p_tip - p_j),  w J_r^-1(log(R_t^T R_e)) R_e^T z_j )
//! prismatic:  ( z_j,                  0 )
//! ```
//!
//!   with the mask's rows kept (as `least_squares::residual_jacobian`);
//! - the linear solves are the general ones (Cholesky of the Gram matrix, the SVD near a
//!   singularity) on a stack buffer;
//! - nothing is allocated per iteration; the [`Solution`] (its trace: the start and the end, as
//!   without a trace) is built once at the end.

use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::chain::fk::pose_of;
use crate::chain::jacobian::JacobianKind;
use crate::chain::model::{Chain, Configuration, JointKind, random_joint_value};
use crate::so3::maps::{log, right_jacobian_inverse};

use super::least_squares::{
    LINE_SEARCH_HALVINGS, MAX_DAMPING, MAX_NEWTON_STEP, MIN_DAMPING, NO_STEP, pushes_out,
};
use super::linear::ColumnSolver;
use super::state::{LIMIT_REPORT_TOLERANCE, PROGRESS_FRACTION, RESTART_CANDIDATES};
use super::{
    Iteration, KICK_ANGLE, MAX_KICKS, Outcome, Solution, SolverKind, SolverOptions, Target, TransposeStep,
};

/// The most movable joints the fast path takes (its buffers live on the stack).
pub const MAX_FAST_JOINTS: usize = 16;

mod arm;

use arm::{Point, SerialArm};

/// Whether [`solve`](super::solve) takes the fast path for `chain`, `kind` and `options`.
pub(super) fn applies(chain: &Chain, kind: SolverKind, options: &SolverOptions) -> bool {
    let movable = chain.joints().iter().filter(|j| j.axis().is_some()).count();
    !options.record_trace
        && matches!(kind, SolverKind::Newton | SolverKind::Dls | SolverKind::Transpose)
        && options.jacobian != JacobianKind::CentralDifference
        && !chain.movable_base()
        && !chain.extensible_bones()
        && !chain.joints().contains(&JointKind::Ball)
        && (1..=MAX_FAST_JOINTS).contains(&movable)
}

/// A solve on the fast path (the fields of [`SolverState`](super::SolverState) it needs).
struct FastSolve<'a> {
    arm: &'a SerialArm,
    kind: SolverKind,
    target: &'a Target,
    options: &'a SolverOptions,
    /// The mask's rows, m of them.
    rows: [usize; 6],
    m: usize,
    /// The current point (`points[cur]`) and two trials.
    points: [Point; 3],
    cur: usize,
    /// The Jacobian of the residual at the current point, column-major, m rows.
    jac: [f64; 6 * MAX_FAST_JOINTS],
    damping: f64,
    kicks_used: usize,
    restarts_used: usize,
    restart_rng: Option<StdRng>,
    iterations: usize,
    history: Vec<f64>,
    /// The last step taken: (step length, damping, kicked, restarted).
    last_step: (f64, Option<f64>, bool, bool),
}

/// What a fast step proposes: the point it leads to (an index into `points`), and its damping.
struct FastProposal {
    next: Option<usize>,
    damping: Option<f64>,
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

impl<'a> FastSolve<'a> {
    /// A solve of `target` on `arm` yet to start (its current point all zeros).
    fn new(arm: &'a SerialArm, kind: SolverKind, target: &'a Target, options: &'a SolverOptions) -> Self {
        let mut rows = [0; 6];
        let mut m = 0;
        for row in target.mask.rows() {
            rows[m] = row;
            m += 1;
        }
        FastSolve {
            arm,
            kind,
            target,
            options,
            rows,
            m,
            points: [Point::new(); 3],
            cur: 0,
            jac: [0.0; 6 * MAX_FAST_JOINTS],
            damping: options.initial_damping,
            kicks_used: 0,
            restarts_used: 0,
            restart_rng: None,
            iterations: 0,
            history: Vec::with_capacity(32),
            last_step: (0.0, None, false, false),
        }
    }
}

impl FastSolve<'_> {
    fn n(&self) -> usize {
        self.arm.n()
    }

    fn current(&self) -> &Point {
        &self.points[self.cur]
    }

    /// The two points other than the current one.
    fn spare(&self) -> (usize, usize) {
        ((self.cur + 1) % 3, (self.cur + 2) % 3)
    }

    /// Forward kinematics and the residual of `self.points[i].q`.
    fn evaluate(&mut self, i: usize) {
        let (arm, target, w) = (self.arm, self.target, self.options.orientation_weight);
        let (rows, m) = (self.rows, self.m);
        let point = &mut self.points[i];
        arm.forward_kinematics(point);
        let dp = point.tip - target.position;
        let rotation = target
            .orientation
            .as_ref()
            .map(|goal| log(&(goal.transpose() * Rotation3::from_matrix_unchecked(point.frame))));
        let dr = rotation.unwrap_or_else(Vector3::zeros) * w;
        for (slot, &row) in point.e.iter_mut().zip(&rows[..m]) {
            *slot = if row < 3 { dp[row] } else { dr[row - 3] };
        }
        point.norm = norm(&point.e[..m]);
        point.position = target.mask.position_norm(&dp);
        point.rotation = rotation;
        point.rotation_norm = rotation.map(|r| target.mask.rotation_norm(&r));
    }

    /// Point `into` = the current point moved by `dx`, each value clamped into its limits.
    fn trial(&mut self, dx: &[f64], into: usize) {
        let q = self.points[self.cur].q;
        let point = &mut self.points[into];
        for (j, joint) in self.arm.joints.iter().enumerate() {
            let v = q[j] + dx[j];
            point.q[j] = joint.limits.map_or(v, |l| l.clamp(v));
        }
        self.evaluate(into);
    }

    /// The Jacobian of the residual at the current point into `self.jac`.
    fn jacobian(&mut self) {
        let (n, m) = (self.n(), self.m);
        let point = &self.points[self.cur];
        let weighted = point.rotation.map(|r| {
            let inverse = right_jacobian_inverse(&r);
            // At exactly pi the closed form of J_r^-1 is 0/0; the identity keeps the direction usable.
            let inverse = if inverse.iter().all(|c| c.is_finite()) {
                inverse
            } else {
                Matrix3::identity()
            };
            inverse * self.options.orientation_weight * point.frame.transpose()
        });
        for j in 0..n {
            let z = point.axes[j];
            let (linear, angular) = if self.arm.joints[j].prismatic {
                (z, Vector3::zeros())
            } else {
                (
                    z.cross(&(point.tip - point.origins[j])),
                    weighted.map_or_else(Vector3::zeros, |a| a * z),
                )
            };
            let column = &mut self.jac[j * m..(j + 1) * m];
            if m == 6 {
                // The full mask keeps every row in order.
                column[..3].copy_from_slice(linear.as_slice());
                column[3..].copy_from_slice(angular.as_slice());
                continue;
            }
            for (slot, &row) in column.iter_mut().zip(&self.rows[..m]) {
                *slot = if row < 3 { linear[row] } else { angular[row - 3] };
            }
        }
    }

    /// `solve(columns, dx)` with the joints held that sit at a limit the step pushes against,
    /// solved again from the other columns until no more are caught (least_squares.rs's
    /// `limited_step`); held entries are 0.
    fn limited_step(&self, dx: &mut [f64], mut solve: impl FnMut(&[f64], &mut [f64])) {
        let (n, m) = (self.n(), self.m);
        solve(&self.jac[..n * m], &mut dx[..n]);
        if self.arm.joints.iter().all(|j| j.limits.is_none()) {
            return;
        }
        let x = &self.points[self.cur].q;
        let mut held = [false; MAX_FAST_JOINTS];
        loop {
            let mut caught = false;
            for (k, joint) in self.arm.joints.iter().enumerate() {
                if let Some(l) = &joint.limits
                    && !held[k]
                    && pushes_out(x[k], l, dx[k])
                {
                    held[k] = true;
                    caught = true;
                }
            }
            if !caught {
                return;
            }
            let mut free = [0; MAX_FAST_JOINTS];
            let mut count = 0;
            let mut columns = [0.0; 6 * MAX_FAST_JOINTS];
            for k in (0..n).filter(|&k| !held[k]) {
                free[count] = k;
                columns[count * m..(count + 1) * m].copy_from_slice(&self.jac[k * m..(k + 1) * m]);
                count += 1;
            }
            dx[..n].fill(0.0);
            if count == 0 {
                return;
            }
            let mut step = [0.0; MAX_FAST_JOINTS];
            solve(&columns[..count * m], &mut step[..count]);
            for (&k, &v) in free[..count].iter().zip(&step) {
                dx[k] = v;
            }
        }
    }

    /// -beta J^T e for the columns `cols`, beta fixed or optimal (0 where J J^T e = 0).
    fn transpose_direction(&self, cols: &[f64], step: TransposeStep, dx: &mut [f64]) {
        let m = self.m;
        let e = &self.points[self.cur].e[..m];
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

    /// The first of dx, dx/2, ... (dx scaled to at most [`MAX_NEWTON_STEP`]) that lowers ||e||,
    /// into point `into`; false if none.
    fn line_search(&mut self, dx: &mut [f64], into: usize) -> bool {
        let length = norm(dx);
        if length.is_nan() || length < NO_STEP {
            return false;
        }
        if length > MAX_NEWTON_STEP {
            dx.iter_mut().for_each(|v| *v *= MAX_NEWTON_STEP / length);
        }
        let current = self.current().norm;
        for _ in 0..LINE_SEARCH_HALVINGS {
            self.trial(dx, into);
            if self.points[into].norm < current {
                return true;
            }
            dx.iter_mut().for_each(|v| *v *= 0.5);
        }
        false
    }

    /// least_squares.rs's `newton_step`.
    fn newton_step(&mut self) -> FastProposal {
        self.jacobian();
        let n = self.n();
        let (m, cutoff) = (self.m, self.options.singular_value_cutoff);
        let e = self.current().e;
        let mut dx = [0.0; MAX_FAST_JOINTS];
        self.limited_step(&mut dx, |cols, out| {
            ColumnSolver::new(cols, m).pseudo_inverse_into(cols, &e[..m], cutoff, out);
            out.iter_mut().for_each(|v| *v = -*v);
        });
        let (a, b) = self.spare();
        let newton = self.line_search(&mut dx[..n], a);
        let current = self.current().norm;
        let next = if newton && self.points[a].norm <= 0.5 * current {
            Some(a)
        } else {
            let mut direction = [0.0; MAX_FAST_JOINTS];
            self.limited_step(&mut direction, |cols, out| {
                self.transpose_direction(cols, TransposeStep::Optimal, out);
            });
            let gradient = self.line_search(&mut direction[..n], b);
            match (newton, gradient) {
                (true, true) => Some(if self.points[b].norm < self.points[a].norm {
                    b
                } else {
                    a
                }),
                (true, false) => Some(a),
                (false, true) => Some(b),
                (false, false) => None,
            }
        };
        FastProposal { next, damping: None }
    }

    /// least_squares.rs's `transpose_step`.
    fn transpose_step(&mut self) -> FastProposal {
        self.jacobian();
        let n = self.n();
        let step = self.options.transpose_step;
        let mut dx = [0.0; MAX_FAST_JOINTS];
        self.limited_step(&mut dx, |cols, out| self.transpose_direction(cols, step, out));
        let into = self.spare().0;
        let next = (norm(&dx[..n]) >= NO_STEP).then(|| {
            self.trial(&dx, into);
            into
        });
        FastProposal { next, damping: None }
    }

    /// least_squares.rs's `dls_step`.
    fn dls_step(&mut self) -> FastProposal {
        self.jacobian();
        let (n, m) = (self.n(), self.m);
        let current = self.current().norm;
        let e = self.current().e;
        let mut lambda = self.damping;
        let into = self.spare().0;
        let mut full = ColumnSolver::new(&self.jac[..n * m], m);
        while lambda <= MAX_DAMPING {
            let mut dx = [0.0; MAX_FAST_JOINTS];
            self.limited_step(&mut dx, |cols, out| {
                if cols.len() == n * m {
                    full.damped_into(cols, &e[..m], lambda, out);
                } else {
                    ColumnSolver::new(cols, m).damped_into(cols, &e[..m], lambda, out);
                }
                out.iter_mut().for_each(|v| *v = -*v);
            });
            if norm(&dx[..n]) < NO_STEP {
                break;
            }
            self.trial(&dx, into);
            if self.points[into].norm < current {
                self.damping = (lambda / 3.0).max(MIN_DAMPING);
                return FastProposal {
                    next: Some(into),
                    damping: Some(lambda),
                };
            }
            lambda *= 4.0;
        }
        self.damping = self.options.initial_damping;
        FastProposal {
            next: None,
            damping: Some(lambda),
        }
    }

    fn converged(&self) -> bool {
        let point = self.current();
        point.position <= self.options.tolerance
            && point
                .rotation_norm
                .is_none_or(|r| r <= self.options.rotation_tolerance)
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

    /// state.rs's `held_at_limits`: some joint at a limit that -J^T e pushes against.
    fn held_at_limits(&mut self) -> bool {
        if self.arm.joints.iter().all(|j| j.limits.is_none()) {
            return false;
        }
        self.jacobian();
        let m = self.m;
        let point = self.current();
        self.arm
            .joints
            .iter()
            .zip(self.jac.chunks_exact(m))
            .enumerate()
            .any(|(k, (joint, c))| {
                let descent = -c.iter().zip(&point.e[..m]).map(|(a, b)| a * b).sum::<f64>();
                joint.limits.is_some_and(|l| pushes_out(point.q[k], &l, descent))
            })
    }

    /// A spare point = the current one bent by [`KICK_ANGLE`] at every hinge, alternating in sign by the
    /// chain's joint index (state.rs's `kicked_configuration`).
    fn kick(&mut self) -> usize {
        let mut dx = [0.0; MAX_FAST_JOINTS];
        for (d, joint) in dx.iter_mut().zip(&self.arm.joints) {
            if !joint.prismatic {
                *d = if joint.joint % 2 == 0 {
                    KICK_ANGLE
                } else {
                    -KICK_ANGLE
                };
            }
        }
        let into = self.spare().0;
        self.trial(&dx, into);
        into
    }

    /// A spare point = the closest (lowest ||e||) of [`RESTART_CANDIDATES`] random
    /// configurations within the limits, drawn as [`Chain::random_configuration`] draws them
    /// (state.rs's `restart_configuration`); returns its index.
    fn restart(&mut self, chain: &Chain) -> usize {
        let seed = self.options.restart_seed;
        let mut rng = self
            .restart_rng
            .take()
            .unwrap_or_else(|| StdRng::seed_from_u64(seed));
        let (mut best, mut scratch) = self.spare();
        let mut lowest: Option<f64> = None;
        for _ in 0..RESTART_CANDIDATES {
            for (j, joint) in self.arm.joints.iter().enumerate() {
                let kind = &chain.joints()[joint.joint];
                self.points[scratch].q[j] = random_joint_value(kind, joint.limits, &mut rng);
            }
            self.evaluate(scratch);
            let error = self.points[scratch].norm;
            if lowest.is_none_or(|l| error < l) {
                lowest = Some(error);
                std::mem::swap(&mut best, &mut scratch);
            }
        }
        if lowest.is_none() {
            self.points[best] = self.points[self.cur];
        }
        self.restart_rng = Some(rng);
        best
    }

    /// Steps until the solve ends (state.rs's `step` and `run`).
    fn run(&mut self, chain: &Chain) -> Outcome {
        if self.converged() {
            return Outcome::Converged;
        }
        loop {
            let proposal = match self.kind {
                SolverKind::Newton => self.newton_step(),
                SolverKind::Dls => self.dls_step(),
                _ => self.transpose_step(),
            };
            let stagnating = self.stagnating();
            let (next, kicked, restarted) = match proposal.next.filter(|_| !stagnating) {
                Some(next) => (next, false, false),
                None => {
                    if self.kicks_used < MAX_KICKS && self.options.restarts == 0 {
                        self.kicks_used += 1;
                        (self.kick(), true, false)
                    } else if self.restarts_used < self.options.restarts {
                        self.restarts_used += 1;
                        self.kicks_used = 0;
                        self.damping = self.options.initial_damping;
                        (self.restart(chain), false, true)
                    } else {
                        let closest_distance = self.current().position;
                        return if self.held_at_limits() {
                            Outcome::StalledAtLimit { closest_distance }
                        } else {
                            Outcome::Stalled { closest_distance }
                        };
                    }
                }
            };
            self.iterations += 1;
            let n = self.n();
            let step_length = self.points[next].q[..n]
                .iter()
                .zip(&self.points[self.cur].q[..n])
                .map(|(b, a)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt();
            self.cur = next;
            if kicked || restarted {
                self.history.clear();
            }
            self.history.push(self.current().norm);
            self.last_step = (step_length, proposal.damping, kicked, restarted);
            if self.converged() {
                return Outcome::Converged;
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
    let arm = SerialArm::of(chain, &start);
    let n = arm.n();
    let mut fast = FastSolve::new(&arm, kind, target, options);
    fast.points[fast.cur].q = arm.values(chain, &start);
    fast.evaluate(fast.cur);
    let first = *fast.current();
    fast.history.push(first.norm);
    let outcome = fast.run(chain);
    let last = *fast.current();
    let configuration = arm.configuration(&start, &last.q[..n]);
    let pose = pose_of(chain, &configuration);
    let mut trace = Vec::with_capacity(2);
    trace.push(Iteration {
        index: 0,
        pose: pose_of(chain, &start),
        configuration: start,
        position_residual: first.position,
        rotation_residual: first.rotation_norm,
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

#[cfg(test)]
mod tests {
    use rand::SeedableRng;
    use rand::rngs::StdRng;

    use super::arm::*;
    use super::*;
    use crate::chain::urdf::{UrdfArm, parse_urdf};

    fn arms() -> Vec<UrdfArm> {
        [
            include_str!("../../../tests/data/robots/lbr_iiwa_14_r820.urdf"),
            include_str!("../../../tests/data/robots/puma560_robot.urdf"),
            include_str!("../../../tests/data/robots/slider_arm.urdf"),
        ]
        .iter()
        .map(|text| parse_urdf(text, "test", None, None).unwrap())
        .collect()
    }

    /// [`sin_cos`] against libm's sin and cos: random angles within the joint-limit range and far
    /// beyond it, quadrant boundaries, signed zeros, and the handover to libm.
    #[test]
    fn the_fast_sine_and_cosine_match_libm() {
        use rand::Rng;
        let mut rng = StdRng::seed_from_u64(2);
        let mut angles: Vec<f64> = (0..100_000).map(|_| rng.random_range(-20.0..20.0)).collect();
        angles.extend((0..20_000).map(|_| rng.random_range(-FAST_SIN_COS_RANGE..FAST_SIN_COS_RANGE)));
        for k in -64..=64 {
            let edge = f64::from(k) * std::f64::consts::FRAC_PI_4;
            angles.extend([edge, edge.next_up(), edge.next_down()]);
        }
        angles.extend([
            0.0,
            -0.0,
            1e-300,
            FAST_SIN_COS_RANGE,
            2.0 * FAST_SIN_COS_RANGE,
            f64::NAN,
        ]);
        for x in angles {
            let (s, c) = sin_cos(x);
            if x.is_nan() {
                assert!(s.is_nan() && c.is_nan());
                continue;
            }
            assert!((s - x.sin()).abs() <= 2.5e-16, "sin({x}) = {s} vs {}", x.sin());
            assert!((c - x.cos()).abs() <= 2.5e-16, "cos({x}) = {c} vs {}", x.cos());
        }
    }

    /// The compiled arm's forward kinematics is the chain's: the tip, its orientation, and every
    /// movable joint's world axis and origin, at random joint values.
    #[test]
    fn compiled_forward_kinematics_matches_the_chain() {
        let mut rng = StdRng::seed_from_u64(4);
        for urdf in arms() {
            let arm = SerialArm::of(&urdf.chain, &urdf.start);
            for _ in 0..20 {
                let config = urdf.chain.random_configuration(&urdf.start, &mut rng);
                let pose = urdf.chain.forward_kinematics(&config).unwrap();
                let mut point = Point::new();
                point.q = arm.values(&urdf.chain, &config);
                arm.forward_kinematics(&mut point);
                assert!((point.tip - pose.end_effector()).norm() < 1e-13, "{}", urdf.robot);
                assert!((point.frame - pose.end_orientation().matrix()).amax() < 1e-13);
                for (j, joint) in arm.joints.iter().enumerate() {
                    let frame = pose.joint_frames[joint.joint];
                    assert!((point.axes[j] - frame * joint.axis.into_inner()).norm() < 1e-13);
                    assert!((point.origins[j] - pose.joint_positions[joint.joint]).norm() < 1e-13);
                }
                // And back: the configuration of the values is the one they came from.
                let back = arm.configuration(&urdf.start, &point.q[..arm.n()]);
                assert_eq!(urdf.chain.joint_values(&back), urdf.chain.joint_values(&config));
            }
        }
    }

    /// The residual's Jacobian (position rows and w J_r^-1 R_e^T z orientation rows, masked)
    /// against central differences of the residual itself, with an orientation weight != 1 and a
    /// mask that drops a row.
    #[test]
    fn the_jacobian_is_the_derivative_of_the_residual() {
        let mut rng = StdRng::seed_from_u64(8);
        let h = 1e-6;
        for urdf in arms() {
            let arm = SerialArm::of(&urdf.chain, &urdf.start);
            let n = arm.n();
            for trial in 0..10 {
                let goal = urdf.chain.random_configuration(&urdf.start, &mut rng);
                let pose = urdf.chain.forward_kinematics(&goal).unwrap();
                let mut target = Target::pose(pose.end_effector(), pose.end_orientation());
                if trial % 2 == 1 {
                    target = target
                        .with_mask(crate::chain::ComponentMask([
                            true, false, true, true, true, false,
                        ]))
                        .unwrap();
                }
                let options = SolverOptions {
                    orientation_weight: 0.7,
                    ..SolverOptions::default()
                };
                let mut solve = FastSolve::new(&arm, SolverKind::Dls, &target, &options);
                let at = urdf.chain.random_configuration(&urdf.start, &mut rng);
                solve.points[0].q = arm.values(&urdf.chain, &at);
                solve.evaluate(0);
                solve.jacobian();
                let m = solve.m;
                for j in 0..n {
                    let mut residual = |delta: f64| {
                        solve.points[1].q = solve.points[0].q;
                        solve.points[1].q[j] += delta;
                        solve.evaluate(1);
                        solve.points[1].e
                    };
                    let (plus, minus) = (residual(h), residual(-h));
                    for r in 0..m {
                        let numeric = (plus[r] - minus[r]) / (2.0 * h);
                        let analytic = solve.jac[j * m + r];
                        assert!(
                            (numeric - analytic).abs() < 1e-7,
                            "{} joint {j} row {r}: {analytic} vs {numeric}",
                            urdf.robot
                        );
                    }
                }
            }
        }
    }
}
