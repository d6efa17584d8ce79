//! The averaging layout's zoom on the x tips: every sample's, mean's and iterate's x axis tip seen
//! from the truth's, in degrees, with the truth as a cross and the means labelled.

use super::{OUTLIER_COLOR, TRUTH_COLOR, TRUTH_LABEL, Text, trim_number};
use crate::draw::identity::Identified;
use crate::draw::labels::{PointLabel, place_labels};
use crate::draw::plot::{nice_ceil, nice_step, ticks_in};
use crate::draw::style::{self, Sizes, lighten, with_alpha};
use crate::draw::text::measure;
use crate::draw::{AXIS_COLORS, Anchor, Color, DrawList, Overlay, Rect, TextStyle, Weight};
use crate::scene::mean::{MeanFrame, MeanScene};
use nalgebra::Rotation3;

/// Where the x tip of `r` lies seen from the truth's x tip, in degrees: the angles
/// (atan2(p . u, p . t), atan2(p . v, p . t)) of p = R e_x towards u = R_truth e_y and
/// v = R_truth e_z, t = R_truth e_x. `None` on the far hemisphere (p . t <= 0).
pub fn x_tip_offset(truth: &Rotation3<f64>, r: &Rotation3<f64>) -> Option<[f64; 2]> {
    let p = r.matrix().column(0).into_owned();
    let m = truth.matrix();
    let depth = p.dot(&m.column(0));
    (depth > 0.0).then(|| {
        [
            p.dot(&m.column(1)).atan2(depth).to_degrees(),
            p.dot(&m.column(2)).atan2(depth).to_degrees(),
        ]
    })
}

/// The zoom's half-width in degrees: every mean and iterate within 3/4 of it, a 1-2-5 value,
/// at least 1 degree; fixed for the whole animation.
fn zoom_half_width(scene: &MeanScene) -> f64 {
    let truth = &scene.params.truth;
    let largest = scene
        .means
        .iter()
        .flat_map(|m| {
            std::iter::once(m.rotation).chain(m.iterations.iter().flat_map(|it| it.iterates.iter().copied()))
        })
        .filter_map(|r| x_tip_offset(truth, &r))
        .map(|o| o[0].abs().max(o[1].abs()))
        .fold(0.0f64, f64::max);
    let wanted = (largest / 0.75).max(1.0);
    nice_ceil(wanted, 1)
}

/// The x tips near the truth's, magnified: samples as dots (outliers grey), the truth as a
/// cross, the means on screen as labelled dots, and during an iterative stage the path of its
/// iterates so far.
pub(super) fn x_tip_zoom(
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
    o.text(
        "x-axis tips, zoomed on the truth's",
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(t.body, style::INK).anchored(Anchor::TopCenter),
    );
    let top = rect.y + pad + t.body + 8.0;
    let side = (rect.w - 2.0 * pad - tick_w).min(rect.y + rect.h - pad - 2.0 * t.small - 10.0 - top);
    let area = Rect::new(
        rect.x + pad + tick_w + (rect.w - 2.0 * pad - tick_w - side) * 0.5,
        top,
        side,
        side,
    );
    let to_px = |d: [f64; 2]| -> [f32; 2] {
        [
            area.x + ((d[0] / half + 1.0) * 0.5) as f32 * side,
            area.y + ((1.0 - d[1] / half) * 0.5) as f32 * side,
        ]
    };
    let inside = |d: &[f64; 2]| d[0].abs() <= half && d[1].abs() <= half;
    // Grid, frame, ticks.
    let step = nice_step(half, 2);
    for k in ticks_in(-half, half, step) {
        let [x, y] = to_px([k, k]);
        let grid = if k == 0.0 {
            style::GUIDE
        } else {
            [0.92, 0.93, 0.95, 1.0]
        };
        o.line(vec![[x, area.y], [x, area.y + side]], 1.0, grid);
        o.line(vec![[area.x, y], [area.x + side, y]], 1.0, grid);
        let label = trim_number(k).replace('-', "\u{2212}");
        o.text(
            label.clone(),
            [x, area.y + side + 3.0],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
        o.text(
            label,
            [area.x - 4.0, y],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::CenterRight),
        );
    }
    let (x0, y0, x1, y1) = (area.x, area.y, area.x + side, area.y + side);
    o.line(
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]],
        1.0,
        style::MUTED_INK,
    );
    o.text(
        "degrees towards the truth's y axis →   (↑ towards z)",
        [area.x + side * 0.5, area.y + side + t.small + 6.0],
        TextStyle::regular(t.small, style::INK).anchored(Anchor::TopCenter),
    );
    let dot = |o: &mut Overlay, p: [f32; 2], d: f32, c: Color| {
        o.line(vec![[p[0] - 0.25, p[1]], [p[0] + 0.25, p[1]]], d, c);
    };
    for sample in &scene.set.samples {
        if let Some(d) = x_tip_offset(&truth, &sample.rotation).filter(inside) {
            let c = if sample.is_outlier {
                OUTLIER_COLOR
            } else {
                with_alpha(lighten(AXIS_COLORS[0], 0.3), 0.7)
            };
            dot(o, to_px(d), 5.0 * s.scale.max(0.7), c);
        }
    }
    let centre = to_px([0.0, 0.0]);
    let arm = 7.0 * s.scale.max(0.7);
    o.line(
        vec![[centre[0] - arm, centre[1]], [centre[0] + arm, centre[1]]],
        2.5,
        TRUTH_COLOR,
    );
    o.line(
        vec![[centre[0], centre[1] - arm], [centre[0], centre[1] + arm]],
        2.5,
        TRUTH_COLOR,
    );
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
            let path: Vec<[f32; 2]> = it.iterates[..=k]
                .iter()
                .filter_map(|r| x_tip_offset(&truth, r))
                .map(to_px)
                .collect();
            if path.len() >= 2 {
                o.line(path.clone(), 1.5, lighten(color, 0.2));
            }
            for p in path {
                dot(o, p, 5.0, lighten(color, 0.2));
            }
        }
        let (rotation, _) = scene.shown_rotation(mean, frame);
        if let Some(d) = x_tip_offset(&truth, &rotation).filter(inside) {
            let p = to_px(d);
            if bold {
                dot(o, p, 11.0, style::PANEL_BACKGROUND);
                dot(o, p, 8.0, color);
                labels.push(PointLabel {
                    anchor: p,
                    text: identity.label.to_string(),
                    color: identity.ink(),
                });
            } else {
                dot(o, p, 7.0, with_alpha(color, 0.6));
            }
        }
    }
    place_labels(&mut list.overlay, &area, centre, labels, t.small);
}
