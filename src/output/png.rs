//! PNG files: encoding through the `image` crate, atomic writes, and [`FrameWriter`], a small pool
//! of encoder threads that writes `DIR/frame_%04d.png` while the caller renders the next frame.
//!
//! Encoding defaults to [`PngSettings::FAST`] (the `png` crate's fast deflate with adaptive row
//! filters): on a synthetic 1280x720 frame about 3.6 ms and 377 KiB, against 23 ms and 92 KiB for
//! the default deflate level and 5.5 ms and 2.4 MiB without filtering (measured by
//! `cargo test --release --test render -- --ignored --nocapture encode_timings`). Opaque images (every alpha 255, as rendered frames are) are written as RGB8, which is
//! both smaller and faster to encode than RGBA8; images with any translucent pixel keep RGBA8.

use super::sink::{FrameSink, Sequence, not_begun};
use super::{ensure_writable_dir, write_atomic};
use crate::{Error, Result};
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder, RgbaImage};
use std::collections::BTreeSet;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;

/// How PNG data is compressed: the deflate effort and the per-row prediction filter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PngSettings {
    pub compression: CompressionType,
    pub filter: FilterType,
    /// Store opaque images as RGB8: about 9 % smaller files than RGBA8 at the same encode time
    /// within measurement noise (3-4 ms per 1280x720 frame either way); `false` always stores RGBA8.
    pub rgb_when_opaque: bool,
}

impl PngSettings {
    /// The default for frames: fast deflate, adaptive filter (see the module docs for figures).
    pub const FAST: PngSettings = PngSettings {
        compression: CompressionType::Fast,
        filter: FilterType::Adaptive,
        rgb_when_opaque: true,
    };
}

impl PngSettings {
    /// For files that are kept and committed (golden references): the best deflate effort, slower
    /// to encode; about 30 % smaller than [`PngSettings::FAST`] on the interp frame at 640x360
    /// (85 KB against 123 KB).
    pub const SMALLEST: PngSettings = PngSettings {
        compression: CompressionType::Best,
        filter: FilterType::Adaptive,
        rgb_when_opaque: true,
    };
}

impl Default for PngSettings {
    fn default() -> Self {
        PngSettings::FAST
    }
}

/// True when every pixel has alpha 255, so the image can be stored without its alpha channel.
pub fn is_opaque(img: &RgbaImage) -> bool {
    img.pixels().all(|p| p.0[3] == 255)
}

/// The RGB bytes of `img` when it [`is_opaque`], in one pass that stops at the first translucent
/// pixel; `None` otherwise.
fn opaque_rgb_bytes(img: &RgbaImage) -> Option<Vec<u8>> {
    let raw = img.as_raw();
    let mut rgb = Vec::with_capacity(raw.len() / 4 * 3);
    for p in raw.chunks_exact(4) {
        if p[3] != 255 {
            return None;
        }
        rgb.extend_from_slice(&p[..3]);
    }
    Some(rgb)
}

/// Encodes `img` as PNG into `out` with `settings`: RGB8 when [`is_opaque`] (and
/// `settings.rgb_when_opaque`), RGBA8 otherwise.
/// A zero-sized image is [`Error::Input`]; an encoder or IO failure is [`Error::Environment`].
pub fn encode_png_with(img: &RgbaImage, settings: PngSettings, out: impl Write) -> Result<()> {
    let (w, h) = img.dimensions();
    if w == 0 || h == 0 {
        return Err(Error::input(format!(
            "cannot write a PNG of size {w}x{h}: both sides must be at least 1 pixel"
        )));
    }
    let encoder = PngEncoder::new_with_quality(out, settings.compression, settings.filter);
    let rgb = if settings.rgb_when_opaque {
        opaque_rgb_bytes(img)
    } else {
        None
    };
    let result = match rgb {
        Some(rgb) => encoder.write_image(&rgb, w, h, ExtendedColorType::Rgb8),
        None => encoder.write_image(img.as_raw(), w, h, ExtendedColorType::Rgba8),
    };
    result.map_err(|e| Error::env(format!("PNG encoding of a {w}x{h} image failed: {e}")))
}

