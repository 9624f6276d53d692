//! Continuous-time H∞ output-feedback synthesis by γ-iteration on the Riccati equations,
//! delivering a certified central controller.
//!
//! Steps: partition `P` as `hinfsyn(P, nmeas, ncon)` does; test assumption A1; normalise
//! `D12`, `D21` by SVD (A2); test A3, A4; bracket γ_opt and narrow the bracket (regula falsi
//! on the coupling margin where it applies, geometric bisection otherwise; see
//! `search_gamma_opt`) until `γ_hi/γ_lo − 1 ≤ gamma_rel_tol`, with the full test of
//! [`riccati_pair()`] at every γ (X∞ ≥ 0, Y∞ ≥ 0, ρ(X∞Y∞) < γ², not only the closed-loop
//! poles). The central controller degenerates as
//! γ → γ_opt, so the delivered one is designed at `γ = γ_opt (1 + gamma_backoff)` and, if
//! its certificate fails, at `γ_opt (1 + gamma_backoff · 2ᵏ)`, k = 1, 2, …, up to
//! `max_raises` times.
//!
//! The certificate is computed on the user's plant (with its `D22`) by routes independent
//! of the synthesis Riccati equations: the closed-loop poles of `P ⋆ K`; `‖P ⋆ K‖∞` by the
//! level-set method of [`lti::hinf_norm()`] (an attained value, so a lower bound, at most
//! `γ (1 + 1e-6)`); and the bounded-real lemma at `γ (1 + 1e-6)`
//! ([`crate::riccati::bounded_real`]), whose stabilising solution proves the upper bound.
//! A controller whose certificate fails is never returned.

mod assumptions;
pub(crate) mod central;
pub(crate) mod normalize;
pub mod riccati_pair;

use lti::interconnect::{Partition, lft_lower};
use lti::{HinfNormOptions, StateSpace, hinf_norm};
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use riccati_pair::{Infeasible, RiccatiPair, riccati_pair};

/// Settings of the γ-iteration (the `hinf:` section of a design file).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HinfOptions {
    /// Relative tolerance of the bisection on γ_opt (default 1e-6).
    pub gamma_rel_tol: f64,
    /// Optional search range `(γ_min, γ_max)`.
    pub gamma_range: Option<(f64, f64)>,
    /// Relative back-off of the delivered controller above γ_opt (default 0.01, as
    /// RobustAndOptimalControl.jl's `γrel = 1.01`): near γ_opt the central controller has
    /// very fast poles and an ill-conditioned `I − γ⁻²Y∞X∞`.
    pub gamma_backoff: f64,
    /// How many times the back-off may be doubled when a certificate fails (default 8).
    pub max_raises: u32,
    /// Relative tolerance of the certificate's H∞ norm (default 1e-9).
    pub norm_rel_tol: f64,
}

impl Default for HinfOptions {
    fn default() -> Self {
        Self {
            gamma_rel_tol: 1e-6,
            gamma_range: None,
            gamma_backoff: 0.01,
            max_raises: 8,
            norm_rel_tol: 1e-9,
        }
    }
}

/// First level tried without a `gamma_range` (times `max(1, D11 bound)`): large enough to be
/// feasible for any reasonably scaled plant, small enough that `γ²` stays far from overflow.
pub const GAMMA_START: f64 = 1e12;

/// Relative slack of the certificate: `‖P ⋆ K‖∞ ≤ γ (1 + CERTIFICATE_SLACK)`.
pub const CERTIFICATE_SLACK: f64 = 1e-6;

