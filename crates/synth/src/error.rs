//! Errors of reading designs, synthesising and writing controller files.

use std::path::PathBuf;

use thiserror::Error;

use crate::hinf::HinfError;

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

/// Errors of the synthesis crate.
#[derive(Debug, Error)]
pub enum SynthError {
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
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
    /// The MB-PD design rules or the physical data are invalid.
    #[error("{}: MB-PD design: {source}", path.display())]
    MbPd {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::mbpd::MbPdError,
    },
    /// The MB-PD/H∞ generalized plant cannot be built (weights, sizes).
    #[error("{}: MB-PD/H∞ design: {source}", path.display())]
    MbPdHinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::mbpd_hinf::MbPdHinfError,
    },
    /// H∞ synthesis failed.
    #[error("{}: H∞ synthesis failed: {source}", path.display())]
    Hinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: HinfError,
    },
    /// Polytopic (LMI) synthesis failed.
    #[error("{}: polytopic H∞ synthesis failed: {source}", path.display())]
    Lpv {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::lpv::LpvError,
    },
    /// The LPV/H∞ vertex plants could not be built.
    #[error("{}: LPV/H∞ design: {source}", path.display())]
    LpvHinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::lpv_hinf::LpvHinfError,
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
