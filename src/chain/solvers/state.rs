//! Step control: a solve in progress ([`SolverState`]) asks its solver's step function for a
//! [`Proposal`] (the next [`Candidate`] configuration with its pose and residual, or none at a
//! stationary point of ||e||), accepts it, records it, and decides when the solve ends:
//!
//! - converged: the masked ||p_n - q|| <= tolerance (and the masked |log(R_t^T R_e)| <= rotation
//!   tolerance);
//! - unreachable: for a chain with a known reach r_min <= |p_n - p_0| <= r_max and a position
//!   target, once ||p_n - q|| is within the tolerance of the distance from q to that shell, or at a
//!   stationary point when q is provably outside the shell;
//! - stalled, or stalled at a limit: a stationary point after [`MAX_KICKS`] kicks and every
//!   restart, "at a limit" when joints sit at limits that the error's descent direction -J^T e
//!   pushes against;
//! - the iteration cap.
//!
//! At a stationary point that is not a solution the state kicks: every joint bends by
//! [`KICK_ANGLE`], alternating in sign (about the local z axis for a ball joint, about the axis for
//! a hinge; clamped into the limits), which lifts the chain off a singular configuration such as
//! the straight rest pose with the target on its axis. A solve allowed restarts
//! ([`SolverOptions::restarts`]) restarts instead, from a random configuration within the limits,
//! which is what a real arm stuck against its limits needs (kicks keep it on the same side of
//! them). No configuration the state
//! holds is ever outside the joint limits: a start outside them is refused, and every step is
//! projected into them (a hinge whose limits span a full turn wraps round instead of stopping,
//! [`JointLimits::project_angle`](crate::chain::JointLimits::project_angle)).

use nalgebra::{DVector, Rotation3};
use rand::SeedableRng;
use rand::rngs::StdRng;

use crate::chain::fk::{Pose, pose_from_rotations};
use crate::chain::model::{Chain, Configuration, JointKind, JointLimits, Parameterisation};
use crate::error::{Error, Result};

use super::target::Residual;
use super::{
    Iteration, Outcome, Solution, SolverKind, SolverOptions, Target, ball, geometric, least_squares, serial,
};

/// The fraction by which ||e|| must fall over [`SolverOptions::progress_window`] steps for the
/// solve to count as making progress.
pub const PROGRESS_FRACTION: f64 = 0.01;

/// How many random configurations a restart draws to start from the closest of them. The URDF
/// bench over target seeds 1-3 and restart seeds 2, 3 and 7 (callgrind, instructions per DLS
/// solve): 16 draws 191k (Puma 560) and 95k (iiwa), 8 draws 178k and 94k, 4 draws 178k and 94k,
/// with the same solved counts; the closest of more draws is rarely in a better basin, and each
/// draw costs a forward kinematics.
pub const RESTART_CANDIDATES: usize = 8;

/// A joint this close to an end of its limits (radians or metres) is reported at it.
pub const LIMIT_REPORT_TOLERANCE: f64 = 1e-9;

/// What a step did, kept for the trace.
#[derive(Clone, Copy, Debug, Default)]
struct StepRecord {
    step_length: f64,
    sigma: Option<f64>,
    damping: Option<f64>,
    kicked: bool,
    restarted: bool,
}

/// The size (radians) of the bend each joint gets to escape a stationary point that is not a
/// solution; alternating in sign from joint to joint.
pub const KICK_ANGLE: f64 = 0.3;

/// How many kicks a solve may use before a stationary point is reported as unreachable.
pub const MAX_KICKS: usize = 3;

/// A configuration a step leads to, with what the state needs of it (computed once).
pub(crate) struct Candidate {
    pub config: Configuration,
    /// R_i = exp(hat(omega_i)) of `config` (up to rounding).
    pub rotations: Vec<Rotation3<f64>>,
    pub pose: Pose,
    pub residual: Residual,
    /// The tangent norm of the step from the current configuration, when known without measuring
    /// it (measured when the step is taken).
    pub step_length: Option<f64>,
}

