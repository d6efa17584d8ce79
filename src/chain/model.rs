//! The chain model: which joints a chain has, how each joint and bone sits in its parent's frame,
//! which of its parameters are free, joint limits, and a configuration (the values of the joints).
//!
//! A chain of n joints is a serial product, base to tip. Joint i sits at p_i, is mounted in its
//! parent's frame by a fixed rotation M_i (the identity in the lecture's chains, a URDF joint's
//! `rpy`), moves by its joint motion, and carries bone i, a fixed direction u_i of its frame
//! (the local x axis in the lecture's chains) of length l_i, to the next joint (or, for the last
//! joint, to the end effector):
//!
//! ```text
//! W_{-1} = I,   p_0 = T_0
//! W_i = W_{i-1} M_i R_i                    R_i = exp(hat(omega_i)) (ball, hinge), I (prismatic, fixed)
//! p_{i+1} = p_i + W_i (d_i a_i + l_i u_i)   d_i: a prismatic joint's displacement along its axis a_i
//! ```
//!
//! With M_i = I and u_i = e_x this is the lecture's chain of twists xi_0 = (omega_0, T_0),
//! xi_i = (omega_i, (l_i, 0, 0)) (`l_i` is `bone_lengths[i - 1]` there: bones are numbered from 0
//! here). A URDF joint `<origin xyz rpy>` is M_i = rpy and the previous bone l_{i-1} u_{i-1} = xyz.
//!
//! Free parameters, in the order of the parameter vector x: the joint values base to tip (3 per
//! ball joint, the angle theta of a hinge, the displacement d of a prismatic joint, none for a
//! fixed joint), then the bone lengths if the bones are extensible (the lecture's "prismatic
//! bones"), then T_0 if the base is movable. Steps live in [`parameters`](super::parameters).

use nalgebra::{Rotation3, Unit, Vector3};
use rand::Rng;

use crate::error::{Error, Result, quote_number, quote_vector};
use crate::so3::direction::direction;
use crate::so3::maps::{checked_exp, exp, log};
use crate::so3::sampling::uniform_rotation;

/// How a joint moves the frame it carries relative to its mounted frame.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// A ball joint: any rotation omega in R^3 (angle-axis), 3 degrees of freedom.
    Ball,
    /// A hinge (URDF revolute or continuous) joint: rotations omega = theta * axis about one
    /// fixed axis of the mounted frame, 1 degree of freedom (theta, radians).
    Hinge {
        /// The unit rotation axis in the mounted frame.
        axis: Unit<Vector3<f64>>,
    },
    /// A prismatic (sliding) joint: a translation d * axis along one fixed axis of the mounted
    /// frame, no rotation, 1 degree of freedom (d, metres).
    Prismatic {
        /// The unit sliding axis in the mounted frame.
        axis: Unit<Vector3<f64>>,
    },
    /// A fixed joint: no motion (a URDF `fixed` joint, kept so that its frame and bone are drawn).
    Fixed,
}

/// A unit vector along `axis`, or an input error naming `what` if it cannot be normalised. Any
/// non-zero finite size works: [`direction`] scales before normalising, so [1e300, 1e300, 0] is
/// the axis of [1, 1, 0] (its squared norm would overflow).
fn unit_axis(axis: Vector3<f64>, what: &str) -> Result<Unit<Vector3<f64>>> {
    direction(&axis).map(|(unit, _)| unit).ok_or_else(|| {
        Error::input(format!(
            "{what} axis {} cannot be normalised: give a non-zero finite vector such as [0, 0, 1]",
            quote_vector(axis.iter())
        ))
    })
}

impl JointKind {
    /// A hinge about `axis` (any non-zero finite vector, of any size; it is normalised).
    pub fn hinge(axis: Vector3<f64>) -> Result<Self> {
        Ok(JointKind::Hinge {
            axis: unit_axis(axis, "hinge")?,
        })
    }

    /// A prismatic joint along `axis` (any non-zero finite vector; it is normalised).
    pub fn prismatic(axis: Vector3<f64>) -> Result<Self> {
        Ok(JointKind::Prismatic {
            axis: unit_axis(axis, "prismatic")?,
        })
    }

    /// The limits that stop this joint, given its `limits`: those, except none for a hinge whose
    /// limits [span a full turn](JointLimits::spans_full_turn) (a step beyond one end wraps round
    /// to the other, [`JointLimits::project_angle`]).
    pub fn stops(&self, limits: Option<JointLimits>) -> Option<JointLimits> {
        match self {
            JointKind::Hinge { .. } => limits.filter(|l| !l.spans_full_turn()),
            _ => limits,
        }
    }

