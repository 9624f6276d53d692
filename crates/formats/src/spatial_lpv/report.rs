//! The report section of the LPV/H∞ measurement (Markdown): the reduction, and with a cost
//! file the SDP timings, the fit, the extrapolation and the paper's claim in numbers.

use super::{EnergyOrder, SpatialLpvCost, SpatialLpvMeasurement};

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
    fn durations_pick_their_unit() {
        assert_eq!(duration(1.5), "1.500 s");
        assert_eq!(duration(600.0), "10.0 min");
        assert_eq!(duration(86_400.0), "24.0 h");
        assert!(duration(1e12).ends_with("years"));
    }
}
