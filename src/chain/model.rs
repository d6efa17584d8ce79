//! The chain model of the lecture: which joints a chain has, which of its parameters are free,
//! and a configuration (the values of the twists xi_0 .. xi_n).
//!
//! A chain of n bones has joints 0 .. n-1, each with a rotation omega_i (angle-axis), and an
//! end effector, joint n, with no rotation of its own:
//!
//! ```text
//! xi_0 = (omega_0, T_0)              base: position of joint 0, orientation of bone 0
//! xi_i = (omega_i, (l_i, 0, 0))      internal: bone i-1 has length l_i along the local x axis
//! xi_n = (0,       (l_n, 0, 0))      end effector: the tip of the last bone
//! ```
//!
//! (`l_i` is `bone_lengths[i - 1]` here: bones are numbered from 0.) Free parameters, in the order of
//! the parameter vector x: the joint rotations (3 per ball joint, 1 per hinge joint), then the bone
//! lengths if the bones are extensible (prismatic), then T_0 if the base is movable.

use nalgebra::{DVector, Rotation3, Unit, Vector3};

use crate::error::{Error, Result, quote_number, quote_vector};
use crate::so3::direction::direction;
use crate::so3::maps::{checked_exp, exp, log};

/// How a joint may rotate its bone relative to the parent frame.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKind {
    /// A ball joint: any rotation omega in R^3 (angle-axis), 3 degrees of freedom.
    Ball,
    /// A hinge joint: rotations omega = theta * axis about one fixed axis of the parent frame,
    /// 1 degree of freedom (theta, radians).
    Hinge {
        /// The unit rotation axis in the parent (bone-local) frame.
        axis: Unit<Vector3<f64>>,
    },
}

impl JointKind {
    /// A hinge about `axis` (any non-zero finite vector, of any size: it is normalised by
    /// [`direction`], which scales first, so [1e300, 1e300, 0] is the hinge of [1, 1, 0]).
    pub fn hinge(axis: Vector3<f64>) -> Result<Self> {
        let (axis, _) = direction(&axis).ok_or_else(|| {
            Error::input(format!(
                "hinge axis {} cannot be normalised: give a non-zero finite vector such as [0, 0, 1]",
                quote_vector(axis.iter())
            ))
        })?;
        Ok(JointKind::Hinge { axis })
    }

