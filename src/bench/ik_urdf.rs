//! `so3anim bench ik --urdf FILE`: pose IK on a real arm, the problem of the ikpy URDF peer
//! (`shared/peers/peer_ikpy_urdf.py`): target poses are the forward kinematics of random joint
//! values within the limits ([`Chain::random_configuration`], seed 1; a [`StdRng`], so not
//! numpy's points), each solved from all joints at 0 clipped into the limits, position and full
//! orientation, orientation weight 1 m/rad.
//!
//! A target counts as solved when the solver reports convergence and an independent check of the
//! returned joint values holds: forward kinematics puts the tip within [`TOLERANCE`] m and
//! [`TOLERANCE`] rad (geodesic angle) of the target pose, and every joint is within its limits.
//! A solve that stalls restarts from random joint values within the limits, up to [`RESTARTS`]
//! times, all counted in its time. The solves run without a trace ([`SolverOptions::record_trace`]
//! off), which is what a library caller gets from [`solve`] (for a serial arm its fast path, the
//! same algorithm as the traced solver); the independent check of each solution runs after the
//! clock stops. The time per solve is the median over repeated passes over all
//! targets (at least 3, until [`MIN_BENCH_SECONDS`] have elapsed, at most 100). CCD and FABRIK
//! cannot follow an orientation target: their lines say so instead of a time.

use std::fmt;
use std::time::{Duration, Instant};

use rand::{SeedableRng, rngs::StdRng};

use crate::chain::urdf::UrdfArm;
use crate::chain::{Chain, SolverKind, SolverOptions, Target, solve};
use crate::error::{Error, Result};
use crate::so3::metrics::geodesic;

/// Position (m) and rotation (rad) tolerance of every solve and of the check.
pub const TOLERANCE: f64 = 1e-9;

/// The iteration cap of every solve, restarts included.
pub const MAX_ITERATIONS: usize = 1000;

/// Restarts from random joint values allowed per solve. A few Puma 560 targets need more than
/// 20 (with restarts drawn from seed 11, 197/200 were solved with 20 and 198/200 with 40); a solve
/// that needs none is not slowed by the allowance.
pub const RESTARTS: usize = 40;

/// The starting damping lambda of DLS (metres; then divided by 3 after each accepted step and
/// multiplied by 4 after each rejected trial, as [`SolverOptions::initial_damping`] says). From
/// all joints at 0 the first steps are long, and lambda = 0.3 keeps them shorter than the default
/// 0.01, so that fewer solves stall and restart (iiwa: 16 solves restart instead of 32, 10.2
/// iterations on average instead of 12.1; Puma 560: 23.3 instead of 23.8; both 200/200, and as
/// many or more solved with the restarts drawn from seeds 3, 5, 7 and 11).
pub const INITIAL_DAMPING: f64 = 0.3;

/// A solve that lowered its error by less than 1 % over this many steps restarts. Two steps
/// tell a plateau against a limit from a converging solve on both arms: with 4 instead the DLS
/// solves take 27.1 (Puma 560) and 12.7 (iiwa) iterations on average, with 2 23.8 and 12.1, the
/// same 200/200 solved (and the same solved counts with the restarts drawn from seeds 3, 5 and 7).
pub const PROGRESS_WINDOW: usize = 2;

/// The restarts draw their random joint values from the seed `seed + RESTART_SEED_OFFSET`, a stream
/// other than the targets' (seed `seed`): from the same seed, every solve's first restart
/// would draw the joint values of the first 16 targets themselves as its candidates, and those
/// targets would be solved by the draw (seen: on the Puma 560, 7 of the first 16 targets).
pub const RESTART_SEED_OFFSET: u64 = 1;

/// Each solver is timed over passes until this much time has gone by.
pub const MIN_BENCH_SECONDS: f64 = 0.5;

/// One solver's figures, or why it did not run.
#[derive(Clone, Debug, PartialEq)]
pub enum UrdfBenchRow {
    /// The solver ran.
    Ran {
        solver: SolverKind,
        /// Median over passes of the mean wall time per solve (microseconds).
        micros_per_solve: f64,
        /// Targets solved and checked.
        solved: usize,
        /// Mean iterations per solve (restarts included).
        mean_iterations: f64,
        /// Solves that needed at least one restart.
        restarted: usize,
        /// Passes timed.
        passes: usize,
    },
    /// The solver cannot take this problem, with the reason it gives.
    Refused { solver: SolverKind, reason: String },
}

