//! Chains from TOML files: the documented format round-trips into a chain and start configuration,
//! and bad files are rejected with the line and the field.

use nalgebra::Vector3;
use so3anim::Error;
use so3anim::chain::JointKind;
use so3anim::chain::file::{parse_chain_toml, read_chain_file};

const FULL: &str = r#"
# an arm with an elbow hinge
bones = [1.0, 0.8, 0.6]
joints = ["ball", { hinge = [0.0, 0.0, 2.0] }, "ball"]
extensible_bones = true

[base]
translation = [0.5, 0.0, -1.0]
movable = true

[start]
rotations = [[0.0, 0.0, 0.3], 0.5, [0.1, 0.0, 0.0]]
lengths = [1.1, 0.8, 0.6]
"#;

fn input_error(text: &str) -> String {
    match parse_chain_toml(text, "arm.toml") {
        Err(Error::Input(msg)) => msg,
        other => panic!("expected an input error for {text:?}, got {other:?}"),
    }
}

#[test]
fn the_documented_format_gives_the_chain_and_start() {
    let file = parse_chain_toml(FULL, "arm.toml").unwrap();
    let chain = &file.chain;
    assert_eq!(chain.bone_lengths(), &[1.0, 0.8, 0.6]);
    assert_eq!(chain.joints()[0], JointKind::Ball);
    assert_eq!(chain.joints()[1], JointKind::hinge(Vector3::z()).unwrap());
    assert!(chain.movable_base() && chain.extensible_bones());
    assert_eq!(chain.base_translation(), Vector3::new(0.5, 0.0, -1.0));
    // 3 + 1 + 3 rotation parameters, 3 lengths, 3 for the base.
    assert_eq!(chain.parameter_count(), 13);
    let start = &file.start;
    assert_eq!(start.joint_rotations[0], Vector3::new(0.0, 0.0, 0.3));
    assert_eq!(start.joint_rotations[1], Vector3::new(0.0, 0.0, 0.5)); // theta * unit axis
    assert_eq!(start.bone_lengths, vec![1.1, 0.8, 0.6]);
    assert_eq!(start.base_translation, Vector3::new(0.5, 0.0, -1.0)); // from [base]
    chain.forward_kinematics(start).unwrap();
}

#[test]
fn a_minimal_file_is_a_ball_chain_at_rest() {
    let file = parse_chain_toml("bones = [2.0, 1.0]\n", "min.toml").unwrap();
    assert_eq!(file.chain.joints(), &[JointKind::Ball, JointKind::Ball]);
    assert!(!file.chain.movable_base() && !file.chain.extensible_bones());
    assert_eq!(file.start, file.chain.rest_configuration());
}

#[test]
fn bad_values_name_the_line_and_field() {
    let msg = input_error("# lengths\n\nbones = [1.0, -0.8, 0.6]\n");
    assert!(
        msg.contains("arm.toml line 3, bones[1]") && msg.contains("-0.8"),
        "{msg}"
    );
    let msg = input_error("bones = [1.0, 0.0]\n");
    assert!(msg.contains("bones[1]") && msg.contains("positive"), "{msg}");
    let msg = input_error("bones = []\n");
    assert!(
        msg.contains("line 1, bones") && msg.contains("at least one"),
        "{msg}"
    );
    let msg = input_error("bones = [1.0, 0.8]\njoints = [\"ball\"]\n");
    assert!(
        msg.contains("line 2, joints") && msg.contains("1 joint kinds for 2 bones"),
        "{msg}"
    );
    let msg = input_error("bones = [1.0]\njoints = [{ hinge = [0.0, 0.0, 0.0] }]\n");
    assert!(
        msg.contains("line 2, joints[0]") && msg.contains("hinge axis"),
        "{msg}"
    );
    let msg = input_error("bones = [1.0, 1.0]\n[start]\nrotations = [[0.0, 0.0, 0.0], 0.5]\n");
    assert!(
        msg.contains("line 3, start.rotations[1]") && msg.contains("ball joint"),
        "{msg}"
    );
    let msg = input_error(
        "bones = [1.0]\njoints = [{ hinge = [0, 0, 1] }]\n[start]\nrotations = [[0.3, 0.0, 0.0]]\n",
    );
    assert!(
        msg.contains("start.rotations[0]") && msg.contains("not about its axis"),
        "{msg}"
    );
    let msg = input_error("bones = [1.0]\n[start]\nrotations = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]\n");
    assert!(msg.contains("2 rotations for 1 joints"), "{msg}");
    let msg = input_error("bones = [1.0]\n[start]\nlengths = [-1.0]\n");
    assert!(msg.contains("line 3, start.lengths[0]"), "{msg}");
}

#[test]
fn syntax_errors_unknown_keys_and_wrong_types_are_reported_with_the_line() {
    for (text, needles) in [
        ("bones = [1.0, 0.8\n", vec!["arm.toml", "line 1"]),
        (
            "bones = [1.0]\nbone_count = 3\n",
            vec!["line 2", "unknown field `bone_count`"],
        ),
        (
            "bones = [1.0]\n[base]\nmovable = \"yes\"\n",
            vec!["line 3", "invalid type"],
        ),
        ("joints = [\"ball\"]\n", vec!["missing field `bones`"]),
        ("bones = [1.0]\njoints = [\"socket\"]\n", vec!["line 2", "socket"]),
    ] {
        let msg = input_error(text);
        for needle in needles {
            assert!(msg.contains(needle), "{msg:?} lacks {needle:?}");
        }
    }
}

