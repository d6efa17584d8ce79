//! The joints of a pose drawn as what they are, in world units of [`WorldSizes`]:
//!
//! - a ball joint: a sphere with its frame triad (its three rotations);
//! - a hinge: a short cylinder along its world axis W_k a_k (a rotation about a_k leaves it
//!   fixed, so it is the same before and after the joint's motion);
//! - a prismatic joint: a rail over its travel p_k + W_k a_k [lower, upper] (0.3 units either
//!   side where a limit is infinite) and a block, the carriage, at p_k + W_k d_k a_k, where the
//!   link it moves starts;
//! - a fixed joint: a small sphere.
//!
//! A hinge within [`NEAR_LIMIT`] of a finite limit gets an arc, about its axis, from its
//! current angle theta to the limit: the points W_k Rot(a_k, t) r for t from 0 to limit - theta,
//! with r a fixed direction of the joint's frame perpendicular to a_k, and a tick at the limit;
//! a prismatic joint near an end of its travel gets that end stop in the limit colour. The tip's
//! frame and, for an orientation target, the target's frame are triads of the same length, so
//! that their difference shows.

use super::camera::WorldSizes;
use super::point;
use crate::chain::{Chain, Configuration, JointKind, JointLimits, Pose};
use crate::draw::primitives::{along, cylinder, sphere, triad};
use crate::draw::style::{self, with_alpha};
use crate::draw::{Color, MeshInstance, Scene3d, Shape, Tube};
use nalgebra::{Matrix3, Matrix4, Point3, Rotation3, Unit, Vector3};

/// A joint closer than this to a finite limit gets its limit drawn: 0.35 rad (20 deg) for a hinge,
/// or a fifth of its range where that is less; a fifth of the travel for a prismatic joint.
pub const NEAR_LIMIT: f64 = 0.35;

/// Hinge cylinders and prismatic carriages: dark steel, so that the bones' colour and the axis
/// colours (x red, y green, z blue) stay their own.
pub const JOINT_COLOR: Color = [0.28, 0.30, 0.36, 1.0];

/// A prismatic joint's rail.
pub const RAIL_COLOR: Color = [0.62, 0.64, 0.70, 1.0];

/// Limit arcs, ticks and end stops.
pub const LIMIT_COLOR: Color = [0.90, 0.35, 0.05, 1.0];

/// The length of the tip's and the target's frame triads, in world units (as long as a ball
/// joint's).
pub const FRAME_TRIAD: f32 = 0.24;

/// The travel drawn either side of a prismatic joint's zero where its limit is infinite, in world
/// units.
const OPEN_TRAVEL: f32 = 0.3;

/// Every joint of `pose` (configuration `config` of `chain`) and its limit marks where it is near
/// one, and the tip's frame triad.
pub(super) fn joint_meshes(
    view: &mut Scene3d,
    chain: &Chain,
    config: &Configuration,
    pose: &Pose,
    ws: WorldSizes,
) {
    let u = ws.unit;
    for (k, kind) in chain.joints().iter().enumerate() {
        let c = point(&pose.joint_positions[k]);
        let frame: Matrix3<f32> = pose.joint_frames[k].matrix().map(|v| v as f32);
        let limits = chain.joint_limits()[k];
        let value = chain.joint_value(config, k);
        match kind {
            JointKind::Ball => {
                view.meshes.push(sphere(c, 0.045 * u, style::INK));
                view.meshes
                    .extend(triad(c, &frame, FRAME_TRIAD * u, 0.011 * u, 1.0));
            }
            JointKind::Hinge { axis } => {
                let a = frame * axis.map(|v| v as f32);
                let half = a * (0.075 * u);
                view.meshes
                    .extend(cylinder(c - half, c + half, 0.05 * u, JOINT_COLOR));
                if let (Some(limits), Some(theta)) = (limits, value) {
                    hinge_limit(view, c, &frame, axis, theta, &limits, u);
                }
            }
            JointKind::Prismatic { axis } => {
                let a = frame * axis.map(|v| v as f32);
                let carriage = point(&pose.link_origins[k]);
                slider(view, c, a, carriage, limits, value.unwrap_or(0.0), u);
            }
            JointKind::Fixed => view.meshes.push(sphere(c, 0.025 * u, JOINT_COLOR)),
        }
    }
    let tip = point(&pose.end_effector());
    let frame: Matrix3<f32> = pose.end_orientation().matrix().map(|v| v as f32);
    view.meshes
        .extend(triad(tip, &frame, FRAME_TRIAD * u, 0.011 * u, 1.0));
}

