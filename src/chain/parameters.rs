//! The parameter vector x of a chain (its free values, in the order of [`model`](super::model)),
//! steps x <- x + dx that respect the joint limits, and the tangent difference between two
//! configurations.

use nalgebra::{DVector, Rotation3, Vector3};

use crate::chain::model::{Chain, Configuration, JointKind, JointLimits, Parameterisation};
use crate::error::{Error, Result};
use crate::so3::maps::{exp, log};

/// The smallest length an extensible bone is projected to (a bone cannot pass through zero).
pub const MIN_EXTENSIBLE_LENGTH: f64 = 1e-9;

impl Chain {
    /// The free parameters x of `config` in the documented order (angle-axis components for ball
    /// joints, theta = axis . omega for hinges, d for prismatic joints, then lengths, then T_0).
    /// Entries a configuration that does not fit the chain ([`Chain::check_configuration`]) lacks
    /// are left 0.
    pub fn parameters(&self, config: &Configuration) -> DVector<f64> {
        let mut x = DVector::zeros(self.parameter_count());
        let mut k = 0;
        for (i, (w, kind)) in config.joint_rotations.iter().zip(self.joints()).enumerate() {
            match kind {
                JointKind::Ball => {
                    x.fixed_rows_mut::<3>(k).copy_from(w);
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    x[k] = axis.dot(w);
                    k += 1;
                }
                JointKind::Prismatic { .. } => {
                    x[k] = config.joint_displacements.get(i).copied().unwrap_or(0.0);
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        if self.extensible_bones() {
            for &l in config.bone_lengths.iter().take(self.bone_count()) {
                x[k] = l;
                k += 1;
            }
        }
        if self.movable_base() {
            x.fixed_rows_mut::<3>(k).copy_from(&config.base_translation);
        }
        x
    }

    /// The limits of each free parameter (in the order of [`Chain::parameters`]): a limited hinge's
    /// or prismatic joint's, and none for ball-joint components, lengths and the base.
    pub fn parameter_limits(&self) -> Vec<Option<JointLimits>> {
        self.per_parameter_limits(|_, limits| limits)
    }

    /// The limits that stop each free parameter: [`Chain::parameter_limits`], except none for a
    /// hinge whose limits [span a full turn](JointLimits::spans_full_turn) ([`JointKind::stops`]).
    pub fn parameter_stops(&self) -> Vec<Option<JointLimits>> {
        self.per_parameter_limits(JointKind::stops)
    }

    /// `of(kind, limits)` of each hinge and prismatic joint at its parameter, none elsewhere.
    fn per_parameter_limits(
        &self,
        of: impl Fn(&JointKind, Option<JointLimits>) -> Option<JointLimits>,
    ) -> Vec<Option<JointLimits>> {
        let mut limits = Vec::with_capacity(self.parameter_count());
        for (kind, limit) in self.joints().iter().zip(self.joint_limits()) {
            match kind {
                JointKind::Ball => limits.extend([None; 3]),
                JointKind::Hinge { .. } | JointKind::Prismatic { .. } => limits.push(of(kind, *limit)),
                JointKind::Fixed => {}
            }
        }
        limits.resize(self.parameter_count(), None);
        limits
    }

    /// The configuration with free parameters `x` (the inverse of [`Chain::parameters`]); the fixed
    /// values are taken from `fixed`. Fails if `x` does not have [`Chain::parameter_count`] entries or
    /// `fixed` does not fit the chain. Limits are not applied.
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
        for (i, kind) in self.joints().iter().enumerate() {
            match kind {
                JointKind::Ball => {
                    config.joint_rotations[i] = x.fixed_rows::<3>(k).into_owned();
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    config.joint_rotations[i] = axis.into_inner() * x[k];
                    k += 1;
                }
                JointKind::Prismatic { .. } => {
                    config.joint_displacements[i] = x[k];
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        if self.extensible_bones() {
            for l in config.bone_lengths.iter_mut() {
                *l = x[k];
                k += 1;
            }
        }
        if self.movable_base() {
            config.base_translation = x.fixed_rows::<3>(k).into_owned();
        }
        config
    }

    /// Applies the step `dx` to `config`, projected onto the joint limits. Ball joints follow
    /// `parameterisation` (additive on omega, or R_i exp(hat(delta_i)) on the manifold; either way
    /// omega is kept with |omega| <= pi by re-taking log, which leaves the rotation unchanged);
    /// hinges add d theta and prismatic joints d d, each then moved into its limits (clamped; a
    /// hinge whose limits span a full turn wrapped by whole turns, [`JointLimits::project_angle`]); lengths and
    /// T_0 add. Extensible lengths are projected to stay >= [`MIN_EXTENSIBLE_LENGTH`]. Fails if `dx`
    /// does not have [`Chain::parameter_count`] finite entries or `config` does not fit.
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
        self.retract_into(
            config,
            rotations,
            dx,
            parameterisation,
            &mut out,
            &mut new_rotations,
        );
        (out, new_rotations)
    }

    /// [`Chain::retract_with_rotations`] written into `out` and `new_rotations`, whose vectors are
    /// reused.
    pub(crate) fn retract_into(
        &self,
        config: &Configuration,
        rotations: &[Rotation3<f64>],
        dx: &DVector<f64>,
        parameterisation: Parameterisation,
        out: &mut Configuration,
        new_rotations: &mut Vec<Rotation3<f64>>,
    ) {
        out.clone_from(config);
        new_rotations.clear();
        let mut k = 0;
        let limits = self.joint_limits();
        for (i, (kind, r)) in self.joints().iter().zip(rotations).enumerate() {
            let w = &mut out.joint_rotations[i];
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
                    let theta = match limits[i] {
                        None => axis.dot(w) + dx[k],
                        Some(limits) => limits.project_angle(axis.dot(w) + dx[k]),
                    };
                    *w = axis.into_inner() * theta;
                    new_rotations.push(Rotation3::from_axis_angle(axis, theta));
                    k += 1;
                }
                JointKind::Prismatic { .. } => {
                    let d = &mut out.joint_displacements[i];
                    *d += dx[k];
                    if let Some(limits) = limits[i] {
                        *d = limits.clamp(*d);
                    }
                    new_rotations.push(*r);
                    k += 1;
                }
                JointKind::Fixed => new_rotations.push(*r),
            }
        }
        if self.extensible_bones() {
            for l in out.bone_lengths.iter_mut() {
                *l = (*l + dx[k]).max(MIN_EXTENSIBLE_LENGTH);
                k += 1;
            }
        }
        if self.movable_base() {
            out.base_translation += dx.fixed_rows::<3>(k);
        }
    }

    /// The tangent difference b - a in parameter space, the step that takes a to b on the manifold:
    /// log(R_a^T R_b) per ball joint, theta_b - theta_a per hinge, d_b - d_a per prismatic joint,
    /// then length and T_0 differences. Its norm is the step length reported in solver traces.
    pub fn tangent_difference(&self, a: &Configuration, b: &Configuration) -> DVector<f64> {
        let mut d = DVector::zeros(self.parameter_count());
        let mut k = 0;
        for (i, kind) in self.joints().iter().enumerate() {
            let (wa, wb) = (&a.joint_rotations[i], &b.joint_rotations[i]);
            match kind {
                JointKind::Ball => {
                    d.fixed_rows_mut::<3>(k).copy_from(&relative_rotation(wa, wb));
                    k += 3;
                }
                JointKind::Hinge { axis } => {
                    d[k] = axis.dot(&(wb - wa));
                    k += 1;
                }
                JointKind::Prismatic { .. } => {
                    d[k] = b.joint_displacements[i] - a.joint_displacements[i];
                    k += 1;
                }
                JointKind::Fixed => {}
            }
        }
        if self.extensible_bones() {
            for (la, lb) in a.bone_lengths.iter().zip(&b.bone_lengths) {
                d[k] = lb - la;
                k += 1;
            }
        }
        if self.movable_base() {
            d.fixed_rows_mut::<3>(k)
                .copy_from(&(b.base_translation - a.base_translation));
        }
        d
    }
}

/// log(R_a^T R_b) for angle-axis a, b: the rotation that takes R_a to R_b in R_a's frame.
pub(crate) fn relative_rotation(a: &Vector3<f64>, b: &Vector3<f64>) -> Vector3<f64> {
    log(&(exp(a).transpose() * exp(b)))
}

/// An angle-axis vector of the same rotation with |omega| <= pi (log(exp(omega)), done only when
/// |omega| > pi so that ordinary vectors pass through bit-for-bit).
pub(crate) fn wrap_angle_axis(w: &Vector3<f64>) -> Vector3<f64> {
    if w.norm() > std::f64::consts::PI {
        log(&exp(w))
    } else {
        *w
    }
}
