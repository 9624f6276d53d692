//! Settings of the γ-iteration (the `hinf:` section of a design file) and the tolerances of
//! the search, each named and explained.

pub use formats::HinfOptions;

use super::HinfError;

/// Relative slack of the certificate: `‖P ⋆ K‖∞ ≤ γ (1 + CERTIFICATE_SLACK)`.
pub const CERTIFICATE_SLACK: f64 = 1e-6;

/// γ_opt below `GAMMA_FLOOR_REL` times the plant's own scale ([`super::plant_scale`]: the
/// closed-loop norm of its H2 controller or the open-loop gain from `w` to `z`, whichever is
/// larger) counts as 0 to working precision: the search does not go below that floor, and
/// the controller is delivered at it. At 1e-8 the `γ²` terms of the Riccati equations at the
/// floor are still 1e-16 of the plant's, at the edge of double precision.
pub const GAMMA_FLOOR_REL: f64 = 1e-8;

/// Largest factor by which the search raises a level looking for a feasible one, from the
/// first level it tries, before giving up (24 decades: far beyond any level whose Riccati
/// equations could be solved in double precision).
pub const UPWARD_SEARCH_SPAN: f64 = 1e24;

/// Factor of each upward step of the search for a feasible level.
pub const UPWARD_STEP: f64 = 100.0;

/// Relative inset of a rigorous lower bound (D11, coupling): a level this close to it is not
/// tested, since rounding in the bound itself is of that order.
pub const BOUND_INSET: f64 = 1e-9;

/// Regula-falsi steps in a row that may fail to halve the bracket (in `log γ`) before the
/// search falls back to geometric bisection.
pub const MAX_SLOW_STEPS: u32 = 6;

/// Checks every option's range; the error names the option, its value and why.
pub fn validate(o: &HinfOptions) -> Result<(), HinfError> {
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
