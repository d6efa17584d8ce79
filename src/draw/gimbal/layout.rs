//! Where the gimbal frame's parts go: a pure function of the image size (and the header's
//! texts) returning rectangles, the same for every frame of an animation.
//!
//! Landscape (width / height at least [`LANDSCAPE_ASPECT`]): the gimbal panel on the left, and
//! right of it a grid: the angle and singular-value plots above, the three triples and the
//! topology dial below. Square and portrait: the gimbal panel across the top and the same grid
//! under it.

use crate::draw::Rect;
use crate::draw::header::{self, HeaderLayout};
use crate::draw::style::Sizes;
use crate::draw::text::{MIN_TEXT_PX, TextStyle};
use crate::{Error, Result};

/// The smallest side of the gimbal's 3D view, in pixels: less shows no ring worth reading.
pub const MIN_VIEW_PX: f32 = 60.0;

/// From this width / height on (16:9, not 4:3) the layout puts the gimbal beside the grid
/// instead of above it.
pub const LANDSCAPE_ASPECT: f32 = 1.5;

/// The texts the layout makes room for.
#[derive(Clone, Debug)]
pub struct LayoutTexts<'a> {
    pub title: &'a str,
    /// The header's status at its widest, and its style.
    pub widest_status: &'a str,
    pub status_style: TextStyle,
    /// The gimbal panel's info lines: how many, and the width of the widest at the house small
    /// size.
    pub info_lines: usize,
    pub widest_info: f32,
}

/// The gimbal panel's parts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GimbalPanel {
    /// The ring legend's strip at the top.
    pub title: Rect,
    /// The 3D view.
    pub viewport: Rect,
    /// The info lines: under the view, or beside it (right) in a panel much wider than tall.
    pub info: Rect,
    pub info_beside: bool,
}

/// The rectangles of one frame, in pixels.
#[derive(Clone, Debug)]
pub struct GimbalLayout {
    pub sizes: Sizes,
    pub header: HeaderLayout,
    /// The gimbal panel: title strip, 3D view, info strip.
    pub gimbal: Rect,
    pub gimbal_parts: GimbalPanel,
    /// The plot of alpha, beta, gamma against l.
    pub angles: Rect,
    /// The plot of E's singular values against l.
    pub singular_values: Rect,
    /// The three triples of one rotation.
    pub triples: Rect,
    /// The (0, 2 pi) dial.
    pub topology: Rect,
    /// Whether the gimbal panel is beside the grid (landscape) or above it.
    pub landscape: bool,
    /// The widest info line at the house small size, for [`GimbalLayout::check`].
    widest_info: f32,
}

/// The height of the 1280 x 720 design with the same area as `width` x `height`: the house
/// sizes follow the image's area, so that a portrait 720 x 1280 frame has the text of a
/// 1280 x 720 one rather than 1.8 times it (which would not fit its width).
pub use crate::draw::style::design_height;

/// The heights of a panel's title strip and of one line of its info text.
pub fn strip_heights(s: &Sizes) -> (f32, f32) {
    let title = (30.0 * s.text_scale).max(MIN_TEXT_PX * 1.7);
    let line = (s.small * 1.25).max(MIN_TEXT_PX * 1.25);
    (title, line)
}

impl GimbalLayout {
    /// The layout of a `width` x `height` image with `texts`.
    pub fn new(width: u32, height: u32, texts: &LayoutTexts) -> Self {
        let sizes = Sizes::for_height(design_height(width, height));
        let (w, h) = (width as f32, height as f32);
        let header = header::layout(w, texts.title, texts.widest_status, &texts.status_style, &sizes);
        let m = sizes.margin.max(4.0);
        let top = header.height;
        let (cw, ch) = (w - 2.0 * m, h - top - m);
        let landscape = w / h >= LANDSCAPE_ASPECT;
        let (gimbal, grid) = if landscape {
            let gw = (cw * 0.42).min(ch * 1.05).round();
            (
                Rect::new(m, top, gw, ch),
                Rect::new(m + gw + m, top, cw - gw - m, ch),
            )
        } else {
            let gh = (ch * 0.44).min(cw * 0.9).round();
            (
                Rect::new(m, top, cw, gh),
                Rect::new(m, top + gh + m, cw, ch - gh - m),
            )
        };
        // Plots above, half and half; below, the three triples take 58 % (three views side by
        // side) and the round dial the rest.
        let cell_h = (grid.h - m) / 2.0;
        let half = (grid.w - m) / 2.0;
        let triples_w = ((grid.w - m) * 0.58).round();
        let lower = grid.y + cell_h + m;
        GimbalLayout {
            gimbal_parts: gimbal_panel(gimbal, texts, &sizes),
            sizes,
            header,
            gimbal,
            angles: Rect::new(grid.x, grid.y, half, cell_h),
            singular_values: Rect::new(grid.x + half + m, grid.y, half, cell_h),
            triples: Rect::new(grid.x, lower, triples_w, cell_h),
            topology: Rect::new(grid.x + triples_w + m, lower, grid.w - triples_w - m, cell_h),
            landscape,
            widest_info: texts.widest_info,
        }
    }

