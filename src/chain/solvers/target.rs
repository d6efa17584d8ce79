//! What a solve aims at and how far it is from it: the [`Target`] (a position q, optionally an
//! orientation R_t, and the [`ComponentMask`] of the error components that count) and the residual
//! the least-squares solvers drive to zero,
//!
//! ```text
//! e(x) = p_n(x) - q                              (position target: 3 rows)
//! e(x) = [p_n(x) - q; w log(R_t^T R_e(x))]       (with an orientation target: 6 rows)
//! ```
//!
//! with p_n and R_e the end effector's position and orientation and w the orientation weight
//! (metres per radian, [`SolverOptions::orientation_weight`](super::SolverOptions)); the mask keeps
//! only the rows it selects. The pose error as users read it, (q - p_n, log(R_e^T R_t)), is -e row
//! by row: log(R_e^T R_t) = -log(R_t^T R_e), and the rotation error has the same coordinates in the
//! tip frame and the target frame (a rotation leaves its axis fixed), so `rx, ry, rz` are the
//! rotation about the target's (and the tip's) own x, y, z axes. Masking `rz` leaves the roll about
//! the tool's z axis free: the tip's z axis still has to point along the target's.

use std::fmt;
use std::str::FromStr;

use nalgebra::{DVector, Rotation3, Vector3};

use crate::chain::fk::Pose;
use crate::error::{Error, Result};
use crate::so3::maps::log;

/// The six error components in order: position x, y, z (world), rotation rx, ry, rz.
pub const COMPONENT_NAMES: [&str; 6] = ["x", "y", "z", "rx", "ry", "rz"];

/// Which of the six error components a solve drives to zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ComponentMask(pub [bool; 6]);

impl ComponentMask {
    /// x, y, z: the position only.
    pub const POSITION: ComponentMask = ComponentMask([true, true, true, false, false, false]);
    /// All six: position and orientation.
    pub const ALL: ComponentMask = ComponentMask([true; 6]);

    /// Whether any rotation component is selected.
    pub fn has_rotation(&self) -> bool {
        self.0[3..].iter().any(|&b| b)
    }

    /// The number of selected components (rows of the residual).
    pub fn count(&self) -> usize {
        self.0.iter().filter(|&&b| b).count()
    }

    /// The indices 0..6 of the selected components.
    pub fn rows(&self) -> impl Iterator<Item = usize> + '_ {
        (0..6).filter(|&i| self.0[i])
    }

    /// The names of the selected components, e.g. `["x", "y", "z", "rz"]`.
    pub fn names(&self) -> Vec<&'static str> {
        self.rows().map(|i| COMPONENT_NAMES[i]).collect()
    }

    /// The norm of the selected position components of `v` (world x, y, z).
    pub fn position_norm(&self, v: &Vector3<f64>) -> f64 {
        (0..3)
            .filter(|&i| self.0[i])
            .map(|i| v[i] * v[i])
            .sum::<f64>()
            .sqrt()
    }

    /// The norm of the selected rotation components of `v` (rx, ry, rz).
    pub fn rotation_norm(&self, v: &Vector3<f64>) -> f64 {
        (0..3)
            .filter(|&i| self.0[3 + i])
            .map(|i| v[i] * v[i])
            .sum::<f64>()
            .sqrt()
    }
}

impl fmt::Display for ComponentMask {
    /// The selected names joined by commas, as `--mask` takes them.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.names().join(","))
    }
}

impl FromStr for ComponentMask {
    type Err = Error;

    /// Parses a comma-separated list of x, y, z, rx, ry, rz (any order, no repeats), or `all`.
    fn from_str(s: &str) -> Result<Self> {
        if s.trim().eq_ignore_ascii_case("all") {
            return Ok(ComponentMask::ALL);
        }
        let mut mask = [false; 6];
        for part in s.split(',').map(str::trim) {
            let Some(i) = COMPONENT_NAMES.iter().position(|n| n.eq_ignore_ascii_case(part)) else {
                return Err(Error::input(format!(
                    "--mask {s:?}: '{part}' is not an error component; give some of x,y,z,rx,ry,rz (e.g. --mask \
                     x,y,z,rx,ry to leave the roll about the tool axis free) or all"
                )));
            };
            if mask[i] {
                return Err(Error::input(format!("--mask {s:?}: '{part}' is given twice")));
            }
            mask[i] = true;
        }
        Ok(ComponentMask(mask))
    }
}

