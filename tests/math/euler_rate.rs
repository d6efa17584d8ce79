//! The Euler-rate map E and its closed-form SVD (`so3::euler_rate`) against an independent
//! computation: tests/data/gimbal_reference.json, made by scripts/gimbal_reference.py with SciPy
//! (E by differences of Rotation.from_euler("XYZ"), the ring axes from SciPy rotations) and
//! numpy.linalg.svd. The singular values depend on beta only: both the reference's and ours are
//! checked for that.

use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use serde_json::Value;
use so3anim::so3::euler::from_euler_xyz_degrees;
use so3anim::so3::euler_rate::{
    EulerRateSvd, angular_speed, compensating_gamma_sign, euler_rate_map, outer_inner_axis_angle, ring_axes,
    ring_frames,
};
use so3anim::so3::metrics::geodesic;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/gimbal_reference.json");
    let text = std::fs::read_to_string(path).expect("tests/data/gimbal_reference.json is in the repo");
    serde_json::from_str(&text).expect("valid JSON")
}

fn numbers(v: &Value) -> Vec<f64> {
    match v {
        Value::Array(items) => items.iter().flat_map(numbers).collect(),
        _ => vec![v.as_f64().expect("number")],
    }
}

fn matrix3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_row_slice(&numbers(v))
}

fn radians(deg: &[f64]) -> [f64; 3] {
    [deg[0].to_radians(), deg[1].to_radians(), deg[2].to_radians()]
}

#[test]
fn e_matches_scipy_differences_and_scipy_ring_axes() {
    let data = reference();
    let cases = data["cases"].as_array().expect("cases");
    assert!(cases.len() >= 10);
    for case in cases {
        let deg = numbers(&case["euler_deg"]);
        let [a, b, _] = radians(&deg);
        let e = euler_rate_map(a, b);
        let by_axes = (e - matrix3(&case["ring_axes"])).abs().max();
        assert!(by_axes < 1e-14, "{deg:?}: E vs SciPy ring axes {by_axes:e}");
        // Central differences with h = 1e-6 rad: truncation ~h^2, rounding ~1e-16 / h.
        let by_differences = (e - matrix3(&case["rate_map_by_differences"])).abs().max();
        assert!(
            by_differences < 1e-8,
            "{deg:?}: E vs SciPy differences {by_differences:e}"
        );
        let axes = ring_axes(a, b);
        for (k, axis) in axes.iter().enumerate() {
            assert_eq!(*axis, e.column(k).into_owned());
            assert!((axis.norm() - 1.0).abs() < 1e-15);
        }
    }
}

#[test]
fn singular_values_match_numpy_svd() {
    let data = reference();
    for case in data["cases"].as_array().expect("cases") {
        let deg = numbers(&case["euler_deg"]);
        let [a, b, _] = radians(&deg);
        let ours = EulerRateSvd::new(a, b).singular_values;
        let numpy = numbers(&case["singular_values"]);
        for k in 0..3 {
            assert!(
                (ours[k] - numpy[k]).abs() < 1e-13,
                "{deg:?}: sigma_{k} = {} vs numpy {}",
                ours[k],
                numpy[k]
            );
        }
        assert!(
            ours[0] >= ours[1] && ours[1] >= ours[2] && ours[2] >= 0.0,
            "{ours:?} not descending"
        );
        // A numerical SVD of our own E (nalgebra) agrees too.
        let mut numeric: Vec<f64> = euler_rate_map(a, b).singular_values().iter().copied().collect();
        numeric.sort_by(|x, y| y.total_cmp(x));
        for k in 0..3 {
            assert!(
                (ours[k] - numeric[k]).abs() < 1e-13,
                "{deg:?}: nalgebra sigma_{k} {}",
                numeric[k]
            );
        }
    }
}

#[test]
fn singular_values_depend_on_beta_only_in_the_reference_and_in_ours() {
    let data = reference();
    let cases = data["cases"].as_array().expect("cases");
    let mut compared = 0;
    for (i, p) in cases.iter().enumerate() {
        for q in &cases[i + 1..] {
            let (dp, dq) = (numbers(&p["euler_deg"]), numbers(&q["euler_deg"]));
            if dp[1] != dq[1] || (dp[0] == dq[0] && dp[2] == dq[2]) {
                continue;
            }
            let (sp, sq) = (numbers(&p["singular_values"]), numbers(&q["singular_values"]));
            let (op, oq) = (
                EulerRateSvd::new(dp[0].to_radians(), dp[1].to_radians()).singular_values,
                EulerRateSvd::new(dq[0].to_radians(), dq[1].to_radians()).singular_values,
            );
            for k in 0..3 {
                assert!((sp[k] - sq[k]).abs() < 1e-13, "numpy: {dp:?} vs {dq:?}");
                assert_eq!(op[k], oq[k], "ours: {dp:?} vs {dq:?}");
            }
            compared += 1;
        }
    }
    assert!(
        compared >= 4,
        "the reference needs triples that share beta ({compared})"
    );
}

