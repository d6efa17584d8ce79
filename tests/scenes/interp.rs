//! The interpolation comparison without a GPU: its frame states, the manifest's numbers (which
//! must be the mathematics library's) and the DrawList of a known frame.

use crate::support::rotation_from_rows;

use nalgebra::Point3;
use so3anim::draw::{AXIS_COLORS, Shape};
use so3anim::scene::interp::InterpScene;
use so3anim::scene::interp::dense::MAX_SAMPLE_STEP;
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::interp::{Interpolation, Method};
use so3anim::so3::maps::{angle, log};
use std::f64::consts::PI;

/// The comparison's methods, in the command's order.
pub const METHODS: [Method; 5] = [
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
            let interpolation = Interpolation::new(m, s.from, s.to);
            for key in [
                "angular_speed",
                "distance_to_geodesic",
                "slerp_lag",
                "distance_to_slerp_at_same_lambda",
            ] {
                let value = f[key][m.name()].as_f64().unwrap();
                assert_eq!(value, json[key][m.name()][i].as_f64().unwrap(), "{key}");
                let expected = match key {
                    "angular_speed" => interpolation.angular_speed(l).unwrap(),
                    "distance_to_geodesic" => interpolation.distance_to_geodesic(l),
                    "slerp_lag" => interpolation.slerp_lag(l).unwrap(),
                    _ => interpolation.distance_to_slerp_at_same_lambda(l),
                };
                assert!((value - expected).abs() < 1e-12, "{key} of {m} at {l}");
            }
            // The ball point is the principal log; the quaternion represents the rotation.
            let ball: Vec<f64> = (0..3).map(|k| f["ball"][m.name()][k].as_f64().unwrap()).collect();
            assert!((nalgebra::Vector3::from_column_slice(&ball) - log(&expected)).norm() < 1e-12);
            let q: Vec<f64> = (0..4)
                .map(|k| f["quaternion"][m.name()][k].as_f64().unwrap())
                .collect();
            let r = so3anim::so3::from_quaternion_wxyz([q[0], q[1], q[2], q[3]]).unwrap();
            assert!(angle(&(r.inverse() * expected)) < 1e-12);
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
    assert_eq!(frames[3]["matrix_before_projection"]["unique"], true);
    // The old, misleading key is gone; the Euler method's angles are recorded.
    assert!(json.get("deviation_from_geodesic").is_none());
    assert_eq!(json["geodesic_reference"], "segment");
    assert_eq!(json["euler_angles"]["from"], "canonical");
    let euler =
        |f: &serde_json::Value| -> Vec<f64> { (0..3).map(|k| f["euler_deg"][k].as_f64().unwrap()).collect() };
    let (e0, e6) = (euler(&frames[0]), euler(&frames[6]));
    let e3 = euler(&frames[3]);
    for k in 0..3 {
        assert!(
            (e3[k] - 0.5 * (e0[k] + e6[k])).abs() < 1e-12,
            "euler_deg is linear"
        );
    }
}

#[test]
fn slerp_speed_is_uniform_and_other_methods_are_not() {
    let s = scene(2);
    let speeds = |c: usize| -> Vec<f64> { s.curves[c].samples.iter().map(|x| x.speed.unwrap()).collect() };
    let spread =
        |v: &[f64]| v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min);
    let theta = s.geodesic_angle();
    assert!(spread(&speeds(0)) < 1e-12 * theta, "slerp speed varies");
    for (c, curve) in s.curves.iter().enumerate().skip(1) {
        assert!(
            spread(&speeds(c)) > 1e-3,
            "{} has uniform speed",
            curve.method.name()
        );
    }
    let off = |c: usize| {
        s.curves[c]
            .samples
            .iter()
            .map(|x| x.distance_to_geodesic)
            .fold(0.0, f64::max)
    };
    assert!(off(0) < 1e-9);
    assert!(off(1) > 0.1, "Euler takes no detour");
    // Matrix + projection and nlerp stay on SLERP's path: only their timing differs.
    for c in [3, 4] {
        assert!(
            off(c) < 1e-9,
            "{} leaves the path by {}",
            s.curves[c].method,
            off(c)
        );
        let apart = s.curves[c]
            .samples
            .iter()
            .map(|x| x.distance_to_slerp)
            .fold(0.0, f64::max);
        let lag = s.curves[c]
            .samples
            .iter()
            .map(|x| x.slerp_lag.unwrap().abs())
            .fold(0.0, f64::max);
        assert!(
            apart > 0.05 && lag > 0.01,
            "{}: {apart} {lag}",
            s.curves[c].method
        );
    }
}

