//! Continuous-time H∞ output-feedback synthesis by γ-iteration on the Riccati equations,
//! delivering a certified central controller.
//!
//! Steps: partition `P` as `hinfsyn(P, nmeas, ncon)` does; test assumption A1; normalise
//! `D12`, `D21` by SVD (A2); test A3, A4; bracket γ_opt (powers of ten from a start above the
//! `D11` bound) and bisect geometrically, `γ = √(γ_lo γ_hi)`, until `γ_hi/γ_lo − 1 ≤
//! gamma_rel_tol`, with the full test of [`riccati_pair`] at every γ (X∞ ≥ 0, Y∞ ≥ 0,
//! ρ(X∞Y∞) < γ², not only the closed-loop poles). The central controller degenerates as
//! γ → γ_opt, so the delivered one is designed at `γ = γ_opt (1 + gamma_backoff)` and, if
//! its certificate fails, at `γ_opt (1 + gamma_backoff · 2ᵏ)`, k = 1, 2, …, up to
//! `max_raises` times.
//!
//! The certificate is computed on the user's plant (with its `D22`) by routes independent
//! of the synthesis Riccati equations: the closed-loop poles of `P ⋆ K`; `‖P ⋆ K‖∞` by the
//! level-set method of [`lti::hinf_norm`] (an attained value, so a lower bound, at most
//! `γ (1 + 1e-6)`); and the bounded-real lemma at `γ (1 + 1e-6)`
//! ([`crate::riccati::bounded_real`]), whose stabilising solution proves the upper bound.
//! A controller whose certificate fails is never returned.

mod assumptions;
mod central;
mod normalize;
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
        "no controller passed its certificate (γ_opt = {gamma_opt:.6e}; last try at γ = {gamma:.6e}: {reason})"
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
    let test = |gamma: f64, steps: &mut Vec<GammaStep>| -> Result<RiccatiPair, Infeasible> {
        let r = riccati_pair(np, gamma);
        steps.push(GammaStep {
            gamma,
            infeasible: r.as_ref().err().cloned(),
            rejected: None,
        });
        r
    };
    let bound = riccati_pair::d11_bound(np);
    let (mut lo, mut hi) = bracket(bound, options, &mut |g| test(g, &mut steps))?;
    while hi / lo - 1.0 > options.gamma_rel_tol {
        let mid = (lo * hi).sqrt();
        match test(mid, &mut steps) {
            Ok(_) => hi = mid,
            Err(_) => lo = mid,
        }
    }
    let gamma_opt = hi;

    let mut last = String::new();
    let mut gamma = gamma_opt;
    for k in 0..=options.max_raises {
        gamma = gamma_opt * (1.0 + options.gamma_backoff * f64::from(1u32 << k.min(30)));
        let pair = match test(gamma, &mut steps) {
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

/// Finds `lo < hi` with `hi` feasible and `lo` infeasible or at the lower limit.
fn bracket(
    bound: f64,
    options: &HinfOptions,
    test: &mut dyn FnMut(f64) -> Result<RiccatiPair, Infeasible>,
) -> Result<(f64, f64), HinfError> {
    let floor = bound * (1.0 + 1e-9);
    if let Some((lo, hi)) = options.gamma_range {
        if let Err(e) = test(hi) {
            return Err(HinfError::Infeasible {
                gamma_max: hi,
                reason: e.to_string(),
            });
        }
        let lo = lo.max(floor);
        if lo >= hi {
            return Ok((hi * (1.0 - options.gamma_rel_tol), hi));
        }
        return Ok((lo, hi));
    }
    let start = if bound > 0.0 { 2.0 * bound } else { 1.0 };
    let mut gamma = start;
    if test(gamma).is_ok() {
        // Walk down by decades to an infeasible level (or the D11 bound).
        let mut hi = gamma;
        loop {
            let next = (hi / 10.0).max(floor);
            if next <= floor * (1.0 + 1e-12) || hi / next < 1.0 + 1e-12 {
                return Ok((floor, hi));
            }
            if test(next).is_ok() {
                hi = next;
                if hi < 1e-300 {
                    return Ok((0.0f64.max(floor), hi));
                }
            } else {
                return Ok((next, hi));
            }
        }
    }
    let limit = start * 1e16;
    loop {
        let lo = gamma;
        gamma *= 10.0;
        match test(gamma) {
            Ok(_) => return Ok((lo, gamma)),
            Err(e) if gamma >= limit => {
                return Err(HinfError::Infeasible {
                    gamma_max: gamma,
                    reason: e.to_string(),
                });
            }
            Err(_) => {}
        }
    }
}

/// Checks a controller on the user's plant; `Err` says why it fails.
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
    let closed = lft_lower(plant, controller, nmeas, ncon).map_err(|e| format!("closed loop: {e}"))?;
    let abscissa = closed.spectral_abscissa().map_err(|e| e.to_string())?;
    if !(abscissa < 0.0) {
        return Err(format!(
            "closed loop is not stable (spectral abscissa {abscissa:.3e})"
        ));
    }
    let norm = hinf_norm(
        &closed,
        HinfNormOptions {
            rel_tol: options.norm_rel_tol,
            ..Default::default()
        },
    )
    .map_err(|e| format!("closed-loop H∞ norm: {e}"))?;
    let ratio = norm.value / gamma;
    if !(ratio <= 1.0 + CERTIFICATE_SLACK) {
        return Err(format!(
            "closed-loop H∞ norm {:.9e} exceeds γ = {gamma:.9e} (ratio {ratio:.9})",
            norm.value
        ));
    }
    // Second route for the upper bound: the bounded-real Riccati equation at γ (1 + slack).
    let level = gamma * (1.0 + CERTIFICATE_SLACK);
    let brl = crate::riccati::bounded_real(&closed, level)
        .map_err(|e| format!("bounded-real lemma at γ (1 + {CERTIFICATE_SLACK:e}) = {level:.9e} does not confirm ‖P ⋆ K‖∞ < {level:.9e}: {e}"))?;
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
