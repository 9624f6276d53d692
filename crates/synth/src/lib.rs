//! Design files to certified controllers.
//!
//! - [`design`]: design files (`designs/*.ron`);
//! - [`riccati`]: stabilising solutions of the H∞ Riccati equations;
//! - [`hinf`]: γ-iteration and the certified central controller;
//! - [`controller_file`]: controller files and their certificates;
//! - [`pipeline`]: design → controller file.

pub mod controller_file;
pub mod design;
mod error;
pub mod hinf;
pub mod matrix_rows;
pub mod mbpd;
pub mod mbpd_hinf;
pub mod physical;
pub mod pipeline;
pub mod riccati;
pub mod weights;

pub use error::{Position, SynthError};