#[test]
fn the_smallest_singular_value_is_zero_exactly_at_the_lock() {
    for beta in [90.0_f64, -90.0, 270.0] {
        let svd = EulerRateSvd::new(0.3, beta.to_radians());
        assert!(
            svd.singular_values[2] < 1e-15,
            "beta {beta}: {:?}",
            svd.singular_values
        );
        // The slowest rate turns nothing: alpha and gamma cancel.
        let v = svd.slowest_rate();
        assert!((euler_rate_map(0.3, beta.to_radians()) * v).norm() < 1e-15);
        assert!(v[1].abs() < 1e-15 && (v[0].abs() - v[2].abs()).abs() < 1e-15);
    }
    // 1e-4 deg off the lock: sigma_min ~ |cos beta| / sqrt 2, to full relative accuracy.
    let beta = (90.0_f64 - 1e-4).to_radians();
    let sigma_min = EulerRateSvd::new(1.0, beta).singular_values[2];
    let expected = (1e-4_f64).to_radians().sin() / (1.0 + beta.sin()).sqrt();
    assert!(
        (sigma_min / expected - 1.0).abs() < 1e-9,
        "{sigma_min:e} vs {expected:e}"
    );
}

#[test]
fn the_lecture_triples_are_one_rotation_as_scipy_says() {
    let data = reference();
    let entry = &data["one_rotation_triples"];
    let triples: Vec<Vec<f64>> = entry["triples_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(numbers)
        .collect();
    let ours: Vec<_> = triples
        .iter()
        .map(|t| from_euler_xyz_degrees(t[0], t[1], t[2]))
        .collect();
    for (r, scipy) in ours.iter().zip(entry["rotations"].as_array().unwrap()) {
        assert!((r.matrix() - matrix3(scipy)).abs().max() < 1e-14);
    }
    for r in &ours {
        assert!(geodesic(r, &ours[0]) < 1e-7_f64.to_radians());
    }
    assert!(entry["largest_pairwise_angle_deg"].as_f64().unwrap() < 1e-7);
}

#[test]
fn the_compensated_move_leaves_the_body_at_the_lock_as_scipy_says() {
    let data = reference();
    for case in data["lost_dof"].as_array().expect("lost_dof") {
        let e = numbers(&case["euler_deg"]);
        let d = case["delta_deg"].as_f64().unwrap();
        let sign = compensating_gamma_sign(e[1].to_radians());
        let moved_typed = numbers(&case["moved_euler_deg"]);
        assert_eq!(moved_typed, vec![e[0] + d, e[1], e[2] + sign * d]);
        let moved = from_euler_xyz_degrees(e[0] + d, e[1], e[2] + sign * d);
        let angle = geodesic(&moved, &from_euler_xyz_degrees(e[0], e[1], e[2])).to_degrees();
        let scipy = case["angle_moved_deg"].as_f64().unwrap();
        assert!((angle - scipy).abs() < 1e-9, "{e:?}: {angle} vs SciPy {scipy}");
        if e[1].abs() == 90.0 {
            assert!(
                angle < 1e-9,
                "{e:?}: the compensated move turned the body {angle} deg"
            );
        } else {
            assert!(
                angle > 1.0,
                "{e:?}: away from the lock the compensated move turns the body"
            );
        }
    }
}

#[test]
fn the_rings_carry_each_other_and_their_axes_are_e_columns() {
    let (a, b, g) = (0.7, -0.4, 2.1);
    let [outer, middle, inner] = ring_frames(a, b, g);
    let axes = ring_axes(a, b);
    assert!((outer * Vector3::x() - axes[0]).norm() < 1e-15);
    assert!((middle * Vector3::y() - axes[1]).norm() < 1e-15);
    assert!((inner * Vector3::z() - axes[2]).norm() < 1e-15);
    assert!((inner.matrix() - so3anim::so3::from_euler_xyz(a, b, g).matrix()).norm() < 1e-15);
    // The middle ring's axis is the outer ring's y, the inner's the middle ring's z.
    assert!((outer * Vector3::y() - axes[1]).norm() < 1e-15);
    assert!((middle * Vector3::z() - axes[2]).norm() < 1e-15);
}

#[test]
fn the_outer_and_inner_axes_meet_at_the_lock() {
    for (beta, expected) in [
        (0.0, 90.0),
        (60.0, 30.0),
        (90.0, 0.0),
        (-90.0, 0.0),
        (120.0, 30.0),
        (-150.0, 60.0),
    ] {
        let angle = outer_inner_axis_angle(f64::to_radians(beta)).to_degrees();
        assert!((angle - expected).abs() < 1e-12, "beta {beta}: {angle}");
        let axes = ring_axes(0.4, f64::to_radians(beta));
        let by_dot = axes[0].dot(&axes[2]).abs().min(1.0).acos().to_degrees();
        assert!((angle - by_dot).abs() < 1e-6, "beta {beta}: {angle} vs {by_dot}");
    }
}

proptest! {
    #[test]
    fn angular_speed_is_the_norm_of_e_times_the_rates(
        a in -3.2..3.2f64, b in -3.2..3.2f64,
        da in -5.0..5.0f64, db in -5.0..5.0f64, dg in -5.0..5.0f64,
    ) {
        let rates = Vector3::new(da, db, dg);
        let direct = (euler_rate_map(a, b) * rates).norm();
        prop_assert!((angular_speed(b, &rates) - direct).abs() < 1e-12 * (1.0 + direct));
        let svd = EulerRateSvd::new(a, b);
        let s = svd.singular_values;
        prop_assert!(direct <= s[0] * rates.norm() + 1e-12);
        prop_assert!(direct >= s[2] * rates.norm() - 1e-12);
        let e = svd.left * Matrix3::from_diagonal(&Vector3::from(s)) * svd.right.transpose();
        prop_assert!((e - euler_rate_map(a, b)).norm() < 1e-13);
    }
}