/// [`encode_png_with`] at the default settings.
pub fn encode_png(img: &RgbaImage, out: impl Write) -> Result<()> {
    encode_png_with(img, PngSettings::FAST, out)
}

/// Writes `img` to `path` as PNG atomically: encoded into `NAME.tmp-<pid>` beside it, then renamed,
/// so that `path` is either the old file or the complete new one.
pub fn write_png_atomic(path: &Path, img: &RgbaImage) -> Result<()> {
    write_png_atomic_with(path, img, PngSettings::FAST)
}

/// [`write_png_atomic`] with explicit encoder settings. The PNG is encoded in memory first and
/// then written: the `png` crate turns a failed write into a string, so an error of the file
/// itself (a full disk) keeps its kind and advice only when so3anim writes the bytes.
pub fn write_png_atomic_with(path: &Path, img: &RgbaImage, settings: PngSettings) -> Result<()> {
    let mut bytes = Vec::new();
    encode_png_with(img, settings, &mut bytes)?;
    write_atomic(path, |w| w.write_all(&bytes).map_err(|e| Error::io(path, e)))
}

/// The most pixels [`read_rgba`] decodes: 2^26 (8192x8192, or 16384x4096). A comparison holds
/// about 83 bytes per pixel at its peak (two RGBA images, the diff, FLIP's float buffers:
/// 1.39 GB for two 4096x4096 images), so this keeps `compare` under about 6 GB.
pub const MAX_READ_PIXELS: u64 = 1 << 26;

/// Reads a PNG (or any format the `image` crate was built with) as RGBA8. A missing or undecodable
/// file, or one of more than [`MAX_READ_PIXELS`] pixels (checked from its header, before any
/// pixel is decoded), is [`Error::Input`] naming the path.
pub fn read_rgba(path: &Path) -> Result<RgbaImage> {
    let open = || -> Result<image::ImageReader<std::io::BufReader<std::fs::File>>> {
        image::ImageReader::open(path)
            .map_err(|e| Error::input(format!("cannot open image {}: {e}", path.display())))?
            .with_guessed_format()
            .map_err(|e| Error::input(format!("cannot read image {}: {e}", path.display())))
    };
    let undecodable =
        |e: image::ImageError| Error::input(format!("cannot decode image {}: {e}", path.display()));
    let (w, h) = open()?.into_dimensions().map_err(undecodable)?;
    if u64::from(w) * u64::from(h) > MAX_READ_PIXELS {
        return Err(Error::input(format!(
            "image {} is {w}x{h} pixels; so3anim reads images of at most {MAX_READ_PIXELS} pixels \
             (8192x8192): crop or scale it first",
            path.display()
        )));
    }
    let img = open()?.decode().map_err(undecodable)?;
    Ok(img.into_rgba8())
}

/// The path of frame `index` in `dir`: `DIR/frame_%04d.png`, ffmpeg's pattern.
pub fn frame_path(dir: &Path, index: usize) -> PathBuf {
    dir.join(format!("frame_{index:04}.png"))
}

/// The index of a frame file named by [`frame_path`] (`frame_0042.png` -> 42), `None` for any
/// other name.
pub fn frame_index(file_name: &str) -> Option<usize> {
    file_name
        .strip_prefix("frame_")?
        .strip_suffix(".png")?
        .parse()
        .ok()
}

/// Locks a mutex, carrying on with the data if another thread panicked while holding it (the data
/// here, lists and an error slot, stay meaningful).
fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// State shared between the submitting thread and the encoder threads.
#[derive(Default)]
struct Shared {
    failed: AtomicBool,
    first_error: Mutex<Option<Error>>,
    written: Mutex<Vec<(usize, PathBuf)>>,
}

type Job = (usize, Arc<RgbaImage>);

/// Writes numbered frames `DIR/frame_%04d.png` on a pool of encoder threads.
///
/// [`FrameWriter::submit`] hands a frame to the pool and returns at once unless the queue (one slot
/// per thread) is full, in which case it blocks until a thread is free: rendering can run ahead of
/// encoding by at most `2 * threads` frames, which bounds memory. The first failure stops further
/// writes; `submit` then reports it, and [`FrameWriter::finish`] returns it.
pub struct FrameWriter {
    dir: PathBuf,
    sender: Option<SyncSender<Job>>,
    workers: Vec<JoinHandle<()>>,
    shared: Arc<Shared>,
    submitted: Mutex<BTreeSet<usize>>,
}

