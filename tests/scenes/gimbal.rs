//! The gimbal scene without a GPU: the path of Euler angles as typed, the lock frame, the ghosts
//! of the lost degree of freedom, the topology example and the manifest's fields, checked against
//! the SciPy reference (tests/data/gimbal_reference.json, scripts/gimbal_reference.py) and
//! against properties computed here another way.

use crate::support::rotation_from_rows;
use nalgebra::{Matrix3, Rotation3, Vector3};
use serde_json::Value;
use so3anim::scene::gimbal::{EulerEnd, GimbalScene, ONE_ROTATION_TRIPLES};
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::metrics::geodesic;
use so3anim::so3::quat::from_quaternion_wxyz;

/// The path through the lecture's (45, 90, 45) at its middle frame.
fn through_the_lock(frames: usize) -> GimbalScene {
    GimbalScene::new(
        EulerEnd::typed([0.0, 0.0, 90.0]),
        EulerEnd::typed([90.0, 180.0, 0.0]),
        frames,
    )
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        _ => vec![v.as_f64().expect("number")],
    }
}

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gimbal_reference.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn the_angles_are_interpolated_as_typed() {
    let scene = through_the_lock(11);
    for i in 0..11 {
        let f = scene.frame(i);
        let l = i as f64 / 10.0;
        let expected = [90.0 * l, 180.0 * l, 90.0 - 90.0 * l];
        for k in 0..3 {
            assert!((f.gimbal.euler_deg[k] - expected[k]).abs() < 1e-12, "frame {i}");
        }
        let [a, b, g] = expected;
        assert!(geodesic(&f.gimbal.rotation, &from_euler_xyz_degrees(a, b, g)) < 1e-12);
    }
    // beta = 180 stays 180 (the canonical triple would be (-90, 0, 180)).
    assert_eq!(scene.frame(10).gimbal.euler_deg, [90.0, 180.0, 0.0]);
}

#[test]
fn the_middle_frame_is_the_lock_and_only_it() {
    let scene = through_the_lock(91);
    assert_eq!(scene.lock_frames(), vec![45]);
    let lock = scene.frame(45);
    let g = &lock.gimbal;
    assert!(g.locked);
    for k in 0..3 {
        assert!((g.euler_deg[k] - [45.0, 90.0, 45.0][k]).abs() < 1e-12);
    }
    assert!(g.svd.singular_values[2] < 1e-15, "{:?}", g.svd.singular_values);
    assert!(g.outer_inner_axis_angle_deg < 1e-12);
    assert!(
        (g.ring_axes[2] - g.ring_axes[0]).norm() < 1e-15,
        "the inner axis lies on the outer one"
    );
    // The two ghosts coincide and the compensated move leaves the body where it is.
    assert!(lock.ghosts.apart_deg < 1e-9 && lock.ghosts.compensated_moves_deg < 1e-9);
    assert_eq!(lock.ghosts.compensated_euler_deg[0], g.euler_deg[0] + 30.0);
    assert!((lock.ghosts.compensated_euler_deg[2] - (g.euler_deg[2] - 30.0)).abs() < 1e-12);
    // Near it they do not: one frame (2 deg of beta) away the ghosts are apart.
    let near = scene.frame(44);
    assert!(!near.gimbal.locked);
    assert!((near.gimbal.outer_inner_axis_angle_deg - 2.0).abs() < 1e-9);
    assert!(near.ghosts.apart_deg > 0.5 && near.ghosts.compensated_moves_deg > 0.5);
    assert!(near.gimbal.svd.singular_values[2] > 0.02);
    assert!(near.gimbal.lock_closeness() > 0.8 && near.gimbal.lock_closeness() < 1.0);
    assert_eq!(scene.frame(0).gimbal.lock_closeness(), 0.0);
}

