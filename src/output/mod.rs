//! Output: what leaves the process. An animation written into its folder (frames through frame
//! sinks, then `manifest.json`), PNG frames written atomically by a pool of encoder threads, the
//! contact sheet, and image comparison (for the golden tests and for users' own images through
//! `so3anim compare`).
//!
//! | file | content |
//! |------|---------|
//! | [`writer`] | [`writer::AnimationWriter`]: one animation into one folder, the manifest last |
//! | [`folder`] | what an animation folder guarantees after a failed or interrupted run: staging, the swap, the sweep of dead runs' leftovers |
//! | [`interrupt`] | SIGINT / SIGTERM: the unfinished run's files removed, exit 130 / 143 |
//! | [`sink`] | the [`sink::FrameSink`] trait every output format implements |
//! | [`png`] | atomic PNG writing, [`png::FrameWriter`] (encoder threads with back-pressure), the PNG sequence sink |
//! | [`manifest`] | atomic pretty JSON that refuses NaN / infinity, rotation matrices as row-major arrays |
//! | [`player`] | `index.html`: the HTML player of the frames, with the manifest's numbers and a plot |
//! | [`contact_sheet`] | a grid of evenly spaced frames, the streaming choice of which frames to keep, its sink |
//! | [`compare`] | per-channel and FLIP comparison of two images, with a tolerance and a diff image |
//! | [`golden`] | the golden-image harness: reference files, `UPDATE_GOLDEN=1`, adapter records |
//! | [`video`] | `--video FILE`: MP4 (H.264), GIF and animated PNG encoded in process, its sink |
//!
//! Every file is first written under a temporary name in the same folder and then renamed, so a
//! reader (or an interrupted run) never sees a half-written file.

pub mod compare;
pub mod contact_sheet;
pub mod folder;
pub mod golden;
pub mod interrupt;
pub mod manifest;
pub mod player;
pub mod png;
pub mod sink;
pub mod video;
pub mod writer;

use crate::{Error, Result};
use std::io::Write;
use std::path::{Path, PathBuf};

/// The manifest's file name in an animation folder: `DIR/manifest.json`.
pub const MANIFEST_FILE: &str = "manifest.json";
/// The contact sheet's file name in an animation folder: `DIR/contact_sheet.png`.
pub const CONTACT_SHEET_FILE: &str = "contact_sheet.png";

/// The temporary sibling of `path` that [`write_atomic`] writes first: `NAME.tmp-<pid>` in the
/// same folder (so the final rename never crosses file systems).
pub fn temporary_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(format!(".tmp-{}", std::process::id()));
    path.with_file_name(name)
}

/// Writes a file atomically: `fill` writes the content into `NAME.tmp-<pid>` (buffered), the file
/// is flushed and renamed onto `path`. On any failure the temporary file is removed and `path` is
/// left as it was. IO failures become [`Error::Environment`] naming the path.
///
/// The rename makes the write atomic for readers; there is no fsync, so after a power cut a file
/// may be missing or empty (frames are cheap to remake). Two writers must not target the same path
/// at once from one process (they would share the temporary name); [`png::FrameWriter`] refuses
/// duplicate frame indices for that reason.
pub fn write_atomic(
    path: &Path,
    fill: impl FnOnce(&mut std::io::BufWriter<std::fs::File>) -> Result<()>,
) -> Result<()> {
    if path.file_name().is_none() {
        return Err(Error::input(format!(
            "output path {} does not name a file; give a file name such as frame.png",
            path.display()
        )));
    }
    let tmp = temporary_path(path);
    let result = (|| {
        let file = std::fs::File::create(&tmp).map_err(|e| Error::io(&tmp, e))?;
        let mut buffered = std::io::BufWriter::with_capacity(1 << 16, file);
        fill(&mut buffered)?;
        buffered.flush().map_err(|e| Error::io(&tmp, e))?;
        drop(buffered);
        std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Creates `dir` (and its parents) and proves it is writable by creating and removing a probe
/// file, so that a run fails before any work rather than after the first frame.
pub fn ensure_writable_dir(dir: &Path) -> Result<()> {
    let fix = "choose another --out folder, or create it and make it writable by this user";
    if dir.exists() && !dir.is_dir() {
        return Err(Error::env(format!(
            "output folder {} exists but is not a folder; {fix}",
            dir.display()
        )));
    }
    std::fs::create_dir_all(dir).map_err(|e| {
        Error::env(format!(
            "cannot create output folder {}: {e}; {fix}",
            dir.display()
        ))
    })?;
    let probe = dir.join(format!(".so3anim-write-probe-{}", std::process::id()));
    std::fs::write(&probe, b"probe").map_err(|e| {
        Error::env(format!(
            "cannot write into output folder {}: {e}; {fix}",
            dir.display()
        ))
    })?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("so3anim-output-mod-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn atomic_write_leaves_old_content_and_no_temporary_on_failure() {
        let dir = scratch("atomic");
        let path = dir.join("a.txt");
        write_atomic(&path, |w| w.write_all(b"first").map_err(|e| Error::io(&path, e))).unwrap();
        let failed = write_atomic(&path, |w| {
            w.write_all(b"half").unwrap();
            Err(Error::input("stop"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"first");
        assert!(!temporary_path(&path).exists());
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "only the final file remains: {names:?}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn a_file_in_place_of_the_folder_is_an_environment_error() {
        let dir = scratch("notdir");
        let file = dir.join("plain");
        std::fs::write(&file, b"x").unwrap();
        let err = ensure_writable_dir(&file).unwrap_err();
        assert_eq!(err.exit_code(), 2);
        assert!(err.to_string().contains("not a folder"), "{err}");
        let nested = ensure_writable_dir(&file.join("below")).unwrap_err();
        assert!(nested.to_string().contains("cannot create"), "{nested}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
