//! IK behaviour: round trips on random reachable targets, the unreachable, singular and bad-input
//! cases, the iteration cap, orientation targets, and the shape of the trace.

use nalgebra::{Rotation3, Vector3};
use rand::{Rng, SeedableRng, rngs::StdRng};
use so3anim::Error;
use so3anim::chain::{
    Chain, Configuration, JacobianKind, JointKind, Outcome, SolverKind, SolverOptions, Target, TransposeStep,
    solve,
};

fn arm() -> Chain {
    Chain::new(&[1.0, 0.8, 0.6]).unwrap()
}

/// Uniform in the ball shell 0.3 < r < 2.2 (the bench's targets), by rejection from the cube.
fn reachable_targets(n: usize, seed: u64) -> Vec<Vector3<f64>> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut out = Vec::new();
    while out.len() < n {
        let p = Vector3::new(
            rng.random_range(-2.2..2.2),
            rng.random_range(-2.2..2.2),
            rng.random_range(-2.2..2.2),
        );
        if p.norm() > 0.3 && p.norm() < 2.2 {
            out.push(p);
        }
    }
    out
}

fn assert_finite(solution: &so3anim::chain::Solution) {
    for it in &solution.trace {
        assert!(it.position_residual.is_finite() && it.step_length.is_finite());
        assert!(
            it.pose
                .joint_positions
                .iter()
                .all(|p| p.iter().all(|c| c.is_finite()))
        );
        assert!(
            it.configuration
                .joint_rotations
                .iter()
                .all(|w| w.iter().all(|c| c.is_finite()))
        );
        assert!(it.smallest_singular_value.is_none_or(f64::is_finite));
    }
}

#[test]
fn newton_and_dls_converge_to_1e_9_on_random_reachable_targets() {
    let chain = arm();
    let options = SolverOptions::default();
    for kind in [SolverKind::Newton, SolverKind::Dls] {
        for (i, q) in reachable_targets(200, 11).into_iter().enumerate() {
            let solution = solve(&chain, &Target::position(q), kind, &options).unwrap();
            assert_eq!(
                solution.outcome,
                Outcome::Converged,
                "{kind} target {i} {q}: {solution}"
            );
            // Check the claim independently of the solver's own residual.
            let tip = chain
                .forward_kinematics(&solution.configuration)
                .unwrap()
                .end_effector();
            assert!((tip - q).norm() <= 1e-9, "{kind}: {}", (tip - q).norm());
            assert_finite(&solution);
        }
    }
}

#[test]
fn every_jacobian_kind_drives_newton_to_the_target() {
    let chain = arm();
    for jacobian in [
        JacobianKind::Exact,
        JacobianKind::Lecture,
        JacobianKind::CentralDifference,
        JacobianKind::Manifold,
    ] {
        let options = SolverOptions {
            jacobian,
            ..SolverOptions::default()
        };
        for q in reachable_targets(30, 12) {
            let solution = solve(&chain, &Target::position(q), SolverKind::Newton, &options).unwrap();
            assert!(solution.converged(), "{jacobian:?} {q}: {solution}");
        }
    }
}

#[test]
fn ccd_fabrik_and_transpose_converge_given_enough_iterations() {
    let chain = arm();
    for (kind, cap, tol) in [
        (SolverKind::Ccd, 2000, 1e-6),
        (SolverKind::Fabrik, 2000, 1e-6),
        (SolverKind::Transpose, 5000, 1e-6),
    ] {
        let options = SolverOptions {
            max_iterations: cap,
            tolerance: tol,
            ..SolverOptions::default()
        };
        let mut converged = 0;
        let targets = reachable_targets(50, 13);
        for q in &targets {
            let solution = solve(&chain, &Target::position(*q), kind, &options).unwrap();
            assert_finite(&solution);
            if solution.converged() {
                converged += 1;
                let tip = chain
                    .forward_kinematics(&solution.configuration)
                    .unwrap()
                    .end_effector();
                assert!((tip - q).norm() <= tol);
            }
        }
        assert_eq!(converged, targets.len(), "{kind}");
    }
}

