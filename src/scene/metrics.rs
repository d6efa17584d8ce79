//! The metrics picture: the distances between two rotations in every metric of the lecture,
//! heat maps of each metric's distance from R1 over a slice of the angle-axis ball, and each
//! metric along the rotations exp(t n) about R1's axis n for t from 0 to 2 pi, past pi where the
//! principal logarithm (and the canonical quaternion's sign) wraps.
//!
//! Frames: frame i of F puts a cursor at t_i = 2 pi i / (F - 1) on the sweep and marks
//! log exp(t_i n) on the slices; a single frame (the default) draws no cursor.

use super::{frame_lambda, row_major};
use crate::Result;
use crate::so3::maps::{exp, log};
use crate::so3::metrics::{BallPlane, BallSlice, Metric, SweepPoint, angle_sweep, ball_slice};
use nalgebra::{Rotation3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;

/// Cells per side of each heat map.
pub const SLICE_RESOLUTION: usize = 96;
/// Angles of the sweep, 0 to [`SWEEP_MAX_ANGLE`].
pub const SWEEP_SAMPLES: usize = 361;
/// The sweep's largest angle: a full turn, so it passes pi and comes back to the identity.
pub const SWEEP_MAX_ANGLE: f64 = std::f64::consts::TAU;

/// Two rotations and everything the picture shows about them.
#[derive(Clone, Debug)]
pub struct MetricsScene {
    /// R1, the reference of the heat maps and the sweep.
    pub from: Rotation3<f64>,
    /// R2, whose distances from R1 are printed and marked.
    pub to: Rotation3<f64>,
    /// d(R1, R2) per metric, in [`Metric::all`] order.
    pub distances: Vec<(Metric, f64)>,
    /// The plane of the heat maps.
    pub plane: BallPlane,
    /// One slice per metric, [`Metric::all`] order.
    pub slices: Vec<BallSlice>,
    /// The unit axis n of the sweep: R1's rotation axis (x when R1 = I).
    pub sweep_axis: Vector3<f64>,
    /// The distances along exp(t n), t from 0 to 2 pi.
    pub sweep: Vec<SweepPoint>,
    /// F, the number of frames.
    pub frame_count: usize,
}

impl MetricsScene {
    /// Computes distances, slices (in `plane`) and the sweep; `with_images` false skips the
    /// slices and the sweep (for `--data-only`).
    pub fn new(
        from: Rotation3<f64>,
        to: Rotation3<f64>,
        plane: BallPlane,
        frame_count: usize,
        with_images: bool,
    ) -> Result<Self> {
        let distances = Metric::all()
            .iter()
            .map(|&m| (m, m.distance(&from, &to)))
            .collect();
        let w1 = log(&from);
        let sweep_axis = if w1.norm() > 1e-9 {
            w1.normalize()
        } else {
            Vector3::x()
        };
        let (slices, sweep) = if with_images {
            (
                Metric::all()
                    .iter()
                    .map(|&m| ball_slice(&from, m, plane, SLICE_RESOLUTION))
                    .collect::<Result<Vec<_>>>()?,
                angle_sweep(&from, &sweep_axis, SWEEP_MAX_ANGLE, SWEEP_SAMPLES)?,
            )
        } else {
            (Vec::new(), Vec::new())
        };
        Ok(MetricsScene {
            from,
            to,
            distances,
            plane,
            slices,
            sweep_axis,
            sweep,
            frame_count,
        })
    }

    /// The sweep angle t of frame `index`: 0 to 2 pi over the frames, pi for a single frame.
    pub fn sweep_angle(&self, index: usize) -> f64 {
        if self.frame_count <= 1 {
            std::f64::consts::PI
        } else {
            SWEEP_MAX_ANGLE * frame_lambda(index, self.frame_count)
        }
    }

    /// The principal angle-axis vector log exp(t n) of the swept rotation at angle t: t n for
    /// t <= pi, then -(2 pi - t) n (it jumps to the far side of the ball at t = pi).
    pub fn swept_vector(&self, t: f64) -> Vector3<f64> {
        log(&exp(&(self.sweep_axis * t)))
    }

    /// The plane coordinates (u, v) of an angle-axis vector's projection onto the slice plane.
    pub fn plane_coordinates(&self, w: &Vector3<f64>) -> (f64, f64) {
        self.plane.coordinates(w)
    }

    /// The distance of `w` from the slice plane (0 when the vector lies in it).
    pub fn off_plane(&self, w: &Vector3<f64>) -> f64 {
        self.plane.distance_from(w)
    }

    /// The text printed on stdout: one line per metric with its value and unit.
    pub fn report(&self) -> String {
        let mut out = String::new();
        for (m, d) in &self.distances {
            out.push_str(&format!("{:<19} {:>12.9} {}\n", m.name(), d, metric_unit(*m)));
        }
        let theta = self.distances[0].1;
        out.push_str(&format!(
            "(geodesic angle {:.6} deg; frobenius = 2 sqrt(2) sin(theta/2), quaternion = 2 sin(theta/4))\n",
            theta.to_degrees()
        ));
        out
    }

    /// The manifest.
    pub fn manifest(&self, size: (u32, u32)) -> MetricsManifest {
        MetricsManifest {
            mode: "metrics",
            width: size.0,
            height: size.1,
            from: row_major(&self.from),
            to: row_major(&self.to),
            distances: self
                .distances
                .iter()
                .map(|(m, d)| (m.name().to_string(), *d))
                .collect(),
            units: Metric::all()
                .iter()
                .map(|m| (m.name().to_string(), metric_unit(*m)))
                .collect(),
            geodesic_angle_deg: self.distances[0].1.to_degrees(),
            slice_plane: self.plane.name(),
            plane: {
                let (u, v) = self.plane.axes();
                PlaneEntry {
                    u: [u.x, u.y, u.z],
                    v: [v.x, v.y, v.z],
                }
            },
            sweep_axis: [self.sweep_axis.x, self.sweep_axis.y, self.sweep_axis.z],
            frame_sweep_angles: (0..self.frame_count).map(|i| self.sweep_angle(i)).collect(),
        }
    }
}

/// The unit of a metric's values: radians for the geodesic angle, "rad" (sqrt 2 times the
/// angle-axis distance) for d_H, plain numbers (chord lengths) for the others.
pub fn metric_unit(metric: Metric) -> &'static str {
    match metric {
        Metric::Geodesic => "rad",
        Metric::Hyperbolic => "rad (sqrt(2) |w2 - w1|)",
        Metric::Frobenius => "(chord in R^9, no unit)",
        Metric::Quaternion | Metric::QuaternionLecture => "(chord in R^4, no unit)",
    }
}

