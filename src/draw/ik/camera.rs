//! The IK camera: one fixed view that frames every joint, target and foot of every frame, and the
//! world sizes the drawing scales with the chain.

use super::joints::{rail_ends, target_frame_tips};
use super::point;
use crate::draw::Camera;
use crate::scene::ik::IkScene;
use nalgebra::{Point3, Vector3};

/// The world lengths of the drawing, scaled to the chain: `unit` is the total bone length over 2.4
/// (1 for the default chain 1.0, 0.8, 0.6); `floor_z` the height of the ground grid, a little
/// below everything drawn; `lo`, `hi` the corners of [`IkScene::bounds`].
#[derive(Clone, Copy, Debug)]
pub(super) struct WorldSizes {
    pub(super) unit: f32,
    pub(super) floor_z: f32,
    pub(super) lo: Vector3<f64>,
    pub(super) hi: Vector3<f64>,
}

/// Azimuth and elevation (degrees) of the IK camera: a three-quarter view from the -y side, so
/// that the rest chain, along +x, runs left to right.
pub const VIEW_ANGLES: (f32, f32) = (-62.0, 28.0);

/// The fraction of the viewport's half-width and half-height the drawing may fill.
pub const FILL: f32 = 0.86;

/// The fixed camera of every frame: [`VIEW_ANGLES`], looking at the centre of everything drawn,
/// just far enough that every joint of every frame, every target and the feet of the base and
/// the target's drop line project inside [`FILL`] of the viewport.
///
/// With forward f, right r, up u and the eye at c - d f, a point p at view coordinates
/// (x, y, z) = (r, u, f) . (p - c) lands at |x| / ((d + z) tan(fov_x / 2)) in normalised
/// coordinates, so d = max over p of max(|x| / (FILL tan(fov_x / 2)), |y| / (FILL tan(fov_y / 2))) - z.
pub fn ik_camera(scene: &IkScene, aspect: f32) -> Camera {
    fitted_camera(scene, world_sizes(scene), aspect)
}

/// [`ik_camera`] for the world sizes `ws` of `scene`.
pub(super) fn fitted_camera(scene: &IkScene, ws: WorldSizes, aspect: f32) -> Camera {
    let (lo, hi) = (ws.lo, ws.hi);
    let fov_y = 30.0_f32;
    let ty = (fov_y.to_radians() / 2.0).tan();
    let tx = ty * aspect;
    let unit_camera = Camera::orbit(Point3::origin(), 1.0, VIEW_ANGLES.0, VIEW_ANGLES.1, fov_y);
    let forward = (unit_camera.target - unit_camera.eye).normalize();
    let right = forward.cross(&Vector3::z()).normalize();
    let up = right.cross(&forward);
    let points = framed_points(scene, ws);
    // The distance that fits every point around `center`, and the points' normalised extent there.
    let fit = |center: Point3<f32>| {
        let view = |p: &Point3<f32>| {
            let v = p - center;
            (right.dot(&v), up.dot(&v), forward.dot(&v))
        };
        let distance = points.iter().map(view).fold(0.5 * ws.unit, |d, (x, y, z)| {
            d.max((x.abs() / (FILL * tx)).max(y.abs() / (FILL * ty)) - z)
        });
        let (mut x_range, mut y_range) = ((f32::MAX, f32::MIN), (f32::MAX, f32::MIN));
        for (x, y, z) in points.iter().map(view) {
            let (nx, ny) = (x / ((distance + z) * tx), y / ((distance + z) * ty));
            x_range = (x_range.0.min(nx), x_range.1.max(nx));
            y_range = (y_range.0.min(ny), y_range.1.max(ny));
        }
        (distance, x_range, y_range)
    };
    // Centre on the box, then shift the centre so that the drawing's projection is centred too.
    let mut center = point(&((lo + hi) * 0.5));
    let (distance, x_range, y_range) = fit(center);
    center += right * (0.5 * (x_range.0 + x_range.1) * distance * tx)
        + up * (0.5 * (y_range.0 + y_range.1) * distance * ty);
    let (distance, _, _) = fit(center);
    Camera::orbit(center, distance, VIEW_ANGLES.0, VIEW_ANGLES.1, fov_y)
}

/// The points the camera must frame: every joint and target of every frame (each widened by a
/// small margin), the feet of the target drop lines and the foot of the base stand, prismatic
/// joints' rails and an orientation target's frame.
fn framed_points(scene: &IkScene, ws: WorldSizes) -> Vec<Point3<f32>> {
    let margin = 0.1 * ws.unit;
    let mut points = Vec::new();
    let widen = [
        Vector3::x(),
        -Vector3::x(),
        Vector3::y(),
        -Vector3::y(),
        Vector3::z(),
    ];
    for f in &scene.frames {
        for s in &f.solvers {
            for p in s.pose.joint_positions.iter().chain([&s.target]) {
                let p = point(p);
                points.extend(widen.iter().map(|d| p + d * margin));
            }
            points.push(Point3::new(s.target.x as f32, s.target.y as f32, ws.floor_z));
        }
    }
    for f in &scene.frames {
        for s in &f.solvers {
            let base = point(&s.pose.joint_positions[0]);
            points.push(Point3::new(base.x, base.y, ws.floor_z));
            points.extend(rail_ends(&scene.setup.chain, &s.pose, ws));
        }
    }
    if let (Some(orientation), Some(s)) = (
        scene.setup.goal.orientation(),
        scene.frames.first().and_then(|f| f.solvers.first()),
    ) {
        points.extend(target_frame_tips(&s.target, &orientation, ws));
    }
    points
}

pub(super) fn world_sizes(scene: &IkScene) -> WorldSizes {
    let total: f64 = scene.setup.start.bone_lengths.iter().sum();
    let (lo, hi) = scene.bounds();
    let unit = (total / 2.4).max(1e-3) as f32;
    WorldSizes {
        unit,
        floor_z: lo.z as f32 - 0.12 * unit,
        lo,
        hi,
    }
}
