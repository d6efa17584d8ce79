//! A URDF arm's IK frames without a GPU: every hinge drawn as a cylinder along its world axis at
//! its joint, a prismatic joint as a rail over its travel with the carriage where the joint's
//! displacement puts it, a limit arc exactly when a hinge is near a limit, the target's frame
//! triad for an orientation target, and the camera framing the arm at every layout size.

use nalgebra::{Matrix4, Vector3};
use so3anim::chain::urdf::{UrdfArm, read_urdf_file};
use so3anim::chain::{JointKind, SolverKind, Target};
use so3anim::draw::animation::{Animation, IkAnimation};
use so3anim::draw::ik::{JOINT_COLOR, LIMIT_COLOR, RAIL_COLOR, draw_frame};
use so3anim::draw::{DrawList, Shape};
use so3anim::scene::ik::{Goal, IkScene, IkSetup, PoseGoal};
use std::path::PathBuf;

fn arm(file: &str) -> UrdfArm {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "tests", "data", "robots", file]
        .iter()
        .collect();
    read_urdf_file(&p, None, None).unwrap()
}

/// `arm` solving with DLS for the tip pose at joint values `goal`, from joint values `start`.
fn scene(arm: &UrdfArm, start: &[f64], goal: &[f64], orientation: bool) -> IkScene {
    let at = |v: &[f64]| arm.chain.with_joint_values(&arm.start, v).unwrap();
    let pose = arm.chain.forward_kinematics(&at(goal)).unwrap();
    let target = if orientation {
        Target::pose(pose.end_effector(), pose.end_orientation())
    } else {
        Target::position(pose.end_effector())
    };
    IkScene::new(IkSetup {
        chain: arm.chain.clone(),
        start: at(start),
        goal: Goal::Pose(PoseGoal {
            target,
            orientation_weight: 1.0,
        }),
        solvers: vec![SolverKind::Dls],
        tolerance: 1e-9,
        max_iterations: 60,
        substeps: 1,
        frames: None,
        jacobian: so3anim::chain::JacobianKind::Exact,
    })
    .unwrap()
}

fn column(m: &Matrix4<f32>, j: usize) -> Vector3<f32> {
    Vector3::new(m[(0, j)], m[(1, j)], m[(2, j)])
}

/// The meshes of `shape` and `color` in the 3D view of `list`.
fn meshes(list: &DrawList, shape: Shape, color: [f32; 4]) -> Vec<Matrix4<f32>> {
    list.scenes[0]
        .meshes
        .iter()
        .filter(|m| m.shape == shape && m.color == color)
        .map(|m| m.transform)
        .collect()
}

fn limit_arcs(list: &DrawList) -> usize {
    list.scenes[0]
        .tubes
        .iter()
        .filter(|t| t.color == LIMIT_COLOR)
        .count()
}

const IIWA_GOAL: [f64; 7] = [0.4, 0.6, -0.3, -1.1, 0.5, 0.7, 0.2];

#[test]
fn every_hinge_of_the_iiwa_is_a_cylinder_along_its_world_axis() {
    let iiwa = arm("lbr_iiwa_14_r820.urdf");
    let s = scene(&iiwa, &[0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7], &IIWA_GOAL, true);
    for index in [0, 3, s.frame_count() - 1] {
        let list = draw_frame(&s, index, 1280, 720).unwrap();
        let state = &s.frames[index].solvers[0];
        let cylinders = meshes(&list, Shape::Cylinder, JOINT_COLOR);
        let hinges: Vec<(usize, Vector3<f32>)> = iiwa
            .chain
            .joints()
            .iter()
            .enumerate()
            .filter_map(|(k, j)| match j {
                JointKind::Hinge { axis } => Some((
                    k,
                    (state.pose.joint_frames[k] * axis.into_inner()).map(|v| v as f32),
                )),
                _ => None,
            })
            .collect();
        assert_eq!(hinges.len(), 7);
        assert_eq!(cylinders.len(), hinges.len(), "frame {index}");
        for (k, axis) in hinges {
            let p = state.pose.joint_positions[k].map(|v| v as f32);
            // Some cylinder is centred on joint k and runs along its world axis.
            let found = cylinders.iter().any(|m| {
                let along = column(m, 2);
                let centre = column(m, 3) + along * 0.5;
                (centre - p).norm() < 1e-4 && along.normalize().cross(&axis).norm() < 1e-4
            });
            assert!(
                found,
                "frame {index}: no cylinder along hinge {k}'s axis {axis:?} at {p:?}"
            );
        }
        // The target's frame: three translucent arrows (shaft cylinders) in the axis colours.
        let translucent = list.scenes[0]
            .meshes
            .iter()
            .filter(|m| m.shape == Shape::Cone && (m.color[3] - 0.45).abs() < 1e-6)
            .count();
        assert_eq!(translucent, 3, "frame {index}: the target triad's three heads");
    }
}

