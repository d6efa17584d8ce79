//! Inverse kinematics: find a configuration whose end effector reaches a target, as the lecture's
//! non-linear least squares problem
//!
//! ```text
//! argmin_x || e(x) ||,   e(x) = p_n(x) - q      (+ w log(R_t^T R_e(x)) with an orientation target)
//! ```
//!
//! Every solver steps an explicit [`SolverState`] one iteration at a time and records an
//! [`Iteration`] per step (configuration, joint positions, residuals, step length, smallest singular
//! value of J, damping), so that an animation can draw the descent frame by frame.
//!
//! | solver | step |
//! |--------|------|
//! | [`SolverKind::Newton`] | Gauss-Newton, dx = -J^+ e with the SVD pseudo-inverse (singular values below a cutoff dropped), halved until \|\|e\|\| decreases |
//! | [`SolverKind::Transpose`] | dx = -beta J^T e, beta fixed or the optimal beta = <e, J J^T e> / \|\|J J^T e\|\|^2 |
//! | [`SolverKind::Dls`] | damped least squares / Levenberg-Marquardt, dx = -J^T (J J^T + lambda^2 I)^-1 e, lambda adapted |
//! | [`SolverKind::Ccd`] | cyclic coordinate descent: each joint in turn, tip to base, turns the tip toward the target |
//! | [`SolverKind::Fabrik`] | forward and backward reaching on joint positions, mapped back to joint rotations |
//!
//! Where no step makes progress (a stationary point of ||e||) while the target is still missed, the
//! state decides: if the target is provably out of reach, or a few deterministic kicks (a bend of
//! [`KICK_ANGLE`] per joint, which lifts the chain off a singular configuration such as the straight
//! rest pose with the target on its axis) did not help, the outcome is [`Outcome::Unreachable`] with
//! the closest distance found.

mod geometric;
mod least_squares;

use std::fmt;
use std::str::FromStr;

use nalgebra::{DVector, Rotation3, Vector3};

use crate::chain::fk::{Pose, pose_from_rotations};
use crate::chain::jacobian::JacobianKind;
use crate::chain::model::{Chain, Configuration, JointKind, Parameterisation};
use crate::error::{Error, Result};
use crate::so3::maps::log;

/// The size (radians) of the bend each joint gets to escape a stationary point that is not a
/// solution; alternating in sign from joint to joint.
pub const KICK_ANGLE: f64 = 0.3;

/// How many kicks a solve may use before a stationary point is reported as unreachable.
pub const MAX_KICKS: usize = 3;

/// The IK solvers, by the names the command line uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolverKind {
    /// Newton / Gauss-Newton with the SVD pseudo-inverse: `newton`.
    Newton,
    /// The Jacobian transpose ("if speed is critical"): `transpose`.
    Transpose,
    /// Damped least squares (Levenberg-Marquardt): `dls`.
    Dls,
    /// Cyclic coordinate descent: `ccd`.
    Ccd,
    /// Forward and backward reaching inverse kinematics: `fabrik`.
    Fabrik,
}

impl SolverKind {
    /// Every solver, in the order they are listed and drawn.
    pub const ALL: [SolverKind; 5] = [
        SolverKind::Newton,
        SolverKind::Transpose,
        SolverKind::Dls,
        SolverKind::Ccd,
        SolverKind::Fabrik,
    ];

    /// The command-line name: newton, transpose, dls, ccd or fabrik.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Newton => "newton",
            SolverKind::Transpose => "transpose",
            SolverKind::Dls => "dls",
            SolverKind::Ccd => "ccd",
            SolverKind::Fabrik => "fabrik",
        }
    }

    /// Whether the solver uses the Jacobian (and so supports orientation targets, free bone
    /// lengths and a movable base).
    pub fn uses_jacobian(self) -> bool {
        matches!(self, SolverKind::Newton | SolverKind::Transpose | SolverKind::Dls)
    }
}

impl fmt::Display for SolverKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SolverKind {
    type Err = Error;

    /// Parses a solver name (case-insensitive); the error lists the valid names.
    fn from_str(s: &str) -> Result<Self> {
        let wanted = s.trim().to_ascii_lowercase();
        SolverKind::ALL
            .into_iter()
            .find(|k| k.name() == wanted)
            .ok_or_else(|| {
                let names: Vec<&str> = SolverKind::ALL.iter().map(|k| k.name()).collect();
                Error::input(format!(
                    "unknown IK solver '{s}': valid solvers are {}",
                    names.join(", ")
                ))
            })
    }
}

/// What the end effector should reach: a position q and, optionally, an orientation R_t.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// q, world coordinates (metres).
    pub position: Vector3<f64>,
    /// R_t: if given, the end effector's orientation R_e should equal it too; the residual gets the
    /// rows w log(R_t^T R_e) (beyond the lecture, which targets positions only).
    pub orientation: Option<Rotation3<f64>>,
}

impl Target {
    /// A position-only target.
    pub fn position(q: Vector3<f64>) -> Self {
        Target {
            position: q,
            orientation: None,
        }
    }

