//! The media options every animation command takes (`--video`, `--fps`, `--video-quality`,
//! `--no-frames`) -> [`MediaOptions`]. Kept apart from the other common options so that each
//! output format's flags live in one place.

use crate::output::video::{DEFAULT_FPS, MAX_FPS, Mp4Quality, VideoFormat, VideoOptions, gif, mp4};
use crate::{Error, Result};
use clap::Args;
use std::path::{Path, PathBuf};

// Plain comments here: clap would show a doc comment as a description.
#[derive(Args, Debug, Clone, Default)]
pub struct MediaArgs {
    /// Also write the animation as one video file, encoded in process; the format follows the
    /// extension: .mp4 (H.264), .gif, .apng or .png (animated PNG). The gallery writes one file
    /// per example, FILE's name with _EXAMPLE added (out/talk.mp4 -> out/talk_interp.mp4, ...).
    #[arg(long, value_name = "FILE")]
    pub video: Option<PathBuf>,
    /// Frames per second of the video, 1 to 240 (a GIF: 1 to 50; its delays are whole hundredths,
    /// 30 fps plays as 3, 4, 3 hundredths). Default 30.
    #[arg(long, allow_negative_numbers = true)]
    pub fps: Option<i64>,
    /// The MP4's bitrate: low, medium or high (0.04, 0.08, 0.14 bits per pixel and frame; default
    /// high), or a rate such as 4000k or 8M (bits per second).
    #[arg(long, value_name = "QUALITY", allow_hyphen_values = true)]
    pub video_quality: Option<String>,
    /// Write no frame_NNNN.png files (only with --video): the video, the contact sheet and the
    /// manifest.
    #[arg(long)]
    pub no_frames: bool,
}

/// The validated media options of one animation.
#[derive(Clone, Debug, PartialEq)]
pub struct MediaOptions {
    pub video: Option<VideoOptions>,
    /// `--fps`: the video's frame rate (also a player's default speed).
    pub fps: u32,
    /// False with `--no-frames`.
    pub frames: bool,
}

impl Default for MediaOptions {
    fn default() -> Self {
        MediaOptions {
            video: None,
            fps: DEFAULT_FPS,
            frames: true,
        }
    }
}

impl MediaOptions {
    /// The options for the gallery example `name`: its video `STEM_NAME.EXT` beside `--video`'s.
    pub fn for_example(&self, name: &str) -> MediaOptions {
        let mut media = self.clone();
        if let Some(video) = &mut media.video {
            video.path = example_path(&video.path, name);
        }
        media
    }
}

/// `path` with `_NAME` added to its file stem: `out/talk.mp4`, `interp` -> `out/talk_interp.mp4`.
pub fn example_path(path: &Path, name: &str) -> PathBuf {
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut file = format!("{stem}_{name}");
    if let Some(ext) = path.extension() {
        file.push('.');
        file.push_str(&ext.to_string_lossy());
    }
    path.with_file_name(file)
}

/// Parses `--video-quality`: `low`, `medium`, `high`, or a bitrate `N`, `Nk` or `NM` (bits per
/// second, kilobits, megabits; N may have a fraction) from 100k to 1000M.
pub fn parse_quality(text: &str) -> Result<Mp4Quality> {
    let fix = "give low, medium, high, or a bitrate such as 4000k or 8M";
    let t = text.trim();
    match t.to_ascii_lowercase().as_str() {
        "low" => return Ok(Mp4Quality::BitsPerPixel(mp4::LOW_BPP)),
        "medium" => return Ok(Mp4Quality::BitsPerPixel(mp4::MEDIUM_BPP)),
        "high" => return Ok(Mp4Quality::BitsPerPixel(mp4::HIGH_BPP)),
        _ => {}
    }
    let (number, scale) = match t.char_indices().last() {
        Some((i, 'k' | 'K')) => (&t[..i], 1e3),
        Some((i, 'm' | 'M')) => (&t[..i], 1e6),
        _ => (t, 1.0),
    };
    let bps = number
        .parse::<f64>()
        .ok()
        .filter(|n| n.is_finite())
        .map(|n| n * scale)
        .ok_or_else(|| Error::input(format!("--video-quality {text:?}: not a quality; {fix}")))?;
    if !(f64::from(mp4::MIN_BITRATE)..=1e9).contains(&bps) {
        return Err(Error::input(format!(
            "--video-quality {text}: a bitrate of {bps} bits per second is outside 100k to 1000M; {fix}"
        )));
    }
    Ok(Mp4Quality::Bitrate(bps.round() as u32))
}

/// Checks the media arguments; `data_only` is `--data-only` (which writes no images).
pub fn media_options(args: &MediaArgs, data_only: bool) -> Result<MediaOptions> {
    let fps = match args.fps {
        None => DEFAULT_FPS,
        Some(n) => match u32::try_from(n) {
            Ok(n @ 1..=MAX_FPS) => n,
            _ => {
                return Err(Error::input(format!(
                    "--fps {n}: give a frame rate from 1 to {MAX_FPS} frames per second"
                )));
            }
        },
    };
    let video = match &args.video {
        None => None,
        Some(path) => {
            let format = VideoFormat::from_path(path)?;
            if format == VideoFormat::Gif {
                gif::check_fps(fps)?;
            }
            let quality = match (&args.video_quality, format) {
                (None, _) => Mp4Quality::default(),
                (Some(q), VideoFormat::Mp4) => parse_quality(q)?,
                (Some(q), _) => {
                    return Err(Error::input(format!(
                        "--video-quality {q}: only an .mp4 has a bitrate to set (a GIF and an animated PNG \
                         have none); drop --video-quality or write an .mp4"
                    )));
                }
            };
            Some(VideoOptions {
                path: path.clone(),
                format,
                fps,
                quality,
            })
        }
    };
    if video.is_none() && args.video_quality.is_some() {
        return Err(Error::input(
            "--video-quality sets the bitrate of the --video FILE.mp4; give --video too",
        ));
    }
    if args.no_frames && video.is_none() {
        return Err(Error::input(
            "--no-frames leaves out the PNG frames in favour of the --video file; give --video FILE too",
        ));
    }
    if data_only && video.is_some() {
        return Err(Error::input(
            "--data-only writes the manifest alone, no images: drop --video, or drop --data-only",
        ));
    }
    Ok(MediaOptions {
        video,
        fps,
        frames: !args.no_frames,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quality_words_and_bitrates() {
        assert_eq!(
            parse_quality("high").unwrap(),
            Mp4Quality::BitsPerPixel(mp4::HIGH_BPP)
        );
        assert_eq!(parse_quality("4000k").unwrap(), Mp4Quality::Bitrate(4_000_000));
        assert_eq!(parse_quality("2.5M").unwrap(), Mp4Quality::Bitrate(2_500_000));
        for bad in ["", "best", "10", "5G", "nanM", "-4M", "2000M"] {
            assert!(parse_quality(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn gallery_examples_get_their_own_files() {
        assert_eq!(
            example_path(Path::new("out/talk.mp4"), "interp"),
            Path::new("out/talk_interp.mp4")
        );
        assert_eq!(
            example_path(Path::new("a.b.gif"), "mean_sweep"),
            Path::new("a.b_mean_sweep.gif")
        );
    }
}
