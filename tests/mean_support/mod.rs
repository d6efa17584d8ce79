//! Helpers shared by the mean and metrics DrawList tests.

use so3anim::draw::text::measure;
use so3anim::draw::{Anchor, DrawList, Label};

/// The pixel box [x0, y0, x1, y1] of a label, from its anchor and measured size.
pub fn label_box(l: &Label) -> [f32; 4] {
    let [w, h] = measure(&l.text, l.size_px, l.weight);
    let (fx, fy) = match l.anchor {
        Anchor::TopLeft => (0.0, 0.0),
        Anchor::TopCenter => (0.5, 0.0),
        Anchor::TopRight => (1.0, 0.0),
        Anchor::CenterLeft => (0.0, 0.5),
        Anchor::Center => (0.5, 0.5),
        Anchor::CenterRight => (1.0, 0.5),
        Anchor::BottomLeft => (0.0, 1.0),
        Anchor::BottomCenter => (0.5, 1.0),
        Anchor::BottomRight => (1.0, 1.0),
    };
    let (x, y) = (l.pos[0] - fx * w, l.pos[1] - fy * h);
    [x, y, x + w, y + h]
}

/// Fails when any label's box leaves the image.
pub fn assert_labels_inside(list: &DrawList) {
    for l in &list.overlay.labels {
        let [x0, y0, x1, y1] = label_box(l);
        assert!(
            x0 >= -0.5 && y0 >= -0.5 && x1 <= list.width as f32 + 0.5 && y1 <= list.height as f32 + 0.5,
            "label {:?} at {:?} leaves the {}x{} image",
            l.text,
            [x0, y0, x1, y1],
            list.width,
            list.height
        );
    }
}
