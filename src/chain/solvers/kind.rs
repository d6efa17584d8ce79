//! The IK solvers by name: the five [`SolverKind`]s, their command-line names (parsed
//! case-insensitively, an unknown name answered with the valid ones), and which of them step with
//! the Jacobian J of the residual (Newton, transpose, DLS) rather than geometrically (CCD, FABRIK).

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// The IK solvers, by the names the command line uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SolverKind {
    /// Newton / Gauss-Newton with the SVD pseudo-inverse: `newton`.
    Newton,
    /// The Jacobian transpose ("if speed is critical"): `transpose`.
    Transpose,
    /// Damped least squares (Levenberg-Marquardt): `dls`.
    Dls,
    /// Cyclic coordinate descent: `ccd`.
    Ccd,
    /// Forward and backward reaching inverse kinematics: `fabrik`.
    Fabrik,
}

impl SolverKind {
    /// Every solver, in the order they are listed and drawn.
    pub const ALL: [SolverKind; 5] = [
        SolverKind::Newton,
        SolverKind::Transpose,
        SolverKind::Dls,
        SolverKind::Ccd,
        SolverKind::Fabrik,
    ];

    /// The command-line name: newton, transpose, dls, ccd or fabrik.
    pub fn name(self) -> &'static str {
        match self {
            SolverKind::Newton => "newton",
            SolverKind::Transpose => "transpose",
            SolverKind::Dls => "dls",
            SolverKind::Ccd => "ccd",
            SolverKind::Fabrik => "fabrik",
        }
    }

    /// Whether the solver uses the Jacobian (and so supports orientation targets, free bone
    /// lengths and a movable base).
    pub fn uses_jacobian(self) -> bool {
        matches!(self, SolverKind::Newton | SolverKind::Transpose | SolverKind::Dls)
    }
}

impl fmt::Display for SolverKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for SolverKind {
    type Err = Error;

    /// Parses a solver name (case-insensitive); the error lists the valid names.
    fn from_str(s: &str) -> Result<Self> {
        let wanted = s.trim().to_ascii_lowercase();
        SolverKind::ALL
            .into_iter()
            .find(|k| k.name() == wanted)
            .ok_or_else(|| {
                let names: Vec<&str> = SolverKind::ALL.iter().map(|k| k.name()).collect();
                Error::input(format!(
                    "unknown IK solver '{s}': valid solvers are {}",
                    names.join(", ")
                ))
            })
    }
}
