//! Every mode at every slide size, checked on its DrawList (`so3anim::draw::check`): no two text
//! boxes overlap, every text box and panel lies inside its parent and the image, no 3D viewport
//! leaves the image or covers another. A size too small for a layout names the smallest that
//! works (tests/scenes/sizes.rs).

use crate::support::SLIDE_SIZES;
use so3anim::cli::OutputOptions;
use so3anim::draw::animation::{Animation, InterpAnimation};
use so3anim::draw::check::defects;
use so3anim::draw::interp::View;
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

#[test]
fn every_mode_lays_out_at_every_slide_size() {
    let mut found = Vec::new();
    for (width, height) in SLIDE_SIZES {
        let out = OutputOptions {
            frames: 7,
            width,
            height,
            quiet: true,
            ..Default::default()
        };
        for (k, animation) in layouts(&out).iter().enumerate() {
            let name = animation.name();
            for index in frames_of(animation.frame_count()) {
                match animation.draw(index) {
                    Err(e) => found.push(format!("{name} #{k} at {width}x{height}: {e}")),
                    Ok(list) => found.extend(
                        defects(&list)
                            .into_iter()
                            .map(|d| format!("{name} #{k} at {width}x{height} frame {index}: {d}")),
                    ),
                }
            }
        }
    }
    assert!(found.is_empty(), "{} defects:\n{}", found.len(), found.join("\n"));
}
