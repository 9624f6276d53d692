//! Design files to certified controllers.
//!
//! - [`design`]: design files (`designs/*.ron`);
//! - [`riccati`]: stabilising solutions of the H∞ Riccati equations;
//! - [`hinf`]: γ-iteration and the certified central controller;
//! - [`compleib`]: the COMPleib H∞ benchmark plants, their expected classes and verdicts;
//! - [`controller_file`]: controller files and their certificates;
//! - [`pipeline`]: design → controller file;
//! - [`psm`]: parameter set mapping, the reduction of the quasi-LPV model (30), (48);
//! - [`sdp`]: semidefinite programs over clarabel (LMIs from blocks, scaling, report);
//! - [`lpv`]: polytopic H∞ synthesis as `hinfgs` does it, with per-vertex certificates;
//! - [`lpv_hinf`]: the paper's LPV/H∞ vertex plants (PSM along the trajectory, weights (49)).

// Checks are written `!(x < limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod compleib;
pub mod controller_file;
pub mod design;
mod error;
pub mod hinf;
pub mod lpv;
pub mod lpv_hinf;
pub mod matrix_rows;
pub mod mbpd;
pub mod mbpd_hinf;
pub mod physical;
pub mod pipeline;
pub mod psm;
pub mod riccati;
pub mod sdp;
pub mod weights;

pub use error::{Position, ShapeMismatch, SynthError};
