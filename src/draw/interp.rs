//! The interpolation comparison layout (also used by the winding animation): a row of 3D panels,
//! one per method, and below them plots against l with a cursor at the current l: every
//! method's angular speed, its distance off SLERP's path (as a set) and its lag behind or ahead
//! of SLERP along it (winding: the angle turned and the distances to R1 and R2).
//!
//! Each panel shows the unit sphere, the start and end frames ghosted, the trails of the three
//! axis tips so far, an asymmetric body and the moving frame triad.

use super::TextStyle;
use super::fit;
use super::header;
use super::identity::Identified;
use super::plot::range::y_range;
use super::plot::{LegendPlacement, Plot, Series};
use super::primitives::{oriented_body, sphere, triad};
use super::sphere_view::{sphere_camera, unit_sphere_backdrop};
use super::style::{self, Sizes, lighten};
use super::text::{MIN_TEXT_PX, fit_text, fit_variant};
use super::{AXIS_COLORS, Anchor, DrawList, Rect, Scene3d, Tube, Weight};
use crate::Result;
use crate::scene::interp::dense::Sample;
use crate::scene::interp::{InterpFrame, InterpScene, MethodCurve, MethodState};
use crate::so3::interp::Method;
use nalgebra::{Matrix3, Point3, Rotation3};

fn to_f32(r: &Rotation3<f64>) -> Matrix3<f32> {
    r.matrix().map(|v| v as f32)
}

/// Everything frame `index` of `scene` shows, at `width` x `height`.
///
/// Errors ([`crate::Error::Input`]) when the image is too small for the layout, naming the
/// smallest `--size` of the same shape that fits ([`fit::too_small`]).
pub fn draw_frame(scene: &InterpScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
    let layout = match scene.curves.len() {
        _ if is_winding(scene) => "the winding animation".to_owned(),
        1 => "the interp comparison of one method".to_owned(),
        n => format!("the interp comparison of {n} methods"),
    };
    fit::or_smallest_size(&layout, width, height, |w, h| lay_out_frame(scene, index, w, h))
}

/// Whether `scene` is the winding animation (it has the winding method).
fn is_winding(scene: &InterpScene) -> bool {
    scene
        .curves
        .iter()
        .any(|c| matches!(c.method, Method::Winding { .. }))
}

/// The smallest height of a method's 3D panel, in pixels: less shows no sphere worth reading.
const MIN_PANEL_HEIGHT: f32 = 48.0;

