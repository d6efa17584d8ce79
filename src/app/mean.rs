//! The recipes of `so3anim mean` (also `mean --sweep`) and `so3anim metrics`, and their
//! examples in the default gallery.

use crate::Result;
use crate::cli::OutputOptions;
use crate::cli::mean::{MeanJob, MetricsJob};
use crate::draw::animation::{Animation, MeanAnimation, MetricsAnimation, SweepAnimation};
use crate::scene::mean::{MeanParams, MeanScene, NoiseSweep};
use crate::scene::metrics::MetricsScene;
use crate::so3::metrics::BallPlane;

/// The job's samples averaged by every chosen method, iterations animated; with `--sweep`, the
/// error-against-noise sweep instead.
pub fn mean(job: &MeanJob) -> Result<Box<dyn Animation>> {
    let out = &job.output;
    if let Some(max) = job.sweep {
        let sweep = NoiseSweep::new(job.params.clone(), max)?;
        return Ok(Box::new(SweepAnimation::new(
            sweep, out.frames, out.width, out.height,
        )));
    }
    let scene = MeanScene::new(job.params.clone(), out.frames)?;
    Ok(Box::new(MeanAnimation::new(scene, out.width, out.height)))
}

/// The job's scene as an animation: the distances between its rotations (the scene's report,
/// which `so3anim metrics` prints), and the heat maps and the sweep, computed only when images
/// will be drawn (not for `--data-only`).
pub fn metrics(job: &MetricsJob) -> Result<MetricsAnimation> {
    let out = &job.output;
    let scene = MetricsScene::new(job.from, job.to, job.plane, out.frames, !out.data_only)?;
    Ok(MetricsAnimation::new(scene, out.width, out.height))
}

/// The gallery's averaging examples at `out`'s size, in order: `mean` (40 estimates, 12 degrees
/// of noise, 6 outliers), `mean_sweep` (0 to 40 degrees) and `metrics` (one frame of two
/// rotations 150 degrees about x either side of the half turn, 60 degrees apart, where d_H and
/// the lecture's quaternion distance jump).
pub fn gallery_examples(out: &OutputOptions) -> Result<Vec<Box<dyn Animation>>> {
    let axis_angle = |x: f64, y: f64, z: f64, deg: f64| {
        crate::so3::exp(&(nalgebra::Vector3::new(x, y, z).normalize() * deg.to_radians()))
    };
    let params = MeanParams::gallery_example();
    let mean_job = |sweep| MeanJob {
        params: params.clone(),
        sweep,
        output: out.clone(),
    };
    // The gallery writes files only; the distances are in its manifest.
    let (from, to) = (
        axis_angle(1.0, 0.0, 0.0, 150.0),
        axis_angle(1.0, 0.0, 0.0, -150.0),
    );
    let metrics_job = MetricsJob {
        from,
        to,
        // The CLI's default: a plane holding log R1 and log R2 (here xy).
        plane: BallPlane::containing(&crate::so3::log(&from), &crate::so3::log(&to)),
        output: OutputOptions {
            frames: 1,
            ..out.clone()
        },
    };
    Ok(vec![
        mean(&mean_job(None))?,
        mean(&mean_job(Some(40.0)))?,
        Box::new(metrics(&metrics_job)?),
    ])
}
