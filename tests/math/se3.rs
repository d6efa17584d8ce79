//! SE(3): the lecture's twist map (composition, action, inverse) against nalgebra's Isometry3,
//! and the true exponential map against the 4x4 matrix exponential.

use std::f64::consts::PI;

use nalgebra::{Matrix4, Point3, Vector3};
use proptest::prelude::*;
use so3anim::se3::{self, Screw, Se3Tangent, Twist};
use so3anim::so3::maps::left_jacobian;

fn vector(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-range..range, -range..range, -range..range).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

/// Angle-axis vectors with |omega| < pi - 1e-6.
fn principal(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    vector(range).prop_filter("principal branch", |w| w.norm() < PI - 1e-6)
}

proptest! {
    #[test]
    fn twist_composition_is_the_product_of_transforms(
        w1 in vector(1.5), t1 in vector(3.0), w2 in vector(1.5), t2 in vector(3.0), p in vector(2.0)
    ) {
        let (a, b) = (Twist::new(w1, t1), Twist::new(w2, t2));
        let product = a.lecture_transform() * b.lecture_transform();
        let composed = a.compose(&b).lecture_transform();
        let p = Point3::from(p);
        prop_assert!((product * p - composed * p).norm() < 1e-12);
        prop_assert!((a.transform_point(&b.transform_point(&p)) - composed * p).norm() < 1e-12);
        let identity = a.compose(&a.inverse());
        prop_assert!(identity.omega.norm() < 1e-12 && identity.t.norm() < 1e-12);
        prop_assert!((a.to_matrix() - a.to_transform().to_homogeneous()).norm() < 1e-14);
    }

    #[test]
    fn twist_round_trips_through_its_transform(w in principal(3.0), t in vector(3.0)) {
        let back = Twist::from_transform(&Twist::new(w, t).lecture_transform());
        prop_assert!((back.omega - w).norm() < 1e-12 && (back.t - t).norm() < 1e-15);
    }

    #[test]
    fn true_exp_and_log_are_inverse_and_match_the_matrix_exponential(w in principal(3.0), rho in vector(3.0)) {
        let xi = Se3Tangent::new(rho, w);
        let transform = se3::exp(&xi);
        let reference = xi.hat().exp();
        prop_assert!((transform.to_homogeneous() - reference).norm() < 1e-11 * (1.0 + rho.norm()));
        let back = se3::log(&transform);
        prop_assert!((back.omega - w).norm() < 1e-12);
        // rho = V^-1 t, conditioned by |V^-1| which grows near |omega| = 2 pi; fine below pi.
        prop_assert!((back.rho - rho).norm() < 1e-11 * (1.0 + rho.norm()));
    }
}

/// The lecture's map and the true exponential agree exactly when V rho = rho, i.e. for a
/// translation along the rotation axis (or no rotation), and differ otherwise.
#[test]
fn lecture_map_equals_true_exp_only_for_screws_along_the_axis() {
    let omega = Vector3::new(0.3, -0.6, 0.9);
    let along = omega * 2.0;
    let across = omega.cross(&Vector3::x());
    let true_along = se3::exp(&Se3Tangent::new(along, omega)).to_homogeneous();
    let lecture_along = Twist::new(omega, along).to_matrix();
    assert!((true_along - lecture_along).norm() < 1e-14);
    let true_across = se3::exp(&Se3Tangent::new(across, omega)).to_homogeneous();
    let lecture_across = Twist::new(omega, across).to_matrix();
    assert!((true_across - lecture_across).norm() > 0.1);
    // The difference is exactly the V matrix acting on rho.
    let translation = se3::exp(&Se3Tangent::new(across, omega)).translation.vector;
    assert!((translation - left_jacobian(&omega) * across).norm() < 1e-15);
    // No rotation: both are the pure translation.
    let pure = se3::exp(&Se3Tangent::new(across, Vector3::zeros())).to_homogeneous();
    assert!((pure - Twist::new(Vector3::zeros(), across).to_matrix()).norm() < 1e-15);
}

#[test]
fn the_lecture_chain_puts_bones_along_local_x() {
    // xi_0 = (0, 0), xi_1 = (omega_1, (l1, 0, 0)), xi_2 = (0, (l2, 0, 0)): a 90 deg bend about z
    // at joint 1 after a bone of length 1 sends the next bone of length 0.5 along +y.
    let xi1 = Twist::new(Vector3::new(0.0, 0.0, PI / 2.0), Vector3::new(1.0, 0.0, 0.0));
    let xi2 = Twist::new(Vector3::zeros(), Vector3::new(0.5, 0.0, 0.0));
    let end = xi1.compose(&xi2).transform_point(&Point3::origin());
    assert!((end - Point3::new(1.0, 0.5, 0.0)).norm() < 1e-15);
    assert_eq!(
        Twist::identity().transform_point(&Point3::new(1.0, 2.0, 3.0)),
        Point3::new(1.0, 2.0, 3.0)
    );
}

fn reference_cases() -> Vec<serde_json::Value> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/se3_reference.json");
    let text = std::fs::read_to_string(path).expect("tests/data/se3_reference.json is in the repo");
    let data: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
    data["cases"].as_array().expect("cases").clone()
}

fn numbers(v: &serde_json::Value) -> Vec<f64> {
    match v {
        serde_json::Value::Array(items) => items.iter().flat_map(numbers).collect(),
        other => vec![other.as_f64().expect("a number")],
    }
}

fn vector3(v: &serde_json::Value) -> Vector3<f64> {
    Vector3::from_column_slice(&numbers(v))
}