    /// The number of free parameters of this joint: 3 (ball), 1 (hinge, prismatic) or 0 (fixed).
    pub fn degrees_of_freedom(&self) -> usize {
        match self {
            JointKind::Ball => 3,
            JointKind::Hinge { .. } | JointKind::Prismatic { .. } => 1,
            JointKind::Fixed => 0,
        }
    }

    /// "ball", "hinge", "prismatic" or "fixed".
    pub fn name(&self) -> &'static str {
        match self {
            JointKind::Ball => "ball",
            JointKind::Hinge { .. } => "hinge",
            JointKind::Prismatic { .. } => "prismatic",
            JointKind::Fixed => "fixed",
        }
    }

    /// The axis of a hinge or prismatic joint.
    pub fn axis(&self) -> Option<Unit<Vector3<f64>>> {
        match self {
            JointKind::Hinge { axis } | JointKind::Prismatic { axis } => Some(*axis),
            JointKind::Ball | JointKind::Fixed => None,
        }
    }

    /// The unit of the joint's value: "rad" (hinge, ball) or "m" (prismatic); `None` for fixed.
    pub fn unit(&self) -> Option<&'static str> {
        match self {
            JointKind::Ball | JointKind::Hinge { .. } => Some("rad"),
            JointKind::Prismatic { .. } => Some("m"),
            JointKind::Fixed => None,
        }
    }
}

/// How a step dx in parameter space moves a ball joint's rotation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameterisation {
    /// The lecture's: omega_i <- omega_i + d omega_i (the angle-axis vector itself is the variable).
    AngleAxis,
    /// On the manifold: R_i <- R_i exp(hat(delta_i)), a step in the tangent space at R_i
    /// ("optimisation on manifolds"); omega_i is then log(R_i exp(hat(delta_i))).
    Manifold,
}

/// The widest gap (radians) hinge limits may leave out of a full turn and still
/// [span it](JointLimits::spans_full_turn): [-pi, pi] written to 8 digits leaves 7e-9.
pub const FULL_TURN_GAP: f64 = 1e-6;

/// The range [lower, upper] a hinge angle (radians) or prismatic displacement (metres) must stay
/// in. An end may be infinite (no limit on that side); lower <= upper.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits {
    /// The smallest allowed value.
    pub lower: f64,
    /// The largest allowed value.
    pub upper: f64,
}

impl JointLimits {
    /// The limits [lower, upper]; an input error if either is NaN or lower > upper.
    pub fn new(lower: f64, upper: f64) -> Result<Self> {
        if lower.is_nan() || upper.is_nan() || lower > upper {
            return Err(Error::input(format!(
                "joint limits [{lower}, {upper}] are not a range: give lower <= upper (infinite ends allowed)"
            )));
        }
        Ok(JointLimits { lower, upper })
    }

    /// `value` moved into [lower, upper].
    pub fn clamp(&self, value: f64) -> f64 {
        value.clamp(self.lower, self.upper)
    }

    /// The half of finite limits away from one end: [mid, upper] away from the lower end
    /// (`from_lower`), else [lower, mid], mid = (lower + upper) / 2; the limits themselves when an
    /// end is infinite.
    pub fn far_half(&self, from_lower: bool) -> JointLimits {
        if !self.is_finite() {
            return *self;
        }
        let mid = 0.5 * (self.lower + self.upper);
        if from_lower {
            JointLimits {
                lower: mid,
                upper: self.upper,
            }
        } else {
            JointLimits {
                lower: self.lower,
                upper: mid,
            }
        }
    }

    /// Whether these limits, as a hinge's, span a full turn: upper - lower >= 2 pi -
    /// [`FULL_TURN_GAP`]. Every rotation about the axis is then an angle within them (up to that
    /// gap), so no end stops the hinge: an angle beyond one end is the same rotation as an angle
    /// within, whole turns back. URDF arms write such limits as [-pi, pi] (the Puma 560's first
    /// joint, to 8 digits) or [-2 pi, 2 pi].
    #[inline]
    pub fn spans_full_turn(&self) -> bool {
        self.upper - self.lower >= std::f64::consts::TAU - FULL_TURN_GAP
    }

