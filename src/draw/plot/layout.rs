//! Layout: a pure function of a [`Plot`] that returns where everything goes ([`PlotLayout`]):
//! the title and axis labels, the plot area left after them, the axes and their ticks, the
//! legend's box and the curves clipped (and dashed) to the area, all in pixels. Painting
//! ([`super::paint`]) only emits what the layout decided.

use super::clip::{curve_runs, dash_runs, segment_hits};
use super::sizes::PlotSizes;
use super::ticks::{Axis, check_range, linear_axis, log_axis, mapped_extent};
use super::{Corner, LegendPlacement, Plot, Series};
use crate::draw::text::{MIN_TEXT_PX, fit_text, fit_variant, measure};
use crate::draw::{Rect, Weight};
use crate::{Error, Result};

/// A tick: its data value, its pixel coordinate along the axis, and its label, whose anchor
/// point is `label_pos` (top centre for x ticks, centre right for y ticks).
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub px: f32,
    pub label: String,
    pub label_pos: [f32; 2],
}

/// A line of text the layout placed: its text, its anchor point and its size in pixels.
#[derive(Clone, Debug, PartialEq)]
pub struct PlacedText {
    pub text: String,
    pub pos: [f32; 2],
    pub size_px: f32,
}

/// Where [`Plot::draw`] puts things: what [`Plot::layout`] returns, for the painter, callers and
/// tests.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotLayout {
    /// The plot area (inside the frame) that data maps onto.
    pub area: Rect,
    /// The data ranges actually drawn (for a log axis, in data units, not exponents).
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_ticks: Vec<Tick>,
    pub y_ticks: Vec<Tick>,
    /// The legend box, if drawn, and whether it lies outside the plot area.
    pub legend: Option<(Rect, bool)>,
    /// One entry per series, in order.
    pub legend_entries: usize,
    /// How many polylines of curves (after clipping and dashing) are drawn.
    pub curve_polylines: usize,
    /// The sizes everything is drawn with.
    pub sizes: PlotSizes,
    /// The title (top centre, bold), shrunk or cut to fit; `None` for an empty title.
    pub title: Option<PlacedText>,
    /// The y label's top-left corner (above the y axis), the x label's bottom centre.
    pub y_label: Option<PlacedText>,
    pub x_label: Option<PlacedText>,
    /// Pixel y of every minor (unlabelled) y tick.
    pub y_minor_px: Vec<f32>,
    /// Per series, in order: its curve as pixel polylines, clipped so that even the round caps
    /// stay inside the area, and dashed where the series is.
    pub curves: Vec<Vec<Vec<[f32; 2]>>>,
    pub(super) x_axis: Axis,
    pub(super) y_axis: Axis,
}

impl PlotLayout {
    /// The pixel position of the data point (x, y); `None` when it cannot be drawn (not finite,
    /// not positive on a log axis). It may lie outside the area.
    pub fn to_px(&self, x: f64, y: f64) -> Option<[f32; 2]> {
        let area = &self.area;
        let (fx, fy) = (self.x_axis.fraction(x)?, self.y_axis.fraction(y)?);
        let p = [area.x + fx as f32 * area.w, area.y + area.h - fy as f32 * area.h];
        (p[0].is_finite() && p[1].is_finite()).then_some(p)
    }

    /// Whether pixel `p` lies in the plot area (edges included).
    pub fn inside(&self, p: [f32; 2]) -> bool {
        let a = &self.area;
        p[0] >= a.x && p[0] <= a.x + a.w && p[1] >= a.y && p[1] <= a.y + a.h
    }

    /// The pixel x of the data x `x` when it lies within the x range.
    pub fn x_px_within(&self, x: f64) -> Option<f32> {
        let fx = self.x_axis.fraction(x)?;
        (0.0..=1.0)
            .contains(&fx)
            .then_some(self.area.x + fx as f32 * self.area.w)
    }
}

/// The size of the legend box: swatch + widest name, one row per series.
pub(super) fn legend_size(series: &[Series], sz: &PlotSizes) -> [f32; 2] {
    let widest = series
        .iter()
        .map(|s| measure(&s.name, sz.tick, Weight::Regular)[0])
        .fold(0.0, f32::max);
    let row = legend_row(sz);
    [
        sz.legend_swatch + (6.0 + 12.0) * sz.unit + widest,
        row * series.len() as f32 + 8.0 * sz.unit,
    ]
}

/// The height of one legend row.
pub(super) fn legend_row(sz: &PlotSizes) -> f32 {
    measure("Ag", sz.tick, Weight::Regular)[1] + 3.0 * sz.unit
}