/// What was verified about a delivered controller, with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Certificate {
    /// The γ the controller was designed for.
    pub gamma: f64,
    /// γ_opt from the bisection.
    pub gamma_opt: f64,
    /// `max Re λ` of the closed loop `P ⋆ K` (must be negative).
    pub closed_loop_abscissa: f64,
    /// `‖P ⋆ K‖∞` by the level-set method (an attained value).
    pub closed_loop_hinf_norm: f64,
    /// Upper bound of `‖P ⋆ K‖∞` from the same computation.
    pub closed_loop_hinf_norm_upper: f64,
    /// Frequency (rad/s) of the closed-loop peak (`inf` for the high-frequency limit).
    pub peak_frequency: f64,
    /// `closed_loop_hinf_norm / gamma` (must be at most `1 + 1e-6`).
    pub norm_over_gamma: f64,
    /// Relative residual of the bounded-real Riccati equation of `P ⋆ K` at `γ (1 + 1e-6)`,
    /// whose stabilising solution proves `‖P ⋆ K‖∞ < γ (1 + 1e-6)` independently of the
    /// level-set computation.
    pub bounded_real_residual: f64,
    /// Spectral abscissa of the bounded-real closed-loop matrix (negative).
    pub bounded_real_abscissa: f64,
    /// Relative residual of the X∞ Riccati equation at γ.
    pub x_residual: f64,
    /// Relative residual of the Y∞ Riccati equation at γ.
    pub y_residual: f64,
    /// Condition estimate of the X∞ Riccati equation.
    pub x_condition: f64,
    /// Condition estimate of the Y∞ Riccati equation.
    pub y_condition: f64,
    /// Condition number of the X∞ invariant-subspace basis.
    pub x_basis_condition: f64,
    /// Condition number of the Y∞ invariant-subspace basis.
    pub y_basis_condition: f64,
    /// Smallest eigenvalue of X∞.
    pub x_min_eig: f64,
    /// Smallest eigenvalue of Y∞.
    pub y_min_eig: f64,
    /// `ρ(X∞Y∞)/γ²`.
    pub rho_xy_over_gamma2: f64,
}

/// One γ tried by the iteration.
#[derive(Debug, Clone, PartialEq)]
pub struct GammaStep {
    /// The level.
    pub gamma: f64,
    /// `None` when feasible, otherwise why not.
    pub infeasible: Option<Infeasible>,
    /// `ρ(X∞Y∞)/γ²` when both Riccati equations were solved (below 1 when feasible).
    pub coupling: Option<f64>,
    /// For the delivery steps: why the controller at this γ was rejected, if it was.
    pub rejected: Option<String>,
}

/// A certified H∞ controller.
#[derive(Debug, Clone)]
pub struct HinfDesign {
    /// The controller `u = K y` in the user's signals.
    pub controller: StateSpace,
    /// The delivered γ.
    pub gamma: f64,
    /// γ_opt to `gamma_rel_tol`.
    pub gamma_opt: f64,
    /// Every γ tested, in order (bisection, then delivery).
    pub steps: Vec<GammaStep>,
    /// The certificate.
    pub certificate: Certificate,
}

/// Errors of H∞ synthesis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum HinfError {
    /// The plant's partition does not fit.
    #[error("plant partition: {detail}")]
    Partition {
        /// What is wrong.
        detail: String,
    },
    /// A standing assumption fails.
    #[error("assumption {assumption} fails: {detail}")]
    Assumption {
        /// `"A1"` … `"A4"`.
        assumption: &'static str,
        /// Which mode, frequency or matrix.
        detail: String,
    },
    /// No γ in the allowed range is achievable.
    #[error(
        "no γ up to {gamma_max:.6e} is achievable: at γ = {gamma_max:.6e}, {reason}; widen gamma_range or check the weights"
    )]
    Infeasible {
        /// Largest γ tried.
        gamma_max: f64,
        /// Why it failed.
        reason: String,
    },
    /// The γ range given is empty or invalid.
    #[error("gamma_range ({lo}, {hi}) is invalid: it must satisfy 0 < lo < hi and be finite")]
    BadRange {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// An option is out of range.
    #[error("option {name} = {value} is invalid: {why}")]
    BadOption {
        /// Option name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why.
        why: &'static str,
    },
    /// No controller passed its certificate.
    #[error(
        "no controller passed its certificate (γ_opt = {gamma_opt:.6e}; last try at γ = {gamma:.6e}: {reason}); a larger gamma_backoff or max_raises may help, and so may rescaling the weights (see `inspect DESIGN.ron`)"
    )]
    Certificate {
        /// γ_opt.
        gamma_opt: f64,
        /// Last γ tried.
        gamma: f64,
        /// Why the certificate failed.
        reason: String,
    },
    /// The loop is not well posed.
    #[error("ill-posed loop: {detail}")]
    IllPosed {
        /// What is singular.
        detail: String,
    },
    /// A numerical routine failed.
    #[error("numerical failure: {what}")]
    Numerical {
        /// What failed.
        what: String,
    },
}