impl FrameWriter {
    /// Creates `dir` if needed, checks that it is writable (an [`Error::Environment`] naming the
    /// folder and how to fix it otherwise), and starts `threads` encoder threads (at least 1)
    /// encoding with [`PngSettings::FAST`].
    pub fn new(dir: &Path, threads: usize) -> Result<Self> {
        Self::with_settings(dir, threads, PngSettings::FAST)
    }

    /// [`FrameWriter::new`] with explicit encoder settings.
    pub fn with_settings(dir: &Path, threads: usize, settings: PngSettings) -> Result<Self> {
        if threads == 0 {
            return Err(Error::input(
                "the frame writer needs at least 1 encoder thread, got 0",
            ));
        }
        ensure_writable_dir(dir)?;
        let (sender, receiver) = sync_channel::<Job>(threads);
        let receiver = Arc::new(Mutex::new(receiver));
        let shared = Arc::new(Shared::default());
        let mut workers = Vec::with_capacity(threads);
        for i in 0..threads {
            let (receiver, shared, dir) = (Arc::clone(&receiver), Arc::clone(&shared), dir.to_path_buf());
            let spawned = std::thread::Builder::new()
                .name(format!("so3anim-png-{i}"))
                .spawn(move || encoder_loop(&receiver, &shared, &dir, settings))
                .map_err(|e| Error::env(format!("cannot start a PNG encoder thread: {e}")))?;
            workers.push(spawned);
        }
        Ok(FrameWriter {
            dir: dir.to_path_buf(),
            sender: Some(sender),
            workers,
            shared,
            submitted: Mutex::new(BTreeSet::new()),
        })
    }

    /// The number of encoder threads that suits this machine: one per core beyond the rendering
    /// thread, from 1 to 7 (a machine whose parallelism is unknown counts as 2 cores).
    pub fn default_threads() -> usize {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(2)
            .clamp(2, 8)
            - 1
    }

    /// The folder frames go to.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Queues frame `index` for writing to `DIR/frame_%04d.png`; blocks while the queue is full.
    /// The image may be shared (an [`Arc`]): the encoder only reads it.
    /// Submitting the same index twice is [`Error::Input`]; after an earlier write failed, returns
    /// that failure (as [`Error::Environment`]) without queueing.
    pub fn submit(&self, index: usize, img: impl Into<Arc<RgbaImage>>) -> Result<()> {
        self.check_not_failed()?;
        if !lock(&self.submitted).insert(index) {
            return Err(Error::input(format!(
                "frame {index} was submitted twice to the frame writer"
            )));
        }
        let sender = self
            .sender
            .as_ref()
            .expect("the sender lives until finish or drop");
        if sender.send((index, img.into())).is_err() {
            self.check_not_failed()?;
            return Err(Error::env("all PNG encoder threads stopped unexpectedly"));
        }
        Ok(())
    }

    /// Waits for every queued frame to be written and returns their paths in index order, or the
    /// first error any thread met.
    pub fn finish(mut self) -> Result<Vec<PathBuf>> {
        self.join_workers()?;
        if let Some(err) = lock(&self.shared.first_error).take() {
            return Err(err);
        }
        let mut written = std::mem::take(&mut *lock(&self.shared.written));
        written.sort_by_key(|(index, _)| *index);
        Ok(written.into_iter().map(|(_, path)| path).collect())
    }

    fn check_not_failed(&self) -> Result<()> {
        if self.shared.failed.load(Ordering::Acquire)
            && let Some(err) = lock(&self.shared.first_error).as_ref()
        {
            return Err(Error::env(format!(
                "frame writing stopped after an earlier failure: {err}"
            )));
        }
        Ok(())
    }

    /// Closes the queue and joins the threads; a thread that panicked is an environment error.
    fn join_workers(&mut self) -> Result<()> {
        drop(self.sender.take());
        let mut panicked = false;
        for worker in self.workers.drain(..) {
            panicked |= worker.join().is_err();
        }
        if panicked {
            return Err(Error::env("a PNG encoder thread panicked; frames may be missing"));
        }
        Ok(())
    }
}

