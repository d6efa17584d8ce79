//! Directions of vectors as users give them: a quaternion `quat:1e300,1e300,0,0`, an axis
//! `axis-angle:1e200,0,0,90` or a hinge axis `[1e-300, 0, 0]` names a direction as well as
//! `quat:1,1,0,0` does, but its squared norm overflows to infinity (or underflows to 0), so the
//! plain v / |v| gives zeros or NaN. Here v is scaled by its largest component first.

use nalgebra::{SVector, Unit};

/// The direction u = v / |v| and the length |v| of `v`, computed as
///
/// ```text
/// s = max_i |v_i|,   u = (v / s) / |v / s|,   |v| = s |v / s|
/// ```
///
/// where v / s has components in [-1, 1] and one of them +-1, so its squared norm lies in
/// [1, D] and neither overflows nor underflows. Every non-zero finite `v` has a direction; the
/// length is +inf when |v| exceeds `f64::MAX` (all components near it). `None` when `v` is zero
/// or has a NaN or infinite component.
pub fn direction<const D: usize>(v: &SVector<f64, D>) -> Option<(Unit<SVector<f64, D>>, f64)> {
    if v.iter().any(|c| !c.is_finite()) {
        return None;
    }
    let scale = v.amax();
    if scale == 0.0 {
        return None;
    }
    let scaled = v / scale;
    let scaled_norm = scaled.norm();
    Some((Unit::new_unchecked(scaled / scaled_norm), scale * scaled_norm))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector3, Vector4};

    #[test]
    fn huge_and_tiny_vectors_have_the_direction_of_their_ordinary_multiples() {
        let expected = Vector4::new(1.0, 1.0, 0.0, 0.0) / 2f64.sqrt();
        for scale in [1.0, 1e-300, 5e-324, 1e154, 1e300, f64::MAX / 2.0] {
            let (u, length) = direction(&(Vector4::new(1.0, 1.0, 0.0, 0.0) * scale)).unwrap();
            assert!((u.into_inner() - expected).norm() < 1e-15, "{scale}: {u:?}");
            let relative = (length / (scale * 2f64.sqrt()) - 1.0).abs();
            assert!(relative < 1e-15 || scale == 5e-324, "{scale}: length {length}");
        }
        // Beyond f64::MAX the length overflows, the direction does not.
        let (u, length) = direction(&Vector3::new(f64::MAX, f64::MAX, 0.0)).unwrap();
        assert!(length.is_infinite() && (u.x - u.y).abs() < 1e-16);
    }

    #[test]
    fn zero_and_non_finite_vectors_have_none() {
        assert!(direction(&Vector3::<f64>::zeros()).is_none());
        assert!(direction(&Vector3::new(f64::NAN, 1.0, 0.0)).is_none());
        assert!(direction(&Vector3::new(f64::INFINITY, 0.0, 0.0)).is_none());
    }
}
