//! Interpolation R(l), l in [0, 1], between two rotations by every method of the lecture and a
//! few more, with R(0) = R1 and R(1) = R2 (the lecture's slides swap the ends of the linear
//! blends; here linear interpolation is (1 - l) X1 + l X2).
//!
//! | [`Method`] | R(l) |
//! |---|---|
//! | `Slerp` | R1 exp(l log(R1^T R2)), the geodesic at constant speed |
//! | `QuatSlerp` | quaternion slerp of q1, q2 (q1 . q2 >= 0): the same curve as `Slerp` |
//! | `Euler` | from_euler((1 - l) e1 + l e2) with e_i the Euler angles of R_i |
//! | `AxisAngle` | exp((1 - l) log R1 + l log R2) (principal logs) |
//! | `Matrix` | pi_SO(3)((1 - l) R1 + l R2), projection of the linear matrix blend |
//! | `Nlerp` | normalise((1 - l) q1 + l q2), q1 . q2 >= 0 |
//! | `Winding { turns: n }` | R1 exp(l (theta + 2 pi n) u): the geodesic, n more full turns |
//! | `LongWay` | R1 exp(-l (2 pi - theta) u): the geodesic the other way round |
//!
//! where theta u = log(R1^T R2) (theta in [0, pi], u the unit axis in R1's frame).
//!
//! Axis choices (deterministic): at theta = pi, u is the axis that [`log`] picks (its
//! largest-magnitude component positive); at R1 = R2 (theta = 0) the winding and long-way axis
//! is R1's own z axis (u = e_z in R1's frame), unless [`Interpolation::winding_about`] gives one.

use std::f64::consts::{PI, TAU};
use std::fmt;
use std::str::FromStr;

use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};

use super::euler::{euler_xyz_angular_velocity, from_euler_xyz, to_euler_xyz};
use super::geodesic::{Geodesic, axis_and_angle};
use super::maps::{angle, exp, log, right_jacobian};
use super::project::{ProjectionChoice, project_to_so3};
use super::quat::{aligned_to, great_arc, negated, normalised_blend, quaternion_from_rotvec, to_quaternion};
use crate::{Error, Result};

/// The step h of [`Interpolation::angular_speed_finite_difference`], the cross-check of the
/// closed-form speeds. The central difference has truncation error O(h^2) and rounding error
/// ~1e-16 / h ~ 1e-12.
pub const ANGULAR_SPEED_STEP: f64 = 1e-4;

/// The half-width of the window across a jump over which [`Jump::angle`] is measured: the limits
/// R(l0 - d) and R(l0 + d) with d this.
pub const JUMP_WINDOW: f64 = 1e-6;

/// A way of interpolating between two rotations; see the module table for the formulas.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Geodesic SLERP, R1 exp(l log(R1^T R2)).
    Slerp,
    /// Quaternion slerp, the same curve as [`Method::Slerp`] computed on S^3.
    QuatSlerp,
    /// Linear interpolation of the Euler angles (Rx Ry Rz) of the two endpoints.
    Euler,
    /// Linear interpolation of the principal angle-axis vectors, then exp.
    AxisAngle,
    /// Linear interpolation of the matrices, then projection onto SO(3).
    Matrix,
    /// Normalised linear interpolation of the quaternions.
    Nlerp,
    /// Along the geodesic from R1, passing `turns` times through R2 and R1, ending in R2
    /// (total angle theta + 2 pi turns; 0 turns is SLERP).
    Winding {
        /// Number of extra full turns n.
        turns: u32,
    },
    /// Along the geodesic the other way round, total angle 2 pi - theta.
    LongWay,
}

impl Method {
    /// The six methods of the lecture's comparison, in the order the `interp` command draws them.
    pub const COMPARED: [Method; 6] = [
        Method::Slerp,
        Method::QuatSlerp,
        Method::Euler,
        Method::AxisAngle,
        Method::Matrix,
        Method::Nlerp,
    ];

