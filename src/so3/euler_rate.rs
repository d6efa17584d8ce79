//! The Euler-rate map: how fast the body turns when the Euler angles change, the lecture's
//! "derivative is complex" and the reason for gimbal lock.
//!
//! For R = Rx(alpha) Ry(beta) Rz(gamma), differentiating gives the space angular velocity
//! (Rdot R^T = hat(omega)) as a sum of one rotation rate per gimbal ring:
//!
//! ```text
//! omega = alphadot x  +  betadot Rx(alpha) y  +  gammadot Rx(alpha) Ry(beta) z  =  E (alphadot, betadot, gammadot)
//!
//!     E = [ x | Rx(alpha) y | Rx(alpha) Ry(beta) z ]
//!
//!       = [ 1   0         sin(beta)             ]
//!         [ 0   cos(alpha)  -sin(alpha) cos(beta) ]
//!         [ 0   sin(alpha)   cos(alpha) cos(beta) ]
//! ```
//!
//! Its columns are the three rings' rotation axes in the world: the outer ring turns about x,
//! the middle ring about the outer ring's y, the inner ring about the middle ring's z. Since
//! Rx(alpha) x = x, E = Rx(alpha) F(beta) with F = [x | y | (sin beta, 0, cos beta)], so E's
//! singular values are F's and depend on beta only:
//!
//! ```text
//! F^T F = [ 1 0 s ]      eigenvalues 1 + |s|, 1, 1 - |s|   (s = sin beta)
//!         [ 0 1 0 ]
//!         [ s 0 1 ]      sigma = sqrt(1 + |s|), 1, sqrt(1 - |s|) = |cos beta| / sqrt(1 + |s|)
//! ```
//!
//! det E = cos beta = the product of the singular values (up to sign). At beta = +-90 deg the
//! smallest is 0: the inner axis Rx(alpha) Ry(beta) z = +-x lies on the outer axis, and the rate
//! (1, 0, -+1) (alpha up, gamma down by as much) turns nothing: one degree of freedom is lost.
//! A unit Euler-angle rate turns the body at a speed between sigma_min and sigma_max: the metric
//! of the angles is distorted.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// The Euler-rate map E(alpha, beta, gamma) (radians) with omega = E (alphadot, betadot,
/// gammadot), omega the space angular velocity of R = Rx(alpha) Ry(beta) Rz(gamma). gamma does
/// not enter: turning the inner ring moves no ring's axis.
pub fn euler_rate_map(alpha: f64, beta: f64) -> Matrix3<f64> {
    let axes = ring_axes(alpha, beta);
    Matrix3::from_columns(&axes)
}

/// The world rotation axes of the three gimbal rings, E's columns: the outer ring's x, the
/// middle ring's Rx(alpha) y = (0, cos alpha, sin alpha) and the inner ring's
/// Rx(alpha) Ry(beta) z = (sin beta, -sin alpha cos beta, cos alpha cos beta). Unit vectors.
pub fn ring_axes(alpha: f64, beta: f64) -> [Vector3<f64>; 3] {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    [
        Vector3::x(),
        Vector3::new(0.0, ca, sa),
        Vector3::new(sb, -sa * cb, ca * cb),
    ]
}

/// The frames the three rings carry, world from ring: the outer ring Rx(alpha), the middle ring
/// Rx(alpha) Ry(beta), the inner ring (which carries the body) R = Rx(alpha) Ry(beta) Rz(gamma).
/// Ring k turns about its own frame's axis k (x, y, z).
pub fn ring_frames(alpha: f64, beta: f64, gamma: f64) -> [Rotation3<f64>; 3] {
    let outer = Rotation3::from_axis_angle(&Vector3::x_axis(), alpha);
    let middle = outer * Rotation3::from_axis_angle(&Vector3::y_axis(), beta);
    let inner = middle * Rotation3::from_axis_angle(&Vector3::z_axis(), gamma);
    [outer, middle, inner]
}

/// The singular value decomposition E = U diag(sigma) V^T of the Euler-rate map, in closed form
/// (see the module docs): accurate to rounding at and near the lock, where a numerical SVD of a
/// nearly singular matrix loses the small value's relative accuracy.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerRateSvd {
    /// sigma_max >= sigma_mid >= sigma_min >= 0: sqrt(1 + |sin beta|), 1,
    /// |cos beta| / sqrt(1 + |sin beta|).
    pub singular_values: [f64; 3],
    /// The right singular vectors, columns in the order of `singular_values`: the Euler-rate
    /// directions (alphadot, betadot, gammadot) that turn the body fastest and slowest. With
    /// s = sign(sin beta) (+1 at sin beta = 0): (1, 0, s) / sqrt 2, (0, 1, 0), (1, 0, -s) / sqrt 2.
    pub right: Matrix3<f64>,
    /// The left singular vectors U = E V diag(1 / sigma), columns in the same order: the world
    /// directions of the angular velocity those rates give. The last column, where sigma_min
    /// is 0, is the unit vector completing a right-handed frame.
    pub left: Matrix3<f64>,
}

