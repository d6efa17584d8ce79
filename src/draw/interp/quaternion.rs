//! The quaternion double cover: every rotation is two unit quaternions q and -q on S^3, and each
//! method's path lifts to a continuous path q(l) (the manifest's `quaternion`). S^3 is drawn by
//! a stereographic projection, which is faithful (one-to-one and conformal, circles stay
//! circles):
//!
//! ```text
//! s(q) = (q . e1, q . e2, q . e3) / (1 - q . P)
//! ```
//!
//! with e1 = q1, e2 = q1 (0, u) (u the axis of R1^T R2, so the great circle
//! q1 exp(phi u / 2) through q1, q2, -q1, -q2 is the unit circle of the e1-e2 plane) and the pole
//! P and e3 completing an orthonormal basis of R^4. Of the poles orthogonal to e1 and e2, the one
//! farthest from every drawn point (the smallest max |q . P| over all paths, tried every degree)
//! is used, so no path runs off to infinity. -q lands at -s(q) / |s(q)|^2: on the unit circle,
//! opposite q. Drawn: each path q(l) in its colour and -q(l) faint, the ends q1, q2 and their
//! negatives, SLERP's short arc q1 -> q2 and its long arc q1 -> -q2 (the same rotations, the
//! other way round: 2 pi - theta), and the sign choice q1 . q2 >= 0 that slerp, nlerp and the
//! lecture's quaternion distance |q1 - q2| depend on.

use super::super::identity::Identified;
use super::super::primitives::sphere;
use super::super::sphere_view::unit_sphere_backdrop;
use super::super::style::{self, lighten, with_alpha};
use super::super::{Camera, Color, Label, Rect, Scene3d, TextStyle, Tube};
use super::ball::point_label;
use crate::scene::interp::{InterpFrame, InterpScene};
use crate::so3::geodesic::axis_and_angle;
use crate::so3::maps::log;
use crate::so3::quat::{negated, quaternion_from_rotvec, to_quaternion};
use nalgebra::{Point3, Quaternion, UnitQuaternion, Vector3, Vector4};
use std::f64::consts::PI;

/// The farthest a drawn point may be from the centre, in the chart's units (the great circle of
/// the geodesic has radius 1); a path beyond it is cut there.
pub const MAX_RADIUS: f64 = 2.5;

/// A stereographic chart of S^3 for one scene (see the module docs). Vectors are nalgebra's
/// quaternion coordinates (x, y, z, w).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Chart {
    /// e1 = q1, e2 = q1 (0, u), e3.
    pub basis: [Vector4<f64>; 3],
    /// The pole P, orthogonal to the basis: s(P) is at infinity, s(-P) the centre.
    pub pole: Vector4<f64>,
    /// q1, and q2 = q1 exp(theta u / 2) (q1 . q2 = cos(theta / 2) >= 0), the quaternions slerp
    /// and nlerp blend.
    pub ends: [UnitQuaternion<f64>; 2],
}

impl Chart {
    /// The chart of `scene`: its basis from R1 and R2, its pole the farthest from every dense
    /// sample of every path and of its negative.
    pub fn new(scene: &InterpScene) -> Chart {
        let relative = log(&(scene.from.inverse() * scene.to));
        let (u, _) = axis_and_angle(&relative);
        let q1 = to_quaternion(&scene.from);
        let q2 = q1 * quaternion_from_rotvec(&relative);
        let e1 = q1.coords;
        let e2 = (q1.into_inner() * Quaternion::from_imag(u)).coords;
        // An orthonormal basis (f1, f2) of the plane orthogonal to e1 and e2 (Gram-Schmidt of the
        // coordinate axes, the first two that are independent).
        let mut complement: Vec<Vector4<f64>> = Vec::new();
        for k in 0..4 {
            let mut v = Vector4::zeros();
            v[k] = 1.0;
            for b in [e1, e2].iter().chain(complement.iter()) {
                v -= b * b.dot(&v);
            }
            if v.norm() > 0.5 && complement.len() < 2 {
                complement.push(v.normalize());
            }
        }
        let (f1, f2) = (complement[0], complement[1]);
        let points: Vec<Vector4<f64>> = scene
            .curves
            .iter()
            .flat_map(|c| c.samples.iter().map(|s| s.quaternion.coords))
            .collect();
        let worst = |a: f64| {
            let p = f1 * a.cos() + f2 * a.sin();
            points.iter().map(|q| q.dot(&p).abs()).fold(0.0, f64::max)
        };
        // P and -P give the same max |q . P|: half a turn of angles covers every pole.
        let best = (0..180)
            .map(|k| f64::from(k).to_radians())
            .map(|a| (worst(a), a))
            .fold(
                (f64::INFINITY, 0.0),
                |best, c| if c.0 < best.0 { c } else { best },
            )
            .1;
        let pole = f1 * best.cos() + f2 * best.sin();
        let e3 = -f1 * best.sin() + f2 * best.cos();
        Chart {
            basis: [e1, e2, e3],
            pole,
            ends: [q1, q2],
        }
    }

