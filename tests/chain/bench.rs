//! `bench ik`: the report's shape and that Newton and DLS solve every target. Timing itself:
//! `cargo test --release --test chain -- --ignored --nocapture print_the_benchmark` next to
//! `python shared/peers/peer_ikpy.py 200`.

use so3anim::bench::ik::{self, random_reachable_targets};
use so3anim::chain::SolverKind;

#[test]
fn targets_lie_in_the_shell_and_repeat_with_the_seed() {
    let a = random_reachable_targets(100, 1);
    assert_eq!(a.len(), 100);
    assert!(a.iter().all(|q| q.norm() > 0.3 && q.norm() < 2.2));
    assert_eq!(a, random_reachable_targets(100, 1));
    assert_ne!(a, random_reachable_targets(100, 2));
}

#[test]
fn newton_and_dls_solve_every_target_and_the_report_has_a_line_per_solver() {
    let report = ik::run(20, 1).unwrap();
    for kind in [SolverKind::Newton, SolverKind::Dls] {
        assert_eq!(report.row(kind).unwrap().solved, 20, "{report}");
    }
    let text = report.to_string();
    for kind in SolverKind::ALL {
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{kind}: ")))
            .unwrap();
        assert!(
            line.contains(" us/solve, ") && line.contains("/20 solved"),
            "{line}"
        );
    }
    assert!(
        report
            .rows
            .iter()
            .all(|r| r.micros_per_solve.is_finite() && r.micros_per_solve > 0.0 && r.micros_with_trace > 0.0)
    );
    assert!(ik::run(0, 1).is_err());
}

#[test]
#[ignore]
fn print_the_benchmark() {
    let n = std::env::var("IK_BENCH_TARGETS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    println!("{}", ik::run(n, 1).unwrap());
}
