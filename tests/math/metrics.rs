//! The lecture's metrics on SO(3): their relations to the angle, invariance, and which of them
//! fail to be a metric on SO(3), with concrete counterexamples.

use std::f64::consts::{PI, SQRT_2};

use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use so3anim::so3::metrics::{
    BallPlane, Metric, angle_sweep, ball_slice, frobenius, geodesic, hyperbolic, quaternion,
    quaternion_lecture,
};
use so3anim::so3::{angle, exp};

/// Angle-axis vectors with |w| < pi (away from the wrap, where log is smooth).
fn rotvec() -> impl Strategy<Value = Vector3<f64>> {
    (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64, 0.0..(PI - 1e-6))
        .prop_filter("a direction", |(x, y, z, _)| x * x + y * y + z * z > 1e-3)
        .prop_map(|(x, y, z, t)| Vector3::new(x, y, z).normalize() * t)
}

proptest! {
    #[test]
    fn geodesic_is_the_angle_and_the_others_are_functions_of_it(a in rotvec(), b in rotvec()) {
        let (r1, r2) = (exp(&a), exp(&b));
        let theta = angle(&(r1.inverse() * r2));
        prop_assert!((geodesic(&r1, &r2) - theta).abs() < 1e-12);
        prop_assert!((frobenius(&r1, &r2) - 2.0 * SQRT_2 * (theta / 2.0).sin()).abs() < 1e-12);
        prop_assert!((quaternion(&r1, &r2) - 2.0 * (theta / 4.0).sin()).abs() < 1e-12);
    }

    #[test]
    fn hyperbolic_is_sqrt2_times_geodesic_from_the_identity(b in rotvec()) {
        let (i, r) = (Rotation3::identity(), exp(&b));
        prop_assert!((hyperbolic(&i, &r) - SQRT_2 * geodesic(&i, &r)).abs() < 1e-12);
        prop_assert!((hyperbolic(&i, &r) - SQRT_2 * b.norm()).abs() < 1e-12);
    }

    #[test]
    fn bi_invariant_metrics_do_not_see_a_common_rotation(a in rotvec(), b in rotvec(), c in rotvec()) {
        let (r1, r2, q) = (exp(&a), exp(&b), exp(&c));
        for metric in [Metric::Geodesic, Metric::Frobenius, Metric::Quaternion] {
            let d = metric.distance(&r1, &r2);
            prop_assert!((metric.distance(&(q * r1), &(q * r2)) - d).abs() < 1e-11, "{}", metric.name());
            prop_assert!((metric.distance(&(r1 * q), &(r2 * q)) - d).abs() < 1e-11, "{}", metric.name());
        }
    }

    /// Every distance as implemented (with canonical quaternions) satisfies the metric axioms on
    /// the set of rotations: d_H and d_S3 are Euclidean distances of an injective image (log, the
    /// canonical quaternion). What fails for them is continuity, not the axioms (see below).
    #[test]
    fn all_satisfy_the_axioms_on_the_set(a in rotvec(), b in rotvec(), c in rotvec()) {
        let (r1, r2, r3) = (exp(&a), exp(&b), exp(&c));
        for metric in Metric::all() {
            let name = metric.name();
            prop_assert!(metric.distance(&r1, &r1).abs() < 1e-12, "{name}: d(R, R) = 0");
            prop_assert!((metric.distance(&r1, &r2) - metric.distance(&r2, &r1)).abs() < 1e-12, "{name}");
            prop_assert!(
                metric.distance(&r1, &r3) <= metric.distance(&r1, &r2) + metric.distance(&r2, &r3) + 1e-12,
                "{name}: triangle inequality"
            );
        }
    }
}

