//! Forward kinematics against hand-computed chains and an independent 4x4 twist product, and the
//! geodesic interpolation between configurations.

use std::f64::consts::FRAC_PI_2;

use nalgebra::{Matrix4, Vector3, Vector4};
use rand::{Rng, SeedableRng, rngs::StdRng};
use so3anim::Error;
use so3anim::chain::{Chain, Configuration, JointKind};
use so3anim::so3::exp;

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tol: f64) -> bool {
    (a - b).norm() <= tol
}

fn arm() -> Chain {
    Chain::new(&[1.0, 0.8, 0.6]).unwrap()
}

#[test]
fn rest_pose_is_straight_along_x() {
    let chain = arm();
    let pose = chain.forward_kinematics(&chain.rest_configuration()).unwrap();
    let expected = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.8, 0.0, 0.0], [2.4, 0.0, 0.0]];
    assert_eq!(pose.joint_positions.len(), 4);
    for (p, e) in pose.joint_positions.iter().zip(expected) {
        assert!(close(p, &Vector3::from(e), 1e-15), "{p}");
    }
}

#[test]
fn hand_computed_bent_chains() {
    let chain = arm();
    // Base turned 90 degrees about z: the whole chain lies along y.
    let mut config = chain.rest_configuration();
    config.joint_rotations[0] = Vector3::new(0.0, 0.0, FRAC_PI_2);
    let pose = chain.forward_kinematics(&config).unwrap();
    assert!(close(&pose.end_effector(), &Vector3::new(0.0, 2.4, 0.0), 1e-15));

    // Elbow (joint 1) turned 90 degrees about z, wrist (joint 2) -90 degrees about y:
    // bone 1 goes along y, bone 2 along Rz(90) Ry(-90) e_x = e_z.
    let mut config = chain.rest_configuration();
    config.joint_rotations[1] = Vector3::new(0.0, 0.0, FRAC_PI_2);
    config.joint_rotations[2] = Vector3::new(0.0, -FRAC_PI_2, 0.0);
    config.base_translation = Vector3::new(1.0, 2.0, 3.0);
    let pose = chain.forward_kinematics(&config).unwrap();
    let expected = [[1.0, 2.0, 3.0], [2.0, 2.0, 3.0], [2.0, 2.8, 3.0], [2.0, 2.8, 3.6]];
    for (p, e) in pose.joint_positions.iter().zip(expected) {
        assert!(close(p, &Vector3::from(e), 1e-15), "{p} vs {e:?}");
    }
    // The end effector has the last bone's orientation, whose x axis is the last bone.
    let x = pose.end_orientation() * Vector3::x();
    assert!(close(&x, &Vector3::z(), 1e-15));
}

/// e^(hat xi) = [exp(omega), t; 0, 1], the lecture's twist map, as a plain 4x4 matrix.
fn twist(w: &Vector3<f64>, t: Vector3<f64>) -> Matrix4<f64> {
    let mut g = Matrix4::identity();
    g.fixed_view_mut::<3, 3>(0, 0).copy_from(exp(w).matrix());
    g.fixed_view_mut::<3, 1>(0, 3).copy_from(&t);
    g
}

#[test]
fn matches_the_product_of_twists_on_random_configurations() {
    let mut rng = StdRng::seed_from_u64(7);
    let chain = Chain::new(&[0.7, 1.3, 0.4, 0.9]).unwrap();
    for _ in 0..50 {
        let mut v = || {
            Vector3::new(
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
                rng.random_range(-3.0..3.0),
            )
        };
        let config = Configuration {
            base_translation: v(),
            joint_rotations: (0..4).map(|_| v()).collect(),
            joint_displacements: vec![0.0; 4],
            bone_lengths: vec![0.7, 1.3, 0.4, 0.9],
        };
        let pose = chain.forward_kinematics(&config).unwrap();
        // G = e^xi_0 e^xi_1 ... e^xi_n with xi_0 = (omega_0, T_0), xi_i = (omega_i, (l_i, 0, 0)),
        // xi_n = (0, (l_n, 0, 0)); joint k sits at the origin of the product of the first k + 1.
        let mut g = twist(&config.joint_rotations[0], config.base_translation);
        for k in 0..=4 {
            let origin = g * Vector4::new(0.0, 0.0, 0.0, 1.0);
            assert!(close(&pose.joint_positions[k], &origin.xyz(), 1e-12), "joint {k}");
            let w = if k + 1 < 4 {
                config.joint_rotations[k + 1]
            } else {
                Vector3::zeros()
            };
            if k < 4 {
                let frame = pose.joint_frames[k].matrix();
                assert!((frame - g.fixed_view::<3, 3>(0, 0)).norm() < 1e-12, "frame {k}");
                g *= twist(&w, Vector3::new(config.bone_lengths[k], 0.0, 0.0));
            }
        }
    }
}