impl Candidate {
    /// The candidate `config`, reached from the state's configuration by a step whose tangent norm is
    /// `step_length` if known (it is ||dx|| for a manifold step; otherwise measured if taken).
    pub(crate) fn new(state: &SolverState<'_>, config: Configuration, step_length: Option<f64>) -> Candidate {
        let rotations = config.local_rotations();
        Candidate::with_rotations(state, config, rotations, step_length)
    }

    /// [`Candidate::new`] when the local rotations of `config` are known already.
    pub(crate) fn with_rotations(
        state: &SolverState<'_>,
        config: Configuration,
        rotations: Vec<Rotation3<f64>>,
        step_length: Option<f64>,
    ) -> Candidate {
        let pose = pose_from_rotations(state.chain, &config, &rotations);
        let residual = Residual::of(&state.target, &pose, state.options.orientation_weight);
        Candidate {
            config,
            rotations,
            pose,
            residual,
            step_length,
        }
    }
}

impl SolverState<'_> {
    /// A spent candidate to fill (its vectors keep their capacity), or an empty one.
    pub(super) fn spare_candidate(&self) -> Candidate {
        self.spare.borrow_mut().pop().unwrap_or_else(|| Candidate {
            config: Configuration {
                base_translation: nalgebra::Vector3::zeros(),
                joint_rotations: Vec::new(),
                joint_displacements: Vec::new(),
                bone_lengths: Vec::new(),
            },
            rotations: Vec::new(),
            pose: Pose {
                joint_positions: Vec::new(),
                joint_frames: Vec::new(),
                link_origins: Vec::new(),
            },
            residual: Residual::empty(),
            step_length: None,
        })
    }

    /// Keeps a step's Jacobian for the next step to refill (see
    /// `least_squares::residual_jacobian`).
    pub(super) fn keep_jacobian(&self, jac: nalgebra::DMatrix<f64>) {
        self.jacobian_buffer.replace(jac);
    }

    /// Keeps a candidate that was not taken (or the configuration a step left) for the next trial.
    pub(super) fn recycle(&self, candidate: Candidate) {
        let mut spare = self.spare.borrow_mut();
        if spare.len() < SPARE_CANDIDATES {
            spare.push(candidate);
        }
    }
}

/// How many spent candidates a solve keeps for its trials to refill.
const SPARE_CANDIDATES: usize = 4;

/// What one solver step proposes.
pub(crate) struct Proposal {
    /// The next configuration; `None` if no step makes progress (a stationary point).
    pub next: Option<Candidate>,
    pub smallest_singular_value: Option<f64>,
    pub damping: Option<f64>,
}

/// A solve in progress: the current configuration, its residual, the solver's own state (the DLS
/// damping), and the trace so far. [`SolverState::step`] takes one iteration.
pub struct SolverState<'a> {
    pub(super) chain: &'a Chain,
    pub(super) target: Target,
    kind: SolverKind,
    pub(super) options: SolverOptions,
    pub(super) config: Configuration,
    /// R_i = exp(hat(omega_i)) of `config`, kept to spare an exp per joint and step.
    pub(super) rotations: Vec<Rotation3<f64>>,
    pub(super) pose: Pose,
    pub(super) residual: Residual,
    pub(super) damping: f64,
    /// The limits that stop each free parameter ([`Chain::parameter_stops`]: a hinge whose limits
    /// span a full turn wraps instead).
    pub(super) parameter_limits: Vec<Option<JointLimits>>,
    kicks_used: usize,
    restarts_used: usize,
    /// The random configurations of the restarts, made on the first restart.
    restart_rng: Option<StdRng>,
    iterations: usize,
    reach: Option<(f64, f64)>,
    trace: Vec<Iteration>,
    /// The last step, for the final trace entry when not every step is recorded.
    last_step: StepRecord,
    /// ||e|| after each step since the start, the last kick or the last restart.
    history: Vec<f64>,
    /// Spent candidates whose vectors the next trials refill instead of allocating.
    spare: std::cell::RefCell<Vec<Candidate>>,
    /// The last step's Jacobian, whose storage the next step refills.
    pub(super) jacobian_buffer: std::cell::RefCell<nalgebra::DMatrix<f64>>,
    outcome: Option<Outcome>,
}

