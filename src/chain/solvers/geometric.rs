//! The geometric solvers: cyclic coordinate descent (CCD) and FABRIK. Both move joint rotations
//! only and reach positions only: [`SolverKind::check_supports`](super::SolverKind::check_supports)
//! refuses them an orientation target, a mask, prismatic joints, extensible bones and a movable
//! base before a solve starts.
//!
//! Both rest on one primitive, [`turn_joint`]: change joint j's rotation so that a world direction
//! `from` (seen from joint j) turns toward `to`. A ball joint takes the minimal rotation Q between
//! them, applied in the world: W_j <- Q W_j, i.e. R_j <- R_j exp(hat(W_j^T omega_Q)). A hinge with world
//! axis a takes the signed angle between the projections of `from` and `to` onto the plane normal
//! to a, clamped into its limits.

use nalgebra::Vector3;

use crate::chain::fk::{Pose, pose_of};
use crate::chain::model::{Chain, Configuration, JointKind};
use crate::chain::solvers::{Candidate, Proposal, SolverState};
use crate::so3::maps::{exp, log};

/// A sweep that moves the configuration less than this (tangent norm) is no progress.
const NO_STEP: f64 = 1e-13;

/// Directions shorter than this (metres) carry no direction.
const TINY: f64 = 1e-12;

/// Turns joint `j` of `config` (whose pose is `pose`) so that the world direction `from` points
/// along `to`, as far as the joint allows (see the module docs).
fn turn_joint(
    chain: &Chain,
    config: &mut Configuration,
    pose: &Pose,
    j: usize,
    from: Vector3<f64>,
    to: Vector3<f64>,
) {
    let frame = pose.joint_frames[j];
    let w = &mut config.joint_rotations[j];
    match &chain.joints()[j] {
        JointKind::Ball => {
            let (nf, nt) = (from.norm(), to.norm());
            if nf < TINY || nt < TINY {
                return;
            }
            let cross = from.cross(&to);
            let (sin, cos) = (cross.norm() / (nf * nt), from.dot(&to) / (nf * nt));
            let axis = if sin > 1e-12 {
                cross / cross.norm()
            } else if cos > 0.0 {
                return;
            } else {
                // Opposite directions: any axis normal to `from` works; take the joint's local z
                // (or y) made normal to it, so the choice is deterministic.
                let f = from / nf;
                let z = frame * Vector3::z();
                let candidate = if (z - f * f.dot(&z)).norm() > 1e-6 {
                    z
                } else {
                    frame * Vector3::y()
                };
                let normal = candidate - f * f.dot(&candidate);
                normal / normal.norm()
            };
            let world_rotation = axis * sin.atan2(cos);
            *w = log(&(exp(w) * exp(&(frame.transpose() * world_rotation))));
        }
        JointKind::Hinge { axis } => {
            let a = frame * axis.into_inner();
            let f = from - a * a.dot(&from);
            let t = to - a * a.dot(&to);
            if f.norm() < TINY || t.norm() < TINY {
                return;
            }
            let angle = a.dot(&f.cross(&t)).atan2(f.dot(&t));
            match chain.joint_limits()[j] {
                None => *w += axis.into_inner() * angle,
                Some(limits) => *w = axis.into_inner() * limits.project_angle(axis.dot(w) + angle),
            }
        }
        JointKind::Prismatic { .. } | JointKind::Fixed => {}
    }
}

/// The proposal for a new configuration: none if it moved less than [`NO_STEP`].
fn proposal_if_moved(state: &SolverState<'_>, next: Configuration) -> Proposal {
    let moved = state.chain.tangent_difference(&state.config, &next).norm();
    let next = Candidate::new(state, next, Some(moved));
    Proposal {
        next: (moved >= NO_STEP).then_some(next),
        smallest_singular_value: None,
        damping: None,
    }
}

/// One CCD sweep: for j = n-1 down to 0, turn joint j so that the direction to the end effector
/// points at the target.
pub(super) fn ccd_step(state: &mut SolverState<'_>) -> Proposal {
    let mut config = state.config.clone();
    let q = state.target.position;
    for j in (0..state.chain.bone_count()).rev() {
        let pose = pose_of(state.chain, &config);
        let p = pose.joint_positions[j];
        turn_joint(state.chain, &mut config, &pose, j, pose.end_effector() - p, q - p);
    }
    proposal_if_moved(state, config)
}

/// `v / |v|`, or `fallback` if v has no direction.
fn unit_or(v: Vector3<f64>, fallback: Vector3<f64>) -> Vector3<f64> {
    let n = v.norm();
    if n > TINY { v / n } else { fallback }
}

/// One FABRIK iteration on the joint positions P_0 .. P_n with bone lengths l_i:
///
/// ```text
/// backward:  P_n <- q,    P_i <- P_{i+1} + l_i unit(P_i - P_{i+1})   for i = n-1 .. 0
/// forward:   P_0 <- T_0,  P_{i+1} <- P_i + l_i unit(P_{i+1} - P_i)    for i = 0 .. n-1
/// ```
///
/// or, if the target is farther from the base than the whole chain, every bone straight toward it.
/// The positions are then mapped back to joint rotations (turning bone j's direction onto
/// P_{j+1} - P_j, base first), which reproduces them exactly for ball joints and projects them onto
/// what the hinges and their limits allow. That projection is why FABRIK can stall short of a
/// target that a chain with hinges reaches: the passes move the joints as if they were ball
/// joints, and the projection undoes part of each pass.
pub(super) fn fabrik_step(state: &mut SolverState<'_>) -> Proposal {
    let q = state.target.position;
    let lengths = &state.config.bone_lengths;
    let n = lengths.len();
    let mut points = state.pose.joint_positions.clone();
    let base = points[0];
    let directions = state.chain.bone_directions();
    let bone_direction = |i: usize| state.pose.joint_frames[i] * directions[i].into_inner();
    let total: f64 = lengths.iter().sum();
    if (q - base).norm() >= total {
        let toward = unit_or(q - base, bone_direction(0));
        for i in 0..n {
            points[i + 1] = points[i] + toward * lengths[i];
        }
    } else {
        points[n] = q;
        for i in (0..n).rev() {
            points[i] = points[i + 1] + unit_or(points[i] - points[i + 1], -bone_direction(i)) * lengths[i];
        }
        points[0] = base;
        for i in 0..n {
            points[i + 1] = points[i] + unit_or(points[i + 1] - points[i], bone_direction(i)) * lengths[i];
        }
    }
    let mut config = state.config.clone();
    for j in 0..n {
        let pose = pose_of(state.chain, &config);
        let from = pose.joint_frames[j] * directions[j].into_inner();
        turn_joint(
            state.chain,
            &mut config,
            &pose,
            j,
            from,
            points[j + 1] - points[j],
        );
    }
    proposal_if_moved(state, config)
}
