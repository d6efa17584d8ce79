//! `so3anim ik`: the arguments of the inverse-kinematics animation and their validation into an
//! [`IkJob`].
//!
//! ```text
//! so3anim ik --bones 1.0,0.8,0.6 --target 1.2,0.4,0.8 [--solver newton|transpose|dls|ccd|fabrik|all]
//!            [--start rest|ROT/ROT/...] [--max-iters N] [--tol E] [--substeps K]
//!            [--chain FILE] [--target-path circle:CX,CY,CZ,R[,N]]
//! so3anim ik --urdf FILE [--base LINK] [--tip LINK] --target-pose X,Y,Z/ROT [--mask ...]
//! ```
//!
//! The URDF and pose-target arguments are [`IkArmArgs`] (ik_arm.rs).
//!
//! `--frames N` is the total frame count: at least the 1 + m (K + 1) frames that show every one of
//! the m iterations with K substeps each; the frames left over hold the final pose. Without it the
//! count is 1 + m (K + 1) + [`HOLD_FRAMES`](crate::scene::ik::HOLD_FRAMES).

use super::ik_arm::{IkArmArgs, parse_arm_start, supported_solvers};
use super::values::{parse_name_list, parse_numbers, parse_rotation};
use super::{OutputOptions, count_in_range};
use crate::chain::file::read_chain_file;
use crate::chain::{Chain, Configuration, JacobianKind, SolverKind};
use crate::error::quote_number;
use crate::scene::ik::{ArmLabels, Goal, IkSetup, TargetCircle};
use crate::so3::log;
use crate::{Error, Result};
use clap::Args;
use nalgebra::Vector3;
use std::path::PathBuf;

/// The bones used when neither `--bones` nor `--chain` is given.
pub const DEFAULT_BONES: [f64; 3] = [1.0, 0.8, 0.6];

/// The most iterations `--max-iters` accepts.
pub const MAX_ITERS_LIMIT: usize = 10_000;

/// The most substeps `--substeps` accepts.
pub const MAX_SUBSTEPS: usize = 30;

/// Samples of a target circle when `--target-path circle:...` gives no N.
pub const DEFAULT_PATH_SAMPLES: usize = 36;

/// The raw arguments of `so3anim ik`.
#[derive(Args, Debug, Clone)]
pub struct IkArgs {
    /// Bone lengths in metres, base to tip, comma-separated (default 1.0,0.8,0.6; ball joints).
    #[arg(long, conflicts_with = "chain", allow_hyphen_values = true)]
    pub bones: Option<String>,
    /// The target position X,Y,Z in metres.
    #[arg(long, allow_hyphen_values = true, conflicts_with = "target_path")]
    pub target: Option<String>,
    /// newton, transpose, dls, ccd, fabrik, a comma-separated list of them, or all.
    #[arg(long, default_value = "newton")]
    pub solver: String,
    /// The Jacobian of newton, transpose and dls: in the angle-axis parameters exact (through the
    /// SO(3) right Jacobian), lecture (d e^w / d theta = (d w^) e^w, exact only at w = 0 or along
    /// w) or numeric (central differences), or manifold (R exp(d^) steps). A comma-separated list
    /// (e.g. exact,lecture) runs one solver with each, side by side.
    #[arg(long, default_value = "exact")]
    pub jacobian: String,
    /// The start configuration: `rest` (straight along +x) or one ROT per joint separated by `/`,
    /// each the joint's rotation relative to its parent, e.g. euler:0,0,30/euler:0,0,-45/euler:0,20,0.
    #[arg(long, allow_hyphen_values = true)]
    pub start: Option<String>,
    /// Iteration cap of each solve.
    #[arg(long, default_value_t = 100, allow_negative_numbers = true)]
    pub max_iters: i64,
    /// Converged when ||p - q|| <= this (metres).
    #[arg(long, default_value = "1e-9", allow_negative_numbers = true)]
    pub tol: f64,
    /// In-between frames per iteration, every joint moving along the geodesic.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    pub substeps: i64,
    /// A chain TOML file: bones = [1.0, 0.8], and optionally joints = ["ball", { hinge = [0, 0, 1] }],
    /// extensible_bones, a base table (translation, movable), a start table (rotations, lengths,
    /// translation).
    #[arg(long)]
    pub chain: Option<PathBuf>,
    /// A moving target tracked with warm starts: `circle:CX,CY,CZ,R[,N]` (horizontal circle of radius
    /// R about (CX, CY, CZ), N samples, default 36).
    #[arg(long, allow_hyphen_values = true)]
    pub target_path: Option<String>,
    /// A URDF arm and a pose target (ik_arm.rs).
    #[command(flatten)]
    pub arm: IkArmArgs,
}

