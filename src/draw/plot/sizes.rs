//! The pixel sizes of a plot: the design sizes for a 1280x720 image, scaled, with legibility
//! floors.

use crate::draw::text::MIN_TEXT_PX;

/// Title size in pixels (bold) at scale 1.
pub const TITLE_PX: f32 = 16.0;
/// Axis label size in pixels at scale 1.
pub const AXIS_LABEL_PX: f32 = 13.0;
/// Tick label and legend size in pixels at scale 1.
pub const TICK_PX: f32 = 12.0;
/// Curve width in pixels at scale 1.
pub const CURVE_WIDTH: f32 = 2.0;
/// Length of a dash and of the gap after it, in pixels at scale 1, for dashed series.
pub const DASH: (f32, f32) = (8.0, 5.0);

const PAD: f32 = 8.0;
const TICK_LEN: f32 = 4.0;
const LEGEND_SWATCH: f32 = 22.0;

/// The pixel sizes of a plot drawn at a given scale: the design sizes (the constants above, for a
/// 1280x720 image) times the scale, with floors that keep small images legible. Text is never
/// smaller than [`MIN_TEXT_PX`], lines never thinner than [`MIN_LINE_PX`] (curves
/// [`MIN_CURVE_PX`]); every gap, pad and
/// tick length follows the text, `unit` = `tick / TICK_PX` pixels per design pixel, so the layout
/// keeps its proportions when text hits its floor. Tick density follows the text too: about one
/// y tick per 3.75 tick-text heights of plot area (45 px at scale 1) and one x tick per 7.5 (90 px).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotSizes {
    /// Pixels per design pixel for gaps and pads: `tick / TICK_PX` (>= the scale).
    pub unit: f32,
    pub title: f32,
    pub axis_label: f32,
    pub tick: f32,
    pub curve_width: f32,
    /// Width of the frame, grid, tick and border lines.
    pub thin_line: f32,
    pub cursor_width: f32,
    /// Diameter of a cursor dot and of the white ring under it.
    pub cursor_dot: f32,
    pub cursor_ring: f32,
    pub marker_dot: f32,
    pub dash: (f32, f32),
    pub pad: f32,
    pub tick_len: f32,
    pub legend_swatch: f32,
    /// Target spacing of labelled ticks along y and along x, in pixels.
    pub y_tick_spacing: f32,
    pub x_tick_spacing: f32,
}

/// The thinnest line a plot draws, in pixels, at any scale.
pub const MIN_LINE_PX: f32 = 1.0;
/// The thinnest curve a plot draws, in pixels, at any scale (thinner curves lose their colour).
pub const MIN_CURVE_PX: f32 = 1.5;

impl PlotSizes {
    /// The sizes at `scale` (1 = the 1280x720 design; `Sizes::for_height(h).scale` for an image
    /// `h` pixels high). At scale 1 every size equals its design constant. Text is also
    /// multiplied by the font scale ([`crate::draw::text::font_scale`]), and the gaps with it.
    pub fn for_scale(scale: f32) -> PlotSizes {
        let text_scale = scale * crate::draw::text::font_scale();
        let text = |design: f32| (design * text_scale).max(MIN_TEXT_PX);
        let line = |design: f32| (design * scale).max(MIN_LINE_PX);
        let tick = text(TICK_PX);
        let unit = tick / TICK_PX;
        let curve_width = (CURVE_WIDTH * scale).max(MIN_CURVE_PX);
        let cursor_dot = (6.5 * scale).max(3.0 * curve_width);
        PlotSizes {
            unit,
            title: text(TITLE_PX),
            axis_label: text(AXIS_LABEL_PX),
            tick,
            curve_width,
            thin_line: line(1.0),
            cursor_width: line(1.5),
            cursor_dot,
            cursor_ring: cursor_dot + (2.5 * scale).max(1.5),
            marker_dot: (7.0 * scale).max(3.0 * curve_width),
            dash: (DASH.0 * unit, DASH.1 * unit),
            pad: PAD * unit,
            tick_len: TICK_LEN * unit,
            legend_swatch: LEGEND_SWATCH * unit,
            y_tick_spacing: 3.75 * tick,
            x_tick_spacing: 7.5 * tick,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_scale_from_the_design_with_legibility_floors() {
        let one = PlotSizes::for_scale(1.0);
        assert_eq!(
            (
                one.title,
                one.axis_label,
                one.tick,
                one.curve_width,
                one.pad,
                one.dash
            ),
            (TITLE_PX, AXIS_LABEL_PX, TICK_PX, CURVE_WIDTH, PAD, DASH)
        );
        assert_eq!((one.cursor_dot, one.cursor_ring), (6.5, 9.0));
        let big = PlotSizes::for_scale(1.5);
        assert_eq!((big.title, big.tick, big.curve_width), (24.0, 18.0, 3.0));
        assert_eq!(big.y_tick_spacing, 1.5 * one.y_tick_spacing);
        // A 320x180 image (scale 0.25): text stops at the floor, lines at theirs, and the gaps
        // follow the text (unit = 8 / 12).
        let tiny = PlotSizes::for_scale(0.25);
        assert_eq!((tiny.title, tiny.tick), (MIN_TEXT_PX, MIN_TEXT_PX));
        assert_eq!((tiny.curve_width, tiny.thin_line), (MIN_CURVE_PX, MIN_LINE_PX));
        assert!((tiny.unit - MIN_TEXT_PX / TICK_PX).abs() < 1e-6);
        assert!(tiny.cursor_ring > tiny.cursor_dot && tiny.cursor_dot > tiny.curve_width);
    }
}
