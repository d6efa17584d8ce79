//! The angle-axis ball, the lecture's picture of so(3): every rotation R is the point
//! w = log R, |w| <= pi, drawn at w / pi inside the unit sphere. Every method's path log R(l)
//! is drawn in its colour, faint to l = 1 and strong up to the current l, which is a dot; R1 and
//! R2 are ghosted dots. Antipodal points of the surface (w and -w with |w| = pi, the half turns
//! about n and -n) are one rotation: a path that reaches the surface leaves there and re-enters
//! at the opposite point, drawn as a ring at both points joined by a dotted chord through the
//! centre. A winding pass (a full turn past R2) is such a passage.

use super::super::identity::Identified;
use super::super::primitives::sphere;
use super::super::sphere_view::{sphere_camera, unit_sphere_backdrop};
use super::super::style::{self, lighten, with_alpha};
use super::super::{AXIS_COLORS, Anchor, Color, Label, Rect, Scene3d, TextStyle, Tube};
use crate::scene::interp::ball::BallStroke;
use crate::scene::interp::{InterpFrame, InterpScene};
use crate::so3::maps::log;
use nalgebra::{Point3, Vector3};
use std::f64::consts::PI;

/// World units per radian: the ball of radius pi is the unit sphere of the view.
pub const UNITS_PER_RADIAN: f64 = 1.0 / PI;

/// The world point of the ball point `w` (radians).
pub fn ball_point(w: &Vector3<f64>) -> Point3<f32> {
    Point3::from((w * UNITS_PER_RADIAN).map(|v| v as f32))
}

/// The tube radius of a path up to the current l, and of its faint rest, world units.
const PATH_RADIUS: f32 = 0.016;
const FAINT_RADIUS: f32 = 0.007;

/// The 3D scene of the ball in `viewport` at `frame`, with the labels of its end points (R1, R2)
/// and axes in image pixels.
pub fn ball_scene(
    scene: &InterpScene,
    frame: &InterpFrame,
    viewport: Rect,
    text_px: f32,
) -> (Scene3d, Vec<Label>) {
    let camera = sphere_camera(viewport.w / viewport.h);
    let mut view = Scene3d::new(viewport, camera);
    view.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut view);
    let mut labels = Vec::new();
    let mut label = |view: &Scene3d, p: Point3<f32>, text: &str, color: Color| {
        labels.extend(point_label(view, p, text, TextStyle::bold(text_px, color)));
    };
    // The coordinate axes of so(3) from -pi to pi, faint, in the axis colours.
    for (k, &color) in AXIS_COLORS.iter().enumerate() {
        let mut e = Vector3::<f32>::zeros();
        e[k] = 1.0;
        view.tubes.push(Tube {
            points: vec![Point3::from(-e), Point3::from(e)],
            radius: 0.005,
            color: with_alpha(lighten(color, 0.35), 0.7),
        });
        label(
            &view,
            Point3::from(e * 1.1),
            ["ωx", "ωy", "ωz"][k],
            lighten(color, 0.1),
        );
    }
    for (m, curve) in scene.curves.iter().enumerate() {
        let color = curve.method.identity().color;
        let faint = with_alpha(lighten(color, 0.25), 0.45);
        for stroke in scene.ball_path(m, 1.0) {
            view.tubes.push(path_tube(&stroke, FAINT_RADIUS, faint));
        }
        let strokes = scene.ball_path(m, frame.lambda);
        for stroke in &strokes {
            view.tubes.push(path_tube(stroke, PATH_RADIUS, color));
        }
        // Every passage through the surface so far: a ring (a dot) where the path leaves and
        // where it re-enters, and the dotted chord that identifies them.
        for pair in strokes.windows(2) {
            let (Some(exit), Some(entry)) = (pair[0].points.last(), pair[1].points.first()) else {
                continue;
            };
            if pair[0].leaves_through_surface && pair[1].enters_through_surface {
                view.tubes
                    .extend(dotted_chord(exit, entry, with_alpha(color, 0.55)));
                view.meshes.push(sphere(ball_point(exit), 0.032, color));
                view.meshes.push(sphere(ball_point(entry), 0.032, color));
            }
        }
        view.meshes
            .push(sphere(ball_point(&frame.methods[m].ball), 0.05, color));
    }
    // R1 and R2 ghosted; an end at a half turn is both of its antipodal points.
    let ghost = with_alpha(style::MUTED_INK, 0.5);
    for (rotation, name) in [(&scene.from, "R₁"), (&scene.to, "R₂")] {
        let w = log(rotation);
        let mut points = vec![w];
        if w.norm() > PI - 1e-9 {
            points.push(-w);
        }
        for w in points {
            let p = ball_point(&w);
            view.meshes.push(sphere(p, 0.038, ghost));
            let beside = p + (p.coords.normalize() * 0.13).map(|v| if v.is_finite() { v } else { 0.0 });
            let beside = if p.coords.norm() < 1e-3 {
                p + Vector3::new(0.0, 0.0, 0.13)
            } else {
                beside
            };
            label(&view, beside, name, style::MUTED_INK);
        }
    }
    (view, labels)
}

