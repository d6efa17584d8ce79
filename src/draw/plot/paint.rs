//! Painting: emits a [`PlotLayout`] into an [`Overlay`] as rectangles, lines and labels, in the
//! order that puts the first series on top. Nothing here decides where anything goes.

use super::Plot;
use super::clip::dash_runs;
use super::layout::{PlotLayout, legend_row};
use crate::draw::text::TextStyle;
use crate::draw::{Anchor, Color, Overlay, Rect};

pub(super) const PANEL_BG: Color = [1.0, 1.0, 1.0, 1.0];
const PANEL_BORDER: Color = [0.78, 0.79, 0.82, 1.0];
const FRAME: Color = [0.35, 0.36, 0.40, 1.0];
const GRID: Color = [0.90, 0.91, 0.93, 1.0];
const TEXT: Color = [0.12, 0.12, 0.14, 1.0];
const MUTED_TEXT: Color = [0.30, 0.31, 0.35, 1.0];
/// The colour of the cursor line.
pub const CURSOR: Color = [0.25, 0.25, 0.28, 0.85];
const LEGEND_BG: Color = [1.0, 1.0, 1.0, 0.92];

/// A small filled dot: a very short round-capped line `diameter` wide.
pub fn dot(overlay: &mut Overlay, at: [f32; 2], diameter: f32, color: Color) {
    overlay.line(
        vec![[at[0] - 0.25, at[1]], [at[0] + 0.25, at[1]]],
        diameter,
        color,
    );
}

/// A rectangle outline of `width` pixels, as one closed polyline.
pub fn outline(overlay: &mut Overlay, r: &Rect, width: f32, color: Color) {
    let (x0, y0, x1, y1) = (r.x, r.y, r.x + r.w, r.y + r.h);
    overlay.line(
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]],
        width,
        color,
    );
}

/// Emits `plot` as laid out in `layout` ([`Plot::layout`] of the same plot).
pub(super) fn paint(plot: &Plot, layout: &PlotLayout, overlay: &mut Overlay) {
    let (r, area, sz) = (plot.rect, layout.area, &layout.sizes);
    let u = sz.unit;
    let tick_text = TextStyle::regular(sz.tick, MUTED_TEXT);

    // Panel, grid, frame. Its labels belong to the panel (crate::draw::check).
    let opened = overlay.open(format!("plot {:?}", plot.title), r);
    let thin = sz.thin_line;
    overlay.rects.push((r, PANEL_BG));
    outline(overlay, &r, thin, PANEL_BORDER);
    for tick in &layout.x_ticks {
        let x = tick.px;
        overlay.line(vec![[x, area.y], [x, area.y + area.h]], thin, GRID);
        overlay.line(
            vec![[x, area.y + area.h], [x, area.y + area.h + sz.tick_len]],
            thin,
            FRAME,
        );
        overlay.text(
            tick.label.clone(),
            tick.label_pos,
            tick_text.anchored(Anchor::TopCenter),
        );
    }
    for tick in &layout.y_ticks {
        let y = tick.px;
        overlay.line(vec![[area.x, y], [area.x + area.w, y]], thin, GRID);
        overlay.line(vec![[area.x - sz.tick_len, y], [area.x, y]], thin, FRAME);
        overlay.text(
            tick.label.clone(),
            tick.label_pos,
            tick_text.anchored(Anchor::CenterRight),
        );
    }
    for &y in &layout.y_minor_px {
        overlay.line(vec![[area.x - sz.tick_len * 0.6, y], [area.x, y]], thin, FRAME);
    }
    outline(overlay, &area, thin, FRAME);

    // Labels and title.
    if let Some(t) = &layout.title {
        let style = TextStyle::bold(t.size_px, TEXT).anchored(Anchor::TopCenter);
        overlay.text(t.text.clone(), t.pos, style);
    }
    if let Some(t) = &layout.y_label {
        overlay.text(t.text.clone(), t.pos, TextStyle::regular(t.size_px, TEXT));
    }
    if let Some(t) = &layout.x_label {
        let style = TextStyle::regular(t.size_px, TEXT).anchored(Anchor::BottomCenter);
        overlay.text(t.text.clone(), t.pos, style);
    }

    // Curves, the last series first, so that the first lies on top.
    for (series, pieces) in plot.series.iter().zip(&layout.curves).rev() {
        for piece in pieces {
            overlay.line(piece.clone(), sz.curve_width, series.color);
        }
    }

    // Cursor and its dots (the first series' on top), then markers.
    if let Some(cx) = plot.cursor_x
        && let Some(x) = layout.x_px_within(cx)
    {
        overlay.line(vec![[x, area.y], [x, area.y + area.h]], sz.cursor_width, CURSOR);
        for series in plot.series.iter().rev() {
            let at = series.y_at(cx).and_then(|y| layout.to_px(cx, y));
            if let Some(p) = at.filter(|p| layout.inside(*p)) {
                dot(overlay, p, sz.cursor_ring, PANEL_BG);
                dot(overlay, p, sz.cursor_dot, series.color);
            }
        }
    }
    for marker in &plot.markers {
        let at = layout.to_px(marker.at[0], marker.at[1]);
        if let Some(p) = at.filter(|p| layout.inside(*p)) {
            dot(overlay, p, sz.marker_dot, marker.color);
            if let Some(label) = &marker.label {
                let pos = [p[0] + 6.0 * u, p[1] - 4.0 * u];
                let style = TextStyle::regular(sz.tick, TEXT).anchored(Anchor::BottomLeft);
                overlay.text(label.clone(), pos, style);
            }
        }
    }

    // Legend.
    if let Some((b, _)) = layout.legend {
        let legend = overlay.open("legend", b);
        overlay.rects.push((b, LEGEND_BG));
        outline(overlay, &b, thin, PANEL_BORDER);
        let row = legend_row(sz);
        for (i, series) in plot.series.iter().enumerate() {
            let y = b.y + 4.0 * u + row * (i as f32 + 0.5);
            let x0 = b.x + 6.0 * u;
            let swatch = vec![vec![[x0, y], [x0 + sz.legend_swatch, y]]];
            let pieces = if series.dashed {
                dash_runs(&swatch, 6.0 * u, 4.0 * u)
            } else {
                swatch
            };
            for piece in pieces {
                overlay.line(piece, sz.curve_width + 0.5 * u, series.color);
            }
            let pos = [x0 + sz.legend_swatch + 6.0 * u, y];
            let style = TextStyle::regular(sz.tick, TEXT).anchored(Anchor::CenterLeft);
            overlay.text(series.name.clone(), pos, style);
        }
        overlay.close(legend);
    }
    overlay.close(opened);
}
