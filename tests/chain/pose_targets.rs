//! Pose targets on real arms (URDF) and the lecture's chains: the 6-vector error with masks and an
//! orientation weight, joint limits held in every trace entry by every solver, the honest
//! outcomes (stalled at a limit, stalled, unreachable), and what CCD and FABRIK refuse.

use std::path::Path;

use nalgebra::{Rotation3, Vector3};
use so3anim::Error;
use so3anim::bench::ik_urdf;
use so3anim::chain::urdf::{UrdfArm, read_urdf_file};
use so3anim::chain::{
    Chain, ComponentMask, JointKind, JointLimits, Outcome, Solution, SolverKind, SolverOptions, Target, solve,
};

fn arm(name: &str) -> UrdfArm {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/robots")
        .join(name);
    read_urdf_file(&path, None, None).unwrap()
}

fn options(arm: &UrdfArm) -> SolverOptions {
    SolverOptions {
        max_iterations: 1000,
        start: Some(arm.start.clone()),
        restarts: 20,
        progress_window: 4,
        ..SolverOptions::default()
    }
}

/// Every configuration of the trace is within the chain's limits.
fn assert_within_limits(chain: &Chain, solution: &Solution) {
    for it in &solution.trace {
        let violations = chain.limit_violations(&it.configuration);
        assert!(violations.is_empty(), "iteration {}: {violations:?}", it.index);
    }
}

#[test]
fn newton_and_dls_reach_real_pose_targets_within_the_limits() {
    for name in ["lbr_iiwa_14_r820.urdf", "puma560_robot.urdf"] {
        let arm = arm(name);
        let targets = ik_urdf::random_target_poses(&arm, 12, 5);
        for kind in [SolverKind::Newton, SolverKind::Dls] {
            for target in &targets {
                let solution = solve(&arm.chain, target, kind, &options(&arm)).unwrap();
                assert!(solution.converged(), "{name} {kind}: {solution}");
                assert_within_limits(&arm.chain, &solution);
                // The reported residuals are those of the returned joint values.
                let pose = arm.chain.forward_kinematics(&solution.configuration).unwrap();
                assert!((pose.end_effector() - target.position).norm() <= 1e-9);
                let turn = target.orientation.unwrap().transpose() * pose.end_orientation();
                assert!(so3anim::so3::maps::angle(&turn) <= 1e-9);
            }
        }
    }
}

/// The Puma 560's first joint has limits [-pi, pi]: a full turn, so no stop. From 3.0 rad to a
/// pose whose first joint is at -3.0 rad (0.28 rad on through pi) every Jacobian solver steps
/// through pi, with the other joints' values unchanged, without a restart; every trace entry
/// stays within the limits, and the untraced fast path takes the same steps.
#[test]
fn a_hinge_with_a_full_turn_of_limits_steps_through_its_ends() {
    let arm = arm("puma560_robot.urdf");
    let chain = &arm.chain;
    let rest = [0.3, -0.4, 0.5, 0.6, -0.7];
    let at = |first: f64| {
        let values: Vec<f64> = std::iter::once(first).chain(rest).collect();
        chain.with_joint_values(&arm.start, &values).unwrap()
    };
    let goal = chain.forward_kinematics(&at(-3.0)).unwrap();
    let target = Target::pose(goal.end_effector(), goal.end_orientation());
    for kind in [SolverKind::Newton, SolverKind::Dls, SolverKind::Transpose] {
        let options = SolverOptions {
            start: Some(at(3.0)),
            record_trace: true,
            max_iterations: 200,
            ..options(&arm)
        };
        let traced = solve(chain, &target, kind, &options).unwrap();
        assert_within_limits(chain, &traced);
        assert_eq!(traced.restarts, 0, "{kind}: {traced}");
        // The first joint crossed pi: some step starts above 2.9 rad and ends below -2.9 rad.
        let first: Vec<f64> = traced
            .trace
            .iter()
            .map(|t| chain.joint_values(&t.configuration)[0])
            .collect();
        assert!(
            first.windows(2).any(|w| w[0] > 2.9 && w[1] < -2.9),
            "{kind}: {first:?}"
        );
        let fast = solve(
            chain,
            &target,
            kind,
            &SolverOptions {
                record_trace: false,
                ..options.clone()
            },
        )
        .unwrap();
        assert_eq!(
            (fast.outcome.name(), fast.iterations),
            (traced.outcome.name(), traced.iterations)
        );
        let (a, b) = (
            chain.joint_values(&fast.configuration),
            chain.joint_values(&traced.configuration),
        );
        assert!(
            a.iter().zip(&b).all(|(x, y)| (x - y).abs() <= 1e-12),
            "{kind}: {a:?} {b:?}"
        );
        if kind == SolverKind::Transpose {
            continue;
        }
        assert!(traced.converged(), "{kind}: {traced}");
        let values = chain.joint_values(&traced.configuration);
        let expected: Vec<f64> = std::iter::once(-3.0).chain(rest).collect();
        assert!(
            values.iter().zip(&expected).all(|(v, e)| (v - e).abs() < 1e-6),
            "{kind}: {values:?}"
        );
    }
}

