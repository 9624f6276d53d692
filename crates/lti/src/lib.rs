//! Continuous-time linear time-invariant systems.
//!
//! [`StateSpace`] holds a realization `ẋ = A x + B u`, `y = C x + D u` with checked
//! dimensions. The crate provides the interconnections used to build generalized plants and
//! closed loops (series, parallel, feedback, lower LFT `P ⋆ K`), frequency responses, the
//! spectral abscissa and the H∞ norm by the level-set (Bruinsma–Steinbuch) method, and the
//! multilinear polytopic coordinates of a point of a box ([`polytope`]). For the frequency
//! domain views of a design it has the mixed-sensitivity plant ([`mixsyn`]), the loop
//! sensitivities ([`loops`]), singular-value curves on adaptive grids ([`frequency`]), loop
//! margins ([`margins`]) and minimal realisations ([`minreal`]).

#![warn(missing_docs)]
// Checks are written `!(x < limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod blocks;
pub mod discretize;
mod error;
pub mod frequency;
pub mod hinf_norm;
pub mod interconnect;
pub mod linalg;
pub mod loops;
pub mod margins;
pub mod minreal;
pub mod mixsyn;
mod partitioned;
pub mod polytope;
pub mod rational;
mod state_space;

pub use error::LtiError;
pub use hinf_norm::{HinfNorm, HinfNormOptions, hinf_norm};
pub use partitioned::Partitioned;
pub use rational::{Rational, RationalError};
pub use state_space::StateSpace;

/// Dense real matrix used throughout the crate.
pub type Matrix = faer::Mat<f64>;