impl Drop for FrameWriter {
    /// A writer dropped without [`FrameWriter::finish`] still writes what was queued and joins its
    /// threads, so no thread outlives it.
    fn drop(&mut self) {
        let _ = self.join_workers();
    }
}

/// The PNG sequence sink: every frame as `DIR/frame_%04d.png` ([`frame_path`]), encoded by a
/// [`FrameWriter`] on [`FrameWriter::default_threads`] threads with [`PngSettings::FAST`] while
/// the next frames render. Each file is written atomically as it is encoded.
#[derive(Default)]
pub struct PngSequence {
    writer: Option<FrameWriter>,
}

impl PngSequence {
    pub fn new() -> Self {
        Self::default()
    }
}

impl FrameSink for PngSequence {
    fn begin(&mut self, sequence: &Sequence) -> Result<()> {
        self.writer = Some(FrameWriter::new(sequence.dir, FrameWriter::default_threads())?);
        Ok(())
    }

    fn frame(&mut self, index: usize, image: &Arc<RgbaImage>) -> Result<()> {
        let writer = self.writer.as_ref().ok_or_else(|| not_begun("PNG sequence"))?;
        writer.submit(index, Arc::clone(image))
    }

    /// Waits for the encoders; the frames' paths in index order.
    fn finish(&mut self, _dir: &Path) -> Result<Vec<PathBuf>> {
        let writer = self.writer.take().ok_or_else(|| not_begun("PNG sequence"))?;
        writer.finish()
    }
}

/// One encoder thread: takes frames until the queue closes; after a failure anywhere it only
/// drains the queue so that submitters never block forever.
fn encoder_loop(receiver: &Mutex<Receiver<Job>>, shared: &Shared, dir: &Path, settings: PngSettings) {
    loop {
        let job = lock(receiver).recv();
        let Ok((index, img)) = job else { return };
        if shared.failed.load(Ordering::Acquire) {
            continue;
        }
        let path = frame_path(dir, index);
        match write_png_atomic_with(&path, &img, settings) {
            Ok(()) => lock(&shared.written).push((index, path)),
            Err(err) => {
                let mut slot = lock(&shared.first_error);
                if slot.is_none() {
                    *slot = Some(err);
                }
                shared.failed.store(true, Ordering::Release);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use image::Rgba;

    #[test]
    fn opaque_images_round_trip_as_rgb_and_translucent_ones_keep_alpha() {
        let mut img = RgbaImage::from_fn(7, 5, |x, y| Rgba([x as u8 * 30, y as u8 * 40, 200, 255]));
        let mut bytes = Vec::new();
        encode_png(&img, &mut bytes).unwrap();
        let decoded = image::load_from_memory(&bytes).unwrap();
        assert_eq!(decoded.color(), image::ColorType::Rgb8);
        assert_eq!(decoded.into_rgba8(), img);

        img.put_pixel(3, 2, Rgba([1, 2, 3, 128]));
        bytes.clear();
        encode_png(&img, &mut bytes).unwrap();
        let decoded = image::load_from_memory(&bytes).unwrap();
        assert_eq!(decoded.color(), image::ColorType::Rgba8);
        assert_eq!(decoded.into_rgba8(), img);
    }

    #[test]
    fn empty_image_is_an_input_error() {
        let err = encode_png(&RgbaImage::new(0, 4), Vec::new()).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("0x4"), "{err}");
    }

    #[test]
    fn frame_names_follow_ffmpeg_pattern() {
        assert_eq!(frame_path(Path::new("d"), 7), Path::new("d/frame_0007.png"));
        assert_eq!(frame_path(Path::new("d"), 12345), Path::new("d/frame_12345.png"));
        for i in [0, 7, 12345] {
            let path = frame_path(Path::new("d"), i);
            assert_eq!(frame_index(path.file_name().unwrap().to_str().unwrap()), Some(i));
        }
        assert_eq!(frame_index("frame_x.png"), None);
        assert_eq!(frame_index("manifest.json"), None);
    }
}
