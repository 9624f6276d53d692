//! The toolchain's file formats as plain serde data, shared by `synth` (which writes
//! controller files) and `sim` (which reads them) without either depending on the other.
//!
//! - [`design`]: design files (`designs/*.ron`), their hash and their `StateSpace` and
//!   `Polytope` plants;
//! - [`specs`], [`options`], [`weights`]: the plant specifications, the settings sections
//!   and the weighting functions (with their realizations) a design file holds;
//! - [`mixed`]: mixed-sensitivity designs (`G` as a system or a transfer matrix, `W_S`,
//!   `W_U`, `W_T`);
//! - [`physical`]: the plant description (`designs/plant.ron`);
//! - [`spatial`]: the base-appendages file next to a robot's URDF, and the spatial MB-PD and
//!   MB-PD/H∞ plant specifications;
//! - [`controller_file`], [`certificate`], [`psm`]: controller files, the certificate records
//!   they carry and the PSM record of LPV/H∞ controllers;
//! - [`sweep`]: sweep files (a grid over a design's parameters, set by their paths) and the
//!   variant designs they give;
//! - [`cache`]: whether a controller file can be reused (format, design hash, toolchain);
//! - [`matrix_rows`], [`ron_text`]: matrices as rows, RON parsing with positions and atomic
//!   writes.
//!
//! A field renamed here changes a file format: bump [`controller_file::FORMAT`] with it.

#![warn(missing_docs)]

pub mod cache;
pub mod certificate;
pub mod controller_file;
pub mod design;
mod error;
pub mod matrix_rows;
pub mod mixed;
pub mod options;
pub mod physical;
pub mod psm;
pub mod ron_text;
pub mod spatial;
pub mod spatial_lpv;
pub mod specs;
pub mod sweep;
pub mod weights;

pub use certificate::{
    ControllerConditioning, ControllerRoute, GammaOptKind, HinfCertificate, LmiMargin, PolytopicCertificate,
    Regularization, RiccatiEvidence, SdpReport, SdpStatus, UndecidedCheck, UndecidedPoint, VertexCertificate,
};
pub use controller_file::{ControllerFile, ControllerKind, FORMAT, Toolchain};
pub use design::{Design, DesignFile, PartitionedPlant, PlantSpec};
pub use error::{FormatError, Position, ShapeMismatch, error_chain};
pub use matrix_rows::MatrixRows;
pub use mixed::{MixedSensitivity, MixedSensitivitySpec, SystemSpec, TransferEntry};
pub use options::{HinfMethod, HinfOptions, LpvOptions, Order, PsmOptions, Scaling, SdpSettings};
pub use physical::{PhysicalError, PlantDescription};
pub use psm::PsmRecord;
pub use spatial::{SpatialMbPdHinfSpec, SpatialMbPdSpec};
pub use specs::{ControlSpace, LpvHinfSpec, MbPdDesign, MbPdHinfSpec, MbPdSpec};
pub use weights::{CheckedWeights, HinfWeights};