    /// s(q), or None at the pole itself.
    pub fn project(&self, q: &UnitQuaternion<f64>) -> Option<Vector3<f64>> {
        let c = &q.coords;
        let denominator = 1.0 - c.dot(&self.pole);
        (denominator > 1e-12).then(|| {
            Vector3::new(
                c.dot(&self.basis[0]),
                c.dot(&self.basis[1]),
                c.dot(&self.basis[2]),
            ) / denominator
        })
    }

    /// The point of the great circle q1 exp(phi u / 2), phi in radians on S^3 (half the rotation
    /// angle): (cos phi, sin phi, 0) in the chart.
    pub fn great_circle(phi: f64) -> Vector3<f64> {
        Vector3::new(phi.cos(), phi.sin(), 0.0)
    }
}

fn world(p: &Vector3<f64>) -> Point3<f32> {
    Point3::from(p.map(|v| v as f32))
}

/// `points` (chart coordinates, None where not drawable) as tubes: cut where a point is missing
/// or beyond [`MAX_RADIUS`].
fn tubes(points: impl IntoIterator<Item = Option<Vector3<f64>>>, radius: f32, color: Color) -> Vec<Tube> {
    let mut out: Vec<Tube> = Vec::new();
    let mut current: Vec<Point3<f32>> = Vec::new();
    for p in points {
        match p {
            Some(p) if p.norm() <= MAX_RADIUS => current.push(world(&p)),
            _ => {
                if current.len() > 1 {
                    out.push(Tube {
                        points: std::mem::take(&mut current),
                        radius,
                        color,
                    });
                }
                current.clear();
            }
        }
    }
    if current.len() > 1 {
        out.push(Tube {
            points: current,
            radius,
            color,
        });
    }
    out
}

/// The camera: the three-quarter view of the sphere views, far enough for the chart's points
/// (radius at least 1.22, the unit circle with room, at most [`MAX_RADIUS`]).
fn camera(aspect: f32, radius: f32) -> Camera {
    let fov_y = 30.0_f32;
    let half_y = (fov_y.to_radians() / 2.0).tan();
    let half = half_y.min(half_y * aspect);
    Camera::orbit(Point3::origin(), radius / half, 32.0, 20.0, fov_y)
}

