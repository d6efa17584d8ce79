//! The interpolation comparison without a GPU: its frame states, the manifest's numbers (which
//! must be the mathematics library's) and the DrawList of a known frame.

use crate::support::rotation_from_rows;

use nalgebra::Point3;
use so3anim::draw::{AXIS_COLORS, Shape};
use so3anim::scene::interp::{DENSE_SAMPLES, InterpScene};
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::interp::{Interpolation, Method};

const METHODS: [Method; 5] = [
    Method::Slerp,
    Method::Euler,
    Method::AxisAngle,
    Method::Matrix,
    Method::Nlerp,
];

fn scene(frames: usize) -> InterpScene {
    InterpScene::new(
        from_euler_xyz_degrees(10.0, 20.0, 30.0),
        from_euler_xyz_degrees(150.0, -60.0, 120.0),
        &METHODS,
        frames,
    )
}

#[test]
fn manifest_rotations_are_the_mathematics_librarys() {
    let s = scene(7);
    let json = serde_json::to_value(s.manifest("interp", (320, 180))).unwrap();
    let frames = json["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 7);
    for (i, f) in frames.iter().enumerate() {
        let l = f["lambda"].as_f64().unwrap();
        assert!((l - i as f64 / 6.0).abs() < 1e-15);
        for m in METHODS {
            let expected = Interpolation::new(m, s.from, s.to).at(l);
            let got = rotation_from_rows(&f["rotations"][m.name()]);
            assert!(
                (got.matrix() - expected.matrix()).norm() < 1e-15,
                "{} at l = {l}",
                m.name()
            );
            let speed = f["angular_speed"][m.name()].as_f64().unwrap();
            assert_eq!(speed, json["angular_speed"][m.name()][i].as_f64().unwrap());
        }
    }
    // The first and last frames are the endpoints for every method.
    for m in METHODS {
        assert!(
            (rotation_from_rows(&frames[0]["rotations"][m.name()]).matrix() - s.from.matrix()).norm() < 1e-9
        );
        assert!(
            (rotation_from_rows(&frames[6]["rotations"][m.name()]).matrix() - s.to.matrix()).norm() < 1e-9
        );
    }
    // Only the matrix method reports its unprojected blend, whose determinant dips below 1 inside.
    let det = frames[3]["matrix_before_projection"]["determinant"]
        .as_f64()
        .unwrap();
    assert!(det < 0.99 && det > 0.0, "{det}");
}

#[test]
fn slerp_speed_is_uniform_and_other_methods_are_not() {
    let s = scene(2);
    let spread =
        |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
    let theta = s.geodesic_angle();
    assert!(
        spread(&s.curves[0].dense_speed) < 1e-6 * theta,
        "slerp speed varies"
    );
    for c in &s.curves[1..] {
        assert!(
            spread(&c.dense_speed) > 1e-3,
            "{} has uniform speed",
            c.method.name()
        );
    }
    assert!(s.curves[0].dense_deviation.iter().all(|d| d.abs() < 1e-9));
    assert!(
        s.curves[1].dense_deviation.iter().cloned().fold(0.0, f64::max) > 0.1,
        "Euler takes no detour"
    );
}

#[test]
fn trails_grow_with_lambda_and_end_at_the_current_axis_tips() {
    let s = scene(5);
    for (curve, c) in s.curves.iter().enumerate() {
        let mut last = 0;
        for i in 0..5 {
            let f = s.frame(i);
            for axis in 0..3 {
                let t = s.trail(curve, axis, f.lambda);
                let tip = f.methods[curve].rotation.matrix().column(axis).into_owned();
                assert!((t.last().unwrap() - tip).norm() < 1e-12);
                assert!(
                    t.iter().all(|p| (p.norm() - 1.0).abs() < 1e-9),
                    "trail off the unit sphere"
                );
                if axis == 0 {
                    assert!(t.len() >= last, "{} trail shrank", c.method.name());
                    last = t.len();
                }
            }
        }
        assert_eq!(
            last,
            DENSE_SAMPLES + 1,
            "at l = 1 every sample below 1, then R(1)"
        );
    }
}

#[test]
fn the_drawlist_of_a_known_frame_has_the_moving_triad_and_trails() {
    let s = scene(9);
    let list = so3anim::draw::interp::draw_frame(&s, 4, 1280, 720).unwrap();
    assert_eq!(list.scenes.len(), METHODS.len());
    let f = s.frame(4);
    for (panel, state) in list.scenes.iter().zip(&f.methods) {
        // Full-opacity cones are the moving triad's arrow heads; their tips are R(l)'s columns.
        let heads: Vec<_> = panel
            .meshes
            .iter()
            .filter(|m| {
                m.shape == Shape::Cone && m.color[3] == 1.0 && AXIS_COLORS.iter().any(|c| c == &m.color)
            })
            .collect();
        assert_eq!(heads.len(), 3);
        for (axis, head) in heads.iter().enumerate() {
            let tip = head.transform.transform_point(&Point3::new(0.0, 0.0, 1.0));
            let expected = state.rotation.matrix().column(axis).map(|v| v as f32);
            assert!(
                (tip.coords - expected).norm() < 1e-4,
                "axis {axis}: {tip} vs {expected}"
            );
        }
        let trails: Vec<_> = panel
            .tubes
            .iter()
            .filter(|t| t.points.len() > 2 && t.radius > 0.01)
            .collect();
        assert_eq!(trails.len(), 3, "three axis-tip trails");
        assert_eq!(trails[0].points.len(), s.trail(0, 0, f.lambda).len());
    }
    // Every label lies inside the image.
    for l in &list.overlay.labels {
        assert!(
            l.pos[0] >= 0.0 && l.pos[0] <= 1280.0 && l.pos[1] >= 0.0 && l.pos[1] <= 720.0,
            "{l:?}"
        );
    }
}
