//! The command line's answers to bad input: exit code 2, a message that says what was wrong
//! and how to fix it, no panic, and nothing written.

use crate::cli_support::{assert_refused, refused_data_only, run_ok, scratch, so3anim};

/// Runs a command that must be refused (see [`refused_data_only`], the scratch folder named after
/// the arguments: their start and a hash of all of them, so that two commands sharing a long
/// start get folders of their own); returns its stderr.
fn refused(args: &[&str], expect_in_message: &str) -> String {
    use std::hash::{Hash, Hasher};
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    args.hash(&mut hasher);
    let start = args
        .join("_")
        .replace(['/', ':', ','], "-")
        .chars()
        .take(40)
        .collect::<String>();
    refused_data_only(
        &format!("{start}-{:016x}", hasher.finish()),
        args,
        expect_in_message,
    )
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

/// Typed Euler angles are interpolated as typed, so a huge one would spin the Euler panel through
/// 1e300 degrees (the fuzzer's find: an infinite speed). Beyond ten turns it is refused, with the
/// way out; without the Euler method the angle only names a rotation and is accepted.
#[test]
fn typed_euler_angles_beyond_ten_turns_are_refused_for_the_euler_method() {
    let msg = refused(
        &["interp", "--from", "euler:0,0,1e300", "--to", "euler:0,0,0"],
        "as typed",
    );
    assert!(msg.contains("±3600") && msg.contains("axis-angle:"), "{msg}");
    refused(
        &["interp", "--from", "euler:0,0,0", "--to", "euler:3600.5,0,0"],
        "--to euler:3600.5,0,0",
    );
    let dir = scratch("typed-euler-without-euler-method");
    let d = dir.to_string_lossy().to_string();
    run_ok(&[
        "interp",
        "--from",
        "euler:0,0,1e300",
        "--to",
        "euler:0,0,0",
        "--methods",
        "slerp,nlerp",
        "--data-only",
        "--quiet",
        "--frames",
        "2",
        "--out",
        &d,
    ]);
    run_ok(&[
        "interp",
        "--from",
        "euler:0,0,3600",
        "--to",
        "euler:0,0,0",
        "--data-only",
        "--quiet",
        "--frames",
        "2",
        "--out",
        &d,
    ]);
    let _ = std::fs::remove_dir_all(&dir);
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

/// The largest difference between a manifest's row-major 3x3 `value` and `expected`.
fn matrix_distance(value: &serde_json::Value, expected: [[f64; 3]; 3]) -> f64 {
    let mut worst = 0.0_f64;
    for (i, row) in expected.iter().enumerate() {
        for (j, e) in row.iter().enumerate() {
            let v = value[i][j].as_f64().unwrap_or(f64::NAN);
            worst = worst
                .max((v - e).abs())
                .max(if v.is_nan() { f64::INFINITY } else { 0.0 });
        }
    }
    worst
}

/// Rx(90 deg), the rotation of the quaternion (1, 1, 0, 0) / sqrt(2), row-major.
const QUARTER_TURN_X: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];

/// Runs `args --out DIR --data-only --quiet` (DIR the scratch folder `name`), which must succeed;
/// returns its stdout and its manifest.
fn data_only(name: &str, args: &[&str]) -> (String, serde_json::Value) {
    let dir = scratch(name);
    let d = dir.to_string_lossy().into_owned();
    let out = run_ok(&[args, &["--out", &d, "--data-only", "--quiet"]].concat());
    let manifest = crate::cli_support::manifest(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    (crate::cli_support::text(&out.stdout), manifest)
}

#[test]
fn huge_quaternions_are_the_rotation_of_their_direction_in_every_command() {
    // |q|^2 overflowed: metrics printed a half turn from the identity to quat:2e154,0,0,0 and
    // wrote a zero matrix as `to`.
    let (stdout, m) = data_only(
        "huge-quat-metrics",
        &["metrics", "--from", "euler:0,0,0", "--to", "quat:2e154,0,0,0"],
    );
    assert!(
        stdout.contains("geodesic             0.000000000 rad"),
        "{stdout}"
    );
    let identity = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(matrix_distance(&m["to"], identity) < 1e-15, "{}", m["to"]);
    // interp rendered zero matrices from quat:1e300,1e300,0,0.
    let (_, m) = data_only(
        "huge-quat-interp",
        &[
            "interp",
            "--from",
            "quat:1e300,1e300,0,0",
            "--to",
            "euler:0,0,90",
            "--frames",
            "3",
        ],
    );
    let first = &m["frames"][0]["rotations"]["slerp"];
    assert!(matrix_distance(first, QUARTER_TURN_X) < 1e-15, "{first}");
    // ik turned joint 0 into Rx(pi) instead of Rx(90 deg).
    let (_, m) = data_only(
        "huge-quat-ik",
        &[
            "ik",
            "--target",
            "1,1,1",
            "--start",
            "quat:1e300,1e300,0,0/euler:0,0,0/euler:0,0,0",
        ],
    );
    let joint0 = &m["solvers"]["newton"]["iterations"][0]["joint_rotations"][0];
    let w: Vec<f64> = (0..3).map(|i| joint0[i].as_f64().unwrap()).collect();
    assert!(
        (w[0] - std::f64::consts::FRAC_PI_2).abs() < 1e-12 && w[1] == 0.0 && w[2] == 0.0,
        "{joint0}"
    );
    // mean blamed the samples for a truth of zeros.
    let (_, m) = data_only(
        "huge-quat-mean",
        &["mean", "--truth", "quat:1e300,1e300,0,0", "--samples", "5"],
    );
    assert!(
        matrix_distance(&m["truth"], QUARTER_TURN_X) < 1e-15,
        "{}",
        m["truth"]
    );
}

#[test]
fn an_endless_or_huge_chain_file_is_refused_after_a_bounded_read() {
    // --chain /dev/zero grew to 12 GB in 10 s.
    let started = std::time::Instant::now();
    let msg = refused(
        &["ik", "--target", "1,1,1", "--chain", "/dev/zero"],
        "larger than 1 MiB",
    );
    assert!(msg.contains("/dev/zero"), "{msg}");
    assert!(
        started.elapsed().as_secs() < 20,
        "reading took {:?}",
        started.elapsed()
    );
    let dir = crate::cli_support::fresh_dir("big-chain");
    let big = dir.join("big.toml");
    let mut text = String::from("bones = [1.0]\n");
    while text.len() <= 1 << 20 {
        text.push_str("# a comment line to make the file long\n");
    }
    std::fs::write(&big, text).unwrap();
    refused(
        &["ik", "--target", "1,1,1", "--chain", &big.to_string_lossy()],
        "larger than 1 MiB",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_chain_file_angle_too_large_is_refused_at_its_line() {
    // Both reached the manifest writer ("refusing to write JSON with a non-finite number").
    let dir = crate::cli_support::fresh_dir("chain-angles");
    for (name, text, line) in [
        (
            "rotvec.toml",
            "bones = [1.0, 0.8, 0.6]\n[start]\nrotations = [[1e300, 0, 0.3], [0, 0, 0], [0, 0, 0]]\n",
            "line 3, start.rotations[0]",
        ),
        (
            "hinge.toml",
            "bones = [1.0, 0.8, 0.6]\njoints = [\"ball\", { hinge = [0.0, 0.0, 1.0] }, \"ball\"]\n\
             [start]\nrotations = [[0, 0, 0.3], 1e300, [0, 0, 0]]\n",
            "line 4, start.rotations[1]",
        ),
    ] {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        let msg = refused(
            &["ik", "--target", "1,1,1", "--chain", &path.to_string_lossy()],
            line,
        );
        assert!(
            msg.contains("modulo a full turn") && !msg.contains("bug"),
            "{msg}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn negative_numbers_after_a_space_get_the_programs_range_message() {
    // These got clap's "unexpected argument '-1' found".
    for (args, expect) in [
        (
            vec![
                "winding",
                "--from",
                "euler:0,0,0",
                "--to",
                "euler:0,0,1",
                "--turns",
                "-1",
            ],
            "--turns -1: give extra passes from 0 to 20",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--frames", "-1"]].concat(),
            "--frames -1: give a frame count from 1",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--msaa", "-4"]].concat(),
            "--msaa -4: give 1 or 4",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--font-scale", "0"]].concat(),
            "--font-scale 0: give a factor from 0.5 to 3",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--font-scale", "-1.5"]].concat(),
            "--font-scale -1.5: give a factor from 0.5 to 3",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--font-scale", "NaN"]].concat(),
            "--font-scale NaN: give a factor from 0.5 to 3",
        ),
        (
            vec!["--font-scale", "3.5"],
            "--font-scale 3.5: give a factor from 0.5 to 3",
        ),
        (
            [QUARTER_TURN.as_slice(), &["--size", "-64x64"]].concat(),
            "--size -64x64: each side must be from 64",
        ),
        (
            vec!["ik", "--bones", "-1,1,1", "--target", "1,1,1"],
            "bone 0 has length -1",
        ),
        (
            vec!["ik", "--target", "1,1,1", "--tol", "-1"],
            "--tol -1: give a finite tolerance",
        ),
        (
            vec!["ik", "--target", "1,1,1", "--max-iters", "-3"],
            "--max-iters -3: give a number of iterations from 1",
        ),
        (
            vec!["ik", "--target", "1,1,1", "--substeps", "-2"],
            "--substeps -2: give a number of in-between frames",
        ),
        (
            vec!["mean", "--truth", "euler:0,0,0", "--samples", "-5"],
            "--samples -5: give a number of estimates",
        ),
        (
            vec!["mean", "--truth", "euler:0,0,0", "--outliers", "-1"],
            "--outliers -1: give from 0 to --samples 40",
        ),
        (
            vec!["mean", "--truth", "euler:0,0,0", "--seed", "-7"],
            "--seed -7: give a whole number from 0",
        ),
    ] {
        refused(&args, expect);
    }
    for (args, expect) in [
        (
            vec!["compare", "a.png", "b.png", "--block", "-1"],
            "--block -1: give a block size",
        ),
        (
            vec!["compare", "a.png", "b.png", "--max-channel-delta", "-1"],
            "--max-channel-delta -1: give a channel difference",
        ),
        (
            vec!["bench", "ik", "--frames", "-1"],
            "--frames -1: give benchmark frames",
        ),
    ] {
        assert_refused(&so3anim(&args), &args, expect);
    }
}

#[test]
fn compare_and_bench_take_only_their_own_options() {
    // compare accepted and ignored --size 1x1 --msaa 3 --frames 0 --out /proc/x (exit 0).
    let golden = "tests/golden/interp_640x360.png";
    for extra in [
        ["--size", "1x1"],
        ["--msaa", "3"],
        ["--frames", "0"],
        ["--out", "/proc/x"],
    ] {
        let args = [&["compare", golden, golden], extra.as_slice()].concat();
        assert_refused(
            &so3anim(&args),
            &args,
            &format!("unexpected argument '{}'", extra[0]),
        );
        let before = [extra.as_slice(), &["compare", golden, golden]].concat();
        assert_refused(&so3anim(&before), &before, "cannot be used with");
    }
    // bench takes --size and --msaa for `bench render` only.
    for option in [["--size", "640x360"], ["--msaa", "4"]] {
        for what in ["mean", "ik"] {
            let args = [&["bench", what], option.as_slice()].concat();
            let expect = format!("{} belongs to `so3anim bench render`", option[0]);
            assert_refused(&so3anim(&args), &args, &expect);
        }
    }
    let args = ["bench", "render", "--msaa", "2"];
    assert_refused(&so3anim(&args), &args, "--msaa 2: give 1 or 4 samples");
    let args = ["bench", "render", "--size", "0x720"];
    assert_refused(&so3anim(&args), &args, "--size");
    // The rendering commands still take them.
    let dir = scratch("own-options");
    let d = dir.to_string_lossy().into_owned();
    run_ok(
        &[
            QUARTER_TURN.as_slice(),
            &["--frames", "2", "--msaa", "1", "--data-only", "--out", &d],
        ]
        .concat(),
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn messages_quote_vectors_once_bracketed_and_huge_numbers_short() {
    let dir = crate::cli_support::fresh_dir("quoting");
    let path = dir.join("zero-hinge.toml");
    std::fs::write(&path, "bones = [1.0]\njoints = [{ hinge = [0.0, 0.0, 0.0] }]\n").unwrap();
    let msg = refused(
        &["ik", "--target", "1,1,1", "--chain", &path.to_string_lossy()],
        "hinge axis [0, 0, 0] cannot",
    );
    assert!(!msg.contains("[["), "{msg}");
    // A long axis is a direction now; a huge tolerance or noise is quoted in a few characters.
    let (_, m) = data_only(
        "long-axis",
        &[
            "metrics",
            "--from",
            "euler:0,0,0",
            "--to",
            "axis-angle:1e200,0,0,90",
        ],
    );
    assert!(matrix_distance(&m["to"], QUARTER_TURN_X) < 1e-15, "{}", m["to"]);
    for (args, expect) in [
        (
            vec!["ik", "--target", "1,1,1", "--tol", "1e-300"],
            "--tol 1e-300:",
        ),
        (
            vec!["mean", "--truth", "euler:0,0,0", "--noise", "-1e300"],
            "--noise -1e300:",
        ),
        (
            vec!["mean", "--truth", "euler:0,0,0", "--sweep", "1e300"],
            "--sweep 1e300:",
        ),
        (
            vec!["interp", "--from", "rotvec:1e300,0,0", "--to", "euler:0,0,0"],
            "rotvec [1e300, 0, 0]",
        ),
    ] {
        let msg = refused(&args, expect);
        assert!(msg.len() < 300, "{msg}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_size_too_small_for_a_layout_prints_nothing_and_leaves_no_folder() {
    // metrics printed its distances and then exited 2 for the --size; the gallery rendered interp
    // completely before failing at winding and left an empty winding/.
    let dir = scratch("layout-too-small");
    let d = dir.to_string_lossy().into_owned();
    let args = [
        "metrics",
        "--from",
        "euler:0,0,0",
        "--to",
        "euler:0,0,90",
        "--size",
        "64x64",
        "--out",
        &d,
    ];
    let out = so3anim(&args);
    assert_refused(&out, &args, "--size 64x64");
    assert!(out.stdout.is_empty(), "{}", crate::cli_support::text(&out.stdout));
    assert!(!dir.exists(), "a refused run left its folder");
    for size in ["64x64", "320x180"] {
        let args = ["--size", size, "--quiet", "--out", &d];
        let out = so3anim(&args);
        if out.status.success() {
            continue; // every example fits at this size (the layouts may grow to it)
        }
        assert_refused(&out, &args, "the gallery's");
        assert!(
            !dir.exists(),
            "--size {size}: the gallery wrote {:?}",
            std::fs::read_dir(&dir).map(|r| r.count())
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--views` takes sphere, ball and quaternion: an unknown name is refused with the list of
/// views, a repeat and an empty list with what to give, for interp and winding alike.
#[test]
fn unknown_views_are_refused_with_the_list_of_views() {
    for command in [
        &QUARTER_TURN[..],
        &["winding", "--from", "euler:0,0,0", "--to", "euler:0,0,90"],
    ] {
        let with = |views: &'static str| [command, &["--views", views]].concat();
        let msg = refused(&with("sphere,cube"), "unknown view 'cube'");
        assert!(msg.contains("valid views are sphere, ball, quaternion"), "{msg}");
        refused(&with("ball,ball"), "--views: ball is listed twice");
        refused(
            &with(","),
            "--views: give at least one view of sphere, ball, quaternion",
        );
    }
}

/// The views chosen are in the manifest, in the order given (default: sphere, ball).
#[test]
fn the_manifest_names_the_views_drawn() {
    for (views, expected) in [
        (None, vec!["sphere", "ball"]),
        (Some("quaternion,ball"), vec!["quaternion", "ball"]),
    ] {
        let dir = scratch(&format!("views-manifest-{}", views.unwrap_or("default")));
        let d = dir.to_string_lossy().to_string();
        let mut args = QUARTER_TURN.to_vec();
        args.extend(["--frames", "3", "--data-only", "--quiet", "--out", &d]);
        if let Some(v) = views {
            args.extend(["--views", v]);
        }
        run_ok(&args);
        let json = crate::cli_support::manifest(&dir);
        let got: Vec<&str> = json["views"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_str().unwrap())
            .collect();
        assert_eq!(got, expected);
        // Every frame has each method's ball point and quaternion, whatever is drawn.
        assert_eq!(json["frames"][1]["ball"]["slerp"].as_array().unwrap().len(), 3);
        assert_eq!(
            json["frames"][1]["quaternion"]["slerp"].as_array().unwrap().len(),
            4
        );
    }
}
