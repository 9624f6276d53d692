//! What LPV/H∞ (Section III.3, IV.3) would cost on a spatial arm: the settings of the
//! measurement (the `lpv` field of a study scenario), its two results and the report section
//! they render. The measurement itself is `synth::spatial_lpv`.
//!
//! The quasi-LPV form (28)–(30) of an N-joint arm has 2N states and N·2N scheduling
//! parameters; PSM keeps m directions; the polytopic design then has 2^m vertices and
//! 2^(m+1) + 1 LMIs (Section IV.3). [`SpatialLpvMeasurement`] is the reduction (fast, measured
//! live by `cargo xtask evaluate`); [`SpatialLpvCost`] is the cost of one γ SDP of that design
//! (slow, measured by `cargo xtask lpv-cost` into a file that the report reads).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::HinfWeights;
use crate::error::{FormatError, io};
use crate::ron_text::{parse_ron, write_ron_atomically};
use crate::weights::WeightBlock;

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

/// The order m PSM needs for one retained energy fraction, and the design it implies.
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
}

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

/// The reduction: the quasi-LPV model's size, the PSM singular values and the m each energy
/// fraction needs.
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
    /// m for each energy fraction.
    pub energy_orders: Vec<EnergyOrder>,
    /// Wall-clock seconds the reduction took.
    pub seconds: f64,
    /// The factorisation, in words.
    pub factorisation: String,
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

/// How many leading singular values the report tabulates.
const TABLE_ROWS: usize = 20;

/// Seconds in a (Julian) year.
const YEAR_S: f64 = 365.25 * 86_400.0;

impl SpatialLpvMeasurement {
    /// The report section (Markdown): factorisation, parameter count, singular values and
    /// the m / vertices / LMIs table; then, with `cost`, the full solve, the per-iteration
    /// table, the fit, the extrapolation per energy fraction and where it was measured, or
    /// without it a sentence saying how to measure it; last the paper's claim in numbers,
    /// written to be followed by the caller's "MB-PD/H∞ took X ms here.".
    pub fn markdown(&self, cost: Option<&SpatialLpvCost>) -> String {
        let mut s = String::new();
        s.push_str("## LPV/H∞ on the spatial arm: what the design would cost\n\n");
        s.push_str(&format!(
            "Quasi-LPV form (28)–(30) of the {}-joint arm: {} states, l = N·2N = {} scheduling \
             parameters, {} of them identically zero and {} constant along the trajectory \
             ({} samples, reduced in {:.3} s). Largest relative residual of the factorisation: \
             {:.1e}.\n\n",
            self.joints,
            self.states,
            self.parameters,
            self.zero_parameters,
            self.constant_parameters,
            self.samples,
            self.seconds,
            self.factorisation_residual
        ));
        s.push_str(&format!("{}\n\n", self.factorisation));
        s.push_str(&self.singular_value_table());
        s.push_str(&self.order_table());
        match cost {
            Some(c) => s.push_str(&c.markdown(&self.energy_orders)),
            None => s.push_str(
                "The cost of its SDPs was not measured here (it takes up to half an hour): \
                 `cargo xtask lpv-cost --scenario designs/spatial_scenario.ron --out \
                 designs/spatial_lpv_cost.ron` measures it, and the report then reads that file.\n\n",
            ),
        }
        s.push_str(&self.claim(cost));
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
             LMIs):\n\n| retained energy | m | e_m | vertices | LMIs |\n|---:|---:|---:|---:|---:|\n",
        );
        for o in &self.energy_orders {
            s.push_str(&format!(
                "| {} | {} | {:.2e} | {} | {} |\n",
                o.fraction,
                o.m,
                o.reconstruction_error,
                vertex_count(o),
                lmi_count(o),
            ));
        }
        s.push('\n');
        s
    }

    fn claim(&self, cost: Option<&SpatialLpvCost>) -> String {
        let orders: Vec<String> = self
            .energy_orders
            .iter()
            .map(|o| {
                format!(
                    "m = {} and 2^{} = {} vertices ({} LMIs) to retain {} % of the scheduling \
                     data's energy",
                    o.m,
                    o.m,
                    vertex_count(o),
                    lmi_count(o),
                    o.fraction * 100.0
                )
            })
            .collect();
        let times: Vec<String> = cost
            .map(|c| {
                c.extrapolations
                    .iter()
                    .filter_map(|e| {
                        e.seconds.map(|t| {
                            format!(
                                "{} {} at m = {}",
                                if e.iterations_lower_bound {
                                    "at least"
                                } else {
                                    "about"
                                },
                                duration(t),
                                e.m
                            )
                        })
                    })
                    .collect()
            })
            .unwrap_or_default();
        let time = if times.is_empty() {
            "the time of each SDP of the design was not measured here".to_string()
        } else {
            format!(
                "each SDP of the design (a full synthesis solves several) would take {} \
                 here (extrapolated from the per-iteration timing)",
                times.join(" and ")
            )
        };
        format!(
            "The paper's claim (Section IV.4, Table IV) in numbers: LPV/H∞ on the {}-DOF spatial \
             arm ({} scheduling parameters) needs {}; {}, against MB-PD/H∞'s single Riccati \
             γ-iteration on one weighted plant, whose cost no scheduling parameter count enters.",
            self.joints,
            self.parameters,
            if orders.is_empty() {
                "an m no energy fraction was asked for".to_string()
            } else {
                orders.join(", and ")
            },
            time
        )
    }
}