/// A validated IK animation.
#[derive(Clone, Debug, PartialEq)]
pub struct IkJob {
    pub setup: IkSetup,
    pub output: OutputOptions,
    /// The URDF arm the chain came from, if any.
    pub arm: Option<ArmLabels>,
    /// What the run should say on stderr and in the manifest (solvers left out of `all`).
    pub warnings: Vec<String>,
    /// `--jacobian`: the Jacobians (the first is `setup.jacobian`); two or more compare them side
    /// by side ([`IkScene::compared`](crate::scene::ik::IkScene::compared)).
    pub jacobians: Vec<JacobianKind>,
}

/// Parses `--solver`: one name, a comma-separated list (no repeats), or `all`.
pub fn parse_solvers(s: &str) -> Result<Vec<SolverKind>> {
    if s.trim().eq_ignore_ascii_case("all") {
        return Ok(SolverKind::ALL.to_vec());
    }
    parse_name_list(
        "--solver",
        s,
        |name| {
            name.parse()
                .map_err(|e: Error| Error::input(format!("--solver: {e}, or all")))
        },
        "--solver: give a solver, e.g. --solver newton or --solver all",
    )
}

/// Parses one `--jacobian` name: exact, lecture, numeric or manifold.
pub fn parse_jacobian(s: &str) -> Result<JacobianKind> {
    JacobianKind::NAMED
        .iter()
        .find(|(name, _)| name.eq_ignore_ascii_case(s.trim()))
        .map(|(_, kind)| *kind)
        .ok_or_else(|| {
            Error::input(format!(
                "--jacobian {s:?}: give exact, lecture, numeric or manifold, or a list to compare, e.g. \
                 --jacobian exact,lecture"
            ))
        })
}

/// Parses `--jacobian`: one name ([`parse_jacobian`]) or a comma-separated list of them, no repeats.
pub fn parse_jacobians(s: &str) -> Result<Vec<JacobianKind>> {
    parse_name_list(
        "--jacobian",
        s,
        parse_jacobian,
        "--jacobian: give a Jacobian, e.g. --jacobian exact or --jacobian exact,lecture",
    )
}

/// Parses `--target-path circle:CX,CY,CZ,R[,N]`.
pub fn parse_target_path(s: &str) -> Result<TargetCircle> {
    let example = "circle:1.2,0,0.5,0.6,36";
    let body = s.trim().strip_prefix("circle:").ok_or_else(|| {
        Error::input(format!(
            "--target-path {s:?}: the path kind must be circle, as in --target-path {example}"
        ))
    })?;
    let v = parse_numbers("--target-path", body, None, &format!("--target-path {example}"))?;
    if !(v.len() == 4 || v.len() == 5) {
        return Err(Error::input(format!(
            "--target-path {s:?}: a circle takes CX,CY,CZ,R and optionally N (4 or 5 numbers), got {}; \
             for example {example}",
            v.len()
        )));
    }
    if v[3] <= 0.0 {
        return Err(Error::input(format!(
            "--target-path {s:?}: the radius {} must be positive",
            quote_number(v[3])
        )));
    }
    let samples = match v.get(4) {
        None => DEFAULT_PATH_SAMPLES,
        Some(&n) if n.fract() == 0.0 && (3.0..=720.0).contains(&n) => n as usize,
        Some(n) => {
            return Err(Error::input(format!(
                "--target-path {s:?}: N = {} samples must be a whole number from 3 to 720",
                quote_number(*n)
            )));
        }
    };
    Ok(TargetCircle {
        center: Vector3::new(v[0], v[1], v[2]),
        radius: v[3],
        samples,
    })
}