impl<'a> SolverState<'a> {
    /// Checks the inputs and sets up the start (iteration 0). Errors: a chain with no free
    /// parameter, non-finite target, bad options or mask, a start configuration that does not fit
    /// the chain or lies outside its limits, and what a solver without a Jacobian (ccd, fabrik)
    /// cannot do ([`SolverKind::check_supports`]).
    pub fn new(chain: &'a Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> Result<Self> {
        let (target, config) = checked_inputs(chain, target, kind, options)?;
        let rotations = config.local_rotations();
        let pose = pose_from_rotations(chain, &config, &rotations);
        let residual = Residual::of(&target, &pose, options.orientation_weight);
        let reach = if target.orientation.is_none() && target.is_position_only() {
            chain.reach(&config)
        } else {
            None
        };
        let mut state = SolverState {
            chain,
            target,
            kind,
            options: options.clone(),
            config,
            rotations,
            pose,
            residual,
            damping: options.initial_damping,
            parameter_limits: chain.parameter_stops(),
            kicks_used: 0,
            restarts_used: 0,
            restart_rng: None,
            iterations: 0,
            reach,
            trace: Vec::new(),
            last_step: StepRecord::default(),
            history: Vec::new(),
            spare: std::cell::RefCell::new(Vec::new()),
            jacobian_buffer: std::cell::RefCell::new(nalgebra::DMatrix::zeros(0, 0)),
            outcome: None,
        };
        state.history.push(state.residual.norm());
        state.record(StepRecord::default());
        state.outcome = state.finished_by_residual();
        Ok(state)
    }

    /// The current configuration.
    pub fn configuration(&self) -> &Configuration {
        &self.config
    }

    /// The current pose.
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The number of steps taken so far.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The outcome once the solve has ended, `None` while it runs.
    pub fn outcome(&self) -> Option<Outcome> {
        self.outcome
    }

    /// The iterations recorded so far.
    pub fn trace(&self) -> &[Iteration] {
        &self.trace
    }

    /// Takes one iteration (unless the solve has ended) and returns the outcome if it has ended now
    /// or before.
    pub fn step(&mut self) -> Option<Outcome> {
        if self.outcome.is_some() {
            return self.outcome;
        }
        // A stagnating solve takes no step: it kicks, restarts or ends as at a stationary point,
        // and none of that needs the step (a restart computes the Jacobian it needs itself).
        let proposal = if self.stagnating() {
            Proposal {
                next: None,
                smallest_singular_value: None,
                damping: None,
            }
        } else {
            match self.kind {
                SolverKind::Newton => least_squares::newton_step(self),
                SolverKind::Transpose => least_squares::transpose_step(self),
                SolverKind::Dls => least_squares::dls_step(self),
                SolverKind::Ccd => geometric::ccd_step(self),
                SolverKind::Fabrik => geometric::fabrik_step(self),
            }
        };
        let (next, kicked, restarted) = match proposal.next {
            Some(next) => (next, false, false),
            None => {
                let closest_distance = self.residual.position;
                if self.outside_reach() {
                    self.outcome = Some(Outcome::Unreachable { closest_distance });
                    return self.outcome;
                }
                if self.kicks_used < MAX_KICKS && self.options.restarts == 0 {
                    self.kicks_used += 1;
                    (
                        Candidate::new(self, self.kicked_configuration(), None),
                        true,
                        false,
                    )
                } else if self.restarts_used < self.options.restarts {
                    self.restarts_used += 1;
                    self.kicks_used = 0;
                    self.damping = self.options.initial_damping;
                    let restart = self.restart_configuration();
                    (Candidate::new(self, restart, None), false, true)
                } else {
                    self.outcome = Some(if self.held_at_limits() {
                        Outcome::StalledAtLimit { closest_distance }
                    } else {
                        Outcome::Stalled { closest_distance }
                    });
                    return self.outcome;
                }
            }
        };
        self.iterations += 1;
        let step_length = next
            .step_length
            .unwrap_or_else(|| self.chain.tangent_difference(&self.config, &next.config).norm());
        let spent = Candidate {
            config: std::mem::replace(&mut self.config, next.config),
            rotations: std::mem::replace(&mut self.rotations, next.rotations),
            pose: std::mem::replace(&mut self.pose, next.pose),
            residual: std::mem::replace(&mut self.residual, next.residual),
            step_length: None,
        };
        self.recycle(spent);
        if kicked || restarted {
            self.history.clear();
        }
        self.history.push(self.residual.norm());
        self.record(StepRecord {
            step_length,
            sigma: proposal.smallest_singular_value,
            damping: proposal.damping,
            kicked,
            restarted,
        });
        self.outcome = self
            .finished_by_residual()
            .or_else(|| (self.iterations >= self.options.max_iterations).then_some(Outcome::IterationCap));
        self.outcome
    }

