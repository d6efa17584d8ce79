//! The one error type of the crate, and the exit code each kind maps to.

/// What went wrong, in words a user can act on.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input: a malformed argument, an impossible parameter, an unreadable file. Exit code 2.
    #[error("{0}")]
    Input(String),
    /// The environment cannot do the job: no GPU adapter, an output folder that cannot be
    /// written. Exit code 2.
    #[error("{0}")]
    Environment(String),
    /// A comparison or check ran and failed (for example images outside tolerance). Exit code 1.
    #[error("{0}")]
    CheckFailed(String),
}

impl Error {
    /// The process exit code: 1 for a failed check, 2 for bad input or environment.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::CheckFailed(_) => 1,
            Error::Input(_) | Error::Environment(_) => 2,
        }
    }

    /// Shorthand for [`Error::Input`].
    pub fn input(msg: impl Into<String>) -> Self {
        Error::Input(msg.into())
    }

    /// Shorthand for [`Error::Environment`].
    pub fn env(msg: impl Into<String>) -> Self {
        Error::Environment(msg.into())
    }

    /// An IO failure on `path`, phrased as an environment error with the path in it (and, for a
    /// full disk, what to do: [`full_disk_advice`]).
    pub fn io(path: &std::path::Path, err: std::io::Error) -> Self {
        Error::Environment(format!(
            "cannot write or read {}: {err}{}",
            path.display(),
            full_disk_advice(&err)
        ))
    }
}

/// What a message about the IO failure `err` adds: for a full disk, that it is full and what to
/// do (an animation folder keeps its previous run then); nothing otherwise.
pub fn full_disk_advice(err: &std::io::Error) -> &'static str {
    if err.kind() == std::io::ErrorKind::StorageFull {
        "; the disk is full: free some space or write elsewhere with --out (the folder keeps what it held)"
    } else {
        ""
    }
}

/// The crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// A number as a message quotes it: the shortest digits that read back as `v`, in scientific
/// notation outside 1e-4 <= |v| < 1e16, so that 1e300 reads "1e300" and not 301 digits.
pub fn quote_number(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// A vector as a message quotes it: `[x, y, z]` with every component as [`quote_number`]
/// (nalgebra's own formatting prints a column vector as `[[x, y, z]]`).
pub fn quote_vector<'a>(components: impl IntoIterator<Item = &'a f64>) -> String {
    let parts: Vec<String> = components.into_iter().map(|&c| quote_number(c)).collect();
    format!("[{}]", parts.join(", "))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_numbers_are_short_and_read_back_exactly() {
        for (v, text) in [
            (0.0, "0"),
            (1.0, "1"),
            (-0.25, "-0.25"),
            (1e300, "1e300"),
            (-2.5e-300, "-2.5e-300"),
            (1e16, "1e16"),
            (123456.0, "123456"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(quote_number(v), text);
            if v.is_finite() {
                assert_eq!(text.parse::<f64>().unwrap(), v);
            }
        }
        let v = nalgebra::Vector3::new(0.0, 1e200, -0.5);
        assert_eq!(quote_vector(v.iter()), "[0, 1e200, -0.5]");
    }
}
