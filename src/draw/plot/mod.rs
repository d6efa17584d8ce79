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
//!
//! [`Plot::draw`] is [`Plot::layout`] (a pure function of the plot that returns a [`PlotLayout`])
//! then painting:
//!
//! | file | content |
//! |------|---------|
//! | [`ticks`] | nice steps, tick labels, linear and log axes |
//! | [`sizes`] | design sizes, their scaling and legibility floors ([`PlotSizes`]) |
//! | [`clip`](mod@clip) | clipping segments and series to a rectangle, dashing |
//! | [`layout`](mod@layout) | where the title, labels, area, ticks, legend and curves go |
//! | [`paint`] | emitting a layout as rectangles, lines and labels |
//! | [`range`] | y ranges with a zero baseline, a minimum span, isolated peaks clipped and named |

pub mod clip;
pub mod layout;
pub mod paint;
pub mod range;
pub mod sizes;
pub mod ticks;

pub use layout::{PlacedText, PlotLayout, Tick};
pub use paint::CURSOR;
pub use sizes::{AXIS_LABEL_PX, CURVE_WIDTH, DASH, MIN_CURVE_PX, MIN_LINE_PX, PlotSizes, TICK_PX, TITLE_PX};
pub use ticks::{format_decade, format_tick, nice_ceil, nice_step, ticks_in};

use super::{Color, Overlay, Rect};
use crate::Result;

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
    /// Shorter wordings of the title, tried in order when it does not fit the panel (before it
    /// is cut with an ellipsis).
    pub short_titles: Vec<String>,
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
            short_titles: Vec::new(),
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

impl Plot {
    /// The pixel sizes this plot is drawn with: [`PlotSizes::for_scale`] of its `scale`.
    pub fn sizes(&self) -> PlotSizes {
        PlotSizes::for_scale(self.scale)
    }

    /// Where everything of the plot goes, without drawing it: a pure function of the plot.
    /// Errors ([`crate::Error::Input`]): a scale that is not positive and finite, an explicit
    /// range that is not finite with min < max (or not positive on a log axis), or a panel too
    /// small for its labels.
    pub fn layout(&self) -> Result<PlotLayout> {
        layout::layout(self)
    }

    /// The least height this plot needs at its width: its title, labels and tick labels plus the
    /// smallest plot area. A layout gives a plot at least this much or fails.
    pub fn min_height(&self) -> f32 {
        let bands = layout::vertical_bands(self, &self.sizes());
        bands.above + bands.below + layout::MIN_AREA_SIDE
    }

    /// Appends the plot to `overlay` ([`Plot::layout`], then painting) and returns where things
    /// went. Series are drawn in reverse order, so the first listed series lies on top (give the
    /// reference curve first); the legend lists them in order. Errors as [`Plot::layout`].
    pub fn draw(&self, overlay: &mut Overlay) -> Result<PlotLayout> {
        let layout = self.layout()?;
        paint::paint(self, &layout, overlay);
        Ok(layout)
    }
}

#[cfg(test)]
mod tests {
    use super::clip::segment_hits;
    use super::*;
    use crate::draw::text::{MIN_TEXT_PX, fit_text, measure};
    use crate::draw::{Anchor, Weight};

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
    fn a_scaled_plot_draws_every_label_at_its_scaled_size() {
        for (scale, w, h) in [(0.25, 155.0, 90.0), (0.5, 311.0, 150.0), (1.5, 930.0, 420.0)] {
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
        let (text, size) = fit_text("Angular speed", 16.0, Weight::Bold, 100.0, MIN_TEXT_PX);
        assert_eq!(text, "Angular speed");
        assert!(size < 16.0 && measure(&text, size, Weight::Bold)[0] <= 100.0);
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
}
