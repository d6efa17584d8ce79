//! Text: the shipped font (DejaVu Sans from the `dejavu` crate, never a system font), its
//! metrics, and the layout of a label into positioned glyphs. Rasterisation is the renderer's.

use super::{Anchor, Color, Label, Weight};
use ab_glyph::{Font as _, FontRef, GlyphId, ScaleFont as _};
use std::sync::OnceLock;

/// The font of a weight, parsed once.
pub fn font(weight: Weight) -> &'static FontRef<'static> {
    static REGULAR: OnceLock<FontRef<'static>> = OnceLock::new();
    static BOLD: OnceLock<FontRef<'static>> = OnceLock::new();
    let (cell, bytes) = match weight {
        Weight::Regular => (&REGULAR, dejavu::sans::regular()),
        Weight::Bold => (&BOLD, dejavu::sans::bold()),
    };
    cell.get_or_init(|| {
        FontRef::try_from_slice(bytes).expect("the DejaVu font shipped by the dejavu crate parses")
    })
}

/// The smallest line height of any label of any layout, in pixels (about 8 px em for DejaVu
/// Sans): sizes scaled to small images stop here ([`super::style::Sizes`],
/// [`super::plot::PlotSizes`]), and text that does not fit at it is cut with an ellipsis
/// ([`fit_text`]) rather than shrunk further.
pub const MIN_TEXT_PX: f32 = 9.5;

/// How a line of text looks and which point of its box its position names: size (line height
/// in pixels, see [`Label`]), weight, colour and anchor. Every label of every layout is given one
/// ([`super::Overlay::text`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TextStyle {
    pub size_px: f32,
    pub weight: Weight,
    pub color: Color,
    pub anchor: Anchor,
}

impl TextStyle {
    /// Regular text of `size_px` in `color`, anchored at its top-left corner.
    pub const fn regular(size_px: f32, color: Color) -> Self {
        TextStyle {
            size_px,
            weight: Weight::Regular,
            color,
            anchor: Anchor::TopLeft,
        }
    }

    /// Bold text of `size_px` in `color`, anchored at its top-left corner.
    pub const fn bold(size_px: f32, color: Color) -> Self {
        TextStyle {
            weight: Weight::Bold,
            ..Self::regular(size_px, color)
        }
    }

    /// The same style anchored at `anchor`.
    pub const fn anchored(self, anchor: Anchor) -> Self {
        TextStyle { anchor, ..self }
    }

    /// The same style at `size_px`.
    pub const fn sized(self, size_px: f32) -> Self {
        TextStyle { size_px, ..self }
    }

    /// The same style in `color`.
    pub const fn colored(self, color: Color) -> Self {
        TextStyle { color, ..self }
    }

    /// The same style in `weight`.
    pub const fn weighted(self, weight: Weight) -> Self {
        TextStyle { weight, ..self }
    }

    /// Width and height of `text` in this style ([`measure`]).
    pub fn measure(&self, text: &str) -> [f32; 2] {
        measure(text, self.size_px, self.weight)
    }

    /// The same style shrunk, if needed, so that `text` is at most `max_width` wide
    /// ([`fit_size`]).
    pub fn fitted(self, text: &str, max_width: f32) -> Self {
        self.sized(fit_size(text, self.size_px, self.weight, max_width))
    }

    /// A label of `text` at `pos` in this style.
    pub fn label(&self, text: impl Into<String>, pos: [f32; 2]) -> Label {
        Label {
            text: text.into(),
            pos,
            anchor: self.anchor,
            size_px: self.size_px,
            weight: self.weight,
            color: self.color,
            panel: None,
        }
    }
}

/// A glyph placed on the pixel grid: `origin` is its pen position on the baseline.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlacedGlyph {
    pub id: GlyphId,
    pub origin: [f32; 2],
}

/// Width and height in pixels of `text` at `size_px`: the sum of advances (with kerning) and the
/// line height ascent - descent.
pub fn measure(text: &str, size_px: f32, weight: Weight) -> [f32; 2] {
    let f = font(weight).as_scaled(size_px);
    let mut w = 0.0;
    let mut prev: Option<GlyphId> = None;
    for ch in text.chars() {
        let id = f.glyph_id(ch);
        if let Some(p) = prev {
            w += f.kern(p, id);
        }
        w += f.h_advance(id);
        prev = Some(id);
    }
    [w, f.ascent() - f.descent()]
}

/// The largest size up to `size_px` at which `text` is at most `max_width` pixels wide: text
/// width is proportional to the size, so this is `size_px * min(1, max_width / width)`.
pub fn fit_size(text: &str, size_px: f32, weight: Weight, max_width: f32) -> f32 {
    let width = measure(text, size_px, weight)[0];
    if width > max_width && width > 0.0 {
        size_px * (max_width / width).max(0.0)
    } else {
        size_px
    }
}

