//! The fast path of [`solve`](super::solve) for the lecture's chains of ball joints: every joint
//! a ball joint (omega_i in R^3, R_i = exp(hat(omega_i)), three parameters), the base and the
//! bones fixed, solved by newton, dls or transpose without a trace ([`SolverOptions::record_trace`]
//! off) with an analytic Jacobian (the default on-manifold one, [`JacobianKind::Manifold`], or the
//! exact and the lecture's angle-axis ones). `solve` takes it by itself;
//! [`SolverState`](super::SolverState), which an animation steps, always runs the general code,
//! and so does every other chain, solver and the numeric Jacobian.
//!
//! The algorithm is that of the general code step for step (fast.rs's [`fast::run`], shared with
//! the serial-arm fast path): the same steps (least_squares.rs), damping rule, line search, kicks,
//! restarts (the same random draws), progress window, the reachable shell's outcomes (state.rs)
//! and linear solves (linear.rs: the Cholesky factorisation of the 3 x 3 Gram matrix J J^T of a
//! position target, with the exactly zero row of the straight rest pose set aside; the SVD near
//! a singularity). Only the bookkeeping is specialised:
//!
//! - a point holds the local rotations R_i and, from one forward kinematics pass
//!
//! ```text
//! W_i = W_{i-1} M_i R_i,   p_0 = T_0,   p_{i+1} = p_i + W_i l_i u_i
//! ```
//!
//!   each joint's world frame W_i and position p_i, the tip p_n and its orientation R_e = W_{n-1},
//!   all on the stack;
//! - a step on the manifold, R_i <- R_i exp(hat(delta_i)), keeps the product; omega_i = log(R_i)
//!   (what the general code stores after every trial) is taken only for the configuration the
//!   solve returns and where a step's length must be measured, so a trial costs one exp per joint
//!   and no log; an angle-axis step is omega_i <- omega_i + delta_i, R_i = exp(hat(omega_i));
//! - the Jacobian of the residual comes from the current point's pass, the three columns of
//!   joint i (c = 0, 1, 2) on the manifold
//!
//! ```text
//! ( W_i e_c x (p_n - p_i),   w J_r^-1(log(R_t^T R_e)) R_e^T W_i e_c )
//! ```
//!
//!   with the mask's rows kept (as `least_squares::residual_jacobian`), and for the angle-axis
//!   Jacobians that 3 x 3 block times J_r(omega_i) (exact) or exp(hat(omega_i))^T (the lecture's);
//! - nothing is allocated per iteration (only the SVD of a singular Jacobian allocates); the
//!   [`Solution`] (its trace: the start and the end, as without a trace) is built once at the end,
//!   with the poses of the rotations R_i, as the general code reports them.

use nalgebra::{Matrix3, Rotation3, Vector3};
use rand::rngs::StdRng;

use crate::chain::fk::Pose;
use crate::chain::jacobian::JacobianKind;
use crate::chain::model::{Chain, Configuration, JointKind, Parameterisation};
use crate::chain::parameters::{relative_rotation, wrap_angle_axis};
use crate::so3::maps::{exp, log, right_jacobian};
use crate::so3::sampling::uniform_rotation;

use super::fast::{self, FastPath, MAX_PARAMETERS, PointResidual, norm};
use super::state::RESTART_CANDIDATES;
use super::{KICK_ANGLE, Outcome, Solution, SolverKind, SolverOptions, Target};

/// The most ball joints the fast path takes (its buffers live on the stack): 24 parameters.
pub const MAX_BALL_JOINTS: usize = 8;

const _: () = assert!(3 * MAX_BALL_JOINTS <= MAX_PARAMETERS);

/// The points of chains of up to this many joints (the lecture's three or four bones) are held in
/// arrays of this size, the longer ones in arrays of [`MAX_BALL_JOINTS`]: a solve moves its points
/// about, and smaller ones cost less to set up.
const SHORT_CHAIN: usize = 4;

/// Whether [`solve`](super::solve) takes the ball-joint fast path for `chain`, `kind` and `options`.
pub(super) fn applies(chain: &Chain, kind: SolverKind, options: &SolverOptions) -> bool {
    !options.record_trace
        && matches!(kind, SolverKind::Newton | SolverKind::Dls | SolverKind::Transpose)
        && options.jacobian != JacobianKind::CentralDifference
        && !chain.movable_base()
        && !chain.extensible_bones()
        && chain.joints().iter().all(|j| *j == JointKind::Ball)
        && (1..=MAX_BALL_JOINTS).contains(&chain.bone_count())
}

