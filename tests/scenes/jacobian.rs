//! `jacobian`: the three Jacobians of the sweep against central differences computed here, the
//! lecture's error (0 at omega = 0, growing, exact along omega as the lecture says), the singular
//! values, the manifest, and the layout at every slide size.

use crate::support::{SLIDE_SIZES, assert_labels_inside};
use nalgebra::{DMatrix, Unit, Vector3};
use so3anim::chain::{Chain, JacobianKind};
use so3anim::draw::animation::{Animation, JacobianAnimation};
use so3anim::scene::jacobian::{JacobianParams, JacobianScene};
use so3anim::so3::euler::from_euler_xyz_degrees as euler;

fn params(start_bent: bool) -> JacobianParams {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let mut start = chain.rest_configuration();
    if start_bent {
        start.joint_rotations[0] = so3anim::so3::log(&euler(0.0, 0.0, 30.0));
        start.joint_rotations[2] = so3anim::so3::log(&euler(0.0, 40.0, 0.0));
    }
    JacobianParams {
        chain,
        start,
        joint: 1,
        axis: Unit::new_normalize(Vector3::new(0.0, 0.6, 0.8)),
    }
}

/// Central differences of the end effector in the angle-axis parameters, through forward
/// kinematics only (step 1e-5: truncation ~1e-10, round-off ~1e-11).
fn central_differences(chain: &Chain, config: &so3anim::chain::Configuration) -> DMatrix<f64> {
    let h = 1e-5;
    let n = config.joint_rotations.len();
    let mut j = DMatrix::zeros(3, 3 * n);
    for i in 0..n {
        for c in 0..3 {
            let tip = |sign: f64| {
                let mut moved = config.clone();
                moved.joint_rotations[i][c] += sign * h;
                chain.forward_kinematics(&moved).unwrap().end_effector()
            };
            j.set_column(3 * i + c, &((tip(1.0) - tip(-1.0)) / (2.0 * h)));
        }
    }
    j
}

#[test]
fn exact_and_numeric_jacobians_match_central_differences_of_fk() {
    for bent in [false, true] {
        let scene = JacobianScene::new(params(bent), 7).unwrap();
        for i in 0..7 {
            let s = scene.frame(i);
            let reference = central_differences(&scene.params.chain, &s.config);
            let exact = s.jacobian(JacobianKind::Exact);
            let numeric = s.jacobian(JacobianKind::CentralDifference);
            assert!((exact - &reference).abs().max() < 1e-8, "frame {i}: exact off");
            assert!(
                (numeric - &reference).abs().max() < 1e-8,
                "frame {i}: numeric off"
            );
            assert!(s.numeric_error < 1e-8, "frame {i}: {}", s.numeric_error);
            if i > 0 {
                // Away from omega = 0 the lecture's Jacobian is not the derivative.
                assert!(
                    (s.jacobian(JacobianKind::Lecture) - &reference).abs().max() > 1e-3,
                    "frame {i}"
                );
            }
        }
    }
}

#[test]
fn the_lecture_error_is_zero_at_omega_zero_grows_and_vanishes_along_omega() {
    let scene = JacobianScene::new(params(false), 5).unwrap();
    let first = &scene.dense[0];
    assert_eq!(first.angle, 0.0);
    assert!(first.lecture_error < 1e-15 && first.lecture_error_joint < 1e-15);
    // The joint's columns: growing with |omega| all the way to 0.95 pi.
    for w in scene.dense.windows(2) {
        assert!(
            w[1].lecture_error_joint > w[0].lecture_error_joint,
            "not growing at {} rad",
            w[1].angle
        );
    }
    let last = scene.dense.last().unwrap();
    assert!(last.lecture_error_joint > 0.9, "{}", last.lecture_error_joint);
    // J_l(w) w = w: along omega the lecture is exact, at every |omega|.
    for s in &scene.dense {
        assert!(
            s.lecture_error_along < 1e-12,
            "{} at {}",
            s.lecture_error_along,
            s.angle
        );
    }
    // With the other joints bent, the whole Jacobian's error starts above 0 but joint K's does not.
    let bent = JacobianScene::new(params(true), 5).unwrap();
    assert!(bent.dense[0].lecture_error > 0.01);
    assert!(bent.dense[0].lecture_error_joint < 1e-15);
}

#[test]
fn the_lecture_error_of_the_joint_is_that_of_the_left_jacobian() {
    // At the rest pose, joint 1's block is -hat(d) (J_l - I) against -hat(d) J_l with d the lever:
    // its relative error is ||hat(d)(J_l - I)||_F / ||hat(d) J_l||_F, computed here directly.
    let scene = JacobianScene::new(params(false), 5).unwrap();
    for s in scene.dense.iter().step_by(20) {
        let w = s.config.joint_rotations[1];
        let jl = so3anim::so3::maps::left_jacobian(&w);
        let lever = s.pose.end_effector() - s.pose.joint_positions[1];
        let d = so3anim::so3::maps::hat(&lever);
        let expected = (d * (jl - nalgebra::Matrix3::identity())).norm() / (d * jl).norm();
        let got = s.lecture_error_joint;
        assert!(
            (got - expected).abs() < 1e-12 * expected.max(1.0),
            "{got} vs {expected}"
        );
    }
}

