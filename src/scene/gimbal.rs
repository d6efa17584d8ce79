//! Euler angles and gimbal lock: the lecture's problems of Euler angles, frame by frame.
//!
//! The Euler angles (alpha, beta, gamma) of R = Rx(alpha) Ry(beta) Rz(gamma) are interpolated
//! linearly as typed, (1 - l) e1 + l e2 in degrees, and each frame carries:
//! - the three gimbal rings' frames and rotation axes, the columns of the Euler-rate map E
//!   ([`crate::so3::euler_rate`]), and E's singular values: the smallest is 0 at beta = +-90 deg,
//!   where the outer and inner axes coincide (gimbal lock);
//! - the lost degree of freedom: two ghost bodies, one with alpha + delta and one with gamma
//!   turned by delta the same way, which coincide at the lock, where alpha + delta with
//!   gamma - delta (beta = +90 deg; gamma + delta at -90 deg) leaves the body where it is;
//! - the (0, 2 pi) topology, on a fixed example: the linear Euler path from alpha = 170 deg to
//!   alpha = -170 deg turns 340 deg while the geodesic between the same rotations turns 20 deg.
//!
//! Beside the frames, the lecture's example of three triples that give one rotation:
//! (45, 90, 45), (90, 90, 0) and (0, 90, 90), all R = Rx(90 deg) Ry(90 deg).

use super::{frame_lambda, matrix_row_major, row_major};
use crate::so3::euler::{self, GIMBAL_LOCK_TOLERANCE};
use crate::so3::euler_rate::{self, EulerRateSvd};
use crate::so3::interp::{Interpolation, Method};
use crate::so3::metrics::geodesic;
use nalgebra::{Rotation3, Vector3};
use serde::Serialize;

/// Samples of l in [0, 1] for the plots' curves, plus every l where beta crosses +-90 deg.
pub const DENSE_SAMPLES: usize = 240;

/// The ghost bodies' change of alpha and of gamma, in degrees.
pub const GHOST_DELTA_DEG: f64 = 30.0;

/// Below this angle (degrees) between the outer and inner rings' axes a frame is drawn as
/// approaching gimbal lock (the highlight fades in from here).
pub const NEAR_LOCK_DEG: f64 = 15.0;

/// The lecture's three triples (degrees) of one rotation, Rx(90 deg) Ry(90 deg): at
/// beta = 90 deg only alpha + gamma matters.
pub const ONE_ROTATION_TRIPLES: [[f64; 3]; 3] = [[45.0, 90.0, 45.0], [90.0, 90.0, 0.0], [0.0, 90.0, 90.0]];

/// The topology example's ends (degrees): 20 deg apart as rotations, 340 deg apart as alphas.
pub const TOPOLOGY_FROM_DEG: [f64; 3] = [170.0, 0.0, 0.0];
/// See [`TOPOLOGY_FROM_DEG`].
pub const TOPOLOGY_TO_DEG: [f64; 3] = [-170.0, 0.0, 0.0];

/// One end of the path: its Euler angles (degrees) and how they were given.
#[derive(Clone, Debug, PartialEq)]
pub struct EulerEnd {
    /// (alpha, beta, gamma) in degrees: as typed for `euler:`, otherwise the canonical triple
    /// of [`euler::to_euler_xyz`] (alpha, gamma in [-180, 180], beta in [-90, 90], gamma = 0 at
    /// the lock).
    pub euler_deg: [f64; 3],
    /// The ROT as given when it was not `euler:` (it was converted to the canonical triple);
    /// `None` for typed Euler angles.
    pub converted_from: Option<String>,
}

impl EulerEnd {
    /// Euler angles as typed, in degrees.
    pub fn typed(euler_deg: [f64; 3]) -> Self {
        EulerEnd {
            euler_deg,
            converted_from: None,
        }
    }

    /// The canonical triple of `rotation`, which was given as the ROT `given`.
    pub fn converted(rotation: &Rotation3<f64>, given: impl Into<String>) -> Self {
        EulerEnd {
            euler_deg: euler::to_euler_xyz_degrees(rotation),
            converted_from: Some(given.into()),
        }
    }

    /// R = Rx(alpha) Ry(beta) Rz(gamma).
    pub fn rotation(&self) -> Rotation3<f64> {
        let [a, b, g] = self.euler_deg;
        euler::from_euler_xyz_degrees(a, b, g)
    }
}

