//! `so3anim bench render`: the default interpolation comparison (five methods, the peer's two
//! rotations) at 1280x720, timed render-only (DrawList built, rendered, read back, dropped) and
//! end to end (the real `interp` pipeline, [`AnimationWriter`]: PNG files, contact sheet and
//! manifest written), with the matplotlib + pytransform3d peer run in the same process tree when
//! its Python is given.

use crate::Result;
use crate::draw::animation::{Animation, InterpAnimation};
use crate::output::writer::AnimationWriter;
use crate::render::{Renderer, RendererOptions};
use crate::scene::interp::InterpScene;
use crate::so3::euler::from_euler_xyz_degrees;
use crate::so3::interp::Method;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Frames rendered before timing starts (pipeline caches, glyph atlas, allocator).
const WARM_UP_FRAMES: usize = 5;

/// What `bench render` measured.
#[derive(Clone, Debug)]
pub struct RenderBenchReport {
    pub adapter: String,
    pub frames: usize,
    pub width: u32,
    pub height: u32,
    pub render_only_fps: f64,
    pub end_to_end_fps: f64,
    /// The peer's frames per second, when it ran.
    pub peer_fps: Option<f64>,
}

impl RenderBenchReport {
    /// end-to-end fps / render-only fps: how much of the renderer's speed survives PNG writing.
    pub fn efficiency(&self) -> f64 {
        self.end_to_end_fps / self.render_only_fps
    }
}

impl fmt::Display for RenderBenchReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "bench render: {} frames of the 5-method interp comparison at {}x{} on {}",
            self.frames, self.width, self.height, self.adapter
        )?;
        writeln!(f, "render-only: {:.1} fps", self.render_only_fps)?;
        writeln!(f, "end-to-end: {:.1} fps", self.end_to_end_fps)?;
        write!(f, "efficiency: {:.2}", self.efficiency())?;
        if let Some(peer) = self.peer_fps {
            write!(
                f,
                "\npeer (matplotlib + pytransform3d): {peer:.2} fps\nratio end-to-end / peer: {:.1}x",
                self.end_to_end_fps / peer
            )?;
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

/// Runs the benchmark writing into `scratch` (emptied of frames first; left with the output).
pub fn run(
    frames: usize,
    scratch: &Path,
    adapter: Option<String>,
    peer: Option<&Peer>,
) -> Result<RenderBenchReport> {
    let (width, height) = (1280, 720);
    let scene = InterpScene::new(
        from_euler_xyz_degrees(10.0, 20.0, 30.0),
        from_euler_xyz_degrees(150.0, -60.0, 120.0),
        &[
            Method::Slerp,
            Method::Euler,
            Method::AxisAngle,
            Method::Matrix,
            Method::Nlerp,
        ],
        frames,
    );
    let animation = InterpAnimation::new(scene, "interp", width, height);
    let draw = |i: usize| animation.draw(i);
    let mut renderer = Renderer::new(&RendererOptions { adapter, msaa: None })?;
    let adapter = format!("{}, MSAA x{}", renderer.adapter(), renderer.msaa());
    renderer.render_sequence(WARM_UP_FRAMES.min(frames), draw, |_, _| Ok(()))?;

    let t = Instant::now();
    renderer.render_sequence(frames, draw, |_, _| Ok(()))?;
    let render_only_fps = frames as f64 / t.elapsed().as_secs_f64();

    let t = Instant::now();
    AnimationWriter::new(scratch)
        .quiet(true)
        .write(&animation, || Ok(&mut renderer))?;
    let end_to_end_fps = frames as f64 / t.elapsed().as_secs_f64();

    let peer_fps = peer.map(|p| run_peer(p, &scratch.join("peer"))).transpose()?;
    Ok(RenderBenchReport {
        adapter,
        frames,
        width,
        height,
        render_only_fps,
        end_to_end_fps,
        peer_fps,
    })
}

/// Runs the peer script (`python script OUTDIR N`) and reads the fps from its last line
/// ("... = X fps").
fn run_peer(peer: &Peer, dir: &Path) -> Result<f64> {
    let args = [dir.display().to_string(), peer.frames.to_string()];
    super::peer::measure(&peer.python, &peer.script, &args, "fps")
}
