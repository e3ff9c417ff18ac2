//! The crate's error: bad input named by file, line and column or by key path.

use rover_scenarios::ScenarioError;

/// Why a calibration was refused or failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CalibrateError {
    /// A data file could not be read.
    #[error("{file}: cannot read the file: {source}")]
    Read {
        /// The file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A data file has no header or no data rows.
    #[error("{file}: {message}")]
    Empty {
        /// The file.
        file: String,
        /// What is missing.
        message: String,
    },
    /// A required column is not in the header.
    #[error("{file}: missing required column `{column}` (the header has: {header})")]
    MissingColumn {
        /// The file.
        file: String,
        /// The column.
        column: String,
        /// The header's columns, comma separated.
        header: String,
    },
    /// A value that is not a finite number, or breaks the column's rule.
    #[error("{file}: line {line}, column `{column}`: {message}")]
    Value {
        /// The file.
        file: String,
        /// Line in the file, from 1 (comments and the header counted).
        line: usize,
        /// The column's name.
        column: String,
        /// What is wrong, with the text found.
        message: String,
    },
    /// A command-line argument or a key path that cannot be used.
    #[error("{what}: {message}")]
    Invalid {
        /// The option or key path at fault.
        what: String,
        /// Why.
        message: String,
    },
    /// A scenario error (loading, building or writing it).
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
}

impl CalibrateError {
    /// Whether the error is the input's (exit code 2: nothing was run or written) rather
    /// than a failure while writing.
    #[must_use]
    pub fn is_input_error(&self) -> bool {
        match self {
            Self::Scenario(e) => e.is_input_error(),
            _ => true,
        }
    }

    pub(crate) fn invalid(what: impl Into<String>, message: impl Into<String>) -> Self {
        Self::Invalid { what: what.into(), message: message.into() }
    }
}
