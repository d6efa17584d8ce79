//! What an IK 3D view shows, in world units: the ground grid and stand, the target marker, the
//! bones, joints and joint frames of a pose, and which keyframes are ghosted.

use super::camera::WorldSizes;
use super::joints::joint_meshes;
use super::{BONE_COLOR, GHOSTS, TARGET_COLOR, point};
use crate::chain::{Chain, Configuration, Pose};
use crate::draw::primitives::{along_with_side, circle, cylinder, ground_grid, sphere};
use crate::draw::style::{self, with_alpha};
use crate::draw::{Color, MeshInstance, Scene3d, Shape, Tube};
use crate::scene::ik::{IkScene, SolverFrame};
use nalgebra::{Point3, Unit, Vector3};

/// The keyframes drawn as ghosts at a frame, newest first: up to [`GHOSTS`] before the pose shown.
pub(super) fn ghost_keyframes(state: &SolverFrame) -> Vec<usize> {
    let newest = if state.fraction > 0.0 {
        Some(state.keyframe)
    } else {
        state.keyframe.checked_sub(1)
    };
    match newest {
        None => Vec::new(),
        Some(k) => (k.saturating_sub(GHOSTS - 1)..=k).rev().collect(),
    }
}

/// The ground grid under everything, the stand under joint 0 of `pose` (it moves with a movable
/// base) and, for a moving target, its path.
pub(super) fn backdrop(view: &mut Scene3d, scene: &IkScene, pose: &Pose, ws: WorldSizes) {
    let (lo, hi) = (ws.lo, ws.hi);
    let reach = lo.xy().abs().sup(&hi.xy().abs()).max() as f32 + 0.4 * ws.unit;
    let spacing = crate::draw::plot::nice_step(f64::from(reach), 4) as f32;
    let cells = ((2.0 * reach / spacing).ceil() as usize).max(2);
    view.tubes.extend(ground_grid(
        ws.floor_z,
        cells,
        spacing,
        0.005 * ws.unit,
        style::GUIDE,
    ));
    let base = point(&pose.joint_positions[0]);
    let foot = Point3::new(base.x, base.y, ws.floor_z);
    view.meshes
        .extend(cylinder(foot, base, 0.05 * ws.unit, [0.45, 0.46, 0.50, 1.0]));
    view.meshes.push(MeshInstance {
        shape: Shape::Cylinder,
        transform: nalgebra::Matrix4::new_translation(&foot.coords)
            * nalgebra::Matrix4::new_nonuniform_scaling(&Vector3::new(
                0.16 * ws.unit,
                0.16 * ws.unit,
                0.02 * ws.unit,
            )),
        color: [0.45, 0.46, 0.50, 1.0],
    });
    if let crate::scene::ik::Goal::Circle(c) = &scene.setup.goal {
        view.tubes.push(Tube {
            points: circle(
                point(&c.center),
                &Unit::new_normalize(Vector3::z()),
                c.radius as f32,
                120,
            ),
            radius: 0.006 * ws.unit,
            color: with_alpha(TARGET_COLOR, 0.45),
        });
    }
}

/// The target: a translucent sphere, a dark cross through it and a drop line to the floor.
pub(super) fn target_marker(view: &mut Scene3d, q: &Vector3<f64>, ws: WorldSizes) {
    let c = point(q);
    let r = 0.085 * ws.unit;
    for axis in [Vector3::x(), Vector3::y(), Vector3::z()] {
        view.meshes.extend(cylinder(
            c - axis * (1.5 * r),
            c + axis * (1.5 * r),
            0.1 * r,
            [0.45, 0.05, 0.30, 1.0],
        ));
    }
    let floor = Point3::new(c.x, c.y, ws.floor_z);
    view.meshes
        .extend(cylinder(floor, c, 0.006 * ws.unit, with_alpha(TARGET_COLOR, 0.5)));
    view.meshes
        .push(sphere(floor, 0.03 * ws.unit, with_alpha(TARGET_COLOR, 0.5)));
    view.meshes.push(sphere(c, r, with_alpha(TARGET_COLOR, 0.35)));
}

/// The bones of `pose` as octahedra rolled with their joint frames (side = the frame's y axis),
/// each from where the link a joint moves starts (past a prismatic joint's slide) to the next
/// joint; a zero bone (two joints at one point) draws nothing.
pub(super) fn bones(view: &mut Scene3d, pose: &Pose, ws: WorldSizes, color: Color) {
    let p = &pose.joint_positions;
    for k in 0..p.len() - 1 {
        let (a, b) = (point(&pose.link_origins[k]), point(&p[k + 1]));
        let length = (b - a).norm();
        let side: Vector3<f32> = pose.joint_frames[k].matrix().column(1).map(|v| v as f32);
        let radius = (0.075 * length).min(0.09 * ws.unit);
        if let Some(transform) = along_with_side(a, b, radius, &side) {
            view.meshes.push(MeshInstance {
                shape: Shape::Bone,
                transform,
                color,
            });
        }
    }
}

/// The current pose: bones, and every joint drawn as its kind ([`joint_meshes`]) with the tip's
/// frame.
pub(super) fn chain_meshes(
    view: &mut Scene3d,
    chain: &Chain,
    config: &Configuration,
    pose: &Pose,
    ws: WorldSizes,
) {
    bones(view, pose, ws, BONE_COLOR);
    joint_meshes(view, chain, config, pose, ws);
}
