//! The Jacobian of forward kinematics with respect to the free parameters, four ways.
//!
//! For a ball joint i, with d_i = p_n - p_i (joint i to the end effector, world), W_i the world
//! frame of joint i and A_i = W_i R_i^T its parent's, moving R_i by R_i exp(hat(delta)) moves the end
//! effector by
//!
//! ```text
//! dp_n / d delta_i = -hat(d_i) W_i                      (on the manifold, at delta = 0)
//! ```
//!
//! and the angle-axis Jacobians follow from how omega_i moves R_i:
//!
//! ```text
//! exact:    exp(omega + d) = exp(omega) exp(hat(J_r(omega) d))  =>  dp_n / d omega_i = -hat(d_i) W_i J_r(omega_i)
//!                                                                                = -hat(d_i) A_i J_l(omega_i)
//! lecture:  d exp(hat omega) / d theta^k = hat(e_k) exp(hat omega)  =>  dp_n / d omega_i = -hat(d_i) A_i
//! ```
//!
//! The lecture's form drops J_l(omega_i): it is exact where J_l = I on the relevant vector, at
//! omega_i = 0 or for a change along omega_i, and off by O(|omega_i|) elsewhere. A hinge with axis a
//! has the column -hat(d_i) W_i a in every form (a change along the axis is exact), a prismatic
//! joint the column W_i a, a fixed joint none. Bone b's length moves the end effector by W_b u_b
//! (W_b e_x in the lecture's chains), and T_0 by the identity.
//!
//! The end effector's orientation R_e = W_{n-1} is differentiated in its own frame,
//! R_e(x + dx) ~ R_e exp(hat(J_o dx)): the ball-joint block is W_e^T W_i (times J_r(omega_i) or
//! R_i^T as above), a hinge's column W_e^T W_i a; prismatic joints, lengths and T_0 do not rotate
//! it. Stacked, [position; orientation] is the 6 x n Jacobian of the tip pose, exact for ball,
//! hinge and prismatic joints alike (central differences in `tests/chain_jacobian.rs` check it).

use nalgebra::{DMatrix, Matrix3};

use crate::chain::fk::{Pose, pose_of};
use crate::chain::model::{Chain, Configuration, JointKind, Parameterisation};

use crate::error::Result;
use crate::so3::maps::{exp, log, right_jacobian};

/// Which Jacobian of forward kinematics to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JacobianKind {
    /// The lecture's, d exp(hat omega) / d theta = (d hat omega / d theta) exp(hat omega): exact only at
    /// omega = 0 or along omega.
    Lecture,
    /// The exact derivative with respect to the angle-axis components, through the right Jacobian
    /// J_r(omega) of SO(3).
    Exact,
    /// Central differences of forward kinematics in the angle-axis parameters, step
    /// [`CENTRAL_DIFFERENCE_STEP`]; accurate to about 1e-9.
    CentralDifference,
    /// The derivative at delta = 0 of the on-manifold parameterisation R_i <- R_i exp(hat(delta_i)).
    /// Steps taken with it must be applied with [`Parameterisation::Manifold`].
    Manifold,
}

/// The step h of the central differences (f(x + h) - f(x - h)) / 2h: truncation error ~ h^2,
/// round-off ~ 1e-16 / h, both ~ 1e-10 here.
pub const CENTRAL_DIFFERENCE_STEP: f64 = 1e-6;

impl JacobianKind {
    /// The Jacobians `ik --jacobian` offers, with their names: the default first.
    pub const NAMED: [(&'static str, JacobianKind); 4] = [
        ("exact", JacobianKind::Exact),
        ("manifold", JacobianKind::Manifold),
        ("lecture", JacobianKind::Lecture),
        ("numeric", JacobianKind::CentralDifference),
    ];

    /// The name `ik --jacobian` and the manifests use.
    pub fn name(self) -> &'static str {
        match self {
            JacobianKind::Manifold => "manifold",
            JacobianKind::Exact => "exact",
            JacobianKind::Lecture => "lecture",
            JacobianKind::CentralDifference => "numeric",
        }
    }

    /// How a step computed with this Jacobian is applied to a configuration.
    pub fn parameterisation(self) -> Parameterisation {
        match self {
            JacobianKind::Manifold => Parameterisation::Manifold,
            JacobianKind::Lecture | JacobianKind::Exact | JacobianKind::CentralDifference => {
                Parameterisation::AngleAxis
            }
        }
    }
}

impl Chain {
    /// The 3 x [`Chain::parameter_count`] Jacobian of the end-effector position p_n with respect to
    /// the free parameters, computed the `kind` way.
    pub fn position_jacobian(&self, config: &Configuration, kind: JacobianKind) -> Result<DMatrix<f64>> {
        self.check_configuration(config)?;
        Ok(self.jacobian_unchecked(config, &pose_of(self, config), kind, false))
    }

    /// The 6 x [`Chain::parameter_count`] Jacobian of the end effector: rows 0-2 its position (as
    /// [`Chain::position_jacobian`]), rows 3-5 its orientation in its own frame,
    /// R_e(x + dx) ~ R_e exp(hat(J_o dx)).
    pub fn end_effector_jacobian(&self, config: &Configuration, kind: JacobianKind) -> Result<DMatrix<f64>> {
        self.check_configuration(config)?;
        Ok(self.jacobian_unchecked(config, &pose_of(self, config), kind, true))
    }

