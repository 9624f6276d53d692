//! Which method solves a plant: the automatic choice from the ranks of D12 and D21, and the
//! fallback when a method does not deliver.

use lti::interconnect::Partition;

use super::normalize::{check_rank, svd};
use super::{HinfError, HinfMethod};

/// The method chosen for a plant and why (recorded as the certificate's `method_reason`).
#[derive(Debug, Clone, PartialEq)]
pub struct MethodChoice {
    /// The method (never `Auto`).
    pub method: HinfMethod,
    /// Why it was chosen: the rank of D12 and D21, or the design file's choice, and any
    /// method tried before it that did not deliver.
    pub reason: String,
}

/// The method for `p` when `requested`: the requested one unless `Auto`; for `Auto`,
/// Riccati when D12 has full column rank and D21 full row rank, otherwise the
/// ε-regularisation (which also handles A3/A4 failing, see [`fallback`]).
pub fn choose(p: &Partition, requested: HinfMethod) -> MethodChoice {
    if requested != HinfMethod::Auto {
        return MethodChoice {
            method: requested,
            reason: format!("method: {} in the design's hinf settings", requested.name()),
        };
    }
    let deficiencies: Vec<String> = [rank_deficiency(p, true), rank_deficiency(p, false)]
        .into_iter()
        .flatten()
        .collect();
    if deficiencies.is_empty() {
        MethodChoice {
            method: HinfMethod::Riccati,
            reason: "D12 has full column rank and D21 full row rank (a regular problem)".into(),
        }
    } else {
        MethodChoice {
            method: HinfMethod::Regularized,
            reason: format!("a singular problem: {}", deficiencies.join(" and ")),
        }
    }
}

/// Most states for which `Auto` falls back on the LMIs: their SDPs grow like n⁴ and take
/// minutes beyond this (16 states: over ten minutes on a 2-core machine); `method: Lmi` in
/// the design file uses them at any size.
pub const LMI_FALLBACK_MAX_STATES: usize = 12;

/// What `Auto` tries after `method` failed with `error` on a plant of `nstates` states, if
/// anything: the regularisation after Riccati when A3 or A4 fails (the ε-terms on the
/// states restore them), the LMIs after the regularisation, and after a Riccati search that
/// found no feasible level in its whole upward span although A1 holds (both up to
/// [`LMI_FALLBACK_MAX_STATES`] states). A1 and input errors end the search: no method works
/// around them.
pub fn fallback(method: HinfMethod, error: &HinfError, nstates: usize) -> Option<HinfMethod> {
    if matches!(
        error,
        HinfError::Partition { .. } | HinfError::BadOption { .. } | HinfError::BadRange { .. }
    ) || matches!(error, HinfError::Assumption { assumption: "A1", .. })
    {
        return None;
    }
    match method {
        HinfMethod::Riccati
            if matches!(
                error,
                HinfError::Assumption {
                    assumption: "A3" | "A4",
                    ..
                }
            ) =>
        {
            Some(HinfMethod::Regularized)
        }
        HinfMethod::Riccati
            if nstates <= LMI_FALLBACK_MAX_STATES
                && matches!(error, HinfError::Infeasible { exhausted: true, .. }) =>
        {
            Some(HinfMethod::Lmi)
        }
        HinfMethod::Regularized if nstates <= LMI_FALLBACK_MAX_STATES => Some(HinfMethod::Lmi),
        _ => None,
    }
}

/// `"D12 (3×3) has rank 2 < 3 columns"` when D12 lacks full column rank (`d12 = true`) or
/// D21 full row rank (`d12 = false`); `None` when it has it.
pub fn rank_deficiency(p: &Partition, d12: bool) -> Option<String> {
    let (m, name, kind, full) = if d12 {
        (&p.d12, "D12", "column", p.d12.ncols())
    } else {
        (&p.d21, "D21", "row", p.d21.nrows())
    };
    let sv = svd(m.as_ref(), name).map(|(_, s, _)| s).unwrap_or_default();
    if sv.len() == full && check_rank(&sv, name, kind).is_ok() {
        return None;
    }
    let max = sv.first().copied().unwrap_or(0.0);
    let rank = sv
        .iter()
        .filter(|&&s| s > super::normalize::RANK_TOL * max && s > 0.0)
        .count();
    Some(format!(
        "{name} ({}×{}) has {kind} rank {rank} < {full}",
        m.nrows(),
        m.ncols()
    ))
}