impl SpatialLpvCost {
    /// The cost part of [`SpatialLpvMeasurement::markdown`], with the vertex and LMI counts of
    /// `orders` (the reduction's energy orders).
    fn markdown(&self, orders: &[EnergyOrder]) -> String {
        let f = &self.full_solve;
        let mut s = format!(
            "{}\n\nVertex plants: {} states each ({}-joint {}; weights {}).\n\n",
            self.timed_problem, self.plant_states, self.joints, self.robot, self.weights
        );
        s.push_str(&format!(
            "Full γ SDP at m = 0 (1 vertex, {} LMIs, {} variables; limit {} s): {} after {} \
             iterations in {:.1} s (solver {:.1} s, {:.3} s per iteration on average with its \
             initialisation; preparation {:.3} s), status {}.\n\n",
            f.lmis,
            f.variables,
            f.limit_s,
            if f.converged {
                "converged"
            } else {
                "did not converge"
            },
            f.iterations,
            f.seconds,
            f.solver_seconds,
            f.solver_seconds / f64::from(f.iterations.max(1)),
            f.preparation_s,
            f.status
        ));
        s.push_str(&format!(
            "Per-iteration timing ({} interior-point iterations per point, budget {} s for all \
             points):\n\n| m | vertices | LMIs | variables | iterations | s / iteration | \
             preparation (s) | point (s) |\n|---:|---:|---:|---:|---:|---:|---:|---:|\n",
            self.timing_iterations, self.sdp_budget_s
        ));
        for p in &self.points {
            s.push_str(&format!(
                "| {} | {} | {} | {} | {}{} | {:.3} | {:.3} | {:.1} |\n",
                p.m,
                p.vertices,
                p.lmis,
                p.variables,
                p.iterations,
                if p.complete { "" } else { " (budget)" },
                p.seconds_per_iteration,
                p.preparation_s,
                p.total_s
            ));
        }
        s.push('\n');
        match &self.fit {
            Some(fit) => s.push_str(&format!(
                "Fit over {} points (least squares in logs): t_it ≈ {:.3e} s · L^{:.3}.\n\n",
                fit.points, fit.a, fit.b
            )),
            None => s.push_str("Fewer than two complete points: no fit, no extrapolation.\n\n"),
        }
        let charged = if f.converged {
            format!("the {} iterations of the full m = 0 solve", f.iterations)
        } else {
            format!(
                "the {} iterations the full m = 0 solve ran before it stopped without converging \
                 ({}), a lower bound",
                f.iterations, f.status
            )
        };
        s.push_str(&format!(
            "Extrapolated cost of one γ SDP at the m of each energy fraction: iterations × t_it(L), \
             with {charged}. \
             This is one SDP of the synthesis: a full synthesis (confirmation, bisection, \
             centring, per-vertex reconstruction) solves several.\n\n| retained energy | m | \
             vertices | LMIs | t_it (s) | one SDP (s) | (h) | (years) |\n\
             |---:|---:|---:|---:|---:|---:|---:|---:|\n"
        ));
        for e in &self.extrapolations {
            let order = orders.iter().find(|o| o.m == e.m && o.fraction == e.fraction);
            let bound = if e.iterations_lower_bound { "≥ " } else { "" };
            let cell = |v: Option<f64>, scale: f64| {
                v.map_or("—".to_string(), |v| format!("{bound}{:.3e}", v / scale))
            };
            s.push_str(&format!(
                "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
                e.fraction,
                e.m,
                order.map_or(format!("2^{}", e.m), vertex_count),
                order.map_or(format!("2^{} + 1", e.m + 1), lmi_count),
                e.seconds_per_iteration
                    .map_or("—".to_string(), |t| format!("{t:.3e}")),
                cell(e.seconds, 1.0),
                cell(e.seconds, 3_600.0),
                cell(e.seconds, YEAR_S),
            ));
        }
        let p = &self.provenance;
        s.push_str(&format!(
            "\nMeasured by `cargo xtask lpv-cost` on {}, commit {}, {} ({} threads available).\n\n",
            p.date_utc, p.toolchain, p.machine, p.available_parallelism
        ));
        s
    }
}

/// 2^m, exact or as a power of ten.
fn vertex_count(o: &EnergyOrder) -> String {
    o.vertices.map_or(
        format!("≈ 10^{:.1}", o.m as f64 * std::f64::consts::LOG10_2),
        |c| c.to_string(),
    )
}

/// 2^(m+1) + 1, exact or as a power of ten.
fn lmi_count(o: &EnergyOrder) -> String {
    o.lmis
        .map_or(format!("≈ 10^{:.1}", o.log10_lmis), |c| c.to_string())
}

/// Seconds in the largest sensible unit.
fn duration(seconds: f64) -> String {
    if !seconds.is_finite() {
        "beyond double precision".to_string()
    } else if seconds < 120.0 {
        format!("{seconds:.3} s")
    } else if seconds < 7_200.0 {
        format!("{:.1} min", seconds / 60.0)
    } else if seconds < 2.0 * 86_400.0 {
        format!("{:.1} h", seconds / 3_600.0)
    } else if seconds < YEAR_S {
        format!("{:.1} days", seconds / 86_400.0)
    } else {
        format!("{:.2e} years", seconds / YEAR_S)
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

    #[test]
    fn durations_pick_their_unit() {
        assert_eq!(duration(1.5), "1.500 s");
        assert_eq!(duration(600.0), "10.0 min");
        assert_eq!(duration(86_400.0), "24.0 h");
        assert!(duration(1e12).ends_with("years"));
    }
}
