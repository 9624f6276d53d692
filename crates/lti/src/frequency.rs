//! Frequency grids and singular-value curves (MATLAB's `sigma`).
//!
//! The grid is logarithmic over the span of the systems' dynamics, with extra points around
//! every lightly damped pole (where `σ(jω)` changes fastest) and around every local maximum of
//! the largest singular value found on it. The zeros of the loop functions are the poles of
//! the plant and the controller (for `S`) or close to them; passing those systems to
//! [`adaptive_grid`] places points near them too.

use faer::c64;

use crate::{LtiError, StateSpace};

/// Points per decade of the base grid.
pub const POINTS_PER_DECADE: usize = 40;
/// Damping ratio below which a pole gets extra points around its natural frequency.
pub const LIGHT_DAMPING: f64 = 0.3;
/// Widest grid, in decades: a wider range keeps its lower end and is cut to this width.
pub const MAX_DECADES: f64 = 30.0;
/// Extra points placed on each side of a lightly damped pole or a peak.
const EXTRA_POINTS: usize = 12;

/// The frequency range covering the dynamics of `systems`: a decade below the slowest
/// nonzero pole and a decade above the fastest, or `[1e-2, 1e2]` rad/s without poles.
pub fn dynamics_range(systems: &[&StateSpace]) -> Result<(f64, f64), LtiError> {
    let mut lo = f64::INFINITY;
    let mut hi = 0.0_f64;
    for sys in systems {
        for p in sys.poles()? {
            let w = p.norm();
            if w > 1e-12 {
                lo = lo.min(w);
                hi = hi.max(w);
            }
        }
    }
    if !(hi > 0.0) {
        return Ok((1e-2, 1e2));
    }
    Ok((lo / 10.0, hi * 10.0))
}

/// A sorted logarithmic grid over `range` (or [`dynamics_range`] of `systems`, at most
/// [`MAX_DECADES`] wide) with
/// [`POINTS_PER_DECADE`] points per decade, plus points clustered around the natural
/// frequency `ω_n` of every pole with damping below [`LIGHT_DAMPING`]: at `ω_n (1 ± t ζ)` for
/// `t` up to 4 (the half-power band of a resonance is `ω_n (1 ± ζ)`).
pub fn adaptive_grid(systems: &[&StateSpace], range: Option<(f64, f64)>) -> Result<Vec<f64>, LtiError> {
    let (lo, hi) = match range {
        Some(r) => r,
        None => dynamics_range(systems)?,
    };
    let lo = if lo > 0.0 && lo.is_finite() { lo } else { 1e-12 };
    let decades = (hi.min(f64::MAX).log10() - lo.log10()).clamp(0.0, MAX_DECADES);
    let hi = lo * 10f64.powf(decades);
    let count = ((decades * POINTS_PER_DECADE as f64).ceil() as usize).max(2);
    let mut grid: Vec<f64> = (0..=count)
        .map(|k| lo * 10f64.powf(decades * k as f64 / count as f64))
        .collect();
    for sys in systems {
        for p in sys.poles()? {
            let wn = p.norm();
            let zeta = if wn > 0.0 { -p.re / wn } else { 1.0 };
            if wn > 0.0 && zeta.abs() < LIGHT_DAMPING && p.im >= 0.0 {
                let width = zeta.abs().max(1e-6);
                for t in 0..=EXTRA_POINTS {
                    let offset = 4.0 * width * t as f64 / EXTRA_POINTS as f64;
                    grid.extend([wn * (1.0 + offset), wn / (1.0 + offset)]);
                }
            }
        }
    }
    Ok(tidy(grid, lo, hi))
}

/// Sorted, within `[lo, hi]`, without near-duplicates.
fn tidy(mut grid: Vec<f64>, lo: f64, hi: f64) -> Vec<f64> {
    grid.retain(|w| *w >= lo && *w <= hi && w.is_finite());
    grid.sort_by(f64::total_cmp);
    grid.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs());
    grid
}

/// Singular values of a system over a frequency grid.
#[derive(Debug, Clone, PartialEq)]
pub struct SigmaCurves {
    /// Frequencies (rad/s), increasing.
    pub omega: Vec<f64>,
    /// `values[k]` are the singular values of `G(jω_k)`, decreasing.
    pub values: Vec<Vec<f64>>,
}

impl SigmaCurves {
    /// `σ̄(G(jω_k))` for each `k`.
    pub fn largest(&self) -> Vec<f64> {
        self.values
            .iter()
            .map(|v| v.first().copied().unwrap_or(0.0))
            .collect()
    }
}

/// The singular values of `G(jω)` on `grid`, with [`EXTRA_POINTS`] points added on each side
/// of every local maximum of `σ̄` (between its neighbours), so that the peaks are drawn.
pub fn sigma(g: &StateSpace, grid: &[f64]) -> Result<SigmaCurves, LtiError> {
    let values = grid
        .iter()
        .map(|&w| singular_values_at(g, w))
        .collect::<Result<Vec<_>, _>>()?;
    let first = |v: &Vec<f64>| v.first().copied().unwrap_or(0.0);
    let mut extra = Vec::new();
    for k in 1..grid.len().saturating_sub(1) {
        if first(&values[k]) >= first(&values[k - 1]) && first(&values[k]) >= first(&values[k + 1]) {
            for t in 1..EXTRA_POINTS {
                let f = t as f64 / EXTRA_POINTS as f64;
                extra.push(grid[k - 1] + f * (grid[k] - grid[k - 1]));
                extra.push(grid[k] + f * (grid[k + 1] - grid[k]));
            }
        }
    }
    if extra.is_empty() {
        return Ok(SigmaCurves {
            omega: grid.to_vec(),
            values,
        });
    }
    let mut points: Vec<(f64, Vec<f64>)> = grid.iter().copied().zip(values).collect();
    for w in extra {
        points.push((w, singular_values_at(g, w)?));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    points.dedup_by(|a, b| (a.0 - b.0).abs() <= 1e-12 * b.0.abs());
    let (omega, values) = points.into_iter().unzip();
    Ok(SigmaCurves { omega, values })
}

/// The singular values of `G(jω)`, decreasing.
pub fn singular_values_at(g: &StateSpace, omega: f64) -> Result<Vec<f64>, LtiError> {
    let response = g.transfer_at(c64::new(0.0, omega))?;
    if response.nrows() == 0 || response.ncols() == 0 {
        return Ok(Vec::new());
    }
    response.singular_values().map_err(|_| LtiError::NoConvergence {
        routine: "complex singular values",
    })
}
