//! MP4: H.264 from OpenH264 (Cisco's encoder, compiled from the source the `openh264` crate
//! bundles; BSD-2-Clause), Constrained Baseline profile, yuv420p, muxed by `muxide` into a
//! fast-start MP4 (the `moov` box before `mdat`, so that a browser plays it while it loads).
//!
//! Colour: each RGB frame becomes limited-range BT.709 Y'CbCr, the matrix the stream's VUI
//! declares (so players convert it back exactly as it was made):
//!
//! ```text
//! Y' = 16 + 219 (0.2126 R + 0.7152 G + 0.0722 B) / 255
//! Cb = 128 + 224 (B - Y'₀) / (1.8556 · 255),  Cr = 128 + 224 (R - Y'₀) / (1.5748 · 255)
//! ```
//!
//! with R, G, B in 0..=255 and Y'₀ = 0.2126 R + 0.7152 G + 0.0722 B; Cb and Cr from the mean
//! colour of each 2x2 block (4:2:0). Translucent pixels are composited over black first (H.264
//! has no alpha). A side of odd length is padded by repeating the last column or row: 4:2:0
//! needs even sides, and OpenH264 encodes at most 3840x2160 (or 2160x3840).
//!
//! Rate: OpenH264's bitrate control at the `--video-quality` target (default [`HIGH_BPP`] bits
//! per pixel and frame: about 8.7 Mbit/s at 1920x1080 and 30 fps; OpenH264 treats it as a target,
//! since frames are never skipped to meet it), no frame ever skipped, an IDR
//! frame (a seek point) every two seconds, one encoder thread (the same bytes for the same
//! frames).

use super::{Encoder, Mp4Quality, VideoFile, VideoFormat, VideoOptions, VideoRecord};
use crate::output::sink::Sequence;
use crate::{Error, Result};
use image::RgbaImage;
use openh264::OpenH264API;
use openh264::encoder::{
    BitRate, EncoderConfig, FrameRate, FrameType, IntraFramePeriod, RateControlMode, UsageType, VuiConfig,
};
use openh264::formats::YUVSlices;

/// `--video-quality low`: bits per pixel and frame.
pub const LOW_BPP: f64 = 0.04;
/// `--video-quality medium`.
pub const MEDIUM_BPP: f64 = 0.08;
/// `--video-quality high`, the default.
pub const HIGH_BPP: f64 = 0.14;

/// OpenH264's largest picture: 3840x2160, either way round.
pub const MAX_LONG_SIDE: u32 = 3840;
pub const MAX_SHORT_SIDE: u32 = 2160;

/// The smallest bitrate asked of the encoder, bits per second.
pub const MIN_BITRATE: u32 = 100_000;

/// The bitrate for `quality` at `width` x `height` and `fps`, bits per second (at least
/// [`MIN_BITRATE`], at most `u32::MAX`).
pub fn bitrate(quality: Mp4Quality, width: u32, height: u32, fps: u32) -> u32 {
    match quality {
        Mp4Quality::Bitrate(bps) => bps,
        Mp4Quality::BitsPerPixel(bpp) => {
            let bps = bpp * f64::from(width) * f64::from(height) * f64::from(fps);
            bps.clamp(f64::from(MIN_BITRATE), f64::from(u32::MAX)) as u32
        }
    }
}

/// The planes of one 4:2:0 picture.
struct Planes {
    y: Vec<u8>,
    u: Vec<u8>,
    v: Vec<u8>,
}