#[test]
fn files_are_read_from_disk_and_missing_files_are_input_errors() {
    let dir = std::env::temp_dir().join(format!("so3anim_chain_file_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("arm.toml");
    std::fs::write(&path, FULL).unwrap();
    let file = read_chain_file(&path).unwrap();
    assert_eq!(file.chain.bone_count(), 3);
    std::fs::write(&path, "bones = [1.0, -1.0]\n").unwrap();
    match read_chain_file(&path) {
        Err(Error::Input(msg)) => assert!(
            msg.contains(&path.display().to_string()) && msg.contains("line 1"),
            "{msg}"
        ),
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
    match read_chain_file(&dir.join("missing.toml")) {
        Err(Error::Input(msg)) => assert!(msg.contains("cannot read chain file"), "{msg}"),
        other => panic!("{other:?}"),
    }
}

#[test]
fn angles_too_large_to_compute_with_are_refused_at_their_line() {
    // A rotation of 1e300 rad or a hinge angle of 1e300 reached the manifest writer as NaN.
    let msg = input_error("bones = [1.0, 0.8]\n[start]\nrotations = [[1e300, 0, 0.3], [0, 0, 0]]\n");
    assert!(
        msg.contains("line 3, start.rotations[0]") && msg.contains("modulo a full turn"),
        "{msg}"
    );
    let msg = input_error(
        "bones = [1.0, 0.8]\njoints = [\"ball\", { hinge = [0, 0, 1] }]\n\n[start]\nrotations = [[0, 0, 0], 1e300]\n",
    );
    assert!(
        msg.contains("line 5, start.rotations[1]") && msg.contains("[0, 0, 1e300]"),
        "{msg}"
    );
    // Large angles that still compute are accepted (they wrap).
    let file = parse_chain_toml("bones = [1.0]\n[start]\nrotations = [[1e100, 0, 0]]\n", "ok.toml").unwrap();
    let pose = file.chain.forward_kinematics(&file.start).unwrap();
    assert!(pose.end_effector().iter().all(|c| c.is_finite()));
}

#[test]
fn hinge_axes_of_any_size_are_their_direction() {
    let unit = parse_chain_toml("bones = [1.0]\njoints = [{ hinge = [1, 1, 0] }]\n", "a.toml").unwrap();
    for axis in ["[1e300, 1e300, 0]", "[1e-310, 1e-310, 0]"] {
        let text = format!("bones = [1.0]\njoints = [{{ hinge = {axis} }}]\n");
        let file = parse_chain_toml(&text, "a.toml").unwrap();
        assert_eq!(file.chain.joints(), unit.chain.joints(), "{axis}");
    }
}

#[test]
fn a_chain_file_larger_than_the_cap_is_refused_without_reading_it_all() {
    use so3anim::chain::file::MAX_CHAIN_FILE_BYTES;
    let dir = std::env::temp_dir().join(format!("so3anim_chain_cap_{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("big.toml");
    let line = "# padding\n";
    let fits = format!(
        "bones = [1.0]\n{}",
        line.repeat((MAX_CHAIN_FILE_BYTES as usize - 14) / line.len())
    );
    assert!(fits.len() as u64 <= MAX_CHAIN_FILE_BYTES);
    std::fs::write(&path, &fits).unwrap();
    read_chain_file(&path).unwrap();
    std::fs::write(&path, format!("{fits}{line}{line}")).unwrap();
    match read_chain_file(&path) {
        Err(Error::Input(msg)) => assert!(msg.contains("larger than 1 MiB"), "{msg}"),
        other => panic!("{other:?}"),
    }
    std::fs::write(&path, b"bones = [1.0]\n# \xff\xfe not UTF-8\n").unwrap();
    match read_chain_file(&path) {
        Err(Error::Input(msg)) => assert!(msg.contains("not UTF-8"), "{msg}"),
        other => panic!("{other:?}"),
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn lengths_and_coordinates_beyond_max_length_are_refused_at_their_line() {
    // Found by tests/chain/fuzz.rs: a base at (-1e300, 1.8e308, 1.9) was accepted and forward
    // kinematics put the end effector at infinity.
    for (text, line_and_field) in [
        (
            "bones = [1.0]\n[base]\ntranslation = [-1e300, 1.7976931348623157e308, 1.9]\n",
            "line 3, base.translation",
        ),
        ("bones = [1.0, 2e12]\n", "line 1, bones[1]"),
        (
            "bones = [1.0]\n[start]\nlengths = [1e13]\n",
            "line 3, start.lengths[0]",
        ),
        (
            "bones = [1.0]\n[start]\ntranslation = [0, 0, 5e12]\n",
            "line 3, start.translation",
        ),
    ] {
        let msg = input_error(text);
        assert!(
            msg.contains(line_and_field) && msg.contains("beyond 1e12 m"),
            "{msg}"
        );
    }
    parse_chain_toml("bones = [1e12]\n[base]\ntranslation = [-1e12, 0, 0]\n", "ok.toml").unwrap();
}
