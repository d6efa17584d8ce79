//! The four Jacobians of forward kinematics: exact and on-manifold against central differences, the
//! lecture's exact only at omega = 0 (or along omega) and measurably wrong at 1 rad.

use nalgebra::{DMatrix, DVector, Vector3};
use rand::{Rng, SeedableRng, rngs::StdRng};
use so3anim::chain::{Chain, Configuration, JacobianKind, JointKind, Parameterisation};

fn random_vector(rng: &mut StdRng, scale: f64) -> Vector3<f64> {
    Vector3::new(
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
        rng.random_range(-scale..scale),
    )
}

/// Ball, hinge, extensible bones and a movable base all at once, so every column kind is covered.
fn mixed_chain() -> Chain {
    Chain::new(&[1.0, 0.8, 0.6, 0.5])
        .unwrap()
        .with_joints(vec![
            JointKind::Ball,
            JointKind::hinge(Vector3::new(0.0, 1.0, 1.0)).unwrap(),
            JointKind::Ball,
            JointKind::hinge(Vector3::z()).unwrap(),
        ])
        .unwrap()
        .with_movable_base(true)
        .with_extensible_bones(true)
}

fn random_configuration(chain: &Chain, rng: &mut StdRng) -> Configuration {
    let mut config = chain.rest_configuration();
    config.base_translation = random_vector(rng, 2.0);
    for (w, joint) in config.joint_rotations.iter_mut().zip(chain.joints()) {
        *w = match joint {
            JointKind::Ball => random_vector(rng, 2.0),
            JointKind::Hinge { axis } => axis.into_inner() * rng.random_range(-3.0..3.0),
            JointKind::Prismatic { .. } | JointKind::Fixed => Vector3::zeros(),
        };
    }
    for l in config.bone_lengths.iter_mut() {
        *l *= rng.random_range(0.5..1.5);
    }
    config
}

fn max_abs(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0, |a, &b| a.max(b.abs()))
}

#[test]
fn exact_matches_central_differences_within_1e_7() {
    let chain = mixed_chain();
    let mut rng = StdRng::seed_from_u64(3);
    for _ in 0..40 {
        let config = random_configuration(&chain, &mut rng);
        let exact = chain.end_effector_jacobian(&config, JacobianKind::Exact).unwrap();
        let numeric = chain
            .end_effector_jacobian(&config, JacobianKind::CentralDifference)
            .unwrap();
        assert_eq!(exact.shape(), (6, chain.parameter_count()));
        let err = max_abs(&(&exact - &numeric));
        assert!(err < 1e-7, "max |exact - central| = {err:e}");
    }
}

#[test]
fn manifold_jacobian_matches_differences_of_the_retraction() {
    // d/d delta p(R_i exp(hat delta)) at delta = 0, by central differences of Chain::retract.
    let chain = mixed_chain();
    let mut rng = StdRng::seed_from_u64(4);
    let h = 1e-6;
    for _ in 0..20 {
        let config = random_configuration(&chain, &mut rng);
        let analytic = chain.position_jacobian(&config, JacobianKind::Manifold).unwrap();
        let n = chain.parameter_count();
        for k in 0..n {
            let mut step = DVector::zeros(n);
            step[k] = h;
            let tip = |s: &DVector<f64>| {
                let moved = chain.retract(&config, s, Parameterisation::Manifold).unwrap();
                chain.forward_kinematics(&moved).unwrap().end_effector()
            };
            let numeric = (tip(&step) - tip(&-step.clone())) / (2.0 * h);
            let err = (analytic.column(k) - numeric).norm();
            assert!(err < 1e-7, "column {k}: {err:e}");
        }
    }
}

