//! The metrics picture without a GPU: distances, the marching-squares contours, the colour
//! scale, and the DrawList of the heat maps and the sweep.

use crate::support::assert_labels_inside;

use nalgebra::Vector3;
use so3anim::draw::metrics::{VIRIDIS, colormap, draw_frame, join_segments, marching_squares};
use so3anim::scene::metrics::MetricsScene;
use so3anim::so3::exp;
use so3anim::so3::metrics::{BallPlane, Metric};
use std::f64::consts::PI;

fn about_x(deg: f64) -> nalgebra::Rotation3<f64> {
    exp(&(Vector3::x() * deg.to_radians()))
}

#[test]
fn distances_across_the_half_turn_disagree_as_the_lecture_says() {
    // 150 degrees about x and 150 degrees about -x: 60 degrees apart through the half turn.
    let scene = MetricsScene::new(about_x(150.0), about_x(-150.0), BallPlane::Xy, 1, false).unwrap();
    let d = |m: Metric| scene.distances.iter().find(|(x, _)| *x == m).unwrap().1;
    let theta = 60f64.to_radians();
    assert!((d(Metric::Geodesic) - theta).abs() < 1e-12);
    assert!((d(Metric::Frobenius) - 2.0 * 2f64.sqrt() * (theta / 2.0).sin()).abs() < 1e-12);
    assert!((d(Metric::Quaternion) - 2.0 * (theta / 4.0).sin()).abs() < 1e-12);
    // d_H = sqrt(2) |w2 - w1| = sqrt(2) * 300 degrees: the far way round the ball.
    assert!((d(Metric::Hyperbolic) - 2f64.sqrt() * 300f64.to_radians()).abs() < 1e-12);
    // The lecture's signed quaternions: 2 sin(75 degrees), not 2 sin(15 degrees).
    assert!((d(Metric::QuaternionLecture) - 2.0 * 75f64.to_radians().sin()).abs() < 1e-12);
    let report = scene.report();
    assert_eq!(report.lines().count(), 6);
    assert!(
        report.contains("geodesic") && report.contains("1.047197551 rad"),
        "{report}"
    );
    let json = serde_json::to_value(scene.manifest((320, 180))).unwrap();
    for m in Metric::all() {
        assert_eq!(json["distances"][m.name()].as_f64().unwrap(), d(m));
    }
}

#[test]
fn the_swept_vector_wraps_to_the_far_side_of_the_ball_past_pi() {
    let scene = MetricsScene::new(about_x(150.0), about_x(0.0), BallPlane::Xy, 5, false).unwrap();
    assert!((scene.sweep_axis - Vector3::x()).norm() < 1e-12);
    let before = scene.swept_vector(PI - 0.1);
    let after = scene.swept_vector(PI + 0.1);
    assert!((before - Vector3::x() * (PI - 0.1)).norm() < 1e-9);
    assert!((after + Vector3::x() * (PI - 0.1)).norm() < 1e-9);
    assert_eq!(scene.sweep_angle(0), 0.0);
    assert!((scene.sweep_angle(4) - 2.0 * PI).abs() < 1e-15);
    assert_eq!(scene.plane_coordinates(&Vector3::new(1.0, 2.0, 3.0)), (1.0, 2.0));
    assert!((scene.off_plane(&Vector3::new(1.0, 2.0, 3.0)) - 3.0).abs() < 1e-12);
}

