//! The crate's error type: bad input is an [`Error`]; a solver that ran but could not
//! succeed reports a status inside `Ok` instead.

use std::path::PathBuf;

/// Everything that can be wrong with the input handed to arkad.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A vector or matrix argument has the wrong size.
    #[error("{what}: expected {expected} values, got {got}")]
    Dimension {
        /// Which argument.
        what: String,
        /// The size the model requires.
        expected: usize,
        /// The size that was given.
        got: usize,
    },
    /// A numeric argument is NaN, infinite or out of its domain.
    #[error("invalid {what}: {why}")]
    InvalidArgument {
        /// Which argument.
        what: String,
        /// Why it is rejected.
        why: String,
    },
    /// A file could not be read.
    #[error("{}: {message}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's message.
        message: String,
    },
    /// A robot description (URDF, TOML) is malformed.
    #[error("{source_name}{}: {message}", line.map(|l| format!(":{l}")).unwrap_or_default())]
    Parse {
        /// The file name, or a description such as `<built-in panda>`.
        source_name: String,
        /// The 1-based line of the offending element, when known.
        line: Option<usize>,
        /// What is wrong, naming the element.
        message: String,
    },
    /// A CSV table (a measurement log, a reference trajectory, calibration data) is malformed:
    /// `file:line:column: message`, the column being the 1-based field number, left out when
    /// the fault is the whole line (a header without a required column, a short row).
    #[error("{source_name}:{line}{}: {message}", column.map(|c| format!(":{c}")).unwrap_or_default())]
    Csv {
        /// The file name, or a description such as `<request body>`.
        source_name: String,
        /// The 1-based line.
        line: usize,
        /// The 1-based field, when one is at fault.
        column: Option<usize>,
        /// What is wrong, naming the column.
        message: String,
    },
    /// The model is inconsistent (for instance a joint whose parent link does not exist).
    #[error("invalid model: {0}")]
    Model(String),
    /// The input lies at a singularity of the requested operation: a representation
    /// singularity of Euler angles, or a rank-deficient matrix that would have to be inverted.
    #[error("singular {what}: {why}")]
    Singular {
        /// What is singular.
        what: String,
        /// Where, and by which measure.
        why: String,
    },
    /// The input is well formed but no motion meets it: the bound that fails and by how much
    /// (a trajectory whose duration is too short for its limits, a displacement too short for
    /// its boundary velocities, …).
    #[error("infeasible ({bound}): {why}")]
    Infeasible {
        /// The bound that fails, e.g. "acceleration" or "duration".
        bound: String,
        /// The values involved.
        why: String,
    },
    /// A robot, frame or joint name that does not exist.
    #[error("unknown {kind} '{name}'{}", if candidates.is_empty() { String::new() } else { format!(" (candidates: {})", candidates.join(", ")) })]
    UnknownName {
        /// What was looked up: "robot", "frame", "joint".
        kind: &'static str,
        /// The name that was given.
        name: String,
        /// Names that exist.
        candidates: Vec<String>,
    },
}

/// `Result` with the crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

impl Error {
    /// Shorthand for [`Error::Infeasible`].
    pub fn infeasible(bound: impl Into<String>, why: impl Into<String>) -> Self {
        Error::Infeasible {
            bound: bound.into(),
            why: why.into(),
        }
    }

    /// Shorthand for [`Error::InvalidArgument`].
    pub fn invalid(what: impl Into<String>, why: impl Into<String>) -> Self {
        Error::InvalidArgument {
            what: what.into(),
            why: why.into(),
        }
    }
}

/// Checks that a slice has the expected length.
pub(crate) fn check_len(what: &str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::Dimension {
            what: what.to_string(),
            expected,
            got,
        })
    }
}

/// Checks that every value is finite.
pub(crate) fn check_finite(what: &str, values: &[f64]) -> Result<()> {
    match values.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::invalid(
            what,
            format!("element {i} is {} (must be finite)", values[i]),
        )),
    }
}
