//! Callgrind probe of `so3anim bench ik --urdf`:
//!
//! ```text
//! valgrind --tool=callgrind --toggle-collect='*solve_all*' \
//!     target/release/examples/ik_urdf_probe URDF [newton|dls|transpose] [TARGET_SEED] [RESTART_SEED]
//! ```
//!
//! solves the bench's 200 target poses of the arm once with the bench's options (its tolerances,
//! restarts, initial damping and progress window; targets from seed 1 and restarts from seed 2
//! unless given), untraced as the bench times them, and prints the solved, iteration and restart
//! counts. Instructions per solve = callgrind's total / 200. Other seed pairs tell a change that
//! helps the arm from one that helps the bench's draw (README, Speed). The example runs with the
//! system allocator, not the binary's mimalloc.
use std::path::Path;

use so3anim::bench::ik_urdf::{RESTART_SEED_OFFSET, bench_options, random_target_poses};
use so3anim::chain::urdf::{UrdfArm, read_urdf_file};
use so3anim::chain::{Solution, SolverKind, SolverOptions, Target, solve};

/// Every solve, the part callgrind collects.
#[inline(never)]
fn solve_all(arm: &UrdfArm, targets: &[Target], kind: SolverKind, options: &SolverOptions) -> Vec<Solution> {
    targets
        .iter()
        .map(|t| solve(&arm.chain, t, kind, options).expect("the bench's targets fit the arm"))
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let Some(urdf) = args.get(1) else {
        eprintln!("usage: ik_urdf_probe URDF [newton|dls|transpose] [TARGET_SEED] [RESTART_SEED]");
        std::process::exit(2);
    };
    let kind = match args.get(2).map(String::as_str) {
        Some("newton") => SolverKind::Newton,
        Some("transpose") => SolverKind::Transpose,
        _ => SolverKind::Dls,
    };
    let seed: u64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(1);
    let restart_seed = args
        .get(4)
        .and_then(|s| s.parse().ok())
        .unwrap_or(seed + RESTART_SEED_OFFSET);
    let arm = read_urdf_file(Path::new(urdf), None, None).unwrap_or_else(|e| {
        eprintln!("ik_urdf_probe: {e}");
        std::process::exit(2);
    });
    let targets = random_target_poses(&arm, 200, seed);
    let options = SolverOptions {
        restart_seed,
        ..bench_options(&arm, seed)
    };
    let solutions = solve_all(&arm, &targets, kind, &options);
    let converged = solutions.iter().filter(|s| s.converged()).count();
    let iterations: usize = solutions.iter().map(|s| s.iterations).sum();
    let restarts: usize = solutions.iter().map(|s| s.restarts).sum();
    println!(
        "{} {kind} (targets seed {seed}, restarts seed {restart_seed}): {converged}/200 converged, \
         {iterations} iterations, {restarts} restarts",
        arm.robot
    );
}