    /// The machine name used on the command line and in manifests: "slerp", "quat-slerp",
    /// "euler", "axis-angle", "matrix", "nlerp", "winding", "long-way".
    pub fn name(&self) -> &'static str {
        match self {
            Method::Slerp => "slerp",
            Method::QuatSlerp => "quat-slerp",
            Method::Euler => "euler",
            Method::AxisAngle => "axis-angle",
            Method::Matrix => "matrix",
            Method::Nlerp => "nlerp",
            Method::Winding { .. } => "winding",
            Method::LongWay => "long-way",
        }
    }

    /// A human title for panels and plots, e.g. "Geodesic SLERP", "Linear Euler angles".
    pub fn label(&self) -> &'static str {
        match self {
            Method::Slerp => "Geodesic SLERP",
            Method::QuatSlerp => "Quaternion slerp",
            Method::Euler => "Linear Euler angles",
            Method::AxisAngle => "Linear angle-axis",
            Method::Matrix => "Linear matrix + projection",
            Method::Nlerp => "Quaternion nlerp",
            Method::Winding { .. } => "Winding geodesic",
            Method::LongWay => "Geodesic the long way",
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;

    /// Parses one of the names of [`Method::COMPARED`] ("slerp", "quat-slerp", "euler",
    /// "axis-angle", "matrix", "nlerp"). Winding has its own command (`so3anim winding`); the long
    /// way is drawn by no command and is built as `Method::LongWay`.
    fn from_str(s: &str) -> Result<Self> {
        Method::COMPARED
            .into_iter()
            .find(|m| m.name() == s.trim())
            .ok_or_else(|| {
                let names: Vec<_> = Method::COMPARED.iter().map(Method::name).collect();
                Error::input(format!(
                    "unknown interpolation method '{s}'; valid methods are {}",
                    names.join(", ")
                ))
            })
    }
}

/// The unprojected matrix of [`Method::Matrix`] at some l, with the numbers that show why it
/// needs the projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatrixBlend {
    /// M(l) = (1 - l) R1 + l R2, not a rotation in general.
    pub matrix: Matrix3<f64>,
    /// det M(l) (1 at the ends; 0 at l = 1/2 when theta = pi).
    pub determinant: f64,
    /// The singular values s1 >= s2 >= s3 of M(l).
    pub singular_values: Vector3<f64>,
    /// Whether M(l) has rank below 2 so the projection is a documented choice (theta = pi,
    /// l = 1/2: M = R1 u u^T, rank 1).
    pub degenerate: bool,
    /// Whether the nearest rotation is unique. At theta = pi, l = 1/2 every rotation R with
    /// R u = R1 u is nearest: the whole closed geodesic R1 exp(phi u), phi in [0, 2 pi).
    pub unique: bool,
    /// The projection pi_SO(3)(M(l)), which is R(l).
    pub rotation: Rotation3<f64>,
}

/// A discontinuity of a curve R(l): the matrix blend at a half turn (theta = pi) jumps from
/// R1 to R2 at l = 1/2, where its projection is not unique.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// Where the curve jumps.
    pub lambda: f64,
    /// d_R(R(l0 - d), R(l0 + d)), d = [`JUMP_WINDOW`]: the angle it jumps by, radians.
    pub angle: f64,
}

/// What a method precomputes from the endpoints.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Curve {
    /// R1 exp(l tangent): SLERP, winding, long way.
    Geodesic { tangent: Vector3<f64> },
    /// Quaternion slerp or nlerp between q1 and q2 (q1 . q2 >= 0).
    Quaternion {
        q1: UnitQuaternion<f64>,
        q2: UnitQuaternion<f64>,
    },
    /// Linear Euler angles from `start` to `end`.
    Euler { start: [f64; 3], end: [f64; 3] },
    /// Linear angle-axis from `start` to `end`.
    AxisAngle { start: Vector3<f64>, end: Vector3<f64> },
    /// Linear matrix blend then projection.
    Matrix,
}