#[test]
fn a_limit_arc_shows_exactly_when_a_hinge_is_near_its_limit() {
    let iiwa = arm("lbr_iiwa_14_r820.urdf");
    // joint_a2's limits are +-120 deg (2.0944 rad): 2.0 is 0.094 rad from the upper one.
    let near = scene(&iiwa, &[0.0, 2.0, 0.0, -0.5, 0.0, 0.5, 0.0], &IIWA_GOAL, false);
    let list = draw_frame(&near, 0, 1280, 720).unwrap();
    assert_eq!(limit_arcs(&list), 1);
    let far = scene(&iiwa, &[0.1, 0.2, 0.3, -0.4, 0.5, 0.6, 0.7], &IIWA_GOAL, false);
    let list = draw_frame(&far, 0, 1280, 720).unwrap();
    assert_eq!(limit_arcs(&list), 0);
    // Without an orientation target there is no translucent target triad.
    assert!(
        !list.scenes[0]
            .meshes
            .iter()
            .any(|m| m.shape == Shape::Cone && (m.color[3] - 0.45).abs() < 1e-6)
    );
}

#[test]
fn a_prismatic_joint_is_a_rail_over_its_travel_with_the_carriage_at_its_displacement() {
    let slider = arm("slider_arm.urdf");
    let n = slider.movable_joint_names().len();
    let mut start = vec![0.0; n];
    start[0] = 0.3;
    let mut goal = vec![0.2; n];
    goal[0] = -0.2;
    let s = scene(&slider, &start, &goal, false);
    let list = draw_frame(&s, 0, 1280, 720).unwrap();
    let state = &s.frames[0].solvers[0];
    let rails = meshes(&list, Shape::Cylinder, RAIL_COLOR);
    let prismatic: Vec<usize> = (0..slider.chain.bone_count())
        .filter(|&k| matches!(slider.chain.joints()[k], JointKind::Prismatic { .. }))
        .collect();
    assert_eq!(rails.len(), prismatic.len());
    let carriages = meshes(&list, Shape::Cube, JOINT_COLOR);
    assert_eq!(carriages.len(), prismatic.len());
    let k = prismatic[0];
    let JointKind::Prismatic { axis } = &slider.chain.joints()[k] else {
        unreachable!()
    };
    let a = (state.pose.joint_frames[k] * axis.into_inner()).map(|v| v as f32);
    let p = state.pose.joint_positions[k].map(|v| v as f32);
    let limits = slider.chain.joint_limits()[k].unwrap();
    // The rail runs from p + lower a to p + upper a.
    let rail = rails
        .iter()
        .find(|m| (column(m, 3) - (p + a * limits.lower as f32)).norm() < 1e-4)
        .expect("the rail starts at the lower limit");
    let length = (limits.upper - limits.lower) as f32;
    assert!((column(rail, 2) - a * length).norm() < 1e-4);
    // The carriage is centred at p + d a, d = 0.3.
    let centre = p + a * 0.3;
    assert!(
        carriages.iter().any(|m| {
            let c = column(m, 3);
            (c - centre).norm() < 1e-4
        }),
        "no carriage at {centre:?}"
    );
}

#[test]
fn the_camera_frames_the_arm_at_every_size() {
    let iiwa = arm("lbr_iiwa_14_r820.urdf");
    let s = scene(&iiwa, &[0.0; 7], &IIWA_GOAL, true);
    let sizes = [
        (1280, 720),
        (1920, 1080),
        (3840, 2160),
        (1024, 768),
        (1080, 1080),
        (720, 1280),
        (640, 360),
    ];
    for (w, h) in sizes {
        let animation = IkAnimation::new(s.clone(), w, h);
        let list = animation
            .draw(animation.frame_count() - 1)
            .unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
        // Every joint of the final pose projects inside the 3D viewport.
        let view = &list.scenes[0];
        for p in &s.frames.last().unwrap().solvers[0].pose.joint_positions {
            let q = nalgebra::Point3::new(p.x as f32, p.y as f32, p.z as f32);
            let [x, y] = view.camera.project(&q, &view.viewport).expect("in front");
            let r = view.viewport;
            assert!(
                x > r.x && x < r.x + r.w && y > r.y && y < r.y + r.h,
                "{w}x{h}: joint at {p:?} drawn at ({x}, {y}) outside {r:?}"
            );
        }
    }
    // The iiwa is about 1.3 m tall at its zero pose.
    let tall = s.frames[0].solvers[0].pose.end_effector().z;
    assert!((1.2..1.4).contains(&tall), "{tall}");
}
