//! Cross-check against SciPy (scipy.spatial.transform): the values in
//! tests/data/scipy_reference.json come from scripts/scipy_reference.py (run it to regenerate).
//! Every comparison is to 1e-12 unless the quantity is ill-conditioned, which is said where so.

use nalgebra::{Isometry3, Matrix3, Matrix4, Rotation3, Vector3};
use serde_json::Value;
use so3anim::se3::{self, Se3Tangent};
use so3anim::so3::{
    Interpolation, Method, euler, exp, from_euler_xyz, gimbal_lock_proximity, log, project_to_so3,
    quat::wxyz, to_euler_xyz, to_quaternion,
};

const TOL: f64 = 1e-12;

fn reference() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/scipy_reference.json");
    let text = std::fs::read_to_string(path).expect("tests/data/scipy_reference.json is in the repo");
    serde_json::from_str(&text).expect("valid JSON")
}

fn numbers(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .flat_map(|x| match x {
            Value::Array(_) => numbers(x),
            _ => vec![x.as_f64().expect("number")],
        })
        .collect()
}

fn vector3(v: &Value) -> Vector3<f64> {
    Vector3::from_column_slice(&numbers(v))
}

/// A row-major nested 3x3 array.
fn matrix3(v: &Value) -> Matrix3<f64> {
    Matrix3::from_row_slice(&numbers(v))
}

fn rotation(v: &Value) -> Rotation3<f64> {
    Rotation3::from_matrix_unchecked(matrix3(v))
}

fn max_abs_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

fn cases<'a>(data: &'a Value, key: &str) -> &'a Vec<Value> {
    let list = data[key].as_array().unwrap_or_else(|| panic!("missing {key}"));
    assert!(!list.is_empty(), "no cases for {key}");
    list
}

#[test]
fn euler_xyz_matches_scipy_both_ways() {
    let data = reference();
    for case in cases(&data, "euler_xyz") {
        let a = numbers(&case["angles"]);
        let r = from_euler_xyz(a[0], a[1], a[2]);
        let expected = matrix3(&case["matrix"]);
        assert!((r.matrix() - expected).abs().max() < TOL, "from_euler {a:?}");
        // The inverse map is ill-conditioned near gimbal lock: alpha and gamma move as
        // eps / |cos beta| (SciPy itself is off by 1e-10 at 1e-6 rad from the lock), so the
        // angles are compared where |cos beta| > 1e-3 and at the exact lock, where both
        // libraries set gamma = 0.
        let scipy = numbers(&case["as_euler"]);
        let ours = to_euler_xyz(&rotation(&case["matrix"]));
        let locked = case["gimbal_locked"].as_bool().unwrap();
        if locked || gimbal_lock_proximity(&r) > 1e-3 {
            assert!(
                max_abs_diff(&ours, &scipy) < TOL,
                "to_euler {a:?}: {ours:?} vs {scipy:?}"
            );
        }
        if locked {
            assert!(euler::is_gimbal_locked(&r) && ours[2] == 0.0);
        }
    }
}

#[test]
fn exp_and_log_match_scipy_rotvec() {
    let data = reference();
    for case in cases(&data, "rotvec") {
        let w = vector3(&case["rotvec"]);
        let expected = matrix3(&case["matrix"]);
        assert!((exp(&w).matrix() - expected).abs().max() < TOL, "exp {w}");
        let back = log(&rotation(&case["matrix"]));
        let scipy = vector3(&case["as_rotvec"]);
        assert!((back - scipy).abs().max() < TOL, "log {w}: {back} vs {scipy}");
    }
    for case in cases(&data, "matrix_log") {
        let r = rotation(&case["matrix"]);
        let scipy = vector3(&case["as_rotvec"]);
        assert!(
            (log(&r) - scipy).abs().max() < TOL,
            "log of matrix: {} vs {scipy}",
            log(&r)
        );
        let q = wxyz(&to_quaternion(&r));
        let expected = numbers(&case["as_quat_wxyz"]);
        // Both put w >= 0; SciPy's w = 0 tie rule (first non-zero component positive) differs
        // from ours (largest component positive), but none of these cases is a half turn.
        assert!(
            max_abs_diff(&q, &expected) < TOL,
            "quaternion {q:?} vs {expected:?}"
        );
    }
}

#[test]
fn slerp_and_quaternion_slerp_match_scipy_slerp() {
    let data = reference();
    for case in cases(&data, "slerp") {
        let (r1, r2) = (rotation(&case["from"]), rotation(&case["to"]));
        let lambdas = numbers(&case["lambdas"]);
        let expected = case["rotations"].as_array().unwrap();
        for method in [Method::Slerp, Method::QuatSlerp] {
            let interpolation = Interpolation::new(method, r1, r2);
            for (l, m) in lambdas.iter().zip(expected) {
                let ours = interpolation.at(*l);
                let diff = (ours.matrix() - matrix3(m)).abs().max();
                assert!(diff < TOL, "{method} at {l}: off by {diff:e}");
            }
        }
    }
}

#[test]
fn projection_matches_the_svd_nearest_rotation() {
    let data = reference();
    for case in cases(&data, "projection") {
        let m = matrix3(&case["matrix"]);
        let p = project_to_so3(&m);
        let expected = matrix3(&case["projection"]);
        assert!(
            (p.rotation.matrix() - expected).abs().max() < TOL,
            "projection of {m}"
        );
        let s = vector3(&case["singular_values"]);
        assert!((p.singular_values - s).abs().max() < TOL);
        assert!((p.determinant - case["determinant"].as_f64().unwrap()).abs() < TOL);
        assert!(!p.degenerate);
    }
}