/// Parses `--start` for `chain`: `rest`, or one ROT per joint separated by `/` (each turned into
/// its angle-axis vector omega = log R).
pub fn parse_start(s: &str, chain: &Chain, default: &Configuration) -> Result<Configuration> {
    if s.trim().eq_ignore_ascii_case("rest") {
        return Ok(chain.rest_configuration());
    }
    let parts: Vec<&str> = s.split('/').map(str::trim).collect();
    if parts.len() != chain.bone_count() {
        return Err(Error::input(format!(
            "--start: {} rotations given for {} joints; give one ROT per joint separated by '/', e.g. \
             --start euler:0,0,30/euler:0,0,-45/euler:0,20,0, or --start rest",
            parts.len(),
            chain.bone_count()
        )));
    }
    let mut start = default.clone();
    for (i, part) in parts.iter().enumerate() {
        let r = parse_rotation(part, false).map_err(|e| Error::input(format!("--start joint {i}: {e}")))?;
        start.joint_rotations[i] = log(&r);
    }
    chain
        .check_configuration(&start)
        .map_err(|e| Error::input(format!("--start: {e}")))?;
    Ok(start)
}

/// The chain and its default start of `--chain FILE` (the file's start) or `--bones L1,L2,...`
/// (ball joints, the rest pose; [`DEFAULT_BONES`] when neither is given): `ik` and `jacobian`.
pub fn chain_and_start(bones: Option<&str>, chain: Option<&PathBuf>) -> Result<(Chain, Configuration)> {
    match (chain, bones) {
        (Some(path), _) => {
            let file = read_chain_file(path)?;
            Ok((file.chain, file.start))
        }
        (None, bones) => {
            let lengths = match bones {
                Some(b) => parse_numbers("--bones", b, None, "--bones 1.0,0.8,0.6")?,
                None => DEFAULT_BONES.to_vec(),
            };
            let chain = Chain::new(&lengths).map_err(|e| Error::input(format!("--bones: {e}")))?;
            let rest = chain.rest_configuration();
            Ok((chain, rest))
        }
    }
}

impl IkArgs {
    /// Checks every value; `frames` is `--frames` if given.
    pub fn into_job(self, output: OutputOptions, frames: Option<usize>) -> Result<IkJob> {
        let arm = self.arm.arm()?;
        let (chain, default_start) = match &arm {
            Some(arm) => (arm.chain.clone(), arm.start.clone()),
            None => chain_and_start(self.bones.as_deref(), self.chain.as_ref())?,
        };
        let start = match (&self.start, &arm) {
            (Some(s), Some(arm)) => parse_arm_start(s, arm)?,
            (Some(s), None) => parse_start(s, &chain, &default_start)?,
            (None, _) => default_start,
        };
        let point = match &self.target {
            Some(t) => {
                let v = parse_numbers("--target", t, Some(3), "--target 1.2,0.4,0.8")?;
                Some(Vector3::new(v[0], v[1], v[2]))
            }
            None => None,
        };
        let goal = match (self.arm.pose_goal(point)?, point, &self.target_path) {
            (Some(goal), _, _) => goal,
            (None, Some(q), None) => Goal::Point(q),
            (None, None, Some(p)) => Goal::Circle(parse_target_path(p)?),
            _ => {
                return Err(Error::input(
                    "ik needs a target: --target X,Y,Z (metres), --target-pose X,Y,Z/ROT or --target-path \
                     circle:CX,CY,CZ,R[,N]",
                ));
            }
        };
        let (solvers, warnings) = if self.solver.trim().eq_ignore_ascii_case("all") {
            supported_solvers(&chain, &goal)
        } else {
            (parse_solvers(&self.solver)?, Vec::new())
        };
        let max_iterations = count_in_range(
            "--max-iters",
            self.max_iters,
            1,
            MAX_ITERS_LIMIT,
            "a number of iterations",
        )?;
        if !(self.tol.is_finite() && self.tol >= 1e-14) {
            return Err(Error::input(format!(
                "--tol {}: give a finite tolerance >= 1e-14 metres (round-off is below that)",
                quote_number(self.tol)
            )));
        }
        let substeps = count_in_range(
            "--substeps",
            self.substeps,
            0,
            MAX_SUBSTEPS,
            "a number of in-between frames per iteration",
        )?;
        let jacobians = parse_jacobians(&self.jacobian)?;
        Ok(IkJob {
            setup: IkSetup {
                chain,
                start,
                goal,
                solvers,
                tolerance: self.tol,
                max_iterations,
                substeps,
                frames,
                jacobian: jacobians[0],
            },
            jacobians,
            output,
            arm: arm.map(|a| a.labels),
            warnings,
        })
    }
}
