//! The command line's answers to bad input: exit code 2, a message that says what was wrong
//! and how to fix it, no panic, and nothing written.

use crate::cli_support::{assert_refused, refused_data_only, run_ok, scratch, so3anim};

/// Runs a command that must be refused (see [`refused_data_only`], the scratch folder named after
/// the arguments); returns its stderr.
fn refused(args: &[&str], expect_in_message: &str) -> String {
    let name = args
        .join("_")
        .replace(['/', ':', ','], "-")
        .chars()
        .take(40)
        .collect::<String>();
    refused_data_only(&name, args, expect_in_message)
}

/// An interpolation that is fine in itself: a quarter turn about z.
const QUARTER_TURN: [&str; 5] = ["interp", "--from", "euler:0,0,0", "--to", "euler:0,0,90"];

#[test]
fn malformed_rotations_are_refused_with_the_reason() {
    for (from, to, expect) in [
        ("euler:10,20", "euler:0,0,0", "expects 3 comma-separated numbers"),
        ("quat:0,0,0,0", "euler:0,0,0", "quat"),
        ("euler:0,0,0", "spin:1,2,3", "unknown rotation kind"),
        ("euler:0,nan,0", "euler:0,0,0", "not a finite number"),
        ("axis-angle:0,0,0,90", "euler:0,0,0", "axis is zero"),
    ] {
        refused(&["interp", "--from", from, "--to", to], expect);
    }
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
    run_ok(&[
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
    assert!(dir.join("manifest.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_frame_counts_sizes_and_methods_are_refused() {
    let with = |extra: &[&'static str]| -> Vec<&'static str> { [QUARTER_TURN.as_slice(), extra].concat() };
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
    let out = so3anim(&[QUARTER_TURN.as_slice(), &["--data-only", "--out", &t]].concat());
    assert_refused(&out, &"--out under a file", "--out");
    let _ = std::fs::remove_file(&file);
}

#[test]
fn an_adapter_that_does_not_exist_is_an_environment_error_listing_the_choices() {
    let dir = scratch("adapter");
    let d = dir.to_string_lossy().to_string();
    let options = [
        "--frames",
        "2",
        "--size",
        "640x360",
        "--adapter",
        "no-such-gpu-anywhere",
        "--out",
        &d,
    ];
    let out = so3anim(&[QUARTER_TURN.as_slice(), &options].concat());
    let stderr = assert_refused(&out, &"--adapter no-such-gpu-anywhere", "no-such-gpu-anywhere");
    assert!(
        stderr.contains("adapters seen"),
        "the message should list the adapters to choose from: {stderr}"
    );
    assert!(!dir.join("frame_0000.png").exists() && !dir.join("manifest.json").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