/// `text` at `size`, shrunk (not below `floor`, or `size` if that is smaller; layouts pass
/// [`MIN_TEXT_PX`]) to fit `max_width`, then cut with an ellipsis if it still does not fit.
/// Returns the text and its size.
pub fn fit_text(text: &str, size: f32, weight: Weight, max_width: f32, floor: f32) -> (String, f32) {
    let width = measure(text, size, weight)[0];
    if width <= max_width || text.is_empty() {
        return (text.to_owned(), size);
    }
    let shrunk = (size * max_width / width).max(floor.min(size));
    if measure(text, shrunk, weight)[0] <= max_width {
        return (text.to_owned(), shrunk);
    }
    let chars: Vec<char> = text.chars().collect();
    for keep in (0..chars.len()).rev() {
        let cut: String = chars[..keep].iter().collect::<String>().trim_end().to_owned() + "…";
        if measure(&cut, shrunk, weight)[0] <= max_width {
            return (cut, shrunk);
        }
    }
    ("…".to_owned(), shrunk)
}

/// The first of `variants` (longest, most explicit first) that fits `max_width` at `size` or
/// shrunk down to `floor` ([`fit_text`] without an ellipsis); the last one cut by [`fit_text`]
/// when none does. A caption with a number keeps the whole number in a shorter wording instead
/// of losing its digits to an ellipsis.
pub fn fit_variant<S: AsRef<str>>(
    variants: &[S],
    size: f32,
    weight: Weight,
    max_width: f32,
    floor: f32,
) -> (String, f32) {
    for variant in variants {
        let (text, fitted) = fit_text(variant.as_ref(), size, weight, max_width, floor);
        if text == variant.as_ref() {
            return (text, fitted);
        }
    }
    let last = variants.last().map_or("", |v| v.as_ref());
    fit_text(last, size, weight, max_width, floor)
}

/// Where an anchor sits on a text box, as fractions `[fx, fy]` of its width and height from the
/// top-left corner: 0 left/top, 0.5 centre, 1 right/bottom.
pub fn anchor_fraction(anchor: Anchor) -> [f32; 2] {
    match anchor {
        Anchor::TopLeft => [0.0, 0.0],
        Anchor::TopCenter => [0.5, 0.0],
        Anchor::TopRight => [1.0, 0.0],
        Anchor::CenterLeft => [0.0, 0.5],
        Anchor::Center => [0.5, 0.5],
        Anchor::CenterRight => [1.0, 0.5],
        Anchor::BottomLeft => [0.0, 1.0],
        Anchor::BottomCenter => [0.5, 1.0],
        Anchor::BottomRight => [1.0, 1.0],
    }
}

/// The pixel box `[x0, y0, x1, y1]` a label covers: its [`measure`]d size `[w, h]` placed so that
/// its anchor is at `pos`, `x0 = pos.x - fx w`, `y0 = pos.y - fy h` ([`anchor_fraction`]).
pub fn label_box(label: &Label) -> [f32; 4] {
    let [w, h] = measure(&label.text, label.size_px, label.weight);
    let [fx, fy] = anchor_fraction(label.anchor);
    let (x, y) = (label.pos[0] - fx * w, label.pos[1] - fy * h);
    [x, y, x + w, y + h]
}

/// The glyphs of a label at their pen positions in image pixels, honouring its anchor; an
/// iterator, so that the renderer places every label of every frame without a buffer.
pub fn layout(label: &Label) -> impl Iterator<Item = PlacedGlyph> + '_ {
    let f = font(label.weight).as_scaled(label.size_px);
    let [x0, y0, ..] = label_box(label);
    let baseline = y0 + f.ascent();
    label
        .text
        .chars()
        .scan((x0, None::<GlyphId>), move |(x, prev), ch| {
            let id = f.glyph_id(ch);
            if let Some(p) = *prev {
                *x += f.kern(p, id);
            }
            let glyph = PlacedGlyph {
                id,
                origin: [*x, baseline],
            };
            *x += f.h_advance(id);
            *prev = Some(id);
            Some(glyph)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitted_text_fits() {
        let size = fit_size("Linear matrix + projection", 19.0, Weight::Bold, 100.0);
        assert!(size < 19.0);
        assert!((measure("Linear matrix + projection", size, Weight::Bold)[0] - 100.0).abs() < 0.5);
        assert_eq!(fit_size("ok", 19.0, Weight::Bold, 100.0), 19.0);
    }

    #[test]
    fn longer_text_is_wider_and_greek_has_glyphs() {
        let a = measure("slerp", 16.0, Weight::Regular);
        let b = measure("slerp slerp", 16.0, Weight::Regular);
        assert!(b[0] > 1.9 * a[0]);
        assert!(
            (a[1] - 16.0).abs() < 1e-3,
            "line height is the pixel size: {}",
            a[1]
        );
        for ch in "λθωπ°·√‖".chars() {
            assert_ne!(font(Weight::Regular).glyph_id(ch).0, 0, "no glyph for {ch}");
        }
    }
}