/// The chain's fixed geometry: T_0, the mounts M_i (`None` for the identity) and the bones l_i u_i.
struct BallChain<const N: usize> {
    n: usize,
    base: Vector3<f64>,
    mounts: [Option<Rotation3<f64>>; N],
    bones: [Vector3<f64>; N],
}

impl<const N: usize> BallChain<N> {
    /// `chain` with the base position and bone lengths of `config`.
    fn of(chain: &Chain, config: &Configuration) -> Self {
        let n = chain.bone_count();
        let mut mounts = [None; N];
        let mut bones = [Vector3::zeros(); N];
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
struct Point<const N: usize> {
    /// R_i.
    rotations: [Rotation3<f64>; N],
    /// omega_i as the general code holds them where they are not log(R_i) (the start, a kick, a
    /// restart); after a step they are log(R_i), taken when needed.
    omegas: [Vector3<f64>; N],
    omegas_known: bool,
    /// W_i and p_i.
    frames: [Rotation3<f64>; N],
    positions: [Vector3<f64>; N],
    /// p_n.
    tip: Vector3<f64>,
    residual: PointResidual,
    /// The tangent norm of the step that made this point when it is ||dx|| itself.
    step: Option<f64>,
}

impl<const N: usize> Point<N> {
    fn new() -> Self {
        Point {
            rotations: [Rotation3::identity(); N],
            omegas: [Vector3::zeros(); N],
            omegas_known: true,
            frames: [Rotation3::identity(); N],
            positions: [Vector3::zeros(); N],
            tip: Vector3::zeros(),
            residual: PointResidual::NONE,
            step: None,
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
        self.step = None;
    }
}

/// A solve on the fast path: the points and the Jacobian (the rest of the state is
/// [`fast::run`]'s).
struct BallSolve<'a, const N: usize> {
    chain: BallChain<N>,
    target: &'a Target,
    options: &'a SolverOptions,
    /// The mask's rows, m of them.
    rows: [usize; 6],
    m: usize,
    /// Whether they are x, y, z of a position target (the Jacobian is then its position rows).
    position_rows: bool,
    /// Whether the target is that without an orientation ([`PointResidual::of_position`]).
    plain_position: bool,
    /// [r_min, r_max] of |p_n - p_0| for a position target ([`Chain::reach`]).
    reach: Option<(f64, f64)>,
    /// The current point (`points[cur]`) and two trials.
    points: [Point<N>; 3],
    cur: usize,
    /// The Jacobian of the residual at the current point, column-major, m rows.
    jac: [f64; 6 * MAX_PARAMETERS],
}

impl<'a, const N: usize> BallSolve<'a, N> {
    /// The solve of `target` from `start`, its current point evaluated.
    fn new(chain: &Chain, start: &Configuration, target: &'a Target, options: &'a SolverOptions) -> Self {
        let (rows, m) = fast::mask_rows(target);
        let reach = if target.orientation.is_none() && target.is_position_only() {
            chain.reach(start)
        } else {
            None
        };
        let mut solve = BallSolve {
            chain: BallChain::of(chain, start),
            reach,
            rows,
            m,
            position_rows: target.is_position_only(),
            plain_position: target.is_position_only() && target.orientation.is_none(),
            jac: [0.0; 6 * MAX_PARAMETERS],
            target,
            options,
            cur: 0,
            // Each built in place (an array repeat would build one and copy it).
            points: [Point::new(), Point::new(), Point::new()],
        };
        solve.points[0].set_omegas(solve.chain.n, |i| start.joint_rotations[i]);
        solve.evaluate(0);
        solve
    }

    fn current_point(&self) -> &Point<N> {
        &self.points[self.cur]
    }

    /// Forward kinematics and the residual of `self.points[i].rotations` (inlined into the
    /// trial, where the pass follows the rotations' products).
    #[inline(always)]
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
        point.residual = if self.plain_position {
            PointResidual::of_position(self.target, &position)
        } else {
            let w = self.options.orientation_weight;
            PointResidual::of(self.target, &self.rows[..self.m], w, &position, &frame)
        };
    }

    /// The distance from the target to the reachable shell r_min <= |p_n - p_0| <= r_max, when
    /// known (state.rs's `closest_possible_distance`).
    fn closest_possible_distance(&self) -> Option<f64> {
        let (r_min, r_max) = self.reach?;
        let r = (self.target.position - self.chain.base).norm();
        Some((r - r_max).max(r_min - r).max(0.0))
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
        let (a, b) = (self.current_point(), &self.points[next]);
        let mut d = [0.0; MAX_PARAMETERS];
        for i in 0..self.chain.n {
            let step = relative_rotation(&a.omega(i), &b.omega(i));
            d[3 * i..3 * i + 3].copy_from_slice(step.as_slice());
        }
        norm(&d[..3 * self.chain.n])
    }
}

impl<const N: usize> FastPath for BallSolve<'_, N> {
    fn shape(&self) -> (usize, usize) {
        (3 * self.chain.n, self.m)
    }

