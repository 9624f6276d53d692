//! The certificate of a delivered controller, computed on the user's plant by routes
//! independent of the synthesis Riccati equations: the closed-loop poles of `P ⋆ K`,
//! `‖P ⋆ K‖∞` by the level-set method of [`lti::hinf_norm()`] (an attained value, so a lower
//! bound, at most `γ (1 + CERTIFICATE_SLACK)`), and the bounded-real lemma at
//! `γ (1 + CERTIFICATE_SLACK)` ([`crate::riccati::bounded_real`]), whose stabilising solution
//! proves the upper bound; and for a single plant's controller a dense frequency sweep of σ̄
//! at most `γ (1 + CERTIFICATE_SLACK)` too.

use lti::interconnect::lft_lower;
use lti::{HinfNormOptions, StateSpace, hinf_norm};

use super::options::CERTIFICATE_SLACK;
use super::riccati_pair::RiccatiPair;

pub use formats::{
    ControllerConditioning, ControllerRoute, GammaOptKind, HinfCertificate, HinfMethod, RiccatiEvidence,
};

/// What [`check_closed_loop`] verified.
pub(crate) struct ClosedLoopCheck {
    /// `max Re λ` of `P ⋆ K` (negative).
    pub abscissa: f64,
    /// `‖P ⋆ K‖∞` by the level-set method (of the decoupled block where it is largest).
    pub norm: lti::HinfNorm,
    /// `norm / γ` (at most `1 + CERTIFICATE_SLACK`).
    pub ratio: f64,
    /// The stabilising bounded-real solutions at `γ (1 + CERTIFICATE_SLACK)`: the largest
    /// relative residual and spectral abscissa over the decoupled blocks.
    pub brl: BoundedReal,
    /// Decoupled blocks of the closed loop (1 when it does not decouple).
    pub blocks: usize,
}

/// The bounded-real lemma's evidence, over the decoupled blocks of a closed loop.
pub(crate) struct BoundedReal {
    /// Largest relative residual of the bounded-real Riccati equations.
    pub residual: f64,
    /// Largest spectral abscissa of their closed-loop matrices (negative).
    pub closed_loop_abscissa: f64,
}

/// Why a closed loop `P ⋆ K` fails [`check_closed_loop`]: a proven violation (unstable, or
/// an attained norm above the level), or a computation that could not be completed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ClosedLoopFailure {
    /// `P ⋆ K` could not be formed.
    #[error("closed loop: {cause}")]
    Interconnection {
        /// Why.
        cause: lti::LtiError,
    },
    /// The closed-loop poles could not be computed.
    #[error("{cause}")]
    Poles {
        /// Why.
        cause: lti::LtiError,
    },
    /// A pole is not in the open left half-plane.
    #[error("closed loop is not stable (spectral abscissa {abscissa:.3e})")]
    Unstable {
        /// `max Re λ`.
        abscissa: f64,
    },
    /// A decoupled block could not be extracted.
    #[error("closed-loop block: {cause}")]
    Block {
        /// Why.
        cause: lti::LtiError,
    },
    /// The level-set computation of the H∞ norm failed.
    #[error("closed-loop H∞ norm: {cause}")]
    Norm {
        /// Why.
        cause: lti::LtiError,
    },
    /// The attained H∞ norm exceeds γ (1 + slack).
    #[error(
        "closed-loop H∞ norm {norm:.3e} exceeds γ = {gamma:.3e} by {excess:.1e} (relative; allowed {CERTIFICATE_SLACK:.0e})"
    )]
    NormAboveGamma {
        /// The attained norm.
        norm: f64,
        /// γ.
        gamma: f64,
        /// norm/γ − 1.
        excess: f64,
    },
    /// The bounded-real Riccati equation has no stabilising solution to accuracy at the level.
    #[error(
        "bounded-real lemma at γ (1 + {CERTIFICATE_SLACK:.0e}) = {level:.3e} does not confirm ‖P ⋆ K‖∞ < {level:.3e}: {cause}"
    )]
    BoundedReal {
        /// γ (1 + slack).
        level: f64,
        /// What the Riccati solver found.
        cause: crate::riccati::CareFailure,
    },
    /// The closed loop has no blocks to check.
    #[error("closed loop has no blocks")]
    NoBlocks,
}

