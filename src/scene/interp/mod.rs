//! The interpolation comparison: every chosen method's curve R(l) between two rotations,
//! sampled per frame and densely (for trails and plot curves), with the numbers each frame
//! shows: angular speed, deviation from the geodesic, the unprojected matrix's determinant,
//! and for winding the passes through R1 and R2.

use super::{frame_lambda, matrix_row_major, row_major};
use crate::so3::interp::{Interpolation, Method};
use crate::so3::metrics::geodesic;
use nalgebra::{Rotation3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;

/// Samples of l in [0, 1] used for trails and plot curves (plus the current l itself).
pub const DENSE_SAMPLES: usize = 240;

/// One method's curve, precomputed.
#[derive(Clone, Debug)]
pub struct MethodCurve {
    pub method: Method,
    pub interpolation: Interpolation,
    /// R(l) at l = k / DENSE_SAMPLES, k = 0..=DENSE_SAMPLES.
    pub dense_rotations: Vec<Rotation3<f64>>,
    /// Angular speed (rad per unit l) at the same samples.
    pub dense_speed: Vec<f64>,
    /// Geodesic angle to SLERP(l) (rad) at the same samples.
    pub dense_deviation: Vec<f64>,
    /// Angle turned since l = 0 (rad): the trapezoid integral of the angular speed.
    pub dense_angle_turned: Vec<f64>,
    /// Geodesic angle (rad) from R(l) to R1 and to R2 at the same samples.
    pub dense_distance_to_ends: [Vec<f64>; 2],
}

/// What one method shows at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct MethodState {
    pub rotation: Rotation3<f64>,
    pub angular_speed: f64,
    pub deviation: f64,
    /// Matrix interpolation only: determinant of (1 - l) R1 + l R2 before projection.
    pub unprojected_determinant: Option<f64>,
    /// Winding only: passes completed through R1 and through R2.
    pub passes: Option<(u32, u32)>,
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
}

impl InterpScene {
    /// Precomputes every method's curve between `from` (l = 0) and `to` (l = 1).
    pub fn new(from: Rotation3<f64>, to: Rotation3<f64>, methods: &[Method], frame_count: usize) -> Self {
        let curves = methods
            .iter()
            .map(|&method| {
                let interpolation = Interpolation::new(method, from, to);
                let ls = (0..=DENSE_SAMPLES).map(|k| k as f64 / DENSE_SAMPLES as f64);
                let dense_rotations: Vec<Rotation3<f64>> = ls.clone().map(|l| interpolation.at(l)).collect();
                let dense_speed: Vec<f64> = ls.clone().map(|l| interpolation.angular_speed(l)).collect();
                let step = 1.0 / DENSE_SAMPLES as f64;
                let dense_angle_turned = std::iter::once(0.0)
                    .chain(dense_speed.windows(2).scan(0.0, |acc, w| {
                        *acc += 0.5 * (w[0] + w[1]) * step;
                        Some(*acc)
                    }))
                    .collect();
                let distance_to = |end: &Rotation3<f64>| -> Vec<f64> {
                    dense_rotations.iter().map(|r| geodesic(r, end)).collect()
                };
                MethodCurve {
                    method,
                    dense_deviation: ls.map(|l| interpolation.deviation_from_geodesic(l)).collect(),
                    dense_distance_to_ends: [distance_to(&from), distance_to(&to)],
                    dense_rotations,
                    dense_speed,
                    dense_angle_turned,
                    interpolation,
                }
            })
            .collect();
        InterpScene {
            from,
            to,
            frame_count,
            curves,
        }
    }

    /// The geodesic angle between the end rotations, in radians.
    pub fn geodesic_angle(&self) -> f64 {
        geodesic(&self.from, &self.to)
    }

    /// The state at frame `index`.
    pub fn frame(&self, index: usize) -> InterpFrame {
        let lambda = frame_lambda(index, self.frame_count);
        let methods = self
            .curves
            .iter()
            .map(|c| {
                let i = &c.interpolation;
                MethodState {
                    rotation: i.at(lambda),
                    angular_speed: i.angular_speed(lambda),
                    deviation: i.deviation_from_geodesic(lambda),
                    unprojected_determinant: i.matrix_blend(lambda).map(|b| b.determinant),
                    passes: matches!(c.method, Method::Winding { .. }).then(|| i.winding_passes(lambda)),
                }
            })
            .collect();
        InterpFrame { lambda, methods }
    }

