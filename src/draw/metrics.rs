//! The metrics layout: a row of heat maps, one per metric, of the distance from R1 over a slice
//! of the angle-axis ball |w| <= pi (a viridis-like colour scale with its colour bar, contour
//! lines by marching squares, the ball's rim, R1 and R2 marked), and below them each metric
//! along the rotations exp(t n) about R1's axis for t from 0 to 360 degrees, with a cursor at the
//! frame's angle and a guide where the logarithm wraps (t = 180 degrees).
//!
//! The heat maps are overlay rectangles, one per cell, on whole-pixel boundaries (no seams).

use super::TextStyle;
use super::fit;
use super::header;
use super::identity::Identified;
use super::labels::{PointLabel, place_labels};
use super::plot::{LegendPlacement, Marker, Plot, Series, nice_step, ticks_in};
use super::style::{self, Sizes, with_alpha};
use super::text::{MIN_TEXT_PX, fit_text, fit_variant, measure};
use super::{Anchor, Color, DrawList, Overlay, Rect, Weight};
use crate::scene::metrics::MetricsScene;
use crate::so3::metrics::{BallSlice, Metric};
use crate::{Error, Result};

/// Control points of the colour scale at 0, 1/4, 1/2, 3/4, 1: matplotlib's viridis at those
/// points (perceptually uniform, readable in grey and by most colour-blind viewers), linearly
/// interpolated in sRGB in between.
pub const VIRIDIS: [[f32; 3]; 5] = [
    [0.267, 0.005, 0.329],
    [0.231, 0.322, 0.545],
    [0.129, 0.569, 0.549],
    [0.369, 0.788, 0.384],
    [0.992, 0.906, 0.145],
];

/// The colour of `t` in [0, 1] (clamped) on [`VIRIDIS`].
pub fn colormap(t: f64) -> Color {
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0) as f32
    } else {
        0.0
    };
    let x = t * (VIRIDIS.len() - 1) as f32;
    let i = (x.floor() as usize).min(VIRIDIS.len() - 2);
    let f = x - i as f32;
    let (a, b) = (VIRIDIS[i], VIRIDIS[i + 1]);
    [
        a[0] + (b[0] - a[0]) * f,
        a[1] + (b[1] - a[1]) * f,
        a[2] + (b[2] - a[2]) * f,
        1.0,
    ]
}

/// The colour of a metric in the sweep plot and its heat map's title: its registry colour.
pub fn metric_color(metric: Metric) -> Color {
    metric.identity().color
}

/// The name (the registry label) and formula of a metric.
pub fn metric_title(metric: Metric) -> (&'static str, &'static str) {
    let formula = match metric {
        Metric::Geodesic => "d_R = ‖log(R₁ᵀR)‖ = θ",
        Metric::Hyperbolic => "d_H = ‖log R − log R₁‖_F",
        Metric::Frobenius => "d_F = ‖R − R₁‖_F",
        Metric::Quaternion => "d_Q = min ‖q ∓ q₁‖",
        Metric::QuaternionLecture => "‖q − q₁‖, w ≥ 0",
    };
    (metric.identity().label, formula)
}

/// One contour segment in grid coordinates (column, row as fractional cell-centre indices).
pub type Segment = [[f64; 2]; 2];

