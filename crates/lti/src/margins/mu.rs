//! Bounds on the structured singular value μ of a matrix for diagonal complex perturbations:
//! a D-scaled upper bound minimised by coordinate descent, and a lower bound from aligned
//! singular vectors.

use faer::{Mat, c64};

use super::search::golden_max;
use crate::LtiError;
use crate::linalg::sigma_max_complex;

/// Half width of the golden-section search for each log-scaling `x_i` of the μ upper bound.
const SCALING_RANGE: f64 = 30.0;

/// Width to which each log-scaling `x_i` is located.
const SCALING_TOL: f64 = 1e-9;

/// Coordinate-descent sweeps stop when a sweep lowers the μ upper bound by less than this,
/// relative, or after [`MAX_SWEEPS`].
const SWEEP_TOL: f64 = 1e-12;

/// Maximum number of coordinate-descent sweeps over the scalings.
const MAX_SWEEPS: usize = 50;

/// `S − I/2`.
pub(super) fn centred(s: &Mat<c64>) -> Mat<c64> {
    Mat::from_fn(s.nrows(), s.ncols(), |i, j| {
        if i == j { s[(i, j)] - 0.5 } else { s[(i, j)] }
    })
}

/// Upper and lower bounds of `μ_Δ(M)` for `Δ` diagonal complex.
pub(super) struct MuBounds {
    pub(super) upper: f64,
    pub(super) lower: f64,
}

/// The bounds of the module documentation.
pub(super) fn mu_bounds(m: &Mat<c64>) -> Result<MuBounds, LtiError> {
    let scaled = scale(m, &optimal_scaling(m)?);
    let svd = scaled.svd().map_err(|_| LtiError::NoConvergence {
        routine: "complex singular value decomposition",
    })?;
    let (u, v) = (svd.U().col(0), svd.V().col(0));
    let phases: Vec<c64> = (0..m.nrows())
        .map(|i| {
            let z = v[i] * u[i].conj();
            if z.norm() > 0.0 {
                z / z.norm()
            } else {
                c64::new(1.0, 0.0)
            }
        })
        .collect();
    let aligned = Mat::from_fn(m.nrows(), m.ncols(), |i, j| phases[i] * m[(i, j)]);
    let spectral_radius = aligned
        .eigenvalues()
        .map_err(|_| LtiError::NoConvergence {
            routine: "complex eigenvalues",
        })?
        .iter()
        .map(|l| l.norm())
        .fold(0.0, f64::max);
    let diagonal = (0..m.nrows()).map(|i| m[(i, i)].norm()).fold(0.0, f64::max);
    Ok(MuBounds {
        upper: svd.S()[0].re,
        lower: spectral_radius.max(diagonal),
    })
}

/// `D M D⁻¹` with `D = diag(e^{x_i})`.
fn scale(m: &Mat<c64>, x: &[f64]) -> Mat<c64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| m[(i, j)] * (x[i] - x[j]).exp())
}

/// The log-scalings `x` (with `x_0 = 0`) minimising `σ̄(e^X M e^{−X})`, by coordinate descent
/// with golden-section line searches.
fn optimal_scaling(m: &Mat<c64>) -> Result<Vec<f64>, LtiError> {
    let sigma = |x: &[f64]| sigma_max_complex(scale(m, x).as_ref());
    let mut x = vec![0.0; m.nrows()];
    let mut best = sigma(&x)?;
    for _ in 0..MAX_SWEEPS {
        let before = best;
        for i in 1..x.len() {
            let mut trial = x.clone();
            let (lo, hi) = (x[i] - SCALING_RANGE, x[i] + SCALING_RANGE);
            let (xi, value) = golden_max(
                |t| {
                    trial[i] = t;
                    Ok(-sigma(&trial)?)
                },
                lo,
                hi,
                SCALING_TOL,
            )?;
            if -value < best {
                (x[i], best) = (xi, -value);
            }
        }
        if !(before - best > SWEEP_TOL * before) {
            break;
        }
    }
    Ok(x)
}