#[test]
fn trails_are_dense_smooth_and_independent_of_the_frame_count() {
    let s = scene(5);
    for (curve, c) in s.curves.iter().enumerate() {
        let mut last = 0;
        for i in 0..5 {
            let f = s.frame(i);
            for axis in 0..3 {
                let pieces = s.trail(curve, axis, f.lambda);
                assert_eq!(pieces.len(), 1, "one continuous piece");
                let t = &pieces[0];
                let tip = f.methods[curve].rotation.matrix().column(axis).into_owned();
                assert!((t.last().unwrap() - tip).norm() < 1e-12);
                assert!(
                    t.iter().all(|p| (p.norm() - 1.0).abs() < 1e-9),
                    "trail off the unit sphere"
                );
                // No chords: consecutive points at most the sample step apart on the sphere.
                for w in t.windows(2) {
                    assert!(
                        (w[0] - w[1]).norm() <= MAX_SAMPLE_STEP * 1.0001,
                        "{} chord",
                        c.method
                    );
                }
                if axis == 0 {
                    assert!(t.len() >= last, "{} trail shrank", c.method.name());
                    last = t.len();
                }
            }
        }
        assert_eq!(last, c.samples.len(), "at l = 1 every sample below 1, then R(1)");
    }
    // The same l gives the same trail whatever the frame count (3 and 91 frames share l = 1/2).
    let (few, many) = (scene(3), scene(91));
    for curve in 0..METHODS.len() {
        assert_eq!(few.trail(curve, 0, 0.5), many.trail(curve, 0, 0.5));
    }
}

#[test]
fn the_drawlist_of_a_known_frame_has_the_moving_triad_and_trails() {
    let s = scene(9);
    let list = so3anim::draw::interp::draw_frame(&s, 4, 1280, 720).unwrap();
    // A panel per method, then the angle-axis ball (the default views).
    assert_eq!(list.scenes.len(), METHODS.len() + 1);
    let f = s.frame(4);
    for (m, (panel, state)) in list.scenes.iter().zip(&f.methods).enumerate() {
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
        assert_eq!(trails[0].points.len(), s.trail(m, 0, f.lambda)[0].len());
    }
    // Every label lies inside the image.
    for l in &list.overlay.labels {
        assert!(
            l.pos[0] >= 0.0 && l.pos[0] <= 1280.0 && l.pos[1] >= 0.0 && l.pos[1] <= 720.0,
            "{l:?}"
        );
    }
}

/// The winding frame: the winding path is on its (closed) geodesic at every frame, while
/// it is far from SLERP at the same l; its path in the angle-axis ball passes through the
/// surface once (at 180 of its 480 degrees).
#[test]
fn winding_is_on_its_geodesic_and_passes_through_the_ball_surface() {
    let s = InterpScene::new(
        from_euler_xyz_degrees(0.0, 0.0, 0.0),
        from_euler_xyz_degrees(0.0, 0.0, 120.0),
        &[Method::Slerp, Method::Winding { turns: 1 }],
        24,
    );
    let json = serde_json::to_value(s.manifest("winding", (320, 180))).unwrap();
    assert_eq!(json["geodesic_reference"], "closed");
    let far = (json["distance_to_slerp_at_same_lambda"]["winding"]
        .as_array()
        .unwrap()
        .iter())
    .map(|v| v.as_f64().unwrap())
    .fold(0.0, f64::max);
    assert!(far > 2.0, "{far}");
    for f in json["frames"].as_array().unwrap() {
        let l = f["lambda"].as_f64().unwrap();
        assert!(f["distance_to_geodesic"]["winding"].as_f64().unwrap() < 1e-12);
        // A turn ahead reads as a turn ahead: mu* = 4 l (480 deg over SLERP's 120).
        let lag = f["slerp_lag"]["winding"].as_f64().unwrap();
        assert!((lag - 3.0 * l).abs() < 1e-9, "lag {lag} at {l}");
    }
    let crossings = json["ball_surface_crossings"]["winding"].as_array().unwrap();
    assert_eq!(crossings.len(), 1);
    let at = crossings[0]["lambda"].as_f64().unwrap();
    assert!((at - 180.0 / 480.0).abs() < 1e-12, "{at}");
    // After it, the path is two strokes: out to the surface, back in from the opposite point.
    let strokes = s.ball_path(1, 0.6);
    assert_eq!(strokes.len(), 2);
    assert!(strokes[0].leaves_through_surface && strokes[1].enters_through_surface);
    let exit = strokes[0].points.last().unwrap();
    let entry = strokes[1].points[0];
    assert!((exit.norm() - PI).abs() < 1e-12 && (exit + entry).norm() < 1e-12);
    assert_eq!(s.ball_path(0, 0.6).len(), 1, "SLERP stays inside");
}

