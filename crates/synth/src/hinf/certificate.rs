//! The certificate of a delivered controller, computed on the user's plant by routes
//! independent of the synthesis Riccati equations: the closed-loop poles of `P ⋆ K`,
//! `‖P ⋆ K‖∞` by the level-set method of [`lti::hinf_norm()`] (an attained value, so a lower
//! bound, at most `γ (1 + CERTIFICATE_SLACK)`), and the bounded-real lemma at
//! `γ (1 + CERTIFICATE_SLACK)` ([`crate::riccati::bounded_real`]), whose stabilising solution
//! proves the upper bound.

use lti::interconnect::lft_lower;
use lti::{HinfNormOptions, StateSpace, hinf_norm};
use serde::{Deserialize, Serialize};

use super::options::CERTIFICATE_SLACK;
use super::riccati_pair::RiccatiPair;

/// How the delivered controller was built.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum ControllerRoute {
    /// The central controller of the Riccati solutions at the delivered γ.
    #[default]
    Central,
    /// The H2 (LQG) controller, delivered at its own closed-loop norm because no central
    /// controller passed its certificate.
    H2,
}

/// What was verified about a delivered controller, with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Certificate {
    /// The γ the controller was designed for.
    pub gamma: f64,
    /// γ_opt from the bracket (its feasible end).
    pub gamma_opt: f64,
    /// The infeasible end of the bracket: no γ at or below it is achievable.
    #[serde(default)]
    pub gamma_lower: f64,
    /// What proves [`Self::gamma_lower`].
    #[serde(default)]
    pub gamma_lower_reason: String,
    /// γ_opt is 0 to working precision: the search stopped at the floor
    /// ([`super::options::GAMMA_FLOOR_REL`] times the plant's scale), which is feasible.
    #[serde(default)]
    pub gamma_opt_is_zero: bool,
    /// How the controller was built.
    #[serde(default)]
    pub route: ControllerRoute,
    /// `max Re λ` of the closed loop `P ⋆ K` (must be negative).
    pub closed_loop_abscissa: f64,
    /// Decoupled blocks the closed loop was checked in (its norm is the largest block's).
    #[serde(default)]
    pub closed_loop_blocks: usize,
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

/// The closed loop `P ⋆ K` checked by routes independent of the synthesis: its poles, its
/// H∞ norm by the level-set method (an attained value, at most `γ (1 + slack)`), and, on a
/// second thread, the bounded-real Riccati equation at `γ (1 + slack)` (a proof of the upper
/// bound). Shared by the H∞ certificate and the polytopic vertex certificates.
///
/// A closed loop that is exactly the direct sum of decoupled blocks (its zero pattern,
/// [`lti::blocks::decoupled_blocks`]; e.g. a block-diagonal controller on a block-diagonal
/// plant) is checked block by block, bit-for-bit identical blocks once: its norm is the
/// largest of the blocks' norms, and the bounded-real lemma holds for it exactly when it
/// holds for every block.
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
    let blocks = lti::blocks::decoupled_blocks(&closed);
    let mut parts: Vec<StateSpace> = Vec::with_capacity(blocks.len());
    if blocks.len() > 1 {
        for b in &blocks {
            let part = lti::blocks::sub_system(&closed, b).map_err(|e| format!("closed-loop block: {e}"))?;
            if !parts.iter().any(|p| lti::blocks::identical(p, &part)) {
                parts.push(part);
            }
        }
    } else {
        parts.push(closed);
    }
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
        let norm = norm.map_err(|e| format!("closed-loop H∞ norm: {e}"))?;
        if worst.is_none_or(|w| norm.value > w.value) {
            worst = Some(norm);
        }
        let ratio = norm.value / gamma;
        if !(ratio <= 1.0 + CERTIFICATE_SLACK) {
            return Err(format!(
                "closed-loop H∞ norm {:.3e} exceeds γ = {gamma:.3e} by {:.1e} (relative; allowed {CERTIFICATE_SLACK:.0e})",
                norm.value,
                ratio - 1.0
            ));
        }
        let solution = solution.map_err(|e| {
            format!(
                "bounded-real lemma at γ (1 + {CERTIFICATE_SLACK:.0e}) = {level:.3e} does not confirm ‖P ⋆ K‖∞ < {level:.3e}: {e}"
            )
        })?;
        brl.residual = brl.residual.max(solution.residual);
        brl.closed_loop_abscissa = brl.closed_loop_abscissa.max(solution.closed_loop_abscissa);
    }
    let norm = worst.ok_or_else(|| "closed loop has no blocks".to_string())?;
    Ok(ClosedLoopCheck {
        abscissa,
        norm,
        ratio: norm.value / gamma,
        brl,
        blocks: blocks.len().max(1),
    })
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

/// Certifies `controller` at `gamma` on the user's plant; `Err` says why it fails.
/// `pair` holds the Riccati solutions the controller was built from (for the record).
#[allow(clippy::too_many_arguments)]
pub(crate) fn certify(
    plant: &StateSpace,
    nmeas: usize,
    ncon: usize,
    controller: &StateSpace,
    gamma: f64,
    pair: &RiccatiPair,
    route: ControllerRoute,
    bracket: &Bracketed,
    norm_rel_tol: f64,
) -> Result<Certificate, String> {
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
    } = check_closed_loop(plant, nmeas, ncon, controller, gamma, norm_options)?;
    Ok(Certificate {
        gamma,
        gamma_opt: bracket.gamma_opt,
        gamma_lower: bracket.gamma_lower,
        gamma_lower_reason: bracket.gamma_lower_reason.clone(),
        gamma_opt_is_zero: bracket.gamma_opt_is_zero,
        route,
        closed_loop_abscissa: abscissa,
        closed_loop_blocks: blocks,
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
