//! The cost of one γ SDP of the polytopic design with m PSM directions: the 2^m vertex
//! plants and their γ problem ([`crate::lpv::timing::solve_gamma_problem`]).
//!
//! 1. [`full_solve`]: the γ SDP at m = 0 solved to the tolerance (or stopped by its wall-clock
//!    limit), for the number of interior-point iterations a solve takes.
//! 2. [`time_iterations`]: the γ SDP at m = 0, 1, 2, … stopped after a few iterations, for the
//!    seconds t_it of one iteration at L = 2^(m+1) + 1 LMIs, within a budget.
//! 3. [`fit`]: t_it ≈ a · L^b (least squares in logs); [`extrapolate`]: one SDP at the m of an
//!    energy fraction costs (iterations of step 1) × t_it(L).
//!
//! This is the cost of one SDP of the synthesis; a full synthesis (confirmation, bisection,
//! centring, per-vertex reconstruction) solves several.
//!
//! **Vertex plants**, as [`crate::lpv_hinf`] builds them for the planar arm: A(θ_k) from the
//! PSM map of the first m directions ([`Psm::map_affine`] with the N-joint basis of
//! [`super::factorisation::affine_basis`]) at each vertex θ_k of the θ box, the error model
//! ė = A(θ_k) e − B u_K with y = e, and the weighted interconnection of
//! [`weighted_plant`]. (The remainder r and the attitude's own dependence are left to the
//! feedforward, as q̈_d in (39).)

use std::time::Instant;

use faer::Mat;
use ffsms::nalgebra::DMatrix;
use formats::spatial_lpv::{EnergyOrder, Extrapolation, FullSolve, IterationTiming, PowerFit};
use formats::{CheckedWeights, LpvOptions, Order, PsmOptions, Scaling};
use lti::{Partitioned, StateSpace};

use super::SpatialLpvError;
use super::factorisation::{affine_basis, input_matrix};
use crate::lpv::PolytopicPlant;
use crate::lpv::timing::{GammaProblemSolve, solve_gamma_problem};
use crate::mbpd_hinf::weighted_plant;
use crate::psm::{MAX_VERTEX_ORDER, Psm};

/// The relative margin of the θ box (as designs/lpv_hinf.ron).
pub const BOX_MARGIN: f64 = 0.1;

/// The PSM options of the reduction to m directions: max-deviation scaling, as
/// designs/lpv_hinf.ron.
pub fn psm_options(m: usize) -> PsmOptions {
    PsmOptions {
        scaling: Scaling::MaxDeviation,
        order: Order::Count(m),
        margin: BOX_MARGIN,
    }
}

fn to_faer(m: &DMatrix<f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)])
}

/// The 2^m weighted vertex plants of the module documentation for the reduction `psm` of an
/// N-joint arm's ρ samples.
pub fn vertex_plants(
    psm: &Psm,
    n: usize,
    weights: &CheckedWeights,
) -> Result<Vec<Partitioned>, SpatialLpvError> {
    let (a0, basis) = affine_basis(n);
    let basis: Vec<Mat<f64>> = basis.iter().map(to_faer).collect();
    let mapped = psm.map_affine(to_faer(&a0).as_ref(), &basis)?;
    let minus_b = to_faer(&(-input_matrix(n)));
    mapped
        .vertices()?
        .into_iter()
        .map(|vertex| {
            let g = StateSpace::new(
                vertex.a,
                minus_b.clone(),
                lti::linalg::eye(2 * n),
                Mat::zeros(2 * n, n),
            )?;
            Ok(weighted_plant(&g, weights)?)
        })
        .collect()
}

/// 2^(m+1) + 1, the LMIs of 2^m vertices.
pub fn lmi_count(m: usize) -> f64 {
    2f64.powi(m as i32 + 1) + 1.0
}

/// The vertex plants of m directions and their γ problem solved with `options`, with the
/// wall-clock seconds of the whole (vertex plants included).
fn solve_at(
    samples: &[Vec<f64>],
    n: usize,
    weights: &CheckedWeights,
    m: usize,
    options: &LpvOptions,
) -> Result<(Vec<Partitioned>, GammaProblemSolve, f64), SpatialLpvError> {
    let start = Instant::now();
    let psm = Psm::fit(samples, &psm_options(m))?;
    let vertices = vertex_plants(&psm, n, weights)?;
    let solve = solve_gamma_problem(&PolytopicPlant::of(&vertices), options)
        .map_err(|source| SpatialLpvError::Lpv { m, source })?;
    Ok((vertices, solve, start.elapsed().as_secs_f64()))
}

