//! A small semidefinite-programming layer over clarabel: matrix variables, LMIs assembled
//! from affine blocks, scaling before the solve, and a report of what the solver did.
//!
//! Every decision variable is a coordinate of one vector x: a scalar takes one, a symmetric
//! n×n matrix n(n+1)/2 (its upper triangle), a general r×c matrix r·c. An [`Affine`] is a
//! matrix-valued affine function F(x) = F₀ + Σₖ xₖ Fₖ, built from variables and constants by
//! products with constant matrices, sums, transposes and block assembly. An LMI is F(x) ⪰ 0
//! for a symmetric F; a strict LMI F(x) ≻ 0 is written F(x) ⪰ δ I with a margin δ > 0 that
//! is itself a variable or a constant.
//!
//! **Scaling.** Before the solve, each LMI is replaced by the congruent D F D with D
//! diagonal, D_ii = 1/√(max over F₀, Fₖ of |F_ii|) (1 where that is 0): the feasible set is
//! unchanged and the diagonal entries the solver sees are of order 1. clarabel then
//! equilibrates the whole problem (Ruiz) on top.
//!
//! **Report.** [`SdpReport`] gives the solver status, the iterations, the primal and dual
//! residuals and costs, and the minimum eigenvalue of every LMI at the returned point,
//! computed from the unscaled F(x) by our own symmetric eigen solver.

mod affine;
mod clarabel_backend;
mod problem;

use thiserror::Error;

pub use affine::{Affine, MatVar, ScalarVar, SymVar};
pub use problem::{LmiMargin, Problem, SdpReport, SdpSettings, SdpStatus, Solution};

/// Errors of building or solving an SDP.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SdpError {
    /// Two affine expressions of different shapes were combined.
    #[error("{what}: shapes {left:?} and {right:?} do not fit")]
    Shape {
        /// The operation.
        what: &'static str,
        /// Shape of the left operand.
        left: (usize, usize),
        /// Shape of the right operand.
        right: (usize, usize),
    },
    /// An LMI's matrix is not symmetric.
    #[error(
        "LMI {name:?} is not symmetric (largest asymmetry {asymmetry:.3e} against entries up to {size:.3e})"
    )]
    NotSymmetric {
        /// The LMI.
        name: String,
        /// max |F − Fᵀ|.
        asymmetry: f64,
        /// max |F|.
        size: f64,
    },
    /// Data with NaN or infinity.
    #[error("LMI {name:?} has a non-finite coefficient")]
    NonFinite {
        /// The LMI.
        name: String,
    },
    /// clarabel refused the problem.
    #[error("the SDP solver refused the problem: {0}")]
    Setup(String),
    /// The eigenvalues of an LMI at the solution could not be computed.
    #[error("eigenvalues of LMI {name:?} at the solution: {message}")]
    Eigen {
        /// The LMI.
        name: String,
        /// Why.
        message: String,
    },
}
