//! 2D plot panels as overlay data: a light panel with a framed plot area, "nice" ticks (1-2-5
//! steps, or decades on a log axis) with labels and grid lines, axis labels, a title, curves clipped
//! to the plot area (solid or dashed), a legend placed where no curve passes (or outside the plot
//! area, to the right), a vertical cursor with a dot on every curve, and point markers.
//!
//! Sizes are designed for a 1280x720 image and scaled by [`Plot::scale`] (see [`PlotSizes`]).
//! Series are drawn last to first, so the first listed series is on top.
//!
//! Everything is emitted into an [`Overlay`] in pixels. Data points that are not finite (or not
//! positive on a log axis) are skipped and break the curve there; nothing emitted is ever NaN.
//!
//! The overlay paints all rectangles before all lines, so the panel and legend backgrounds never
//! hide a curve; that is why the legend is placed where no curve passes.

use super::text::measure;
use super::{Anchor, Color, Overlay, Rect, Weight};
use crate::{Error, Result};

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

const PANEL_BG: Color = [1.0, 1.0, 1.0, 1.0];
const PANEL_BORDER: Color = [0.78, 0.79, 0.82, 1.0];
const FRAME: Color = [0.35, 0.36, 0.40, 1.0];
const GRID: Color = [0.90, 0.91, 0.93, 1.0];
const TEXT: Color = [0.12, 0.12, 0.14, 1.0];
const MUTED_TEXT: Color = [0.30, 0.31, 0.35, 1.0];
const CURSOR: Color = [0.25, 0.25, 0.28, 0.85];
const LEGEND_BG: Color = [1.0, 1.0, 1.0, 0.92];
const PAD: f32 = 8.0;
const TICK_LEN: f32 = 4.0;
const LEGEND_SWATCH: f32 = 22.0;

/// One curve of a plot: data points (x, y) in data units, drawn in order.
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub name: String,
    pub color: Color,
    pub points: Vec<[f64; 2]>,
    /// Drawn as dashes of [`DASH`] instead of a solid line.
    pub dashed: bool,
}

impl Series {
    /// A solid series.
    pub fn new(name: impl Into<String>, color: Color, points: Vec<[f64; 2]>) -> Self {
        Series {
            name: name.into(),
            color,
            points,
            dashed: false,
        }
    }

    /// The same series, dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }

    /// The series' y at `x`, linearly interpolated between the first pair of consecutive finite
    /// points that brackets `x` (an exact hit returns that point's y). `None` outside the data.
    pub fn y_at(&self, x: f64) -> Option<f64> {
        self.points.windows(2).find_map(|w| {
            let ([x0, y0], [x1, y1]) = (w[0], w[1]);
            if ![x0, y0, x1, y1].iter().all(|v| v.is_finite()) {
                return None;
            }
            let (lo, hi) = (x0.min(x1), x0.max(x1));
            if x < lo || x > hi {
                return None;
            }
            if x1 == x0 {
                return Some(y0);
            }
            Some(y0 + (y1 - y0) * (x - x0) / (x1 - x0))
        })
    }
}

/// A labelled point drawn as a dot (for example the value of a minimum).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    pub at: [f64; 2],
    pub color: Color,
    pub label: Option<String>,
}

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendPlacement {
    /// Inside the plot area in the first corner (top-right, top-left, bottom-right, bottom-left)
    /// that no curve passes through; outside to the right when every corner is crossed; none when
    /// the panel is too narrow for it outside as well (small images).
    Auto,
    /// Inside, in the given corner, whatever passes there.
    Inside(Corner),
    /// Outside the plot area, to its right (the plot area shrinks to make room); an error when the
    /// panel is too narrow for that.
    Outside,
    /// No legend.
    Hidden,
}

/// A corner of the plot area.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Corner {
    TopRight,
    TopLeft,
    BottomRight,
    BottomLeft,
}

/// A 2D plot panel. Ranges are `(min, max)` in data units; `None` chooses them from the data:
/// for y padded by 5 % of the span (never below 0 for data that is not negative), then widened to
/// the enclosing ticks when that adds at most a quarter of the span.
#[derive(Clone, Debug, PartialEq)]
pub struct Plot {
    /// The whole panel in image pixels; the plot area is inside it, after margins for labels.
    pub rect: Rect,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_range: Option<(f64, f64)>,
    pub y_range: Option<(f64, f64)>,
    /// A logarithmic y axis (base 10, ticks at decades); y values <= 0 are skipped.
    pub log_y: bool,
    pub series: Vec<Series>,
    /// A vertical cursor line at this x, with a dot where it crosses each series.
    pub cursor_x: Option<f64>,
    pub markers: Vec<Marker>,
    pub legend: LegendPlacement,
    /// Size factor of text, lines, pads and tick spacing: 1 for the 1280x720 design, the image
    /// height / 720 in general (`Sizes::for_height(h).scale`); see [`PlotSizes`] for the floors
    /// that keep small images legible.
    pub scale: f32,
}

impl Plot {
    /// An empty plot in `rect` with automatic ranges, a linear y axis, an automatic legend and
    /// the design sizes (scale 1).
    pub fn new(rect: Rect, title: impl Into<String>) -> Self {
        Plot {
            rect,
            title: title.into(),
            x_label: String::new(),
            y_label: String::new(),
            x_range: None,
            y_range: None,
            log_y: false,
            series: Vec::new(),
            cursor_x: None,
            markers: Vec::new(),
            legend: LegendPlacement::Auto,
            scale: 1.0,
        }
    }
}

/// A tick: its data value, its pixel coordinate along the axis, and its label.
#[derive(Clone, Debug, PartialEq)]
pub struct Tick {
    pub value: f64,
    pub px: f32,
    pub label: String,
}

/// Where [`Plot::draw`] put things, for callers and tests.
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
    /// How many polylines of curves (after clipping and dashing) were emitted.
    pub curve_polylines: usize,
}

/// The 1-2-5 step for about `target` intervals over `span` > 0: the smallest of 1, 2, 5 (times a
/// power of ten) that is at least span / target.
pub fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let magnitude = 10f64.powf(raw.log10().floor());
    let normalized = raw / magnitude;
    let factor = if normalized <= 1.0 + 1e-9 {
        1.0
    } else if normalized <= 2.0 + 1e-9 {
        2.0
    } else if normalized <= 5.0 + 1e-9 {
        5.0
    } else {
        10.0
    };
    factor * magnitude
}

/// The multiples k * step within [min, max] (with a tolerance of 1e-9 step at the ends), computed
/// as k * step so they carry no accumulated rounding.
pub fn ticks_in(min: f64, max: f64, step: f64) -> Vec<f64> {
    let first = (min / step - 1e-9).ceil() as i64;
    let last = (max / step + 1e-9).floor() as i64;
    (first..=last)
        .map(|k| if k == 0 { 0.0 } else { k as f64 * step })
        .collect()
}