/// The contour segments of level `level` over a grid of values at cell centres (`None` = no
/// value), by marching squares: for every square of four neighbouring centres that all have
/// values, the level's crossings of its edges (linear interpolation) joined in pairs; the
/// ambiguous saddles (two opposite corners above) are split by the mean of the four corners.
pub fn marching_squares(
    values: &dyn Fn(usize, usize) -> Option<f64>,
    cols: usize,
    rows: usize,
    level: f64,
) -> Vec<Segment> {
    let mut out = Vec::new();
    for r in 0..rows.saturating_sub(1) {
        for c in 0..cols.saturating_sub(1) {
            // Corners counter-clockwise from (c, r): 0 (c, r), 1 (c+1, r), 2 (c+1, r+1), 3 (c, r+1).
            let corners = [(c, r), (c + 1, r), (c + 1, r + 1), (c, r + 1)];
            let [Some(v0), Some(v1), Some(v2), Some(v3)] = corners.map(|(cc, rr)| values(cc, rr)) else {
                continue;
            };
            let v = [v0, v1, v2, v3];
            let above = v.map(|x| x >= level);
            if above.iter().all(|&a| a) || !above.iter().any(|&a| a) {
                continue;
            }
            let point = |edge: usize| -> [f64; 2] {
                let (a, b) = (edge, (edge + 1) % 4);
                let t = (level - v[a]) / (v[b] - v[a]);
                let t = if t.is_finite() { t.clamp(0.0, 1.0) } else { 0.5 };
                let (pa, pb) = (corners[a], corners[b]);
                [
                    pa.0 as f64 + t * (pb.0 as f64 - pa.0 as f64),
                    pa.1 as f64 + t * (pb.1 as f64 - pa.1 as f64),
                ]
            };
            // The edges whose ends differ, in order 0..4; edge e joins corner e and e + 1.
            let mut crossing = (0..4).filter(|&e| above[e] != above[(e + 1) % 4]);
            let (first, second) = (crossing.next(), crossing.next());
            if let (Some(a), Some(b), None) = (first, second, crossing.next()) {
                out.push([point(a), point(b)]);
            } else {
                // Saddle: corners 0 and 2 on one side, 1 and 3 on the other.
                let centre_above = v.iter().sum::<f64>() / 4.0 >= level;
                if centre_above == above[0] {
                    // 0 and 2 connect through the centre: cut off corners 1 and 3.
                    out.push([point(0), point(1)]);
                    out.push([point(2), point(3)]);
                } else {
                    out.push([point(3), point(0)]);
                    out.push([point(1), point(2)]);
                }
            }
        }
    }
    out
}

/// Joins contour segments that share end points (to 1e-6 of a cell) into polylines, so that
/// a contour is drawn as one continuous stroke; a closed contour's polyline ends where it
/// started.
pub fn join_segments(segments: &[Segment]) -> Vec<Vec<[f64; 2]>> {
    use std::collections::HashMap;
    let key = |p: &[f64; 2]| ((p[0] * 1e6).round() as i64, (p[1] * 1e6).round() as i64);
    let mut at: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for (i, seg) in segments.iter().enumerate() {
        for p in seg {
            at.entry(key(p)).or_default().push(i);
        }
    }
    let mut used = vec![false; segments.len()];
    // The unused segment touching `p`, and its other end.
    let next = |p: &[f64; 2], used: &mut [bool]| -> Option<[f64; 2]> {
        let k = key(p);
        let i = *at.get(&k)?.iter().find(|&&i| !used[i])?;
        used[i] = true;
        let [a, b] = segments[i];
        Some(if key(&a) == k { b } else { a })
    };
    let mut lines = Vec::new();
    for i in 0..segments.len() {
        if used[i] {
            continue;
        }
        used[i] = true;
        let [start, end] = segments[i];
        let mut line = std::collections::VecDeque::from(vec![start, end]);
        let mut tip = end;
        while let Some(p) = next(&tip, &mut used) {
            line.push_back(p);
            tip = p;
        }
        let mut tail = start;
        while let Some(p) = next(&tail, &mut used) {
            line.push_front(p);
            tail = p;
        }
        lines.push(line.into_iter().collect());
    }
    lines
}

/// Where the layout put a heat map, for tests.
#[derive(Clone, Debug, PartialEq)]
pub struct HeatMapLayout {
    /// The map's square in pixels (cell (row 0, col 0) at the bottom-left: v grows upwards).
    pub area: Rect,
    /// Cells drawn (those inside the ball).
    pub cells: usize,
    /// Contour segments drawn.
    pub contour_segments: usize,
    /// The colour bar's range.
    pub max: f64,
}

/// The smallest image (width, height) the metrics layout fits in.
pub const MIN_SIZE: (u32, u32) = (616, 350);

/// Frame `index` of the metrics picture at `width` x `height`. Errors when the image is
/// smaller than [`MIN_SIZE`] or the scene was computed without its images.
pub fn draw_frame(scene: &MetricsScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    check_frame(scene, width, height)?;
    fit::or_smallest_size("the metrics layout", width, height, |w, h| {
        check_frame(scene, w, h)?;
        lay_out_frame(scene, index, w, h)
    })
}

