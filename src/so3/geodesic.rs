//! A geodesic of SO(3) as a set of rotations, and the point of it closest to a given rotation.
//!
//! Every geodesic through R1 is R1 exp(phi u) for a unit axis u (in R1's frame), phi in R. It
//! closes after phi = 2 pi; SLERP from R1 to R2 traverses the segment phi in [0, theta] of the
//! geodesic with theta u = log(R1^T R2). The closest point to a rotation R has a closed form on
//! the unit quaternions: with q = (w, v) the quaternion of Q = R1^T R and p(phi) =
//! (cos(phi/2), sin(phi/2) u) that of exp(phi u), the rotation angle between them is
//!
//! ```text
//! d(phi) = 2 arccos |p(phi) . q|,   p(phi) . q = w cos(phi/2) + s sin(phi/2) = A cos(phi/2 - psi)
//! s = v . u,   A = hypot(w, s),   psi = atan2(s, w)
//! ```
//!
//! so on the closed geodesic the distance is smallest at phi* = 2 psi (mod 2 pi), where it is
//! d* = 2 atan2(|v - s u|, A) (no arccos: accurate for tiny distances). On the segment
//! phi in [0, theta] (theta <= pi, so phi / 2 spans at most a quarter turn, less than the period
//! pi of |cos|) the smallest distance is at phi* if phi* lies in it, else at the nearer end.

use std::f64::consts::{PI, TAU};

use nalgebra::{Rotation3, UnitQuaternion, Vector3};

use super::maps::{exp, log};
use super::quat::to_quaternion;

/// Two candidate points whose distances differ by at most this (radians) count as equally close:
/// the closest point is then not unique (see [`ClosestPoint::unique`]).
pub const CLOSEST_TIE: f64 = 1e-12;

/// Below this length (radians) a segment is a single rotation: its parameter mu is undefined.
pub const DEGENERATE_LENGTH: f64 = 1e-12;

/// A geodesic of SO(3) through `start` with unit axis `axis` (in the start's frame), as a set:
/// the segment {start exp(phi axis) : phi in [0, length]} or, when closed, the whole great
/// circle phi in [0, 2 pi). Its parameter mu = phi / length is SLERP's lambda for a segment from
/// R1 to R2 (mu = 0 at R1, mu = 1 at R2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodesic {
    start: Rotation3<f64>,
    axis: Vector3<f64>,
    length: f64,
    closed: bool,
}

/// The point of a [`Geodesic`] nearest to a rotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoint {
    /// d_R(R, nearest point), radians in [0, pi].
    pub distance: f64,
    /// The angle phi* of the nearest point along the axis from the start: in [0, length] on a
    /// segment, in [0, 2 pi) on a closed geodesic.
    pub angle: f64,
    /// mu* = phi* / length; None when the length is below [`DEGENERATE_LENGTH`] (then every
    /// mu names the same rotation).
    pub parameter: Option<f64>,
    /// False when another point of the geodesic is as close (to [`CLOSEST_TIE`]); `angle` is then
    /// the smallest such phi among the candidates.
    pub unique: bool,
}

