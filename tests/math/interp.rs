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
                // The speed is defined except at the matrix blend's non-unique projection.
                match interpolation.angular_speed(l) {
                    Some(speed) => assert!(speed.is_finite() && speed >= 0.0, "{method} at {l}"),
                    None => assert!(!interpolation.matrix_blend(l).unwrap().unique, "{method} at {l}"),
                }
                assert!(interpolation.distance_to_geodesic(l).is_finite());
                assert!(interpolation.distance_to_slerp_at_same_lambda(l).is_finite());
                assert!(interpolation.slerp_lag(l).is_none_or(f64::is_finite));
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
            prop_assert!((slerp.angular_speed(l).unwrap() - theta).abs() < 1e-12, "speed at {}", l);
            prop_assert!((distance(&r1, &slerp.at(l)) - l * theta).abs() < 1e-12);
            prop_assert!(distance(&quat.at(l), &slerp.at(l)) < 1e-12);
            prop_assert!(quat.distance_to_slerp_at_same_lambda(l) < 1e-12);
            prop_assert!(quat.distance_to_geodesic(l) < 1e-12);
            if theta > 1e-6 {
                prop_assert!(quat.slerp_lag(l).unwrap().abs() < 1e-9, "lag at {}", l);
            }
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
            // Nlerp shares the path: same axis, so it differs only in timing (< pi / 2 apart).
            prop_assert!(nlerp.distance_to_slerp_at_same_lambda(l) < 0.5);
            prop_assert!(nlerp.distance_to_geodesic(l) < 1e-9, "nlerp off the path at {}", l);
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
    let speed = |i: &Interpolation, l: f64| i.angular_speed(l).unwrap();
    assert!(speed(&nlerp, 0.0) < theta && speed(&nlerp, 0.5) > theta);
    assert!(speed(&matrix, 0.0) < theta && speed(&matrix, 0.5) > theta);
    // Both stay on SLERP's path (the lecture's Approach 2 is not a detour, only a delay), and
    // are behind SLERP in the first half and ahead of it in the second, by mu* - l with
    // mu* = (their angle about u) / theta.
    for l in lambdas(20) {
        for i in [&nlerp, &matrix] {
            assert!(
                i.distance_to_geodesic(l) < 1e-12,
                "{} off the path at {l}",
                i.method()
            );
            let mu = log(&(r1.inverse() * i.at(l))).dot(&u) / theta;
            assert!(
                (i.slerp_lag(l).unwrap() - (mu - l)).abs() < 1e-12,
                "{} lag at {l}",
                i.method()
            );
        }
    }
    assert!(matrix.slerp_lag(0.25).unwrap() < -0.01 && matrix.slerp_lag(0.75).unwrap() > 0.01);
    assert!(matrix.distance_to_slerp_at_same_lambda(0.25) > 0.01);
    assert!(matrix.distance_to_slerp_at_same_lambda(0.5) < 1e-12);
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
    // A jump, not a speed: none at l = 1/2, zero on both sides (R1, then R2), the jump recorded
    // with its angle pi. The finite difference would report pi / h there.
    assert!(!middle.unique);
    assert_eq!(interpolation.angular_speed(0.5), None);
    for l in [0.1, 0.5 - 1e-3, 0.5 + 1e-3, 0.9] {
        assert!(interpolation.angular_speed(l).unwrap() < 1e-9, "at {l}");
    }
    let jumps = interpolation.jumps();
    assert_eq!(jumps.len(), 1);
    assert_eq!(jumps[0].lambda, 0.5);
    assert!((jumps[0].angle - PI).abs() < 1e-9, "{jumps:?}");
    let finite_difference = interpolation.angular_speed_finite_difference(0.5);
    assert!((finite_difference - PI / ANGULAR_SPEED_STEP).abs() < 1e-6 * finite_difference);
    // Every other method is continuous there, and so is the blend one degree short of pi.
    assert!(Interpolation::new(Method::Nlerp, r1, r2).jumps().is_empty());
    let near = Interpolation::new(Method::Matrix, r1, r1 * exp(&(u * (PI - 1f64.to_radians()))));
    assert!(near.jumps().is_empty());
    // Its peak speed is 2 tan(theta / 2) at l = 1/2: 229 rad per unit l at 179 degrees.
    let peak = 2.0 * ((PI - 1f64.to_radians()) / 2.0).tan();
    assert!((near.angular_speed(0.5).unwrap() - peak).abs() < 1e-9 * peak);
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
            assert!(interpolation.angular_speed(l).unwrap() < 1e-12);
            assert!(
                interpolation.slerp_lag(l).is_none(),
                "no SLERP timing when R1 = R2"
            );
        }
    }
    // Winding and long way turn about R1's z axis.
    let winding = Interpolation::new(Method::Winding { turns: 2 }, r, r);
    assert!((winding.angular_speed(0.3).unwrap() - 2.0 * TAU).abs() < 1e-12);
    assert!((winding.rotation_axis().unwrap() - r * Vector3::z()).norm() < 1e-15);
    assert_eq!(winding.winding_passes(1.0), (1, 1));
    let long = Interpolation::new(Method::LongWay, r, r);
    assert!((long.angular_speed(0.7).unwrap() - TAU).abs() < 1e-12);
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
    assert!((winding.angular_speed(0.37).unwrap() - total).abs() < 1e-12);
    // It never leaves its closed geodesic, though it is far from SLERP at the same l.
    let circle = winding.closed_geodesic().unwrap();
    for l in lambdas(50) {
        assert!(circle.closest(&winding.at(l)).distance < 1e-12, "at {l}");
    }
    assert!(winding.distance_to_slerp_at_same_lambda(0.5) > 1.0);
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
    assert!((reverse.angular_speed(0.5).unwrap() - (TAU - 1.0 + TAU)).abs() < 1e-12);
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
    assert!((long.angular_speed(0.5).unwrap() - (TAU - 2.0)).abs() < 1e-12);
    assert!((long.rotation_axis().unwrap() + r1 * Vector3::z()).norm() < 1e-14);
    assert!(distance(&long.at(1.0), &r2) < 1e-12);
    assert_eq!(long.winding_passes(1.0), (0, 0));
    // Halfway it is at theta/2 - pi about the axis, SLERP at theta/2: exactly pi apart. As a
    // set it is pi - theta/2 from SLERP's segment, equally far from both ends (not unique).
    assert!((long.distance_to_slerp_at_same_lambda(0.5) - PI).abs() < 1e-12);
    assert!((long.distance_to_geodesic(0.5) - (PI - 1.0)).abs() < 1e-12);
    let closest = long.slerp_geodesic().closest(&long.at(0.5));
    assert!(!closest.unique);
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
    assert!(euler.distance_to_geodesic(0.5) > 0.05);
    assert!(Interpolation::new(Method::Slerp, r1, r2).distance_to_geodesic(0.5) < 1e-14);
    assert!(Interpolation::new(Method::Slerp, r1, r2).distance_to_slerp_at_same_lambda(0.5) < 1e-14);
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
        let speed = linear.angular_speed(l).unwrap();
        assert!((speed - expected).abs() < 1e-12, "at {l}: {speed} vs {expected}");
    }
    let (middle, end) = (
        linear.angular_speed(0.5).unwrap(),
        linear.angular_speed(0.0).unwrap(),
    );
    assert!((end - middle).abs() > 0.01 * middle, "speeds {end} and {middle}");
    assert!(linear.distance_to_geodesic(0.5) > 0.1);
    // Its midpoint is exp of the mean of the logs.
    assert!(distance(&linear.at(0.5), &exp(&Vector3::new(1.25, 1.25, 0.0))) < 1e-14);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// The closed-form speeds agree with finite differences of the curves themselves for every
    /// method and random ends. The difference quotient over [l - h/2, l + h/2] is the mean speed
    /// there, s(l) + s''(l) h^2 / 24 + O(h^4), so the tolerance adds that truncation term, with
    /// s'' from second differences of the closed form (the matrix blend near a half turn turns
    /// fast in a narrow window, where s'' reaches 1e6). At the ends the interval is one-sided:
    /// O(h) there.
    #[test]
    fn closed_form_speeds_match_finite_differences(w1 in rotvec(), w2 in rotvec(), l in 0.0..1.0f64) {
        let (r1, r2) = (exp(&w1), exp(&w2));
        let h = ANGULAR_SPEED_STEP;
        for method in all_methods() {
            let interpolation = Interpolation::new(method, r1, r2);
            let speed = |l: f64| interpolation.angular_speed(l).unwrap();
            let exact = speed(l);
            let numeric = interpolation.angular_speed_finite_difference(l);
            let inside = (h..=1.0 - h).contains(&l);
            let tolerance = if inside {
                let curvature = (speed(l + h) - 2.0 * exact + speed(l - h)) / (h * h);
                1e-5 * exact.max(1.0) + 2.0 * curvature.abs() * h * h / 24.0
            } else {
                1e-2 * exact.max(1.0)
            };
            prop_assert!((exact - numeric).abs() < tolerance,
                "{} at {}: {} vs {} (tolerance {})", method, l, exact, numeric, tolerance);
        }
    }

    /// distance_to_geodesic is the minimum over the segment and slerp_lag points at it: a
    /// brute-force search over 2,001 values of mu, refined by golden sections, agrees.
    #[test]
    fn distance_to_geodesic_is_the_minimum_over_the_segment(w1 in rotvec(), w2 in rotvec(), w in rotvec()) {
        let (r1, r2, r) = (exp(&w1), exp(&w2), exp(&w));
        let slerp = Interpolation::new(Method::Slerp, r1, r2);
        prop_assume!(slerp.geodesic_angle() > 1e-3);
        let geodesic = slerp.slerp_geodesic();
        let d = |mu: f64| distance(&r, &slerp.at(mu));
        let n = 2_000;
        let best = (0..=n).map(|k| k as f64 / n as f64).min_by(|a, b| d(*a).total_cmp(&d(*b))).unwrap();
        let (mut lo, mut hi) = ((best - 1.0 / n as f64).max(0.0), (best + 1.0 / n as f64).min(1.0));
        for _ in 0..100 {
            let (a, b) = (lo + 0.382 * (hi - lo), lo + 0.618 * (hi - lo));
            if d(a) < d(b) { hi = b } else { lo = a }
        }
        let mu = 0.5 * (lo + hi);
        let closest = geodesic.closest(&r);
        prop_assert!((closest.distance - d(mu)).abs() < 1e-9, "{} vs {}", closest.distance, d(mu));
        prop_assert!(closest.distance <= d(mu) + 1e-12);
        if closest.unique {
            prop_assert!((closest.parameter.unwrap() - mu).abs() < 1e-5, "{:?} vs {}", closest, mu);
        }
    }
}

