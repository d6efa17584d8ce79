//! [`AnimationWriter`]: one animation into one folder. It draws the first frame before the GPU
//! opens (a layout that cannot fit fails fast), drives [`Renderer::render_sequence`], hands every
//! frame to its [`FrameSink`]s with a progress bar on a terminal, all into the run's staging
//! folder, and then swaps the finished run into place with `manifest.json` last
//! ([`super::folder`]): a manifest means "this run finished and these are its files", and a run
//! that fails or is interrupted anywhere leaves the folder as it was.
//!
//! The manifest is the animation's own ([`Animation::manifest`]) with, after its keys, `render`
//! (which adapter drew the frames: `adapter`, `backend`, `driver`, `msaa`, `antialiasing`; absent
//! with `--data-only`), `theme` (`light`, `dark`) and `background` (`opaque`, `transparent`), each sink's [`FrameSink::manifest_entry`] (`video`) and `files`.

use super::contact_sheet::ContactSheetSink;
use super::folder::Staging;
use super::png::PngSequence;
use super::sink::{FrameSink, Sequence};
use super::video::{VideoOptions, VideoSink};
use crate::draw::DrawList;
use crate::draw::animation::{Animation, Manifest};
use crate::draw::theme::Look;
use crate::render::Renderer;
use crate::{Error, Result};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Writes an [`Animation`] into a folder through a list of [`FrameSink`]s.
///
/// ```no_run
/// # fn demo(animation: &dyn so3anim::draw::animation::Animation,
/// #         renderer: &mut so3anim::render::Renderer) -> so3anim::Result<()> {
/// use so3anim::output::writer::AnimationWriter;
/// let files = AnimationWriter::new("out/interp").quiet(true).write(animation, || Ok(renderer))?;
/// assert!(files.last().is_some_and(|f| f.ends_with("manifest.json")));
/// # Ok(()) }
/// ```
pub struct AnimationWriter {
    dir: PathBuf,
    sinks: Vec<Box<dyn FrameSink>>,
    data_only: bool,
    quiet: bool,
    /// Whether `index.html`, the player ([`super::player`]), joins the frames, and its frame rate.
    player: bool,
    player_fps: u32,
    /// The still figure to render into `still.png` after the frames, if any.
    still: Option<DrawList>,
    /// The manifest's `render` entry, once the renderer opened.
    render: Option<RenderRecord>,
    /// `--theme` and `--background`, applied to every frame and the still.
    look: Look,
}

/// The manifest's `render` entry: the adapter that drew the frames and how.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RenderRecord {
    pub adapter: String,
    /// `Vulkan`, `Gl`, ...
    pub backend: String,
    pub driver: String,
    /// MSAA samples of the 3D views (1 = none, and with the edge pass).
    pub msaa: u32,
    /// How the frame was antialiased ([`crate::render::Antialiasing::label`]): `none (1x)`,
    /// `3d-edges 4x coverage, overlay 1x` (the edge pass, the default on CPU rasterisers) or
    /// `whole frame 4x`.
    pub antialiasing: String,
}

/// The manifest as written: the animation's keys, then `render` and the sinks' entries.
#[derive(Serialize)]
struct RunManifest<'a> {
    #[serde(flatten)]
    animation: &'a Manifest<'a>,
    #[serde(skip_serializing_if = "Option::is_none")]
    render: Option<&'a RenderRecord>,
    /// `light` or `dark`.
    theme: &'static str,
    /// `opaque` or `transparent`.
    background: &'static str,
    #[serde(flatten)]
    entries: BTreeMap<&'static str, serde_json::Value>,
}

impl AnimationWriter {
    /// A writer into `dir` with the [`default_sinks`](Self::default_sinks) and the
    /// [`player`](Self::player).
    pub fn new(dir: impl Into<PathBuf>) -> Self {
        Self::with_sinks(dir, Self::default_sinks()).player(true)
    }

    /// A writer into `dir` that hands the frames to `sinks` (in this order) and to no others,
    /// without the player.
    pub fn with_sinks(dir: impl Into<PathBuf>, sinks: Vec<Box<dyn FrameSink>>) -> Self {
        AnimationWriter {
            dir: dir.into(),
            sinks,
            data_only: false,
            quiet: false,
            player: false,
            player_fps: super::player::DEFAULT_FPS,
            still: None,
            render: None,
            look: Look::default(),
        }
    }

