//! `so3anim ik`: the IK descent animation (scene -> draw -> render -> output) and its gallery
//! example.

use super::Session;
use crate::Result;
use crate::chain::{Chain, SolverKind};
use crate::cli::OutputOptions;
use crate::cli::ik::IkJob;
use crate::scene::ik::{Goal, IkScene, IkSetup};
use nalgebra::Vector3;

/// Runs an IK animation: every solver's run, then the frames and the manifest.
pub fn run(session: &mut Session, job: &IkJob) -> Result<()> {
    let scene = IkScene::new(job.setup.clone())?;
    animate(session, &scene, &job.output)
}

/// Writes `scene` into `out` (its frame count is the scene's, not `out.frames`).
fn animate(session: &mut Session, scene: &IkScene, out: &OutputOptions) -> Result<()> {
    let out = OutputOptions {
        frames: scene.frame_count(),
        ..out.clone()
    };
    let manifest = scene.manifest((out.width, out.height));
    let drawing = crate::draw::ik::IkDrawing::new(scene, out.width, out.height);
    session.animate(&out, &manifest, |i| drawing.frame(i))?;
    if !out.quiet {
        for run in &scene.runs {
            eprintln!("so3anim: ik {}: {}", run.solver, run.status.label());
        }
    }
    Ok(())
}

/// The gallery's IK example in `out.dir`: the five solvers reaching (1.2, 0.9, 0.7) from the
/// rest pose with 3 substeps per iteration, at the automatic frame count.
pub fn gallery_example(session: &mut Session, out: &OutputOptions) -> Result<()> {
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
    animate(session, &IkScene::new(setup)?, out)
}