/// The benchmark on one arm: the problem and one row per solver.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfBenchReport {
    /// The URDF as given.
    pub urdf: String,
    /// Its robot name and movable joint count.
    pub robot: String,
    pub joints: usize,
    pub targets: usize,
    pub seed: u64,
    pub rows: Vec<UrdfBenchRow>,
}

impl UrdfBenchReport {
    /// The figures of `solver`, if it ran: (us/solve, solved).
    pub fn figures(&self, solver: SolverKind) -> Option<(f64, usize)> {
        self.rows.iter().find_map(|r| match r {
            UrdfBenchRow::Ran {
                solver: s,
                micros_per_solve,
                solved,
                ..
            } if *s == solver => Some((*micros_per_solve, *solved)),
            _ => None,
        })
    }
}

impl fmt::Display for UrdfBenchReport {
    /// A line naming the problem, then `<solver>: <X> us/solve, <k>/<n> solved` per solver.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "ik --urdf {} ({}, {} movable joints): {} target poses from random joint values within the limits \
             (seed {}), each from all joints at 0, to {TOLERANCE:e} m and {TOLERANCE:e} rad, DLS damping from \
             {INITIAL_DAMPING}, up to {RESTARTS} \
             restarts, cap {MAX_ITERATIONS}; timed without a trace (record_trace off: solve's fast path for \
             serial arms), the check of each solution after the clock",
            self.urdf, self.robot, self.joints, self.targets, self.seed
        )?;
        for row in &self.rows {
            match row {
                UrdfBenchRow::Ran {
                    solver,
                    micros_per_solve,
                    solved,
                    mean_iterations,
                    restarted,
                    passes,
                } => writeln!(
                    f,
                    "{solver}: {micros_per_solve:.2} us/solve, {solved}/{} solved ({mean_iterations:.1} iterations on \
                     average, {restarted} restarted, median of {passes} passes)",
                    self.targets
                )?,
                UrdfBenchRow::Refused { solver, reason } => writeln!(f, "{solver}: not run: {reason}")?,
            }
        }
        Ok(())
    }
}

/// `n` target poses: forward kinematics of random joint values within the limits of `arm`.
pub fn random_target_poses(arm: &UrdfArm, n: usize, seed: u64) -> Vec<Target> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..n)
        .map(|_| {
            let config = arm.chain.random_configuration(&arm.start, &mut rng);
            let pose = arm
                .chain
                .forward_kinematics(&config)
                .expect("a configuration drawn from the chain fits it");
            Target::pose(pose.end_effector(), pose.end_orientation())
        })
        .collect()
}

/// Whether `solution`'s joint values put the tip on `target` (forward kinematics again) within
/// the limits.
fn checked(chain: &Chain, target: &Target, solution: &crate::chain::Solution) -> bool {
    let Ok(pose) = chain.forward_kinematics(&solution.configuration) else {
        return false;
    };
    let rotation_error = target
        .orientation
        .map_or(0.0, |r| geodesic(&r, &pose.end_orientation()));
    solution.converged()
        && (pose.end_effector() - target.position).norm() <= TOLERANCE
        && rotation_error <= TOLERANCE
        && chain.limit_violations(&solution.configuration).is_empty()
}

/// The options of every solve of the benchmark on `arm` with targets from `seed`: the
/// tolerances, the cap, all joints at 0 (clipped into the limits) as the start, no trace, the
/// restarts from seed `seed + RESTART_SEED_OFFSET`, the initial damping and the progress window.
pub fn bench_options(arm: &UrdfArm, seed: u64) -> SolverOptions {
    SolverOptions {
        tolerance: TOLERANCE,
        rotation_tolerance: TOLERANCE,
        max_iterations: MAX_ITERATIONS,
        start: Some(arm.start.clone()),
        record_trace: false,
        restarts: RESTARTS,
        restart_seed: seed.wrapping_add(RESTART_SEED_OFFSET),
        initial_damping: INITIAL_DAMPING,
        progress_window: PROGRESS_WINDOW,
        ..SolverOptions::default()
    }
}

