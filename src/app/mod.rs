//! Runs a validated job: scene -> draw -> render -> output. The only module that ties the
//! stages together, and it holds only recipes: each turns a job into an [`Animation`], and one
//! function, [`animate`], writes any animation. `so3anim bench` is not run here: `main` hands it
//! to [`bench::run`](mod@crate::bench), the last module.
//!
//! | file | commands |
//! |------|----------|
//! | [`compare`] | `compare`: two images under a tolerance |
//! | [`gimbal`](mod@gimbal) | `gimbal` and its gallery example |
//! | [`ik`] | `ik` and its gallery examples (the lecture's chain, the iiwa arm) |
//! | [`se3`](mod@se3) | `se3` (and `se3 --compose`) and their gallery examples |
//! | [`jacobian`](mod@jacobian) | `jacobian` and its gallery example |
//! | [`mean`](mod@mean) | `mean` (and `mean --sweep`), `metrics`, and their gallery examples |
//! | [`still`](mod@still) | `--still`: the still comparison figure of interp, winding, ik and mean |

pub mod compare;
pub mod gimbal;
pub mod ik;
pub mod jacobian;
pub mod mean;
pub mod se3;
pub mod still;

use crate::cli::{InterpJob, Job, OutputOptions};
use crate::draw::animation::{Animation, InterpAnimation};
use crate::draw::interp::View;
use crate::output::writer::AnimationWriter;
use crate::render::{Renderer, RendererOptions};
use crate::scene::interp::InterpScene;
use crate::so3::interp::Method;
use crate::{Error, Result};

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
}

/// Writes `animation` into `out.dir` ([`AnimationWriter`] with the media sinks: frames unless
/// `--no-frames`, contact sheet, the `--video` file, the player at `--fps`, manifest last), on the session's renderer,
/// honouring `--data-only` and `--quiet`. The one function that runs any animation.
pub fn animate(session: &mut Session, animation: &dyn Animation, out: &OutputOptions) -> Result<()> {
    animate_with_still(session, animation, out, None)
}

/// [`animate`], and `still` (the `--still` figure, [`still`](mod@still)) rendered into
/// `DIR/still.png` with the frames.
pub fn animate_with_still(
    session: &mut Session,
    animation: &dyn Animation,
    out: &OutputOptions,
    still: Option<crate::draw::DrawList>,
) -> Result<()> {
    let media = &out.media;
    AnimationWriter::with_sinks(
        &out.dir,
        AnimationWriter::media_sinks(media.frames, media.video.as_ref()),
    )
    .player(true)
    .player_fps(media.fps)
    .look(out.look)
    .still(still)
    .data_only(out.data_only)
    .quiet(out.quiet)
    .write(animation, || session.renderer(out))?;
    Ok(())
}

/// Runs a job to completion.
///
/// Everything is laid out at the job's `--font-scale` ([`crate::draw::text::with_font_scale`]
/// around the whole job: some drawings lay their panels out when they are made).
pub fn run(job: Job) -> Result<()> {
    let font_scale = job.output().map_or(1.0, OutputOptions::font_scale);
    crate::draw::text::with_font_scale(font_scale, || run_at_font_scale(job))
}

/// [`run`] inside its font scale.
fn run_at_font_scale(job: Job) -> Result<()> {
    let mut session = Session::default();
    match job {
        Job::Gallery(out) => gallery(&mut session, &out),
        Job::Interp(job) => {
            let figure = still::interp(&job)?;
            animate_with_still(&mut session, &interp(&job, "interp"), &job.output, figure)
        }
        Job::Winding { job, .. } => {
            let figure = still::interp(&job)?;
            animate_with_still(&mut session, &interp(&job, "winding"), &job.output, figure)
        }
        Job::Mean(job) => {
            let animation = mean::mean(&job)?;
            let figure = still::mean(&job)?;
            animate_with_still(&mut session, animation.as_ref(), &job.output, figure)
        }
        Job::Metrics(job) => {
            // The distances are printed once the files are written: a --size the picture cannot
            // use fails before anything is printed.
            let animation = mean::metrics(&job)?;
            animate(&mut session, &animation, &job.output)?;
            print!("{}", animation.scene().report());
            Ok(())
        }
        Job::Compare(job) => compare::run(&job),
        Job::Ik(job) => {
            let animation = ik::animation(&job)?;
            let figure = still::ik(&job)?;
            animate_with_still(&mut session, &animation, &job.output, figure)
        }
        Job::Gimbal(job) => animate(&mut session, &gimbal::animation(&job), &job.output),
        Job::Se3(job) => animate(&mut session, se3::animation(&job).as_ref(), &job.output),
        Job::Jacobian(job) => animate(&mut session, jacobian::animation(&job)?.as_ref(), &job.output),
    }
}

