//! Twists and rigid transforms (SE(3)).
//!
//! Two different maps from six numbers to a rigid motion live here, on purpose:
//!
//! - the lecture's twist xi = (omega, t) -> [e^omega^ t; 0 1] ([`Twist::lecture_transform`]):
//!   rotation and translation are independent, which the lecture's kinematic chains use
//!   (xi_i = (omega_i, (l_i, 0, 0))). The lecture says it plainly: "this is not the real
//!   exponential map in SE(3)";
//! - the true exponential map of SE(3), [`exp`] and [`log`] on [`Se3Tangent`] (rho, omega):
//!   exp = [e^omega^ V rho; 0 1] with V = J_l(omega), the left Jacobian of SO(3). It equals
//!   the matrix exponential of [omega^ rho; 0 0].
//!
//! Rigid transforms are nalgebra's [`Isometry3`].

use nalgebra::{Isometry3, Matrix4, Point3, Translation3, UnitQuaternion, Vector3};

use crate::so3::maps::{exp as so3_exp, hat, left_jacobian, left_jacobian_inverse, log as so3_log};

/// The lecture's twist xi = (omega, t): an angle-axis rotation omega (radians) and a translation
/// t, meaning the rigid motion p -> e^omega^ p + t (rotate, then translate).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Twist {
    /// Angle-axis vector of the rotation, |omega| = angle in radians.
    pub omega: Vector3<f64>,
    /// Translation, applied after the rotation.
    pub t: Vector3<f64>,
}

impl Twist {
    /// The twist (omega, t).
    pub fn new(omega: Vector3<f64>, t: Vector3<f64>) -> Self {
        Twist { omega, t }
    }

    /// The zero twist (no rotation, no translation).
    pub fn identity() -> Self {
        Twist::new(Vector3::zeros(), Vector3::zeros())
    }

    /// The lecture's parametrisation of SE(3), which it writes e^xi^ although it is **not the
    /// real exponential map** (see [`exp`] for that):
    ///
    /// ```text
    /// xi = (omega, t)  ->  [ e^omega^  t ]
    ///                      [    0      1 ]
    /// ```
    pub fn lecture_transform(&self) -> Isometry3<f64> {
        let rotation = UnitQuaternion::from_rotation_matrix(&so3_exp(&self.omega));
        Isometry3::from_parts(Translation3::from(self.t), rotation)
    }

    /// The same as [`Twist::lecture_transform`] (the lecture's [e^omega^ t; 0 1], not the real
    /// exponential map), under the name other code expects of a conversion.
    pub fn to_transform(&self) -> Isometry3<f64> {
        self.lecture_transform()
    }

    /// The 4x4 homogeneous matrix [e^omega^ t; 0 1] of [`Twist::lecture_transform`].
    pub fn to_matrix(&self) -> Matrix4<f64> {
        let mut m = Matrix4::identity();
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(so3_exp(&self.omega).matrix());
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.t);
        m
    }

    /// The twist of a rigid transform: omega = log(R) (principal, |omega| <= pi), t unchanged.
    /// Inverse of [`Twist::lecture_transform`] for |omega| < pi.
    pub fn from_transform(transform: &Isometry3<f64>) -> Self {
        let rotation = transform.rotation.to_rotation_matrix();
        Twist::new(so3_log(&rotation), transform.translation.vector)
    }

    /// The action on a point, e^xi^ p = e^omega^ p + t.
    pub fn transform_point(&self, p: &Point3<f64>) -> Point3<f64> {
        so3_exp(&self.omega) * p + self.t
    }

    /// The composition e^xi1^ e^xi2^ (first `other` in the local frame of `self`, as in the
    /// lecture's chains, where xi2 is expressed in the frame induced by xi1), as a twist:
    ///
    /// ```text
    /// omega = log(e^omega1^ e^omega2^),   t = e^omega1^ t2 + t1
    /// ```
    ///
    /// (the rotation part as a principal log, so composed angles beyond pi wrap).
    pub fn compose(&self, other: &Twist) -> Twist {
        let r1 = so3_exp(&self.omega);
        Twist::new(so3_log(&(r1 * so3_exp(&other.omega))), r1 * other.t + self.t)
    }

    /// The inverse motion, (e^xi^)^-1 = [e^-omega^  -e^-omega^ t; 0 1], as a twist.
    pub fn inverse(&self) -> Twist {
        let r_inv = so3_exp(&-self.omega);
        Twist::new(-self.omega, -(r_inv * self.t))
    }
}

/// A tangent vector of SE(3) in exponential coordinates (rho, omega) for the **true**
/// exponential map [`exp`]: omega the rotation (angle-axis, radians), rho the translational
/// part before it is bent by V (not the translation of the result unless omega = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3Tangent {
    /// Translational part of the tangent (the "linear velocity" of the screw motion).
    pub rho: Vector3<f64>,
    /// Rotational part (angle-axis vector).
    pub omega: Vector3<f64>,
}

impl Se3Tangent {
    /// The tangent (rho, omega).
    pub fn new(rho: Vector3<f64>, omega: Vector3<f64>) -> Self {
        Se3Tangent { rho, omega }
    }

    /// The 4x4 matrix of the Lie algebra se(3), [omega^ rho; 0 0]; [`exp`] is its matrix
    /// exponential.
    pub fn hat(&self) -> Matrix4<f64> {
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&hat(&self.omega));
        m.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.rho);
        m
    }
}