    /// `--theme` and `--background`: every frame and the still in `look`
    /// ([`Look::apply`]); the manifest records both (`theme`, `background`).
    pub fn look(mut self, look: Look) -> Self {
        self.look = look;
        self
    }

    /// Whether the folder gets `index.html`, the HTML player of its PNG frames
    /// ([`super::player`]), written after the sinks' files (and listed with them) when there
    /// are frames to play.
    pub fn player(mut self, player: bool) -> Self {
        self.player = player;
        self
    }

    /// The player's frame rate at speed 1 (`--fps`; default [`super::player::DEFAULT_FPS`]).
    pub fn player_fps(mut self, fps: u32) -> Self {
        self.player_fps = fps;
        self
    }

    /// What every animation writes: the PNG sequence and the contact sheet.
    pub fn default_sinks() -> Vec<Box<dyn FrameSink>> {
        Self::media_sinks(true, None)
    }

    /// The PNG sequence unless `png_frames` is false (`--no-frames`), the contact sheet, and the
    /// `video` when there is one (`--video FILE`).
    pub fn media_sinks(png_frames: bool, video: Option<&VideoOptions>) -> Vec<Box<dyn FrameSink>> {
        let mut sinks: Vec<Box<dyn FrameSink>> = Vec::new();
        if png_frames {
            sinks.push(Box::new(PngSequence::new()));
        }
        sinks.push(Box::new(ContactSheetSink::new()));
        if let Some(video) = video {
            sinks.push(Box::new(VideoSink::new(video.clone())));
        }
        sinks
    }

    /// `--still`: `list` (a still figure, [`crate::draw::still`]) is rendered on the animation's
    /// renderer after its frames and written as `still.png` ([`STILL_FILE`]), listed with the
    /// frames; not with [`data_only`](Self::data_only).
    pub fn still(mut self, list: Option<DrawList>) -> Self {
        self.still = list;
        self
    }

    /// Adds `sink` after the others.
    pub fn sink(mut self, sink: impl FrameSink + 'static) -> Self {
        self.sinks.push(Box::new(sink));
        self
    }

    /// `--data-only`: write the manifest alone; draw nothing, open no GPU. The files of an
    /// earlier run in the folder go (its manifest described them; this one describes none).
    pub fn data_only(mut self, data_only: bool) -> Self {
        self.data_only = data_only;
        self
    }

    /// `--quiet`: no progress bar, and no "wrote DIR" line or [`Animation::summary`] on stderr.
    pub fn quiet(mut self, quiet: bool) -> Self {
        self.quiet = quiet;
        self
    }

