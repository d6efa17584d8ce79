//! Interpolation between rotations: endpoints of every method, SLERP's constant speed,
//! quaternion slerp = geodesic SLERP, the matrix blend through a singular matrix at theta = pi,
//! winding passes, and the edge cases R1 = R2 and endpoints at gimbal lock.

use std::f64::consts::{FRAC_PI_2, PI, TAU};

use nalgebra::{Rotation3, Vector3};
use proptest::prelude::*;
use so3anim::so3::interp::{ANGULAR_SPEED_STEP, Interpolation, Method};
use so3anim::so3::maps::{angle, exp, left_jacobian, log};
use so3anim::so3::{from_euler_xyz, project::ProjectionChoice};

/// Every method: the lecture's comparison and the two ways round the long way.
fn all_methods() -> Vec<Method> {
    Method::COMPARED
        .into_iter()
        .chain([
            Method::Winding { turns: 1 },
            Method::Winding { turns: 3 },
            Method::LongWay,
        ])
        .collect()
}

fn distance(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    angle(&(a.inverse() * b))
}

fn lambdas(n: usize) -> impl Iterator<Item = f64> {
    (0..=n).map(move |i| i as f64 / n as f64)
}

/// Endpoint pairs covering the edge cases: generic, R1 = R2, theta = pi (plain and conjugated),
/// tiny theta, and endpoints at gimbal lock.
fn edge_pairs() -> Vec<(Rotation3<f64>, Rotation3<f64>)> {
    let r = exp(&Vector3::new(0.4, -1.0, 0.6));
    let q = exp(&Vector3::new(-0.3, 0.2, 2.2));
    vec![
        (r, q),
        (r, r),
        (r, r * exp(&Vector3::new(0.0, 0.0, PI))),
        (q, q * exp(&(Vector3::new(1.0, 2.0, -2.0).normalize() * PI))),
        (r, r * exp(&Vector3::new(1e-9, 0.0, 0.0))),
        (
            from_euler_xyz(0.3, FRAC_PI_2, 0.2),
            from_euler_xyz(-1.0, -FRAC_PI_2, 0.5),
        ),
        (from_euler_xyz(0.3, FRAC_PI_2, 0.2), q),
    ]
}