/// The true exponential map of SE(3), the matrix exponential of [omega^ rho; 0 0]:
///
/// ```text
/// exp(rho, omega) = [ e^omega^  V rho ]     V = J_l(omega) = I + (1 - cos t)/t^2 omega^
///                   [    0        1   ]                      + (t - sin t)/t^3 omega^2
/// ```
///
/// a screw motion: rotation about an axis combined with translation along it. Accurate at
/// omega = 0 (V = I). Compare the lecture's [`Twist::lecture_transform`], where V = I always.
pub fn exp(xi: &Se3Tangent) -> Isometry3<f64> {
    let rotation = UnitQuaternion::from_rotation_matrix(&so3_exp(&xi.omega));
    Isometry3::from_parts(Translation3::from(left_jacobian(&xi.omega) * xi.rho), rotation)
}

/// The true logarithm of SE(3), the inverse of [`exp`] with the principal rotation log
/// (|omega| <= pi): omega = log(R), rho = V^-1 t with V^-1 = [`left_jacobian_inverse`].
pub fn log(transform: &Isometry3<f64>) -> Se3Tangent {
    let omega = so3_log(&transform.rotation.to_rotation_matrix());
    Se3Tangent::new(
        left_jacobian_inverse(&omega) * transform.translation.vector,
        omega,
    )
}

/// Below this rotation angle (radians) a motion counts as a pure translation for its screw: the
/// axis point q = omega x rho / theta^2 runs off to infinity as theta -> 0.
pub const SCREW_MIN_ANGLE: f64 = 1e-9;

/// The screw of a rigid motion exp(rho, omega) (Chasles' theorem): a rotation by theta about an
/// axis combined with a translation d along it. With theta = |omega| and w = omega / theta,
///
/// ```text
/// axis direction  w,            a point of the axis  q = omega x rho / theta^2 (the closest to 0),
/// pitch           h = (omega . rho) / theta^2   (translation along the axis per radian),
/// along the axis  d = h theta = w . rho
/// ```
///
/// so that exp(rho, omega) q = q + d w: points of the axis slide along it, every other point turns
/// about it on a helix. A pure translation (theta below [`SCREW_MIN_ANGLE`]) has the direction
/// of rho, the point 0 and no finite pitch; the identity has no direction either.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Screw {
    /// The rotation angle theta = |omega|, radians (in [0, pi] for a principal log).
    pub angle: f64,
    /// The axis direction: omega / theta, or for a pure translation rho / |rho|; `None` for the
    /// identity.
    pub direction: Option<Vector3<f64>>,
    /// The point of the axis closest to the origin of the frame the tangent is expressed in.
    pub point: Point3<f64>,
    /// h = (omega . rho) / theta^2 (length per radian); `None` (infinite) for a pure translation.
    pub pitch: Option<f64>,
    /// The translation along the axis, d = w . rho (|rho| for a pure translation).
    pub translation_along_axis: f64,
}

impl Screw {
    /// The screw of exp(`xi`).
    pub fn of(xi: &Se3Tangent) -> Screw {
        let theta = xi.omega.norm();
        if theta < SCREW_MIN_ANGLE {
            let length = xi.rho.norm();
            return Screw {
                angle: theta,
                direction: (length > 0.0).then(|| xi.rho / length),
                point: Point3::origin(),
                pitch: None,
                translation_along_axis: length,
            };
        }
        let w = xi.omega / theta;
        Screw {
            angle: theta,
            direction: Some(w),
            point: Point3::from(xi.omega.cross(&xi.rho) / (theta * theta)),
            pitch: Some(xi.omega.dot(&xi.rho) / (theta * theta)),
            translation_along_axis: w.dot(&xi.rho),
        }
    }

    /// The same screw seen from another frame: `frame` maps the tangent's frame into it (for
    /// the screw of xi, the axis of the world motion T1 exp(xi) T1^-1); the point is again the
    /// axis' closest to the origin.
    pub fn transformed(&self, frame: &Isometry3<f64>) -> Screw {
        let direction = self.direction.map(|d| frame.rotation * d);
        let moved = frame * self.point;
        let point = match (direction, self.pitch) {
            (Some(d), Some(_)) => moved - d * d.dot(&moved.coords),
            _ => moved,
        };
        Screw {
            direction,
            point,
            ..*self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lecture_transform_rotates_then_translates() {
        let xi = Twist::new(
            Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
            Vector3::new(1.0, 0.0, 0.0),
        );
        let p = xi.transform_point(&Point3::new(1.0, 0.0, 0.0));
        assert!((p - Point3::new(1.0, 1.0, 0.0)).norm() < 1e-15);
        let q = xi.lecture_transform() * Point3::new(1.0, 0.0, 0.0);
        assert!((q - p).norm() < 1e-15);
    }

    #[test]
    fn true_exp_is_the_matrix_exponential_and_differs_from_the_lecture_map() {
        let xi = Se3Tangent::new(Vector3::new(0.5, -1.0, 2.0), Vector3::new(0.3, 0.9, -0.4));
        let reference = xi.hat().exp();
        let ours = exp(&xi).to_homogeneous();
        assert!((ours - reference).norm() < 1e-12, "{ours} vs {reference}");
        let lecture = Twist::new(xi.omega, xi.rho).to_matrix();
        assert!((lecture - reference).norm() > 0.1);
        let back = log(&exp(&xi));
        assert!((back.rho - xi.rho).norm() < 1e-12 && (back.omega - xi.omega).norm() < 1e-12);
    }
}
