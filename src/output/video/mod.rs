//! Video files: the frames of an animation as one file a slide deck, a web page or a phone plays,
//! encoded in this process (no ffmpeg). The format follows the file's extension:
//!
//! | extension | format | encoder | file |
//! |-----------|--------|---------|------|
//! | `.mp4` | H.264 (Constrained Baseline), yuv420p, fast-start MP4 | OpenH264 from its bundled source, muxed by `muxide` | [`mp4`] |
//! | `.gif` | GIF89a, looping | the `gif` crate: an exact palette when a frame has at most 256 colours, NeuQuant otherwise | [`gif`] |
//! | `.apng`, `.png` | animated PNG, lossless, looping | the `png` crate | [`apng`] |
//!
//! [`VideoSink`] is the [`FrameSink`] that writes one: it encodes on a thread of its own (a frame
//! is handed over as an `Arc`, without a copy, and at most [`QUEUE`] frames wait), into
//! `FILE.tmp-PID` beside the final file, and renames that onto `FILE` in
//! [`FrameSink::finish`]; a sink dropped before that removes the temporary file and any folder it
//! created for it, and an interrupt (SIGINT, SIGTERM) removes it too. The video's facts (file,
//! format, codec, fps, size) become the manifest's `video` entry ([`FrameSink::manifest_entry`]).

pub mod apng;
pub mod gif;
pub mod mp4;

use super::interrupt;
use super::sink::{FrameSink, Sequence, not_begun};
use crate::{Error, Result};
use image::RgbaImage;
use serde::Serialize;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

/// The default `--fps`.
pub const DEFAULT_FPS: u32 = 30;
/// The most `--fps` accepts (a GIF takes at most [`gif::MAX_FPS`]).
pub const MAX_FPS: u32 = 240;
/// Frames that may wait for the encoder thread: rendering runs ahead of encoding by at most this.
pub const QUEUE: usize = 2;

/// A video file format, chosen by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum VideoFormat {
    Mp4,
    Gif,
    Apng,
}

impl VideoFormat {
    /// The format of `path` by its extension (case-insensitive): `.mp4`, `.gif`, `.apng` or
    /// `.png`; [`Error::Input`] naming the extensions otherwise.
    pub fn from_path(path: &Path) -> Result<VideoFormat> {
        let extension = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match extension.as_deref() {
            Some("mp4") => Ok(VideoFormat::Mp4),
            Some("gif") => Ok(VideoFormat::Gif),
            Some("apng" | "png") => Ok(VideoFormat::Apng),
            other => Err(Error::input(format!(
                "--video {}: {}; name the file .mp4 (H.264), .gif or .apng / .png (animated PNG)",
                path.display(),
                match other {
                    Some(e) => format!("so3anim writes no video format with the extension .{e}"),
                    None => "the file name has no extension to tell the format".to_owned(),
                }
            ))),
        }
    }
}

/// What `--video-quality` asks of an MP4: a bitrate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Mp4Quality {
    /// Bits per pixel and frame: the bitrate is `bpp * width * height * fps`.
    BitsPerPixel(f64),
    /// A fixed bitrate in bits per second.
    Bitrate(u32),
}

impl Default for Mp4Quality {
    /// `high`: [`mp4::HIGH_BPP`].
    fn default() -> Self {
        Mp4Quality::BitsPerPixel(mp4::HIGH_BPP)
    }
}

/// Everything `--video` asks for, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct VideoOptions {
    /// The file, as given.
    pub path: PathBuf,
    pub format: VideoFormat,
    /// Frames per second, in `1..=MAX_FPS` (and at most [`gif::MAX_FPS`] for a GIF).
    pub fps: u32,
    /// The MP4's bitrate (the command line refuses `--video-quality` for the other formats).
    pub quality: Mp4Quality,
}

/// The manifest's `video` entry: what was written and how.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct VideoRecord {
    /// The file, as given to `--video` (for a gallery example: its own file).
    pub file: PathBuf,
    pub format: VideoFormat,
    /// The codec in words, with its pixel format.
    pub codec: String,
    /// The frame rate asked for; for a GIF see `delay_cycle_cs` for what it became.
    pub fps: u32,
    pub frames: usize,
    /// The video's picture size (an MP4 of an odd size is padded by one pixel, see `padded`).
    pub width: u32,
    pub height: u32,
    /// True when the picture was padded to an even size (H.264's 4:2:0 needs one), repeating the
    /// last column or row.
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    pub padded: bool,
    /// The MP4's target bitrate, bits per second.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bitrate_bps: Option<u32>,
    /// The GIF's frame delays in hundredths of a second, one cycle of the repeating pattern
    /// (30 fps: `[3, 4, 3]`, 10 hundredths per 3 frames).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delay_cycle_cs: Option<Vec<u16>>,
}

