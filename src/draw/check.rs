//! The layout check: what "lays out without overlap or clipping" means, tested on a
//! [`DrawList`] alone (no GPU). [`defects`] lists, in words,
//!
//! - a label whose box ([`label_box`]: advance width by line height) leaves the image or the
//!   [`Panel`] it belongs to;
//! - a panel that leaves the image or its parent panel;
//! - two labels whose boxes overlap by more than [`SLACK`] in both x and y (touching is not
//!   overlapping), and two 3D viewports that overlap;
//! - a 3D viewport that leaves the image;
//! - a label below [`MIN_TEXT_PX`], or at a position that is not finite.
//!
//! Every mode's frames pass it at every slide size (tests/scenes/layout.rs).

use super::text::{MIN_TEXT_PX, label_box};
use super::{DrawList, Label, Rect};

/// How far, in pixels, a box may cross an edge or another box: rounding, not a defect.
pub const SLACK: f32 = 0.5;

fn rect_box(r: &Rect) -> [f32; 4] {
    [r.x, r.y, r.x + r.w, r.y + r.h]
}

/// Whether `inner` lies inside `outer`, up to [`SLACK`].
fn inside(inner: [f32; 4], outer: [f32; 4]) -> bool {
    inner[0] >= outer[0] - SLACK
        && inner[1] >= outer[1] - SLACK
        && inner[2] <= outer[2] + SLACK
        && inner[3] <= outer[3] + SLACK
}

/// Whether two boxes overlap by more than [`SLACK`] in both directions.
fn overlap(a: [f32; 4], b: [f32; 4]) -> bool {
    a[2].min(b[2]) - a[0].max(b[0]) > SLACK && a[3].min(b[3]) - a[1].max(b[1]) > SLACK
}

fn describe(l: &Label) -> String {
    format!("{:?} ({:.1} px)", l.text, l.size_px)
}

fn fmt_box(b: [f32; 4]) -> String {
    format!("[{:.1}, {:.1}, {:.1}, {:.1}]", b[0], b[1], b[2], b[3])
}

/// Every defect of `list`'s layout, one sentence each; empty when it lays out cleanly.
pub fn defects(list: &DrawList) -> Vec<String> {
    let image = [0.0, 0.0, list.width as f32, list.height as f32];
    let panels = &list.overlay.panels;
    let panel_box = |i: Option<usize>| i.and_then(|i| panels.get(i)).map_or(image, |p| rect_box(&p.rect));
    let panel_name = |i: Option<usize>| {
        i.and_then(|i| panels.get(i))
            .map_or("the image".to_owned(), |p| format!("panel {:?}", p.name))
    };
    let mut out = Vec::new();
    for (i, p) in panels.iter().enumerate() {
        let b = rect_box(&p.rect);
        if !b.iter().all(|v| v.is_finite()) || p.rect.w < 0.0 || p.rect.h < 0.0 {
            out.push(format!("panel {:?} is {:?}", p.name, p.rect));
        } else if !inside(b, image) {
            out.push(format!("panel {:?} {} leaves the image", p.name, fmt_box(b)));
        } else if p.parent.is_some_and(|q| q >= i) {
            out.push(format!("panel {:?} names a later parent", p.name));
        } else if !inside(b, panel_box(p.parent)) {
            out.push(format!(
                "panel {:?} {} leaves its parent {} {}",
                p.name,
                fmt_box(b),
                panel_name(p.parent),
                fmt_box(panel_box(p.parent))
            ));
        }
    }
    let boxes: Vec<(&Label, [f32; 4])> = list
        .overlay
        .labels
        .iter()
        .filter(|l| !l.text.trim().is_empty())
        .map(|l| (l, label_box(l)))
        .collect();
    for (l, b) in &boxes {
        if !b.iter().all(|v| v.is_finite()) {
            out.push(format!("label {} is at {b:?}", describe(l)));
            continue;
        }
        if l.size_px < MIN_TEXT_PX - 1e-3 {
            out.push(format!("label {} is smaller than {MIN_TEXT_PX} px", describe(l)));
        }
        if !inside(*b, image) {
            out.push(format!("label {} {} leaves the image", describe(l), fmt_box(*b)));
        } else if !inside(*b, panel_box(l.panel)) {
            out.push(format!(
                "label {} {} leaves its {} {}",
                describe(l),
                fmt_box(*b),
                panel_name(l.panel),
                fmt_box(panel_box(l.panel))
            ));
        }
    }
    for (i, (la, a)) in boxes.iter().enumerate() {
        for (lb, b) in &boxes[i + 1..] {
            if overlap(*a, *b) {
                out.push(format!(
                    "labels {} {} and {} {} overlap",
                    describe(la),
                    fmt_box(*a),
                    describe(lb),
                    fmt_box(*b)
                ));
            }
        }
    }
    for (i, s) in list.scenes.iter().enumerate() {
        let a = rect_box(&s.viewport);
        if !inside(a, image) {
            out.push(format!("3D viewport {} leaves the image", fmt_box(a)));
        }
        for t in &list.scenes[i + 1..] {
            let b = rect_box(&t.viewport);
            if overlap(a, b) {
                out.push(format!("3D viewports {} and {} overlap", fmt_box(a), fmt_box(b)));
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::TextStyle;
    use crate::draw::style::{BACKGROUND, INK};

    #[test]
    fn overlapping_clipped_and_escaping_labels_are_found() {
        let style = TextStyle::regular(16.0, INK);
        let mut list = DrawList::new(200, 100, BACKGROUND);
        list.overlay.text("apart", [10.0, 10.0], style);
        list.overlay.text("apart", [10.0, 26.0], style);
        assert!(defects(&list).is_empty(), "{:?}", defects(&list));
        list.overlay.text("over", [20.0, 30.0], style);
        let found = defects(&list);
        assert!(found.len() == 1 && found[0].contains("overlap"), "{found:?}");
        let mut list = DrawList::new(200, 100, BACKGROUND);
        let opened = list.overlay.open("plot", Rect::new(0.0, 0.0, 60.0, 50.0));
        list.overlay.text("a long caption", [2.0, 2.0], style);
        let inner = list.overlay.open("legend", Rect::new(40.0, 40.0, 80.0, 20.0));
        list.overlay.close(inner);
        list.overlay.close(opened);
        list.overlay.text("out", [190.0, 90.0], style);
        let found = defects(&list);
        assert_eq!(found.len(), 3, "{found:?}");
        assert!(found[0].contains("\"legend\"") && found[0].contains("leaves its parent panel \"plot\""));
        assert!(found[1].contains("leaves its panel \"plot\""), "{found:?}");
        assert!(found[2].contains("\"out\"") && found[2].contains("leaves the image"));
        assert_eq!(list.overlay.labels[1].panel, None);
    }
}
