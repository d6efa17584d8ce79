//! What an animation folder guarantees, whatever happens to a run:
//!
//! - **A `manifest.json` means "this run finished, and these are its files"**: its `files` lists
//!   every file the run wrote into the folder (frames, contact sheet, ...), and exactly those are
//!   there; nothing an earlier run wrote stays beside them.
//! - **A run that fails or is interrupted changes nothing**: the folder keeps the previous run
//!   whole (its manifest, frames and contact sheet), or stays absent if there was none.
//! - **Nothing is left behind**: no temporary file, no staging folder, no empty folder.
//!
//! How: a run writes everything into a staging folder `DIR/.so3anim-run-PID` ([`Staging`]), and
//! only when all of it is written, [`Staging::commit`] swaps it in (under [`interrupt::hold`] and
//! an exclusive lock on the folder, so that neither an interrupt nor a second run at the same time
//! cuts the swap in half): the old manifest goes first, the new files are renamed into place,
//! what the previous run wrote and this one did not (by the old manifest's `files`, and every
//! `frame_NNNN.png`) is removed, the manifest is written last. A failure before the swap removes
//! the staging folder (and the output folder if this run created it and it is empty); SIGINT and
//! SIGTERM do the same ([`interrupt`]). A run killed outright (SIGKILL) leaves its staging folder
//! or a `NAME.tmp-PID`: the next run into the folder removes those of processes that no longer
//! run ([`sweep_dead_leftovers`]). Only a failure inside the swap itself (the disk full while the
//! manifest is written) can leave the new files without a manifest: never a manifest beside
//! files it does not list.

use super::interrupt;
use super::manifest::write_json_atomic;
use super::png::frame_index;
use crate::{Error, Result};
use serde::Serialize;
use std::collections::HashSet;
use std::path::{Path, PathBuf};

/// The prefix of a run's staging folder, `DIR/.so3anim-run-PID`.
pub const STAGING_PREFIX: &str = ".so3anim-run-";

/// The manifest key that lists the run's files.
pub const FILES_KEY: &str = "files";

/// A run's staging folder inside its animation folder: what the run writes goes here until
/// [`Staging::commit`]. Dropped without committing, it removes itself (and the animation folder if
/// this run created it and nothing else is in it).
#[derive(Debug)]
pub struct Staging {
    dir: PathBuf,
    path: PathBuf,
    /// The outermost folder this run created (`dir` or one of its parents), if any.
    created: Option<PathBuf>,
    registration: Option<interrupt::Registration>,
}

impl Staging {
    /// Creates the animation folder `dir` if needed, sweeps what dead runs left in it
    /// ([`sweep_dead_leftovers`]) and creates this run's staging folder, registered for removal
    /// on an interrupt. An [`Error::Environment`] saying how to fix it when the folder cannot be
    /// made or written.
    pub fn begin(dir: &Path) -> Result<Staging> {
        let fix = "choose another --out folder, or create it and make it writable by this user";
        if dir.exists() && !dir.is_dir() {
            return Err(Error::env(format!(
                "output folder {} exists but is not a folder; {fix}",
                dir.display()
            )));
        }
        let created = outermost_missing(dir);
        std::fs::create_dir_all(dir).map_err(|e| {
            Error::env(format!(
                "cannot create output folder {}: {e}; {fix}",
                dir.display()
            ))
        })?;
        let path = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        let mut staging = Staging {
            dir: dir.to_path_buf(),
            path: path.clone(),
            created,
            registration: None,
        };
        sweep_dead_leftovers(dir);
        if path.exists() {
            interrupt::remove_all(&path); // an earlier writer of this process that was dropped mid-way
        }
        staging.registration = Some(interrupt::register(&path));
        std::fs::create_dir(&path).map_err(|e| {
            Error::env(format!(
                "cannot write into output folder {}: {e}; {fix}",
                dir.display()
            ))
        })?;
        Ok(staging)
    }

    /// The staging folder, where the run writes its files under their final names.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The animation folder.
    pub fn dir(&self) -> &Path {
        &self.dir
    }