/// An interpolation comparison (`mode` "interp") or a winding animation ("winding").
pub fn interp(job: &InterpJob, mode: &'static str) -> InterpAnimation {
    let out = &job.output;
    let typed = job.typed_euler_deg.map(|t| t.map(|a| a.map(f64::to_radians)));
    let scene = InterpScene::with_euler(job.from, job.to, typed, &job.methods, out.frames);
    InterpAnimation::new(scene, mode, out.width, out.height).with_views(&job.views)
}

/// The default gallery: every example of [`gallery_animations`], each in its folder
/// `out.dir/NAME`, built first, every one's first frame laid out (so that a `--size` too small
/// for any example fails before a single frame is written), and then written in order.
pub fn gallery(session: &mut Session, out: &OutputOptions) -> Result<()> {
    let animations = gallery_animations(out)?;
    if !out.data_only {
        for animation in &animations {
            animation
                .draw(0)
                .map_err(|e| Error::input(format!("the gallery's {} example: {e}", animation.name())))?;
        }
    }
    for animation in animations {
        let sub = OutputOptions {
            dir: out.dir.join(animation.name()),
            media: out.media.for_example(animation.name()),
            ..out.clone()
        };
        animate(session, animation.as_ref(), &sub)?;
    }
    Ok(())
}

/// The default gallery's examples at `out`'s size and frame count, in the order they are
/// written: `interp`, `winding`, `ik`, `ik_urdf`, `mean`, `mean_sweep`, `metrics`, `gimbal`, `se3`,
/// `se3_compose`, `jacobian`, `jacobian_null_space`.
pub fn gallery_animations(out: &OutputOptions) -> Result<Vec<Box<dyn Animation>>> {
    let e = crate::so3::euler::from_euler_xyz_degrees;
    let comparison = InterpJob {
        // Far apart (170.6 deg) so that every claim of the lecture shows: Euler's detour (106 deg
        // off SLERP's path), angle-axis off the path (24 deg), matrix blending's very uneven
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
        views: View::DEFAULT.to_vec(),
        output: out.clone(),
    };
    let winding = InterpJob {
        from: e(0.0, 0.0, 0.0),
        to: e(0.0, 0.0, 120.0),
        typed_euler_deg: [Some([0.0, 0.0, 0.0]), Some([0.0, 0.0, 120.0])],
        methods: vec![Method::Slerp, Method::Winding { turns: 1 }],
        views: View::DEFAULT.to_vec(),
        output: out.clone(),
    };
    let mut animations: Vec<Box<dyn Animation>> = vec![
        Box::new(interp(&comparison, "interp")),
        Box::new(interp(&winding, "winding")),
        Box::new(ik::gallery_example(out)?),
        Box::new(ik::urdf_gallery_example(out)?),
    ];
    animations.extend(mean::gallery_examples(out)?);
    animations.push(Box::new(gimbal::gallery_example(out)));
    animations.push(Box::new(se3::gallery_example(out)?));
    animations.push(Box::new(se3::gallery_compose_example(out)?));
    animations.push(Box::new(jacobian::gallery_example(out)?));
    animations.push(Box::new(jacobian::gallery_null_space_example(out)?));
    Ok(animations)
}
