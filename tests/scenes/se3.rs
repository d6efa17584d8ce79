//! The se3 mode without a GPU: both paths from T1 to T2 (the lecture's origin on a straight line,
//! the screw's on a helix about the screw axis, the same rotation on both), the manifest's
//! numbers, and the layout at the slide sizes.

use crate::support::{SLIDE_SIZES, assert_labels_inside};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use so3anim::draw::animation::{Animation, Se3Animation};
use so3anim::scene::se3::Se3Scene;

fn pose(axis: [f64; 3], degrees: f64, p: [f64; 3]) -> Isometry3<f64> {
    let axis = nalgebra::Unit::new_normalize(Vector3::from(axis));
    Isometry3::from_parts(
        Translation3::new(p[0], p[1], p[2]),
        UnitQuaternion::from_axis_angle(&axis, degrees.to_radians()),
    )
}

/// A start that is not the identity, so that T1's frame matters.
fn scene(frames: usize) -> Se3Scene {
    Se3Scene::new(
        pose([0.0, 1.0, 0.0], 30.0, [0.0, 0.0, 1.0]),
        pose([1.0, 1.0, 0.0], 120.0, [1.5, -0.5, 0.4]),
        "euler:0,30,0@0,0,1",
        "axis-angle:1,1,0,120@1.5,-0.5,0.4",
        frames,
    )
}

#[test]
fn both_paths_run_from_t1_to_t2_with_the_same_rotation() {
    let s = scene(9);
    let close = |a: &Isometry3<f64>, b: &Isometry3<f64>| (a.to_homogeneous() - b.to_homogeneous()).norm();
    let first = s.frame(0);
    let last = s.frame(8);
    for p in [&first.lecture, &first.screw] {
        assert!(close(p, &s.from) < 1e-12);
    }
    for p in [&last.lecture, &last.screw] {
        assert!(close(p, &s.to) < 1e-12, "{}", close(p, &s.to));
    }
    for d in &s.dense {
        assert!(
            d.lecture.rotation.angle_to(&d.screw.rotation) < 1e-12,
            "l = {}",
            d.lambda
        );
    }
    assert!(first.distance() < 1e-12 && last.distance() < 1e-12);
    let (largest, at) = s.largest_distance();
    assert!(largest > 0.1 && at > 0.2 && at < 0.8, "{largest} at {at}");
}

#[test]
fn the_lecture_origin_runs_straight_and_the_screw_origin_on_a_helix() {
    let s = scene(5);
    let (p1, p2) = (s.from.translation.vector, s.to.translation.vector);
    let axis = s.screw.direction.unwrap();
    let q = s.screw.point.coords;
    let radial = |p: &Vector3<f64>| {
        let v = p - q;
        (v - axis * axis.dot(&v)).norm()
    };
    let r0 = radial(&p1);
    assert!(r0 > 0.1);
    for d in &s.dense {
        let l = d.lambda;
        let lecture = d.lecture.translation.vector;
        assert!(
            (lecture - (p1 + (p2 - p1) * l)).norm() < 1e-12,
            "straight at l = {l}"
        );
        let screw = d.screw.translation.vector;
        // Constant distance from the axis, and a slide along it linear in l.
        assert!((radial(&screw) - r0).abs() < 1e-12, "helix radius at l = {l}");
        let slide = axis.dot(&(screw - p1));
        assert!(
            (slide - l * s.screw.translation_along_axis).abs() < 1e-12,
            "pitch at l = {l}"
        );
    }
    // The axis is the world axis of T2 T1^-1: it maps the axis onto itself, slid by d.
    let world_motion = s.to * s.from.inverse();
    let moved = world_motion * s.screw.point;
    assert!((moved - (s.screw.point + axis * s.screw.translation_along_axis)).norm() < 1e-12);
}