/// The gimbal at one triple: the rings, E and its SVD.
#[derive(Clone, Debug, PartialEq)]
pub struct GimbalState {
    /// (alpha, beta, gamma), degrees.
    pub euler_deg: [f64; 3],
    /// R = Rx(alpha) Ry(beta) Rz(gamma), the inner ring's frame and the body's.
    pub rotation: Rotation3<f64>,
    /// World from ring: outer Rx(alpha), middle Rx(alpha) Ry(beta), inner R.
    pub ring_frames: [Rotation3<f64>; 3],
    /// The rings' rotation axes in the world (outer x, middle Rx(alpha) y, inner
    /// Rx(alpha) Ry(beta) z), E's columns.
    pub ring_axes: [Vector3<f64>; 3],
    pub svd: EulerRateSvd,
    /// The angle between the outer and inner axes as lines, degrees: 0 at the lock.
    pub outer_inner_axis_angle_deg: f64,
    /// |cos beta| below [`GIMBAL_LOCK_TOLERANCE`]: beta = +-90 deg to rounding.
    pub locked: bool,
}

impl GimbalState {
    /// The gimbal at `euler_deg` (degrees).
    pub fn new(euler_deg: [f64; 3]) -> Self {
        let [a, b, g] = euler_deg.map(f64::to_radians);
        GimbalState {
            euler_deg,
            rotation: euler::from_euler_xyz(a, b, g),
            ring_frames: euler_rate::ring_frames(a, b, g),
            ring_axes: euler_rate::ring_axes(a, b),
            svd: EulerRateSvd::new(a, b),
            outer_inner_axis_angle_deg: euler_rate::outer_inner_axis_angle(b).to_degrees(),
            locked: b.cos().abs() < GIMBAL_LOCK_TOLERANCE,
        }
    }

    /// How close to the lock, in [0, 1]: 0 at or beyond [`NEAR_LOCK_DEG`] between the outer and
    /// inner axes, 1 at the lock (linear in the angle between).
    pub fn lock_closeness(&self) -> f64 {
        (1.0 - self.outer_inner_axis_angle_deg / NEAR_LOCK_DEG).clamp(0.0, 1.0)
    }
}

/// The lost degree of freedom at one frame: two ghost bodies and the compensated move.
#[derive(Clone, Debug, PartialEq)]
pub struct Ghosts {
    pub delta_deg: f64,
    /// R(alpha + delta, beta, gamma): the outer ring turned by delta (about world x).
    pub alpha_turned: Rotation3<f64>,
    /// R(alpha, beta, gamma + s delta), s = -[`euler_rate::compensating_gamma_sign`]: the inner
    /// ring turned by delta, the way that matches the outer ring's turn at the lock.
    pub gamma_turned: Rotation3<f64>,
    /// The triple of `gamma_turned`, degrees.
    pub gamma_turned_euler_deg: [f64; 3],
    /// The geodesic angle between the two ghosts, degrees: 0 at the lock.
    pub apart_deg: f64,
    /// (alpha + delta, beta, gamma - s delta): both rings turned, opposite ways.
    pub compensated_euler_deg: [f64; 3],
    /// How far the compensated triple moves the body from R, degrees: 0 at the lock.
    pub compensated_moves_deg: f64,
}

impl Ghosts {
    /// The ghosts of `state` for a change of `delta_deg` degrees.
    pub fn new(state: &GimbalState, delta_deg: f64) -> Self {
        let [a, b, g] = state.euler_deg;
        let s = -euler_rate::compensating_gamma_sign(b.to_radians());
        let alpha_turned = euler::from_euler_xyz_degrees(a + delta_deg, b, g);
        let gamma_turned_euler_deg = [a, b, g + s * delta_deg];
        let gamma_turned = euler::from_euler_xyz_degrees(a, b, g + s * delta_deg);
        let compensated_euler_deg = [a + delta_deg, b, g - s * delta_deg];
        let [ca, cb, cg] = compensated_euler_deg;
        Ghosts {
            delta_deg,
            apart_deg: geodesic(&alpha_turned, &gamma_turned).to_degrees(),
            compensated_moves_deg: geodesic(&euler::from_euler_xyz_degrees(ca, cb, cg), &state.rotation)
                .to_degrees(),
            alpha_turned,
            gamma_turned,
            gamma_turned_euler_deg,
            compensated_euler_deg,
        }
    }
}

/// The topology example at one l: the linear Euler path and the geodesic between its ends.
#[derive(Clone, Debug, PartialEq)]
pub struct TopologyState {
    /// alpha of the linear Euler path, degrees: from 170 down to -170 through 0.
    pub euler_alpha_deg: f64,
    pub euler_rotation: Rotation3<f64>,
    pub geodesic_rotation: Rotation3<f64>,
    /// The angle each has turned since l = 0, degrees (340 l and 20 l).
    pub euler_turned_deg: f64,
    pub geodesic_turned_deg: f64,
}

