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
    /// The scale of text: `scale` times the font scale ([`super::text::font_scale`]); strips
    /// and line heights that hold text grow with it.
    pub text_scale: f32,
    pub title: f32,
    pub heading: f32,
    pub body: f32,
    pub small: f32,
    pub margin: f32,
}

impl Sizes {
    /// Text sizes (line heights) never fall below [`MIN_TEXT_PX`], so small frames stay legible;
    /// everything else scales with the height. Text is also multiplied by the font scale
    /// ([`super::text::font_scale`], `--font-scale`).
    pub fn for_height(h: u32) -> Self {
        let scale = (h as f32 / 720.0).max(0.25);
        let text_scale = scale * super::text::font_scale();
        let text = |px: f32| (px * text_scale).max(MIN_TEXT_PX);
        Sizes {
            scale,
            text_scale,
            title: text(24.0),
            heading: text(19.0),
            body: text(16.0),
            small: text(13.5),
            margin: 12.0 * scale,
        }
    }
}

/// The height whose [`Sizes::for_height`] suits a `width` x `height` image: the height of the
/// 16:9 image of the same area, sqrt(width height / (1280 x 720)) x 720, so that text is sized
/// from the whole output (a portrait 720x1280 gets the sizes of 1280x720, not of a 1280-high
/// image; 16:9 images get their own height).
pub fn design_height(width: u32, height: u32) -> u32 {
    let area = width as f64 * height as f64;
    ((area / (1280.0 * 720.0)).sqrt() * 720.0).round() as u32
}

impl Sizes {
    /// [`Sizes::for_height`] of the [`design_height`] of a `width` x `height` image.
    pub fn for_image(width: u32, height: u32) -> Self {
        Sizes::for_height(design_height(width, height))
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