/// The γ SDP at m = 0 solved to the tolerance within `limit_s` wall-clock seconds, and the
/// vertex plants' state count.
pub fn full_solve(
    samples: &[Vec<f64>],
    n: usize,
    weights: &CheckedWeights,
    limit_s: f64,
) -> Result<(FullSolve, usize), SpatialLpvError> {
    let mut options = LpvOptions::default();
    options.sdp.time_limit_s = Some(limit_s);
    let (vertices, solve, _) = solve_at(samples, n, weights, 0, &options)?;
    let report = &solve.report;
    let full = FullSolve {
        converged: report.status.is_solved(),
        iterations: report.iterations,
        seconds: solve.solve_s,
        solver_seconds: report.solve_time_s,
        preparation_s: solve.preparation_s,
        status: format!("{:?}", report.status),
        lmis: solve.lmi_count,
        variables: report.variables,
        limit_s,
    };
    Ok((full, vertices.first().map_or(0, |p| p.sys().nstates())))
}

/// The γ SDP at m = 0, 1, … (at most [`MAX_VERTEX_ORDER`] and the directions the data have),
/// each stopped after `iterations` interior-point iterations, within `budget_s` wall-clock
/// seconds for all of them: m stops growing after a point that exceeds what is left of the
/// budget (or that the budget stopped), or before an m whose point the fit of the complete
/// points so far predicts to exceed it (the last point's seconds scaled by the fitted t_it).
pub fn time_iterations(
    samples: &[Vec<f64>],
    n: usize,
    weights: &CheckedWeights,
    iterations: u32,
    budget_s: f64,
    progress: &dyn Fn(&str),
) -> Result<Vec<IterationTiming>, SpatialLpvError> {
    let available = samples.len().min(samples.first().map_or(0, Vec::len));
    let start = Instant::now();
    let mut points: Vec<IterationTiming> = Vec::new();
    for m in 0..=MAX_VERTEX_ORDER.min(available) {
        let remaining = budget_s - start.elapsed().as_secs_f64();
        if remaining <= 0.0 {
            break;
        }
        if let (Some(f), Some(last)) = (fit(&points), points.last()) {
            let predicted = last.total_s * f.predict(lmi_count(m)) / f.predict(last.lmis as f64);
            if predicted > remaining {
                progress(&format!(
                    "m = {m}: predicted {predicted:.1} s > the {remaining:.1} s left of the budget, stop"
                ));
                break;
            }
        }
        progress(&format!(
            "m = {m}: {iterations} iterations of the γ SDP over {} vertex plants",
            1usize << m
        ));
        let mut options = LpvOptions::default();
        options.sdp.max_iter = iterations;
        options.sdp.time_limit_s = Some(remaining);
        let (vertices, solve, total_s) = solve_at(samples, n, weights, m, &options)?;
        let report = &solve.report;
        let complete = report.iterations >= iterations || report.status.is_solved();
        let point = IterationTiming {
            m,
            vertices: vertices.len(),
            lmis: solve.lmi_count,
            variables: report.variables,
            iterations: report.iterations,
            seconds_per_iteration: report.solve_time_s / f64::from(report.iterations.max(1)),
            preparation_s: solve.preparation_s,
            total_s,
            complete: complete && report.iterations > 0,
        };
        progress(&format!(
            "m = {m}: {} LMIs, {:.3} s per iteration, {:.1} s in all",
            point.lmis, point.seconds_per_iteration, point.total_s
        ));
        let stop = !point.complete || point.total_s > remaining;
        points.push(point);
        if stop {
            break;
        }
    }
    Ok(points)
}

/// The least-squares fit of ln t_it = ln a + b ln L over the complete points; `None` with
/// fewer than two distinct L.
pub fn fit(points: &[IterationTiming]) -> Option<PowerFit> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.complete && p.seconds_per_iteration > 0.0)
        .map(|p| ((p.lmis as f64).ln(), p.seconds_per_iteration.ln()))
        .collect();
    let k = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x / k, sy + y / k));
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    if logs.len() < 2 || !(sxx > 0.0) {
        return None;
    }
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let b = sxy / sxx;
    Some(PowerFit {
        a: (my - b * mx).exp(),
        b,
        points: logs.len(),
    })
}

/// One γ SDP at the m of each energy order: the full solve's iterations (a lower bound when
/// it did not converge) × t_it(L) of `fit`.
pub fn extrapolate(fit: Option<&PowerFit>, full: &FullSolve, orders: &[EnergyOrder]) -> Vec<Extrapolation> {
    orders
        .iter()
        .map(|o| {
            let per_iteration = fit.map(|f| f.predict_log10(o.log10_lmis));
            Extrapolation {
                fraction: o.fraction,
                m: o.m,
                log10_lmis: o.log10_lmis,
                iterations: full.iterations,
                iterations_lower_bound: !full.converged,
                seconds_per_iteration: per_iteration,
                seconds: per_iteration.map(|t| f64::from(full.iterations) * t),
            }
        })
        .collect()
}