#[test]
fn lecture_jacobian_is_exact_at_zero_rotation() {
    let chain = mixed_chain();
    let mut rng = StdRng::seed_from_u64(5);
    let mut config = random_configuration(&chain, &mut rng);
    for (w, joint) in config.joint_rotations.iter_mut().zip(chain.joints()) {
        if *joint == JointKind::Ball {
            *w = Vector3::zeros();
        }
    }
    let lecture = chain
        .end_effector_jacobian(&config, JacobianKind::Lecture)
        .unwrap();
    let exact = chain.end_effector_jacobian(&config, JacobianKind::Exact).unwrap();
    assert!(max_abs(&(&lecture - &exact)) < 1e-14);
    // The rest pose too, with the rest lengths.
    let rest = chain.rest_configuration();
    let lecture = chain.position_jacobian(&rest, JacobianKind::Lecture).unwrap();
    let numeric = chain
        .position_jacobian(&rest, JacobianKind::CentralDifference)
        .unwrap();
    assert!(max_abs(&(&lecture - &numeric)) < 1e-8);
}

#[test]
fn lecture_jacobian_is_exact_along_omega_and_wrong_across_it_at_one_radian() {
    let chain = Chain::new(&[1.0, 0.8, 0.6]).unwrap();
    let mut config = chain.rest_configuration();
    let axis = Vector3::new(1.0, 2.0, -2.0) / 3.0;
    config.joint_rotations[1] = axis; // a 1 rad rotation
    let lecture = chain.position_jacobian(&config, JacobianKind::Lecture).unwrap();
    let exact = chain.position_jacobian(&config, JacobianKind::Exact).unwrap();
    let numeric = chain
        .position_jacobian(&config, JacobianKind::CentralDifference)
        .unwrap();
    let block = |j: &DMatrix<f64>| j.fixed_view::<3, 3>(0, 3).into_owned();
    // Along omega_1 both agree: J_l(w) w = w.
    let along = block(&lecture) * axis - block(&numeric) * axis;
    assert!(along.norm() < 1e-8, "{along}");
    // Across it the lecture's form is off by O(|w|): here by far more than the 1e-7 of the exact one.
    let lecture_err = (block(&lecture) - block(&numeric)).amax();
    let exact_err = (block(&exact) - block(&numeric)).amax();
    assert!(lecture_err > 0.05, "lecture error only {lecture_err:e}");
    assert!(exact_err < 1e-7);
    // Its first joint is still at omega = 0, where it is exact.
    let first = |j: &DMatrix<f64>| j.fixed_view::<3, 3>(0, 0).into_owned();
    assert!((first(&lecture) - first(&numeric)).amax() < 1e-8);
}

#[test]
fn exact_jacobian_is_manifold_jacobian_times_right_jacobian() {
    // Ball joint block: -hat(d) W_i J_r(omega_i); check one column by hand at a random pose.
    let chain = Chain::new(&[1.0, 0.8]).unwrap();
    let mut config = chain.rest_configuration();
    config.joint_rotations = vec![Vector3::new(0.3, -0.7, 0.2), Vector3::new(-1.1, 0.4, 0.9)];
    let manifold = chain.position_jacobian(&config, JacobianKind::Manifold).unwrap();
    let exact = chain.position_jacobian(&config, JacobianKind::Exact).unwrap();
    let jr = so3anim::so3::maps::right_jacobian(&config.joint_rotations[1]);
    let expected = manifold.fixed_view::<3, 3>(0, 3) * jr;
    assert!((exact.fixed_view::<3, 3>(0, 3) - expected).norm() < 1e-14);
    // A turn about the last joint's local z moves the tip by (W_1 e_z) x bone: -hat(bone) W_1 e_z.
    let pose = chain.forward_kinematics(&config).unwrap();
    let bone = pose.end_effector() - pose.joint_positions[1];
    let w1 = pose.joint_frames[1];
    let by_hand = (w1 * Vector3::z()).cross(&bone);
    assert!(by_hand.norm() > 0.5);
    assert!((manifold.fixed_view::<3, 1>(0, 5) - by_hand).norm() < 1e-14);
}

