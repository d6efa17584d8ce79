//! `so3anim ik`: the IK descent animation's recipe (job -> [`IkAnimation`]) and its gallery
//! example.

use crate::Result;
use crate::chain::urdf::parse_urdf;
use crate::chain::{Chain, SolverKind, Target};
use crate::cli::OutputOptions;
use crate::cli::ik::IkJob;
use crate::draw::animation::IkAnimation;
use crate::scene::ik::{ArmLabels, Goal, IkScene, IkSetup, PoseGoal};
use crate::so3::euler::from_euler_xyz_degrees;
use nalgebra::Vector3;

/// Every solver's run of the job, as an animation (its frame count is the scene's, not
/// `--frames`: the job's setup already holds the frames asked for), with the URDF arm's labels and
/// the job's warnings; every warning (solvers left out, a solver's limitation on this chain) is
/// printed on stderr and kept in the manifest.
pub fn animation(job: &IkJob) -> Result<IkAnimation> {
    let mut scene = IkScene::compared(job.setup.clone(), &job.jacobians)?;
    scene.arm = job.arm.clone();
    let caveats = std::mem::take(&mut scene.warnings);
    scene.warnings = job.warnings.iter().cloned().chain(caveats).collect();
    for warning in &scene.warnings {
        eprintln!("warning: {warning}");
    }
    Ok(IkAnimation::new(scene, job.output.width, job.output.height))
}

/// The gallery's IK example at `out`'s size: the five solvers reaching (1.2, 0.9, 0.7) from the
/// rest pose with 3 substeps per iteration, at the automatic frame count.
pub fn gallery_example(out: &OutputOptions) -> Result<IkAnimation> {
    let chain = Chain::new(&[1.0, 0.8, 0.6])?;
    let start = chain.rest_configuration();
    let setup = IkSetup {
        chain,
        start,
        goal: Goal::Point(Vector3::new(1.2, 0.9, 0.7)),
        solvers: SolverKind::ALL.to_vec(),
        tolerance: 1e-9,
        max_iterations: 40,
        substeps: 3,
        frames: None,
        jacobian: crate::chain::JacobianKind::Exact,
    };
    Ok(IkAnimation::new(IkScene::new(setup)?, out.width, out.height))
}

/// The KUKA LBR iiwa 14 R820 of tests/data/robots (from rtb-data 2.0.0, MIT; see its README),
/// built in so that the gallery runs from any folder.
const IIWA_URDF: &str = include_str!("../../tests/data/robots/lbr_iiwa_14_r820.urdf");

/// The path the gallery's arm example names as its URDF file.
pub const IIWA_URDF_PATH: &str = "tests/data/robots/lbr_iiwa_14_r820.urdf";

/// The pose the gallery's arm example reaches for: `--target-pose 0.5,0.2,0.5/euler:180,0,0`, the
/// tool 0.5 m up pointing straight down.
pub const URDF_EXAMPLE_TARGET: ([f64; 3], [f64; 3]) = ([0.5, 0.2, 0.5], [180.0, 0.0, 0.0]);

/// The gallery's arm example with `solvers`: the iiwa from all joints at 0 (straight up, a
/// singular pose) reaching [`URDF_EXAMPLE_TARGET`], 2 substeps per iteration; with Newton and DLS
/// the command `so3anim ik --urdf tests/data/robots/lbr_iiwa_14_r820.urdf --target-pose
/// 0.5,0.2,0.5/euler:180,0,0 --solver newton,dls --substeps 2`.
pub fn urdf_example_scene(solvers: &[SolverKind]) -> Result<IkScene> {
    let arm = parse_urdf(IIWA_URDF, IIWA_URDF_PATH, None, None)?;
    let ([x, y, z], [a, b, g]) = URDF_EXAMPLE_TARGET;
    let setup = IkSetup {
        chain: arm.chain.clone(),
        start: arm.start.clone(),
        goal: Goal::Pose(PoseGoal {
            target: Target::pose(Vector3::new(x, y, z), from_euler_xyz_degrees(a, b, g)),
            orientation_weight: 1.0,
        }),
        solvers: solvers.to_vec(),
        tolerance: 1e-9,
        max_iterations: 100,
        substeps: 2,
        frames: None,
        jacobian: crate::chain::JacobianKind::Exact,
    };
    let mut scene = IkScene::new(setup)?;
    scene.arm = Some(ArmLabels {
        file: arm.origin.clone(),
        robot: arm.robot.clone(),
        base: arm.base_link.clone(),
        tip: arm.tip_link.clone(),
        joint_names: arm.movable_joint_names().into_iter().map(String::from).collect(),
    });
    Ok(scene)
}

/// [`urdf_example_scene`] with Newton and DLS at `out`'s size, as the gallery's `ik_urdf` folder.
pub fn urdf_gallery_example(out: &OutputOptions) -> Result<IkAnimation> {
    let scene = urdf_example_scene(&[SolverKind::Newton, SolverKind::Dls])?;
    Ok(IkAnimation::new(scene, out.width, out.height).named("ik_urdf"))
}