/// Converts `image` into BT.709 limited-range 4:2:0 (see the module docs), `width` x `height`
/// (even, at least the image's size: the image is extended by repeating its last column / row).
fn to_yuv420(image: &RgbaImage, width: u32, height: u32, planes: &mut Planes) {
    let (w, h) = (width as usize, height as usize);
    let (iw, ih) = (image.width() as usize, image.height() as usize);
    let raw = image.as_raw();
    // R, G, B of pixel (x, y) of the padded picture, over black.
    let rgb = |x: usize, y: usize| -> [f32; 3] {
        let i = (y.min(ih - 1) * iw + x.min(iw - 1)) * 4;
        let a = f32::from(raw[i + 3]) / 255.0;
        [0, 1, 2].map(|c| f32::from(raw[i + c]) * a)
    };
    let luma = |[r, g, b]: [f32; 3]| 0.2126 * r + 0.7152 * g + 0.0722 * b;
    let clamp = |v: f32| v.round().clamp(0.0, 255.0) as u8;
    planes.y.resize(w * h, 0);
    planes.u.resize(w / 2 * (h / 2), 0);
    planes.v.resize(w / 2 * (h / 2), 0);
    for by in 0..h / 2 {
        for bx in 0..w / 2 {
            let mut sum = [0.0f32; 3];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let (x, y) = (2 * bx + dx, 2 * by + dy);
                let c = rgb(x, y);
                planes.y[y * w + x] = clamp(16.0 + 219.0 / 255.0 * luma(c));
                for k in 0..3 {
                    sum[k] += c[k];
                }
            }
            let mean = sum.map(|s| s / 4.0);
            let y0 = luma(mean);
            planes.u[by * (w / 2) + bx] = clamp(128.0 + 224.0 / 255.0 * (mean[2] - y0) / 1.8556);
            planes.v[by * (w / 2) + bx] = clamp(128.0 + 224.0 / 255.0 * (mean[0] - y0) / 1.5748);
        }
    }
}

/// The `.mp4` encoder.
pub struct Mp4Encoder {
    encoder: openh264::encoder::Encoder,
    muxer: muxide::api::Muxer<VideoFile>,
    planes: Planes,
    annex_b: Vec<u8>,
    fps: u32,
    frames: usize,
    record: VideoRecord,
}

/// Sets OpenH264's trace level to quiet before the encoder initialises on the first frame. The
/// crate sets the configured level (`.debug(false)`: quiet) only after initialising, and
/// initialising warns on stderr that "bitrate can't be controlled ... without enabling skip
/// frame", which is this encoder's choice (no frame is ever skipped; module docs), even under
/// `--quiet`. The trace level is one of the options the library takes before initialisation
/// (`CWelsH264SVCEncoder::SetOption`); failures still come back as error codes.
fn quiet_until_initialised(encoder: &mut openh264::encoder::Encoder) {
    let mut level = openh264_sys2::WELS_LOG_QUIET;
    // SAFETY: the trace level is no parameter the encoder relies on; the pointer is to a live
    // c_int, which the library reads during the call.
    unsafe {
        encoder
            .raw_api()
            .set_option(openh264_sys2::ENCODER_OPTION_TRACE_LEVEL, (&raw mut level).cast());
    }
}

fn h264_error(e: openh264::Error) -> Error {
    Error::env(format!("H.264 encoding failed (OpenH264): {e}"))
}

fn mux_error(e: muxide::api::MuxerError) -> Error {
    Error::env(format!("writing the MP4 failed: {e}"))
}

impl Mp4Encoder {
    pub fn new(options: &VideoOptions, sequence: &Sequence, file: VideoFile) -> Result<Self> {
        let (width, height) = (sequence.width, sequence.height);
        let (padded_w, padded_h) = (width.next_multiple_of(2), height.next_multiple_of(2));
        if padded_w.max(padded_h) > MAX_LONG_SIDE || padded_w.min(padded_h) > MAX_SHORT_SIDE {
            return Err(Error::input(format!(
                "--video {}: OpenH264 encodes at most {MAX_LONG_SIDE}x{MAX_SHORT_SIDE} (or {MAX_SHORT_SIDE}x{MAX_LONG_SIDE}), \
                 and this animation is {width}x{height}; give a smaller --size, or write a .gif or .apng",
                options.path.display()
            )));
        }
        let bps = bitrate(options.quality, padded_w, padded_h, options.fps);
        let config = EncoderConfig::new()
            .bitrate(BitRate::from_bps(bps))
            .max_frame_rate(FrameRate::from_hz(options.fps as f32))
            .rate_control_mode(RateControlMode::Bitrate)
            .skip_frames(false)
            .usage_type(UsageType::CameraVideoRealTime)
            .intra_frame_period(IntraFramePeriod::from_num_frames(2 * options.fps))
            .num_threads(1)
            .vui(VuiConfig::bt709())
            .debug(false);
        let mut encoder = openh264::encoder::Encoder::with_api_config(OpenH264API::from_source(), config)
            .map_err(h264_error)?;
        quiet_until_initialised(&mut encoder);
        let muxer = muxide::api::MuxerBuilder::new(file)
            .video(
                muxide::api::VideoCodec::H264,
                padded_w,
                padded_h,
                f64::from(options.fps),
            )
            .with_fast_start(true)
            .build()
            .map_err(mux_error)?;
        Ok(Mp4Encoder {
            encoder,
            muxer,
            planes: Planes {
                y: Vec::new(),
                u: Vec::new(),
                v: Vec::new(),
            },
            annex_b: Vec::new(),
            fps: options.fps,
            frames: 0,
            record: VideoRecord {
                file: options.path.clone(),
                format: VideoFormat::Mp4,
                codec: "H.264 Constrained Baseline (OpenH264), yuv420p, BT.709 limited range, fast-start MP4"
                    .to_owned(),
                fps: options.fps,
                frames: 0,
                width: padded_w,
                height: padded_h,
                padded: (padded_w, padded_h) != (width, height),
                bitrate_bps: Some(bps),
                delay_cycle_cs: None,
            },
        })
    }
}