/// The label of a linear tick at `step` spacing: as many decimals as the step needs, a real minus
/// sign, scientific notation for very large or very small steps.
pub fn format_tick(value: f64, step: f64) -> String {
    let value = if value.abs() < step * 1e-6 { 0.0 } else { value };
    let text = if !(1e-4..1e5).contains(&step) {
        format!("{value:.1e}")
    } else {
        let decimals = (-(step.log10() + 1e-9).floor()).clamp(0.0, 10.0) as usize;
        format!("{value:.decimals$}")
    };
    text.replace('-', "\u{2212}")
}

/// The label of the decade 10^k: plain digits for -3 <= k <= 4, `10` with a superscript exponent
/// otherwise.
pub fn format_decade(k: i32) -> String {
    if (-3..=4).contains(&k) {
        let decimals = usize::try_from(-k).unwrap_or(0);
        format!("{:.decimals$}", 10f64.powi(k))
    } else {
        const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let mut s = String::from("10");
        if k < 0 {
            s.push('⁻');
        }
        for d in k.unsigned_abs().to_string().bytes() {
            s.push(SUP[usize::from(d - b'0')]);
        }
        s
    }
}

/// One axis after layout: the mapped interval (for a log axis, of exponents) and its ticks.
#[derive(Clone, Debug)]
struct Axis {
    lo: f64,
    hi: f64,
    log: bool,
    ticks: Vec<(f64, String)>,
    minor: Vec<f64>,
}

impl Axis {
    /// The mapped coordinate of a data value (log10 on a log axis); `None` when not drawable.
    fn coord(&self, v: f64) -> Option<f64> {
        let c = if self.log {
            if v > 0.0 { v.log10() } else { return None }
        } else {
            v
        };
        c.is_finite().then_some(c)
    }

    /// The fraction along the axis, 0 at `lo` and 1 at `hi` (outside [0, 1] beyond the range).
    fn fraction(&self, v: f64) -> Option<f64> {
        self.coord(v).map(|c| (c - self.lo) / (self.hi - self.lo))
    }

    /// Refuses an axis whose span overflowed (data near the limits of f64).
    fn check(&self, which: &str) -> Result<()> {
        if (self.hi - self.lo).is_finite() && self.lo < self.hi && self.ticks.len() <= 1000 {
            Ok(())
        } else {
            Err(Error::input(format!(
                "the {which} data spans ({}, {}), too wide to plot; give an explicit {which} range",
                self.lo, self.hi
            )))
        }
    }

    /// The range drawn, in data units.
    fn data_range(&self) -> (f64, f64) {
        if self.log {
            (10f64.powf(self.lo), 10f64.powf(self.hi))
        } else {
            (self.lo, self.hi)
        }
    }
}

/// The finite values of one coordinate of all series, as mapped coordinates.
fn mapped_extent(values: impl Iterator<Item = f64>, log: bool) -> Option<(f64, f64)> {
    let mut extent: Option<(f64, f64)> = None;
    for v in values {
        let c = if log {
            if v > 0.0 { v.log10() } else { continue }
        } else {
            v
        };
        if c.is_finite() {
            extent = Some(extent.map_or((c, c), |(lo, hi)| (lo.min(c), hi.max(c))));
        }
    }
    extent
}

/// Checks an explicit range: finite, min < max, and positive on a log axis.
fn check_range(range: (f64, f64), log: bool, which: &str) -> Result<()> {
    let (lo, hi) = range;
    if !((hi - lo).is_finite() && lo < hi) {
        return Err(Error::input(format!(
            "plot {which} range ({lo}, {hi}) must be finite with min < max"
        )));
    }
    if log && lo <= 0.0 {
        return Err(Error::input(format!(
            "plot {which} range ({lo}, {hi}) must be positive on a log axis"
        )));
    }
    Ok(())
}

/// A linear axis over `range` or, without one, over the data widened to ticks; at least two
/// ticks fall inside it (the step is refined until they do).
fn linear_axis(range: Option<(f64, f64)>, data: Option<(f64, f64)>, target: usize, pad: bool) -> Axis {
    let (lo, hi) = match (range, data) {
        (Some(r), _) => r,
        (None, None) => (0.0, 1.0),
        (None, Some((lo, hi))) => {
            let (lo, hi) = if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
                let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
                (lo - half, hi + half)
            } else if pad {
                let margin = 0.05 * (hi - lo);
                let padded_lo = if lo >= 0.0 {
                    (lo - margin).max(0.0)
                } else {
                    lo - margin
                };
                (padded_lo, hi + margin)
            } else {
                (lo, hi)
            };
            // Widen to the enclosing ticks unless that would waste more than a quarter of the
            // span (then the ticks fall inside the padded data range).
            let step = nice_step(hi - lo, target);
            let widened = (
                (lo / step + 1e-9).floor() * step,
                (hi / step - 1e-9).ceil() * step,
            );
            if widened.1 - widened.0 <= 1.25 * (hi - lo) {
                widened
            } else {
                (lo, hi)
            }
        }
    };
    // At least two labelled ticks, so that the scale can be read: a finer step when the range
    // holds fewer.
    let mut step = nice_step(hi - lo, target);
    for finer in target + 1..=4 * target.max(1) {
        if ticks_in(lo, hi, step).len() >= 2 {
            break;
        }
        step = nice_step(hi - lo, finer);
    }
    let ticks = ticks_in(lo, hi, step)
        .into_iter()
        .map(|v| (v, format_tick(v, step)))
        .collect();
    Axis {
        lo,
        hi,
        log: false,
        ticks,
        minor: Vec::new(),
    }
}

/// A log axis over `range` (data units) or the data's decades; labelled ticks at every
/// `ceil(decades / target)`-th decade and minor ticks at the other decades, or, when every decade
/// is labelled, minor ticks at 2..9 times each decade.
fn log_axis(range: Option<(f64, f64)>, data: Option<(f64, f64)>, target: usize) -> Axis {
    let (lo, hi) = match (range, data) {
        (Some((a, b)), _) => (a.log10(), b.log10()),
        (None, None) => (0.0, 1.0),
        (None, Some((a, b))) => {
            let (lo, hi) = (a.floor(), b.ceil());
            if hi - lo < 1.0 {
                (lo - 1.0, lo + 1.0)
            } else {
                (lo, hi)
            }
        }
    };
    let decades = ((hi - lo).ceil() as usize).max(1);
    let every = decades.div_ceil(target.max(1)).max(1) as i64;
    let (first, last) = ((lo - 1e-9).ceil() as i64, (hi + 1e-9).floor() as i64);
    let mut ticks = Vec::new();
    let mut minor = Vec::new();
    for k in first - 1..=last {
        if k >= first && k.rem_euclid(every) == 0 {
            let k32 = i32::try_from(k).unwrap_or(0);
            ticks.push((k as f64, format_decade(k32)));
        } else if k >= first {
            minor.push(k as f64);
        }
        if every == 1 {
            for m in 2..10 {
                let c = k as f64 + f64::from(m).log10();
                if c > lo + 1e-9 && c < hi - 1e-9 {
                    minor.push(c);
                }
            }
        }
    }
    Axis {
        lo,
        hi,
        log: true,
        ticks,
        minor,
    }
}

