//! The Lie algebra so(3) and the maps between it and SO(3): hat, vee, exp (Rodrigues), log,
//! and the left and right Jacobians of exp.

use nalgebra::{Matrix3, Rotation3, Vector3};

use crate::error::{Error, Result, quote_vector};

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
#[inline]
pub fn hat(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// vee: so(3) -> R^3, the inverse of [`hat`]. For a matrix that is not exactly skew it returns
/// the vector of its skew part, vee((M - M^T) / 2).
#[inline]
pub fn vee(m: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(
        0.5 * (m[(2, 1)] - m[(1, 2)]),
        0.5 * (m[(0, 2)] - m[(2, 0)]),
        0.5 * (m[(1, 0)] - m[(0, 1)]),
    )
}

/// sin(x) / x, by its Taylor series below [`SMALL_ANGLE`] (where the quotient loses digits).
#[inline]
pub fn sinc(x: f64) -> f64 {
    if x.abs() < SMALL_ANGLE {
        let x2 = x * x;
        1.0 - x2 / 6.0 * (1.0 - x2 / 20.0)
    } else {
        x.sin() / x
    }
}

/// (sin x, cos x) to within about 2e-16 (absolute) of the correctly rounded values for
/// |x| <= [`FAST_SIN_COS_RANGE`] (libm's otherwise): x = k pi/2 + r with the Cody-Waite two-part
/// pi/2 (its high part has 33 bits, so k pi/2_hi is exact for |k| < 2^20), |r| <= pi/4, then
/// fdlibm's kernel polynomials (__kernel_sin, __kernel_cos: error below 2^-58 on [-pi/4, pi/4]),
/// rotated into k's quadrant. [`exp`] takes one per call, the serial-arm fast path one per hinge
/// and forward kinematics pass: libm's sincos costs about twice as much.
// Inlined: a call spills the caller's registers around it (exp's callers hold matrices).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const PIO2_HI: f64 = 1.570_796_326_734_125_6; // the first 33 bits of pi/2
    const PIO2_LO: f64 = 6.077_100_506_506_192e-11; // pi/2 - PIO2_HI
    const S: [f64; 6] = [
        -1.666_666_666_666_663_2e-1,
        8.333_333_333_322_49e-3,
        -1.984_126_982_985_795e-4,
        2.755_731_370_707_007e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_66e-2,
        -1.388_888_888_887_411e-3,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    if x.is_nan() || x.abs() > FAST_SIN_COS_RANGE {
        return x.sin_cos();
    }
    // Round to the nearest integer by adding and removing 1.5 * 2^52 (exact for |x 2/pi| < 2^51;
    // f64::round is a libm call on the baseline x86-64 target).
    const ROUND: f64 = 6_755_399_441_055_744.0;
    let k = (x * std::f64::consts::FRAC_2_PI + ROUND) - ROUND;
    let r = (x - k * PIO2_HI) - k * PIO2_LO;
    let z = r * r;
    let sin = r + r * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    match (k as i64).rem_euclid(4) {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// The largest |x| (radians) [`sin_cos`] reduces itself; beyond it, libm's.
pub const FAST_SIN_COS_RANGE: f64 = 1e5;

/// The coefficients (sin t / t, (1 - cos t) / t^2) of Rodrigues' formula, from one [`sin_cos`] of
/// t / 2: sin t = 2 sin(t/2) cos(t/2) and 1 - cos t = 2 sin^2(t/2), so neither has the
/// cancellation of 1 - cos t as t -> 0; Taylor series below [`SMALL_ANGLE`].
fn rodrigues_coefficients(theta: f64) -> (f64, f64) {
    if theta < SMALL_ANGLE {
        let t2 = theta * theta;
        (
            1.0 - t2 / 6.0 * (1.0 - t2 / 20.0),
            0.5 - t2 / 24.0 * (1.0 - t2 / 30.0),
        )
    } else {
        let (s, c) = sin_cos(0.5 * theta);
        (2.0 * s * c / theta, 2.0 * s * s / (theta * theta))
    }
}

/// I + a hat(w) + b hat(w)^2, written out with hat(w)^2 = w w^T - |w|^2 I (no matrix product):
/// the shape shared by exp, the Jacobians and the inverse Jacobian.
fn identity_plus_hat_terms(w: &Vector3<f64>, a: f64, b: f64) -> Matrix3<f64> {
    let (x, y, z) = (w.x, w.y, w.z);
    let (bxy, bxz, byz) = (b * x * y, b * x * z, b * y * z);
    Matrix3::new(
        1.0 - b * (y * y + z * z),
        bxy - a * z,
        bxz + a * y,
        bxy + a * z,
        1.0 - b * (x * x + z * z),
        byz - a * x,
        bxz - a * y,
        byz + a * x,
        1.0 - b * (x * x + y * y),
    )
}

/// exp: so(3) -> SO(3) by Rodrigues' formula, for an angle-axis vector `w` (|w| = angle, rad):
///
/// ```text
/// exp(hat(w)) = I + sin|w| / |w| hat(w) + (1 - cos|w|) / |w|^2 hat(w)^2
/// ```
///
/// Accurate to machine precision for every `w`, including `w = 0` (series below [`SMALL_ANGLE`]).
/// Any |w| is accepted (angles beyond pi wrap around, exp is not injective).
#[inline]
pub fn exp(w: &Vector3<f64>) -> Rotation3<f64> {
    let (a, b) = rodrigues_coefficients(w.norm());
    Rotation3::from_matrix_unchecked(identity_plus_hat_terms(w, a, b))
}

/// [`exp`] of an angle-axis vector from user input, or [`Error::Input`] naming `what` when the
/// angle is too large for Rodrigues' formula: |w|^2 overflows beyond |w| of about 1.3e154 rad
/// (or a component is not finite), and the matrix would come out NaN. Such an angle has no
/// meaningful digits left modulo a turn anyway; the message asks for it modulo 2 pi.
pub fn checked_exp(w: &Vector3<f64>, what: &str) -> Result<Rotation3<f64>> {
    let r = exp(w);
    if r.matrix().iter().all(|v| v.is_finite()) {
        Ok(r)
    } else {
        Err(Error::input(format!(
            "{what} {}: the angle is too large to compute with; give it modulo a full turn \
             (2 pi radians, 360 degrees)",
            quote_vector(w.iter())
        )))
    }
}

/// The rotation angle theta in [0, pi] of `r`, from both the trace and the skew part,
/// theta = atan2(|vee(R - R^T)|, trace(R) - 1), which is accurate at 0 and at pi alike
/// (arccos((trace - 1) / 2) loses half the digits at both ends).
#[inline]
pub fn angle(r: &Rotation3<f64>) -> f64 {
    let m = r.matrix();
    let s = vee(m).norm(); // = sin(theta)
    let c = 0.5 * (m.trace() - 1.0); // = cos(theta)
    s.atan2(c.clamp(-1.0, 1.0))
}

/// A rotation whose skew part |vee(R - R^T) / 2| = sin(theta) is at most this, with theta near
/// pi, is taken as an exact half turn by [`log`]: the sign of sin(theta) n is then rounding
/// noise (each entry of a computed rotation carries ~1e-16 of error), so the axis sign is chosen
/// by the deterministic rule instead. This treats angles within ~1.8e-15 rad of pi as pi.
pub const HALF_TURN_TIE: f64 = 8.0 * f64::EPSILON;

/// The sign rule for an axis `n` of a half turn, where n and -n give the same rotation: the
/// component of largest magnitude is made positive (ties: the first such component). Returns
/// `n` or `-n`. [`log`] and the quaternion conversions both use it, so they agree.
pub fn canonical_half_turn_axis(n: &Vector3<f64>) -> Vector3<f64> {
    let k = largest_magnitude_index(n);
    if n[k] < 0.0 { -n } else { *n }
}

/// The index of the component of largest magnitude (the first one on ties).
fn largest_magnitude_index(v: &Vector3<f64>) -> usize {
    let mut k = 0;
    for i in 1..3 {
        if v[i].abs() > v[k].abs() {
            k = i;
        }
    }
    k
}

/// log: SO(3) -> so(3), the principal logarithm as an angle-axis vector with |w| in [0, pi]:
///
/// ```text
/// log(R) = theta / (2 sin theta) vee(R - R^T),   theta = atan2(|vee(R - R^T)| / 2, (trace R - 1) / 2)
/// ```
///
/// That formula breaks down near theta = pi, where sin theta -> 0. For theta > 2 pi / 3 the axis
/// is recovered from the symmetric part, (R + R^T) / 2 - cos(theta) I = (1 - cos theta) n n^T,
/// using its largest diagonal entry (well conditioned there), and its sign from the skew part.
/// At a half turn (sin theta <= [`HALF_TURN_TIE`]) both n pi and -n pi are logarithms; the
/// choice is [`canonical_half_turn_axis`]: the component of largest magnitude is positive.
/// Near the identity (theta < [`SMALL_ANGLE`]) a series replaces theta / sin theta.
///
/// Accuracy: |log(exp(w)) - w| ~ 1e-16 for |w| away from pi; at |w| = pi - d the axis is
/// recovered to ~1e-16 and the angle to ~1e-16 as well (atan2 of both parts), so the round trip
/// stays below 1e-12 down to d ~ 1e-15.
#[inline]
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
    let diagonal = sym.diagonal();
    let k = largest_magnitude_index(&diagonal);
    let nk = (sym[(k, k)] / one_minus_c).max(0.0).sqrt();
    if nk < 1e-8 || !nk.is_finite() {
        // Only for a matrix that is not a rotation (a rotation's largest diagonal entry here is
        // at least (1 - c) / 3): fall back to the skew formula rather than divide by ~0.
        return skew * (theta / s.max(f64::MIN_POSITIVE));
    }
    let mut n = Vector3::zeros();
    for i in 0..3 {
        n[i] = if i == k {
            nk
        } else {
            sym[(i, k)] / (one_minus_c * nk)
        };
    }
    n /= n.norm();
    if s <= HALF_TURN_TIE {
        n = canonical_half_turn_axis(&n);
    } else if n.dot(&skew) < 0.0 {
        n = -n;
    }
    n * theta
}

/// The coefficients ((1 - cos t) / t^2, (t - sin t) / t^3) of the Jacobians, the first without
/// cancellation (as in [`exp`]), the second by its series below 1e-2 where the closed form loses
/// digits (relative error ~6 eps / t^2).
fn jacobian_coefficients(theta: f64) -> (f64, f64) {
    let (_, a) = rodrigues_coefficients(theta);
    let t2 = theta * theta;
    let b = if theta < 1e-2 {
        // (t - sin t) / t^3 = 1/6 - t^2/120 + t^4/5040 - t^6/362880
        1.0 / 6.0 - t2 / 120.0 * (1.0 - t2 / 42.0 * (1.0 - t2 / 72.0))
    } else {
        (theta - theta.sin()) / (t2 * theta)
    };
    (a, b)
}

/// The left Jacobian of SO(3), with exp(w + d) ~ exp(J_l(w) d) exp(w) for small d:
///
/// ```text
/// J_l(w) = I + (1 - cos t) / t^2 hat(w) + (t - sin t) / t^3 hat(w)^2,   t = |w|
/// ```
///
/// It is also the matrix V of the SE(3) exponential ([`crate::se3::exp`]).
#[inline]
pub fn left_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    let (a, b) = jacobian_coefficients(w.norm());
    identity_plus_hat_terms(w, a, b)
}

/// The right Jacobian of SO(3), with exp(w + d) ~ exp(w) exp(J_r(w) d) for small d:
/// J_r(w) = J_l(-w) = I - (1 - cos t) / t^2 hat(w) + (t - sin t) / t^3 hat(w)^2.
pub fn right_jacobian(w: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian(&-w)
}

/// The inverse of the left Jacobian, valid for |w| < 2 pi (J_l is singular at |w| = 2 pi k):
///
/// ```text
/// J_l(w)^-1 = I - hat(w) / 2 + (1 / t^2 - (1 + cos t) / (2 t sin t)) hat(w)^2
/// ```
///
/// The coefficient is (1 - h cot h) / t^2 with h = t / 2, evaluated as (sin h - h cos h) /
/// (t^2 sin h), which is finite at t = pi (where the printed form is 0 / 0), and by the series
/// 1/12 + t^2/720 + t^4/30240 below 1e-2.
pub fn left_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    let theta = w.norm();
    let c = if theta < 1e-2 {
        let t2 = theta * theta;
        // By products, not divisions by 720 and 30240.
        const C2: f64 = 1.0 / 720.0;
        const C4: f64 = 1.0 / 30240.0;
        1.0 / 12.0 + t2 * (C2 + t2 * C4)
    } else {
        // (1 - h cos h / sin h) / t^2 = (sin h - h cos h) / (t^2 sin h), h = t / 2: one
        // division (it is on the Jacobian's chain of dependent operations).
        let half = 0.5 * theta;
        let (sin, cos) = sin_cos(half);
        (sin - half * cos) / (theta * theta * sin)
    };
    identity_plus_hat_terms(w, -0.5, c)
}