impl ClosedLoopFailure {
    /// Whether the failure proves that the closed loop violates the bound (unstable, or an
    /// attained norm above γ (1 + slack)); otherwise a computation could not be completed.
    pub fn is_proven_violation(&self) -> bool {
        matches!(self, Self::Unstable { .. } | Self::NormAboveGamma { .. })
    }
}

/// The closed loop `P ⋆ K` checked by routes independent of the synthesis: its poles, then
/// [`check_norm`]. Shared by the H∞ certificate and the polytopic vertex certificates.
pub(crate) fn check_closed_loop(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    gamma: f64,
    norm_options: HinfNormOptions,
) -> Result<ClosedLoopCheck, ClosedLoopFailure> {
    let closed = lft_lower(plant, controller, nmeas, ncon)
        .map_err(|cause| ClosedLoopFailure::Interconnection { cause })?;
    let abscissa = closed
        .spectral_abscissa()
        .map_err(|cause| ClosedLoopFailure::Poles { cause })?;
    if !(abscissa < 0.0) {
        return Err(ClosedLoopFailure::Unstable { abscissa });
    }
    let NormCheck {
        norm,
        ratio,
        brl,
        blocks,
    } = check_norm(closed, gamma, norm_options)?;
    Ok(ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
        blocks,
    })
}

/// What [`check_norm`] verified.
pub(crate) struct NormCheck {
    /// `‖P ⋆ K‖∞` by the level-set method (of the decoupled block where it is largest).
    pub norm: lti::HinfNorm,
    /// `norm / γ` (at most `1 + CERTIFICATE_SLACK`).
    pub ratio: f64,
    /// The bounded-real evidence over the decoupled blocks.
    pub brl: BoundedReal,
    /// Decoupled blocks of the closed loop (1 when it does not decouple).
    pub blocks: usize,
}

/// The H∞ norm of a stable closed loop by the level-set method (an attained value, at most
/// `γ (1 + slack)`), and, on a second thread, the bounded-real Riccati equation at
/// `γ (1 + slack)` (a proof of the upper bound).
///
/// A closed loop that is exactly the direct sum of decoupled blocks (its zero pattern,
/// [`lti::blocks::decoupled_blocks`]; e.g. a block-diagonal controller on a block-diagonal
/// plant) is checked block by block, bit-for-bit identical blocks once: its norm is the
/// largest of the blocks' norms, and the bounded-real lemma holds for it exactly when it
/// holds for every block.
pub(crate) fn check_norm(
    closed: StateSpace,
    gamma: f64,
    norm_options: HinfNormOptions,
) -> Result<NormCheck, ClosedLoopFailure> {
    let level = gamma * (1.0 + CERTIFICATE_SLACK);
    let (parts, blocks) = distinct_parts(closed).map_err(|cause| ClosedLoopFailure::Block { cause })?;
    let mut worst: Option<lti::HinfNorm> = None;
    let mut brl = BoundedReal {
        residual: 0.0,
        closed_loop_abscissa: f64::NEG_INFINITY,
    };
    for part in &parts {
        let (norm, solution) = rayon::join(
            || hinf_norm(part, norm_options),
            || crate::riccati::bounded_real(part, level),
        );
        let norm = norm.map_err(|cause| ClosedLoopFailure::Norm { cause })?;
        if worst.is_none_or(|w| norm.value > w.value) {
            worst = Some(norm);
        }
        let ratio = norm.value / gamma;
        if !(ratio <= 1.0 + CERTIFICATE_SLACK) {
            return Err(ClosedLoopFailure::NormAboveGamma {
                norm: norm.value,
                gamma,
                excess: ratio - 1.0,
            });
        }
        let solution = solution.map_err(|cause| ClosedLoopFailure::BoundedReal { level, cause })?;
        brl.residual = brl.residual.max(solution.residual);
        brl.closed_loop_abscissa = brl.closed_loop_abscissa.max(solution.closed_loop_abscissa);
    }
    let norm = worst.ok_or(ClosedLoopFailure::NoBlocks)?;
    Ok(NormCheck {
        norm,
        ratio: norm.value / gamma,
        brl,
        blocks,
    })
}

