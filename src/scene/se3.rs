//! Rigid motions: the lecture's twist parametrisation against the true SE(3) geodesic, frame by
//! frame.
//!
//! Between two poses T1 and T2 (4x4, [R p; 0 1]) the relative motion T1^-1 T2 is followed two ways:
//!
//! ```text
//! lecture:  T(l) = T1 [e^(l omega^)  l t; 0 1]   with (omega, t) = (log R, p) of T1^-1 T2
//! screw:    T(l) = T1 exp(l log(T1^-1 T2))       the true exponential of SE(3) (crate::se3::exp)
//! ```
//!
//! Both start at T1 and end at T2, and both turn the body by T1's rotation times e^(l omega^): the
//! rotations agree at every l. They differ in the translation: the lecture's origin moves on the
//! straight line from p1 to p2, the screw's on a helix about the screw axis (Chasles:
//! [`Screw`]), translation V(l omega) l rho with V the left Jacobian of SO(3). So every point
//! of the body is the same distance apart on the two paths: |o_lecture(l) - o_screw(l)|, zero at
//! both ends.

use super::frame_lambda;
use crate::se3::{self, Screw, Se3Tangent, Twist};
use nalgebra::{Isometry3, Matrix4, Point3, Vector3};
use serde::Serialize;

/// Samples of l in [0, 1] for the trails and the distance plot.
pub const DENSE_SAMPLES: usize = 240;

/// The body point whose trail is drawn, in the body's frame, in units of [`Se3Scene::body_size`]:
/// the tip of the body's left wing.
pub const BODY_POINT: [f64; 3] = [0.0, 0.42, 0.0];

/// The two paths of the se3 mode (their labels and colours are in `draw::identity`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Se3Path {
    /// T1 [e^(l omega^) l t; 0 1]: the lecture's parametrisation.
    Lecture,
    /// T1 exp(l log(T1^-1 T2)): the true exponential map, a screw motion.
    Screw,
}

impl Se3Path {
    pub const BOTH: [Se3Path; 2] = [Se3Path::Lecture, Se3Path::Screw];

    /// The path's pose in a sample.
    pub fn pose(self, sample: &Se3Sample) -> &Isometry3<f64> {
        match self {
            Se3Path::Lecture => &sample.lecture,
            Se3Path::Screw => &sample.screw,
        }
    }
}

/// Where the two paths are at one l.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3Sample {
    pub lambda: f64,
    /// The lecture's pose T1 [e^(l omega^) l t; 0 1].
    pub lecture: Isometry3<f64>,
    /// The screw's pose T1 exp(l xi).
    pub screw: Isometry3<f64>,
}

impl Se3Sample {
    /// |o_lecture - o_screw|: how far apart the two bodies (any point of them) are.
    pub fn distance(&self) -> f64 {
        (self.lecture.translation.vector - self.screw.translation.vector).norm()
    }
}

/// The two paths between two poses.
#[derive(Clone, Debug)]
pub struct Se3Scene {
    pub from: Isometry3<f64>,
    pub to: Isometry3<f64>,
    /// The poses as given on the command line (for the captions).
    pub from_text: String,
    pub to_text: String,
    /// T1^-1 T2.
    pub relative: Isometry3<f64>,
    /// The lecture's (omega, t) of T1^-1 T2.
    pub twist: Twist,
    /// The true logarithm log(T1^-1 T2) = (rho, omega).
    pub tangent: Se3Tangent,
    /// The screw of the motion, in the world (the axis of T2 T1^-1).
    pub screw: Screw,
    /// The drawn body's length, world units: 0.3 max(|p2 - p1|, 1).
    pub body_size: f64,
    pub frame_count: usize,
    /// The trails' and plot's samples, increasing l, both ends included.
    pub dense: Vec<Se3Sample>,
}

impl Se3Scene {
    /// The motion from `from` to `to` in `frame_count` frames (at least 1); the texts are how
    /// the poses were given.
    pub fn new(
        from: Isometry3<f64>,
        to: Isometry3<f64>,
        from_text: impl Into<String>,
        to_text: impl Into<String>,
        frame_count: usize,
    ) -> Self {
        let relative = from.inverse() * to;
        let twist = Twist::from_transform(&relative);
        let tangent = se3::log(&relative);
        let screw = Screw::of(&tangent).transformed(&from);
        let span = (to.translation.vector - from.translation.vector).norm();
        let mut scene = Se3Scene {
            from,
            to,
            from_text: from_text.into(),
            to_text: to_text.into(),
            relative,
            twist,
            tangent,
            screw,
            body_size: 0.3 * span.max(1.0),
            frame_count: frame_count.max(1),
            dense: Vec::new(),
        };
        scene.dense = (0..=DENSE_SAMPLES)
            .map(|k| scene.sample(k as f64 / DENSE_SAMPLES as f64))
            .collect();
        scene
    }

    /// Both poses at `lambda`.
    pub fn sample(&self, lambda: f64) -> Se3Sample {
        let partial = Twist::new(self.twist.omega * lambda, self.twist.t * lambda);
        let partial_tangent = Se3Tangent::new(self.tangent.rho * lambda, self.tangent.omega * lambda);
        Se3Sample {
            lambda,
            lecture: self.from * partial.lecture_transform(),
            screw: self.from * se3::exp(&partial_tangent),
        }
    }

