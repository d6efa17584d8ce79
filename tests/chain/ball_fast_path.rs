//! The fast path of `solve` for the lecture's ball-joint chains (no trace, the on-manifold
//! Jacobian) runs the general algorithm: against the general code (`record_trace` on), every
//! newton, dls and transpose solve gives the same outcome, iterations, restarts, final
//! configuration (to 1e-12) and residuals, on `bench ik`'s targets and on the edge cases: the
//! singular rest pose with the target on its axis (kicks), targets out of reach (outside the
//! shell and in its inner hole), pose targets and masks, restarts with a progress window, mounted
//! joints with bones off the x axis and a moved base.

use nalgebra::{Rotation3, Vector3};
use so3anim::bench::ik::{BONES, random_reachable_targets};
use so3anim::chain::{
    Chain, ComponentMask, JointKind, Segment, Solution, SolverKind, SolverOptions, Target, solve,
};
use so3anim::so3::maps::{exp, log};

const KINDS: [SolverKind; 3] = [SolverKind::Newton, SolverKind::Dls, SolverKind::Transpose];

/// (general, fast): the same solve with the trace recorded (the general code) and without it.
fn both(chain: &Chain, target: &Target, kind: SolverKind, options: &SolverOptions) -> (Solution, Solution) {
    let traced = SolverOptions {
        record_trace: true,
        ..options.clone()
    };
    let bare = SolverOptions {
        record_trace: false,
        ..options.clone()
    };
    (
        solve(chain, target, kind, &traced).unwrap(),
        solve(chain, target, kind, &bare).unwrap(),
    )
}

/// The largest difference between two solutions' rotations, as rotations: |log(R_a^T R_b)|.
fn rotation_difference(a: &Solution, b: &Solution) -> f64 {
    a.configuration
        .joint_rotations
        .iter()
        .zip(&b.configuration.joint_rotations)
        .map(|(wa, wb)| log(&(exp(wa).transpose() * exp(wb))).norm())
        .fold(0.0, f64::max)
}

/// Asserts that the fast solution is the general one: outcome (with its distance), iterations,
/// restarts, configuration and residuals; and that what it reports is what its configuration
/// does.
fn assert_same(case: &str, chain: &Chain, target: &Target, general: &Solution, fast: &Solution) {
    assert_eq!(
        general.outcome.name(),
        fast.outcome.name(),
        "{case}: {general} / {fast}"
    );
    assert_eq!(general.iterations, fast.iterations, "{case}: {general} / {fast}");
    assert_eq!(general.restarts, fast.restarts, "{case}");
    let d = rotation_difference(general, fast);
    assert!(d <= 1e-12, "{case}: configurations differ by {d:e}");
    let omega_d = general
        .configuration
        .joint_rotations
        .iter()
        .zip(&fast.configuration.joint_rotations)
        .map(|(a, b)| (a - b).amax())
        .fold(0.0, f64::max);
    assert!(
        omega_d <= 1e-12,
        "{case}: angle-axis vectors differ by {omega_d:e}"
    );
    assert!(
        (general.position_residual - fast.position_residual).abs() <= 1e-12,
        "{case}"
    );
    match (
        general.outcome.closest_distance(),
        fast.outcome.closest_distance(),
    ) {
        (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-12, "{case}: {a} vs {b}"),
        (a, b) => assert_eq!(a, b, "{case}"),
    }
    match (general.rotation_residual, fast.rotation_residual) {
        (Some(a), Some(b)) => assert!((a - b).abs() <= 1e-12, "{case}: {a} vs {b}"),
        (a, b) => assert_eq!(a, b, "{case}"),
    }
    // The pose is the general one's, and forward kinematics of the configuration.
    let pose = chain.forward_kinematics(&fast.configuration).unwrap();
    for (p, reported) in [(&general.pose, &fast.pose), (&pose, &fast.pose)] {
        let apart = p
            .joint_positions
            .iter()
            .zip(&reported.joint_positions)
            .map(|(a, b)| (a - b).amax())
            .chain(
                p.joint_frames
                    .iter()
                    .zip(&reported.joint_frames)
                    .map(|(a, b)| (a.matrix() - b.matrix()).amax()),
            )
            .fold(0.0, f64::max);
        assert!(apart <= 1e-12, "{case}: poses differ by {apart:e}");
        assert_eq!(p.joint_positions.len(), reported.joint_positions.len(), "{case}");
        assert_eq!(p.link_origins.len(), reported.link_origins.len(), "{case}");
    }
    let error = target
        .mask
        .position_norm(&(pose.end_effector() - target.position));
    assert!(
        (error - fast.position_residual).abs() <= 1e-12,
        "{case}: {error} vs {fast}"
    );
    // The trace without recording: the start and the end, the end as the general one's.
    let ends: Vec<usize> = fast.trace.iter().map(|t| t.index).collect();
    assert_eq!(ends, [0, fast.iterations][..ends.len()], "{case}");
    let (g, f) = (general.trace.last().unwrap(), fast.trace.last().unwrap());
    assert_eq!(
        (g.kicked, g.restarted, g.damping),
        (f.kicked, f.restarted, f.damping),
        "{case}"
    );
    assert!(
        (g.step_length - f.step_length).abs() <= 1e-12,
        "{case}: {} vs {}",
        g.step_length,
        f.step_length
    );
    assert_eq!(
        general.trace[0].configuration, fast.trace[0].configuration,
        "{case}"
    );
}

