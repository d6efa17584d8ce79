//! `--theme light|dark` and `--background opaque|transparent` -> [`Look`], checked against the
//! `--video` format: an MP4 (H.264 in yuv420p) has no alpha channel, so a transparent background
//! with an `.mp4` is refused with what to write instead.

use super::media::MediaOptions;
use crate::draw::theme::{Background, Look, Theme};
use crate::output::video::VideoFormat;
use crate::{Error, Result};
use clap::Args;

// Plain comments here: clap would show a doc comment as a description.
#[derive(Args, Debug, Clone, Default)]
pub struct LookArgs {
    /// Colour theme: light (dark text on off-white, the default) or dark (light text on dark
    /// panels, for dark slides).
    #[arg(long, value_name = "THEME", allow_hyphen_values = true)]
    pub theme: Option<String>,
    /// opaque (the theme's background colour, the default) or transparent: alpha 0 outside the
    /// panels in the PNG frames, still.png and an .apng, for compositing on slides. A GIF gets
    /// a transparent colour (edges hard: GIF transparency is on or off); an .mp4 cannot.
    #[arg(long, value_name = "BACKGROUND", allow_hyphen_values = true)]
    pub background: Option<String>,
}

impl LookArgs {
    /// The look asked for, checked against the video of `media`.
    pub fn look(&self, media: &MediaOptions) -> Result<Look> {
        let theme = self.theme.as_deref().map(Theme::parse).transpose()?;
        let background = self.background.as_deref().map(Background::parse).transpose()?;
        let look = Look {
            theme: theme.unwrap_or_default(),
            background: background.unwrap_or_default(),
        };
        if look.background == Background::Transparent
            && let Some(video) = media.video.as_ref().filter(|v| v.format == VideoFormat::Mp4)
        {
            return Err(Error::input(format!(
                "--background transparent with --video {}: an MP4 (H.264, yuv420p) has no alpha channel; \
                 write an animated PNG (--video {}) for a transparent animation, or drop \
                 --background transparent for an MP4 on the theme's background",
                video.path.display(),
                video.path.with_extension("apng").display()
            )));
        }
        Ok(look)
    }
}
