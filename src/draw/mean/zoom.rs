//! The averaging layout's zoom on the errors: every sample's, mean's and iterate's rotation error
//! e = log(R_truthᵀ R) in degrees, in the truth's own frame, with all three components shown: a
//! square of (e_y, e_z), the turns about the truth's y and z axes (which tilt its x axis), and
//! under it a strip of e_x, the roll about the truth's x axis, on the same scale. The truth is at
//! 0 in both; |e| = d_R(R_truth, R), the error the bars show.

use super::{OUTLIER_COLOR, TRUTH_COLOR, TRUTH_LABEL, Text, trim_number};
use crate::draw::identity::Identified;
use crate::draw::labels::{PointLabel, place_labels};
use crate::draw::plot::{nice_ceil, nice_step, ticks_in};
use crate::draw::style::{self, Sizes, lighten, with_alpha};
use crate::draw::text::{MIN_TEXT_PX, fit_variant, measure};
use crate::draw::{Anchor, Color, DrawList, Overlay, Rect, TextStyle, Weight};
use crate::scene::mean::{MeanFrame, MeanScene};
use nalgebra::Rotation3;

/// The rotation error of `r` from the truth in the truth's frame, in degrees:
/// e = log(R_truthᵀ R) (its length is d_R(R_truth, R); e_x is the roll about the truth's x axis,
/// e_y and e_z the turns about its y and z axes).
pub fn error_vector_deg(truth: &Rotation3<f64>, r: &Rotation3<f64>) -> [f64; 3] {
    let e = crate::so3::log(&(truth.inverse() * r));
    [e.x.to_degrees(), e.y.to_degrees(), e.z.to_degrees()]
}

/// The zoom's half-width in degrees: every component of every mean's and iterate's error within
/// 3/4 of it, a 1-2-5 value, at least 1 degree; fixed for the whole animation.
fn zoom_half_width(scene: &MeanScene) -> f64 {
    let truth = &scene.params.truth;
    let largest = scene
        .means
        .iter()
        .flat_map(|m| {
            std::iter::once(m.rotation).chain(m.iterations.iter().flat_map(|it| it.iterates.iter().copied()))
        })
        .map(|r| error_vector_deg(truth, &r))
        .map(|e| e.iter().fold(0.0f64, |m, c| m.max(c.abs())))
        .fold(0.0f64, f64::max);
    nice_ceil((largest / 0.75).max(1.0), 1)
}