    /// An error ([`crate::Error::Input`]) naming the first part too small to read: a gimbal
    /// view under [`MIN_VIEW_PX`] on a side, or a grid cell under three text lines high.
    pub fn check(&self) -> Result<()> {
        let v = self.gimbal_parts.viewport;
        if v.w < MIN_VIEW_PX || v.h < MIN_VIEW_PX {
            return Err(Error::input(format!(
                "the gimbal view {:.0}x{:.0} is under {MIN_VIEW_PX} px on a side",
                v.w, v.h
            )));
        }
        let s = &self.sizes;
        let floor = TextStyle::regular(MIN_TEXT_PX, crate::draw::style::INK);
        let info = self.gimbal_parts.info;
        if self.widest_info * MIN_TEXT_PX / s.small > info.w - 8.0 * s.scale {
            return Err(Error::input(format!(
                "the gimbal panel's info lines do not fit its {:.0} px even at the text floor",
                info.w
            )));
        }
        let (title_h, line_h) = strip_heights(s);
        let view_w = self.triples.w / 3.0;
        if floor.measure(TRIPLE_LABEL)[0] > view_w - 2.0
            || self.triples.h < title_h + 2.4 * line_h + MIN_VIEW_PX * 0.5
        {
            return Err(Error::input(format!(
                "the triples panel {:.0}x{:.0} is too small for three views and their labels",
                self.triples.w, self.triples.h
            )));
        }
        let label_h = dial_label_size(s)[1];
        let radius = dial(self.topology, s).radius;
        if radius < 3.0 * label_h {
            return Err(Error::input(format!(
                "the topology dial's radius {radius:.0} px is under three label heights"
            )));
        }
        Ok(())
    }

    /// Every panel rectangle, in drawing order.
    pub fn panels(&self) -> [Rect; 5] {
        [
            self.gimbal,
            self.angles,
            self.singular_values,
            self.triples,
            self.topology,
        ]
    }
}

/// The parts of the gimbal panel `rect`: the ring legend's strip on top; below it the 3D view
/// with the info lines under it, or, when the panel is so wide that a view beside the lines
/// would still be at least as wide as tall, beside it on the right.
pub fn gimbal_panel(rect: Rect, texts: &LayoutTexts, s: &Sizes) -> GimbalPanel {
    let (title_h, line_h) = strip_heights(s);
    let title = Rect::new(rect.x, rect.y, rect.w, title_h);
    let pad = 8.0 * s.scale;
    let lines_h = texts.info_lines as f32 * line_h + 6.0 * s.scale;
    let body_h = rect.h - title_h;
    let info_w = (texts.widest_info + 2.0 * pad).min(rect.w * 0.55);
    if rect.w - info_w >= body_h * 1.1 {
        let view_w = rect.w - info_w;
        GimbalPanel {
            title,
            viewport: Rect::new(rect.x, rect.y + title_h, view_w, body_h),
            info: Rect::new(rect.x + view_w, rect.y + title_h, info_w, body_h),
            info_beside: true,
        }
    } else {
        GimbalPanel {
            title,
            viewport: Rect::new(rect.x, rect.y + title_h, rect.w, body_h - lines_h),
            info: Rect::new(rect.x, rect.y + rect.h - lines_h, rect.w, lines_h),
            info_beside: false,
        }
    }
}

/// Where the (0, 2 pi) dial goes in the topology panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dial {
    pub center: [f32; 2],
    pub radius: f32,
}

/// The height of the topology panel's three caption lines.
pub fn dial_info_height(s: &Sizes) -> f32 {
    3.0 * strip_heights(s).1 + 4.0 * s.scale
}

/// The dial of the topology panel `rect`: centred between the title strip and the captions, as
/// large as leaves room for the tick labels outside its ticks (at 1.07 r) on all four sides.
pub fn dial(rect: Rect, s: &Sizes) -> Dial {
    let (title_h, _) = strip_heights(s);
    let area_h = rect.h - title_h - dial_info_height(s);
    let [label_w, label_h] = dial_label_size(s);
    let gap = 2.0 * s.scale;
    let radius = ((rect.w * 0.5 - label_w - gap) / 1.07)
        .min((area_h * 0.5 - label_h - gap) / 1.07)
        .max(0.0);
    Dial {
        center: [rect.x + rect.w * 0.5, rect.y + title_h + area_h * 0.5],
        radius,
    }
}

/// The size of the widest tick label of the dial.
fn dial_label_size(s: &Sizes) -> [f32; 2] {
    TextStyle::regular(s.small, crate::draw::style::MUTED_INK).measure("−90°")
}

/// The widest label under a triple's view.
pub const TRIPLE_LABEL: &str = "(45°, 90°, 45°)";