/// Refuses an image smaller than [`MIN_SIZE`] and a scene computed without its images.
fn check_frame(scene: &MetricsScene, width: u32, height: u32) -> Result<()> {
    if width < MIN_SIZE.0 || height < MIN_SIZE.1 {
        return Err(Error::input(format!(
            "--size {width}x{height} is too small for the metrics layout: give at least {}x{}",
            MIN_SIZE.0, MIN_SIZE.1
        )));
    }
    if scene.slices.is_empty() || scene.sweep.is_empty() {
        return Err(Error::input(
            "the metrics scene was computed for --data-only; it has no slices to draw",
        ));
    }
    Ok(())
}

/// [`draw_frame`] past its checks, without the size search.
fn lay_out_frame(scene: &MetricsScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    let s = Sizes::for_height(height);
    let (w, h) = (width as f32, height as f32);
    let small = s.small.max(10.0);
    let mut list = DrawList::new(width, height, style::BACKGROUND);
    let title = "Metrics on SO(3): distance from R₁";
    let summary = scene
        .distances
        .iter()
        .map(|(m, d)| format!("{} {d:.3}", metric_title(*m).0))
        .collect::<Vec<_>>()
        .join("   ");
    let summary = format!(
        "d(R₁, R₂): {summary}   (θ = {:.1}°)",
        scene.distances[0].1.to_degrees()
    );
    // The summary sits right of the title when both fit, else on a second line.
    let summary_style = TextStyle::regular(small, style::MUTED_INK);
    let header_h = header::draw(&mut list, title, &summary, summary_style, &s).height;

    let n = scene.slices.len();
    let grid = map_grid(n, w, h, header_h, &s);
    // One picture has no cursor; an animation moves it along the sweep.
    let t = (scene.frame_count > 1).then(|| scene.sweep_angle(index));
    for (k, slice) in scene.slices.iter().enumerate() {
        heat_map_panel(
            &mut list.overlay,
            scene,
            slice,
            grid.panel(k, n, w, header_h, &s),
            t,
            &s,
        )?;
    }
    let maps_h = grid.rows as f32 * grid.panel_h + (grid.rows - 1) as f32 * s.margin;
    let plot_rect = Rect::new(
        s.margin,
        header_h + maps_h + s.margin,
        w - 2.0 * s.margin,
        h - header_h - maps_h - 2.0 * s.margin,
    );
    sweep_plot(scene, t, plot_rect, s.scale).draw(&mut list.overlay)?;
    Ok(list)
}

/// How the heat maps are arranged: `cols` per row (the last row centred), `rows` rows of
/// panels `panel_w` x `panel_h`.
struct MapGrid {
    cols: usize,
    rows: usize,
    panel_w: f32,
    panel_h: f32,
}

impl MapGrid {
    /// The rectangle of panel `k` of `n`.
    fn panel(&self, k: usize, n: usize, w: f32, header_h: f32, s: &Sizes) -> Rect {
        let (row, col) = (k / self.cols, k % self.cols);
        let in_row = (n - row * self.cols).min(self.cols) as f32;
        let row_w = in_row * self.panel_w + (in_row - 1.0) * s.margin;
        Rect::new(
            (w - row_w) * 0.5 + col as f32 * (self.panel_w + s.margin),
            header_h + row as f32 * (self.panel_h + s.margin),
            self.panel_w,
            self.panel_h,
        )
    }
}

/// The heat maps' grid on a `w` x `h` image under a `header_h` header. At least 1.5 times as wide
/// as tall: all `n` in one row, at most 52 % of the height and no taller than its square map
/// needs, leaving the sweep plot 170 px. Narrower (4:3, square, portrait): the number of columns that gives the largest map,
/// the maps taking at most 62 % of the height below the header.
fn map_grid(n: usize, w: f32, h: f32, header_h: f32, s: &Sizes) -> MapGrid {
    // What a panel needs besides its square map: titles, tick labels, axis label, colour bar.
    let m = HeatMapMetrics::new(s);
    let one_row = |cols: usize, rows: usize, budget: f32| {
        let panel_w = (w - s.margin * (cols as f32 + 1.0)) / cols as f32;
        let panel_h = ((budget - (rows - 1) as f32 * s.margin) / rows as f32)
            .min(panel_w - m.beside + m.above + m.below);
        MapGrid {
            cols,
            rows,
            panel_w,
            panel_h,
        }
    };
    if w >= 1.5 * h {
        return one_row(n, 1, (h * 0.52).min(h - header_h - 2.0 * s.margin - 170.0));
    }
    let budget = (h - header_h - s.margin) * 0.62;
    (1..=n)
        .map(|cols| one_row(cols, n.div_ceil(cols), budget))
        .max_by(|a, b| {
            let side = |g: &MapGrid| (g.panel_w - m.beside).min(g.panel_h - m.above - m.below);
            side(a).total_cmp(&side(b))
        })
        .expect("at least one heat map")
}