/// The bit-for-bit distinct blocks of a closed loop that is exactly the direct sum of
/// decoupled blocks (its zero pattern, [`lti::blocks::decoupled_blocks`]), or the closed loop
/// itself, with the number of blocks (1 when it does not decouple). Any input–output norm of
/// the closed loop is the largest of its blocks'.
fn distinct_parts(closed: StateSpace) -> Result<(Vec<StateSpace>, usize), lti::LtiError> {
    let blocks = lti::blocks::decoupled_blocks(&closed);
    if blocks.len() <= 1 {
        return Ok((vec![closed], 1));
    }
    let mut parts: Vec<StateSpace> = Vec::with_capacity(blocks.len());
    for b in &blocks {
        let part = lti::blocks::sub_system(&closed, b)?;
        if !parts.iter().any(|p| lti::blocks::identical(p, &part)) {
            parts.push(part);
        }
    }
    Ok((parts, blocks.len()))
}

/// What the search knows about γ_opt when a controller is certified.
pub(crate) struct Bracketed {
    /// γ_opt (the feasible end of the bracket).
    pub gamma_opt: f64,
    /// The infeasible end.
    pub gamma_lower: f64,
    /// What proves it.
    pub gamma_lower_reason: String,
    /// The search stopped at the floor.
    pub gamma_opt_is_zero: bool,
}

/// Where a controller comes from, for its certificate.
pub(crate) struct Provenance<'a> {
    /// The method that built it.
    pub method: HinfMethod,
    /// How it was built.
    pub route: ControllerRoute,
    /// The Riccati solutions it was built from (`None` for the LMI route).
    pub pair: Option<&'a RiccatiPair>,
    /// ε of the regularised plant.
    pub regularization: Option<formats::Regularization>,
    /// What γ_opt is.
    pub gamma_opt_kind: GammaOptKind,
}

impl<'a> Provenance<'a> {
    /// A controller of the Riccati route from `pair`, γ_opt attained.
    pub fn riccati(route: ControllerRoute, pair: &'a RiccatiPair) -> Self {
        Self {
            method: HinfMethod::Riccati,
            route,
            pair: Some(pair),
            regularization: None,
            gamma_opt_kind: GammaOptKind::Attained,
        }
    }
}

/// Why a controller was not certified, and whether that proves it misses γ.
pub(crate) struct Rejection {
    /// Why.
    pub reason: String,
    /// The closed loop is unstable or attains a σ̄ above γ (1 + slack): a proven violation,
    /// not a computation that could not be completed.
    pub proven: bool,
    /// The σ̄ attained above γ, when that is the violation.
    pub attained: Option<f64>,
}

/// Certifies `controller` at `gamma` on the user's plant; `Err` says why it fails. The
/// method's reason is left empty for [`super::synthesize`] to fill.
#[allow(clippy::too_many_arguments)]
pub(crate) fn certify(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    gamma: f64,
    provenance: &Provenance<'_>,
    bracket: &Bracketed,
    norm_rel_tol: f64,
) -> Result<HinfCertificate, String> {
    judge(
        plant,
        nmeas,
        ncon,
        controller,
        gamma,
        provenance,
        bracket,
        norm_rel_tol,
    )
    .map_err(|r| r.reason)
}

