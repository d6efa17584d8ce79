//! `so3anim compare` run as a user runs it: the exit code (0 within tolerance, 1 outside, 2 for an
//! unreadable input or a bad option), the report on stdout, the diff image.

use image::{Rgba, RgbaImage};
use std::path::Path;

use crate::cli_support::{assert_refused, fresh_dir, so3anim, text};

/// A 96x64 picture: a gradient with a dark square.
fn picture() -> RgbaImage {
    RgbaImage::from_fn(96, 64, |x, y| {
        if (30..50).contains(&x) && (20..40).contains(&y) {
            Rgba([20, 30, 40, 255])
        } else {
            Rgba([(x * 2) as u8, (y * 3) as u8, 200, 255])
        }
    })
}

/// `img` with the pixels of rows `rows` brightened by `delta` in every colour channel.
fn brightened(img: &RgbaImage, rows: std::ops::Range<u32>, delta: u8) -> RgbaImage {
    let mut out = img.clone();
    for (_, y, p) in out.enumerate_pixels_mut() {
        if rows.contains(&y) {
            for c in &mut p.0[..3] {
                *c = c.saturating_add(delta);
            }
        }
    }
    out
}

fn save(dir: &Path, name: &str, img: &RgbaImage) -> String {
    let path = dir.join(name);
    img.save(&path).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn identical_images_exit_0_with_a_pass_report() {
    let dir = fresh_dir("same");
    let a = save(&dir, "a.png", &picture());
    let b = save(&dir, "b.png", &picture());
    let out = so3anim(&["compare", &a, &b]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{stdout}{}", text(&out.stderr));
    assert!(stdout.contains("PASS: images 96x64"), "{stdout}");
    assert!(stdout.contains("largest channel difference: 0"), "{stdout}");
    assert!(stdout.contains("FLIP mean: 0.00000"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_changed_band_exits_1_and_the_diff_shows_expected_difference_actual() {
    let dir = fresh_dir("band");
    let expected = picture();
    // 4 of 64 rows (6.25 % of the pixels) brightened by 40: far over 0.2 % beyond a delta of 8.
    let actual = brightened(&expected, 10..14, 40);
    let a = save(&dir, "expected.png", &expected);
    let b = save(&dir, "actual.png", &actual);
    let diff = dir.join("diff.png");
    let d = diff.to_string_lossy().into_owned();
    let out = so3anim(&["compare", &a, &b, "--diff", &d]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}{}", text(&out.stderr));
    assert!(
        stdout.starts_with("expected: ") && stdout.contains("FAIL"),
        "{stdout}"
    );
    assert!(stdout.contains("largest channel difference: 40"), "{stdout}");
    assert!(stdout.contains("384 of 6144 = 6.2500 %"), "{stdout}");
    assert!(stdout.contains("99th percentile"), "{stdout}");
    assert!(text(&out.stderr).contains("differ beyond the tolerance"));
    let image = image::open(&diff).unwrap().into_rgba8();
    // Three 96-pixel panels with two 4-pixel gaps; the left one is the expected image, the right
    // one the actual image, and the middle one marks the band (bright) and nothing else.
    assert_eq!(image.dimensions(), (3 * 96 + 8, 64));
    assert_eq!(image.get_pixel(5, 12), expected.get_pixel(5, 12));
    assert_eq!(image.get_pixel(200 + 5, 12), actual.get_pixel(5, 12));
    let middle = |x: u32, y: u32| image.get_pixel(100 + x, y).0;
    assert!(middle(5, 12)[0] > 150, "band pixel {:?}", middle(5, 12));
    assert!(middle(5, 40)[0] < 70, "calm pixel {:?}", middle(5, 40));

    // The same pair passes a tolerance that allows the change.
    let loose = so3anim(&["compare", &a, &b, "--max-channel-delta", "40"]);
    assert_eq!(loose.status.code(), Some(0), "{}", text(&loose.stdout));
    let loose = so3anim(&["compare", &a, &b, "--max-differing-fraction", "0.07"]);
    assert_eq!(loose.status.code(), Some(0), "{}", text(&loose.stdout));
    // As 8x8 block averages the band (rows 10..14, half of the blocks of rows 8..16) differs by
    // 20: over a channel delta of 8 in 12 of 96 blocks, within one of 24.
    let blocks = so3anim(&["compare", &a, &b, "--block", "8"]);
    let stdout = text(&blocks.stdout);
    assert_eq!(blocks.status.code(), Some(1), "{stdout}");
    assert!(
        stdout.contains("8x8-pixel blocks") && stdout.contains("12 of 96"),
        "{stdout}"
    );
    let blocks = so3anim(&["compare", &a, &b, "--block", "8", "--max-channel-delta", "24"]);
    assert_eq!(blocks.status.code(), Some(0), "{}", text(&blocks.stdout));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_flip_gate_catches_a_change_under_the_channel_tolerance() {
    let dir = fresh_dir("flip");
    let expected = picture();
    // Every pixel brightened by 6: under the per-channel delta of 8, so only FLIP sees it.
    let actual = brightened(&expected, 0..64, 6);
    let a = save(&dir, "a.png", &expected);
    let b = save(&dir, "b.png", &actual);
    let ungated = so3anim(&["compare", &a, &b]);
    assert_eq!(ungated.status.code(), Some(0), "{}", text(&ungated.stdout));
    assert!(text(&ungated.stdout).contains("(not gated)"));
    let gated = so3anim(&["compare", &a, &b, "--flip-mean", "0.0001"]);
    let stdout = text(&gated.stdout);
    assert_eq!(gated.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("failed: FLIP mean"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_size_mismatch_exits_1_and_says_both_sizes() {
    let dir = fresh_dir("size");
    let a = save(&dir, "a.png", &picture());
    let b = save(
        &dir,
        "b.png",
        &RgbaImage::from_pixel(64, 96, Rgba([0, 0, 0, 255])),
    );
    let out = so3anim(&["compare", &a, &b]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("expected 96x64, actual 64x96"), "{stdout}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn unreadable_inputs_and_bad_options_exit_2_with_the_reason() {
    let dir = fresh_dir("bad");
    let a = save(&dir, "a.png", &picture());
    let missing = dir.join("missing.png").to_string_lossy().into_owned();
    let garbage = dir.join("garbage.png");
    std::fs::write(&garbage, b"not a png at all").unwrap();
    let g = garbage.to_string_lossy().into_owned();
    let cases: [(Vec<&str>, &str); 7] = [
        (vec!["compare", &missing, &a], "missing.png"),
        (vec!["compare", &a, &g], "garbage.png"),
        (
            vec!["compare", &a, &a, "--max-differing-fraction", "-0.1"],
            "--max-differing-fraction",
        ),
        (vec!["compare", &a, &a, "--flip-mean", "-1"], "--flip-mean"),
        (vec!["compare", &a, &a, "--max-channel-delta", "300"], "300"),
        (vec!["compare", &a, &a, "--block", "0"], "--block"),
        (vec!["compare", &a, &g, "--diff", &g], "own"),
    ];
    for (args, needle) in cases {
        let out = so3anim(&args);
        assert_refused(&out, &args, needle);
        assert!(out.stdout.is_empty(), "{args:?} printed a report");
    }
    // The refused --diff left the input alone.
    assert_eq!(std::fs::read(&garbage).unwrap(), b"not a png at all");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_diff_must_be_named_png_and_its_folder_is_created() {
    let dir = fresh_dir("diff-path");
    let a = save(&dir, "a.png", &picture());
    // --diff x.jpg wrote a PNG under a JPEG name.
    let jpg = dir.join("x.jpg").to_string_lossy().into_owned();
    let args = ["compare", &a, &a, "--diff", &jpg];
    let out = so3anim(&args);
    assert_refused(&out, &args, "ending in .png");
    assert!(out.stdout.is_empty() && !Path::new(&jpg).exists());
    // --diff into a missing folder failed where --out creates it.
    let nested = dir.join("new").join("deeper").join("diff.png");
    let n = nested.to_string_lossy().into_owned();
    let out = so3anim(&["compare", &a, &a, "--diff", &n]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert!(image::open(&nested).unwrap().width() > 3 * 96); // three panels and the gaps
    let _ = std::fs::remove_dir_all(&dir);
}

/// CRC-32 (IEEE) as PNG chunks carry it.
fn crc32(bytes: &[u8]) -> u32 {
    let mut crc = !0u32;
    for &b in bytes {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 == 1 {
                (crc >> 1) ^ 0xEDB8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn an_image_too_large_to_compare_is_refused_from_its_header() {
    // A 60000x60000 PNG header with no pixel data: refused before decoding, naming the cap.
    let dir = fresh_dir("huge-header");
    let path = dir.join("huge.png");
    let mut ihdr = b"IHDR".to_vec();
    ihdr.extend(60_000u32.to_be_bytes());
    ihdr.extend(60_000u32.to_be_bytes());
    ihdr.extend([8, 6, 0, 0, 0]); // 8-bit RGBA, deflate, no interlace
    // An empty zlib stream as the only pixel data (a stored final block of 0 bytes).
    let mut idat = b"IDAT".to_vec();
    idat.extend([0x78, 0x01, 0x01, 0x00, 0x00, 0xFF, 0xFF, 0, 0, 0, 1]);
    let mut bytes = b"\x89PNG\r\n\x1a\n".to_vec();
    for chunk in [&ihdr[..], &idat[..], b"IEND"] {
        bytes.extend((chunk.len() as u32 - 4).to_be_bytes());
        bytes.extend(chunk);
        bytes.extend(crc32(chunk).to_be_bytes());
    }
    std::fs::write(&path, &bytes).unwrap();
    let p = path.to_string_lossy().into_owned();
    let args = ["compare", &p, &p];
    assert_refused(
        &so3anim(&args),
        &args,
        "60000x60000 pixels; so3anim reads images of at most",
    );
    let _ = std::fs::remove_dir_all(&dir);
}