/// Sweep angles (degrees) closer than this put the R1 and R2 markers' labels into one (24 degrees
/// is 1/15 of the axis, more than "R₁" is wide on the narrowest plot the layout allows).
pub const MERGE_MARKERS_DEG: f64 = 24.0;

/// The sweep plot: every metric against t in degrees, a cursor at `t` if given.
fn sweep_plot(scene: &MetricsScene, t: Option<f64>, rect: Rect, scale: f32) -> Plot {
    let theta1 = crate::so3::angle(&scene.from).to_degrees();
    let n = scene.sweep_axis;
    let mut plot = Plot::new(
        rect,
        format!(
            "Distance from R₁ to exp(t n), n = ({:.2}, {:.2}, {:.2}) the axis of R₁",
            n.x, n.y, n.z
        ),
    );
    plot.scale = scale;
    let full = "t (degrees); past 180° the logarithm wraps to the far side of the ball";
    let axis_px = crate::draw::plot::PlotSizes::for_scale(scale).axis_label;
    plot.x_label = if measure(full, axis_px, Weight::Regular)[0] <= rect.w * 0.8 {
        full
    } else {
        "t (degrees); log wraps past 180°"
    }
    .into();
    plot.y_label = "distance".into();
    plot.x_range = Some((0.0, 360.0));
    plot.legend = LegendPlacement::Outside;
    let ymax = scene
        .sweep
        .iter()
        .flat_map(|p| p.distances)
        .fold(0.0f64, f64::max);
    for (m, metric) in Metric::all().iter().enumerate() {
        let points = break_jumps(scene.sweep.iter().map(|p| [p.angle.to_degrees(), p.distances[m]]));
        let (name, _) = metric_title(*metric);
        let series = Series::new(name, metric_color(*metric), points);
        plot.series.push(if *metric == Metric::QuaternionLecture {
            series.dashed()
        } else {
            series
        });
    }
    plot.series.push(
        Series::new(
            "t = 180°: log wraps",
            style::MUTED_INK,
            vec![[180.0, 0.0], [180.0, ymax * 1.02]],
        )
        .dashed(),
    );
    let r1_marker = plot.markers.len();
    plot.markers.push(Marker {
        at: [theta1, 0.0],
        color: style::INK,
        label: Some("R₁".into()),
    });
    // R2 is on the sweep when its angle-axis vector is parallel to n.
    let w2 = crate::so3::log(&scene.to);
    if w2.cross(&n).norm() < 1e-9 {
        let t2 = if w2.dot(&n) >= 0.0 {
            w2.norm()
        } else {
            std::f64::consts::TAU - w2.norm()
        };
        let d = Metric::Geodesic.distance(&scene.from, &scene.to);
        // Labels of markers closer than MERGE_MARKERS_DEG would overprint ("RR₂"): one label
        // names both dots.
        let close = (t2.to_degrees() - theta1).abs() < MERGE_MARKERS_DEG;
        if close {
            plot.markers[r1_marker].label = Some("R₁, R₂".into());
        }
        plot.markers.push(Marker {
            at: [t2.to_degrees(), d],
            color: metric_color(Metric::Geodesic),
            label: (!close).then(|| "R₂".into()),
        });
    }
    plot.cursor_x = t.map(f64::to_degrees);
    plot
}

/// The sweep's (degrees, distance) points with a NaN point (which breaks the drawn curve)
/// wherever the distance jumps: by more than 2 sqrt(2) times the step in t (radians) between
/// neighbours, twice the steepest slope any of the metrics has where it is continuous.
fn break_jumps(points: impl Iterator<Item = [f64; 2]>) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for p in points {
        if let Some(q) = out.last()
            && (p[1] - q[1]).abs() > 2.0 * std::f64::consts::SQRT_2 * (p[0] - q[0]).abs().to_radians()
        {
            out.push([f64::NAN, f64::NAN]);
        }
        out.push(p);
    }
    out
}