/// The smallest width and height of a plot's area, in pixels: less cannot show a curve.
pub(super) const MIN_AREA_SIDE: f32 = 20.0;

/// What a plot puts above and below its area at its width: the title (cut to fit) and the y
/// label above, the tick labels and the x label below.
pub(super) struct VerticalBands {
    pub title: String,
    pub title_px: f32,
    pub title_h: f32,
    pub y_label_h: f32,
    /// Whether the y label shares the title's row.
    pub shares_row: bool,
    /// The height of the title row(s).
    pub top_band: f32,
    /// From the panel's top to the area's top.
    pub above: f32,
    /// From the area's bottom to the panel's bottom.
    pub below: f32,
}

/// The [`VerticalBands`] of `plot` at its rect's width.
pub(super) fn vertical_bands(plot: &Plot, sz: &PlotSizes) -> VerticalBands {
    let r = plot.rect;
    let u = sz.unit;
    let text_h = |size: f32| measure("Ag", size, Weight::Regular)[1];
    let titles: Vec<&str> = std::iter::once(plot.title.as_str())
        .chain(plot.short_titles.iter().map(String::as_str))
        .collect();
    let (title, title_px) = fit_variant(&titles, sz.title, Weight::Bold, r.w - 2.0 * sz.pad, MIN_TEXT_PX);
    let title_h = if title.is_empty() {
        0.0
    } else {
        measure(&title, title_px, Weight::Bold)[1]
    };
    let title_w = measure(&title, title_px, Weight::Bold)[0];
    let y_label_w = measure(&plot.y_label, sz.axis_label, Weight::Regular)[0];
    let y_label_h = if plot.y_label.is_empty() {
        0.0
    } else {
        text_h(sz.axis_label)
    };
    let x_label_h = if plot.x_label.is_empty() {
        0.0
    } else {
        text_h(sz.axis_label) + 2.0 * u
    };
    let tick_h = text_h(sz.tick);
    // The y label sits above the y axis; it shares the title's row when both fit.
    let shares_row = sz.pad + y_label_w + 12.0 * u < r.w / 2.0 - title_w / 2.0;
    let top_band = if shares_row {
        title_h.max(y_label_h)
    } else {
        title_h + if y_label_h > 0.0 { y_label_h + 4.0 * u } else { 0.0 }
    };
    VerticalBands {
        title,
        title_px,
        title_h,
        y_label_h,
        shares_row,
        top_band,
        above: sz.pad + top_band + 6.0 * u,
        below: sz.pad + x_label_h + tick_h + sz.tick_len + 2.0 * u,
    }
}

/// The legend box of `size` in `corner` of `area`, inset by 6 design pixels.
fn corner_box(area: &Rect, corner: Corner, size: [f32; 2], sz: &PlotSizes) -> Rect {
    let inset = 6.0 * sz.unit;
    let (w, h) = (size[0], size[1]);
    let x = match corner {
        Corner::TopLeft | Corner::BottomLeft => area.x + inset,
        Corner::TopRight | Corner::BottomRight => area.x + area.w - inset - w,
    };
    let y = match corner {
        Corner::TopLeft | Corner::TopRight => area.y + inset,
        Corner::BottomLeft | Corner::BottomRight => area.y + area.h - inset - h,
    };
    Rect::new(x, y, w, h)
}

/// The legend's box inside the plot area, if it goes there: the given corner for
/// [`LegendPlacement::Inside`]; for [`LegendPlacement::Auto`], when it fits, the first corner
/// (top-right, top-left, bottom-right, bottom-left) whose box, grown by 3 design pixels, no curve
/// crosses. `None` otherwise (outside or hidden).
fn legend_inside(
    plot: &Plot,
    sz: &PlotSizes,
    area: &Rect,
    (x_axis, y_axis): (&Axis, &Axis),
    size: [f32; 2],
) -> Option<Rect> {
    let inset = 6.0 * sz.unit;
    let fits_inside = size[0] + 2.0 * inset <= area.w && size[1] + 2.0 * inset <= area.h;
    match plot.legend {
        LegendPlacement::Inside(corner) => Some(corner_box(area, corner, size, sz)),
        LegendPlacement::Auto if fits_inside => {
            let runs = curve_runs(&plot.series, x_axis, y_axis, area);
            let corners = [
                Corner::TopRight,
                Corner::TopLeft,
                Corner::BottomRight,
                Corner::BottomLeft,
            ];
            let margin = 3.0 * sz.unit;
            corners.iter().map(|&c| corner_box(area, c, size, sz)).find(|b| {
                let grown = Rect::new(b.x - margin, b.y - margin, b.w + 2.0 * margin, b.h + 2.0 * margin);
                !runs
                    .iter()
                    .flatten()
                    .any(|run| run.windows(2).any(|w| segment_hits(w[0], w[1], &grown)))
            })
        }
        _ => None,
    }
}