/// An interpolation between two rotations by one [`Method`], with everything it needs
/// precomputed. R(0) = R1, R(1) = R2 (to rounding) for every method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interpolation {
    method: Method,
    r1: Rotation3<f64>,
    r2: Rotation3<f64>,
    /// log(R1^T R2) = theta u, the SLERP tangent.
    relative: Vector3<f64>,
    /// For the geodesic family: the unit axis in R1's frame and the angle along it at which R2
    /// is first reached (in [0, 2 pi)).
    axis: Vector3<f64>,
    first_arrival: f64,
    curve: Curve,
}

impl Interpolation {
    /// The interpolation from `r1` to `r2` by `method`. Euler interpolation uses the angles of
    /// [`to_euler_xyz`] (deterministic at gimbal lock); use [`Interpolation::euler_between`] to
    /// interpolate angles as given. Winding and long way use log(R1^T R2)'s axis, or R1's z
    /// axis when R1 = R2.
    pub fn new(method: Method, r1: Rotation3<f64>, r2: Rotation3<f64>) -> Self {
        let relative = log(&(r1.inverse() * r2));
        let (axis, theta) = axis_and_angle(&relative);
        let mut interpolation = Interpolation {
            method,
            r1,
            r2,
            relative,
            axis,
            first_arrival: theta,
            curve: Curve::Matrix,
        };
        interpolation.curve = match method {
            Method::Slerp => Curve::Geodesic { tangent: relative },
            Method::Winding { turns } => Curve::Geodesic {
                tangent: axis * (theta + TAU * f64::from(turns)),
            },
            Method::LongWay => {
                interpolation.axis = -axis;
                interpolation.first_arrival = TAU - theta;
                Curve::Geodesic {
                    tangent: -axis * (TAU - theta),
                }
            }
            Method::QuatSlerp | Method::Nlerp => {
                let q1 = to_quaternion(&r1);
                // q2 = q1 exp(theta u / 2) represents R2 with q1 . q2 = cos(theta / 2) >= 0, and
                // at theta = pi it follows log's axis choice, so slerp and SLERP agree there too.
                let q2 = q1 * quaternion_from_rotvec(&relative);
                Curve::Quaternion { q1, q2 }
            }
            Method::Euler => Curve::Euler {
                start: to_euler_xyz(&r1),
                end: to_euler_xyz(&r2),
            },
            Method::AxisAngle => Curve::AxisAngle {
                start: log(&r1),
                end: log(&r2),
            },
            Method::Matrix => Curve::Matrix,
        };
        interpolation
    }

    /// Linear interpolation of the Euler angles exactly as given (radians), R1 = from_euler(e1),
    /// R2 = from_euler(e2): the lecture's "Approach 1" with the user's angles, which may differ
    /// from those of [`to_euler_xyz`] (e.g. gamma = 270 deg) and so take another path.
    pub fn euler_between(start: [f64; 3], end: [f64; 3]) -> Self {
        let r1 = from_euler_xyz(start[0], start[1], start[2]);
        let r2 = from_euler_xyz(end[0], end[1], end[2]);
        let mut interpolation = Interpolation::new(Method::Euler, r1, r2);
        interpolation.curve = Curve::Euler { start, end };
        interpolation
    }