/// The part of segment a-b inside `r` (Liang-Barsky), or `None` when it misses.
fn clip_segment(a: [f64; 2], b: [f64; 2], r: &Rect) -> Option<([f64; 2], [f64; 2])> {
    let (x0, y0, x1, y1) = (
        f64::from(r.x),
        f64::from(r.y),
        f64::from(r.x + r.w),
        f64::from(r.y + r.h),
    );
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (p, q) in [
        (-dx, a[0] - x0),
        (dx, x1 - a[0]),
        (-dy, a[1] - y0),
        (dy, y1 - a[1]),
    ] {
        if p == 0.0 {
            if q < 0.0 {
                return None;
            }
        } else {
            let t = q / p;
            if p < 0.0 {
                t0 = t0.max(t);
            } else {
                t1 = t1.min(t);
            }
        }
    }
    (t0 <= t1).then(|| ([a[0] + t0 * dx, a[1] + t0 * dy], [a[0] + t1 * dx, a[1] + t1 * dy]))
}

/// Splits pixel-space `runs` into dashes of `on` pixels separated by `off`, continuing the dash
/// pattern along each run.
fn dash_runs(runs: &[Vec<[f32; 2]>], on: f32, off: f32) -> Vec<Vec<[f32; 2]>> {
    let mut dashes = Vec::new();
    for run in runs {
        let (mut drawing, mut left) = (true, on);
        let mut current = vec![run[0]];
        for w in run.windows(2) {
            let (mut a, b) = (w[0], w[1]);
            let mut len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
            while len > left {
                let t = left / len;
                let p = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
                if drawing {
                    current.push(p);
                    dashes.push(std::mem::take(&mut current));
                } else {
                    current = vec![p];
                }
                drawing = !drawing;
                len -= left;
                left = if drawing { on } else { off };
                a = p;
            }
            left -= len;
            if drawing {
                current.push(b);
            }
        }
        if drawing && current.len() >= 2 {
            dashes.push(current);
        }
    }
    dashes
}

/// Does segment a-b touch rectangle `r`?
fn segment_hits(a: [f32; 2], b: [f32; 2], r: &Rect) -> bool {
    let f = |p: [f32; 2]| [f64::from(p[0]), f64::from(p[1])];
    clip_segment(f(a), f(b), r).is_some()
}

/// A small filled dot: a very short round-capped line `diameter` wide.
fn dot(overlay: &mut Overlay, at: [f32; 2], diameter: f32, color: Color) {
    overlay.line(
        vec![[at[0] - 0.25, at[1]], [at[0] + 0.25, at[1]]],
        diameter,
        color,
    );
}

/// A rectangle outline of `width` pixels, as one closed polyline.
fn outline(overlay: &mut Overlay, r: &Rect, width: f32, color: Color) {
    let (x0, y0, x1, y1) = (r.x, r.y, r.x + r.w, r.y + r.h);
    overlay.line(
        vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1], [x0, y0]],
        width,
        color,
    );
}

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

/// The smallest text a plot draws, in pixels, at any scale (DejaVu Sans stays readable at 8 px).
pub const MIN_TEXT_PX: f32 = 8.0;
/// The thinnest line a plot draws, in pixels, at any scale.
pub const MIN_LINE_PX: f32 = 1.0;
/// The thinnest curve a plot draws, in pixels, at any scale (thinner curves lose their colour).
pub const MIN_CURVE_PX: f32 = 1.5;

