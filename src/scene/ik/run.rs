//! One solver's run toward the goal, as keyframes:
//!
//! - a fixed target q: keyframe k is the solver's state after step k (k = 0 is the start), one per
//!   trace entry of one solve;
//! - a target path: keyframe j is the solution for sample q_j, solved from the solution for
//!   sample j - 1 (a warm start; sample 0 from the start configuration), its step length the
//!   tangent norm of that change.
//!
//! Every solve uses the setup's tolerance (||p_n - q|| in metres; with an orientation target the
//! same number in radians for |log(R_t^T R_e)|), iteration cap and the goal's orientation weight;
//! the [`RunStatus`] is what the run's panel says.

use crate::Result;
use crate::chain::{Configuration, Outcome, Pose, Solution, SolverKind, SolverOptions, Target, solve};
use crate::error::Error;
use nalgebra::Vector3;

use super::{IkSetup, TargetCircle};

/// One keyframe of a run: a solver state (fixed target) or a solved sample (target path).
#[derive(Clone, Debug, PartialEq)]
pub struct Keyframe {
    pub configuration: Configuration,
    pub pose: Pose,
    /// The target q this keyframe aims at.
    pub target: Vector3<f64>,
    /// ||p_n - q|| over the masked components (metres).
    pub residual: f64,
    /// |log(R_t^T R_e)| over the masked components (radians), with an orientation target.
    pub rotation_residual: Option<f64>,
    /// Fixed target: the step norm, sigma_min(J) and damping of the step that led here.
    pub step_length: f64,
    pub smallest_singular_value: Option<f64>,
    pub damping: Option<f64>,
    /// Target path: the residual at the warm start (before solving this sample) and the
    /// iterations the solve took, and whether it converged.
    pub warm_start_residual: Option<f64>,
    pub iterations_used: Option<usize>,
    pub sample_converged: Option<bool>,
}

/// How a run ended, as its panel says it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunStatus {
    /// Converged at iteration `at`.
    Converged { at: usize },
    /// Stopped at the iteration cap `at` without converging.
    Stopped { at: usize },
    /// The target is out of reach; the chain ends `closest` metres from it after `at` iterations.
    Unreachable { at: usize, closest: f64 },
    /// No step helped any more (`at_limit`: because joints sit at their limits); the chain ends
    /// `closest` metres from the target after `at` iterations.
    Stalled { at: usize, closest: f64, at_limit: bool },
    /// Target path: `converged` of `samples` samples converged.
    Tracked { converged: usize, samples: usize },
}

impl RunStatus {
    /// The panel label: "converged at k", "stopped at k", "unreachable: closest d m", "stalled at
    /// d m", "stalled at a limit, d m" or "tracked c/N samples".
    pub fn label(&self) -> String {
        match *self {
            RunStatus::Converged { at } => format!("converged at {at}"),
            RunStatus::Stopped { at } => format!("stopped at {at}"),
            RunStatus::Unreachable { closest, .. } => format!("unreachable: closest {closest:.3} m"),
            RunStatus::Stalled {
                closest,
                at_limit: false,
                ..
            } => format!("stalled at {closest:.3} m"),
            RunStatus::Stalled {
                closest,
                at_limit: true,
                ..
            } => format!("stalled at a limit, {closest:.3} m"),
            RunStatus::Tracked { converged, samples } => format!("tracked {converged}/{samples} samples"),
        }
    }

    /// Whether the run reached its goal (every sample, for a path).
    pub fn succeeded(&self) -> bool {
        match *self {
            RunStatus::Converged { .. } => true,
            RunStatus::Tracked { converged, samples } => converged == samples,
            _ => false,
        }
    }
}

/// One solver's run: its keyframes, how it ended, and the solutions it came from.
#[derive(Clone, Debug)]
pub struct SolverRun {
    pub solver: SolverKind,
    /// The Jacobian the solver used (`IkSetup::jacobian`; irrelevant for CCD and FABRIK).
    pub jacobian: crate::chain::JacobianKind,
    pub keyframes: Vec<Keyframe>,
    pub status: RunStatus,
    /// One solution (fixed target) or one per path sample, with full traces.
    pub solutions: Vec<Solution>,
}

