//! Euler angles, quaternions and the projection onto SO(3): round trips, gimbal lock, the
//! double cover, optimality of the projection.

use std::f64::consts::{FRAC_PI_2, PI};

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use so3anim::so3::euler::{
    angle_to_gimbal_lock, from_euler_xyz, from_euler_xyz_degrees, gimbal_lock_proximity, is_gimbal_locked,
    to_euler_xyz, to_euler_xyz_degrees,
};
use so3anim::so3::maps::{exp, log};
use so3anim::so3::project::{ProjectionChoice, orthogonality_error, project_to_so3};
use so3anim::so3::quat::{
    aligned_to, canonical, from_quaternion_wxyz, negated, quaternion_from_rotvec, same_rotation,
    to_quaternion, unit_quaternion_wxyz, wxyz,
};

fn rotation_error(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    (a.matrix() - b.matrix()).norm()
}

fn rotvec() -> impl Strategy<Value = Vector3<f64>> {
    (-4.0..4.0f64, -4.0..4.0f64, -4.0..4.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

proptest! {
    /// Away from gimbal lock (|cos beta| >= 0.01) the angles come back to 1e-12: their
    /// conditioning is 1 / |cos beta|.
    #[test]
    fn euler_angles_round_trip_away_from_gimbal_lock(
        a in -(PI - 1e-3)..(PI - 1e-3), b in -(FRAC_PI_2 - 0.01)..(FRAC_PI_2 - 0.01), g in -(PI - 1e-3)..(PI - 1e-3)
    ) {
        let back = to_euler_xyz(&from_euler_xyz(a, b, g));
        prop_assert!((back[0] - a).abs() < 1e-12 && (back[1] - b).abs() < 1e-12 && (back[2] - g).abs() < 1e-12,
            "{:?} vs {:?}", back, [a, b, g]);
    }

    /// For every rotation, including those at or near the lock, the angles reproduce the matrix.
    #[test]
    fn euler_angles_reproduce_every_rotation(w in rotvec()) {
        let r = exp(&w);
        let [a, b, g] = to_euler_xyz(&r);
        prop_assert!(rotation_error(&from_euler_xyz(a, b, g), &r) < 1e-13);
        prop_assert!((-PI..=PI).contains(&a) && (-FRAC_PI_2..=FRAC_PI_2).contains(&b) && (-PI..=PI).contains(&g));
        prop_assert!((gimbal_lock_proximity(&r) - b.cos()).abs() < 1e-12);
    }

    #[test]
    fn quaternions_are_canonical_and_agree_with_nalgebra(w in rotvec()) {
        let r = exp(&w);
        let q = to_quaternion(&r);
        prop_assert!(q.w >= 0.0);
        prop_assert!(rotation_error(&q.to_rotation_matrix(), &r) < 1e-14);
        // nalgebra's own (Shepperd-type) conversion gives q or -q.
        let theirs = UnitQuaternion::from_rotation_matrix(&r);
        prop_assert!(same_rotation(&q, &theirs, 1e-14));
        prop_assert_eq!(canonical(&negated(&q)), q);
        prop_assert!(rotation_error(&from_quaternion_wxyz(wxyz(&negated(&q))).unwrap(), &r) < 1e-14);
    }

    /// The projection is the nearest rotation: no nearby rotation is nearer, and P^T M is
    /// symmetric (the first-order condition of argmax trace(R^T M)).
    #[test]
    fn projection_is_the_nearest_rotation(w in rotvec(), noise in proptest::collection::vec(-0.4..0.4f64, 9)) {
        let m = exp(&w).into_inner() + Matrix3::from_row_slice(&noise);
        let p = project_to_so3(&m);
        let r = p.rotation.into_inner();
        prop_assert!(orthogonality_error(&r) < 1e-14 && (r.determinant() - 1.0).abs() < 1e-14);
        let symmetric = r.transpose() * m;
        prop_assert!((symmetric - symmetric.transpose()).norm() < 1e-13);
        let best = (m - r).norm();
        for d in [Vector3::x(), Vector3::y(), Vector3::z(), Vector3::new(1.0, -1.0, 1.0)] {
            for h in [1e-3, -1e-3, 0.3] {
                let other = p.rotation * exp(&(d * h));
                prop_assert!((m - other.into_inner()).norm() >= best - 1e-14);
            }
        }
    }
}

#[test]
fn gimbal_lock_is_decomposed_deterministically() {
    for (a, g) in [(0.4, 0.3), (-2.0, 1.5), (3.0, 3.0)] {
        for b in [FRAC_PI_2, -FRAC_PI_2] {
            let r = from_euler_xyz(a, b, g);
            assert!(is_gimbal_locked(&r) && gimbal_lock_proximity(&r) < 1e-15);
            assert!(angle_to_gimbal_lock(&r) < 1e-15);
            let angles = to_euler_xyz(&r);
            assert_eq!(angles[2], 0.0, "gamma is set to 0 at the lock");
            let folded = if b > 0.0 { a + g } else { a - g };
            // alpha is the folded angle, wrapped to (-pi, pi].
            let wrapped = (folded + PI).rem_euclid(2.0 * PI) - PI;
            assert!((angles[0] - wrapped).abs() < 1e-12, "{angles:?} vs {wrapped}");
            assert!(rotation_error(&from_euler_xyz(angles[0], angles[1], angles[2]), &r) < 1e-15);
            assert_eq!(to_euler_xyz(&r), angles, "same input, same answer");
        }
    }
}

#[test]
fn near_gimbal_lock_the_matrix_still_comes_back() {
    for d in [1e-3, 1e-6, 1e-9, 1e-11, 1e-13] {
        let r = from_euler_xyz(0.7, FRAC_PI_2 - d, -0.3);
        let [a, b, g] = to_euler_xyz(&r);
        // Beyond the lock tolerance (1e-12) the decomposition is exact; inside it, gamma is
        // folded into alpha at a cost of ~|cos beta| <= 1e-12.
        let bound = if d > 1e-12 { 1e-14 } else { 2e-12 };
        assert!(rotation_error(&from_euler_xyz(a, b, g), &r) < bound, "d = {d:e}");
        assert!((gimbal_lock_proximity(&r) - d.sin()).abs() < 1e-15);
        assert!((angle_to_gimbal_lock(&r) - d).abs() < 1e-15);
    }
}

#[test]
fn degrees_helpers_convert() {
    let r = from_euler_xyz_degrees(30.0, -45.0, 60.0);
    let back = to_euler_xyz_degrees(&r);
    assert!(
        (back[0] - 30.0).abs() < 1e-12 && (back[1] + 45.0).abs() < 1e-12 && (back[2] - 60.0).abs() < 1e-12
    );
}

#[test]
fn half_turn_quaternions_follow_the_sign_rule() {
    // w = 0: the vector part's largest component is made positive, as log does.
    let n = Vector3::new(0.2, -0.9, 0.3).normalize();
    let q = to_quaternion(&exp(&(n * PI)));
    assert!(q.w.abs() < 1e-15 && q.j > 0.0);
    assert!((q.vector() + n).norm() < 1e-14);
    assert!((log(&exp(&(n * PI))) + n * PI).norm() < 1e-14);
    let exact = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, -0.8, 0.0, 0.6));
    assert_eq!(wxyz(&canonical(&exact)), [0.0, 0.8, 0.0, -0.6]);
    let kept = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, -0.6, 0.0, 0.8));
    assert_eq!(canonical(&kept), kept);
}

