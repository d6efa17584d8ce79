//! The lecture's four distances on SO(3) ("Metric in SO(3)"), plus the sign-invariant quaternion
//! distance that makes the fourth one a function of the rotations.
//!
//! For two rotations at geodesic angle theta apart:
//!
//! ```text
//! d_R = theta                              (the length of the geodesic)
//! d_F = 2 sqrt(2) sin(theta / 2)           (the chord in R^9)
//! d_Q = sqrt(2 - 2 |q1 . q2|) = 2 sin(theta / 4)
//! ```
//!
//! while d_H and the lecture's quaternion distance depend on where the two rotations are, not
//! only on how far apart: they are not invariant under R -> Q R, and they jump where the
//! principal logarithm (or the quaternion sign) wraps at theta = pi. With raw quaternions the
//! lecture's ||q1 - q2|| is not even a function of the rotations, since q and -q are one rotation
//! at distance 2 (see the tests). [`ball_slice`] and [`angle_sweep`] sample the distances for the
//! `metrics` images.

use nalgebra::{Rotation3, Vector3};

use super::maps::{exp, log};
use super::quat::to_quaternion as canonical_quaternion;
use crate::{Error, Result};

/// The Riemannian / geodesic / angle metric, the lecture's
///
/// ```text
/// d_R(R1, R2) = 1 / sqrt(2) ||log(R1^-1 R2)||_F
/// ```
///
/// with log the skew matrix, whose Frobenius norm is sqrt(2) times the angle; so d_R is the
/// rotation angle of R1^T R2 in [0, pi], the length of the geodesic from R1 to R2.
pub fn geodesic(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
    super::maps::angle(&(r1.inverse() * r2))
}

/// The lecture's "hyperbolic" metric, the distance of the principal logarithms:
///
/// ```text
/// d_H(R1, R2) = ||log(R2) - log(R1)||_F = sqrt(2) |w2 - w1|
/// ```
///
/// where log(R) is the skew matrix and w the angle-axis vector, |w| in [0, pi]. Note the factor
/// sqrt(2) against [`geodesic`]: for R1 = I, d_H = sqrt(2) d_R. It is the Euclidean distance of
/// the angle-axis vectors, so it jumps where log wraps (theta = pi) and changes when both
/// rotations are composed with a third.
pub fn hyperbolic(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
    std::f64::consts::SQRT_2 * (log(r2) - log(r1)).norm()
}

/// The Frobenius / chordal metric, the lecture's
///
/// ```text
/// d_F(R1, R2) = ||R1 - R2||_F = 2 sqrt(2) sin(theta / 2),   theta = d_R(R1, R2)
/// ```
pub fn frobenius(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
    (r1.matrix() - r2.matrix()).norm()
}

/// The lecture's quaternion metric, literally the distance in R^4
///
/// ```text
/// d_S3(q1, q2) = ||q1 - q2||_2
/// ```
///
/// of the canonical quaternions q = (cos(theta / 2), sin(theta / 2) n) from the principal log
/// theta n = log R (so w >= 0; at w = 0 the sign that [`log`] chooses at theta = pi). The lecture leaves the sign of q open; with a fixed choice
/// this is a function of the rotations, but it jumps from ~0 to ~2 where the canonical sign
/// flips (theta = pi), so nearby rotations can be far apart. See [`quaternion`] for the
/// sign-invariant version.
pub fn quaternion_lecture(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
    (canonical_quaternion(r1).into_inner() - canonical_quaternion(r2).into_inner()).norm()
}

/// The sign-invariant quaternion distance, the lecture's ||q1 - q2|| minimised over the double
/// cover (q and -q are one rotation):
///
/// ```text
/// d_Q(R1, R2) = min(||q1 - q2||, ||q1 + q2||) = sqrt(2 - 2 |q1 . q2|) = 2 sin(theta / 4)
/// ```
///
/// It does not depend on which sign of q1 or q2 is used, and it is invariant under composing
/// both rotations with a third.
pub fn quaternion(r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
    let q1 = canonical_quaternion(r1).into_inner();
    let q2 = canonical_quaternion(r2).into_inner();
    (q1 - q2).norm().min((q1 + q2).norm())
}