    /// Winding about a given world-frame `axis`: R(l) = R1 exp(l (phi + 2 pi turns) u) with
    /// u = R1^T axis / |axis| and phi in [0, 2 pi) the angle with R1 exp(phi u) = R2. Errors if
    /// the axis is zero or not finite (any other size is fine: it is scaled before normalising), or if R2 cannot be reached from R1 by turning about it
    /// (log(R1^T R2) not parallel to u within 1e-9 rad).
    pub fn winding_about(
        r1: Rotation3<f64>,
        r2: Rotation3<f64>,
        turns: u32,
        axis: &Vector3<f64>,
    ) -> Result<Self> {
        // Scaled before normalising (super::direction), so any finite non-zero size works.
        let (unit_axis, _) = super::direction::direction(axis).ok_or_else(|| {
            Error::input(format!(
                "winding axis {} must be a finite non-zero vector",
                crate::error::quote_vector(axis.iter())
            ))
        })?;
        let u = r1.inverse() * unit_axis.into_inner();
        let relative = log(&(r1.inverse() * r2));
        let theta = relative.norm();
        let phi = if theta < 1e-12 {
            0.0
        } else if relative.cross(&u).norm() > 1e-9 {
            return Err(Error::input(format!(
                "the rotation from R1 to R2 (angle {:.6} deg about {:?} in R1's frame) is not a \
                 rotation about the winding axis {}; choose the axis of R1^T R2 or omit it",
                theta.to_degrees(),
                crate::error::quote_vector((relative / theta).iter()),
                crate::error::quote_vector(axis.iter())
            )));
        } else if relative.dot(&u) > 0.0 || theta >= PI {
            theta
        } else {
            TAU - theta
        };
        let mut interpolation = Interpolation::new(Method::Winding { turns }, r1, r2);
        interpolation.axis = u;
        interpolation.first_arrival = phi;
        interpolation.curve = Curve::Geodesic {
            tangent: u * (phi + TAU * f64::from(turns)),
        };
        Ok(interpolation)
    }

    /// The method.
    pub fn method(&self) -> Method {
        self.method
    }

    /// The start rotation R1 = R(0).
    pub fn start(&self) -> &Rotation3<f64> {
        &self.r1
    }

    /// The end rotation R2 = R(1).
    pub fn end(&self) -> &Rotation3<f64> {
        &self.r2
    }

    /// The geodesic angle theta = d_R(R1, R2) in [0, pi].
    pub fn geodesic_angle(&self) -> f64 {
        self.relative.norm()
    }

    /// For SLERP, winding and long way: the world-frame axis R1 u the curve turns about (for
    /// SLERP at R1 = R2 the default z axis of R1). None for the other methods.
    pub fn rotation_axis(&self) -> Option<Vector3<f64>> {
        matches!(self.curve, Curve::Geodesic { .. }).then(|| self.r1 * self.axis)
    }

    /// R(l). Values of l outside [0, 1] extrapolate the same formula.
    pub fn at(&self, l: f64) -> Rotation3<f64> {
        match &self.curve {
            Curve::Geodesic { tangent } => self.r1 * exp(&(tangent * l)),
            Curve::Quaternion { q1, q2 } => {
                // q2 is already the representative with q1 . q2 = cos(theta / 2) >= 0.
                let q = if self.method == Method::Nlerp {
                    normalised_blend(q1, q2, l)
                } else {
                    great_arc(q1, q2, l)
                };
                q.to_rotation_matrix()
            }
            Curve::Euler { start, end } => {
                let e = [0, 1, 2].map(|i| (1.0 - l) * start[i] + l * end[i]);
                from_euler_xyz(e[0], e[1], e[2])
            }
            Curve::AxisAngle { start, end } => exp(&(start * (1.0 - l) + end * l)),
            Curve::Matrix => self.blend(l).rotation,
        }
    }

    /// The geodesic SLERP R1 exp(l log(R1^T R2)) at l, the reference every method is compared to.
    pub fn slerp_at(&self, l: f64) -> Rotation3<f64> {
        self.r1 * exp(&(self.relative * l))
    }