    /// Swaps the run into the animation folder (see the module docs): `staged` are the files the
    /// run wrote (paths in the staging folder), `manifest` its manifest, written last with a
    /// [`FILES_KEY`] entry listing the files' names. Returns the final paths, the manifest last.
    pub fn commit(mut self, staged: &[PathBuf], manifest: &impl Serialize) -> Result<Vec<PathBuf>> {
        let mut names = Vec::with_capacity(staged.len());
        for file in staged {
            match file.strip_prefix(&self.path).ok().and_then(|name| name.to_str()) {
                Some(name) if !name.contains(std::path::MAIN_SEPARATOR) => names.push(name.to_owned()),
                _ => {
                    return Err(Error::env(format!(
                        "{} is not a file of the staging folder {}; this is a bug in so3anim",
                        file.display(),
                        self.path.display()
                    )));
                }
            }
        }
        let _no_interrupt = interrupt::hold();
        let _no_other_run = FolderLock::acquire(&self.dir);
        let previous = previous_files(&self.dir);
        let manifest_path = self.dir.join(super::MANIFEST_FILE);
        remove_if_present(&manifest_path)?;
        let mut written = Vec::with_capacity(names.len() + 1);
        for name in &names {
            let target = self.dir.join(name);
            std::fs::rename(self.path.join(name), &target).map_err(|e| Error::io(&target, e))?;
            written.push(target);
        }
        let kept: HashSet<&str> = names.iter().map(String::as_str).collect();
        remove_stale(&self.dir, &previous, &kept)?;
        write_json_atomic(
            &manifest_path,
            &WithFiles {
                manifest,
                files: &names,
            },
        )?;
        written.push(manifest_path);
        self.created = None; // the folder holds a finished run now
        interrupt::remove_all(&self.path);
        Ok(written)
    }
}

impl Drop for Staging {
    /// Removes the staging folder (gone already after a commit) and, unless the run committed, the
    /// folders this run created if they are empty.
    fn drop(&mut self) {
        interrupt::remove_all(&self.path);
        if let Some(top) = self.created.take() {
            let mut folder = self.dir.clone();
            // Empty folders only, innermost first, up to the outermost one this run made.
            while std::fs::remove_dir(&folder).is_ok() && folder != top {
                if !folder.pop() {
                    break;
                }
            }
        }
        drop(self.registration.take());
    }
}

/// A manifest with the [`FILES_KEY`] entry after its own keys.
#[derive(Serialize)]
struct WithFiles<'a, M: Serialize> {
    #[serde(flatten)]
    manifest: &'a M,
    files: &'a [String],
}

/// The outermost ancestor of `dir` (or `dir` itself) that does not exist yet: what
/// `create_dir_all(dir)` will create. `None` when `dir` exists.
pub(crate) fn outermost_missing(dir: &Path) -> Option<PathBuf> {
    let mut missing = None;
    for ancestor in dir.ancestors() {
        if ancestor.as_os_str().is_empty() || ancestor.exists() {
            break;
        }
        missing = Some(ancestor.to_path_buf());
    }
    missing
}

/// The names the folder's current manifest lists under [`FILES_KEY`] (empty without a manifest,
/// or for one from before the key existed).
fn previous_files(dir: &Path) -> Vec<String> {
    let Ok(text) = std::fs::read_to_string(dir.join(super::MANIFEST_FILE)) else {
        return Vec::new();
    };
    let Ok(value) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    value[FILES_KEY]
        .as_array()
        .map(|files| {
            files
                .iter()
                .filter_map(|f| f.as_str())
                // Only plain names in the folder: a manifest is data, never a path to delete elsewhere.
                .filter(|f| !f.is_empty() && Path::new(f).file_name() == Some(std::ffi::OsStr::new(f)))
                .map(str::to_owned)
                .collect()
        })
        .unwrap_or_default()
}

fn remove_if_present(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(path, e)),
        _ => Ok(()),
    }
}

