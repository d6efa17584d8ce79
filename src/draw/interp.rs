//! The interpolation comparison layout (also used by the winding animation), in the views
//! `--views` chooses ([`View`]): a row of 3D panels, one per method (the sphere view), the views
//! every method shares (the angle-axis ball, [`ball`], and the quaternion double cover,
//! [`quaternion`]) beside or under them, and below plots against l with a cursor at the current
//! l: every method's angular speed, its distance off SLERP's path (as a set) and its lag behind
//! or ahead of SLERP along it (winding: the angle turned and the distances to R1 and R2).
//!
//! Each method panel shows the unit sphere, the start and end frames ghosted, the trails of the
//! three axis tips so far, an asymmetric body and the moving frame triad.
//!
//! | file | content |
//! |------|---------|
//! | [`views`] | the views and their names on the command line |
//! | [`ball`] | the angle-axis ball: paths log R(l), surface passages at antipodal points |
//! | [`quaternion`] | the double cover: q and -q on S^3 in a stereographic chart, SLERP's arcs, the sign choice |

pub mod ball;
pub mod quaternion;
pub mod views;

use super::TextStyle;
use super::fit;
use super::header;
use super::identity::Identified;
use super::labels::push_clear;
use super::plot::range::y_range;
use super::plot::{LegendPlacement, Plot, Series};
use super::primitives::{oriented_body, sphere, triad};
use super::sphere_view::{sphere_camera, unit_sphere_backdrop};
use super::style::{self, Sizes, lighten};
use super::text::{MIN_TEXT_PX, fit_variant};
use super::{AXIS_COLORS, Anchor, Color, DrawList, Rect, Scene3d, Tube, Weight};
use crate::Result;
use crate::scene::interp::dense::Sample;
use crate::scene::interp::{InterpFrame, InterpScene, MethodCurve, MethodState};
use crate::so3::interp::Method;
use nalgebra::{Matrix3, Point3, Rotation3};
use quaternion::Chart;
pub use views::View;

fn to_f32(r: &Rotation3<f64>) -> Matrix3<f32> {
    r.matrix().map(|v| v as f32)
}

/// Everything frame `index` of `scene` shows, at `width` x `height`, in the default views
/// ([`View::DEFAULT`]: the method panels and the angle-axis ball).
///
/// Errors ([`crate::Error::Input`]) when the image is too small for the layout, naming the
/// smallest `--size` of the same shape that fits ([`fit::too_small`]).
pub fn draw_frame(scene: &InterpScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    draw_frame_in(scene, &View::DEFAULT, index, width, height)
}

/// [`draw_frame`] in the given `views` (at least one; each at most once).
pub fn draw_frame_in(
    scene: &InterpScene,
    views: &[View],
    index: usize,
    width: u32,
    height: u32,
) -> Result<DrawList> {
    let chart = views.contains(&View::Quaternion).then(|| Chart::new(scene));
    draw_frame_with_chart(scene, views, chart.as_ref(), index, width, height)
}

/// [`draw_frame_in`] with the quaternion view's chart made beforehand ([`Chart::new`] of the
/// scene; None without that view), as an animation does once for all its frames.
pub fn draw_frame_with_chart(
    scene: &InterpScene,
    views: &[View],
    chart: Option<&Chart>,
    index: usize,
    width: u32,
    height: u32,
) -> Result<DrawList> {
    let names: Vec<&str> = views.iter().map(View::name).collect();
    let layout = match scene.curves.len() {
        _ if is_winding(scene) => "the winding animation".to_owned(),
        1 => "the interp comparison of one method".to_owned(),
        n => format!("the interp comparison of {n} methods"),
    } + &format!(" in the views {}", names.join(","));
    fit::or_smallest_size(&layout, width, height, |w, h| {
        lay_out_frame(scene, views, chart, index, w, h)
    })
}

/// Whether `scene` is the winding animation (it has the winding method).
fn is_winding(scene: &InterpScene) -> bool {
    scene
        .curves
        .iter()
        .any(|c| matches!(c.method, Method::Winding { .. }))
}