fn solve_default(chain: &Chain, q: Vector3<f64>, kind: SolverKind) -> so3anim::chain::Solution {
    let options = SolverOptions {
        max_iterations: 5000,
        ..SolverOptions::default()
    };
    solve(chain, &Target::position(q), kind, &options).unwrap()
}

#[test]
fn unreachable_targets_end_stretched_toward_them_with_the_closest_distance() {
    let chain = arm();
    for q in [
        Vector3::new(2.0, 2.0, 1.0),
        Vector3::new(-3.0, 0.5, 0.0),
        Vector3::new(3.0, 0.0, 0.0),
    ] {
        let expected = q.norm() - 2.4;
        for kind in SolverKind::ALL {
            let solution = solve_default(&chain, q, kind);
            let Outcome::Unreachable { closest_distance } = solution.outcome else {
                panic!("{kind} {q}: {solution}");
            };
            assert!(
                (closest_distance - expected).abs() < 1e-6,
                "{kind} {q}: {closest_distance} vs {expected}"
            );
            // Every bone points at the target (unique up to rotations about the bone axes).
            let toward = q.normalize();
            let p = &solution.pose.joint_positions;
            for i in 0..3 {
                let bone = (p[i + 1] - p[i]).normalize();
                assert!(
                    (bone - toward).norm() < 2e-3,
                    "{kind} bone {i}: {bone} vs {toward}"
                );
            }
            assert_finite(&solution);
        }
    }
}

#[test]
fn a_target_inside_the_inner_hole_is_unreachable_with_the_chain_folded() {
    // Bones 1.0, 0.3, 0.2 cannot bring the tip closer than 0.5 to the base.
    let chain = Chain::new(&[1.0, 0.3, 0.2]).unwrap();
    let q = Vector3::new(0.1, 0.15, 0.0);
    for kind in [
        SolverKind::Newton,
        SolverKind::Dls,
        SolverKind::Ccd,
        SolverKind::Fabrik,
    ] {
        let solution = solve_default(&chain, q, kind);
        let Outcome::Unreachable { closest_distance } = solution.outcome else {
            panic!("{kind}: {solution}");
        };
        assert!(
            (closest_distance - (0.5 - q.norm())).abs() < 1e-6,
            "{kind}: {closest_distance}"
        );
    }
}

#[test]
fn targets_on_the_straight_rest_chain_converge_without_nan() {
    // At the rest pose J has no x row: the pseudo-inverse step toward a target on the x axis is zero.
    let chain = arm();
    let rest = chain.rest_configuration();
    let jac = chain.position_jacobian(&rest, JacobianKind::Manifold).unwrap();
    assert!(jac.row(0).norm() < 1e-15);
    for q in [
        Vector3::new(1.5, 0.0, 0.0),
        Vector3::new(0.5, 0.0, 0.0),
        Vector3::new(-1.0, 0.0, 0.0),
    ] {
        for kind in SolverKind::ALL {
            let options = SolverOptions {
                max_iterations: 5000,
                tolerance: 1e-9,
                ..SolverOptions::default()
            };
            let solution = solve(&chain, &Target::position(q), kind, &options).unwrap();
            assert!(solution.converged(), "{kind} {q}: {solution}");
            assert!(
                solution.trace.iter().any(|t| t.kicked),
                "{kind}: no kick off the singular start"
            );
            assert_finite(&solution);
        }
    }
}

