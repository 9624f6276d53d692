use thiserror::Error;

/// Errors of LTI operations.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum LtiError {
    /// A matrix has the wrong shape for its role in a realization or interconnection.
    #[error("matrix {matrix} has shape {found_rows}×{found_cols}, expected {expected_rows}×{expected_cols}")]
    Shape {
        /// Which matrix (e.g. `"B"`, `"D22"`).
        matrix: String,
        /// Expected number of rows.
        expected_rows: usize,
        /// Expected number of columns.
        expected_cols: usize,
        /// Found number of rows.
        found_rows: usize,
        /// Found number of columns.
        found_cols: usize,
    },
    /// A matrix entry is NaN or infinite.
    #[error("matrix {matrix} has a non-finite entry {value} at row {row}, column {col}")]
    NonFinite {
        /// Which matrix.
        matrix: String,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
        /// The offending value.
        value: f64,
    },
    /// Two systems cannot be connected because their signal sizes differ.
    #[error("cannot connect: {what}")]
    Incompatible {
        /// What does not fit.
        what: String,
    },
    /// An algebraic loop `I − D₁ D₂` is singular: the interconnection is not well posed.
    #[error("interconnection is not well posed: I − {what} is singular")]
    IllPosed {
        /// Which product.
        what: String,
    },
    /// The system is not stable, so its H∞ norm is infinite.
    #[error("system is not stable (spectral abscissa {abscissa:.6e}); its H∞ norm is infinite")]
    Unstable {
        /// Largest real part of the poles.
        abscissa: f64,
    },
    /// Two adjacent diagonal blocks of a real Schur form could not be swapped backward
    /// stably (their eigenvalues are too close to be separated in double precision).
    #[error("swapping the diagonal blocks of a real Schur form at row {row} was rejected as unstable")]
    SchurSwapRejected {
        /// First row of the upper of the two blocks.
        row: usize,
    },
    /// A dense linear algebra routine failed to converge.
    #[error("{routine} did not converge")]
    NoConvergence {
        /// Which routine.
        routine: &'static str,
    },
    /// A numerical option (such as a tolerance) is outside its valid range.
    #[error("option {option} = {value} is outside its valid range {range}")]
    InvalidOption {
        /// Which option (e.g. `"rel_tol"`).
        option: &'static str,
        /// The rejected value.
        value: f64,
        /// The valid range, e.g. `"[0, 1)"`.
        range: &'static str,
    },
    /// Breaking loop `channel` of a multi-loop system with the other loops closed gives an
    /// improper scalar loop transfer: the diagonal entry `(S)_ii` of the sensitivity vanishes at
    /// infinite frequency.
    #[error("loop {channel} broken with the other loops closed is improper: (S)_ii(∞) = 0")]
    ImproperLoop {
        /// The loop (0-based).
        channel: usize,
    },
}
