//! The crate's one error type.
//!
//! Every fallible function in gearscope returns [`Result<T>`]. Each variant carries the
//! evidence a user needs to fix the input: the parameter's name, the file path, the sample
//! index. The command-line tool maps every variant to exit status 2 ("bad input"), except
//! [`Error::Internal`], which maps to 1.

use std::path::PathBuf;

/// Shorthand for `std::result::Result<T, gearscope::Error>`.
pub type Result<T> = std::result::Result<T, Error>;

/// Everything that can go wrong in gearscope.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A parameter is outside its valid range.
    #[error("invalid {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name as the user knows it (`fs`, `nperseg`, `--channel`, …).
        name: String,
        /// Why the value was rejected.
        reason: String,
    },

    /// A sample is NaN or infinite.
    #[error("sample {index} of `{channel}` is not finite ({value})")]
    NonFinite {
        /// Channel (or signal) name.
        channel: String,
        /// Zero-based sample index.
        index: usize,
        /// The offending value.
        value: f64,
    },

    /// The signal is shorter than the requested analysis needs.
    #[error("signal too short for {analysis}: needs at least {needed} samples, has {got}")]
    TooShort {
        /// What was requested (`welch`, `zoom spectrum`, …).
        analysis: String,
        /// Minimum number of samples.
        needed: usize,
        /// Number of samples available.
        got: usize,
    },

    /// Two lengths that must agree do not.
    #[error("length mismatch in {what}: expected {expected}, got {got}")]
    LengthMismatch {
        /// What was compared.
        what: String,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },

    /// A named thing (channel, preset, window, variable) does not exist.
    #[error("unknown {kind} `{name}` (known: {known})")]
    Unknown {
        /// The kind of thing looked up (`channel`, `preset`, …).
        kind: String,
        /// The name or index that was asked for.
        name: String,
        /// The names that do exist, comma-separated.
        known: String,
    },

    /// The sample rate is needed and no source gives it.
    #[error("{path}: sample rate unknown; give it with --fs HZ, or name a CSV time column with --time-column COLUMN")]
    MissingSampleRate {
        /// The file that carries no sample rate.
        path: PathBuf,
    },

    /// An operating-system I/O error on a file.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },

    /// A file could be opened but its contents are not valid for its format.
    #[error("{path}: {reason}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, with the line or record number where known.
        reason: String,
    },

    /// A numerical method failed (singular matrix, no convergence).
    #[error("{what}: {reason}")]
    Numerical {
        /// The method.
        what: String,
        /// What failed.
        reason: String,
    },

    /// A bug in gearscope: an invariant the code relies on did not hold.
    #[error("internal error: {0}")]
    Internal(String),
}

impl Error {
    /// Builds [`Error::InvalidParameter`].
    pub fn invalid(name: impl Into<String>, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name: name.into(),
            reason: reason.into(),
        }
    }

    /// Builds [`Error::Format`].
    pub fn format(path: impl Into<PathBuf>, reason: impl Into<String>) -> Self {
        Error::Format {
            path: path.into(),
            reason: reason.into(),
        }
    }

    /// Builds [`Error::Io`].
    pub fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.into(),
            source,
        }
    }

    /// True for errors caused by the input (exit status 2); false for internal errors (1).
    pub fn is_user_error(&self) -> bool {
        !matches!(self, Error::Internal(_))
    }
}
