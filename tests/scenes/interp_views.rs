//! The shared views of `interp` and `winding` without a GPU: the angle-axis ball (every path at
//! log R(l) / pi, passages through the surface drawn at antipodal points) and the quaternion
//! double cover (the stereographic chart's facts, q and -q), and their layout at every slide size.

use crate::interp::METHODS;
use crate::support::{SLIDE_SIZES, assert_labels_inside};
use nalgebra::{Point3, Vector3};
use so3anim::draw::identity::Identified;
use so3anim::draw::interp::quaternion::Chart;
use so3anim::draw::interp::{View, draw_frame_in};
use so3anim::draw::{MeshInstance, Rect, Scene3d, Shape};
use so3anim::scene::interp::InterpScene;
use so3anim::so3::euler::from_euler_xyz_degrees as euler;
use so3anim::so3::interp::Method;
use so3anim::so3::maps::log;
use so3anim::so3::quat::negated;
use std::f64::consts::PI;

fn comparison(frames: usize) -> InterpScene {
    InterpScene::new(
        euler(120.0, 20.0, 60.0),
        euler(-100.0, -30.0, -120.0),
        &METHODS,
        frames,
    )
}

fn winding(frames: usize) -> InterpScene {
    InterpScene::new(
        euler(0.0, 0.0, 0.0),
        euler(0.0, 0.0, 120.0),
        &[Method::Slerp, Method::Winding { turns: 1 }],
        frames,
    )
}

fn center(m: &MeshInstance) -> Point3<f32> {
    m.transform.transform_point(&Point3::origin())
}

/// The sphere meshes of `view` of `radius` (to 1e-4) and colour `color`, as their centres.
fn dots(view: &Scene3d, radius: f32, color: [f32; 4]) -> Vec<Point3<f32>> {
    view.meshes
        .iter()
        .filter(|m| {
            m.shape == Shape::Sphere && m.color == color && (m.transform[(0, 0)] - radius).abs() < 1e-4
        })
        .map(center)
        .collect()
}

fn to_f32(v: &Vector3<f64>) -> Vector3<f32> {
    v.map(|x| x as f32)
}

#[test]
fn the_ball_shows_every_current_point_at_its_log_and_angle_axis_as_a_straight_line() {
    let s = comparison(9);
    let list = draw_frame_in(&s, &[View::Sphere, View::Ball], 6, 1280, 720).unwrap();
    assert_eq!(
        list.scenes.len(),
        METHODS.len() + 1,
        "the method panels and the ball"
    );
    let ball = list.scenes.last().unwrap();
    let f = s.frame(6);
    for (m, state) in f.methods.iter().enumerate() {
        let expected = to_f32(&(state.ball / PI));
        let found = dots(ball, 0.05, METHODS[m].identity().color);
        assert!(
            found.iter().any(|p| (p.coords - expected).norm() < 1e-5),
            "{}: no current point at {expected} among {found:?}",
            METHODS[m].name()
        );
    }
    for tube in &ball.tubes {
        for p in &tube.points {
            assert!(p.coords.norm() <= 1.0 + 1e-5, "{p} outside the ball of radius pi");
        }
    }
    // Linear angle-axis blends the logs: its path in the ball is the segment log R1 -> log R2.
    let (w1, w2) = (to_f32(&(log(&s.from) / PI)), to_f32(&(log(&s.to) / PI)));
    let color = Method::AxisAngle.identity().color;
    let strong: Vec<_> = ball
        .tubes
        .iter()
        .filter(|t| t.color == color && t.radius > 0.01)
        .collect();
    assert_eq!(strong.len(), 1, "one stroke: angle-axis stays inside");
    assert!(strong[0].points.len() > 10);
    for p in &strong[0].points {
        let t = (p.coords - w1).dot(&(w2 - w1)) / (w2 - w1).norm_squared();
        assert!((0.0..=0.7501).contains(&t), "{t}");
        assert!(
            (w1 + (w2 - w1) * t - p.coords).norm() < 1e-5,
            "{p} off the segment"
        );
    }
    // The ghosted ends are at log R1 and log R2.
    let ghosts = dots(
        ball,
        0.038,
        so3anim::draw::style::with_alpha(so3anim::draw::style::MUTED_INK, 0.5),
    );
    for w in [w1, w2] {
        assert!(ghosts.iter().any(|p| (p.coords - w).norm() < 1e-5), "{w}");
    }
    assert_labels_inside(&list);
}

