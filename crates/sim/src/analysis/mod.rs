//! The frequency-domain views of an H∞ controller file (`cargo xtask analyze`, and the
//! report's section per H∞ design): the closed loop's singular values against γ, the
//! weighted transfer functions against their bounds γ/|W| (MATLAB's `mixsyn` plot,
//! RobustAndOptimalControl.jl's `specificationplot`), and the loop margins (`allmargin`,
//! `diskmargin`).
//!
//! What a view shows depends on the file:
//! - **mixed sensitivity**: `S`, `K S`, `T` of the loop `u = K e`, `e = r − y`, weighted by
//!   `W_S`, `W_U`, `W_T`; for a MIMO plant also `S_o`, `S_i`, `T_o`, `T_i`, `CS_o`, `PS_i`;
//!   margins at the plant input and output;
//! - **MB-PD/H∞**: the weighted channels of the plant (13)–(18), from `d` (through `W_d`)
//!   and `n` (through `W_n`) to `z_u = W_u u∞` and `z_e = W_e E`; margins of the H∞ loop
//!   `u∞ = K y` broken at `u∞`;
//! - **polytopic and LPV**: the closed loop of one frozen vertex;
//! - **generalized plant (`StateSpace`)**: the closed loop, margins of `u = K y` at `u`.
//!
//! Peaks come from the level-set method ([`lti::hinf_norm`]), not from the plotting grid.

mod build;
pub mod figures;
mod json;
pub mod margin_text;

use lti::frequency::SigmaCurves;
use lti::margins::{LoopMargins, MultiloopDiskMargin};
use thiserror::Error;

pub use build::analyze;

/// Settings of an analysis.
#[derive(Debug, Clone, Copy, Default)]
pub struct AnalysisOptions {
    /// The vertex of a polytopic or LPV file (0 by default).
    pub vertex: usize,
    /// The plotting grid's range (rad/s); by default a decade beyond the poles.
    pub frequency_range: Option<(f64, f64)>,
}

/// Why a file cannot be analysed.
#[derive(Debug, Error)]
pub enum AnalysisError {
    /// The file has no H∞ part (an MB-PD law).
    #[error(
        "{name}: an MB-PD controller has no H∞ part, so there is no closed loop T_zw, γ or weighted \
         function to analyse in the frequency domain; what exists for it: the gains and the frequencies \
         (6), (9)–(11) with `cargo xtask inspect`, and its closed-loop behaviour on the nonlinear plant \
         with `cargo xtask simulate` or `cargo xtask evaluate`"
    )]
    NoHinfPart {
        /// The controller's name.
        name: String,
    },
    /// `--vertex` is beyond the file's vertices.
    #[error("{name}: vertex {vertex} does not exist: the file has {count} vertices (0 … {})", count.saturating_sub(1))]
    NoSuchVertex {
        /// The controller's name.
        name: String,
        /// The vertex asked for.
        vertex: usize,
        /// How many there are.
        count: usize,
    },
    /// A stored matrix or weight does not rebuild (a damaged file).
    #[error(
        "{name}: {what}: the file is damaged or was edited by hand; synthesise it again \
         (`cargo xtask synth DESIGN.ron`)"
    )]
    Damaged {
        /// The controller's name.
        name: String,
        /// What does not rebuild.
        what: String,
    },
    /// A computation failed.
    #[error("{name}: {what}")]
    Numerical {
        /// The controller's name.
        name: String,
        /// Which computation.
        what: String,
        /// Why.
        source: lti::LtiError,
    },
}

/// A peak of `σ̄(X(jω))`, from the level-set method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peak {
    /// `‖X‖∞` (attained).
    pub value: f64,
    /// Where (rad/s; infinite when it is the feedthrough's).
    pub frequency: f64,
}

/// One transfer function of the specification view.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionView {
    /// Its name (`"S"`, `"KS"`, `"T"`, `"So"`, …, or a weighted channel `"z_e<-d"`).
    pub name: String,
    /// What it is, in words.
    pub description: String,
    /// The peak of the function as plotted (unweighted for mixed sensitivity; the weighted
    /// channel for MB-PD/H∞).
    pub peak: Peak,
    /// `max_ω σ̄(W X)/γ` and where it is reached, when the function is weighted: at most 1 for
    /// a certified design.
    pub weighted_peak_over_gamma: Option<Peak>,
    /// `σ̄(X(jω))` on the grid.
    pub curve: Vec<f64>,
    /// The bound on `σ̄(X(jω))` that `‖W X‖∞ ≤ γ` implies, `γ σ̄(W(jω)⁻¹) = γ / min_i |w_i(jω)|`
    /// for a diagonal W (`γ/|w|` for a repeated weight), on the grid; the constant γ for a
    /// channel that is already weighted; `None` when unweighted.
    pub bound: Option<Vec<f64>>,
}

/// The magnitude of one weight entry.
#[derive(Debug, Clone, PartialEq)]
pub struct WeightCurve {
    /// The weight's name (`"W_S"`, `"W_S[1]"`, …).
    pub name: String,
    /// `|w(jω)|` on the grid.
    pub magnitude: Vec<f64>,
}

/// The margins at one loop-breaking point.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopPoint {
    /// Where the loop is broken (`"plant input u"`, …).
    pub name: String,
    /// Loop-at-a-time margins, one per channel.
    pub loop_at_a_time: Vec<LoopMargins>,
    /// The simultaneous multi-loop disk margin (MIMO loops only).
    pub multiloop: Option<MultiloopDiskMargin>,
}

/// The frequency-domain views of one controller file.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The controller's name.
    pub name: String,
    /// Its kind (`ControllerKind::kind_name`).
    pub kind: &'static str,
    /// The certified γ the views are compared with.
    pub gamma: f64,
    /// The vertex analysed, for polytopic and LPV files.
    pub vertex: Option<usize>,
    /// Remarks (what the views hold for, which channel sets γ).
    pub notes: Vec<String>,
    /// The singular values of the closed loop `T_zw` on the grid.
    pub closed_loop: SigmaCurves,
    /// `‖T_zw‖∞` by the level-set method.
    pub closed_loop_peak: Peak,
    /// The specification view; the grid is `closed_loop.omega`.
    pub functions: Vec<FunctionView>,
    /// The weights' magnitudes on the grid.
    pub weights: Vec<WeightCurve>,
    /// How the loop is closed, for the margins (stated on the plots).
    pub convention: String,
    /// The margins at each loop-breaking point.
    pub margins: Vec<LoopPoint>,
}

impl Analysis {
    /// The frequency grid of every curve.
    pub fn omega(&self) -> &[f64] {
        &self.closed_loop.omega
    }

    /// The view as JSON (`cargo xtask analyze --json`): peaks, weighted peaks over γ keyed by
    /// function name, margins; infinite values (a margin without crossing) are `null`.
    pub fn to_json(&self) -> serde_json::Value {
        json::analysis(self)
    }
}
