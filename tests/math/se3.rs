//! SE(3): the lecture's twist map (composition, action, inverse) against nalgebra's Isometry3,
//! and the true exponential map against the 4x4 matrix exponential.

use std::f64::consts::PI;

use nalgebra::{Point3, Vector3};
use proptest::prelude::*;
use so3anim::se3::{self, Se3Tangent, Twist};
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
