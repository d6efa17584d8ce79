//! `so3anim gimbal` through the binary: typed Euler angles kept as typed, other ROTs converted to
//! their canonical triple (and said so in the manifest), and malformed values refused with
//! exit code 2 and nothing written.

use crate::cli_support::{manifest, refused_data_only as refused, run_ok, scratch};

#[test]
fn typed_angles_stay_as_typed_and_the_lock_frame_is_recorded() {
    let dir = scratch("gimbal-typed");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "gimbal",
        "--from",
        "euler:0,0,90",
        "--to",
        "euler:90,180,0",
        "--frames",
        "5",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["mode"], "gimbal");
    assert_eq!(m["to"]["euler_deg"], serde_json::json!([90.0, 180.0, 0.0]));
    assert!(m["to"].get("converted_from").is_none());
    assert_eq!(m["lock_frames"], serde_json::json!([2]));
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 5);
    assert_eq!(frames[2]["euler_deg"], serde_json::json!([45.0, 90.0, 45.0]));
    assert_eq!(frames[2]["gimbal_locked"], true);
    for key in [
        "rotation",
        "euler_rate_singular_values",
        "ring_axes",
        "ghosts",
        "topology",
    ] {
        assert!(frames[1].get(key).is_some(), "frame lacks {key}");
    }
    for axis in ["outer", "middle", "inner"] {
        assert_eq!(frames[1]["ring_axes"][axis].as_array().map(Vec::len), Some(3));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_non_euler_rot_is_converted_to_its_canonical_triple() {
    let dir = scratch("gimbal-converted");
    let d = dir.to_string_lossy().into_owned();
    run_ok(&[
        "gimbal",
        "--from",
        "euler:10,20,30",
        "--to",
        "axis-angle:0,1,0,90",
        "--frames",
        "3",
        "--data-only",
        "--quiet",
        "--out",
        &d,
    ]);
    let m = manifest(&dir);
    assert_eq!(m["to"]["converted_from"], "axis-angle:0,1,0,90");
    let e: Vec<f64> = m["to"]["euler_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    // 90 deg about y is the lock itself; the canonical triple puts gamma = 0 there.
    assert!(
        e[0].abs() < 1e-9 && (e[1] - 90.0).abs() < 1e-9 && e[2] == 0.0,
        "{e:?}"
    );
    assert_eq!(m["lock_frames"], serde_json::json!([2]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn malformed_ends_are_refused() {
    let with = |from: &'static str, to: &'static str| ["gimbal", "--from", from, "--to", to];
    refused("gimbal-two", &with("euler:1,2", "euler:0,0,0"), "--from");
    refused("gimbal-nan", &with("euler:0,0,0", "euler:0,nan,0"), "--to");
    refused(
        "gimbal-kind",
        &with("eulr:0,0,0", "euler:0,0,0"),
        "unknown rotation kind",
    );
    refused("gimbal-quat", &with("euler:0,0,0", "quat:0,0,0,0"), "--to");
    refused(
        "gimbal-matrix",
        &with("matrix:1,0,0,0,2,0,0,0,1", "euler:0,0,0"),
        "--project",
    );
    refused(
        "gimbal-frames",
        &[
            "gimbal",
            "--from",
            "euler:0,0,0",
            "--to",
            "euler:0,0,0",
            "--frames",
            "0",
        ],
        "--frames 0",
    );
    refused("gimbal-missing", &["gimbal", "--from", "euler:0,0,0"], "--to");
}
