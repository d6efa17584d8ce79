//! `so3anim ik` through the binary: bad input exits 2 with a message that says what to fix (no
//! panic, nothing written), `--data-only` writes the manifest DESIGN.md describes, `--chain`
//! reads a TOML chain, and `--frames` / `--substeps` set the frame count as documented.

use crate::cli_support::{manifest, refused_data_only, run_ok, scratch};

/// Runs `ik ARGS --data-only --out DIR` and returns its manifest (the run must succeed).
fn manifest_of(name: &str, args: &[&str]) -> serde_json::Value {
    let dir = scratch(name);
    let d = dir.to_string_lossy().to_string();
    let mut full = vec!["ik"];
    full.extend(args);
    full.extend(["--data-only", "--quiet", "--out", &d]);
    run_ok(&full);
    assert!(
        !dir.join("frame_0000.png").exists(),
        "--data-only rendered frames"
    );
    let m = manifest(&dir);
    let _ = std::fs::remove_dir_all(&dir);
    m
}

/// Runs `ik ARGS` that must be refused: exit 2, `expect` in the message, no manifest.
fn refused(name: &str, args: &[&str], expect: &str) {
    let mut full = vec!["ik"];
    full.extend(args);
    refused_data_only(name, &full, expect);
}

#[test]
fn bad_input_is_refused_with_exit_2_and_the_reason() {
    let cases: [(&str, &[&str], &str); 16] = [
        (
            "zero",
            &["--bones", "1,0,0.5", "--target", "1,1,0"],
            "bone 1 has length 0",
        ),
        (
            "negative",
            &["--bones", "1,-0.8", "--target", "1,1,0"],
            "bone 1 has length -0.8",
        ),
        (
            "nan",
            &["--bones", "1,abc", "--target", "1,1,0"],
            "\"abc\" is not a finite number",
        ),
        (
            "target2",
            &["--target", "1,2"],
            "--target \"1,2\": expects 3 comma-separated numbers",
        ),
        (
            "target-word",
            &["--target", "1,x,2"],
            "\"x\" is not a finite number",
        ),
        ("no-target", &[], "ik needs a target"),
        (
            "solver",
            &["--target", "1,1,0", "--solver", "gradient"],
            "unknown IK solver 'gradient'",
        ),
        (
            "chain",
            &["--target", "1,1,0", "--chain", "/nonexistent/arm.toml"],
            "cannot read chain file /nonexistent/arm.toml",
        ),
        (
            "iters",
            &["--target", "1,1,0", "--max-iters", "0"],
            "--max-iters 0",
        ),
        ("tol", &["--target", "1,1,0", "--tol", "0"], "--tol 0"),
        (
            "substeps",
            &["--target", "1,1,0", "--substeps", "99"],
            "--substeps 99",
        ),
        (
            "start",
            &["--target", "1,1,0", "--start", "euler:0,0,30"],
            "1 rotations given for 3 joints",
        ),
        ("bad-path", &["--target-path", "circle:1,0,0"], "4 or 5 numbers"),
        (
            "path-radius",
            &["--target-path", "circle:1,0,0,-1"],
            "radius -1 must be positive",
        ),
        (
            "path-kind",
            &["--target-path", "square:1,0,0,1"],
            "must be circle",
        ),
        (
            "frames",
            &["--target", "1.2,0.9,0.7", "--frames", "2"],
            "--frames 2 is too few",
        ),
    ];
    for (name, args, expect) in cases {
        refused(name, args, expect);
    }
}

#[test]
fn data_only_writes_the_documented_manifest() {
    let m = manifest_of(
        "all",
        &[
            "--bones",
            "1.0,0.8,0.6",
            "--target",
            "1.2,0.9,0.7",
            "--solver",
            "all",
        ],
    );
    assert_eq!(m["mode"], "ik");
    assert_eq!(m["bones"], serde_json::json!([1.0, 0.8, 0.6]));
    assert_eq!(m["target"], serde_json::json!([1.2, 0.9, 0.7]));
    for solver in ["newton", "transpose", "dls", "ccd", "fabrik"] {
        let s = &m["solvers"][solver];
        assert_eq!(s["converged"], true, "{solver}");
        let iterations = s["iterations"].as_array().unwrap();
        let first = &iterations[0];
        assert_eq!(first["joint_positions"].as_array().unwrap().len(), 4);
        assert_eq!(
            first["joint_positions"][3],
            serde_json::json!([2.4, 0.0, 0.0]),
            "rest tip"
        );
        assert_eq!(first["joint_rotations"].as_array().unwrap().len(), 3);
        let last = iterations.last().unwrap();
        assert!(last["residual"].as_f64().unwrap() <= 1e-9, "{solver}");
        let tip: Vec<f64> = last["joint_positions"][3]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let miss = ((tip[0] - 1.2).powi(2) + (tip[1] - 0.9).powi(2) + (tip[2] - 0.7).powi(2)).sqrt();
        assert!(miss <= 1e-9, "{solver} ends {miss} m from the target");
        assert_eq!(s["label"], format!("converged at {}", iterations.len() - 1));
    }
}