    /// Steps until the solve ends and returns the solution.
    pub fn run(mut self) -> Solution {
        let outcome = loop {
            if let Some(outcome) = self.step() {
                break outcome;
            }
        };
        if self.trace.last().is_some_and(|t| t.index != self.iterations) {
            let last = self.iteration_now(self.last_step);
            self.trace.push(last);
        }
        let joints_at_limits = self.chain.joints_at_limits(&self.config, LIMIT_REPORT_TOLERANCE);
        Solution {
            solver: self.kind,
            outcome,
            iterations: self.iterations,
            position_residual: self.residual.position,
            rotation_residual: self.residual.rotation_norm,
            configuration: self.config,
            pose: self.pose,
            trace: self.trace,
            joints_at_limits,
            restarts: self.restarts_used,
        }
    }

    /// Converged, or (for a chain with a known reach) as close as any configuration can get.
    fn finished_by_residual(&self) -> Option<Outcome> {
        let rotation_ok = self
            .residual
            .rotation_norm
            .is_none_or(|r| r <= self.options.rotation_tolerance);
        if self.residual.position <= self.options.tolerance && rotation_ok {
            return Some(Outcome::Converged);
        }
        let closest = self.closest_possible_distance()?;
        (closest > 0.0 && self.residual.position - closest <= self.options.tolerance).then_some(
            Outcome::Unreachable {
                closest_distance: self.residual.position,
            },
        )
    }

    /// The distance from the target to the reachable shell r_min <= |p_n - p_0| <= r_max, when known.
    fn closest_possible_distance(&self) -> Option<f64> {
        let (r_min, r_max) = self.reach?;
        let r = (self.target.position - self.config.base_translation).norm();
        Some((r - r_max).max(r_min - r).max(0.0))
    }

    /// Whether the target is provably out of reach.
    fn outside_reach(&self) -> bool {
        self.closest_possible_distance()
            .is_some_and(|d| d > self.options.tolerance)
    }

    /// Whether the last [`SolverOptions::progress_window`] steps (since the start, a kick or a
    /// restart) lowered ||e|| by less than [`PROGRESS_FRACTION`] in all.
    fn stagnating(&self) -> bool {
        let window = self.options.progress_window;
        if window == 0 || self.history.len() <= window {
            return false;
        }
        let before = self.history[self.history.len() - 1 - window];
        self.residual.norm() > (1.0 - PROGRESS_FRACTION) * before
    }