/// One format's encoder: frames in order, then the file completed.
pub trait Encoder: Send {
    /// Encodes the next frame (every frame has the sequence's size).
    fn frame(&mut self, image: &RgbaImage) -> Result<()>;
    /// Writes what remains and flushes the file; the record for the manifest.
    fn finish(self: Box<Self>) -> Result<VideoRecord>;
}

/// The file an encoder writes into: the temporary file, buffered.
pub type VideoFile = BufWriter<std::fs::File>;

/// The encoder of `options.format` for `sequence`, writing into `file`; refuses a size the
/// format cannot hold (an [`Error::Input`] naming the largest).
fn encoder(options: &VideoOptions, sequence: &Sequence, file: VideoFile) -> Result<Box<dyn Encoder>> {
    Ok(match options.format {
        VideoFormat::Mp4 => Box::new(mp4::Mp4Encoder::new(options, sequence, file)?),
        VideoFormat::Gif => Box::new(gif::GifEncoder::new(options, sequence, file)?),
        VideoFormat::Apng => Box::new(apng::ApngEncoder::new(options, sequence, file)?),
    })
}

/// The encoding under way: the thread, the queue to it, the temporary file.
struct Running {
    sender: Option<SyncSender<Arc<RgbaImage>>>,
    thread: Option<JoinHandle<Result<Box<dyn Encoder>>>>,
    temporary: PathBuf,
    _registration: interrupt::Registration,
}

/// The [`FrameSink`] of `--video FILE` (see the module docs).
pub struct VideoSink {
    options: VideoOptions,
    running: Option<Running>,
    /// The outermost folder this sink created for the file, removed again if the run fails.
    created: Option<PathBuf>,
    record: Option<VideoRecord>,
}

impl VideoSink {
    pub fn new(options: VideoOptions) -> Self {
        VideoSink {
            options,
            running: None,
            created: None,
            record: None,
        }
    }

    /// The thread's error, once it stopped early (a frame it could not encode or write).
    fn thread_error(&mut self) -> Error {
        match self
            .running
            .as_mut()
            .and_then(|r| r.thread.take())
            .map(JoinHandle::join)
        {
            Some(Ok(Err(e))) => e,
            Some(Err(_)) => Error::env(format!(
                "the {} encoder thread panicked; this is a bug in so3anim",
                self.path().display()
            )),
            _ => Error::env("the video encoder stopped early; this is a bug in so3anim"),
        }
    }

    fn path(&self) -> &Path {
        &self.options.path
    }
}

/// The encoder thread's loop: every frame that arrives, then the encoder back for finishing.
fn encode_all(mut encoder: Box<dyn Encoder>, frames: Receiver<Arc<RgbaImage>>) -> Result<Box<dyn Encoder>> {
    for frame in frames {
        encoder.frame(&frame)?;
    }
    Ok(encoder)
}

impl FrameSink for VideoSink {
    fn begin(&mut self, sequence: &Sequence) -> Result<()> {
        let path = self.options.path.clone();
        let fix = "choose another --video path, or make its folder writable by this user";
        if path.is_dir() {
            return Err(Error::env(format!(
                "--video {}: that is a folder; give a file name such as {}/animation.mp4",
                path.display(),
                path.display()
            )));
        }
        let parent = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        self.created = super::folder::outermost_missing(&parent);
        std::fs::create_dir_all(&parent).map_err(|e| {
            Error::env(format!(
                "--video {}: cannot create the folder {}: {e}; {fix}",
                path.display(),
                parent.display()
            ))
        })?;
        let temporary = super::temporary_path(&path);
        let registration = interrupt::register(&temporary);
        let file = std::fs::File::create(&temporary).map_err(|e| {
            Error::env(format!(
                "--video {}: cannot write in {}: {e}; {fix}",
                path.display(),
                parent.display()
            ))
        })?;
        let running = Running {
            sender: None,
            thread: None,
            temporary,
            _registration: registration,
        };
        self.running = Some(running);
        let encoder = encoder(&self.options, sequence, BufWriter::with_capacity(1 << 16, file))?;
        let (sender, receiver) = sync_channel(QUEUE);
        let thread = std::thread::Builder::new()
            .name("so3anim-video".into())
            .spawn(move || encode_all(encoder, receiver))
            .map_err(|e| Error::env(format!("cannot start the video encoder thread: {e}")))?;
        let running = self.running.as_mut().expect("set above");
        running.sender = Some(sender);
        running.thread = Some(thread);
        Ok(())
    }

