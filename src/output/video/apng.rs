//! Animated PNG (APNG): every frame whole and lossless, in the `png` crate's fast deflate with
//! adaptive row filters, each shown for exactly `1 / fps` seconds (a delay of 1/fps as a
//! fraction), looping forever. Opaque animations are stored as RGB8, those with a translucent
//! first frame (`--background transparent`) as RGBA8; the first frame is also the still image
//! that viewers without APNG support show.

use super::{Encoder, VideoFile, VideoFormat, VideoOptions, VideoRecord};
use crate::output::sink::Sequence;
use crate::{Error, Result};
use image::RgbaImage;
use std::path::Path;

/// The `.apng` / `.png` encoder. The PNG header waits for the first frame, which decides RGB8 or
/// RGBA8.
pub struct ApngEncoder {
    pending: Option<(VideoFile, u32)>,
    writer: Option<png::Writer<VideoFile>>,
    rgb: bool,
    frames: usize,
    record: VideoRecord,
}

/// The error of writing `path`: an IO failure names the file (and a full disk says so).
fn png_error(path: &Path) -> impl Fn(png::EncodingError) -> Error + '_ {
    move |e| match e {
        png::EncodingError::IoError(e) => Error::io(path, e),
        other => Error::env(format!(
            "animated PNG encoding of {} failed: {other}",
            path.display()
        )),
    }
}

impl ApngEncoder {
    pub fn new(options: &VideoOptions, sequence: &Sequence, file: VideoFile) -> Result<Self> {
        let fps = u16::try_from(options.fps).map_err(|_| {
            Error::input(format!(
                "--fps {}: an animated PNG takes at most 65535",
                options.fps
            ))
        })?;
        let frames = u32::try_from(sequence.frame_count)
            .map_err(|_| Error::input("an animated PNG holds at most 2^32 - 1 frames"))?;
        Ok(ApngEncoder {
            pending: Some((file, frames)),
            writer: None,
            rgb: true,
            frames: 0,
            record: VideoRecord {
                file: options.path.clone(),
                format: VideoFormat::Apng,
                codec: String::new(),
                fps: u32::from(fps),
                frames: 0,
                width: sequence.width,
                height: sequence.height,
                padded: false,
                bitrate_bps: None,
                delay_cycle_cs: None,
            },
        })
    }

    /// Writes the header for frames like `first`.
    fn start(&mut self, first: &RgbaImage) -> Result<()> {
        let Some((file, frames)) = self.pending.take() else {
            return Ok(());
        };
        self.rgb = first.pixels().all(|p| p.0[3] == 255);
        let mut encoder = png::Encoder::new(file, first.width(), first.height());
        encoder.set_color(if self.rgb {
            png::ColorType::Rgb
        } else {
            png::ColorType::Rgba
        });
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_compression(png::Compression::Fast);
        encoder
            .set_animated(frames, 0)
            .map_err(png_error(&self.record.file))?;
        encoder
            .set_frame_delay(1, self.record.fps as u16)
            .map_err(png_error(&self.record.file))?;
        encoder
            .set_blend_op(png::BlendOp::Source)
            .map_err(png_error(&self.record.file))?;
        encoder
            .set_dispose_op(png::DisposeOp::None)
            .map_err(png_error(&self.record.file))?;
        self.writer = Some(encoder.write_header().map_err(png_error(&self.record.file))?);
        self.record.codec = format!(
            "animated PNG (APNG), lossless {}, every frame whole",
            if self.rgb { "RGB8" } else { "RGBA8" }
        );
        Ok(())
    }
}

impl Encoder for ApngEncoder {
    fn frame(&mut self, image: &RgbaImage) -> Result<()> {
        self.start(image)?;
        let writer = self.writer.as_mut().expect("started above");
        if self.rgb {
            let mut rgb = Vec::with_capacity(image.as_raw().len() / 4 * 3);
            for p in image.as_raw().chunks_exact(4) {
                if p[3] != 255 {
                    return Err(Error::env(format!(
                        "frame {} of the animated PNG has translucent pixels but the first frame was opaque; \
                         this is a bug in so3anim (every frame of an animation has one background)",
                        self.frames
                    )));
                }
                rgb.extend_from_slice(&p[..3]);
            }
            writer
                .write_image_data(&rgb)
                .map_err(png_error(&self.record.file))?;
        } else {
            writer
                .write_image_data(image.as_raw())
                .map_err(png_error(&self.record.file))?;
        }
        self.frames += 1;
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<VideoRecord> {
        let ApngEncoder {
            writer,
            frames,
            mut record,
            ..
        } = *self;
        let writer =
            writer.ok_or_else(|| Error::env("the animated PNG got no frame; this is a bug in so3anim"))?;
        writer.finish().map_err(png_error(&record.file))?; // checks the frame count, writes IEND, flushes
        record.frames = frames;
        Ok(record)
    }
}