/// The 3D scene of the quaternion view in `viewport` at `frame`, with its labels in pixels.
pub fn quaternion_scene(
    scene: &InterpScene,
    chart: &Chart,
    frame: &InterpFrame,
    viewport: Rect,
    text_px: f32,
) -> (Scene3d, Vec<Label>) {
    let extent = scene
        .curves
        .iter()
        .flat_map(|c| c.samples.iter())
        .flat_map(|s| {
            [
                chart.project(&s.quaternion),
                chart.project(&negated(&s.quaternion)),
            ]
        })
        .flatten()
        .map(|p| p.norm())
        .filter(|r| *r <= MAX_RADIUS)
        .fold(1.0, f64::max);
    let mut view = Scene3d::new(
        viewport,
        camera(viewport.w / viewport.h, (1.1 * extent as f32).max(1.22)),
    );
    view.background = Some(style::PANEL_BACKGROUND);
    unit_sphere_backdrop(&mut view);
    let mut labels = Vec::new();
    let mut label = |view: &Scene3d, p: Vector3<f64>, text: &str, color: Color| {
        labels.extend(point_label(
            view,
            world(&p),
            text,
            TextStyle::bold(text_px, color),
        ));
    };
    // SLERP's great circle: the short arc q1 -> q2 (phi in [0, theta / 2]) and the long arc the
    // other way to -q2 (phi in [theta / 2 - pi, 0]), both the rotations from R1 to R2.
    let theta = scene.geodesic_angle();
    let slerp = crate::so3::interp::Method::Slerp.identity().color;
    let arc = |from: f64, to: f64| {
        (0..=96).map(move |k| Some(Chart::great_circle(from + (to - from) * k as f64 / 96.0)))
    };
    view.tubes
        .extend(tubes(arc(0.0, 0.5 * theta), 0.01, with_alpha(slerp, 0.6)));
    let long = lighten(slerp, 0.45);
    for k in 0..24 {
        let (a, b) = (k as f64 / 24.0, (k as f64 + 0.55) / 24.0);
        let span = 0.5 * theta - PI;
        view.tubes.extend(tubes(arc(a * span, b * span), 0.008, long));
    }
    label(
        &view,
        Chart::great_circle(0.5 * (0.5 * theta - PI)) * 1.14,
        "long arc",
        lighten(slerp, 0.2),
    );
    for (m, curve) in scene.curves.iter().enumerate() {
        let color = curve.method.identity().color;
        let faint = with_alpha(lighten(color, 0.25), 0.45);
        let pieces = |upto: f64, sign: f64| {
            let mut piece = 0;
            let mut points = Vec::new();
            for s in curve.samples.iter().take_while(|s| s.lambda <= upto) {
                if s.piece != piece {
                    piece = s.piece;
                    points.push(None);
                }
                let q = if sign < 0.0 {
                    negated(&s.quaternion)
                } else {
                    s.quaternion
                };
                points.push(chart.project(&q));
            }
            points
        };
        let q = frame.methods[m].quaternion;
        let mut so_far = pieces(frame.lambda, 1.0);
        so_far.push(chart.project(&q));
        view.tubes.extend(tubes(pieces(1.0, 1.0), 0.007, faint));
        view.tubes.extend(tubes(so_far, 0.016, color));
        let mut negative = pieces(frame.lambda, -1.0);
        negative.push(chart.project(&negated(&q)));
        view.tubes
            .extend(tubes(negative, 0.009, with_alpha(lighten(color, 0.35), 0.6)));
        for (p, radius, c) in [
            (chart.project(&q), 0.05, color),
            (
                chart.project(&negated(&q)),
                0.035,
                with_alpha(lighten(color, 0.35), 0.75),
            ),
        ] {
            if let Some(p) = p.filter(|p| p.norm() <= MAX_RADIUS) {
                view.meshes.push(sphere(world(&p), radius, c));
            }
        }
    }
    let ghost = with_alpha(style::MUTED_INK, 0.5);
    for (q, name) in [(chart.ends[0], "q₁"), (chart.ends[1], "q₂")] {
        for (q, name, color) in [
            (q, name.to_string(), style::MUTED_INK),
            (negated(&q), format!("−{name}"), lighten(style::MUTED_INK, 0.3)),
        ] {
            if let Some(p) = chart.project(&q).filter(|p| p.norm() <= MAX_RADIUS) {
                view.meshes.push(sphere(world(&p), 0.038, ghost));
                label(&view, p * 1.16, &name, color);
            }
        }
    }
    (view, labels)
}

/// The lines under the quaternion panel (each as wordings from the most explicit to the
/// shortest): what the faint paths are, the sign choice q1 . q2 >= 0 and the two values of the
/// lecture's quaternion distance, and the paths that end at -q2.
pub fn quaternion_info(scene: &InterpScene, chart: &Chart) -> Vec<Vec<String>> {
    let [q1, q2] = chart.ends;
    let dot = q1.coords.dot(&q2.coords);
    let sign = if dot.abs() < 1e-9 {
        vec![
            "q₁·q₂ = 0: q₂ and −q₂ equally near (a half turn)".to_string(),
            "q₁·q₂ = 0: ±q₂ equally near".to_string(),
        ]
    } else {
        vec![
            format!("q₁·q₂ = cos(θ/2) = {dot:.2} ≥ 0: slerp and nlerp blend q₁, q₂"),
            format!("q₁·q₂ = {dot:.2} ≥ 0: blends q₁, q₂ (not −q₂)"),
            format!("q₁·q₂ = {dot:.2} ≥ 0"),
        ]
    };
    let (minus, plus) = ((q1.coords - q2.coords).norm(), (q1.coords + q2.coords).norm());
    let mut lines = vec![
        vec![
            "faint: −q(λ), the same rotation (double cover)".to_string(),
            "faint: −q, the same rotation".to_string(),
            "faint: −q".to_string(),
        ],
        sign,
        vec![
            format!("‖q₁ − q₂‖ = {minus:.2}, but ‖q₁ + q₂‖ = {plus:.2}"),
            format!("‖q₁ ∓ q₂‖ = {minus:.2}, {plus:.2}"),
        ],
    ];
    let at_minus: Vec<&str> = scene
        .curves
        .iter()
        .filter(|c| {
            c.samples
                .last()
                .is_some_and(|s| s.quaternion.coords.dot(&q2.coords) < -1e-9)
        })
        .map(|c| c.method.identity().label)
        .collect();
    if !at_minus.is_empty() {
        lines.push(vec![
            format!("{} ends at −q₂ (the same R₂)", at_minus.join(", ")),
            "ends at −q₂ (the same R₂)".to_string(),
        ]);
    }
    lines
}
