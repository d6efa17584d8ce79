//! The fast path of [`solve`](super::solve) for a serial arm: hinge, prismatic and fixed joints
//! with the base and the bones fixed (every URDF arm), solved by newton, dls or transpose without
//! a trace ([`SolverOptions::record_trace`] off) and with an analytic Jacobian. `solve` takes it by
//! itself; [`SolverState`](super::SolverState), which an animation steps, always runs the general
//! code.
//!
//! The algorithm is that of the general code step for step (fast.rs's [`fast::run`], shared with
//! the ball-joint fast path): the same steps (least_squares.rs), damping rule, line search, joints
//! held at the limits they push against, kicks, restarts (the same random draws), progress window
//! and outcomes. Only the arithmetic is specialised:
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
use rand::rngs::StdRng;

use crate::chain::fk::pose_of;
use crate::chain::jacobian::JacobianKind;
use crate::chain::model::{Chain, Configuration, JointKind, JointLimits, random_joint_value};

use super::fast::{self, FastPath, PointResidual};
use super::least_squares::pushes_out;
use super::state::RESTART_CANDIDATES;
use super::{KICK_ANGLE, Outcome, Solution, SolverKind, SolverOptions, Target};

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

/// A solve on the fast path: the points and the Jacobian (the rest of the state is
/// [`fast::run`]'s).
struct FastSolve<'a> {
    arm: &'a SerialArm,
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
}