/// The smallest width and height of a method's panel, in pixels, and the smallest height of its
/// 3D view: less shows no sphere worth reading (a 320x180 comparison of five methods is 60x81 px
/// with a sphere of about 20).
const MIN_PANEL_HEIGHT: f32 = 48.0;
const MIN_PANEL_VIEW: f32 = 16.0;

/// The smallest side of a shared view's 3D viewport (the ball, the quaternions), in pixels.
const MIN_VIEW_SIDE: f32 = 40.0;

/// Where a frame's parts go: the method panels (the sphere view), the shared views (ball,
/// quaternions) and the plots.
struct FrameLayout {
    panels: Vec<Rect>,
    views: Vec<Rect>,
    plots: Vec<Rect>,
}

/// What a frame's layout must make room for.
struct Parts {
    /// The number of methods, and whether each gets its sphere panel.
    methods: usize,
    spheres: bool,
    /// The number of shared views (ball, quaternions).
    shared: usize,
    /// The number of plots in the row at the bottom.
    plots: usize,
    /// The height of a method panel's title and info strips, and of a shared view's.
    panel_strips: f32,
    view_strips: f32,
}

/// The frame's layout below the header (`top`), a pure function of the size. Two arrangements:
///
/// - beside (landscape, w >= 1.25 h, with the sphere view and a shared view): the shared views
///   stacked in a column on the right, as tall as the image allows and at most 30 % of its
///   width; the method panels and the plots under them on the left;
/// - stacked (otherwise): the method panels in a row, the shared views in a row under them, the
///   plots at the bottom.
///
/// Every 3D viewport is about square (a panel is its strips plus a viewport as tall as it is
/// wide, or less where the height runs out); the plots keep at least `plots_min_h(plot width)`,
/// the height their labels need.
fn frame_layout(
    width: f32,
    height: f32,
    top: f32,
    parts: &Parts,
    plots_min_h: &dyn Fn(f32) -> f32,
    s: &Sizes,
) -> Result<FrameLayout> {
    let m = s.margin;
    let n = parts.methods.max(1) as f32;
    let k = parts.shared as f32;
    let (spheres, shared) = (parts.spheres, parts.shared);
    let count = parts.plots as f32;
    let beside = spheres && shared > 0 && width >= 1.25 * height;
    let (left_w, views) = if beside {
        let view_h = (height - top - m - (k - 1.0) * m) / k;
        let column_w = (view_h - parts.view_strips).max(0.0).min(0.3 * width);
        let x = width - m - column_w;
        let views = (0..shared)
            .map(|j| Rect::new(x, top + j as f32 * (view_h + m), column_w, view_h))
            .collect();
        (width - column_w - m, views)
    } else {
        (width, Vec::new())
    };
    let plot_w = (left_w - (count + 1.0) * m) / count;
    let min_h = plots_min_h(plot_w);
    let stacked = !beside && shared > 0;
    // Stacked, the height under the header is shared out: the plots about 30 % (44 % under only
    // the panels or only the views), never less than they need; the panels about half the rest,
    // the views the other half. Otherwise the panels take up to 56 % of the image height, the
    // plots the rest. A pixel against rounding.
    let gaps = m * (1.0 + f32::from(u8::from(spheres)) + f32::from(u8::from(stacked)));
    let avail = height - top - gaps;
    let plots_share = if spheres && stacked { 0.3 } else { 0.44 };
    let rest = avail - (min_h + 1.0).max(avail * plots_share);
    let mut panels = Vec::new();
    let mut y = top;
    if spheres {
        let panel_w = ((left_w - m) / n - m).min(height * 0.62);
        let cap = if stacked {
            rest * 0.48
        } else {
            (height * 0.56).min(avail - min_h - 1.0)
        };
        let panel_h = (parts.panel_strips + panel_w).min(cap);
        let viewport_h = panel_h - parts.panel_strips;
        if panel_h < MIN_PANEL_HEIGHT || panel_w < MIN_PANEL_HEIGHT || viewport_h < MIN_PANEL_VIEW {
            return Err(crate::Error::input(format!(
                "the method panels would be {panel_w:.0}x{panel_h:.0} px with {viewport_h:.0} px for \
                 their 3D views, below {MIN_PANEL_HEIGHT} and {MIN_PANEL_VIEW} px"
            )));
        }
        let row_w = n * (panel_w + m) - m;
        let x0 = (left_w - row_w) * 0.5;
        panels = (0..parts.methods)
            .map(|i| Rect::new(x0 + i as f32 * (panel_w + m), top, panel_w, panel_h))
            .collect();
        y += panel_h + m;
    }
    let views = if stacked {
        // A row of views under the panels: what the panels left of the rest, about square.
        let row_room = rest - (y - top) + if spheres { m } else { 0.0 };
        let view_w = (width - (k + 1.0) * m) / k;
        let view_h = (view_w + parts.view_strips).min(row_room);
        let view_w = view_w.min((view_h - parts.view_strips).max(0.0) * 1.25);
        let row_w = k * (view_w + m) - m;
        let x0 = (width - row_w) * 0.5;
        let views = (0..shared)
            .map(|j| Rect::new(x0 + j as f32 * (view_w + m), y, view_w, view_h))
            .collect();
        y += view_h + m;
        views
    } else {
        views
    };
    for v in &views {
        let side = v.w.min(v.h - parts.view_strips);
        if side < MIN_VIEW_SIDE {
            return Err(crate::Error::input(format!(
                "a shared view's 3D view would be {:.0}x{:.0} px, below {MIN_VIEW_SIDE} px",
                v.w,
                v.h - parts.view_strips
            )));
        }
    }
    let plot_h = height - y - m;
    let plots = (0..parts.plots)
        .map(|i| Rect::new(m + i as f32 * (plot_w + m), y, plot_w, plot_h))
        .collect();
    Ok(FrameLayout { panels, views, plots })
}