#[test]
fn quaternions_are_continuous_along_every_curve_and_represent_it() {
    for (r1, r2) in edge_pairs() {
        for method in all_methods() {
            let interpolation = Interpolation::new(method, r1, r2);
            let q0 = interpolation.quaternion_at(0.0);
            assert!(q0.w >= 0.0, "{method}: starts in the canonical hemisphere");
            let mut previous = q0;
            for l in lambdas(2000) {
                let q = interpolation.quaternion_at(l);
                assert!(distance(&q.to_rotation_matrix(), &interpolation.at(l)) < 1e-12);
                // Steps of at most the curve's turn per step (a jump may flip it).
                if interpolation.jumps().iter().all(|j| (j.lambda - l).abs() > 1e-3) {
                    assert!(q.coords.dot(&previous.coords) > 0.9, "{method} flips at {l}");
                }
                previous = q;
            }
        }
    }
    // One extra turn from I to Rz(120 deg) turns 480 deg: the quaternion ends at -q(R2).
    let r2 = exp(&Vector3::new(0.0, 0.0, 120f64.to_radians()));
    let winding = Interpolation::new(Method::Winding { turns: 1 }, Rotation3::identity(), r2);
    let end = winding.quaternion_at(1.0);
    let canonical = so3anim::so3::to_quaternion(&r2);
    assert!((end.coords + canonical.coords).norm() < 1e-12, "{end:?}");
}

