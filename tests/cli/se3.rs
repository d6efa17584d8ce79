//! `so3anim se3` through the binary: the manifest of a run, and malformed poses refused with
//! exit code 2, an example of a good value and nothing written.

use crate::cli_support::{assert_refused, manifest, refused_data_only as refused, run_ok, scratch, so3anim};

#[test]
fn a_run_writes_both_paths_and_the_screw() {
    let dir = scratch("se3-run");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "se3",
        "--to",
        "axis-angle:0,0,1,120@1,0.5,0",
        "--frames",
        "4",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["mode"], "se3");
    assert_eq!(m["from_given"], "rotvec:0,0,0@0,0,0");
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 4);
    assert_eq!(frames[0]["poses"]["screw"], frames[0]["poses"]["lecture"]);
    assert!(frames[1]["distance"].as_f64().unwrap() > 0.05);
    // 120 deg about z with a translation across the axis: pitch 0, a vertical axis.
    assert!(m["pitch"].as_f64().unwrap().abs() < 1e-12);
    let dir_z = m["screw_axis"]["direction"][2].as_f64().unwrap();
    assert!((dir_z - 1.0).abs() < 1e-12);
    assert!((m["angle"].as_f64().unwrap() - 120f64.to_radians()).abs() < 1e-12);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_poses_are_refused_with_an_example() {
    let example = "axis-angle:0,0,1,120@1,0.5,0";
    for (k, (pose, expect)) in [
        ("axis-angle:0,0,1,120", "is not a pose: give ROT@X,Y,Z"),
        (
            "axis-angle:0,0,1,120@1,2",
            "expects 3 comma-separated numbers, got 2",
        ),
        ("axis-angle:0,0,1,120@1,nan,0", "is not a finite number"),
        ("axis-angle:0,0,1,120@1e400,0,0", "is not a finite number"),
        ("axis-angle:0,0,1,120@1e7,0,0", "is beyond ±1e6"),
        ("axis-angle:0,0,0,120@1,0,0", "the axis is zero"),
        ("spin:1@1,0,0", "unknown rotation kind"),
        ("axis-angle:0,0,1,nan@1,0,0", "is not a finite number"),
    ]
    .into_iter()
    .enumerate()
    {
        let message = refused(&format!("se3-bad-{k}"), &["se3", "--to", pose], expect);
        assert!(message.contains(example), "{pose}: {message}");
        assert!(message.contains("--to"), "{pose}: {message}");
    }
    let message = refused("se3-bad-from", &["se3", "--from", "@", "--to", example], "--from");
    assert!(message.contains(example), "{message}");
    let message = refused("se3-no-to", &["se3"], "se3 needs --to POSE");
    assert!(message.contains(example), "{message}");
}

#[test]
fn compose_writes_both_orders_and_refuses_bad_twists() {
    let dir = scratch("se3-compose");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "se3",
        "--compose",
        "0,0,1.5708,1,0,0",
        "1.5708,0,0,0.6,0,0",
        "--point",
        "0.6,0.3,0.2",
        "--frames",
        "3",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["mode"], "se3-compose");
    let typed: f64 = "1.5708".parse().unwrap();
    assert_eq!(m["xi1"], serde_json::json!([0.0, 0.0, typed, 1.0, 0.0, 0.0]));
    assert_eq!(m["points"]["p"], serde_json::json!([0.6, 0.3, 0.2]));
    let _ = std::fs::remove_dir_all(&dir);
    let example = "0,0,1.5708,1,0,0";
    for (k, (xi, expect)) in [
        ("0,0,1.5708,1,0", "expects 6 comma-separated numbers, got 5"),
        ("0,0,nan,1,0,0", "is not a finite number"),
        ("0,0,100,1,0,0", "beyond two turns"),
        ("0,0,1,1e7,0,0", "is beyond ±1e6"),
    ]
    .into_iter()
    .enumerate()
    {
        let message = refused(
            &format!("se3-compose-bad-{k}"),
            &["se3", "--compose", xi, "1,0,0,0,0,0"],
            expect,
        );
        assert!(
            message.contains(example) && message.contains("XI1"),
            "{xi}: {message}"
        );
    }
    refused(
        "se3-compose-point",
        &["se3", "--compose", example, example, "--point", "1,2"],
        "--point",
    );
    // One twist: clap asks for two (a run that gave --out after it would take --out as XI2 and
    // refuse it as a twist: negative twists need hyphens allowed).
    let one = ["se3", "--compose", example];
    assert_refused(&so3anim(&one), &one, "--compose");
    refused(
        "se3-compose-and-to",
        &["se3", "--compose", example, example, "--to", "rotvec:0,0,0@1,0,0"],
        "--to",
    );
}
