//! H∞ norm of a stable system by the level-set method of Bruinsma and Steinbuch (1990).
//!
//! For a level γ above `σ̄(D)` the Hamiltonian
//!
//! ```text
//! M(γ) = [ A − B R⁻¹ Dᵀ C        −γ B R⁻¹ Bᵀ        ]     R = DᵀD − γ²I
//!        [ γ Cᵀ S⁻¹ C            −Aᵀ + Cᵀ D R⁻¹ Bᵀ  ]     S = DDᵀ − γ²I
//! ```
//!
//! has an eigenvalue `jω` exactly when γ is a singular value of `G(jω)`. Starting from a
//! lower bound, each step raises the level to `(1 + 2 tol) γ_lb`, finds the frequencies where
//! the singular values cross it, and evaluates `σ̄(G)` at the midpoints of the intervals
//! between them. When `M` has no imaginary eigenvalue, `γ_lb ≤ ‖G‖∞ ≤ (1 + 2 tol) γ_lb`.
//!
//! Candidate imaginary eigenvalues are taken with a loose threshold on their real part, and
//! the best interval is refined by golden-section search, so rounding in the eigenvalues of
//! badly scaled Hamiltonians does not hide a crossing. Where a proof is needed (controller
//! certificates), the upper bound is confirmed by a second route, the bounded-real Riccati
//! equation (see `synth`).

use crate::linalg::{eigenvalues, eye, hcat, sigma_max_complex, solve, vcat};
use crate::{LtiError, Matrix, StateSpace};

/// Relative real part `|Re λ|/|λ|` below which an eigenvalue of `M(γ)` is treated as a
/// possible crossing.
pub const CANDIDATE_TOL: f64 = 0.05;

/// Settings of the level-set iteration.
#[derive(Debug, Clone, Copy)]
pub struct HinfNormOptions {
    /// Relative tolerance: the true norm lies in `[value, value (1 + 2 rel_tol)]`.
    pub rel_tol: f64,
    /// Maximum number of level-set steps.
    pub max_iterations: usize,
}

impl Default for HinfNormOptions {
    fn default() -> Self {
        Self {
            rel_tol: 1e-9,
            max_iterations: 60,
        }
    }
}

/// Result of [`hinf_norm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HinfNorm {
    /// A value of `σ̄(G(jω))` actually attained (a lower bound of the norm).
    pub value: f64,
    /// The last level at which `M(γ)` showed no imaginary eigenvalue in double precision: an
    /// upper bound in exact arithmetic. Rounding can hide a crossing of an ill-conditioned
    /// peak, so where a proof is needed, confirm it by a second route (the bounded-real
    /// lemma, `synth::riccati::bounded_real`).
    pub upper: f64,
    /// The frequency (rad/s) at which `value` is attained (`f64::INFINITY` for `σ̄(D)`).
    pub peak_frequency: f64,
    /// Level-set steps taken.
    pub iterations: usize,
}

