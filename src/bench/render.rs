//! `so3anim bench render`: the default interpolation comparison (five methods, the peer's two
//! rotations) at 1280x720 (or `--size`), with the antialiasing asked for (`--msaa`) or the
//! adapter's default, timed three ways:
//!
//! - render-only: DrawList built, rendered, read back and dropped, frames pipelined as the writer
//!   pipelines them;
//! - per stage: each frame drawn (layout), prepared, uploaded, rasterised, read back and PNG-encoded
//!   one stage after the other, the mean time of each ([`StageBreakdown`]): where a frame's time
//!   goes;
//! - end to end: the real `interp` pipeline, [`AnimationWriter`] (PNG files, contact sheet and
//!   manifest written);
//!
//! with the matplotlib + pytransform3d peer run in the same process tree when its Python is given.

use crate::draw::animation::{Animation, InterpAnimation};
use crate::draw::interp::View;
use crate::output::png::encode_png;
use crate::output::writer::AnimationWriter;
use crate::render::{Renderer, RendererOptions, StageTimes};
use crate::scene::interp::InterpScene;
use crate::so3::euler::from_euler_xyz_degrees;
use crate::so3::interp::Method;
use crate::{Error, Result};
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Frames rendered before timing starts (pipeline caches, glyph atlas, allocator).
const WARM_UP_FRAMES: usize = 5;

/// The size the peer renders at (its script is fixed to it).
pub const PEER_SIZE: (u32, u32) = (1280, 720);

/// What to render: `so3anim bench render [--frames N] [--size WxH] [--msaa 1|4] [--adapter NAME]`.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderBenchOptions {
    pub frames: usize,
    pub width: u32,
    pub height: u32,
    /// MSAA samples asked for; `None` lets the renderer choose for the adapter.
    pub msaa: Option<u32>,
    pub adapter: Option<String>,
    /// Where the end-to-end run writes its frames (emptied of frames first; left with the output).
    pub scratch: PathBuf,
}

/// The mean time per frame of each stage, every stage run alone on one frame after another.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StageBreakdown {
    /// The animation's drawing: layout and the DrawList of the frame (CPU).
    pub layout: Duration,
    /// The renderer's stages ([`StageTimes`]): prepare, upload, raster, readback.
    pub render: StageTimes,
    /// PNG encoding of the image at the frame writer's settings (one thread).
    pub encode: Duration,
}

impl StageBreakdown {
    /// The sum of the stages: a frame's time when nothing overlaps.
    pub fn total(&self) -> Duration {
        let r = &self.render;
        self.layout + r.prepare + r.upload + r.raster + r.readback + self.encode
    }

    /// (name, mean time) of every stage, in pipeline order.
    pub fn stages(&self) -> [(&'static str, Duration); 6] {
        let r = &self.render;
        [
            ("layout", self.layout),
            ("prepare", r.prepare),
            ("upload", r.upload),
            ("raster", r.raster),
            ("readback", r.readback),
            ("encode", self.encode),
        ]
    }
}

/// What `bench render` measured.
#[derive(Clone, Debug)]
pub struct RenderBenchReport {
    pub adapter: String,
    /// The antialiasing the frames were rendered with ([`Renderer::antialiasing`]), and whether it
    /// was asked for (`--msaa`) or the adapter's default.
    pub antialiasing: String,
    pub msaa_requested: Option<u32>,
    pub frames: usize,
    pub width: u32,
    pub height: u32,
    pub render_only_fps: f64,
    pub end_to_end_fps: f64,
    /// Where a frame's time goes when the stages run one after another.
    pub stages: StageBreakdown,
    /// The peer's frames per second, when it ran.
    pub peer_fps: Option<f64>,
}

impl RenderBenchReport {
    /// end-to-end fps / render-only fps: how much of the renderer's speed survives PNG writing.
    pub fn efficiency(&self) -> f64 {
        self.end_to_end_fps / self.render_only_fps
    }
}

fn millis(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

impl fmt::Display for RenderBenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "bench render: {} frames of the 5-method interp comparison at {}x{} on {}",
            self.frames, self.width, self.height, self.adapter
        )?;
        let chosen = match self.msaa_requested {
            Some(n) => format!("asked for with --msaa {n}"),
            None => "the default for this adapter; --msaa 1|4 chooses".to_string(),
        };
        writeln!(f, "antialiasing: {} ({chosen})", self.antialiasing)?;
        writeln!(f, "render-only: {:.1} fps", self.render_only_fps)?;
        writeln!(f, "end-to-end: {:.1} fps", self.end_to_end_fps)?;
        writeln!(f, "efficiency: {:.2}", self.efficiency())?;
        let total = self.stages.total();
        write!(
            f,
            "per frame, each stage alone (mean ms; the pipelined runs above overlap them): total {:.2} ms",
            millis(total)
        )?;
        for (name, time) in self.stages.stages() {
            let share = if total.is_zero() {
                0.0
            } else {
                100.0 * time.as_secs_f64() / total.as_secs_f64()
            };
            write!(f, "\n  {name:<9}{:>8.2} ms {share:>5.1} %", millis(time))?;
        }
        if let Some(peer) = self.peer_fps {
            write!(
                f,
                "\npeer (matplotlib + pytransform3d, {}x{}): {peer:.2} fps\nratio end-to-end / peer: {:.1}x",
                PEER_SIZE.0,
                PEER_SIZE.1,
                self.end_to_end_fps / peer
            )?;
            if (self.width, self.height) != PEER_SIZE {
                write!(
                    f,
                    " (not like for like: so3anim rendered {}x{})",
                    self.width, self.height
                )?;
            }
        }
        Ok(())
    }
}