/// Points beyond the joints that a camera framing `pose` must hold: the ends of every prismatic
/// joint's rail.
pub(super) fn rail_ends(chain: &Chain, pose: &Pose, ws: WorldSizes) -> Vec<Point3<f32>> {
    let mut ends = Vec::new();
    for (k, kind) in chain.joints().iter().enumerate() {
        if let JointKind::Prismatic { axis } = kind {
            let c = point(&pose.joint_positions[k]);
            let a = pose.joint_frames[k].matrix().map(|v| v as f32) * axis.map(|v| v as f32);
            let (lower, upper) =
                chain.joint_limits()[k].map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
            for (value, open) in [(lower, -OPEN_TRAVEL), (upper, OPEN_TRAVEL)] {
                ends.push(travel_end(c, a, value, open, ws.unit));
            }
        }
    }
    ends
}

/// The tips of the target frame's triad ([`target_frame`]).
pub(super) fn target_frame_tips(
    q: &Vector3<f64>,
    orientation: &Rotation3<f64>,
    ws: WorldSizes,
) -> [Point3<f32>; 3] {
    let frame: Matrix3<f32> = orientation.matrix().map(|v| v as f32);
    [0, 1, 2].map(|i| point(q) + frame.column(i) * (FRAME_TRIAD * ws.unit))
}

/// The end of a rail at `c` along `a` at displacement `value`, or `open` units out where that is
/// infinite.
fn travel_end(c: Point3<f32>, a: Vector3<f32>, value: f64, open: f32, u: f32) -> Point3<f32> {
    if value.is_finite() {
        c + a * value as f32
    } else {
        c + a * (open * u)
    }
}

/// The target's frame R_t at q: a translucent triad as long as the tip's.
pub(super) fn target_frame(
    view: &mut Scene3d,
    q: &Vector3<f64>,
    orientation: &Rotation3<f64>,
    ws: WorldSizes,
) {
    let frame: Matrix3<f32> = orientation.matrix().map(|v| v as f32);
    view.meshes.extend(triad(
        point(q),
        &frame,
        FRAME_TRIAD * ws.unit,
        0.02 * ws.unit,
        0.45,
    ));
}

/// How far inside its limit a joint must be not to count as near it (see [`NEAR_LIMIT`]).
fn near_limit_margin(limits: &JointLimits, rotating: bool) -> f64 {
    let fifth = (limits.upper - limits.lower) / 5.0;
    if rotating { NEAR_LIMIT.min(fifth) } else { fifth }
}

/// The limit `theta` is near (the closer finite end within the margin), if any.
fn nearest_limit(theta: f64, limits: &JointLimits, rotating: bool) -> Option<f64> {
    let margin = near_limit_margin(limits, rotating);
    [limits.lower, limits.upper]
        .into_iter()
        .filter(|l| l.is_finite() && (theta - l).abs() <= margin)
        .min_by(|a, b| (theta - a).abs().total_cmp(&(theta - b).abs()))
}

/// A unit vector perpendicular to `axis`: the axis of the joint's frame most perpendicular to it,
/// with its component along `axis` removed.
fn perpendicular(axis: &Vector3<f32>) -> Vector3<f32> {
    let e = [Vector3::x(), Vector3::y(), Vector3::z()]
        .into_iter()
        .min_by(|a, b| a.dot(axis).abs().total_cmp(&b.dot(axis).abs()))
        .expect("three axes");
    (e - axis * e.dot(axis)).normalize()
}