/// What the end effector should reach: a position q, optionally an orientation R_t, and which
/// error components count.
#[derive(Clone, Debug, PartialEq)]
pub struct Target {
    /// q, world coordinates (metres).
    pub position: Vector3<f64>,
    /// R_t: if given, the end effector's orientation R_e should equal it too; the residual gets the
    /// rows w log(R_t^T R_e) (beyond the lecture, which targets positions only).
    pub orientation: Option<Rotation3<f64>>,
    /// The components of the error that count ([`Target::with_mask`]).
    pub mask: ComponentMask,
}

impl Target {
    /// A position-only target (mask x, y, z).
    pub fn position(q: Vector3<f64>) -> Self {
        Target {
            position: q,
            orientation: None,
            mask: ComponentMask::POSITION,
        }
    }

    /// A position and orientation target (all six components).
    pub fn pose(q: Vector3<f64>, orientation: Rotation3<f64>) -> Self {
        Target {
            position: q,
            orientation: Some(orientation),
            mask: ComponentMask::ALL,
        }
    }

    /// This target with only the `mask` components counted. Fails if the mask selects nothing, or
    /// a rotation component of a target without an orientation.
    pub fn with_mask(mut self, mask: ComponentMask) -> Result<Self> {
        if mask.count() == 0 {
            return Err(Error::input(
                "--mask selects no error component: give some of x,y,z,rx,ry,rz",
            ));
        }
        if mask.has_rotation() && self.orientation.is_none() {
            return Err(Error::input(format!(
                "--mask {mask} selects rotation components, but the target has no orientation: give --target-pose \
                 X,Y,Z/ROT, or mask only x, y, z"
            )));
        }
        self.mask = mask;
        Ok(self)
    }

    /// Whether the whole position and nothing else counts (the lecture's target).
    pub fn is_position_only(&self) -> bool {
        self.mask == ComponentMask::POSITION
    }
}

/// The residual e(x) at a pose: the vector the least-squares solvers drive to zero, and its parts.
#[derive(Clone, Debug)]
pub(crate) struct Residual {
    /// e: the masked rows of [p_n - q; w log(R_t^T R_e)].
    pub vector: DVector<f64>,
    /// The norm of the masked components of p_n - q.
    pub position: f64,
    /// log(R_t^T R_e), all three components, with an orientation target.
    pub rotation: Option<Vector3<f64>>,
    /// The norm of its masked components.
    pub rotation_norm: Option<f64>,
}

impl Residual {
    /// A residual of no rows, for a candidate yet to be filled.
    pub(crate) fn empty() -> Residual {
        Residual {
            vector: DVector::zeros(0),
            position: 0.0,
            rotation: None,
            rotation_norm: None,
        }
    }

    pub(crate) fn of(target: &Target, pose: &Pose, orientation_weight: f64) -> Residual {
        let mut residual = Residual::empty();
        residual.update(target, pose, orientation_weight);
        residual
    }

    /// [`Residual::of`] written into `self`, whose vector is reused when it has the right length
    /// (a solver's trials allocate nothing).
    pub(crate) fn update(&mut self, target: &Target, pose: &Pose, orientation_weight: f64) {
        let dp = pose.end_effector() - target.position;
        let mask = target.mask;
        let rotation = target
            .orientation
            .as_ref()
            .map(|goal| log(&(goal.transpose() * pose.end_orientation())));
        let rows = mask.count();
        if self.vector.len() != rows {
            self.vector = DVector::zeros(rows);
        }
        let dr = rotation.unwrap_or_else(Vector3::zeros) * orientation_weight;
        for (slot, i) in self.vector.iter_mut().zip(mask.rows()) {
            *slot = if i < 3 { dp[i] } else { dr[i - 3] };
        }
        self.position = mask.position_norm(&dp);
        self.rotation = rotation;
        self.rotation_norm = rotation.map(|r| mask.rotation_norm(&r));
    }

    /// ||e||, the quantity the line searches and damping decisions compare.
    pub(crate) fn norm(&self) -> f64 {
        self.vector.norm()
    }
}