/// [`draw_frame_in`] without the size search: the layout's own error when it does not fit.
fn lay_out_frame(
    scene: &InterpScene,
    views: &[View],
    chart: Option<&Chart>,
    index: usize,
    width: u32,
    height: u32,
) -> Result<DrawList> {
    let frame = scene.frame(index);
    let s = Sizes::for_height(height);
    let (w, h) = (width as f32, height as f32);
    let mut list = DrawList::new(width, height, style::BACKGROUND);

    let winding = is_winding(scene);
    let title = if winding {
        "Winding: the geodesic that passes through R₂ and R₁ again"
    } else {
        "Interpolating between two rotations"
    };
    let status = format!(
        "λ = {:.3}    θ(R₁, R₂) = {:.1}°",
        frame.lambda,
        scene.geodesic_angle().to_degrees()
    );
    let status_style = TextStyle::regular(s.heading, style::INK);
    let header_h = header::draw(&mut list, title, &status, status_style, &s).height;

    let kinds: &[PlotKind] = if winding {
        &[PlotKind::AngleTurned, PlotKind::DistanceToEnds]
    } else {
        &[PlotKind::Speed, PlotKind::OffPath, PlotKind::Lag]
    };
    let make_plots = |plot_w: f32| -> Vec<Plot> {
        (kinds.iter())
            .map(|&kind| {
                let mut plot = plot_of(scene, &frame, Rect::new(0.0, 0.0, plot_w, 0.0), kind);
                // Text and lines follow the image height. The comparison's plots share the speed
                // plot's series and colours (the panel titles carry them too), so one legend is
                // enough.
                plot.scale = s.scale;
                if matches!(kind, PlotKind::OffPath | PlotKind::Lag) {
                    plot.legend = LegendPlacement::Hidden;
                }
                plot
            })
            .collect()
    };
    let shared: Vec<View> = views.iter().copied().filter(View::is_shared).collect();
    let spheres = views.contains(&View::Sphere);
    // The panels are as tall as their width and the image allow, leaving the plots below at
    // least the height their labels need.
    let plots_min_h = |plot_w: f32| {
        make_plots(plot_w)
            .iter()
            .map(Plot::min_height)
            .fold(0.0, f32::max)
    };
    // Every panel of a frame has the same layout: room for the most lines any method shows.
    let info_rows = (frame.methods.iter())
        .map(|state| info_lines(state, scene).len())
        .max()
        .unwrap_or(0);
    let view_rows = (shared.iter())
        .map(|&view| shared_texts(scene, chart, view, &frame).map_or(0, |(_, lines)| lines.len()))
        .max()
        .unwrap_or(0);
    let parts = Parts {
        methods: scene.curves.len(),
        spheres,
        shared: shared.len(),
        plots: kinds.len(),
        panel_strips: strips_height(info_rows, &s),
        view_strips: strips_height(view_rows, &s),
    };
    let layout = frame_layout(w, h, header_h, &parts, &plots_min_h, &s)?;
    for (m, (curve, state)) in scene.curves.iter().zip(&frame.methods).enumerate() {
        if let Some(&rect) = layout.panels.get(m) {
            method_panel(
                &mut list,
                scene,
                m,
                curve.method,
                state,
                &frame,
                rect,
                info_rows,
                &s,
            );
        }
    }
    for (view, &rect) in shared.iter().zip(&layout.views) {
        shared_panel(&mut list, scene, chart, *view, &frame, rect, view_rows, &s);
    }
    let plot_w = layout.plots.first().map_or(0.0, |r| r.w);
    for (mut plot, rect) in make_plots(plot_w).into_iter().zip(layout.plots) {
        plot.rect = rect;
        plot.draw(&mut list.overlay)?;
    }
    Ok(list)
}

