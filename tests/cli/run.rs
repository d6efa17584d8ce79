//! The binary end to end: the default gallery and a rendered animation write what DESIGN.md
//! promises (frames, contact sheet, manifest), and a shorter rerun leaves no stale frames; the
//! gallery is its twelve animations in order.

use crate::cli_support::{manifest, run_ok as so3anim, run_ok, scratch, text};

#[test]
fn the_gallery_in_data_only_mode_writes_a_manifest_per_example() {
    let dir = scratch("gallery");
    let d = dir.to_string_lossy().to_string();
    so3anim(&["--data-only", "--quiet", "--frames", "4", "--out", &d]);
    for example in ["interp", "winding", "gimbal", "se3"] {
        let m = manifest(&dir.join(example));
        assert_eq!(m["frames"].as_array().map(Vec::len), Some(4), "{example}");
    }
    // The gimbal example passes through the lock on a frame, whatever --frames says.
    assert_eq!(
        manifest(&dir.join("gimbal"))["lock_frames"],
        serde_json::json!([2])
    );
    let modes = [
        ("interp", "interp"),
        ("winding", "winding"),
        ("ik", "ik"),
        ("ik_urdf", "ik"),
        ("mean", "mean"),
        ("mean_sweep", "mean-sweep"),
        ("metrics", "metrics"),
        ("gimbal", "gimbal"),
        ("se3", "se3"),
        ("se3_compose", "se3-compose"),
        ("jacobian", "jacobian"),
        ("jacobian_null_space", "jacobian-null-space"),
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

/// The iiwa example's frames: Newton's 31 iterations with 2 substeps each, the start and the hold.
const IK_URDF_FRAMES: usize = 1 + 31 * 3 + 12;

#[test]
fn the_gallery_is_its_twelve_animations_in_order() {
    let out = so3anim::cli::OutputOptions {
        dir: "unused".into(),
        frames: 4,
        width: 1280,
        height: 720,
        data_only: true,
        quiet: true,
        adapter: None,
        msaa: None,
        ..Default::default()
    };
    let animations = so3anim::app::gallery_animations(&out).unwrap();
    let shape: Vec<(&str, usize)> = animations.iter().map(|a| (a.name(), a.frame_count())).collect();
    // IK plays every iteration and substep of its longest run (transpose: 1 + 21 x (3 + 1)) and
    // a 12-frame hold, whatever --frames says (the iiwa: Newton's 31 iterations x (2 + 1) + 1 + 12);
    // metrics is one picture.
    assert_eq!(
        shape,
        [
            ("interp", 4),
            ("winding", 4),
            ("ik", 97),
            ("ik_urdf", IK_URDF_FRAMES),
            ("mean", 4),
            ("mean_sweep", 4),
            ("metrics", 1),
            ("gimbal", 4),
            ("se3", 4),
            ("se3_compose", 4),
            ("jacobian", 4),
            ("jacobian_null_space", 4),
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

/// Every entry of `dir`, sorted.
fn entries(dir: &std::path::Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// What a run leaves only while it runs: `NAME.tmp-PID` files and `.so3anim-run-PID` folders.
fn leftovers(dir: &std::path::Path) -> Vec<String> {
    entries(dir)
        .into_iter()
        .filter(|n| n.contains(".tmp-") || n.starts_with(".so3anim-"))
        .collect()
}

/// The promise of an animation folder: when it holds a manifest, the manifest's `files` are
/// exactly the files beside it (leftovers of a run that is no more aside), every frame a PNG of
/// the manifest's size. Returns the listed files (empty without a manifest).
fn assert_manifest_agrees_with_the_folder(dir: &std::path::Path) -> Vec<String> {
    let on_disk: Vec<String> = entries(dir)
        .into_iter()
        .filter(|n| n != "manifest.json" && !n.contains(".tmp-") && !n.starts_with(".so3anim-"))
        .collect();
    if !dir.join("manifest.json").exists() {
        return Vec::new();
    }
    let m = manifest(dir);
    let mut listed: Vec<String> = m["files"]
        .as_array()
        .expect("the manifest lists its files")
        .iter()
        .map(|f| f.as_str().unwrap().to_owned())
        .collect();
    listed.sort();
    assert_eq!(
        listed,
        on_disk,
        "the manifest of {} lists other files than it holds",
        dir.display()
    );
    let size = (
        m["width"].as_u64().unwrap() as u32,
        m["height"].as_u64().unwrap() as u32,
    );
    for frame in listed.iter().filter(|f| f.starts_with("frame_")) {
        let image = image::open(dir.join(frame)).expect("a listed frame decodes");
        assert_eq!((image.width(), image.height()), size, "{frame}");
    }
    listed
}

/// `interp` over a quarter turn into `dir` with `frames` frames of `size`, quiet.
/// (The method panels alone: these runs are about the writer, and the default views' ball needs
/// more than 320x180.)
fn interp_args<'a>(dir: &'a str, frames: &'a str, size: &'a str, to: &'a str) -> Vec<&'a str> {
    vec![
        "interp",
        "--views",
        "sphere",
        "--from",
        "euler:0,0,0",
        "--to",
        to,
        "--frames",
        frames,
        "--size",
        size,
        "--quiet",
        "--out",
        dir,
    ]
}

/// How many finished frames the staging folder of the run `pid` in `dir` holds.
fn staged_frames(dir: &std::path::Path, pid: u32) -> usize {
    std::fs::read_dir(dir.join(format!(".so3anim-run-{pid}")))
        .map(|entries| {
            entries
                .flatten()
                .filter(|e| e.file_name().to_string_lossy().ends_with(".png"))
                .count()
        })
        .unwrap_or(0)
}

#[cfg(unix)]
#[test]
fn a_rerun_killed_at_a_random_frame_leaves_the_earlier_run_and_the_next_run_no_leftover() {
    use std::os::unix::process::ExitStatusExt;
    let dir = scratch("killed-rerun");
    let d = dir.to_string_lossy().into_owned();
    for (signal, name) in [
        (libc::SIGKILL, "SIGKILL"),
        (libc::SIGINT, "SIGINT"),
        (libc::SIGTERM, "SIGTERM"),
    ] {
        // The earlier run: 4 frames at 320x180.
        so3anim(&interp_args(&d, "4", "320x180", "euler:0,0,90"));
        let earlier = assert_manifest_agrees_with_the_folder(&dir);
        let earlier_bytes: Vec<Vec<u8>> = earlier
            .iter()
            .map(|f| std::fs::read(dir.join(f)).unwrap())
            .collect();
        // A longer, larger rerun, stopped when its k-th frame is written (k random, printed).
        let k = rand::random_range(1..=12);
        eprintln!("{name} after frame {k}");
        let child = crate::cli_support::command(&interp_args(&d, "150", "640x360", "euler:0,0,120"))
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let started = std::time::Instant::now();
        while staged_frames(&dir, child.id()) < k {
            assert!(
                started.elapsed().as_secs() < 120,
                "{name}: no frame {k} after 2 minutes"
            );
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
        // SAFETY: a signal to our own child process.
        assert_eq!(unsafe { libc::kill(child.id() as libc::pid_t, signal) }, 0);
        let out = child.wait_with_output().unwrap();
        let stderr = crate::cli_support::text(&out.stderr);
        // Whatever the signal, the folder's manifest is the earlier run's and agrees with its files.
        assert_eq!(assert_manifest_agrees_with_the_folder(&dir), earlier, "{name}");
        for (file, bytes) in earlier.iter().zip(&earlier_bytes) {
            assert_eq!(
                &std::fs::read(dir.join(file)).unwrap(),
                bytes,
                "{name}: {file} changed"
            );
        }
        if signal == libc::SIGKILL {
            assert_eq!(out.status.signal(), Some(libc::SIGKILL));
        } else {
            // Caught: the staging folder is removed and the exit status is 128 + the signal.
            assert_eq!(out.status.code(), Some(128 + signal), "{name}: {stderr}");
            assert!(stderr.contains(&format!("stopped by {name}")), "{stderr}");
            assert!(leftovers(&dir).is_empty(), "{name}: {:?}", leftovers(&dir));
        }
        // The next run sweeps what a killed run left, and writes a folder that keeps its promise.
        so3anim(&interp_args(&d, "6", "320x180", "euler:0,0,60"));
        assert!(leftovers(&dir).is_empty(), "{name}: {:?}", leftovers(&dir));
        assert_eq!(
            assert_manifest_agrees_with_the_folder(&dir).len(),
            6 + 2, // the frames, the contact sheet and the player
            "{name}"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A tmpfs mounted at a folder for as long as it lives (unmounted and removed on drop).
struct Tmpfs(std::path::PathBuf);

impl Tmpfs {
    /// Mounts a tmpfs of `kib` KiB at a new scratch folder `name`; `None` where mounting is not
    /// allowed (not root, or no mount command).
    fn mount(name: &str, kib: u64) -> Option<Tmpfs> {
        let dir = scratch(name);
        std::fs::create_dir_all(&dir).ok()?;
        let mounted = std::process::Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={kib}k"), "tmpfs"])
            .arg(&dir)
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        if mounted {
            Some(Tmpfs(dir))
        } else {
            let _ = std::fs::remove_dir(&dir);
            None
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = std::process::Command::new("umount").arg(&self.0).status();
        let _ = std::fs::remove_dir(&self.0);
    }
}

#[test]
fn a_disk_full_during_a_rerun_leaves_the_earlier_run_whole() {
    // 640x360 frames of this rerun take about 121 KB each, the earlier 320x180 run 371 KB in
    // all: a disk of the earlier run plus four and a half frames fills at about frame 4.
    let Some(disk) = Tmpfs::mount("full-disk", 371 + 545) else {
        eprintln!(
            "cannot mount a tmpfs here (not root?): the full disk is covered by the injected \
             failure of tests/render/frames.rs (a_rerun_that_fails_half_way_leaves_the_earlier_run_whole)"
        );
        return;
    };
    let dir = disk.0.join("interp");
    let d = dir.to_string_lossy().into_owned();
    so3anim(&interp_args(&d, "4", "320x180", "euler:0,0,90"));
    let earlier = assert_manifest_agrees_with_the_folder(&dir);
    let before: Vec<Vec<u8>> = earlier
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    let args = interp_args(&d, "40", "640x360", "euler:0,0,120");
    let out = crate::cli_support::so3anim(&args);
    let stderr = crate::cli_support::text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("No space left on device") && stderr.contains("the disk is full"),
        "{stderr}"
    );
    assert_eq!(assert_manifest_agrees_with_the_folder(&dir), earlier);
    for (file, bytes) in earlier.iter().zip(&before) {
        assert_eq!(&std::fs::read(dir.join(file)).unwrap(), bytes, "{file} changed");
    }
    assert!(leftovers(&dir).is_empty(), "{:?}", leftovers(&dir));
    // A full disk while the manifest itself is written says so too (it read "cannot serialize
    // JSON"): fill the disk, then write a data-only manifest into a new folder.
    let mut filler = std::fs::File::create(disk.0.join("filler")).unwrap();
    while std::io::Write::write_all(&mut filler, &[0u8; 4096]).is_ok() {}
    drop(filler);
    let fresh = disk.0.join("data");
    let f = fresh.to_string_lossy().into_owned();
    let out = crate::cli_support::so3anim(
        &[
            interp_args(&f, "40", "640x360", "euler:0,0,120").as_slice(),
            &["--data-only"],
        ]
        .concat(),
    );
    let stderr = crate::cli_support::text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("No space left on device") && !stderr.contains("serialize"),
        "{stderr}"
    );
    assert!(
        !fresh.exists(),
        "the failed run left its new folder: {:?}",
        entries(&fresh)
    );
}

#[test]
fn bench_render_honours_frames_size_and_msaa_and_breaks_a_frame_into_stages() {
    // It used to render 120 frames at 1280x720 with the adapter's default MSAA whatever was asked.
    let dir = scratch("bench-render");
    let d = dir.to_string_lossy().into_owned();
    for (msaa, said) in [
        (
            Some("4"),
            "antialiasing: MSAA x4, whole frame (asked for with --msaa 4)",
        ),
        (
            Some("1"),
            "antialiasing: none (MSAA x1) (asked for with --msaa 1)",
        ),
        // lavapipe's default: one sample and the edge pass.
        (
            None,
            "antialiasing: 3D edges at 4x MSAA coverage (1 sample + edge pass), overlay x1 (the default for this adapter",
        ),
    ] {
        let mut args = vec![
            "bench", "render", "--frames", "3", "--size", "320x180", "--out", &d,
        ];
        args.extend(msaa.map(|m| ["--msaa", m]).into_iter().flatten());
        let out = text(&run_ok(&args).stdout);
        assert!(
            out.starts_with("bench render: 3 frames of the 5-method interp comparison at 320x180 on "),
            "{out}"
        );
        assert!(out.contains(said), "{out}");
        // The stages in pipeline order, each with a time and a share, and nothing else in between.
        let stages: Vec<&str> = out
            .lines()
            .skip_while(|l| !l.starts_with("per frame, each stage alone"))
            .skip(1)
            .map(|l| l.split_whitespace().next().unwrap_or(""))
            .collect();
        assert_eq!(
            stages,
            ["layout", "prepare", "upload", "raster", "readback", "encode"],
            "{out}"
        );
        let frames: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.starts_with("frame_"))
            .collect();
        assert_eq!(frames.len(), 3, "{frames:?}");
        let first = image::open(dir.join("frame_0000.png")).unwrap();
        assert_eq!((first.width(), first.height()), (320, 180));
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// `bench ik` times `solve` without the trace as its headline figure (what a library caller gets),
/// says so, and prints the traced time beside it; Newton and DLS solve every target.
#[test]
fn bench_ik_times_solve_without_the_trace_and_says_so() {
    let out = text(&run_ok(&["bench", "ik", "--frames", "6"]).stdout);
    let mut lines = out.lines();
    let header = lines.next().unwrap_or("");
    assert!(
        header.starts_with("ik: bones 1.0,0.8,0.6 (ball joints), 6 targets")
            && header.contains("timed without a trace (record_trace off"),
        "{out}"
    );
    for solver in ["newton", "transpose", "dls", "ccd", "fabrik"] {
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{solver}: ")))
            .unwrap_or_else(|| panic!("no {solver} line: {out}"));
        let figure = |before: &str| -> f64 {
            let head = line.split(before).next().unwrap_or("");
            head.rsplit([' ', ';', '('])
                .find(|w| !w.is_empty())
                .unwrap_or("")
                .parse()
                .unwrap_or(f64::NAN)
        };
        let (bare, traced) = (figure(" us/solve, "), figure(" us recording every iteration"));
        assert!(bare > 0.0 && traced > 0.0, "{line}");
        if ["newton", "dls"].contains(&solver) {
            assert!(line.contains(" us/solve, 6/6 solved"), "{line}");
        }
    }
}
