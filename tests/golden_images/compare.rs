//! Image comparison and the golden harness on synthetic images: proof that they pass what is the
//! same and fail what is not.

use image::{Rgba, RgbaImage};
use so3anim::Error;
use so3anim::output::compare::{Tolerance, compare, compare_files, diff_image};
use so3anim::output::golden::{
    GoldenMode, GoldenOutcome, adapter_record_path, check_golden_in, recorded_adapter,
};
use so3anim::output::png::{read_rgba, write_png_atomic};

use crate::cli_support::fresh_dir;

/// A smooth 320x180 test picture: gradients and a disc.
fn picture() -> RgbaImage {
    RgbaImage::from_fn(320, 180, |x, y| {
        let inside = (x as i32 - 160).pow(2) + (y as i32 - 90).pow(2) < 50 * 50;
        if inside {
            Rgba([200, 40, 40, 255])
        } else {
            Rgba([(x * 255 / 319) as u8, (y * 255 / 179) as u8, 180, 255])
        }
    })
}

/// `img` with `n` pixels along a diagonal changed by +`delta` in the green channel (saturating).
fn with_changed_pixels(img: &RgbaImage, n: u32, delta: u8) -> RgbaImage {
    let mut out = img.clone();
    for i in 0..n {
        let p = out.get_pixel_mut(10 + i, 10 + i / 2);
        p.0[1] = p.0[1].saturating_add(delta);
    }
    out
}

#[test]
fn identical_images_pass_with_zero_differences() {
    let img = picture();
    let c = compare(&img, &img, &Tolerance::EXACT);
    assert!(c.passed(), "{c}");
    let d = c.differences.unwrap();
    assert_eq!(
        (d.max_channel_delta, d.differing_pixels, d.total_pixels),
        (0, 0, 320 * 180)
    );
    assert_eq!((d.flip_mean, d.flip_p99), (0.0, 0.0));
    assert!(c.to_string().starts_with("PASS"));
}

#[test]
fn a_few_pixels_changed_by_a_large_delta_fail_the_default_tolerance() {
    let expected = picture();
    // 200 pixels (0.35 %) changed by 80: over the default 0.2 % of pixels beyond a delta of 8.
    let actual = with_changed_pixels(&expected, 200, 80);
    let c = compare(&expected, &actual, &Tolerance::default());
    assert!(!c.passed(), "{c}");
    let d = c.differences.unwrap();
    assert_eq!(d.max_channel_delta, 80);
    assert_eq!(d.worst_pixel, (10, 10));
    assert_eq!(d.differing_pixels, 200);
    assert!(d.flip_mean > 0.0 && d.flip_mean < 0.05, "{}", d.flip_mean);
    let report = c.to_string();
    assert!(
        report.starts_with("FAIL") && report.contains("largest channel difference: 80"),
        "{report}"
    );
    assert_eq!(c.failures().len(), 1, "{:?}", c.failures());

    // The same change passes when the tolerance allows it, and fails a FLIP gate set below it.
    let lenient = Tolerance {
        max_differing_fraction: 0.01,
        ..Tolerance::default()
    };
    assert!(compare(&expected, &actual, &lenient).passed());
    let flip_gated = Tolerance {
        flip_mean: Some(d.flip_mean * 0.5),
        ..lenient
    };
    let gated = compare(&expected, &actual, &flip_gated);
    assert!(
        !gated.passed() && gated.failures()[0].contains("FLIP mean"),
        "{gated}"
    );
    // Small changes under the per-channel delta do not count as differing pixels at all.
    let subtle = with_changed_pixels(&expected, 150, 6);
    assert_eq!(
        compare(&expected, &subtle, &Tolerance::default())
            .differences
            .unwrap()
            .differing_pixels,
        0
    );
}

#[test]
fn a_size_mismatch_is_reported_and_fails() {
    let expected = picture();
    let actual = RgbaImage::from_pixel(160, 90, Rgba([0, 0, 0, 255]));
    let c = compare(&expected, &actual, &Tolerance::default());
    assert!(!c.passed() && c.differences.is_none());
    assert!(
        c.to_string()
            .contains("size mismatch: expected 320x180, actual 160x90"),
        "{c}"
    );
    // The diff still shows both, with the part only one image covers in magenta.
    let diff = diff_image(&expected, &actual, &Tolerance::default());
    assert_eq!(diff.dimensions(), (320 + 320 + 160 + 8, 180));
    assert_eq!(diff.get_pixel(324 + 200, 100).0, [255, 0, 255, 255]);
}