    /// Whether some joint sits at a limit that the descent direction -J^T e of the error pushes
    /// against (so the limit, not the geometry, stops the solve).
    fn held_at_limits(&self) -> bool {
        if self.parameter_limits.iter().all(Option::is_none) {
            return false;
        }
        let jac = least_squares::residual_jacobian(self);
        let descent = -(jac.transpose() * &self.residual.vector);
        self.keep_jacobian(jac);
        !least_squares::blocked_parameters(self, &descent).is_empty()
    }

    /// Where a restart starts: of [`RESTART_CANDIDATES`] configurations drawn at random within the
    /// limits ([`Chain::random_configuration`], from the seeded generator of the restarts; a joint
    /// held at a stop within the half away from it, [`SolverState::restart_draw_limits`]), the one
    /// with the smallest ||e||. Picking the closest of a few draws costs a forward kinematics each
    /// and roughly halves the restarts a real arm with tight limits needs (the Puma 560's wrist and
    /// elbow limits leave one or two of its eight solution branches inside the limits).
    fn restart_configuration(&mut self) -> Configuration {
        let seed = self.options.restart_seed;
        let mut rng = self
            .restart_rng
            .take()
            .unwrap_or_else(|| StdRng::seed_from_u64(seed));
        let limits = self.restart_draw_limits();
        let mut best: Option<(f64, Configuration)> = None;
        for _ in 0..RESTART_CANDIDATES {
            let candidate = self
                .chain
                .random_configuration_within(&self.config, &limits, &mut rng);
            let pose = pose_from_rotations(self.chain, &candidate, &candidate.local_rotations());
            let error = Residual::of(&self.target, &pose, self.options.orientation_weight).norm();
            if best.as_ref().is_none_or(|(lowest, _)| error < *lowest) {
                best = Some((error, candidate));
            }
        }
        self.restart_rng = Some(rng);
        best.map_or_else(|| self.config.clone(), |(_, c)| c)
    }

