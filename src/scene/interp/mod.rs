//! The interpolation comparison: every chosen method's curve R(l) between two rotations,
//! sampled per frame and densely (for trails and plot curves), with the numbers each frame
//! shows. Three quantities tell a detour from a delay:
//!
//! | quantity | formula | says |
//! |---|---|---|
//! | distance to the geodesic | min over mu in [0, 1] of d_R(R(l), SLERP(mu)) | how far off SLERP's path (as a set) |
//! | SLERP lag | mu*(l) - l, mu* the nearest point's parameter | ahead of (> 0) or behind SLERP along it |
//! | distance to SLERP at the same l | d_R(R(l), SLERP(l)) | both mixed: off the path or early/late |
//!
//! In a winding animation the reference is the whole closed geodesic (the winding path runs
//! round it past R2). Also per frame: the angular speed (None at a jump), the matrix blend
//! before projection and whether its projection is unique, the Euler method's angles, the point
//! log R(l) in the angle-axis ball and a quaternion of R(l) continuous along the curve.
//!
//! | file | content |
//! |------|---------|
//! | [`dense`] | the adaptive dense samples of a curve, split at jumps |
//! | [`reference`] | the geodesic every method is measured against |
//! | [`ball`] | paths in the angle-axis ball: surface crossings, strokes |
//! | [`manifest`] | manifest.json of `interp` and `winding` |

pub mod ball;
pub mod dense;
pub mod manifest;
pub mod reference;

use super::frame_lambda;
use crate::so3::euler::to_euler_xyz;
use crate::so3::interp::{Interpolation, JUMP_WINDOW, Jump, MatrixBlend, Method};
use crate::so3::maps::log;
use crate::so3::metrics::geodesic;
use ball::{BallStroke, SurfaceCrossing};
use dense::Sample;
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use reference::Reference;

pub use manifest::InterpManifest;

/// The Euler triples the Euler method blends between, and whether each was typed by the user
/// (`euler:A,B,G`) or is the canonical triple of a rotation given in another form.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EulerEnds {
    /// (alpha, beta, gamma) of R1 and R2, radians.
    pub angles: [[f64; 3]; 2],
    /// Whether the triple of R1 (resp. R2) is the one typed.
    pub typed: [bool; 2],
}

/// One method's curve, precomputed.
#[derive(Clone, Debug)]
pub struct MethodCurve {
    pub method: Method,
    pub interpolation: Interpolation,
    /// Dense samples for trails and plots (adaptive in l; independent of the frame count).
    pub samples: Vec<Sample>,
    /// Where the curve jumps (the matrix blend at a half turn).
    pub jumps: Vec<Jump>,
    /// Where its path passes through the surface of the angle-axis ball.
    pub surface_crossings: Vec<SurfaceCrossing>,
}

impl MethodCurve {
    /// The continuous piece l lies in: the number of jumps before it.
    pub fn piece_at(&self, lambda: f64) -> usize {
        self.jumps.iter().filter(|j| j.lambda < lambda).count()
    }

    /// The jump at `lambda` if there is one (within [`JUMP_WINDOW`]).
    pub fn jump_at(&self, lambda: f64) -> Option<&Jump> {
        self.jumps
            .iter()
            .find(|j| (j.lambda - lambda).abs() <= JUMP_WINDOW)
    }
}

/// What one method shows at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodState {
    pub rotation: Rotation3<f64>,
    /// Angular speed, rad per unit l; None at a jump (not differentiable).
    pub angular_speed: Option<f64>,
    /// min over the reference geodesic of d_R(R(l), .), radians.
    pub distance_to_geodesic: f64,
    /// mu*(l) - l (ahead > 0); None when R1 = R2.
    pub slerp_lag: Option<f64>,
    /// d_R(R(l), SLERP(l)), radians.
    pub distance_to_slerp: f64,
    /// Matrix interpolation only: (1 - l) R1 + l R2 before projection.
    pub matrix_blend: Option<MatrixBlend>,
    /// Winding only: passes completed through R1 and through R2.
    pub passes: Option<(u32, u32)>,
    /// Euler interpolation only: (alpha, beta, gamma) at l, radians.
    pub euler_angles: Option<[f64; 3]>,
    /// log R(l), |w| <= pi.
    pub ball: Vector3<f64>,
    /// A unit quaternion of R(l), continuous along the curve.
    pub quaternion: UnitQuaternion<f64>,
    /// The jumps at or before l.
    pub jumps_so_far: Vec<Jump>,
}