    /// The angular speed |omega(l)| at l, the rotation angle per unit l (R' = hat(omega) R), in
    /// closed form per method, with theta the geodesic angle:
    ///
    /// | method | speed |
    /// |---|---|
    /// | SLERP, quaternion slerp, winding, long way | the constant total angle (theta, theta + 2 pi n, 2 pi - theta) |
    /// | Euler | \|alpha' e_x + Rx(alpha) beta' e_y + Rx(alpha) Ry(beta) gamma' e_z\| ([`euler_xyz_angular_velocity`]) |
    /// | angle-axis | \|J_r(w(l)) (w2 - w1)\| (right Jacobian of exp) |
    /// | matrix | sin(theta) / (x^2 + y^2), x = 1 - l (1 - cos theta), y = l sin theta |
    /// | nlerp | 2 sin(W) / ((1 - l + l cos W)^2 + (l sin W)^2), W = theta / 2 |
    ///
    /// The matrix row: in the frame of u the blend (1 - l) I + l exp(theta u) is 1 along u and
    /// the scaled rotation (x, -y; y, x) across it, so its projection is R1 exp(phi u) with
    /// phi = atan2(y, x), on the geodesic, and phi' = sin(theta) / (x^2 + y^2). The nlerp row is
    /// the same computation on S^3 (half angles). None where R(l) is not differentiable: the
    /// matrix blend's non-unique projection at a half turn, l = 1/2 (see [`Interpolation::jumps`]).
    pub fn angular_speed(&self, l: f64) -> Option<f64> {
        let theta = self.geodesic_angle();
        match &self.curve {
            Curve::Geodesic { tangent } => Some(tangent.norm()),
            Curve::Quaternion { .. } if self.method == Method::Nlerp => {
                let (s, c) = (0.5 * theta).sin_cos();
                let (x, y) = (1.0 - l + l * c, l * s);
                Some(2.0 * s / (x * x + y * y))
            }
            Curve::Quaternion { .. } => Some(theta),
            Curve::Euler { start, end } => {
                let angles = [0, 1, 2].map(|i| (1.0 - l) * start[i] + l * end[i]);
                let rates = [0, 1, 2].map(|i| end[i] - start[i]);
                Some(euler_xyz_angular_velocity(angles, rates).norm())
            }
            Curve::AxisAngle { start, end } => {
                let w = start * (1.0 - l) + end * l;
                Some((right_jacobian(&w) * (end - start)).norm())
            }
            Curve::Matrix => {
                if !self.blend(l).unique {
                    return None;
                }
                let (s, c) = theta.sin_cos();
                let (x, y) = (1.0 - l * (1.0 - c), l * s);
                Some(s / (x * x + y * y))
            }
        }
    }

    /// The angular speed by the finite difference
    ///
    /// ```text
    /// ||log(R(a)^T R(b))|| / (b - a),   b - a = h = ANGULAR_SPEED_STEP
    /// ```
    ///
    /// centred, [a, b] = [l - h/2, l + h/2], where that lies in [0, 1]; forward [0, h] near
    /// l = 0 and backward [1 - h, 1] near l = 1. An independent check of
    /// [`Interpolation::angular_speed`] where the curve is smooth on the scale h; across a jump
    /// it reports the jump angle / h, which is no speed.
    pub fn angular_speed_finite_difference(&self, l: f64) -> f64 {
        let h = ANGULAR_SPEED_STEP;
        let a = (l - 0.5 * h).clamp(0.0, 1.0 - h);
        let b = a + h;
        angle(&(self.at(a).inverse() * self.at(b))) / h
    }

    /// Where the curve jumps in l in [0, 1], with the angle of each jump. Every method is
    /// continuous except the matrix blend, whose projection R1 exp(atan2(y, x) u) (see
    /// [`Interpolation::angular_speed`]) is discontinuous only where x = y = 0: at a half turn
    /// (sin theta = 0, cos theta = -1) and l = 1/2, where it jumps from R1 to R2. It is detected
    /// by the projection itself (rank below 2 to [`crate::so3::project::RANK_TOLERANCE`]), so
    /// the jumps are where [`MatrixBlend::unique`] is false.
    pub fn jumps(&self) -> Vec<Jump> {
        let l0 = 0.5;
        if self.method != Method::Matrix || self.blend(l0).unique {
            return Vec::new();
        }
        let before = self.at(l0 - JUMP_WINDOW);
        let after = self.at(l0 + JUMP_WINDOW);
        vec![Jump {
            lambda: l0,
            angle: angle(&(before.inverse() * after)),
        }]
    }