/// The heat maps' plane through 0 of the angle-axis space.
#[derive(Serialize, Debug)]
pub struct PlaneEntry {
    /// The map's horizontal axis, a unit vector.
    pub u: [f64; 3],
    /// The map's vertical axis, a unit vector orthogonal to u.
    pub v: [f64; 3],
}

/// manifest.json of `metrics`.
#[derive(Serialize, Debug)]
pub struct MetricsManifest {
    /// "metrics".
    pub mode: &'static str,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// R1, row-major.
    pub from: [[f64; 3]; 3],
    /// R2, row-major.
    pub to: [[f64; 3]; 3],
    /// d(R1, R2) per metric.
    pub distances: BTreeMap<String, f64>,
    /// Per metric, the unit of its distance.
    pub units: BTreeMap<String, &'static str>,
    /// d_R(R1, R2) in degrees.
    pub geodesic_angle_deg: f64,
    /// The slice of the heat maps: xy, yz, zx, or "spanned" (by `plane.u`, `plane.v`).
    pub slice_plane: &'static str,
    /// The slice's orthonormal axes in the angle-axis space: the heat maps' point (a, b) is
    /// w = a u + b v.
    pub plane: PlaneEntry,
    /// The unit axis n of the sweep exp(t n).
    pub sweep_axis: [f64; 3],
    /// The sweep angle t (radians) each frame marks.
    pub frame_sweep_angles: Vec<f64>,
}
