//! GIF: every frame whole, with its own palette: exact when the frame has at most 256 colours
//! (flat drawings without antialiasing), else NeuQuant's 256 (the `gif` crate's
//! `Frame::from_rgba_speed`, at [`NEUQUANT_SPEED`]); no dithering. The file loops forever.
//!
//! A frame with see-through pixels (`--background transparent`) gets a transparent colour: GIF
//! transparency is on or off, so a pixel of alpha below [`ALPHA_CUT`] (half) is transparent and
//! every other pixel is opaque in its own colour; antialiased edges against the transparent
//! background become hard steps (an `.apng` keeps them soft). The palette is then the opaque
//! pixels' colours (at most 255, else NeuQuant's 255) and one transparent entry after them, so no
//! opaque colour can share the transparent index. Every frame is disposed to the background, so
//! a transparent pixel never shows the frame before.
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

/// The least alpha (of 255) a pixel of a frame with a transparent background keeps opaque.
pub const ALPHA_CUT: u8 = 128;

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
        let mut frame = gif_frame(image);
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

/// `image` as one GIF frame (module docs): the gif crate's quantization when every pixel is
/// opaque, else [`transparent_frame`].
pub fn gif_frame(image: &RgbaImage) -> gif::Frame<'static> {
    let (w, h) = (image.width() as u16, image.height() as u16);
    if image.pixels().all(|p| p[3] == 255) {
        let mut pixels = image.as_raw().clone();
        return gif::Frame::from_rgba_speed(w, h, &mut pixels, NEUQUANT_SPEED);
    }
    transparent_frame(image)
}

/// A frame with a transparent colour: alpha below [`ALPHA_CUT`] transparent, the rest opaque;
/// the opaque colours exact when at most 255, else NeuQuant's 255 of them; the transparent
/// entry last.
fn transparent_frame(image: &RgbaImage) -> gif::Frame<'static> {
    use std::collections::BTreeMap;
    let opaque = |p: &image::Rgba<u8>| p[3] >= ALPHA_CUT;
    let mut colours: BTreeMap<[u8; 3], u8> = BTreeMap::new();
    let mut exact = true;
    for p in image.pixels().filter(|p| opaque(p)) {
        let rgb = [p[0], p[1], p[2]];
        if !colours.contains_key(&rgb) {
            if colours.len() == 255 {
                exact = false;
                break;
            }
            colours.insert(rgb, 0);
        }
    }
    let (palette, buffer): (Vec<u8>, Vec<u8>) = if exact {
        for (i, index) in colours.values_mut().enumerate() {
            *index = i as u8;
        }
        let n = colours.len() as u8;
        let palette = colours.keys().flatten().copied().collect();
        let buffer = image
            .pixels()
            .map(|p| {
                if opaque(p) {
                    colours[&[p[0], p[1], p[2]]]
                } else {
                    n
                }
            })
            .collect();
        (palette, buffer)
    } else {
        let learn: Vec<u8> = image
            .pixels()
            .filter(|p| opaque(p))
            .flat_map(|p| [p[0], p[1], p[2], 255])
            .collect();
        let nq = color_quant::NeuQuant::new(NEUQUANT_SPEED, 255, &learn);
        let buffer = image
            .pixels()
            .map(|p| {
                if opaque(p) {
                    nq.index_of(&[p[0], p[1], p[2], 255]) as u8
                } else {
                    255
                }
            })
            .collect();
        (nq.color_map_rgb(), buffer)
    };
    let transparent = (palette.len() / 3) as u8;
    let mut palette = palette;
    palette.extend([0, 0, 0]);
    gif::Frame {
        width: image.width() as u16,
        height: image.height() as u16,
        buffer: buffer.into(),
        palette: Some(palette),
        transparent: Some(transparent),
        ..gif::Frame::default()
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

    /// Encodes `image` as a one-frame GIF and decodes it again (RGBA).
    fn round_trip(image: &RgbaImage) -> Vec<u8> {
        let mut bytes = Vec::new();
        {
            let (w, h) = (image.width() as u16, image.height() as u16);
            let mut encoder = gif::Encoder::new(&mut bytes, w, h, &[]).unwrap();
            encoder.write_frame(&gif_frame(image)).unwrap();
        }
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options.read_info(bytes.as_slice()).unwrap();
        decoder.read_next_frame().unwrap().unwrap().buffer.to_vec()
    }

    #[test]
    fn see_through_pixels_become_the_transparent_colour_and_no_opaque_one_does() {
        // Few colours (exact palette) and many (NeuQuant): a transparent left half, an opaque
        // right half with black among its colours, and half-covered pixels on the seam.
        for many in [false, true] {
            let image = RgbaImage::from_fn(64, 32, |x, y| {
                let v = if many {
                    (x * 4 + y * 3) as u8
                } else {
                    (x / 16 * 60) as u8
                };
                match x {
                    0..=29 => image::Rgba([0, 0, 0, 0]),
                    30 => image::Rgba([200, 10, 10, 100]),
                    31 => image::Rgba([200, 10, 10, 160]),
                    _ if y == 0 => image::Rgba([0, 0, 0, 255]),
                    _ => image::Rgba([v, 255 - v, 40, 255]),
                }
            });
            let decoded = round_trip(&image);
            for (p, q) in image.pixels().zip(decoded.chunks_exact(4)) {
                if p[3] < ALPHA_CUT {
                    assert_eq!(q[3], 0, "many {many}: {p:?} -> {q:?}");
                } else {
                    assert_eq!(q[3], 255, "many {many}: {p:?} -> {q:?}");
                    let err = (0..3)
                        .map(|i| (i32::from(p[i]) - i32::from(q[i])).abs())
                        .max()
                        .unwrap();
                    assert!(err <= if many { 24 } else { 0 }, "many {many}: {p:?} -> {q:?}");
                }
            }
        }
    }
}