    /// A hinge angle moved into the limits: `angle` itself within them; beyond an end of limits
    /// that [span a full turn](JointLimits::spans_full_turn), angle -+ 2 pi k with the fewest
    /// whole turns k that bring it within (the same rotation), or, where that lands in the gap
    /// of at most [`FULL_TURN_GAP`] the limits leave out, the end nearer round the circle;
    /// beyond an end of narrower limits, that end ([`JointLimits::clamp`]).
    #[inline]
    pub fn project_angle(&self, angle: f64) -> f64 {
        use std::f64::consts::TAU;
        if self.contains(angle) || !angle.is_finite() || !self.spans_full_turn() {
            return self.clamp(angle);
        }
        let wrapped = if angle > self.upper {
            angle - TAU * ((angle - self.upper) / TAU).ceil()
        } else {
            angle + TAU * ((self.lower - angle) / TAU).ceil()
        };
        if self.contains(wrapped) {
            wrapped
        } else if wrapped < self.lower {
            // In the gap (upper - 2 pi, lower), or just below lower by rounding.
            if self.lower - wrapped <= wrapped + TAU - self.upper {
                self.lower
            } else {
                self.upper
            }
        } else if wrapped - self.upper <= self.lower + TAU - wrapped {
            self.upper
        } else {
            self.lower
        }
    }

    /// Whether lower <= value <= upper.
    pub fn contains(&self, value: f64) -> bool {
        self.lower <= value && value <= self.upper
    }

    /// Whether both ends are finite.
    pub fn is_finite(&self) -> bool {
        self.lower.is_finite() && self.upper.is_finite()
    }
}

/// One joint of a general serial chain with the bone it carries, as [`Chain::serial`] takes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment {
    /// How the joint moves.
    pub kind: JointKind,
    /// Its limits, for a hinge or prismatic joint.
    pub limits: Option<JointLimits>,
    /// M_i: the joint's frame in its parent's frame (after the parent's bone), before its motion.
    pub mount: Rotation3<f64>,
    /// l_i u_i: the bone from the joint (after its motion) to the next joint or the end effector,
    /// in the joint's frame. It may be zero (two joints at one point, as URDF arms often have).
    pub bone: Vector3<f64>,
}

/// A kinematic chain: joints, how they are mounted, their bones' directions, their limits, and
/// which parameters are free. Values that may vary (base position, bone lengths) live in the
/// [`Configuration`]; the chain says what may change.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    bone_lengths: Vec<f64>,
    joints: Vec<JointKind>,
    limits: Vec<Option<JointLimits>>,
    mounts: Vec<Rotation3<f64>>,
    /// Whether each mount is other than the identity (see [`Chain::is_mounted`]), kept with
    /// `mounts`.
    mounted: Vec<bool>,
    bone_directions: Vec<Unit<Vector3<f64>>>,
    base_translation: Vector3<f64>,
    movable_base: bool,
    extensible_bones: bool,
}

/// The values of all joints and bones: T_0, omega_0 .. omega_{n-1}, d_0 .. d_{n-1} and
/// l_0 .. l_{n-1}. Forward kinematics is a function of this and the chain's fixed geometry.
#[derive(Debug, PartialEq)]
pub struct Configuration {
    /// T_0: the world position of joint 0 (metres).
    pub base_translation: Vector3<f64>,
    /// omega_i: the rotation of joint i relative to its mounted frame, angle-axis (radians). For a
    /// hinge it is theta * axis; for prismatic and fixed joints it is zero.
    pub joint_rotations: Vec<Vector3<f64>>,
    /// d_i: the displacement of joint i along its axis (metres), for a prismatic joint; zero for
    /// the others.
    pub joint_displacements: Vec<f64>,
    /// The length of each bone (metres), bone i from joint i to joint i + 1 (or the end effector).
    pub bone_lengths: Vec<f64>,
}

impl Clone for Configuration {
    fn clone(&self) -> Self {
        Configuration {
            base_translation: self.base_translation,
            joint_rotations: self.joint_rotations.clone(),
            joint_displacements: self.joint_displacements.clone(),
            bone_lengths: self.bone_lengths.clone(),
        }
    }

    /// Field by field, reusing the vectors' storage (a derived `Clone` would allocate three new
    /// vectors: the solvers' trials copy a configuration every step).
    fn clone_from(&mut self, source: &Self) {
        self.base_translation = source.base_translation;
        self.joint_rotations.clone_from(&source.joint_rotations);
        self.joint_displacements.clone_from(&source.joint_displacements);
        self.bone_lengths.clone_from(&source.bone_lengths);
    }
}

