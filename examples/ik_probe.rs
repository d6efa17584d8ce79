//! Callgrind probe: `valgrind --tool=callgrind target/release/examples/ik_probe newton|dls|transpose PASSES`
//! solves the 200 targets of `so3anim bench ik` PASSES times, untraced (the bench's headline);
//! `ik_probe dump` prints every solve's outcome, iterations and final configuration to the bit
//! (newton, dls, transpose; untraced and traced), to compare two builds.
use so3anim::bench::ik::{BONES, MAX_ITERATIONS, TOLERANCE, random_reachable_targets};
use so3anim::chain::{Chain, SolverKind, SolverOptions, Target, solve};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.get(1).map(String::as_str) == Some("dump") {
        dump();
        return;
    }
    let kind = match args.get(1).map(String::as_str) {
        Some("dls") => SolverKind::Dls,
        Some("transpose") => SolverKind::Transpose,
        _ => SolverKind::Newton,
    };
    let passes: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(3);
    let chain = Chain::new(&BONES).unwrap();
    let targets = random_reachable_targets(200, 1);
    let options = SolverOptions {
        tolerance: TOLERANCE,
        max_iterations: MAX_ITERATIONS,
        record_trace: false,
        ..SolverOptions::default()
    };
    let (mut solved, mut iterations) = (0, 0);
    for _ in 0..passes {
        for q in &targets {
            let s = solve(&chain, &Target::position(*q), kind, &options).unwrap();
            solved += s.converged() as usize;
            iterations += s.iterations;
        }
    }
    println!("{kind}: {solved} solved, {iterations} iterations");
}

fn dump() {
    let chain = Chain::new(&BONES).unwrap();
    for trace in [false, true] {
        let options = SolverOptions {
            tolerance: TOLERANCE,
            max_iterations: MAX_ITERATIONS,
            record_trace: trace,
            ..SolverOptions::default()
        };
        for kind in [SolverKind::Newton, SolverKind::Dls, SolverKind::Transpose] {
            for (i, q) in random_reachable_targets(200, 1).iter().enumerate() {
                let s = solve(&chain, &Target::position(*q), kind, &options).unwrap();
                let bits: Vec<String> = s
                    .configuration
                    .joint_rotations
                    .iter()
                    .flat_map(|w| w.iter().map(|v| format!("{:016x}", v.to_bits())))
                    .collect();
                let tip = s.pose.end_effector();
                println!(
                    "{trace} {kind} {i} {} {} {} {:016x} {:016x} {}",
                    s.outcome.name(),
                    s.iterations,
                    s.restarts,
                    s.position_residual.to_bits(),
                    tip.x.to_bits() ^ tip.y.to_bits() ^ tip.z.to_bits(),
                    bits.join(" ")
                );
            }
        }
    }
}
