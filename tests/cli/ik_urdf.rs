//! `so3anim ik --urdf` and pose targets through the binary: real arms (the KUKA iiwa and the Puma
//! 560 of tests/data/robots) reaching poses made by forward kinematics of known joint values,
//! the manifest's URDF and pose keys checked against the library's own forward kinematics and the
//! joints' limits, masks, CCD and FABRIK refused or left out with a warning, and bad input
//! refused with exit 2.

use crate::cli_support::{refused_data_only, scratch, so3anim, text};
use nalgebra::{Matrix3, Rotation3, Vector3};
use so3anim::chain::Chain;
use so3anim::chain::urdf::read_urdf_file;
use so3anim::so3::log;
use std::path::PathBuf;

fn robot(file: &str) -> String {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "tests", "data", "robots", file]
        .iter()
        .collect();
    p.to_string_lossy().into_owned()
}

const IIWA: &str = "lbr_iiwa_14_r820.urdf";
const PUMA: &str = "puma560_robot.urdf";

/// Runs `ik ARGS --data-only --quiet --out DIR`, which must succeed; its manifest and stderr.
fn run(name: &str, args: &[&str]) -> (serde_json::Value, String) {
    let dir = scratch(name);
    let d = dir.to_string_lossy().to_string();
    let mut full = vec!["ik"];
    full.extend(args);
    full.extend(["--data-only", "--quiet", "--out", &d]);
    let out = so3anim(&full);
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{full:?}: {stderr}");
    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).expect("manifest")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    (m, stderr)
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("an array")
        .iter()
        .map(|x| x.as_f64().expect("a number"))
        .collect()
}

fn matrix4(v: &serde_json::Value) -> [[f64; 4]; 4] {
    let rows: Vec<Vec<f64>> = v.as_array().unwrap().iter().map(numbers).collect();
    assert_eq!(rows.len(), 4);
    let mut m = [[0.0; 4]; 4];
    for (i, row) in rows.iter().enumerate() {
        assert_eq!(row.len(), 4);
        m[i].copy_from_slice(row);
    }
    m
}

/// The rotation and translation of a row-major 4x4 [R p; 0 1].
fn split(m: &[[f64; 4]; 4]) -> (Matrix3<f64>, Vector3<f64>) {
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    assert_eq!(m[3], [0.0, 0.0, 0.0, 1.0]);
    (r, Vector3::new(m[0][3], m[1][3], m[2][3]))
}

/// The tip pose of `chain` at the movable joints' `values` (the library's forward kinematics).
fn tip(chain: &Chain, values: &[f64]) -> (Rotation3<f64>, Vector3<f64>) {
    let config = chain
        .with_joint_values(&chain.rest_configuration(), values)
        .unwrap();
    let pose = chain.forward_kinematics(&config).unwrap();
    (pose.end_orientation(), pose.end_effector())
}

/// `--target-pose X,Y,Z/matrix:...` for a rotation and position.
fn pose_arg(r: &Rotation3<f64>, p: &Vector3<f64>) -> String {
    let m = r.matrix();
    let entries: Vec<String> = (0..3)
        .flat_map(|i| (0..3).map(move |j| format!("{:.17e}", m[(i, j)])))
        .collect();
    format!(
        "{:.17e},{:.17e},{:.17e}/matrix:{}",
        p.x,
        p.y,
        p.z,
        entries.join(",")
    )
}

/// Checks a solver's final state and every iteration of `m` against `chain`: the joint values
/// stay within the limits, `tip_pose` is the forward kinematics of `joint_values`, and the
/// errors are those of the tip pose against `target`.
fn check_states(m: &serde_json::Value, solver: &str, chain: &Chain, target: (Matrix3<f64>, Vector3<f64>)) {
    let s = &m["solvers"][solver];
    let mut states: Vec<&serde_json::Value> = s["iterations"].as_array().unwrap().iter().collect();
    states.push(&s["final"]);
    for state in states {
        let values = numbers(&state["joint_values"]);
        for (k, (v, limits)) in values.iter().zip(chain.joint_limits()).enumerate() {
            if let Some(l) = limits {
                assert!(l.contains(*v), "{solver}: joint {k} at {v} outside {l:?}");
            }
        }
        let (r, p) = tip(chain, &values);
        let (mr, mp) = split(&matrix4(&state["tip_pose"]));
        assert!((mr - r.matrix()).abs().max() < 1e-12, "{solver}: tip rotation");
        assert!((mp - p).norm() < 1e-12, "{solver}: tip position");
        let position_error = state["position_error"].as_f64().unwrap();
        assert!(((target.1 - p).norm() - position_error).abs() < 1e-12);
        let rt = Rotation3::from_matrix_unchecked(target.0);
        let angle = log(&(r.transpose() * rt)).norm();
        let orientation_error = state["orientation_error"].as_f64().unwrap();
        assert!(
            (angle - orientation_error).abs() < 1e-9,
            "{angle} vs {orientation_error}"
        );
    }
}

