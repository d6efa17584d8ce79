//! The metrics captions say what the picture shows (issue 17): the header gives every metric's
//! value, the default plane holds both rotations, and the R1 and R2 labels never overprint.

use nalgebra::{Rotation3, Vector3};
use so3anim::draw::metrics::draw_frame;
use so3anim::draw::text::measure;
use so3anim::draw::{DrawList, Label, Rect};
use so3anim::scene::metrics::MetricsScene;
use so3anim::so3::metrics::{BallPlane, Metric};
use so3anim::so3::{exp, log};

fn about(axis: [f64; 3], deg: f64) -> Rotation3<f64> {
    exp(&(Vector3::from(axis).normalize() * deg.to_radians()))
}

/// The box a label covers (its anchor accounted for).
fn label_box(l: &Label) -> Rect {
    let [w, h] = measure(&l.text, l.size_px, l.weight);
    let [fx, fy] = so3anim::draw::text::anchor_fraction(l.anchor);
    Rect::new(l.pos[0] - fx * w, l.pos[1] - fy * h, w, h)
}

fn overlap(a: &Rect, b: &Rect) -> bool {
    a.x < b.x + b.w && b.x < a.x + a.w && a.y < b.y + b.h && b.y < a.y + a.h
}

fn labelled<'a>(list: &'a DrawList, text: &str) -> Vec<&'a Label> {
    list.overlay.labels.iter().filter(|l| l.text == text).collect()
}

#[test]
fn the_plane_containing_two_log_vectors_holds_them_and_prefers_coordinate_planes() {
    let cases = [
        (Vector3::new(0.0, 0.0, 3.12), Vector3::new(0.0, 0.0, -3.12)),
        (Vector3::new(0.3, -1.2, 0.7), Vector3::new(-2.0, 0.4, 1.1)),
        (Vector3::new(0.5, 0.5, 0.5), Vector3::new(-0.2, -0.2, -0.2)),
        (Vector3::zeros(), Vector3::new(1.0, 2.0, 2.0)),
        (Vector3::new(1e-13, 2.0, 1.0), Vector3::new(0.0, 1.0, 0.5)),
        (Vector3::zeros(), Vector3::zeros()),
    ];
    for (w1, w2) in cases {
        let plane = BallPlane::containing(&w1, &w2);
        let (u, v) = plane.axes();
        assert!((u.norm() - 1.0).abs() < 1e-12 && (v.norm() - 1.0).abs() < 1e-12 && u.dot(&v).abs() < 1e-12);
        for w in [w1, w2] {
            assert!(plane.distance_from(&w) < 1e-9, "{w} off {plane:?}");
            let (a, b) = plane.coordinates(&w);
            assert!((plane.point(a, b) - w).norm() < 1e-9);
        }
    }
    // About z both: yz holds them (the first coordinate plane that does); about x: xy.
    assert_eq!(
        BallPlane::containing(&Vector3::new(0.0, 0.0, 3.12), &Vector3::new(0.0, 0.0, -3.12)),
        BallPlane::Yz
    );
    assert_eq!(
        BallPlane::containing(&Vector3::x(), &-Vector3::x()),
        BallPlane::Xy
    );
}

#[test]
fn both_rotations_about_z_lie_in_the_default_maps_and_colour_them() {
    // The pair: 179 degrees about z and about -z. In xy every map was one colour.
    let (r1, r2) = (about([0.0, 0.0, 1.0], 179.0), about([0.0, 0.0, 1.0], -179.0));
    let plane = BallPlane::containing(&log(&r1), &log(&r2));
    let scene = MetricsScene::new(r1, r2, plane, 1, true).unwrap();
    assert!(scene.off_plane(&log(&r1)) < 1e-12 && scene.off_plane(&log(&r2)) < 1e-12);
    for slice in &scene.slices {
        let values: Vec<f64> = slice.distances.iter().flatten().copied().collect();
        let (lo, hi) = values
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), d| (lo.min(*d), hi.max(*d)));
        assert!(hi - lo > 0.5, "{:?}: the map spans {lo}..{hi}", slice.metric);
    }
    let manifest = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    assert_eq!(manifest["plane"]["u"], serde_json::json!([0.0, 1.0, 0.0]));
    assert_eq!(manifest["plane"]["v"], serde_json::json!([0.0, 0.0, 1.0]));
    // Both marks are in the plane: no primes.
    let list = draw_frame(&scene, 0, 1280, 720).unwrap();
    assert_eq!(labelled(&list, "R₁").len(), 5);
    assert!(labelled(&list, "R₂′").is_empty());
}

