//! Errors of synthesising a design. Each message says where and what; the cause is the
//! error's `source`, which callers print after it (`{:#}` in xtask), so no message repeats
//! its source.

use std::path::PathBuf;

use formats::{FormatError, PhysicalError};
use thiserror::Error;

use crate::hinf::HinfError;

/// Errors of the synthesis crate.
#[derive(Debug, Error)]
pub enum SynthError {
    /// A design or controller file cannot be read, parsed, checked or written.
    #[error(transparent)]
    Format(#[from] FormatError),
    /// The plant description a design refers to cannot be read or is invalid.
    #[error("{}: {kind} design", path.display())]
    Physical {
        /// The design file.
        path: PathBuf,
        /// The design's kind (`"MB-PD"`, `"MB-PD/H∞"`, `"LPV/H∞"`).
        kind: &'static str,
        /// Why.
        source: PhysicalError,
    },
    /// The MB-PD design rules reject the design.
    #[error("{}: MB-PD design", path.display())]
    MbPd {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::mbpd::MbPdError,
    },
    /// The MB-PD/H∞ generalized plant cannot be built (weights, sizes).
    #[error("{}: MB-PD/H∞ design", path.display())]
    MbPdHinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::mbpd_hinf::MbPdHinfError,
    },
    /// H∞ synthesis failed.
    #[error("{}: H∞ synthesis failed", path.display())]
    Hinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: HinfError,
    },
    /// H∞ synthesis of a mixed-sensitivity design failed while `G` has poles on the imaginary
    /// axis: the message says what to do about them.
    #[error("{}: H∞ synthesis failed; {hint}", path.display())]
    MixedSensitivity {
        /// The design file.
        path: PathBuf,
        /// The imaginary-axis poles of G and the way out.
        hint: String,
        /// Why.
        source: HinfError,
    },
    /// Polytopic (LMI) synthesis failed.
    #[error("{}: polytopic H∞ synthesis failed", path.display())]
    Lpv {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::lpv::LpvError,
    },
    /// A spatial MB-PD or MB-PD/H∞ design cannot be built (robot, appendages, rules,
    /// weights).
    #[error("{}: {kind} design", path.display())]
    SpatialMbPd {
        /// The design file.
        path: PathBuf,
        /// `"spatial MB-PD"` or `"spatial MB-PD/H∞"`.
        kind: &'static str,
        /// Why.
        source: Box<crate::spatial_mbpd::SpatialMbPdError>,
    },
    /// The LPV/H∞ vertex plants could not be built.
    #[error("{}: LPV/H∞ design", path.display())]
    LpvHinf {
        /// The design file.
        path: PathBuf,
        /// Why.
        source: crate::lpv_hinf::LpvHinfError,
    },
}
