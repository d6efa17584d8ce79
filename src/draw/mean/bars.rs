//! The averaging layout's error bars: each method's geodesic error to the truth, in degrees, on
//! one scale for the whole animation.

use super::{Text, method_label, trim_number};
use crate::draw::identity::Identified;
use crate::draw::plot::{nice_ceil, nice_step};
use crate::draw::style::{self, Sizes};
use crate::draw::text::{MIN_TEXT_PX, fit_variant, measure};
use crate::draw::{Anchor, DrawList, Rect, TextStyle, Weight};
use crate::scene::mean::{MeanFrame, MeanScene};

/// The panel's inner padding.
fn pad(s: &Sizes) -> f32 {
    10.0 * s.scale.max(0.6)
}

/// The height the bar panel needs for `rows` methods, each a name's line height and 4 px: the
/// title, the rows, the degree axis with its labels, the padding ([`error_bars`]).
pub(super) fn bar_rows_min_height(rows: usize, s: &Sizes, t: &Text) -> f32 {
    2.0 * pad(s) + t.heading + 10.0 * s.scale + rows as f32 * (t.body + 4.0) + t.small + 8.0
}

/// The largest error any bar shows over the whole animation (means and every iterate), degrees.
fn bar_scale_deg(scene: &MeanScene) -> f64 {
    let largest = scene
        .means
        .iter()
        .flat_map(|m| {
            let iterates = m
                .iterations
                .iter()
                .flat_map(|it| it.iterates.iter())
                .map(|r| crate::so3::metrics::geodesic(&scene.params.truth, r));
            std::iter::once(m.error).chain(iterates)
        })
        .fold(0.0f64, f64::max)
        .to_degrees();
    if largest <= 0.0 {
        return 1.0;
    }
    nice_ceil(largest, 4)
}

/// One horizontal bar per method: d_R(truth, mean) in degrees (the current iterate's during an
/// iterative stage; "not yet" before it).
pub(super) fn error_bars(
    list: &mut DrawList,
    scene: &MeanScene,
    frame: &MeanFrame,
    rect: Rect,
    s: &Sizes,
    t: &Text,
) {
    let o = &mut list.overlay;
    o.rects.push((rect, style::PANEL_BACKGROUND));
    let pad = pad(s);
    let (title, title_px) = fit_variant(
        &[
            "Geodesic error to the truth, d(R̄, R_truth)",
            "Error d(R̄, R_truth)",
        ],
        t.heading,
        Weight::Bold,
        rect.w - 2.0 * pad,
        MIN_TEXT_PX,
    );
    o.text(
        title,
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(title_px, style::INK).anchored(Anchor::TopCenter),
    );
    let top = rect.y + pad + t.heading + 10.0 * s.scale;
    let axis_h = t.small + 8.0;
    let n = scene.means.len().max(1);
    let row_h = ((rect.y + rect.h - pad - axis_h - top) / n as f32).min(34.0 * s.scale.max(0.6));
    let name_w = scene
        .means
        .iter()
        .map(|m| measure(method_label(m.method), t.body, Weight::Regular)[0])
        .fold(0.0, f32::max);
    let value_w = measure("888.88°", t.body, Weight::Regular)[0];
    let bar_x = rect.x + pad + name_w + 10.0;
    let bar_w = (rect.x + rect.w - pad - value_w - 8.0 - bar_x).max(10.0);
    let scale = bar_scale_deg(scene);
    for (i, mean) in scene.means.iter().enumerate() {
        let y = top + i as f32 * row_h;
        let color = mean.method.identity().color;
        o.text(
            method_label(mean.method),
            [bar_x - 10.0, y + row_h * 0.5],
            TextStyle::regular(t.body, style::INK).anchored(Anchor::CenterRight),
        );
        if !scene.shows(mean.method, frame) {
            o.text(
                "its iterations come next",
                [bar_x, y + row_h * 0.5],
                TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::CenterLeft),
            );
            continue;
        }
        let (_, error) = scene.shown_rotation(mean, frame);
        let deg = error.to_degrees();
        let len = (bar_w * (deg / scale) as f32).clamp(0.0, bar_w);
        o.rects.push((
            Rect::new(bar_x, y + row_h * 0.2, len.max(1.0), row_h * 0.6),
            color,
        ));
        o.text(
            format!("{deg:.2}°"),
            [bar_x + len + 6.0, y + row_h * 0.5],
            TextStyle::regular(t.body, style::INK).anchored(Anchor::CenterLeft),
        );
    }
    // A degree axis under the bars.
    let axis_y = top + n as f32 * row_h + 2.0;
    o.line(
        vec![[bar_x, axis_y], [bar_x + bar_w, axis_y]],
        1.0,
        style::MUTED_INK,
    );
    // As many ticks (up to 4 steps) as leave each label twice its width.
    let label_w = measure(&format!("{}°", trim_number(scale)), t.small, Weight::Regular)[0];
    let steps = ((bar_w / (2.0 * label_w)).floor() as usize).clamp(1, 4);
    let step = nice_step(scale, steps);
    let ticks = (scale / step + 1e-9).floor() as usize;
    for k in 0..=ticks {
        let v = k as f64 * step;
        let x = bar_x + bar_w * (v / scale) as f32;
        o.line(vec![[x, axis_y], [x, axis_y + 4.0]], 1.0, style::MUTED_INK);
        o.text(
            format!("{}°", trim_number(v)),
            [x, axis_y + 5.0],
            TextStyle::regular(t.small, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
}