impl Encoder for Mp4Encoder {
    fn frame(&mut self, image: &RgbaImage) -> Result<()> {
        let (w, h) = (self.record.width, self.record.height);
        to_yuv420(image, w, h, &mut self.planes);
        let (w, h) = (w as usize, h as usize);
        let source = YUVSlices::new(
            (&self.planes.y, &self.planes.u, &self.planes.v),
            (w, h),
            (w, w / 2, w / 2),
        );
        let stream = self.encoder.encode(&source).map_err(h264_error)?;
        let keyframe = stream.frame_type() == FrameType::IDR;
        self.annex_b.clear();
        stream.write_vec(&mut self.annex_b);
        if self.annex_b.is_empty() {
            return Err(Error::env(format!(
                "OpenH264 produced no data for frame {}; this is a bug in so3anim (frame skipping is off)",
                self.frames
            )));
        }
        let pts = self.frames as f64 / f64::from(self.fps);
        self.muxer
            .write_video(pts, &self.annex_b, keyframe)
            .map_err(mux_error)?;
        self.frames += 1;
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<VideoRecord> {
        let Mp4Encoder {
            muxer,
            frames,
            mut record,
            ..
        } = *self;
        let mut muxer = muxer;
        muxer.finish_in_place().map_err(mux_error)?;
        let mut file = muxer.into_writer();
        std::io::Write::flush(&mut file).map_err(|e| Error::env(format!("writing the MP4 failed: {e}")))?;
        record.frames = frames;
        Ok(record)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bt709_limited_range_of_primaries_and_greys() {
        // Reference values: ITU-R BT.709 limited range (16..235 luma, 16..240 chroma).
        let cases: [([u8; 3], [u8; 3]); 5] = [
            ([0, 0, 0], [16, 128, 128]),
            ([255, 255, 255], [235, 128, 128]),
            ([255, 0, 0], [63, 102, 240]),
            ([0, 255, 0], [173, 42, 26]),
            ([0, 0, 255], [32, 240, 118]),
        ];
        for (rgb, yuv) in cases {
            let image = RgbaImage::from_pixel(2, 2, image::Rgba([rgb[0], rgb[1], rgb[2], 255]));
            let mut planes = Planes {
                y: Vec::new(),
                u: Vec::new(),
                v: Vec::new(),
            };
            to_yuv420(&image, 2, 2, &mut planes);
            assert_eq!([planes.y[0], planes.u[0], planes.v[0]], yuv, "{rgb:?}");
            assert!(planes.y.iter().all(|&y| y == yuv[0]));
        }
    }

    #[test]
    fn odd_sizes_repeat_the_last_column_and_row() {
        let mut image = RgbaImage::from_pixel(3, 1, image::Rgba([0, 0, 0, 255]));
        image.put_pixel(2, 0, image::Rgba([255, 255, 255, 255]));
        let mut planes = Planes {
            y: Vec::new(),
            u: Vec::new(),
            v: Vec::new(),
        };
        to_yuv420(&image, 4, 2, &mut planes);
        assert_eq!(planes.y, vec![16, 16, 235, 235, 16, 16, 235, 235]);
    }

    #[test]
    fn bitrate_follows_bits_per_pixel() {
        assert_eq!(
            bitrate(Mp4Quality::BitsPerPixel(HIGH_BPP), 1920, 1080, 30),
            8_709_120
        );
        assert_eq!(bitrate(Mp4Quality::BitsPerPixel(LOW_BPP), 16, 16, 1), MIN_BITRATE);
        assert_eq!(bitrate(Mp4Quality::Bitrate(5_000_000), 1920, 1080, 30), 5_000_000);
    }
}
