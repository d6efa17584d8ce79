//! The 3D gimbal: a fixed stand, three nested rings and the body, as meshes and tubes.
//!
//! Ring k turns about a diameter, its pivot axis, and holds the next ring's pivots on the
//! perpendicular diameter:
//! - the outer ring (frame Rx(alpha)) pivots on the stand about world x and lies in its own x-y
//!   plane, which holds the middle ring's pivots on its y;
//! - the middle ring (frame Rx(alpha) Ry(beta)) pivots about that y and lies in its own y-z plane,
//!   which holds the inner ring's pivots on its z;
//! - the inner ring (frame R) pivots about that z, lies in its own z-x plane and carries the body.
//!
//! Each pivot axis is drawn through its ring in its axis colour (outer x red, middle y green,
//! inner z blue), with an arrowhead at its + end. At beta = +-90 deg the inner axis lies on the
//! outer one and the middle ring in the outer ring's plane: the picture of gimbal lock.

use crate::draw::primitives::{arrow, circle, cylinder, oriented_body, sphere};
use crate::draw::style::{self, lighten, with_alpha};
use crate::draw::{AXIS_COLORS, Camera, Color, Scene3d, Tube};
use crate::scene::gimbal::{Ghosts, GimbalState};
use nalgebra::{Matrix3, Point3, Rotation3, Unit, Vector3};

/// Radii of the outer, middle and inner rings (world units).
pub const RING_RADII: [f32; 3] = [1.0, 0.84, 0.68];
/// Where the stand holds the outer ring's pivots, on +-x.
const STAND_RADIUS: f32 = 1.2;
/// The body's length (its nose and tail stay inside the inner ring).
const BODY_SIZE: f32 = 1.05;
/// The ghosts' size relative to the body: a little smaller, so that where a ghost coincides with
/// the body (a part on the axis it turned about) the opaque body hides it instead of the two
/// fighting for depth.
const GHOST_SCALE: f32 = 0.97;
/// What the camera frames: the stand and its base lie within this radius of the origin.
pub const FRAMED_RADIUS: f32 = 1.42;

/// The rings' colours: steel tinted with the colour of the axis each ring turns about, so that
/// ring, angle and axis read as one (the outer ring, alpha and x are red).
pub fn ring_colors() -> [Color; 3] {
    let steel = [0.62, 0.64, 0.68, 1.0];
    AXIS_COLORS.map(|c| {
        std::array::from_fn(|i| {
            if i == 3 {
                1.0
            } else {
                0.55 * c[i] + 0.45 * steel[i]
            }
        })
    })
}
/// Radii of the outer, middle and inner pivot rods.
const ROD_RADII: [f32; 3] = [0.014, 0.017, 0.022];
/// The stand's colour.
const STAND: Color = [0.70, 0.70, 0.68, 1.0];
/// The highlight of the two axes that meet at the lock, and of every caption about it: an
/// orange, away from the axis colours, the body's gold and the method palette.
pub const LOCK: Color = [0.93, 0.40, 0.04, 1.0];

/// How much of the gimbal to draw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detail {
    /// Tube and rod radii are scaled by this (thicker in small views).
    pub thickness: f32,
    /// The fixed stand that holds the outer ring's pivots (small views leave it out).
    pub stand: bool,
}

impl Detail {
    /// The main view: the stand, rods and rings at their design thickness.
    pub const MAIN: Detail = Detail {
        thickness: 1.0,
        stand: true,
    };
    /// Small views: no stand, everything thicker so that it stays visible.
    pub const SMALL: Detail = Detail {
        thickness: 1.6,
        stand: false,
    };

    /// What the camera of a view with this detail must frame: the stand and its foot, or the
    /// rings with their pivot axes.
    pub fn framed_radius(&self) -> f32 {
        if self.stand {
            FRAMED_RADIUS
        } else {
            RING_RADII[0] + 0.28
        }
    }
}

/// The camera of a gimbal view of `aspect` (width / height) drawn with `detail`: a three-quarter
/// view from the +x, +y side and above that frames [`Detail::framed_radius`].
pub fn gimbal_camera(aspect: f32, detail: Detail) -> Camera {
    let fov_y = 28.0_f32;
    let half_y = (fov_y.to_radians() / 2.0).tan();
    let half = half_y.min(half_y * aspect);
    let (radius, target_z) = if detail.stand {
        (FRAMED_RADIUS, -0.12)
    } else {
        (detail.framed_radius(), 0.0)
    };
    Camera::orbit(Point3::new(0.0, 0.0, target_z), radius / half, 58.0, 20.0, fov_y)
}

fn to_f32(r: &Rotation3<f64>) -> Matrix3<f32> {
    r.matrix().map(|v| v as f32)
}

fn column(m: &Matrix3<f32>, k: usize) -> Vector3<f32> {
    m.column(k).into_owned()
}

/// A ring: the circle of `radius` about `normal` through the origin.
fn ring(normal: Vector3<f32>, radius: f32, tube: f32, color: Color) -> Tube {
    Tube {
        points: circle(Point3::origin(), &Unit::new_normalize(normal), radius, 120),
        radius: tube,
        color,
    }
}

