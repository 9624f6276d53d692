//! Classical gain and phase margins of a SISO loop (`allmargin`): the crossings of `Im L` and
//! `|L| − 1` on the grid, refined by bisection.

use faer::c64;

use super::search::crossings;
use super::{ClassicalMargins, ClosedLoop, Crossing};
use crate::linalg::singular_values;
use crate::{LtiError, StateSpace};

/// `L(0)` is taken as infinite when `σ_min(A) ≤ SINGULAR_TOL σ_max(A)`.
pub const SINGULAR_TOL: f64 = 1e-12;

/// A root of `Im L` is a phase crossover only if `|Im L| ≤ PHASE_RESIDUAL_TOL |L|` there (a
/// sign change through a pole on the imaginary axis leaves a residual of order 1).
pub const PHASE_RESIDUAL_TOL: f64 = 1e-6;

/// Classical gain and phase margins of a SISO loop `L` (negative feedback).
///
/// **Method.** Crossings found on the frequency grid of the module documentation and refined
/// by bisection; `ω = 0` is a phase crossover when `L(0)` is finite, real and negative.
///
/// **Errors.** [`LtiError::Incompatible`] unless `L` is 1×1; [`LtiError::IllPosed`] when
/// `1 + L(∞) = 0`; a failed eigenvalue or singular value computation.
pub fn classical_margins(l: &StateSpace) -> Result<ClassicalMargins, LtiError> {
    if l.noutputs() != 1 || l.ninputs() != 1 {
        return Err(LtiError::Incompatible {
            what: format!(
                "classical margins need a SISO loop, L is {}×{}",
                l.noutputs(),
                l.ninputs()
            ),
        });
    }
    let closed = ClosedLoop::of(l)?;
    let response = |w: f64| -> Result<c64, LtiError> { Ok(l.freq_response(w)?[(0, 0)]) };
    let samples: Vec<(f64, c64)> = closed
        .grid
        .iter()
        .filter_map(|&w| response(w).ok().map(|v| (w, v)))
        .collect();
    let mut gain_margins: Vec<Crossing> = zero_frequency_crossing(l)?.into_iter().collect();
    gain_margins.extend(
        crossings(&samples, response, |v| v.im)?
            .into_iter()
            .filter(|(_, v)| v.re < 0.0 && v.im.abs() <= PHASE_RESIDUAL_TOL * v.norm())
            .map(|(w, v)| Crossing {
                frequency: w,
                margin: 1.0 / v.norm(),
            }),
    );
    let phase_margins = crossings(&samples, response, |v| v.norm() - 1.0)?
        .into_iter()
        .map(|(w, v)| Crossing {
            frequency: w,
            margin: phase_margin_at(v),
        })
        .collect();
    Ok(ClassicalMargins {
        gain_margins,
        phase_margins,
        closed_loop_stable: closed.stable,
    })
}

/// The gain margin at `ω = 0` when `L(0)` is finite, real and negative.
fn zero_frequency_crossing(l: &StateSpace) -> Result<Option<Crossing>, LtiError> {
    if has_integrator(l)? {
        return Ok(None);
    }
    let v = l.freq_response(0.0)?[(0, 0)];
    Ok((v.re < 0.0).then(|| Crossing {
        frequency: 0.0,
        margin: 1.0 / v.norm(),
    }))
}

/// Whether the state matrix is singular to working precision (`L(0)` infinite).
fn has_integrator(l: &StateSpace) -> Result<bool, LtiError> {
    let s = singular_values(l.a().as_ref())?;
    Ok(match (s.first(), s.last()) {
        (Some(&max), Some(&min)) => !(min > SINGULAR_TOL * max),
        _ => false,
    })
}

/// `180° + arg v` wrapped to `(−180°, 180°]`.
fn phase_margin_at(v: c64) -> f64 {
    let margin = 180.0 + v.arg().to_degrees();
    if margin > 180.0 { margin - 360.0 } else { margin }
}