    fn frame(&mut self, _index: usize, image: &Arc<RgbaImage>) -> Result<()> {
        let sender = self
            .running
            .as_ref()
            .and_then(|r| r.sender.as_ref())
            .ok_or_else(|| not_begun("video"))?;
        if sender.send(Arc::clone(image)).is_err() {
            return Err(self.thread_error());
        }
        Ok(())
    }

    fn finish(&mut self, _dir: &Path) -> Result<Vec<PathBuf>> {
        let running = self.running.as_mut().ok_or_else(|| not_begun("video"))?;
        drop(running.sender.take()); // the thread's loop ends with the last frame
        let encoder = match running.thread.take().map(JoinHandle::join) {
            Some(Ok(result)) => result?,
            _ => return Err(self.thread_error()),
        };
        let record = encoder.finish()?;
        let running = self.running.take().expect("checked above");
        std::fs::rename(&running.temporary, &self.options.path)
            .map_err(|e| Error::io(&self.options.path, e))?;
        self.created = None; // the folder holds the finished file now
        self.record = Some(record);
        Ok(Vec::new()) // the file is not one of the animation folder's
    }

    fn manifest_entry(&self) -> Option<(&'static str, serde_json::Value)> {
        let record = self.record.as_ref()?;
        Some(("video", serde_json::to_value(record).ok()?))
    }
}

impl Drop for VideoSink {
    /// Before `finish`: stops the thread, removes the temporary file and the folders created for it.
    fn drop(&mut self) {
        if let Some(mut running) = self.running.take() {
            drop(running.sender.take());
            if let Some(thread) = running.thread.take() {
                let _ = thread.join();
            }
            let _ = std::fs::remove_file(&running.temporary);
        }
        if let Some(top) = self.created.take() {
            let mut folder = match self.options.path.parent() {
                Some(p) => p.to_path_buf(),
                None => return,
            };
            while std::fs::remove_dir(&folder).is_ok() && folder != top {
                if !folder.pop() {
                    break;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("so3anim-video-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    fn sink(path: &Path) -> VideoSink {
        VideoSink::new(VideoOptions {
            path: path.to_path_buf(),
            format: VideoFormat::from_path(path).unwrap(),
            fps: 10,
            quality: Mp4Quality::default(),
        })
    }

    fn sequence(dir: &Path) -> Sequence<'_> {
        Sequence {
            dir,
            name: "test",
            width: 4,
            height: 2,
            frame_count: 2,
        }
    }

    #[test]
    fn a_sink_dropped_before_finish_leaves_nothing_not_even_its_folders() {
        let dir = scratch("dropped");
        for name in ["a.gif", "a.apng"] {
            let path = dir.join("new").join("deeper").join(name);
            let mut video = sink(&path);
            video.begin(&sequence(&dir)).unwrap();
            assert!(super::super::temporary_path(&path).exists());
            let frame = Arc::new(RgbaImage::from_pixel(4, 2, image::Rgba([9, 99, 199, 255])));
            video.frame(0, &frame).unwrap();
            drop(video);
            assert!(!dir.exists(), "{name}: the folders made for the video are gone");
        }
    }

    #[test]
    fn a_finished_sink_renames_its_file_and_records_it() {
        let dir = scratch("finished");
        let path = dir.join("clip.gif");
        let mut video = sink(&path);
        video.begin(&sequence(&dir)).unwrap();
        let frame = Arc::new(RgbaImage::from_pixel(4, 2, image::Rgba([9, 99, 199, 255])));
        video.frame(0, &frame).unwrap();
        video.frame(1, &frame).unwrap();
        assert_eq!(video.finish(&dir).unwrap(), Vec::<PathBuf>::new());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["clip.gif"]);
        let (key, value) = video.manifest_entry().unwrap();
        assert_eq!(key, "video");
        assert_eq!(value["frames"], 2);
        assert_eq!(value["delay_cycle_cs"], serde_json::json!([10]));
        drop(video);
        assert!(path.exists(), "dropping a finished sink keeps its file");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn extensions_name_the_format_in_any_case() {
        assert_eq!(
            VideoFormat::from_path(Path::new("a.GIF")).unwrap(),
            VideoFormat::Gif
        );
        assert_eq!(
            VideoFormat::from_path(Path::new("x/a.png")).unwrap(),
            VideoFormat::Apng
        );
        assert_eq!(
            VideoFormat::from_path(Path::new("a.APNG")).unwrap(),
            VideoFormat::Apng
        );
        let err = VideoFormat::from_path(Path::new("a.webm")).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains(".webm"), "{err}");
    }
}
