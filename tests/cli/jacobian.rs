//! `so3anim jacobian` through the binary: the manifest of a run, and bad values (`--joint` out of
//! range, a zero or malformed `--axis`, malformed bones or starts) refused with exit code 2, an
//! example of a good value and nothing written.

use crate::cli_support::{fresh_dir, manifest, refused_data_only as refused, run_ok, scratch};

#[test]
fn a_run_writes_the_three_jacobians_per_frame() {
    let dir = scratch("jacobian-run");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "jacobian",
        "--bones",
        "1,0.5",
        "--joint",
        "0",
        "--axis",
        "0,0,2",
        "--frames",
        "3",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["mode"], "jacobian");
    assert_eq!(m["joint"], 0);
    assert_eq!(m["axis"], serde_json::json!([0.0, 0.0, 1.0]));
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 3);
    for f in frames {
        for kind in ["exact", "lecture", "numeric"] {
            let rows = f["jacobian"][kind].as_array().unwrap();
            assert_eq!(rows.len(), 3, "{kind}");
            assert!(rows.iter().all(|r| r.as_array().unwrap().len() == 6), "{kind}");
        }
        assert_eq!(f["bones"], serde_json::json!([1.0, 0.5]));
    }
    assert_eq!(frames[0]["lecture_relative_error"], 0.0);
    // About z from the rest pose (along x), the chain stays in the xy plane: the lecture's
    // columns of joint 0 differ from the exact ones (z is along omega, x and y are not).
    assert!(frames[2]["lecture_relative_error"].as_f64().unwrap() > 0.1);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_values_are_refused_with_an_example() {
    for (k, (args, expect, example)) in [
        (
            vec!["--joint", "3"],
            "--joint 3: the chain has joints 0 to 2",
            "--joint 1",
        ),
        (
            vec!["--joint", "-1"],
            "--joint -1: the chain has joints 0 to 2",
            "--joint 1",
        ),
        (
            vec!["--axis", "0,0,0"],
            "the zero vector has no direction",
            "--axis 0,0.6,0.8",
        ),
        (
            vec!["--axis", "1,2"],
            "expects 3 comma-separated numbers, got 2",
            "--axis 0,0.6,0.8",
        ),
        (
            vec!["--axis", "1,nan,0"],
            "is not a finite number",
            "--axis 0,0.6,0.8",
        ),
        (
            vec!["--axis", "1e400,0,0"],
            "is not a finite number",
            "--axis 0,0.6,0.8",
        ),
        (vec!["--bones", "1,-2"], "--bones", "1"),
        (vec!["--bones", "1,x"], "--bones", "--bones 1.0,0.8,0.6"),
        (
            vec!["--start", "euler:0,0,30"],
            "1 rotations given for 3 joints",
            "--start euler:",
        ),
    ]
    .into_iter()
    .enumerate()
    {
        let mut full = vec!["jacobian"];
        full.extend(args.iter().copied());
        let message = refused(&format!("jacobian-bad-{k}"), &full, expect);
        assert!(message.contains(example), "{args:?}: {message}");
    }
}

#[test]
fn a_null_space_run_keeps_the_tip_and_records_the_residual() {
    let dir = scratch("jacobian-null-run");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "jacobian",
        "--null-space",
        "--start",
        "euler:0,0,0/euler:0,0,60/euler:0,-40,0",
        "--frames",
        "5",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["mode"], "jacobian-null-space");
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 5);
    let p0 = &m["target"];
    for f in frames {
        assert!(f["residual"].as_f64().unwrap() < 1e-12);
        for c in 0..3 {
            let d = f["end_effector"][c].as_f64().unwrap() - p0[c].as_f64().unwrap();
            assert!(d.abs() < 1e-12);
        }
    }
    assert_ne!(frames[0]["joint_rotations"], frames[4]["joint_rotations"]);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_wanted_motion_outside_the_null_space_is_refused() {
    // One bone along x: the tip stays only while the joint turns about x; about z it cannot.
    let message = refused(
        "jacobian-null-none",
        &["jacobian", "--null-space", "--bones", "1", "--axis", "0,0,1"],
        "has no part in the null space",
    );
    assert!(message.contains("--axis"), "{message}");
}

#[test]
fn a_hinge_joint_is_refused_as_the_growing_joint() {
    let dir = fresh_dir("jacobian-hinge");
    let file = dir.join("chain.toml");
    std::fs::write(
        &file,
        "bones = [1.0, 0.5]\njoints = [\"ball\", { hinge = [0, 0, 1] }]\n",
    )
    .unwrap();
    let path = file.to_string_lossy().into_owned();
    let message = refused(
        "jacobian-hinge-run",
        &["jacobian", "--chain", &path, "--joint", "1"],
        "that joint is a hinge joint",
    );
    assert!(message.contains("--joint 0"), "{message}");
    let _ = std::fs::remove_dir_all(&dir);
}
