//! URDF arms: forward kinematics and the 6 x n tip Jacobian against an independent computation from
//! the same files (tests/data/urdf_fk_reference.json, made by scripts/urdf_fk_reference.py with
//! numpy and SciPy, the real arms also checked against ikpy there), joint kinds and limits, the
//! loader's choice of base and tip, and every refusal the loader promises, with its line.

use std::path::{Path, PathBuf};

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use serde_json::Value;
use so3anim::Error;
use so3anim::chain::urdf::{
    MAX_URDF_BYTES, UrdfArm, UrdfJointType, parse_urdf, read_urdf_file, rpy_rotation,
};
use so3anim::chain::{JacobianKind, JointKind, Parameterisation};

fn robot_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/robots")
        .join(name)
}

fn load(name: &str, base: Option<&str>, tip: Option<&str>) -> UrdfArm {
    read_urdf_file(&robot_path(name), base, tip).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        _ => vec![v.as_f64().expect("number")],
    }
}

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/urdf_fk_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).expect("reference data in the repo")).expect("JSON")
}

/// Each reference robot (file, base, tip) loaded the way the reference script chose them.
fn reference_arms() -> Vec<(Value, UrdfArm)> {
    let data = reference();
    data["robots"]
        .as_array()
        .unwrap()
        .iter()
        .map(|robot| {
            let file = robot["file"].as_str().unwrap();
            let (base, tip) = (robot["base"].as_str().unwrap(), robot["tip"].as_str().unwrap());
            (robot.clone(), load(file, Some(base), Some(tip)))
        })
        .collect()
}

