//! manifest.json of `interp` and `winding`: the parameters and, per frame and per method, every
//! number the frame draws. Angles in radians unless the key ends in `_deg`.

use super::ball::SurfaceCrossing;
use super::{InterpFrame, InterpScene, MethodState};
use crate::scene::{matrix_row_major, row_major};
use crate::so3::interp::Jump;
use crate::so3::quat::wxyz;
use serde::Serialize;
use std::collections::BTreeMap;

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
    /// The views the frames draw (`--views`: sphere, ball, quaternion), set by the drawing;
    /// absent where no drawing was chosen.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub views: Option<Vec<&'static str>>,
    /// What `distance_to_geodesic` and `slerp_lag` are measured against: "segment" (SLERP's
    /// path from R1 to R2, mu in [0, 1]) or "closed" (the whole closed geodesic, winding).
    pub geodesic_reference: &'static str,
    /// The Euler method's end triples (degrees) and whether each was "typed" or is the
    /// "canonical" triple of a rotation given in another form.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub euler_from_deg: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub euler_to_deg: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub euler_angles: Option<EulerSource>,
    /// Per method, the angular speed (rad per unit l) at every frame; null at a jump.
    pub angular_speed: BTreeMap<String, Vec<Option<f64>>>,
    /// Per method, min over the reference geodesic of d_R(R(l), .) at every frame, radians.
    pub distance_to_geodesic: BTreeMap<String, Vec<f64>>,
    /// Per method, mu*(l) - l at every frame (ahead > 0); null when R1 = R2.
    pub slerp_lag: BTreeMap<String, Vec<Option<f64>>>,
    /// Per method, d_R(R(l), SLERP(l)) at every frame, radians.
    pub distance_to_slerp_at_same_lambda: BTreeMap<String, Vec<f64>>,
    /// Per method, where the curve jumps and by what angle (radians); empty lists for
    /// continuous curves.
    pub jumps: BTreeMap<String, Vec<JumpEntry>>,
    /// Per method, where its path log R(l) passes through the surface of the angle-axis ball.
    pub ball_surface_crossings: BTreeMap<String, Vec<SurfaceCrossing>>,
    pub frames: Vec<FrameEntry>,
}

/// Whether each Euler end triple was typed or is canonical.
#[derive(Serialize, Debug)]
pub struct EulerSource {
    pub from: &'static str,
    pub to: &'static str,
}

/// A jump of a curve.
#[derive(Serialize, Debug, Clone, Copy)]
pub struct JumpEntry {
    pub lambda: f64,
    /// d_R between the one-sided limits, radians.
    pub angle: f64,
}

impl From<&Jump> for JumpEntry {
    fn from(j: &Jump) -> Self {
        JumpEntry {
            lambda: j.lambda,
            angle: j.angle,
        }
    }
}

/// One frame of the manifest.
#[derive(Serialize, Debug)]
pub struct FrameEntry {
    pub index: usize,
    pub lambda: f64,
    /// Per method, R(l) as a row-major 3x3 array.
    pub rotations: BTreeMap<String, [[f64; 3]; 3]>,
    /// Per method, rad per unit l; null at a jump.
    pub angular_speed: BTreeMap<String, Option<f64>>,
    pub distance_to_geodesic: BTreeMap<String, f64>,
    pub slerp_lag: BTreeMap<String, Option<f64>>,
    pub distance_to_slerp_at_same_lambda: BTreeMap<String, f64>,
    /// Per method, log R(l) (radians, |w| <= pi): the point in the angle-axis ball.
    pub ball: BTreeMap<String, [f64; 3]>,
    /// Per method, (w, x, y, z) of R(l), the sign continuous along the path from R1's w >= 0.
    pub quaternion: BTreeMap<String, [f64; 4]>,
    /// The Euler method's (alpha, beta, gamma) at l, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub euler_deg: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub matrix_before_projection: Option<MatrixEntry>,
    /// Per method, the jumps in (previous frame's l, this l]: what happened between the frames.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub jumps_since_previous_frame: BTreeMap<String, Vec<JumpEntry>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub passes: Option<Passes>,
}

/// The matrix interpolation's blend (1 - l) R1 + l R2 before projection.
#[derive(Serialize, Debug)]
pub struct MatrixEntry {
    pub matrix: [[f64; 3]; 3],
    pub determinant: f64,
    pub singular_values: [f64; 3],
    /// Whether its nearest rotation is unique (false at a half turn, l = 1/2: rank 1).
    pub unique: bool,
}

/// Winding: passes completed through R1 (`from`) and R2 (`to`).
#[derive(Serialize, Debug)]
pub struct Passes {
    pub through_from: u32,
    pub through_to: u32,
}

fn degrees(angles: [f64; 3]) -> [f64; 3] {
    angles.map(f64::to_degrees)
}