/// Adds the gimbal at `state` to `scene`: stand, rings, pivot axes, body. `highlight` in [0, 1]
/// fades in the lock highlight around the outer and inner axes.
pub fn add_gimbal(scene: &mut Scene3d, state: &GimbalState, highlight: f32, detail: Detail) {
    let t = detail.thickness;
    let frames = state.ring_frames.each_ref().map(to_f32);
    if detail.stand {
        add_stand(scene, t);
    }
    // Ring k lies in the plane of its frame's axes (k, k + 1): its normal is axis k + 2.
    for k in 0..3 {
        let normal = column(&frames[k], (k + 2) % 3);
        scene
            .tubes
            .push(ring(normal, RING_RADII[k], 0.034 * t, ring_colors()[k]));
    }
    // Pivot axes: ring k turns about its frame's axis k, held by the ring (or stand) outside it.
    let outer_holder = if detail.stand {
        STAND_RADIUS
    } else {
        RING_RADII[0] + 0.06
    };
    let holders = [outer_holder, RING_RADII[0], RING_RADII[1]];
    for k in 0..3 {
        let axis = column(&frames[k], k);
        let reach = holders[k] + 0.1;
        let (tail, head) = (Point3::from(-axis * reach), Point3::from(axis * (reach + 0.1)));
        // Inner rods are thicker, so that at the lock the inner (blue) rod shows on the outer
        // (red) one instead of hiding in it.
        scene
            .meshes
            .extend(arrow(tail, head, ROD_RADII[k] * t, AXIS_COLORS[k]));
        for sign in [-1.0, 1.0] {
            let pin = Point3::from(axis * holders[k] * sign);
            scene
                .meshes
                .push(sphere(pin, 0.042 * t, lighten(AXIS_COLORS[k], 0.2)));
        }
    }
    if highlight > 0.0 {
        let color = with_alpha(LOCK, 0.18 + 0.22 * highlight);
        for k in [0, 2] {
            let axis = column(&frames[k], k);
            let reach = holders[k] + 0.18;
            if let Some(halo) = cylinder(
                Point3::from(-axis * reach),
                Point3::from(axis * reach),
                0.05 * t,
                color,
            ) {
                scene.meshes.push(halo);
            }
        }
    }
    let body = to_f32(&state.rotation);
    scene
        .meshes
        .extend(oriented_body(Point3::origin(), &body, BODY_SIZE, style::BODY));
}

/// The two ghost bodies: translucent copies at alpha + delta (the outer ring's colour) and at
/// gamma turned by delta (the inner ring's), which coincide at the lock.
pub fn add_ghosts(scene: &mut Scene3d, ghosts: &Ghosts) {
    for (rotation, color) in [
        (&ghosts.alpha_turned, ghost_colors()[0]),
        (&ghosts.gamma_turned, ghost_colors()[1]),
    ] {
        scene.meshes.extend(oriented_body(
            Point3::origin(),
            &to_f32(rotation),
            BODY_SIZE * GHOST_SCALE,
            color,
        ));
    }
}

/// The ghosts' colours (translucent): alpha + delta tinted like the x axis, gamma + delta like z.
pub fn ghost_colors() -> [Color; 2] {
    [
        with_alpha(lighten(AXIS_COLORS[0], 0.1), 0.45),
        with_alpha(lighten(AXIS_COLORS[2], 0.1), 0.45),
    ]
}

/// The fixed stand: a yoke below the rings from pin to pin through -z, a post and a foot.
fn add_stand(scene: &mut Scene3d, t: f32) {
    let yoke: Vec<Point3<f32>> = (0..=48)
        .map(|k| {
            let a = std::f32::consts::PI * k as f32 / 48.0;
            Point3::new(STAND_RADIUS * a.cos(), 0.0, -STAND_RADIUS * a.sin())
        })
        .collect();
    scene.tubes.push(Tube {
        points: yoke,
        radius: 0.028 * t,
        color: STAND,
    });
    let foot_top = -STAND_RADIUS - 0.12;
    scene.meshes.extend(cylinder(
        Point3::new(0.0, 0.0, -STAND_RADIUS),
        Point3::new(0.0, 0.0, foot_top),
        0.035 * t,
        STAND,
    ));
    scene.meshes.extend(cylinder(
        Point3::new(0.0, 0.0, foot_top),
        Point3::new(0.0, 0.0, foot_top - 0.05),
        0.32,
        STAND,
    ));
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::draw::{Rect, Shape};

    /// The main view of the gimbal at `euler_deg` with the lock highlight at `highlight`.
    fn drawn(euler_deg: [f64; 3], highlight: f32) -> Scene3d {
        let mut scene = Scene3d::new(
            Rect::new(0.0, 0.0, 100.0, 100.0),
            gimbal_camera(1.0, Detail::MAIN),
        );
        add_gimbal(&mut scene, &GimbalState::new(euler_deg), highlight, Detail::MAIN);
        scene
    }

    /// The directions of the outer (red) and inner (blue) rods: a rod's shaft is a cylinder whose
    /// local z runs along its axis.
    fn rods(scene: &Scene3d) -> (Vector3<f32>, Vector3<f32>) {
        let rod = |c: Color| {
            let shaft = scene
                .meshes
                .iter()
                .find(|m| m.shape == Shape::Cylinder && m.color == c)
                .unwrap();
            shaft.transform.fixed_view::<3, 1>(0, 2).normalize()
        };
        (rod(AXIS_COLORS[0]), rod(AXIS_COLORS[2]))
    }

    #[test]
    fn at_the_lock_the_outer_and_inner_rods_lie_on_one_line() {
        let lock = drawn([45.0, 90.0, 45.0], 1.0);
        let (outer, inner) = rods(&lock);
        assert!(outer.cross(&inner).norm() < 1e-5, "{outer:?} vs {inner:?}");
        let halos = lock.meshes.iter().filter(|m| m.color[3] < 1.0).count();
        assert_eq!(halos, 2, "two halos");
        let plain = drawn([45.0, 30.0, 45.0], 0.0);
        assert!(
            plain.meshes.iter().all(|m| m.color[3] == 1.0),
            "no halo away from the lock"
        );
        // 60 deg apart at beta = 30 deg (acos |sin beta|).
        let (outer, inner) = rods(&plain);
        assert!((outer.dot(&inner).abs().acos().to_degrees() - 60.0).abs() < 1e-3);
    }
}