fn solver_options(setup: &IkSetup, start: &Configuration) -> SolverOptions {
    SolverOptions {
        tolerance: setup.tolerance,
        rotation_tolerance: setup.tolerance,
        max_iterations: setup.max_iterations,
        start: Some(start.clone()),
        orientation_weight: setup.goal.orientation_weight(),
        jacobian: setup.jacobian,
        ..SolverOptions::default()
    }
}

/// The status of a fixed-target solve.
fn status_of(solution: &Solution) -> RunStatus {
    let at = solution.iterations;
    match solution.outcome {
        Outcome::Converged => RunStatus::Converged { at },
        Outcome::IterationCap => RunStatus::Stopped { at },
        Outcome::Unreachable { closest_distance } => RunStatus::Unreachable {
            at,
            closest: closest_distance,
        },
        Outcome::Stalled { closest_distance } => RunStatus::Stalled {
            at,
            closest: closest_distance,
            at_limit: false,
        },
        Outcome::StalledAtLimit { closest_distance } => RunStatus::Stalled {
            at,
            closest: closest_distance,
            at_limit: true,
        },
    }
}

/// The solve of `solver` toward `target` from `start`; a solver's refusal (CCD and FABRIK cannot
/// follow an orientation or a mask, nor move prismatic joints) names the solver and the way out.
fn solve_for(
    setup: &IkSetup,
    solver: SolverKind,
    target: &Target,
    start: &Configuration,
) -> Result<Solution> {
    solver
        .check_supports(&setup.chain, target)
        .map_err(|e| Error::input(format!("--solver {solver}: {e}")))?;
    solve(&setup.chain, target, solver, &solver_options(setup, start))
}

/// The run of `solver` toward a fixed target: one keyframe per trace entry.
pub(super) fn point_run(setup: &IkSetup, solver: SolverKind, target: &Target) -> Result<SolverRun> {
    let q = target.position;
    let solution = solve_for(setup, solver, target, &setup.start)?;
    let keyframes = solution
        .trace
        .iter()
        .map(|it| Keyframe {
            configuration: it.configuration.clone(),
            pose: it.pose.clone(),
            target: q,
            residual: it.position_residual,
            rotation_residual: it.rotation_residual,
            step_length: it.step_length,
            smallest_singular_value: it.smallest_singular_value,
            damping: it.damping,
            warm_start_residual: None,
            iterations_used: None,
            sample_converged: None,
        })
        .collect();
    Ok(SolverRun {
        solver,
        jacobian: setup.jacobian,
        keyframes,
        status: status_of(&solution),
        solutions: vec![solution],
    })
}

/// The run of `solver` along a target path: each sample solved from the previous solution.
pub(super) fn path_run(setup: &IkSetup, solver: SolverKind, circle: &TargetCircle) -> Result<SolverRun> {
    let mut start = setup.start.clone();
    let mut keyframes = Vec::new();
    let mut solutions = Vec::new();
    for q in circle.points() {
        let solution = solve_for(setup, solver, &setup.goal.target_at(q), &start)?;
        keyframes.push(Keyframe {
            configuration: solution.configuration.clone(),
            pose: solution.pose.clone(),
            target: q,
            residual: solution.position_residual,
            rotation_residual: solution.rotation_residual,
            step_length: setup
                .chain
                .tangent_difference(&start, &solution.configuration)
                .norm(),
            smallest_singular_value: None,
            damping: None,
            warm_start_residual: Some(solution.trace[0].position_residual),
            iterations_used: Some(solution.iterations),
            sample_converged: Some(solution.converged()),
        });
        start = solution.configuration.clone();
        solutions.push(solution);
    }
    let converged = solutions.iter().filter(|s| s.converged()).count();
    Ok(SolverRun {
        solver,
        jacobian: setup.jacobian,
        keyframes,
        status: RunStatus::Tracked {
            converged,
            samples: solutions.len(),
        },
        solutions,
    })
}

/// The target of solution `sample` of a run.
pub(super) fn solution_target(run: &SolverRun, sample: usize) -> Vector3<f64> {
    run.keyframes
        .get(sample)
        .map_or_else(|| run.keyframes[0].target, |k| k.target)
}
