//! `so3anim bench ik`: every IK solver on the fixed problem of the ikpy peer
//! (`shared/peers/peer_ikpy.py`): bones 1.0, 0.8, 0.6 with ball joints, base fixed at the origin,
//! position targets uniform in the shell 0.3 < |q| < 2.2 (rejection from the cube [-2.2, 2.2]^3),
//! each solved from the rest pose.
//!
//! The headline time is that of [`solve`] with the trace off ([`SolverOptions::record_trace`]
//! false), which is what a library caller gets and what the peer computes (the answer alone): for
//! this chain of ball joints newton, dls and transpose then take `solve`'s fast path for ball-joint
//! chains (chain/solvers/ball.rs, the same algorithm step for step), as `bench ik --urdf` times the
//! serial-arm fast path. The time with every iteration recorded, as the `ik` animation runs the
//! solvers, is printed beside it.
//!
//! A target counts as solved when the solver reports convergence and forward kinematics of the
//! returned configuration puts the end effector within [`TOLERANCE`] of it (the peer counts
//! errors below 1e-3). The time per solve is the median over repeated passes over all targets
//! (passes continue until [`MIN_BENCH_SECONDS`] have elapsed, at least 3 and at most 100).

use std::fmt;
use std::time::{Duration, Instant};

use nalgebra::Vector3;
use rand::{Rng, SeedableRng, rngs::StdRng};

use crate::chain::{Chain, SolverKind, SolverOptions, Target, solve};
use crate::error::{Error, Result};

/// The bone lengths of the benchmark chain (the peer's).
pub const BONES: [f64; 3] = [1.0, 0.8, 0.6];

/// The position tolerance every solve must meet (metres).
pub const TOLERANCE: f64 = 1e-9;

/// The iteration cap of every solve.
pub const MAX_ITERATIONS: usize = 500;

/// Each solver is timed over passes until this much time has gone by.
pub const MIN_BENCH_SECONDS: f64 = 0.3;

/// One solver's figures.
#[derive(Clone, Debug, PartialEq)]
pub struct IkBenchRow {
    /// The solver.
    pub solver: SolverKind,
    /// Median over passes of the mean wall time per solve (microseconds) without the trace (only
    /// the first and last iteration kept): the answer alone, as a library caller of [`solve`]
    /// gets it and the ikpy peer computes it.
    pub micros_per_solve: f64,
    /// The same with every iteration recorded in the trace, as the `ik` animation records it.
    pub micros_with_trace: f64,
    /// How many targets were solved (converged and checked by forward kinematics).
    pub solved: usize,
    /// The mean number of iterations per solve (the same with and without the trace).
    pub mean_iterations: f64,
    /// How many passes over all targets were timed.
    pub passes: usize,
}

/// The benchmark result: the problem and one row per solver.
#[derive(Clone, Debug, PartialEq)]
pub struct IkBenchReport {
    /// The number of targets.
    pub targets: usize,
    /// The seed they were drawn from.
    pub seed: u64,
    /// One row per solver, in [`SolverKind::ALL`] order.
    pub rows: Vec<IkBenchRow>,
}

impl IkBenchReport {
    /// The row of `solver`.
    pub fn row(&self, solver: SolverKind) -> Option<&IkBenchRow> {
        self.rows.iter().find(|r| r.solver == solver)
    }
}

impl fmt::Display for IkBenchReport {
    /// One line per solver, `<solver>: <X> us/solve, <k>/<n> solved`, after a line naming the problem.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "ik: bones 1.0,0.8,0.6 (ball joints), {} targets in 0.3 < r < 2.2 (seed {}), from the rest pose, tolerance \
             {TOLERANCE:e} m, cap {MAX_ITERATIONS}; timed without a trace (record_trace off: what solve returns to a \
             library caller, newton, dls and transpose on its fast path for ball-joint chains), with the trace beside it",
            self.targets, self.seed
        )?;
        for row in &self.rows {
            writeln!(
                f,
                "{}: {:.2} us/solve, {}/{} solved ({:.1} iterations on average, median of {} passes; {:.2} us recording \
                 every iteration, as the ik animation does)",
                row.solver,
                row.micros_per_solve,
                row.solved,
                self.targets,
                row.mean_iterations,
                row.passes,
                row.micros_with_trace
            )?;
        }
        Ok(())
    }
}

/// `n` targets uniform in the shell 0.3 < |q| < 2.2, by rejection from the cube [-2.2, 2.2]^3 with a
/// [`StdRng`] seeded by `seed` (the peer's distribution; numpy's generator differs, so the points do).
pub fn random_reachable_targets(n: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut targets = Vec::with_capacity(n);
    while targets.len() < n {
        let q = Vector3::new(
            rng.random_range(-2.2..2.2),
            rng.random_range(-2.2..2.2),
            rng.random_range(-2.2..2.2),
        );
        let r = q.norm();
        if 0.3 < r && r < 2.2 {
            targets.push(q);
        }
    }
    targets
}