/// The distances of this module by name, for manifests and the `metrics` command.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Metric {
    /// [`geodesic`]: d_R = ||log(R1^-1 R2)||_F / sqrt(2), the angle.
    Geodesic,
    /// [`hyperbolic`]: d_H = ||log R2 - log R1||_F.
    Hyperbolic,
    /// [`frobenius`]: d_F = ||R1 - R2||_F.
    Frobenius,
    /// [`quaternion`]: min(||q1 - q2||, ||q1 + q2||).
    Quaternion,
    /// [`quaternion_lecture`]: ||q1 - q2|| of the canonical quaternions.
    QuaternionLecture,
}

impl Metric {
    /// Every metric, in the order of the lecture (the sign-invariant quaternion distance first,
    /// the literal lecture one after it).
    pub fn all() -> [Metric; 5] {
        [
            Metric::Geodesic,
            Metric::Hyperbolic,
            Metric::Frobenius,
            Metric::Quaternion,
            Metric::QuaternionLecture,
        ]
    }

    /// The manifest key: `distances.<name>`.
    pub fn name(self) -> &'static str {
        match self {
            Metric::Geodesic => "geodesic",
            Metric::Hyperbolic => "hyperbolic",
            Metric::Frobenius => "frobenius",
            Metric::Quaternion => "quaternion",
            Metric::QuaternionLecture => "quaternion-lecture",
        }
    }

    /// The distance from `r1` to `r2` in this metric.
    pub fn distance(self, r1: &Rotation3<f64>, r2: &Rotation3<f64>) -> f64 {
        match self {
            Metric::Geodesic => geodesic(r1, r2),
            Metric::Hyperbolic => hyperbolic(r1, r2),
            Metric::Frobenius => frobenius(r1, r2),
            Metric::Quaternion => quaternion(r1, r2),
            Metric::QuaternionLecture => quaternion_lecture(r1, r2),
        }
    }
}

/// A plane through the centre of the angle-axis ball (|w| <= pi): spanned by two coordinate axes,
/// or by any two orthonormal vectors u, v (w = u_coord u + v_coord v).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BallPlane {
    /// w = (u, v, 0).
    Xy,
    /// w = (0, u, v).
    Yz,
    /// w = (v, 0, u).
    Zx,
    /// w = a u + b v for orthonormal u, v ([`BallPlane::containing`]).
    Spanned { u: Vector3<f64>, v: Vector3<f64> },
}

/// Below this sine of the angle between two vectors they count as collinear (and a vector whose
/// length is below it, as zero) when choosing a plane that contains them.
const COLLINEAR: f64 = 1e-9;

impl BallPlane {
    /// The coordinate planes, in the order they are preferred.
    pub const COORDINATE: [BallPlane; 3] = [BallPlane::Xy, BallPlane::Yz, BallPlane::Zx];

    /// The angle-axis vector at plane coordinates (u, v).
    pub fn point(self, u: f64, v: f64) -> Vector3<f64> {
        let (a, b) = self.axes();
        a * u + b * v
    }

    /// The plane's orthonormal axes (u, v): x, y for xy; y, z for yz; z, x for zx.
    pub fn axes(self) -> (Vector3<f64>, Vector3<f64>) {
        match self {
            BallPlane::Xy => (Vector3::x(), Vector3::y()),
            BallPlane::Yz => (Vector3::y(), Vector3::z()),
            BallPlane::Zx => (Vector3::z(), Vector3::x()),
            BallPlane::Spanned { u, v } => (u, v),
        }
    }

    /// The plane coordinates (w . u, w . v) of `w`'s orthogonal projection onto the plane.
    pub fn coordinates(self, w: &Vector3<f64>) -> (f64, f64) {
        let (a, b) = self.axes();
        (w.dot(&a), w.dot(&b))
    }

