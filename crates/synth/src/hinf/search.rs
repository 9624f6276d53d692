//! The γ search on one normalised plant: its lower and upper starting ends, the loop over
//! the [`super::bracket`] state machine, and the Riccati test of one level.

use super::*;

/// The plant's scale, which sets the floor below which γ_opt counts as 0: the larger of the
/// H2 controller's closed-loop norm (an achievable level) and `σ̄(P11(s))` at
/// `s = 2 ω e^{jπ/4}`, with `ω` the magnitude of `A`'s fastest eigenvalue (at least
/// `σ̄(D11)`: what the disturbance does to the performance output without control, at a
/// point at least ω away from every pole, so that neither slow poles and near-integrators
/// nor an undamped fastest mode inflate it). The H2 norm alone is no scale when it is itself
/// rounding, as for a plant whose `w → z` the controller cancels exactly.
pub fn plant_scale(p: &Partition, h2_norm: Option<f64>) -> Option<f64> {
    let p11 = StateSpace::new(p.a.clone(), p.b1.clone(), p.c1.clone(), p.d11.clone()).ok()?;
    let fastest = p11.poles().ok()?.iter().map(|l| l.norm()).fold(0.0, f64::max);
    let point = faer::c64::new(
        fastest * std::f64::consts::SQRT_2,
        fastest * std::f64::consts::SQRT_2,
    );
    let open_loop = p11
        .transfer_at(point)
        .ok()
        .and_then(|g| lti::linalg::sigma_max_complex(g.as_ref()).ok())
        .unwrap_or(0.0);
    let d11 = lti::linalg::sigma_max(p.d11.as_ref()).unwrap_or(0.0);
    let scale = h2_norm.unwrap_or(0.0).max(open_loop).max(d11);
    (scale.is_finite() && scale > 0.0).then_some(scale)
}