/// The state of one frame: its l and every method's state, in method order.
#[derive(Clone, Debug, PartialEq)]
pub struct InterpFrame {
    pub lambda: f64,
    pub methods: Vec<MethodState>,
}

/// An interpolation comparison (or a winding animation: methods slerp and winding).
#[derive(Clone, Debug)]
pub struct InterpScene {
    pub from: Rotation3<f64>,
    pub to: Rotation3<f64>,
    pub frame_count: usize,
    pub curves: Vec<MethodCurve>,
    /// The geodesic distances and lags are measured against.
    pub reference: Reference,
    /// The Euler method's end triples (None without the Euler method).
    pub euler: Option<EulerEnds>,
}

impl InterpScene {
    /// Precomputes every method's curve between `from` (l = 0) and `to` (l = 1); the Euler
    /// method blends the canonical triples ([`to_euler_xyz`]).
    pub fn new(from: Rotation3<f64>, to: Rotation3<f64>, methods: &[Method], frame_count: usize) -> Self {
        Self::with_euler(from, to, [None, None], methods, frame_count)
    }

    /// As [`InterpScene::new`], with the Euler angles the user typed for either end (radians;
    /// R = Rx Ry Rz of them must be that end): the Euler method blends those exactly as typed,
    /// and the canonical triple for an end given in another form.
    pub fn with_euler(
        from: Rotation3<f64>,
        to: Rotation3<f64>,
        typed_euler: [Option<[f64; 3]>; 2],
        methods: &[Method],
        frame_count: usize,
    ) -> Self {
        let euler = methods.contains(&Method::Euler).then(|| EulerEnds {
            angles: [
                typed_euler[0].unwrap_or_else(|| to_euler_xyz(&from)),
                typed_euler[1].unwrap_or_else(|| to_euler_xyz(&to)),
            ],
            typed: typed_euler.map(|t| t.is_some()),
        });
        let interpolations: Vec<Interpolation> = methods
            .iter()
            .map(|&method| match (method, euler) {
                (Method::Euler, Some(e)) => Interpolation::euler_between(e.angles[0], e.angles[1]),
                _ => Interpolation::new(method, from, to),
            })
            .collect();
        let reference = interpolations
            .iter()
            .filter(|i| matches!(i.method(), Method::Winding { .. }))
            .find_map(Interpolation::closed_geodesic)
            .map_or_else(
                || Reference::Segment(crate::so3::Geodesic::segment(&from, &to)),
                Reference::Closed,
            );
        let curves = interpolations
            .into_iter()
            .map(|interpolation| {
                let jumps = interpolation.jumps();
                let grid = dense::grid(&interpolation, &jumps);
                let samples = dense::samples(&interpolation, &reference, &grid);
                MethodCurve {
                    method: interpolation.method(),
                    surface_crossings: ball::surface_crossings(&interpolation, &samples),
                    interpolation,
                    samples,
                    jumps,
                }
            })
            .collect();
        InterpScene {
            from,
            to,
            frame_count,
            curves,
            reference,
            euler,
        }
    }

    /// The geodesic angle between the end rotations, in radians.
    pub fn geodesic_angle(&self) -> f64 {
        geodesic(&self.from, &self.to)
    }

    /// Whether this is a winding animation (a method is [`Method::Winding`]).
    pub fn is_winding(&self) -> bool {
        self.curves
            .iter()
            .any(|c| matches!(c.method, Method::Winding { .. }))
    }

    /// The state of one curve at `lambda`.
    pub fn state(&self, curve: usize, lambda: f64) -> MethodState {
        let c = &self.curves[curve];
        let i = &c.interpolation;
        let rotation = i.at(lambda);
        let previous = c.samples.get(dense::last_at_or_below(&c.samples, lambda));
        let fit = self
            .reference
            .closest(&rotation, lambda, previous.map(|s| (s.lambda, s.slerp_lag)));
        MethodState {
            angular_speed: i.angular_speed(lambda),
            distance_to_geodesic: fit.distance,
            slerp_lag: fit.lag,
            distance_to_slerp: i.distance_to_slerp_at_same_lambda(lambda),
            matrix_blend: i.matrix_blend(lambda),
            passes: matches!(c.method, Method::Winding { .. }).then(|| i.winding_passes(lambda)),
            euler_angles: i.euler_angles_at(lambda),
            ball: log(&rotation),
            quaternion: i.quaternion_at(lambda),
            jumps_so_far: c
                .jumps
                .iter()
                .filter(|j| j.lambda <= lambda + JUMP_WINDOW)
                .copied()
                .collect(),
            rotation,
        }
    }