    /// The distance of `w` from the plane: |w - (w . u) u - (w . v) v|.
    pub fn distance_from(self, w: &Vector3<f64>) -> f64 {
        let (a, b) = self.axes();
        let (cu, cv) = self.coordinates(w);
        (w - a * cu - b * cv).norm()
    }

    /// "xy", "yz", "zx", or "spanned" for a plane of two given vectors.
    pub fn name(self) -> &'static str {
        match self {
            BallPlane::Xy => "xy",
            BallPlane::Yz => "yz",
            BallPlane::Zx => "zx",
            BallPlane::Spanned { .. } => "spanned",
        }
    }

    /// A plane through 0 that contains `w1` and `w2` (to 1e-9 of their length): the first
    /// coordinate plane (xy, yz, zx) that does; else the plane spanned by them: u along the
    /// longer one, v = (w - (w . u) u) normalised for the other w (Gram-Schmidt); when they are
    /// collinear (or the shorter is 0), v = the coordinate axis least aligned with u, made
    /// orthogonal to it. (Both 0 lie in xy.)
    pub fn containing(w1: &Vector3<f64>, w2: &Vector3<f64>) -> BallPlane {
        let scale = w1.norm().max(w2.norm()).max(1.0);
        if let Some(plane) = Self::COORDINATE
            .into_iter()
            .find(|p| p.distance_from(w1) <= COLLINEAR * scale && p.distance_from(w2) <= COLLINEAR * scale)
        {
            return plane;
        }
        let (long, other) = if w1.norm() >= w2.norm() {
            (w1, w2)
        } else {
            (w2, w1)
        };
        let u = long.normalize();
        let rest = other - u * other.dot(&u);
        let v = if other.norm() > COLLINEAR && rest.norm() > COLLINEAR * other.norm() {
            rest.normalize()
        } else {
            let least = (0..3)
                .min_by(|&i, &j| u[i].abs().total_cmp(&u[j].abs()))
                .unwrap_or(0);
            let e = Vector3::ith(least, 1.0);
            (e - u * e.dot(&u)).normalize()
        };
        BallPlane::Spanned { u, v }
    }
}

/// One metric's distance from a reference rotation over a slice of the angle-axis ball: the data
/// of a heat map with contour lines. Cell (row, col) has plane coordinates
/// (u, v) = ([`BallSlice::coordinate`]`(col)`, `coordinate(row)`) and holds
/// d(reference, exp(w(u, v))), or `None` outside the ball |w| <= pi.
#[derive(Clone, Debug, PartialEq)]
pub struct BallSlice {
    /// The plane of the slice.
    pub plane: BallPlane,
    /// The metric sampled.
    pub metric: Metric,
    /// Cells per side; the slice covers [-pi, pi]^2.
    pub resolution: usize,
    /// Row-major distances, `resolution^2` of them.
    pub distances: Vec<Option<f64>>,
}

impl BallSlice {
    /// The plane coordinate of the centre of cell `index`: -pi + (index + 1/2) 2 pi / resolution.
    pub fn coordinate(&self, index: usize) -> f64 {
        cell_centre(index, self.resolution)
    }

    /// The distance in cell (row, col), `None` outside the ball or the grid.
    pub fn at(&self, row: usize, col: usize) -> Option<f64> {
        if row >= self.resolution || col >= self.resolution {
            return None;
        }
        self.distances[row * self.resolution + col]
    }

    /// The largest distance in the slice (0 when it has none), for a colour scale.
    pub fn max(&self) -> f64 {
        self.distances.iter().flatten().fold(0.0, |m, d| m.max(*d))
    }
}

/// -pi + (index + 1/2) 2 pi / resolution.
fn cell_centre(index: usize, resolution: usize) -> f64 {
    let pi = std::f64::consts::PI;
    -pi + (index as f64 + 0.5) * 2.0 * pi / resolution as f64
}

