//! The Lie algebra so(3) and the maps between it and SO(3): hat, vee, exp (Rodrigues), log,
//! and the left and right Jacobians of exp.

use nalgebra::{Matrix3, Rotation3, Vector3};

/// Below this angle (radians) exp, log and the Jacobians use Taylor series instead of the
/// closed forms, whose ratios like sin(t)/t lose digits as t -> 0.
pub const SMALL_ANGLE: f64 = 1e-4;

/// hat: R^3 -> so(3), the skew-symmetric matrix with `hat(w) v = w x v`:
///
/// ```text
///          [  0  -wz   wy ]
/// hat(w) = [  wz   0  -wx ]
///          [ -wy  wx    0 ]
/// ```
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// vee: so(3) -> R^3, the inverse of [`hat`]. For a matrix that is not exactly skew it returns
/// the vector of its skew part, vee((M - M^T) / 2).
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// The coefficients (sin t / t, (1 - cos t) / t^2) of Rodrigues' formula, by series for small t.
fn rodrigues_coefficients(theta: f64) -> (f64, f64) {
    if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        (
            1.0 - t2 / 6.0 * (1.0 - t2 / 20.0),
            0.5 - t2 / 24.0 * (1.0 - t2 / 30.0),
        )
    } else {
        (theta.sin() / theta, (1.0 - theta.cos()) / (theta * theta))
    }
}

/// exp: so(3) -> SO(3) by Rodrigues' formula, for an angle-axis vector `w` (|w| = angle, rad):
///
/// ```text
/// exp(hat(w)) = I + sin|w| / |w| hat(w) + (1 - cos|w|) / |w|^2 hat(w)^2
/// ```
///
/// Accurate to machine precision for every `w`, including `w = 0` (series below [`SMALL_ANGLE`]).
pub fn exp(w: &Vector3<f64>) -> Rotation3<f64> {
    let (a, b) = rodrigues_coefficients(w.norm());
    let k = hat(w);
    Rotation3::from_matrix_unchecked(Matrix3::identity() + k * a + k * k * b)
}

/// The rotation angle theta in [0, pi] of `r`, from both the trace and the skew part,
/// theta = atan2(|vee(R - R^T)|, trace(R) - 1), which is accurate at 0 and at pi alike
/// (arccos((trace - 1) / 2) loses half the digits at both ends).
pub fn angle(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    let s = vee(m).norm(); // = sin(theta)
    let c = 0.5 * (m.trace() - 1.0); // = cos(theta)
    s.atan2(c.clamp(-1.0, 1.0))
}

/// log: SO(3) -> so(3), the principal logarithm as an angle-axis vector with |w| in [0, pi]:
///
/// ```text
/// log(R) = theta / (2 sin theta) vee(R - R^T),   theta = arccos((trace R - 1) / 2)
/// ```
///
/// That formula breaks down near theta = pi, where sin theta -> 0: there the axis is recovered
/// from the symmetric part, (R + R^T) / 2 - cos(theta) I = (1 - cos theta) n n^T, using its
/// largest diagonal entry, and its sign from the skew part. At exactly theta = pi both n and -n
/// are logarithms; the choice is deterministic: the component of largest magnitude is positive.
/// Near the identity a series replaces theta / sin theta.
pub fn log(r: &Rotation3<f64>) -> Vector3<f64> {
    let m = r.matrix();
    let skew = vee(m); // sin(theta) n
    let s = skew.norm();
    let c = (0.5 * (m.trace() - 1.0)).clamp(-1.0, 1.0);
    let theta = s.atan2(c);
    if theta < SMALL_ANGLE {
        // theta / sin(theta) = 1 + theta^2 / 6 + 7 theta^4 / 360 + ...
        let t2 = theta * theta;
        return skew * (1.0 + t2 / 6.0 + 7.0 * t2 * t2 / 360.0);
    }
    if c > -0.5 {
        return skew * (theta / s);
    }
    // theta > 2 pi / 3: axis from the symmetric part, which is well conditioned here.
    let sym = (m + m.transpose()) * 0.5 - Matrix3::identity() * c;
    let one_minus_c = 1.0 - c;
    let k = (0..3)
        .max_by(|&i, &j| sym[(i, i)].total_cmp(&sym[(j, j)]))
        .unwrap_or(0);
    let nk = (sym[(k, k)] / one_minus_c).max(0.0).sqrt();
    let mut n = Vector3::zeros();
    for i in 0..3 {
        n[i] = if i == k {
            nk
        } else {
            sym[(i, k)] / (one_minus_c * nk)
        };
    }
    n /= n.norm();
    let d = n.dot(&skew);
    if d < 0.0 || (d == 0.0 && n[k] < 0.0) {
        n = -n;
    }
    n * theta
}

/// The coefficients ((1 - cos t) / t^2, (t - sin t) / t^3) shared by the Jacobians.
fn jacobian_coefficients(theta: f64) -> (f64, f64) {
    if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        (0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
    } else {
        let t2 = theta * theta;
        ((1.0 - theta.cos()) / t2, (theta - theta.sin()) / (t2 * theta))
    }
}

/// The left Jacobian of SO(3), with exp(w + d) ~ exp(J_l(w) d) exp(w) for small d:
///
/// ```text
/// J_l(w) = I + (1 - cos t) / t^2 hat(w) + (t - sin t) / t^3 hat(w)^2,   t = |w|
/// ```
pub fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b) = jacobian_coefficients(w.norm());
    let k = hat(w);
    Matrix3::identity() + k * a + k * k * b
}

/// The right Jacobian of SO(3), with exp(w + d) ~ exp(w) exp(J_r(w) d) for small d:
/// J_r(w) = J_l(-w) = I - (1 - cos t) / t^2 hat(w) + (t - sin t) / t^3 hat(w)^2.
pub fn right_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian(&-w)
}

/// The inverse of the left Jacobian, valid for |w| < 2 pi:
///
/// ```text
/// J_l(w)^-1 = I - hat(w) / 2 + (1 / t^2 - (1 + cos t) / (2 t sin t)) hat(w)^2
/// ```
pub fn left_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let c = if theta < SMALL_ANGLE {
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    };
    let k = hat(w);
    Matrix3::identity() - k * 0.5 + k * k * c
}

/// The inverse of the right Jacobian: J_r(w)^-1 = J_l(-w)^-1.
pub fn right_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian_inverse(&-w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exp_log_round_trip_on_ordinary_angles() {
        for w in [
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(1.0, 2.0, -0.5),
            Vector3::new(0.0, 0.0, 3.0),
        ] {
            assert!((log(&exp(&w)) - w).norm() < 1e-12, "{w}");
        }
    }

    #[test]
    fn log_at_pi_chooses_the_positive_largest_component() {
        // A half turn about y, exact: the skew part is exactly zero, so the sign rule decides.
        let r = Rotation3::from_matrix_unchecked(Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, -1.0)));
        let back = log(&r);
        assert!((back - Vector3::new(0.0, std::f64::consts::PI, 0.0)).norm() < 1e-12);
    }
}
