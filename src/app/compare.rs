//! `so3anim compare`: reads two images, compares them under the job's tolerance, writes the diff
//! image when asked, prints the report on stdout and turns the verdict into the exit code (0
//! within tolerance, 1 outside it via [`Error::CheckFailed`], 2 for an unreadable input via
//! [`Error::Input`]).

use crate::cli::compare::CompareJob;
use crate::output::compare::{Comparison, compare_files};
use crate::{Error, Result};
use std::io::Write;

/// The report printed on stdout: the two paths, the comparison ([`Comparison`]'s report: verdict,
/// sizes, every measure next to its limit) and where the diff image went.
pub fn report(job: &CompareJob, comparison: &Comparison) -> String {
    let mut text = format!(
        "expected: {}\nactual:   {}\n{comparison}",
        job.expected.display(),
        job.actual.display()
    );
    if let Some(diff) = &job.diff {
        text.push_str(&format!(
            "  diff image (expected | difference | actual): {}\n",
            diff.display()
        ));
    }
    text
}

/// Runs the comparison; see the module docs for the exit codes.
pub fn run(job: &CompareJob) -> Result<()> {
    let comparison = compare_files(&job.expected, &job.actual, job.diff.as_deref(), &job.tolerance)?;
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(report(job, &comparison).as_bytes())
        .and_then(|()| stdout.flush())
        .map_err(|e| Error::env(format!("cannot write the report to stdout: {e}")))?;
    if comparison.passed() {
        Ok(())
    } else {
        Err(Error::CheckFailed(format!(
            "{} and {} differ beyond the tolerance: {}",
            job.expected.display(),
            job.actual.display(),
            comparison.failures().join("; ")
        )))
    }
}