#[test]
fn bad_bone_lengths_are_rejected_with_the_bone_named() {
    for (lengths, needle) in [
        (vec![1.0, 0.0, 0.6], "bone 1 has length 0"),
        (vec![1.0, 0.8, -0.6], "bone 2 has length -0.6"),
        (vec![f64::NAN], "bone 0 has length NaN"),
        (vec![], "at least one bone"),
    ] {
        match Chain::new(&lengths) {
            Err(Error::Input(msg)) => assert!(msg.contains(needle), "{msg}"),
            other => panic!("{lengths:?}: expected an input error, got {other:?}"),
        }
    }
    let chain = arm();
    let mut config = chain.rest_configuration();
    config.bone_lengths[0] = -1.0;
    assert!(matches!(chain.forward_kinematics(&config), Err(Error::Input(_))));
    config.bone_lengths.pop();
    assert!(matches!(chain.forward_kinematics(&config), Err(Error::Input(_))));
}

#[test]
fn hinge_rotations_off_the_axis_are_rejected() {
    let chain = arm()
        .with_joints(vec![
            JointKind::Ball,
            JointKind::hinge(Vector3::z()).unwrap(),
            JointKind::Ball,
        ])
        .unwrap();
    let mut config = chain.rest_configuration();
    config.joint_rotations[1] = Vector3::new(0.0, 0.0, 0.5);
    assert!(chain.forward_kinematics(&config).is_ok());
    config.joint_rotations[1] = Vector3::new(0.1, 0.0, 0.5);
    assert!(matches!(chain.forward_kinematics(&config), Err(Error::Input(_))));
    assert!(JointKind::hinge(Vector3::zeros()).is_err());
}

#[test]
fn interpolation_follows_the_geodesic_joint_by_joint() {
    let chain = arm();
    let a = chain.rest_configuration();
    let mut b = a.clone();
    b.joint_rotations[0] = Vector3::new(0.0, 0.0, 1.2);
    b.joint_rotations[2] = Vector3::new(0.4, -0.3, 0.9);
    // The ends are the two configurations.
    let p0 = chain.interpolate_pose(&a, &b, 0.0).unwrap();
    let p1 = chain.interpolate_pose(&a, &b, 1.0).unwrap();
    assert_eq!(p0, chain.forward_kinematics(&a).unwrap());
    for (p, q) in p1
        .joint_positions
        .iter()
        .zip(&chain.forward_kinematics(&b).unwrap().joint_positions)
    {
        assert!(close(p, q, 1e-12));
    }
    // Halfway, the base has turned half the angle about the same axis.
    let half = chain.interpolate_configuration(&a, &b, 0.5).unwrap();
    assert!(close(
        &half.joint_rotations[0],
        &Vector3::new(0.0, 0.0, 0.6),
        1e-12
    ));
    // Bones keep their length all along.
    for s in [0.1, 0.33, 0.77] {
        let pose = chain.interpolate_pose(&a, &b, s).unwrap();
        for (i, l) in [1.0, 0.8, 0.6].iter().enumerate() {
            let bone = (pose.joint_positions[i + 1] - pose.joint_positions[i]).norm();
            assert!((bone - l).abs() < 1e-12);
        }
    }
}

#[test]
fn interpolation_between_far_rotations_takes_the_short_way() {
    // From 170 degrees to -170 degrees about z the geodesic passes through 180, not through 0.
    let chain = Chain::new(&[1.0]).unwrap();
    let deg = std::f64::consts::PI / 180.0;
    let a = Configuration {
        joint_rotations: vec![Vector3::new(0.0, 0.0, 170.0 * deg)],
        ..chain.rest_configuration()
    };
    let b = Configuration {
        joint_rotations: vec![Vector3::new(0.0, 0.0, -170.0 * deg)],
        ..chain.rest_configuration()
    };
    let mid = chain.interpolate_pose(&a, &b, 0.5).unwrap();
    assert!(
        close(&mid.end_effector(), &Vector3::new(-1.0, 0.0, 0.0), 1e-12),
        "{}",
        mid.end_effector()
    );
}

