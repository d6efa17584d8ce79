//! Euler angles in the lecture's convention, R = Rx(alpha) Ry(beta) Rz(gamma) (intrinsic X-Y-Z,
//! SciPy's `"XYZ"`), both directions, and how close a rotation is to gimbal lock.
//!
//! All angles are in radians here; the command line speaks degrees and converts with
//! [`from_euler_xyz_degrees`].

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Below this |cos beta| a rotation is decomposed as an exact gimbal lock by [`to_euler_xyz`]
/// (gamma = 0). Rounding makes alpha - gamma (beta = +90 deg) or alpha + gamma (beta = -90 deg)
/// meaningless there anyway; the threshold is small enough that the decomposition still
/// reproduces the matrix to ~1e-12.
pub const GIMBAL_LOCK_TOLERANCE: f64 = 1e-12;

/// The rotation R = Rx(alpha) Ry(beta) Rz(gamma), angles in radians:
///
/// ```text
///     [ cb cg            -cb sg             sb    ]
/// R = [ ca sg + sa sb cg  ca cg - sa sb sg  -sa cb ]
///     [ sa sg - ca sb cg  sa cg + ca sb sg   ca cb ]
/// ```
///
/// with ca = cos(alpha), sb = sin(beta) and so on (the lecture's product of three matrices).
pub fn from_euler_xyz(alpha: f64, beta: f64, gamma: f64) -> Rotation3<f64> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let (sg, cg) = gamma.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(
        cb * cg,
        -cb * sg,
        sb,
        ca * sg + sa * sb * cg,
        ca * cg - sa * sb * sg,
        -sa * cb,
        sa * sg - ca * sb * cg,
        sa * cg + ca * sb * sg,
        ca * cb,
    ))
}

/// The angular velocity (world frame, rad per unit time) of R(t) = Rx(alpha) Ry(beta) Rz(gamma)
/// when the angles change at `rates` = (alpha', beta', gamma'):
///
/// ```text
/// omega = alpha' e_x + Rx(alpha) beta' e_y + Rx(alpha) Ry(beta) gamma' e_z
/// ```
///
/// (R' R^T = hat(omega)). Its length is the angular speed, the same in the body frame. This is
/// the lecture's "derivative is complex": the rates mix through the first two rotations, and at
/// gimbal lock (beta = +-pi/2) e_x and Rx Ry e_z are parallel, so alpha' and gamma' add.
pub fn euler_xyz_angular_velocity(angles: [f64; 3], rates: [f64; 3]) -> Vector3<f64> {
    let (sa, ca) = angles[0].sin_cos();
    let (sb, cb) = angles[1].sin_cos();
    // Rx(alpha) e_y = (0, ca, sa); Rx(alpha) Ry(beta) e_z = (sb, -sa cb, ca cb), the third column.
    Vector3::new(rates[0], 0.0, 0.0)
        + Vector3::new(0.0, ca, sa) * rates[1]
        + Vector3::new(sb, -sa * cb, ca * cb) * rates[2]
}

/// [`from_euler_xyz`] with the angles in degrees, as the command line gives them.
pub fn from_euler_xyz_degrees(alpha: f64, beta: f64, gamma: f64) -> Rotation3<f64> {
    from_euler_xyz(alpha.to_radians(), beta.to_radians(), gamma.to_radians())
}