/// The peer to run beside the benchmark: its Python interpreter and script.
#[derive(Clone, Debug)]
pub struct Peer {
    pub python: PathBuf,
    pub script: PathBuf,
    pub frames: usize,
}

/// Runs the benchmark: render-only (pipelined, images dropped), the stage breakdown (one frame at a
/// time), then end to end through [`AnimationWriter`] into `opts.scratch`, then the peer if given.
pub fn run(opts: &RenderBenchOptions, peer: Option<&Peer>) -> Result<RenderBenchReport> {
    let (frames, width, height) = (opts.frames, opts.width, opts.height);
    if frames == 0 {
        return Err(Error::input("bench render needs at least 1 frame"));
    }
    // The ends as `interp --from euler:10,20,30 --to euler:150,-60,120` types them.
    let (e1, e2) = ([10.0, 20.0, 30.0], [150.0, -60.0, 120.0]);
    let typed = [Some(e1), Some(e2)].map(|e: Option<[f64; 3]>| e.map(|e| e.map(f64::to_radians)));
    let scene = InterpScene::with_euler(
        from_euler_xyz_degrees(e1[0], e1[1], e1[2]),
        from_euler_xyz_degrees(e2[0], e2[1], e2[2]),
        typed,
        &[
            Method::Slerp,
            Method::Euler,
            Method::AxisAngle,
            Method::Matrix,
            Method::Nlerp,
        ],
        frames,
    );
    // The method panels alone, the picture earlier figures (and the peer) measured.
    let animation = InterpAnimation::new(scene, "interp", width, height).with_views(&[View::Sphere]);
    // A size the layout cannot fit fails here, naming the smallest that does, before the GPU opens.
    animation.draw(0)?;
    let draw = |i: usize| animation.draw(i);
    let mut renderer = Renderer::new(&RendererOptions {
        adapter: opts.adapter.clone(),
        msaa: opts.msaa,
    })?;
    renderer.render_sequence(WARM_UP_FRAMES.min(frames), draw, |_, _| Ok(()))?;

    let t = Instant::now();
    renderer.render_sequence(frames, draw, |_, _| Ok(()))?;
    let render_only_fps = frames as f64 / t.elapsed().as_secs_f64();

    let stages = stage_breakdown(&animation, &mut renderer)?;

    let t = Instant::now();
    AnimationWriter::new(&opts.scratch)
        .quiet(true)
        .write(&animation, || Ok(&mut renderer))?;
    let end_to_end_fps = frames as f64 / t.elapsed().as_secs_f64();

    let peer_fps = peer
        .map(|p| run_peer(p, &opts.scratch.join("peer")))
        .transpose()?;
    Ok(RenderBenchReport {
        adapter: renderer.adapter().to_string(),
        antialiasing: renderer.antialiasing(),
        msaa_requested: opts.msaa,
        frames,
        width,
        height,
        render_only_fps,
        end_to_end_fps,
        stages,
        peer_fps,
    })
}

/// The mean time of each stage over every frame of `animation`, the frames drawn, rendered
/// ([`Renderer::render_timed`]) and PNG-encoded one at a time.
pub fn stage_breakdown(animation: &dyn Animation, renderer: &mut Renderer) -> Result<StageBreakdown> {
    let n = animation.frame_count();
    let mut sum = StageBreakdown::default();
    let mut png = Vec::new();
    for i in 0..n {
        let t = Instant::now();
        let list = animation.draw(i)?;
        sum.layout += t.elapsed();
        let (image, times) = renderer.render_timed(&list)?;
        let r = &mut sum.render;
        r.prepare += times.prepare;
        r.upload += times.upload;
        r.raster += times.raster;
        r.readback += times.readback;
        let t = Instant::now();
        png.clear();
        encode_png(&image, &mut png)?;
        sum.encode += t.elapsed();
    }
    let n = n.max(1) as u32;
    let r = &sum.render;
    Ok(StageBreakdown {
        layout: sum.layout / n,
        render: StageTimes {
            prepare: r.prepare / n,
            upload: r.upload / n,
            raster: r.raster / n,
            readback: r.readback / n,
        },
        encode: sum.encode / n,
    })
}

/// Runs the peer script (`python script OUTDIR N`) and reads the fps from its last line
/// ("... = X fps").
fn run_peer(peer: &Peer, dir: &Path) -> Result<f64> {
    let args = [dir.display().to_string(), peer.frames.to_string()];
    super::peer::measure(&peer.python, &peer.script, &args, "fps")
}