impl EulerRateSvd {
    /// The closed-form SVD of [`euler_rate_map`]`(alpha, beta)`.
    pub fn new(alpha: f64, beta: f64) -> Self {
        let (sb, cb) = beta.sin_cos();
        let s = if sb < 0.0 { -1.0 } else { 1.0 };
        let root = (1.0 + sb.abs()).sqrt();
        let singular_values = [root, 1.0, cb.abs() / root];
        let h = std::f64::consts::FRAC_1_SQRT_2;
        let right = Matrix3::new(h, 0.0, h, 0.0, 1.0, 0.0, s * h, 0.0, -s * h);
        let e = euler_rate_map(alpha, beta);
        let u0 = (e * right.column(0)) / singular_values[0];
        let u1 = e * right.column(1);
        // E v_min = sigma_min u_min with u_min = +-(u0 x u1): the sign that makes sigma_min >= 0
        // (either at the lock, where E v_min = 0).
        let mut u2 = u0.cross(&u1);
        if (e * right.column(2)).dot(&u2) < 0.0 {
            u2 = -u2;
        }
        EulerRateSvd {
            singular_values,
            right,
            left: Matrix3::from_columns(&[u0, u1, u2]),
        }
    }

    /// sigma_min / sigma_max, the reciprocal condition number: 1 at beta = 0, 0 at the lock.
    pub fn inverse_condition(&self) -> f64 {
        self.singular_values[2] / self.singular_values[0]
    }

    /// The Euler-rate direction (unit, radians per unit time) that turns the body slowest, at
    /// sigma_min: at the lock alpha up and gamma down by as much (beta = +90 deg) or both up
    /// (beta = -90 deg), which leaves the body where it is.
    pub fn slowest_rate(&self) -> Vector3<f64> {
        self.right.column(2).into_owned()
    }
}

/// The body's angular speed |omega| = |E (alphadot, betadot, gammadot)| for Euler-angle rates
/// `rates` (radians per unit time) at `beta`:
///
/// ```text
/// |omega|^2 = rates^T E^T E rates = alphadot^2 + betadot^2 + gammadot^2 + 2 alphadot gammadot sin(beta)
/// ```
///
/// (E^T E = F^T F, see the module docs), so it lies between sigma_min |rates| and
/// sigma_max |rates|.
pub fn angular_speed(beta: f64, rates: &Vector3<f64>) -> f64 {
    let squared = rates.norm_squared() + 2.0 * rates[0] * rates[2] * beta.sin();
    squared.max(0.0).sqrt()
}

/// The angle (radians, in [0, pi/2]) between the outer and inner rings' rotation axes as lines
/// (sign ignored): acos |sin beta|, 90 deg at beta = 0 and 0 at the lock. Computed as
/// atan2(|cos beta|, |sin beta|), accurate near the lock.
pub fn outer_inner_axis_angle(beta: f64) -> f64 {
    let (sb, cb) = beta.sin_cos();
    cb.abs().atan2(sb.abs())
}

/// The gamma change that undoes an alpha change at the lock: at beta = +90 deg,
/// R(alpha + d, beta, gamma - d) = R(alpha, beta, gamma) (R depends on alpha + gamma only); at
/// beta = -90 deg, R(alpha + d, beta, gamma + d) = R (alpha - gamma only). Returns -1 or +1, the
/// sign of gamma's change: -sign(sin beta), -1 at sin beta = 0.
pub fn compensating_gamma_sign(beta: f64) -> f64 {
    if beta.sin() < 0.0 { 1.0 } else { -1.0 }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::{from_euler_xyz, vee};

    /// omega = vee(Rdot R^T) by central differences of R along each angle.
    fn numeric_rate_map(a: f64, b: f64, g: f64) -> Matrix3<f64> {
        let h = 1e-6;
        let r = from_euler_xyz(a, b, g);
        let columns: Vec<Vector3<f64>> = (0..3)
            .map(|k| {
                let mut p = [a, b, g];
                let mut m = [a, b, g];
                p[k] += h;
                m[k] -= h;
                let d = (from_euler_xyz(p[0], p[1], p[2]).matrix()
                    - from_euler_xyz(m[0], m[1], m[2]).matrix())
                    / (2.0 * h);
                vee(&(d * r.matrix().transpose()))
            })
            .collect();
        Matrix3::from_columns(&columns)
    }

    #[test]
    fn the_columns_are_the_space_angular_velocity_of_each_angle() {
        for &(a, b, g) in &[(0.3, -1.1, 2.5), (2.0, 1.55, -0.4), (-3.0, 0.2, 1.0)] {
            let err = (euler_rate_map(a, b) - numeric_rate_map(a, b, g)).norm();
            assert!(err < 1e-8, "({a}, {b}, {g}): {err}");
        }
    }

    #[test]
    fn the_closed_form_svd_reassembles_e() {
        for &(a, b) in &[
            (0.3, -1.1),
            (2.0, std::f64::consts::FRAC_PI_2),
            (-1.0, -std::f64::consts::FRAC_PI_2),
            (0.5, 0.0),
            (1.0, 2.8),
        ] {
            let svd = EulerRateSvd::new(a, b);
            let sigma = Matrix3::from_diagonal(&Vector3::from(svd.singular_values));
            let e = svd.left * sigma * svd.right.transpose();
            assert!((e - euler_rate_map(a, b)).norm() < 1e-14, "({a}, {b})");
            assert!((svd.left.transpose() * svd.left - Matrix3::identity()).norm() < 1e-14);
            assert!((svd.right.transpose() * svd.right - Matrix3::identity()).norm() < 1e-15);
        }
    }
}