#[test]
fn the_iiwa_and_the_puma_reach_poses_made_from_known_joint_values() {
    // Joint values well inside the limits (the iiwa's are +-170, 120, 170, 120, 170, 120, 175 deg).
    let cases: [(&str, &str, Vec<f64>); 2] = [
        (IIWA, "urdf-iiwa", vec![0.4, 0.6, -0.3, -1.1, 0.5, 0.7, 0.2]),
        (PUMA, "urdf-puma", vec![0.3, -0.5, 0.4, 0.6, 0.8, -0.4]),
    ];
    for (file, name, values) in cases {
        let path = robot(file);
        let arm = read_urdf_file(path.as_ref(), None, None).unwrap();
        let (r, p) = tip(&arm.chain, &values);
        let pose = pose_arg(&r, &p);
        let (m, _) = run(
            name,
            &[
                "--urdf",
                &path,
                "--target-pose",
                &pose,
                "--solver",
                "newton,dls",
                "--max-iters",
                "200",
            ],
        );
        assert_eq!(m["urdf"]["file"], path.as_str());
        assert_eq!(m["urdf"]["robot"], arm.robot.as_str());
        assert_eq!(m["urdf"]["base"], arm.base_link.as_str());
        assert_eq!(m["urdf"]["tip"], arm.tip_link.as_str());
        let names: Vec<&str> = m["urdf"]["joint_names"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(names, arm.movable_joint_names());
        assert_eq!(names.len(), values.len());
        let (tr, tp) = split(&matrix4(&m["target_pose"]));
        assert!((tr - r.matrix()).abs().max() < 1e-15 && (tp - p).norm() < 1e-15);
        assert_eq!(m["mask"], serde_json::json!(["x", "y", "z", "rx", "ry", "rz"]));
        assert_eq!(m["orientation_weight"], 1.0);
        for solver in ["newton", "dls"] {
            let s = &m["solvers"][solver];
            assert_eq!(s["outcome"], "converged", "{file} {solver}: {}", s["label"]);
            assert!(s["final"]["position_error"].as_f64().unwrap() <= 1e-9);
            assert!(s["final"]["orientation_error"].as_f64().unwrap() <= 1e-9);
            check_states(&m, solver, &arm.chain, (*r.matrix(), p));
            let first = &s["iterations"][0];
            assert_eq!(
                first["joint_positions"].as_array().unwrap().len(),
                arm.joints.len() + 1
            );
        }
    }
}

#[test]
fn a_mask_leaves_the_roll_about_the_tool_axis_free() {
    let path = robot(IIWA);
    let arm = read_urdf_file(path.as_ref(), None, None).unwrap();
    let (r, p) = tip(&arm.chain, &[0.4, 0.6, -0.3, -1.1, 0.5, 0.7, 0.2]);
    // The same tool axis, rolled by 1 rad about it: only rz differs.
    let rolled = r * Rotation3::from_axis_angle(&Vector3::z_axis(), 1.0);
    let pose = pose_arg(&rolled, &p);
    let (m, _) = run(
        "urdf-mask",
        &[
            "--urdf",
            &path,
            "--target-pose",
            &pose,
            "--mask",
            "x,y,z,rx,ry",
            "--solver",
            "dls",
        ],
    );
    assert_eq!(m["mask"], serde_json::json!(["x", "y", "z", "rx", "ry"]));
    let s = &m["solvers"]["dls"];
    assert_eq!(s["outcome"], "converged", "{}", s["label"]);
    let f = &s["final"];
    assert!(f["rotation_residual"].as_f64().unwrap() <= 1e-9);
    let (tr, tp) = split(&matrix4(&f["tip_pose"]));
    assert!((tp - p).norm() <= 1e-9);
    // The tool's z axis is the target's; the roll about it is whatever the solve left.
    assert!((tr.column(2) - rolled.matrix().column(2)).norm() <= 1e-8);
    assert!(f["orientation_error"].as_f64().unwrap() > 1e-6);
    check_states(&m, "dls", &arm.chain, (*rolled.matrix(), p));
}

#[test]
fn a_lecture_chain_with_a_position_mask_leaves_the_height_free() {
    let (m, _) = run(
        "urdf-lecture-mask",
        &["--target", "1.2,0.9,5", "--mask", "x,y", "--solver", "newton"],
    );
    let f = &m["solvers"]["newton"]["final"];
    assert_eq!(m["solvers"]["newton"]["outcome"], "converged");
    assert!(f["residual"].as_f64().unwrap() <= 1e-9);
    let (_, tp) = split(&matrix4(&f["tip_pose"]));
    assert!((tp.x - 1.2).abs() <= 1e-9 && (tp.y - 0.9).abs() <= 1e-9);
    // z = 5 is out of reach of the 2.4 m chain: the whole error is the height left free.
    assert!(((f["position_error"].as_f64().unwrap()) - (5.0 - tp.z)).abs() < 1e-9);
    assert!(m.get("target_pose").is_none() && m.get("urdf").is_none());
    assert_eq!(m["mask"], serde_json::json!(["x", "y"]));
}

#[test]
fn ccd_and_fabrik_are_left_out_of_all_with_a_warning_and_fabrik_warns_on_hinges() {
    let path = robot(IIWA);
    let (m, stderr) = run(
        "urdf-all",
        &[
            "--urdf",
            &path,
            "--target-pose",
            "0.4,0.2,0.6/euler:180,0,0",
            "--solver",
            "all",
            "--max-iters",
            "5",
        ],
    );
    let solvers: Vec<&String> = m["solvers"].as_object().unwrap().keys().collect();
    assert_eq!(solvers, ["dls", "newton", "transpose"]);
    let warnings: Vec<&str> = m["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert_eq!(warnings.len(), 2, "{warnings:?}");
    for (w, solver) in warnings.iter().zip(["ccd", "fabrik"]) {
        assert!(
            w.contains(&format!("{solver} left out")) && w.contains("orientation"),
            "{w}"
        );
        assert!(stderr.contains(&format!("warning: {w}")), "{stderr}");
    }
    let (m, stderr) = run(
        "urdf-fabrik",
        &[
            "--urdf",
            &path,
            "--target",
            "0.4,0.2,0.6",
            "--solver",
            "fabrik",
            "--max-iters",
            "5",
        ],
    );
    let w = m["warnings"][0].as_str().unwrap();
    assert!(w.contains("hinges afterwards"), "{w}");
    assert!(stderr.contains(w));
    let (m, _) = run("urdf-plain", &["--target", "1.2,0.9,0.7", "--solver", "all"]);
    assert_eq!(m["warnings"], serde_json::json!([]));
    assert_eq!(m["solvers"].as_object().unwrap().len(), 5);
}

#[test]
fn bad_urdf_and_pose_input_is_refused_with_exit_2() {
    let iiwa = robot(IIWA);
    let pose = "0.4,0.2,0.6/euler:180,0,0";
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        (
            "ccd-pose",
            vec!["--urdf", &iiwa, "--target-pose", pose, "--solver", "ccd"],
            "--solver ccd: ccd cannot follow an orientation target",
        ),
        (
            "fabrik-mask",
            vec!["--target", "1,1,1", "--mask", "x,y", "--solver", "newton,fabrik"],
            "--solver fabrik: fabrik reaches whole positions",
        ),
        (
            "pose-no-slash",
            vec!["--target-pose", "0.4,0.2,0.6"],
            "separated by '/'",
        ),
        (
            "pose-two",
            vec!["--target-pose", "0.4,0.2/euler:0,0,0"],
            "expects 3 comma-separated numbers",
        ),
        (
            "pose-rot",
            vec!["--target-pose", "0.4,0.2,0.6/spin:1,2,3"],
            "--target-pose orientation",
        ),
        (
            "weight",
            vec!["--target-pose", pose, "--orientation-weight", "0"],
            "--orientation-weight 0",
        ),
        (
            "weight-nan",
            vec!["--target-pose", pose, "--orientation-weight", "NaN"],
            "--orientation-weight",
        ),
        (
            "mask-rot",
            vec!["--target", "1,1,1", "--mask", "x,rz"],
            "the target has no orientation",
        ),
        (
            "mask-word",
            vec!["--target-pose", pose, "--mask", "x,q"],
            "'q' is not an error component",
        ),
        (
            "mask-path",
            vec!["--target-path", "circle:1,0,0.5,0.5", "--mask", "x,y"],
            "cannot be used with",
        ),
        (
            "base-alone",
            vec!["--base", "link_1", "--target", "1,1,1"],
            "--urdf",
        ),
        (
            "urdf-bones",
            vec!["--urdf", &iiwa, "--bones", "1,1", "--target", "1,1,1"],
            "cannot be used with",
        ),
        (
            "tip-missing",
            vec!["--urdf", &iiwa, "--tip", "nope", "--target", "1,1,1"],
            "--tip link 'nope' is not in the file",
        ),
        (
            "start-count",
            vec!["--urdf", &iiwa, "--target", "1,1,1", "--start", "0,0"],
            "joint_a1, joint_a2",
        ),
        (
            "start-limit",
            vec!["--urdf", &iiwa, "--target", "1,1,1", "--start", "0,0,0,5,0,0,0"],
            "joint 'joint_a4' at 5 is outside its limits",
        ),
        (
            "urdf-missing",
            vec!["--urdf", "/nonexistent/arm.urdf", "--target", "1,1,1"],
            "cannot read URDF file",
        ),
    ];
    for (name, args, expect) in cases {
        let mut full = vec!["ik"];
        full.extend(args);
        refused_data_only(&format!("urdf-bad-{name}"), &full, expect);
    }
}