    /// The limits a restart draws each joint within: its own, except that on a chain with no
    /// more free parameters than the residual has rows (P <= m: an arm that is not redundant for
    /// the target) a joint the stall holds at a stop, the descent -J^T e pushing against it, is
    /// drawn from the [half of its limits away from that stop](JointLimits::far_half). Holding one
    /// joint leaves such an arm fewer free parameters than rows, so the stall is a true minimum of
    /// ||e|| within the limits, and its basin lies on the held joint's side: from starts drawn
    /// there the Puma 560 falls back into it (75 of its 237 stalls on the bench's targets repeated
    /// an earlier stall of the same solve). A redundant arm (the iiwa, 7 joints for 6 rows) can
    /// move round a held joint, and draws from the whole range.
    fn restart_draw_limits(&self) -> Vec<Option<JointLimits>> {
        let mut limits = self.chain.joint_limits().to_vec();
        if self.chain.parameter_count() > self.residual.vector.len()
            || self.parameter_limits.iter().all(Option::is_none)
        {
            return limits;
        }
        let jac = least_squares::residual_jacobian(self);
        let descent = -(jac.transpose() * &self.residual.vector);
        self.keep_jacobian(jac);
        let x = self.chain.parameters(&self.config);
        let mut k = 0;
        for (i, kind) in self.chain.joints().iter().enumerate() {
            match kind {
                JointKind::Ball => k += 3,
                JointKind::Hinge { .. } | JointKind::Prismatic { .. } => {
                    if let Some(stop) = self.parameter_limits[k]
                        && least_squares::pushes_out(x[k], &stop, descent[k])
                    {
                        limits[i] = Some(stop.far_half(descent[k] < 0.0));
                    }
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        limits
    }

    /// The current configuration bent by [`KICK_ANGLE`] at every joint, alternating in sign: about
    /// the local z axis for a ball joint, about the axis for a hinge.
    fn kicked_configuration(&self) -> Configuration {
        let mut dx = DVector::zeros(self.chain.parameter_count());
        let mut k = 0;
        for (i, joint) in self.chain.joints().iter().enumerate() {
            let bend = if i % 2 == 0 { KICK_ANGLE } else { -KICK_ANGLE };
            match joint {
                JointKind::Ball => {
                    dx[k + 2] = bend;
                    k += 3;
                }
                JointKind::Hinge { .. } => {
                    dx[k] = bend;
                    k += 1;
                }
                JointKind::Prismatic { .. } => k += 1,
                JointKind::Fixed => {}
            }
        }
        self.chain
            .retract_with_rotations(&self.config, &self.rotations, &dx, Parameterisation::Manifold)
            .0
    }

    fn record(&mut self, step: StepRecord) {
        if self.options.record_trace || self.iterations == 0 {
            let iteration = self.iteration_now(step);
            self.trace.push(iteration);
        } else {
            self.last_step = step;
        }
    }

    fn iteration_now(&self, step: StepRecord) -> Iteration {
        Iteration {
            index: self.iterations,
            configuration: self.config.clone(),
            pose: self.pose.clone(),
            position_residual: self.residual.position,
            rotation_residual: self.residual.rotation_norm,
            step_length: step.step_length,
            smallest_singular_value: step.sigma,
            damping: step.damping,
            kicked: step.kicked,
            restarted: step.restarted,
        }
    }
}

/// The checks of [`SolverState::new`], shared by every path of [`solve`]: the options, a chain with
/// a free parameter, a finite target, its mask, what the solver supports, and a start that fits
/// the chain within its limits. Returns the target (its mask checked) and the start.
pub(super) fn checked_inputs(
    chain: &Chain,
    target: &Target,
    kind: SolverKind,
    options: &SolverOptions,
) -> Result<(Target, Configuration)> {
    options.check()?;
    if chain.parameter_count() == 0 {
        // Nothing can move (a URDF path of fixed joints): the Jacobian would have no columns.
        return Err(Error::input(format!(
            "the chain has no free parameter (every joint is fixed, the bones and the base too): \
             there is nothing for {kind} to solve; choose a path with a movable joint"
        )));
    }
    if !target.position.iter().all(|c| c.is_finite()) {
        return Err(Error::input(format!(
            "target {} has a non-finite coordinate",
            crate::error::quote_vector(target.position.iter())
        )));
    }
    if let Some(r) = &target.orientation
        && !r.matrix().iter().all(|c| c.is_finite())
    {
        return Err(Error::input("target orientation has a non-finite entry"));
    }
    let target = target.clone().with_mask(target.mask)?;
    kind.check_supports(chain, &target)?;
    let start = match &options.start {
        Some(start) => {
            chain.check_configuration(start)?;
            if let Some((joint, value, limits)) = chain.limit_violations(start).first() {
                return Err(Error::input(format!(
                    "the start configuration puts joint {joint} at {value}, outside its limits [{}, {}]: start \
                     within the limits",
                    limits.lower, limits.upper
                )));
            }
            start.clone()
        }
        None => chain.rest_configuration(),
    };
    Ok((target, start))
}

/// Solves `target` for `chain` with `kind`: [`SolverState::new`] then [`SolverState::run`]. Solved
/// by newton, dls or transpose without a trace, a serial arm of hinge, prismatic and fixed joints
/// (every URDF arm) takes the fast path of serial.rs instead, and a chain of ball joints (the
/// lecture's) with an analytic Jacobian that of ball.rs: the same algorithm in arithmetic
/// specialised to such chains (the same outcomes, up to rounding).
pub fn solve(chain: &Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> Result<Solution> {
    if serial::applies(chain, kind, options) {
        let (target, start) = checked_inputs(chain, target, kind, options)?;
        return Ok(serial::solve(chain, &target, kind, options, start));
    }
    if ball::applies(chain, kind, options) {
        let (target, start) = checked_inputs(chain, target, kind, options)?;
        return Ok(ball::solve(chain, start, &target, kind, options));
    }
    Ok(SolverState::new(chain, target, kind, options)?.run())
}