/// At exactly pi the matrix blend jumps: the frame at l = 1/2 says its projection is not unique
/// and has no speed; the jump is recorded with its angle, and the trail breaks there.
#[test]
fn the_half_turn_jump_is_recorded_as_a_jump() {
    let from = from_euler_xyz_degrees(0.0, 0.0, 0.0);
    let to = from_euler_xyz_degrees(0.0, 0.0, 180.0);
    let s = InterpScene::new(from, to, &[Method::Slerp, Method::Matrix, Method::Nlerp], 11);
    let json = serde_json::to_value(s.manifest("interp", (320, 180))).unwrap();
    let frames = json["frames"].as_array().unwrap();
    let middle = &frames[5];
    assert_eq!(middle["lambda"], 0.5);
    assert_eq!(middle["matrix_before_projection"]["unique"], false);
    assert!(middle["angular_speed"]["matrix"].is_null());
    assert!(middle["angular_speed"]["nlerp"].as_f64().is_some());
    let jumps = json["jumps"]["matrix"].as_array().unwrap();
    assert_eq!(jumps.len(), 1);
    assert!((jumps[0]["angle"].as_f64().unwrap() - PI).abs() < 1e-9);
    assert!(json["jumps"]["nlerp"].as_array().unwrap().is_empty());
    assert!(middle["jumps_since_previous_frame"]["matrix"].is_array());
    assert!(frames[6].get("jumps_since_previous_frame").is_none());
    // Every other frame has a finite speed: zero, the blend sits at R1, then at R2.
    for (i, f) in frames.iter().enumerate().filter(|(i, _)| *i != 5) {
        assert!(f["angular_speed"]["matrix"].as_f64().unwrap() < 1e-9, "frame {i}");
    }
    // No speed sample is pi / h; the trail after the jump is two pieces, not a chord.
    assert!(
        s.curves[1]
            .samples
            .iter()
            .all(|x| x.speed.is_none_or(|v| v < 1e-3))
    );
    assert_eq!(s.trail(1, 0, 0.75).len(), 2);
    assert_eq!(s.trail(1, 0, 0.5).len(), 2, "the non-unique point stands alone");
}

/// Typed Euler angles are interpolated as typed, the others as their canonical triple, and the
/// manifest says which.
#[test]
fn typed_euler_angles_are_what_the_euler_method_blends() {
    let deg = |a: [f64; 3]| a.map(f64::to_radians);
    let from = from_euler_xyz_degrees(0.0, 60.0, 0.0);
    let to = from_euler_xyz_degrees(0.0, 120.0, 0.0);
    let typed = InterpScene::with_euler(
        from,
        to,
        [Some(deg([0.0, 60.0, 0.0])), Some(deg([0.0, 120.0, 0.0]))],
        &[Method::Euler],
        5,
    );
    let json = serde_json::to_value(typed.manifest("interp", (320, 180))).unwrap();
    assert_eq!(json["euler_angles"]["to"], "typed");
    let middle: Vec<f64> = (0..3)
        .map(|k| json["frames"][2]["euler_deg"][k].as_f64().unwrap())
        .collect();
    assert!(
        middle[0].abs() < 1e-9 && (middle[1] - 90.0).abs() < 1e-9 && middle[2].abs() < 1e-9,
        "{middle:?}"
    );
    let to_deg: Vec<f64> = (0..3)
        .map(|k| json["euler_to_deg"][k].as_f64().unwrap())
        .collect();
    assert!((to_deg[1] - 120.0).abs() < 1e-9, "{to_deg:?}");
    // Mixed: the end given as a matrix uses its canonical triple (-180, 60, 180).
    let mixed = InterpScene::with_euler(from, to, [Some(deg([0.0, 60.0, 0.0])), None], &[Method::Euler], 5);
    let json = serde_json::to_value(mixed.manifest("interp", (320, 180))).unwrap();
    assert_eq!(json["euler_angles"]["from"], "typed");
    assert_eq!(json["euler_angles"]["to"], "canonical");
    let to_deg: Vec<f64> = (0..3)
        .map(|k| json["euler_to_deg"][k].as_f64().unwrap())
        .collect();
    assert!(
        (to_deg[0].abs() - 180.0).abs() < 1e-9 && (to_deg[1] - 60.0).abs() < 1e-9,
        "{to_deg:?}"
    );
}

/// R1 = R2: nothing moves, every distance is zero, and there is no SLERP timing (null lag).
#[test]
fn equal_ends_have_no_lag_and_zero_distances() {
    let r = from_euler_xyz_degrees(10.0, 20.0, 30.0);
    let s = InterpScene::new(r, r, &METHODS, 4);
    let json = serde_json::to_value(s.manifest("interp", (320, 180))).unwrap();
    for m in METHODS {
        for f in json["frames"].as_array().unwrap() {
            assert!(f["slerp_lag"][m.name()].is_null());
            assert!(f["distance_to_geodesic"][m.name()].as_f64().unwrap() < 1e-12);
            assert!(f["angular_speed"][m.name()].as_f64().unwrap() < 1e-12);
        }
    }
}