/// Synthesises a certified H∞ controller for `P` with `nmeas` measurements and `ncon`
/// controls (the last ones), like `hinfsyn(P, nmeas, ncon)`.
pub fn synthesize(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    options: &HinfOptions,
) -> Result<HinfDesign, HinfError> {
    lti::linalg::use_sequential_linear_algebra();
    validate(options)?;
    let partition = Partition::of(plant, nmeas, ncon).map_err(|e| HinfError::Partition {
        detail: e.to_string(),
    })?;
    assumptions::check_a1(&partition)?;
    let normalized = normalize::normalize(&partition)?;
    assumptions::check_a3_a4(&normalized.plant)?;
    let np = &normalized.plant;

    let mut steps = Vec::new();
    let bound = riccati_pair::d11_bound(np);
    let gamma_opt = search_gamma_opt(bound, options, &mut steps, np)?;

    let mut last = String::new();
    let mut gamma = gamma_opt;
    for k in 0..=options.max_raises {
        gamma = gamma_opt * (1.0 + options.gamma_backoff * f64::from(1u32 << k.min(30)));
        let pair = match test_level(np, gamma, &mut steps) {
            Ok(p) => p,
            Err(e) => {
                last = e.to_string();
                continue;
            }
        };
        let candidate = central::central_controller(np, &pair)
            .and_then(|k| central::to_user_coordinates(&k, &normalized));
        let checked = candidate
            .map_err(|e| e.to_string())
            .and_then(|k| certify(plant, nmeas, ncon, &k, &pair, gamma_opt, options).map(|c| (k, c)));
        match checked {
            Ok((controller, certificate)) => {
                return Ok(HinfDesign {
                    controller,
                    gamma,
                    gamma_opt,
                    steps,
                    certificate,
                });
            }
            Err(reason) => {
                if let Some(step) = steps.last_mut() {
                    step.rejected = Some(reason.clone());
                }
                last = reason;
            }
        }
    }
    Err(HinfError::Certificate {
        gamma_opt,
        gamma,
        reason: last,
    })
}

fn validate(o: &HinfOptions) -> Result<(), HinfError> {
    let positive = |name: &'static str, value: f64, max: f64| {
        if value.is_finite() && value > 0.0 && value < max {
            Ok(())
        } else {
            Err(HinfError::BadOption {
                name,
                value,
                why: "must be positive, finite and small",
            })
        }
    };
    positive("gamma_rel_tol", o.gamma_rel_tol, 1.0)?;
    positive("gamma_backoff", o.gamma_backoff, 10.0)?;
    positive("norm_rel_tol", o.norm_rel_tol, 1e-3)?;
    if o.max_raises > 40 {
        return Err(HinfError::BadOption {
            name: "max_raises",
            value: f64::from(o.max_raises),
            why: "must be at most 40 (the back-off doubles at each raise)",
        });
    }
    if o.gamma_rel_tol < 1e-14 {
        return Err(HinfError::BadOption {
            name: "gamma_rel_tol",
            value: o.gamma_rel_tol,
            why: "is below double precision (use at least 1e-14)",
        });
    }
    if let Some((lo, hi)) = o.gamma_range
        && !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi)
    {
        return Err(HinfError::BadRange { lo, hi });
    }
    Ok(())
}