    fast::point_accessors!();

    /// The Jacobian of the residual at the current point into `self.jac`.
    fn jacobian(&mut self) {
        let (n, m) = (self.chain.n, self.m);
        let point = &self.points[self.cur];
        // The angle-axis Jacobians map the tangent columns to d omega: J_r(omega_i) (exact) or
        // exp(hat(omega_i))^T (the lecture's), as `Chain::jacobian_into`.
        let to_tangent = |i: usize| match self.options.jacobian {
            JacobianKind::Manifold => None,
            JacobianKind::Exact => Some(right_jacobian(&point.omegas[i])),
            _ => Some(exp(&point.omegas[i]).matrix().transpose()),
        };
        if self.position_rows && self.options.jacobian == JacobianKind::Manifold {
            // A position target: the three position rows, column 3 i + c = W_i e_c x (p_n - p_i).
            for i in 0..n {
                let frame = point.frames[i].matrix();
                let lever = point.tip - point.positions[i];
                for c in 0..3 {
                    let k = 9 * i + 3 * c;
                    self.jac[k..k + 3].copy_from_slice(frame.column(c).cross(&lever).as_slice());
                }
            }
            return;
        }
        let end_t = point.frames[n - 1].transpose();
        let weight = self.options.orientation_weight;
        let weighted = point
            .residual
            .rotation
            .map(|r| fast::weighted_inverse(&r, weight));
        for i in 0..n {
            let frame = point.frames[i].matrix();
            let lever = point.tip - point.positions[i];
            let position_block = Matrix3::from_columns(&[
                frame.column(0).cross(&lever),
                frame.column(1).cross(&lever),
                frame.column(2).cross(&lever),
            ]);
            let t = to_tangent(i);
            let along = |block: Matrix3<f64>| t.map_or(block, |t| block * t);
            let linear = along(position_block);
            let angular = weighted.map(|a| a * along(end_t.matrix() * frame));
            for c in 0..3 {
                let linear = linear.column(c).into_owned();
                let angular = angular.map_or_else(Vector3::zeros, |a| a.column(c).into_owned());
                let k = 3 * i + c;
                fast::write_column(
                    &mut self.jac[k * m..(k + 1) * m],
                    &self.rows[..m],
                    &linear,
                    &angular,
                );
            }
        }
    }

    fn columns(&self) -> &[f64] {
        &self.jac[..3 * self.chain.n * self.m]
    }

    /// Point `into` = the current point moved by `dx`: on the manifold R_i <- R_i exp(hat(dx_i)),
    /// else omega_i <- omega_i + dx_i (wrapped to |omega_i| <= pi) and R_i = exp(hat(omega_i))
    /// (`Chain::retract_into`).
    fn trial(&mut self, dx: &[f64], into: usize) {
        let n = self.chain.n;
        let (from, to) = if self.cur < into {
            let (a, b) = self.points.split_at_mut(into);
            (&a[self.cur], &mut b[0])
        } else {
            let (a, b) = self.points.split_at_mut(self.cur);
            (&b[0], &mut a[into])
        };
        if self.options.jacobian.parameterisation() == Parameterisation::AngleAxis {
            to.set_omegas(n, |i| {
                wrap_angle_axis(&(from.omegas[i] + Vector3::new(dx[3 * i], dx[3 * i + 1], dx[3 * i + 2])))
            });
            self.evaluate(into);
            return;
        }
        for i in 0..n {
            let d = Vector3::new(dx[3 * i], dx[3 * i + 1], dx[3 * i + 2]);
            to.rotations[i] = from.rotations[i] * exp(&d);
        }
        to.omegas_known = false;
        // On the manifold the step's tangent norm is ||dx|| itself while every |delta_i| < pi.
        let length = norm(dx);
        to.step = (length < 3.0).then_some(length);
        self.evaluate(into);
    }

