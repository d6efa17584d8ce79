//! The fast path's compiled arm: the fixed transforms between movable joints, forward
//! kinematics of T = F_0 A_0(q_0) F_1 A_1(q_1) ... F_tip on the stack, and the sine and cosine
//! it uses.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::chain::model::{Chain, Configuration, JointKind, JointLimits};

use super::MAX_FAST_JOINTS;
use crate::chain::solvers::fast::PointResidual;
use crate::so3::maps::sin_cos;

/// A rigid transform x -> r x + t.
#[derive(Clone, Copy, Debug)]
pub(super) struct Rigid {
    pub(super) r: Matrix3<f64>,
    pub(super) t: Vector3<f64>,
}

impl Rigid {
    pub(super) fn translation(t: Vector3<f64>) -> Rigid {
        Rigid {
            r: Matrix3::identity(),
            t,
        }
    }

    /// self, then a translation by `t` in self's frame.
    pub(super) fn then_translation(&self, t: &Vector3<f64>) -> Rigid {
        Rigid {
            r: self.r,
            t: self.t + self.r * t,
        }
    }
}

/// A fixed rigid transform of forward kinematics, its rotation `None` when it is exactly the
/// identity (URDF origins often have no rpy) and its translation `None` when it is zero, so that
/// forward kinematics skips them.
#[derive(Clone, Copy, Debug)]
pub(super) struct Fixed {
    pub(super) r: Option<Matrix3<f64>>,
    pub(super) t: Option<Vector3<f64>>,
}

impl Fixed {
    fn of(rigid: &Rigid) -> Fixed {
        Fixed {
            r: (rigid.r != Matrix3::identity()).then_some(rigid.r),
            t: (rigid.t != Vector3::zeros()).then_some(rigid.t),
        }
    }

    /// The frame (r, t) followed by this transform: (r R_F, t + r t_F).
    #[inline(always)]
    fn apply(&self, r: &mut Matrix3<f64>, t: &mut Vector3<f64>) {
        if let Some(ft) = &self.t {
            *t += *r * ft;
        }
        if let Some(fr) = &self.r {
            *r *= fr;
        }
    }

    /// This transform itself as (r, t): the identity frame followed by it, without the products
    /// with the identity.
    #[inline(always)]
    fn start(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (
            self.r.unwrap_or_else(Matrix3::identity),
            self.t.unwrap_or_else(Vector3::zeros),
        )
    }
}

/// A movable joint of the compiled arm.
#[derive(Clone, Copy, Debug)]
pub(super) struct Movable {
    /// F_j: from the previous movable joint's moved frame (the world for the first) to this
    /// joint's mounted frame.
    pub(super) before: Fixed,
    pub(super) axis: Unit<Vector3<f64>>,
    /// (k, s) when the axis is exactly s e_k (s = +-1), as URDF axes usually are: the joint's
    /// rotation then changes only two columns of the frame, and z_j is a column of it.
    pub(super) coordinate: Option<(usize, f64)>,
    pub(super) prismatic: bool,
    pub(super) limits: Option<JointLimits>,
    /// The limits that stop it: `limits`, except none for a hinge whose limits span a full turn
    /// ([`JointKind::stops`]).
    pub(super) stops: Option<JointLimits>,
    /// Its index among the chain's joints.
    pub(super) joint: usize,
}

/// (k, s) if `axis` is exactly s e_k, s = +-1.
pub(super) fn coordinate_axis(axis: &Vector3<f64>) -> Option<(usize, f64)> {
    let k = (0..3).find(|&k| axis[k].abs() == 1.0)?;
    ((0..3).all(|i| i == k || axis[i] == 0.0)).then_some((k, axis[k]))
}

/// A chain compiled for the fast path: the movable joints and F_tip.
#[derive(Clone, Debug)]
pub(super) struct SerialArm {
    pub(super) joints: Vec<Movable>,
    /// F_tip, from the last movable joint's moved frame to the tip.
    pub(super) tip: Fixed,
}