/// The inverse of the right Jacobian: J_r(w)^-1 = J_l(-w)^-1.
pub fn right_jacobian_inverse(w: &Vector3<f64>) -> Matrix3<f64> {
    left_jacobian_inverse(&-w)
}

/// The exact partial derivatives of Rodrigues' formula, d exp(w) / d w_i for i = x, y, z:
///
/// ```text
/// d exp(w) / d w_i = hat(J_l(w) e_i) exp(w)
/// ```
///
/// (from exp(w + h e_i) ~ exp(h J_l(w) e_i) exp(w)). The lecture's hat(e_i) exp(w), see
/// [`lecture_exp_partial_derivatives`], equals it only at w = 0 or when e_i is parallel to w.
pub fn exp_partial_derivatives(w: &Vector3<f64>) -> [Matrix3<f64>; 3] {
    let jl = left_jacobian(w);
    let r = exp(w).into_inner();
    [0, 1, 2].map(|i| hat(&jl.column(i).into_owned()) * r)
}

/// The lecture's derivative of the exponential, d exp(w) / d w_i ~ hat(e_i) exp(w) (slide "The
/// Jacobian of the Forward Kinematics"). Exact only at w = 0 or when e_i is parallel to w; the
/// exact one is [`exp_partial_derivatives`]. Kept so the two can be compared.
pub fn lecture_exp_partial_derivatives(w: &Vector3<f64>) -> [Matrix3<f64>; 3] {
    let r = exp(w).into_inner();
    [0, 1, 2].map(|i| hat(&Vector3::ith(i, 1.0)) * r)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// [`sin_cos`] against libm's sin and cos: random angles of a few turns and far beyond,
    /// quadrant boundaries, signed zeros, and the handover to libm.
    #[test]
    fn the_fast_sine_and_cosine_match_libm() {
        use rand::{Rng, SeedableRng, rngs::StdRng};
        let mut rng = StdRng::seed_from_u64(2);
        let mut angles: Vec<f64> = (0..100_000).map(|_| rng.random_range(-20.0..20.0)).collect();
        angles.extend((0..20_000).map(|_| rng.random_range(-FAST_SIN_COS_RANGE..FAST_SIN_COS_RANGE)));
        for k in -64..=64 {
            let edge = f64::from(k) * std::f64::consts::FRAC_PI_4;
            angles.extend([edge, edge.next_up(), edge.next_down()]);
        }
        angles.extend([
            0.0,
            -0.0,
            1e-300,
            FAST_SIN_COS_RANGE,
            2.0 * FAST_SIN_COS_RANGE,
            f64::NAN,
        ]);
        for x in angles {
            let (s, c) = sin_cos(x);
            if x.is_nan() {
                assert!(s.is_nan() && c.is_nan());
                continue;
            }
            assert!((s - x.sin()).abs() <= 2.5e-16, "sin({x}) = {s} vs {}", x.sin());
            assert!((c - x.cos()).abs() <= 2.5e-16, "cos({x}) = {c} vs {}", x.cos());
        }
    }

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