fn bench_options() -> SolverOptions {
    SolverOptions {
        tolerance: so3anim::bench::ik::TOLERANCE,
        max_iterations: so3anim::bench::ik::MAX_ITERATIONS,
        ..SolverOptions::default()
    }
}

#[test]
fn the_fast_path_takes_the_general_steps_on_the_bench_targets() {
    let chain = Chain::new(&BONES).unwrap();
    for kind in KINDS {
        // The transpose solver needs ~60 iterations; a cap keeps its rounding from parting paths.
        let options = SolverOptions {
            max_iterations: if kind == SolverKind::Transpose { 40 } else { 500 },
            ..bench_options()
        };
        for (t, q) in random_reachable_targets(200, 1).iter().enumerate() {
            let target = Target::position(*q);
            let (general, fast) = both(&chain, &target, kind, &options);
            assert_same(&format!("{kind} target {t}"), &chain, &target, &general, &fast);
        }
    }
}

#[test]
fn the_fast_path_kicks_off_the_singular_rest_pose_and_reports_unreachable_targets() {
    let chain = Chain::new(&BONES).unwrap();
    let targets = [
        // On the straight chain's axis: the rest pose is a stationary point, the kicks lift it.
        Vector3::new(1.5, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
        Vector3::new(2.4, 0.0, 0.0),
        // Out of reach (beyond 2.4 m, inside the 0.0 m hole of 1.0, 0.8, 0.6: none) and far away.
        Vector3::new(2.0, 2.0, 1.0),
        Vector3::new(0.0, -30.0, 4.0),
    ];
    for kind in KINDS {
        for q in targets {
            let target = Target::position(q);
            let (general, fast) = both(&chain, &target, kind, &bench_options());
            assert_same(&format!("{kind} {q:?}"), &chain, &target, &general, &fast);
        }
    }
    // The inner hole of bones 2.0, 0.5, 0.5 (r_min = 1): a target at 0.5 m is unreachable.
    let long = Chain::new(&[2.0, 0.5, 0.5]).unwrap();
    let target = Target::position(Vector3::new(0.3, 0.4, 0.0));
    for kind in KINDS {
        let (general, fast) = both(&long, &target, kind, &bench_options());
        assert_eq!(fast.outcome.name(), "unreachable", "{kind}: {fast}");
        assert_same(&format!("{kind} hole"), &long, &target, &general, &fast);
    }
}

#[test]
fn the_fast_path_follows_pose_targets_masks_restarts_mounts_and_a_moved_base() {
    // Mounted ball joints with bones off the x axis, the base away from the origin.
    let segments = vec![
        Segment {
            kind: JointKind::Ball,
            limits: None,
            mount: Rotation3::from_euler_angles(0.3, -0.2, 0.1),
            bone: Vector3::new(0.2, 0.7, 0.1),
        },
        Segment {
            kind: JointKind::Ball,
            limits: None,
            mount: Rotation3::identity(),
            bone: Vector3::new(0.0, 0.0, 0.6),
        },
        Segment {
            kind: JointKind::Ball,
            limits: None,
            mount: Rotation3::from_euler_angles(-0.5, 0.0, 0.9),
            bone: Vector3::new(0.4, 0.0, 0.0),
        },
    ];
    let mounted = Chain::serial(Vector3::new(0.1, -0.2, 0.3), segments).unwrap();
    let lecture = Chain::new(&[1.0, 0.8, 0.6, 0.4]).unwrap();
    // Six bones: the fast path's larger points.
    let long = Chain::new(&[0.5, 0.4, 0.4, 0.3, 0.3, 0.2]).unwrap();
    let no_roll = ComponentMask([true, true, true, true, true, false]);
    let xy = ComponentMask([true, true, false, false, false, false]);
    let options = [
        SolverOptions {
            max_iterations: 300,
            ..SolverOptions::default()
        },
        SolverOptions {
            max_iterations: 300,
            restarts: 3,
            progress_window: 4,
            orientation_weight: 0.5,
            start: None,
            ..SolverOptions::default()
        },
    ];
    let mut converged = 0;
    let mut cases = 0;
    for chain in [&mounted, &lecture, &long] {
        for (o, opts) in options.iter().enumerate() {
            for s in 0..6 {
                let goal = Rotation3::from_euler_angles(0.4 * s as f64, -0.3, 1.1 - 0.2 * s as f64);
                let q = Vector3::new(0.3 + 0.1 * s as f64, 0.5, -0.2 * s as f64);
                let targets = [
                    Target::pose(q, goal),
                    Target::pose(q, goal).with_mask(no_roll).unwrap(),
                    Target::position(q).with_mask(xy).unwrap(),
                    Target::position(q * 3.0),
                ];
                for (t, target) in targets.iter().enumerate() {
                    for kind in KINDS {
                        let opts = SolverOptions {
                            max_iterations: if kind == SolverKind::Transpose { 30 } else { 300 },
                            ..opts.clone()
                        };
                        let (general, fast) = both(chain, target, kind, &opts);
                        let case = format!("{} options {o} s {s} target {t} {kind}", chain.bone_count());
                        assert_same(&case, chain, target, &general, &fast);
                        cases += 1;
                        converged += usize::from(fast.converged());
                    }
                }
            }
        }
    }
    // Not only failures: most of these solves converge (the far targets cannot).
    assert!(converged * 2 > cases, "{converged}/{cases} converged");
}