/// The height of a 3D panel's title strip and of its info strip of `rows` lines: 30 px and
/// `rows` lines of 1.2 times the small text size plus 8 px (scaled with the image height).
fn strips_height(rows: usize, s: &Sizes) -> f32 {
    30.0 * s.scale + rows as f32 * s.small * 1.2 + 8.0 * s.scale
}

/// The chrome of a 3D panel in `rect`: a bar in `bar` colour on top, the title (the first of
/// `titles` that fits) in `ink`, `rows` lines of `lines` under the viewport (each the first of its
/// wordings that fits), the strips filled; returns the viewport between them.
#[allow(clippy::too_many_arguments)]
fn panel_chrome(
    list: &mut DrawList,
    rect: Rect,
    titles: &[String],
    ink: Color,
    bar: Color,
    lines: &[Vec<String>],
    rows: usize,
    s: &Sizes,
) -> Rect {
    let title_h = strips_height(0, s);
    let line_h = s.small * 1.2;
    let info_h = strips_height(rows, s) - title_h;
    // The overlay is drawn over the 3D scenes, so it fills only the strips around the viewport.
    let viewport = style::panel_strips(list, rect, title_h, info_h);
    list.overlay
        .rects
        .push((Rect::new(rect.x, rect.y, rect.w, 3.0 * s.scale), bar));
    let (title, title_size) = fit_variant(
        titles,
        s.heading,
        Weight::Bold,
        rect.w - 8.0 * s.scale,
        MIN_TEXT_PX,
    );
    list.overlay.text(
        title,
        [rect.x + rect.w * 0.5, rect.y + 3.0 * s.scale + title_h * 0.5],
        TextStyle::bold(title_size, ink).anchored(Anchor::Center),
    );
    for (k, line) in lines.iter().enumerate() {
        let (line, size) = fit_variant(
            line,
            s.small,
            Weight::Regular,
            rect.w - 8.0 * s.scale,
            MIN_TEXT_PX,
        );
        list.overlay.text(
            line,
            [
                rect.x + rect.w * 0.5,
                rect.y + rect.h - info_h + 4.0 * s.scale + line_h * k as f32,
            ],
            TextStyle::regular(size, style::MUTED_INK).anchored(Anchor::TopCenter),
        );
    }
    viewport
}

