//! GIF: every frame whole, with its own palette: exact when the frame has at most 256 colours
//! (flat drawings without antialiasing), else NeuQuant's 256 (the `gif` crate's
//! `Frame::from_rgba_speed`, at [`NEUQUANT_SPEED`]); no dithering. Pixels with alpha 0 become the
//! frame's transparent colour, every other pixel is opaque. The file loops forever.
//!
//! Delays are whole hundredths of a second. Frame i is shown for
//! `round(100 (i + 1) / fps) - round(100 i / fps)` hundredths, so that frame i starts within
//! half a hundredth of `i / fps` seconds: 30 fps becomes the cycle 3, 4, 3 (10 hundredths per 3
//! frames, exactly 30 fps on average, each frame 30 or 40 ms); 25 and 50 fps are exact (4 and 2).
//! Browsers show a delay under 2 hundredths as 10, so a GIF takes at most [`MAX_FPS`].

use super::{Encoder, VideoFile, VideoFormat, VideoOptions, VideoRecord};
use crate::output::sink::Sequence;
use crate::{Error, Result};
use image::RgbaImage;
use std::path::Path;

/// The most frames per second a GIF plays at as asked: 50 (delays of 2 hundredths).
pub const MAX_FPS: u32 = 50;

/// NeuQuant's sampling: 1 learns from every pixel (slowest), 30 from every 30th. 10 keeps the
/// colours of a 1280x720 frame within a few levels of the original at a fraction of the time of 1.
pub const NEUQUANT_SPEED: i32 = 10;

/// GIF's largest side, 65535 pixels (16-bit fields).
pub const MAX_SIDE: u32 = u16::MAX as u32;

/// Refuses an `fps` above [`MAX_FPS`] with how to fix it.
pub fn check_fps(fps: u32) -> Result<()> {
    if fps > MAX_FPS {
        return Err(Error::input(format!(
            "--fps {fps}: GIF delays are whole hundredths of a second and browsers show a delay under 2 as 10; \
             give --fps {MAX_FPS} or less for a GIF, or write an .mp4 or .apng"
        )));
    }
    Ok(())
}

/// The delay of frame `index` at `fps`, in hundredths of a second (see the module docs).
pub fn delay_cs(index: usize, fps: u32) -> u16 {
    let start = |i: usize| (100.0 * i as f64 / f64::from(fps)).round() as u64;
    (start(index + 1) - start(index)) as u16
}

/// One cycle of the delays at `fps`: the first `fps / gcd(100, fps)` of them, after which the
/// pattern repeats.
pub fn delay_cycle(fps: u32) -> Vec<u16> {
    let gcd = |mut a: u32, mut b: u32| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    (0..(fps / gcd(100, fps)) as usize)
        .map(|i| delay_cs(i, fps))
        .collect()
}

/// The `.gif` encoder.
pub struct GifEncoder {
    encoder: gif::Encoder<VideoFile>,
    fps: u32,
    index: usize,
    record: VideoRecord,
}

/// The error of writing `path`: an IO failure names the file (and a full disk says so).
fn gif_error(path: &Path) -> impl Fn(gif::EncodingError) -> Error + '_ {
    move |e| match e {
        gif::EncodingError::Io(e) => Error::io(path, e),
        other => Error::env(format!("GIF encoding of {} failed: {other}", path.display())),
    }
}

impl GifEncoder {
    pub fn new(options: &VideoOptions, sequence: &Sequence, file: VideoFile) -> Result<Self> {
        let (width, height) = (sequence.width, sequence.height);
        if width > MAX_SIDE || height > MAX_SIDE {
            return Err(Error::input(format!(
                "--video {}: a GIF is at most {MAX_SIDE} pixels a side, and this animation is {width}x{height}",
                options.path.display()
            )));
        }
        check_fps(options.fps)?;
        let error = gif_error(&options.path);
        let mut encoder = gif::Encoder::new(file, width as u16, height as u16, &[]).map_err(&error)?;
        encoder.set_repeat(gif::Repeat::Infinite).map_err(&error)?;
        Ok(GifEncoder {
            encoder,
            fps: options.fps,
            index: 0,
            record: VideoRecord {
                file: options.path.clone(),
                format: VideoFormat::Gif,
                codec: format!(
                    "GIF, 256 colours a frame at most (exact, else NeuQuant at speed {NEUQUANT_SPEED}), no dithering"
                ),
                fps: options.fps,
                frames: 0,
                width,
                height,
                padded: false,
                bitrate_bps: None,
                delay_cycle_cs: Some(delay_cycle(options.fps)),
            },
        })
    }
}

impl Encoder for GifEncoder {
    fn frame(&mut self, image: &RgbaImage) -> Result<()> {
        let mut pixels = image.as_raw().clone();
        let mut frame = gif::Frame::from_rgba_speed(
            image.width() as u16,
            image.height() as u16,
            &mut pixels,
            NEUQUANT_SPEED,
        );
        frame.delay = delay_cs(self.index, self.fps);
        // Each frame is whole: a transparent pixel shows the background, not the frame before.
        frame.dispose = gif::DisposalMethod::Background;
        self.encoder
            .write_frame(&frame)
            .map_err(gif_error(&self.record.file))?;
        self.index += 1;
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<VideoRecord> {
        let GifEncoder {
            encoder,
            index,
            mut record,
            ..
        } = *self;
        let mut file = encoder.into_inner().map_err(gif_error(&record.file))?; // the trailer
        std::io::Write::flush(&mut file).map_err(|e| Error::io(&record.file, e))?;
        record.frames = index;
        Ok(record)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thirty_fps_is_the_cycle_3_4_3_and_keeps_time() {
        assert_eq!(delay_cycle(30), vec![3, 4, 3]);
        assert_eq!(delay_cycle(25), vec![4]);
        assert_eq!(delay_cycle(50), vec![2]);
        // A cycle lasts exactly its frames' share of a second: len / fps seconds.
        for fps in 1..=MAX_FPS {
            let cycle = delay_cycle(fps);
            let total: u32 = cycle.iter().map(|&d| u32::from(d)).sum();
            assert_eq!(total * fps, 100 * cycle.len() as u32, "fps {fps}: {cycle:?}");
        }
        // Frame i starts within half a hundredth of i / fps, for every fps a GIF takes.
        for fps in 1..=MAX_FPS {
            let mut start = 0u64;
            for i in 0..300 {
                let exact = 100.0 * i as f64 / f64::from(fps);
                assert!((start as f64 - exact).abs() <= 0.5, "fps {fps} frame {i}");
                let d = delay_cs(i, fps);
                assert!(d >= 2, "fps {fps} frame {i}: delay {d}");
                start += u64::from(d);
            }
        }
    }
}