#[test]
fn the_ghosts_match_scipy_at_and_away_from_the_lock() {
    let data = reference();
    for case in data["lost_dof"].as_array().unwrap() {
        let e = numbers(&case["euler_deg"]);
        let scene = GimbalScene::new(
            EulerEnd::typed([e[0], e[1], e[2]]),
            EulerEnd::typed([e[0], e[1], e[2]]),
            1,
        );
        let ghosts = scene.frame(0).ghosts;
        let scipy = |key: &str| rotation_from_rows(&case[key]);
        assert!(geodesic(&ghosts.alpha_turned, &scipy("alpha_ghost")) < 1e-12);
        assert!(geodesic(&ghosts.gamma_turned, &scipy("gamma_ghost")) < 1e-12);
        let apart = case["ghosts_apart_deg"].as_f64().unwrap();
        assert!(
            (ghosts.apart_deg - apart).abs() < 1e-9,
            "{e:?}: {} vs {apart}",
            ghosts.apart_deg
        );
        let moved = case["angle_moved_deg"].as_f64().unwrap();
        assert!((ghosts.compensated_moves_deg - moved).abs() < 1e-9);
        assert_eq!(
            ghosts.compensated_euler_deg.to_vec(),
            numbers(&case["moved_euler_deg"])
        );
    }
}

#[test]
fn the_topology_example_turns_340_degrees_for_20_as_scipy_says() {
    let data = reference();
    let t = &data["topology"];
    let scene = through_the_lock(5);
    let end = scene.topology_at(1.0);
    assert!((end.euler_turned_deg - t["euler_path_turned_deg"].as_f64().unwrap()).abs() < 1e-9);
    assert!((end.geodesic_turned_deg - t["geodesic_angle_deg"].as_f64().unwrap()).abs() < 1e-9);
    // Both paths end at the same rotation, Rx(-170 deg) = Rx(190 deg).
    assert!(geodesic(&end.euler_rotation, &end.geodesic_rotation) < 1e-12);
    // Half way, the Euler path is at alpha = 0 (the identity) while the geodesic is at the half
    // turn about x: the two are 180 deg apart.
    let half = scene.topology_at(0.5);
    assert!(half.euler_alpha_deg.abs() < 1e-12);
    assert!((geodesic(&half.euler_rotation, &half.geodesic_rotation).to_degrees() - 180.0).abs() < 1e-9);
    // The geodesic stays about x, within 10 deg of the ends.
    assert!(geodesic(&half.geodesic_rotation, &from_euler_xyz_degrees(180.0, 0.0, 0.0)) < 1e-12);
}

#[test]
fn the_euler_path_turns_more_than_the_geodesic() {
    // The angle turned along the path, summed over small steps, agrees with E's integral.
    let cases = [
        ([170.0, 0.0, 0.0], [-170.0, 0.0, 0.0], 340.0),
        ([0.0, 0.0, 90.0], [90.0, 180.0, 0.0], f64::NAN),
        ([10.0, 20.0, 30.0], [-40.0, 85.0, 100.0], f64::NAN),
    ];
    for (from, to, exact) in cases {
        let scene = GimbalScene::new(EulerEnd::typed(from), EulerEnd::typed(to), 2);
        let n = 20_000;
        let summed: f64 = (0..n)
            .map(|k| {
                let [a, b] = [k, k + 1].map(|j| {
                    let e = scene.euler_at(j as f64 / n as f64);
                    from_euler_xyz_degrees(e[0], e[1], e[2])
                });
                geodesic(&a, &b).to_degrees()
            })
            .sum();
        let turned = scene.euler_path_turned_deg();
        assert!(
            (turned - summed).abs() < 1e-4,
            "{from:?} -> {to:?}: {turned} vs {summed}"
        );
        if exact.is_finite() {
            assert!((turned - exact).abs() < 1e-9);
        }
        assert!(turned + 1e-9 >= scene.geodesic_angle_deg());
    }
}

#[test]
fn the_plot_samples_touch_zero_at_every_lock_crossing() {
    let scene = GimbalScene::new(
        EulerEnd::typed([0.0, -100.0, 0.0]),
        EulerEnd::typed([0.0, 100.0, 0.0]),
        7,
    );
    let zeros: Vec<f64> = scene
        .dense
        .iter()
        .filter(|d| d.singular_values[2] < 1e-15)
        .map(|d| d.lambda)
        .collect();
    assert_eq!(zeros.len(), 2, "{zeros:?}");
    assert!((zeros[0] - 0.05).abs() < 1e-12 && (zeros[1] - 0.95).abs() < 1e-12);
    assert!(scene.dense.windows(2).all(|w| w[0].lambda < w[1].lambda));
    assert_eq!(scene.dense.first().unwrap().lambda, 0.0);
    assert_eq!(scene.dense.last().unwrap().lambda, 1.0);
}