#[test]
fn hitting_the_iteration_cap_is_reported() {
    let chain = arm();
    let q = Vector3::new(0.4, 1.1, -0.7);
    let options = SolverOptions {
        max_iterations: 3,
        ..SolverOptions::default()
    };
    for kind in SolverKind::ALL {
        let solution = solve(&chain, &Target::position(q), kind, &options).unwrap();
        assert_eq!(solution.outcome, Outcome::IterationCap, "{kind}");
        assert_eq!(solution.iterations, 3);
        assert!(solution.position_residual > 1e-9);
        assert!(solution.to_string().contains("iteration cap 3"), "{solution}");
    }
}

#[test]
fn the_trace_has_every_iteration_from_the_start() {
    let chain = arm();
    let q = Vector3::new(0.4, 1.1, -0.7);
    for kind in SolverKind::ALL {
        let solution = solve_default(&chain, q, kind);
        let trace = &solution.trace;
        assert_eq!(trace.len(), solution.iterations + 1, "{kind}");
        assert_eq!(trace[0].configuration, chain.rest_configuration());
        for (k, it) in trace.iter().enumerate() {
            assert_eq!(it.index, k);
            assert_eq!(it.joint_positions().len(), 4);
            assert_eq!(it.joint_rotations().len(), 3);
            let tip = it.joint_positions()[3];
            assert!(((tip - q).norm() - it.position_residual).abs() < 1e-12);
        }
        // The step lengths are the distances between successive configurations.
        for pair in trace.windows(2) {
            let d = chain
                .tangent_difference(&pair[0].configuration, &pair[1].configuration)
                .norm();
            assert!((d - pair[1].step_length).abs() < 1e-12);
        }
        assert_eq!(trace.last().unwrap().configuration, solution.configuration);
        match kind {
            SolverKind::Dls => assert!(trace[1..].iter().all(|t| t.damping.is_some())),
            SolverKind::Newton | SolverKind::Transpose => {
                assert!(
                    trace[1..]
                        .iter()
                        .all(|t| t.smallest_singular_value.is_some() && t.damping.is_none())
                )
            }
            SolverKind::Ccd | SolverKind::Fabrik => {
                assert!(trace.iter().all(|t| t.smallest_singular_value.is_none()))
            }
        }
    }
    // Without a full trace, the start and the end are still there.
    let options = SolverOptions {
        record_trace: false,
        ..SolverOptions::default()
    };
    let solution = solve(&chain, &Target::position(q), SolverKind::Newton, &options).unwrap();
    assert_eq!(solution.trace.len(), 2);
    assert_eq!(solution.trace[1].index, solution.iterations);
}

#[test]
fn stepping_the_state_by_hand_gives_the_same_solution() {
    let chain = arm();
    let target = Target::position(Vector3::new(-0.3, 0.9, 1.2));
    let options = SolverOptions::default();
    let mut state = so3anim::chain::SolverState::new(&chain, &target, SolverKind::Dls, &options).unwrap();
    let mut residuals = vec![state.trace()[0].position_residual];
    while state.step().is_none() {
        residuals.push(state.trace().last().unwrap().position_residual);
    }
    assert_eq!(state.outcome(), Some(Outcome::Converged));
    // Damped least squares accepts only steps that lower the residual.
    assert!(residuals.windows(2).all(|w| w[1] < w[0]), "{residuals:?}");
    let by_hand = state.configuration().clone();
    let solved = solve(&chain, &target, SolverKind::Dls, &options).unwrap();
    assert_eq!(solved.configuration, by_hand);
}

#[test]
fn a_start_configuration_is_used() {
    let chain = arm();
    let mut start = chain.rest_configuration();
    start.joint_rotations[1] = Vector3::new(0.0, 0.0, 1.0);
    let options = SolverOptions {
        start: Some(start.clone()),
        ..SolverOptions::default()
    };
    let solution = solve(
        &chain,
        &Target::position(Vector3::new(1.0, 1.0, 0.5)),
        SolverKind::Newton,
        &options,
    )
    .unwrap();
    assert_eq!(solution.trace[0].configuration, start);
    assert!(solution.converged());
}