/// The fixed parts of a heat map panel around its square map, in pixels.
struct HeatMapMetrics {
    /// From the panel's top to the map's: padding, name, formula, v label, half a tick label.
    above: f32,
    /// From the map's bottom to the panel's: u tick labels, u label, colour bar, its ticks, the
    /// note line, padding.
    below: f32,
    /// The panel's width less the map's: padding both sides and the v tick labels.
    beside: f32,
    y_tick_w: f32,
    bar_h: f32,
}

impl HeatMapMetrics {
    fn new(s: &Sizes) -> Self {
        let (heading, small) = (s.heading.max(11.5), s.small.max(10.0));
        let tick = (12.0 * s.scale).max(MIN_TEXT_PX);
        let pad = 6.0 * s.scale.max(0.6);
        let y_tick_w = measure("−π", tick, Weight::Regular)[0] + 7.0;
        let bar_h = (8.0 * s.scale).max(5.0);
        // The v label sits under the formula; the map's top under it, with room for half of the
        // top tick label, which is centred on the map's top edge.
        let v_label = pad + heading + small + 6.0 * s.scale.max(0.6);
        HeatMapMetrics {
            above: v_label + tick + 4.0 + 0.5 * tick,
            below: tick + small + 11.0 + bar_h + tick + 4.0 + tick + 2.0 + pad,
            beside: 2.0 * pad + y_tick_w,
            y_tick_w,
            bar_h,
        }
    }
}