#[test]
fn forward_kinematics_matches_the_independent_computation_to_1e_12() {
    let mut compared = 0;
    for (robot, arm) in reference_arms() {
        let names: Vec<&str> = arm.joints.iter().map(|j| j.name.as_str()).collect();
        let expected: Vec<&str> = robot["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(names, expected, "{}", arm.origin);
        for case in robot["cases"].as_array().unwrap() {
            let values = numbers(&case["joint_values"]);
            let config = arm.chain.with_joint_values(&arm.start, &values).unwrap();
            let pose = arm.chain.forward_kinematics(&config).unwrap();
            let origins = case["joint_origins"].as_array().unwrap();
            let rotations = case["link_rotations"].as_array().unwrap();
            assert_eq!(origins.len(), arm.chain.bone_count());
            for (k, (origin, rotation)) in origins.iter().zip(rotations).enumerate() {
                let p = Vector3::from_column_slice(&numbers(origin));
                assert!(
                    (pose.joint_positions[k] - p).norm() < 1e-12,
                    "{} joint {k}",
                    arm.origin
                );
                let r = Matrix3::from_row_slice(&numbers(rotation));
                assert!(
                    (pose.joint_frames[k].matrix() - r).amax() < 1e-12,
                    "{} frame {k}",
                    arm.origin
                );
            }
            let tip = DMatrix::from_row_slice(4, 4, &numbers(&case["tip_pose"]));
            let tip_position = Vector3::new(tip[(0, 3)], tip[(1, 3)], tip[(2, 3)]);
            assert!((pose.end_effector() - tip_position).norm() < 1e-12);
            let tip_rotation = tip.fixed_view::<3, 3>(0, 0).into_owned();
            assert!((pose.end_orientation().matrix() - tip_rotation).amax() < 1e-12);
            assert_eq!(arm.chain.joint_values(&config), values);
            compared += 1;
        }
    }
    assert_eq!(compared, 60);
}

#[test]
fn the_six_by_n_jacobian_matches_central_differences_of_both_implementations() {
    for (robot, arm) in reference_arms() {
        let n = arm.chain.parameter_count();
        assert_eq!(n, arm.movable_joint_names().len());
        for case in robot["cases"].as_array().unwrap() {
            let config = arm
                .chain
                .with_joint_values(&arm.start, &numbers(&case["joint_values"]))
                .unwrap();
            let exact = arm
                .chain
                .end_effector_jacobian(&config, JacobianKind::Exact)
                .unwrap();
            assert_eq!(exact.shape(), (6, n));
            let reference = DMatrix::from_row_slice(6, n, &numbers(&case["jacobian"]));
            assert!(
                (&exact - &reference).amax() < 1e-8,
                "{}: {exact} vs {reference}",
                arm.origin
            );
            let ours = arm
                .chain
                .end_effector_jacobian(&config, JacobianKind::CentralDifference)
                .unwrap();
            assert!((&exact - &ours).amax() < 1e-8, "{}", arm.origin);
            // Without ball joints every kind of Jacobian is the same matrix.
            for kind in [JacobianKind::Lecture, JacobianKind::Manifold] {
                let other = arm.chain.end_effector_jacobian(&config, kind).unwrap();
                assert!((&exact - &other).amax() < 1e-15);
            }
        }
    }
}

#[test]
fn a_wrong_column_would_be_caught() {
    // The comparison above can fail: a Jacobian with one axis flipped differs from the reference.
    let (robot, arm) = reference_arms().remove(3);
    let case = &robot["cases"][5];
    let config = arm
        .chain
        .with_joint_values(&arm.start, &numbers(&case["joint_values"]))
        .unwrap();
    let mut exact = arm
        .chain
        .end_effector_jacobian(&config, JacobianKind::Exact)
        .unwrap();
    let reference = DMatrix::from_row_slice(6, 4, &numbers(&case["jacobian"]));
    let column = -exact.column(1);
    exact.set_column(1, &column);
    assert!((&exact - &reference).amax() > 0.1);
}

#[test]
fn the_iiwa_and_the_puma_load_with_their_real_joints_and_limits() {
    let iiwa = load("lbr_iiwa_14_r820.urdf", None, None);
    assert_eq!(
        (iiwa.robot.as_str(), iiwa.base_link.as_str()),
        ("kuka_lbr_iiwa_14_r820", "base_link")
    );
    // The deepest link is the tool flange, not the fixed `base` branch off base_link.
    assert_eq!(iiwa.tip_link, "tool0");
    assert_eq!(
        iiwa.movable_joint_names(),
        [
            "joint_a1", "joint_a2", "joint_a3", "joint_a4", "joint_a5", "joint_a6", "joint_a7"
        ]
    );
    assert_eq!(iiwa.joints.last().unwrap().joint_type, UrdfJointType::Fixed);
    assert_eq!(iiwa.joints[1].line, Some(130));
    let limits = iiwa.chain.joint_limits();
    assert_eq!(
        (limits[0].unwrap().lower, limits[0].unwrap().upper),
        (-2.9668, 2.9668)
    );
    assert_eq!(limits[6].unwrap().upper, 3.0541);
    assert!(limits[7].is_none());
    // At zero the arm stands straight up: 0.36 + 0.42 + 0.4 + 0.126 m.
    let tip = iiwa.chain.forward_kinematics(&iiwa.start).unwrap().end_effector();
    assert!((tip - Vector3::new(0.0, 0.0, 1.306)).norm() < 1e-12, "{tip}");
    let puma = load("puma560_robot.urdf", None, None);
    assert_eq!(
        (puma.base_link.as_str(), puma.tip_link.as_str()),
        ("link1", "link7")
    );
    assert_eq!(puma.chain.parameter_count(), 6);
    assert!(
        puma.chain
            .joints()
            .iter()
            .all(|j| matches!(j, JointKind::Hinge { .. }))
    );
}

#[test]
fn the_hand_written_arm_has_prismatic_fixed_and_continuous_joints_and_a_branch() {
    let arm = load("slider_arm.urdf", None, None);
    assert_eq!(arm.tip_link, "tool");
    let kinds: Vec<&str> = arm.chain.joints().iter().map(|j| j.name()).collect();
    assert_eq!(kinds, ["prismatic", "hinge", "fixed", "hinge", "prismatic"]);
    let types: Vec<&str> = arm.joints.iter().map(|j| j.joint_type.name()).collect();
    assert_eq!(
        types,
        ["prismatic", "revolute", "fixed", "continuous", "prismatic"]
    );
    // The continuous elbow has no limits; the slanted lift's axis is normalised.
    assert!(arm.chain.joint_limits()[3].is_none());
    let JointKind::Prismatic { axis } = &arm.chain.joints()[4] else {
        panic!()
    };
    assert!((axis.into_inner() - Vector3::new(0.0, 0.6, 0.8)).norm() < 1e-15);
    // The branch: the camera hangs off the upper arm, so its chain is rail, shoulder, mount.
    let camera = load("slider_arm.urdf", None, Some("camera"));
    let names: Vec<&str> = camera.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["rail", "shoulder", "camera_mount"]);
    // A base below the root: the chain starts at that link's frame.
    let upper = load("slider_arm.urdf", Some("upper_arm"), None);
    assert_eq!(upper.joints.len(), 3);
    assert_eq!(upper.chain.base_translation(), Vector3::new(0.4, 0.0, 0.0));
}