    /// The state at frame `index`.
    pub fn frame(&self, index: usize) -> InterpFrame {
        let lambda = frame_lambda(index, self.frame_count);
        InterpFrame {
            lambda,
            methods: (0..self.curves.len()).map(|c| self.state(c, lambda)).collect(),
        }
    }

    /// The trail of body axis `axis` (0 x, 1 y, 2 z) of curve `curve` up to `lambda`: the axis
    /// tips R(l) e_axis on the unit sphere at the dense samples below `lambda`, then at `lambda`
    /// itself, as one polyline per continuous piece (a jump starts a new one; the non-unique
    /// point at a jump is a polyline of its own).
    pub fn trail(&self, curve: usize, axis: usize, lambda: f64) -> Vec<Vec<Vector3<f64>>> {
        let c = &self.curves[curve];
        let tip = |r: &Rotation3<f64>| r.matrix().column(axis).into_owned();
        let mut pieces: Vec<Vec<Vector3<f64>>> = Vec::new();
        let mut piece = usize::MAX;
        for s in c.samples.iter().take_while(|s| s.lambda < lambda) {
            if s.piece != piece {
                pieces.push(Vec::new());
                piece = s.piece;
            }
            pieces.last_mut().expect("pushed above").push(tip(&s.rotation));
        }
        let current = tip(&c.interpolation.at(lambda));
        match pieces.last_mut() {
            Some(last) if c.jump_at(lambda).is_none() && c.piece_at(lambda) == piece => last.push(current),
            _ => pieces.push(vec![current]),
        }
        pieces
    }

    /// The turns completed by curve `curve` at its dense sample `s`: floor(angle turned / 2 pi)
    /// (to 1e-9 of a turn, so that a sample exactly at R1 again starts the next turn).
    fn turn_of(s: &Sample) -> usize {
        (s.angle_turned / std::f64::consts::TAU + 1e-9).floor().max(0.0) as usize
    }

    /// The number of turns curve `curve` begins over the whole animation (1 for a path shorter
    /// than a full turn; a winding path of angle theta + 2 pi n begins n + 1).
    pub fn turn_count(&self, curve: usize) -> usize {
        let c = &self.curves[curve];
        c.samples
            .iter()
            .filter(|s| s.lambda < 1.0)
            .map(Self::turn_of)
            .max()
            .map_or(1, |t| t + 1)
    }

    /// [`InterpScene::trail`] split into turns: each polyline with the turn j (0-based) its
    /// points belong to, a turn being the stretch between angles 2 pi j and 2 pi (j + 1) turned
    /// since R1 (each ends back at R1's tip). The point where one turn ends starts the next too,
    /// so the pieces join. A winding trail's later turns retrace the earlier ones on the sphere;
    /// these pieces let a drawing tell them apart.
    pub fn trail_by_turn(&self, curve: usize, axis: usize, lambda: f64) -> Vec<(usize, Vec<Vector3<f64>>)> {
        let c = &self.curves[curve];
        let tip = |r: &Rotation3<f64>| r.matrix().column(axis).into_owned();
        let mut out: Vec<(usize, usize, Vec<Vector3<f64>>)> = Vec::new();
        for s in c.samples.iter().take_while(|s| s.lambda < lambda) {
            let (turn, p) = (Self::turn_of(s), tip(&s.rotation));
            match out.last_mut() {
                Some((t, piece, points)) if *t == turn && *piece == s.piece => points.push(p),
                Some((_, piece, points)) if *piece == s.piece => {
                    points.push(p);
                    out.push((turn, s.piece, vec![p]));
                }
                _ => out.push((turn, s.piece, vec![p])),
            }
        }
        let current = tip(&c.interpolation.at(lambda));
        match out.last_mut() {
            Some((_, piece, points)) if c.jump_at(lambda).is_none() && c.piece_at(lambda) == *piece => {
                points.push(current)
            }
            _ => out.push((0, usize::MAX, vec![current])),
        }
        out.into_iter().map(|(turn, _, points)| (turn, points)).collect()
    }

    /// The strokes of curve `curve`'s path in the angle-axis ball up to `lambda`
    /// ([`ball::strokes`]).
    pub fn ball_path(&self, curve: usize, lambda: f64) -> Vec<BallStroke> {
        let c = &self.curves[curve];
        let current = log(&c.interpolation.at(lambda));
        let piece = if c.jump_at(lambda).is_some() {
            usize::MAX
        } else {
            c.piece_at(lambda)
        };
        ball::strokes(&c.samples, &c.surface_crossings, lambda, current, piece)
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, mode: &'static str, size: (u32, u32)) -> InterpManifest {
        manifest::build(self, mode, size)
    }
}