/// Finds γ_opt to `gamma_rel_tol` (see [`bracket`]). `h2` is the H2 solution with its
/// controller's certified closed-loop norm, `scale` the plant's ([`plant_scale`]).
/// `Ok(Err(why))` when no level was found feasible (the caller may still deliver the H2
/// controller).
pub(super) fn search_gamma_opt(
    np: &Partition,
    options: &HinfOptions,
    h2: Option<(&RiccatiPair, f64)>,
    scale: Option<f64>,
    steps: &mut Vec<GammaStep>,
) -> Result<Result<Bracketed, String>, HinfError> {
    let d11 = riccati_pair::d11_bound(np);
    let mut lower = if d11 > 0.0 {
        (d11 * (1.0 + BOUND_INSET), LowerReason::D11Bound)
    } else {
        (0.0, LowerReason::Zero)
    };
    if let Some((pair, _)) = h2 {
        let coupling = pair.rho_xy.sqrt() * (1.0 - BOUND_INSET);
        if coupling > lower.0 {
            lower = (coupling, LowerReason::Coupling);
        }
    }
    let proven = h2.map(|(_, norm)| norm);
    let (start, can_go_up) = match options.gamma_range {
        Some((lo, hi)) => {
            if lo > lower.0 {
                lower = (lo, LowerReason::Range);
            }
            (hi, false)
        }
        // Never below the floor: an H2 norm under it is rounding of a zero optimum.
        None => (
            proven.map_or(FALLBACK_START * d11.max(0.1), |n| {
                (n * (1.0 + H2_START_MARGIN)).max(scale.map_or(0.0, |s| s * GAMMA_FLOOR_REL))
            }),
            true,
        ),
    };
    if !can_go_up && lower.0 >= start {
        // A user range entirely below a rigorous lower bound.
        return Err(HinfError::Infeasible {
            gamma_max: start,
            reason: format!("γ is not above the lower bound {:.3e} ({})", lower.0, lower.1),
            exhausted: false,
        });
    }
    let mut bracket = Bracket::new(
        options.gamma_rel_tol,
        GAMMA_FLOOR_REL,
        scale,
        lower,
        start,
        can_go_up,
    );
    for _ in 0..MAX_LEVELS {
        match bracket.next() {
            Next::Test(gamma) => {
                let outcome = match test_level(np, gamma, proven, steps) {
                    Ok(pair) => Outcome::Feasible {
                        margin: (pair.rho_xy / (gamma * gamma)).ln(),
                    },
                    Err(e) => match steps.last().map(|s| s.verdict) {
                        Some(Verdict::Undecided) => Outcome::Undecided,
                        _ => Outcome::Infeasible {
                            margin: coupling_margin(&e),
                        },
                    },
                };
                bracket.record(gamma, outcome);
                if let Some(step) = steps.last_mut() {
                    step.bracket = bracket.ends();
                }
            }
            Next::Converged(c) => {
                let at_floor = bracket.at_floor();
                return Ok(Ok(Bracketed {
                    gamma_opt: c.gamma_opt,
                    gamma_lower: c.lower,
                    gamma_lower_reason: match c.undecided_gap {
                        Some(gap) => format!(
                            "{}; levels from {:.3e} up to {:.3e} could not be decided",
                            c.reason, c.lower, gap
                        ),
                        None => c.reason.to_string(),
                    },
                    gamma_opt_is_zero: at_floor,
                }));
            }
            Next::NoFeasibleLevel { highest } => {
                let last = steps.last().and_then(|s| s.infeasible.as_ref());
                let why = match last {
                    None => "no level tested".to_string(),
                    Some(e) if can_go_up => infeasible_hint(e),
                    Some(e) => e.to_string(),
                };
                if !can_go_up {
                    return Err(HinfError::Infeasible {
                        gamma_max: highest,
                        reason: why,
                        exhausted: false,
                    });
                }
                return Ok(Err(format!(
                    "no level up to {highest:.3e} passed the Riccati test (last: {why})"
                )));
            }
        }
    }
    Err(HinfError::Numerical {
        what: format!("the γ search did not converge in {MAX_LEVELS} levels"),
    })
}

/// Runs the Riccati test at γ and records it. A level at or above `proven` (a norm that a
/// stabilising controller attains) is feasible: a failure there can only be numerical, and
/// is recorded as undecided.
pub(super) fn test_level(
    np: &Partition,
    gamma: f64,
    proven: Option<f64>,
    steps: &mut Vec<GammaStep>,
) -> Result<RiccatiPair, Infeasible> {
    let r = riccati_pair(np, gamma);
    let (verdict, coupling) = match &r {
        Ok(p) => (Verdict::Feasible, Some(p.rho_xy / (gamma * gamma))),
        Err(e) => {
            let contradicted = proven.is_some_and(|n| gamma > n);
            let verdict = if e.is_numerical() || contradicted {
                Verdict::Undecided
            } else {
                Verdict::Infeasible
            };
            (verdict, coupling_margin(e).map(f64::exp))
        }
    };
    let bracket = steps.last().map_or((0.0, f64::INFINITY), |s| s.bracket);
    steps.push(GammaStep {
        gamma,
        verdict,
        infeasible: r.as_ref().err().cloned(),
        coupling,
        bracket,
        rejected: None,
        block: 0,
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

/// Why even a large γ fails, with what that usually means.
fn infeasible_hint(e: &Infeasible) -> String {
    let hint = match e {
        Infeasible::XRiccati(_) | Infeasible::XIndefinite { .. } => {
            "; at large γ the X∞ equation is nearly the LQR one, so (A, B2) is nearly not stabilisable or A3 nearly fails"
        }
        Infeasible::YRiccati(_) | Infeasible::YIndefinite { .. } => {
            "; at large γ the Y∞ equation is nearly the Kalman one, so (C2, A) is nearly not detectable or A4 nearly fails"
        }
        _ => "",
    };
    format!("{e}{hint}")
}