#[test]
fn true_se3_exp_and_log_match_scipy_rigid_transform() {
    let data = reference();
    for case in cases(&data, "se3_exp") {
        let xi = Se3Tangent::new(vector3(&case["rho"]), vector3(&case["omega"]));
        let expected = Matrix4::from_row_slice(&numbers(&case["matrix"]));
        let ours = se3::exp(&xi).to_homogeneous();
        assert!(
            (ours - expected).abs().max() < TOL,
            "exp {xi:?}: {ours} vs {expected}"
        );
        let coordinates = numbers(&case["as_exp_coords"]);
        let transform: Isometry3<f64> = se3::exp(&xi);
        let back = se3::log(&transform);
        let ours = [back.omega.as_slice(), back.rho.as_slice()].concat();
        assert!(
            max_abs_diff(&ours, &coordinates) < TOL,
            "log: {ours:?} vs {coordinates:?}"
        );
    }
}

/// The interpolation comparison against tests/data/scipy_interp_reference.json
/// (scripts/scipy_interp_reference.py): every method's curve built from its definition with SciPy
/// and numpy, its speed by a central difference (h = 1e-6), the distance to SLERP's segment by a
/// grid search refined with scipy.optimize, the rotation vector and a sign-continuous quaternion.
/// Tolerances: curves, rotation vectors, quaternions and d_R(R(l), SLERP(l)) 1e-12; speeds 1e-6
/// relative (the difference's O(h^2) and 1e-16 / h); the distance to the segment 1e-7 (SciPy's
/// magnitude near 0 carries ~sqrt(eps) of error, its minimiser xatol 1e-13) and mu* 1e-6 where
/// the nearest point is well conditioned (distance below 1e-6, or a unique interior minimum).
#[test]
fn interpolation_quantities_match_scipy() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/scipy_interp_reference.json"
    );
    let text = std::fs::read_to_string(path).expect("tests/data/scipy_interp_reference.json is in the repo");
    let data: Value = serde_json::from_str(&text).expect("valid JSON");
    let all = data["cases"].as_array().expect("cases");
    assert!(all.len() >= 7);
    for case in all {
        let name = case["name"].as_str().unwrap();
        let (r1, r2) = (rotation(&case["from"]), rotation(&case["to"]));
        let euler_ends: Vec<Vec<f64>> = (0..2).map(|k| numbers(&case["euler_deg"][k])).collect();
        let lambdas = numbers(&case["lambdas"]);
        for (method_name, rows) in case["methods"].as_object().unwrap() {
            let method: Method = method_name.parse().unwrap();
            let interpolation = if method == Method::Euler {
                let rad = |v: &Vec<f64>| [v[0].to_radians(), v[1].to_radians(), v[2].to_radians()];
                // Canonical triples are ours and SciPy's alike (checked in euler_xyz_matches_scipy).
                Interpolation::euler_between(rad(&euler_ends[0]), rad(&euler_ends[1]))
            } else {
                Interpolation::new(method, r1, r2)
            };
            let geodesic = interpolation.slerp_geodesic();
            for (k, &l) in lambdas.iter().enumerate() {
                let at = format!("{name}: {method_name} at {l}");
                let value = |key: &str| rows[key][k].as_f64().unwrap();
                let r = interpolation.at(l);
                let expected = matrix3(&rows["rotations"][k]);
                assert!((r.matrix() - expected).abs().max() < TOL, "{at}: rotation");
                let speed = interpolation.angular_speed(l).unwrap();
                let reference_speed = value("angular_speed");
                assert!(
                    (speed - reference_speed).abs() < 1e-6 * reference_speed.max(1.0),
                    "{at}: speed {speed} vs {reference_speed}"
                );
                let closest = geodesic.closest(&r);
                let distance = interpolation.distance_to_geodesic(l);
                assert_eq!(distance, closest.distance);
                assert!(
                    (distance - value("distance_to_geodesic")).abs() < 1e-7,
                    "{at}: distance to the geodesic {distance} vs {}",
                    value("distance_to_geodesic")
                );
                if closest.unique
                    && (distance < 1e-6 || closest.parameter.is_some_and(|mu| mu > 1e-3 && mu < 1.0 - 1e-3))
                {
                    let lag = interpolation.slerp_lag(l).unwrap();
                    let mu = value("mu_star");
                    assert!((lag - (mu - l)).abs() < 1e-6, "{at}: lag {lag} vs {}", mu - l);
                }
                assert!(
                    (interpolation.distance_to_slerp_at_same_lambda(l)
                        - value("distance_to_slerp_at_same_lambda"))
                    .abs()
                        < TOL,
                    "{at}: distance to SLERP(l)"
                );
                assert!(
                    (log(&r) - vector3(&rows["rotvec"][k])).abs().max() < TOL,
                    "{at}: rotvec"
                );
                let q = wxyz(&interpolation.quaternion_at(l));
                let expected_q = numbers(&rows["quaternion"][k]);
                assert!(
                    max_abs_diff(&q, &expected_q) < TOL,
                    "{at}: quaternion {q:?} vs {expected_q:?}"
                );
            }
        }
    }
}
