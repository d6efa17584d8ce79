//! `so3anim ik`'s real-arm and pose-target arguments: a URDF arm and a target with an orientation
//! or a mask, validated into the chain, the start and the [`Goal`] of an [`IkSetup`](crate::scene::ik::IkSetup).
//!
//! ```text
//! so3anim ik --urdf FILE [--base LINK] [--tip LINK] [--start rest|V1,V2,...]
//!            --target-pose X,Y,Z/ROT [--orientation-weight W] [--mask x,y,z,rx,ry,rz]
//! ```
//!
//! `--target-pose` asks the tip for position (X, Y, Z) (metres) and orientation ROT (any ROT form);
//! the residual is (p_n - q, w log(R_t^T R_e)) with w = `--orientation-weight` (metres per
//! radian, default 1), restricted to the components `--mask` names. `--mask` with a plain
//! `--target` may drop position components (`--mask x,y` leaves the height free). With `--urdf`,
//! `--start` gives the movable joints' values base to tip (rad or m), within their limits.
//!
//! CCD and FABRIK turn joints to bring the tip onto a point: named explicitly with a goal or a
//! chain they cannot follow (an orientation, a mask, prismatic joints) they are refused (exit 2);
//! in `--solver all` they are left out with a warning on stderr and in the manifest.

use super::values::{parse_numbers, parse_rotation};
use crate::chain::urdf::read_urdf_file;
use crate::chain::{Chain, ComponentMask, Configuration, SolverKind, Target};
use crate::error::quote_number;
use crate::scene::ik::{ArmLabels, Goal, PoseGoal};
use crate::{Error, Result};
use clap::Args;
use nalgebra::Vector3;
use std::path::PathBuf;

/// The largest `--orientation-weight` accepted (metres per radian): far beyond any useful balance
/// of metres against radians, and small enough that w log(R) cannot overflow the residual.
pub const MAX_ORIENTATION_WEIGHT: f64 = 1e6;

/// The real-arm and pose-target arguments of `so3anim ik` (flattened into its arguments).
#[derive(Args, Debug, Clone, Default)]
pub struct IkArmArgs {
    /// A URDF file: the serial chain from --base to --tip (revolute, continuous, prismatic and
    /// fixed joints with their limits; meshes are never opened).
    #[arg(long, conflicts_with_all = ["bones", "chain"])]
    pub urdf: Option<PathBuf>,
    /// The URDF link whose frame is the world frame (default: the tree's root).
    #[arg(long, requires = "urdf")]
    pub base: Option<String>,
    /// The URDF link whose origin is the end effector (default: the deepest link).
    #[arg(long, requires = "urdf")]
    pub tip: Option<String>,
    /// A pose target X,Y,Z/ROT: the tip's position (metres) and orientation, e.g.
    /// 0.5,0.2,0.6/euler:180,0,0.
    #[arg(long, allow_hyphen_values = true, conflicts_with_all = ["target", "target_path"])]
    pub target_pose: Option<String>,
    /// w (metres per radian) in the residual (p_n - q, w log(R_t^T R_e)); default 1.
    #[arg(long, allow_hyphen_values = true, requires = "target_pose")]
    pub orientation_weight: Option<f64>,
    /// The error components that count, of x,y,z,rx,ry,rz (or all); default: every component
    /// of the target.
    #[arg(long, conflicts_with = "target_path")]
    pub mask: Option<String>,
}

/// The chain, its default start and where it came from, as `--urdf` reads them.
pub struct ArmChain {
    pub chain: Chain,
    pub start: Configuration,
    pub labels: ArmLabels,
}

impl IkArmArgs {
    /// The URDF arm, if `--urdf` is given.
    pub fn arm(&self) -> Result<Option<ArmChain>> {
        let Some(path) = &self.urdf else {
            return Ok(None);
        };
        let arm = read_urdf_file(path, self.base.as_deref(), self.tip.as_deref())?;
        let labels = ArmLabels {
            file: arm.origin.clone(),
            robot: arm.robot.clone(),
            base: arm.base_link.clone(),
            tip: arm.tip_link.clone(),
            joint_names: arm.movable_joint_names().into_iter().map(String::from).collect(),
        };
        Ok(Some(ArmChain {
            chain: arm.chain,
            start: arm.start,
            labels,
        }))
    }