/// One plot sample: l, the triple and E's singular values.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DenseSample {
    pub lambda: f64,
    pub euler_deg: [f64; 3],
    pub singular_values: [f64; 3],
}

/// Everything one frame shows.
#[derive(Clone, Debug, PartialEq)]
pub struct GimbalFrame {
    pub index: usize,
    pub lambda: f64,
    pub gimbal: GimbalState,
    pub ghosts: Ghosts,
    pub topology: TopologyState,
}

/// The gimbal animation: the path of Euler angles from `from` to `to` in `frame_count` frames.
#[derive(Clone, Debug)]
pub struct GimbalScene {
    pub from: EulerEnd,
    pub to: EulerEnd,
    pub frame_count: usize,
    /// The plots' samples, in increasing l, with every lock crossing included exactly.
    pub dense: Vec<DenseSample>,
    topology: Interpolation,
}

impl GimbalScene {
    /// The path from `from` (l = 0) to `to` (l = 1), `frame_count` frames (at least 1).
    pub fn new(from: EulerEnd, to: EulerEnd, frame_count: usize) -> Self {
        let mut lambdas: Vec<f64> = (0..=DENSE_SAMPLES)
            .map(|k| k as f64 / DENSE_SAMPLES as f64)
            .collect();
        lambdas.extend(lock_crossings(from.euler_deg[1], to.euler_deg[1]));
        lambdas.sort_by(f64::total_cmp);
        lambdas.dedup();
        let dense = lambdas
            .into_iter()
            .map(|lambda| {
                let euler_deg = blend(&from.euler_deg, &to.euler_deg, lambda);
                let [a, b, _] = euler_deg.map(f64::to_radians);
                DenseSample {
                    lambda,
                    euler_deg,
                    singular_values: EulerRateSvd::new(a, b).singular_values,
                }
            })
            .collect();
        let [t1, t2] =
            [TOPOLOGY_FROM_DEG, TOPOLOGY_TO_DEG].map(|e| euler::from_euler_xyz_degrees(e[0], e[1], e[2]));
        GimbalScene {
            from,
            to,
            frame_count: frame_count.max(1),
            dense,
            topology: Interpolation::new(Method::Slerp, t1, t2),
        }
    }

    /// The triple at l, degrees: (1 - l) e1 + l e2.
    pub fn euler_at(&self, lambda: f64) -> [f64; 3] {
        blend(&self.from.euler_deg, &self.to.euler_deg, lambda)
    }

    /// The state of frame `index`.
    pub fn frame(&self, index: usize) -> GimbalFrame {
        let lambda = frame_lambda(index, self.frame_count);
        let gimbal = GimbalState::new(self.euler_at(lambda));
        let ghosts = Ghosts::new(&gimbal, GHOST_DELTA_DEG);
        GimbalFrame {
            index,
            lambda,
            ghosts,
            gimbal,
            topology: self.topology_at(lambda),
        }
    }

    /// The topology example at l.
    pub fn topology_at(&self, lambda: f64) -> TopologyState {
        let e = blend(&TOPOLOGY_FROM_DEG, &TOPOLOGY_TO_DEG, lambda);
        TopologyState {
            euler_alpha_deg: e[0],
            euler_rotation: euler::from_euler_xyz_degrees(e[0], e[1], e[2]),
            geodesic_rotation: self.topology.at(lambda),
            euler_turned_deg: (e[0] - TOPOLOGY_FROM_DEG[0]).abs(),
            geodesic_turned_deg: lambda * self.topology.geodesic_angle().to_degrees(),
        }
    }

    /// The geodesic angle between the path's end rotations, degrees.
    pub fn geodesic_angle_deg(&self) -> f64 {
        geodesic(&self.from.rotation(), &self.to.rotation()).to_degrees()
    }

    /// The angle the body turns along the linear Euler path, degrees: the integral over l of
    /// |omega| = |E(l) (e2 - e1)| ([`euler_rate::angular_speed`]) by Simpson's rule on 2048
    /// intervals (the integrand is smooth wherever omega is not 0).
    pub fn euler_path_turned_deg(&self) -> f64 {
        let rates = Vector3::from(self.to.euler_deg) - Vector3::from(self.from.euler_deg);
        let rates = rates.map(f64::to_radians);
        let speed = |l: f64| euler_rate::angular_speed(self.euler_at(l)[1].to_radians(), &rates);
        let n = 2048;
        let h = 1.0 / n as f64;
        let sum: f64 = (0..=n)
            .map(|k| {
                let weight = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                weight * speed(k as f64 * h)
            })
            .sum();
        (sum * h / 3.0).to_degrees()
    }