    /// Ball joints have no limits: the plain solve.
    fn limited_step(&self, dx: &mut [f64], mut solve: impl FnMut(&[f64], &mut [f64])) {
        solve(self.columns(), dx);
    }

    /// Converged, or as close as any configuration can get (state.rs's `finished_by_residual`).
    fn finished(&self) -> Option<Outcome> {
        let residual = &self.current_point().residual;
        if residual.converged(self.options) {
            return Some(Outcome::Converged);
        }
        let closest = self.closest_possible_distance()?;
        (closest > 0.0 && residual.position - closest <= self.options.tolerance).then_some(
            Outcome::Unreachable {
                closest_distance: residual.position,
            },
        )
    }

    fn out_of_reach(&self) -> Option<Outcome> {
        self.closest_possible_distance()
            .is_some_and(|d| d > self.options.tolerance)
            .then(|| Outcome::Unreachable {
                closest_distance: self.current_point().residual.position,
            })
    }

    /// A spare point = the current one with every joint bent by [`KICK_ANGLE`] about its local z
    /// axis, alternating in sign, omega_i = log(R_i exp(hat(+-KICK_ANGLE e_z))) and R_i taken
    /// again from it (state.rs's `kicked_configuration` and `Candidate::new`).
    fn kick(&mut self) -> usize {
        let into = (self.cur + 1) % 3;
        let from = self.points[self.cur].rotations;
        self.points[into].set_omegas(self.chain.n, |i| {
            let bend = if i % 2 == 0 { KICK_ANGLE } else { -KICK_ANGLE };
            log(&(from[i] * exp(&Vector3::new(0.0, 0.0, bend))))
        });
        self.evaluate(into);
        into
    }

    /// A spare point = the closest (lowest ||e||) of [`RESTART_CANDIDATES`] random
    /// configurations, each joint log of a uniform random rotation in joint order, as
    /// [`Chain::random_configuration`] draws them (state.rs's `restart_configuration`).
    fn restart(&mut self, rng: &mut StdRng) -> usize {
        let (mut best, mut scratch) = ((self.cur + 1) % 3, (self.cur + 2) % 3);
        let mut lowest: Option<f64> = None;
        for _ in 0..RESTART_CANDIDATES {
            let mut omegas = [Vector3::zeros(); N];
            for omega in &mut omegas[..self.chain.n] {
                *omega = log(&uniform_rotation(rng));
            }
            self.points[scratch].set_omegas(self.chain.n, |i| omegas[i]);
            self.evaluate(scratch);
            let error = self.points[scratch].residual.norm;
            if lowest.is_none_or(|l| error < l) {
                lowest = Some(error);
                std::mem::swap(&mut best, &mut scratch);
            }
        }
        best
    }

    /// Ball joints have no limits to stall at.
    fn stalled(&mut self) -> Outcome {
        Outcome::Stalled {
            closest_distance: self.current_point().residual.position,
        }
    }

    /// ||dx|| when the trial that made point `next` knew it exact, else measured.
    fn step_length(&self, next: usize) -> f64 {
        self.points[next]
            .step
            .unwrap_or_else(|| self.measured_length(next))
    }
}

/// Solves `target` on `chain` from `start` with `kind` on the ball-joint fast path: [`applies`]
/// holds, and `target` and `start` are checked (state.rs's `checked_inputs`).
pub(super) fn solve(
    chain: &Chain,
    start: Configuration,
    target: &Target,
    kind: SolverKind,
    options: &SolverOptions,
) -> Solution {
    let job = (target, kind, options);
    if chain.bone_count() <= SHORT_CHAIN {
        solve_in::<SHORT_CHAIN>(chain, start, job)
    } else {
        solve_in::<MAX_BALL_JOINTS>(chain, start, job)
    }
}