/// The errors near the truth, magnified: samples as dots (outliers grey), the truth as a cross,
/// the means on screen as labelled dots, and during an iterative stage the path of its iterates
/// so far; (e_y, e_z) in the square, e_x in the strip under it.
pub(super) fn error_zoom(
    list: &mut DrawList,
    scene: &MeanScene,
    frame: &MeanFrame,
    rect: Rect,
    s: &Sizes,
    t: &Text,
) {
    let truth = scene.params.truth;
    let half = zoom_half_width(scene);
    let pad = 8.0 * s.scale.max(0.6);
    let tick_w = measure(&format!("−{}", trim_number(half)), t.small, Weight::Regular)[0] + 6.0;
    let o = &mut list.overlay;
    o.rects.push((rect, style::PANEL_BACKGROUND));
    let (title, title_px) = fit_variant(
        &["Errors log(R_truthᵀR), degrees", "Errors, degrees"],
        t.body,
        Weight::Bold,
        rect.w - 2.0 * pad,
        MIN_TEXT_PX,
    );
    o.text(
        title,
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(title_px, style::INK).anchored(Anchor::TopCenter),
    );
    // Under the title, with room for half of the top e_z label, which is centred on the top line.
    let top = rect.y + pad + t.body + 8.0 + 0.5 * t.small;
    // Below the square: tick labels, the axis label, the roll strip and its label.
    let strip_h = (2.2 * t.small).max(14.0);
    let below = t.small + 3.0 + t.small + 8.0 + strip_h + t.small + 6.0;
    let side = (rect.w - 2.0 * pad - tick_w)
        .min(rect.y + rect.h - pad - below - top)
        .max(8.0);
    let area = Rect::new(
        rect.x + pad + tick_w + (rect.w - 2.0 * pad - tick_w - side) * 0.5,
        top,
        side,
        side,
    );
    let strip = Rect::new(
        area.x,
        area.y + side + t.small + 3.0 + t.small + 8.0,
        side,
        strip_h,
    );
    let px_x = |d: f64| area.x + ((d / half + 1.0) * 0.5) as f32 * side;
    let to_px =
        |d: [f64; 2]| -> [f32; 2] { [px_x(d[0]), area.y + ((1.0 - d[1] / half) * 0.5) as f32 * side] };
    let strip_y = strip.y + strip.h * 0.5;
    let inside = |d: f64| d.abs() <= half;
    // Grid, frames, ticks: two steps a side, or one where labels would be closer than 1.6 lines.
    let step = if side / 4.0 >= 1.6 * t.small {
        nice_step(half, 2)
    } else {
        nice_step(half, 1)
    };
    for k in ticks_in(-half, half, step) {
        let [x, y] = to_px([k, k]);
        let grid = if k == 0.0 {
            style::GUIDE
        } else {
            [0.92, 0.93, 0.95, 1.0]
        };
        o.line(vec![[x, area.y], [x, area.y + side]], 1.0, grid);
        o.line(vec![[area.x, y], [area.x + side, y]], 1.0, grid);
        o.line(vec![[x, strip.y], [x, strip.y + strip.h]], 1.0, grid);
        let label = trim_number(k).replace('-', "\u{2212}");
        o.text(
            label.clone(),
            [x, area.y + side + 3.0],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
        // The lowest e_z label sits above its line, clear of the e_y labels' row under the square.
        let anchor = if (k + half).abs() < 1e-9 * half {
            Anchor::BottomRight
        } else {
            Anchor::CenterRight
        };
        o.text(
            label,
            [area.x - 4.0, y],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(anchor),
        );
    }
    for r in [area, strip] {
        let (x0, y0, x1, y1) = (r.x, r.y, r.x + r.w, r.y + r.h);
        o.line(
            vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]],
            1.0,
            style::MUTED_INK,
        );
    }
    // The two axis captions: the fullest wording that fits the panel, centred under the square
    // and under the strip.
    let mut caption = |variants: &[&str], y: f32| {
        let (text, px) = fit_variant(
            variants,
            t.small,
            Weight::Regular,
            rect.w - 2.0 * pad,
            MIN_TEXT_PX,
        );
        o.text(
            text,
            [area.x + side * 0.5, y],
            TextStyle::regular(px, style::INK).anchored(Anchor::TopCenter),
        );
    };
    caption(
        &[
            "e_y: about the truth's y axis →   (↑ e_z: about its z)",
            "e_y →   (↑ e_z)",
        ],
        area.y + side + t.small + 6.0,
    );
    caption(
        &["e_x: the roll about the truth's x axis", "e_x: roll about x"],
        strip.y + strip.h + 3.0,
    );
    let dot = |o: &mut Overlay, p: [f32; 2], d: f32, c: Color| {
        o.line(vec![[p[0] - 0.25, p[1]], [p[0] + 0.25, p[1]]], d, c);
    };
    for sample in &scene.set.samples {
        let e = error_vector_deg(&truth, &sample.rotation);
        let c = if sample.is_outlier {
            OUTLIER_COLOR
        } else {
            with_alpha([0.45, 0.50, 0.62, 1.0], 0.55)
        };
        let size = 5.0 * s.scale.max(0.7);
        if inside(e[1]) && inside(e[2]) {
            dot(o, to_px([e[1], e[2]]), size, c);
        }
        if inside(e[0]) {
            dot(o, [px_x(e[0]), strip_y], size, c);
        }
    }
    let centre = to_px([0.0, 0.0]);
    let arm = 7.0 * s.scale.max(0.7);
    for c in [centre, [px_x(0.0), strip_y]] {
        o.line(vec![[c[0] - arm, c[1]], [c[0] + arm, c[1]]], 2.5, TRUTH_COLOR);
        o.line(vec![[c[0], c[1] - arm], [c[0], c[1] + arm]], 2.5, TRUTH_COLOR);
    }
    let active = frame.stage.method();
    let mut labels = vec![PointLabel {
        anchor: [centre[0] + arm * 0.5, centre[1] - arm * 0.5],
        text: TRUTH_LABEL.into(),
        color: TRUTH_COLOR,
    }];
    for mean in &scene.means {
        if !scene.shows(mean.method, frame) {
            continue;
        }
        let identity = mean.method.identity();
        let color = identity.color;
        let bold = active.is_none_or(|m| m == mean.method);
        if let (Some(it), Some(k), true) = (&mean.iterations, frame.iteration, active == Some(mean.method)) {
            let errors: Vec<[f64; 3]> = it.iterates[..=k]
                .iter()
                .map(|r| error_vector_deg(&truth, r))
                .collect();
            let path: Vec<[f32; 2]> = errors
                .iter()
                .filter(|e| inside(e[1]) && inside(e[2]))
                .map(|e| to_px([e[1], e[2]]))
                .collect();
            if path.len() >= 2 {
                o.line(path.clone(), 1.5, lighten(color, 0.2));
            }
            for p in path {
                dot(o, p, 5.0, lighten(color, 0.2));
            }
            for e in errors.iter().filter(|e| inside(e[0])) {
                dot(o, [px_x(e[0]), strip_y], 5.0, lighten(color, 0.2));
            }
        }
        let (rotation, _) = scene.shown_rotation(mean, frame);
        let e = error_vector_deg(&truth, &rotation);
        let (size, ring, c) = if bold {
            (8.0, Some(11.0), color)
        } else {
            (7.0, None, with_alpha(color, 0.6))
        };
        for (p, show) in [
            (to_px([e[1], e[2]]), inside(e[1]) && inside(e[2])),
            ([px_x(e[0]), strip_y], inside(e[0])),
        ] {
            if show {
                if let Some(ring) = ring {
                    dot(o, p, ring, style::PANEL_BACKGROUND);
                }
                dot(o, p, size, c);
            }
        }
        if bold && inside(e[1]) && inside(e[2]) {
            labels.push(PointLabel {
                anchor: to_px([e[1], e[2]]),
                text: identity.label.to_string(),
                color: identity.ink(),
            });
        }
    }
    place_labels(&mut list.overlay, &area, centre, labels, t.small);
}
