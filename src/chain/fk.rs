//! Forward kinematics: the world frame of every joint, and the geodesic interpolation between two
//! configurations used to draw smooth in-between frames.
//!
//! With G_i = [R_i, t_i; 0, 1] = e^(hat xi_i) (the lecture's twist map, R_i = exp(hat omega_i)),
//! joint k's world frame is G_0 G_1 ... G_k. In general (see [`model`](super::model)), with the
//! mounts M_k, bone directions u_k and prismatic displacements d_k along a_k:
//!
//! ```text
//! W_k = W_{k-1} M_k R_k,   p_0 = T_0,   p_{k+1} = p_k + W_k (d_k a_k + l_k u_k),   frame of joint k = (W_k, p_k)
//! ```
//!
//! (the lecture's chain: M_k = I, u_k = e_x, no d_k), and the end effector (joint n) has position
//! p_n and orientation W_{n-1} ("the orientation of the end effector is the same as the last
//! bone"; for a URDF arm, the tip link's frame).

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::chain::model::{Chain, Configuration, JointKind};
use crate::chain::parameters::relative_rotation;
use crate::error::Result;
use crate::so3::maps::{exp, log};

/// Where every joint of a chain is: world positions and orientations of joints 0 .. n (n = the end
/// effector).
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// p_0 (the base) .. p_n (the end effector), world coordinates.
    pub joint_positions: Vec<Vector3<f64>>,
    /// W_0 .. W_{n-1}, and W_{n-1} again for the end effector: the world orientation of each joint's
    /// frame after its motion (in the lecture's chains its x axis is the direction of the bone that
    /// starts there).
    pub joint_frames: Vec<Rotation3<f64>>,
    /// p_k + W_k d_k a_k for joints 0 .. n-1: where the link a joint moves starts, the far end of a
    /// prismatic joint's slider (p_k itself for every other joint).
    pub link_origins: Vec<Vector3<f64>>,
}

impl Pose {
    /// An empty pose with room for a chain of `n` joints.
    fn with_capacity(n: usize) -> Pose {
        Pose {
            joint_positions: Vec::with_capacity(n + 1),
            joint_frames: Vec::with_capacity(n + 1),
            link_origins: Vec::with_capacity(n),
        }
    }

    /// p_n, the end effector position.
    pub fn end_effector(&self) -> Vector3<f64> {
        self.joint_positions[self.joint_positions.len() - 1]
    }

    /// W_{n-1}, the end effector orientation.
    pub fn end_orientation(&self) -> Rotation3<f64> {
        self.joint_frames[self.joint_frames.len() - 1]
    }

    /// Joint k's world frame as a rigid transform x -> W_k x + p_k.
    pub fn frame(&self, k: usize) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::from(self.joint_positions[k]),
            UnitQuaternion::from_rotation_matrix(&self.joint_frames[k]),
        )
    }
}

/// Forward kinematics of a configuration (no checks; see [`Chain::forward_kinematics`]), each local
/// rotation R_i = exp(hat(omega_i)) computed as the walk reaches it (none for omega_i = 0).
pub(crate) fn pose_of(chain: &Chain, config: &Configuration) -> Pose {
    let mut pose = Pose::with_capacity(config.joint_rotations.len());
    walk(chain, config, &mut pose, |i| {
        let omega = &config.joint_rotations[i];
        (*omega != Vector3::zeros()).then(|| exp(omega))
    });
    pose
}

/// Forward kinematics of `config` given its local rotations R_i = exp(hat(omega_i)).
pub(crate) fn pose_from_rotations(
    chain: &Chain,
    config: &Configuration,
    rotations: &[Rotation3<f64>],
) -> Pose {
    let mut pose = Pose::with_capacity(rotations.len());
    pose_into(chain, config, rotations, &mut pose);
    pose
}

/// [`pose_from_rotations`] written into `pose`, whose vectors are reused (the solvers' trials
/// allocate nothing once their buffers have grown).
pub(crate) fn pose_into(
    chain: &Chain,
    config: &Configuration,
    rotations: &[Rotation3<f64>],
    pose: &mut Pose,
) {
    walk(chain, config, pose, |i| Some(rotations[i]));
}

