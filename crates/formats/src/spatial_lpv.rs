//! What LPV/H∞ (Section III.3, IV.3) would cost on a spatial arm: the settings of the
//! measurement (the `lpv` field of a study scenario) and its result, with the report section
//! it renders. The measurement itself is `synth::spatial_lpv`.
//!
//! The quasi-LPV form (28)–(30) of an N-joint arm has 2N states and N·2N scheduling
//! parameters; PSM keeps m directions; the polytopic design then has 2^m vertices and
//! 2^(m+1) + 1 LMIs (Section IV.3).

use serde::{Deserialize, Serialize};

use crate::HinfWeights;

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
    /// Wall-clock budget of one SDP solve in seconds (default 10): m grows until a solve
    /// exceeds it or the fit predicts that the next would.
    #[serde(default = "default_sdp_budget_s")]
    pub sdp_budget_s: f64,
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
    10.0
}

impl SpatialLpvSettings {
    /// The default settings with `weights`.
    pub fn with_weights(weights: HinfWeights) -> Self {
        Self {
            samples: default_samples(),
            energy_fractions: default_energy_fractions(),
            sdp_budget_s: default_sdp_budget_s(),
            weights,
        }
    }
}

/// The order m PSM needs for one retained energy fraction, and what it would cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnergyOrder {
    /// The retained fraction of Σ σ_k².
    pub fraction: f64,
    /// The smallest m that retains it.
    pub m: usize,
    /// The relative reconstruction error e_m at that m.
    pub reconstruction_error: f64,
    /// 2^m vertices (37); `None` when it does not fit in 64 bits.
    pub vertices: Option<u64>,
    /// 2^(m+1) + 1 LMIs (Section IV.3); `None` when it does not fit in 64 bits.
    pub lmis: Option<u64>,
    /// log₁₀ of the LMI count (finite for every m).
    pub log10_lmis: f64,
    /// The SDP time the fit predicts at that LMI count (s); `None` without a fit.
    pub extrapolated_s: Option<f64>,
}

/// One timed SDP: the γ problem of the polytopic design with 2^m vertices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SdpTiming {
    /// The number m of PSM directions.
    pub m: usize,
    /// 2^m vertex plants.
    pub vertices: usize,
    /// The LMIs of the γ problem (2^(m+1) + 1).
    pub lmis: usize,
    /// States of each vertex generalized plant.
    pub plant_states: usize,
    /// Decision variables of the SDP.
    pub variables: usize,
    /// Interior-point iterations the solver took (a stopped solve: those it finished).
    pub iterations: u32,
    /// Wall-clock seconds of the SDP (assembly and solve).
    pub seconds: f64,
    /// Wall-clock seconds of the step before it (normalisation and each vertex's Riccati
    /// γ_opt, which scale the problem).
    pub preparation_s: f64,
    /// The solver's status in words.
    pub status: String,
    /// Whether the solver solved the problem (to its tolerance).
    pub solved: bool,
    /// Whether the solve was stopped by the budget.
    pub hit_budget: bool,
}

/// The fit t ≈ a · L^b of the SDP seconds t against the LMI count L (least squares in logs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PowerFit {
    /// a (s).
    pub a: f64,
    /// b.
    pub b: f64,
    /// How many timings it was fitted to.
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

/// The measurement: the quasi-LPV model's size, the PSM singular values and the SDP cost.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpatialLpvMeasurement {
    /// N, the joints.
    pub joints: usize,
    /// States of the quasi-LPV model (28), 2N.
    pub states: usize,
    /// Scheduling parameters l = N · 2N.
    pub parameters: usize,
    /// How many of them are identically zero along the trajectory.
    pub zero_parameters: usize,
    /// How many are constant (zero included) along the trajectory.
    pub constant_parameters: usize,
    /// Samples along the trajectory.
    pub samples: usize,
    /// Largest relative residual of the factorisation over the samples (its exactness check).
    pub factorisation_residual: f64,
    /// Singular values of the normalised data matrix, descending.
    pub singular_values: Vec<f64>,
    /// Relative reconstruction errors e_m, m = 0 … min(l, samples).
    pub reconstruction_errors: Vec<f64>,
    /// m and its cost for each energy fraction.
    pub energy_orders: Vec<EnergyOrder>,
    /// The SDPs solved, m = 0, 1, ….
    pub timings: Vec<SdpTiming>,
    /// The fit of the solved timings; `None` with fewer than two.
    pub fit: Option<PowerFit>,
    /// The budget of one SDP (s).
    pub sdp_budget_s: f64,
    /// The factorisation, in words.
    pub factorisation: String,
    /// Which SDP was timed, in words.
    pub timed_problem: String,
}

/// How many leading singular values the report tabulates.
const TABLE_ROWS: usize = 20;

impl SpatialLpvMeasurement {
    /// The report section (Markdown): factorisation, parameter count, singular values, the
    /// m / vertices / LMIs table, the timings with fit and extrapolation, and the claim.
    pub fn markdown(&self) -> String {
        let mut s = String::new();
        s.push_str("## LPV/H∞ on the spatial arm: what the design would cost\n\n");
        s.push_str(&format!(
            "Quasi-LPV form (28)–(30) of the {}-joint arm: {} states, l = N·2N = {} scheduling \
             parameters, {} of them identically zero and {} constant along the trajectory \
             ({} samples). Largest relative residual of the factorisation: {:.1e}.\n\n",
            self.joints,
            self.states,
            self.parameters,
            self.zero_parameters,
            self.constant_parameters,
            self.samples,
            self.factorisation_residual
        ));
        s.push_str(&format!("{}\n\n", self.factorisation));
        s.push_str(&self.singular_value_table());
        s.push_str(&self.order_table());
        s.push_str(&self.timing_table());
        s.push_str(&self.claim());
        s
    }