/// [`certify`], saying whether a failure proves a violation.
#[allow(clippy::too_many_arguments)]
pub(crate) fn judge(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    gamma: f64,
    provenance: &Provenance<'_>,
    bracket: &Bracketed,
    norm_rel_tol: f64,
) -> Result<HinfCertificate, Rejection> {
    let norm_options = HinfNormOptions {
        rel_tol: norm_rel_tol,
        ..Default::default()
    };
    let ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
        blocks,
    } = check_closed_loop(plant, nmeas, ncon, controller, gamma, norm_options).map_err(|e| Rejection {
        reason: e.to_string(),
        proven: e.is_proven_violation(),
        attained: match e {
            ClosedLoopFailure::NormAboveGamma { norm, .. } => Some(norm),
            _ => None,
        },
    })?;
    let swept = swept_peak(plant, nmeas, ncon, controller).map_err(|reason| Rejection {
        reason,
        proven: false,
        attained: None,
    })?;
    if !(swept <= gamma * (1.0 + CERTIFICATE_SLACK)) {
        return Err(Rejection {
            reason: format!(
                "a frequency sweep finds σ̄(P ⋆ K) = {swept:.6e} above γ = {gamma:.6e} (the level-set norm {:.6e} missed that peak: rounding at this pole spread)",
                norm.value
            ),
            proven: true,
            attained: Some(swept),
        });
    }
    Ok(HinfCertificate {
        gamma,
        gamma_opt: bracket.gamma_opt,
        gamma_opt_kind: provenance.gamma_opt_kind,
        gamma_lower: bracket.gamma_lower,
        gamma_lower_reason: bracket.gamma_lower_reason.clone(),
        gamma_opt_is_zero: bracket.gamma_opt_is_zero,
        method: provenance.method,
        method_reason: String::new(),
        regularization: provenance.regularization,
        route: provenance.route,
        conditioning: super::conditioning::conditioning(controller),
        closed_loop_abscissa: abscissa,
        closed_loop_blocks: blocks,
        closed_loop_hinf_norm: norm.value,
        closed_loop_hinf_norm_upper: norm.upper,
        peak_frequency: norm.peak_frequency,
        norm_over_gamma: ratio,
        bounded_real_residual: brl.residual,
        bounded_real_abscissa: brl.closed_loop_abscissa,
        swept_norm: swept,
        riccati: provenance.pair.map(|pair| RiccatiEvidence {
            x_residual: pair.x.residual,
            y_residual: pair.y.residual,
            x_condition: pair.x.condition,
            y_condition: pair.y.condition,
            x_basis_condition: pair.x.basis_condition,
            y_basis_condition: pair.y.basis_condition,
            x_min_eig: pair.x_min_eig,
            y_min_eig: pair.y_min_eig,
            rho_xy_over_gamma2: pair.rho_xy / (gamma * gamma),
        }),
    })
}

/// Sweep points per decade of the closed-loop pole magnitudes (two decades beyond them on
/// each side), at most [`SWEEP_MAX_POINTS`]; every local maximum is then refined.
const SWEEP_PER_DECADE: f64 = 20.0;

/// Most points of the certificate's sweep.
const SWEEP_MAX_POINTS: usize = 4000;

/// The largest σ̄ of `P ⋆ K` over ω = 0, the natural frequencies `|λ|` and `|Im λ|` of its
/// poles, and a logarithmic grid from 1e-2 of the slowest to 1e2 of the fastest, each local
/// maximum of the grid refined by golden-section search: a third
/// route beside the level-set method and the bounded-real lemma, which at extreme pole
/// spreads (the high-gain controllers of singular problems) can both miss a broad
/// low-frequency peak that rounding hides in the Hamiltonian. A closed loop that decouples
/// is swept block by block (distinct blocks once), as [`check_norm`] does.
fn swept_peak(plant: &StateSpace, nmeas: usize, ncon: usize, controller: &StateSpace) -> Result<f64, String> {
    let closed = lft_lower(plant, controller, nmeas, ncon).map_err(|e| format!("closed loop: {e}"))?;
    let (parts, _) = distinct_parts(closed).map_err(|e| format!("closed-loop blocks: {e}"))?;
    parts
        .iter()
        .try_fold(0.0f64, |peak, part| swept_part_peak(part).map(|p| peak.max(p)))
}