/// Finds γ_opt to `gamma_rel_tol` (the smallest feasible γ found, with an infeasible one
/// within that relative distance below it).
///
/// Bracketing: from `gamma_range` if given, else from [`GAMMA_START`]` · max(bound, 1)`
/// upwards by factors of 100 to a feasible level, or downwards (by decades, or straight to
/// the coupling bound below) to an infeasible one. Every feasible
/// level γ also gives a lower bound without a test: `X∞` and `Y∞` do not increase with γ, so
/// no γ' ≤ √ρ(X∞(γ)Y∞(γ)) passes the coupling test.
///
/// Narrowing: where both ends have solved Riccati equations, γ_opt is where the coupling
/// margin `f(γ) = ln(ρ(X∞Y∞)/γ²)` crosses zero, a smooth function nearly linear in `log γ`
/// (ρ varies slowly): the next γ is the regula-falsi point in `log γ` (Illinois variant, so both ends move), kept `rel_tol/2`
/// inside the bracket. Otherwise, or when six steps in a row have not halved the bracket,
/// the step is geometric bisection `√(lo·hi)`, as for Hamiltonian-limited optima.
fn search_gamma_opt(
    bound: f64,
    options: &HinfOptions,
    steps: &mut Vec<GammaStep>,
    np: &Partition,
) -> Result<f64, HinfError> {
    let rel_tol = options.gamma_rel_tol;
    let floor = bound * (1.0 + 1e-9);
    let probe = |gamma: f64, steps: &mut Vec<GammaStep>| -> Result<Option<f64>, Infeasible> {
        test_level(np, gamma, steps).map(|p| Some((p.rho_xy / (gamma * gamma)).ln()))
    };
    // Coupling lower bound from a feasible level with margin f = ln(ρ/γ²).
    let coupling_bound =
        |gamma: f64, f: Option<f64>| f.map_or(0.0, |f| gamma * (0.5 * f).exp() * (1.0 - 1e-9));

    // (lo, f_lo, tested) and (hi, f_hi).
    let (mut lo, mut f_lo, mut hi, mut f_hi);
    if let Some((range_lo, range_hi)) = options.gamma_range {
        match probe(range_hi, steps) {
            Ok(f) => (hi, f_hi) = (range_hi, f),
            Err(e) => {
                return Err(HinfError::Infeasible {
                    gamma_max: range_hi,
                    reason: e.to_string(),
                });
            }
        }
        lo = range_lo.max(floor).max(coupling_bound(hi, f_hi));
        f_lo = None;
        if lo >= hi {
            return Ok(hi);
        }
    } else {
        // Start near γ = ∞, where X∞ and Y∞ are the H2 (LQR and Kalman) solutions, which
        // exist under A1–A4: the coupling bound from there usually lands close below γ_opt.
        let start = GAMMA_START * bound.max(1.0);
        match probe(start, steps) {
            Ok(f) => {
                (hi, f_hi) = (start, f);
                (lo, f_lo) = (floor, None);
                loop {
                    let from_coupling = coupling_bound(hi, f_hi);
                    let candidate = if from_coupling > floor {
                        from_coupling
                    } else {
                        (hi / 10.0).max(floor)
                    };
                    if candidate <= floor * (1.0 + 1e-12) || candidate >= hi {
                        lo = lo.max(candidate.min(hi));
                        break;
                    }
                    match probe(candidate, steps) {
                        Ok(f) => (hi, f_hi) = (candidate, f),
                        Err(e) => {
                            lo = candidate;
                            f_lo = coupling_margin(&e);
                            break;
                        }
                    }
                }
            }
            Err(e) => {
                let (mut below, mut f_below) = (start, coupling_margin(&e));
                let limit = start * 1e16;
                loop {
                    let gamma = below * 100.0;
                    match probe(gamma, steps) {
                        Ok(f) => {
                            (hi, f_hi) = (gamma, f);
                            let bound_from_hi = coupling_bound(hi, f_hi);
                            if bound_from_hi > below {
                                (lo, f_lo) = (bound_from_hi, None);
                            } else {
                                (lo, f_lo) = (below, f_below);
                            }
                            break;
                        }
                        Err(e) if gamma >= limit => {
                            return Err(HinfError::Infeasible {
                                gamma_max: gamma,
                                reason: infeasible_hint(&e),
                            });
                        }
                        Err(e) => (below, f_below) = (gamma, coupling_margin(&e)),
                    }
                }
            }
        }
    }

    // The infeasible level used for interpolation, which the coupling bound may have passed.
    let mut below = f_lo.map(|f| (lo, f));
    let mut last_moved_hi: Option<bool> = None;
    let mut halving_width = (hi / lo).ln();
    let mut since_halving = 0;
    while hi / lo - 1.0 > rel_tol {
        let next = match (below, f_hi) {
            (Some((gl, fl)), Some(fh)) if since_halving < 6 && fl > 0.0 && fh < 0.0 => {
                let t = fl / (fl - fh);
                let inset = 0.5 * rel_tol;
                (gl.ln() + t * (hi / gl).ln())
                    .exp()
                    .clamp(lo * (1.0 + inset), hi * (1.0 - inset))
            }
            // A lower end from the coupling bound is worth testing when there is nothing to
            // interpolate with: below a coupling-limited optimum it yields a margin.
            (None, _) if lo > floor && !steps.iter().any(|s| s.gamma == lo) => lo,
            _ => (lo * hi).sqrt(),
        };
        match probe(next, steps) {
            Ok(f) => {
                (hi, f_hi) = (next, f);
                if last_moved_hi == Some(true) {
                    below = below.map(|(g, f)| (g, 0.5 * f));
                }
                let bound_from_hi = coupling_bound(hi, f_hi);
                if bound_from_hi > lo && bound_from_hi < hi {
                    lo = bound_from_hi;
                }
                last_moved_hi = Some(true);
            }
            Err(e) => {
                lo = next;
                below = coupling_margin(&e).map(|f| (next, f));
                if last_moved_hi == Some(false) {
                    f_hi = f_hi.map(|f| 0.5 * f);
                }
                last_moved_hi = Some(false);
            }
        }
        if (hi / lo).ln() <= 0.5 * halving_width {
            halving_width = (hi / lo).ln();
            since_halving = 0;
        } else {
            since_halving += 1;
        }
    }
    Ok(hi)
}

