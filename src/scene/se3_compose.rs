//! Composition of the lecture's twists, frame by frame: e^xi1 e^xi2 p against e^xi2 e^xi1 p.
//!
//! The lecture composes rigid motions as e^xi1 e^xi2 p, "with xi2 expressed in the frame induced by
//! xi1": first xi1 carries the world frame to F1 = e^xi1, then xi2 acts in F1's local coordinates,
//! so the point ends at F1 (e^xi2 p). The other order carries the world frame to F2 = e^xi2 first
//! and ends at e^xi2 e^xi1 p, in general elsewhere. Each order is animated in two stages of equal
//! length: the first twist grows, A(l) = e^(l xi_a) (the lecture's [e^(l omega^) l t; 0 1]), then the
//! second acts in the first's frame, e^xi_a e^(l xi_b); the point p rides on the moving frame.

use super::frame_lambda;
use super::se3::pose_row_major;
use crate::se3::Twist;
use nalgebra::{Isometry3, Point3};
use serde::Serialize;

/// Samples of each stage's l for the trails.
pub const STAGE_SAMPLES: usize = 120;

/// One of the two orders of composition.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// e^xi1 e^xi2: xi1 first (from the world), then xi2 in xi1's frame.
    Xi1Xi2,
    /// e^xi2 e^xi1: xi2 first, then xi1 in xi2's frame.
    Xi2Xi1,
}

impl Order {
    pub const BOTH: [Order; 2] = [Order::Xi1Xi2, Order::Xi2Xi1];
}

/// Where one order is at one moment: which stage, its l, the moving frame and the point on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OrderState {
    /// 1 while the first twist grows, 2 while the second acts in the first's frame.
    pub stage: u8,
    /// The stage's own l in [0, 1].
    pub lambda: f64,
    /// The moving frame: e^(l xi_a) in stage 1, e^xi_a e^(l xi_b) in stage 2.
    pub frame: Isometry3<f64>,
    /// p carried by the frame.
    pub point: Point3<f64>,
}

/// The composition animation of `xi1`, `xi2` acting on `point`.
#[derive(Clone, Debug)]
pub struct ComposeScene {
    pub xi1: Twist,
    pub xi2: Twist,
    pub point: Point3<f64>,
    pub frame_count: usize,
}

impl ComposeScene {
    /// `frame_count` frames (at least 1): the first half stage 1, the rest stage 2.
    pub fn new(xi1: Twist, xi2: Twist, point: Point3<f64>, frame_count: usize) -> Self {
        ComposeScene {
            xi1,
            xi2,
            point,
            frame_count: frame_count.max(1),
        }
    }

    /// (first, second) twist of `order`.
    pub fn twists(&self, order: Order) -> (Twist, Twist) {
        match order {
            Order::Xi1Xi2 => (self.xi1, self.xi2),
            Order::Xi2Xi1 => (self.xi2, self.xi1),
        }
    }

    /// The composed transform of `order`: e^xi1 e^xi2 or e^xi2 e^xi1.
    pub fn composed(&self, order: Order) -> Isometry3<f64> {
        let (a, b) = self.twists(order);
        a.lecture_transform() * b.lecture_transform()
    }

    /// `order` at a moment `t` in [0, 2]: stage 1 for t < 1 (l = t), stage 2 after (l = t - 1).
    pub fn state(&self, order: Order, t: f64) -> OrderState {
        let (a, b) = self.twists(order);
        let scaled = |xi: &Twist, l: f64| Twist::new(xi.omega * l, xi.t * l).lecture_transform();
        let (stage, lambda, frame) = if t < 1.0 {
            (1, t, scaled(&a, t))
        } else {
            let l = (t - 1.0).min(1.0);
            (2, l, a.lecture_transform() * scaled(&b, l))
        };
        OrderState {
            stage,
            lambda,
            frame,
            point: frame * self.point,
        }
    }

    /// The moment of frame `index`: evenly from 0 to 2, both ends included.
    pub fn moment(&self, index: usize) -> f64 {
        2.0 * frame_lambda(index, self.frame_count)
    }

    /// The point's trail of `order` over the moments in [0, `upto`].
    pub fn trail(&self, order: Order, upto: f64) -> Vec<Point3<f64>> {
        let n = 2 * STAGE_SAMPLES;
        (0..=n)
            .map(|k| 2.0 * k as f64 / n as f64)
            .filter(|t| *t <= upto)
            .chain(std::iter::once(upto))
            .map(|t| self.state(order, t).point)
            .collect()
    }