    /// The Jacobian at `config`, whose pose is `pose`; 3 rows, or 6 `with_orientation`.
    pub(crate) fn jacobian_unchecked(
        &self,
        config: &Configuration,
        pose: &Pose,
        kind: JacobianKind,
        with_orientation: bool,
    ) -> DMatrix<f64> {
        let mut jac = DMatrix::zeros(0, 0);
        self.jacobian_into(config, pose, kind, with_orientation, &mut jac);
        jac
    }

    /// [`Chain::jacobian_unchecked`] written into `jac`, whose storage is reused when it has the
    /// right shape (a solver step allocates no Jacobian).
    pub(crate) fn jacobian_into(
        &self,
        config: &Configuration,
        pose: &Pose,
        kind: JacobianKind,
        with_orientation: bool,
        jac: &mut DMatrix<f64>,
    ) {
        if kind == JacobianKind::CentralDifference {
            *jac = self.central_difference_jacobian(config, pose, with_orientation);
            return;
        }
        let rows = if with_orientation { 6 } else { 3 };
        if jac.shape() == (rows, self.parameter_count()) {
            jac.fill(0.0);
        } else {
            *jac = DMatrix::zeros(rows, self.parameter_count());
        }
        let tip = pose.end_effector();
        let end_frame_t = pose.end_orientation().transpose();
        let mut k = 0;
        for (i, (w, joint)) in config.joint_rotations.iter().zip(self.joints()).enumerate() {
            let frame = pose.joint_frames[i].matrix();
            // -hat(d_i) W_i column by column: -d_i x W_i e_c = W_i e_c x d_i.
            let lever = tip - pose.joint_positions[i];
            let position_block = Matrix3::from_columns(&[
                frame.column(0).cross(&lever),
                frame.column(1).cross(&lever),
                frame.column(2).cross(&lever),
            ]);
            let orientation_block = || end_frame_t.matrix() * frame;
            match joint {
                JointKind::Ball => {
                    let to_tangent: Option<Matrix3<f64>> = match kind {
                        JacobianKind::Manifold => None,
                        JacobianKind::Exact => Some(right_jacobian(w)),
                        _ => Some(exp(w).matrix().transpose()),
                    };
                    let along = |block: Matrix3<f64>| to_tangent.map_or(block, |t| block * t);
                    jac.fixed_view_mut::<3, 3>(0, k).copy_from(&along(position_block));
                    if with_orientation {
                        jac.fixed_view_mut::<3, 3>(3, k)
                            .copy_from(&along(orientation_block()));
                    }
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    jac.fixed_view_mut::<3, 1>(0, k)
                        .copy_from(&(position_block * axis.into_inner()));
                    if with_orientation {
                        jac.fixed_view_mut::<3, 1>(3, k)
                            .copy_from(&(orientation_block() * axis.into_inner()));
                    }
                    k += 1;
                }
                JointKind::Prismatic { axis } => {
                    jac.fixed_view_mut::<3, 1>(0, k)
                        .copy_from(&(frame * axis.into_inner()));
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        if self.extensible_bones() {
            for (b, direction) in self.bone_directions().iter().enumerate() {
                jac.fixed_view_mut::<3, 1>(0, k)
                    .copy_from(&(pose.joint_frames[b] * direction.into_inner()));
                k += 1;
            }
        }
        if self.movable_base() {
            jac.fixed_view_mut::<3, 3>(0, k).copy_from(&Matrix3::identity());
        }
    }

    /// (f(x + h e_k) - f(x - h e_k)) / 2h column by column, f = p_n and (optionally) the end
    /// orientation in the frame at x, log(R_e(x)^T R_e(x +- h e_k)).
    fn central_difference_jacobian(
        &self,
        config: &Configuration,
        pose: &Pose,
        with_orientation: bool,
    ) -> DMatrix<f64> {
        let h = CENTRAL_DIFFERENCE_STEP;
        let x = self.parameters(config);
        let rows = if with_orientation { 6 } else { 3 };
        let end_t = pose.end_orientation().transpose();
        let mut jac = DMatrix::zeros(rows, x.len());
        let evaluate = |xk: &nalgebra::DVector<f64>| {
            let p = pose_of(self, &self.with_parameters_unchecked(config, xk));
            (p.end_effector(), log(&(end_t * p.end_orientation())))
        };
        for k in 0..x.len() {
            let mut plus = x.clone();
            plus[k] += h;
            let mut minus = x.clone();
            minus[k] -= h;
            let (p_plus, o_plus) = evaluate(&plus);
            let (p_minus, o_minus) = evaluate(&minus);
            jac.fixed_view_mut::<3, 1>(0, k)
                .copy_from(&((p_plus - p_minus) / (2.0 * h)));
            if with_orientation {
                jac.fixed_view_mut::<3, 1>(3, k)
                    .copy_from(&((o_plus - o_minus) / (2.0 * h)));
            }
        }
        jac
    }
}
