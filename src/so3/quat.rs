//! Unit quaternions q = (w, x, y, z) = (cos(theta/2), sin(theta/2) n) and the double cover:
//! q and -q are one rotation. Every function here that must pick one of the two says which.
//!
//! The types are nalgebra's [`UnitQuaternion`]; this module adds the conversions with an
//! explicit sign rule, sign alignment, and slerp / nlerp with the sign choice spelled out.

use nalgebra::{Quaternion, Rotation3, UnitQuaternion, Vector3, Vector4};

use super::direction::direction;
use super::maps::{SMALL_ANGLE, canonical_half_turn_axis, log, sinc};
use crate::error::quote_vector;
use crate::{Error, Result};

/// The unit quaternion of the rotation `r` in the canonical hemisphere: w >= 0. It is built as
/// q = (cos(theta/2), sin(theta/2) n) from the principal logarithm theta n = [`log`]`(r)`, so
/// w = cos(theta/2) >= 0 always, and the tie w = 0 (a half turn) follows log's rule: the vector
/// part's component of largest magnitude is positive
/// ([`canonical_half_turn_axis`]).
pub fn to_quaternion(r: &Rotation3<f64>) -> UnitQuaternion<f64> {
    quaternion_from_rotvec(&log(r))
}

/// The unit quaternion exp(w / 2) = (cos(|w|/2), sin(|w|/2) w / |w|) of an angle-axis vector `w`
/// (radians), accurate at w = 0. For |w| <= pi it has w >= 0 (canonical, as [`to_quaternion`]);
/// for larger angles it is returned as is, which may be in the other hemisphere.
pub fn quaternion_from_rotvec(w: &Vector3<f64>) -> UnitQuaternion<f64> {
    let half = 0.5 * w.norm();
    let v = w * (0.5 * sinc(half));
    UnitQuaternion::new_unchecked(Quaternion::new(half.cos(), v.x, v.y, v.z))
}

/// The rotation of a quaternion given as [w, x, y, z], normalised first (scaled, so any
/// non-zero finite size works: [`unit_quaternion_wxyz`]); q and -q give the same rotation.
/// Errors if a component is not finite or all are zero (no rotation).
pub fn from_quaternion_wxyz(q: [f64; 4]) -> Result<Rotation3<f64>> {
    Ok(unit_quaternion_wxyz(q)?.to_rotation_matrix())
}

/// The normalised unit quaternion of [w, x, y, z], keeping the sign as given. It is
/// normalised by [`direction`], which scales by the largest component first, so
/// `[1e300, 1e300, 0, 0]` and `[1e-300, 1e-300, 0, 0]` are the quarter turn about x that
/// `[1, 1, 0, 0]` is (the plain q / |q| overflows to zeros). Errors as [`from_quaternion_wxyz`].
pub fn unit_quaternion_wxyz(q: [f64; 4]) -> Result<UnitQuaternion<f64>> {
    if q.iter().any(|c| !c.is_finite()) {
        return Err(Error::input(format!(
            "quaternion {} has a component that is not a finite number; give four numbers w,x,y,z",
            quote_vector(&q)
        )));
    }
    let (unit, _) = direction(&Vector4::from(q)).ok_or_else(|| {
        Error::input(format!(
            "quaternion {} is zero, which is no rotation; give w,x,y,z with a non-zero \
             component (it is normalised), e.g. 1,0,0,0 for the identity",
            quote_vector(&q)
        ))
    })?;
    let [w, x, y, z] = [unit[0], unit[1], unit[2], unit[3]];
    Ok(UnitQuaternion::new_unchecked(Quaternion::new(w, x, y, z)))
}

/// The components [w, x, y, z] of `q` (nalgebra stores them as x, y, z, w).
pub fn wxyz(q: &UnitQuaternion<f64>) -> [f64; 4] {
    [q.w, q.i, q.j, q.k]
}

/// `q` or `-q`, whichever is in the canonical hemisphere of [`to_quaternion`]: w > 0, or for
/// w = 0 the vector part's component of largest magnitude positive (first one on ties).
pub fn canonical(q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    let v = q.vector().into_owned();
    let negate = if q.w != 0.0 {
        q.w < 0.0
    } else {
        canonical_half_turn_axis(&v) != v
    };
    if negate { negated(q) } else { *q }
}

/// -q: the other quaternion of the same rotation.
pub fn negated(q: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(-q.into_inner())
}

/// `q` or `-q`, whichever is closer to `reference` as a 4-vector (q . reference >= 0; q itself
/// on a tie). Used before blending quaternions so the blend takes the short way.
pub fn aligned_to(q: &UnitQuaternion<f64>, reference: &UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    if q.coords.dot(&reference.coords) < 0.0 {
        negated(q)
    } else {
        *q
    }
}

/// Whether `a` and `b` are the same rotation up to `tolerance` in the sign-invariant quaternion
/// distance min(|a - b|, |a + b|).
pub fn same_rotation(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>, tolerance: f64) -> bool {
    let minus = (a.coords - b.coords).norm();
    let plus = (a.coords + b.coords).norm();
    minus.min(plus) <= tolerance
}

