//! The view shared by every layout that shows rotations as frames at the origin: a camera that
//! frames the unit sphere and its axis arrows, and the sphere itself as a faint backdrop.

use super::primitives::{sphere, wire_sphere};
use super::style::{self, with_alpha};
use super::{Camera, Scene3d};
use nalgebra::Point3;

/// A camera that frames the unit sphere with its axis arrows (radius about 1.2) in a viewport of
/// the given aspect ratio, from a fixed three-quarter view.
pub fn sphere_camera(aspect: f32) -> Camera {
    let fov_y = 30.0_f32;
    let half_y = (fov_y.to_radians() / 2.0).tan();
    let half = half_y.min(half_y * aspect);
    Camera::orbit(Point3::origin(), 1.22 / half, 32.0, 20.0, fov_y)
}

/// The unit sphere as a faint translucent shell with a few guide circles: four parallels (no
/// equator, which is the trail of every rotation about z) and four meridians.
pub fn unit_sphere_backdrop(scene: &mut Scene3d) {
    scene.tubes.extend(wire_sphere(1.0, 4, 4, 0.0045, style::GUIDE));
    scene.meshes.push(sphere(
        Point3::origin(),
        1.0,
        with_alpha([0.70, 0.76, 0.86, 1.0], 0.10),
    ));
}
