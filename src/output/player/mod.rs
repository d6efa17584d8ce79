//! The HTML player: `DIR/index.html`, one self-contained page beside the frames that plays them
//! (referenced relatively, `frame_0000.png ...`; no network, no script or font from elsewhere)
//! with play/pause, a slider, steps, speed, loop/once/bounce and the arrow keys, and beside the
//! image that frame's numbers from the manifest with a small plot whose cursor marks the frame.
//! `index.html#frame=N` opens frame N (and the address follows the frame shown, so it can be
//! shared).
//!
//! The numbers ([`table`]) are embedded in the page as JSON rather than fetched from
//! `manifest.json`: browsers refuse `fetch` of `file://` addresses, and the page must work when
//! opened from a folder.
//!
//! | key | what the page does |
//! |-----|--------------------|
//! | Space | play / pause |
//! | ← → | one frame back / forward (pauses) |
//! | Home End | first / last frame |

pub mod table;

use super::png::frame_index;
use super::write_atomic;
use crate::{Error, Result};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The player's file name in an animation folder: `DIR/index.html`.
pub const PLAYER_FILE: &str = "index.html";

/// Frames per second of the player at speed 1 when no `--fps` is given.
pub const DEFAULT_FPS: u32 = 30;

/// The page, with `SO3ANIM_TITLE` and `SO3ANIM_DATA` to fill.
const PAGE: &str = include_str!("page.html");

/// What the page is given.
#[derive(Serialize)]
struct PlayerData<'a> {
    name: &'a str,
    width: u32,
    height: u32,
    fps: u32,
    /// The frame files in order, relative to the page.
    frames: &'a [String],
    table: table::Table,
}

/// Writes `folder/index.html` for the frames among `files` (`frame_NNNN.png`, in index order),
/// `width` x `height`, played at `fps` frames per second at speed 1, with the numbers of
/// `manifest` (the animation's manifest as JSON). `None` when `files` holds no frame (nothing to
/// play: `--no-frames`).
pub fn write_player(
    folder: &Path,
    name: &str,
    (width, height): (u32, u32),
    fps: u32,
    files: &[PathBuf],
    manifest: &serde_json::Value,
) -> Result<Option<PathBuf>> {
    let mut frames: Vec<(usize, String)> = files
        .iter()
        .filter_map(|f| f.file_name()?.to_str())
        .filter_map(|name| Some((frame_index(name)?, name.to_owned())))
        .collect();
    if frames.is_empty() {
        return Ok(None);
    }
    frames.sort();
    let frames: Vec<String> = frames.into_iter().map(|(_, name)| name).collect();
    let data = PlayerData {
        name,
        width,
        height,
        fps: fps.max(1),
        table: table::build(manifest, frames.len()),
        frames: &frames,
    };
    let page = page(&data)?;
    let path = folder.join(PLAYER_FILE);
    write_atomic(&path, |w| {
        w.write_all(page.as_bytes()).map_err(|e| Error::io(&path, e))
    })?;
    Ok(Some(path))
}

/// The page with `data` embedded.
fn page(data: &PlayerData) -> Result<String> {
    let json = serde_json::to_string(data)
        .map_err(|e| Error::env(format!("cannot serialize the player's data: {e}")))?;
    Ok(PAGE
        .replace("SO3ANIM_TITLE", &html_escape(&format!("so3anim {}", data.name)))
        .replace("SO3ANIM_DATA", &script_safe(&json)))
}

/// JSON that can sit inside `<script>`: `<`, `>` and `&` as JSON escapes, so that no `</script>`
/// or `<!--` can end or change the element (JSON.parse reads the escapes back).
fn script_safe(json: &str) -> String {
    json.replace('<', "\\u003c")
        .replace('>', "\\u003e")
        .replace('&', "\\u0026")
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_page_embeds_the_frames_and_numbers_and_references_nothing_outside() {
        let dir = std::env::temp_dir().join(format!("so3anim-player-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let files: Vec<PathBuf> = ["frame_0001.png", "contact_sheet.png", "frame_0000.png"]
            .iter()
            .map(|n| dir.join(n))
            .collect();
        let manifest = json!({"mode": "x</script><b>", "frames": [{"lambda": 0.0}, {"lambda": 1.0}]});
        let path = write_player(&dir, "interp", (64, 48), 30, &files, &manifest)
            .unwrap()
            .unwrap();
        let page = std::fs::read_to_string(&path).unwrap();
        assert_eq!(page.matches("</script>").count(), page.matches("<script").count());
        assert!(!page.contains("SO3ANIM_DATA") && !page.contains("SO3ANIM_TITLE"));
        assert!(
            page.contains(r#""frames":["frame_0000.png","frame_0001.png"]"#),
            "in order"
        );
        assert!(page.contains("x\\u003c/script\\u003e"));
        for outside in ["http:", "https:", "//cdn", "@import", "src=\"/"] {
            assert!(!page.contains(outside), "the page references {outside}");
        }
        let none = write_player(&dir, "interp", (64, 48), 30, &files[1..2], &manifest).unwrap();
        assert!(none.is_none(), "no frames, no player");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