#[test]
fn lecture_quaternion_distance_is_not_a_function_of_the_rotation() {
    // The counterexample: q and -q are the same rotation, yet ||q - (-q)|| = 2. As the lecture
    // writes it, d_S3(q1, q2) = ||q1 - q2|| is a distance on S^3, not on SO(3): for R1 = R2 it can
    // be 2 instead of 0. The sign-invariant min(||q1 - q2||, ||q1 + q2||) repairs it.
    let q = UnitQuaternion::from_scaled_axis(Vector3::new(0.3, -1.1, 0.8));
    let minus_q = UnitQuaternion::new_unchecked(-q.into_inner());
    assert!((q.to_rotation_matrix().matrix() - minus_q.to_rotation_matrix().matrix()).norm() < 1e-15);
    let d: f64 = (q.into_inner() - minus_q.into_inner()).norm();
    assert!((d - 2.0).abs() < 1e-15, "||q - (-q)|| = {d}");
    let r = q.to_rotation_matrix();
    assert_eq!(quaternion(&r, &r), 0.0);
    assert_eq!(quaternion_lecture(&r, &r), 0.0);
}

#[test]
fn hyperbolic_and_lecture_quaternion_distances_jump_where_log_wraps() {
    // Rotations by pi - e and pi + e about z are 2e apart along the geodesic, but their principal
    // logs are +-(pi - e) z and their canonical quaternions (e/2, 0, 0, +-1): d_H and the fixed-sign
    // d_S3 see them as almost maximally far. They are metrics on the set SO(3) but not on the
    // manifold: arbitrarily close rotations are not close in them (not continuous, not invariant).
    let e = 1e-3;
    let r1 = exp(&Vector3::new(0.0, 0.0, PI - e));
    let r2 = exp(&Vector3::new(0.0, 0.0, PI + e));
    assert!((geodesic(&r1, &r2) - 2.0 * e).abs() < 1e-12);
    assert!((frobenius(&r1, &r2) - 2.0 * SQRT_2 * e.sin()).abs() < 1e-12);
    assert!((quaternion(&r1, &r2) - 2.0 * (e / 2.0).sin()).abs() < 1e-12);
    assert!((hyperbolic(&r1, &r2) - 2.0 * SQRT_2 * (PI - e)).abs() < 1e-9);
    assert!((quaternion_lecture(&r1, &r2) - 2.0 * (PI / 2.0 - e / 2.0).sin()).abs() < 1e-9);
    // Not invariant: turning both by a quarter turn about z changes d_H from ~8.9 to 2 sqrt(2) e.
    let quarter = exp(&Vector3::new(0.0, 0.0, PI / 2.0));
    assert!((hyperbolic(&(quarter * r1), &(quarter * r2)) - 2.0 * SQRT_2 * e).abs() < 1e-9);
}

#[test]
fn frobenius_is_like_geodesic_only_for_close_rotations() {
    // d_F / (sqrt 2 d_R) = sin(theta / 2) / (theta / 2): ~1 for small theta, 2 / pi at theta = pi.
    let i = Rotation3::identity();
    let small = exp(&Vector3::new(1e-3, 0.0, 0.0));
    assert!((frobenius(&i, &small) / (SQRT_2 * geodesic(&i, &small)) - 1.0).abs() < 1e-6);
    let half_turn = exp(&Vector3::new(0.0, PI, 0.0));
    assert!((frobenius(&i, &half_turn) - 2.0 * SQRT_2).abs() < 1e-12);
    assert!((geodesic(&i, &half_turn) - PI).abs() < 1e-12);
}

#[test]
fn metric_names_are_the_manifest_keys() {
    let names: Vec<_> = Metric::all().iter().map(|m| m.name()).collect();
    assert_eq!(
        names,
        [
            "geodesic",
            "hyperbolic",
            "frobenius",
            "quaternion",
            "quaternion-lecture"
        ]
    );
    let (r1, r2) = (
        exp(&Vector3::new(0.1, 0.2, 0.3)),
        exp(&Vector3::new(-0.5, 0.0, 1.0)),
    );
    assert_eq!(Metric::Geodesic.distance(&r1, &r2), geodesic(&r1, &r2));
    assert_eq!(Metric::Hyperbolic.distance(&r1, &r2), hyperbolic(&r1, &r2));
    assert_eq!(Metric::Frobenius.distance(&r1, &r2), frobenius(&r1, &r2));
    assert_eq!(Metric::Quaternion.distance(&r1, &r2), quaternion(&r1, &r2));
    assert_eq!(
        Metric::QuaternionLecture.distance(&r1, &r2),
        quaternion_lecture(&r1, &r2)
    );
}

