//! `--theme light|dark` and `--background opaque|transparent`: the pixels they give (alpha 0
//! outside the panels and 255 inside, in the frames, an animated PNG and a GIF; the dark theme's
//! background and panels), the manifest's `theme` and `background`, and bad values refused.

use super::video::{decode_apng, decode_gif, frame_png, interp_args, run};
use crate::cli_support::{assert_refused, manifest, scratch, so3anim};
use image::RgbaImage;
use so3anim::draw::Color;
use so3anim::draw::style::{BACKGROUND, PANEL_BACKGROUND};
use so3anim::draw::theme::{DARK_BACKGROUND, Theme};

/// An sRGB colour in 8 bits, as a frame stores it.
fn rgb8(c: Color) -> [u8; 3] {
    [0, 1, 2].map(|i| (c[i] * 255.0).round() as u8)
}

type Pixels = Vec<(u32, u32)>;

/// The pixels of `light` (a light, opaque frame) that show the image background, and those that
/// show a panel's white, each as (x, y); both sets must be large for the test to mean anything.
fn grounds(light: &RgbaImage) -> (Pixels, Pixels) {
    let (bg, panel) = (rgb8(BACKGROUND), rgb8(PANEL_BACKGROUND));
    let (mut outside, mut inside) = (Vec::new(), Vec::new());
    for (x, y, p) in light.enumerate_pixels() {
        if p.0[..3] == bg {
            outside.push((x, y));
        } else if p.0[..3] == panel {
            inside.push((x, y));
        }
    }
    let n = (light.width() * light.height()) as usize;
    assert!(
        outside.len() > n / 20 && inside.len() > n / 5,
        "{} {}",
        outside.len(),
        inside.len()
    );
    (outside, inside)
}

#[test]
fn a_transparent_background_is_alpha_0_outside_the_panels_and_255_inside() {
    let dir = scratch("look-transparent");
    run(&interp_args(&dir.join("light"), "3", &[]));
    let light = frame_png(&dir.join("light/interp"), 1);
    let (outside, inside) = grounds(&light);
    let (apng, gif) = (dir.join("t.apng"), dir.join("t.gif"));
    let (apng_arg, gif_arg) = (apng.to_string_lossy(), gif.to_string_lossy());
    run(&interp_args(
        &dir,
        "3",
        &["--background", "transparent", "--video", &apng_arg],
    ));
    run(&interp_args(
        &dir.join("g"),
        "3",
        &["--background", "transparent", "--video", &gif_arg],
    ));
    let folder = dir.join("interp");
    let frame = frame_png(&folder, 1);
    for &(x, y) in &outside {
        assert_eq!(frame.get_pixel(x, y).0[3], 0, "({x}, {y}) outside the panels");
    }
    for &(x, y) in &inside {
        assert_eq!(
            frame.get_pixel(x, y).0,
            light.get_pixel(x, y).0,
            "({x}, {y}) in a panel"
        );
    }
    let m = manifest(&folder);
    assert_eq!(
        (m["theme"].as_str(), m["background"].as_str()),
        (Some("light"), Some("transparent"))
    );
    // The animated PNG keeps the alpha exactly; the GIF has on-or-off transparency at half.
    let (frames, _) = decode_apng(&apng);
    assert_eq!(frames.len(), 3);
    for (i, (image, _)) in frames.iter().enumerate() {
        assert_eq!(image.as_raw(), frame_png(&folder, i).as_raw(), "APNG frame {i}");
    }
    let (frames, _) = decode_gif(&gif);
    let gif_frame = &frames[1].0;
    for (p, q) in frame.pixels().zip(gif_frame.pixels()) {
        let want = if p.0[3] >= so3anim::output::video::gif::ALPHA_CUT {
            255
        } else {
            0
        };
        assert_eq!(q.0[3], want, "{p:?} -> {q:?}");
    }
}

#[test]
fn the_dark_theme_colours_the_background_and_panels_and_the_manifest_says_so() {
    let dir = scratch("look-dark");
    run(&interp_args(&dir.join("light"), "2", &[]));
    let light = frame_png(&dir.join("light/interp"), 0);
    let (outside, inside) = grounds(&light);
    run(&interp_args(&dir, "2", &["--theme", "dark"]));
    let folder = dir.join("interp");
    let frame = frame_png(&folder, 0);
    let (bg, panel) = (rgb8(DARK_BACKGROUND), rgb8(Theme::Dark.color(PANEL_BACKGROUND)));
    for &(x, y) in &outside {
        assert_eq!(frame.get_pixel(x, y).0, [bg[0], bg[1], bg[2], 255], "({x}, {y})");
    }
    // The panels' fills; a few white pixels are lit 3D surfaces (the sphere's highlight), which
    // the dark theme shades darker.
    let panels = inside
        .iter()
        .filter(|&&(x, y)| {
            let p = frame.get_pixel(x, y).0;
            (0..3).all(|i| p[i].abs_diff(panel[i]) <= 1) && p[3] == 255
        })
        .count();
    assert!(panels * 100 >= inside.len() * 99, "{panels} of {}", inside.len());
    let m = manifest(&folder);
    assert_eq!(
        (m["theme"].as_str(), m["background"].as_str()),
        (Some("dark"), Some("opaque"))
    );
}

#[test]
fn bad_themes_and_backgrounds_are_refused_with_the_valid_values() {
    let dir = scratch("look-refused");
    let out = dir.to_string_lossy().into_owned();
    let base = [
        "mean",
        "--truth",
        "euler:30,-20,45",
        "--samples",
        "5",
        "--out",
        &out,
        "--data-only",
    ];
    let with =
        |extra: &[&'static str]| -> Vec<String> { base.iter().chain(extra).map(|s| s.to_string()).collect() };
    for (extra, expect) in [
        (&["--theme", "sepia"][..], "give light or dark"),
        (&["--theme", ""][..], "give light or dark"),
        (&["--background", "blue"][..], "give opaque"),
        (&["--background", "blue"][..], "or transparent"),
    ] {
        let args = with(extra);
        let refs: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_refused(&so3anim(&refs), &args, expect);
        assert!(!dir.join("manifest.json").exists(), "{args:?} wrote a manifest");
    }
    // An MP4 has no alpha: refused before anything is written, naming the animated PNG instead.
    let video = dir.join("talk.mp4");
    let video_arg = video.to_string_lossy().into_owned();
    let args = [
        "interp",
        "--from",
        "euler:0,0,0",
        "--to",
        "euler:0,0,90",
        "--frames",
        "2",
        "--out",
        &out,
        "--background",
        "transparent",
        "--video",
        &video_arg,
    ];
    let message = assert_refused(&so3anim(&args), &args, "has no alpha channel");
    assert!(message.contains("talk.apng"), "{message}");
    assert!(!video.exists() && !dir.join("manifest.json").exists());
    // Valid values in any case, recorded even without images.
    let args = with(&["--theme", "Dark", "--background", "TRANSPARENT"]);
    run(&args);
    let m = manifest(&dir);
    assert_eq!(
        (m["theme"].as_str(), m["background"].as_str()),
        (Some("dark"), Some("transparent"))
    );
}
