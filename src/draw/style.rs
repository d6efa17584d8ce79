//! The house style shared by every layout: background, ink, guides, sizes scaled to
//! the image height (designed at 1280x720). Method colours are in [`super::identity`].

use super::text::MIN_TEXT_PX;
use super::{Color, DrawList, Rect};

/// Image background: a warm off-white that prints well and reads on projectors.
pub const BACKGROUND: Color = [0.972, 0.968, 0.955, 1.0];
/// Background of 3D panels.
pub const PANEL_BACKGROUND: Color = [1.0, 1.0, 1.0, 1.0];
/// Main text colour.
pub const INK: Color = [0.13, 0.14, 0.16, 1.0];
/// Secondary text colour (values, captions).
pub const MUTED_INK: Color = [0.38, 0.40, 0.44, 1.0];
/// Wire sphere and grid lines.
pub const GUIDE: Color = [0.78, 0.80, 0.84, 1.0];
/// The oriented body.
pub const BODY: Color = [0.93, 0.74, 0.30, 1.0];

/// Pixel sizes for an image of height `h`, scaled from the 720-pixel design.
#[derive(Clone, Copy, Debug)]
pub struct Sizes {
    pub scale: f32,
    pub title: f32,
    pub heading: f32,
    pub body: f32,
    pub small: f32,
    pub margin: f32,
}

impl Sizes {
    /// Text sizes (line heights) never fall below [`MIN_TEXT_PX`], so small frames stay legible;
    /// everything else scales with the height.
    pub fn for_height(h: u32) -> Self {
        let scale = (h as f32 / 720.0).max(0.25);
        let text = |px: f32| (px * scale).max(MIN_TEXT_PX);
        Sizes {
            scale,
            title: text(24.0),
            heading: text(19.0),
            body: text(16.0),
            small: text(13.5),
            margin: 12.0 * scale,
        }
    }
}

/// `c` with its alpha multiplied by `a`.
pub fn with_alpha(c: Color, a: f32) -> Color {
    [c[0], c[1], c[2], c[3] * a]
}

/// `c` mixed towards white by `t` in [0, 1].
pub fn lighten(c: Color, t: f32) -> Color {
    [
        c[0] + (1.0 - c[0]) * t,
        c[1] + (1.0 - c[1]) * t,
        c[2] + (1.0 - c[2]) * t,
        c[3],
    ]
}

/// The strips of a 3D panel `rect` that carry its text: fills the title strip (the top
/// `title_h` pixels) and the info strip (the bottom `info_h` pixels) with [`PANEL_BACKGROUND`] on
/// the overlay (drawn over the 3D scenes), and returns the viewport between them,
/// `(x, y + title_h, w, h - title_h - info_h)`, for the panel's 3D scene.
pub fn panel_strips(list: &mut DrawList, rect: Rect, title_h: f32, info_h: f32) -> Rect {
    list.overlay
        .rects
        .push((Rect::new(rect.x, rect.y, rect.w, title_h), PANEL_BACKGROUND));
    list.overlay.rects.push((
        Rect::new(rect.x, rect.y + rect.h - info_h, rect.w, info_h),
        PANEL_BACKGROUND,
    ));
    Rect::new(rect.x, rect.y + title_h, rect.w, rect.h - title_h - info_h)
}
