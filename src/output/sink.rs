//! Frame sinks: where an animation's frames go as they are rendered. The
//! [`AnimationWriter`](super::writer::AnimationWriter) hands every frame, in order, to each of its
//! sinks; a sink turns them into files of one format: [`PngSequence`](super::png::PngSequence)
//! (`frame_0000.png ...`) and [`ContactSheetSink`](super::contact_sheet::ContactSheetSink)
//! (`contact_sheet.png`). A new output format is one new sink.
//!
//! The contract of a sink, so that a run that fails half way leaves no half-written file:
//! - [`FrameSink::begin`] comes first, once per sequence, then [`FrameSink::frame`] for every
//!   index `0..frame_count` in order, each image `width` x `height`, then [`FrameSink::finish`].
//! - Files are written in [`Sequence::dir`] under a temporary name (see
//!   [`super::temporary_path`], [`super::write_atomic`]) and renamed onto their final names, at
//!   the latest in `finish`.
//! - A sink dropped before `finish` (another sink or the renderer failed) removes its temporary
//!   files in its `Drop`; complete files it already renamed may stay.

use crate::Result;
use image::RgbaImage;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// What a sink learns before the first frame: everything about the sequence that does not depend
/// on how it is played (a sink that needs a frame rate, such as a video, takes it when it is made).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sequence<'a> {
    /// The animation folder (it exists and is writable); every file goes inside it.
    pub dir: &'a Path,
    /// The animation's name, its command: `interp`, `ik`, ... (a title for players and logs).
    pub name: &'a str,
    /// The size of every frame, in pixels.
    pub width: u32,
    pub height: u32,
    /// The number of frames that will follow, at least 1.
    pub frame_count: usize,
}

/// One output format of an animation; see the module docs for the order of calls and the
/// temporary-name rule.
pub trait FrameSink {
    /// Prepares for `sequence` (starts encoders, opens temporary files).
    fn begin(&mut self, sequence: &Sequence) -> Result<()>;

    /// Frame `index` of the sequence. The image is shared ([`Arc`]) so that a sink encoding on
    /// another thread keeps it without a copy; most sinks just read it.
    fn frame(&mut self, index: usize, image: &Arc<RgbaImage>) -> Result<()>;

    /// Completes every file in `dir` (the sequence's folder) and returns their paths.
    fn finish(&mut self, dir: &Path) -> Result<Vec<PathBuf>>;

    /// The sink's own entry in `manifest.json`, a key and its value (the video sink's `video`:
    /// its file, codec and fps), asked for after [`FrameSink::finish`]. None by default.
    fn manifest_entry(&self) -> Option<(&'static str, serde_json::Value)> {
        None
    }
}

/// The error of a sink called out of order ([`FrameSink::frame`] or [`FrameSink::finish`] without
/// [`FrameSink::begin`]): a bug in the caller, never the user's input.
pub fn not_begun(sink: &str) -> crate::Error {
    crate::Error::env(format!(
        "the {sink} sink was given a frame or finished before begin; this is a bug in so3anim"
    ))
}