/// The layout of `plot`: see [`Plot::layout`].
pub(super) fn layout(plot: &Plot) -> Result<PlotLayout> {
    if !(plot.scale.is_finite() && plot.scale > 0.0) {
        return Err(Error::input(format!(
            "plot scale {} must be a positive number (1 = sizes designed for 1280x720)",
            plot.scale
        )));
    }
    if let Some(r) = plot.x_range {
        check_range(r, false, "x")?;
    }
    if let Some(r) = plot.y_range {
        check_range(r, plot.log_y, "y")?;
    }
    let r = plot.rect;
    if !(r.x.is_finite() && r.y.is_finite() && r.w.is_finite() && r.h.is_finite()) {
        return Err(Error::input(format!("plot rectangle {r:?} must be finite")));
    }
    let sz = plot.sizes();
    let u = sz.unit;
    let bands = vertical_bands(plot, &sz);
    let (title, title_px) = (bands.title.clone(), bands.title_px);
    let (title_h, y_label_h, shares_row, top_band) =
        (bands.title_h, bands.y_label_h, bands.shares_row, bands.top_band);
    let top = r.y + bands.above;
    let bottom = r.y + r.h - bands.below;
    let area_h = bottom - top;
    if area_h < MIN_AREA_SIDE {
        return Err(Error::input(format!(
            "plot panel {}x{} is too small: its plot area would be {area_h:.0} px high; give it at \
             least {:.0} px of height",
            r.w,
            r.h,
            bands.above + bands.below + MIN_AREA_SIDE
        )));
    }

    let y_data = mapped_extent(
        plot.series.iter().flat_map(|s| s.points.iter().map(|p| p[1])),
        plot.log_y,
    );
    let x_data = mapped_extent(
        plot.series.iter().flat_map(|s| s.points.iter().map(|p| p[0])),
        false,
    );
    let y_target = ((area_h / sz.y_tick_spacing).round() as usize).clamp(2, 8);
    let y_axis = if plot.log_y {
        log_axis(plot.y_range, y_data, y_target)
    } else {
        linear_axis(plot.y_range, y_data, y_target, true)
    };
    y_axis.check("y")?;
    let y_tick_w = y_axis
        .ticks
        .iter()
        .map(|(_, l)| measure(l, sz.tick, Weight::Regular)[0])
        .fold(0.0, f32::max);
    let left = r.x + sz.pad + y_tick_w + sz.tick_len + 4.0 * u;

    // Plot area for a given right edge; the x axis depends on its width.
    let layout_x = |right: f32| {
        let target = (((right - left) / sz.x_tick_spacing).round() as usize).clamp(2, 10);
        let axis = linear_axis(plot.x_range, x_data, target, false);
        let last_w = axis
            .ticks
            .last()
            .map_or(0.0, |(_, l)| measure(l, sz.tick, Weight::Regular)[0]);
        (axis, last_w / 2.0)
    };
    let full_right = r.x + r.w - sz.pad;
    let (x_axis, half_last) = layout_x(full_right);
    let inside_right = full_right - half_last;
    let legend_size = legend_size(&plot.series, &sz);
    let want_legend = plot.legend != LegendPlacement::Hidden && !plot.series.is_empty();

    let mut area = Rect::new(left, top, inside_right - left, area_h);
    let mut axes = (x_axis, y_axis);
    let mut legend: Option<(Rect, bool)> = None;
    if want_legend {
        legend = legend_inside(plot, &sz, &area, (&axes.0, &axes.1), legend_size).map(|b| (b, false));
        if legend.is_none() {
            // Outside, to the right: shrink the plot area and lay the x axis out again.
            let right = full_right - legend_size[0] - 10.0 * u;
            let (x_axis, half_last) = layout_x(right);
            let area_w = right - half_last - left;
            if area_w >= 40.0 {
                area = Rect::new(left, top, area_w, area_h);
                axes.0 = x_axis;
                let x = full_right - legend_size[0];
                legend = Some((Rect::new(x, top, legend_size[0], legend_size[1]), true));
            } else if plot.legend == LegendPlacement::Outside {
                return Err(Error::input(format!(
                    "plot panel {}x{} is too narrow for its legend ({:.0} px wide); widen it or use \
                     LegendPlacement::Inside",
                    r.w, r.h, legend_size[0]
                )));
            }
            // Auto with no room outside either: the plot goes without a legend.
        }
    }
    if area.w < MIN_AREA_SIDE {
        return Err(Error::input(format!(
            "plot panel {}x{} is too narrow: its plot area would be {:.0} px wide",
            r.w, r.h, area.w
        )));
    }
    let (x_axis, y_axis) = axes;
    x_axis.check("x")?;
    let px = |axis: &Axis, c: f64, horizontal: bool| -> f32 {
        let f = ((c - axis.lo) / (axis.hi - axis.lo)) as f32;
        if horizontal {
            area.x + f * area.w
        } else {
            area.y + area.h - f * area.h
        }
    };
    // x tick labels hang under their ticks; y tick labels are centred on theirs, except that
    // one whose box would reach into the x labels' row where an x label reaches left of the y
    // labels' right edge (the "0.0" and "0" at a plot's origin) moves up just clear of that row.
    let x_row_top = area.y + area.h + sz.tick_len + u;
    let x_ticks: Vec<Tick> = (x_axis.ticks.iter())
        .map(|(v, label)| {
            let x = px(&x_axis, *v, true);
            Tick {
                value: *v,
                px: x,
                label: label.clone(),
                label_pos: [x, x_row_top],
            }
        })
        .collect();
    let y_label_right = area.x - sz.tick_len - 3.0 * u;
    let x_labels_reach = x_ticks
        .iter()
        .map(|t| t.px - measure(&t.label, sz.tick, Weight::Regular)[0] / 2.0)
        .fold(f32::INFINITY, f32::min);
    let tick_h = measure("Ag", sz.tick, Weight::Regular)[1];
    let y_ticks = (y_axis.ticks.iter())
        .map(|(c, label)| {
            let y = px(&y_axis, *c, false);
            let clash = x_labels_reach < y_label_right && y + tick_h / 2.0 > x_row_top;
            Tick {
                value: if y_axis.log { 10f64.powf(*c) } else { *c },
                px: y,
                label: label.clone(),
                label_pos: [y_label_right, if clash { x_row_top - tick_h / 2.0 } else { y }],
            }
        })
        .collect();
    let y_minor_px = y_axis.minor.iter().map(|c| px(&y_axis, *c, false)).collect();

    // Labels and title.
    let title = (!title.is_empty()).then(|| PlacedText {
        text: title,
        pos: [r.x + r.w / 2.0, r.y + sz.pad],
        size_px: title_px,
    });
    let y_label = (!plot.y_label.is_empty()).then(|| PlacedText {
        text: plot.y_label.clone(),
        pos: if shares_row {
            [r.x + sz.pad, r.y + sz.pad + (top_band - y_label_h) / 2.0]
        } else {
            [r.x + sz.pad, r.y + sz.pad + title_h + 4.0 * u]
        },
        size_px: sz.axis_label,
    });
    // Centred under the area, within the panel: shrunk, then cut, where it is wider.
    let x_label = (!plot.x_label.is_empty()).then(|| {
        let max_w = (2.0 * (area.x + area.w / 2.0 - r.x - sz.pad))
            .min(2.0 * (r.x + r.w - sz.pad - area.x - area.w / 2.0));
        let (text, size_px) = fit_text(&plot.x_label, sz.axis_label, Weight::Regular, max_w, MIN_TEXT_PX);
        PlacedText {
            text,
            pos: [area.x + area.w / 2.0, r.y + r.h - sz.pad],
            size_px,
        }
    });

    // Curves, clipped so that even their round caps stay inside the area.
    let half = sz.curve_width / 2.0;
    let clip = Rect::new(
        area.x + half,
        area.y + half,
        area.w - sz.curve_width,
        area.h - sz.curve_width,
    );
    let curves: Vec<Vec<Vec<[f32; 2]>>> = curve_runs(&plot.series, &x_axis, &y_axis, &clip)
        .into_iter()
        .zip(&plot.series)
        .map(|(runs, series)| {
            if series.dashed {
                dash_runs(&runs, sz.dash.0, sz.dash.1)
            } else {
                runs
            }
        })
        .collect();

    Ok(PlotLayout {
        area,
        x_range: x_axis.data_range(),
        y_range: y_axis.data_range(),
        x_ticks,
        y_ticks,
        legend,
        legend_entries: if legend.is_some() { plot.series.len() } else { 0 },
        curve_polylines: curves.iter().map(Vec::len).sum(),
        sizes: sz,
        title,
        y_label,
        x_label,
        y_minor_px,
        curves,
        x_axis,
        y_axis,
    })
}