/// H∞ norm of a stable system; an unstable system is an error ([`LtiError::Unstable`]).
///
/// **Purpose.** `‖G‖∞ = sup_ω σ̄(G(jω))` with the frequency where it is attained.
///
/// **Method.** The level-set (Bruinsma–Steinbuch) iteration: at a level γ below the norm the
/// Hamiltonian `M(γ)` has imaginary eigenvalues `jω`; σ̄ is evaluated at the midpoints of the
/// intervals they bound, and the largest value found is the next level.
///
/// **Numerical aspects.** The returned `value` is attained (a lower bound); `upper` is the last
/// level whose `M(γ)` showed no imaginary eigenvalue in double precision, an upper bound in
/// exact arithmetic that a second route should confirm where a proof is needed.
///
/// **Errors.** [`LtiError::Unstable`] for an unstable system; a failed eigenvalue computation.
pub fn hinf_norm(g: &StateSpace, options: HinfNormOptions) -> Result<HinfNorm, LtiError> {
    let poles = g.poles()?;
    let abscissa = poles.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    if abscissa >= 0.0 {
        return Err(LtiError::Unstable { abscissa });
    }
    let sigma_d = crate::linalg::sigma_max(g.d().as_ref())?;
    let mut best = HinfNorm {
        value: sigma_d,
        upper: f64::INFINITY,
        peak_frequency: f64::INFINITY,
        iterations: 0,
    };
    if g.nstates() == 0 || g.ninputs() == 0 || g.noutputs() == 0 {
        best.upper = sigma_d;
        return Ok(best);
    }
    let consider = |omega: f64, best: &mut HinfNorm| -> Result<(), LtiError> {
        let s = g.sigma_max(omega)?;
        if s > best.value {
            best.value = s;
            best.peak_frequency = omega;
        }
        Ok(())
    };
    consider(0.0, &mut best)?;
    // Frequency of the pole that is most lightly damped (or the smallest real pole).
    let omega_p = poles
        .iter()
        .filter(|l| l.im.abs() > 0.0)
        .max_by(|x, y| {
            let rx = (x.im / x.re).abs() / x.norm();
            let ry = (y.im / y.re).abs() / y.norm();
            rx.total_cmp(&ry)
        })
        .map(|l| l.norm())
        .unwrap_or_else(|| poles.iter().map(|l| l.norm()).fold(f64::INFINITY, f64::min));
    if omega_p.is_finite() {
        consider(omega_p, &mut best)?;
    }
    // G(0) = G(jω_p) = D = 0: take any positive level to start from, but never report it as
    // an attained value.
    let start = (best.value == 0.0).then(|| {
        best.value = f64::MIN_POSITIVE.sqrt();
        best.value
    });
    let attained = |mut b: HinfNorm| {
        if Some(b.value) == start {
            b.value = 0.0;
        }
        b
    };
    for it in 1..=options.max_iterations {
        best.iterations = it;
        let level = (1.0 + 2.0 * options.rel_tol) * best.value;
        let candidates = crossing_frequencies(g, level)?;
        if candidates.is_empty() {
            best.upper = level;
            return Ok(attained(best));
        }
        let before = best.value;
        // Evaluate at the candidates, between them and below the first, then refine the best
        // interval by golden-section search.
        let mut points = vec![0.5 * candidates[0]];
        points.extend(candidates.iter().copied());
        points.extend(candidates.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        for &w in &points {
            consider(w, &mut best)?;
        }
        let mut grid = points;
        grid.push(0.0);
        grid.push(2.0 * candidates[candidates.len() - 1] + 1.0);
        grid.sort_by(f64::total_cmp);
        refine_peak(g, &grid, &mut best)?;
        if best.value <= before * (1.0 + options.rel_tol) {
            // The candidates did not lead higher: the level is within rounding of the peak.
            best.upper = level;
            return Ok(attained(best));
        }
    }
    Err(LtiError::NoConvergence {
        routine: "H∞ norm level-set iteration",
    })
}

/// Golden-section search for a maximum of `σ̄(G(jω))` in the interval of `grid` around the
/// current best frequency.
fn refine_peak(g: &StateSpace, grid: &[f64], best: &mut HinfNorm) -> Result<(), LtiError> {
    if !best.peak_frequency.is_finite() {
        return Ok(());
    }
    let k = grid
        .iter()
        .position(|&w| w >= best.peak_frequency)
        .unwrap_or(grid.len() - 1);
    let (mut lo, mut hi) = (grid[k.saturating_sub(1)], grid[(k + 1).min(grid.len() - 1)]);
    if !(hi > lo) {
        return Ok(());
    }
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - ratio * (hi - lo);
    let mut x2 = lo + ratio * (hi - lo);
    let (mut f1, mut f2) = (g.sigma_max(x1)?, g.sigma_max(x2)?);
    for _ in 0..60 {
        if hi - lo <= 1e-12 * hi.abs().max(f64::MIN_POSITIVE) {
            break;
        }
        if f1 > f2 {
            hi = x2;
            x2 = x1;
            f2 = f1;
            x1 = hi - ratio * (hi - lo);
            f1 = g.sigma_max(x1)?;
        } else {
            lo = x1;
            x1 = x2;
            f1 = f2;
            x2 = lo + ratio * (hi - lo);
            f2 = g.sigma_max(x2)?;
        }
    }
    for (w, f) in [(x1, f1), (x2, f2)] {
        if f > best.value {
            best.value = f;
            best.peak_frequency = w;
        }
    }
    Ok(())
}

/// Candidate frequencies `ω ≥ 0` (sorted) at which some singular value of `G(jω)` may equal
/// `level`: the eigenvalues of `M(level)` near the imaginary axis. The threshold is loose
/// ([`CANDIDATE_TOL`], plus a floor relative to `‖M‖`) because the imaginary eigenvalues of
/// a flat peak are ill-conditioned (their sensitivity grows as the crossing angle of `σ̄`
/// with the level shrinks) and come out with real parts far above rounding; candidates that
/// are not crossings only cost evaluations of `σ̄(G(jω))`.
pub fn crossing_frequencies(g: &StateSpace, level: f64) -> Result<Vec<f64>, LtiError> {
    let m = level_set_hamiltonian(g, level)?;
    let scale = crate::linalg::norm_fro(m.as_ref());
    let mut found: Vec<f64> = eigenvalues(m.as_ref())?
        .into_iter()
        .filter(|l| l.im >= 0.0 && l.re.abs() <= CANDIDATE_TOL * l.norm() + 1e-10 * scale)
        .map(|l| l.im)
        .collect();
    found.sort_by(f64::total_cmp);
    found.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * b.abs().max(1e-300));
    Ok(found)
}