    /// The goal of a fixed target: `--target-pose`, or `--target` (`point`, already parsed) with
    /// `--mask`; `None` where neither applies (a plain `--target`, or a path).
    pub fn pose_goal(&self, point: Option<Vector3<f64>>) -> Result<Option<Goal>> {
        let target = match (&self.target_pose, point) {
            (Some(s), _) => parse_target_pose(s)?,
            (None, Some(q)) if self.mask.is_some() => Target::position(q),
            _ => return Ok(None),
        };
        let target = match &self.mask {
            Some(m) => target.with_mask(m.parse::<ComponentMask>()?)?,
            None => target,
        };
        let orientation_weight = match self.orientation_weight {
            None => 1.0,
            Some(w) if w.is_finite() && w > 0.0 && w <= MAX_ORIENTATION_WEIGHT => w,
            Some(w) => {
                return Err(Error::input(format!(
                    "--orientation-weight {}: give a positive number of metres per radian, at most \
                     {MAX_ORIENTATION_WEIGHT:e} (1 weighs 1 rad like 1 m; 0.1 for an arm of about a metre puts \
                     position first)",
                    quote_number(w)
                )));
            }
        };
        Ok(Some(Goal::Pose(PoseGoal {
            target,
            orientation_weight,
        })))
    }
}

/// Parses `--target-pose X,Y,Z/ROT` into a position-and-orientation target (all six components).
pub fn parse_target_pose(s: &str) -> Result<Target> {
    let example = "--target-pose 0.5,0.2,0.6/euler:180,0,0";
    let Some((position, rotation)) = s.split_once('/') else {
        return Err(Error::input(format!(
            "--target-pose {s:?}: give the position and the orientation separated by '/', as in {example}"
        )));
    };
    let v = parse_numbers("--target-pose position", position, Some(3), example)?;
    let r = parse_rotation(rotation.trim(), false)
        .map_err(|e| Error::input(format!("--target-pose orientation: {e}")))?;
    Ok(Target::pose(Vector3::new(v[0], v[1], v[2]), r))
}

/// Parses `--start` for a URDF arm: `rest` (every joint at 0, clipped into its limits) or the
/// movable joints' values base to tip (rad or m), each within its limits.
pub fn parse_arm_start(s: &str, arm: &ArmChain) -> Result<Configuration> {
    if s.trim().eq_ignore_ascii_case("rest") {
        return Ok(arm.start.clone());
    }
    let names = &arm.labels.joint_names;
    let example = vec!["0"; names.len()].join(",");
    let values =
        parse_numbers("--start", s, Some(names.len()), &format!("--start {example}")).map_err(|e| {
            Error::input(format!(
                "{e} (with --urdf, --start gives the {} movable joints' values base to tip: {})",
                names.len(),
                names.join(", ")
            ))
        })?;
    let start = arm
        .chain
        .with_joint_values(&arm.start, &values)
        .map_err(|e| Error::input(format!("--start: {e}")))?;
    if let Some((joint, value, limits)) = arm.chain.limit_violations(&start).first() {
        let name = movable_index(&arm.chain, *joint).and_then(|k| names.get(k));
        return Err(Error::input(format!(
            "--start: joint '{}' at {} is outside its limits [{}, {}]: give a value within them",
            name.map_or("?", String::as_str),
            quote_number(*value),
            quote_number(limits.lower),
            quote_number(limits.upper)
        )));
    }
    Ok(start)
}

/// The index among the movable joints of chain joint `joint` (fixed joints have none).
fn movable_index(chain: &Chain, joint: usize) -> Option<usize> {
    let joints = chain.joints();
    (joints[joint].degrees_of_freedom() > 0).then(|| {
        joints[..joint]
            .iter()
            .filter(|j| j.degrees_of_freedom() > 0)
            .count()
    })
}

/// `--solver all` without the solvers that cannot follow `goal` on `chain` (CCD and FABRIK with an
/// orientation, a mask or prismatic joints), and a warning for each left out.
pub fn supported_solvers(chain: &Chain, goal: &Goal) -> (Vec<SolverKind>, Vec<String>) {
    let target = match goal {
        Goal::Point(q) => Target::position(*q),
        Goal::Pose(p) => p.target.clone(),
        Goal::Circle(c) => Target::position(c.center),
    };
    let mut kept = Vec::new();
    let mut warnings = Vec::new();
    for solver in SolverKind::ALL {
        match solver.check_supports(chain, &target) {
            Ok(()) => kept.push(solver),
            Err(e) => warnings.push(format!("--solver all: {solver} left out: {e}")),
        }
    }
    (kept, warnings)
}