/// Checks that every bone length is a positive finite number; `what` names the list in the error.
/// The largest length (metres) a chain may hold in a bone, a joint displacement or a coordinate
/// of its base: forward kinematics and the solvers add and square lengths, and far larger ones
/// overflow to infinity (a base at 1.8e308 m put the end effector at inf).
pub const MAX_LENGTH: f64 = 1e12;

/// An input error when `value` (a length or coordinate of `what`) is beyond [`MAX_LENGTH`].
pub(crate) fn check_length_bound(value: f64, what: &str) -> Result<()> {
    if value.abs() > MAX_LENGTH {
        return Err(Error::input(format!(
            "{what}: {} m is beyond {MAX_LENGTH:e} m; give the lengths in a unit that keeps them \
             below it (kilometres, say)",
            quote_number(value)
        )));
    }
    Ok(())
}

pub(crate) fn check_bone_lengths(lengths: &[f64], what: &str) -> Result<()> {
    if lengths.is_empty() {
        return Err(Error::input(format!(
            "{what} is empty: a chain needs at least one bone, e.g. 1.0,0.8,0.6"
        )));
    }
    for (i, &l) in lengths.iter().enumerate() {
        if !(l.is_finite() && l > 0.0) {
            return Err(Error::input(format!(
                "{what}: bone {i} has length {}; every bone length must be a positive finite number of metres",
                quote_number(l)
            )));
        }
        check_length_bound(l, &format!("{what}: bone {i}"))?;
    }
    Ok(())
}

fn check_finite_vector(v: &Vector3<f64>, what: &str) -> Result<()> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(Error::input(format!(
            "{what} {} has a non-finite component",
            quote_vector(v.iter())
        )))
    }
}

/// `check(what)`, with `what` formatted only when the check fails: a solve checks its start
/// configuration joint by joint, and formatting every joint's name up front cost more than the
/// checks.
fn named_check(check: impl Fn(&str) -> Result<()>, what: impl FnOnce() -> String) -> Result<()> {
    if check("").is_ok() { Ok(()) } else { check(&what()) }
}

/// [`check_finite_vector`] for a position or bone vector, whose components are also at most
/// [`MAX_LENGTH`].
fn check_length_vector(v: &Vector3<f64>, what: &str) -> Result<()> {
    check_finite_vector(v, what)?;
    v.iter().try_for_each(|&c| check_length_bound(c, what))
}

impl Chain {
    /// The lecture's chain: ball joints with the given bone lengths along each joint's x axis, base
    /// fixed at the origin, bones of fixed length. Fails with [`Error::Input`] if a length is zero,
    /// negative or not finite.
    pub fn new(bone_lengths: &[f64]) -> Result<Self> {
        check_bone_lengths(bone_lengths, "bone lengths")?;
        let n = bone_lengths.len();
        Ok(Chain {
            bone_lengths: bone_lengths.to_vec(),
            joints: vec![JointKind::Ball; n],
            limits: vec![None; n],
            mounts: vec![Rotation3::identity(); n],
            mounted: vec![false; n],
            bone_directions: vec![Vector3::x_axis(); n],
            base_translation: Vector3::zeros(),
            movable_base: false,
            extensible_bones: false,
        })
    }

    /// A general serial chain (a URDF arm): joint 0 at `base_translation`, then the segments base
    /// to tip, with their limits. Fails if there is no segment, a value is not finite, or a limit
    /// is not a range or is given for a joint that is neither a hinge nor prismatic.
    pub fn serial(base_translation: Vector3<f64>, segments: Vec<Segment>) -> Result<Self> {
        if segments.is_empty() {
            return Err(Error::input(
                "a serial chain needs at least one joint between its base and its tip",
            ));
        }
        check_length_vector(&base_translation, "base translation")?;
        let n = segments.len();
        let mut chain = Chain {
            bone_lengths: Vec::with_capacity(n),
            joints: Vec::with_capacity(n),
            limits: Vec::with_capacity(n),
            mounts: Vec::with_capacity(n),
            mounted: Vec::with_capacity(n),
            bone_directions: Vec::with_capacity(n),
            base_translation,
            movable_base: false,
            extensible_bones: false,
        };
        let mut limits = Vec::with_capacity(n);
        for (i, segment) in segments.into_iter().enumerate() {
            check_length_vector(&segment.bone, &format!("bone of joint {i}"))?;
            if !segment.mount.matrix().iter().all(|c| c.is_finite()) {
                return Err(Error::input(format!(
                    "mount rotation of joint {i} has a non-finite entry"
                )));
            }
            // Its components are at most MAX_LENGTH (checked above), so |bone|^2 cannot overflow;
            // its length must be at most MAX_LENGTH too, as every configuration's bone is.
            let (direction, length) = direction(&segment.bone).unwrap_or((Vector3::x_axis(), 0.0));
            check_length_bound(length, &format!("length of the bone of joint {i}"))?;
            chain.bone_lengths.push(length);
            chain.bone_directions.push(direction);
            chain.mounts.push(segment.mount);
            chain.mounted.push(segment.mount != Rotation3::identity());
            chain.joints.push(segment.kind);
            chain.limits.push(None);
            limits.push(segment.limits);
        }
        chain.with_joint_limits(limits)
    }

