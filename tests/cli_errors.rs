//! The command line's answers to bad input: exit code 2, a message that says what was wrong
//! and how to fix it, no panic, and nothing written.

use std::path::PathBuf;
use std::process::{Command, Output};

fn so3anim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_so3anim"))
        .args(args)
        .env("XDG_RUNTIME_DIR", "/tmp")
        .output()
        .expect("the binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("so3anim-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Runs a command that must be refused; returns its stderr after the common checks.
fn refused(args: &[&str], expect_in_message: &str) -> String {
    let out_dir = scratch(
        &args
            .join("_")
            .replace(['/', ':', ','], "-")
            .chars()
            .take(40)
            .collect::<String>(),
    );
    let mut full: Vec<&str> = args.to_vec();
    let dir = out_dir.to_string_lossy().to_string();
    full.extend(["--out", &dir, "--data-only"]);
    let out = so3anim(&full);
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(
        out.status.code(),
        Some(2),
        "{args:?} should exit 2; stderr: {stderr}"
    );
    assert!(
        stderr.contains(expect_in_message),
        "{args:?}: message {stderr:?} lacks {expect_in_message:?}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("internal error"),
        "{stderr}"
    );
    assert!(
        !out_dir.join("manifest.json").exists(),
        "{args:?} left a manifest behind"
    );
    stderr
}

#[test]
fn malformed_rotations_are_refused_with_the_reason() {
    refused(
        &["interp", "--from", "euler:10,20", "--to", "euler:0,0,0"],
        "expects 3 comma-separated numbers",
    );
    refused(
        &["interp", "--from", "quat:0,0,0,0", "--to", "euler:0,0,0"],
        "quat",
    );
    refused(
        &["interp", "--from", "euler:0,0,0", "--to", "spin:1,2,3"],
        "unknown rotation kind",
    );
    refused(
        &["interp", "--from", "euler:0,nan,0", "--to", "euler:0,0,0"],
        "not a finite number",
    );
    refused(
        &["interp", "--from", "axis-angle:0,0,0,90", "--to", "euler:0,0,0"],
        "axis is zero",
    );
}

#[test]
fn a_non_rotation_matrix_says_how_far_from_orthogonal_and_project_accepts_it() {
    let msg = refused(
        &[
            "interp",
            "--from",
            "matrix:1,0,0,0,2,0,0,0,1",
            "--to",
            "euler:0,0,0",
        ],
        "||M^T M - I||_F",
    );
    assert!(msg.contains("--project"), "{msg}");
    refused(
        &[
            "interp",
            "--from",
            "matrix:1,0,0,0,0,0,0,0,0",
            "--to",
            "euler:0,0,0",
            "--project",
        ],
        "rank below 2",
    );
    let dir = scratch("project-ok");
    let d = dir.to_string_lossy().to_string();
    let out = so3anim(&[
        "interp",
        "--from",
        "matrix:1,0,0,0,2,0,0,0,1",
        "--to",
        "euler:0,0,90",
        "--project",
        "--data-only",
        "--quiet",
        "--frames",
        "3",
        "--out",
        &d,
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.join("manifest.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_frame_counts_sizes_and_methods_are_refused() {
    let base = ["interp", "--from", "euler:0,0,0", "--to", "euler:0,0,90"];
    let with = |extra: &[&'static str]| -> Vec<&'static str> {
        base.iter().copied().chain(extra.iter().copied()).collect()
    };
    refused(&with(&["--frames", "0"]), "--frames 0");
    refused(&with(&["--size", "0x0"]), "--size 0x0");
    refused(&with(&["--size", "1280by720"]), "WIDTHxHEIGHT");
    refused(&with(&["--size", "100000x720"]), "16384");
    refused(&with(&["--methods", "slerp,bogus"]), "bogus");
    refused(&with(&["--methods", "slerp,slerp"]), "twice");
}

#[test]
fn an_output_folder_that_cannot_be_created_is_an_environment_error() {
    let file = scratch("not-a-dir");
    std::fs::write(&file, b"a file, not a folder").unwrap();
    let target = file.join("sub");
    let t = target.to_string_lossy().to_string();
    let out = so3anim(&[
        "interp",
        "--from",
        "euler:0,0,0",
        "--to",
        "euler:0,0,90",
        "--data-only",
        "--out",
        &t,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("--out"), "{stderr}");
    let _ = std::fs::remove_file(&file);
}

#[test]
fn an_adapter_that_does_not_exist_is_an_environment_error_listing_the_choices() {
    let dir = scratch("adapter");
    let d = dir.to_string_lossy().to_string();
    let out = so3anim(&[
        "interp",
        "--from",
        "euler:0,0,0",
        "--to",
        "euler:0,0,90",
        "--frames",
        "2",
        "--size",
        "640x360",
        "--adapter",
        "no-such-gpu-anywhere",
        "--out",
        &d,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("no-such-gpu-anywhere"), "{stderr}");
    assert!(
        stderr.contains("adapters seen"),
        "the message should list the adapters to choose from: {stderr}"
    );
    assert!(!dir.join("frame_0000.png").exists() && !dir.join("manifest.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
