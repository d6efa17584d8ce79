//! The fast path of `solve` for serial arms (hinge, prismatic and fixed joints, no trace) runs the
//! general algorithm: on real arms and the hand-written slider arm, with full poses, masks and
//! position targets, every solver gives the same outcome, restarts and (almost always) the same
//! iteration count as the general code (`record_trace` on), and the same joint values where both
//! take the same steps.

use std::path::Path;

use so3anim::bench::ik_urdf;
use so3anim::chain::urdf::{UrdfArm, read_urdf_file};
use so3anim::chain::{ComponentMask, Solution, SolverKind, SolverOptions, Target, solve};
use so3anim::so3::maps::log;

fn arm(name: &str) -> UrdfArm {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/robots")
        .join(name);
    read_urdf_file(&path, None, None).unwrap()
}

fn options(arm: &UrdfArm, record_trace: bool, max_iterations: usize) -> SolverOptions {
    SolverOptions {
        max_iterations,
        start: Some(arm.start.clone()),
        restarts: 20,
        progress_window: 4,
        record_trace,
        ..SolverOptions::default()
    }
}

/// (general, fast) for every target.
fn both(
    arm: &UrdfArm,
    targets: &[Target],
    kind: SolverKind,
    max_iterations: usize,
) -> Vec<(Solution, Solution)> {
    targets
        .iter()
        .map(|t| {
            let general = solve(&arm.chain, t, kind, &options(arm, true, max_iterations)).unwrap();
            let fast = solve(&arm.chain, t, kind, &options(arm, false, max_iterations)).unwrap();
            (general, fast)
        })
        .collect()
}

/// The largest difference between the joint values of two solutions.
fn joint_difference(arm: &UrdfArm, a: &Solution, b: &Solution) -> f64 {
    let a = arm.chain.joint_values(&a.configuration);
    let b = arm.chain.joint_values(&b.configuration);
    a.iter().zip(&b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn the_fast_path_takes_the_general_paths_steps_on_urdf_arms() {
    const N: usize = 30;
    for name in ["lbr_iiwa_14_r820.urdf", "puma560_robot.urdf", "slider_arm.urdf"] {
        let arm = arm(name);
        let poses = ik_urdf::random_target_poses(&arm, N, 3);
        let no_roll = ComponentMask([true, true, true, true, true, false]);
        let masked: Vec<Target> = poses
            .iter()
            .map(|t| t.clone().with_mask(no_roll).unwrap())
            .collect();
        let points: Vec<Target> = poses.iter().map(|t| Target::position(t.position)).collect();
        for (what, targets) in [("pose", &poses), ("masked", &masked), ("position", &points)] {
            for kind in [SolverKind::Newton, SolverKind::Dls, SolverKind::Transpose] {
                // The transpose solver rarely converges to 1e-9; a short cap keeps the test quick,
                // and its runs end at the cap where rounding has long since parted the two paths.
                let cap = if kind == SolverKind::Transpose { 60 } else { 1000 };
                let pairs = both(&arm, targets, kind, cap);
                let case = format!("{name} {what} {kind}");
                let mut same_steps = 0;
                for ((general, fast), target) in pairs.iter().zip(targets.iter()) {
                    assert_eq!(
                        general.outcome.name(),
                        fast.outcome.name(),
                        "{case}: {general} / {fast}"
                    );
                    // What the fast path reports is what its joint values do.
                    assert!(
                        arm.chain.limit_violations(&fast.configuration).is_empty(),
                        "{case}"
                    );
                    let pose = arm.chain.forward_kinematics(&fast.configuration).unwrap();
                    assert_eq!(pose, fast.pose, "{case}");
                    let error = (pose.end_effector() - target.position).norm();
                    assert!(
                        (error - fast.position_residual).abs() <= 1e-12,
                        "{case}: {error} {fast}"
                    );
                    let turn = target.orientation.map(|r| {
                        target
                            .mask
                            .rotation_norm(&log(&(r.transpose() * pose.end_orientation())))
                    });
                    let close = match (turn, fast.rotation_residual) {
                        (Some(a), Some(b)) => (a - b).abs() <= 1e-12,
                        (a, b) => a == b,
                    };
                    assert!(close, "{case}: {turn:?} {fast}");
                    let ends: Vec<usize> = fast.trace.iter().map(|t| t.index).collect();
                    assert_eq!(ends, [0, fast.iterations][..ends.len()], "{case}");
                    if general.iterations == fast.iterations && general.restarts == fast.restarts {
                        same_steps += 1;
                        if fast.converged() {
                            let d = joint_difference(&arm, general, fast);
                            assert!(d <= 1e-7, "{case}: joint values differ by {d:e}");
                        }
                    }
                }
                // Rounding may part the paths at a near tie (seen: 1 of 60 per case at most).
                assert!(
                    same_steps >= N - 2,
                    "{case}: {same_steps}/{N} took the same steps"
                );
            }
        }
    }
}

/// The bench's problem on the Puma 560 (its first 40 targets, its options: 40 restarts, progress
/// window 2, DLS from lambda 0.3): many solves stall against the wrist and elbow stops and
/// restart, their held joints drawn from the far halves of their limits, and the fast path
/// takes the general code's steps: the same outcome, iterations and restarts, and the same joint
/// values to 1e-12.
#[test]
fn restarts_from_stalls_at_the_stops_are_the_general_codes_on_the_fast_path() {
    let arm = arm("puma560_robot.urdf");
    let targets = ik_urdf::random_target_poses(&arm, 40, 1);
    let options = |record_trace| SolverOptions {
        tolerance: ik_urdf::TOLERANCE,
        rotation_tolerance: ik_urdf::TOLERANCE,
        max_iterations: ik_urdf::MAX_ITERATIONS,
        start: Some(arm.start.clone()),
        restarts: ik_urdf::RESTARTS,
        restart_seed: 1 + ik_urdf::RESTART_SEED_OFFSET,
        initial_damping: ik_urdf::INITIAL_DAMPING,
        progress_window: ik_urdf::PROGRESS_WINDOW,
        record_trace,
        ..SolverOptions::default()
    };
    let mut restarts = 0;
    for (i, target) in targets.iter().enumerate() {
        let general = solve(&arm.chain, target, SolverKind::Dls, &options(true)).unwrap();
        let fast = solve(&arm.chain, target, SolverKind::Dls, &options(false)).unwrap();
        assert_eq!(
            (general.outcome.name(), general.iterations, general.restarts),
            (fast.outcome.name(), fast.iterations, fast.restarts),
            "target {i}"
        );
        let d = joint_difference(&arm, &general, &fast);
        assert!(d <= 1e-12, "target {i}: joint values differ by {d:e}");
        assert!(fast.converged(), "target {i}: {fast}");
        restarts += fast.restarts;
    }
    assert!(restarts >= 20, "{restarts} restarts");
}