/// The winding path turns 480 degrees about z: its log reaches pi at 180 degrees (l = 3/8), leaves
/// through the top of the ball and re-enters at the bottom. Before that no passage is drawn; after
/// it, a dot at both antipodal points and the dotted chord between them.
#[test]
fn a_winding_pass_through_the_surface_is_drawn_at_both_antipodal_points() {
    let s = winding(17);
    let color = Method::Winding { turns: 1 }.identity().color;
    let ball_at = |index: usize| {
        let list = draw_frame_in(&s, &[View::Ball], index, 1280, 720).unwrap();
        assert_eq!(list.scenes.len(), 1, "the ball alone");
        list.scenes[0].clone()
    };
    // Frame 5: l = 0.3125 < 3/8.
    let before = ball_at(5);
    assert!(dots(&before, 0.032, color).is_empty());
    // Frame 8: l = 0.5, 240 degrees turned: log is -120 degrees about z.
    let after = ball_at(8);
    let marks = dots(&after, 0.032, color);
    assert_eq!(marks.len(), 2, "{marks:?}");
    assert!(
        (marks[0].coords - Vector3::new(0.0, 0.0, 1.0)).norm() < 1e-5,
        "exit at the top: {marks:?}"
    );
    assert!(
        (marks[1].coords + marks[0].coords).norm() < 1e-5,
        "re-entry opposite: {marks:?}"
    );
    let current = dots(&after, 0.05, color);
    assert!(
        (current[0].coords - Vector3::new(0.0, 0.0, -120.0 / 180.0)).norm() < 1e-5,
        "{current:?}"
    );
    let strong: Vec<_> = after
        .tubes
        .iter()
        .filter(|t| t.color == color && t.radius > 0.01)
        .collect();
    assert_eq!(strong.len(), 2, "two strokes, cut at the surface");
    let chord = after
        .tubes
        .iter()
        .filter(|t| t.radius < 0.0065 && t.color[..3] == color[..3])
        .count();
    assert!(chord > 5, "the dotted chord: {chord} dashes");
}

/// The chart's facts: q1 at (1, 0, 0), q2 at (cos theta/2, sin theta/2, 0), the geodesic's great
/// circle on the unit circle, -q at -s/|s|^2 (antipodal on the unit circle), the pole orthogonal
/// to q1 and q2 and away from every path.
#[test]
fn the_stereographic_chart_puts_the_geodesic_on_the_unit_circle_and_minus_q_at_the_inverse() {
    for s in [comparison(5), winding(5)] {
        let chart = Chart::new(&s);
        let [q1, q2] = chart.ends;
        let half = 0.5 * s.geodesic_angle();
        assert!((chart.project(&q1).unwrap() - Vector3::x()).norm() < 1e-12);
        assert!((chart.project(&q2).unwrap() - Vector3::new(half.cos(), half.sin(), 0.0)).norm() < 1e-12);
        for (i, a) in chart.basis.iter().chain([&chart.pole]).enumerate() {
            for (j, b) in chart.basis.iter().chain([&chart.pole]).enumerate() {
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((a.dot(b) - expected).abs() < 1e-12, "basis {i}.{j}");
            }
        }
        let mut worst: f64 = 0.0;
        for curve in &s.curves {
            for sample in &curve.samples {
                let q = sample.quaternion;
                worst = worst.max(q.coords.dot(&chart.pole).abs());
                let p = chart.project(&q).unwrap();
                let minus = chart.project(&negated(&q)).unwrap();
                assert!((minus + p / p.norm_squared()).norm() < 1e-9 * (1.0 + minus.norm()));
                if matches!(
                    curve.method,
                    Method::Slerp | Method::Winding { .. } | Method::Nlerp
                ) {
                    assert!(
                        (p.norm() - 1.0).abs() < 1e-9 && p.z.abs() < 1e-9,
                        "{}: {p}",
                        curve.method.name()
                    );
                }
            }
        }
        assert!(worst < 0.75, "the pole is {worst} from a path");
    }
}

