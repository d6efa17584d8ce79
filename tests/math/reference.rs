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