/// [`solve`] with points of N joints; `job` is (target, kind, options).
fn solve_in<const N: usize>(
    chain: &Chain,
    start: Configuration,
    (target, kind, options): (&Target, SolverKind, &SolverOptions),
) -> Solution {
    let mut solve = BallSolve::<N>::new(chain, &start, target, options);
    let start_pose = solve.pose(0);
    let first = solve.points[0].residual;
    let run = fast::run(&mut solve, kind, options);
    let last = solve.current_point();
    let mut configuration = start.clone();
    for (i, omega) in configuration.joint_rotations.iter_mut().enumerate() {
        *omega = last.omega(i);
    }
    let end = fast::End {
        configuration,
        pose: solve.pose(solve.cur),
        position: last.residual.position,
        rotation: last.residual.rotation_norm,
    };
    let start = fast::End {
        configuration: start,
        pose: start_pose,
        position: first.position,
        rotation: first.rotation_norm,
    };
    fast::solution(chain, run, start, end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::Target;

    /// The fast path takes the lecture's chains solved untraced by newton, dls and transpose with
    /// the on-manifold Jacobian, and nothing else: the general code solves the rest.
    #[test]
    fn the_fast_path_takes_untraced_ball_chains_and_leaves_the_rest_to_the_general_code() {
        let lecture = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
        let untraced = SolverOptions {
            record_trace: false,
            ..SolverOptions::default()
        };
        for kind in [SolverKind::Newton, SolverKind::Dls, SolverKind::Transpose] {
            assert!(applies(&lecture, kind, &untraced), "{kind}");
            assert!(
                !applies(&lecture, kind, &SolverOptions::default()),
                "{kind} traced"
            );
        }
        for kind in [SolverKind::Ccd, SolverKind::Fabrik] {
            assert!(!applies(&lecture, kind, &untraced), "{kind}");
        }
        for (jacobian, fast) in [
            (JacobianKind::Exact, true),
            (JacobianKind::Lecture, true),
            (JacobianKind::CentralDifference, false),
        ] {
            let options = SolverOptions {
                jacobian,
                ..untraced.clone()
            };
            assert_eq!(
                applies(&lecture, SolverKind::Newton, &options),
                fast,
                "{jacobian:?}"
            );
        }
        let newton = |chain: &Chain| applies(chain, SolverKind::Newton, &untraced);
        assert!(!newton(&lecture.clone().with_movable_base(true)));
        assert!(!newton(&lecture.clone().with_extensible_bones(true)));
        let hinge = JointKind::hinge(Vector3::z()).unwrap();
        let mixed = lecture
            .clone()
            .with_joints(vec![JointKind::Ball, hinge, JointKind::Ball])
            .unwrap();
        assert!(!newton(&mixed));
        assert!(newton(&Chain::new(&[0.5; MAX_BALL_JOINTS]).unwrap()));
        assert!(!newton(&Chain::new(&[0.5; MAX_BALL_JOINTS + 1]).unwrap()));
    }

    /// The compiled points' forward kinematics is the chain's (mounts, bones off the x axis, a
    /// base away from the origin), in both sizes of points.
    #[test]
    fn the_points_forward_kinematics_is_the_chains() {
        use crate::chain::Segment;
        let segments = (0..6)
            .map(|i| Segment {
                kind: JointKind::Ball,
                limits: None,
                mount: Rotation3::from_euler_angles(0.1 * i as f64, -0.2, 0.3),
                bone: Vector3::new(0.3, 0.1 * i as f64, -0.2),
            })
            .collect();
        let chain = Chain::serial(Vector3::new(0.2, -0.1, 0.4), segments).unwrap();
        let mut config = chain.rest_configuration();
        for (i, w) in config.joint_rotations.iter_mut().enumerate() {
            *w = Vector3::new(0.4 - 0.1 * i as f64, 0.2 * i as f64, -0.3);
        }
        let target = Target::position(Vector3::zeros());
        let options = SolverOptions::default();
        let expected = crate::chain::fk::pose_of(&chain, &config);
        let solve = BallSolve::<MAX_BALL_JOINTS>::new(&chain, &config, &target, &options);
        assert_eq!(solve.pose(0), expected);
        let three = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
        let mut config = three.rest_configuration();
        config.joint_rotations[1] = Vector3::new(0.3, -1.2, 2.0);
        let solve = BallSolve::<SHORT_CHAIN>::new(&three, &config, &target, &options);
        assert_eq!(solve.pose(0), crate::chain::fk::pose_of(&three, &config));
    }
}
