//! Labels beside points: a small solver that places text next to the points it names (frames'
//! tips, dots in a zoom) without two labels overlapping, with leader lines where a label had to
//! move. Generic: any layout with labelled points uses it.

use super::style::{self, with_alpha};
use super::text::{label_box, measure};
use super::{Color, Label, Overlay, Rect, TextStyle, Weight};

/// A label to place beside a point, in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct PointLabel {
    /// The point it labels.
    pub anchor: [f32; 2],
    pub text: String,
    pub color: Color,
}

/// Places bold labels of `size` px beside their anchors inside `viewport`, on the side away from
/// `centre` (right of anchors right of it, left of the others), and moves each vertically away
/// from the centre (up above it, down below it, turning round at the viewport's edge) past every
/// label already placed, so that no two overlap where the viewport has room; labels nearer the centre (vertically) are placed
/// first. A label moved away from its anchor gets a thin leader line; each sits on a light box.
/// Returns the boxes, in placing order.
pub fn place_labels(
    overlay: &mut Overlay,
    viewport: &Rect,
    centre: [f32; 2],
    labels: Vec<PointLabel>,
    size: f32,
) -> Vec<Rect> {
    let line_h = measure("Ag", size, Weight::Bold)[1];
    let mut placed: Vec<(PointLabel, [f32; 2], f32)> = labels
        .into_iter()
        .map(|l| {
            let w = measure(&l.text, size, Weight::Bold)[0];
            let anchor = l.anchor;
            (l, anchor, w)
        })
        .collect();
    placed.sort_by(|a, b| (a.1[1] - centre[1]).abs().total_cmp(&(b.1[1] - centre[1]).abs()));
    let (gap, h) = (2.0, line_h);
    // A label taller than the viewport's room sits at its top (bottom < top would make clamp panic).
    let top = viewport.y + 2.0;
    let bottom = (viewport.y + viewport.h - h - 2.0).max(top);
    let mut boxes: Vec<Rect> = Vec::new();
    for (label, anchor, w) in placed {
        let right = anchor[0] >= centre[0];
        let x = if right {
            anchor[0] + 6.0
        } else {
            anchor[0] - 6.0 - w
        };
        let x = x.min(viewport.x + viewport.w - w - 4.0).max(viewport.x + 4.0);
        let up = anchor[1] < centre[1];
        let mut y = (anchor[1] - h * 0.5).clamp(top, bottom);
        let overlaps = |y: f32, b: &Rect| {
            x < b.x + b.w + gap && b.x < x + w + gap && y < b.y + b.h + gap && b.y < y + h + gap
        };
        // Step past every box it overlaps, away from the centre; turn round at the viewport's edge.
        let mut direction_up = up;
        for _ in 0..2 * boxes.len() + 2 {
            let Some(b) = boxes.iter().find(|b| overlaps(y, b)) else {
                break;
            };
            y = if direction_up {
                b.y - gap - h
            } else {
                b.y + b.h + gap
            };
            if y < top || y > bottom {
                direction_up = !direction_up;
                y = y.clamp(top, bottom);
            }
        }
        boxes.push(Rect::new(x, y, w, h));
        let centre_y = y + h * 0.5;
        if (centre_y - anchor[1]).abs() > h * 0.6 {
            let end_x = if right { x - 1.0 } else { x + w + 1.0 };
            overlay.line(vec![anchor, [end_x, centre_y]], 1.0, with_alpha(label.color, 0.7));
        }
        overlay.rects.push((
            Rect::new(x - 2.0, y, w + 4.0, h),
            with_alpha(style::PANEL_BACKGROUND, 0.8),
        ));
        overlay.text(label.text, [x, y], TextStyle::bold(size, label.color));
    }
    boxes
}

/// Adds `label` (placed on its point, e.g. an axis name at a tip) to `overlay`, moved into
/// `within` if its box sticks out, and then, if it overlaps a box of `taken`, shifted up or down
/// by the least multiple of a quarter of its height (up to three heights) that clears them all
/// inside `within`; where no shift does, it stays put. Its box joins `taken`.
pub fn push_clear(overlay: &mut Overlay, label: Label, within: &Rect, taken: &mut Vec<[f32; 4]>) {
    let [x0, y0, x1, y1] = label_box(&label);
    let (w, h) = (x1 - x0, y1 - y0);
    // Into `within` (the left/top edge wins when the box is larger).
    let dx = (within.x + within.w - x1).min(0.0).max(within.x - x0);
    let dy = (within.y + within.h - y1).min(0.0).max(within.y - y0);
    let (x0, y0) = (x0 + dx, y0 + dy);
    let clear = |y: f32| {
        y >= within.y - 0.01
            && y + h <= within.y + within.h + 0.01
            && taken
                .iter()
                .all(|b| x0 + w <= b[0] || b[2] <= x0 || y + h <= b[1] || b[3] <= y)
    };
    let shift = (0..=12)
        .flat_map(|k| [k as f32 * 0.25 * h, -(k as f32) * 0.25 * h])
        .find(|s| clear(y0 + s))
        .unwrap_or(0.0);
    taken.push([x0, y0 + shift, x0 + w, y0 + shift + h]);
    let pos = [label.pos[0] + dx, label.pos[1] + dy + shift];
    overlay.push_label(Label { pos, ..label });
}

#[cfg(test)]
mod tests {
    use super::*;

    fn label(anchor: [f32; 2], text: &str) -> PointLabel {
        PointLabel {
            anchor,
            text: text.into(),
            color: [0.0, 0.0, 0.0, 1.0],
        }
    }

    fn overlap(a: &Rect, b: &Rect) -> bool {
        a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h
    }

    #[test]
    fn crowded_labels_spread_out_without_overlapping_and_stay_inside() {
        let viewport = Rect::new(0.0, 0.0, 400.0, 300.0);
        let centre = [200.0, 150.0];
        // Seven labels on nearly the same point above-right of the centre, one far away.
        let mut labels: Vec<PointLabel> = (0..7)
            .map(|k| label([260.0 + k as f32, 100.0 + 0.5 * k as f32], &format!("mean {k}")))
            .collect();
        labels.push(label([60.0, 250.0], "alone"));
        let mut overlay = Overlay::default();
        let boxes = place_labels(&mut overlay, &viewport, centre, labels, 12.0);
        assert_eq!(boxes.len(), 8);
        assert_eq!(overlay.labels.len(), 8);
        for (i, a) in boxes.iter().enumerate() {
            assert!(a.x >= viewport.x && a.x + a.w <= viewport.x + viewport.w, "{a:?}");
            assert!(a.y >= viewport.y && a.y + a.h <= viewport.y + viewport.h, "{a:?}");
            for b in &boxes[i + 1..] {
                assert!(!overlap(a, b), "{a:?} overlaps {b:?}");
            }
        }
        // Those that moved off their anchor got a leader line; the lone one did not move.
        let alone = overlay.labels.iter().find(|l| l.text == "alone").unwrap();
        assert!(
            alone.pos[0] + measure("alone", 12.0, Weight::Bold)[0] <= 60.0,
            "left of its anchor, away from the centre"
        );
        assert!(
            overlay.lines.len() >= 5 && overlay.lines.len() <= 6,
            "{}",
            overlay.lines.len()
        );
    }
}
