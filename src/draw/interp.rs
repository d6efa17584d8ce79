//! The interpolation comparison layout (also used by the winding animation): a row of 3D panels,
//! one per method, and below them two plots of every method's angular speed and deviation from
//! the geodesic against l, with a cursor at the current l.
//!
//! Each panel shows the unit sphere, the start and end frames ghosted, the trails of the three
//! axis tips so far, an asymmetric body and the moving frame triad.

use super::TextStyle;
use super::fit;
use super::header;
use super::identity::Identified;
use super::plot::{LegendPlacement, Plot, Series};
use super::primitives::{oriented_body, sphere, triad};
use super::sphere_view::{sphere_camera, unit_sphere_backdrop};
use super::style::{self, Sizes, lighten};
use super::text::{MIN_TEXT_PX, fit_text};
use super::{AXIS_COLORS, Anchor, DrawList, Rect, Scene3d, Tube, Weight};
use crate::Result;
use crate::scene::interp::{InterpFrame, InterpScene, MethodState};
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
    let plot_w = (w - 3.0 * s.margin) / 2.0;
    let kinds = if winding {
        [PlotKind::AngleTurned, PlotKind::DistanceToEnds]
    } else {
        [PlotKind::Speed, PlotKind::Deviation]
    };
    let plots = kinds.map(|kind| {
        let mut plot = plot_of(scene, &frame, Rect::new(0.0, 0.0, plot_w, 0.0), kind);
        // Text and lines follow the image height. The deviation plot has the speed plot's series
        // and colours (the panel titles carry them too), so one legend is enough.
        plot.scale = s.scale;
        if kind == PlotKind::Deviation {
            plot.legend = LegendPlacement::Hidden;
        }
        plot
    });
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

/// The two plots under the panels: speed and deviation for a comparison; angle turned and
/// distance to the end rotations for winding, whose dips to zero are the passes.
#[derive(Clone, Copy, PartialEq)]
enum PlotKind {
    Speed,
    Deviation,
    AngleTurned,
    DistanceToEnds,
}

/// `values` (dense samples over l in [0, 1]) as plot points, scaled by `scale`.
fn dense_points(values: &[f64], scale: f64) -> Vec<[f64; 2]> {
    let n = (values.len().max(2) - 1) as f64;
    values
        .iter()
        .enumerate()
        .map(|(k, v)| [k as f64 / n, v * scale])
        .collect()
}

fn plot_of(scene: &InterpScene, frame: &InterpFrame, rect: Rect, kind: PlotKind) -> Plot {
    let deg = 180.0 / std::f64::consts::PI;
    let per_method =
        |values: fn(&crate::scene::interp::MethodCurve) -> &Vec<f64>, scale: f64| -> Vec<Series> {
            (scene.curves.iter())
                .map(|c| {
                    Series::new(
                        c.method.identity().label,
                        c.method.identity().color,
                        dense_points(values(c), scale),
                    )
                })
                .collect()
        };
    let (title, y_label, series) = match kind {
        PlotKind::Speed => (
            "Angular speed ‖log(R(λ)ᵀ R(λ+h))‖ / h",
            "rad per unit λ",
            per_method(|c| &c.dense_speed, 1.0),
        ),
        PlotKind::Deviation => (
            "Distance from the geodesic d(R(λ), SLERP(λ))",
            "degrees",
            per_method(|c| &c.dense_deviation, deg),
        ),
        PlotKind::AngleTurned => (
            "Angle turned since R₁",
            "degrees",
            per_method(|c| &c.dense_angle_turned, deg),
        ),
        PlotKind::DistanceToEnds => {
            let series = (scene.curves.iter())
                .filter(|c| matches!(c.method, Method::Winding { .. }))
                .flat_map(|c| {
                    let color = c.method.identity().color;
                    [
                        Series::new("to R₂", color, dense_points(&c.dense_distance_to_ends[1], deg)),
                        Series::new(
                            "to R₁",
                            lighten(color, 0.35),
                            dense_points(&c.dense_distance_to_ends[0], deg),
                        )
                        .dashed(),
                    ]
                })
                .collect();
            (
                "Winding: distance to R₁ and R₂ (zero at each pass)",
                "degrees",
                series,
            )
        }
    };
    let mut plot = Plot::new(rect, title);
    plot.x_label = "λ".into();
    plot.y_label = y_label.into();
    plot.series = series;
    plot.x_range = Some((0.0, 1.0));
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
    let lines = info_lines(state);
    let line_h = s.small * 1.2;
    // Every panel of a frame has the same layout: room for the most lines any method shows.
    let info_rows = 2 + usize::from(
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
    for (axis, &axis_color) in AXIS_COLORS.iter().enumerate() {
        let points: Vec<Point3<f32>> = scene
            .trail(m, axis, frame.lambda)
            .iter()
            .map(|p| Point3::from(p.map(|v| v as f32)))
            .collect();
        scene3d.tubes.push(Tube {
            points,
            radius: 0.014,
            color: lighten(axis_color, 0.15),
        });
        let tip = Point3::from(r.column(axis).into_owned());
        scene3d.meshes.push(sphere(tip, 0.035, axis_color));
    }
    scene3d
        .meshes
        .extend(oriented_body(origin, &r, 0.62, style::BODY));
    scene3d.meshes.extend(triad(origin, &r, 1.0, 0.024, 1.0));
    scene3d.meshes.push(sphere(origin, 0.05, style::INK));
    list.scenes.push(scene3d);

    for (k, line) in lines.iter().enumerate() {
        let (line, size) = fit_text(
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

/// The numbers under a method's panel, one short line each.
fn info_lines(state: &MethodState) -> Vec<String> {
    let mut lines = vec![
        format!("speed {:.2} rad per unit λ", state.angular_speed),
        format!("{:.1}° off the geodesic", state.deviation.to_degrees()),
    ];
    if let Some(det) = state.unprojected_determinant {
        lines.push(format!("det before projection {det:.3}"));
    }
    if let Some((r1, r2)) = state.passes {
        lines.push(format!("passes: through R₂ {r2}, through R₁ {r1}"));
    }
    lines
}