#[test]
fn the_quaternion_view_draws_q_and_minus_q_of_every_method() {
    let s = comparison(9);
    let chart = Chart::new(&s);
    let list = draw_frame_in(&s, &View::ALL, 3, 1280, 720).unwrap();
    assert_eq!(list.scenes.len(), METHODS.len() + 2);
    let view = list.scenes.last().unwrap();
    let f = s.frame(3);
    for (m, state) in f.methods.iter().enumerate() {
        let color = METHODS[m].identity().color;
        let p = to_f32(&chart.project(&state.quaternion).unwrap());
        assert!(
            dots(view, 0.05, color)
                .iter()
                .any(|d| (d.coords - p).norm() < 1e-5),
            "{}",
            METHODS[m].name()
        );
        let minus = to_f32(&chart.project(&negated(&state.quaternion)).unwrap());
        let faint = view
            .meshes
            .iter()
            .filter(|mesh| mesh.shape == Shape::Sphere && (mesh.transform[(0, 0)] - 0.035).abs() < 1e-4)
            .map(center);
        assert!(
            faint.into_iter().any(|d| (d.coords - minus).norm() < 1e-5),
            "-q of {}",
            METHODS[m].name()
        );
    }
    let texts: Vec<&str> = list.overlay.labels.iter().map(|l| l.text.as_str()).collect();
    for name in ["q₁", "q₂", "−q₁", "−q₂"] {
        assert!(texts.contains(&name), "{name} in {texts:?}");
    }
    assert!(
        texts.iter().any(|t| t.starts_with("q₁·q₂ = ")),
        "the sign choice: {texts:?}"
    );
    assert_labels_inside(&list);
}

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a.x < b.x + b.w - 0.5 && b.x < a.x + a.w - 0.5 && a.y < b.y + b.h - 0.5 && b.y < a.y + a.h - 0.5
}

/// Every slide size of the team's rules lays out every choice of views, interp and winding alike:
/// the 3D views inside the image, none over another, square enough to read, labels inside.
#[test]
fn every_choice_of_views_lays_out_at_every_slide_size() {
    let scenes = [comparison(3), winding(3)];
    let choices: [&[View]; 5] = [
        &View::DEFAULT,
        &View::ALL,
        &[View::Ball],
        &[View::Quaternion, View::Ball],
        &[View::Sphere],
    ];
    for (width, height) in SLIDE_SIZES {
        for s in &scenes {
            for views in choices {
                let list = draw_frame_in(s, views, 1, width, height)
                    .unwrap_or_else(|e| panic!("{views:?} at {width}x{height}: {e}"));
                let shared = views.iter().filter(|v| v.is_shared()).count();
                let panels = if views.contains(&View::Sphere) {
                    s.curves.len()
                } else {
                    0
                };
                assert_eq!(list.scenes.len(), panels + shared);
                for (i, a) in list.scenes.iter().enumerate() {
                    let v = &a.viewport;
                    assert!(
                        v.x >= 0.0 && v.y >= 0.0 && v.x + v.w <= width as f32 && v.y + v.h <= height as f32,
                        "{views:?} at {width}x{height}: {v:?} leaves the image"
                    );
                    assert!(
                        v.w.min(v.h) >= 48.0,
                        "{views:?} at {width}x{height}: {v:?} too small"
                    );
                    for b in &list.scenes[i + 1..] {
                        assert!(
                            !overlaps(v, &b.viewport),
                            "{views:?} at {width}x{height}: {v:?} and {:?}",
                            b.viewport
                        );
                    }
                }
                assert_labels_inside(&list);
            }
        }
    }
}