    fn singular_value_table(&self) -> String {
        let total: f64 = self.singular_values.iter().map(|v| v * v).sum();
        let mut s = String::from(
            "PSM singular values of the normalised data matrix (max-deviation scaling):\n\n\
             | k | σ_k | retained energy | e_k |\n|---:|---:|---:|---:|\n",
        );
        let mut kept = 0.0;
        for (k, v) in self.singular_values.iter().enumerate() {
            kept += v * v;
            let reached = self.energy_orders.iter().any(|o| o.m == k + 1 && k >= TABLE_ROWS);
            if k < TABLE_ROWS || reached {
                let fraction = if total > 0.0 { kept / total } else { 1.0 };
                let error = self.reconstruction_errors.get(k + 1).copied().unwrap_or(0.0);
                s.push_str(&format!(
                    "| {} | {v:.4e} | {fraction:.8} | {error:.3e} |\n",
                    k + 1
                ));
            }
        }
        s.push('\n');
        s
    }

    fn order_table(&self) -> String {
        let mut s = String::from(
            "Order m PSM needs, and the polytopic design it implies (2^m vertices, 2^(m+1) + 1 \
             LMIs):\n\n| retained energy | m | e_m | vertices | LMIs | extrapolated SDP |\n\
             |---:|---:|---:|---:|---:|---:|\n",
        );
        for o in &self.energy_orders {
            let count =
                |c: Option<u64>, log10: f64| c.map_or(format!("≈ 10^{log10:.1}"), |c| c.to_string());
            let log10_vertices = o.m as f64 * std::f64::consts::LOG10_2;
            s.push_str(&format!(
                "| {} | {} | {:.2e} | {} | {} | {} |\n",
                o.fraction,
                o.m,
                o.reconstruction_error,
                count(o.vertices, log10_vertices),
                count(o.lmis, o.log10_lmis),
                o.extrapolated_s.map_or("—".to_string(), duration),
            ));
        }
        s.push('\n');
        s
    }

    fn timing_table(&self) -> String {
        let mut s = format!(
            "{}\nBudget per SDP: {} s.\n\n| m | vertices | LMIs | plant states | variables | \
             preparation (s) | SDP (s) | iterations | status |\n|---:|---:|---:|---:|---:|---:|---:|---:|---|\n",
            self.timed_problem, self.sdp_budget_s
        );
        for t in &self.timings {
            let status = if t.hit_budget {
                format!("{} (budget)", t.status)
            } else {
                t.status.clone()
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {:.3} | {:.3} | {} | {status} |\n",
                t.m,
                t.vertices,
                t.lmis,
                t.plant_states,
                t.variables,
                t.preparation_s,
                t.seconds,
                t.iterations
            ));
        }
        s.push('\n');
        match &self.fit {
            Some(f) => s.push_str(&format!(
                "Fit over {} solved SDPs (least squares in logs): t ≈ {:.3e} s · L^{:.3}.\n\n",
                f.points, f.a, f.b
            )),
            None => s.push_str("Fewer than two SDPs solved: no fit, no extrapolation.\n\n"),
        }
        s
    }

    fn claim(&self) -> String {
        let orders: Vec<String> = self
            .energy_orders
            .iter()
            .map(|o| {
                let time = o
                    .extrapolated_s
                    .map_or(String::new(), |t| format!(", one SDP ≈ {}", duration(t)));
                format!(
                    "{} % of the energy needs m = {} (2^{} vertices, 2^{} + 1 LMIs{time})",
                    o.fraction * 100.0,
                    o.m,
                    o.m,
                    o.m + 1
                )
            })
            .collect();
        format!(
            "The paper's claim (Section IV.4, Table IV) in numbers: on the {}-joint spatial arm the \
             quasi-LPV model has {} scheduling parameters; {}. MB-PD/H∞ on the same arm needs one \
             Riccati γ-iteration on its weighted error plant, with a cost independent of any \
             scheduling parameter count.\n",
            self.joints,
            self.parameters,
            if orders.is_empty() {
                "no energy fraction was asked for".to_string()
            } else {
                orders.join("; ")
            }
        )
    }
}

/// Seconds in the largest sensible unit.
fn duration(seconds: f64) -> String {
    const YEAR: f64 = 365.25 * 86_400.0;
    if !seconds.is_finite() {
        "beyond double precision".to_string()
    } else if seconds < 120.0 {
        format!("{seconds:.3} s")
    } else if seconds < 7_200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 2.0 * 86_400.0 {
        format!("{:.1} h", seconds / 3_600.0)
    } else if seconds < YEAR {
        format!("{:.1} days", seconds / 86_400.0)
    } else {
        format!("{:.2e} years", seconds / YEAR)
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
        assert_eq!((s.samples, s.sdp_budget_s), (601, 10.0));
        assert!(ron::from_str::<SpatialLpvSettings>("(weights: (), bogus: 1)").is_err());
    }

    #[test]
    fn durations_pick_their_unit() {
        assert_eq!(duration(1.5), "1.500 s");
        assert_eq!(duration(600.0), "10.0 min");
        assert_eq!(duration(86_400.0), "24.0 h");
        assert!(duration(1e12).ends_with("years"));
    }
}