#[test]
fn singular_values_are_sorted_and_carry_the_frobenius_norm() {
    let scene = JacobianScene::new(params(true), 4).unwrap();
    for i in 0..4 {
        let s = scene.frame(i);
        for (j, (sigma, u)) in s.jacobians.iter().zip(&s.singular) {
            assert!(sigma[0] >= sigma[1] && sigma[1] >= sigma[2] && sigma[2] >= 0.0);
            let sum: f64 = sigma.iter().map(|v| v * v).sum();
            assert!((sum - j.norm_squared()).abs() < 1e-10 * sum);
            // J^T u_i has norm sigma_i.
            for (k, sigma_k) in sigma.iter().enumerate() {
                let v = j.transpose() * u.column(k);
                assert!((v.norm() - sigma_k).abs() < 1e-9, "{} vs {sigma_k}", v.norm());
            }
        }
    }
    // The rest pose at omega = 0 is straight: every column is perpendicular to x, sigma_3 = 0.
    let straight = JacobianScene::new(params(false), 2).unwrap().frame(0);
    assert!(straight.singular[1].0[2] < 1e-12);
}

#[test]
fn the_manifest_holds_every_jacobian_row_major_with_named_columns() {
    let scene = JacobianScene::new(params(true), 3).unwrap();
    let m = serde_json::to_value(scene.manifest((640, 360))).unwrap();
    assert_eq!(m["mode"], "jacobian");
    assert_eq!(m["joint"], 1);
    let columns = m["columns"].as_array().unwrap();
    assert_eq!(columns.len(), 9);
    assert_eq!(columns[3], "joint 1 ωx");
    let frames = m["frames"].as_array().unwrap();
    assert_eq!(frames.len(), 3);
    let s = scene.frame(2);
    for (name, kind) in [
        ("exact", JacobianKind::Exact),
        ("lecture", JacobianKind::Lecture),
        ("numeric", JacobianKind::CentralDifference),
    ] {
        let rows = frames[2]["jacobian"][name].as_array().unwrap();
        assert_eq!(rows.len(), 3);
        let j = s.jacobian(kind);
        for (r, row) in rows.iter().enumerate() {
            let row = row.as_array().unwrap();
            assert_eq!(row.len(), 9);
            for (c, v) in row.iter().enumerate() {
                assert_eq!(v.as_f64().unwrap(), j[(r, c)], "{name} ({r}, {c})");
            }
        }
        assert_eq!(frames[2]["singular_values"][name].as_array().unwrap().len(), 3);
    }
    // Joint 1's angle-axis vector is |omega| a; the others keep the start.
    let w: Vec<f64> = frames[2]["joint_rotations"][1]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let angle = frames[2]["angle"].as_f64().unwrap();
    assert!((angle - 0.95 * std::f64::consts::PI).abs() < 1e-12);
    assert!((w[1] - 0.6 * angle).abs() < 1e-12 && (w[2] - 0.8 * angle).abs() < 1e-12);
    assert_eq!(frames[0]["lecture_relative_error_joint"], 0.0);
    assert_eq!(frames[2]["bones"], serde_json::json!([1.0, 0.8, 0.6]));
}

#[test]
fn a_chain_with_extensible_bones_and_a_movable_base_has_their_columns() {
    let chain = Chain::new(&[1.0, 0.5])
        .unwrap()
        .with_extensible_bones(true)
        .with_movable_base(true);
    let start = chain.rest_configuration();
    let scene = JacobianScene::new(
        JacobianParams {
            chain,
            start,
            joint: 0,
            axis: Unit::new_normalize(Vector3::z()),
        },
        3,
    )
    .unwrap();
    assert_eq!(
        scene.column_names()[6..],
        ["bone 0 length", "bone 1 length", "base x", "base y", "base z"]
    );
    let s = scene.frame(1);
    assert_eq!(s.jacobian(JacobianKind::Exact).ncols(), 11);
    assert!(s.numeric_error < 1e-8);
}

#[test]
fn a_joint_that_is_not_a_ball_joint_is_refused() {
    let chain = Chain::new(&[1.0, 0.5])
        .unwrap()
        .with_joints(vec![
            so3anim::chain::JointKind::Ball,
            so3anim::chain::JointKind::hinge(Vector3::z()).unwrap(),
        ])
        .unwrap();
    let start = chain.rest_configuration();
    let e = JacobianScene::new(
        JacobianParams {
            chain,
            start,
            joint: 1,
            axis: Unit::new_normalize(Vector3::z()),
        },
        3,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("hinge") && e.contains("--joint 0"), "{e}");
}

#[test]
fn the_layout_fits_every_slide_size_and_names_a_size_when_too_small() {
    let scenes = [
        JacobianScene::new(params(false), 4).unwrap(),
        JacobianScene::new(params(true), 4).unwrap(),
    ];
    for (w, h) in SLIDE_SIZES {
        for s in &scenes {
            let a = JacobianAnimation::new(s.clone(), w, h);
            for i in [0, 3] {
                let list = a.draw(i).unwrap_or_else(|e| panic!("{w}x{h}: {e}"));
                assert_labels_inside(&list);
                assert_eq!(list.scenes.len(), 3);
                for v in &list.scenes {
                    let r = v.viewport;
                    assert!(r.x >= 0.0 && r.y >= 0.0 && r.x + r.w <= w as f32 && r.y + r.h <= h as f32);
                }
                for p in list.overlay.lines.iter().flat_map(|l| &l.points) {
                    assert!(p[0].is_finite() && p[1].is_finite());
                }
            }
        }
    }
    let small = JacobianAnimation::new(scenes[0].clone(), 200, 120)
        .draw(0)
        .unwrap_err()
        .to_string();
    assert!(
        small.starts_with("--size 200x120 is too small for the jacobian layout: give at least "),
        "{small}"
    );
}