#[test]
fn orientation_targets_are_met_in_position_and_rotation() {
    // Targets made by forward kinematics of random configurations are reachable with their orientation.
    let chain = arm();
    let mut rng = StdRng::seed_from_u64(21);
    for _ in 0..30 {
        let mut config = chain.rest_configuration();
        for w in config.joint_rotations.iter_mut() {
            *w = Vector3::new(
                rng.random_range(-1.5..1.5),
                rng.random_range(-1.5..1.5),
                rng.random_range(-1.5..1.5),
            );
        }
        let pose = chain.forward_kinematics(&config).unwrap();
        let target = Target::pose(pose.end_effector(), pose.end_orientation());
        for kind in [SolverKind::Newton, SolverKind::Dls] {
            let solution = solve(&chain, &target, kind, &SolverOptions::default()).unwrap();
            assert!(solution.converged(), "{kind}: {solution}");
            let end = solution.pose.end_orientation();
            let angle = so3anim::so3::angle(&(pose.end_orientation().transpose() * end));
            assert!(angle <= 1e-9 && solution.rotation_residual.unwrap() <= 1e-9);
            assert!((solution.pose.end_effector() - pose.end_effector()).norm() <= 1e-9);
        }
    }
    // A position-only solve generally ends in another orientation.
    let q = Vector3::new(0.5, 1.0, 0.8);
    let goal = Rotation3::from_euler_angles(0.3, -1.0, 2.0);
    let free = solve(
        &chain,
        &Target::position(q),
        SolverKind::Newton,
        &SolverOptions::default(),
    )
    .unwrap();
    let posed = solve(
        &chain,
        &Target::pose(q, goal),
        SolverKind::Newton,
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(free.rotation_residual.is_none());
    let free_angle = so3anim::so3::angle(&(goal.transpose() * free.pose.end_orientation()));
    assert!(free_angle > 0.1);
    assert!(posed.converged(), "{posed}");
}

#[test]
fn hinge_chains_move_in_their_plane() {
    // A planar arm of z hinges reaches planar targets and stays in the plane.
    let z = JointKind::hinge(Vector3::z()).unwrap();
    let chain = arm().with_joints(vec![z.clone(), z.clone(), z]).unwrap();
    assert_eq!(chain.parameter_count(), 3);
    for q in [
        Vector3::new(1.2, 1.0, 0.0),
        Vector3::new(-0.5, 1.5, 0.0),
        Vector3::new(0.2, -1.9, 0.0),
    ] {
        for kind in SolverKind::ALL {
            let options = SolverOptions {
                max_iterations: 5000,
                tolerance: 1e-8,
                ..SolverOptions::default()
            };
            let solution = solve(&chain, &Target::position(q), kind, &options).unwrap();
            assert!(solution.converged(), "{kind} {q}: {solution}");
            assert!(solution.pose.joint_positions.iter().all(|p| p.z.abs() < 1e-12));
            chain.check_configuration(&solution.configuration).unwrap();
        }
    }
    // A target off the plane is out of reach: the closest is its projection when that is reachable.
    // The solver cannot prove that for a chain with hinges, so it says it stalled (no step lowers
    // the error), not that the target is unreachable.
    let q = Vector3::new(1.2, 1.0, 0.5);
    let solution = solve_default(&chain, q, SolverKind::Newton);
    let Outcome::Stalled { closest_distance } = solution.outcome else {
        panic!("{solution}")
    };
    assert!((closest_distance - 0.5).abs() < 1e-6, "{closest_distance}");
}

#[test]
fn a_movable_base_and_extensible_bones_reach_far_targets() {
    let far = Vector3::new(4.0, 3.0, -1.0);
    for chain in [arm().with_movable_base(true), arm().with_extensible_bones(true)] {
        for kind in [SolverKind::Newton, SolverKind::Dls] {
            let solution = solve_default(&chain, far, kind);
            assert!(solution.converged(), "{kind}: {solution}");
        }
    }
    // With extensible bones the lengths changed; with a movable base they did not.
    let solution = solve_default(&arm().with_extensible_bones(true), far, SolverKind::Newton);
    assert!(solution.configuration.bone_lengths.iter().sum::<f64>() >= far.norm() - 1e-9);
    let solution = solve_default(&arm().with_movable_base(true), far, SolverKind::Newton);
    assert_eq!(solution.configuration.bone_lengths, vec![1.0, 0.8, 0.6]);
    assert!(solution.configuration.base_translation.norm() > 0.0);
}

#[test]
fn bad_inputs_are_rejected_with_clear_messages() {
    let chain = arm();
    let q = Target::position(Vector3::new(1.0, 1.0, 0.0));
    let expect_input = |result: so3anim::Result<so3anim::chain::Solution>, needle: &str| match result {
        Err(Error::Input(msg)) => assert!(msg.contains(needle), "{msg} lacks {needle}"),
        other => panic!("expected an input error about {needle}, got {other:?}"),
    };
    let with = |options: SolverOptions| solve(&chain, &q, SolverKind::Newton, &options);
    expect_input(
        with(SolverOptions {
            tolerance: 0.0,
            ..Default::default()
        }),
        "tolerance",
    );
    expect_input(
        with(SolverOptions {
            tolerance: f64::NAN,
            ..Default::default()
        }),
        "tolerance",
    );
    expect_input(
        with(SolverOptions {
            max_iterations: 0,
            ..Default::default()
        }),
        "max iterations",
    );
    expect_input(
        with(SolverOptions {
            initial_damping: -1.0,
            ..Default::default()
        }),
        "damping",
    );
    expect_input(
        with(SolverOptions {
            singular_value_cutoff: 1.5,
            ..Default::default()
        }),
        "cutoff",
    );
    expect_input(
        with(SolverOptions {
            transpose_step: TransposeStep::Fixed(0.0),
            ..Default::default()
        }),
        "beta",
    );
    let mut short = chain.rest_configuration();
    short.joint_rotations.pop();
    expect_input(
        with(SolverOptions {
            start: Some(short),
            ..Default::default()
        }),
        "3 bones",
    );
    let mut negative = chain.rest_configuration();
    negative.bone_lengths[2] = -0.6;
    expect_input(
        with(SolverOptions {
            start: Some(negative),
            ..Default::default()
        }),
        "bone 2",
    );
    expect_input(
        solve(
            &chain,
            &Target::position(Vector3::new(f64::NAN, 0.0, 0.0)),
            SolverKind::Dls,
            &SolverOptions::default(),
        ),
        "non-finite",
    );
    let posed = Target::pose(Vector3::x(), Rotation3::identity());
    expect_input(
        solve(&chain, &posed, SolverKind::Ccd, &SolverOptions::default()),
        "orientation",
    );
    expect_input(
        solve(&chain, &posed, SolverKind::Fabrik, &SolverOptions::default()),
        "orientation",
    );
    match Chain::new(&[1.0, -0.8]) {
        Err(Error::Input(msg)) => assert!(msg.contains("positive"), "{msg}"),
        other => panic!("{other:?}"),
    }
    let _: Configuration = chain.rest_configuration();
}

#[test]
fn solver_names_parse_and_unknown_names_list_the_valid_ones() {
    for kind in SolverKind::ALL {
        assert_eq!(kind.name().parse::<SolverKind>().unwrap(), kind);
        assert_eq!(kind.to_string(), kind.name());
    }
    assert_eq!("DLS".parse::<SolverKind>().unwrap(), SolverKind::Dls);
    match "gauss".parse::<SolverKind>() {
        Err(Error::Input(msg)) => {
            assert!(
                msg.contains("'gauss'") && msg.contains("newton, transpose, dls, ccd, fabrik"),
                "{msg}"
            )
        }
        other => panic!("{other:?}"),
    }
}
