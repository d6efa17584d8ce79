//! The binary end to end: the default gallery and a rendered animation write what DESIGN.md
//! promises (frames, contact sheet, manifest), and a shorter rerun leaves no stale frames; the
//! gallery is its six animations in order.

use crate::cli_support::{manifest, run_ok as so3anim, scratch};

#[test]
fn the_gallery_in_data_only_mode_writes_a_manifest_per_example() {
    let dir = scratch("gallery");
    let d = dir.to_string_lossy().to_string();
    so3anim(&["--data-only", "--quiet", "--frames", "4", "--out", &d]);
    for example in ["interp", "winding"] {
        let m = manifest(&dir.join(example));
        assert_eq!(m["frames"].as_array().map(Vec::len), Some(4), "{example}");
    }
    let modes = [
        ("interp", "interp"),
        ("winding", "winding"),
        ("ik", "ik"),
        ("mean", "mean"),
        ("mean_sweep", "mean-sweep"),
        ("metrics", "metrics"),
    ];
    for (example, mode) in modes {
        assert_eq!(manifest(&dir.join(example))["mode"], mode, "{example}");
        let files: Vec<_> = std::fs::read_dir(dir.join(example))
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(files, ["manifest.json"], "--data-only wrote more in {example}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_gallery_is_its_six_animations_in_order() {
    let out = so3anim::cli::OutputOptions {
        dir: "unused".into(),
        frames: 4,
        width: 1280,
        height: 720,
        data_only: true,
        quiet: true,
        adapter: None,
        msaa: None,
    };
    let animations = so3anim::app::gallery_animations(&out).unwrap();
    let shape: Vec<(&str, usize)> = animations.iter().map(|a| (a.name(), a.frame_count())).collect();
    // IK plays every iteration and substep of its longest run (transpose: 1 + 21 x (3 + 1)) and
    // a 12-frame hold, whatever --frames says; metrics is one picture.
    assert_eq!(
        shape,
        [
            ("interp", 4),
            ("winding", 4),
            ("ik", 97),
            ("mean", 4),
            ("mean_sweep", 4),
            ("metrics", 1),
        ]
    );
}

#[test]
fn an_interp_run_writes_frames_contact_sheet_and_manifest_and_a_shorter_rerun_prunes() {
    let dir = scratch("interp");
    let d = dir.to_string_lossy().to_string();
    let base = [
        "interp",
        "--from",
        "euler:0,0,0",
        "--to",
        "axis-angle:1,1,0,150",
        "--size",
        "640x360",
        "--quiet",
        "--out",
        &d,
    ];
    let with =
        |frames: &'static str| -> Vec<&str> { base.iter().copied().chain(["--frames", frames]).collect() };
    so3anim(&with("5"));
    for i in 0..5 {
        let frame = image::open(dir.join(format!("frame_{i:04}.png"))).expect("frame decodes");
        assert_eq!((frame.width(), frame.height()), (640, 360));
    }
    assert!(dir.join("contact_sheet.png").exists());
    let m = manifest(&dir);
    assert_eq!(m["mode"], "interp");
    assert_eq!(m["frames"][4]["lambda"], 1.0);
    so3anim(&with("3"));
    assert!(dir.join("frame_0002.png").exists());
    assert!(
        !dir.join("frame_0003.png").exists(),
        "a stale frame from the longer run was left"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The two typed-Euler examples: `euler:0,60,0 -> euler:0,120,0` must pass through the
/// typed (0, 90, 0), not towards the canonical (-180, 60, 180); `euler:45,90,45` stays as typed
/// (not (90, 90, 0)); and an end given as an axis-angle uses its canonical triple, said so.
#[test]
fn typed_euler_angles_reach_the_manifest_as_typed() {
    let dir = scratch("typed-euler");
    let d = dir.to_string_lossy().to_string();
    let run = |from: &str, to: &str| {
        so3anim(&[
            "interp",
            "--from",
            from,
            "--to",
            to,
            "--frames",
            "3",
            "--data-only",
            "--quiet",
            "--out",
            &d,
        ]);
        manifest(&dir)
    };
    let triple = |v: &serde_json::Value| -> Vec<f64> { (0..3).map(|k| v[k].as_f64().unwrap()).collect() };
    let m = run("euler:0,60,0", "euler:0,120,0");
    assert_eq!(triple(&m["euler_to_deg"]), [0.0, 120.0, 0.0]);
    assert_eq!(triple(&m["frames"][1]["euler_deg"]), [0.0, 90.0, 0.0]);
    assert_eq!(m["euler_angles"]["to"], "typed");
    let m = run("euler:0,0,0", "euler:45,90,45");
    assert_eq!(triple(&m["euler_to_deg"]), [45.0, 90.0, 45.0]);
    assert_eq!(triple(&m["frames"][1]["euler_deg"]), [22.5, 45.0, 22.5]);
    let m = run("euler:10,0,0", "axis-angle:0,1,0,120");
    assert_eq!(m["euler_angles"]["from"], "typed");
    assert_eq!(m["euler_angles"]["to"], "canonical");
    let to = triple(&m["euler_to_deg"]);
    // Ry(120 deg) in the ranges alpha, gamma in [-180, 180], beta in [-90, 90]: (+-180, 60, +-180).
    let expected = [180.0, 60.0, 180.0];
    assert!((0..3).all(|k| (to[k].abs() - expected[k]).abs() < 1e-9), "{to:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The lines under "Examples:" in a help text that start with `so3anim`.
fn examples(help: &str) -> Vec<String> {
    let Some((_, tail)) = help.split_once("Examples:") else {
        return Vec::new();
    };
    tail.lines()
        .skip(1)
        .map(str::trim)
        .take_while(|l| !l.is_empty())
        .filter(|l| l.starts_with("so3anim"))
        .map(str::to_owned)
        .collect()
}

#[test]
fn every_help_has_real_examples_that_parse_and_run() {
    use clap::CommandFactory;
    let mut top = so3anim::cli::Cli::command();
    let mut helps = vec![("so3anim".to_owned(), top.render_long_help().to_string())];
    for sub in top.get_subcommands_mut().filter(|s| s.get_name() != "help") {
        helps.push((sub.get_name().to_owned(), sub.render_long_help().to_string()));
    }
    assert!(
        helps.len() >= 9,
        "{:?}",
        helps.iter().map(|h| &h.0).collect::<Vec<_>>()
    );
    for (name, help) in &helps {
        let lines = examples(help);
        assert!(
            (2..=3).contains(&lines.len()),
            "{name} --help shows {} examples: {help}",
            lines.len()
        );
        for line in lines {
            let words: Vec<&str> = line.split_whitespace().collect();
            assert!(name == "so3anim" || words[1] == name, "{name}: {line}");
            let cli = <so3anim::cli::Cli as clap::Parser>::try_parse_from(&words)
                .unwrap_or_else(|e| panic!("{line}: {e}"));
            cli.into_task().unwrap_or_else(|e| panic!("{line}: {e}"));
            // The animations run (data only, into a scratch folder instead of theirs).
            if ["compare", "bench"].contains(&words.get(1).copied().unwrap_or("")) {
                continue;
            }
            let dir = scratch("help-example");
            let d = dir.to_string_lossy().into_owned();
            let mut args: Vec<&str> = Vec::new();
            let mut rest = words[1..].iter();
            while let Some(&w) = rest.next() {
                if w == "--out" {
                    rest.next();
                } else if w != "--data-only" {
                    args.push(w);
                }
            }
            args.extend(["--data-only", "--quiet", "--out", &d]);
            so3anim(&args);
            let _ = std::fs::remove_dir_all(&dir);
        }
    }
}

#[test]
fn with_the_vulkan_driver_hidden_the_gl_fallback_is_said_on_stderr() {
    // It used to switch to the GL backend silently. Where no GL driver exists either, the run
    // must fail with the no-adapter message instead (CI machines may have only lavapipe).
    let dir = scratch("gl-fallback");
    let d = dir.to_string_lossy().into_owned();
    let out = crate::cli_support::command(&[
        "metrics",
        "--from",
        "euler:0,0,0",
        "--to",
        "euler:0,0,90",
        "--size",
        "640x360",
        "--quiet",
        "--out",
        &d,
    ])
    .env("VK_ICD_FILENAMES", "/nonexistent/icd.json")
    .env("VK_DRIVER_FILES", "/nonexistent/icd.json")
    .env_remove("SO3ANIM_ADAPTER")
    .output()
    .unwrap();
    let stderr = crate::cli_support::text(&out.stderr);
    if out.status.success() {
        assert!(
            stderr.contains("no Vulkan adapter found; rendering with the GL backend"),
            "{stderr}"
        );
        assert!(dir.join("frame_0000.png").exists());
    } else {
        assert_eq!(out.status.code(), Some(2), "{stderr}");
        assert!(stderr.contains("no graphics adapter"), "{stderr}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