impl PlotSizes {
    /// The sizes at `scale` (1 = the 1280x720 design; `Sizes::for_height(h).scale` for an image
    /// `h` pixels high). At scale 1 every size equals its design constant.
    pub fn for_scale(scale: f32) -> PlotSizes {
        let text = |design: f32| (design * scale).max(MIN_TEXT_PX);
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

/// `text` at `size` bold, shrunk (not below [`MIN_TEXT_PX`]) to fit `max_width`, then cut with an
/// ellipsis if it still does not fit. Returns the text and its size.
fn fit_text(text: &str, size: f32, weight: Weight, max_width: f32) -> (String, f32) {
    let width = measure(text, size, weight)[0];
    if width <= max_width || text.is_empty() {
        return (text.to_owned(), size);
    }
    let shrunk = (size * max_width / width).max(MIN_TEXT_PX.min(size));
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

/// The size of the legend box: swatch + widest name, one row per series.
fn legend_size(series: &[Series], sz: &PlotSizes) -> [f32; 2] {
    let widest = series
        .iter()
        .map(|s| measure(&s.name, sz.tick, Weight::Regular)[0])
        .fold(0.0, f32::max);
    let row = measure("Ag", sz.tick, Weight::Regular)[1] + 3.0 * sz.unit;
    [
        sz.legend_swatch + (6.0 + 12.0) * sz.unit + widest,
        row * series.len() as f32 + 8.0 * sz.unit,
    ]
}

impl Plot {
    /// The pixel sizes this plot is drawn with: [`PlotSizes::for_scale`] of its `scale`.
    pub fn sizes(&self) -> PlotSizes {
        PlotSizes::for_scale(self.scale)
    }

    /// Appends the plot to `overlay` and returns where things went. Series are drawn in reverse
    /// order, so the first listed series lies on top (give the reference curve first); the legend
    /// lists them in order. Errors ([`Error::Input`]): a scale that is not positive and finite, an
    /// explicit range that is not finite with min < max (or not positive on a log axis), or a panel
    /// too small for its labels.
    pub fn draw(&self, overlay: &mut Overlay) -> Result<PlotLayout> {
        if !(self.scale.is_finite() && self.scale > 0.0) {
            return Err(Error::input(format!(
                "plot scale {} must be a positive number (1 = sizes designed for 1280x720)",
                self.scale
            )));
        }
        if let Some(r) = self.x_range {
            check_range(r, false, "x")?;
        }
        if let Some(r) = self.y_range {
            check_range(r, self.log_y, "y")?;
        }
        let r = self.rect;
        if !(r.x.is_finite() && r.y.is_finite() && r.w.is_finite() && r.h.is_finite()) {
            return Err(Error::input(format!("plot rectangle {r:?} must be finite")));
        }
        let sz = self.sizes();
        let u = sz.unit;
        let text_h = |size: f32| measure("Ag", size, Weight::Regular)[1];
        let (title, title_px) = fit_text(&self.title, sz.title, Weight::Bold, r.w - 2.0 * sz.pad);
        let title_h = if title.is_empty() {
            0.0
        } else {
            measure(&title, title_px, Weight::Bold)[1]
        };
        let title_w = measure(&title, title_px, Weight::Bold)[0];
        let y_label_w = measure(&self.y_label, sz.axis_label, Weight::Regular)[0];
        let y_label_h = if self.y_label.is_empty() {
            0.0
        } else {
            text_h(sz.axis_label)
        };
        let x_label_h = if self.x_label.is_empty() {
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
        let top = r.y + sz.pad + top_band + 6.0 * u;
        let bottom = r.y + r.h - sz.pad - x_label_h - tick_h - sz.tick_len - 2.0 * u;
        let area_h = bottom - top;
        if area_h < 20.0 {
            return Err(Error::input(format!(
                "plot panel {}x{} is too small: its plot area would be {area_h:.0} px high; give it at \
                 least {:.0} px of height",
                r.w,
                r.h,
                r.h - area_h + 20.0
            )));
        }

        let y_data = mapped_extent(
            self.series.iter().flat_map(|s| s.points.iter().map(|p| p[1])),
            self.log_y,
        );
        let x_data = mapped_extent(
            self.series.iter().flat_map(|s| s.points.iter().map(|p| p[0])),
            false,
        );
        let y_target = ((area_h / sz.y_tick_spacing).round() as usize).clamp(2, 8);
        let y_axis = if self.log_y {
            log_axis(self.y_range, y_data, y_target)
        } else {
            linear_axis(self.y_range, y_data, y_target, true)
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
            let axis = linear_axis(self.x_range, x_data, target, false);
            let last_w = axis
                .ticks
                .last()
                .map_or(0.0, |(_, l)| measure(l, sz.tick, Weight::Regular)[0]);
            (axis, last_w / 2.0)
        };
        let full_right = r.x + r.w - sz.pad;
        let (x_axis, half_last) = layout_x(full_right);
        let inside_right = full_right - half_last;
        let legend_size = legend_size(&self.series, &sz);
        let want_legend = self.legend != LegendPlacement::Hidden && !self.series.is_empty();

        let mut area = Rect::new(left, top, inside_right - left, area_h);
        let mut axes = (x_axis, y_axis);
        let mut legend: Option<(Rect, bool)> = None;
        if want_legend {
            let inset = 6.0 * u;
            let corner_box = |area: &Rect, corner: Corner| {
                let (w, h) = (legend_size[0], legend_size[1]);
                let x = match corner {
                    Corner::TopLeft | Corner::BottomLeft => area.x + inset,
                    Corner::TopRight | Corner::BottomRight => area.x + area.w - inset - w,
                };
                let y = match corner {
                    Corner::TopLeft | Corner::TopRight => area.y + inset,
                    Corner::BottomLeft | Corner::BottomRight => area.y + area.h - inset - h,
                };
                Rect::new(x, y, w, h)
            };
            let fits_inside =
                legend_size[0] + 2.0 * inset <= area.w && legend_size[1] + 2.0 * inset <= area.h;
            match self.legend {
                LegendPlacement::Inside(corner) => legend = Some((corner_box(&area, corner), false)),
                LegendPlacement::Auto if fits_inside => {
                    let runs = self.curve_runs(&axes.0, &axes.1, &area);
                    let corners = [
                        Corner::TopRight,
                        Corner::TopLeft,
                        Corner::BottomRight,
                        Corner::BottomLeft,
                    ];
                    let margin = 3.0 * u;
                    legend = corners.iter().map(|&c| corner_box(&area, c)).find_map(|b| {
                        let grown =
                            Rect::new(b.x - margin, b.y - margin, b.w + 2.0 * margin, b.h + 2.0 * margin);
                        let crossed = runs
                            .iter()
                            .flatten()
                            .any(|run| run.windows(2).any(|w| segment_hits(w[0], w[1], &grown)));
                        (!crossed).then_some((b, false))
                    });
                }
                _ => {}
            }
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
                } else if self.legend == LegendPlacement::Outside {
                    return Err(Error::input(format!(
                        "plot panel {}x{} is too narrow for its legend ({:.0} px wide); widen it or use \
                         LegendPlacement::Inside",
                        r.w, r.h, legend_size[0]
                    )));
                }
                // Auto with no room outside either: the plot goes without a legend.
            }
        }
        if area.w < 20.0 {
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

        // Panel, grid, frame.
        let thin = sz.thin_line;
        overlay.rects.push((r, PANEL_BG));
        outline(overlay, &r, thin, PANEL_BORDER);
        let mut x_ticks = Vec::new();
        for (v, label) in &x_axis.ticks {
            let x = px(&x_axis, *v, true);
            overlay.line(vec![[x, area.y], [x, area.y + area.h]], thin, GRID);
            overlay.line(
                vec![[x, area.y + area.h], [x, area.y + area.h + sz.tick_len]],
                thin,
                FRAME,
            );
            let pos = [x, area.y + area.h + sz.tick_len + u];
            overlay.text(
                label.clone(),
                pos,
                Anchor::TopCenter,
                sz.tick,
                Weight::Regular,
                MUTED_TEXT,
            );
            x_ticks.push(Tick {
                value: *v,
                px: x,
                label: label.clone(),
            });
        }
        let mut y_ticks = Vec::new();
        for (c, label) in &y_axis.ticks {
            let y = px(&y_axis, *c, false);
            overlay.line(vec![[area.x, y], [area.x + area.w, y]], thin, GRID);
            overlay.line(vec![[area.x - sz.tick_len, y], [area.x, y]], thin, FRAME);
            let pos = [area.x - sz.tick_len - 3.0 * u, y];
            overlay.text(
                label.clone(),
                pos,
                Anchor::CenterRight,
                sz.tick,
                Weight::Regular,
                MUTED_TEXT,
            );
            let value = if y_axis.log { 10f64.powf(*c) } else { *c };
            y_ticks.push(Tick {
                value,
                px: y,
                label: label.clone(),
            });
        }
        for c in &y_axis.minor {
            let y = px(&y_axis, *c, false);
            overlay.line(vec![[area.x - sz.tick_len * 0.6, y], [area.x, y]], thin, FRAME);
        }
        outline(overlay, &area, thin, FRAME);

        // Labels and title.
        if !title.is_empty() {
            let pos = [r.x + r.w / 2.0, r.y + sz.pad];
            overlay.text(title, pos, Anchor::TopCenter, title_px, Weight::Bold, TEXT);
        }
        if !self.y_label.is_empty() {
            let pos = if shares_row {
                [r.x + sz.pad, r.y + sz.pad + (top_band - y_label_h) / 2.0]
            } else {
                [r.x + sz.pad, r.y + sz.pad + title_h + 4.0 * u]
            };
            overlay.text(
                self.y_label.clone(),
                pos,
                Anchor::TopLeft,
                sz.axis_label,
                Weight::Regular,
                TEXT,
            );
        }
        if !self.x_label.is_empty() {
            let pos = [area.x + area.w / 2.0, r.y + r.h - sz.pad];
            overlay.text(
                self.x_label.clone(),
                pos,
                Anchor::BottomCenter,
                sz.axis_label,
                Weight::Regular,
                TEXT,
            );
        }

        // Curves, clipped so that even their round caps stay inside the area; the last series
        // first, so that the first lies on top.
        let half = sz.curve_width / 2.0;
        let clip = Rect::new(
            area.x + half,
            area.y + half,
            area.w - sz.curve_width,
            area.h - sz.curve_width,
        );
        let mut curve_polylines = 0;
        let runs = self.curve_runs(&x_axis, &y_axis, &clip);
        for (series, runs) in self.series.iter().zip(runs).rev() {
            let pieces = if series.dashed {
                dash_runs(&runs, sz.dash.0, sz.dash.1)
            } else {
                runs
            };
            for piece in pieces {
                overlay.line(piece, sz.curve_width, series.color);
                curve_polylines += 1;
            }
        }

        // Cursor and its dots (the first series' on top), then markers.
        let inside = |p: [f32; 2]| {
            p[0] >= area.x && p[0] <= area.x + area.w && p[1] >= area.y && p[1] <= area.y + area.h
        };
        let to_px = |x: f64, y: f64| -> Option<[f32; 2]> {
            let (fx, fy) = (x_axis.fraction(x)?, y_axis.fraction(y)?);
            let p = [area.x + fx as f32 * area.w, area.y + area.h - fy as f32 * area.h];
            (p[0].is_finite() && p[1].is_finite()).then_some(p)
        };
        if let Some(cx) = self.cursor_x
            && let Some(fx) = x_axis.fraction(cx)
            && (0.0..=1.0).contains(&fx)
        {
            let x = area.x + fx as f32 * area.w;
            overlay.line(vec![[x, area.y], [x, area.y + area.h]], sz.cursor_width, CURSOR);
            for series in self.series.iter().rev() {
                if let Some(p) = series.y_at(cx).and_then(|y| to_px(cx, y)).filter(|p| inside(*p)) {
                    dot(overlay, p, sz.cursor_ring, PANEL_BG);
                    dot(overlay, p, sz.cursor_dot, series.color);
                }
            }
        }
        for marker in &self.markers {
            if let Some(p) = to_px(marker.at[0], marker.at[1]).filter(|p| inside(*p)) {
                dot(overlay, p, sz.marker_dot, marker.color);
                if let Some(label) = &marker.label {
                    let pos = [p[0] + 6.0 * u, p[1] - 4.0 * u];
                    overlay.text(
                        label.clone(),
                        pos,
                        Anchor::BottomLeft,
                        sz.tick,
                        Weight::Regular,
                        TEXT,
                    );
                }
            }
        }

        // Legend.
        if let Some((b, _)) = legend {
            overlay.rects.push((b, LEGEND_BG));
            outline(overlay, &b, thin, PANEL_BORDER);
            let row = text_h(sz.tick) + 3.0 * u;
            for (i, series) in self.series.iter().enumerate() {
                let y = b.y + 4.0 * u + row * (i as f32 + 0.5);
                let x0 = b.x + 6.0 * u;
                let swatch = vec![vec![[x0, y], [x0 + sz.legend_swatch, y]]];
                let pieces = if series.dashed {
                    dash_runs(&swatch, 6.0 * u, 4.0 * u)
                } else {
                    swatch
                };
                for piece in pieces {
                    overlay.line(piece, sz.curve_width + 0.5 * u, series.color);
                }
                let pos = [x0 + sz.legend_swatch + 6.0 * u, y];
                overlay.text(
                    series.name.clone(),
                    pos,
                    Anchor::CenterLeft,
                    sz.tick,
                    Weight::Regular,
                    TEXT,
                );
            }
        }

        Ok(PlotLayout {
            area,
            x_range: x_axis.data_range(),
            y_range: y_axis.data_range(),
            x_ticks,
            y_ticks,
            legend,
            legend_entries: if legend.is_some() { self.series.len() } else { 0 },
            curve_polylines,
        })
    }

    /// Each series as pixel polylines clipped to `clip`: a point that cannot be drawn (not finite,
    /// not positive on a log axis) ends a run, and so does leaving the clip rectangle.
    fn curve_runs(&self, x_axis: &Axis, y_axis: &Axis, clip: &Rect) -> Vec<Vec<Vec<[f32; 2]>>> {
        let map = |p: &[f64; 2]| -> Option<[f64; 2]> {
            let (fx, fy) = (x_axis.fraction(p[0])?, y_axis.fraction(p[1])?);
            let q = [
                f64::from(clip.x) + fx * f64::from(clip.w),
                f64::from(clip.y) + f64::from(clip.h) * (1.0 - fy),
            ];
            // Kept in f64 until clipped, so that far-away points lose no precision.
            (q[0].is_finite() && q[1].is_finite()).then_some(q)
        };
        self.series
            .iter()
            .map(|series| {
                let mut runs: Vec<Vec<[f32; 2]>> = Vec::new();
                let mut current: Vec<[f32; 2]> = Vec::new();
                let mut previous: Option<[f64; 2]> = None;
                for p in &series.points {
                    let q = map(p);
                    if let (Some(a), Some(b)) = (previous, q) {
                        if let Some((s, e)) = clip_segment(a, b, clip) {
                            let (s32, e32) = ([s[0] as f32, s[1] as f32], [e[0] as f32, e[1] as f32]);
                            if current.last() != Some(&s32) {
                                if current.len() >= 2 {
                                    runs.push(std::mem::take(&mut current));
                                }
                                current = vec![s32];
                            }
                            current.push(e32);
                        }
                    } else if current.len() >= 2 {
                        runs.push(std::mem::take(&mut current));
                    }
                    if q.is_none() {
                        current.clear();
                    }
                    previous = q;
                }
                if current.len() >= 2 {
                    runs.push(current);
                }
                runs
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all_points(overlay: &Overlay) -> impl Iterator<Item = [f32; 2]> + '_ {
        overlay.lines.iter().flat_map(|l| l.points.iter().copied())
    }

    fn sample_plot() -> Plot {
        let mut plot = Plot::new(Rect::new(40.0, 400.0, 1200.0, 280.0), "Angular speed");
        plot.x_label = "λ".into();
        plot.y_label = "rad per unit λ".into();
        let n = 101;
        let xs = (0..n).map(|i| i as f64 / (n - 1) as f64);
        plot.series = vec![
            Series::new(
                "slerp",
                [0.1, 0.4, 0.9, 1.0],
                xs.clone().map(|l| [l, 1.8]).collect(),
            ),
            Series::new(
                "euler",
                [0.9, 0.3, 0.1, 1.0],
                xs.clone().map(|l| [l, 1.2 + 1.5 * (3.0 * l).sin()]).collect(),
            ),
            Series::new(
                "matrix",
                [0.2, 0.6, 0.2, 1.0],
                xs.map(|l| [l, 2.5 * (1.0 - (2.0 * l - 1.0).powi(2))]).collect(),
            )
            .dashed(),
        ];
        plot.cursor_x = Some(0.37);
        plot
    }

    #[test]
    fn steps_are_1_2_5_and_ticks_land_on_multiples() {
        assert_eq!(nice_step(1.0, 5), 0.2);
        assert_eq!(nice_step(7.3, 5), 2.0);
        assert_eq!(nice_step(0.031, 4), 0.01);
        assert_eq!(nice_step(460.0, 5), 100.0);
        assert_eq!(ticks_in(-0.3, 1.05, 0.5), vec![0.0, 0.5, 1.0]);
        assert_eq!(ticks_in(0.0, 1.0, 0.2).len(), 6);
        assert_eq!(format_tick(0.6000000000000001, 0.2), "0.6");
        assert_eq!(format_tick(-1e-17, 0.5), "0.0");
        assert_eq!(format_tick(-2.0, 1.0), "\u{2212}2");
        assert_eq!(format_tick(250_000.0, 100_000.0), "2.5e5");
        assert_eq!(format_decade(-2), "0.01");
        assert_eq!(format_decade(3), "1000");
        assert_eq!(format_decade(-12), "10⁻¹²");
    }

    #[test]
    fn auto_ranges_cover_the_data_with_ticks_at_nice_values() {
        let plot = sample_plot();
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        assert_eq!(layout.x_range, (0.0, 1.0));
        // Data in [0, 2.7]: padded by 5 % but never below 0 (the data is not negative), then
        // widened to the ticks.
        let (y0, y1) = layout.y_range;
        assert!(y0 == 0.0 && (2.7 * 1.05..=3.5).contains(&y1), "{y0} {y1}");
        for ticks in [&layout.x_ticks, &layout.y_ticks] {
            assert!(ticks.len() >= 3, "{ticks:?}");
            let step = ticks[1].value - ticks[0].value;
            let magnitude = 10f64.powf(step.log10().floor());
            let mantissa = step / magnitude;
            assert!(
                [1.0, 2.0, 5.0].iter().any(|m| (mantissa - m).abs() < 1e-9),
                "step {step}"
            );
            for t in ticks {
                let k = t.value / step;
                assert!(
                    (k - k.round()).abs() < 1e-9,
                    "{} is not a multiple of {step}",
                    t.value
                );
            }
        }
        // Ticks are placed in order along the axes, y upwards.
        assert!(layout.x_ticks.windows(2).all(|w| w[1].px > w[0].px));
        assert!(layout.y_ticks.windows(2).all(|w| w[1].px < w[0].px));
    }

    #[test]
    fn every_line_point_stays_inside_the_panel_and_curves_inside_the_area() {
        let mut plot = sample_plot();
        plot.y_range = Some((0.0, 2.0)); // the euler and matrix curves leave this range
        plot.series[0].points.push([f64::NAN, 1.0]);
        plot.series[0].points.push([1.2, f64::INFINITY]);
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        let r = plot.rect;
        for p in all_points(&overlay) {
            assert!(p[0].is_finite() && p[1].is_finite());
            assert!(
                p[0] >= r.x && p[0] <= r.x + r.w && p[1] >= r.y && p[1] <= r.y + r.h,
                "{p:?}"
            );
        }
        let a = layout.area;
        let curve_colors: Vec<Color> = plot.series.iter().map(|s| s.color).collect();
        let curves: Vec<_> = overlay
            .lines
            .iter()
            .filter(|l| l.width == CURVE_WIDTH && curve_colors.contains(&l.color))
            .collect();
        assert_eq!(curves.len(), layout.curve_polylines);
        assert!(
            layout.curve_polylines > 3,
            "clipping and dashing split the curves"
        );
        for l in curves {
            for p in &l.points {
                let half = CURVE_WIDTH / 2.0 - 1e-3;
                assert!(
                    p[0] >= a.x + half && p[0] <= a.x + a.w - half,
                    "{p:?} outside {a:?}"
                );
                assert!(
                    p[1] >= a.y + half && p[1] <= a.y + a.h - half,
                    "{p:?} outside {a:?}"
                );
            }
        }
        assert!(overlay.labels.iter().all(|l| l.pos.iter().all(|v| v.is_finite())));
    }

    #[test]
    fn legend_has_one_entry_per_series_and_avoids_curves() {
        let plot = sample_plot();
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        assert_eq!(layout.legend_entries, plot.series.len());
        for s in &plot.series {
            assert_eq!(
                overlay.labels.iter().filter(|l| l.text == s.name).count(),
                1,
                "{}",
                s.name
            );
        }
        let (b, outside) = layout.legend.unwrap();
        if !outside {
            let curve_colors: Vec<Color> = plot.series.iter().map(|s| s.color).collect();
            for l in overlay
                .lines
                .iter()
                .filter(|l| l.width == CURVE_WIDTH && curve_colors.contains(&l.color))
            {
                for w in l.points.windows(2) {
                    assert!(!segment_hits(w[0], w[1], &b), "curve crosses the legend at {w:?}");
                }
            }
        } else {
            assert!(b.x >= layout.area.x + layout.area.w);
        }
        // Curves that fill the area leave no free corner: the legend goes outside to the right.
        let mut crowded = sample_plot();
        crowded.series = (0..4)
            .map(|k| {
                let pts = (0..=200).map(|i| {
                    let l = i as f64 / 200.0;
                    [l, (k as f64 + l * 40.0).sin()]
                });
                Series::new(
                    format!("wave {k}"),
                    [0.2 * k as f32, 0.3, 0.5, 1.0],
                    pts.collect(),
                )
            })
            .collect();
        let mut overlay = Overlay::default();
        let layout = crowded.draw(&mut overlay).unwrap();
        let (b, outside) = layout.legend.unwrap();
        assert!(
            outside && b.x >= layout.area.x + layout.area.w && b.x + b.w <= crowded.rect.x + crowded.rect.w
        );
        assert_eq!(layout.legend_entries, 4);
    }

    #[test]
    fn cursor_line_and_one_dot_per_series() {
        let plot = sample_plot();
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        let a = layout.area;
        let cursor_x = a.x + 0.37 * a.w;
        let cursor = overlay
            .lines
            .iter()
            .filter(|l| l.color == CURSOR)
            .collect::<Vec<_>>();
        assert_eq!(cursor.len(), 1);
        assert!((cursor[0].points[0][0] - cursor_x).abs() < 1e-3);
        for s in &plot.series {
            let dots: Vec<_> = overlay
                .lines
                .iter()
                .filter(|l| l.color == s.color && l.width == 6.5)
                .collect();
            assert_eq!(dots.len(), 1, "{}", s.name);
            let y = s.y_at(0.37).unwrap();
            let (y0, y1) = layout.y_range;
            let expected_py = a.y + a.h - ((y - y0) / (y1 - y0)) as f32 * a.h;
            assert!((dots[0].points[0][1] - expected_py).abs() < 1e-3);
        }
        // A cursor outside the x range draws nothing.
        let mut off = plot.clone();
        off.cursor_x = Some(3.0);
        let mut overlay = Overlay::default();
        off.draw(&mut overlay).unwrap();
        assert!(overlay.lines.iter().all(|l| l.color != CURSOR));
    }

    #[test]
    fn log_axis_has_decade_ticks_and_skips_non_positive_values() {
        let mut plot = Plot::new(Rect::new(0.0, 0.0, 640.0, 300.0), "Residual");
        plot.log_y = true;
        let pts = (0..30)
            .map(|k| [k as f64, 10f64.powf(-0.4 * k as f64)])
            .chain([[30.0, 0.0], [31.0, -1.0]]);
        plot.series = vec![Series::new("newton", [0.1, 0.2, 0.8, 1.0], pts.collect())];
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        let (lo, hi) = layout.y_range;
        assert!(
            (lo.log10() - (-12.0)).abs() < 1e-9 && (hi.log10()).abs() < 1e-9,
            "{lo} {hi}"
        );
        for t in &layout.y_ticks {
            let k = t.value.log10();
            assert!((k - k.round()).abs() < 1e-9, "{} is not a decade", t.value);
        }
        assert!(layout.y_ticks.iter().any(|t| t.label == "1"));
        assert!(all_points(&overlay).all(|p| p[0].is_finite() && p[1].is_finite()));
        plot.y_range = Some((0.0, 1.0));
        assert_eq!(plot.draw(&mut Overlay::default()).unwrap_err().exit_code(), 2);
    }

    #[test]
    fn bad_ranges_and_tiny_panels_are_input_errors() {
        let mut plot = sample_plot();
        plot.x_range = Some((1.0, 1.0));
        assert!(
            plot.draw(&mut Overlay::default())
                .unwrap_err()
                .to_string()
                .contains("x range")
        );
        let mut tiny = sample_plot();
        tiny.rect = Rect::new(0.0, 0.0, 300.0, 40.0);
        assert!(
            tiny.draw(&mut Overlay::default())
                .unwrap_err()
                .to_string()
                .contains("too small")
        );
        // Empty and constant data still give a valid plot.
        let mut empty = Plot::new(Rect::new(0.0, 0.0, 400.0, 200.0), "");
        assert!(empty.draw(&mut Overlay::default()).is_ok());
        empty.series = vec![Series::new("huge", [0.0; 4], vec![[0.0, -1e308], [1.0, 1e308]])];
        let err = empty.draw(&mut Overlay::default()).unwrap_err();
        assert!(err.to_string().contains("too wide"), "{err}");
        empty.series = vec![Series::new(
            "flat",
            [0.0, 0.0, 0.0, 1.0],
            vec![[0.0, 2.0], [1.0, 2.0]],
        )];
        let layout = empty.draw(&mut Overlay::default()).unwrap();
        assert!(layout.y_range.0 < 2.0 && layout.y_range.1 > 2.0);
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]
        #[test]
        fn any_data_gives_finite_output_inside_the_panel(
            raw in proptest::collection::vec(
                proptest::collection::vec((-1e6f64..1e6, 0u8..12), 0..40), 1..5),
            w in 200f32..1300.0,
            h in 120f32..500.0,
            log_y: bool,
            cursor in -0.5f64..1.5,
        ) {
            // Every 12th value on average is NaN or an infinity, to be skipped.
            let value = |v: f64, k: u8| match k { 0 => f64::NAN, 1 => f64::INFINITY, _ => v };
            let series: Vec<Series> = raw.iter().enumerate().map(|(i, pts)| {
                let points = pts.iter().enumerate()
                    .map(|(j, &(v, k))| [j as f64 / 39.0, value(v, k)])
                    .collect();
                Series::new(format!("s{i}"), [0.1 * i as f32, 0.2, 0.3, 1.0], points)
            }).collect();
            let mut plot = Plot::new(Rect::new(10.0, 20.0, w, h), "random");
            plot.x_label = "x".into();
            plot.y_label = "y".into();
            plot.log_y = log_y;
            plot.cursor_x = Some(cursor);
            plot.series = series;
            let mut overlay = Overlay::default();
            let layout = plot.draw(&mut overlay).unwrap();
            proptest::prop_assert_eq!(layout.legend_entries, plot.series.len());
            let r = plot.rect;
            for p in all_points(&overlay) {
                proptest::prop_assert!(p[0].is_finite() && p[1].is_finite());
                proptest::prop_assert!(p[0] >= r.x && p[0] <= r.x + r.w && p[1] >= r.y && p[1] <= r.y + r.h);
            }
            let a = layout.area;
            let n = overlay.lines.iter().filter(|l| l.width == CURVE_WIDTH).count();
            proptest::prop_assert_eq!(n, layout.curve_polylines);
            for l in overlay.lines.iter().filter(|l| l.width == CURVE_WIDTH) {
                for p in &l.points {
                    proptest::prop_assert!(p[0] >= a.x && p[0] <= a.x + a.w && p[1] >= a.y && p[1] <= a.y + a.h);
                }
            }
            proptest::prop_assert!(overlay.labels.iter().all(|l| l.pos.iter().all(|v| v.is_finite())));
        }
    }

    /// The text of every label of `overlay` lies inside `r` (measured with the label's own size).
    fn labels_inside(overlay: &Overlay, r: &Rect) -> bool {
        overlay.labels.iter().all(|l| {
            let [w, _] = measure(&l.text, l.size_px, l.weight);
            let x0 = match l.anchor {
                Anchor::TopLeft | Anchor::CenterLeft | Anchor::BottomLeft => l.pos[0],
                Anchor::TopCenter | Anchor::Center | Anchor::BottomCenter => l.pos[0] - w / 2.0,
                _ => l.pos[0] - w,
            };
            x0 >= r.x - 0.5 && x0 + w <= r.x + r.w + 0.5
        })
    }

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

    #[test]
    fn a_scaled_plot_draws_every_label_at_its_scaled_size() {
        for (scale, w, h) in [(0.25, 155.0, 76.0), (0.5, 311.0, 150.0), (1.5, 930.0, 420.0)] {
            let mut plot = sample_plot();
            plot.rect = Rect::new(3.0, 5.0, w, h);
            plot.scale = scale;
            let sz = plot.sizes();
            let mut overlay = Overlay::default();
            let layout = plot
                .draw(&mut overlay)
                .unwrap_or_else(|e| panic!("scale {scale}: {e}"));
            for l in &overlay.labels {
                assert!(l.size_px >= MIN_TEXT_PX, "{:?} at {} px", l.text, l.size_px);
                assert!(l.size_px <= sz.title + 1e-4, "{:?} at {} px", l.text, l.size_px);
            }
            let ticks = overlay.labels.iter().filter(|l| l.size_px == sz.tick).count();
            assert!(ticks >= layout.x_ticks.len() + layout.y_ticks.len());
            assert!(
                layout.x_ticks.len() >= 3 && layout.y_ticks.len() >= 2,
                "scale {scale}"
            );
            let curves = overlay.lines.iter().filter(|l| l.width == sz.curve_width).count();
            assert!(curves >= layout.curve_polylines, "scale {scale}");
            assert!(
                labels_inside(&overlay, &plot.rect),
                "scale {scale}: a label leaves the panel"
            );
        }
        // At 1.5 the tick labels are 1.5 times the design size.
        let mut big = sample_plot();
        big.scale = 1.5;
        let mut overlay = Overlay::default();
        big.draw(&mut overlay).unwrap();
        assert!(
            overlay
                .labels
                .iter()
                .any(|l| l.text == "slerp" && l.size_px == 18.0)
        );
        let mut bad = sample_plot();
        for scale in [0.0, -1.0, f32::NAN] {
            bad.scale = scale;
            assert_eq!(bad.draw(&mut Overlay::default()).unwrap_err().exit_code(), 2);
        }
    }

    #[test]
    fn a_title_too_wide_for_its_panel_shrinks_then_ends_in_an_ellipsis() {
        let mut plot = sample_plot();
        plot.rect = Rect::new(0.0, 0.0, 150.0, 120.0);
        plot.title = "Distance from the geodesic d(R(λ), SLERP(λ)) and much more".into();
        plot.legend = LegendPlacement::Hidden;
        plot.scale = 0.25;
        let mut overlay = Overlay::default();
        plot.draw(&mut overlay).unwrap();
        let title = overlay.labels.iter().find(|l| l.weight == Weight::Bold).unwrap();
        assert!(
            title.text.ends_with('…') && title.size_px >= MIN_TEXT_PX,
            "{title:?}"
        );
        assert!(labels_inside(&overlay, &plot.rect));
        // Slightly too wide: shrunk, kept whole.
        let (text, size) = fit_text("Angular speed", 16.0, Weight::Bold, 100.0);
        assert_eq!(text, "Angular speed");
        assert!(size < 16.0 && measure(&text, size, Weight::Bold)[0] <= 100.0);
    }

    #[test]
    fn a_short_axis_still_gets_two_labelled_ticks() {
        // The winding speed plot: two flat curves at 2.09 and 8.38 in a short panel. A target of
        // two intervals gives a step of 5, which only 5 itself fits; the step is refined to 2.
        let axis = linear_axis(None, Some((2.09, 8.38)), 2, true);
        let values: Vec<f64> = axis.ticks.iter().map(|t| t.0).collect();
        assert!(values.len() >= 2, "{values:?}");
        assert!(values.iter().all(|v| (axis.lo..=axis.hi).contains(v)));
        let explicit = linear_axis(Some((0.3, 0.9)), None, 2, false);
        assert!(explicit.ticks.len() >= 2, "{:?}", explicit.ticks);
    }

    #[test]
    fn the_first_series_is_drawn_last_so_it_lies_on_top() {
        let plot = sample_plot();
        let mut overlay = Overlay::default();
        plot.draw(&mut overlay).unwrap();
        let last_index = |color: Color, width: f32| {
            overlay
                .lines
                .iter()
                .rposition(|l| l.color == color && l.width == width)
                .unwrap()
        };
        let first_index = |color: Color, width: f32| {
            overlay
                .lines
                .iter()
                .position(|l| l.color == color && l.width == width)
                .unwrap()
        };
        let [a, b, c] = [0, 1, 2].map(|k| plot.series[k].color);
        // Curves: matrix, then euler, then slerp (ignoring the legend swatches, drawn later).
        assert!(first_index(a, CURVE_WIDTH) > last_index(b, CURVE_WIDTH));
        assert!(first_index(b, CURVE_WIDTH) > last_index(c, CURVE_WIDTH));
        // Cursor dots likewise.
        assert!(first_index(a, 6.5) > last_index(b, 6.5));
        // The legend keeps the listed order, top to bottom.
        let y = |name: &str| overlay.labels.iter().find(|l| l.text == name).unwrap().pos[1];
        assert!(y("slerp") < y("euler") && y("euler") < y("matrix"));
    }

    #[test]
    fn hidden_and_crowded_legends() {
        let mut plot = sample_plot();
        plot.legend = LegendPlacement::Hidden;
        let mut overlay = Overlay::default();
        let layout = plot.draw(&mut overlay).unwrap();
        assert_eq!((layout.legend, layout.legend_entries), (None, 0));
        assert!(overlay.labels.iter().all(|l| l.text != "slerp"));
        // A panel too narrow for the legend anywhere: Auto goes without it, Outside refuses.
        let mut narrow = sample_plot();
        narrow.rect = Rect::new(0.0, 0.0, 150.0, 200.0);
        narrow.series[0].name = "a rather long series name".into();
        let layout = narrow.draw(&mut Overlay::default()).unwrap();
        assert_eq!(layout.legend, None);
        narrow.legend = LegendPlacement::Outside;
        let err = narrow.draw(&mut Overlay::default()).unwrap_err();
        assert!(err.to_string().contains("too narrow for its legend"), "{err}");
    }

    #[test]
    fn dashes_alternate_along_the_path() {
        let runs = vec![vec![[0.0, 0.0], [30.0, 0.0], [30.0, 30.0]]];
        let dashes = dash_runs(&runs, 8.0, 5.0);
        // 60 px of path: dashes start at 0, 13, 26, 39, 52.
        assert_eq!(dashes.len(), 5);
        assert_eq!(dashes[0], vec![[0.0, 0.0], [8.0, 0.0]]);
        assert_eq!(dashes[2], vec![[26.0, 0.0], [30.0, 0.0], [30.0, 4.0]]);
        assert_eq!(dashes[4], vec![[30.0, 22.0], [30.0, 30.0]]);
    }
}