fn rotvec() -> impl Strategy<Value = Vector3<f64>> {
    (-3.0..3.0f64, -3.0..3.0f64, -3.0..3.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

#[test]
fn every_method_starts_at_r1_and_ends_at_r2() {
    for (r1, r2) in edge_pairs() {
        for method in all_methods() {
            let interpolation = Interpolation::new(method, r1, r2);
            assert!(distance(&interpolation.at(0.0), &r1) < 1e-12, "{method} start");
            assert!(
                distance(&interpolation.at(1.0), &r2) < 1e-12,
                "{method} end, {r1} -> {r2}"
            );
            for l in lambdas(40) {
                let r = interpolation.at(l).into_inner();
                assert!(r.iter().all(|x| x.is_finite()), "{method} NaN at {l}");
                assert!(
                    (r.determinant() - 1.0).abs() < 1e-12,
                    "{method} not a rotation at {l}"
                );
                assert!(interpolation.angular_speed(l).is_finite());
                assert!(interpolation.deviation_from_geodesic(l).is_finite());
            }
        }
    }
}

proptest! {
    #[test]
    fn endpoints_hold_for_random_pairs(w1 in rotvec(), w2 in rotvec()) {
        let (r1, r2) = (exp(&w1), exp(&w2));
        for method in all_methods() {
            let interpolation = Interpolation::new(method, r1, r2);
            prop_assert!(distance(&interpolation.at(0.0), &r1) < 1e-12);
            prop_assert!(distance(&interpolation.at(1.0), &r2) < 1e-12);
        }
    }

    /// The rotation angle of R1^T R(l) grows at the constant rate theta (SLERP) along the
    /// geodesic, and the quaternion slerp is the same curve.
    #[test]
    fn slerp_has_constant_speed_and_quaternion_slerp_is_the_same_curve(w1 in rotvec(), w2 in rotvec()) {
        let (r1, r2) = (exp(&w1), exp(&w2));
        let slerp = Interpolation::new(Method::Slerp, r1, r2);
        let quat = Interpolation::new(Method::QuatSlerp, r1, r2);
        let theta = slerp.geodesic_angle();
        for l in lambdas(20) {
            prop_assert!((slerp.angular_speed(l) - theta).abs() < 1e-8, "speed at {}", l);
            prop_assert!((distance(&r1, &slerp.at(l)) - l * theta).abs() < 1e-12);
            prop_assert!(distance(&quat.at(l), &slerp.at(l)) < 1e-12);
            prop_assert!(quat.deviation_from_geodesic(l) < 1e-12);
        }
    }
}

proptest! {
    /// At a half turn q1 . q2 = 0: the quaternion path must still pick SLERP's axis (log's
    /// documented choice), not the other half-turn direction.
    #[test]
    fn half_turn_quaternion_slerp_follows_the_geodesic_axis(w1 in rotvec(), n in rotvec()) {
        prop_assume!(n.norm() > 1e-3);
        let r1 = exp(&w1);
        let r2 = r1 * exp(&(n.normalize() * PI));
        let slerp = Interpolation::new(Method::Slerp, r1, r2);
        let quat = Interpolation::new(Method::QuatSlerp, r1, r2);
        let nlerp = Interpolation::new(Method::Nlerp, r1, r2);
        for l in lambdas(8) {
            prop_assert!(distance(&quat.at(l), &slerp.at(l)) < 1e-12);
            // Nlerp shares the path: same axis, so it deviates only in speed (< pi / 2 apart).
            prop_assert!(nlerp.deviation_from_geodesic(l) < 0.5);
        }
    }
}

#[test]
fn quaternion_slerp_equals_geodesic_slerp_at_the_edges() {
    for (r1, r2) in edge_pairs() {
        let slerp = Interpolation::new(Method::Slerp, r1, r2);
        let quat = Interpolation::new(Method::QuatSlerp, r1, r2);
        for l in lambdas(16) {
            assert!(
                distance(&quat.at(l), &slerp.at(l)) < 1e-12,
                "l = {l}, theta = {}",
                slerp.geodesic_angle()
            );
        }
    }
}

/// Nlerp and the projected matrix blend trace the geodesic's path at other speeds: R1^T R(l)
/// turns about the SLERP axis, with the angles predicted by their formulas.
#[test]
fn nlerp_and_matrix_follow_the_geodesic_path_with_known_angles() {
    let r1 = exp(&Vector3::new(0.2, 0.5, -0.1));
    let theta = 2.4;
    let u = Vector3::new(1.0, -2.0, 0.5).normalize();
    let r2 = r1 * exp(&(u * theta));
    let nlerp = Interpolation::new(Method::Nlerp, r1, r2);
    let matrix = Interpolation::new(Method::Matrix, r1, r2);
    for l in lambdas(10) {
        // Matrix: the polar factor of (1 - l) I + l exp(theta u) turns by
        // atan2(l sin theta, 1 - l + l cos theta) about u.
        let expected = (l * theta.sin()).atan2(1.0 - l + l * theta.cos());
        let w = log(&(r1.inverse() * matrix.at(l)));
        assert!(
            (w - u * expected).norm() < 1e-12,
            "matrix at {l}: {w} vs {}",
            u * expected
        );
        // Nlerp: the half angle is atan2(l sin(theta/2), 1 - l + l cos(theta/2)).
        let half = (l * (theta / 2.0).sin()).atan2(1.0 - l + l * (theta / 2.0).cos());
        let w = log(&(r1.inverse() * nlerp.at(l)));
        assert!((w - u * 2.0 * half).norm() < 1e-12, "nlerp at {l}");
    }
    // Both are slower at the ends and faster in the middle than SLERP's theta.
    assert!(nlerp.angular_speed(0.0) < theta && nlerp.angular_speed(0.5) > theta);
    assert!(matrix.angular_speed(0.0) < theta && matrix.angular_speed(0.5) > theta);
    assert!(matrix.deviation_from_geodesic(0.25) > 0.01 && matrix.deviation_from_geodesic(0.5) < 1e-12);
}

/// theta = pi: (1 - l) R1 + l R2 = R1 ((1 - 2l) I + 2l u u^T) has rank 1 at l = 1/2. The blend
/// reports it, the projection stays finite, and R(l) jumps from R1 to R2 there.
#[test]
fn matrix_blend_passes_through_a_singular_matrix_at_a_half_turn() {
    let r1 = exp(&Vector3::new(0.3, -0.4, 0.2));
    let u = Vector3::new(0.0, 0.6, 0.8);
    let r2 = r1 * exp(&(u * PI));
    let interpolation = Interpolation::new(Method::Matrix, r1, r2);
    let middle = interpolation
        .matrix_blend(0.5)
        .expect("matrix method has a blend");
    assert!(middle.degenerate);
    assert!(middle.determinant.abs() < 1e-15);
    assert!((middle.singular_values - Vector3::new(1.0, 0.0, 0.0)).norm() < 1e-14);
    assert!(middle.rotation.matrix().iter().all(|x| x.is_finite()));
    // The documented rank-one choice: M = R1 u u^T, so the smallest rotation taking u to R1 u.
    assert!((middle.rotation * u - r1 * u).norm() < 1e-12);
    let smallest = u.dot(&(r1 * u)).clamp(-1.0, 1.0).acos();
    assert!((angle(&middle.rotation) - smallest).abs() < 1e-12);
    assert!(distance(&interpolation.at(0.5 - 1e-6), &r1) < 1e-9);
    assert!(distance(&interpolation.at(0.5 + 1e-6), &r2) < 1e-9);
    let speed = interpolation.angular_speed(0.5);
    assert!(
        (speed - PI / ANGULAR_SPEED_STEP).abs() < 1e-6 * speed,
        "the jump shows as pi / h: {speed}"
    );
    for l in [0.0, 0.2, 0.8, 1.0] {
        let blend = interpolation.matrix_blend(l).unwrap();
        assert!(!blend.degenerate && blend.determinant > 0.0);
        assert!((blend.matrix - (r1.matrix() * (1.0 - l) + r2.matrix() * l)).norm() < 1e-15);
    }
    // The projection itself is reported as rank one.
    let projection = so3anim::so3::project_to_so3(&middle.matrix);
    assert_eq!(projection.choice, ProjectionChoice::RankOne);
    assert!(
        Interpolation::new(Method::Slerp, r1, r2)
            .matrix_blend(0.5)
            .is_none()
    );
}

#[test]
fn equal_endpoints_stay_put_except_for_the_turning_methods() {
    let r = exp(&Vector3::new(1.0, 0.5, -2.0));
    for method in Method::COMPARED {
        let interpolation = Interpolation::new(method, r, r);
        for l in lambdas(8) {
            assert!(distance(&interpolation.at(l), &r) < 1e-12, "{method} at {l}");
            assert!(interpolation.angular_speed(l) < 1e-8);
        }
    }
    // Winding and long way turn about R1's z axis.
    let winding = Interpolation::new(Method::Winding { turns: 2 }, r, r);
    assert!((winding.angular_speed(0.3) - 2.0 * TAU).abs() < 1e-6);
    assert!((winding.rotation_axis().unwrap() - r * Vector3::z()).norm() < 1e-15);
    assert_eq!(winding.winding_passes(1.0), (1, 1));
    let long = Interpolation::new(Method::LongWay, r, r);
    assert!((long.angular_speed(0.7) - TAU).abs() < 1e-6);
    assert!((distance(&long.at(0.5), &r) - PI).abs() < 1e-12);
}

#[test]
fn winding_passes_through_both_ends_n_times() {
    let r1 = exp(&Vector3::new(0.1, 0.2, 0.3));
    let theta = 1.0;
    let u = Vector3::new(0.0, 1.0, 0.0);
    let r2 = r1 * exp(&(u * theta));
    let n = 3u32;
    let winding = Interpolation::new(Method::Winding { turns: n }, r1, r2);
    let total = theta + TAU * f64::from(n);
    assert!((winding.angular_speed(0.37) - total).abs() < 1e-6);
    for k in 0..n {
        // R2 at angle theta + 2 pi k, R1 at 2 pi (k + 1).
        let at_r2 = (theta + TAU * f64::from(k)) / total;
        let at_r1 = TAU * f64::from(k + 1) / total;
        assert!(distance(&winding.at(at_r2), &r2) < 1e-12);
        assert!(distance(&winding.at(at_r1), &r1) < 1e-12);
        assert_eq!(winding.winding_passes(at_r2 - 1e-6), (k, k));
        assert_eq!(winding.winding_passes(at_r2), (k, k + 1));
        assert_eq!(winding.winding_passes(at_r1), (k + 1, k + 1));
    }
    assert_eq!(winding.winding_passes(0.0), (0, 0));
    assert_eq!(winding.winding_passes(1.0), (n, n));
    // No turns: SLERP.
    let zero = Interpolation::new(Method::Winding { turns: 0 }, r1, r2);
    let slerp = Interpolation::new(Method::Slerp, r1, r2);
    for l in lambdas(10) {
        assert!(distance(&zero.at(l), &slerp.at(l)) < 1e-14);
    }
    assert_eq!(zero.winding_passes(1.0), (0, 0));
}

#[test]
fn winding_about_a_given_axis_goes_the_chosen_way() {
    let r1 = exp(&Vector3::new(0.1, -0.2, 0.3));
    let u = Vector3::new(0.0, 0.0, 1.0);
    let r2 = r1 * exp(&(u * 1.0));
    let world_axis = r1 * u;
    // About -axis the first arrival is at 2 pi - theta.
    let reverse = Interpolation::winding_about(r1, r2, 1, &-world_axis).unwrap();
    assert!((reverse.angular_speed(0.5) - (TAU - 1.0 + TAU)).abs() < 1e-6);
    assert!(distance(&reverse.at(1.0), &r2) < 1e-12);
    let forward = Interpolation::winding_about(r1, r2, 2, &(world_axis * 5.0)).unwrap();
    let default = Interpolation::new(Method::Winding { turns: 2 }, r1, r2);
    for l in lambdas(10) {
        assert!(distance(&forward.at(l), &default.at(l)) < 1e-12);
    }
    // R1 = R2 about any axis: n full turns.
    let spin = Interpolation::winding_about(r1, r1, 1, &Vector3::x()).unwrap();
    assert!((distance(&spin.at(0.5), &r1) - PI).abs() < 1e-12);
    assert!((spin.rotation_axis().unwrap() - Vector3::x()).norm() < 1e-15);
    // An axis that cannot take R1 to R2, and a zero axis, are input errors.
    let err = Interpolation::winding_about(r1, r2, 1, &(r1 * Vector3::x())).unwrap_err();
    assert!(
        err.to_string().contains("not a rotation about the winding axis"),
        "{err}"
    );
    assert!(Interpolation::winding_about(r1, r2, 1, &Vector3::zeros()).is_err());
    assert!(Interpolation::winding_about(r1, r2, 1, &Vector3::new(f64::NAN, 0.0, 1.0)).is_err());
}

#[test]
fn long_way_goes_round_the_other_side() {
    let r1 = exp(&Vector3::new(0.5, 0.0, 0.0));
    let r2 = r1 * exp(&Vector3::new(0.0, 0.0, 2.0));
    let long = Interpolation::new(Method::LongWay, r1, r2);
    assert!((long.angular_speed(0.5) - (TAU - 2.0)).abs() < 1e-6);
    assert!((long.rotation_axis().unwrap() + r1 * Vector3::z()).norm() < 1e-14);
    assert!(distance(&long.at(1.0), &r2) < 1e-12);
    assert_eq!(long.winding_passes(1.0), (0, 0));
    // Halfway it is at theta/2 - pi about the axis, SLERP at theta/2: exactly pi apart.
    assert!((long.deviation_from_geodesic(0.5) - PI).abs() < 1e-12);
}

#[test]
fn euler_interpolation_uses_the_given_angles_and_handles_gimbal_lock() {
    // Given angles with gamma = 270 deg take the long way in gamma; decomposed angles (-90 deg)
    // take the short one. Both end at the same rotation.
    let start = [0.0, 0.0, 0.0];
    let end = [0.0, 0.0, 1.5 * PI];
    let given = Interpolation::euler_between(start, end);
    let decomposed = Interpolation::new(Method::Euler, *given.start(), *given.end());
    assert!(distance(&given.at(1.0), &decomposed.at(1.0)) < 1e-12);
    assert!((distance(&given.at(0.5), &Rotation3::identity()) - 0.75 * PI).abs() < 1e-12);
    assert!((distance(&decomposed.at(0.5), &Rotation3::identity()) - 0.25 * PI).abs() < 1e-12);
    // Linear Euler angles are not the geodesic in general.
    let r1 = from_euler_xyz(0.3, 1.2, -0.5);
    let r2 = from_euler_xyz(-1.0, -0.3, 2.0);
    let euler = Interpolation::new(Method::Euler, r1, r2);
    assert!(euler.deviation_from_geodesic(0.5) > 0.05);
    assert!(Interpolation::new(Method::Slerp, r1, r2).deviation_from_geodesic(0.5) < 1e-14);
    // An endpoint at gimbal lock decomposes deterministically and is reproduced exactly.
    let locked = from_euler_xyz(0.3, FRAC_PI_2, 0.2);
    let from_lock = Interpolation::new(Method::Euler, locked, r2);
    assert!(distance(&from_lock.at(0.0), &locked) < 1e-15);
    assert_eq!(
        from_lock.at(0.3),
        Interpolation::new(Method::Euler, locked, r2).at(0.3)
    );
}

#[test]
fn axis_angle_interpolation_is_not_constant_speed() {
    let r1 = exp(&Vector3::new(2.5, 0.0, 0.0));
    let r2 = exp(&Vector3::new(0.0, 2.5, 0.0));
    let linear = Interpolation::new(Method::AxisAngle, r1, r2);
    // Its speed is |J_l(w(l)) (w2 - w1)| (the left Jacobian maps the tangent of the line),
    // which changes along the line.
    let dw = log(&r2) - log(&r1);
    for l in lambdas(10) {
        let w = log(&r1) * (1.0 - l) + log(&r2) * l;
        let expected = (left_jacobian(&w) * dw).norm();
        // Central differences inside (O(h^2)), one-sided at the ends (O(h)).
        let tolerance = if l == 0.0 || l == 1.0 {
            ANGULAR_SPEED_STEP
        } else {
            1e-7
        };
        assert!(
            (linear.angular_speed(l) - expected).abs() < tolerance,
            "at {l}: {} vs {expected}",
            linear.angular_speed(l)
        );
    }
    let (middle, end) = (linear.angular_speed(0.5), linear.angular_speed(0.0));
    assert!((end - middle).abs() > 0.01 * middle, "speeds {end} and {middle}");
    assert!(linear.deviation_from_geodesic(0.5) > 0.1);
    // Its midpoint is exp of the mean of the logs.
    assert!(distance(&linear.at(0.5), &exp(&Vector3::new(1.25, 1.25, 0.0))) < 1e-14);
}

#[test]
fn angular_speed_at_the_ends_uses_one_sided_differences() {
    let r1 = Rotation3::identity();
    let r2 = exp(&Vector3::new(0.0, 0.0, 1.0));
    let slerp = Interpolation::new(Method::Slerp, r1, r2);
    assert!((slerp.angular_speed(1.0) - 1.0).abs() < 1e-9);
    assert!((slerp.angular_speed(0.0) - 1.0).abs() < 1e-9);
}

#[test]
fn methods_have_names_labels_and_parse() {
    let names: Vec<_> = all_methods().iter().map(Method::name).collect();
    assert_eq!(
        names,
        [
            "slerp",
            "quat-slerp",
            "euler",
            "axis-angle",
            "matrix",
            "nlerp",
            "winding",
            "winding",
            "long-way"
        ]
    );
    assert_eq!(Method::Slerp.label(), "Geodesic SLERP");
    assert_eq!(Method::Euler.label(), "Linear Euler angles");
    assert_eq!(" nlerp".parse::<Method>().unwrap(), Method::Nlerp);
    assert!("winding".parse::<Method>().is_err());
}