    /// The four points of the lecture's picture.
    pub fn points(&self) -> ComposePoints {
        let (e1, e2) = (self.xi1.lecture_transform(), self.xi2.lecture_transform());
        ComposePoints {
            p: self.point,
            xi2_p: e2 * self.point,
            xi1_xi2_p: e1 * (e2 * self.point),
            xi2_xi1_p: e2 * (e1 * self.point),
        }
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, size: (u32, u32)) -> ComposeManifest {
        let pts = self.points();
        let arr = |p: &Point3<f64>| -> [f64; 3] { p.coords.into() };
        let frame = |i: usize| {
            let t = self.moment(i);
            let entry = |o: Order| {
                let s = self.state(o, t);
                OrderFrameEntry {
                    stage: s.stage,
                    lambda: s.lambda,
                    frame: pose_row_major(&s.frame),
                    point: arr(&s.point),
                }
            };
            ComposeFrameEntry {
                index: i,
                xi1_xi2: entry(Order::Xi1Xi2),
                xi2_xi1: entry(Order::Xi2Xi1),
            }
        };
        ComposeManifest {
            mode: "se3-compose",
            width: size.0,
            height: size.1,
            convention: "twists (omega, t) in the lecture's parametrisation [e^omega^ t; 0 1]; \
                         e^xi1 e^xi2 p: xi2 expressed in the frame induced by xi1",
            xi1: [self.xi1.omega.as_slice(), self.xi1.t.as_slice()].concat(),
            xi2: [self.xi2.omega.as_slice(), self.xi2.t.as_slice()].concat(),
            transforms: Transforms {
                xi1: pose_row_major(&self.xi1.lecture_transform()),
                xi2: pose_row_major(&self.xi2.lecture_transform()),
                xi1_xi2: pose_row_major(&self.composed(Order::Xi1Xi2)),
                xi2_xi1: pose_row_major(&self.composed(Order::Xi2Xi1)),
            },
            points: PointsEntry {
                p: arr(&pts.p),
                xi2_p: arr(&pts.xi2_p),
                xi1_xi2_p: arr(&pts.xi1_xi2_p),
                xi2_xi1_p: arr(&pts.xi2_xi1_p),
            },
            orders_apart: (pts.xi1_xi2_p - pts.xi2_xi1_p).norm(),
            frames: (0..self.frame_count).map(frame).collect(),
        }
    }
}

/// p, e^xi2 p, e^xi1 e^xi2 p and e^xi2 e^xi1 p.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ComposePoints {
    pub p: Point3<f64>,
    pub xi2_p: Point3<f64>,
    pub xi1_xi2_p: Point3<f64>,
    pub xi2_xi1_p: Point3<f64>,
}

/// manifest.json of `se3 --compose`.
#[derive(Serialize)]
pub struct ComposeManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub convention: &'static str,
    /// (wx, wy, wz, tx, ty, tz).
    pub xi1: Vec<f64>,
    pub xi2: Vec<f64>,
    pub transforms: Transforms,
    pub points: PointsEntry,
    /// |e^xi1 e^xi2 p - e^xi2 e^xi1 p|.
    pub orders_apart: f64,
    pub frames: Vec<ComposeFrameEntry>,
}

/// The four transforms, 4x4 row-major.
#[derive(Serialize)]
pub struct Transforms {
    pub xi1: [[f64; 4]; 4],
    pub xi2: [[f64; 4]; 4],
    pub xi1_xi2: [[f64; 4]; 4],
    pub xi2_xi1: [[f64; 4]; 4],
}

#[derive(Serialize)]
pub struct PointsEntry {
    pub p: [f64; 3],
    pub xi2_p: [f64; 3],
    pub xi1_xi2_p: [f64; 3],
    pub xi2_xi1_p: [f64; 3],
}

#[derive(Serialize)]
pub struct OrderFrameEntry {
    pub stage: u8,
    pub lambda: f64,
    pub frame: [[f64; 4]; 4],
    pub point: [f64; 3],
}

#[derive(Serialize)]
pub struct ComposeFrameEntry {
    pub index: usize,
    pub xi1_xi2: OrderFrameEntry,
    pub xi2_xi1: OrderFrameEntry,
}