    /// The number of free parameters of this joint: 3 (ball) or 1 (hinge).
    pub fn degrees_of_freedom(&self) -> usize {
        match self {
            JointKind::Ball => 3,
            JointKind::Hinge { .. } => 1,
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

/// A kinematic chain: bones, joint kinds, and which parameters are free. Fixed values (base
/// position, bone lengths) live in the [`Configuration`]; the chain only says what may change.
#[derive(Clone, Debug, PartialEq)]
pub struct Chain {
    bone_lengths: Vec<f64>,
    joints: Vec<JointKind>,
    base_translation: Vector3<f64>,
    movable_base: bool,
    extensible_bones: bool,
}

/// The values of all twists: T_0, omega_0 .. omega_{n-1} and l_1 .. l_n. Forward kinematics is a
/// function of this alone.
#[derive(Clone, Debug, PartialEq)]
pub struct Configuration {
    /// T_0: the world position of joint 0 (metres).
    pub base_translation: Vector3<f64>,
    /// omega_i: the rotation of joint i relative to its parent frame, angle-axis (radians). For a
    /// hinge joint it is theta * axis.
    pub joint_rotations: Vec<Vector3<f64>>,
    /// The length of each bone (metres), bone i from joint i to joint i + 1.
    pub bone_lengths: Vec<f64>,
}

/// Checks that every bone length is a positive finite number; `what` names the list in the error.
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

impl Chain {
    /// A chain of ball joints with the given bone lengths, base fixed at the origin, bones of fixed
    /// length. Fails with [`Error::Input`] if a length is zero, negative or not finite.
    pub fn new(bone_lengths: &[f64]) -> Result<Self> {
        check_bone_lengths(bone_lengths, "bone lengths")?;
        Ok(Chain {
            bone_lengths: bone_lengths.to_vec(),
            joints: vec![JointKind::Ball; bone_lengths.len()],
            base_translation: Vector3::zeros(),
            movable_base: false,
            extensible_bones: false,
        })
    }

    /// Replaces the joint kinds (one per bone: joint i rotates bone i).
    pub fn with_joints(mut self, joints: Vec<JointKind>) -> Result<Self> {
        if joints.len() != self.bone_lengths.len() {
            return Err(Error::input(format!(
                "{} joint kinds given for {} bones: give one joint kind per bone",
                joints.len(),
                self.bone_lengths.len()
            )));
        }
        self.joints = joints;
        Ok(self)
    }

    /// Sets the rest position T_0 of the base (joint 0).
    pub fn with_base_translation(mut self, base: Vector3<f64>) -> Result<Self> {
        check_finite_vector(&base, "base translation")?;
        self.base_translation = base;
        Ok(self)
    }

    /// Makes T_0 free (+3 degrees of freedom) or fixed.
    pub fn with_movable_base(mut self, movable: bool) -> Self {
        self.movable_base = movable;
        self
    }

    /// Makes every bone length free (prismatic joints, +1 degree of freedom per bone) or fixed.
    pub fn with_extensible_bones(mut self, extensible: bool) -> Self {
        self.extensible_bones = extensible;
        self
    }

    /// The number of bones n (= the number of rotating joints; the end effector is joint n).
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

    /// The number of free parameters: sum of joint DOFs, + n if extensible, + 3 if movable base.
    pub fn parameter_count(&self) -> usize {
        self.joint_parameter_count()
            + if self.extensible_bones {
                self.bone_count()
            } else {
                0
            }
            + if self.movable_base { 3 } else { 0 }
    }

    /// The number of rotation parameters (3 per ball joint, 1 per hinge).
    pub(crate) fn joint_parameter_count(&self) -> usize {
        self.joints.iter().map(JointKind::degrees_of_freedom).sum()
    }

    /// The rest pose: every omega_i = 0 (a straight chain along the base x axis), the rest bone
    /// lengths and the rest base position.
    pub fn rest_configuration(&self) -> Configuration {
        Configuration {
            base_translation: self.base_translation,
            joint_rotations: vec![Vector3::zeros(); self.bone_count()],
            bone_lengths: self.bone_lengths.clone(),
        }
    }

    /// Checks that `config` fits this chain: as many rotations and lengths as bones, finite values,
    /// positive lengths, hinge rotations along their axis.
    pub fn check_configuration(&self, config: &Configuration) -> Result<()> {
        let n = self.bone_count();
        if config.joint_rotations.len() != n || config.bone_lengths.len() != n {
            return Err(Error::input(format!(
                "configuration has {} joint rotations and {} bone lengths, the chain has {n} bones: give one of each per bone",
                config.joint_rotations.len(),
                config.bone_lengths.len()
            )));
        }
        check_finite_vector(&config.base_translation, "configuration base translation")?;
        check_bone_lengths(&config.bone_lengths, "configuration bone lengths")?;
        for (i, (w, kind)) in config.joint_rotations.iter().zip(&self.joints).enumerate() {
            check_finite_vector(w, &format!("rotation of joint {i}"))?;
            checked_exp(w, &format!("rotation of joint {i}"))?;
            if let JointKind::Hinge { axis } = kind {
                let off_axis = (w - axis.into_inner() * axis.dot(w)).norm();
                if off_axis > 1e-9 * (1.0 + w.norm()) {
                    return Err(Error::input(format!(
                        "rotation {} of hinge joint {i} is not about its axis {}: give theta * axis",
                        quote_vector(w.iter()),
                        quote_vector(axis.iter())
                    )));
                }
            }
        }
        Ok(())
    }

    /// The free parameters x of `config` in the documented order (angle-axis components for ball
    /// joints, theta = axis . omega for hinges, then lengths, then T_0). Entries a configuration that
    /// does not fit the chain ([`Chain::check_configuration`]) lacks are left 0.
    pub fn parameters(&self, config: &Configuration) -> DVector<f64> {
        let mut x = DVector::zeros(self.parameter_count());
        let mut k = 0;
        for (w, kind) in config.joint_rotations.iter().zip(&self.joints) {
            match kind {
                JointKind::Ball => {
                    x.fixed_rows_mut::<3>(k).copy_from(w);
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    x[k] = axis.dot(w);
                    k += 1;
                }
            }
        }
        if self.extensible_bones {
            for &l in config.bone_lengths.iter().take(self.bone_count()) {
                x[k] = l;
                k += 1;
            }
        }
        if self.movable_base {
            x.fixed_rows_mut::<3>(k).copy_from(&config.base_translation);
        }
        x
    }

    /// The configuration with free parameters `x` (the inverse of [`Chain::parameters`]); the fixed
    /// values are taken from `fixed`. Fails if `x` does not have [`Chain::parameter_count`] entries or
    /// `fixed` does not fit the chain.
    pub fn with_parameters(&self, fixed: &Configuration, x: &DVector<f64>) -> Result<Configuration> {
        self.check_configuration(fixed)?;
        self.check_parameter_vector(x, "parameter vector")?;
        Ok(self.with_parameters_unchecked(fixed, x))
    }

    fn check_parameter_vector(&self, x: &DVector<f64>, what: &str) -> Result<()> {
        if x.len() != self.parameter_count() {
            return Err(Error::input(format!(
                "{what} has {} entries, the chain has {} free parameters",
                x.len(),
                self.parameter_count()
            )));
        }
        if !x.iter().all(|v| v.is_finite()) {
            return Err(Error::input(format!("{what} has a non-finite entry")));
        }
        Ok(())
    }

    /// [`Chain::with_parameters`] without the checks.
    pub(crate) fn with_parameters_unchecked(&self, fixed: &Configuration, x: &DVector<f64>) -> Configuration {
        let mut config = fixed.clone();
        let mut k = 0;
        for (w, kind) in config.joint_rotations.iter_mut().zip(&self.joints) {
            match kind {
                JointKind::Ball => {
                    *w = x.fixed_rows::<3>(k).into_owned();
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    *w = axis.into_inner() * x[k];
                    k += 1;
                }
            }
        }
        if self.extensible_bones {
            for l in config.bone_lengths.iter_mut() {
                *l = x[k];
                k += 1;
            }
        }
        if self.movable_base {
            config.base_translation = x.fixed_rows::<3>(k).into_owned();
        }
        config
    }

    /// Applies the step `dx` to `config`. Ball joints follow `parameterisation` (additive on omega,
    /// or R_i exp(hat(delta_i)) on the manifold; either way omega is kept with |omega| <= pi by
    /// re-taking log, which leaves the rotation unchanged); hinges add d theta; lengths and T_0
    /// add. Extensible lengths are projected to stay >= 1e-9 (a bone cannot pass through zero).
    /// Fails if `dx` does not have [`Chain::parameter_count`] finite entries or `config` does not fit.
    pub fn retract(
        &self,
        config: &Configuration,
        dx: &DVector<f64>,
        parameterisation: Parameterisation,
    ) -> Result<Configuration> {
        self.check_configuration(config)?;
        self.check_parameter_vector(dx, "step")?;
        Ok(self
            .retract_with_rotations(config, &config.local_rotations(), dx, parameterisation)
            .0)
    }

    /// [`Chain::retract`] given the local rotations R_i = exp(hat(omega_i)) of `config`, returning the
    /// new configuration and its local rotations. On the manifold the new rotation is the product
    /// R_i exp(hat(delta_i)) itself (equal to exp(hat(log(...))) up to rounding), which saves the
    /// solvers one exp per joint and step.
    pub(crate) fn retract_with_rotations(
        &self,
        config: &Configuration,
        rotations: &[Rotation3<f64>],
        dx: &DVector<f64>,
        parameterisation: Parameterisation,
    ) -> (Configuration, Vec<Rotation3<f64>>) {
        let mut out = config.clone();
        let mut new_rotations = Vec::with_capacity(rotations.len());
        let mut k = 0;
        for ((w, kind), r) in out.joint_rotations.iter_mut().zip(&self.joints).zip(rotations) {
            match kind {
                JointKind::Ball => {
                    let d = dx.fixed_rows::<3>(k).into_owned();
                    match parameterisation {
                        Parameterisation::AngleAxis => {
                            *w = wrap_angle_axis(&(*w + d));
                            new_rotations.push(exp(w));
                        }
                        Parameterisation::Manifold => {
                            let moved = r * exp(&d);
                            *w = log(&moved);
                            new_rotations.push(moved);
                        }
                    }
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    *w += axis.into_inner() * dx[k];
                    new_rotations.push(exp(w));
                    k += 1;
                }
            }
        }
        if self.extensible_bones {
            for l in out.bone_lengths.iter_mut() {
                *l = (*l + dx[k]).max(1e-9);
                k += 1;
            }
        }
        if self.movable_base {
            out.base_translation += dx.fixed_rows::<3>(k);
        }
        (out, new_rotations)
    }

    /// The tangent difference b - a in parameter space, the step that takes a to b on the manifold:
    /// log(R_a^T R_b) per ball joint, theta_b - theta_a per hinge, then length and T_0 differences.
    /// Its norm is the step length reported in solver traces.
    pub fn tangent_difference(&self, a: &Configuration, b: &Configuration) -> DVector<f64> {
        let mut d = DVector::zeros(self.parameter_count());
        let mut k = 0;
        for ((wa, wb), kind) in a.joint_rotations.iter().zip(&b.joint_rotations).zip(&self.joints) {
            match kind {
                JointKind::Ball => {
                    d.fixed_rows_mut::<3>(k).copy_from(&relative_rotation(wa, wb));
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    d[k] = axis.dot(&(wb - wa));
                    k += 1;
                }
            }
        }
        if self.extensible_bones {
            for (la, lb) in a.bone_lengths.iter().zip(&b.bone_lengths) {
                d[k] = lb - la;
                k += 1;
            }
        }
        if self.movable_base {
            d.fixed_rows_mut::<3>(k)
                .copy_from(&(b.base_translation - a.base_translation));
        }
        d
    }

    /// The interval [r_min, r_max] of distances from joint 0 that the end effector can reach, when
    /// it is known in closed form: all joints ball joints, base and lengths fixed. With total
    /// length L and longest bone l_max, r_max = L and r_min = max(0, 2 l_max - L). `None` for
    /// chains with hinges (whose reachable set is not a shell) or free base/lengths (unbounded).
    pub fn reach(&self, config: &Configuration) -> Option<(f64, f64)> {
        if self.movable_base || self.extensible_bones || self.joints.iter().any(|j| *j != JointKind::Ball) {
            return None;
        }
        let total: f64 = config.bone_lengths.iter().sum();
        let longest = config.bone_lengths.iter().copied().fold(0.0, f64::max);
        Some(((2.0 * longest - total).max(0.0), total))
    }
}

/// log(R_a^T R_b) for angle-axis a, b: the rotation that takes R_a to R_b in R_a's frame.
pub(crate) fn relative_rotation(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    log(&(exp(a).transpose() * exp(b)))
}

/// An angle-axis vector of the same rotation with |omega| <= pi (log(exp(omega)), done only when
/// |omega| > pi so that ordinary vectors pass through bit-for-bit).
fn wrap_angle_axis(w: &Vector3<f64>) -> Vector3<f64> {
    if w.norm() > std::f64::consts::PI {
        log(&exp(w))
    } else {
        *w
    }
}

impl Configuration {
    /// R_i = exp(hat(omega_i)) for every joint.
    pub fn local_rotations(&self) -> Vec<Rotation3<f64>> {
        self.joint_rotations.iter().map(exp).collect()
    }
}
