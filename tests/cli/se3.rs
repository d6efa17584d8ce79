//! `so3anim se3` through the binary: the manifest of a run, and malformed poses refused with
//! exit code 2, an example of a good value and nothing written.

use crate::cli_support::{manifest, refused_data_only as refused, run_ok, scratch};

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