/// Runs every solver on `targets` poses of `arm` drawn from `seed`.
pub fn run(arm: &UrdfArm, targets: usize, seed: u64) -> Result<UrdfBenchReport> {
    if targets == 0 {
        return Err(Error::input("bench ik --urdf needs at least 1 target"));
    }
    let poses = random_target_poses(arm, targets, seed);
    let options = bench_options(arm, seed);
    let mut rows = Vec::new();
    for solver in SolverKind::ALL {
        if let Err(e) = solver.check_supports(&arm.chain, &poses[0]) {
            rows.push(UrdfBenchRow::Refused {
                solver,
                reason: e.to_string(),
            });
            continue;
        }
        let mut pass_times = Vec::new();
        let mut solutions = Vec::with_capacity(poses.len());
        let (mut solved, mut iterations, mut restarted) = (0, 0, 0);
        let started = Instant::now();
        while pass_times.len() < 3
            || (started.elapsed() < Duration::from_secs_f64(MIN_BENCH_SECONDS) && pass_times.len() < 100)
        {
            (solved, iterations, restarted) = (0, 0, 0);
            solutions.clear();
            let pass = Instant::now();
            for target in &poses {
                solutions.push(solve(&arm.chain, target, solver, &options)?);
            }
            pass_times.push(pass.elapsed().as_secs_f64());
            // The check runs after the clock stops: the time is what a caller's solves cost.
            for (target, solution) in poses.iter().zip(&solutions) {
                iterations += solution.iterations;
                restarted += usize::from(solution.restarts > 0);
                solved += usize::from(checked(&arm.chain, target, solution));
            }
        }
        pass_times.sort_by(f64::total_cmp);
        rows.push(UrdfBenchRow::Ran {
            solver,
            micros_per_solve: pass_times[pass_times.len() / 2] * 1e6 / targets as f64,
            solved,
            mean_iterations: iterations as f64 / targets as f64,
            restarted,
            passes: pass_times.len(),
        });
    }
    Ok(UrdfBenchReport {
        urdf: arm.origin.clone(),
        robot: arm.robot.clone(),
        joints: arm.movable_joint_names().len(),
        targets,
        seed,
        rows,
    })
}

/// The benchmark beside the ikpy URDF peer's figures from the same run.
#[derive(Clone, Debug, PartialEq)]
pub struct UrdfBenchComparison {
    pub report: UrdfBenchReport,
    /// The peer's microseconds per solve and what it printed, when it ran.
    pub peer: Option<(f64, String)>,
}

impl fmt::Display for UrdfBenchComparison {
    /// The report, then, with a peer, its line and one `<solver>: <r>x faster than ikpy` line per
    /// solver that ran.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.report)?;
        if let Some((peer, line)) = &self.peer {
            writeln!(f, "peer: {}", line.trim())?;
            for row in &self.report.rows {
                if let UrdfBenchRow::Ran {
                    solver,
                    micros_per_solve,
                    ..
                } = row
                {
                    writeln!(f, "{solver}: {:.0}x faster than ikpy", peer / micros_per_solve)?;
                }
            }
        }
        Ok(())
    }
}

/// Peer targets: ikpy is about 1,000 times slower, so it gets fewer poses to keep the run short.
pub const PEER_TARGETS: usize = 30;

/// [`run`], then the peer (`python peer_ikpy_urdf.py URDF N 1`) on the same file when given.
pub fn run_with_peer(
    arm: &UrdfArm,
    urdf_path: &std::path::Path,
    targets: usize,
    seed: u64,
    peer: Option<&super::ik::IkPeer>,
) -> Result<UrdfBenchComparison> {
    let report = run(arm, targets, seed)?;
    let peer = peer
        .map(|p| {
            let args = [
                urdf_path.display().to_string(),
                PEER_TARGETS.min(targets).to_string(),
                seed.to_string(),
            ];
            let stdout = super::peer::run_script(&p.python, &p.script, &args)?;
            let micros = super::peer::number_before(&stdout, "us/solve").ok_or_else(|| {
                Error::env(format!(
                    "the peer {} printed no 'N us/solve' figure: {}",
                    p.script.display(),
                    stdout.trim()
                ))
            })?;
            Ok::<_, Error>((micros, stdout.lines().last().unwrap_or("").to_string()))
        })
        .transpose()?;
    Ok(UrdfBenchComparison { report, peer })
}