/// Runs the Riccati test at γ and records it.
fn test_level(np: &Partition, gamma: f64, steps: &mut Vec<GammaStep>) -> Result<RiccatiPair, Infeasible> {
    let r = riccati_pair(np, gamma);
    let coupling = match &r {
        Ok(p) => Some(p.rho_xy / (gamma * gamma)),
        Err(e) => coupling_margin(e).map(f64::exp),
    };
    steps.push(GammaStep {
        gamma,
        infeasible: r.as_ref().err().cloned(),
        coupling,
        rejected: None,
    });
    r
}

/// `ln(ρ(X∞Y∞)/γ²)` of a level that failed only the coupling test.
fn coupling_margin(e: &Infeasible) -> Option<f64> {
    match e {
        Infeasible::Coupling { ratio } => Some(ratio.ln()),
        _ => None,
    }
}

/// Why even a huge γ fails, with what that usually means.
fn infeasible_hint(e: &Infeasible) -> String {
    let hint = match e {
        Infeasible::XRiccati(_) | Infeasible::XIndefinite { .. } => {
            "; at such γ the X∞ equation is nearly the LQR one, so (A, B2) is nearly not stabilisable or A3 nearly fails"
        }
        Infeasible::YRiccati(_) | Infeasible::YIndefinite { .. } => {
            "; at such γ the Y∞ equation is nearly the Kalman one, so (C2, A) is nearly not detectable or A4 nearly fails"
        }
        _ => "",
    };
    format!("{e}{hint}")
}