/// A label of `text` centred where the world point `p` lands in `view`, moved inside the view's
/// viewport where it would stick out of it; None behind the camera.
pub fn point_label(view: &Scene3d, p: Point3<f32>, text: &str, style: TextStyle) -> Option<Label> {
    let [x, y] = view.camera.project(&p, &view.viewport)?;
    let [w, h] = style.measure(text);
    let v = &view.viewport;
    let clamp = |c: f32, lo: f32, hi: f32| {
        if lo <= hi {
            c.clamp(lo, hi)
        } else {
            0.5 * (lo + hi)
        }
    };
    let pos = [
        clamp(x, v.x + 0.5 * w + 2.0, v.x + v.w - 0.5 * w - 2.0),
        clamp(y, v.y + 0.5 * h, v.y + v.h - 0.5 * h),
    ];
    Some(style.anchored(Anchor::Center).label(text, pos))
}

fn path_tube(stroke: &BallStroke, radius: f32, color: Color) -> Tube {
    Tube {
        points: stroke.points.iter().map(ball_point).collect(),
        radius,
        color,
    }
}

/// The chord from `a` to `b` (radians; antipodal surface points) as short dashes.
fn dotted_chord(a: &Vector3<f64>, b: &Vector3<f64>, color: Color) -> Vec<Tube> {
    const DASHES: usize = 15;
    (0..DASHES)
        .map(|k| {
            let t0 = (k as f64 + 0.2) / DASHES as f64;
            let t1 = (k as f64 + 0.7) / DASHES as f64;
            Tube {
                points: vec![ball_point(&a.lerp(b, t0)), ball_point(&a.lerp(b, t1))],
                radius: 0.006,
                color,
            }
        })
        .collect()
}

/// The lines under the ball panel (each as wordings from the most explicit to the shortest):
/// what the surface means, and how often each path has passed through it so far.
pub fn ball_info(scene: &InterpScene, frame: &InterpFrame) -> Vec<Vec<String>> {
    let mut lines = vec![vec![
        "opposite points of the surface are one rotation".to_string(),
        "opposite surface points: one rotation".to_string(),
        "|ω| ≤ π, −ω ≡ ω at π".to_string(),
    ]];
    let passes: Vec<(String, usize, usize)> = scene
        .curves
        .iter()
        .filter(|c| !c.surface_crossings.is_empty())
        .map(|c| {
            let so_far = c
                .surface_crossings
                .iter()
                .filter(|x| x.lambda <= frame.lambda)
                .count();
            (
                c.method.identity().label.to_string(),
                so_far,
                c.surface_crossings.len(),
            )
        })
        .collect();
    lines.push(if passes.is_empty() {
        vec![
            "no path passes through the surface".to_string(),
            "no surface passage".to_string(),
        ]
    } else {
        let long: Vec<String> = passes
            .iter()
            .map(|(label, so_far, total)| format!("{label} {so_far} of {total}"))
            .collect();
        let short: Vec<String> = passes
            .iter()
            .map(|(_, so_far, total)| format!("{so_far}/{total}"))
            .collect();
        vec![
            format!("through the surface: {}", long.join(", ")),
            format!("surface passages {}", short.join(", ")),
        ]
    });
    lines
}
