//! The cost of one γ SDP of the polytopic design: the full m = 0 solve, the per-iteration
//! timings, their fit and the extrapolation, with where and when they were measured (the file
//! `cargo xtask lpv-cost` writes and the report reads).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::{FormatError, io};
use crate::ron_text::{parse_ron, write_ron_atomically};

/// The fit t ≈ a · L^b of the seconds t of one interior-point iteration against the LMI
/// count L (least squares in logs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerFit {
    /// a (s).
    pub a: f64,
    /// b.
    pub b: f64,
    /// How many points it was fitted to.
    pub points: usize,
}

impl PowerFit {
    /// a · L^b.
    pub fn predict(&self, lmis: f64) -> f64 {
        self.a * lmis.powf(self.b)
    }

    /// a · 10^(b · log₁₀ L), for LMI counts beyond 64 bits.
    pub fn predict_log10(&self, log10_lmis: f64) -> f64 {
        self.a * 10f64.powf(self.b * log10_lmis)
    }
}

/// The full γ SDP at m = 0 (one vertex), solved to the tolerance or stopped by its limit:
/// the iteration count of the extrapolation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullSolve {
    /// Whether the solver solved the problem (to full or reduced accuracy).
    pub converged: bool,
    /// Interior-point iterations (of a stopped solve: those it finished).
    pub iterations: u32,
    /// Wall-clock seconds of the SDP (assembly and solve).
    pub seconds: f64,
    /// Seconds of the solver's own solve.
    pub solver_seconds: f64,
    /// Wall-clock seconds of the step before it (normalisation and the vertex Riccati γ_opt).
    pub preparation_s: f64,
    /// The solver's status in words.
    pub status: String,
    /// The LMIs (3).
    pub lmis: usize,
    /// Decision variables.
    pub variables: usize,
    /// The wall-clock limit it ran under (s).
    pub limit_s: f64,
}

/// One per-iteration point: the γ SDP with 2^m vertices, stopped after a few iterations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IterationTiming {
    /// The number m of PSM directions.
    pub m: usize,
    /// 2^m vertex plants.
    pub vertices: usize,
    /// The LMIs of the γ problem (2^(m+1) + 1).
    pub lmis: usize,
    /// Decision variables of the SDP.
    pub variables: usize,
    /// Interior-point iterations run.
    pub iterations: u32,
    /// The solver's solve seconds over the iterations run (its initialisation included, which
    /// a full solve spreads over many more iterations).
    pub seconds_per_iteration: f64,
    /// Wall-clock seconds of the preparation (normalisation and the 2^m vertex Riccati γ_opt).
    pub preparation_s: f64,
    /// Wall-clock seconds of the whole point (vertex plants, preparation, assembly, solve):
    /// what it took of the budget.
    pub total_s: f64,
    /// Whether it ran all the iterations asked for (an incomplete point, stopped by the
    /// budget, is not fitted).
    pub complete: bool,
}

/// The extrapolated cost of one γ SDP at the m of one energy fraction.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Extrapolation {
    /// The retained fraction of Σ σ_k².
    pub fraction: f64,
    /// Its m.
    pub m: usize,
    /// log₁₀ of 2^(m+1) + 1.
    pub log10_lmis: f64,
    /// The iterations it is charged: those of the full m = 0 solve.
    pub iterations: u32,
    /// Whether that count is a lower bound (the full solve did not converge: stopped by its
    /// limit or by a numerical failure).
    pub iterations_lower_bound: bool,
    /// t_it(L) of the fit (s); `None` without a fit.
    pub seconds_per_iteration: Option<f64>,
    /// iterations × t_it(L) (s); `None` without a fit.
    pub seconds: Option<f64>,
}

/// Where and when a cost was measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Provenance {
    /// The toolchain's commit.
    pub toolchain: String,
    /// The UTC date of the measurement (YYYY-MM-DD).
    pub date_utc: String,
    /// `std::thread::available_parallelism` on the machine (0 when unknown).
    pub available_parallelism: usize,
    /// The machine, in words.
    pub machine: String,
}

impl Provenance {
    /// The provenance with this machine's available parallelism.
    pub fn here(toolchain: &str, date_utc: &str, machine: &str) -> Self {
        Self {
            toolchain: toolchain.to_string(),
            date_utc: date_utc.to_string(),
            available_parallelism: std::thread::available_parallelism().map_or(0, usize::from),
            machine: machine.to_string(),
        }
    }
}

/// What one γ SDP of the LPV/H∞ design would cost on a spatial arm: a full solve at m = 0
/// for the iteration count, timed iterations at m = 0, 1, … for the cost of one iteration,
/// the fit t_it ≈ a · L^b, and the extrapolation iterations × t_it(L) to the m each energy
/// fraction needs. It is the cost of one SDP of the synthesis; a full synthesis
/// (confirmation, bisection, centring, per-vertex reconstruction) solves several.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLpvCost {
    /// The weights of the vertex plants ([`SpatialLpvSettings::weights_summary`]).
    pub weights: String,
    /// The URDF robot name.
    pub robot: String,
    /// N, the joints.
    pub joints: usize,
    /// States of each vertex generalized plant.
    pub plant_states: usize,
    /// The full solve at m = 0.
    pub full_solve: FullSolve,
    /// Iterations of each per-iteration point (the settings' `timing_iterations`).
    pub timing_iterations: u32,
    /// The budget of the per-iteration timing (s).
    pub sdp_budget_s: f64,
    /// The per-iteration points, m = 0, 1, ….
    pub points: Vec<IterationTiming>,
    /// The fit of the complete points; `None` with fewer than two.
    pub fit: Option<PowerFit>,
    /// The extrapolation per energy fraction.
    pub extrapolations: Vec<Extrapolation>,
    /// Which SDP was timed, in words.
    pub timed_problem: String,
    /// Where and when.
    pub provenance: Provenance,
}

impl SpatialLpvCost {
    /// Reads a cost file.
    pub fn load(path: &Path) -> Result<Self, FormatError> {
        let text = std::fs::read_to_string(path).map_err(io(path))?;
        parse_ron(path, &text)
    }

    /// Writes the cost file atomically (temporary file, then rename).
    pub fn write(&self, path: &Path) -> Result<PathBuf, FormatError> {
        write_ron_atomically(self, path)
    }
}