/// [`draw_frame`] without the size search: the layout's own error when it does not fit.
fn lay_out_frame(scene: &InterpScene, index: usize, width: u32, height: u32) -> Result<DrawList> {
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

    let n = scene.curves.len().max(1);
    let panel_w = ((w - s.margin) / n as f32 - s.margin).min(h * 0.62);
    let row_w = n as f32 * (panel_w + s.margin) - s.margin;
    let x0 = (w - row_w) * 0.5;
    let panel_top = header_h;
    let kinds: &[PlotKind] = if winding {
        &[PlotKind::AngleTurned, PlotKind::DistanceToEnds]
    } else {
        &[PlotKind::Speed, PlotKind::OffPath, PlotKind::Lag]
    };
    let count = kinds.len() as f32;
    let plot_w = (w - (count + 1.0) * s.margin) / count;
    let plots: Vec<Plot> = (kinds.iter())
        .map(|&kind| {
            let mut plot = plot_of(scene, &frame, Rect::new(0.0, 0.0, plot_w, 0.0), kind);
            // Text and lines follow the image height. The comparison's plots share the speed
            // plot's series and colours (the panel titles carry them too), so one legend is enough.
            plot.scale = s.scale;
            if matches!(kind, PlotKind::OffPath | PlotKind::Lag) {
                plot.legend = LegendPlacement::Hidden;
            }
            plot
        })
        .collect();
    // The panels are as tall as their width and the image allow, leaving the plots below at
    // least the height their labels need (a single method's wide panel used to starve them).
    let plots_min_h = plots.iter().map(Plot::min_height).fold(0.0, f32::max);
    let panel_h = (h * 0.56)
        .min(panel_w * 1.45)
        .min(h - panel_top - 2.0 * s.margin - plots_min_h - 1.0); // a pixel against rounding
    if panel_h < MIN_PANEL_HEIGHT || panel_w < MIN_PANEL_HEIGHT {
        return Err(crate::Error::input(format!(
            "the method panels would be {panel_w:.0}x{panel_h:.0} px, below {MIN_PANEL_HEIGHT} px"
        )));
    }
    for (m, (curve, state)) in scene.curves.iter().zip(&frame.methods).enumerate() {
        let rect = Rect::new(x0 + m as f32 * (panel_w + s.margin), panel_top, panel_w, panel_h);
        method_panel(&mut list, scene, m, curve.method, state, &frame, rect, &s);
    }

    let plot_top = panel_top + panel_h + s.margin;
    let plot_h = h - plot_top - s.margin;
    for (k, mut plot) in plots.into_iter().enumerate() {
        plot.rect = Rect::new(
            s.margin + k as f32 * (plot_w + s.margin),
            plot_top,
            plot_w,
            plot_h,
        );
        plot.draw(&mut list.overlay)?;
    }
    Ok(list)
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
    s: &Sizes,
) {
    let identity = method.identity();
    let color = identity.color;
    let title_h = 30.0 * s.scale;
    let lines = info_lines(state, scene);
    let line_h = s.small * 1.2;
    // Every panel of a frame has the same layout: room for the most lines any method shows.
    let info_rows = 3 + usize::from(
        scene
            .curves
            .iter()
            .any(|c| matches!(c.method, Method::Matrix | Method::Winding { .. })),
    );
    let info_h = info_rows as f32 * line_h + 8.0 * s.scale;
    // The overlay is drawn over the 3D scenes, so it fills only the strips around the viewport.
    let viewport = style::panel_strips(list, rect, title_h, info_h);
    list.overlay
        .rects
        .push((Rect::new(rect.x, rect.y, rect.w, 3.0 * s.scale), color));
    let (title, title_size) = fit_text(
        identity.label,
        s.heading,
        Weight::Bold,
        rect.w - 8.0 * s.scale,
        MIN_TEXT_PX,
    );
    list.overlay.text(
        title,
        [rect.x + rect.w * 0.5, rect.y + 3.0 * s.scale + title_h * 0.5],
        TextStyle::bold(title_size, identity.ink()).anchored(Anchor::Center),
    );

    let camera = sphere_camera(viewport.w / viewport.h);
    let mut scene3d = Scene3d::new(viewport, camera);
    scene3d.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut scene3d);
    let r = to_f32(&state.rotation);
    let origin = Point3::origin();
    for (end, label) in [(&scene.from, "R₁"), (&scene.to, "R₂")] {
        let e = to_f32(end);
        scene3d.meshes.extend(triad(origin, &e, 1.0, 0.016, 0.28));
        let tip = Point3::from(e.column(0).into_owned() * 1.12);
        if let Some(p) = camera.project(&tip, &viewport) {
            list.overlay.text(
                label,
                p,
                TextStyle::bold(s.small, style::MUTED_INK).anchored(Anchor::Center),
            );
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
            list.overlay.text(
                format!("turn {} of {total}", turn + 1),
                p,
                TextStyle::bold(s.small, style::INK).anchored(Anchor::Center),
            );
        }
    }
    scene3d
        .meshes
        .extend(oriented_body(origin, &r, 0.62, style::BODY));
    scene3d.meshes.extend(triad(origin, &r, 1.0, 0.024, 1.0));
    scene3d.meshes.push(sphere(origin, 0.05, style::INK));
    list.scenes.push(scene3d);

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
            let word = if lag > 0.0 { "ahead" } else { "behind" };
            if closed {
                let degrees = (lag * scene.reference.geodesic().length()).abs().to_degrees();
                vec![
                    format!("{word} of SLERP by {degrees:.0}° (Δλ = {lag:.3})"),
                    format!("{word} of SLERP by {degrees:.0}°"),
                    format!("{word} by {degrees:.0}°"),
                ]
            } else {
                vec![
                    format!("{word} of SLERP by Δλ = {:.3}", lag.abs()),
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
    if let Some((r1, r2)) = state.passes {
        lines.push(vec![
            format!("passes: through R₂ {r2}, through R₁ {r1}"),
            format!("passes R₂ {r2}, R₁ {r1}"),
        ]);
    }
    lines
}