/// Runs every solver on `targets` random targets drawn from `seed`, without the trace (the
/// headline) and with it.
pub fn run(targets: usize, seed: u64) -> Result<IkBenchReport> {
    if targets == 0 {
        return Err(Error::input("bench ik needs at least 1 target"));
    }
    let chain = Chain::new(&BONES)?;
    let points = random_reachable_targets(targets, seed);
    let options = SolverOptions {
        tolerance: TOLERANCE,
        max_iterations: MAX_ITERATIONS,
        ..SolverOptions::default()
    };
    let untraced = SolverOptions {
        record_trace: false,
        ..options.clone()
    };
    let mut rows = Vec::new();
    for solver in SolverKind::ALL {
        let bare = time_passes(&chain, &points, solver, &untraced)?;
        let traced = time_passes(&chain, &points, solver, &options)?;
        rows.push(IkBenchRow {
            solver,
            micros_per_solve: bare.micros_per_solve,
            micros_with_trace: traced.micros_per_solve,
            solved: traced.solved.min(bare.solved),
            mean_iterations: bare.mean_iterations,
            passes: bare.passes,
        });
    }
    Ok(IkBenchReport { targets, seed, rows })
}

/// What [`time_passes`] measured of one solver.
struct Passes {
    micros_per_solve: f64,
    solved: usize,
    mean_iterations: f64,
    passes: usize,
}

/// Solves every target with `solver` in repeated passes ([`MIN_BENCH_SECONDS`], 3 to 100 passes):
/// the median pass time per solve and the last pass's counts.
fn time_passes(
    chain: &Chain,
    points: &[Vector3<f64>],
    solver: SolverKind,
    options: &SolverOptions,
) -> Result<Passes> {
    let mut pass_times = Vec::new();
    let mut solved = 0;
    let mut iterations = 0;
    let started = Instant::now();
    while pass_times.len() < 3
        || (started.elapsed() < Duration::from_secs_f64(MIN_BENCH_SECONDS) && pass_times.len() < 100)
    {
        solved = 0;
        iterations = 0;
        let pass = Instant::now();
        for q in points {
            let solution = solve(chain, &Target::position(*q), solver, options)?;
            iterations += solution.iterations;
            let tip = solution.pose.end_effector();
            if solution.converged() && (tip - q).norm() <= TOLERANCE {
                solved += 1;
            }
        }
        pass_times.push(pass.elapsed().as_secs_f64());
    }
    pass_times.sort_by(f64::total_cmp);
    let median = pass_times[pass_times.len() / 2];
    Ok(Passes {
        micros_per_solve: median * 1e6 / points.len() as f64,
        solved,
        mean_iterations: iterations as f64 / points.len() as f64,
        passes: pass_times.len(),
    })
}

/// The ikpy peer (`peer_ikpy.py N`): its Python interpreter and script.
#[derive(Clone, Debug)]
pub struct IkPeer {
    pub python: std::path::PathBuf,
    pub script: std::path::PathBuf,
}

/// The benchmark beside the ikpy peer's figure from the same run.
#[derive(Clone, Debug, PartialEq)]
pub struct IkBenchComparison {
    pub report: IkBenchReport,
    /// The peer's microseconds per solve on its own draw of the same problem, when it ran.
    pub peer_micros_per_solve: Option<f64>,
}

impl fmt::Display for IkBenchComparison {
    /// The report, then, with a peer, its time and one `<solver>: <r>x faster than ikpy` line per
    /// solver (r = peer us/solve / ours).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.report)?;
        if let Some(peer) = self.peer_micros_per_solve {
            writeln!(
                f,
                "peer (ikpy, {} targets): {peer:.0} us/solve",
                self.report.targets
            )?;
            for row in &self.report.rows {
                writeln!(
                    f,
                    "{}: {:.0}x faster than ikpy",
                    row.solver,
                    peer / row.micros_per_solve
                )?;
            }
        }
        Ok(())
    }
}

/// [`run`], then the peer on as many targets (`python peer_ikpy.py N`) when given.
pub fn run_with_peer(targets: usize, seed: u64, peer: Option<&IkPeer>) -> Result<IkBenchComparison> {
    let report = run(targets, seed)?;
    let peer_micros_per_solve = peer
        .map(|p| super::peer::measure(&p.python, &p.script, &[targets.to_string()], "us/solve"))
        .transpose()?;
    Ok(IkBenchComparison {
        report,
        peer_micros_per_solve,
    })
}