#[test]
fn diff_image_is_expected_heatmap_actual_side_by_side() {
    let expected = picture();
    let actual = with_changed_pixels(&expected, 20, 200);
    let diff = diff_image(&expected, &actual, &Tolerance::default());
    assert_eq!(diff.dimensions(), (3 * 320 + 8, 180));
    assert_eq!(diff.get_pixel(10, 10), expected.get_pixel(10, 10));
    assert_eq!(diff.get_pixel(2 * 324 + 10, 10), actual.get_pixel(10, 10));
    // Changed pixel: bright (red channel saturated); unchanged: a dim grey.
    let hot = diff.get_pixel(324 + 10, 10).0;
    let calm = diff.get_pixel(324 + 100, 150).0;
    assert_eq!(hot[0], 255);
    assert!(
        calm[0] == calm[1] && calm[1] == calm[2] && calm[0] < 70,
        "{calm:?}"
    );
}

#[test]
fn compare_files_reads_writes_the_diff_and_flags_bad_input() {
    let dir = fresh_dir("files");
    let (e, a, d) = (dir.join("e.png"), dir.join("a.png"), dir.join("d.png"));
    write_png_atomic(&e, &picture()).unwrap();
    write_png_atomic(&a, &with_changed_pixels(&picture(), 300, 90)).unwrap();
    let c = compare_files(&e, &a, Some(&d), &Tolerance::default()).unwrap();
    assert!(!c.passed());
    assert_eq!(read_rgba(&d).unwrap().width(), 3 * 320 + 8);
    let err = c.into_result().unwrap_err();
    assert!(matches!(err, Error::CheckFailed(_)) && err.exit_code() == 1);

    let missing = compare_files(&dir.join("nope.png"), &a, None, &Tolerance::default()).unwrap_err();
    assert_eq!(missing.exit_code(), 2);
    assert!(missing.to_string().contains("nope.png"), "{missing}");
    std::fs::write(dir.join("junk.png"), b"this is not a png").unwrap();
    let junk = compare_files(&e, &dir.join("junk.png"), None, &Tolerance::default()).unwrap_err();
    assert_eq!(junk.exit_code(), 2);
    assert!(junk.to_string().contains("junk.png"), "{junk}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn golden_harness_missing_update_match_and_fail() {
    let dir = fresh_dir("golden");
    let (golden, out) = (dir.join("golden"), dir.join("out"));
    let tol = Tolerance::default();
    let img = picture();
    let run = |mode, image: &RgbaImage, adapter: &str| {
        check_golden_in(mode, "disc", image, &tol, &golden, &out, adapter)
    };

    // Missing reference: fails, says how to create it, leaves the actual image to look at.
    let err = run(GoldenMode::Compare, &img, "llvmpipe").unwrap_err();
    assert_eq!(err.exit_code(), 1);
    assert!(err.to_string().contains("UPDATE_GOLDEN=1 cargo test"), "{err}");
    assert!(out.join("disc.actual.png").exists());

    // Update: writes the reference and the adapter record, clears the stale actual image.
    let updated = run(GoldenMode::Update, &img, "llvmpipe (LLVM 19.1, 256 bits)").unwrap();
    assert!(matches!(updated, GoldenOutcome::Updated { .. }));
    assert_eq!(read_rgba(&golden.join("disc.png")).unwrap(), img);
    assert!(adapter_record_path(&golden, "disc").exists());
    assert_eq!(
        recorded_adapter(&golden, "disc").as_deref(),
        Some("llvmpipe (LLVM 19.1, 256 bits)")
    );
    assert!(!out.join("disc.actual.png").exists());

    // Same image, same adapter: matches with no note.
    match run(GoldenMode::Compare, &img, "llvmpipe (LLVM 19.1, 256 bits)").unwrap() {
        GoldenOutcome::Matched { adapter_note, .. } => assert_eq!(adapter_note, None),
        other => panic!("expected a match, got {other:?}"),
    }
    // Same image, other adapter: still matches, and says the adapters differ.
    match run(GoldenMode::Compare, &img, "NVIDIA H100").unwrap() {
        GoldenOutcome::Matched { adapter_note, .. } => {
            assert!(adapter_note.unwrap().contains("NVIDIA H100"));
        }
        other => panic!("expected a match, got {other:?}"),
    }

    // A changed image fails, writes actual and diff, and the message carries report and note.
    let changed = with_changed_pixels(&img, 250, 120);
    let err = run(GoldenMode::Compare, &changed, "NVIDIA H100").unwrap_err();
    let msg = err.to_string();
    assert_eq!(err.exit_code(), 1);
    for needle in [
        "largest channel difference: 120",
        "disc.diff.png",
        "\"llvmpipe (LLVM 19.1, 256 bits)\"",
        "UPDATE_GOLDEN=1",
    ] {
        assert!(msg.contains(needle), "missing {needle:?} in:\n{msg}");
    }
    assert_eq!(read_rgba(&out.join("disc.actual.png")).unwrap(), changed);
    assert_eq!(
        read_rgba(&out.join("disc.diff.png")).unwrap().width(),
        3 * 320 + 8
    );

    // A bad name is refused before touching any file.
    assert_eq!(
        check_golden_in(GoldenMode::Update, "../x", &img, &tol, &golden, &out, "a")
            .unwrap_err()
            .exit_code(),
        2
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A disc of radius 40 centred at (cx, 90) on a light background, with a soft one-pixel rim whose
/// shade depends on `rim` (a stand-in for two rasterisers' antialiasing of the same edge).
fn disc(cx: f32, rim: u8) -> RgbaImage {
    RgbaImage::from_fn(320, 180, |x, y| {
        let d = ((x as f32 - cx).powi(2) + (y as f32 - 90.0).powi(2)).sqrt();
        if d < 39.5 {
            Rgba([200, 40, 40, 255])
        } else if d < 40.5 {
            Rgba([230, rim, rim, 255])
        } else {
            Rgba([245, 245, 240, 255])
        }
    })
}

#[test]
fn block_comparison_ignores_edge_shading_but_not_a_moved_object() {
    let expected = disc(160.0, 120);
    // The same disc with its rim shaded differently: every rim pixel differs by 80.
    let other_rim = disc(160.0, 200);
    let pixelwise = compare(&expected, &other_rim, &Tolerance::default());
    assert!(!pixelwise.passed(), "{pixelwise}");
    let coarse = Tolerance {
        max_channel_delta: 36,
        max_differing_fraction: 0.001,
        block: 8,
        ..Tolerance::default()
    };
    let blocks = compare(&expected, &other_rim, &coarse);
    assert!(blocks.passed(), "{blocks}");
    let d = blocks.differences.unwrap();
    assert_eq!(d.total_pixels, 40 * 23, "blocks of 8x8 (the last row partial)");
    assert!(blocks.to_string().contains("8x8-pixel blocks"), "{blocks}");
    // The disc moved by 6 pixels: whole blocks change, and the worst one is reported at its
    // top-left pixel (a multiple of 8).
    let moved = compare(&expected, &disc(166.0, 120), &coarse);
    assert!(!moved.passed(), "{moved}");
    let (x, y) = moved.differences.unwrap().worst_pixel;
    assert!(x % 8 == 0 && y % 8 == 0 && (112..=216).contains(&x), "({x}, {y})");
    assert!(
        moved.failures()[0].contains("of blocks"),
        "{:?}",
        moved.failures()
    );
    // The diff image marks whole blocks: both pixels of a block share one heat colour.
    let diff = diff_image(&expected, &disc(166.0, 120), &coarse);
    let middle = |x: u32, y: u32| diff.get_pixel(324 + x, y).0;
    assert_eq!(middle(x, y), middle(x + 7, y + 7));
    assert!(middle(x, y)[0] > 100, "{:?}", middle(x, y));
    // Block sizes out of range are refused.
    for block in [0, 65] {
        let bad = Tolerance { block, ..coarse };
        assert!(bad.validate().unwrap_err().to_string().contains("--block"));
    }
}