/// The Euler angles [alpha, beta, gamma] (radians) with R = Rx(alpha) Ry(beta) Rz(gamma), in the
/// ranges alpha, gamma in [-pi, pi], beta in [-pi/2, pi/2] (SciPy's ranges for `"XYZ"`).
///
/// Away from gimbal lock: beta = atan2(r02, |cos beta|) with |cos beta| = hypot(r12, r22),
/// alpha = atan2(-r12, r22); then gamma is read from Rx(alpha)^T R = Ry(beta) Rz(gamma), so the
/// three angles reproduce R to rounding even close to the lock, where alpha - gamma (or
/// alpha + gamma) is ill-determined.
///
/// At gimbal lock (|cos beta| < [`GIMBAL_LOCK_TOLERANCE`], beta = +-pi/2) only alpha + gamma
/// (beta = +pi/2) or alpha - gamma (beta = -pi/2) is defined, since there
/// R = Rx(alpha +- gamma) Ry(+-pi/2). The choice is deterministic and SciPy's: gamma = 0 and
/// alpha = atan2(r21, r11).
pub fn to_euler_xyz(r: &Rotation3<f64>) -> [f64; 3] {
    let m = r.matrix();
    let cos_beta = m[(1, 2)].hypot(m[(2, 2)]);
    let beta = m[(0, 2)].atan2(cos_beta);
    if cos_beta < GIMBAL_LOCK_TOLERANCE {
        return [m[(2, 1)].atan2(m[(1, 1)]), beta, 0.0];
    }
    let alpha = (-m[(1, 2)]).atan2(m[(2, 2)]);
    let (sa, ca) = alpha.sin_cos();
    // Row 1 of Rx(alpha)^T R = (sin gamma, cos gamma, 0).
    let sin_gamma = ca * m[(1, 0)] + sa * m[(2, 0)];
    let cos_gamma = ca * m[(1, 1)] + sa * m[(2, 1)];
    [alpha, beta, sin_gamma.atan2(cos_gamma)]
}

/// [`to_euler_xyz`] in degrees.
pub fn to_euler_xyz_degrees(r: &Rotation3<f64>) -> [f64; 3] {
    to_euler_xyz(r).map(f64::to_degrees)
}

/// How far `r` is from gimbal lock, as |cos beta| = hypot(r12, r22) in [0, 1]: 0 exactly at
/// gimbal lock (beta = +-90 deg), 1 at beta = 0. It is the factor by which the alpha and gamma
/// axes fail to be independent: the Jacobian of the Euler map has determinant cos beta, so the
/// angles of a rotation near the lock move ~1 / |cos beta| times faster than the rotation.
pub fn gimbal_lock_proximity(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    m[(1, 2)].hypot(m[(2, 2)]).min(1.0)
}

/// The angle (radians, in [0, pi/2]) between beta and the nearest gimbal lock, pi/2 - |beta|:
/// 0 at the lock. Accurate near the lock, where it is computed as atan2(|cos beta|, |sin beta|).
pub fn angle_to_gimbal_lock(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    m[(1, 2)].hypot(m[(2, 2)]).atan2(m[(0, 2)].abs())
}

/// Whether [`to_euler_xyz`] treats `r` as exactly gimbal-locked (|cos beta| below
/// [`GIMBAL_LOCK_TOLERANCE`]) and therefore sets gamma = 0.
pub fn is_gimbal_locked(r: &Rotation3<f64>) -> bool {
    gimbal_lock_proximity(r) < GIMBAL_LOCK_TOLERANCE
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn matches_the_product_of_the_three_axis_rotations() {
        let (a, b, g) = (0.3, -1.1, 2.5);
        let product = Rotation3::from_axis_angle(&Vector3::x_axis(), a)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), b)
            * Rotation3::from_axis_angle(&Vector3::z_axis(), g);
        assert!((from_euler_xyz(a, b, g).matrix() - product.matrix()).norm() < 1e-15);
    }

    #[test]
    fn gimbal_lock_folds_gamma_into_alpha() {
        // beta = +90 deg: R = Rx(alpha + gamma) Ry(90 deg).
        let r = from_euler_xyz(0.4, std::f64::consts::FRAC_PI_2, 0.3);
        assert!(is_gimbal_locked(&r));
        let [a, b, g] = to_euler_xyz(&r);
        assert_eq!(g, 0.0);
        assert!((a - 0.7).abs() < 1e-12 && (b - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        // beta = -90 deg: R = Rx(alpha - gamma) Ry(-90 deg).
        let r = from_euler_xyz(0.4, -std::f64::consts::FRAC_PI_2, 0.3);
        let [a, _, g] = to_euler_xyz(&r);
        assert!((a - 0.1).abs() < 1e-12 && g == 0.0);
    }
}
