//! What an interrupted run leaves behind: nothing of its own.
//!
//! A run renders into a staging folder ([`super::folder`]) that is registered here while it
//! exists. [`install`] (called once by the `so3anim` binary) starts a thread that waits for
//! SIGINT (Ctrl-C) or SIGTERM; on one it removes every registered path and exits with 128 + the
//! signal number (130, 143: the shell's convention for a process ended by a signal). The folder
//! swap, which moves a finished run into place, holds [`hold`] from its first change to its last,
//! so the handler waits for it: an interrupted run leaves its folder holding either the previous
//! run or the new one, whole.
//!
//! SIGKILL cannot be caught, and a crash of the machine stops everything: what such a run leaves
//! (its staging folder, a `NAME.tmp-PID` file) is swept by the next run into the same folder
//! ([`super::folder::sweep_dead_leftovers`]). Without [`install`] (the library, the tests) a
//! signal ends the process with the default action and the same sweep applies.
//!
//! The signals are caught with `signal-hook` (a small, well-kept crate: its registry and
//! `libc`), chosen over `ctrlc` for fewer dependencies (`ctrlc` pulls in `nix`); on targets other
//! than Unix [`install`] does nothing.

use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard};

/// The paths to remove on an interrupt: the staging folders of the runs in progress.
static PENDING: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Locks the registry, carrying on after a panic elsewhere (the list stays meaningful).
fn pending() -> MutexGuard<'static, Vec<PathBuf>> {
    PENDING.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A path removed on an interrupt for as long as this lives.
#[derive(Debug)]
pub struct Registration {
    path: PathBuf,
}

/// Registers `path` (a file or a folder) for removal on SIGINT or SIGTERM until the
/// [`Registration`] is dropped.
pub fn register(path: &Path) -> Registration {
    pending().push(path.to_path_buf());
    Registration {
        path: path.to_path_buf(),
    }
}

impl Drop for Registration {
    fn drop(&mut self) {
        let mut list = pending();
        if let Some(i) = list.iter().position(|p| *p == self.path) {
            list.swap_remove(i);
        }
    }
}

/// Holds off the interrupt handler while the guard lives: for a change to an animation folder that
/// must not be cut in half (the swap of a finished run into place). Do not drop a
/// [`Registration`] while holding it (both take the same lock).
pub fn hold() -> impl Drop {
    pending()
}

/// Removes `path`, a file or a folder with everything in it, trying a few times: threads of the
/// process may still be creating files in it while it goes.
pub fn remove_all(path: &Path) {
    for _ in 0..5 {
        let removed = if path.is_dir() {
            std::fs::remove_dir_all(path)
        } else {
            std::fs::remove_file(path)
        };
        if removed.is_ok() || !path.exists() {
            return;
        }
    }
}

/// Starts the thread that turns SIGINT and SIGTERM into the cleanup above and an exit with
/// 128 + the signal. Call it once, early, from a binary; an error (the signals cannot be
/// registered) is reported and the process goes on without the cleanup.
pub fn install() -> crate::Result<()> {
    #[cfg(unix)]
    {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])
            .map_err(|e| crate::Error::env(format!("cannot catch SIGINT and SIGTERM: {e}")))?;
        std::thread::Builder::new()
            .name("so3anim-signals".into())
            .spawn(move || {
                if let Some(signal) = signals.forever().next() {
                    // Waits here while a folder swap holds the lock.
                    let list = pending();
                    for path in list.iter() {
                        remove_all(path);
                    }
                    let name = if signal == SIGINT { "SIGINT" } else { "SIGTERM" };
                    eprintln!(
                        "\nso3anim: stopped by {name}; the unfinished run's files were removed and its \
                         folder holds what it held before"
                    );
                    std::process::exit(128 + signal);
                }
            })
            .map_err(|e| crate::Error::env(format!("cannot start the signal thread: {e}")))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registrations_come_and_go_with_their_guards() {
        let a = Path::new("/nonexistent/so3anim-a");
        let b = Path::new("/nonexistent/so3anim-b");
        let ra = register(a);
        let rb = register(b);
        assert!(pending().iter().any(|p| p == a) && pending().iter().any(|p| p == b));
        drop(ra);
        assert!(!pending().iter().any(|p| p == a) && pending().iter().any(|p| p == b));
        drop(rb);
        assert!(!pending().iter().any(|p| p == b));
    }
}