/// The title wordings and the info lines of a shared view; None for the sphere view (a panel
/// per method) and for the quaternions without their chart.
fn shared_texts(
    scene: &InterpScene,
    chart: Option<&Chart>,
    view: View,
    frame: &InterpFrame,
) -> Option<(Vec<String>, Vec<Vec<String>>)> {
    let owned = |t: &[&str]| t.iter().map(|t| t.to_string()).collect::<Vec<_>>();
    match (view, chart) {
        (View::Quaternion, Some(chart)) => Some((
            owned(&["Unit quaternions on S³: q and −q", "Quaternions on S³", "S³"]),
            quaternion::quaternion_info(scene, chart),
        )),
        (View::Ball, _) => Some((
            owned(&[
                "Angle-axis ball: log R(λ), |ω| ≤ π",
                "Angle-axis ball",
                "log R(λ)",
            ]),
            ball::ball_info(scene, frame),
        )),
        _ => None,
    }
}

/// A view every method shares (the ball, the quaternions) in `rect`, with room for `rows` info
/// lines (as many as the view with the most has, so that views side by side align).
#[allow(clippy::too_many_arguments)]
fn shared_panel(
    list: &mut DrawList,
    scene: &InterpScene,
    chart: Option<&Chart>,
    view: View,
    frame: &InterpFrame,
    rect: Rect,
    rows: usize,
    s: &Sizes,
) {
    let Some((titles, lines)) = shared_texts(scene, chart, view, frame) else {
        return;
    };
    let viewport = panel_chrome(list, rect, &titles, style::INK, style::MUTED_INK, &lines, rows, s);
    let (scene3d, labels) = match chart.filter(|_| view == View::Quaternion) {
        Some(chart) => quaternion::quaternion_scene(scene, chart, frame, viewport, s.small),
        None => ball::ball_scene(scene, frame, viewport, s.small),
    };
    list.scenes.push(scene3d);
    for label in labels {
        list.overlay.push_label(label);
    }
}

/// The plots under the panels: speed, distance off SLERP's path and the lag along it for a
/// comparison; angle turned and distance to the end rotations for winding, whose dips to zero
/// are the passes.
#[derive(Clone, Copy, PartialEq)]
enum PlotKind {
    Speed,
    OffPath,
    Lag,
    AngleTurned,
    DistanceToEnds,
}

/// One value of every dense sample of `curve` as plot points [l, value * scale]; a missing value
/// (None) and a jump between pieces break the line (a non-finite point, which plots skip).
fn dense_points(curve: &MethodCurve, value: fn(&Sample) -> Option<f64>, scale: f64) -> Vec<[f64; 2]> {
    let mut points = Vec::with_capacity(curve.samples.len() + curve.jumps.len());
    let mut piece = 0;
    for s in &curve.samples {
        if s.piece != piece {
            piece = s.piece;
            points.push([s.lambda, f64::NAN]);
        }
        points.push([s.lambda, value(s).map_or(f64::NAN, |v| v * scale)]);
    }
    points
}

