//! Errors of reading a sweep file and building its variants.

use std::path::PathBuf;

use thiserror::Error;

use super::path::PathError;
use crate::error::FormatError;

/// Why a sweep file cannot be read or a variant not built. Each names the sweep file.
#[derive(Debug, Error)]
pub enum SweepError {
    /// The sweep file cannot be read.
    #[error("{}", path.display())]
    Io {
        /// The sweep file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The sweep file (or a variant's text) does not parse.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// The base design cannot be read.
    #[error("{}: the base design", sweep.display())]
    Base {
        /// The sweep file.
        sweep: PathBuf,
        /// Why.
        source: FormatError,
    },
    /// A file the base design refers to cannot be found.
    #[error("{}: the base design {} refers to {}", sweep.display(), design.display(), file.display())]
    Reference {
        /// The sweep file.
        sweep: PathBuf,
        /// The design.
        design: PathBuf,
        /// The file it refers to.
        file: PathBuf,
        /// Why it cannot be found.
        source: std::io::Error,
    },
    /// A parameter's path does not lead to a single value of the base design, or a value
    /// does not fit there.
    #[error("{}: parameter `{path}`", sweep.display())]
    Path {
        /// The sweep file.
        sweep: PathBuf,
        /// The parameter's path.
        path: String,
        /// What is wrong.
        source: Box<PathError>,
    },
    /// A value fits the type at its path but the design file it gives is not valid.
    #[error("{}: {what}{value}: the design is not valid with it: {message}", sweep.display())]
    InvalidValue {
        /// The sweep file.
        sweep: PathBuf,
        /// The parameter (`parameter `PATH``), or the variant when the values together fail.
        what: String,
        /// ` = VALUE` for one parameter's value, empty for a variant.
        value: String,
        /// Why the design is not valid.
        message: String,
    },
    /// The sweep has no parameters.
    #[error("{}: `parameters` is empty: give at least one (path: \"…\", values: […])", sweep.display())]
    NoParameters {
        /// The sweep file.
        sweep: PathBuf,
    },
    /// A parameter has no values.
    #[error("{}: parameter `{path}` has no values: give at least one", sweep.display())]
    NoValues {
        /// The sweep file.
        sweep: PathBuf,
        /// The parameter's path.
        path: String,
    },
    /// A path given twice.
    #[error("{}: parameter `{path}` is given twice (parameters {first} and {again}): merge their values", sweep.display())]
    DuplicatePath {
        /// The sweep file.
        sweep: PathBuf,
        /// The path.
        path: String,
        /// Its first index in `parameters`.
        first: usize,
        /// Its second index.
        again: usize,
    },
    /// A path the sweep sets itself.
    #[error(
        "{}: parameter `{path}`: the sweep sets `name` (NAME_sweep_k) and `sweep` (the record) itself; \
         they cannot be swept",
        sweep.display()
    )]
    Reserved {
        /// The sweep file.
        sweep: PathBuf,
        /// The path.
        path: String,
    },
    /// The grid is too large.
    #[error("{}: the grid has {count} variants, more than the limit of {limit}: give fewer values", sweep.display())]
    TooMany {
        /// The sweep file.
        sweep: PathBuf,
        /// Variants asked for.
        count: usize,
        /// The limit.
        limit: usize,
    },
    /// A variant number out of range.
    #[error("{}: there is no variant {k}: the sweep has {count} (0 to {})", sweep.display(), count.saturating_sub(1))]
    NoSuchVariant {
        /// The sweep file.
        sweep: PathBuf,
        /// The number asked for.
        k: usize,
        /// The number of variants.
        count: usize,
    },
    /// The design cannot be converted to or from its generic form (a value that is not
    /// finite, for instance).
    #[error("{}: the base design cannot be handled as a generic value: {message}", sweep.display())]
    Generic {
        /// The sweep file.
        sweep: PathBuf,
        /// Why.
        message: String,
    },
}
