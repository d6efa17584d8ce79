//! The golden-image harness, for so3anim's own tests and for users' tests of their images.
//!
//! A reference `GOLDEN_DIR/NAME.png` is compared with an image just made, under a stated
//! [`Tolerance`]. Next to each reference, `GOLDEN_DIR/NAME.adapter.txt` records the GPU adapter and
//! driver that made it (one file per reference, so tests running in parallel never race on a shared
//! record).
//!
//! - Reference present: compared. On failure `OUT_DIR/NAME.actual.png` and `OUT_DIR/NAME.diff.png`
//!   (expected | difference | actual) are written and the error carries the full report.
//! - Reference missing: fails, saying how to create it (`UPDATE_GOLDEN=1 cargo test ...`).
//! - `UPDATE_GOLDEN=1`: the reference and its adapter record are (re)written instead.
//!
//! Adapters: the record's first line names the adapter (the rest is driver detail). When it differs
//! from the adapter in use, every message says so, so that a failure can be told apart from a
//! regression. Which tolerance to apply on another adapter is the caller's policy (so3anim's own
//! tests apply a coarser one there, see tests/golden_images/support.rs).

use super::compare::{Comparison, Tolerance, compare, diff_image};
use super::png::{PngSettings, read_rgba, write_png_atomic, write_png_atomic_with};
use super::write_atomic;
use crate::{Error, Result};
use image::RgbaImage;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The environment variable that switches the harness to rewriting references.
pub const UPDATE_ENV: &str = "UPDATE_GOLDEN";

/// Whether a golden check compares against the reference or rewrites it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GoldenMode {
    Compare,
    Update,
}

impl GoldenMode {
    /// [`GoldenMode::Update`] when `UPDATE_GOLDEN` is set to anything but empty, `0` or `false`.
    pub fn from_env() -> Self {
        match std::env::var(UPDATE_ENV) {
            Ok(v) if !v.is_empty() && v != "0" && !v.eq_ignore_ascii_case("false") => GoldenMode::Update,
            _ => GoldenMode::Compare,
        }
    }
}

/// What a golden check did when it did not fail.
#[derive(Clone, Debug, PartialEq)]
pub enum GoldenOutcome {
    /// The image matched its reference. `adapter_note` is set when the reference was recorded on
    /// another adapter (the match then holds across adapters).
    Matched {
        comparison: Comparison,
        adapter_note: Option<String>,
    },
    /// The reference (and its adapter record) were written.
    Updated { reference: PathBuf },
}

/// The project's reference folder, `tests/golden/` of this crate.
pub fn default_golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests").join("golden")
}

/// Where the project's failed golden checks write their `*.actual.png` and `*.diff.png`:
/// `out/golden/` of this crate.
pub fn default_out_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("out").join("golden")
}

/// The reference image of `name`.
pub fn reference_path(golden_dir: &Path, name: &str) -> PathBuf {
    golden_dir.join(format!("{name}.png"))
}

/// The adapter record of `name`'s reference.
pub fn adapter_record_path(golden_dir: &Path, name: &str) -> PathBuf {
    golden_dir.join(format!("{name}.adapter.txt"))
}

/// A name must be a plain file stem: letters, digits, `_`, `-`, `.`; not empty, not starting with `.`.
fn check_name(name: &str) -> Result<()> {
    let ok = !name.is_empty()
        && !name.starts_with('.')
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.'));
    if ok {
        Ok(())
    } else {
        Err(Error::input(format!(
            "golden image name {name:?} must be a plain file stem of letters, digits, '_', '-' or '.'"
        )))
    }
}

/// The adapter recorded for a reference, if any (the first line of its record, trimmed).
pub fn recorded_adapter(golden_dir: &Path, name: &str) -> Option<String> {
    let text = std::fs::read_to_string(adapter_record_path(golden_dir, name)).ok()?;
    text.lines()
        .next()
        .map(|l| l.trim().to_string())
        .filter(|l| !l.is_empty())
}

/// A sentence on the adapters when the recorded one (the first line of the record) differs from
/// the current one (the first line of `current`), or is unknown.
fn adapter_note(recorded: Option<&str>, current: &str) -> Option<String> {
    let current = current.lines().next().unwrap_or("").trim();
    match recorded {
        Some(r) if r == current => None,
        Some(r) => Some(format!(
            "note: the reference was made on adapter \"{r}\" but this run uses \"{current}\"; a \
             failure may come from the adapter rather than from the code"
        )),
        None => Some(format!(
            "note: no adapter is recorded for the reference; this run uses \"{current}\""
        )),
    }
}

/// Checks `actual` against the reference `golden_dir/NAME.png` under `tol`, in the mode that
/// `UPDATE_GOLDEN` selects ([`GoldenMode::from_env`]); see [`check_golden_in`].
pub fn check_golden(
    name: &str,
    actual: &RgbaImage,
    tol: &Tolerance,
    golden_dir: &Path,
    out_dir: &Path,
    adapter_description: &str,
) -> Result<()> {
    let outcome = check_golden_in(
        GoldenMode::from_env(),
        name,
        actual,
        tol,
        golden_dir,
        out_dir,
        adapter_description,
    )?;
    match outcome {
        GoldenOutcome::Matched {
            adapter_note: Some(note),
            ..
        } => eprintln!("golden {name}: matched; {note}"),
        GoldenOutcome::Updated { reference } => {
            eprintln!(
                "golden {name}: wrote reference {} ({UPDATE_ENV} is set)",
                reference.display()
            )
        }
        GoldenOutcome::Matched { .. } => {}
    }
    Ok(())
}