#[test]
fn rpy_is_yaw_then_pitch_then_roll_about_fixed_axes() {
    let r = rpy_rotation([0.3, -0.4, 1.1]);
    let expected = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::y_axis(), -0.4)
        * nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 0.3);
    assert!((r.matrix() - expected.matrix()).amax() < 1e-15);
    // nalgebra's roll-pitch-yaw is the same convention.
    let nalgebra = nalgebra::Rotation3::from_euler_angles(0.3, -0.4, 1.1);
    assert!((r.matrix() - nalgebra.matrix()).amax() < 1e-15);
}

#[test]
fn steps_are_clamped_into_the_limits_and_the_start_into_them_too() {
    let arm = load("slider_arm.urdf", None, None);
    let chain = &arm.chain;
    // A huge step in every joint ends on the limits (the continuous elbow goes where it is sent).
    let dx = DVector::from_vec(vec![5.0, -5.0, 7.0, 1.0]);
    let moved = chain
        .retract(&arm.start, &dx, Parameterisation::Manifold)
        .unwrap();
    assert_eq!(chain.joint_values(&moved), vec![0.8, -1.5, 7.0, 0.2]);
    assert!(chain.limit_violations(&moved).is_empty());
    assert_eq!(chain.joints_at_limits(&moved, 1e-12), vec![0, 1, 4]);
    // Joint values outside the limits are reported and clamped back.
    let mut outside = chain
        .with_joint_values(&arm.start, &[-1.0, 2.0, 0.0, 0.5])
        .unwrap();
    let violations: Vec<usize> = chain.limit_violations(&outside).iter().map(|v| v.0).collect();
    assert_eq!(violations, vec![0, 1, 4]);
    chain.clamp_to_limits(&mut outside);
    assert_eq!(chain.joint_values(&outside), vec![-0.5, 1.5, 0.0, 0.2]);
    // A rest value of 0 outside the limits starts at the nearest end.
    let text = std::fs::read_to_string(robot_path("slider_arm.urdf"))
        .unwrap()
        .replace(r#"lower="0" upper="0.2""#, r#"lower="0.05" upper="0.2""#);
    let shifted = parse_urdf(&text, "shifted", None, None).unwrap();
    assert_eq!(
        shifted.chain.joint_values(&shifted.start),
        vec![0.0, 0.0, 0.0, 0.05]
    );
    // Fixed joints cannot move and prismatic ones cannot turn.
    let mut turned = arm.start.clone();
    turned.joint_rotations[0] = Vector3::new(0.0, 0.0, 0.1);
    assert!(matches!(chain.forward_kinematics(&turned), Err(Error::Input(m)) if m.contains("cannot rotate")));
    let mut slid = arm.start.clone();
    slid.joint_displacements[2] = 0.1;
    assert!(matches!(chain.forward_kinematics(&slid), Err(Error::Input(m)) if m.contains("cannot slide")));
}

#[test]
// The URDF's pi to 8 digits is the point: its limits fall 7.2e-9 short of a full turn.
#[allow(clippy::approx_constant)]
fn a_hinge_whose_limits_span_a_full_turn_wraps_and_a_narrower_one_or_a_slider_is_clamped() {
    use so3anim::chain::{FULL_TURN_GAP, JointLimits};
    use std::f64::consts::{PI, TAU};
    // The Puma 560's first joint: [-pi, pi] to 8 digits, 7.2e-9 short of a full turn.
    let puma = JointLimits::new(-3.14159265, 3.14159265).unwrap();
    assert!(puma.spans_full_turn());
    // Within the limits an angle is left exactly as it is.
    for a in [-3.14159265, -1.0, 0.0, 0.7, 3.14159265] {
        assert_eq!(puma.project_angle(a).to_bits(), a.to_bits());
    }
    // Beyond an end: the same rotation, whole turns back (one turn, or several for a long step).
    for (angle, turns) in [
        (3.2, -1.0),
        (-3.3, 1.0),
        (20.0, -3.0),
        (-20.0, 3.0),
        (PI + 1.0, -1.0),
    ] {
        let wrapped = puma.project_angle(angle);
        assert!(puma.contains(wrapped), "{angle} -> {wrapped}");
        assert!(
            (wrapped - (angle + turns * TAU)).abs() < 1e-14,
            "{angle} -> {wrapped}"
        );
    }
    // An angle in the gap the limits leave out goes to the end nearer round the circle.
    assert_eq!(puma.project_angle(3.14159265 + 3e-9), 3.14159265);
    assert_eq!(puma.project_angle(-3.14159265 - 3e-9), -3.14159265);
    // Wider limits ([-2 pi, 2 pi], as UR arms have) and a half-open range wrap too.
    let wide = JointLimits::new(-TAU, TAU).unwrap();
    assert!((wide.project_angle(7.0) - (7.0 - TAU)).abs() < 1e-15);
    let open = JointLimits::new(f64::NEG_INFINITY, 1.0).unwrap();
    assert!((open.project_angle(1.5) - (1.5 - TAU)).abs() < 1e-15);
    // Limits a gap wider than FULL_TURN_GAP short of a turn stop the hinge: clamped.
    let short = JointLimits::new(-PI, PI - 2.0 * FULL_TURN_GAP).unwrap();
    assert!(!short.spans_full_turn());
    assert_eq!(short.project_angle(3.2), PI - 2.0 * FULL_TURN_GAP);
    assert_eq!(JointLimits::new(-1.5, 1.5).unwrap().project_angle(-2.0), -1.5);
    // The half away from an end, for a restart's draw (the whole of a half-open range).
    let l = JointLimits::new(-1.0, 2.0).unwrap();
    assert_eq!(l.far_half(true), JointLimits::new(0.5, 2.0).unwrap());
    assert_eq!(l.far_half(false), JointLimits::new(-1.0, 0.5).unwrap());
    assert_eq!(open.far_half(false), open);
    // A step of a chain's full-turn hinge wraps, its slider with limits wider than 2 pi m is
    // clamped, and only the narrower limits stop a parameter (Chain::parameter_stops).
    let text = robot(
        &["a", "b", "c", "d"],
        &[
            (
                "turn",
                "revolute",
                "a",
                "b",
                r#"<axis xyz="0 0 1"/><limit lower="-3.14159265" upper="3.14159265" effort="1" velocity="1"/>"#,
            ),
            (
                "rail",
                "prismatic",
                "b",
                "c",
                r#"<origin xyz="0.5 0 0"/><axis xyz="1 0 0"/><limit lower="-4" upper="4" effort="1" velocity="1"/>"#,
            ),
            ("bend", "revolute", "c", "d", LIMIT),
        ],
    );
    let arm = parse_urdf(&text, "turn.urdf", None, None).unwrap();
    let chain = &arm.chain;
    let start = chain.with_joint_values(&arm.start, &[3.0, 3.9, 0.9]).unwrap();
    let moved = chain
        .retract(
            &start,
            &DVector::from_vec(vec![0.5, 0.5, 0.5]),
            Parameterisation::Manifold,
        )
        .unwrap();
    let values = chain.joint_values(&moved);
    assert!((values[0] - (3.5 - TAU)).abs() < 1e-15, "{values:?}");
    assert_eq!(values[1..], [4.0, 1.0]);
    assert!(chain.limit_violations(&moved).is_empty());
    let stops: Vec<bool> = chain.parameter_stops().iter().map(Option::is_some).collect();
    assert_eq!(stops, [false, true, true]);
    let limited: Vec<bool> = chain.parameter_limits().iter().map(Option::is_some).collect();
    assert_eq!(limited, [true, true, true]);
}

/// A URDF text of links `links` and joints given as (name, type, parent, child, extra XML).
fn robot(links: &[&str], joints: &[(&str, &str, &str, &str, &str)]) -> String {
    let mut text = String::from("<?xml version=\"1.0\"?>\n<robot name=\"test\">\n");
    for l in links {
        text += &format!("  <link name=\"{l}\"/>\n");
    }
    for (name, kind, parent, child, extra) in joints {
        text += &format!(
            "  <joint name=\"{name}\" type=\"{kind}\">\n    <parent link=\"{parent}\"/>\n    <child link=\"{child}\"/>\n    {extra}\n  </joint>\n"
        );
    }
    text + "</robot>\n"
}

const LIMIT: &str = r#"<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>"#;

fn refused(text: &str, base: Option<&str>, tip: Option<&str>) -> String {
    match parse_urdf(text, "arm.urdf", base, tip) {
        Err(Error::Input(msg)) => msg,
        other => panic!("expected an input error, got {other:?}"),
    }
}

/// (URDF text, --base, --tip, what the message must say).
type RefusalCase<'a> = (String, Option<&'a str>, Option<&'a str>, Vec<&'a str>);

