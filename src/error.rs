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

    /// An IO failure on `path`, phrased as an environment error with the path in it.
    pub fn io(path: &std::path::Path, err: std::io::Error) -> Self {
        Error::Environment(format!("cannot write or read {}: {err}", path.display()))
    }
}

/// The crate's result type.
pub type Result<T, E = Error> = std::result::Result<T, E>;
