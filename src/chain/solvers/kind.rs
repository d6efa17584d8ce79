//! The IK solvers by name: the five [`SolverKind`]s, their command-line names (parsed
//! case-insensitively, an unknown name answered with the valid ones), which of them step with
//! the Jacobian J of the residual (Newton, transpose, DLS) rather than geometrically (CCD, FABRIK),
//! and what the geometric ones cannot do ([`SolverKind::check_supports`], [`SolverKind::caveat`]).

use std::fmt;
use std::str::FromStr;

use crate::chain::model::Chain;
use crate::error::{Error, Result};

use super::Target;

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

    /// Whether the solver uses the Jacobian (and so supports orientation targets, masks, prismatic
    /// joints, free bone lengths and a movable base).
    pub fn uses_jacobian(self) -> bool {
        matches!(self, SolverKind::Newton | SolverKind::Transpose | SolverKind::Dls)
    }

    /// Refuses (an input error saying why and what to use instead) a target or chain this solver
    /// cannot handle: CCD and FABRIK turn rotating joints to bring the tip onto a point, so they
    /// cannot follow an orientation target or a mask, and would leave prismatic joints, extensible
    /// bones and a movable base where they are (and then report a distance they never tried to
    /// close).
    pub fn check_supports(self, chain: &Chain, target: &Target) -> Result<()> {
        if self.uses_jacobian() {
            return Ok(());
        }
        let why = if target.orientation.is_some() {
            "cannot follow an orientation target (it turns joints to bring the tip onto a point)".to_string()
        } else if !target.is_position_only() {
            format!(
                "reaches whole positions and cannot drive only the masked components {}",
                target.mask
            )
        } else if chain.has_prismatic_joints() {
            "turns rotating joints only, so this chain's prismatic joints would never move".to_string()
        } else if chain.extensible_bones() {
            "turns joints only, so this chain's extensible bones would keep their lengths".to_string()
        } else if chain.movable_base() {
            "turns joints only, so this chain's movable base would stay where it is".to_string()
        } else {
            return Ok(());
        };
        Err(Error::input(format!(
            "{self} {why}: use newton, dls or transpose"
        )))
    }

    /// A limitation worth saying next to this solver's result on `chain`, if any: FABRIK moves the
    /// joints as ball joints and projects them onto hinges afterwards, which can stall it short of
    /// a target the chain reaches.
    pub fn caveat(self, chain: &Chain) -> Option<String> {
        let hinges = chain
            .joints()
            .iter()
            .any(|j| matches!(j, crate::chain::JointKind::Hinge { .. }));
        (self == SolverKind::Fabrik && hinges).then(|| {
            "fabrik moves joint positions as if every joint were a ball joint and projects them onto the hinges \
             afterwards; on a chain with hinges that can stall it short of a target the chain reaches"
                .to_string()
        })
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
