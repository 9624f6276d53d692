//! What LPV/H∞ (Section III.3, IV.3) would cost on a spatial arm: the settings of the
//! measurement (the `lpv` field of a study scenario), its two results and the report section
//! they render. The measurement itself is `synth::spatial_lpv`.
//!
//! The quasi-LPV form (28)–(30) of an N-joint arm has 2N states and N·2N scheduling
//! parameters; PSM keeps m directions; the polytopic design then has 2^m vertices and
//! 2^(m+1) + 1 LMIs (Section IV.3). [`SpatialLpvMeasurement`] is the reduction (fast, measured
//! live by `cargo xtask evaluate`); [`SpatialLpvCost`] is the cost of one γ SDP of that design
//! (slow, measured by `cargo xtask lpv-cost` into a file that the report reads).

mod cost;
mod reduction;
mod report;

use serde::{Deserialize, Serialize};

use crate::HinfWeights;
use crate::weights::WeightBlock;

pub use cost::{Extrapolation, FullSolve, IterationTiming, PowerFit, Provenance, SpatialLpvCost};
pub use reduction::{EnergyOrder, SpatialLpvMeasurement};

/// Settings of the LPV/H∞ cost measurement (the `lpv` field of a scenario file).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLpvSettings {
    /// Samples of ρ along the desired trajectory (40)–(41), including both ends (default 601).
    #[serde(default = "default_samples")]
    pub samples: usize,
    /// Retained fractions of Σ σ_k² for which m is reported and the SDP time extrapolated
    /// (default [0.999, 0.9999]).
    #[serde(default = "default_energy_fractions")]
    pub energy_fractions: Vec<f64>,
    /// Wall-clock budget in seconds of the whole per-iteration timing, all its points m = 0,
    /// 1, … together, preparation included (default 600): m grows until a point exceeds what
    /// is left of it or the fit predicts that the next point would. The full solve at m = 0
    /// before them has its own limit, [`Self::full_solve_limit_s`].
    #[serde(default = "default_sdp_budget_s")]
    pub sdp_budget_s: f64,
    /// Interior-point iterations of each timed point (the solver's `max_iter`; default 2).
    #[serde(default = "default_timing_iterations")]
    pub timing_iterations: u32,
    /// Wall-clock limit in seconds of the full γ SDP at m = 0 that gives the iteration count
    /// (default 900).
    #[serde(default = "default_full_solve_limit_s")]
    pub full_solve_limit_s: f64,
    /// The weights of the vertex plants, as (49) for N joints.
    pub weights: HinfWeights,
}

fn default_samples() -> usize {
    601
}

fn default_energy_fractions() -> Vec<f64> {
    vec![0.999, 0.9999]
}

fn default_sdp_budget_s() -> f64 {
    600.0
}

fn default_timing_iterations() -> u32 {
    2
}

fn default_full_solve_limit_s() -> f64 {
    900.0
}

impl SpatialLpvSettings {
    /// The default settings with `weights`.
    pub fn with_weights(weights: HinfWeights) -> Self {
        Self {
            samples: default_samples(),
            energy_fractions: default_energy_fractions(),
            sdp_budget_s: default_sdp_budget_s(),
            timing_iterations: default_timing_iterations(),
            full_solve_limit_s: default_full_solve_limit_s(),
            weights,
        }
    }

    /// The weights in one line, `W_u = Repeat(size: 7, weight: Gain(1e-7)), W_e = …`.
    pub fn weights_summary(&self) -> String {
        let w = &self.weights;
        let block = |b: &WeightBlock| {
            let one_line = ron::ser::PrettyConfig::default()
                .struct_names(false)
                .compact_structs(true)
                .compact_arrays(true)
                .compact_maps(true);
            ron::ser::to_string_pretty(b, one_line).unwrap_or_else(|e| format!("(unprintable: {e})"))
        };
        format!(
            "W_u = {}, W_e = {}, W_d = {}, W_n = {}",
            block(&w.w_u),
            block(&w.w_e),
            block(&w.w_d),
            block(&w.w_n)
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_fill_what_a_scenario_leaves_out() {
        let text = "(weights: (w_u: Repeat(size: 1, weight: Gain(1.0)), w_e: Repeat(size: 2, weight: \
                    Gain(1.0)), w_d: Repeat(size: 1, weight: Gain(1.0)), w_n: Repeat(size: 2, weight: \
                    Gain(1.0))))";
        let s: SpatialLpvSettings = ron::from_str(text).unwrap();
        assert_eq!(s, SpatialLpvSettings::with_weights(s.weights.clone()));
        assert_eq!(
            (
                s.samples,
                s.sdp_budget_s,
                s.timing_iterations,
                s.full_solve_limit_s
            ),
            (601, 600.0, 2, 900.0)
        );
        assert!(ron::from_str::<SpatialLpvSettings>("(weights: (), bogus: 1)").is_err());
        assert_eq!(
            s.weights_summary(),
            "W_u = Repeat(size: 1, weight: Gain(1.0)), W_e = Repeat(size: 2, weight: Gain(1.0)), \
             W_d = Repeat(size: 1, weight: Gain(1.0)), W_n = Repeat(size: 2, weight: Gain(1.0))"
        );
    }
}
