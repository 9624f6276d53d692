//! The COMPleib H∞ output-feedback benchmark (F. Leibfritz, "COMPleib: COnstrained
//! Matrix-optimization Problem library", Tech. report, Universität Trier, 2004): a typed loader
//! for `data/compleib/compleib.json` (its fields are described in `data/compleib/README.md`),
//! the class each plant is expected to fall in, and [`run()`], which times [`synthesize`] on
//! one plant and judges the result against that class.
//!
//! Classes and verdicts:
//! - [`PlantClass::Regular`] (D12, D21 of full rank, (A, B2) stabilisable, with a reference
//!   γ_ref): passes iff a certified controller comes back with `|γ_opt/γ_ref − 1| ≤`
//!   [`GAMMA_REL_TOL`];
//! - [`PlantClass::Uncontrollable`] (the data's `stabilizable` flag is false): passes iff
//!   synthesis refuses it with assumption A1 and the message names the mode
//!   (`not stabilisable`, `λ =`);
//! - [`PlantClass::Singular`] (not regular): passes iff synthesis refuses it with assumption
//!   A2 naming the rank condition (`full column rank` or `full row rank`).
//!
//! The reading of the data file (JSON, non-finite literals, shape checks, errors) is in
//! `loader`, the running and judging of plants in `bench`.

use std::fmt;

use lti::StateSpace;
use serde::Deserialize;

mod bench;
mod loader;
pub use bench::{BenchmarkRow, Summary, Tally, Verdict, run};
pub use loader::{CompleibError, load, parse};

use crate::hinf::{HinfDesign, HinfError, HinfOptions, synthesize};

/// Largest relative distance `|γ_opt/γ_ref − 1|` for a regular plant to pass.
pub const GAMMA_REL_TOL: f64 = 1e-4;

/// Largest relative distance of a singular plant's γ_opt above `gamma_singular_est`.
pub const SINGULAR_EST_REL_TOL: f64 = 1e-3;

/// Largest factor of a singular plant's γ_opt (without an estimate) over the smallest valid
/// `gamma_regularized` and the `optimal` `gamma_lmi`.
pub const SINGULAR_REFERENCE_FACTOR: f64 = 1.05;

/// SB10AD's γ is flagged as wrong when it lies below γ_ref by more than this, relatively.
pub const SB10AD_GAMMA_REL_TOL: f64 = 1e-3;

/// SB10AD's own controller is flagged when its closed-loop norm exceeds SB10AD's γ by more
/// than this factor (an infinite norm, a controller that does not stabilise, included).
pub const SB10AD_NORM_FACTOR: f64 = 1.1;
/// The assumption checks recorded in the data (`flags`).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Flags {
    /// D12 has full column rank.
    pub d12_full_col_rank: bool,
    /// D21 has full row rank.
    pub d21_full_row_rank: bool,
    /// (A, B2) is stabilisable.
    pub stabilizable: bool,
    /// (C2, A) is detectable.
    pub detectable: bool,
    /// The A3 pencil `[A − jωI, B2; C1, D12]` has full column rank on the imaginary axis.
    pub a3_imag_axis_ok: bool,
    /// Smallest relative singular value of the A3 pencil found.
    pub a3_min_rel_sv: f64,
    /// The A4 pencil `[A − jωI, B1; C2, D21]` has full row rank on the imaginary axis.
    pub a4_imag_axis_ok: bool,
    /// Smallest relative singular value of the A4 pencil found.
    pub a4_min_rel_sv: f64,
    /// D11 = 0.
    pub d11_zero: bool,
    /// A is Hurwitz.
    pub a_stable: bool,
}

/// What a plant is expected to do under the Riccati synthesis.
#[derive(Debug, Clone, PartialEq)]
pub enum PlantClass {
    /// Full-rank D12, D21 and stabilisable: synthesis must certify γ_opt = γ_ref.
    Regular {
        /// The reference optimum.
        gamma_ref: f64,
    },
    /// (A, B2) not stabilisable: synthesis must refuse it with A1, naming the mode.
    Uncontrollable,
    /// D12 or D21 rank deficient: synthesis must certify a controller, with γ_opt within
    /// the bound where the data give one.
    Singular {
        /// The largest γ_opt that passes, and what it comes from.
        bound: Option<SingularBound>,
    },
}

/// The largest γ_opt a singular plant may have to pass, and what it comes from.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularBound {
    /// The largest γ_opt that passes.
    pub gamma_max: f64,
    /// What it comes from (`gamma_singular_est …`, `1.05× the smallest gamma_regularized …`).
    pub basis: String,
}