    /// Replaces the joint kinds (one per bone: joint i moves bone i). Limits are cleared.
    pub fn with_joints(mut self, joints: Vec<JointKind>) -> Result<Self> {
        if joints.len() != self.bone_lengths.len() {
            return Err(Error::input(format!(
                "{} joint kinds given for {} bones: give one joint kind per bone",
                joints.len(),
                self.bone_lengths.len()
            )));
        }
        self.limits = vec![None; joints.len()];
        self.joints = joints;
        Ok(self)
    }

    /// Sets the limits of every joint (one entry per joint; `Some` only for hinges, in radians, and
    /// prismatic joints, in metres).
    pub fn with_joint_limits(mut self, limits: Vec<Option<JointLimits>>) -> Result<Self> {
        if limits.len() != self.joints.len() {
            return Err(Error::input(format!(
                "{} joint limits given for {} joints: give one (or none) per joint",
                limits.len(),
                self.joints.len()
            )));
        }
        for (i, (limit, kind)) in limits.iter().zip(&self.joints).enumerate() {
            if let Some(l) = limit {
                JointLimits::new(l.lower, l.upper).map_err(|e| Error::input(format!("joint {i}: {e}")))?;
                if kind.axis().is_none() {
                    return Err(Error::input(format!(
                        "joint {i} is a {} joint: only hinge and prismatic joints take limits",
                        kind.name()
                    )));
                }
            }
        }
        self.limits = limits;
        Ok(self)
    }

    /// Sets the rest position T_0 of the base (joint 0).
    pub fn with_base_translation(mut self, base: Vector3<f64>) -> Result<Self> {
        check_length_vector(&base, "base translation")?;
        self.base_translation = base;
        Ok(self)
    }

    /// Makes T_0 free (+3 degrees of freedom) or fixed.
    pub fn with_movable_base(mut self, movable: bool) -> Self {
        self.movable_base = movable;
        self
    }

    /// Makes every bone length free (the lecture's prismatic bones, +1 degree of freedom per bone)
    /// or fixed.
    pub fn with_extensible_bones(mut self, extensible: bool) -> Self {
        self.extensible_bones = extensible;
        self
    }

    /// The number of bones n (= the number of joints; the end effector is joint n).
    pub fn bone_count(&self) -> usize {
        self.bone_lengths.len()
    }

    /// The rest lengths of the bones.
    pub fn bone_lengths(&self) -> &[f64] {
        &self.bone_lengths
    }

    /// The kind of each joint 0 .. n-1.
    pub fn joints(&self) -> &[JointKind] {
        &self.joints
    }

    /// The limits of each joint 0 .. n-1 (`None`: unlimited).
    pub fn joint_limits(&self) -> &[Option<JointLimits>] {
        &self.limits
    }

    /// Whether any joint has limits.
    pub fn has_limits(&self) -> bool {
        self.limits.iter().any(Option::is_some)
    }

    /// M_i, how each joint is mounted in its parent's frame (the identity in the lecture's chains).
    pub fn mounts(&self) -> &[Rotation3<f64>] {
        &self.mounts
    }

    /// Whether joint i's mount is a rotation other than the identity (forward kinematics skips the
    /// product with an identity mount); known since the chain was made, so that each walk over the
    /// joints tests a flag rather than compares nine entries.
    #[inline]
    pub(crate) fn is_mounted(&self, i: usize) -> bool {
        self.mounted[i]
    }