    /// A position and orientation target.
    pub fn pose(q: Vector3<f64>, orientation: Rotation3<f64>) -> Self {
        Target {
            position: q,
            orientation: Some(orientation),
        }
    }
}

/// The step size of the Jacobian-transpose solver.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TransposeStep {
    /// dx = -beta J^T e with this fixed beta > 0.
    Fixed(f64),
    /// beta = <e, J J^T e> / ||J J^T e||^2, which minimises the linearised residual along J^T e.
    Optimal,
}

/// Options shared by all solvers.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverOptions {
    /// Converged when ||p_n - q|| <= tolerance (metres). At least 1e-14.
    pub tolerance: f64,
    /// With an orientation target, also |log(R_t^T R_e)| <= rotation_tolerance (radians).
    pub rotation_tolerance: f64,
    /// The most iterations (steps) before the outcome is [`Outcome::IterationCap`].
    pub max_iterations: usize,
    /// The start configuration; the chain's rest pose if `None`. Its base position and bone lengths
    /// stay as given unless the chain frees them.
    pub start: Option<Configuration>,
    /// The Jacobian the Jacobian solvers use; [`JacobianKind::Manifold`] by default.
    pub jacobian: JacobianKind,
    /// Newton drops singular values below `singular_value_cutoff * sigma_max`, in [0, 1).
    pub singular_value_cutoff: f64,
    /// The step size of the transpose solver.
    pub transpose_step: TransposeStep,
    /// The starting damping lambda of damped least squares (metres), > 0; it is then divided by 3
    /// after each accepted step and multiplied by 4 after each rejected trial.
    pub initial_damping: f64,
    /// w, metres per radian: the weight of the orientation rows of the residual.
    pub orientation_weight: f64,
    /// Whether to keep an [`Iteration`] per step (the first and last are always kept).
    pub record_trace: bool,
}

impl Default for SolverOptions {
    fn default() -> Self {
        SolverOptions {
            tolerance: 1e-9,
            rotation_tolerance: 1e-9,
            max_iterations: 100,
            start: None,
            jacobian: JacobianKind::Manifold,
            singular_value_cutoff: 1e-9,
            transpose_step: TransposeStep::Optimal,
            initial_damping: 1e-2,
            orientation_weight: 1.0,
            record_trace: true,
        }
    }
}

impl SolverOptions {
    fn check(&self) -> Result<()> {
        let positive = |v: f64| v.is_finite() && v > 0.0;
        if !(self.tolerance.is_finite() && self.tolerance >= 1e-14) {
            return Err(Error::input(format!(
                "tolerance {} is not usable: give a finite value >= 1e-14 metres (round-off is below that)",
                self.tolerance
            )));
        }
        if !(self.rotation_tolerance.is_finite() && self.rotation_tolerance >= 1e-14) {
            return Err(Error::input(format!(
                "rotation tolerance {} is not usable: give a finite value >= 1e-14 radians",
                self.rotation_tolerance
            )));
        }
        if self.max_iterations == 0 {
            return Err(Error::input("max iterations is 0: allow at least 1 iteration"));
        }
        if !(self.singular_value_cutoff.is_finite() && (0.0..1.0).contains(&self.singular_value_cutoff)) {
            return Err(Error::input(format!(
                "singular value cutoff {} must lie in [0, 1) (relative to the largest singular value)",
                self.singular_value_cutoff
            )));
        }
        if let TransposeStep::Fixed(beta) = self.transpose_step
            && !positive(beta)
        {
            return Err(Error::input(format!(
                "transpose step beta = {beta} must be a positive finite number"
            )));
        }
        if !positive(self.initial_damping) {
            return Err(Error::input(format!(
                "initial damping {} must be a positive finite number",
                self.initial_damping
            )));
        }
        if !positive(self.orientation_weight) {
            return Err(Error::input(format!(
                "orientation weight {} must be a positive finite number (metres per radian)",
                self.orientation_weight
            )));
        }
        Ok(())
    }
}

/// One recorded iteration: the state after a step (iteration 0: the start).
#[derive(Clone, Debug, PartialEq)]
pub struct Iteration {
    /// 0 for the start, k for the state after step k.
    pub index: usize,
    /// The configuration; `configuration.joint_rotations` are the joints' angle-axis rotations.
    pub configuration: Configuration,
    /// Forward kinematics of it: world positions of joint 0 (the base) .. the end effector, and
    /// every joint's world frame.
    pub pose: Pose,
    /// ||p_n - q|| (metres).
    pub position_residual: f64,
    /// |log(R_t^T R_e)| (radians), with an orientation target.
    pub rotation_residual: Option<f64>,
    /// The norm of the step that led here, as a tangent vector ([`Chain::tangent_difference`]).
    pub step_length: f64,
    /// The smallest singular value of the Jacobian the step was computed from (Jacobian solvers).
    pub smallest_singular_value: Option<f64>,
    /// The damping lambda the step used (damped least squares).
    pub damping: Option<f64>,
    /// Whether this step was a kick off a stationary point rather than a solver step.
    pub kicked: bool,
}