impl PlantClass {
    /// `"regular"`, `"uncontrollable"` or `"singular"`.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Regular { .. } => "regular",
            Self::Uncontrollable => "uncontrollable",
            Self::Singular { .. } => "singular",
        }
    }

    /// The bound on γ_opt of a singular plant.
    pub fn singular_bound(&self) -> Option<&SingularBound> {
        match self {
            Self::Singular { bound } => bound.as_ref(),
            _ => None,
        }
    }

    /// The reference γ of a regular plant.
    pub fn gamma_ref(&self) -> Option<f64> {
        match self {
            Self::Regular { gamma_ref } => Some(*gamma_ref),
            _ => None,
        }
    }
}

/// One COMPleib plant with its reference values, as a generalized plant for
/// `hinfsyn(P, nmeas, ncon)`.
#[derive(Debug, Clone)]
pub struct BenchmarkPlant {
    /// COMPleib's name (`AC4`, `EB1`, …).
    pub name: String,
    /// Number of states.
    pub nx: usize,
    /// Number of measurements (rows of C2, the last outputs).
    pub nmeas: usize,
    /// Number of controls (columns of B2, the last inputs).
    pub ncon: usize,
    /// D12 full column rank and D21 full row rank.
    pub regular: bool,
    /// The recorded assumption checks.
    pub flags: Flags,
    /// The expected class (from `flags.stabilizable`, `regular` and `gamma_ref`).
    pub class: PlantClass,
    /// The reference optimum (regular plants).
    pub gamma_ref: Option<f64>,
    /// Which routes agreed on `gamma_ref`.
    pub ref_basis: Option<String>,
    /// SLICOT SB10AD's γ.
    pub gamma_sb10ad: Option<f64>,
    /// Closed-loop H∞ norm of SB10AD's own controller (infinite: not stabilising).
    pub sb10ad_controller_norm: Option<f64>,
    /// The LMI optimum from an SDP solver (a hint; see `lmi_status`).
    pub gamma_lmi: Option<f64>,
    /// The SDP solver's status (`optimal`, `optimal_inaccurate`).
    pub lmi_status: Option<String>,
    /// Singular plants: `(ε, γ_opt)` of the ε-regularised problem, ε decreasing; `None` for a
    /// failed or inaccurate solve.
    pub gamma_regularized: Vec<(f64, Option<f64>)>,
    /// Singular plants: an estimate of the infimal γ.
    pub gamma_singular_est: Option<f64>,
    /// `P` with `B = [B1 B2]`, `C = [C1; C2]`, `D = [D11 D12; D21 D22]`.
    pub plant: StateSpace,
}

/// Something wrong with SB10AD's result on a plant, judged from the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Sb10adNote {
    /// SB10AD's γ is below γ_ref by more than [`SB10AD_GAMMA_REL_TOL`] relative: no controller
    /// achieves it.
    BelowOptimum {
        /// SB10AD's γ.
        gamma_sb10ad: f64,
        /// The reference optimum.
        gamma_ref: f64,
    },
    /// SB10AD's controller has a closed-loop norm above [`SB10AD_NORM_FACTOR`] times its γ,
    /// or does not stabilise (infinite norm).
    ControllerNorm {
        /// SB10AD's γ.
        gamma_sb10ad: f64,
        /// The closed-loop norm of its controller.
        controller_norm: f64,
    },
}

impl fmt::Display for Sb10adNote {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Self::BelowOptimum {
                gamma_sb10ad,
                gamma_ref,
            } => write!(
                f,
                "SB10AD's γ = {gamma_sb10ad:.6} is below γ_ref = {gamma_ref:.6} ({:.1e} relative)",
                1.0 - gamma_sb10ad / gamma_ref
            ),
            Self::ControllerNorm { controller_norm, .. } if !controller_norm.is_finite() => {
                write!(f, "SB10AD's controller does not stabilise")
            }
            Self::ControllerNorm {
                gamma_sb10ad,
                controller_norm,
            } => write!(
                f,
                "SB10AD's controller reaches {controller_norm:.6}, {:.2}× its γ = {gamma_sb10ad:.6}",
                controller_norm / gamma_sb10ad
            ),
        }
    }
}

impl BenchmarkPlant {
    /// What is known to be wrong with SB10AD's result on this plant (empty when nothing is,
    /// or when SB10AD has no result).
    pub fn sb10ad_notes(&self) -> Vec<Sb10adNote> {
        let mut notes = Vec::new();
        let Some(gamma_sb10ad) = self.gamma_sb10ad else {
            return notes;
        };
        if let Some(gamma_ref) = self.gamma_ref
            && gamma_sb10ad < gamma_ref * (1.0 - SB10AD_GAMMA_REL_TOL)
        {
            notes.push(Sb10adNote::BelowOptimum {
                gamma_sb10ad,
                gamma_ref,
            });
        }
        if let Some(controller_norm) = self.sb10ad_controller_norm
            && !(controller_norm <= SB10AD_NORM_FACTOR * gamma_sb10ad)
        {
            notes.push(Sb10adNote::ControllerNorm {
                gamma_sb10ad,
                controller_norm,
            });
        }
        notes
    }
}