    /// u_i, the direction of each bone in its joint's frame (x in the lecture's chains).
    pub fn bone_directions(&self) -> &[Unit<Vector3<f64>>] {
        &self.bone_directions
    }

    /// The rest position T_0 of joint 0.
    pub fn base_translation(&self) -> Vector3<f64> {
        self.base_translation
    }

    /// Whether T_0 is a free parameter.
    pub fn movable_base(&self) -> bool {
        self.movable_base
    }

    /// Whether the bone lengths are free parameters.
    pub fn extensible_bones(&self) -> bool {
        self.extensible_bones
    }

    /// Whether any joint is prismatic.
    pub fn has_prismatic_joints(&self) -> bool {
        self.joints
            .iter()
            .any(|j| matches!(j, JointKind::Prismatic { .. }))
    }

    /// The number of free parameters: the joints' degrees of freedom, + n if extensible, + 3 if the
    /// base is movable.
    pub fn parameter_count(&self) -> usize {
        self.joint_parameter_count()
            + if self.extensible_bones {
                self.bone_count()
            } else {
                0
            }
            + if self.movable_base { 3 } else { 0 }
    }

    /// The number of joint parameters (3 per ball joint, 1 per hinge or prismatic joint).
    pub(crate) fn joint_parameter_count(&self) -> usize {
        self.joints.iter().map(JointKind::degrees_of_freedom).sum()
    }

    /// The rest pose: every omega_i = 0 and d_i = 0 (a lecture chain lies straight along the base x
    /// axis), clipped into the joint limits, with the rest bone lengths and base position.
    pub fn rest_configuration(&self) -> Configuration {
        let mut config = Configuration {
            base_translation: self.base_translation,
            joint_rotations: vec![Vector3::zeros(); self.bone_count()],
            joint_displacements: vec![0.0; self.bone_count()],
            bone_lengths: self.bone_lengths.clone(),
        };
        self.clamp_to_limits(&mut config);
        config
    }

    /// Moves every limited joint value of `config` into its limits (nearest end).
    pub fn clamp_to_limits(&self, config: &mut Configuration) {
        for (i, (kind, limits)) in self.joints.iter().zip(&self.limits).enumerate() {
            let Some(limits) = limits else { continue };
            match kind {
                JointKind::Hinge { axis } => {
                    let theta = axis.dot(&config.joint_rotations[i]);
                    let clamped = limits.clamp(theta);
                    if clamped != theta {
                        config.joint_rotations[i] = axis.into_inner() * clamped;
                    }
                }
                JointKind::Prismatic { .. } => {
                    let d = &mut config.joint_displacements[i];
                    *d = limits.clamp(*d);
                }
                JointKind::Ball | JointKind::Fixed => {}
            }
        }
    }

    /// The value of joint `i` in `config`: theta (hinge), d (prismatic); `None` for ball and fixed
    /// joints.
    pub fn joint_value(&self, config: &Configuration, i: usize) -> Option<f64> {
        match &self.joints[i] {
            JointKind::Hinge { axis } => Some(axis.dot(&config.joint_rotations[i])),
            JointKind::Prismatic { .. } => Some(config.joint_displacements[i]),
            JointKind::Ball | JointKind::Fixed => None,
        }
    }

    /// The joint values of `config`, base to tip: the 3 angle-axis components of each ball joint,
    /// theta of each hinge (rad), d of each prismatic joint (m); nothing for fixed joints. These
    /// are the first [`Chain::parameter_count`] minus lengths and base entries of the parameter
    /// vector.
    pub fn joint_values(&self, config: &Configuration) -> Vec<f64> {
        let mut values = Vec::with_capacity(self.joint_parameter_count());
        for (i, kind) in self.joints.iter().enumerate() {
            match kind {
                JointKind::Ball => values.extend(config.joint_rotations[i].iter()),
                JointKind::Hinge { .. } | JointKind::Prismatic { .. } => {
                    values.extend(self.joint_value(config, i));
                }
                JointKind::Fixed => {}
            }
        }
        values
    }