    /// The frames drawn at the lock.
    pub fn lock_frames(&self) -> Vec<usize> {
        (0..self.frame_count)
            .filter(|&i| GimbalState::new(self.euler_at(frame_lambda(i, self.frame_count))).locked)
            .collect()
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> GimbalManifest {
        let triples = ONE_ROTATION_TRIPLES.map(|e| euler::from_euler_xyz_degrees(e[0], e[1], e[2]));
        let spread = triples
            .iter()
            .flat_map(|a| triples.iter().map(move |b| geodesic(a, b)))
            .fold(0.0, f64::max);
        let end = |e: &EulerEnd| EndEntry {
            euler_deg: e.euler_deg,
            rotation: row_major(&e.rotation()),
            converted_from: e.converted_from.clone(),
        };
        let topology_end = self.topology_at(1.0);
        GimbalManifest {
            mode: "gimbal",
            width: size.0,
            height: size.1,
            convention: "R = Rx(alpha) Ry(beta) Rz(gamma), intrinsic X-Y-Z (SciPy \"XYZ\"), degrees",
            from: end(&self.from),
            to: end(&self.to),
            geodesic_angle_deg: self.geodesic_angle_deg(),
            euler_path_turned_deg: self.euler_path_turned_deg(),
            lock_frames: self.lock_frames(),
            ghost_delta_deg: GHOST_DELTA_DEG,
            one_rotation_triples: TriplesEntry {
                triples_deg: ONE_ROTATION_TRIPLES,
                rotations: triples.map(|r| row_major(&r)),
                largest_pairwise_angle_deg: spread.to_degrees(),
            },
            topology: TopologyEntry {
                from_deg: TOPOLOGY_FROM_DEG,
                to_deg: TOPOLOGY_TO_DEG,
                geodesic_angle_deg: topology_end.geodesic_turned_deg,
                euler_path_turned_deg: topology_end.euler_turned_deg,
            },
            frames: (0..self.frame_count)
                .map(|i| frame_entry(&self.frame(i)))
                .collect(),
        }
    }
}

/// (1 - l) a + l b, per angle.
fn blend(a: &[f64; 3], b: &[f64; 3], lambda: f64) -> [f64; 3] {
    std::array::from_fn(|i| (1.0 - lambda) * a[i] + lambda * b[i])
}

/// The l in (0, 1) at which beta = (1 - l) beta1 + l beta2 (degrees) crosses 90 + 180 k.
fn lock_crossings(beta1: f64, beta2: f64) -> Vec<f64> {
    let (lo, hi) = (beta1.min(beta2), beta1.max(beta2));
    if hi - lo < 1e-12 {
        return Vec::new();
    }
    let first = ((lo - 90.0) / 180.0).ceil() as i64;
    let last = ((hi - 90.0) / 180.0).floor() as i64;
    (first..=last)
        .map(|k| (90.0 + 180.0 * k as f64 - beta1) / (beta2 - beta1))
        .filter(|l| (0.0..=1.0).contains(l))
        .collect()
}

fn frame_entry(f: &GimbalFrame) -> FrameEntry {
    let g = &f.gimbal;
    let rows = |v: &Vector3<f64>| [v[0], v[1], v[2]];
    FrameEntry {
        index: f.index,
        lambda: f.lambda,
        euler_deg: g.euler_deg,
        rotation: row_major(&g.rotation),
        euler_rate_singular_values: g.svd.singular_values,
        ring_axes: RingAxes {
            outer: rows(&g.ring_axes[0]),
            middle: rows(&g.ring_axes[1]),
            inner: rows(&g.ring_axes[2]),
        },
        euler_rate_map: matrix_row_major(&nalgebra::Matrix3::from_columns(&g.ring_axes)),
        slowest_euler_rate: rows(&g.svd.slowest_rate()),
        outer_inner_axis_angle_deg: g.outer_inner_axis_angle_deg,
        gimbal_locked: g.locked,
        ghosts: GhostEntry {
            alpha_turned: row_major(&f.ghosts.alpha_turned),
            gamma_turned: row_major(&f.ghosts.gamma_turned),
            gamma_turned_euler_deg: f.ghosts.gamma_turned_euler_deg,
            apart_deg: f.ghosts.apart_deg,
            compensated_euler_deg: f.ghosts.compensated_euler_deg,
            compensated_moves_deg: f.ghosts.compensated_moves_deg,
        },
        topology: TopologyFrameEntry {
            euler_alpha_deg: f.topology.euler_alpha_deg,
            euler_turned_deg: f.topology.euler_turned_deg,
            geodesic_turned_deg: f.topology.geodesic_turned_deg,
            euler_rotation: row_major(&f.topology.euler_rotation),
            geodesic_rotation: row_major(&f.topology.geodesic_rotation),
        },
    }
}

/// manifest.json of `gimbal`.
#[derive(Serialize, Debug)]
pub struct GimbalManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub convention: &'static str,
    pub from: EndEntry,
    pub to: EndEntry,
    /// The geodesic angle between the end rotations, degrees.
    pub geodesic_angle_deg: f64,
    /// The angle the body turns along the linear Euler path, degrees.
    pub euler_path_turned_deg: f64,
    /// Indices of the frames at gimbal lock (beta = +-90 deg to rounding).
    pub lock_frames: Vec<usize>,
    pub ghost_delta_deg: f64,
    pub one_rotation_triples: TriplesEntry,
    pub topology: TopologyEntry,
    pub frames: Vec<FrameEntry>,
}