/// `M(γ)` of the module documentation.
fn level_set_hamiltonian(g: &StateSpace, gamma: f64) -> Result<Matrix, LtiError> {
    let (a, b, c, d) = (g.a(), g.b(), g.c(), g.d());
    let (p, m) = (g.noutputs(), g.ninputs());
    let g2 = gamma * gamma;
    let r = d.transpose() * d - eye(m) * g2;
    let s = d * d.transpose() - eye(p) * g2;
    let r_inv = solve("DᵀD − γ²I", r.as_ref(), eye(m).as_ref())?;
    let s_inv = solve("DDᵀ − γ²I", s.as_ref(), eye(p).as_ref())?;
    let m11 = a - b * &r_inv * d.transpose() * c;
    let m12 = -(b * &r_inv * b.transpose()) * gamma;
    let m21 = c.transpose() * &s_inv * c * gamma;
    let m22 = -a.transpose() + c.transpose() * d * &r_inv * b.transpose();
    Ok(vcat(&[
        hcat(&[m11.as_ref(), m12.as_ref()]).as_ref(),
        hcat(&[m21.as_ref(), m22.as_ref()]).as_ref(),
    ]))
}

/// Largest `σ̄(G(jω))` over a logarithmic grid of `points` frequencies in
/// `[omega_min, omega_max]`, plus `ω = 0`: a lower bound of the H∞ norm by a route independent
/// of the level-set iteration. Returns `(value, frequency)`.
pub fn grid_lower_bound(
    g: &StateSpace,
    omega_min: f64,
    omega_max: f64,
    points: usize,
) -> Result<(f64, f64), LtiError> {
    let mut best = (sigma_max_complex(g.freq_response(0.0)?.as_ref())?, 0.0);
    let (l0, l1) = (omega_min.ln(), omega_max.ln());
    for k in 0..points {
        let w = (l0 + (l1 - l0) * k as f64 / (points.max(2) - 1) as f64).exp();
        let s = g.sigma_max(w)?;
        if s > best.0 {
            best = (s, w);
        }
    }
    Ok(best)
}
