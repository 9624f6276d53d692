//! One SDP of polytopic synthesis on its own, for cost measurements: step 1 (normalisation,
//! each vertex's Riccati γ_opt, the γ₀ scaling) and the first solve of step 2, the γ LMI
//! problem minimised in the plant's coordinates (2^(l+1) + 1 LMIs with R, S ⪯ β I). What
//! [`super::synthesize_polytopic`] adds after it (confirmation, narrowing, centring,
//! reconstruction, certificate) are further SDPs of the same size and smaller ones.

use std::time::Instant;

use super::{LpvError, LpvOptions, PolytopicPlant, gamma, options, plant, scaling};
use crate::sdp::SdpReport;

/// The γ problem of a polytopic plant, solved once and timed.
#[derive(Debug, Clone)]
pub struct GammaProblemSolve {
    /// Its LMIs, 2^(l+1) + 1 for 2^l vertices (without the bounds on R and S).
    pub lmi_count: usize,
    /// The solver's report (status, iterations, variables, solve time).
    pub report: SdpReport,
    /// Wall-clock seconds of step 1.
    pub preparation_s: f64,
    /// Wall-clock seconds of assembling and solving the γ problem.
    pub solve_s: f64,
    /// γ₀ of step 1.
    pub gamma_scale: f64,
}

/// Step 1 and the γ problem of step 2 of [`super`] for `plant` with `options` (the solver's
/// `time_limit_s`, when set, bounds the solve).
pub fn solve_gamma_problem(
    plant: &PolytopicPlant,
    options: &LpvOptions,
) -> Result<GammaProblemSolve, LpvError> {
    options::validate(options)?;
    let start = Instant::now();
    let parts = plant::partitions(plant)?;
    let scaling = scaling::scale(plant, &parts, options)?;
    let preparation_s = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let minimised = gamma::minimise(&scaling.parts, options)?;
    Ok(GammaProblemSolve {
        lmi_count: minimised.lmi_count,
        report: minimised.solved.report,
        preparation_s,
        solve_s: start.elapsed().as_secs_f64(),
        gamma_scale: scaling.gamma_scale,
    })
}
