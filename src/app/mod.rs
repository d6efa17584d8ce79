//! Runs a validated job: scene -> draw -> render -> output. The only module that ties the
//! stages together; each function here reads as the recipe of one command. `so3anim bench` is
//! handed on to [`crate::bench::run`] (the one call into a later module: the render benchmark
//! drives this module's [`Session`]).
//!
//! | file | commands |
//! |------|----------|
//! | [`compare`] | `compare`: two images under a tolerance |
//! | [`ik`] | `ik` and its gallery example |
//! | [`mean`](mod@mean) | `mean` (and `mean --sweep`), `metrics`, and their gallery examples |

pub mod compare;
pub mod ik;
pub mod mean;

use crate::cli::{InterpJob, Job, OutputOptions};
use crate::draw::DrawList;
use crate::output::contact_sheet::ContactSheetBuilder;
use crate::output::manifest::write_json_atomic;
use crate::output::png::{FrameWriter, frame_index};
use crate::render::{Renderer, RendererOptions};
use crate::scene::interp::InterpScene;
use crate::so3::interp::Method;
use crate::{Error, Result};
use serde::Serialize;
use std::io::IsTerminal;
use std::path::Path;

/// Holds what outlives one animation: the renderer, opened on first use and reused by every
/// animation of a gallery.
#[derive(Default)]
pub struct Session {
    renderer: Option<Renderer>,
}

impl Session {
    /// The renderer for `out`, opened on first use; checks the image size against the adapter.
    pub fn renderer(&mut self, out: &OutputOptions) -> Result<&mut Renderer> {
        if self.renderer.is_none() {
            let opts = RendererOptions {
                adapter: out.adapter.clone(),
                msaa: out.msaa,
            };
            self.renderer = Some(Renderer::new(&opts)?);
        }
        let renderer = self.renderer.as_mut().expect("renderer opened above");
        let max = renderer.max_image_size();
        if out.width > max || out.height > max {
            return Err(Error::input(format!(
                "--size {}x{}: the adapter {} draws images of at most {max}x{max} pixels",
                out.width,
                out.height,
                renderer.adapter().name
            )));
        }
        Ok(renderer)
    }

    /// Writes one animation into `out.dir`: the frames `frame_0000.png ...` (unless
    /// `--data-only`), `contact_sheet.png`, and last `manifest.json`, every file under a
    /// temporary name first. Frames left from an earlier, longer run are removed.
    pub fn animate<M: Serialize>(
        &mut self,
        out: &OutputOptions,
        manifest: &M,
        draw: impl Fn(usize) -> Result<DrawList>,
    ) -> Result<()> {
        std::fs::create_dir_all(&out.dir).map_err(|e| {
            Error::env(format!(
                "cannot create the output folder {}: {e}; pass a writable --out",
                out.dir.display()
            ))
        })?;
        if !out.data_only {
            // Lay out the first frame before opening the GPU: a layout that cannot fit fails fast.
            // That layout is the one rendered.
            let mut first = Some(draw(0)?);
            let frames = out.frames;
            let renderer = self.renderer(out)?;
            let writer = FrameWriter::new(&out.dir, FrameWriter::default_threads())?;
            let mut sheet = ContactSheetBuilder::with_defaults(frames)?;
            let progress = progress_bar(out, frames as u64);
            let layout = |i: usize| match first.take() {
                Some(list) if i == 0 => Ok(list),
                _ => draw(i),
            };
            renderer.render_sequence(frames, layout, |i, image| {
                sheet.offer(i, &image);
                writer.submit(i, image)?;
                progress.inc(1);
                Ok(())
            })?;
            writer.finish()?;
            progress.finish_and_clear();
            crate::output::png::write_png_atomic(
                &out.dir.join(crate::output::CONTACT_SHEET_FILE),
                &sheet.finish()?,
            )?;
            remove_stale_frames(&out.dir, frames)?;
        }
        write_json_atomic(&out.dir.join(crate::output::MANIFEST_FILE), manifest)?;
        if !out.quiet {
            eprintln!("so3anim: wrote {}", out.dir.display());
        }
        Ok(())
    }
}