impl Geodesic {
    /// The segment SLERP traverses from `r1` to `r2`: axis and length from theta u =
    /// log(R1^T R2) (log's axis choice at theta = pi; at R1 = R2 the axis is R1's z and the
    /// length 0).
    pub fn segment(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> Self {
        let (axis, theta) = axis_and_angle(&log(&(r1.inverse() * r2)));
        Geodesic {
            start: *r1,
            axis,
            length: theta,
            closed: false,
        }
    }

    /// The whole closed geodesic through `start` about the unit `axis` (start's frame), with
    /// mu = phi / `first_arrival` (the angle at which it first reaches the end rotation; with 0
    /// mu is undefined). The axis is normalised; a zero axis becomes z.
    pub fn closed(start: &Rotation3<f64>, axis: &Vector3<f64>, first_arrival: f64) -> Self {
        let norm = axis.norm();
        Geodesic {
            start: *start,
            axis: if norm > 0.0 { axis / norm } else { Vector3::z() },
            length: first_arrival,
            closed: true,
        }
    }

    /// Whether this is the whole closed geodesic (else the segment phi in [0, length]).
    pub fn is_closed(&self) -> bool {
        self.closed
    }

    /// The start rotation (mu = 0).
    pub fn start(&self) -> &Rotation3<f64> {
        &self.start
    }

    /// The unit axis u in the start's frame.
    pub fn axis(&self) -> Vector3<f64> {
        self.axis
    }

    /// The segment's length in radians (for a closed geodesic, the angle mu = 1 stands for).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The rotation start exp(phi u) at angle `phi` along the axis.
    pub fn at_angle(&self, phi: f64) -> Rotation3<f64> {
        self.start * exp(&(self.axis * phi))
    }

    /// The rotation at parameter `mu`, start exp(mu length u).
    pub fn at(&self, mu: f64) -> Rotation3<f64> {
        self.at_angle(mu * self.length)
    }

    /// The point of the geodesic nearest to `r` in d_R (module docs for the formula).
    pub fn closest(&self, r: &Rotation3<f64>) -> ClosestPoint {
        let q = to_quaternion(&(self.start.inverse() * r));
        let v = q.vector().into_owned();
        let s = v.dot(&self.axis);
        let perpendicular = (v - self.axis * s).norm();
        let amplitude = q.w.hypot(s);
        // phi* / 2 = psi mod pi, in [0, pi).
        let half = s.atan2(q.w).rem_euclid(PI);
        let interior_distance = 2.0 * perpendicular.atan2(amplitude);
        let (angle, distance, unique) = if self.closed {
            // A = 0: q is perpendicular to the whole circle, every point is at distance pi.
            (
                (2.0 * half).rem_euclid(TAU),
                interior_distance,
                amplitude > CLOSEST_TIE,
            )
        } else if 2.0 * half <= self.length {
            // |cos| has one maximum per period pi, so the interior one is the only candidate,
            // unless the segment is a point (then both ends are the same rotation).
            (2.0 * half, interior_distance, true)
        } else {
            let at_start = angle_between(&q, &UnitQuaternion::identity());
            let at_end = angle_between(&q, &axis_angle_quaternion(&self.axis, self.length));
            if at_end < at_start - CLOSEST_TIE {
                (self.length, at_end, true)
            } else {
                (0.0, at_start.min(at_end), at_start < at_end - CLOSEST_TIE)
            }
        };
        let degenerate = self.length < DEGENERATE_LENGTH;
        ClosestPoint {
            distance,
            angle,
            parameter: (!degenerate).then(|| angle / self.length),
            unique: unique && !degenerate,
        }
    }
}

/// The unit axis and the angle of an angle-axis vector `w`: (w / |w|, |w|), and (z, 0) for
/// w = 0 (the deterministic axis of a zero rotation).
pub fn axis_and_angle(w: &Vector3<f64>) -> (Vector3<f64>, f64) {
    let theta = w.norm();
    (if theta > 0.0 { w / theta } else { Vector3::z() }, theta)
}

/// The quaternion (cos(phi/2), sin(phi/2) u) of exp(phi u).
fn axis_angle_quaternion(axis: &Vector3<f64>, phi: f64) -> UnitQuaternion<f64> {
    let (s, c) = (0.5 * phi).sin_cos();
    UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(c, s * axis.x, s * axis.y, s * axis.z))
}

/// The rotation angle between the rotations of two unit quaternions,
/// 4 atan2(|a - sb|, |a + sb|) with s = sign(a . b): the angle between sb and a on S^3 is
/// 2 atan2(...), the rotation angle twice that. Accurate at 0 and at pi.
fn angle_between(a: &UnitQuaternion<f64>, b: &UnitQuaternion<f64>) -> f64 {
    let sign = if a.coords.dot(&b.coords) < 0.0 { -1.0 } else { 1.0 };
    let minus = (a.coords - b.coords * sign).norm();
    let plus = (a.coords + b.coords * sign).norm();
    4.0 * minus.atan2(plus)
}
