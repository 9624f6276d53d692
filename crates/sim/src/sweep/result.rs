//! What one variant of a sweep gave: plain serde data, written to `results.json` and read
//! back by whatever merges the results of several runs.

use formats::sweep::SetValue;
use serde::{Deserialize, Serialize};

use crate::monte_carlo::MonteCarloStats;

/// The result of one variant (or of the base design).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VariantResult {
    /// The variant's number k; `None` for the base design.
    pub k: Option<usize>,
    /// The design's name (`NAME_sweep_k`, or the base design's).
    pub name: String,
    /// The parameters' values (for the base design, its own values where it has a single
    /// value at the path).
    pub values: Vec<SetValue>,
    /// What came of it.
    pub outcome: Outcome,
}

/// Evaluated, or failed at some stage.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Outcome {
    /// Synthesised, certified and run.
    Evaluated(Box<Evaluation>),
    /// Failed; the sweep goes on with the next variant.
    Failed(Failure),
}

/// The numbers of an evaluated variant: the synthesis, its certificate and the nominal run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Evaluation {
    /// The controller's law (`MB-PD/H∞`, …).
    pub kind: String,
    /// The delivered γ (`None` without an H∞ part).
    pub gamma: Option<f64>,
    /// γ_opt (`None` without an H∞ part).
    pub gamma_opt: Option<f64>,
    /// The certificate, checked again on the controller file (`None` without an H∞ part).
    pub certificate: Option<CertificateCheck>,
    /// RMS joint error of the nominal run (rad).
    pub rms_error_rad: f64,
    /// Maximum joint error (rad).
    pub max_error_rad: f64,
    /// RMS torque (N m).
    pub rms_torque_nm: f64,
    /// Peak torque (N m).
    pub peak_torque_nm: f64,
    /// The scenario's requirements the nominal run fails, as text (empty: all met).
    pub requirement_failures: Vec<String>,
    /// Statistics over the Monte Carlo draws, when the sweep asks for them.
    pub monte_carlo: Option<MonteCarloStats>,
}

/// The certificate of a controller file's H∞ part, read back: the closed loop is stable and
/// its norm (level set and dense sweep) at most γ (1 + 1e-6), at every vertex for a polytopic
/// part.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CertificateCheck {
    /// Whether it holds.
    pub ok: bool,
    /// The largest ‖T_zw‖∞ / γ (over the vertices).
    pub norm_over_gamma: f64,
    /// The largest closed-loop spectral abscissa (over the vertices; negative when stable).
    pub closed_loop_abscissa: f64,
}

/// Why a variant failed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Failure {
    /// At which stage.
    pub stage: Stage,
    /// The error, with its causes.
    pub reason: String,
}

/// The stages of a variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Stage {
    /// Building its design file.
    Design,
    /// Synthesis (including its certificate: an uncertified controller is not delivered).
    Synthesis,
    /// The certificate read back from the controller file.
    Certificate,
    /// The run on the scenario.
    Simulation,
}

impl Stage {
    /// The stage as the report writes it.
    pub fn label(self) -> &'static str {
        match self {
            Self::Design => "design",
            Self::Synthesis => "synthesis",
            Self::Certificate => "certificate",
            Self::Simulation => "simulation",
        }
    }
}

impl VariantResult {
    /// The evaluation, if the variant was evaluated.
    pub fn evaluation(&self) -> Option<&Evaluation> {
        match &self.outcome {
            Outcome::Evaluated(e) => Some(e.as_ref()),
            Outcome::Failed(_) => None,
        }
    }

    /// (RMS torque, RMS error), the point of the Pareto plot, if evaluated.
    pub fn point(&self) -> Option<(f64, f64)> {
        self.evaluation().map(|e| (e.rms_torque_nm, e.rms_error_rad))
    }
}