#[test]
fn the_header_gives_every_metric_including_the_lecture_quaternion() {
    let scene = MetricsScene::new(
        about([0.0, 0.0, 1.0], 179.0),
        about([0.0, 0.0, 1.0], -179.0),
        BallPlane::Yz,
        1,
        true,
    )
    .unwrap();
    let list = draw_frame(&scene, 0, 1280, 720).unwrap();
    let header = list
        .overlay
        .labels
        .iter()
        .find(|l| l.text.starts_with("d(R₁, R₂)"))
        .expect("the distances in the header");
    for (m, d) in &scene.distances {
        let label = so3anim::draw::metrics::metric_title(*m).0;
        assert!(
            header.text.contains(&format!("{label} {d:.3}")),
            "{m:?} missing from {}",
            header.text
        );
    }
    let lecture = scene
        .distances
        .iter()
        .find(|(m, _)| *m == Metric::QuaternionLecture)
        .unwrap()
        .1;
    assert!(
        (lecture - 2.0 * 89.5f64.to_radians().sin()).abs() < 1e-9,
        "{lecture}"
    );
}

#[test]
fn close_r1_and_r2_labels_never_overprint() {
    // Two degrees apart across the half turn (the pair), and 3 degrees apart near 0.
    for (r1, r2) in [
        (about([0.0, 0.0, 1.0], 179.0), about([0.0, 0.0, 1.0], -179.0)),
        (about([1.0, 0.0, 0.0], 10.0), about([1.0, 0.0, 0.0], 13.0)),
        (about([1.0, 0.0, 0.0], 40.0), about([1.0, 0.0, 0.0], 40.0)),
    ] {
        let plane = BallPlane::containing(&log(&r1), &log(&r2));
        let scene = MetricsScene::new(r1, r2, plane, 1, true).unwrap();
        for (w, h) in [(1280, 720), (640, 360), (1080, 1080)] {
            let list = draw_frame(&scene, 0, w, h).unwrap();
            let ones = labelled(&list, "R₁");
            let twos = labelled(&list, "R₂");
            let both = labelled(&list, "R₁, R₂");
            // Five heat maps label both; the sweep plot names the two close dots once.
            assert_eq!(twos.len(), 5, "{w}x{h}");
            assert_eq!(ones.len() + both.len(), 6, "{w}x{h}");
            assert_eq!(both.len(), 1, "{w}x{h}: the sweep's markers share one label");
            for a in ones.iter().chain(&both) {
                for b in &twos {
                    assert!(
                        !overlap(&label_box(a), &label_box(b)),
                        "{w}x{h}: {a:?} overprints {b:?}"
                    );
                }
            }
        }
    }
}

#[test]
fn colour_bars_name_their_units_and_mark_pi() {
    use so3anim::draw::metrics::{bar_ticks, bar_unit};
    use std::f64::consts::{PI, SQRT_2};
    // R1 = I: d_R runs to pi, d_H = sqrt(2) d_R to sqrt(2) pi.
    let scene = MetricsScene::new(
        Rotation3::identity(),
        about([0.0, 0.0, 1.0], 90.0),
        BallPlane::Xy,
        1,
        true,
    )
    .unwrap();
    let list = draw_frame(&scene, 0, 1280, 720).unwrap();
    let labels: Vec<&str> = list.overlay.labels.iter().map(|l| l.text.as_str()).collect();
    for unit in ["rad", "√2·rad", "no unit"] {
        assert!(labels.contains(&unit), "{unit} missing");
    }
    assert!(labels.contains(&"π") && labels.contains(&"π/2"));
    assert!(labels.contains(&"√2π"), "{labels:?}");
    assert!(
        labels.iter().any(|l| l.contains("R₁ = I: d_H = √2 d_R")),
        "{labels:?}"
    );
    let geodesic = bar_ticks(Metric::Geodesic, PI);
    assert_eq!(geodesic.last().unwrap(), &(PI, "π".to_string()));
    let hyperbolic = bar_ticks(Metric::Hyperbolic, SQRT_2 * PI);
    assert!(
        hyperbolic
            .iter()
            .any(|(v, l)| (*v - SQRT_2 * PI).abs() < 1e-12 && l == "√2π")
    );
    // Numbers too close to the mark are left out, so no two labels crowd.
    for w in hyperbolic.windows(2) {
        assert!(w[1].0 - w[0].0 > 0.14 * SQRT_2 * PI, "{hyperbolic:?}");
    }
    assert_eq!(bar_unit(Metric::Frobenius), "no unit");
    // Away from the identity the note says what d_H is in general.
    let moved = MetricsScene::new(
        about([1.0, 0.0, 0.0], 150.0),
        about([1.0, 0.0, 0.0], -150.0),
        BallPlane::Xy,
        1,
        true,
    )
    .unwrap();
    let list = draw_frame(&moved, 0, 1280, 720).unwrap();
    assert!(
        list.overlay
            .labels
            .iter()
            .any(|l| l.text.contains("d_H = √2 × an angle in rad"))
    );
}