impl SerialArm {
    /// `chain` with the base position and bone lengths of `config`.
    pub(super) fn of(chain: &Chain, config: &Configuration) -> SerialArm {
        let mut joints = Vec::with_capacity(MAX_FAST_JOINTS);
        let mut acc = Rigid::translation(config.base_translation);
        for (i, kind) in chain.joints().iter().enumerate() {
            // As forward kinematics, an identity mount is no product.
            if chain.is_mounted(i) {
                acc.r *= chain.mounts()[i].matrix();
            }
            if let Some(axis) = kind.axis() {
                joints.push(Movable {
                    before: Fixed::of(&acc),
                    axis,
                    coordinate: coordinate_axis(&axis),
                    prismatic: matches!(kind, JointKind::Prismatic { .. }),
                    limits: chain.joint_limits()[i],
                    stops: kind.stops(chain.joint_limits()[i]),
                    joint: i,
                });
                acc = Rigid::translation(Vector3::zeros());
            }
            // As forward kinematics, a zero bone is no translation.
            let length = config.bone_lengths[i];
            if length != 0.0 {
                acc = acc.then_translation(&(chain.bone_directions()[i].into_inner() * length));
            }
        }
        SerialArm {
            joints,
            tip: Fixed::of(&acc),
        }
    }

    pub(super) fn n(&self) -> usize {
        self.joints.len()
    }

    /// The joint values q of `config` (theta or d per movable joint, base to tip).
    pub(super) fn values(&self, chain: &Chain, config: &Configuration) -> [f64; MAX_FAST_JOINTS] {
        let mut q = [0.0; MAX_FAST_JOINTS];
        for (v, joint) in q.iter_mut().zip(&self.joints) {
            *v = chain.joint_value(config, joint.joint).unwrap_or(0.0);
        }
        q
    }

    /// `start` with the joint values `q`.
    pub(super) fn configuration(&self, start: &Configuration, q: &[f64]) -> Configuration {
        let mut config = start.clone();
        for (joint, &v) in self.joints.iter().zip(q) {
            if joint.prismatic {
                config.joint_displacements[joint.joint] = v;
            } else {
                config.joint_rotations[joint.joint] = joint.axis.into_inner() * v;
            }
        }
        config
    }

    /// Forward kinematics of `point.q` into `point`: each joint's world axis and origin, the tip's
    /// position and orientation. A joint about s e_k turns the frame W by
    ///
    /// ```text
    /// W Rot(s e_k, q):   w_a <- c w_a + s' w_b,   w_b <- c w_b - s' w_a,   (a, b) = (k + 1, k + 2) mod 3
    /// ```
    ///
    /// with (s', c) = (sin sq, cos sq): 12 products instead of a 3 x 3 product.
    ///
    /// The product starts at F_0 itself (not the identity times F_0).
    pub(super) fn forward_kinematics(&self, point: &mut Point) {
        let Some(first) = self.joints.first() else {
            return;
        };
        let (mut r, mut t) = first.before.start();
        let joints = (self.joints.iter().enumerate())
            .zip(&point.q)
            .zip(point.axes.iter_mut().zip(&mut point.origins));
        for (((j, joint), &q), (axis, origin)) in joints {
            if j > 0 {
                joint.before.apply(&mut r, &mut t);
            }
            let z = match joint.coordinate {
                Some((k, sign)) => r.column(k) * sign,
                None => r * joint.axis.into_inner(),
            };
            *axis = z;
            *origin = t;
            if joint.prismatic {
                t += z * q;
            } else if let Some((k, sign)) = joint.coordinate {
                let (s, c) = sin_cos(sign * q);
                let (a, b) = ((k + 1) % 3, (k + 2) % 3);
                let (wa, wb) = (r.column(a).into_owned(), r.column(b).into_owned());
                r.set_column(a, &(wa * c + wb * s));
                r.set_column(b, &(wb * c - wa * s));
            } else {
                r *= Rotation3::from_axis_angle(&joint.axis, q).matrix();
            }
        }
        self.tip.apply(&mut r, &mut t);
        point.tip = t;
        point.frame = r;
    }
}

/// A configuration of the compiled arm with what the solver needs of it.
#[derive(Clone, Copy, Debug)]
pub(super) struct Point {
    pub(super) q: [f64; MAX_FAST_JOINTS],
    pub(super) axes: [Vector3<f64>; MAX_FAST_JOINTS],
    pub(super) origins: [Vector3<f64>; MAX_FAST_JOINTS],
    pub(super) tip: Vector3<f64>,
    pub(super) frame: Matrix3<f64>,
    pub(super) residual: PointResidual,
}

impl Point {
    pub(super) fn new() -> Point {
        Point {
            q: [0.0; MAX_FAST_JOINTS],
            axes: [Vector3::zeros(); MAX_FAST_JOINTS],
            origins: [Vector3::zeros(); MAX_FAST_JOINTS],
            tip: Vector3::zeros(),
            frame: Matrix3::identity(),
            residual: PointResidual::NONE,
        }
    }
}