/// (joint angles about x, y, z of each of the three ball joints, end effector position) from
/// ikpy 4.2.1's forward kinematics of the peer chain, an independent implementation; made by this
/// script (run with the python of shared/peers/setup.sh):
///
/// ```text
/// # Reference end-effector positions from ikpy's forward kinematics (an independent implementation):
/// # the peer's chain (bones 1.0, 0.8, 0.6, each ball joint as revolute links about x, y, z), at
/// # joint angles drawn with numpy seed 5. Prints Rust array literals for tests/chain/fk.rs.
/// import numpy as np
/// from ikpy.chain import Chain
/// from ikpy.link import OriginLink, URDFLink
/// lengths = [1.0, 0.8, 0.6]
/// links = [OriginLink()]
/// for b, L in enumerate(lengths):
///     for k, ax in enumerate(([1, 0, 0], [0, 1, 0], [0, 0, 1])):
///         off = [lengths[b - 1], 0, 0] if (k == 0 and b > 0) else [0, 0, 0]
///         links.append(URDFLink(name=f"j{b}{k}", origin_translation=off, origin_orientation=[0, 0, 0], rotation=ax))
/// links.append(URDFLink(name="tip", origin_translation=[lengths[-1], 0, 0], origin_orientation=[0, 0, 0], rotation=None, joint_type="fixed"))
/// chain = Chain(links, active_links_mask=[False] + [True] * 9 + [False])
/// rng = np.random.default_rng(5)
/// for _ in range(6):
///     q = rng.uniform(-2.0, 2.0, 9)
///     tip = chain.forward_kinematics([0.0] + list(q) + [0.0])[:3, 3]
///     print("    ([" + ", ".join(repr(float(v)) for v in q) + "], [" + ", ".join(repr(float(v)) for v in tip) + "]),")
/// ```
const IKPY_REFERENCE: [([f64; 9], [f64; 3]); 6] = [
    (
        [
            1.2200116949815207,
            1.231763158945975,
            0.061302244168568,
            -0.8567944796474336,
            -1.7842771904733743,
            -0.4665244768579271,
            -0.3661071783200054,
            -1.8188992243902193,
            -1.8049691570913278,
        ],
        [1.1994186607903128, 0.36140152999975916, -0.34756032276160165],
    ),
    (
        [
            1.9967044602602857,
            0.6094764463519509,
            -1.0619591933207042,
            -0.2602097910994319,
            1.8967447730370215,
            1.5907104324341952,
            1.3769241504349639,
            -0.43038134266088734,
            -0.027907925073029638,
        ],
        [0.9557368147333246, 1.3248174379542719, 0.34874626779255397],
    ),
    (
        [
            0.7067574073242642,
            -1.7567891481677758,
            0.22238446768289366,
            -0.9141935818795939,
            1.5186046933396886,
            -1.743142250751236,
            0.7167261320854599,
            1.4803540093100134,
            -1.0907258993563675,
        ],
        [-0.8856910132797383, -0.28303073541961865, 0.15587541183101988],
    ),
    (
        [
            1.581792957656504,
            1.48878187209734,
            -1.925931129319157,
            0.8299822693487093,
            -1.9952012656526854,
            0.013455862214657888,
            -0.25333179129738914,
            -1.1869886555417408,
            -0.7002294216975757,
        ],
        [0.2141516686671809, -0.6989607943209081, 0.1000073387234468],
    ),
    (
        [
            1.2248613241081743,
            -0.7341916503820394,
            -1.4038456658657767,
            0.7940479612732432,
            -0.20582359695849517,
            1.195757963852536,
            -1.0579341707753143,
            -0.7208613827268548,
            1.1995181042198135,
        ],
        [0.5767540700289089, -1.3654534070356243, -0.44499639857939766],
    ),
    (
        [
            0.028272555693565238,
            0.025540005686283784,
            -1.055223486416546,
            -1.941854878544747,
            1.7328956009017347,
            -1.65669683565268,
            1.37970720589444,
            -0.5284770443539331,
            1.8040919247831977,
        ],
        [0.8229757027598342, -1.3253165908481004, 0.6638386711895151],
    ),
];

#[test]
fn matches_ikpy_forward_kinematics_of_the_peer_chain() {
    // Each ikpy ball joint is three revolute links about x, y, z: R = Rx(a) Ry(b) Rz(c), which is
    // the angle-axis rotation log(Rx(a) Ry(b) Rz(c)) here.
    let chain = arm();
    for (angles, tip) in IKPY_REFERENCE {
        let mut config = chain.rest_configuration();
        for (b, w) in config.joint_rotations.iter_mut().enumerate() {
            let [a, bb, c] = [angles[3 * b], angles[3 * b + 1], angles[3 * b + 2]];
            let r = exp(&Vector3::new(a, 0.0, 0.0))
                * exp(&Vector3::new(0.0, bb, 0.0))
                * exp(&Vector3::new(0.0, 0.0, c));
            *w = so3anim::so3::log(&r);
        }
        let pose = chain.forward_kinematics(&config).unwrap();
        assert!(
            close(&pose.end_effector(), &Vector3::from(tip), 1e-12),
            "{} vs {tip:?}",
            pose.end_effector()
        );
    }
}
