//! The settings of polytopic synthesis and their ranges.

use super::LpvError;

/// The largest `max_raises`: the back-off is doubled at most this many times
/// (1 << 20 fits the u32 factor).
const MAX_RAISES: u32 = 20;

pub use formats::LpvOptions;

/// Checks every option's range.
pub(super) fn validate(o: &LpvOptions) -> Result<(), LpvError> {
    let check = |name: &'static str, value: f64, ok: bool, why: &'static str| {
        if ok && value.is_finite() {
            Ok(())
        } else {
            Err(LpvError::BadOption { name, value, why })
        }
    };
    if let Some(g) = o.gamma_scale {
        check("gamma_scale", g, g > 0.0, "must be positive and finite")?;
    }
    check(
        "gamma_backoff",
        o.gamma_backoff,
        o.gamma_backoff > 0.0 && o.gamma_backoff < 10.0,
        "must be in (0, 10)",
    )?;
    check(
        "gamma_rel_tol",
        o.gamma_rel_tol,
        o.gamma_rel_tol >= 1e-12 && o.gamma_rel_tol < 0.1,
        "must be in [1e-12, 0.1)",
    )?;
    check(
        "trace_weight",
        o.trace_weight,
        o.trace_weight >= 0.0,
        "must be ≥ 0",
    )?;
    check(
        "variable_bound",
        o.variable_bound,
        o.variable_bound > 1.0,
        "must be > 1",
    )?;
    check(
        "controller_bound",
        o.controller_bound,
        o.controller_bound > 0.0,
        "must be > 0",
    )?;
    check(
        "max_raises",
        f64::from(o.max_raises),
        o.max_raises <= MAX_RAISES,
        "must be at most 20",
    )?;
    if let Some(t) = o.sdp.time_limit_s {
        check(
            "sdp.time_limit_s",
            t,
            t > 0.0,
            "must be positive and finite (seconds)",
        )?;
    }
    check(
        "sdp.tolerance",
        o.sdp.tolerance,
        o.sdp.tolerance > 0.0 && o.sdp.tolerance < 1e-3,
        "must be in (0, 1e-3)",
    )
}