fn progress_bar(out: &OutputOptions, n: u64) -> indicatif::ProgressBar {
    if out.quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    let style = indicatif::ProgressStyle::with_template(
        "{msg:>24} [{bar:40}] {pos}/{len} frames, {per_sec}, eta {eta}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style.progress_chars("=> "));
    bar.set_message(out.dir.display().to_string());
    bar
}

/// Removes `frame_NNNN.png` files with NNNN >= `count` left by an earlier run.
fn remove_stale_frames(dir: &Path, count: usize) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for entry in entries.flatten() {
        let index = entry.file_name().to_str().and_then(frame_index);
        if index.is_some_and(|i| i >= count) {
            std::fs::remove_file(entry.path()).map_err(|e| Error::io(&entry.path(), e))?;
        }
    }
    Ok(())
}

/// Runs a job to completion.
pub fn run(job: Job) -> Result<()> {
    let mut session = Session::default();
    match job {
        Job::Gallery(out) => gallery(&mut session, &out),
        Job::Interp(job) => interp(&mut session, &job, "interp"),
        Job::Winding { job, .. } => interp(&mut session, &job, "winding"),
        Job::Mean(job) => mean::mean(&mut session, &job),
        Job::Metrics(job) => mean::metrics(&mut session, &job),
        Job::Compare(job) => compare::run(&job),
        Job::Ik(job) => ik::run(&mut session, &job),
        Job::Bench(job) => crate::bench::run(&job),
    }
}

/// An interpolation comparison or a winding animation.
pub fn interp(session: &mut Session, job: &InterpJob, mode: &'static str) -> Result<()> {
    let out = &job.output;
    let typed = job.typed_euler_deg.map(|t| t.map(|a| a.map(f64::to_radians)));
    let scene = InterpScene::with_euler(job.from, job.to, typed, &job.methods, out.frames);
    let manifest = scene.manifest(mode, (out.width, out.height));
    session.animate(out, &manifest, |i| {
        crate::draw::interp::draw_frame(&scene, i, out.width, out.height)
    })
}

/// The default gallery: one folder per example under `out.dir`.
pub fn gallery(session: &mut Session, out: &OutputOptions) -> Result<()> {
    let sub = |name: &str| OutputOptions {
        dir: out.dir.join(name),
        ..out.clone()
    };
    let e = crate::so3::euler::from_euler_xyz_degrees;
    let comparison = InterpJob {
        // Far apart (170.6 deg) so that every claim of the lecture shows: Euler's detour (106 deg
        // off the geodesic), angle-axis off the geodesic (24 deg), matrix blending's very uneven
        // speed (max / min = 147) and nlerp's milder one (1.8). `bench render` uses the peer's pair.
        from: e(120.0, 20.0, 60.0),
        to: e(-100.0, -30.0, -120.0),
        typed_euler_deg: [Some([120.0, 20.0, 60.0]), Some([-100.0, -30.0, -120.0])],
        methods: vec![
            Method::Slerp,
            Method::Euler,
            Method::AxisAngle,
            Method::Matrix,
            Method::Nlerp,
        ],
        output: sub("interp"),
    };
    interp(session, &comparison, "interp")?;
    let winding = InterpJob {
        from: e(0.0, 0.0, 0.0),
        to: e(0.0, 0.0, 120.0),
        typed_euler_deg: [Some([0.0, 0.0, 0.0]), Some([0.0, 0.0, 120.0])],
        methods: vec![Method::Slerp, Method::Winding { turns: 1 }],
        output: sub("winding"),
    };
    interp(session, &winding, "winding")?;
    ik::gallery_example(session, &sub("ik"))?;
    mean::gallery(session, out)?;
    Ok(())
}