/// Checks a controller on the user's plant; `Err` says why it fails.
/// What [`check_closed_loop`] verified.
pub(crate) struct ClosedLoopCheck {
    /// `max Re λ` of `P ⋆ K` (negative).
    pub abscissa: f64,
    /// `‖P ⋆ K‖∞` by the level-set method.
    pub norm: lti::HinfNorm,
    /// `norm / γ` (at most `1 + CERTIFICATE_SLACK`).
    pub ratio: f64,
    /// The stabilising bounded-real solution at `γ (1 + CERTIFICATE_SLACK)`.
    pub brl: crate::riccati::CareSolution,
}

/// The closed loop `P ⋆ K` checked by routes independent of the synthesis: its poles, its
/// H∞ norm by the level-set method (an attained value, at most `γ (1 + slack)`), and, on a
/// second thread, the bounded-real Riccati equation at `γ (1 + slack)` (a proof of the upper
/// bound). Shared by the H∞ certificate and the polytopic vertex certificates.
pub(crate) fn check_closed_loop(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    gamma: f64,
    norm_options: HinfNormOptions,
) -> Result<ClosedLoopCheck, String> {
    let closed = lft_lower(plant, controller, nmeas, ncon).map_err(|e| format!("closed loop: {e}"))?;
    let abscissa = closed.spectral_abscissa().map_err(|e| e.to_string())?;
    if !(abscissa < 0.0) {
        return Err(format!(
            "closed loop is not stable (spectral abscissa {abscissa:.3e})"
        ));
    }
    let level = gamma * (1.0 + CERTIFICATE_SLACK);
    let (norm, brl) = rayon::join(
        || hinf_norm(&closed, norm_options),
        || crate::riccati::bounded_real(&closed, level),
    );
    let norm = norm.map_err(|e| format!("closed-loop H∞ norm: {e}"))?;
    let ratio = norm.value / gamma;
    if !(ratio <= 1.0 + CERTIFICATE_SLACK) {
        return Err(format!(
            "closed-loop H∞ norm {:.9e} exceeds γ = {gamma:.9e} (ratio {ratio:.9})",
            norm.value
        ));
    }
    let brl = brl.map_err(|e| {
        format!(
            "bounded-real lemma at γ (1 + {CERTIFICATE_SLACK:e}) = {level:.9e} does not confirm ‖P ⋆ K‖∞ < {level:.9e}: {e}"
        )
    })?;
    Ok(ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
    })
}

fn certify(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    pair: &RiccatiPair,
    gamma_opt: f64,
    options: &HinfOptions,
) -> Result<Certificate, String> {
    let gamma = pair.gamma;
    let norm_options = HinfNormOptions {
        rel_tol: options.norm_rel_tol,
        ..Default::default()
    };
    let ClosedLoopCheck {
        abscissa,
        norm,
        ratio,
        brl,
    } = check_closed_loop(plant, nmeas, ncon, controller, gamma, norm_options)?;
    Ok(Certificate {
        gamma,
        gamma_opt,
        closed_loop_abscissa: abscissa,
        closed_loop_hinf_norm: norm.value,
        closed_loop_hinf_norm_upper: norm.upper,
        peak_frequency: norm.peak_frequency,
        norm_over_gamma: ratio,
        bounded_real_residual: brl.residual,
        bounded_real_abscissa: brl.closed_loop_abscissa,
        x_residual: pair.x.residual,
        y_residual: pair.y.residual,
        x_condition: pair.x.condition,
        y_condition: pair.y.condition,
        x_basis_condition: pair.x.basis_condition,
        y_basis_condition: pair.y.basis_condition,
        x_min_eig: pair.x_min_eig,
        y_min_eig: pair.y_min_eig,
        rho_xy_over_gamma2: pair.rho_xy / (gamma * gamma),
    })
}
