//! The cost of the polytopic design for m = 0, 1, 2, … PSM directions: the 2^m vertex
//! plants, one γ SDP each ([`crate::lpv::timing::solve_gamma_problem`]), timed, and the fit
//! t ≈ a · L^b in the number of LMIs L = 2^(m+1) + 1.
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
use formats::spatial_lpv::{PowerFit, SdpTiming};
use formats::{CheckedWeights, LpvOptions, Order, PsmOptions, Scaling, SdpStatus};
use lti::{Partitioned, StateSpace};

use super::SpatialLpvError;
use super::factorisation::{affine_basis, input_matrix};
use crate::lpv::PolytopicPlant;
use crate::lpv::timing::solve_gamma_problem;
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

/// The least-squares fit of ln t = ln a + b ln L over the timings that finished within the
/// budget; `None` with fewer than two distinct L.
pub fn fit(timings: &[SdpTiming]) -> Option<PowerFit> {
    let points: Vec<(f64, f64)> = timings
        .iter()
        .filter(|t| !t.hit_budget && t.seconds > 0.0)
        .map(|t| ((t.lmis as f64).ln(), t.seconds.ln()))
        .collect();
    let k = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(sx, sy), (x, y)| (sx + x / k, sy + y / k));
    let sxx: f64 = points.iter().map(|(x, _)| (x - mx) * (x - mx)).sum();
    if points.len() < 2 || !(sxx > 0.0) {
        return None;
    }
    let sxy: f64 = points.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
    let b = sxy / sxx;
    Some(PowerFit {
        a: (my - b * mx).exp(),
        b,
        points: points.len(),
    })
}

/// The γ SDP at m = 0, 1, … (at most `max_m`, [`MAX_VERTEX_ORDER`] and the directions the
/// data have), stopping after a solve or its preparation exceeds `budget_s`, or before an m
/// the fit of the solves so far predicts to exceed it.
pub fn time_orders(
    samples: &[Vec<f64>],
    n: usize,
    weights: &CheckedWeights,
    budget_s: f64,
    max_m: usize,
    progress: &dyn Fn(&str),
) -> Result<Vec<SdpTiming>, SpatialLpvError> {
    let available = samples.len().min(samples.first().map_or(0, Vec::len));
    let mut options = LpvOptions::default();
    options.sdp.time_limit_s = Some(budget_s);
    let mut timings: Vec<SdpTiming> = Vec::new();
    for m in 0..=max_m.min(MAX_VERTEX_ORDER).min(available) {
        if let Some(f) = fit(&timings) {
            let predicted = f.predict(lmi_count(m));
            if predicted > budget_s {
                progress(&format!(
                    "m = {m}: predicted {predicted:.1} s > budget {budget_s} s, stop"
                ));
                break;
            }
        }
        let psm = Psm::fit(samples, &psm_options(m))?;
        let vertices = vertex_plants(&psm, n, weights)?;
        let plant_states = vertices.first().map_or(0, |p| p.sys().nstates());
        progress(&format!("m = {m}: γ SDP over {} vertex plants", vertices.len()));
        let start = Instant::now();
        let solve = solve_gamma_problem(&PolytopicPlant::of(&vertices), &options)
            .map_err(|source| SpatialLpvError::Lpv { m, source })?;
        let total = start.elapsed().as_secs_f64();
        let stopped_by_time = solve.report.status == SdpStatus::IterationLimit
            && solve.report.iterations < options.sdp.max_iter;
        let timing = SdpTiming {
            m,
            vertices: vertices.len(),
            lmis: solve.lmi_count,
            plant_states,
            variables: solve.report.variables,
            iterations: solve.report.iterations,
            seconds: solve.solve_s,
            preparation_s: solve.preparation_s,
            status: format!("{:?}", solve.report.status),
            solved: solve.report.status.is_solved(),
            hit_budget: stopped_by_time || solve.solve_s > budget_s,
        };
        progress(&format!(
            "m = {m}: {} LMIs, {:.3} s ({}), {:.3} s in all",
            timing.lmis, timing.seconds, timing.status, total
        ));
        let stop = timing.hit_budget || timing.preparation_s > budget_s;
        timings.push(timing);
        if stop {
            break;
        }
    }
    Ok(timings)
}
