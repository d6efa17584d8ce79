//! The recipes of `so3anim mean` (also `mean --sweep`) and `so3anim metrics`, and their
//! examples in the default gallery.

use super::Session;
use crate::cli::OutputOptions;
use crate::cli::mean::{MeanJob, MetricsJob};
use crate::scene::mean::{MeanParams, MeanScene, NoiseSweep};
use crate::scene::metrics::MetricsScene;
use crate::so3::metrics::BallPlane;
use crate::{Result, draw};

/// Averages the job's samples by every chosen method and animates the iterations; with
/// `--sweep`, renders the error-against-noise sweep instead.
pub fn mean(session: &mut Session, job: &MeanJob) -> Result<()> {
    let out = &job.output;
    let size = (out.width, out.height);
    if let Some(max) = job.sweep {
        let sweep = NoiseSweep::new(job.params.clone(), max)?;
        let manifest = sweep.manifest(size, out.frames);
        return session.animate(out, &manifest, |i| {
            draw::mean::draw_sweep_frame(&sweep, i, out.frames, out.width, out.height)
        });
    }
    let scene = MeanScene::new(job.params.clone(), out.frames)?;
    let manifest = scene.manifest(size);
    session.animate(out, &manifest, |i| {
        draw::mean::draw_frame(&scene, i, out.width, out.height)
    })
}

/// Prints the distances between the job's rotations on stdout, writes them to the manifest,
/// and (unless `--data-only`) renders the heat maps and the sweep.
pub fn metrics(session: &mut Session, job: &MetricsJob) -> Result<()> {
    let scene = metrics_scene(job)?;
    print!("{}", scene.report());
    write_metrics(session, job, &scene)
}

/// The job's scene; its slices and sweep only when images will be drawn.
fn metrics_scene(job: &MetricsJob) -> Result<MetricsScene> {
    let out = &job.output;
    MetricsScene::new(job.from, job.to, job.plane, out.frames, !out.data_only)
}

/// The manifest and (unless `--data-only`) the frames of a metrics scene.
fn write_metrics(session: &mut Session, job: &MetricsJob, scene: &MetricsScene) -> Result<()> {
    let out = &job.output;
    let manifest = scene.manifest((out.width, out.height));
    session.animate(out, &manifest, |i| {
        draw::metrics::draw_frame(scene, i, out.width, out.height)
    })
}

/// The gallery's averaging examples under `out.dir`: `mean` (40 estimates, 12 degrees of noise,
/// 6 outliers), `mean_sweep` (0 to 40 degrees) and `metrics` (two rotations 150 degrees about
/// x either side of the half turn, 60 degrees apart, where d_H and the lecture's quaternion
/// distance jump).
pub fn gallery(session: &mut Session, out: &OutputOptions) -> Result<()> {
    let sub = |name: &str| OutputOptions {
        dir: out.dir.join(name),
        ..out.clone()
    };
    let axis_angle = |x: f64, y: f64, z: f64, deg: f64| {
        crate::so3::exp(&(nalgebra::Vector3::new(x, y, z).normalize() * deg.to_radians()))
    };
    let params = MeanParams::gallery_example();
    mean(
        session,
        &MeanJob {
            params: params.clone(),
            sweep: None,
            output: sub("mean"),
        },
    )?;
    mean(
        session,
        &MeanJob {
            params,
            sweep: Some(40.0),
            output: sub("mean_sweep"),
        },
    )?;
    // The gallery writes files only; the distances are in its manifest.
    let job = MetricsJob {
        from: axis_angle(1.0, 0.0, 0.0, 150.0),
        to: axis_angle(1.0, 0.0, 0.0, -150.0),
        plane: BallPlane::Xy,
        output: OutputOptions {
            frames: 1,
            ..sub("metrics")
        },
    };
    write_metrics(session, &job, &metrics_scene(&job)?)
}
