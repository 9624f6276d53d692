//! The certificate of a delivered controller, computed on the user's plant by routes
//! independent of the synthesis Riccati equations: the closed-loop poles of `P ⋆ K`,
//! `‖P ⋆ K‖∞` by the level-set method of [`lti::hinf_norm()`] (an attained value, so a lower
//! bound, at most `γ (1 + CERTIFICATE_SLACK)`), and the bounded-real lemma at
//! `γ (1 + CERTIFICATE_SLACK)` ([`crate::riccati::bounded_real`]), whose stabilising solution
//! proves the upper bound.

use lti::interconnect::lft_lower;
use lti::{HinfNormOptions, StateSpace, hinf_norm};

use super::options::CERTIFICATE_SLACK;
use super::riccati_pair::RiccatiPair;

pub use formats::{ControllerRoute, HinfCertificate};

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
) -> Result<HinfCertificate, String> {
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
    Ok(HinfCertificate {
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
