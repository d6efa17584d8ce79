//! Every mode at every slide size, checked on its DrawList (`so3anim::draw::check`): no two text
//! boxes overlap, every text box and panel lies inside its parent and the image, no 3D viewport
//! leaves the image or covers another. A size too small for a layout names the smallest that
//! works (tests/scenes/sizes.rs).

use crate::support::SLIDE_SIZES;
use so3anim::cli::OutputOptions;
use so3anim::draw::animation::{Animation, InterpAnimation};
use so3anim::draw::check::defects;
use so3anim::draw::interp::View;
use so3anim::draw::text::with_font_scale;
use so3anim::scene::interp::InterpScene;
use so3anim::so3::euler::from_euler_xyz_degrees as euler;
use so3anim::so3::interp::Method;

/// The interp comparison of the gallery's pair, every compared method, in `views`.
fn interp_in(views: &[View], out: &OutputOptions) -> Box<dyn Animation> {
    let (from, to) = (euler(120.0, 20.0, 60.0), euler(-100.0, -30.0, -120.0));
    let scene = InterpScene::new(from, to, &Method::COMPARED, out.frames);
    Box::new(InterpAnimation::new(scene, "interp", out.width, out.height).with_views(views))
}

/// Every layout checked, at `out`'s size: the default gallery (one example of every mode; a new
/// mode joins it), then the variants it does not show, one line each.
fn layouts(out: &OutputOptions) -> Vec<Box<dyn Animation>> {
    let mut all = so3anim::app::gallery_animations(out).expect("the gallery builds");
    all.push(interp_in(&View::ALL, out));
    all.push(interp_in(&[View::Ball], out));
    all.push(interp_in(&[View::Quaternion, View::Ball], out));
    all.push(interp_in(&[View::Sphere], out));
    all
}

/// The frames checked: the first, two in between and the last.
fn frames_of(n: usize) -> Vec<usize> {
    let mut f = vec![0, n / 3, (2 * n) / 3, n - 1];
    f.dedup();
    f
}

/// The defects of `animation`'s `frames`, each named with the layout (`k` in [`layouts`]), the
/// size and the frame; a frame that does not lay out is one.
fn defects_of(animation: &dyn Animation, k: usize, frames: &[usize]) -> Vec<String> {
    let name = animation.name();
    let mut found = Vec::new();
    for &index in frames {
        match animation.draw(index) {
            Err(e) => found.push(format!("{name} #{k} frame {index}: {e}")),
            Ok(list) => found.extend(
                defects(&list)
                    .into_iter()
                    .map(|d| format!("{name} #{k} at {}x{} frame {index}: {d}", list.width, list.height)),
            ),
        }
    }
    found
}

/// The options of a run at `width` x `height` (a few frames where the mode takes --frames).
fn options(width: u32, height: u32) -> OutputOptions {
    OutputOptions {
        frames: 7,
        width,
        height,
        quiet: true,
        ..Default::default()
    }
}

#[test]
fn every_mode_lays_out_at_every_slide_size() {
    let mut found = Vec::new();
    // The ik layouts that draw a legend at the design size, by index in `layouts`: every other
    // slide size must draw it too (portrait ik once left it out for want of width). Other modes'
    // plots repeat colours their panels name, and may leave a legend out where narrow.
    let mut with_legend: Option<Vec<bool>> = None;
    for (width, height) in SLIDE_SIZES {
        let legends: Vec<bool> = layouts(&options(width, height))
            .iter()
            .enumerate()
            .map(|(k, animation)| {
                let n = animation.frame_count();
                found.extend(defects_of(animation.as_ref(), k, &frames_of(n)));
                let last = animation.draw(n - 1).ok();
                animation.name().starts_with("ik")
                    && last.is_some_and(|l| l.overlay.panels.iter().any(|p| p.name == "legend"))
            })
            .collect();
        match &with_legend {
            None => with_legend = Some(legends),
            Some(design) => {
                for (k, (had, has)) in design.iter().zip(&legends).enumerate() {
                    if *had && !has {
                        found.push(format!("layout #{k} at {width}x{height} leaves out its legend"));
                    }
                }
            }
        }
    }
    assert!(found.is_empty(), "{} defects:\n{}", found.len(), found.join("\n"));
}

/// The first size a "give at least WxH" message names.
fn named_size(message: &str) -> Option<(u32, u32)> {
    let (_, rest) = message.split_once("give at least ")?;
    let (w, h) = rest.split_whitespace().next()?.split_once('x')?;
    Some((w.parse().ok()?, h.parse().ok()?))
}

/// `--font-scale 1.5` (the back rows of a lecture hall): every mode at every slide size lays out
/// cleanly with its text half as large again, or names the smallest size that works, which does.
/// Made and drawn inside the font scale, as `so3anim` runs a job (some drawings lay out when made).
#[test]
fn every_mode_lays_out_with_larger_text_or_names_a_size() {
    with_font_scale(1.5, || {
        let mut found = Vec::new();
        for (width, height) in SLIDE_SIZES {
            for (k, animation) in layouts(&options(width, height)).iter().enumerate() {
                let last = animation.frame_count() - 1;
                match animation.draw(0) {
                    Ok(_) => found.extend(defects_of(animation.as_ref(), k, &[0, last])),
                    Err(e) => {
                        let message = e.to_string();
                        let Some((w, h)) = named_size(&message) else {
                            found.push(format!(
                                "{} #{k} at {width}x{height}: {message}",
                                animation.name()
                            ));
                            continue;
                        };
                        found.extend(defects_of(layouts(&options(w, h))[k].as_ref(), k, &[0]));
                    }
                }
            }
        }
        assert!(found.is_empty(), "{} defects:\n{}", found.len(), found.join("\n"));
    });
}

/// `--font-scale` multiplies every label's size (above the text floor) and nothing else: the
/// header title of every mode at 1280x720 is 1.5 times as large, the image the same size.
#[test]
fn the_font_scale_multiplies_text_sizes() {
    let plain = layouts(&options(1280, 720));
    let larger = with_font_scale(1.5, || layouts(&options(1280, 720)));
    for (a, b) in plain.iter().zip(&larger) {
        let p = a.draw(0).unwrap();
        let l = with_font_scale(1.5, || b.draw(0)).unwrap();
        assert_eq!((p.width, p.height), (l.width, l.height));
        let title = |l: &so3anim::draw::DrawList| l.overlay.labels[0].size_px;
        let ratio = title(&l) / title(&p);
        assert!(
            (ratio - 1.5).abs() < 0.02,
            "{}: the title grew {ratio} times",
            a.name()
        );
    }
}
