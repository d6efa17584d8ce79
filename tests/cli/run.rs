//! The binary end to end: the default gallery and a rendered animation write what DESIGN.md
//! promises (frames, contact sheet, manifest), and a shorter rerun leaves no stale frames.

use crate::cli_support::{manifest, run_ok as so3anim, scratch};

#[test]
fn the_gallery_in_data_only_mode_writes_a_manifest_per_example() {
    let dir = scratch("gallery");
    let d = dir.to_string_lossy().to_string();
    so3anim(&["--data-only", "--quiet", "--frames", "4", "--out", &d]);
    for example in ["interp", "winding"] {
        let m = manifest(&dir.join(example));
        assert_eq!(m["frames"].as_array().map(Vec::len), Some(4), "{example}");
        assert!(
            !dir.join(example).join("frame_0000.png").exists(),
            "--data-only rendered frames"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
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