    /// The trail of body axis `axis` (0 x, 1 y, 2 z) of curve `curve` up to `lambda`: the axis
    /// tips R(l) e_axis on the unit sphere for the dense samples below `lambda`, then R(lambda) e_axis.
    pub fn trail(&self, curve: usize, axis: usize, lambda: f64) -> Vec<Vector3<f64>> {
        let c = &self.curves[curve];
        let below = ((lambda * DENSE_SAMPLES as f64).ceil() as usize).min(DENSE_SAMPLES);
        let mut pts: Vec<Vector3<f64>> = c.dense_rotations[..below]
            .iter()
            .map(|r| r.matrix().column(axis).into_owned())
            .collect();
        pts.push(c.interpolation.at(lambda).matrix().column(axis).into_owned());
        pts
    }

    /// Everything drawn, as the manifest stores it.
    pub fn manifest(&self, mode: &'static str, size: (u32, u32)) -> InterpManifest {
        let frames: Vec<(InterpFrame, usize)> = (0..self.frame_count).map(|i| (self.frame(i), i)).collect();
        let name = |c: &MethodCurve| c.method.name().to_string();
        let per_method = |get: &dyn Fn(&MethodState) -> f64| -> BTreeMap<String, Vec<f64>> {
            self.curves
                .iter()
                .enumerate()
                .map(|(m, c)| (name(c), frames.iter().map(|(f, _)| get(&f.methods[m])).collect()))
                .collect()
        };
        InterpManifest {
            mode,
            width: size.0,
            height: size.1,
            from: row_major(&self.from),
            to: row_major(&self.to),
            geodesic_angle: self.geodesic_angle(),
            methods: self.curves.iter().map(name).collect(),
            angular_speed: per_method(&|s| s.angular_speed),
            deviation_from_geodesic: per_method(&|s| s.deviation),
            frames: frames
                .iter()
                .map(|(f, index)| FrameEntry {
                    index: *index,
                    lambda: f.lambda,
                    rotations: self
                        .curves
                        .iter()
                        .zip(&f.methods)
                        .map(|(c, s)| (name(c), row_major(&s.rotation)))
                        .collect(),
                    angular_speed: self
                        .curves
                        .iter()
                        .zip(&f.methods)
                        .map(|(c, s)| (name(c), s.angular_speed))
                        .collect(),
                    matrix_before_projection: self.curves.iter().find_map(|c| {
                        c.interpolation.matrix_blend(f.lambda).map(|b| MatrixEntry {
                            matrix: matrix_row_major(&b.matrix),
                            determinant: b.determinant,
                            singular_values: [
                                b.singular_values[0],
                                b.singular_values[1],
                                b.singular_values[2],
                            ],
                        })
                    }),
                    passes: f.methods.iter().find_map(|s| s.passes).map(|(r1, r2)| Passes {
                        through_from: r1,
                        through_to: r2,
                    }),
                })
                .collect(),
        }
    }
}

/// manifest.json of `interp` and `winding`.
#[derive(Serialize, Debug)]
pub struct InterpManifest {
    pub mode: &'static str,
    pub width: u32,
    pub height: u32,
    pub from: [[f64; 3]; 3],
    pub to: [[f64; 3]; 3],
    /// Geodesic angle between `from` and `to`, radians.
    pub geodesic_angle: f64,
    pub methods: Vec<String>,
    /// Per method, the angular speed (rad per unit l) at every frame.
    pub angular_speed: BTreeMap<String, Vec<f64>>,
    /// Per method, the geodesic angle (rad) to SLERP at every frame.
    pub deviation_from_geodesic: BTreeMap<String, Vec<f64>>,
    pub frames: Vec<FrameEntry>,
}

/// One frame of the manifest.
#[derive(Serialize, Debug)]
pub struct FrameEntry {
    pub index: usize,
    pub lambda: f64,
    /// Per method, R(l) as a row-major 3x3 array.
    pub rotations: BTreeMap<String, [[f64; 3]; 3]>,
    pub angular_speed: BTreeMap<String, f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub matrix_before_projection: Option<MatrixEntry>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passes: Option<Passes>,
}

/// The matrix interpolation's blend (1 - l) R1 + l R2 before projection.
#[derive(Serialize, Debug)]
pub struct MatrixEntry {
    pub matrix: [[f64; 3]; 3],
    pub determinant: f64,
    pub singular_values: [f64; 3],
}

/// Winding: passes completed through R1 (`from`) and R2 (`to`).
#[derive(Serialize, Debug)]
pub struct Passes {
    pub through_from: u32,
    pub through_to: u32,
}
