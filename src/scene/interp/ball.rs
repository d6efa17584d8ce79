//! Paths in the angle-axis ball, the lecture's picture of SO(3): every rotation is a point w =
//! log R with |w| <= pi, and antipodal points of the surface (w and -w with |w| = pi, the half
//! turns about n and -n) are one rotation. A continuous path whose angle reaches pi leaves
//! through the surface and re-enters at the opposite point; its principal log jumps there by
//! about 2 pi. This module finds those crossings and cuts a path into strokes at them.

use super::dense::Sample;
use crate::so3::interp::Interpolation;
use crate::so3::maps::log;
use nalgebra::Vector3;
use serde::Serialize;
use std::f64::consts::PI;

/// Where a path passes through the surface of the ball.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SurfaceCrossing {
    /// l at the crossing (to about 1e-15).
    pub lambda: f64,
    /// The point where the path leaves, |exit| = pi; it re-enters at -exit.
    pub exit: [f64; 3],
}

/// One stroke of a path in the ball: a continuous run of log R(l) between surface crossings
/// and jumps.
#[derive(Clone, Debug, PartialEq)]
pub struct BallStroke {
    pub points: Vec<Vector3<f64>>,
    /// The stroke starts where the path re-entered through the surface (its first point).
    pub enters_through_surface: bool,
    /// The stroke ends where the path leaves through the surface (its last point).
    pub leaves_through_surface: bool,
}

/// Whether the principal logs `a`, `b` of two nearby samples lie on opposite sides of the
/// surface: they are nearly antipodal (|a - b| > pi, impossible for a short continuous step).
fn wraps(a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
    (a - b).norm() > PI
}

/// The surface crossings of a curve, from its dense samples: each wrapping pair of consecutive
/// samples of one piece is bisected (60 halvings) to the l where the log flips.
pub fn surface_crossings(interpolation: &Interpolation, samples: &[Sample]) -> Vec<SurfaceCrossing> {
    samples
        .windows(2)
        .filter(|w| w[0].piece == w[1].piece && wraps(&w[0].ball, &w[1].ball))
        .map(|w| {
            let side = w[0].ball;
            let (mut lo, mut hi) = (w[0].lambda, w[1].lambda);
            let mut lo_ball = side;
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let ball = log(&interpolation.at(mid));
                if wraps(&ball, &lo_ball) {
                    hi = mid;
                } else {
                    lo = mid;
                    lo_ball = ball;
                }
            }
            let exit = lo_ball * (PI / lo_ball.norm().max(f64::MIN_POSITIVE));
            SurfaceCrossing {
                lambda: lo,
                exit: [exit.x, exit.y, exit.z],
            }
        })
        .collect()
}

/// The strokes of the path log R(l') for l' <= `lambda`, from the dense samples, ending at the
/// point `current` = log R(lambda) (its piece `current_piece`): cut at every jump (a new piece)
/// and every surface crossing (the stroke ends at the exit point, the next starts at the
/// opposite point).
pub fn strokes(
    samples: &[Sample],
    crossings: &[SurfaceCrossing],
    lambda: f64,
    current: Vector3<f64>,
    current_piece: usize,
) -> Vec<BallStroke> {
    let mut out: Vec<BallStroke> = vec![BallStroke {
        points: Vec::new(),
        enters_through_surface: false,
        leaves_through_surface: false,
    }];
    let mut piece = 0;
    let mut crossing = crossings.iter().peekable();
    let points = samples
        .iter()
        .take_while(|s| s.lambda < lambda)
        .map(|s| (s.lambda, s.piece, s.ball))
        .chain(std::iter::once((lambda, current_piece, current)));
    for (l, p, point) in points {
        while let Some(c) = crossing.next_if(|c| c.lambda < l) {
            let exit = Vector3::from(c.exit);
            let last = out.last_mut().expect("at least one stroke");
            last.points.push(exit);
            last.leaves_through_surface = true;
            out.push(BallStroke {
                points: vec![-exit],
                enters_through_surface: true,
                leaves_through_surface: false,
            });
        }
        if p != piece {
            piece = p;
            out.push(BallStroke {
                points: Vec::new(),
                enters_through_surface: false,
                leaves_through_surface: false,
            });
        }
        let last = out.last_mut().expect("at least one stroke");
        // At |w| = pi the log's tie rule may pick the antipode of where the path is heading;
        // keep the representative next to the stroke (the same rotation).
        let point = match last.points.last() {
            Some(previous) if wraps(previous, &point) && point.norm() > PI - 1e-9 => -point,
            _ => point,
        };
        last.points.push(point);
    }
    out.retain(|s| !s.points.is_empty());
    out
}
