//! Peer programs run beside a benchmark in the same run (`so3anim bench ... --peer PYTHON`): run a
//! peer script, read the figure it prints.

use crate::{Error, Result};
use std::path::Path;

/// Runs `python script args...` and returns its stdout; a peer that cannot start or fails is an
/// [`Error::Environment`] pointing at `../shared/peers/setup.sh`.
pub fn run_script(python: &Path, script: &Path, args: &[String]) -> Result<String> {
    let out = std::process::Command::new(python)
        .arg(script)
        .args(args)
        .output()
        .map_err(|e| Error::env(format!("cannot run the peer {}: {e}", python.display())))?;
    if !out.status.success() {
        return Err(Error::env(format!(
            "the peer {} failed: {}; make its venv with ../shared/peers/setup.sh",
            script.display(),
            String::from_utf8_lossy(&out.stderr).lines().last().unwrap_or("")
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// The number printed just before `unit` on the last line that has one: "... 15500 us/solve, ..."
/// gives 15500 for unit "us/solve", "... = 3.2 fps" gives 3.2 for "fps".
pub fn number_before(stdout: &str, unit: &str) -> Option<f64> {
    stdout.lines().rev().find_map(|line| {
        let words: Vec<&str> = line.split_whitespace().collect();
        words.windows(2).rev().find_map(|w| {
            let is_unit = w[1].trim_end_matches([',', ';', '.', ')']) == unit;
            if is_unit { w[0].parse::<f64>().ok() } else { None }
        })
    })
}

/// [`run_script`], then [`number_before`] `unit`; a peer that prints no such number is an
/// [`Error::Environment`] quoting what it printed.
pub fn measure(python: &Path, script: &Path, args: &[String], unit: &str) -> Result<f64> {
    let stdout = run_script(python, script, args)?;
    number_before(&stdout, unit).ok_or_else(|| {
        Error::env(format!(
            "the peer {} printed no 'N {unit}' figure: {}",
            script.display(),
            stdout.trim()
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_number_before_the_unit() {
        let ikpy = "ikpy: 200 solves, 15512 us/solve, success 200/200 (err<1e-3)\n";
        assert_eq!(number_before(ikpy, "us/solve"), Some(15512.0));
        assert_eq!(
            number_before("warm up\nmatplotlib: 30 frames = 3.25 fps\n", "fps"),
            Some(3.25)
        );
        assert_eq!(number_before("no figure here", "fps"), None);
    }
}