/// The Puma 560 is not redundant for a pose (6 joints, 6 rows): a joint held at a stop leaves
/// fewer free joints than rows, and the stall is a minimum on that joint's side. A restart draws
/// such a joint from the half of its limits away from the stop: nearly every joint that ends a
/// failed attempt at a stop starts the next one in its far half (uniform draws would put half of
/// them there), and every trace entry stays within the limits.
#[test]
fn a_restart_draws_a_joint_held_at_a_stop_from_the_far_half_of_its_limits() {
    let arm = arm("puma560_robot.urdf");
    let chain = &arm.chain;
    let options = SolverOptions {
        record_trace: true,
        restarts: 40,
        progress_window: 2,
        initial_damping: 0.3,
        restart_seed: 2,
        ..options(&arm)
    };
    let (mut far, mut held) = (0, 0);
    for target in &ik_urdf::random_target_poses(&arm, 40, 1) {
        let solution = solve(chain, target, SolverKind::Dls, &options).unwrap();
        assert_within_limits(chain, &solution);
        for pair in solution.trace.windows(2).filter(|w| w[1].restarted) {
            let (stall, start) = (&pair[0].configuration, &pair[1].configuration);
            let (before, after) = (chain.joint_values(stall), chain.joint_values(start));
            for joint in chain.joints_at_limits(stall, 1e-12) {
                let limits = chain.joint_limits()[joint].unwrap();
                if limits.spans_full_turn() {
                    continue;
                }
                let mid = 0.5 * (limits.lower + limits.upper);
                held += 1;
                far += usize::from((before[joint] < mid) != (after[joint] < mid));
            }
        }
    }
    assert!(held >= 20, "{held} joints at stops");
    assert!(
        far as f64 >= 0.9 * held as f64,
        "{far} of {held} restarted in the far half"
    );
}

#[test]
fn the_transpose_solver_honours_the_limits_even_where_it_is_slow() {
    let arm = arm("lbr_iiwa_14_r820.urdf");
    let target = &ik_urdf::random_target_poses(&arm, 1, 9)[0];
    let solution = solve(&arm.chain, target, SolverKind::Transpose, &options(&arm)).unwrap();
    assert_within_limits(&arm.chain, &solution);
    assert!(solution.trace.len() > 2);
}

#[test]
fn ccd_and_fabrik_keep_a_limited_hinge_chain_within_its_limits() {
    let z = JointKind::hinge(Vector3::z()).unwrap();
    let limits = Some(JointLimits::new(-0.6, 0.6).unwrap());
    let chain = Chain::new(&[1.0, 0.8, 0.6])
        .unwrap()
        .with_joints(vec![z.clone(), z.clone(), z])
        .unwrap()
        .with_joint_limits(vec![limits; 3])
        .unwrap();
    // Reachable with every joint at 0.5 rad; CCD and FABRIK would bend further if they could.
    let start = chain.rest_configuration();
    let reachable = chain
        .forward_kinematics(&chain.with_joint_values(&start, &[0.5, 0.5, 0.5]).unwrap())
        .unwrap()
        .end_effector();
    let behind = Vector3::new(-0.5, 1.2, 0.0);
    for kind in SolverKind::ALL {
        for q in [reachable, behind] {
            let o = SolverOptions {
                max_iterations: 300,
                ..SolverOptions::default()
            };
            let solution = solve(&chain, &Target::position(q), kind, &o).unwrap();
            assert_within_limits(&chain, &solution);
            if q == behind {
                // Out of the limits' reach: the solve ends against a limit and says so.
                assert!(
                    matches!(
                        solution.outcome,
                        Outcome::StalledAtLimit { .. } | Outcome::IterationCap | Outcome::Stalled { .. }
                    ),
                    "{kind}: {solution}"
                );
                assert!(!solution.joints_at_limits.is_empty(), "{kind}: {solution}");
            }
        }
    }
    // Newton stops against the limit with the outcome that names it.
    let solution = solve(
        &chain,
        &Target::position(behind),
        SolverKind::Newton,
        &SolverOptions::default(),
    )
    .unwrap();
    assert!(
        matches!(solution.outcome, Outcome::StalledAtLimit { .. }),
        "{solution}"
    );
    assert_eq!(solution.outcome.name(), "stalled-at-limit");
}