#[test]
fn quaternion_helpers_handle_the_double_cover() {
    let q = quaternion_from_rotvec(&Vector3::new(0.1, 0.2, 0.3));
    let minus = negated(&q);
    assert!(same_rotation(&q, &minus, 0.0));
    assert_eq!(aligned_to(&minus, &q), q);
    let tiny = quaternion_from_rotvec(&Vector3::new(1e-10, 0.0, 0.0));
    assert!((tiny.i - 5e-11).abs() < 1e-25 && tiny.w == 1.0);
    // Any non-zero size is a direction (scaled before normalising): 1e-13 x is the half turn
    // about x; only zero is no rotation.
    let tiny_x = unit_quaternion_wxyz([0.0, 1e-13, 0.0, 0.0]).unwrap();
    assert_eq!([tiny_x.w, tiny_x.i, tiny_x.j, tiny_x.k], [0.0, 1.0, 0.0, 0.0]);
    let err = unit_quaternion_wxyz([0.0; 4]).unwrap_err().to_string();
    assert!(err.contains("is zero"), "{err}");
    assert!(from_quaternion_wxyz([1.0, f64::INFINITY, 0.0, 0.0]).is_err());
    let r = from_quaternion_wxyz([0.0, 0.0, 0.0, -3.0]).unwrap();
    assert!(rotation_error(&r, &exp(&Vector3::new(0.0, 0.0, PI))) < 1e-15);
}

#[test]
fn projection_reports_every_case() {
    let r = exp(&Vector3::new(0.3, -0.2, 1.0));
    // det < 0: a rotation composed with a reflection and unequal scales.
    let m = r.into_inner() * Matrix3::from_diagonal(&Vector3::new(3.0, 2.0, -1.0));
    let p = project_to_so3(&m);
    assert_eq!(p.choice, ProjectionChoice::ReflectionFixed);
    assert!((p.determinant + 6.0).abs() < 1e-13 && !p.degenerate);
    assert!((p.singular_values - Vector3::new(3.0, 2.0, 1.0)).norm() < 1e-13);
    // Nearest: keep the two large axes, flip the small one: R diag(1, 1, 1)... = r.
    assert!(rotation_error(&p.rotation, &r) < 1e-13);
    // Rank 2 is still unique.
    let m = r.into_inner() * Matrix3::from_diagonal(&Vector3::new(1.0, 0.5, 0.0));
    let p = project_to_so3(&m);
    assert!(!p.degenerate && rotation_error(&p.rotation, &r) < 1e-13);
    // Rank 1 and rank 0: documented choices, never NaN.
    let m = Vector3::new(0.0, 1.0, 0.0) * Vector3::new(0.0, -1.0, 0.0).transpose();
    let p = project_to_so3(&m);
    assert_eq!(p.choice, ProjectionChoice::RankOne);
    assert!((p.rotation * Vector3::new(0.0, -1.0, 0.0) - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-14);
    assert!(p.rotation.matrix().iter().all(|x| x.is_finite()));
    let p = project_to_so3(&Matrix3::zeros());
    assert_eq!(
        (p.choice, p.rotation),
        (ProjectionChoice::RankZero, Rotation3::identity())
    );
    let p = project_to_so3(&Matrix3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0));
    assert_eq!(p.choice, ProjectionChoice::NotFinite);
    assert!(p.degenerate && p.determinant == 0.0);
}

#[test]
fn orthogonality_error_separates_rotations_from_other_matrices() {
    assert!(orthogonality_error(exp(&Vector3::new(1.0, 2.0, 3.0)).matrix()) < 1e-14);
    assert!((orthogonality_error(&(Matrix3::identity() * 2.0)) - 3f64.sqrt() * 3.0).abs() < 1e-14);
}