#[test]
fn broken_files_are_refused_with_what_is_wrong_and_where() {
    let two = |kind: &str, extra: &str| {
        robot(
            &["a", "b", "c"],
            &[("j1", "revolute", "a", "b", LIMIT), ("j2", kind, "b", "c", extra)],
        )
    };
    let cases: Vec<RefusalCase> = vec![
        (
            "this is not XML <".into(),
            None,
            None,
            vec!["arm.urdf", "line 1", "not well-formed XML"],
        ),
        ("".into(), None, None, vec!["no <robot> element"]),
        (
            "<?xml version=\"1.0\"?>\n<scene>\n</scene>".into(),
            None,
            None,
            vec!["line 2", "<scene>", "not a URDF"],
        ),
        (
            "<robot name=\"r\">\n<link name=\"a\">\n</robot>".into(),
            None,
            None,
            vec!["not well-formed XML"],
        ),
        (
            robot(
                &["a", "b"],
                &[
                    ("j1", "revolute", "a", "b", LIMIT),
                    ("j2", "revolute", "b", "a", LIMIT),
                ],
            ),
            None,
            None,
            vec!["cycle"],
        ),
        (
            robot(
                &["a", "b", "c", "d"],
                &[
                    ("j1", "revolute", "a", "b", LIMIT),
                    ("j2", "revolute", "c", "d", LIMIT),
                ],
            ),
            None,
            None,
            vec!["2 root links", "'a' line 3", "'c' line 5"],
        ),
        (
            robot(
                &["a", "b", "c", "d"],
                &[
                    ("j1", "revolute", "a", "b", LIMIT),
                    ("j2", "revolute", "c", "d", LIMIT),
                    ("j3", "revolute", "d", "c", LIMIT),
                ],
            ),
            None,
            None,
            vec![
                "line 5",
                "link 'c' is not connected to the root 'a'",
                "form a cycle",
            ],
        ),
        (
            robot(
                &["a", "b", "c"],
                &[
                    ("j1", "revolute", "a", "b", LIMIT),
                    ("j2", "revolute", "c", "b", LIMIT),
                ],
            ),
            None,
            None,
            vec![
                "joint 'j2'",
                "link 'b' is already the child of joint 'j1' line 6",
                "one parent joint",
            ],
        ),
        (
            robot(&["a", "b"], &[("j1", "revolute", "a", "x", LIMIT)]),
            None,
            None,
            vec!["line 5", "joint 'j1'", "child link 'x' is not defined"],
        ),
        (
            two("revolute", LIMIT),
            Some("z"),
            None,
            vec!["--base link 'z' is not in the file", "a, b, c"],
        ),
        (
            two("revolute", LIMIT),
            None,
            Some("nowhere"),
            vec!["--tip link 'nowhere'"],
        ),
        (
            two("revolute", LIMIT),
            Some("c"),
            Some("a"),
            vec!["tip link 'a' is not below base link 'c'"],
        ),
        (two("revolute", LIMIT), Some("b"), Some("b"), vec!["no joint"]),
        (
            two(
                "revolute",
                r#"<axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>"#,
            ),
            None,
            None,
            vec!["line 11", "joint 'j2'", "axis [0, 0, 0] is zero"],
        ),
        (
            two(
                "revolute",
                &format!("{LIMIT}<mimic joint=\"j1\" multiplier=\"2\"/>"),
            ),
            None,
            None,
            vec!["line 11", "mimics joint 'j1'", "not supported"],
        ),
        (
            two("planar", LIMIT),
            None,
            None,
            vec!["type planar is not supported"],
        ),
        (
            two("floating", ""),
            None,
            None,
            vec!["type floating is not supported"],
        ),
        (
            two("revolute", r#"<axis xyz="0 0 1"/>"#),
            None,
            None,
            vec!["limits [0, 0]", "cannot move"],
        ),
        (
            two("prismatic", r#"<axis xyz="0 0 1"/>"#),
            None,
            None,
            vec!["prismatic", "limits [0, 0]"],
        ),
        (
            two(
                "revolute",
                r#"<axis xyz="0 0 1"/><limit lower="1" upper="-1" effort="1" velocity="1"/>"#,
            ),
            None,
            None,
            vec!["not a range"],
        ),
        (
            two(
                "revolute",
                r#"<axis xyz="0 0 1"/><limit lower="1e300" upper="1.7976931348623157e308" effort="1" velocity="1"/>"#,
            ),
            None,
            None,
            vec!["line 11", "joint 'j2'", "1e300", "beyond 1000 turns"],
        ),
        (
            two("revolute", &format!("<origin xyz=\"0 NaN 0\"/>{LIMIT}")),
            None,
            None,
            vec!["origin xyz", "non-finite"],
        ),
        (
            robot(&["a", "b", "a"], &[("j1", "revolute", "a", "b", LIMIT)]),
            None,
            None,
            vec!["line 5", "second link named 'a'", "line 3"],
        ),
        (robot(&[], &[]), None, None, vec!["no <link>"]),
    ];
    for (text, base, tip, needles) in cases {
        let msg = refused(&text, base, tip);
        for needle in needles {
            assert!(msg.contains(needle), "{msg:?} lacks {needle:?}\n{text}");
        }
    }
}

#[test]
fn a_mimic_joint_off_the_chain_and_odd_types_on_a_branch_do_not_matter() {
    // A gripper finger that mimics another, on a branch the chain does not take.
    let text = robot(
        &["a", "b", "c", "finger"],
        &[
            ("j1", "revolute", "a", "b", LIMIT),
            ("j2", "revolute", "b", "c", LIMIT),
            (
                "finger_joint",
                "prismatic",
                "a",
                "finger",
                &format!("{LIMIT}<mimic joint=\"j1\"/>"),
            ),
        ],
    );
    let arm = parse_urdf(&text, "arm.urdf", None, None).unwrap();
    assert_eq!(arm.tip_link, "c");
    assert_eq!(arm.movable_joint_names(), ["j1", "j2"]);
    // Joints inside a <transmission> are not the robot's joints.
    let with_transmission = text.replace(
        "</robot>",
        "<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\"/></transmission>\n</robot>",
    );
    assert!(parse_urdf(&with_transmission, "arm.urdf", None, None).is_ok());
}

#[test]
fn files_too_big_unreadable_or_not_text_are_refused_before_parsing() {
    let dir = std::env::temp_dir().join(format!("so3anim_urdf_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let huge = dir.join("huge.urdf");
    let file = std::fs::File::create(&huge).unwrap();
    file.set_len(MAX_URDF_BYTES + 1).unwrap(); // sparse: nothing is written
    let msg = read_urdf_file(&huge, None, None).unwrap_err().to_string();
    assert!(msg.contains("larger than 16 MiB"), "{msg}");
    let binary = dir.join("binary.urdf");
    std::fs::write(&binary, [0xff, 0xfe, 0x00, 0x3c]).unwrap();
    let msg = read_urdf_file(&binary, None, None).unwrap_err().to_string();
    assert!(msg.contains("not UTF-8"), "{msg}");
    let msg = read_urdf_file(&dir.join("missing.urdf"), None, None)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("cannot read URDF file"), "{msg}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn fuzz_findings_a_path_of_fixed_joints_and_a_huge_origin_are_refused_not_a_panic_or_infinity() {
    use so3anim::chain::SolverKind;
    use so3anim::scene::ik::{Goal, IkScene, IkSetup};
    // Found by tests/chain/fuzz.rs. Only fixed joints: the solvers took the SVD of a Jacobian with
    // no columns and panicked.
    let fixed = robot(
        &["a", "b"],
        &[("j", "fixed", "a", "b", r#"<origin xyz="0.5 0 0"/>"#)],
    );
    let arm = parse_urdf(&fixed, "arm.urdf", None, None).unwrap();
    for solver in SolverKind::ALL {
        let setup = IkSetup {
            chain: arm.chain.clone(),
            start: arm.start.clone(),
            goal: Goal::Point(Vector3::new(1.0, 0.0, 0.0)),
            solvers: vec![solver],
            tolerance: 1e-9,
            max_iterations: 10,
            substeps: 0,
            frames: None,
            jacobian: so3anim::chain::JacobianKind::Manifold,
        };
        let msg = IkScene::new(setup)
            .err()
            .map(|e| e.to_string())
            .unwrap_or_default();
        assert!(msg.contains("no free parameter"), "{solver}: {msg:?}");
    }
    // An origin of (1e300, 1e300, 0) made a bone of infinite length (|xyz|^2 overflowed): every
    // length of a chain is now at most MAX_LENGTH, refused at the joint's line.
    let huge = robot(
        &["a", "b", "c"],
        &[
            ("j1", "continuous", "a", "b", r#"<axis xyz="0 0 1"/>"#),
            (
                "j2",
                "continuous",
                "b",
                "c",
                r#"<origin xyz="1e300 1e300 0"/><axis xyz="0 0 1"/>"#,
            ),
        ],
    );
    let msg = refused(&huge, None, None);
    assert!(msg.contains("beyond 1e12 m") && msg.contains("line"), "{msg}");
    // A prismatic joint whose limits start at 1e300 m made a start pose forward kinematics
    // refuses.
    let far_limit = robot(
        &["a", "b"],
        &[(
            "j",
            "prismatic",
            "a",
            "b",
            r#"<axis xyz="1 0 0"/><limit lower="1e300" upper="2e300" effort="1" velocity="1"/>"#,
        )],
    );
    let msg = refused(&far_limit, None, None);
    assert!(
        msg.contains("joint 'j'") && msg.contains("its limit: 1e300 m is beyond"),
        "{msg}"
    );
    let long = huge.replace("1e300 1e300 0", "3e11 4e11 0");
    let arm = parse_urdf(&long, "arm.urdf", None, None).unwrap();
    assert_eq!(arm.chain.bone_lengths()[0], 5e11);
    // Each coordinate within 1e12 m but the bone 1.41e12 m long: the chain loaded and forward
    // kinematics then refused its own start pose. Refused at the joint's line now.
    let diagonal = huge.replace("1e300 1e300 0", "1e12 0 1e12");
    let msg = refused(&diagonal, None, None);
    assert!(
        msg.contains("joint 'j2'")
            && msg.contains("line")
            && msg.contains("|xyz| of its origin: 1414213562373"),
        "{msg}"
    );
    let edge = huge.replace("1e300 1e300 0", "6e11 8e11 0");
    let arm = parse_urdf(&edge, "arm.urdf", None, None).unwrap();
    assert_eq!(arm.chain.bone_lengths()[0], 1e12);
    assert!(arm.chain.forward_kinematics(&arm.start).is_ok());
}

#[test]
fn a_serial_chain_refuses_a_bone_longer_than_the_largest_length_even_with_every_coordinate_within() {
    use so3anim::chain::model::MAX_LENGTH;
    use so3anim::chain::{Chain, Segment};
    let segments = |bone: Vector3<f64>| {
        vec![Segment {
            kind: JointKind::hinge(Vector3::z()).unwrap(),
            limits: None,
            mount: nalgebra::Rotation3::identity(),
            bone,
        }]
    };
    let err = Chain::serial(
        Vector3::zeros(),
        segments(Vector3::new(MAX_LENGTH, 0.0, MAX_LENGTH)),
    )
    .expect_err("a bone of 1.41e12 m is refused");
    assert_eq!(err.exit_code(), 2);
    assert!(err.to_string().contains("length of the bone of joint 0"), "{err}");
    let chain = Chain::serial(Vector3::zeros(), segments(Vector3::new(6e11, 8e11, 0.0))).unwrap();
    assert!(chain.forward_kinematics(&chain.rest_configuration()).is_ok());
}