#[test]
fn frames_and_substeps_set_the_frame_count_as_documented() {
    let plain = manifest_of("k0", &["--target", "1.2,0.9,0.7"]);
    let steps = plain["solvers"]["newton"]["iterations"].as_array().unwrap().len() - 1;
    assert_eq!(plain["frame_count"], 1 + steps + 12);
    let smooth = manifest_of("k3", &["--target", "1.2,0.9,0.7", "--substeps", "3"]);
    assert_eq!(smooth["frame_count"], 1 + 4 * steps + 12);
    assert_eq!(smooth["frames"][4]["step"], 1);
    assert_eq!(smooth["frames"][5]["fraction"], 0.25);
    let fixed = manifest_of(
        "fixed",
        &["--target", "1.2,0.9,0.7", "--substeps", "3", "--frames", "90"],
    );
    assert_eq!(fixed["frame_count"], 90);
    assert_eq!(fixed["frames"].as_array().unwrap().len(), 90);
}

#[test]
fn a_chain_file_and_a_target_path_drive_the_animation() {
    let dir = scratch("chainfile");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("arm.toml");
    std::fs::write(
        &file,
        "bones = [0.9, 0.7]\njoints = [\"ball\", { hinge = [0.0, 0.0, 1.0] }]\n\
         [base]\ntranslation = [0.0, 0.0, 0.5]\n[start]\nrotations = [[0.0, 0.0, 0.2], 0.4]\n",
    )
    .unwrap();
    let f = file.to_string_lossy().to_string();
    let m = manifest_of(
        "chain-run",
        &["--chain", &f, "--target", "0.6,0.6,0.9", "--solver", "dls"],
    );
    assert_eq!(m["bones"], serde_json::json!([0.9, 0.7]));
    assert_eq!(m["base"], serde_json::json!([0.0, 0.0, 0.5]));
    assert!(m["joints"][1].as_str().unwrap().starts_with("hinge"));
    let first = &m["solvers"]["dls"]["iterations"][0];
    assert_eq!(first["joint_positions"][0], serde_json::json!([0.0, 0.0, 0.5]));
    assert_eq!(first["joint_rotations"][1], serde_json::json!([0.0, 0.0, 0.4]));
    assert_eq!(m["solvers"]["dls"]["converged"], true);

    let path = manifest_of(
        "path",
        &[
            "--target-path",
            "circle:1.0,0.5,0.4,0.5,12",
            "--solver",
            "newton,ccd",
        ],
    );
    assert_eq!(path["target_path"]["points"].as_array().unwrap().len(), 13);
    for solver in ["newton", "ccd"] {
        assert_eq!(path["solvers"][solver]["samples"].as_array().unwrap().len(), 13);
        assert_eq!(path["solvers"][solver]["converged"], true, "{solver}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_default_gallery_includes_the_five_solver_descent() {
    let dir = scratch("ik-gallery");
    let d = dir.to_string_lossy().to_string();
    run_ok(&["--data-only", "--quiet", "--out", &d]);
    let m = manifest(&dir.join("ik"));
    assert_eq!(m["mode"], "ik");
    assert_eq!(m["substeps"], 3);
    let solvers = m["solvers"].as_object().unwrap();
    assert_eq!(solvers.len(), 5);
    for (name, s) in solvers {
        assert_eq!(s["converged"], true, "{name}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--jacobian`: the manifest and the header say which; from a start far from w = 0 the lecture's
/// Jacobian (exact only at w = 0 or along w) misleads Newton, which the exact one takes to the
/// target in a few iterations; an unknown name is refused with the choices.
#[test]
fn the_lecture_jacobian_changes_the_descent_from_a_far_start() {
    let run = |jacobian: &str| {
        let dir = scratch(&format!("ik-jacobian-{jacobian}"));
        let d = dir.to_string_lossy().into_owned();
        run_ok(&[
            "ik",
            "--target",
            "1.2,0.9,0.7",
            "--start",
            "euler:0,0,150/euler:0,120,0/euler:90,0,60",
            "--solver",
            "newton,dls",
            "--jacobian",
            jacobian,
            "--max-iters",
            "60",
            "--data-only",
            "--quiet",
            "--out",
            &d,
        ]);
        let m = manifest(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        assert_eq!(m["jacobian"], jacobian);
        m
    };
    let exact = run("exact");
    let lecture = run("lecture");
    let newton = |m: &serde_json::Value| {
        let iterations = m["solvers"]["newton"]["iterations"].as_array().unwrap().clone();
        (
            iterations.len(),
            iterations.last().unwrap()["residual"].as_f64().unwrap(),
        )
    };
    let (n_exact, r_exact) = newton(&exact);
    let (n_lecture, r_lecture) = newton(&lecture);
    assert_eq!(exact["solvers"]["newton"]["converged"], true);
    assert!(
        n_exact < 15 && r_exact < 1e-9,
        "exact: {n_exact} iterations, {r_exact}"
    );
    assert!(
        n_lecture > 2 * n_exact && r_lecture > 1e-3,
        "lecture: {n_lecture} iterations, {r_lecture}"
    );
    // Numeric agrees with exact to its differences' accuracy: the same descent.
    let numeric = run("numeric");
    assert_eq!(newton(&numeric).0, n_exact);
    refused_data_only(
        "ik-jacobian-bad",
        &["ik", "--target", "1,1,1", "--jacobian", "approx"],
        "give exact, lecture, numeric or manifold",
    );
}

/// `--jacobian exact,lecture`: one animation, one panel and one residual curve per Jacobian of
/// the one solver, keyed `solver/jacobian` in the manifest; the default Jacobian is the exact one.
#[test]
fn a_list_of_jacobians_compares_them_in_one_animation() {
    let dir = scratch("ik-jacobian-compared");
    let d = dir.to_string_lossy().into_owned();
    let far = [
        "ik",
        "--target",
        "1.2,0.9,0.7",
        "--start",
        "euler:0,0,150/euler:0,120,0/euler:90,0,60",
        "--max-iters",
        "60",
        "--data-only",
        "--quiet",
    ];
    let args: Vec<&str> = far
        .iter()
        .copied()
        .chain(["--solver", "newton", "--jacobian", "exact,lecture", "--out", &d])
        .collect();
    run_ok(&args);
    let m = manifest(&dir);
    assert_eq!(m["jacobian"], "exact,lecture");
    let solvers = m["solvers"].as_object().unwrap();
    assert_eq!(
        solvers.keys().collect::<Vec<_>>(),
        ["newton/exact", "newton/lecture"]
    );
    assert_eq!(m["solvers"]["newton/exact"]["iteration_count"], 7);
    assert_eq!(m["solvers"]["newton/lecture"]["iteration_count"], 60);
    assert!(
        m["solvers"]["newton/lecture"]["final"]["residual"]
            .as_f64()
            .unwrap()
            > 0.05
    );
    let shown = m["frames"][10]["shown"].as_object().unwrap();
    assert_eq!(shown.len(), 2);
    // Without --jacobian: the exact one, the same descent as its run above.
    let plain: Vec<&str> = far.iter().copied().chain(["--out", &d]).collect();
    run_ok(&plain);
    let m = manifest(&dir);
    assert_eq!(m["jacobian"], "exact");
    assert_eq!(m["solvers"]["newton"]["iteration_count"], 7);
    let _ = std::fs::remove_dir_all(&dir);
    for (k, (solver, jacobians)) in [
        ("all", "exact,lecture"),
        ("ccd", "exact,lecture"),
        ("newton,dls", "exact,numeric"),
    ]
    .into_iter()
    .enumerate()
    {
        let message = refused_data_only(
            &format!("ik-jacobian-compared-bad-{k}"),
            &[
                "ik",
                "--target",
                "1,1,1",
                "--solver",
                solver,
                "--jacobian",
                jacobians,
            ],
            "comparing Jacobians runs one solver that uses one",
        );
        assert!(
            message.contains("--solver newton --jacobian exact,lecture"),
            "{message}"
        );
    }
    refused_data_only(
        "ik-jacobian-twice",
        &["ik", "--target", "1,1,1", "--jacobian", "exact,exact"],
        "--jacobian: exact is listed twice",
    );
}
