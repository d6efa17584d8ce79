//! How a solve is run: [`SolverOptions`] shared by every solver (tolerances, the iteration cap,
//! the start, the Jacobian, each solver's step parameters, the trace) and the transpose solver's
//! [`TransposeStep`], beta fixed or the optimal
//!
//! ```text
//! beta = <e, J J^T e> / ||J J^T e||^2
//! ```
//!
//! which minimises the linearised residual ||e - beta J J^T e|| along dx = -J^T e. Bad options are
//! refused with what was wrong before a solve starts.

use crate::chain::jacobian::JacobianKind;
#[cfg(doc)]
use crate::chain::model::Chain;
use crate::chain::model::Configuration;
use crate::error::{Error, Result};

#[cfg(doc)]
use super::{Iteration, Outcome};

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
    /// How many times a solve that stalls (after its kicks) starts again from a random
    /// configuration within the joint limits ([`Chain::random_configuration`]); the iteration cap
    /// counts every attempt's steps.
    pub restarts: usize,
    /// The seed of the restarts' random configurations (the same seed, the same solve).
    pub restart_seed: u64,
    /// When not 0: a solve whose last `progress_window` steps lowered ||e|| by less than 1 % in all
    /// counts as stalled there (and kicks, restarts or stops as at a stationary point, without
    /// computing another step) instead of creeping on to the iteration cap.
    pub progress_window: usize,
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
            restarts: 0,
            restart_seed: 1,
            progress_window: 0,
        }
    }
}

impl SolverOptions {
    pub(super) fn check(&self) -> Result<()> {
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