fn plot_of(scene: &InterpScene, frame: &InterpFrame, rect: Rect, kind: PlotKind) -> Plot {
    let deg = 180.0 / std::f64::consts::PI;
    let per_method = |value: fn(&Sample) -> Option<f64>, scale: f64| -> Vec<Series> {
        (scene.curves.iter())
            .map(|c| {
                Series::new(
                    c.method.identity().label,
                    c.method.identity().color,
                    dense_points(c, value, scale),
                )
            })
            .collect()
    };
    // Minimum spans: 1 rad per unit l, 1 degree, 0.01 in l (smaller values are rounding noise
    // or invisible at these sizes).
    let (title, y_label, series, min_span): (&[&str], _, _, _) = match kind {
        PlotKind::Speed => (
            &["Angular speed ‖ω(λ)‖", "Angular speed"],
            "rad per unit λ",
            per_method(|s| s.speed, 1.0),
            1.0,
        ),
        PlotKind::OffPath => (
            &[
                "Off SLERP's path: min over μ of d(R(λ), SLERP(μ))",
                "Off SLERP's path: min over μ",
                "Off SLERP's path",
            ],
            "degrees",
            per_method(|s| Some(s.distance_to_geodesic), deg),
            1.0,
        ),
        PlotKind::Lag => (
            &[
                "Ahead of (+) or behind (−) SLERP: μ*(λ) − λ",
                "Ahead (+) / behind (−) SLERP: μ* − λ",
                "Ahead (+) / behind (−) SLERP",
            ],
            "Δλ",
            per_method(|s| s.slerp_lag, 1.0),
            0.01,
        ),
        PlotKind::AngleTurned => (
            &["Angle turned since R₁"],
            "degrees",
            per_method(|s| Some(s.angle_turned), deg),
            1.0,
        ),
        PlotKind::DistanceToEnds => {
            let series = (scene.curves.iter())
                .filter(|c| matches!(c.method, Method::Winding { .. }))
                .flat_map(|c| {
                    let color = c.method.identity().color;
                    [
                        Series::new(
                            "to R₂",
                            color,
                            dense_points(c, |s| Some(s.distance_to_ends[1]), deg),
                        ),
                        Series::new(
                            "to R₁",
                            lighten(color, 0.35),
                            dense_points(c, |s| Some(s.distance_to_ends[0]), deg),
                        )
                        .dashed(),
                    ]
                })
                .collect();
            (
                &[
                    "Winding: distance to R₁ and R₂ (zero at each pass)",
                    "Distance to R₁ and R₂ (zero at each pass)",
                    "Distance to R₁ and R₂",
                ],
                "degrees",
                series,
                1.0,
            )
        }
    };
    let range = y_range(&series, min_span);
    let mut plot = Plot::new(rect, title[0]);
    plot.short_titles = title[1..].iter().map(|t| t.to_string()).collect();
    plot.x_label = "λ".into();
    plot.y_label = y_label.into();
    plot.markers = match kind {
        PlotKind::Speed => range.peak_markers(&series, "", 0),
        _ => range.peak_markers(&series, "", 2),
    };
    let mut series = series;
    if kind == PlotKind::Speed {
        // A jump has no speed: the curve breaks there, and a dashed line across the plot (in the
        // legend as the jump) marks the break.
        for c in &scene.curves {
            for jump in &c.jumps {
                let name = format!("jump of {:.0}°: no speed", jump.angle.to_degrees());
                let line = vec![[jump.lambda, range.lo], [jump.lambda, range.hi]];
                series.push(Series::new(name, c.method.identity().color, line).dashed());
            }
        }
    }
    plot.series = series;
    plot.x_range = Some((0.0, 1.0));
    plot.y_range = Some((range.lo, range.hi));
    plot.cursor_x = Some(frame.lambda);
    plot
}