impl Iteration {
    /// World positions of joint 0 (base) .. joint n (end effector).
    pub fn joint_positions(&self) -> &[Vector3<f64>] {
        &self.pose.joint_positions
    }

    /// The angle-axis rotation omega_i of every joint relative to its parent frame.
    pub fn joint_rotations(&self) -> &[Vector3<f64>] {
        &self.configuration.joint_rotations
    }
}

/// How a solve ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome {
    /// The residuals are within tolerance.
    Converged,
    /// No configuration gets closer: the target is out of reach (or, for a chain whose reachable
    /// set is not known in closed form, at a local minimum the kicks did not escape). The chain is
    /// left stretched toward the target; `closest_distance` = ||p_n - q|| there.
    Unreachable {
        /// The distance from the end effector to the target at the end (metres).
        closest_distance: f64,
    },
    /// [`SolverOptions::max_iterations`] steps were taken without converging.
    IterationCap,
}

/// The result of a solve: how it ended, the numbers, the final configuration and the trace.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution {
    /// Which solver ran.
    pub solver: SolverKind,
    /// How it ended.
    pub outcome: Outcome,
    /// The number of steps taken (kicks included).
    pub iterations: usize,
    /// ||p_n - q|| at the end (metres).
    pub position_residual: f64,
    /// |log(R_t^T R_e)| at the end (radians), with an orientation target.
    pub rotation_residual: Option<f64>,
    /// The final configuration.
    pub configuration: Configuration,
    /// Its pose.
    pub pose: Pose,
    /// Iteration 0 (the start) .. the last; every step if [`SolverOptions::record_trace`].
    pub trace: Vec<Iteration>,
}

impl Solution {
    /// Whether the outcome is [`Outcome::Converged`].
    pub fn converged(&self) -> bool {
        self.outcome == Outcome::Converged
    }
}

impl fmt::Display for Solution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.outcome {
            Outcome::Converged => write!(f, "{}: converged at iteration {}", self.solver, self.iterations)?,
            Outcome::Unreachable { closest_distance } => write!(
                f,
                "{}: target unreachable, closest distance {closest_distance:.6} m after {} iterations",
                self.solver, self.iterations
            )?,
            Outcome::IterationCap => write!(
                f,
                "{}: stopped at the iteration cap {} without converging",
                self.solver, self.iterations
            )?,
        }
        write!(f, " (position residual {:.3e} m", self.position_residual)?;
        if let Some(r) = self.rotation_residual {
            write!(f, ", rotation residual {r:.3e} rad")?;
        }
        write!(f, ")")
    }
}

/// The residual e(x) at a pose: the vector the least-squares solvers drive to zero, and its parts.
#[derive(Clone, Debug)]
pub(crate) struct Residual {
    /// e = [p_n - q; w log(R_t^T R_e)] (3 or 6 rows).
    pub vector: DVector<f64>,
    /// ||p_n - q||.
    pub position: f64,
    /// log(R_t^T R_e) with an orientation target.
    pub rotation: Option<Vector3<f64>>,
}

impl Residual {
    pub(crate) fn of(target: &Target, pose: &Pose, orientation_weight: f64) -> Residual {
        let dp = pose.end_effector() - target.position;
        match &target.orientation {
            None => Residual {
                vector: DVector::from_column_slice(dp.as_slice()),
                position: dp.norm(),
                rotation: None,
            },
            Some(goal) => {
                let dr = log(&(goal.transpose() * pose.end_orientation()));
                let mut vector = DVector::zeros(6);
                vector.fixed_rows_mut::<3>(0).copy_from(&dp);
                vector
                    .fixed_rows_mut::<3>(3)
                    .copy_from(&(dr * orientation_weight));
                Residual {
                    vector,
                    position: dp.norm(),
                    rotation: Some(dr),
                }
            }
        }
    }

    /// ||e||, the quantity the line searches and damping decisions compare.
    pub(crate) fn norm(&self) -> f64 {
        self.vector.norm()
    }
}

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
    chain: &'a Chain,
    target: Target,
    kind: SolverKind,
    options: SolverOptions,
    config: Configuration,
    /// R_i = exp(hat(omega_i)) of `config`, kept to spare an exp per joint and step.
    rotations: Vec<Rotation3<f64>>,
    pose: Pose,
    residual: Residual,
    damping: f64,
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
    /// Checks the inputs and sets up the start (iteration 0). Errors: non-finite target, bad
    /// options, a start configuration that does not fit the chain, an orientation target for a
    /// solver without a Jacobian (ccd, fabrik).
    pub fn new(chain: &'a Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> Result<Self> {
        options.check()?;
        if !target.position.iter().all(|c| c.is_finite()) {
            return Err(Error::input(format!(
                "target {:?} has a non-finite coordinate",
                target.position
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