#[test]
fn marching_squares_traces_circles_and_lines() {
    // f = distance from the grid's centre: every contour point within the interpolation error
    // of the circle of radius `level`.
    let n = 41;
    let c = 20.0;
    let radial = |col: usize, row: usize| Some(((col as f64 - c).powi(2) + (row as f64 - c).powi(2)).sqrt());
    // (Levels that pass through no grid point: an exact hit is a degenerate, doubled vertex.)
    for level in [5.3, 12.7] {
        let segments = marching_squares(&radial, n, n, level);
        assert!(segments.len() > 20, "{level}: {}", segments.len());
        for p in segments.iter().flatten() {
            let r = ((p[0] - c).powi(2) + (p[1] - c).powi(2)).sqrt();
            assert!((r - level).abs() < 0.05, "{level}: point at radius {r}");
        }
        // A closed curve: every end point is shared by exactly two segments.
        let ends: Vec<[f64; 2]> = segments.iter().flatten().copied().collect();
        for e in &ends {
            let shared = ends
                .iter()
                .filter(|f| (f[0] - e[0]).abs() + (f[1] - e[1]).abs() < 1e-9)
                .count();
            assert_eq!(shared, 2, "{level}: {e:?}");
        }
        // Joined, the circle is one closed stroke through every segment.
        let lines = join_segments(&segments);
        assert_eq!(lines.len(), 1, "{level}");
        assert_eq!(lines[0].len(), segments.len() + 1);
        assert_eq!(lines[0].first(), lines[0].last());
    }
    // A linear ramp in x: its contour is the vertical line x = level.
    let ramp = |col: usize, _row: usize| Some(col as f64);
    let segments = marching_squares(&ramp, 10, 10, 3.5);
    assert_eq!(segments.len(), 9);
    assert!(segments.iter().flatten().all(|p| (p[0] - 3.5).abs() < 1e-12));
    let lines = join_segments(&segments);
    assert_eq!(lines.len(), 1);
    assert_eq!(lines[0].len(), 10);
    assert_ne!(lines[0].first(), lines[0].last(), "an open line stays open");
    // Nothing where every value is on one side, or missing.
    assert!(marching_squares(&ramp, 10, 10, 20.0).is_empty());
    assert!(marching_squares(&|_, _| None, 10, 10, 1.0).is_empty());
}

#[test]
fn the_colour_scale_runs_dark_to_light_through_its_control_points() {
    let luminance = |c: [f32; 4]| 0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2];
    for (k, p) in VIRIDIS.iter().enumerate() {
        let c = colormap(k as f64 / 4.0);
        assert!((c[0] - p[0]).abs() + (c[1] - p[1]).abs() + (c[2] - p[2]).abs() < 1e-6);
    }
    let mut last = -1.0;
    for k in 0..=100 {
        let l = luminance(colormap(k as f64 / 100.0));
        assert!(l > last, "luminance falls at {k}");
        last = l;
    }
    assert_eq!(colormap(-1.0), colormap(0.0));
    assert_eq!(colormap(f64::NAN), colormap(0.0));
    assert_eq!(colormap(2.0), colormap(1.0));
}

#[test]
fn the_picture_has_a_labelled_heat_map_per_metric_and_the_sweep() {
    let scene = MetricsScene::new(about_x(150.0), about_x(-150.0), BallPlane::Xy, 1, true).unwrap();
    assert_eq!(scene.slices.len(), Metric::all().len());
    for (width, height) in [(1280, 720), (640, 360)] {
        let list = draw_frame(&scene, 0, width, height).unwrap();
        let texts: Vec<&str> = list.overlay.labels.iter().map(|l| l.text.as_str()).collect();
        for name in [
            "geodesic",
            "hyperbolic",
            "Frobenius",
            "quaternion",
            "lecture quaternion",
        ] {
            assert!(texts.contains(&name), "{name}: {texts:?}");
        }
        assert_eq!(texts.iter().filter(|t| t.starts_with("ω_x (rad)")).count(), 5);
        assert_eq!(texts.iter().filter(|t| **t == "↑ ω_y").count(), 5);
        // Cells: one rectangle per cell inside the ball, about pi / 4 of 96^2 per map.
        let cell_rects = list
            .overlay
            .rects
            .iter()
            .filter(|(r, _)| r.w <= 3.0 && r.h <= 3.0)
            .count();
        let expected: usize = scene
            .slices
            .iter()
            .map(|s| s.distances.iter().flatten().count())
            .sum();
        assert!(cell_rects >= expected, "{cell_rects} < {expected}");
        assert!((expected as f64 / (5.0 * 96.0 * 96.0) - PI / 4.0).abs() < 0.01);
        assert_labels_inside(&list);
        assert!(
            list.overlay
                .lines
                .iter()
                .all(|l| l.points.iter().flatten().all(|v| v.is_finite()))
        );
    }
    // A scene made for --data-only has nothing to draw, and says so.
    let data_only = MetricsScene::new(about_x(150.0), about_x(-150.0), BallPlane::Xy, 1, false).unwrap();
    assert!(draw_frame(&data_only, 0, 1280, 720).is_err());
}
