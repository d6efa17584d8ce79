//! The header row of every layout: the title on the left (bold, ink) and a status on the right
//! (the frame's parameter, iteration or summary), vertically centred in one row. When both do not
//! fit side by side, the status moves to a second line under the title, and a title wider than
//! the image shrinks (to the text floor) and then ends in an ellipsis.

use super::style::{self, Sizes};
use super::text::{MIN_TEXT_PX, TextStyle, fit_text};
use super::{Anchor, DrawList, Weight};

/// Where the header put its text; `height` is where the layout's content starts.
#[derive(Clone, Debug, PartialEq)]
pub struct HeaderLayout {
    /// The header's height in pixels (one row, or two when the status wrapped).
    pub height: f32,
    /// The height of the title row.
    pub row: f32,
    /// Whether the status went to a second line under the title.
    pub wrapped: bool,
    /// The title as drawn (shrunk or cut to fit) and its size.
    pub title: String,
    pub title_px: f32,
}

/// The header of a `width`-pixel-wide image with house sizes `s`: a row of height
/// max(40 s.scale, title + 6) px; the status sits right of the title when title, status and three
/// margins fit in the width, else on a second line (status size + 2 px) under it.
pub fn layout(width: f32, title: &str, status: &str, status_style: &TextStyle, s: &Sizes) -> HeaderLayout {
    let title_style = title_style(s);
    let row = (40.0 * s.scale).max(title_style.size_px + 6.0);
    let (title, title_px) = fit_text(
        title,
        title_style.size_px,
        Weight::Bold,
        width - 2.0 * s.margin,
        MIN_TEXT_PX,
    );
    let title_w = title_style.sized(title_px).measure(&title)[0];
    let status_w = status_style.measure(status)[0];
    let wrapped = !status.is_empty() && title_w + status_w + 3.0 * s.margin > width;
    let height = if wrapped {
        row + status_style.size_px + 2.0
    } else {
        row
    };
    HeaderLayout {
        height,
        row,
        wrapped,
        title,
        title_px,
    }
}

/// The title's style: bold ink at the house title size.
pub fn title_style(s: &Sizes) -> TextStyle {
    TextStyle::bold(s.title, style::INK)
}

/// Draws the header ([`layout`]) into `list` and returns its layout; `status_style` gives the
/// status's size, weight and colour (its anchor is the header's).
pub fn draw(
    list: &mut DrawList,
    title: &str,
    status: &str,
    status_style: TextStyle,
    s: &Sizes,
) -> HeaderLayout {
    let layout = layout(list.width as f32, title, status, &status_style, s);
    paint(list, &layout, status, status_style, s);
    layout
}

/// Draws a header laid out before ([`layout`]) with `status`: animations lay their header out
/// once, with their widest status, so that every frame has the same layout.
pub fn paint(list: &mut DrawList, layout: &HeaderLayout, status: &str, status_style: TextStyle, s: &Sizes) {
    let width = list.width as f32;
    let title_style = title_style(s).sized(layout.title_px);
    let opened = list
        .overlay
        .open("header", super::Rect::new(0.0, 0.0, width, layout.height));
    list.overlay.text(
        layout.title.clone(),
        [s.margin, layout.row * 0.5],
        title_style.anchored(Anchor::CenterLeft),
    );
    if !status.is_empty() {
        let (pos, anchor) = if layout.wrapped {
            ([s.margin, layout.row - 2.0], Anchor::TopLeft)
        } else {
            ([width - s.margin, layout.row * 0.5], Anchor::CenterRight)
        };
        // A wrapped status has the whole width; one wider still shrinks, then ends in an ellipsis.
        let (status, px) = fit_text(
            status,
            status_style.size_px,
            status_style.weight,
            width - 2.0 * s.margin,
            MIN_TEXT_PX,
        );
        list.overlay
            .text(status, pos, status_style.sized(px).anchored(anchor));
    }
    list.overlay.close(opened);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_status_wraps_under_a_title_it_does_not_fit_beside() {
        let s = Sizes::for_height(720);
        let status = TextStyle::regular(s.heading, style::INK);
        let wide = layout(
            1280.0,
            "Interpolating between two rotations",
            "λ = 0.500",
            &status,
            &s,
        );
        assert!(!wide.wrapped);
        assert_eq!(wide.height, 40.0);
        let narrow = layout(
            420.0,
            "Interpolating between two rotations",
            "λ = 0.500",
            &status,
            &s,
        );
        assert!(narrow.wrapped && narrow.height > wide.height);
        assert_eq!(narrow.title, "Interpolating between two rotations");
        // A title wider than the image shrinks to the floor, then ends in an ellipsis.
        let tiny = layout(120.0, "Interpolating between two rotations", "", &status, &s);
        assert!(
            tiny.title.ends_with('…') && tiny.title_px >= MIN_TEXT_PX,
            "{tiny:?}"
        );
        assert!(TextStyle::bold(tiny.title_px, style::INK).measure(&tiny.title)[0] <= 120.0 - 2.0 * s.margin);
    }

    #[test]
    fn the_header_draws_title_left_and_status_right() {
        let s = Sizes::for_height(720);
        let mut list = DrawList::new(1280, 720, style::BACKGROUND);
        let status = TextStyle::regular(s.body, style::MUTED_INK);
        let h = draw(&mut list, "Title", "status", status, &s);
        let [title, right] = &list.overlay.labels[..] else {
            panic!("two labels expected: {:?}", list.overlay.labels)
        };
        assert_eq!(
            (title.anchor, title.weight, title.pos),
            (Anchor::CenterLeft, Weight::Bold, [s.margin, h.row / 2.0])
        );
        assert_eq!(
            (right.anchor, right.size_px, right.color),
            (Anchor::CenterRight, s.body, style::MUTED_INK)
        );
        assert_eq!(right.pos, [1280.0 - s.margin, h.row / 2.0]);
    }
}