/// The walk of forward kinematics (the formulas of the module docs) into `pose`, with joint i's
/// local rotation `rotation(i)`, `None` for the identity. An identity mount or rotation and a
/// zero bone are skipped rather than multiplied or added: the same values, fewer products (a
/// URDF arm's fixed joints have all three).
fn walk(
    chain: &Chain,
    config: &Configuration,
    pose: &mut Pose,
    rotation: impl Fn(usize) -> Option<Rotation3<f64>>,
) {
    pose.joint_positions.clear();
    pose.joint_frames.clear();
    pose.link_origins.clear();
    let mut position = config.base_translation;
    let mut frame = Rotation3::identity();
    let segments = chain
        .joints()
        .iter()
        .zip(chain.mounts())
        .zip(chain.bone_directions());
    for (i, ((kind, mount), direction)) in segments.enumerate() {
        if chain.is_mounted(i) {
            frame *= mount;
        }
        if let Some(r) = rotation(i) {
            frame *= r;
        }
        pose.joint_positions.push(position);
        pose.joint_frames.push(frame);
        if let JointKind::Prismatic { axis } = kind {
            position += frame * (axis.into_inner() * config.joint_displacements[i]);
        }
        pose.link_origins.push(position);
        let length = config.bone_lengths[i];
        if length != 0.0 {
            position += frame * (direction.into_inner() * length);
        }
    }
    pose.joint_positions.push(position);
    pose.joint_frames.push(frame);
}

impl Chain {
    /// Forward kinematics: every joint's world frame and the end effector, after checking that
    /// `config` fits this chain ([`Chain::check_configuration`]).
    pub fn forward_kinematics(&self, config: &Configuration) -> Result<Pose> {
        self.check_configuration(config)?;
        Ok(pose_of(self, config))
    }

    /// The configuration a fraction `s` in [0, 1] of the way from `a` to `b`, each ball joint along
    /// the geodesic of SO(3), every other value linearly:
    ///
    /// ```text
    /// R_i(s) = R_a exp(s log(R_a^T R_b)),   theta_i(s) = (1 - s) theta_a + s theta_b,   d_i, l_i, T_0 likewise
    /// ```
    ///
    /// A hinge turns through the angles between its two values, as a solver step moved it (never
    /// the other way round, through a limit). `s` outside [0, 1] is clamped. Both configurations
    /// must fit this chain.
    pub fn interpolate_configuration(
        &self,
        a: &Configuration,
        b: &Configuration,
        s: f64,
    ) -> Result<Configuration> {
        self.check_configuration(a)?;
        self.check_configuration(b)?;
        let s = if s.is_finite() { s.clamp(0.0, 1.0) } else { 0.0 };
        let joint_rotations = a
            .joint_rotations
            .iter()
            .zip(&b.joint_rotations)
            .zip(self.joints())
            .map(|((wa, wb), kind)| match kind {
                JointKind::Ball => {
                    let step = relative_rotation(wa, wb) * s;
                    log(&(exp(wa) * exp(&step)))
                }
                _ => wa * (1.0 - s) + wb * s,
            })
            .collect();
        let blend = |xa: &[f64], xb: &[f64]| -> Vec<f64> {
            xa.iter()
                .zip(xb)
                .map(|(va, vb)| (1.0 - s) * va + s * vb)
                .collect()
        };
        Ok(Configuration {
            base_translation: a.base_translation * (1.0 - s) + b.base_translation * s,
            joint_rotations,
            joint_displacements: blend(&a.joint_displacements, &b.joint_displacements),
            bone_lengths: blend(&a.bone_lengths, &b.bone_lengths),
        })
    }

    /// The pose (joint world positions and frames) a fraction `s` of the way from `a` to `b` along
    /// [`Chain::interpolate_configuration`]; for `--substeps` frames between solver iterations.
    pub fn interpolate_pose(&self, a: &Configuration, b: &Configuration, s: f64) -> Result<Pose> {
        Ok(pose_of(self, &self.interpolate_configuration(a, b, s)?))
    }
}