#[test]
fn the_manifest_has_both_poses_per_frame_and_the_screw_once() {
    let s = scene(3);
    let m = serde_json::to_value(s.manifest((640, 360))).unwrap();
    assert_eq!(m["mode"], "se3");
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 3);
    for f in frames {
        for path in ["lecture", "screw"] {
            let rows = f["poses"][path].as_array().unwrap();
            assert_eq!(rows.len(), 4);
            assert_eq!(rows[3], serde_json::json!([0.0, 0.0, 0.0, 1.0]));
            // Row-major: the translation is the last column.
            let o = f["origins"][path].as_array().unwrap();
            for k in 0..3 {
                assert_eq!(rows[k][3], o[k]);
            }
        }
    }
    let d = m["screw_axis"]["direction"].as_array().unwrap();
    assert_eq!(d.len(), 3);
    // The angle of T1^-1 T2, the geodesic angle between the rotations.
    let angle = s.from.rotation.angle_to(&s.to.rotation);
    assert!((m["angle"].as_f64().unwrap() - angle).abs() < 1e-12);
    assert!(m["pitch"].as_f64().unwrap().is_finite());
    // No rotation: no finite pitch (null, never NaN), the paths coincide.
    let pure = Se3Scene::new(
        Isometry3::identity(),
        pose([0.0, 0.0, 1.0], 0.0, [1.0, 2.0, 0.0]),
        "a",
        "b",
        3,
    );
    let m = serde_json::to_value(pure.manifest((640, 360))).unwrap();
    assert!(m["pitch"].is_null());
    assert_eq!(m["largest_distance"], 0.0);
    assert!(pure.dense.iter().all(|d| d.distance() < 1e-15));
}

/// Every slide size lays out (or names the size that does), with every label inside the image;
/// so do a pure translation and no motion at all.
#[test]
fn the_layout_fits_the_slide_sizes() {
    let scenes = [
        scene(5),
        Se3Scene::new(
            Isometry3::identity(),
            pose([0.0, 0.0, 1.0], 0.0, [1.0, 2.0, 0.0]),
            "a",
            "b",
            5,
        ),
        Se3Scene::new(Isometry3::identity(), Isometry3::identity(), "a", "a", 5),
    ];
    for (w, h) in SLIDE_SIZES {
        for s in &scenes {
            let a = Se3Animation::new(s.clone(), w, h);
            let list = a.draw(2).unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
            assert_labels_inside(&list);
            assert_eq!(list.scenes.len(), 1);
            for p in list.overlay.lines.iter().flat_map(|l| &l.points) {
                assert!(p[0].is_finite() && p[1].is_finite());
            }
        }
    }
    let small = Se3Animation::new(scene(3), 200, 120)
        .draw(0)
        .unwrap_err()
        .to_string();
    assert!(
        small.starts_with("--size 200x120 is too small for the se3 layout: give at least "),
        "{small}"
    );
}

mod compose {
    use crate::support::{SLIDE_SIZES, assert_labels_inside};
    use nalgebra::{Point3, Vector3};
    use so3anim::draw::animation::{Animation, ComposeAnimation};
    use so3anim::scene::se3_compose::{ComposeScene, Order};
    use so3anim::se3::Twist;
    use std::f64::consts::FRAC_PI_2;