#[test]
fn a_mask_frees_the_roll_about_the_tool_axis() {
    let arm = arm("lbr_iiwa_14_r820.urdf");
    let mut target = ik_urdf::random_target_poses(&arm, 1, 3)[0].clone();
    // Turn the goal about its own z axis: with rz masked that makes no difference to the solve.
    let tool_z = target.orientation.unwrap() * Vector3::z();
    let target = {
        target.orientation =
            Some(target.orientation.unwrap() * Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0));
        target.with_mask("x,y,z,rx,ry".parse().unwrap()).unwrap()
    };
    let solution = solve(&arm.chain, &target, SolverKind::Dls, &options(&arm)).unwrap();
    assert!(solution.converged(), "{solution}");
    let pose = &solution.pose;
    assert!((pose.end_effector() - target.position).norm() < 1e-9);
    assert!((pose.end_orientation() * Vector3::z() - tool_z).norm() < 1e-8);
    // The roll itself was left where the solve put it: generally not the goal's.
    let full = target.orientation.unwrap().transpose() * pose.end_orientation();
    assert!(so3anim::so3::maps::angle(&full) > 1e-3);
}

#[test]
fn a_position_mask_leaves_the_other_coordinates_free() {
    let arm = arm("puma560_robot.urdf");
    let q = Vector3::new(0.3, 0.2, 5.0); // z far out of reach
    let target = Target::position(q).with_mask("x,y".parse().unwrap()).unwrap();
    let solution = solve(&arm.chain, &target, SolverKind::Newton, &options(&arm)).unwrap();
    assert!(solution.converged(), "{solution}");
    let tip = solution.pose.end_effector();
    assert!((tip.x - 0.3).abs() < 1e-9 && (tip.y - 0.2).abs() < 1e-9);
    assert!((tip.z - 5.0).abs() > 3.0);
}

#[test]
fn the_orientation_weight_trades_position_for_orientation_where_both_cannot_be_met() {
    // A planar two-hinge arm cannot point its tip anywhere it likes at a given position: the
    // weight decides which error the compromise keeps smaller.
    let z = JointKind::hinge(Vector3::z()).unwrap();
    let chain = Chain::new(&[1.0, 1.0])
        .unwrap()
        .with_joints(vec![z.clone(), z])
        .unwrap();
    let target = Target::pose(
        Vector3::new(1.2, 0.8, 0.0),
        Rotation3::from_axis_angle(&Vector3::z_axis(), -1.5),
    );
    let errors = |w: f64| {
        let o = SolverOptions {
            orientation_weight: w,
            max_iterations: 500,
            ..SolverOptions::default()
        };
        let s = solve(&chain, &target, SolverKind::Dls, &o).unwrap();
        (s.position_residual, s.rotation_residual.unwrap())
    };
    let (p_light, r_light) = errors(0.01);
    let (p_heavy, r_heavy) = errors(100.0);
    assert!(p_light < p_heavy, "{p_light} vs {p_heavy}");
    assert!(r_heavy < r_light, "{r_heavy} vs {r_light}");
}