    /// The geodesic segment from R1 to R2 that SLERP traverses, as a set of rotations
    /// (SLERP(mu) = its point at mu).
    pub fn slerp_geodesic(&self) -> Geodesic {
        Geodesic::segment(&self.r1, &self.r2)
    }

    /// For the geodesic family (SLERP, winding, long way): the whole closed geodesic the curve
    /// runs along, with mu = 1 where it first reaches R2. None for the other methods.
    pub fn closed_geodesic(&self) -> Option<Geodesic> {
        matches!(self.curve, Curve::Geodesic { .. })
            .then(|| Geodesic::closed(&self.r1, &self.axis, self.first_arrival))
    }

    /// min over mu in [0, 1] of d_R(R(l), SLERP(mu)): the distance of R(l) from the geodesic
    /// segment between R1 and R2 as a set, whatever the timing (0 for every method that stays on
    /// SLERP's path: SLERP, quaternion slerp, nlerp, the matrix blend).
    pub fn distance_to_geodesic(&self, l: f64) -> f64 {
        self.slerp_geodesic().closest(&self.at(l)).distance
    }

    /// mu*(l) - l, with mu* the parameter of SLERP's point nearest to R(l): the signed lag of
    /// this method behind SLERP along the path (ahead > 0). None at R1 = R2, where every mu is
    /// the same rotation.
    pub fn slerp_lag(&self, l: f64) -> Option<f64> {
        let closest = self.slerp_geodesic().closest(&self.at(l));
        closest.parameter.map(|mu| mu - l)
    }

    /// d_R(R(l), SLERP(l)) = angle(R(l)^T SLERP(l)) in [0, pi]: how far this method is from
    /// SLERP at the same l. Large both for a detour off the path and for a different timing on
    /// it; [`Interpolation::distance_to_geodesic`] and [`Interpolation::slerp_lag`] tell the
    /// two apart.
    pub fn distance_to_slerp_at_same_lambda(&self, l: f64) -> f64 {
        angle(&(self.at(l).inverse() * self.slerp_at(l)))
    }

    /// For [`Method::Euler`]: the Euler angles (alpha, beta, gamma) at l, radians, the linear
    /// blend of the end triples. None for the other methods.
    pub fn euler_angles_at(&self, l: f64) -> Option<[f64; 3]> {
        match &self.curve {
            Curve::Euler { start, end } => Some([0, 1, 2].map(|i| (1.0 - l) * start[i] + l * end[i])),
            _ => None,
        }
    }

    /// The Euler triples (radians) the Euler method blends between; None for the other methods.
    pub fn euler_ends(&self) -> Option<([f64; 3], [f64; 3])> {
        match self.curve {
            Curve::Euler { start, end } => Some((start, end)),
            _ => None,
        }
    }

