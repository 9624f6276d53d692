//! Errors of reading and writing the toolchain's files, with the place in the file.

use std::path::PathBuf;

use thiserror::Error;

/// A place in a file (1-based line and column).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1.
    pub col: usize,
}

impl std::fmt::Display for Position {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.line, self.col)
    }
}

/// Errors of reading, checking and writing design, plant and controller files.
#[derive(Debug, Error)]
pub enum FormatError {
    /// A file could not be read or written.
    #[error("{}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid RON for its format, or a field is unknown, missing or mistyped.
    #[error("{}:{position}: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Where.
        position: Position,
        /// What is wrong.
        message: String,
    },
    /// A matrix does not have the shape its role requires.
    #[error("{0}")]
    Shape(Box<ShapeMismatch>),
    /// A value is out of its allowed range.
    #[error("{}{}: field `{field}`: {message}", path.display(), position.map(|p| format!(":{p}")).unwrap_or_default())]
    Invalid {
        /// The file.
        path: PathBuf,
        /// Where the field starts, when it can be found.
        position: Option<Position>,
        /// The field.
        field: String,
        /// What is wrong and what to do.
        message: String,
    },
    /// A controller file written in another format version (by another build of the
    /// toolchain).
    #[error(
        "{}: controller file format {found:?} is not {expected:?}: re-synthesise the controller with this toolchain (`cargo xtask synth DESIGN.ron`; `cargo xtask evaluate` does it by itself)",
        path.display()
    )]
    OutdatedFormat {
        /// The file.
        path: PathBuf,
        /// The format tag it has.
        found: String,
        /// The format tag this build reads.
        expected: &'static str,
    },
}

/// A matrix whose shape does not fit its role in a design file.
#[derive(Debug)]
pub struct ShapeMismatch {
    /// The file.
    pub path: PathBuf,
    /// Where the field starts, when it can be found.
    pub position: Option<Position>,
    /// The field (e.g. `plant.b`).
    pub field: String,
    /// The matrix name (e.g. `B`).
    pub matrix: &'static str,
    /// Expected (rows, columns).
    pub expected: (usize, usize),
    /// Found (rows, columns).
    pub found: (usize, usize),
    /// What sets the expected shape.
    pub hint: &'static str,
}

impl std::fmt::Display for ShapeMismatch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.path.display())?;
        if let Some(p) = self.position {
            write!(f, ":{p}")?;
        }
        write!(
            f,
            ": field `{}`: matrix {} is {}×{}, expected {}×{} ({})",
            self.field, self.matrix, self.found.0, self.found.1, self.expected.0, self.expected.1, self.hint
        )
    }
}

/// [`FormatError::Io`] for `path`, for `map_err`.
pub(crate) fn io(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> FormatError {
    let path = path.into();
    move |source| FormatError::Io { path, source }
}

/// An error and its causes as one line, `outer: cause: …`, for a message that must carry
/// another error as text (the command line prints chains itself with `{:#}`).
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        text.push_str(": ");
        text.push_str(&c.to_string());
        cause = c.source();
    }
    text
}
