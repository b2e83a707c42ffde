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

/// The most elements (2²⁸, 2 GiB of f64) an analysis allocates for one array sized by a
/// count the caller gives (samples per revolution, points, samples per mesh): a mistyped
/// count is refused naming it, instead of aborting on a failed allocation or being killed
/// for memory (measured before this bound: `order --max-order 1e12` aborted on a
/// 844 TB allocation, `tsa --samples-per-rev 1000000000` was killed).
pub const MAX_ELEMENTS: usize = 1 << 28;

/// `Ok` when `n` elements (of `what`, computed in f64 so that it cannot overflow) fit in
/// [`MAX_ELEMENTS`].
///
/// # Errors
/// [`Error::InvalidParameter`] naming `name`, saying how many elements it would make.
///
/// ```
/// use gearscope::error::{check_elements, MAX_ELEMENTS};
/// assert!(check_elements("points", 1e6, "the frequency grid").is_ok());
/// let e = check_elements("points", 1e12, "the frequency grid").unwrap_err().to_string();
/// assert!(e.contains("points") && e.contains("1e12"), "{e}");
/// assert!(check_elements("points", f64::NAN, "the grid").is_err());
/// # let _ = MAX_ELEMENTS;
/// ```
pub fn check_elements(name: &str, n: f64, what: &str) -> Result<()> {
    if n.is_finite() && n >= 0.0 && n <= MAX_ELEMENTS as f64 {
        return Ok(());
    }
    Err(Error::invalid(
        name,
        format!(
            "would make {what} of {n:e} elements; at most 2^28 ({MAX_ELEMENTS}) are allocated \
             for one array"
        ),
    ))
}