#[allow(clippy::too_many_arguments)]
fn method_panel(
    list: &mut DrawList,
    scene: &InterpScene,
    m: usize,
    method: Method,
    state: &MethodState,
    frame: &InterpFrame,
    rect: Rect,
    info_rows: usize,
    s: &Sizes,
) {
    let identity = method.identity();
    let lines = info_lines(state, scene);
    let viewport = panel_chrome(
        list,
        rect,
        &[identity.label.to_string()],
        identity.ink(),
        identity.color,
        &lines,
        info_rows,
        s,
    );

    let camera = sphere_camera(viewport.w / viewport.h);
    let mut scene3d = Scene3d::new(viewport, camera);
    scene3d.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut scene3d);
    let r = to_f32(&state.rotation);
    let origin = Point3::origin();
    // The end names at their x tips, and a winding's turn label, each clear of those before it.
    let mut taken = Vec::new();
    for (end, label) in [(&scene.from, "R₁"), (&scene.to, "R₂")] {
        let e = to_f32(end);
        scene3d.meshes.extend(triad(origin, &e, 1.0, 0.016, 0.28));
        let tip = Point3::from(e.column(0).into_owned() * 1.12);
        if let Some(p) = camera.project(&tip, &viewport) {
            let style = TextStyle::bold(s.small, style::MUTED_INK).anchored(Anchor::Center);
            push_clear(&mut list.overlay, style.label(label, p), &viewport, &mut taken);
        }
    }
    let winding = matches!(method, Method::Winding { .. });
    for (axis, &axis_color) in AXIS_COLORS.iter().enumerate() {
        if winding {
            winding_trail(&mut scene3d, scene, m, axis, frame.lambda);
        } else {
            for piece in scene.trail(m, axis, frame.lambda) {
                scene3d.tubes.push(Tube {
                    points: piece.iter().map(|p| Point3::from(p.map(|v| v as f32))).collect(),
                    radius: 0.014,
                    color: lighten(axis_color, 0.15),
                });
            }
        }
        let tip = Point3::from(r.column(axis).into_owned());
        scene3d.meshes.push(sphere(tip, 0.035, axis_color));
    }
    if winding {
        // The turn under way, beside the x tip's trail.
        let turn = scene
            .trail_by_turn(m, 0, frame.lambda)
            .last()
            .map_or(0, |(t, _)| *t);
        let total = scene.turn_count(m);
        let at = Point3::from(r.column(0).into_owned() * (1.0 + WINDING_TURN_OFFSET * turn as f32) * 1.16);
        if let Some(p) = camera.project(&at, &viewport) {
            let style = TextStyle::bold(s.small, style::INK).anchored(Anchor::Center);
            let label = style.label(format!("turn {} of {total}", turn + 1), p);
            push_clear(&mut list.overlay, label, &viewport, &mut taken);
        }
    }
    scene3d
        .meshes
        .extend(oriented_body(origin, &r, 0.62, style::BODY));
    scene3d.meshes.extend(triad(origin, &r, 1.0, 0.024, 1.0));
    scene3d.meshes.push(sphere(origin, 0.05, style::INK));
    list.scenes.push(scene3d);
}

/// How far outwards each further turn of a winding trail is drawn, as a fraction of the sphere's
/// radius: turn j at radius 1 + j WINDING_TURN_OFFSET, so that the turns, which retrace one
/// circle on the sphere, lie side by side.
pub const WINDING_TURN_OFFSET: f32 = 0.06;

/// A winding method's trail of axis `axis` up to `lambda`, one tube per turn
/// ([`InterpScene::trail_by_turn`]): turn j pushed out to radius 1 + j [`WINDING_TURN_OFFSET`]
/// and the earlier turns lighter, the one under way in the axis colour.
fn winding_trail(scene3d: &mut Scene3d, scene: &InterpScene, m: usize, axis: usize, lambda: f64) {
    let pieces = scene.trail_by_turn(m, axis, lambda);
    let current = pieces.last().map_or(0, |(t, _)| *t);
    for (turn, points) in pieces {
        let radius = 1.0 + WINDING_TURN_OFFSET * turn as f32;
        let shade = 0.15 + 0.5 * (current - turn) as f32 / (current + 1) as f32;
        scene3d.tubes.push(Tube {
            points: points
                .iter()
                .map(|p| Point3::from(p.map(|v| v as f32) * radius))
                .collect(),
            radius: 0.014,
            color: lighten(AXIS_COLORS[axis], shade),
        });
    }
}