/// The true exponential against scipy.linalg.expm of the 4x4 se(3) matrix and the log against
/// scipy.linalg.logm (tests/data/se3_reference.json, scripts/se3_reference.py), on the hard cases
/// (omega = 0, |omega| = 1e-5, near pi, exactly pi) and generic ones; the lecture's map against
/// [expm(hat omega) t; 0 1] for the same numbers.
#[test]
fn true_exp_and_log_match_scipy_expm_and_logm() {
    let cases = reference_cases();
    assert!(cases.len() >= 15);
    for case in &cases {
        let name = case["name"].as_str().unwrap();
        let xi = Se3Tangent::new(vector3(&case["rho"]), vector3(&case["omega"]));
        let expm = Matrix4::from_row_slice(&numbers(&case["exp"]));
        let ours = se3::exp(&xi).to_homogeneous();
        assert!(
            (ours - expm).abs().max() < 1e-12,
            "{name}: exp {ours} vs expm {expm}"
        );
        let lecture = Matrix4::from_row_slice(&numbers(&case["lecture"]));
        let ours_lecture = Twist::new(xi.omega, xi.rho).to_matrix();
        assert!(
            (ours_lecture - lecture).abs().max() < 1e-12,
            "{name}: lecture map"
        );
        if let Some(log) = case.get("log") {
            let back = se3::log(&se3::exp(&xi));
            // logm near pi loses digits to the nearly repeated eigenvalue -1.
            let tol = if xi.omega.norm() > 3.0 { 1e-6 } else { 1e-10 };
            assert!(
                (back.omega - vector3(&log["omega"])).norm() < tol,
                "{name}: log omega"
            );
            assert!((back.rho - vector3(&log["rho"])).norm() < tol, "{name}: log rho");
        }
    }
}

/// exp(A) by its power series sum A^k / k!, independently of every closed form: A is scaled by
/// 2^-s until its norm is below 1/2, the series summed to 30 terms, and the result squared s times.
fn series_exp(a: &Matrix4<f64>) -> Matrix4<f64> {
    let mut s = 0;
    while a.norm() / f64::from(1u32 << s) > 0.5 {
        s += 1;
    }
    let scaled = a / f64::from(1u32 << s);
    let (mut sum, mut term) = (Matrix4::identity(), Matrix4::identity());
    for k in 1..30 {
        term = term * scaled / k as f64;
        sum += term;
    }
    for _ in 0..s {
        sum = sum * sum;
    }
    sum
}

#[test]
fn true_exp_matches_the_power_series_at_the_hard_angles() {
    let axis = Vector3::new(1.0, -2.0, 2.0) / 3.0;
    let rho = Vector3::new(0.4, 1.1, -0.7);
    for angle in [0.0, 1e-9, 1e-5, 0.3, 2.0, PI - 1e-6, PI] {
        let xi = Se3Tangent::new(rho, axis * angle);
        let ours = se3::exp(&xi).to_homogeneous();
        let series = series_exp(&xi.hat());
        assert!(
            (ours - series).abs().max() < 1e-12,
            "|omega| = {angle}: {ours} vs {series}"
        );
    }
}

/// Chasles: the axis' points slide along it by d = h theta, other points turn about it, and the
/// pitch is 0 for a translation across the axis and |t| / theta along it.
#[test]
fn the_screw_axis_is_fixed_by_the_motion_up_to_a_slide_along_it() {
    for (rho, omega) in [
        (Vector3::new(1.14, -1.1, 0.8), Vector3::new(0.0, 0.0, 2.618)),
        (Vector3::new(0.3, 0.9, -0.2), Vector3::new(0.5, -1.5, 1.0)),
        (Vector3::new(0.0, 0.0, 0.0), Vector3::new(0.0, 0.0, PI)),
    ] {
        let xi = Se3Tangent::new(rho, omega);
        let screw = Screw::of(&xi);
        let d = screw.direction.unwrap();
        let h = screw.pitch.unwrap();
        assert!((screw.angle - omega.norm()).abs() < 1e-15);
        assert!((screw.translation_along_axis - h * screw.angle).abs() < 1e-12);
        let motion = se3::exp(&xi);
        for s in [-1.0, 0.0, 2.5] {
            let on_axis = screw.point + d * s;
            let moved = motion * on_axis;
            assert!((moved - (on_axis + d * screw.translation_along_axis)).norm() < 1e-12);
        }
        // The point is the axis' closest to the origin.
        assert!(screw.point.coords.dot(&d).abs() < 1e-12);
    }
    // A 90 deg turn about z with a translation across the axis: pitch 0, axis through the point
    // the origin turns about; along the axis: pitch |t| / theta.
    let across = Screw::of(&se3::log(
        &Twist::new(Vector3::new(0.0, 0.0, PI / 2.0), Vector3::new(1.0, 1.0, 0.0)).lecture_transform(),
    ));
    assert!(across.pitch.unwrap().abs() < 1e-12);
    assert!(
        (across.point - Point3::new(0.0, 1.0, 0.0)).norm() < 1e-12,
        "{:?}",
        across.point
    );
    let along = Screw::of(&se3::log(
        &Twist::new(Vector3::new(0.0, 0.0, 2.0), Vector3::new(0.0, 0.0, 3.0)).lecture_transform(),
    ));
    assert!((along.pitch.unwrap() - 1.5).abs() < 1e-12);
    // No rotation: the direction of the translation, no finite pitch; no motion: no direction.
    let pure = Screw::of(&Se3Tangent::new(Vector3::new(0.0, 3.0, 4.0), Vector3::zeros()));
    assert_eq!(pure.pitch, None);
    assert!((pure.direction.unwrap() - Vector3::new(0.0, 0.6, 0.8)).norm() < 1e-15);
    assert_eq!(pure.translation_along_axis, 5.0);
    assert_eq!(
        Screw::of(&Se3Tangent::new(Vector3::zeros(), Vector3::zeros())).direction,
        None
    );
}