#[test]
fn ball_slice_from_the_identity_is_the_angle_inside_the_ball_only() {
    let slice = ball_slice(&Rotation3::identity(), Metric::Geodesic, BallPlane::Zx, 41).expect("slice");
    assert_eq!(slice.distances.len(), 41 * 41);
    let (mut inside, mut outside) = (0, 0);
    for row in 0..41 {
        for col in 0..41 {
            let w = BallPlane::Zx.point(slice.coordinate(col), slice.coordinate(row));
            match slice.at(row, col) {
                Some(d) => {
                    inside += 1;
                    assert!((d - w.norm()).abs() < 1e-12);
                }
                None => {
                    outside += 1;
                    assert!(w.norm() > PI);
                }
            }
        }
    }
    // The disc covers pi / 4 of the square.
    let fraction = inside as f64 / (inside + outside) as f64;
    assert!((fraction - PI / 4.0).abs() < 0.02, "{fraction}");
    assert!(slice.max() <= PI && slice.max() > 0.95 * PI);
    assert_eq!(slice.at(41, 0), None);
    assert!(ball_slice(&Rotation3::identity(), Metric::Geodesic, BallPlane::Xy, 1).is_err());
}

#[test]
fn ball_slice_of_the_hyperbolic_metric_is_centred_on_the_reference_log() {
    // d_H(R_ref, exp(w)) = sqrt 2 |w - log R_ref|: circles about log R_ref in the slice.
    let reference = exp(&Vector3::new(0.5, -1.0, 0.0));
    let slice = ball_slice(&reference, Metric::Hyperbolic, BallPlane::Xy, 30).expect("slice");
    for row in 0..30 {
        for col in 0..30 {
            if let Some(d) = slice.at(row, col) {
                let w = BallPlane::Xy.point(slice.coordinate(col), slice.coordinate(row));
                assert!((d - SQRT_2 * (w - Vector3::new(0.5, -1.0, 0.0)).norm()).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn angle_sweep_shows_the_wrap_at_pi() {
    // From R_ref = exp(0.8 pi z) along exp(t z), t in [0, 2 pi]: d_R is continuous (a tent), d_H
    // jumps where exp(t z)'s log wraps at t = pi.
    let reference = exp(&Vector3::new(0.0, 0.0, 0.8 * PI));
    let sweep = angle_sweep(&reference, &Vector3::new(0.0, 0.0, 2.0), 2.0 * PI, 401).expect("sweep");
    assert_eq!(sweep.len(), 401);
    assert_eq!(sweep[0].angle, 0.0);
    assert!((sweep[400].angle - 2.0 * PI).abs() < 1e-15);
    let column = |m: Metric| Metric::all().iter().position(|x| *x == m).expect("metric");
    let largest_jump = |m: Metric| {
        let k = column(m);
        sweep
            .windows(2)
            .map(|p| (p[1].distances[k] - p[0].distances[k]).abs())
            .fold(0.0, f64::max)
    };
    let dt = 2.0 * PI / 400.0;
    assert!(largest_jump(Metric::Geodesic) < 1.01 * dt);
    assert!(largest_jump(Metric::Frobenius) < 2.0 * dt);
    assert!(largest_jump(Metric::Quaternion) < dt);
    assert!(
        largest_jump(Metric::Hyperbolic) > 3.0,
        "{}",
        largest_jump(Metric::Hyperbolic)
    );
    assert!(largest_jump(Metric::QuaternionLecture) > 1.0);
    for p in &sweep {
        let expected = geodesic(&reference, &exp(&Vector3::new(0.0, 0.0, p.angle)));
        assert!((p.distances[column(Metric::Geodesic)] - expected).abs() < 1e-12);
    }
    assert!(angle_sweep(&reference, &Vector3::zeros(), PI, 10).is_err());
    assert!(angle_sweep(&reference, &Vector3::z(), -1.0, 10).is_err());
    assert!(angle_sweep(&reference, &Vector3::z(), PI, 1).is_err());
}