    /// A unit quaternion of R(l), with the sign chosen continuous in l and q(0) the canonical
    /// quaternion of R1 (w >= 0): the quaternion of R(l) ([`to_quaternion`]), negated if needed
    /// to agree with a continuous lift of the curve to S^3 (SLERP and winding
    /// q1 exp(l tangent / 2), which passes -q1 after a full turn; slerp and nlerp their own arcs;
    /// Euler qx(alpha) qy(beta) qz(gamma); angle-axis exp(w(l) / 2); the matrix blend
    /// q1 exp(phi(l) u / 2)). Across the matrix blend's jump the lift jumps too.
    pub fn quaternion_at(&self, l: f64) -> UnitQuaternion<f64> {
        let q1 = to_quaternion(&self.r1);
        let lift = match &self.curve {
            Curve::Geodesic { tangent } => q1 * quaternion_from_rotvec(&(tangent * l)),
            Curve::Quaternion { q1, q2 } if self.method == Method::Nlerp => normalised_blend(q1, q2, l),
            Curve::Quaternion { q1, q2 } => great_arc(q1, q2, l),
            Curve::Euler { start, end } => {
                // exp(a e / 2) with the angles as blended, so the start may be -q1: flip it all.
                let lift_of = |e: [f64; 3]| {
                    let factor = |axis: Vector3<f64>, a: f64| quaternion_from_rotvec(&(axis * a));
                    factor(Vector3::x(), e[0]) * factor(Vector3::y(), e[1]) * factor(Vector3::z(), e[2])
                };
                let lift = lift_of([0, 1, 2].map(|i| (1.0 - l) * start[i] + l * end[i]));
                if lift_of(*start).coords.dot(&q1.coords) < 0.0 {
                    negated(&lift)
                } else {
                    lift
                }
            }
            Curve::AxisAngle { start, end } => quaternion_from_rotvec(&(start * (1.0 - l) + end * l)),
            Curve::Matrix => {
                let theta = self.geodesic_angle();
                let (s, c) = theta.sin_cos();
                let phi = (l * s).atan2(1.0 - l * (1.0 - c));
                q1 * quaternion_from_rotvec(&(self.axis * phi))
            }
        };
        aligned_to(&to_quaternion(&self.at(l)), &lift)
    }

    /// For [`Method::Matrix`]: the unprojected blend (1 - l) R1 + l R2 with its determinant and
    /// singular values. None for the other methods.
    pub fn matrix_blend(&self, l: f64) -> Option<MatrixBlend> {
        (self.method == Method::Matrix).then(|| self.blend(l))
    }

    fn blend(&self, l: f64) -> MatrixBlend {
        let matrix = self.r1.matrix() * (1.0 - l) + self.r2.matrix() * l;
        let projection = project_to_so3(&matrix);
        MatrixBlend {
            matrix,
            determinant: projection.determinant,
            singular_values: projection.singular_values,
            degenerate: projection.degenerate,
            unique: matches!(
                projection.choice,
                ProjectionChoice::Unique | ProjectionChoice::ReflectionFixed
            ),
            rotation: projection.rotation,
        }
    }

    /// For the geodesic family (SLERP, winding, long way): how many times the curve has passed
    /// through (R1, R2) by l. A pass is an interior time l' in (0, 1), l' <= l, with
    /// R(l') = R1 (resp. R2); the start and the final arrival are not passes. With n turns and
    /// R1 != R2 both counts reach n at l = 1 (R2 is reached at angles phi + 2 pi k, k = 0..n-1,
    /// and R1 at 2 pi k, k = 1..n, along a total of phi + 2 pi n); with R1 = R2 both reach n - 1.
    /// (0, 0) for the other methods.
    pub fn winding_passes(&self, l: f64) -> (u32, u32) {
        let Curve::Geodesic { tangent } = self.curve else {
            return (0, 0);
        };
        let total = tangent.norm();
        let travelled = l.clamp(0.0, 1.0) * total;
        let tolerance = 1e-12 * total.max(1.0);
        // Number of k >= 0 with offset + 2 pi k in (0, total) and <= travelled (both with a
        // rounding tolerance, so that a pass exactly at l counts and the final arrival does not).
        let upper = (travelled + tolerance).min(total - 2.0 * tolerance);
        let count = |offset: f64| -> u32 {
            let lowest = if offset > tolerance { 0.0 } else { 1.0 };
            let highest = ((upper - offset) / TAU).floor();
            if highest < lowest {
                0
            } else {
                // Counts of at most `turns + 1`, which is a u32.
                (highest - lowest + 1.0) as u32
            }
        };
        (count(0.0), count(self.first_arrival))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_names_parse_back_and_unknown_lists_the_valid_ones() {
        for m in Method::COMPARED {
            assert_eq!(m.name().parse::<Method>().unwrap(), m);
        }
        let err = "lerp".parse::<Method>().unwrap_err().to_string();
        assert!(
            err.contains("slerp, quat-slerp, euler, axis-angle, matrix, nlerp"),
            "{err}"
        );
    }
}