/// One heat map with its title, axes, colour bar, contours and marks.
fn heat_map_panel(
    o: &mut Overlay,
    scene: &MetricsScene,
    slice: &BallSlice,
    rect: Rect,
    t: Option<f64>,
    s: &Sizes,
) -> Result<HeatMapLayout> {
    let heading = s.heading.max(11.5);
    let small = s.small.max(10.0);
    let tick = (12.0 * s.scale).max(MIN_TEXT_PX);
    o.rects.push((rect, style::PANEL_BACKGROUND));
    let (name, formula) = metric_title(slice.metric);
    let pad = 6.0 * s.scale.max(0.6);
    let opened = o.open(format!("heat map {name}"), rect);
    let (name, name_px) = fit_text(name, heading, Weight::Bold, rect.w - 2.0 * pad, MIN_TEXT_PX);
    o.text(
        name,
        [rect.x + rect.w * 0.5, rect.y + pad],
        TextStyle::bold(name_px, slice.metric.identity().ink()).anchored(Anchor::TopCenter),
    );
    let (formula, formula_px) = fit_text(formula, small, Weight::Regular, rect.w - 2.0 * pad, MIN_TEXT_PX);
    o.text(
        formula,
        [rect.x + rect.w * 0.5, rect.y + pad + heading + 2.0],
        TextStyle::regular(formula_px, style::MUTED_INK).anchored(Anchor::TopCenter),
    );
    let m = HeatMapMetrics::new(s);
    let v_label_y = rect.y + pad + heading + small + 6.0 * s.scale.max(0.6);
    let top = rect.y + m.above;
    let y_tick_w = m.y_tick_w;
    let bar_h = m.bar_h;
    let avail_w = rect.w - m.beside;
    let avail_h = rect.h - m.above - m.below;
    let side = avail_w.min(avail_h).floor();
    if side < 24.0 {
        return Err(Error::input(format!(
            "the metrics heat maps would be {side:.0} px wide; give a larger --size"
        )));
    }
    let x0 = (rect.x + pad + y_tick_w + (avail_w - side) * 0.5).round();
    let y0 = top.round();
    let area = Rect::new(x0, y0, side, side);
    let res = slice.resolution;
    let max = colour_max(scene, slice);
    // Cells on whole-pixel boundaries; row 0 (v = -pi) at the bottom.
    let edge = |i: usize| (side * i as f32 / res as f32).round();
    let mut cells = 0;
    for row in 0..res {
        for col in 0..res {
            if let Some(d) = slice.at(row, col) {
                let (xa, xb) = (x0 + edge(col), x0 + edge(col + 1));
                let (ya, yb) = (y0 + side - edge(row + 1), y0 + side - edge(row));
                o.rects
                    .push((Rect::new(xa, ya, xb - xa, yb - ya), colormap(d / max)));
                cells += 1;
            }
        }
    }
    // Grid coordinates (col, row) of cell centres -> pixels.
    let to_px = |g: [f64; 2]| -> [f32; 2] {
        let cell = side / res as f32;
        [
            x0 + (g[0] as f32 + 0.5) * cell,
            y0 + side - (g[1] as f32 + 0.5) * cell,
        ]
    };
    let step = nice_step(max, 5);
    let levels = ticks_in(step, max - 1e-9 * max, step);
    let mut contour_segments = 0;
    for level in &levels {
        let segments = marching_squares(&|c, r| slice.at(r, c), res, res, *level);
        contour_segments += segments.len();
        for line in join_segments(&segments) {
            o.line(line.into_iter().map(to_px).collect(), 1.2, [1.0, 1.0, 1.0, 0.8]);
        }
    }
    // The ball's rim |w| = pi.
    let pi = std::f64::consts::PI;
    let plane_px = |u: f64, v: f64| -> [f32; 2] {
        [
            x0 + ((u + pi) / (2.0 * pi)) as f32 * side,
            y0 + side - ((v + pi) / (2.0 * pi)) as f32 * side,
        ]
    };
    let rim: Vec<[f32; 2]> = (0..=128)
        .map(|k| {
            let a = std::f64::consts::TAU * k as f64 / 128.0;
            plane_px(pi * a.cos(), pi * a.sin())
        })
        .collect();
    o.line(rim, 1.5, style::INK);
    // Axes: ticks at -pi, 0, pi.
    let (u_name, v_name) = plane_axis_names(scene);
    for (value, label) in [(-pi, "−π"), (0.0, "0"), (pi, "π")] {
        let [x, _] = plane_px(value, 0.0);
        o.line(vec![[x, y0 + side], [x, y0 + side + 4.0]], 1.0, style::MUTED_INK);
        // Labels keep clear of their tick marks and of each other at the (-pi, -pi) corner.
        o.text(
            label,
            [x, y0 + side + 6.0],
            TextStyle::regular(tick, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
        let [_, y] = plane_px(0.0, value);
        o.line(vec![[x0 - 4.0, y], [x0, y]], 1.0, style::MUTED_INK);
        // The lowest v label sits above its line, clear of the u labels at the corner.
        let anchor = if value < 0.0 {
            Anchor::BottomRight
        } else {
            Anchor::CenterRight
        };
        o.text(
            label,
            [x0 - 7.0, y],
            TextStyle::regular(tick, style::MUTED_INK).anchored(anchor),
        );
    }
    let u_label: Vec<String> = u_name.iter().map(|n| format!("{n} (rad) →")).collect();
    let (u_label, u_px) = fit_variant(&u_label, small, Weight::Regular, rect.w - 8.0, MIN_TEXT_PX);
    o.text(
        u_label,
        [x0 + side * 0.5, y0 + side + tick + 6.0],
        TextStyle::regular(u_px, style::INK).anchored(Anchor::TopCenter),
    );
    let v_label: Vec<String> = v_name.iter().map(|n| format!("↑ {n}")).collect();
    let (v_label, v_px) = fit_variant(
        &v_label,
        tick,
        Weight::Regular,
        rect.x + rect.w - 4.0 - (x0 - y_tick_w),
        MIN_TEXT_PX,
    );
    o.text(
        v_label,
        [x0 - y_tick_w, v_label_y],
        TextStyle::regular(v_px, style::INK),
    );
    // Marks: R1, R2 (projected when off the plane) and the swept rotation.
    // A dot for each mark; the labels (on light boxes, so that they read on any colour of the map)
    // are placed together so that they never overprint, even where R1 and R2 are close.
    let mark =
        |o: &mut Overlay, w: &nalgebra::Vector3<f64>, label: &str, color: Color| -> Option<PointLabel> {
            let (u, v) = scene.plane_coordinates(w);
            let p = plane_px(u, v);
            let in_plane = scene.off_plane(w) < 1e-6;
            o.line(
                vec![[p[0] - 0.25, p[1]], [p[0] + 0.25, p[1]]],
                9.0,
                [1.0, 1.0, 1.0, 1.0],
            );
            o.line(
                vec![[p[0] - 0.25, p[1]], [p[0] + 0.25, p[1]]],
                6.0,
                if in_plane { color } else { with_alpha(color, 0.5) },
            );
            (!label.is_empty()).then(|| PointLabel {
                anchor: p,
                text: if in_plane {
                    label.to_string()
                } else {
                    format!("{label}′")
                },
                color: style::INK,
            })
        };
    let w1 = crate::so3::log(&scene.from);
    let w2 = crate::so3::log(&scene.to);
    if let Some(t) = t {
        mark(o, &scene.swept_vector(t), "", [0.85, 0.1, 0.1, 1.0]);
    }
    let labels = [mark(o, &w1, "R₁", style::INK), mark(o, &w2, "R₂", style::INK)];
    let centre = [area.x + side * 0.5, area.y + side * 0.5];
    place_labels(o, &area, centre, labels.into_iter().flatten().collect(), small);
    // Colour bar under the axis label, its unit right of it.
    let bar_y = y0 + side + tick + small + 11.0;
    let unit = bar_unit(slice.metric);
    let unit_w = measure(unit, tick, Weight::Regular)[0];
    // The last tick label is centred on the bar's end: the unit starts past its right half.
    let ticks = bar_ticks(slice.metric, max);
    let last_half = ticks
        .last()
        .map_or(0.0, |(_, l)| measure(l, tick, Weight::Regular)[0] * 0.5);
    let bar_w = (side - unit_w - last_half - 6.0).max(side * 0.5);
    let segments = 48;
    for k in 0..segments {
        let xa = (x0 + bar_w * k as f32 / segments as f32).round();
        let xb = (x0 + bar_w * (k + 1) as f32 / segments as f32).round();
        o.rects.push((
            Rect::new(xa, bar_y, xb - xa, bar_h),
            colormap((k as f64 + 0.5) / segments as f64),
        ));
    }
    o.text(
        unit,
        [x0 + bar_w + last_half + 4.0, bar_y + bar_h * 0.5],
        TextStyle::regular(tick, style::MUTED_INK).anchored(Anchor::CenterLeft),
    );
    // The tick labels that keep 4 px apart, from the left; the last one always (it replaces
    // the one before it where they would touch).
    let mut shown: Vec<(f32, String, f32)> = Vec::new();
    let count = ticks.len();
    for (k, (v, label)) in ticks.into_iter().enumerate() {
        let x = x0 + bar_w * (v / max) as f32;
        let half_w = measure(&label, tick, Weight::Regular)[0] * 0.5;
        match shown.last() {
            Some((px, _, pw)) if x - half_w < px + pw + 4.0 => {
                if k + 1 == count && shown.len() > 1 {
                    shown.pop();
                    shown.push((x, label, half_w));
                }
            }
            _ => shown.push((x, label, half_w)),
        }
    }
    for (x, label, _) in shown {
        o.text(
            label,
            [x, bar_y + bar_h + 1.0],
            TextStyle::regular(tick, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
    // What the marks mean, where there is room below the colour bar.
    let mut notes = Vec::new();
    if slice.metric == Metric::Hyperbolic {
        // d_H = sqrt(2) |w - w1| is sqrt(2) times an angle in radians; from R1 = I it is
        // sqrt(2) d_R (the slide's "similar to Riemannian").
        notes.push(if crate::so3::angle(&scene.from) < 1e-9 {
            "R₁ = I: d_H = √2 d_R"
        } else {
            "d_H = √2 × an angle in rad"
        });
    }
    if t.is_some() {
        notes.push("red: exp(t n) at the cursor");
    }
    if scene.off_plane(&w1) >= 1e-6 || scene.off_plane(&w2) >= 1e-6 {
        notes.push("′: projected onto the slice");
    }
    let note_y = bar_y + bar_h + tick + 4.0;
    if !notes.is_empty() && note_y + tick <= rect.y + rect.h - 2.0 {
        // All the notes where they fit, else the first ones (the unit note leads).
        let variants: Vec<String> = (0..notes.len()).rev().map(|n| notes[..=n].join("   ")).collect();
        let (note, size) = fit_variant(&variants, tick, Weight::Regular, rect.w - 8.0, MIN_TEXT_PX);
        o.text(
            note,
            [rect.x + rect.w * 0.5, note_y],
            TextStyle::regular(size, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
    o.close(opened);
    Ok(HeatMapLayout {
        area,
        cells,
        contour_segments,
        max,
    })
}

/// The top of a heat map's colour scale: for d_R its supremum pi and for d_H its supremum over
/// the ball, sqrt(2) (pi + |log R1|) (so that the bar's pi marks sit where they belong; the
/// sampled cells stop a little short of them), for the chords the slice's largest value.
fn colour_max(scene: &MetricsScene, slice: &BallSlice) -> f64 {
    use std::f64::consts::{PI, SQRT_2};
    match slice.metric {
        Metric::Geodesic => PI,
        Metric::Hyperbolic => SQRT_2 * (PI + crate::so3::log(&scene.from).norm()),
        _ => slice.max().max(1e-12),
    }
}

/// The unit written beside a heat map's colour bar: radians for d_R, sqrt(2) radians for d_H
/// (sqrt(2) |w - w1| with angle-axis vectors in radians), none for the chords.
pub fn bar_unit(metric: Metric) -> &'static str {
    match metric {
        Metric::Geodesic => "rad",
        Metric::Hyperbolic => "√2·rad",
        Metric::Frobenius | Metric::Quaternion | Metric::QuaternionLecture => "no unit",
    }
}

/// The colour bar's ticks of `metric` over [0, `max`]: d_R at 0, π/2 and π (its whole range);
/// d_H at 1-2-5 values and at √2 π and 2√2 π (the half turn and a full turn of the angle-axis
/// distance), numbers too close to those left out; the chords at 1-2-5 values.
pub fn bar_ticks(metric: Metric, max: f64) -> Vec<(f64, String)> {
    use std::f64::consts::{PI, SQRT_2};
    let step = nice_step(max, 3);
    let numbers = || {
        ticks_in(0.0, max, step)
            .into_iter()
            .map(|v| (v, super::plot::format_tick(v, step)))
    };
    match metric {
        Metric::Geodesic => [(0.0, "0"), (PI / 2.0, "π/2"), (PI, "π")]
            .into_iter()
            .filter(|(v, _)| *v <= max * (1.0 + 1e-9))
            .map(|(v, l)| (v, l.to_string()))
            .collect(),
        Metric::Hyperbolic => {
            let marks: Vec<(f64, String)> = [(SQRT_2 * PI, "√2π"), (2.0 * SQRT_2 * PI, "2√2π")]
                .into_iter()
                .filter(|(v, _)| *v <= max * (1.0 + 1e-9))
                .map(|(v, l)| (v, l.to_string()))
                .collect();
            let mut ticks: Vec<(f64, String)> = numbers()
                .filter(|(v, _)| marks.iter().all(|(m, _)| (v - m).abs() > 0.15 * max))
                .collect();
            ticks.extend(marks);
            ticks.sort_by(|a, b| a.0.total_cmp(&b.0));
            ticks
        }
        _ => numbers().collect(),
    }
}

/// The names of the slice's plane coordinates (u, v), each as wordings from the most explicit to
/// the shortest: the coordinate axes' names, or for a spanned plane the projections ω·u, ω·v
/// with the vectors written out.
fn plane_axis_names(scene: &MetricsScene) -> (Vec<String>, Vec<String>) {
    use crate::so3::metrics::BallPlane;
    let named = |a: &str, b: &str| (vec![a.to_string()], vec![b.to_string()]);
    match scene.plane {
        BallPlane::Xy => named("ω_x", "ω_y"),
        BallPlane::Yz => named("ω_y", "ω_z"),
        BallPlane::Zx => named("ω_z", "ω_x"),
        BallPlane::Spanned { u, v } => {
            let vector = |n: &str, a: nalgebra::Vector3<f64>| {
                vec![
                    format!("ω·{n}, {n} = ({:.2}, {:.2}, {:.2})", a.x, a.y, a.z),
                    format!("ω·{n}"),
                ]
            };
            (vector("u", u), vector("v", v))
        }
    }
}
