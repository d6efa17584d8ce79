//! `jacobian --null-space`: the self-motion keeps the tip on p_0 (residual at round-off after the
//! corrections, drift of the predicted steps second order in the step), the joints really move,
//! the null space has the dimension n - 3, the manifest, and the layout at every slide size.

use crate::support::{SLIDE_SIZES, assert_labels_inside};
use nalgebra::{Unit, Vector3};
use so3anim::chain::Chain;
use so3anim::draw::animation::{Animation, NullSpaceAnimation};
use so3anim::scene::jacobian::JacobianParams;
use so3anim::scene::null_space::NullSpaceScene;

fn params() -> JacobianParams {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let mut start = chain.rest_configuration();
    start.joint_rotations[1] = Vector3::z() * 60f64.to_radians();
    start.joint_rotations[2] = Vector3::y() * (-40f64).to_radians();
    JacobianParams {
        chain,
        start,
        joint: 1,
        axis: Unit::new_normalize(Vector3::new(0.0, 0.6, 0.8)),
    }
}

#[test]
fn the_tip_stays_while_the_joints_move() {
    let scene = NullSpaceScene::new(params(), 12).unwrap();
    assert_eq!(scene.frames.len(), 12);
    let p0 = scene.target;
    for f in &scene.frames {
        // Checked through forward kinematics here, not only the scene's own number.
        let tip = scene
            .params
            .chain
            .forward_kinematics(&f.config)
            .unwrap()
            .end_effector();
        assert!(
            (tip - p0).norm() < 1e-12,
            "tip off by {} at {}",
            (tip - p0).norm(),
            f.path_length
        );
        assert!(f.residual < 1e-12);
        assert_eq!(f.null_space_dimension, 6);
    }
    // The predicted steps drift off p0 (the null space is only tangent), but only a little.
    let drifts: Vec<f64> = scene.frames[1..].iter().map(|f| f.drift).collect();
    assert!(drifts.iter().all(|d| *d > 1e-8 && *d < 1e-2), "{drifts:?}");
    // The joints moved: joint 1 itself and the elbow positions.
    let first = &scene.frames[0];
    let last = &scene.frames[11];
    assert!((last.config.joint_rotations[1] - first.config.joint_rotations[1]).norm() > 0.3);
    let elbow = |f: &so3anim::scene::null_space::NullSpaceFrame| f.pose.joint_positions[2];
    assert!(
        (elbow(last) - elbow(first)).norm() > 0.1,
        "the elbow barely moved"
    );
    assert!((last.path_length - so3anim::scene::null_space::PATH_LENGTH).abs() < 1e-9);
}

#[test]
fn halving_the_step_quarters_the_drift() {
    // The predicted step leaves the tip at second order: drift ~ eta^2. Twice the frames halve
    // eta; compare the first frame's largest drift.
    let coarse = NullSpaceScene::new(params(), 9).unwrap();
    let fine = NullSpaceScene::new(params(), 17).unwrap();
    let ratio = coarse.frames[1].drift / fine.frames[1].drift;
    assert!((3.0..5.0).contains(&ratio), "drift ratio {ratio}");
}

#[test]
fn every_step_is_in_the_null_space_of_the_exact_jacobian() {
    let scene = NullSpaceScene::new(params(), 6).unwrap();
    for f in &scene.frames[1..] {
        let j = scene
            .params
            .chain
            .position_jacobian(&f.config, so3anim::chain::JacobianKind::Exact)
            .unwrap();
        // The direction was computed at the step's start, a little before this frame's end:
        // J at the end times it is small but not round-off.
        let moved = &j * &f.direction;
        assert!((f.direction.norm() - 1.0).abs() < 1e-12);
        assert!(moved.norm() < 0.05, "{}", moved.norm());
    }
}

#[test]
fn the_manifest_records_the_residual_per_frame() {
    let scene = NullSpaceScene::new(params(), 4).unwrap();
    let m = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(m["mode"], "jacobian-null-space");
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 4);
    for f in frames {
        assert!(f["residual"].as_f64().unwrap() < 1e-12);
        assert_eq!(f["joint_rotations"].as_array().unwrap().len(), 3);
        assert_eq!(f["direction"].as_array().unwrap().len(), 9);
    }
    assert_eq!(frames[0]["drift"], 0.0);
    assert!(m["largest_residual"].as_f64().unwrap() < 1e-12);
}

#[test]
fn the_layout_fits_every_slide_size() {
    let scene = NullSpaceScene::new(params(), 5).unwrap();
    for (w, h) in SLIDE_SIZES {
        let a = NullSpaceAnimation::new(scene.clone(), w, h);
        for i in [0, 4] {
            let list = a.draw(i).unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
            assert_labels_inside(&list);
            assert_eq!(list.scenes.len(), 1);
            for p in list.overlay.lines.iter().flat_map(|l| &l.points) {
                assert!(p[0].is_finite() && p[1].is_finite());
            }
        }
    }
    let small = NullSpaceAnimation::new(scene, 200, 120)
        .draw(0)
        .unwrap_err()
        .to_string();
    assert!(
        small.starts_with("--size 200x120 is too small for the jacobian --null-space layout"),
        "{small}"
    );
}