#[test]
fn ccd_and_fabrik_refuse_what_they_cannot_do_instead_of_reporting_unreachable() {
    let ball = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let pose = Target::pose(Vector3::new(1.0, 0.5, 0.2), Rotation3::identity());
    let masked = Target::position(Vector3::new(1.0, 0.5, 0.2))
        .with_mask("x,y".parse().unwrap())
        .unwrap();
    let point = Target::position(Vector3::new(3.5, 1.0, 0.0));
    let slider = arm("slider_arm.urdf");
    let cases: Vec<(&Chain, &Target, &str)> = vec![
        (&ball, &pose, "orientation target"),
        (&ball, &masked, "masked components x,y"),
        (&slider.chain, &point, "prismatic joints"),
    ];
    let extensible = ball.clone().with_extensible_bones(true);
    let movable = ball.clone().with_movable_base(true);
    let mut cases = cases;
    cases.push((&extensible, &point, "extensible bones"));
    cases.push((&movable, &point, "movable base"));
    for kind in [SolverKind::Ccd, SolverKind::Fabrik] {
        for (chain, target, needle) in &cases {
            match solve(chain, target, kind, &SolverOptions::default()) {
                Err(Error::Input(msg)) => {
                    assert!(
                        msg.contains(needle) && msg.contains("use newton, dls or transpose"),
                        "{msg}"
                    )
                }
                other => panic!("{kind} {needle}: expected a refusal, got {other:?}"),
            }
        }
        // And what they can do, they do.
        assert!(
            solve(
                &ball,
                &Target::position(Vector3::new(1.0, 0.5, 0.2)),
                kind,
                &SolverOptions::default()
            )
            .is_ok()
        );
    }
    // The Jacobian solvers take all of them.
    for (chain, target, _) in &cases {
        assert!(solve(chain, target, SolverKind::Dls, &SolverOptions::default()).is_ok());
    }
}

#[test]
fn bad_masks_starts_and_targets_are_refused() {
    for (text, needle) in [
        ("x,q", "'q' is not an error component"),
        ("x,x", "given twice"),
        ("", "is not an error component"),
    ] {
        match text.parse::<ComponentMask>() {
            Err(Error::Input(msg)) => assert!(msg.contains(needle), "{msg}"),
            other => panic!("{text:?}: {other:?}"),
        }
    }
    assert_eq!("all".parse::<ComponentMask>().unwrap(), ComponentMask::ALL);
    assert_eq!("RZ,x".parse::<ComponentMask>().unwrap().to_string(), "x,rz");
    let point = Target::position(Vector3::x());
    assert!(
        matches!(point.clone().with_mask("x,rz".parse().unwrap()), Err(Error::Input(m)) if m.contains("no orientation"))
    );
    assert!(
        matches!(point.with_mask(ComponentMask([false; 6])), Err(Error::Input(m)) if m.contains("no error component"))
    );
    // A start outside the limits is refused, naming the joint.
    let arm = arm("puma560_robot.urdf");
    let outside = arm
        .chain
        .with_joint_values(&arm.start, &[0.0, 2.0, 0.0, 0.0, 0.0, 0.0])
        .unwrap();
    let o = SolverOptions {
        start: Some(outside),
        ..SolverOptions::default()
    };
    match solve(
        &arm.chain,
        &Target::position(Vector3::x()),
        SolverKind::Newton,
        &o,
    ) {
        Err(Error::Input(msg)) => assert!(
            msg.contains("joint 1 at 2") && msg.contains("outside its limits"),
            "{msg}"
        ),
        other => panic!("{other:?}"),
    }
}

#[test]
fn the_urdf_bench_report_has_a_line_per_solver_and_refuses_ccd_and_fabrik() {
    let arm = arm("lbr_iiwa_14_r820.urdf");
    let report = ik_urdf::run(&arm, 5, 1).unwrap();
    let text = report.to_string();
    for kind in [SolverKind::Newton, SolverKind::Dls] {
        let (micros, solved) = report.figures(kind).unwrap();
        assert!(micros.is_finite() && micros > 0.0);
        assert_eq!(solved, 5, "{text}");
    }
    for kind in [SolverKind::Ccd, SolverKind::Fabrik] {
        assert!(report.figures(kind).is_none());
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{kind}: ")))
            .unwrap();
        assert!(line.contains("not run") && line.contains("orientation"), "{line}");
    }
    assert!(
        text.lines()
            .any(|l| l.starts_with("newton: ") && l.contains(" us/solve, 5/5 solved"))
    );
    // The targets come from joint values within the limits, repeatably.
    assert_eq!(
        ik_urdf::random_target_poses(&arm, 3, 1),
        ik_urdf::random_target_poses(&arm, 3, 1)
    );
}