    /// `config` with its joint values replaced by `values` (the order of [`Chain::joint_values`]).
    /// Fails if the count is wrong or a value is not finite; limits are not applied.
    pub fn with_joint_values(&self, config: &Configuration, values: &[f64]) -> Result<Configuration> {
        self.check_configuration(config)?;
        let expected = self.joint_parameter_count();
        if values.len() != expected {
            return Err(Error::input(format!(
                "{} joint values given, the chain has {expected} (one per hinge or prismatic joint, three per ball \
                 joint, base to tip)",
                values.len()
            )));
        }
        if let Some(bad) = values.iter().position(|v| !v.is_finite()) {
            return Err(Error::input(format!(
                "joint value {bad} is {}: give finite numbers (rad or m)",
                values[bad]
            )));
        }
        let mut out = config.clone();
        let mut k = 0;
        for (i, kind) in self.joints.iter().enumerate() {
            match kind {
                JointKind::Ball => {
                    out.joint_rotations[i] = Vector3::new(values[k], values[k + 1], values[k + 2]);
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    out.joint_rotations[i] = axis.into_inner() * values[k];
                    k += 1;
                }
                JointKind::Prismatic { .. } => {
                    out.joint_displacements[i] = values[k];
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        Ok(out)
    }

    /// `config` with every joint value drawn at random within its limits: uniform in [lower, upper]
    /// where both ends are finite, in [-pi, pi] (hinge) or [-1, 1] m (prismatic) clipped into the
    /// limits otherwise, and a uniform random rotation for a ball joint. Bone lengths and the base
    /// stay as in `config`.
    pub fn random_configuration<R: Rng + ?Sized>(
        &self,
        config: &Configuration,
        rng: &mut R,
    ) -> Configuration {
        self.random_configuration_within(config, &self.limits, rng)
    }

    /// [`Chain::random_configuration`] with each hinge and prismatic joint drawn within
    /// `limits[i]` instead of its own limits (narrower ones, such as [`JointLimits::far_half`]).
    pub(crate) fn random_configuration_within<R: Rng + ?Sized>(
        &self,
        config: &Configuration,
        limits: &[Option<JointLimits>],
        rng: &mut R,
    ) -> Configuration {
        let mut out = config.clone();
        for (i, (kind, limits)) in self.joints.iter().zip(limits).enumerate() {
            match kind {
                JointKind::Ball => out.joint_rotations[i] = log(&uniform_rotation(rng)),
                JointKind::Hinge { axis } => {
                    out.joint_rotations[i] = axis.into_inner() * random_joint_value(kind, *limits, rng);
                }
                JointKind::Prismatic { .. } => {
                    out.joint_displacements[i] = random_joint_value(kind, *limits, rng)
                }
                JointKind::Fixed => {}
            }
        }
        out
    }

    /// The joints of `config` outside their limits, as (joint, value, limits).
    pub fn limit_violations(&self, config: &Configuration) -> Vec<(usize, f64, JointLimits)> {
        (0..self.bone_count())
            .filter_map(|i| {
                let limits = self.limits[i]?;
                let v = self.joint_value(config, i)?;
                (!limits.contains(v)).then_some((i, v, limits))
            })
            .collect()
    }

    /// The joints of `config` within `tolerance` of a finite end of their limits.
    pub fn joints_at_limits(&self, config: &Configuration, tolerance: f64) -> Vec<usize> {
        (0..self.bone_count())
            .filter(|&i| {
                let (Some(limits), Some(v)) = (self.limits[i], self.joint_value(config, i)) else {
                    return false;
                };
                (v - limits.lower).abs() <= tolerance || (limits.upper - v).abs() <= tolerance
            })
            .collect()
    }

    /// Checks that `config` fits this chain: one rotation, displacement and length per joint,
    /// finite values, non-negative lengths, hinge rotations along their axis, no rotation of a
    /// prismatic or fixed joint and no displacement of a joint that is not prismatic. Limits are
    /// not checked here ([`Chain::limit_violations`]): forward kinematics is defined everywhere.
    pub fn check_configuration(&self, config: &Configuration) -> Result<()> {
        let n = self.bone_count();
        if config.joint_rotations.len() != n
            || config.bone_lengths.len() != n
            || config.joint_displacements.len() != n
        {
            return Err(Error::input(format!(
                "configuration has {} joint rotations, {} joint displacements and {} bone lengths, the chain has \
                 {n} bones (one per joint): give one of each per joint",
                config.joint_rotations.len(),
                config.joint_displacements.len(),
                config.bone_lengths.len()
            )));
        }
        check_length_vector(&config.base_translation, "configuration base translation")?;
        for (i, &l) in config.bone_lengths.iter().enumerate() {
            if !(l.is_finite() && l >= 0.0) {
                return Err(Error::input(format!(
                    "configuration bone lengths: bone {i} has length {}; a bone length must be a finite number \
                     of metres, zero or more",
                    quote_number(l)
                )));
            }
            named_check(
                |what| check_length_bound(l, what),
                || format!("configuration bone lengths: bone {i}"),
            )?;
        }
        for (i, ((w, &d), kind)) in config
            .joint_rotations
            .iter()
            .zip(&config.joint_displacements)
            .zip(&self.joints)
            .enumerate()
        {
            // exp(0) is the identity: only a non-zero rotation can be too large to compute with.
            named_check(
                |what| {
                    check_finite_vector(w, what).and_then(|()| {
                        if *w == Vector3::zeros() {
                            Ok(())
                        } else {
                            checked_exp(w, what).map(|_| ())
                        }
                    })
                },
                || format!("rotation of joint {i}"),
            )?;
            if !d.is_finite() {
                return Err(Error::input(format!(
                    "displacement {} of joint {i} is not finite",
                    quote_number(d)
                )));
            }
            named_check(
                |what| check_length_bound(d, what),
                || format!("displacement of joint {i}"),
            )?;
            match kind {
                JointKind::Hinge { axis } => {
                    let off_axis = (w - axis.into_inner() * axis.dot(w)).norm();
                    if off_axis > 1e-9 * (1.0 + w.norm()) {
                        return Err(Error::input(format!(
                            "rotation {} of hinge joint {i} is not about its axis {}: give theta * axis",
                            quote_vector(w.iter()),
                            quote_vector(axis.iter())
                        )));
                    }
                }
                JointKind::Prismatic { .. } | JointKind::Fixed if *w != Vector3::zeros() => {
                    return Err(Error::input(format!(
                        "joint {i} is a {} joint and cannot rotate: its rotation must be zero, not {}",
                        kind.name(),
                        quote_vector(w.iter())
                    )));
                }
                _ => {}
            }
            if d != 0.0 && !matches!(kind, JointKind::Prismatic { .. }) {
                return Err(Error::input(format!(
                    "joint {i} is a {} joint and cannot slide: its displacement must be zero, not {}",
                    kind.name(),
                    quote_number(d)
                )));
            }
        }
        Ok(())
    }

    /// The interval [r_min, r_max] of distances from joint 0 that the end effector can reach, when
    /// it is known in closed form: all joints ball joints along straight bones (the lecture's
    /// chain), base and lengths fixed. With total length L and longest bone l_max, r_max = L and
    /// r_min = max(0, 2 l_max - L). `None` for other chains (whose reachable set is not a shell) or
    /// free base/lengths (unbounded).
    pub fn reach(&self, config: &Configuration) -> Option<(f64, f64)> {
        if self.movable_base
            || self.extensible_bones
            || self.joints.iter().any(|j| *j != JointKind::Ball)
            || self.mounted.contains(&true)
        {
            return None;
        }
        let total: f64 = config.bone_lengths.iter().sum();
        let longest = config.bone_lengths.iter().copied().fold(0.0, f64::max);
        Some(((2.0 * longest - total).max(0.0), total))
    }
}

/// A random value of a hinge or prismatic joint `kind` with `limits`, as
/// [`Chain::random_configuration`] draws it: uniform in [lower, upper] where both ends are finite,
/// else in [-pi, pi] (hinge) or [-1, 1] m (prismatic) clipped into the limits. 0 for other kinds.
pub(crate) fn random_joint_value<R: Rng + ?Sized>(
    kind: &JointKind,
    limits: Option<JointLimits>,
    rng: &mut R,
) -> f64 {
    let default_span = match kind {
        JointKind::Hinge { .. } => std::f64::consts::PI,
        JointKind::Prismatic { .. } => 1.0,
        JointKind::Ball | JointKind::Fixed => return 0.0,
    };
    let (lo, hi) = limits.map_or((f64::NEG_INFINITY, f64::INFINITY), |l| (l.lower, l.upper));
    let (lo, hi) = if lo.is_finite() && hi.is_finite() {
        (lo, hi)
    } else {
        (lo.max(-default_span).min(hi), hi.min(default_span).max(lo))
    };
    if lo < hi { rng.random_range(lo..=hi) } else { lo }
}

impl Configuration {
    /// R_i = exp(hat(omega_i)) for every joint (the identity for prismatic and fixed joints).
    pub fn local_rotations(&self) -> Vec<nalgebra::Rotation3<f64>> {
        self.joint_rotations.iter().map(exp).collect()
    }
}
