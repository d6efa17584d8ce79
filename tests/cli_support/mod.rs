//! What the tests that run the binary share: the command with the environment it needs, scratch
//! folders, the manifest a run wrote, and the check that a run was refused with exit 2 and a
//! message that says what was wrong (no panic).

#![allow(dead_code)] // each test binary that includes this module uses a part of it

use std::collections::BTreeMap;
use std::fmt::Debug;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

/// `so3anim ARGS` as a command, not yet run: `XDG_RUNTIME_DIR` is set to the temporary folder so
/// that Mesa's loaders stay quiet on a headless machine; callers may add more environment.
pub fn command(args: &[&str]) -> Command {
    let mut command = Command::new(env!("CARGO_BIN_EXE_so3anim"));
    command.args(args).env("XDG_RUNTIME_DIR", std::env::temp_dir());
    command
}

/// Runs `so3anim ARGS` and returns what it printed and its exit status, whatever that is.
pub fn so3anim(args: &[&str]) -> Output {
    command(args).output().expect("the binary runs")
}

/// Runs `so3anim ARGS`, failing the test (with the run's stderr) unless it exits 0.
pub fn run_ok(args: &[&str]) -> Output {
    let out = so3anim(args);
    assert!(out.status.success(), "{args:?} failed: {}", text(&out.stderr));
    out
}

/// Bytes a run printed, as text (invalid UTF-8 replaced).
pub fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A scratch folder `so3anim-test-NAME-PID` in the temporary folder, removed if a previous run
/// left it and not created (so that a test can check what a run creates).
///
/// All the tests of a binary share its process id and run in parallel, so NAME must belong to one
/// test: a second test asking for the same NAME fails here, naming both, instead of the two
/// racing on one folder. (Tests are told apart by libtest's thread names; a test may ask for its
/// own NAME again.)
pub fn scratch(name: &str) -> PathBuf {
    claim_scratch_name(name);
    let dir = std::env::temp_dir().join(format!("so3anim-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Records that the running test uses scratch folder `name`; panics if another test already does.
fn claim_scratch_name(name: &str) {
    static OWNERS: Mutex<BTreeMap<String, String>> = Mutex::new(BTreeMap::new());
    let test = std::thread::current().name().unwrap_or("main").to_owned();
    let mut owners = OWNERS.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let owner = owners.entry(name.to_owned()).or_insert_with(|| test.clone());
    assert!(
        *owner == test,
        "scratch folder name {name:?} is used by both {owner} and {test}: give each test its own"
    );
}

/// [`scratch`], created empty.
pub fn fresh_dir(name: &str) -> PathBuf {
    let dir = scratch(name);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `manifest.json` a run wrote into `dir`, parsed.
pub fn manifest(dir: &Path) -> serde_json::Value {
    serde_json::from_slice(&std::fs::read(dir.join("manifest.json")).expect("manifest written"))
        .expect("valid JSON")
}

/// Checks that the run `out` of `what` was refused: exit code 2, `expect` in the message on
/// stderr, and no panic or internal error. Returns the message.
pub fn assert_refused(out: &Output, what: &impl Debug, expect: &str) -> String {
    let stderr = text(&out.stderr);
    assert_eq!(
        out.status.code(),
        Some(2),
        "{what:?} should exit 2; stderr: {stderr}"
    );
    assert!(
        stderr.contains(expect),
        "{what:?}: message {stderr:?} lacks {expect:?}"
    );
    assert!(
        !stderr.contains("panicked") && !stderr.contains("internal error"),
        "{stderr}"
    );
    stderr
}

/// Runs `so3anim ARGS --out DIR --data-only` (DIR the scratch folder `name`) that must be refused
/// ([`assert_refused`]) without writing a manifest. Returns the message.
pub fn refused_data_only(name: &str, args: &[&str], expect: &str) -> String {
    let dir = scratch(name);
    let d = dir.to_string_lossy().into_owned();
    let mut full = args.to_vec();
    full.extend(["--out", &d, "--data-only"]);
    let stderr = assert_refused(&so3anim(&full), &full, expect);
    assert!(
        !dir.join("manifest.json").exists(),
        "{full:?} left a manifest behind"
    );
    stderr
}