/// Samples `metric`'s distance from `reference` to exp(w) on a `resolution` x `resolution` grid
/// of cell centres over [-pi, pi]^2 in `plane`. Errors for a resolution below 2.
pub fn ball_slice(
    reference: &Rotation3<f64>,
    metric: Metric,
    plane: BallPlane,
    resolution: usize,
) -> Result<BallSlice> {
    if resolution < 2 {
        return Err(Error::input(format!(
            "a ball slice needs at least 2 cells per side, got {resolution}"
        )));
    }
    let distances = (0..resolution * resolution)
        .map(|k| {
            let (u, v) = (
                cell_centre(k % resolution, resolution),
                cell_centre(k / resolution, resolution),
            );
            let w = plane.point(u, v);
            (w.norm() <= std::f64::consts::PI).then(|| metric.distance(reference, &exp(&w)))
        })
        .collect();
    Ok(BallSlice {
        plane,
        metric,
        resolution,
        distances,
    })
}

/// One rotation of an [`angle_sweep`]: its angle t about the sweep axis and its distance from
/// the reference in every metric, in the order of [`Metric::all`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SweepPoint {
    /// t, radians.
    pub angle: f64,
    /// d(reference, exp(t n)) per metric, in [`Metric::all`] order.
    pub distances: [f64; 5],
}

/// The distances from `reference` to the rotations exp(t n) about the unit axis n of `axis`, for
/// `count` angles t evenly from 0 to `max_angle` inclusive: the data of the plot of each metric
/// against the angle, past pi where log wraps. Errors for a zero or non-finite axis, a
/// non-finite or negative `max_angle`, or `count < 2`.
pub fn angle_sweep(
    reference: &Rotation3<f64>,
    axis: &Vector3<f64>,
    max_angle: f64,
    count: usize,
) -> Result<Vec<SweepPoint>> {
    let norm = axis.norm();
    if !(norm.is_finite() && norm > 0.0) {
        return Err(Error::input(format!(
            "the sweep axis must be a non-zero vector, got {axis:?}"
        )));
    }
    if !(max_angle.is_finite() && max_angle >= 0.0) {
        return Err(Error::input(format!(
            "the sweep's largest angle must be >= 0, got {max_angle}"
        )));
    }
    if count < 2 {
        return Err(Error::input(format!(
            "a sweep needs at least 2 angles, got {count}"
        )));
    }
    let n = axis / norm;
    Ok((0..count)
        .map(|k| {
            let angle = max_angle * k as f64 / (count - 1) as f64;
            let r = exp(&(n * angle));
            SweepPoint {
                angle,
                distances: Metric::all().map(|m| m.distance(reference, &r)),
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Quaternion, UnitQuaternion};
    use std::f64::consts::PI;

    #[test]
    fn canonical_quaternion_is_nalgebras_up_to_sign_with_w_nonnegative() {
        for w in [
            Vector3::zeros(),
            Vector3::new(1e-9, 0.0, 0.0),
            Vector3::new(0.3, -0.2, 0.1),
            Vector3::new(1.0, 2.0, -0.5),
            Vector3::new(0.0, 0.0, PI - 1e-9),
        ] {
            let r = super::super::maps::exp(&w);
            let q = canonical_quaternion(&r).into_inner();
            let reference = UnitQuaternion::from_rotation_matrix(&r).into_inner();
            let error = (q - reference).norm().min((q + reference).norm());
            assert!(error < 1e-12, "{w}: {error:e}");
            assert!(q.w >= 0.0);
        }
    }

    #[test]
    fn canonical_quaternion_at_pi_follows_logs_sign() {
        // The exact half turn about y (exp(-pi y) would carry a 1e-16 skew part that decides).
        let r = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_diagonal(&Vector3::new(
            -1.0, 1.0, -1.0,
        )));
        let q = canonical_quaternion(&r);
        assert!((q.into_inner() - Quaternion::new(0.0, 0.0, 1.0, 0.0)).norm() < 1e-12);
    }
}