impl<'a> FastSolve<'a> {
    /// A solve of `target` on `arm` yet to start (its current point all zeros).
    fn new(arm: &'a SerialArm, target: &'a Target, options: &'a SolverOptions) -> Self {
        let (rows, m) = fast::mask_rows(target);
        FastSolve {
            arm,
            target,
            options,
            rows,
            m,
            points: [Point::new(); 3],
            cur: 0,
            jac: [0.0; 6 * MAX_FAST_JOINTS],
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
        let w = self.options.orientation_weight;
        let point = &mut self.points[i];
        self.arm.forward_kinematics(point);
        let end = Rotation3::from_matrix_unchecked(point.frame);
        point.residual = PointResidual::of(self.target, &self.rows[..self.m], w, &point.tip, &end);
    }

    /// Point `into` = the current point moved by `dx`, each value projected into its limits (a
    /// slider's clamped, a hinge's [`JointLimits::project_angle`]d, as `Chain::retract` does).
    ///
    /// [`JointLimits::project_angle`]: crate::chain::JointLimits::project_angle
    fn trial(&mut self, dx: &[f64], into: usize) {
        let q = self.points[self.cur].q;
        let point = &mut self.points[into];
        for (j, joint) in self.arm.joints.iter().enumerate() {
            let v = q[j] + dx[j];
            point.q[j] = match joint.limits {
                None => v,
                Some(l) if joint.prismatic => l.clamp(v),
                Some(l) => l.project_angle(v),
            };
        }
        self.evaluate(into);
    }

    /// The Jacobian of the residual at the current point into `self.jac`.
    fn jacobian(&mut self) {
        let (n, m) = (self.n(), self.m);
        let point = &self.points[self.cur];
        let weight = self.options.orientation_weight;
        let weighted = point
            .residual
            .rotation
            .map(|r| fast::weighted_inverse(&r, weight) * point.frame.transpose());
        // Without an orientation target no mask keeps the rotation rows (`Target::with_mask`).
        let weighted = weighted.unwrap_or_else(Matrix3::zeros);
        let columns = (self.arm.joints.iter())
            .zip(&point.axes[..n])
            .zip(&point.origins[..n])
            .zip(self.jac[..n * m].chunks_exact_mut(m));
        for (((joint, z), origin), column) in columns {
            let (linear, angular) = if joint.prismatic {
                (*z, Vector3::zeros())
            } else {
                (z.cross(&(point.tip - origin)), weighted * z)
            };
            fast::write_column(column, &self.rows[..m], &linear, &angular);
        }
    }

    /// `solve(columns, dx)` with the joints held that sit at a limit the step pushes against,
    /// solved again from the other columns until no more are caught (least_squares.rs's
    /// `limited_step`); held entries are 0.
    fn limited_step(&self, dx: &mut [f64], mut solve: impl FnMut(&[f64], &mut [f64])) {
        let (n, m) = (self.n(), self.m);
        solve(&self.jac[..n * m], &mut dx[..n]);
        if self.arm.joints.iter().all(|j| j.stops.is_none()) {
            return;
        }
        let x = &self.points[self.cur].q;
        let mut held = [false; MAX_FAST_JOINTS];
        loop {
            let mut caught = false;
            for (k, joint) in self.arm.joints.iter().enumerate() {
                if let Some(l) = &joint.stops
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

    /// Entry k of the descent direction -J^T e at the current point (`self.jac` computed there).
    fn descent(&self, k: usize) -> f64 {
        let m = self.m;
        -self.jac[k * m..(k + 1) * m]
            .iter()
            .zip(&self.current().residual.e[..m])
            .map(|(a, b)| a * b)
            .sum::<f64>()
    }

    /// state.rs's `held_at_limits`: some joint at a limit that -J^T e pushes against.
    fn held_at_limits(&mut self) -> bool {
        if self.arm.joints.iter().all(|j| j.stops.is_none()) {
            return false;
        }
        self.jacobian();
        let q = &self.current().q;
        (self.arm.joints.iter().enumerate())
            .any(|(k, joint)| joint.stops.is_some_and(|l| pushes_out(q[k], &l, self.descent(k))))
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

    /// state.rs's `restart_draw_limits`: each joint's limits, or with n <= m the half away from
    /// the stop that the descent -J^T e pushes a held joint against (the Jacobian computed at the
    /// current point into `self.jac`).
    fn restart_draw_limits(&mut self) -> [Option<JointLimits>; MAX_FAST_JOINTS] {
        let mut limits = [None; MAX_FAST_JOINTS];
        let far = self.n() <= self.m;
        if far && self.arm.joints.iter().any(|j| j.stops.is_some()) {
            self.jacobian();
        }
        for (k, joint) in self.arm.joints.iter().enumerate() {
            limits[k] = joint.limits;
            if let Some(stop) = joint.stops.filter(|_| far) {
                let descent = self.descent(k);
                if pushes_out(self.current().q[k], &stop, descent) {
                    limits[k] = Some(stop.far_half(descent < 0.0));
                }
            }
        }
        limits
    }

    /// A spare point = the closest (lowest ||e||) of [`RESTART_CANDIDATES`] random
    /// configurations within the limits (a held joint's far half, `restart_draw_limits`), drawn
    /// as [`Chain::random_configuration`] draws them (state.rs's `restart_configuration`);
    /// returns its index.
    fn restart(&mut self, rng: &mut StdRng) -> usize {
        let limits = self.restart_draw_limits();
        let (mut best, mut scratch) = self.spare();
        let mut lowest: Option<f64> = None;
        for _ in 0..RESTART_CANDIDATES {
            for (j, joint) in self.arm.joints.iter().enumerate() {
                let kind = if joint.prismatic {
                    JointKind::Prismatic { axis: joint.axis }
                } else {
                    JointKind::Hinge { axis: joint.axis }
                };
                self.points[scratch].q[j] = random_joint_value(&kind, limits[j], rng);
            }
            self.evaluate(scratch);
            let error = self.points[scratch].residual.norm;
            if lowest.is_none_or(|l| error < l) {
                lowest = Some(error);
                std::mem::swap(&mut best, &mut scratch);
            }
        }
        if lowest.is_none() {
            self.points[best] = self.points[self.cur];
        }
        best
    }
}

impl FastPath for FastSolve<'_> {
    fn shape(&self) -> (usize, usize) {
        (self.n(), self.m)
    }

    fast::point_accessors!();

    fn jacobian(&mut self) {
        FastSolve::jacobian(self);
    }

    fn columns(&self) -> &[f64] {
        &self.jac[..self.n() * self.m]
    }

    fn trial(&mut self, dx: &[f64], into: usize) {
        FastSolve::trial(self, dx, into);
    }

    fn limited_step(&self, dx: &mut [f64], solve: impl FnMut(&[f64], &mut [f64])) {
        FastSolve::limited_step(self, dx, solve);
    }

    fn finished(&self) -> Option<Outcome> {
        let converged = self.points[self.cur].residual.converged(self.options);
        converged.then_some(Outcome::Converged)
    }

    /// A serial arm's reach is not known in closed form.
    fn out_of_reach(&self) -> Option<Outcome> {
        None
    }

    fn kick(&mut self) -> usize {
        FastSolve::kick(self)
    }

    fn restart(&mut self, rng: &mut StdRng) -> usize {
        FastSolve::restart(self, rng)
    }

    fn stalled(&mut self) -> Outcome {
        let closest_distance = self.points[self.cur].residual.position;
        if self.held_at_limits() {
            Outcome::StalledAtLimit { closest_distance }
        } else {
            Outcome::Stalled { closest_distance }
        }
    }

    /// The joint values' difference (a hinge's angle or a slider's displacement is its tangent).
    fn step_length(&self, next: usize) -> f64 {
        let n = self.n();
        self.points[next].q[..n]
            .iter()
            .zip(&self.points[self.cur].q[..n])
            .map(|(b, a)| (b - a) * (b - a))
            .sum::<f64>()
            .sqrt()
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
    let mut fast = FastSolve::new(&arm, target, options);
    fast.points[fast.cur].q = arm.values(chain, &start);
    fast.evaluate(fast.cur);
    let first = fast.current().residual;
    let run = fast::run(&mut fast, kind, options);
    let last = fast.current();
    let configuration = arm.configuration(&start, &last.q[..n]);
    let end = fast::End {
        pose: pose_of(chain, &configuration),
        configuration,
        position: last.residual.position,
        rotation: last.residual.rotation_norm,
    };
    let start = fast::End {
        pose: pose_of(chain, &start),
        configuration: start,
        position: first.position,
        rotation: first.rotation_norm,
    };
    fast::solution(chain, run, start, end)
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
                let mut solve = FastSolve::new(&arm, &target, &options);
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
                        solve.points[1].residual.e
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