/// [`swept_peak`] of one closed loop.
fn swept_part_peak(closed: &StateSpace) -> Result<f64, String> {
    let poles = closed.poles().map_err(|e| format!("closed-loop poles: {e}"))?;
    let magnitudes: Vec<f64> = poles.iter().map(|l| l.norm()).filter(|m| *m > 0.0).collect();
    let slowest = magnitudes.iter().copied().fold(f64::INFINITY, f64::min);
    let fastest = magnitudes.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = if fastest > 0.0 {
        (slowest * 1e-2, fastest * 1e2)
    } else {
        (1e-2, 1e2)
    };
    let decades = (hi / lo).log10();
    let points = ((decades * SWEEP_PER_DECADE).ceil() as usize).clamp(2, SWEEP_MAX_POINTS);
    let sigma = |w: f64| {
        closed
            .sigma_max(w)
            .map_err(|e| format!("σ̄(P ⋆ K) at ω = {w:e}: {e}"))
    };
    let (l0, l1) = (lo.ln(), hi.ln());
    let grid: Vec<f64> = (0..points)
        .map(|k| (l0 + (l1 - l0) * k as f64 / (points - 1) as f64).exp())
        .collect();
    let values = grid.iter().map(|&w| sigma(w)).collect::<Result<Vec<_>, _>>()?;
    let mut peak = sigma(0.0)?;
    for l in &poles {
        peak = peak.max(sigma(l.norm())?).max(sigma(l.im.abs())?);
    }
    peak = values.iter().copied().fold(peak, f64::max);
    // Each local maximum of the grid refined by golden-section search between its neighbours.
    for k in 1..points - 1 {
        if values[k] >= values[k - 1] && values[k] >= values[k + 1] {
            peak = peak.max(golden_maximum(&sigma, grid[k - 1].ln(), grid[k + 1].ln())?);
        }
    }
    Ok(peak)
}

/// Golden-section steps of the sweep's refinement (the bracket shrinks by 0.618 each).
const GOLDEN_STEPS: usize = 40;

/// The largest value of `f(e^t)` found by golden-section search for t in `[a, b]`.
fn golden_maximum(f: &dyn Fn(f64) -> Result<f64, String>, mut a: f64, mut b: f64) -> Result<f64, String> {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - ratio * (b - a);
    let mut d = a + ratio * (b - a);
    let (mut fc, mut fd) = (f(c.exp())?, f(d.exp())?);
    let mut best = fc.max(fd);
    for _ in 0..GOLDEN_STEPS {
        if fc > fd {
            b = d;
            d = c;
            fd = fc;
            c = b - ratio * (b - a);
            fc = f(c.exp())?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + ratio * (b - a);
            fd = f(d.exp())?;
        }
        best = best.max(fc).max(fd);
    }
    Ok(best)
}

/// Relative margin above the closed-loop norm at which [`tighten`] re-certifies.
const TIGHT_MARGIN: f64 = 1e-4;

/// The certified level made tight, for the routes whose γ_opt is an infimum: when the
/// closed-loop norm on the user's plant is well below the γ the controller was built for
/// (the regularisation's ε-terms, or the LMIs' slack, cost more than the plant needs), the
/// same controller certified at `norm (1 + 1e-4)`, with γ_opt lowered to that level if it
/// is lower (the best certified level); otherwise, or if that certificate fails, the one
/// given.
#[allow(clippy::too_many_arguments)]
pub(crate) fn tighten(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    certificate: HinfCertificate,
    provenance: &Provenance<'_>,
    bracket: &Bracketed,
    options: &super::HinfOptions,
) -> HinfCertificate {
    let level = certificate
        .closed_loop_hinf_norm_upper
        .max(certificate.closed_loop_hinf_norm)
        .max(certificate.swept_norm)
        * (1.0 + TIGHT_MARGIN);
    if !(level < certificate.gamma && level > bracket.gamma_lower) {
        return certificate;
    }
    let tight = Bracketed {
        gamma_opt: bracket.gamma_opt.min(level),
        gamma_lower: bracket.gamma_lower,
        gamma_lower_reason: bracket.gamma_lower_reason.clone(),
        gamma_opt_is_zero: bracket.gamma_opt_is_zero,
    };
    certify(
        plant,
        nmeas,
        ncon,
        controller,
        level,
        provenance,
        &tight,
        options.norm_rel_tol,
    )
    .unwrap_or(certificate)
}