#[test]
fn a_non_euler_end_becomes_its_canonical_triple() {
    let q = from_quaternion_wxyz([0.5_f64.sqrt(), 0.0, 0.5_f64.sqrt(), 0.0]).unwrap();
    let end = EulerEnd::converted(&q, "quat:0.7071,0,0.7071,0");
    // 90 deg about y: the lock itself, where the canonical triple has gamma = 0.
    assert!(
        (end.euler_deg[1] - 90.0).abs() < 1e-9 && end.euler_deg[2] == 0.0,
        "{:?}",
        end.euler_deg
    );
    assert!(geodesic(&end.rotation(), &q) < 1e-12);
    let general = Rotation3::from_axis_angle(&Vector3::y_axis(), 0.3)
        * Rotation3::from_axis_angle(&Vector3::z_axis(), 1.1);
    let end = EulerEnd::converted(&general, "matrix:...");
    assert!((end.euler_deg[0]).abs() < 1e-12 && (end.euler_deg[1] - 0.3f64.to_degrees()).abs() < 1e-12);
    let scene = GimbalScene::new(EulerEnd::typed([0.0, 0.0, 0.0]), end, 3);
    let json = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(json["to"]["converted_from"], "matrix:...");
    assert!(json["from"].get("converted_from").is_none());
}

#[test]
fn the_manifest_has_every_field_the_frames_draw() {
    let scene = through_the_lock(91);
    let json = serde_json::to_value(scene.manifest((1280, 720))).unwrap();
    assert_eq!(json["mode"], "gimbal");
    assert_eq!(json["lock_frames"], serde_json::json!([45]));
    let frames = json["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 91);
    for (i, f) in frames.iter().enumerate() {
        assert_eq!(f["index"].as_u64().unwrap() as usize, i);
        let e = numbers(&f["euler_deg"]);
        let r = rotation_from_rows(&f["rotation"]);
        assert!(geodesic(&r, &from_euler_xyz_degrees(e[0], e[1], e[2])) < 1e-12);
        let sigma = numbers(&f["euler_rate_singular_values"]);
        assert!(sigma[0] >= sigma[1] && sigma[1] >= sigma[2] && sigma[2] >= 0.0);
        // The axes are E's columns, unit vectors, and E's numerical SVD has the listed values.
        let axes: Vec<Vector3<f64>> = ["outer", "middle", "inner"]
            .iter()
            .map(|k| Vector3::from_column_slice(&numbers(&f["ring_axes"][*k])))
            .collect();
        assert_eq!(axes[0], Vector3::x());
        let e_map = Matrix3::from_row_slice(&numbers(&f["euler_rate_map"]));
        let mut numeric: Vec<f64> = e_map.singular_values().iter().copied().collect();
        numeric.sort_by(|a, b| b.total_cmp(a));
        for k in 0..3 {
            assert!((axes[k].norm() - 1.0).abs() < 1e-14);
            assert!((e_map.column(k) - axes[k]).norm() == 0.0);
            assert!((numeric[k] - sigma[k]).abs() < 1e-13, "frame {i}");
        }
        assert_eq!(f["gimbal_locked"].as_bool().unwrap(), i == 45);
    }
    let triples = &json["one_rotation_triples"];
    assert_eq!(numbers(&triples["triples_deg"]), ONE_ROTATION_TRIPLES.concat());
    assert!(triples["largest_pairwise_angle_deg"].as_f64().unwrap() < 1e-7);
    assert!((json["topology"]["euler_path_turned_deg"].as_f64().unwrap() - 340.0).abs() < 1e-9);
    assert!((json["topology"]["geodesic_angle_deg"].as_f64().unwrap() - 20.0).abs() < 1e-9);
}