/// The numbers under a method's panel, one short line each (each line as wordings from the most
/// explicit to the shortest, for narrow panels): the speed (or the jump), how far off SLERP's
/// path and how far ahead of or behind SLERP along it, and the method's own extras.
fn info_lines(state: &MethodState, scene: &InterpScene) -> Vec<Vec<String>> {
    let closed = scene.reference.geodesic().is_closed();
    let speed = match (state.angular_speed, state.jumps_so_far.last()) {
        (Some(v), None) => vec![
            format!("speed {v:.2} rad per unit λ"),
            format!("speed {v:.2} rad/λ"),
            format!("{v:.2} rad/λ"),
        ],
        (Some(v), Some(j)) => vec![
            format!(
                "speed {v:.2}, jumped {:.0}° at λ = {:.3}",
                j.angle.to_degrees(),
                j.lambda
            ),
            format!("jumped {:.0}° at λ = {:.3}", j.angle.to_degrees(), j.lambda),
            format!("jumped {:.0}°", j.angle.to_degrees()),
        ],
        (None, Some(j)) => vec![
            format!("jumps {:.0}° here: no speed", j.angle.to_degrees()),
            format!("jumps {:.0}° here", j.angle.to_degrees()),
        ],
        (None, None) => vec!["no speed here".to_string()],
    };
    // A winding animation measures against the whole closed geodesic, and its lag in degrees
    // along it (a turn ahead is 360 degrees, not a point near SLERP's).
    let off = state.distance_to_geodesic.to_degrees();
    let path = match (off < 0.05, closed) {
        (true, false) => vec!["on SLERP's path".to_string(), "on the path".to_string()],
        (true, true) => vec![
            "on the closed geodesic".to_string(),
            "on the geodesic".to_string(),
        ],
        (false, false) => vec![
            format!("{off:.1}° off SLERP's path"),
            format!("{off:.1}° off the path"),
        ],
        (false, true) => vec![
            format!("{off:.1}° off the closed geodesic"),
            format!("{off:.1}° off the geodesic"),
        ],
    };
    let timing = match state.slerp_lag {
        Some(lag) if lag.abs() < 0.0005 => vec!["in step with SLERP".to_string(), "in step".to_string()],
        Some(lag) => {
            // "ahead of SLERP", "behind SLERP"; "ahead by", "behind by".
            let (word, of) = if lag > 0.0 {
                ("ahead", " of")
            } else {
                ("behind", "")
            };
            if closed {
                let degrees = (lag * scene.reference.geodesic().length()).abs().to_degrees();
                vec![
                    format!("{word}{of} SLERP by {degrees:.0}° (Δλ = {lag:.3})"),
                    format!("{word}{of} SLERP by {degrees:.0}°"),
                    format!("{word} by {degrees:.0}°"),
                ]
            } else {
                vec![
                    format!("{word}{of} SLERP by Δλ = {:.3}", lag.abs()),
                    format!("{word} by Δλ = {:.3}", lag.abs()),
                    format!("Δλ = {lag:+.3}"),
                ]
            }
        }
        None => vec!["R₁ = R₂: no SLERP timing".to_string(), "no timing".to_string()],
    };
    let mut lines = vec![speed, path, timing];
    if let Some(blend) = &state.matrix_blend {
        lines.push(if blend.unique {
            let det = blend.determinant;
            vec![
                format!("det before projection {det:.3}"),
                format!("det before proj. {det:.3}"),
                format!("det {det:.3}"),
            ]
        } else {
            vec![
                "rank-1 blend: projection not unique".to_string(),
                "projection not unique".to_string(),
                "not unique".to_string(),
            ]
        });
    }
    if let Some([a, b, g]) = state.euler_angles.map(|e| e.map(f64::to_degrees)) {
        lines.push(vec![
            format!("(α, β, γ) = ({a:.1}°, {b:.1}°, {g:.1}°)"),
            format!("(α, β, γ) = ({a:.1}, {b:.1}, {g:.1})°"),
            format!("({a:.0}, {b:.0}, {g:.0})°"),
        ]);
        // An end given in another form is blended from its canonical triple: say so.
        let typed = scene.euler.map_or([true, true], |e| e.typed);
        if typed != [true, true] {
            let which = match typed {
                [false, false] => "R₁'s and R₂'s",
                [false, true] => "R₁'s",
                _ => "R₂'s",
            };
            lines.push(vec![
                format!("from {which} canonical angles"),
                "canonical end angles".to_string(),
            ]);
        }
    }
    if let Some((r1, r2)) = state.passes {
        lines.push(vec![
            format!("passes: through R₂ {r2}, through R₁ {r1}"),
            format!("passes R₂ {r2}, R₁ {r1}"),
        ]);
    }
    lines
}