#[test]
fn typed_euler_angles_are_interpolated_as_typed() {
    // euler:0,60,0 -> euler:0,120,0 turns about y through 90 deg; the canonical triple of the
    // end, (-180, 60, 180), would take another path.
    let deg = |a: [f64; 3]| a.map(f64::to_radians);
    let typed = Interpolation::euler_between(deg([0.0, 60.0, 0.0]), deg([0.0, 120.0, 0.0]));
    let expected = exp(&Vector3::new(0.0, FRAC_PI_2, 0.0));
    assert!(distance(&typed.at(0.5), &expected) < 1e-12);
    assert!(
        typed.distance_to_geodesic(0.5) < 1e-12,
        "a rotation about y is SLERP's path"
    );
    let [a, b, g] = typed.euler_angles_at(0.25).unwrap().map(f64::to_degrees);
    assert!(a.abs() < 1e-12 && (b - 75.0).abs() < 1e-12 && g.abs() < 1e-12);
    let canonical = Interpolation::new(Method::Euler, *typed.start(), *typed.end());
    let ends = canonical.euler_ends().unwrap();
    assert!((ends.1[0].to_degrees().abs() - 180.0).abs() < 1e-9, "{ends:?}");
    assert!(distance(&canonical.at(0.5), &expected) > 0.5);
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