/// The arc from a hinge's angle `theta` to the limit it is near, about its axis at `c`, and a tick
/// at the limit.
fn hinge_limit(
    view: &mut Scene3d,
    c: Point3<f32>,
    frame: &Matrix3<f32>,
    axis: &Unit<Vector3<f64>>,
    theta: f64,
    limits: &JointLimits,
    u: f32,
) {
    let Some(limit) = nearest_limit(theta, limits, true) else {
        return;
    };
    let a_local: Vector3<f32> = axis.map(|v| v as f32);
    let r_local = perpendicular(&a_local);
    let a_unit = Unit::new_normalize(a_local);
    let radius = 0.13 * u;
    let at = |t: f32| c + frame * (Rotation3::from_axis_angle(&a_unit, t) * r_local);
    let sweep = (limit - theta) as f32;
    let n = 24;
    let arc: Vec<Point3<f32>> = (0..=n)
        .map(|i| c + (at(sweep * i as f32 / n as f32) - c) * radius)
        .collect();
    view.tubes.push(Tube {
        points: arc,
        radius: 0.009 * u,
        color: LIMIT_COLOR,
    });
    // The needle of the current angle (muted) and the tick at the limit.
    let needle = at(0.0) - c;
    view.meshes.extend(cylinder(
        c,
        c + needle * (1.1 * radius),
        0.006 * u,
        with_alpha(LIMIT_COLOR, 0.6),
    ));
    let tick = at(sweep) - c;
    view.meshes.extend(cylinder(
        c + tick * (0.7 * radius),
        c + tick * (1.35 * radius),
        0.012 * u,
        LIMIT_COLOR,
    ));
}

/// A prismatic joint at `c` along world axis `a`: its rail over the travel, end stops (in the limit
/// colour at the end the joint is near) and the carriage at `carriage`.
fn slider(
    view: &mut Scene3d,
    c: Point3<f32>,
    a: Vector3<f32>,
    carriage: Point3<f32>,
    limits: Option<JointLimits>,
    d: f64,
    u: f32,
) {
    let end = |value: f64, open: f32| travel_end(c, a, value, open, u);
    let (lower, upper) = limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
    let (from, to) = (end(lower, -OPEN_TRAVEL), end(upper, OPEN_TRAVEL));
    view.meshes.extend(cylinder(from, to, 0.016 * u, RAIL_COLOR));
    let near = limits.and_then(|l| nearest_limit(d, &l, false));
    for (stop, value) in [(from, lower), (to, upper)] {
        if !value.is_finite() {
            continue;
        }
        let color = if near == Some(value) {
            LIMIT_COLOR
        } else {
            JOINT_COLOR
        };
        let half = a * (0.012 * u);
        view.meshes
            .extend(cylinder(stop - half, stop + half, 0.04 * u, color));
    }
    if let Some(transform) = block(carriage, a, 0.05 * u, 0.045 * u) {
        view.meshes.push(MeshInstance {
            shape: Shape::Cube,
            transform,
            color: JOINT_COLOR,
        });
    }
}

/// A box centred at `center`, `half_length` either side along `a`, `half_width` across.
fn block(center: Point3<f32>, a: Vector3<f32>, half_length: f32, half_width: f32) -> Option<Matrix4<f32>> {
    let m = along(center - a * half_length, center + a * half_length, half_width)?;
    // along() maps the unit cylinder's z in [0, 1]; the cube's z is [-1, 1].
    Some(
        m * Matrix4::new_translation(&Vector3::new(0.0, 0.0, 0.5))
            * Matrix4::new_nonuniform_scaling(&Vector3::new(1.0, 1.0, 0.5)),
    )
}