    fn twist(v: [f64; 6]) -> Twist {
        Twist::new(Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]))
    }

    fn scene(frames: usize) -> ComposeScene {
        ComposeScene::new(
            twist([0.0, 0.0, FRAC_PI_2, 1.0, 0.0, 0.0]),
            twist([FRAC_PI_2, 0.0, 0.0, 0.6, 0.0, 0.0]),
            Point3::new(0.6, 0.3, 0.2),
            frames,
        )
    }

    #[test]
    fn each_order_ends_at_its_product_and_the_orders_differ() {
        let s = scene(9);
        let (e1, e2) = (s.xi1.lecture_transform(), s.xi2.lecture_transform());
        let p = s.point;
        let pts = s.points();
        assert!((pts.xi1_xi2_p - e1 * (e2 * p)).norm() < 1e-15);
        assert!((pts.xi2_xi1_p - e2 * (e1 * p)).norm() < 1e-15);
        // The twist composition of se3 gives the same transform (xi2 in xi1's frame).
        let composed = s.xi1.compose(&s.xi2).lecture_transform();
        assert!((composed.to_homogeneous() - s.composed(Order::Xi1Xi2).to_homogeneous()).norm() < 1e-12);
        for (order, end) in [(Order::Xi1Xi2, pts.xi1_xi2_p), (Order::Xi2Xi1, pts.xi2_xi1_p)] {
            let last = s.state(order, s.moment(8));
            assert_eq!(last.stage, 2);
            assert!((last.point - end).norm() < 1e-12, "{order:?}");
            // Stage 1 ends where stage 2 starts.
            let a = s.state(order, 1.0 - 1e-12);
            let b = s.state(order, 1.0);
            assert!((a.point - b.point).norm() < 1e-9 && a.stage == 1 && b.stage == 2);
        }
        // The lecture's numbers: e^xi1 e^xi2 p = (1.2, 1.2, 0.3), e^xi2 e^xi1 p = (1.3, -0.2, 0.6).
        assert!((pts.xi1_xi2_p - Point3::new(1.2, 1.2, 0.3)).norm() < 1e-12);
        assert!((pts.xi2_xi1_p - Point3::new(1.3, -0.2, 0.6)).norm() < 1e-12);
    }

    /// Stage 2 is the second twist's own motion of p carried by the first twist's frame: xi2
    /// expressed in the frame induced by xi1.
    #[test]
    fn the_second_stage_is_the_second_twist_carried_by_the_first_frame() {
        let s = scene(5);
        let f1 = s.xi1.lecture_transform();
        for k in 0..=10 {
            let l = k as f64 / 10.0;
            let alone = Twist::new(s.xi2.omega * l, s.xi2.t * l).lecture_transform() * s.point;
            let state = s.state(Order::Xi1Xi2, 1.0 + l);
            assert!((state.point - f1 * alone).norm() < 1e-12, "l = {l}");
        }
        // Twists that commute (both about z, translations along z) end at one point.
        let c = ComposeScene::new(
            twist([0.0, 0.0, 0.7, 0.0, 0.0, 0.5]),
            twist([0.0, 0.0, -1.9, 0.0, 0.0, 1.5]),
            Point3::new(0.6, 0.3, 0.2),
            3,
        );
        let pts = c.points();
        assert!((pts.xi1_xi2_p - pts.xi2_xi1_p).norm() < 1e-12);
    }

    #[test]
    fn the_manifest_has_the_four_transforms_and_points() {
        let m = serde_json::to_value(scene(3).manifest((640, 360))).unwrap();
        assert_eq!(m["mode"], "se3-compose");
        for key in ["xi1", "xi2", "xi1_xi2", "xi2_xi1"] {
            assert_eq!(m["transforms"][key].as_array().map(Vec::len), Some(4), "{key}");
        }
        for key in ["p", "xi2_p", "xi1_xi2_p", "xi2_xi1_p"] {
            assert_eq!(m["points"][key].as_array().map(Vec::len), Some(3), "{key}");
        }
        assert!(m["orders_apart"].as_f64().unwrap() > 1.0);
        let frames = m["frames"].as_array().unwrap();
        assert_eq!(frames.len(), 3);
        assert_eq!(frames[0]["xi1_xi2"]["stage"], 1);
        assert_eq!(frames[2]["xi2_xi1"]["stage"], 2);
    }

    #[test]
    fn the_layout_fits_the_slide_sizes() {
        for (w, h) in SLIDE_SIZES {
            let a = ComposeAnimation::new(scene(5), w, h);
            for i in [0, 2, 4] {
                let list = a.draw(i).unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
                assert_labels_inside(&list);
                assert_eq!(list.scenes.len(), 2);
            }
        }
        let small = ComposeAnimation::new(scene(3), 160, 120)
            .draw(0)
            .unwrap_err()
            .to_string();
        assert!(
            small.starts_with("--size 160x120 is too small for the se3 composition layout: give at least "),
            "{small}"
        );
    }
}
