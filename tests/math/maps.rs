//! exp / log / Jacobians of SO(3): property tests, Sophus's hard cases, and derivatives
//! against central differences.

use std::f64::consts::PI;

use nalgebra::{Matrix3, Rotation3, Vector3};
use proptest::prelude::*;
use so3anim::so3::maps::{
    HALF_TURN_TIE, angle, canonical_half_turn_axis, exp, exp_partial_derivatives, hat,
    lecture_exp_partial_derivatives, left_jacobian, left_jacobian_inverse, log, right_jacobian,
    right_jacobian_inverse, vee,
};

fn unit(x: f64, y: f64, z: f64) -> Vector3<f64> {
    Vector3::new(x, y, z).normalize()
}

fn rotation_error(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    (a.matrix() - b.matrix()).norm()
}

/// Angle-axis vectors with |w| < pi - 1e-6 (the principal branch, away from the half turn).
fn principal_rotvec() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, 0.0..(PI - 1e-6))
        .prop_filter("non-zero axis", |(x, y, z, _)| x * x + y * y + z * z > 1e-6)
        .prop_map(|(x, y, z, t)| unit(x, y, z) * t)
}

/// Any angle-axis vector up to 4 pi (exp wraps around).
fn any_rotvec() -> impl Strategy<Value = Vector3<f64>> {
    (-12.0..12.0f64, -12.0..12.0f64, -12.0..12.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    #[test]
    fn log_inverts_exp_on_the_principal_ball(w in principal_rotvec()) {
        let back = log(&exp(&w));
        prop_assert!((back - w).norm() < 1e-12, "{} vs {}", back, w);
    }

    #[test]
    fn exp_inverts_log_for_any_rotation(w in any_rotvec()) {
        let r = exp(&w);
        let v = log(&r);
        prop_assert!(v.norm() <= PI + 1e-15);
        prop_assert!(rotation_error(&exp(&v), &r) < 1e-13);
        prop_assert!((angle(&r) - v.norm()).abs() < 1e-13);
    }

    #[test]
    fn exp_is_a_rotation(w in any_rotvec()) {
        let m = exp(&w).into_inner();
        prop_assert!((m.transpose() * m - Matrix3::identity()).norm() < 1e-14);
        prop_assert!((m.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn log_of_the_inverse_is_minus_log(w in principal_rotvec()) {
        let r = exp(&w);
        prop_assert!((log(&r.inverse()) + log(&r)).norm() < 1e-12);
    }

    #[test]
    fn hat_and_vee_are_inverse(x in -5.0..5.0f64, y in -5.0..5.0f64, z in -5.0..5.0f64) {
        let w = Vector3::new(x, y, z);
        prop_assert_eq!(vee(&hat(&w)), w);
        let v = Vector3::new(z, x, -y);
        prop_assert!((hat(&w) * v - w.cross(&v)).norm() < 1e-13);
    }

    #[test]
    fn jacobians_times_their_inverses_are_identity(w in principal_rotvec()) {
        prop_assert!((left_jacobian(&w) * left_jacobian_inverse(&w) - Matrix3::identity()).norm() < 1e-12);
        prop_assert!((right_jacobian(&w) * right_jacobian_inverse(&w) - Matrix3::identity()).norm() < 1e-12);
    }
}

/// Sophus's curated cases (identity, tiny angles, near and at pi, pi conjugated), each as a
/// relative error bound for the round trip log(exp(w)) = w.
#[test]
fn sophus_hard_cases_round_trip_to_machine_precision() {
    let n = unit(0.36, -0.48, 0.8);
    for angle_rad in [
        0.0,
        1e-15,
        1e-9,
        1e-5,
        1e-4,
        1e-4 * (1.0 + 1e-9),
        0.5,
        2.0,
        PI - 1e-5,
        PI - 1e-9,
    ] {
        let w = n * angle_rad;
        let r = exp(&w);
        let back = log(&r);
        // Relative error: meaningful at 1e-9 rad too (the absolute error there is ~1e-25).
        let relative = (back - w).norm() / angle_rad.max(1e-300);
        assert!(
            angle_rad == 0.0 || relative < 1e-12,
            "angle {angle_rad:e}: relative error {relative:e}"
        );
        assert!((angle(&r) - angle_rad).abs() < 1e-15 * angle_rad.max(1.0) + 1e-300);
    }
    assert_eq!(log(&Rotation3::identity()), Vector3::zeros());
    assert_eq!(exp(&Vector3::zeros()), Rotation3::identity());
}

/// At |w| = pi - d the rotation is recoverable only while sin(d) stands out of the rounding of
/// the matrix: the round trip keeps below 1e-12 down to d ~ 1e-14, and for d below
/// HALF_TURN_TIE (~1.8e-15) the rotation is taken as an exact half turn, so log may return the
/// opposite axis: then |log| = pi to 1e-15 and exp(log R) = R to 1e-15 still.
#[test]
fn log_near_pi_states_its_bound() {
    let n = unit(1.0, 2.0, -2.0);
    for d in [1e-12, 1e-13, 1e-14] {
        let w = n * (PI - d);
        assert!((log(&exp(&w)) - w).norm() < 1e-12, "d = {d:e}");
    }
    for d in [1e-15, 0.0] {
        let r = exp(&(n * (PI - d)));
        let v = log(&r);
        assert!((v.norm() - PI).abs() < 2e-15 && rotation_error(&exp(&v), &r) < 2e-15);
        assert!((v - n * PI).norm() < 1e-14 || (v + n * PI).norm() < 1e-14);
    }
    const { assert!(HALF_TURN_TIE < 2e-15) };
}

#[test]
fn exact_half_turns_use_the_documented_sign_rule() {
    // exp(pi n) for axes whose largest component is negative: log flips them.
    for n in [
        unit(0.0, -1.0, 0.0),
        unit(-3.0, 1.0, 2.0),
        unit(0.2, 0.3, -0.9),
        unit(1.0, 1.0, 1.0),
    ] {
        let r = exp(&(n * PI));
        let v = log(&r);
        let expected = canonical_half_turn_axis(&n) * PI;
        assert!((v - expected).norm() < 1e-14, "{n}: {v} vs {expected}");
        let k = v.iamax();
        assert!(v[k] > 0.0);
    }
}

#[test]
fn half_turn_conjugated_by_another_rotation() {
    // Q exp(pi n) Q^T = exp(pi Q n): its log is +-pi Q n, with the canonical sign.
    let n = unit(0.0, 0.0, 1.0);
    for q in [
        Vector3::new(0.3, -1.2, 0.7),
        Vector3::new(2.0, 0.1, -0.4),
        Vector3::new(-0.9, 0.9, 2.5),
    ] {
        let q = exp(&q);
        let r = q * exp(&(n * PI)) * q.inverse();
        let v = log(&r);
        let expected = canonical_half_turn_axis(&(q * n)) * PI;
        assert!((v - expected).norm() < 1e-13, "{v} vs {expected}");
        assert!(rotation_error(&exp(&v), &r) < 1e-14);
    }
}

/// Central differences of exp, the Jacobian identities exp(w + h d) ~ exp(h J_l d) exp(w)
/// ~ exp(w) exp(h J_r d), and of log composed with exp.
#[test]
fn jacobians_match_central_differences() {
    let h = 1e-6;
    for w in [
        Vector3::new(0.0, 0.0, 0.0),
        Vector3::new(1e-3, -2e-3, 5e-4),
        Vector3::new(0.3, -0.5, 0.8),
        Vector3::new(-1.0, 2.0, 0.5),
        unit(1.0, -1.0, 2.0) * (PI - 1e-3),
    ] {
        let r = exp(&w);
        let derivatives = exp_partial_derivatives(&w);
        for (i, derivative) in derivatives.iter().enumerate() {
            let e = Vector3::ith(i, h);
            let numeric_exp = (exp(&(w + e)).into_inner() - exp(&(w - e)).into_inner()) / (2.0 * h);
            assert!((derivative - numeric_exp).norm() < 1e-8, "d exp / d w_{i} at {w}");
            let numeric_left =
                (log(&(exp(&(w + e)) * r.inverse())) - log(&(exp(&(w - e)) * r.inverse()))) / (2.0 * h);
            assert!(
                (left_jacobian(&w).column(i) - numeric_left).norm() < 1e-8,
                "J_l at {w}"
            );
            let numeric_right =
                (log(&(r.inverse() * exp(&(w + e)))) - log(&(r.inverse() * exp(&(w - e))))) / (2.0 * h);
            assert!(
                (right_jacobian(&w).column(i) - numeric_right).norm() < 1e-8,
                "J_r at {w}"
            );
        }
    }
}

#[test]
fn the_lecture_derivative_is_exact_only_at_zero_or_along_w() {
    let at_zero = Vector3::zeros();
    let exact = exp_partial_derivatives(&at_zero);
    let lecture = lecture_exp_partial_derivatives(&at_zero);
    for i in 0..3 {
        assert!((exact[i] - lecture[i]).norm() < 1e-15);
    }
    // Along w = t e_x the x partial agrees, the others do not.
    let w = Vector3::new(1.2, 0.0, 0.0);
    let (exact, lecture) = (exp_partial_derivatives(&w), lecture_exp_partial_derivatives(&w));
    assert!((exact[0] - lecture[0]).norm() < 1e-14);
    assert!((exact[1] - lecture[1]).norm() > 0.1 && (exact[2] - lecture[2]).norm() > 0.1);
}

/// J_l(w) = sum_k hat(w)^k / (k + 1)!, summed term by term: an independent reference.
fn left_jacobian_by_power_series(w: &Vector3<f64>) -> Matrix3<f64> {
    let k = hat(w);
    let mut term = Matrix3::identity();
    let mut sum = Matrix3::identity();
    for i in 1..40 {
        term = term * k / (i as f64 + 1.0);
        sum += term;
    }
    sum
}

/// Around the series / closed-form switches (1e-4 in exp and log, 1e-2 in the Jacobians) and at
/// ordinary angles, against independent references: nalgebra's matrix exponential (Pade) for
/// exp, the power series of J_l and its numerical inverse.
#[test]
fn closed_forms_and_series_agree_with_independent_references() {
    let n = unit(0.2, -0.7, 0.4);
    for t in [
        1e-7,
        1e-4 * (1.0 - 1e-9),
        1e-4 * (1.0 + 1e-9),
        1e-2 * (1.0 - 1e-9),
        1e-2 * (1.0 + 1e-9),
        0.7,
        2.5,
    ] {
        let w = n * t;
        let reference_exp = hat(&w).exp();
        assert!(
            (exp(&w).into_inner() - reference_exp).norm() < 2e-15,
            "exp at {t:e}"
        );
        let reference_jl = left_jacobian_by_power_series(&w);
        assert!((left_jacobian(&w) - reference_jl).norm() < 2e-15, "J_l at {t:e}");
        let reference_inverse = reference_jl.try_inverse().expect("J_l invertible below 2 pi");
        assert!(
            (left_jacobian_inverse(&w) - reference_inverse).norm() < 1e-14,
            "J_l^-1 at {t:e}"
        );
        assert!((log(&exp(&w)) - w).norm() < 1e-15 * t.max(1e-3), "log at {t:e}");
    }
}

#[test]
fn left_jacobian_inverse_is_finite_at_pi() {
    let w = unit(1.0, 2.0, 3.0) * PI;
    let product = left_jacobian(&w) * left_jacobian_inverse(&w);
    assert!((product - Matrix3::identity()).norm() < 1e-13);
}