/// Spherical linear interpolation of unit quaternions along the great arc from `q1` to the
/// representative of `q2` with q1 . q2 >= 0 (so the rotation takes the short way, angle <= pi):
///
/// ```text
/// slerp(l) = sin((1 - l) W) / sin W  q1  +  sin(l W) / sin W  q2,   W = angle between q1, q2
/// ```
///
/// W = 2 atan2(|q1 - q2|, |q1 + q2|) is accurate for all W, and below [`SMALL_ANGLE`] the
/// coefficients use sin(aW)/sin(W) = a (1 + (1 - a^2) W^2 / 6). l = 0 gives q1, l = 1 gives q2
/// (aligned). The rotation curve equals the geodesic R1 exp(l log(R1^T R2)).
pub fn quaternion_slerp(q1: &UnitQuaternion<f64>, q2: &UnitQuaternion<f64>, l: f64) -> UnitQuaternion<f64> {
    great_arc(q1, &aligned_to(q2, q1), l)
}

/// The slerp formula of [`quaternion_slerp`] on q1 and q2 exactly as given (no sign
/// alignment): for callers that have already chosen q2's sign, e.g. at a half turn, where
/// q1 . q2 = 0 up to rounding and re-aligning could flip the direction.
pub(crate) fn great_arc(q1: &UnitQuaternion<f64>, q2: &UnitQuaternion<f64>, l: f64) -> UnitQuaternion<f64> {
    let (a, b) = slerp_coefficients(&q1.coords, &q2.coords, l);
    // Renormalise: the coefficients are exact in theory, this removes the rounding.
    UnitQuaternion::new_normalize(Quaternion::from(q1.coords * a + q2.coords * b))
}

/// The two slerp weights (sin((1 - l) W) / sin W, sin(l W) / sin W) for unit 4-vectors p, q.
fn slerp_coefficients(p: &nalgebra::Vector4<f64>, q: &nalgebra::Vector4<f64>, l: f64) -> (f64, f64) {
    let big_w = 2.0 * (p - q).norm().atan2((p + q).norm());
    if big_w < SMALL_ANGLE {
        let w2 = big_w * big_w;
        let weight = |a: f64| a * (1.0 + (1.0 - a * a) * w2 / 6.0);
        (weight(1.0 - l), weight(l))
    } else {
        let s = big_w.sin();
        (((1.0 - l) * big_w).sin() / s, (l * big_w).sin() / s)
    }
}

/// Normalised linear interpolation: normalise((1 - l) q1 + l q2) with q2's sign chosen so that
/// q1 . q2 >= 0. The blend has norm >= 1/sqrt(2), so the normalisation is always defined. Same
/// path as [`quaternion_slerp`] but not at constant speed (faster in the middle).
pub fn quaternion_nlerp(q1: &UnitQuaternion<f64>, q2: &UnitQuaternion<f64>, l: f64) -> UnitQuaternion<f64> {
    normalised_blend(q1, &aligned_to(q2, q1), l)
}

/// normalise((1 - l) q1 + l q2) on q1 and q2 exactly as given (no sign alignment; see
/// [`great_arc`]). Callers must pass q1 . q2 >= 0 (up to rounding): then the blend has norm
/// >= 1/sqrt(2); for q2 = -q1 at l = 1/2 it would be 0, hence crate-private.
pub(crate) fn normalised_blend(
    q1: &UnitQuaternion<f64>,
    q2: &UnitQuaternion<f64>,
    l: f64,
) -> UnitQuaternion<f64> {
    UnitQuaternion::new_normalize(Quaternion::from(q1.coords * (1.0 - l) + q2.coords * l))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::so3::maps::exp;

    #[test]
    fn quaternion_rotation_round_trip_keeps_canonical_sign() {
        let w = Vector3::new(0.4, -2.0, 1.0);
        let q = to_quaternion(&exp(&w));
        assert!(q.w >= 0.0);
        let back = from_quaternion_wxyz(wxyz(&negated(&q))).unwrap();
        assert!((back.matrix() - exp(&w).matrix()).norm() < 1e-14);
    }

    #[test]
    fn rejects_zero_and_nan_quaternions() {
        assert!(from_quaternion_wxyz([0.0; 4]).is_err());
        assert!(from_quaternion_wxyz([f64::NAN, 0.0, 0.0, 1.0]).is_err());
        let r = from_quaternion_wxyz([2.0, 0.0, 0.0, 0.0]).unwrap();
        assert!((r.matrix() - nalgebra::Matrix3::identity()).norm() < 1e-15);
    }

    #[test]
    fn huge_and_tiny_quaternions_are_the_rotation_of_their_direction() {
        // The quarter turn about x: (1, 1, 0, 0) / sqrt(2). Unscaled, |q|^2 of the huge ones
        // overflows (q / |q| = 0) and of the tiny ones underflows (|q| = 0).
        let quarter_turn_x = exp(&Vector3::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0));
        for s in [1.0, 2e154, 1e300, f64::MAX, 1e-300, 5e-324] {
            let r = from_quaternion_wxyz([s, s, 0.0, 0.0]).unwrap();
            assert!((r.matrix() - quarter_turn_x.matrix()).norm() < 1e-15, "{s}: {r}");
        }
        // metrics --to quat:2e154,0,0,0 is the identity, not the zero matrix.
        let r = from_quaternion_wxyz([2e154, 0.0, 0.0, 0.0]).unwrap();
        assert_eq!(r.into_inner(), nalgebra::Matrix3::identity());
    }
}