/// The manifest of `scene`.
pub fn build(scene: &InterpScene, mode: &'static str, size: (u32, u32)) -> InterpManifest {
    let frames: Vec<InterpFrame> = (0..scene.frame_count).map(|i| scene.frame(i)).collect();
    let names: Vec<String> = scene.curves.iter().map(|c| c.method.name().to_string()).collect();
    let per_method = |get: &dyn Fn(&MethodState) -> f64| -> BTreeMap<String, Vec<f64>> {
        (names.iter().enumerate())
            .map(|(m, name)| (name.clone(), frames.iter().map(|f| get(&f.methods[m])).collect()))
            .collect()
    };
    let per_method_optional = |get: &dyn Fn(&MethodState) -> Option<f64>| {
        (names.iter().enumerate())
            .map(|(m, name)| (name.clone(), frames.iter().map(|f| get(&f.methods[m])).collect()))
            .collect::<BTreeMap<String, Vec<Option<f64>>>>()
    };
    let entries = frames
        .iter()
        .enumerate()
        .map(|(index, f)| {
            let previous_lambda = index.checked_sub(1).map(|p| frames[p].lambda);
            frame_entry(scene, &names, index, f, previous_lambda)
        })
        .collect();
    InterpManifest {
        mode,
        width: size.0,
        height: size.1,
        from: row_major(&scene.from),
        to: row_major(&scene.to),
        geodesic_angle: scene.geodesic_angle(),
        methods: names.clone(),
        views: None,
        geodesic_reference: scene.reference.name(),
        euler_from_deg: scene.euler.map(|e| degrees(e.angles[0])),
        euler_to_deg: scene.euler.map(|e| degrees(e.angles[1])),
        euler_angles: scene.euler.map(|e| {
            let source = |typed: bool| if typed { "typed" } else { "canonical" };
            EulerSource {
                from: source(e.typed[0]),
                to: source(e.typed[1]),
            }
        }),
        angular_speed: per_method_optional(&|s| s.angular_speed),
        distance_to_geodesic: per_method(&|s| s.distance_to_geodesic),
        slerp_lag: per_method_optional(&|s| s.slerp_lag),
        distance_to_slerp_at_same_lambda: per_method(&|s| s.distance_to_slerp),
        jumps: (scene.curves.iter().zip(&names))
            .map(|(c, name)| (name.clone(), c.jumps.iter().map(JumpEntry::from).collect()))
            .collect(),
        ball_surface_crossings: (scene.curves.iter().zip(&names))
            .map(|(c, name)| (name.clone(), c.surface_crossings.clone()))
            .collect(),
        frames: entries,
    }
}

fn frame_entry(
    scene: &InterpScene,
    names: &[String],
    index: usize,
    f: &InterpFrame,
    previous_lambda: Option<f64>,
) -> FrameEntry {
    let each = |get: &dyn Fn(&MethodState) -> f64| -> BTreeMap<String, f64> {
        names.iter().cloned().zip(f.methods.iter().map(get)).collect()
    };
    let each_optional = |get: &dyn Fn(&MethodState) -> Option<f64>| -> BTreeMap<String, Option<f64>> {
        names.iter().cloned().zip(f.methods.iter().map(get)).collect()
    };
    FrameEntry {
        index,
        lambda: f.lambda,
        rotations: (names.iter().cloned())
            .zip(f.methods.iter().map(|s| row_major(&s.rotation)))
            .collect(),
        angular_speed: each_optional(&|s| s.angular_speed),
        distance_to_geodesic: each(&|s| s.distance_to_geodesic),
        slerp_lag: each_optional(&|s| s.slerp_lag),
        distance_to_slerp_at_same_lambda: each(&|s| s.distance_to_slerp),
        ball: (names.iter().cloned())
            .zip(f.methods.iter().map(|s| [s.ball.x, s.ball.y, s.ball.z]))
            .collect(),
        quaternion: (names.iter().cloned())
            .zip(f.methods.iter().map(|s| wxyz(&s.quaternion)))
            .collect(),
        euler_deg: f.methods.iter().find_map(|s| s.euler_angles).map(degrees),
        matrix_before_projection: f
            .methods
            .iter()
            .find_map(|s| s.matrix_blend)
            .map(|b| MatrixEntry {
                matrix: matrix_row_major(&b.matrix),
                determinant: b.determinant,
                singular_values: [b.singular_values[0], b.singular_values[1], b.singular_values[2]],
                unique: b.unique,
            }),
        jumps_since_previous_frame: (scene.curves.iter().zip(names))
            .filter_map(|(c, name)| {
                let jumps: Vec<JumpEntry> = (c.jumps.iter())
                    .filter(|j| previous_lambda.is_none_or(|p| j.lambda > p) && j.lambda <= f.lambda)
                    .map(JumpEntry::from)
                    .collect();
                (!jumps.is_empty()).then(|| (name.clone(), jumps))
            })
            .collect(),
        passes: f.methods.iter().find_map(|s| s.passes).map(|(r1, r2)| Passes {
            through_from: r1,
            through_to: r2,
        }),
    }
}
