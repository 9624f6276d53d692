//! How usable a delivered controller is: the spread of its poles and its largest gain.
//! Near the infimum of a singular problem the controllers get very fast poles and very high
//! gains (MATLAB's `hinfsyn` backs off from the optimum for this, its `gamTry`).

use lti::{HinfNormOptions, StateSpace, hinf_norm};

pub use formats::ControllerConditioning;

/// Frequencies of the grid for an unstable controller's peak gain, per decade of its pole
/// magnitudes (the grid spans them with two decades to spare on each side).
const GRID_PER_DECADE: f64 = 40.0;

/// Relative tolerance of the level-set peak gain of a stable controller (a diagnostic, not
/// a certificate).
const GAIN_REL_TOL: f64 = 1e-6;

/// The poles' magnitudes and abscissa and the peak gain of `k` (NaN where they cannot be
/// computed).
pub fn conditioning(k: &StateSpace) -> ControllerConditioning {
    let static_gain = lti::linalg::sigma_max(k.d().as_ref()).unwrap_or(f64::NAN);
    if k.nstates() == 0 {
        return ControllerConditioning {
            slowest_pole: 0.0,
            fastest_pole: 0.0,
            pole_abscissa: f64::NEG_INFINITY,
            peak_gain: static_gain,
        };
    }
    let Ok(poles) = k.poles() else {
        return ControllerConditioning {
            slowest_pole: f64::NAN,
            fastest_pole: f64::NAN,
            pole_abscissa: f64::NAN,
            peak_gain: f64::NAN,
        };
    };
    let magnitudes = poles.iter().map(|l| l.norm());
    let slowest = magnitudes.clone().fold(f64::INFINITY, f64::min);
    let fastest = magnitudes.fold(0.0, f64::max);
    let abscissa = poles.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let peak_gain = if abscissa < 0.0 {
        let options = HinfNormOptions {
            rel_tol: GAIN_REL_TOL,
            ..Default::default()
        };
        hinf_norm(k, options).map_or_else(|_| grid_peak(k, slowest, fastest, static_gain), |n| n.value)
    } else {
        grid_peak(k, slowest, fastest, static_gain)
    };
    ControllerConditioning {
        slowest_pole: slowest,
        fastest_pole: fastest,
        pole_abscissa: abscissa,
        peak_gain,
    }
}

/// The largest σ̄(K(jω)) over a logarithmic grid from 1e-2 of the slowest to 1e2 of the
/// fastest pole magnitude, ω = 0 and the high-frequency limit σ̄(D_K).
fn grid_peak(k: &StateSpace, slowest: f64, fastest: f64, static_gain: f64) -> f64 {
    let lo = (slowest.max(1e-12) * 1e-2).log10();
    let hi = (fastest.max(1e-12) * 1e2).log10();
    let points = (((hi - lo) * GRID_PER_DECADE).ceil() as usize).clamp(2, 4000);
    let mut peak = static_gain;
    for i in 0..=points {
        let omega = 10f64.powf(lo + (hi - lo) * i as f64 / points as f64);
        if let Ok(s) = k.sigma_max(omega) {
            peak = peak.max(s);
        }
    }
    if let Ok(s) = k.sigma_max(0.0) {
        peak = peak.max(s);
    }
    peak
}
