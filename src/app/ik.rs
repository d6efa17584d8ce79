//! `so3anim ik`: the IK descent animation's recipe (job -> [`IkAnimation`]) and its gallery
//! example.

use crate::Result;
use crate::chain::{Chain, SolverKind};
use crate::cli::OutputOptions;
use crate::cli::ik::IkJob;
use crate::draw::animation::IkAnimation;
use crate::scene::ik::{Goal, IkScene, IkSetup};
use nalgebra::Vector3;

/// Every solver's run of the job, as an animation (its frame count is the scene's, not
/// `--frames`: the job's setup already holds the frames asked for), with the URDF arm's labels and
/// the job's warnings; every warning (solvers left out, a solver's limitation on this chain) is
/// printed on stderr and kept in the manifest.
pub fn animation(job: &IkJob) -> Result<IkAnimation> {
    let mut scene = IkScene::new(job.setup.clone())?;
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
    };
    Ok(IkAnimation::new(IkScene::new(setup)?, out.width, out.height))
}