/// An end of the path.
#[derive(Serialize, Debug)]
pub struct EndEntry {
    pub euler_deg: [f64; 3],
    pub rotation: [[f64; 3]; 3],
    /// The ROT as given when it was not `euler:` (converted to the canonical triple).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub converted_from: Option<String>,
}

/// The lecture's triples of one rotation.
#[derive(Serialize, Debug)]
pub struct TriplesEntry {
    pub triples_deg: [[f64; 3]; 3],
    pub rotations: [[[f64; 3]; 3]; 3],
    pub largest_pairwise_angle_deg: f64,
}

/// The topology example.
#[derive(Serialize, Debug)]
pub struct TopologyEntry {
    pub from_deg: [f64; 3],
    pub to_deg: [f64; 3],
    pub geodesic_angle_deg: f64,
    pub euler_path_turned_deg: f64,
}

/// One frame of the manifest.
#[derive(Serialize, Debug)]
pub struct FrameEntry {
    pub index: usize,
    pub lambda: f64,
    /// [alpha, beta, gamma], degrees.
    pub euler_deg: [f64; 3],
    pub rotation: [[f64; 3]; 3],
    /// E's singular values, descending.
    pub euler_rate_singular_values: [f64; 3],
    pub ring_axes: RingAxes,
    /// E, row-major (its columns are the ring axes).
    pub euler_rate_map: [[f64; 3]; 3],
    /// The unit Euler-rate direction (alphadot, betadot, gammadot) that turns the body slowest.
    pub slowest_euler_rate: [f64; 3],
    pub outer_inner_axis_angle_deg: f64,
    pub gimbal_locked: bool,
    pub ghosts: GhostEntry,
    pub topology: TopologyFrameEntry,
}

/// The rings' rotation axes, world unit vectors.
#[derive(Serialize, Debug)]
pub struct RingAxes {
    pub outer: [f64; 3],
    pub middle: [f64; 3],
    pub inner: [f64; 3],
}

/// The ghosts of one frame.
#[derive(Serialize, Debug)]
pub struct GhostEntry {
    pub alpha_turned: [[f64; 3]; 3],
    pub gamma_turned: [[f64; 3]; 3],
    pub gamma_turned_euler_deg: [f64; 3],
    pub apart_deg: f64,
    pub compensated_euler_deg: [f64; 3],
    pub compensated_moves_deg: f64,
}

/// The topology example at one frame.
#[derive(Serialize, Debug)]
pub struct TopologyFrameEntry {
    pub euler_alpha_deg: f64,
    pub euler_turned_deg: f64,
    pub geodesic_turned_deg: f64,
    pub euler_rotation: [[f64; 3]; 3],
    pub geodesic_rotation: [[f64; 3]; 3],
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lock_crossings_are_where_beta_is_an_odd_multiple_of_90() {
        assert_eq!(lock_crossings(0.0, 180.0), vec![0.5]);
        assert_eq!(lock_crossings(-100.0, 100.0), vec![0.05, 0.95]);
        assert!(lock_crossings(0.0, 80.0).is_empty());
        assert!(lock_crossings(30.0, 30.0).is_empty());
        assert_eq!(lock_crossings(90.0, 0.0), vec![0.0]);
    }
}