    /// The state of frame `index`.
    pub fn frame(&self, index: usize) -> Se3Sample {
        self.sample(frame_lambda(index, self.frame_count))
    }

    /// The traced body point in the body's frame ([`BODY_POINT`] times the body size).
    pub fn body_point(&self) -> Point3<f64> {
        Point3::from(Vector3::from(BODY_POINT) * self.body_size)
    }

    /// The largest distance between the paths over the dense samples, and its l.
    pub fn largest_distance(&self) -> (f64, f64) {
        self.dense
            .iter()
            .map(|s| (s.distance(), s.lambda))
            .fold((0.0, 0.0), |best, d| if d.0 > best.0 { d } else { best })
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> Se3Manifest {
        let b = self.body_point();
        let frame = |i: usize| {
            let s = self.frame(i);
            Se3FrameEntry {
                index: i,
                lambda: s.lambda,
                poses: PosePair {
                    lecture: pose_row_major(&s.lecture),
                    screw: pose_row_major(&s.screw),
                },
                origins: PointPair {
                    lecture: s.lecture.translation.vector.into(),
                    screw: s.screw.translation.vector.into(),
                },
                body_points: PointPair {
                    lecture: (s.lecture * b).coords.into(),
                    screw: (s.screw * b).coords.into(),
                },
                distance: s.distance(),
            }
        };
        let (largest, at) = self.largest_distance();
        Se3Manifest {
            mode: "se3",
            width: size.0,
            height: size.1,
            convention: "poses are 4x4 [R p; 0 1], row-major; l = 0 gives T1, l = 1 gives T2",
            from: pose_row_major(&self.from),
            to: pose_row_major(&self.to),
            from_given: self.from_text.clone(),
            to_given: self.to_text.clone(),
            relative: pose_row_major(&self.relative),
            lecture_twist: TwistEntry {
                omega: self.twist.omega.into(),
                t: self.twist.t.into(),
            },
            screw_tangent: TangentEntry {
                rho: self.tangent.rho.into(),
                omega: self.tangent.omega.into(),
            },
            screw_axis: AxisEntry {
                point: self.screw.point.coords.into(),
                direction: self.screw.direction.map(Into::into),
            },
            pitch: self.screw.pitch,
            angle: self.screw.angle,
            translation_along_axis: self.screw.translation_along_axis,
            body_point: b.coords.into(),
            largest_distance: largest,
            largest_distance_lambda: at,
            frames: (0..self.frame_count).map(frame).collect(),
        }
    }
}

/// A pose as the manifest stores it: the 4x4 homogeneous matrix, row-major nested arrays.
pub fn pose_row_major(pose: &Isometry3<f64>) -> [[f64; 4]; 4] {
    matrix4_row_major(&pose.to_homogeneous())
}

/// Any 4x4 matrix as row-major nested arrays, `m[row][col]`.
pub fn matrix4_row_major(m: &Matrix4<f64>) -> [[f64; 4]; 4] {
    std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)]))
}

/// manifest.json of `se3 --from --to`.
#[derive(Serialize)]
pub struct Se3Manifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub convention: &'static str,
    pub from: [[f64; 4]; 4],
    pub to: [[f64; 4]; 4],
    pub from_given: String,
    pub to_given: String,
    /// T1^-1 T2.
    pub relative: [[f64; 4]; 4],
    /// The lecture's (omega, t) of T1^-1 T2.
    pub lecture_twist: TwistEntry,
    /// log(T1^-1 T2) = (rho, omega).
    pub screw_tangent: TangentEntry,
    /// The world screw axis: its point closest to the origin and its unit direction (null for
    /// no motion).
    pub screw_axis: AxisEntry,
    /// Translation along the axis per radian; null (infinite) for a pure translation.
    pub pitch: Option<f64>,
    /// The rotation angle |omega|, radians.
    pub angle: f64,
    pub translation_along_axis: f64,
    /// The traced point, in the body's frame.
    pub body_point: [f64; 3],
    pub largest_distance: f64,
    pub largest_distance_lambda: f64,
    pub frames: Vec<Se3FrameEntry>,
}

#[derive(Serialize)]
pub struct TwistEntry {
    pub omega: [f64; 3],
    pub t: [f64; 3],
}

#[derive(Serialize)]
pub struct TangentEntry {
    pub rho: [f64; 3],
    pub omega: [f64; 3],
}

#[derive(Serialize)]
pub struct AxisEntry {
    pub point: [f64; 3],
    pub direction: Option<[f64; 3]>,
}

#[derive(Serialize)]
pub struct PosePair {
    pub lecture: [[f64; 4]; 4],
    pub screw: [[f64; 4]; 4],
}

#[derive(Serialize)]
pub struct PointPair {
    pub lecture: [f64; 3],
    pub screw: [f64; 3],
}

/// One frame: l, both poses, where their origins and the traced point are, and how far apart.
#[derive(Serialize)]
pub struct Se3FrameEntry {
    pub index: usize,
    pub lambda: f64,
    pub poses: PosePair,
    pub origins: PointPair,
    pub body_points: PointPair,
    pub distance: f64,
}