/// Removes from `dir` what an earlier run wrote and this one did not: the `previous` manifest's
/// files, the contact sheet, and every `frame_NNNN.png`, unless `kept`.
fn remove_stale(dir: &Path, previous: &[String], kept: &HashSet<&str>) -> Result<()> {
    let mut stale: Vec<String> = previous
        .iter()
        .filter(|f| !kept.contains(f.as_str()))
        .cloned()
        .collect();
    if !kept.contains(super::CONTACT_SHEET_FILE) {
        stale.push(super::CONTACT_SHEET_FILE.to_owned());
    }
    let entries = std::fs::read_dir(dir).map_err(|e| Error::io(dir, e))?;
    for entry in entries.flatten() {
        if let Some(name) = entry.file_name().to_str()
            && frame_index(name).is_some()
            && !kept.contains(name)
        {
            stale.push(name.to_owned());
        }
    }
    for name in stale {
        let path = dir.join(&name);
        if path.is_file() {
            remove_if_present(&path)?;
        }
    }
    Ok(())
}

/// The process id in a name so3anim gives its temporary files and folders, `NAME.tmp-PID`,
/// `.so3anim-run-PID` or `.so3anim-write-probe-PID`; `None` for any other name.
pub fn leftover_pid(name: &str) -> Option<u32> {
    let digits = if let Some(rest) = name.strip_prefix(STAGING_PREFIX) {
        rest
    } else if let Some(rest) = name.strip_prefix(".so3anim-write-probe-") {
        rest
    } else {
        let (_, rest) = name.rsplit_once(".tmp-")?;
        rest
    };
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// Whether the process `pid` still runs (on Unix by `kill(pid, 0)`; elsewhere every process
/// counts as running, so nothing is swept).
pub fn process_runs(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(pid) = libc::pid_t::try_from(pid) else {
            return false;
        };
        // SAFETY: kill with signal 0 sends nothing; it only checks that the process exists.
        let result = unsafe { libc::kill(pid, 0) };
        result == 0 || std::io::Error::last_os_error().raw_os_error() == Some(libc::EPERM)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Removes from `dir` the temporary files and staging folders of so3anim processes that no longer
/// run (a run killed by SIGKILL, or by a crash, leaves them); returns how many. Those of running
/// processes, this one included, stay: they may be writing. (A process id reused by an unrelated
/// running process keeps its leftovers until it ends.)
pub fn sweep_dead_leftovers(dir: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(pid) = name.to_str().and_then(leftover_pid) else {
            continue;
        };
        if pid != std::process::id() && !process_runs(pid) {
            interrupt::remove_all(&entry.path());
            removed += 1;
        }
    }
    removed
}

/// An exclusive advisory lock on an animation folder (`flock` on the folder itself, so no lock
/// file is left behind), held while a run swaps in: two runs into one folder at once each swap
/// whole, one after the other. Where the folder cannot be locked, nothing is locked.
struct FolderLock(Option<std::fs::File>);

impl FolderLock {
    fn acquire(dir: &Path) -> FolderLock {
        #[cfg(unix)]
        {
            let file = std::fs::File::open(dir).ok().filter(|f| f.lock().is_ok());
            FolderLock(file)
        }
        #[cfg(not(unix))]
        {
            let _ = dir;
            FolderLock(None)
        }
    }
}

impl Drop for FolderLock {
    fn drop(&mut self) {
        if let Some(file) = &self.0 {
            let _ = file.unlock();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn leftover_names_give_their_process_id() {
        assert_eq!(leftover_pid("frame_0003.png.tmp-4242"), Some(4242));
        assert_eq!(leftover_pid("manifest.json.tmp-7"), Some(7));
        assert_eq!(leftover_pid(".so3anim-run-123"), Some(123));
        assert_eq!(leftover_pid(".so3anim-write-probe-99"), Some(99));
        for other in [
            "frame_0003.png",
            "notes.tmp-",
            "a.tmp-12x",
            ".so3anim-run-",
            "manifest.json",
        ] {
            assert_eq!(leftover_pid(other), None, "{other}");
        }
    }

    #[test]
    fn this_process_runs_and_an_unused_pid_does_not() {
        assert!(process_runs(std::process::id()));
        // Linux's pid_max is at most 2^22; this one is never in use.
        #[cfg(unix)]
        assert!(!process_runs(4_194_304 + 17));
    }
}
