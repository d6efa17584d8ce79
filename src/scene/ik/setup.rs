//! What an IK animation is made from: the chain, the start configuration, the [`Goal`] (a fixed
//! target q or a [`TargetCircle`] the target moves along), the solvers and the timeline's
//! parameters, as the command line validated them ([`IkSetup`]). The circle's samples are
//!
//! ```text
//! q_j = c + r (cos t_j, sin t_j, 0),   t_j = 2 pi (j mod N) / N,   j = 0 ..= N
//! ```
//!
//! (the first point again at the end, so that the loop closes). Every length is at most
//! [`MAX_LENGTH`].

use crate::Result;
use crate::chain::{Chain, Configuration, SolverKind};
use crate::error::Error;
use nalgebra::Vector3;

/// The largest length (metres) a setup may hold in any bone, base coordinate, target coordinate
/// or path radius: the solvers square lengths, and far larger ones overflow to an infinite
/// residual. The chain's own bound ([`crate::chain::model::MAX_LENGTH`]); the setup checks the
/// target and a start configuration given directly too.
pub use crate::chain::model::MAX_LENGTH;

/// A circle the target moves along: centre, radius, in the horizontal plane z = centre.z, sampled
/// at `samples` points counter-clockwise (seen from above) from angle 0, i.e. from centre + (r, 0, 0).
#[derive(Clone, Debug, PartialEq)]
pub struct TargetCircle {
    pub center: Vector3<f64>,
    pub radius: f64,
    pub samples: usize,
}

impl TargetCircle {
    /// The sample points c + r (cos t_j, sin t_j, 0), t_j = 2 pi j / N, j = 0..N, followed by the
    /// first point again so that the animation loops.
    pub fn points(&self) -> Vec<Vector3<f64>> {
        (0..=self.samples)
            .map(|j| {
                let t = std::f64::consts::TAU * (j % self.samples) as f64 / self.samples as f64;
                self.center + Vector3::new(t.cos(), t.sin(), 0.0) * self.radius
            })
            .collect()
    }
}

/// What the end effector should reach.
#[derive(Clone, Debug, PartialEq)]
pub enum Goal {
    /// A fixed target position q.
    Point(Vector3<f64>),
    /// A moving target, tracked with warm starts.
    Circle(TargetCircle),
}

/// Everything an IK animation is made from (validated by the command line).
#[derive(Clone, Debug, PartialEq)]
pub struct IkSetup {
    pub chain: Chain,
    /// The configuration every solver starts from.
    pub start: Configuration,
    pub goal: Goal,
    /// The solvers, one panel each, in this order.
    pub solvers: Vec<SolverKind>,
    /// Converged when ||p_n - q|| <= tolerance (metres).
    pub tolerance: f64,
    /// The iteration cap of each solve.
    pub max_iterations: usize,
    /// In-between frames per iteration.
    pub substeps: usize,
    /// The total frame count if given (`--frames`); otherwise automatic.
    pub frames: Option<usize>,
}

impl IkSetup {
    /// Refuses a setup without solvers or with a length beyond [`MAX_LENGTH`] (bones, base,
    /// target coordinates, path radius).
    pub(super) fn check(&self) -> Result<()> {
        if self.solvers.is_empty() {
            return Err(Error::input("ik: give at least one solver"));
        }
        let goal_lengths: Vec<f64> = match &self.goal {
            Goal::Point(q) => q.iter().copied().collect(),
            Goal::Circle(c) => c.center.iter().copied().chain([c.radius]).collect(),
        };
        let start = &self.start;
        let largest = (start.bone_lengths.iter().chain(start.base_translation.iter()))
            .chain(&goal_lengths)
            .fold(0.0_f64, |m, v| m.max(v.abs()));
        if largest > MAX_LENGTH {
            return Err(Error::input(format!(
                "ik: a length of {largest:e} m is beyond {MAX_LENGTH:e} m; give the bones, base and target \
                 in a unit that keeps them below it (kilometres, say)"
            )));
        }
        Ok(())
    }
}