    /// Writes `animation`: the sinks' files into the staging folder, then the swap into the
    /// folder with `manifest.json` last; returns every path written, the manifest last.
    /// `renderer` is called once, after the first frame is drawn, and never with
    /// [`data_only`](Self::data_only).
    pub fn write<'r>(
        mut self,
        animation: &dyn Animation,
        renderer: impl FnOnce() -> Result<&'r mut Renderer>,
    ) -> Result<Vec<PathBuf>> {
        let staging = Staging::begin(&self.dir)?;
        let files = if self.data_only {
            Vec::new()
        } else {
            match self.render(animation, renderer, staging.path()) {
                Ok(files) => files,
                Err(e) => {
                    // The sinks' temporary files go first, so that the staging folder's drop
                    // finds the folders it made empty and removes them.
                    self.sinks.clear();
                    return Err(e);
                }
            }
        };
        let entries: BTreeMap<_, _> = self.sinks.iter().filter_map(|s| s.manifest_entry()).collect();
        let manifest = RunManifest {
            animation: &animation.manifest(),
            render: self.render.as_ref(),
            theme: self.look.theme.name(),
            background: self.look.background.name(),
            entries,
        };
        let written = staging.commit(&files, &manifest)?;
        if !self.quiet {
            eprintln!("so3anim: wrote {}", self.dir.display());
            for entry in manifest.entries.values() {
                if let Some(file) = entry.get("file").and_then(|f| f.as_str()) {
                    eprintln!("so3anim: wrote {file}");
                }
            }
            for line in animation.summary() {
                eprintln!("so3anim: {line}");
            }
        }
        Ok(written)
    }

    /// Renders every frame into the sinks, writing in `folder` (the staging folder); the files
    /// they wrote.
    fn render<'r>(
        &mut self,
        animation: &dyn Animation,
        renderer: impl FnOnce() -> Result<&'r mut Renderer>,
        folder: &Path,
    ) -> Result<Vec<PathBuf>> {
        let frame_count = animation.frame_count();
        if frame_count == 0 {
            return Err(Error::input(format!(
                "the {} animation has no frames; give --frames 1 or more",
                animation.name()
            )));
        }
        // Lay out the first frame before opening the GPU: a layout that cannot fit fails fast.
        // That layout is the one rendered.
        let look = self.look;
        let draw = |i: usize| {
            animation.draw(i).map(|mut list| {
                look.apply(&mut list);
                list
            })
        };
        let first = draw(0)?;
        let (width, height) = (first.width, first.height);
        let mut first = Some(first);
        let renderer = renderer()?;
        let adapter = renderer.adapter();
        self.render = Some(RenderRecord {
            adapter: adapter.name.clone(),
            backend: adapter.backend.clone(),
            driver: format!("{} {}", adapter.driver, adapter.driver_info)
                .trim()
                .to_owned(),
            msaa: renderer.msaa(),
            antialiasing: renderer.antialiasing_mode().label(),
        });
        let sequence = Sequence {
            dir: folder,
            name: animation.name(),
            width,
            height,
            frame_count,
        };
        for sink in &mut self.sinks {
            sink.begin(&sequence)?;
        }
        let progress = progress_bar(&self.dir, self.quiet, frame_count as u64);
        let sinks = &mut self.sinks;
        let layout = |i: usize| match first.take() {
            Some(list) if i == 0 => Ok(list),
            _ => draw(i),
        };
        renderer.render_sequence(frame_count, layout, |i, image| {
            if image.dimensions() != (width, height) {
                return Err(Error::env(format!(
                    "frame {i} of the {} animation is {}x{}, but its first frame is {width}x{height}; \
                     this is a bug in so3anim (every frame of an animation has one size)",
                    animation.name(),
                    image.width(),
                    image.height()
                )));
            }
            let image = Arc::new(image);
            for sink in sinks.iter_mut() {
                sink.frame(i, &image)?;
            }
            progress.inc(1);
            Ok(())
        })?;
        let mut files = Vec::new();
        for sink in &mut self.sinks {
            files.extend(sink.finish(folder)?);
        }
        if let Some(mut list) = self.still.take() {
            look.apply(&mut list);
            files.push(render_still(renderer, list, folder)?);
        }
        if self.player {
            let size = (width, height);
            files.extend(write_player(folder, animation, size, self.player_fps, &files)?);
        }
        progress.finish_and_clear();
        Ok(files)
    }
}

/// The still figure's file name in an animation folder: `DIR/still.png`.
pub const STILL_FILE: &str = "still.png";

/// Renders `list` into `folder/still.png`.
fn render_still(renderer: &mut Renderer, list: DrawList, folder: &Path) -> Result<PathBuf> {
    let max = renderer.max_image_size();
    if list.width > max || list.height > max {
        return Err(Error::input(format!(
            "--still-size {}x{}: the adapter {} draws images of at most {max}x{max} pixels; give a \
             smaller --still-size",
            list.width,
            list.height,
            renderer.adapter().name
        )));
    }
    let path = folder.join(STILL_FILE);
    let mut list = Some(list);
    renderer.render_sequence(
        1,
        |_| {
            list.take()
                .ok_or_else(|| Error::env("the still was drawn twice; this is a bug in so3anim"))
        },
        |_, image| super::png::write_png_atomic(&path, &image),
    )?;
    Ok(path)
}

/// The player of the frames among `files`, with the numbers of `animation`'s manifest.
fn write_player(
    folder: &Path,
    animation: &dyn Animation,
    size: (u32, u32),
    fps: u32,
    files: &[PathBuf],
) -> Result<Option<PathBuf>> {
    // A NaN becomes null here; the manifest itself is checked (and refused) when it is written.
    let manifest = serde_json::to_value(animation.manifest())
        .map_err(|e| Error::env(format!("cannot read the manifest for the player: {e}")))?;
    super::player::write_player(folder, animation.name(), size, fps, files, &manifest)
}

/// A progress bar over `n` frames labelled with `dir`; hidden when `quiet` or when stderr is not
/// a terminal.
fn progress_bar(dir: &Path, quiet: bool, n: u64) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(n);
    let style = indicatif::ProgressStyle::with_template(
        "{msg:>24} [{bar:40}] {pos}/{len} frames, {per_sec}, eta {eta}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style.progress_chars("=> "));
    bar.set_message(dir.display().to_string());
    bar
}