/// The golden check with an explicit mode:
/// - [`GoldenMode::Update`]: writes the reference (with [`PngSettings::SMALLEST`]) and
///   `NAME.adapter.txt` (containing `adapter_description`), removes stale
///   `OUT_DIR/NAME.{actual,diff}.png`.
/// - [`GoldenMode::Compare`]: a missing reference is [`Error::CheckFailed`] that says how to make
///   it (and `OUT_DIR/NAME.actual.png` is written to look at); an unreadable one is
///   [`Error::Input`]; a comparison outside `tol` writes `OUT_DIR/NAME.actual.png` and
///   `OUT_DIR/NAME.diff.png` and is [`Error::CheckFailed`] with the report, the file paths and,
///   when the adapters differ, a note saying so.
pub fn check_golden_in(
    mode: GoldenMode,
    name: &str,
    actual: &RgbaImage,
    tol: &Tolerance,
    golden_dir: &Path,
    out_dir: &Path,
    adapter_description: &str,
) -> Result<GoldenOutcome> {
    check_name(name)?;
    tol.validate()?;
    let reference = reference_path(golden_dir, name);
    let actual_out = out_dir.join(format!("{name}.actual.png"));
    let diff_out = out_dir.join(format!("{name}.diff.png"));

    if mode == GoldenMode::Update {
        super::ensure_writable_dir(golden_dir)?;
        write_png_atomic_with(&reference, actual, PngSettings::SMALLEST)?;
        let record = adapter_record_path(golden_dir, name);
        write_atomic(&record, |w| {
            writeln!(w, "{}", adapter_description.trim()).map_err(|e| Error::io(&record, e))
        })?;
        let _ = std::fs::remove_file(&actual_out);
        let _ = std::fs::remove_file(&diff_out);
        return Ok(GoldenOutcome::Updated { reference });
    }

    if !reference.exists() {
        super::ensure_writable_dir(out_dir)?;
        write_png_atomic(&actual_out, actual)?;
        return Err(Error::CheckFailed(format!(
            "golden image {name}: the reference {} does not exist. Look at this run's image {} and, if \
             it is right, create the reference with `{UPDATE_ENV}=1 cargo test ...` (the same test \
             command with {UPDATE_ENV}=1 in front), then commit it with its {name}.adapter.txt",
            reference.display(),
            actual_out.display()
        )));
    }
    let expected = read_rgba(&reference)?;
    let recorded = recorded_adapter(golden_dir, name);
    let note = adapter_note(recorded.as_deref(), adapter_description);
    let comparison = compare(&expected, actual, tol);
    if comparison.passed() {
        let _ = std::fs::remove_file(&actual_out);
        let _ = std::fs::remove_file(&diff_out);
        return Ok(GoldenOutcome::Matched {
            comparison,
            adapter_note: note,
        });
    }
    super::ensure_writable_dir(out_dir)?;
    write_png_atomic(&actual_out, actual)?;
    write_png_atomic(&diff_out, &diff_image(&expected, actual, tol))?;
    let mut msg = format!(
        "golden image {name} differs from its reference {}\n{comparison}  actual image: {}\n  diff \
         image (expected | difference | actual): {}\n",
        reference.display(),
        actual_out.display(),
        diff_out.display()
    );
    if let Some(note) = note {
        msg.push_str(&format!("  {note}\n"));
    }
    msg.push_str(&format!(
        "  if the change is intended, rewrite the reference with `{UPDATE_ENV}=1 cargo test ...`"
    ));
    Err(Error::CheckFailed(msg))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_must_be_plain_stems() {
        assert!(check_name("interp_320x180").is_ok());
        assert!(check_name("plot.v2-a").is_ok());
        for bad in ["", "../escape", "a/b", ".hidden", "sp ace"] {
            assert_eq!(check_name(bad).unwrap_err().exit_code(), 2, "{bad:?}");
        }
    }

    #[test]
    fn adapter_notes_only_when_adapters_differ() {
        assert_eq!(
            adapter_note(Some("llvmpipe (LLVM 19)"), "llvmpipe (LLVM 19)\n"),
            None
        );
        // Only the first lines are compared: the rest of a record is driver detail.
        assert_eq!(
            adapter_note(
                Some("Vulkan: llvmpipe"),
                "Vulkan: llvmpipe\ndriver: Mesa 25\nmsaa: 4\n"
            ),
            None
        );
        let note = adapter_note(Some("llvmpipe"), "NVIDIA H100").unwrap();
        assert!(
            note.contains("\"llvmpipe\"") && note.contains("\"NVIDIA H100\""),
            "{note}"
        );
        assert!(
            adapter_note(None, "x")
                .unwrap()
                .contains("no adapter is recorded")
        );
    }
}
