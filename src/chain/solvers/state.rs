//! Step control: a solve in progress ([`SolverState`]) asks its solver's step function for a
//! [`Proposal`] (the next [`Candidate`] configuration with its pose and residual, or none at a
//! stationary point of ||e||), accepts it, records it, and decides when the solve ends:
//!
//! - converged: ||p_n - q|| <= tolerance (and |log(R_t^T R_e)| <= rotation tolerance);
//! - unreachable: for a chain with a known reach r_min <= |p_n - p_0| <= r_max, once
//!   ||p_n - q|| is within the tolerance of the distance from q to that shell; or at a stationary
//!   point when q is provably outside the shell or [`MAX_KICKS`] kicks were used;
//! - the iteration cap.
//!
//! At a stationary point that is not a solution the state kicks: every joint bends by
//! [`KICK_ANGLE`], alternating in sign (about the local z axis for a ball joint, about the axis for
//! a hinge), which lifts the chain off a singular configuration such as the straight rest pose
//! with the target on its axis.

use nalgebra::{DVector, Rotation3};

use crate::chain::fk::{Pose, pose_from_rotations};
use crate::chain::model::{Chain, Configuration, JointKind, Parameterisation};
use crate::error::{Error, Result};

use super::target::Residual;
use super::{Iteration, Outcome, Solution, SolverKind, SolverOptions, Target, geometric, least_squares};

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
    /// The tangent norm of the step from the current configuration.
    pub step_length: f64,
}

impl Candidate {
    /// The candidate `config`, reached from the state's configuration by a step whose tangent norm is
    /// `step_length` if known (it is ||dx|| for a manifold step), else measured.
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
        let step_length =
            step_length.unwrap_or_else(|| state.chain.tangent_difference(&state.config, &config).norm());
        Candidate {
            config,
            rotations,
            pose,
            residual,
            step_length,
        }
    }
}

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
    kicks_used: usize,
    iterations: usize,
    reach: Option<(f64, f64)>,
    trace: Vec<Iteration>,
    /// The step length, sigma_min, damping and kick flag of the last step, for the final trace
    /// entry when not every step is recorded.
    last_step: (f64, Option<f64>, Option<f64>, bool),
    outcome: Option<Outcome>,
}

impl<'a> SolverState<'a> {
    /// Checks the inputs and sets up the start (iteration 0). Errors: a chain with no free
    /// parameter, non-finite target, bad options, a start configuration that does not fit the chain, an orientation target for a
    /// solver without a Jacobian (ccd, fabrik).
    pub fn new(chain: &'a Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> Result<Self> {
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
        if target.orientation.is_some() && !kind.uses_jacobian() {
            return Err(Error::input(format!(
                "{kind} cannot follow an orientation target: use newton, transpose or dls"
            )));
        }
        let config = match &options.start {
            Some(start) => {
                chain.check_configuration(start)?;
                start.clone()
            }
            None => chain.rest_configuration(),
        };
        let rotations = config.local_rotations();
        let pose = pose_from_rotations(chain, &config, &rotations);
        let residual = Residual::of(target, &pose, options.orientation_weight);
        let reach = if target.orientation.is_none() {
            chain.reach(&config)
        } else {
            None
        };
        let mut state = SolverState {
            chain,
            target: target.clone(),
            kind,
            options: options.clone(),
            config,
            rotations,
            pose,
            residual,
            damping: options.initial_damping,
            kicks_used: 0,
            iterations: 0,
            reach,
            trace: Vec::new(),
            last_step: (0.0, None, None, false),
            outcome: None,
        };
        state.record(0.0, None, None, false);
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
        let proposal = match self.kind {
            SolverKind::Newton => least_squares::newton_step(self),
            SolverKind::Transpose => least_squares::transpose_step(self),
            SolverKind::Dls => least_squares::dls_step(self),
            SolverKind::Ccd => geometric::ccd_step(self),
            SolverKind::Fabrik => geometric::fabrik_step(self),
        };
        let (next, kicked) = match proposal.next {
            Some(next) => (next, false),
            None => {
                if self.kicks_used >= MAX_KICKS || self.outside_reach() {
                    self.outcome = Some(Outcome::Unreachable {
                        closest_distance: self.residual.position,
                    });
                    return self.outcome;
                }
                self.kicks_used += 1;
                (Candidate::new(self, self.kicked_configuration(), None), true)
            }
        };
        self.iterations += 1;
        self.pose = next.pose;
        self.config = next.config;
        self.rotations = next.rotations;
        self.residual = next.residual;
        self.record(
            next.step_length,
            proposal.smallest_singular_value,
            proposal.damping,
            kicked,
        );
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
            let (step_length, sigma, damping, kicked) = self.last_step;
            let last = self.iteration_now(step_length, sigma, damping, kicked);
            self.trace.push(last);
        }
        Solution {
            solver: self.kind,
            outcome,
            iterations: self.iterations,
            position_residual: self.residual.position,
            rotation_residual: self.residual.rotation.map(|r| r.norm()),
            configuration: self.config,
            pose: self.pose,
            trace: self.trace,
        }
    }

    /// Converged, or (for a chain with a known reach) as close as any configuration can get.
    fn finished_by_residual(&self) -> Option<Outcome> {
        let rotation_ok = self
            .residual
            .rotation
            .is_none_or(|r| r.norm() <= self.options.rotation_tolerance);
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

    fn record(&mut self, step_length: f64, sigma: Option<f64>, damping: Option<f64>, kicked: bool) {
        if self.options.record_trace || self.iterations == 0 {
            let iteration = self.iteration_now(step_length, sigma, damping, kicked);
            self.trace.push(iteration);
        } else {
            self.last_step = (step_length, sigma, damping, kicked);
        }
    }

    fn iteration_now(
        &self,
        step_length: f64,
        sigma: Option<f64>,
        damping: Option<f64>,
        kicked: bool,
    ) -> Iteration {
        Iteration {
            index: self.iterations,
            configuration: self.config.clone(),
            pose: self.pose.clone(),
            position_residual: self.residual.position,
            rotation_residual: self.residual.rotation.map(|r| r.norm()),
            step_length,
            smallest_singular_value: sigma,
            damping,
            kicked,
        }
    }
}

/// Solves `target` for `chain` with `kind`: [`SolverState::new`] then [`SolverState::run`].
pub fn solve(chain: &Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> Result<Solution> {
    Ok(SolverState::new(chain, target, kind, options)?.run())
}