#[test]
fn parameter_vectors_of_the_wrong_size_are_rejected() {
    let chain = Chain::new(&[1.0, 0.8]).unwrap();
    let rest = chain.rest_configuration();
    let x = chain.parameters(&rest);
    assert_eq!(x.len(), 6);
    assert_eq!(chain.with_parameters(&rest, &x).unwrap(), rest);
    for bad in [DVector::zeros(5), DVector::from_element(6, f64::NAN)] {
        assert!(matches!(
            chain.with_parameters(&rest, &bad),
            Err(so3anim::Error::Input(_))
        ));
        assert!(matches!(
            chain.retract(&rest, &bad, Parameterisation::AngleAxis),
            Err(so3anim::Error::Input(_))
        ));
    }
}

/// Every joint kind in one general chain: mounted ball, hinge, prismatic and fixed joints with bones
/// in arbitrary directions (some zero), extensible bones and a movable base.
fn general_chain() -> Chain {
    use so3anim::chain::Segment;
    let mount = |x: f64, y: f64, z: f64| nalgebra::Rotation3::from_euler_angles(x, y, z);
    let segment = |kind: JointKind, mount: nalgebra::Rotation3<f64>, bone: Vector3<f64>| Segment {
        kind,
        limits: None,
        mount,
        bone,
    };
    Chain::serial(
        Vector3::new(0.1, -0.2, 0.3),
        vec![
            segment(
                JointKind::Ball,
                mount(0.3, 0.0, -0.5),
                Vector3::new(0.0, 0.0, 0.4),
            ),
            segment(
                JointKind::prismatic(Vector3::new(1.0, -1.0, 0.5)).unwrap(),
                mount(0.0, 0.7, 0.2),
                Vector3::zeros(),
            ),
            segment(
                JointKind::hinge(Vector3::new(0.0, 1.0, 0.0)).unwrap(),
                mount(-0.4, 0.1, 0.9),
                Vector3::new(0.3, 0.2, -0.1),
            ),
            segment(
                JointKind::Fixed,
                mount(1.2, -0.3, 0.0),
                Vector3::new(0.0, 0.25, 0.0),
            ),
            segment(
                JointKind::Ball,
                nalgebra::Rotation3::identity(),
                Vector3::new(0.2, 0.0, 0.0),
            ),
        ],
    )
    .unwrap()
    .with_movable_base(true)
    .with_extensible_bones(true)
}

#[test]
fn the_six_by_n_jacobian_is_exact_for_every_joint_kind_mount_and_bone_direction() {
    let chain = general_chain();
    assert_eq!(chain.parameter_count(), 3 + 1 + 1 + 3 + 5 + 3);
    let mut rng = StdRng::seed_from_u64(9);
    for _ in 0..30 {
        let mut config = chain.rest_configuration();
        config.base_translation = random_vector(&mut rng, 1.0);
        config.joint_rotations[0] = random_vector(&mut rng, 2.0);
        config.joint_displacements[1] = rng.random_range(-0.5..0.5);
        config.joint_rotations[2] = Vector3::new(0.0, 1.0, 0.0) * rng.random_range(-3.0..3.0);
        config.joint_rotations[4] = random_vector(&mut rng, 2.0);
        for l in config.bone_lengths.iter_mut() {
            *l *= rng.random_range(0.5..1.5);
        }
        let numeric = chain
            .end_effector_jacobian(&config, JacobianKind::CentralDifference)
            .unwrap();
        let exact = chain.end_effector_jacobian(&config, JacobianKind::Exact).unwrap();
        let err = max_abs(&(&exact - &numeric));
        assert!(err < 1e-7, "max |exact - central| = {err:e}");
        // The prismatic column moves the tip along the joint's world axis and turns nothing.
        let pose = chain.forward_kinematics(&config).unwrap();
        let axis = Vector3::new(1.0, -1.0, 0.5).normalize();
        let world_axis = pose.joint_frames[1] * axis;
        assert!((exact.fixed_view::<3, 1>(0, 3) - world_axis).norm() < 1e-14);
        assert!(exact.fixed_view::<3, 1>(3, 3).norm() == 0.0);
        // The slider's far end is where the next bone starts.
        let slid = pose.joint_positions[1] + world_axis * config.joint_displacements[1];
        assert!((pose.link_origins[1] - slid).norm() < 1e-14);
        assert_eq!(pose.link_origins[2], pose.joint_positions[2]);
    }
}
