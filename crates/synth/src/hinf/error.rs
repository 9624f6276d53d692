//! Errors of H∞ synthesis. Numbers are printed with 4 significant digits (`3.611e60`).

use thiserror::Error;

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
        "no γ up to {gamma_max:.3e} is achievable: at γ = {gamma_max:.3e}, {reason}; widen gamma_range or check the weights"
    )]
    Infeasible {
        /// Largest γ tried.
        gamma_max: f64,
        /// Why it failed.
        reason: String,
        /// The search rose through its whole upward span (no `gamma_range` given) without a
        /// level that passed: a stabilisable and detectable plant has a finite γ (the H2
        /// controller's), so this is the method failing numerically, not an infeasible problem.
        exhausted: bool,
    },
    /// The γ range given is empty or invalid.
    #[error("gamma_range ({lo:.3e}, {hi:.3e}) is invalid: it must satisfy 0 < lo < hi and be finite")]
    BadRange {
        /// Lower end.
        lo: f64,
        /// Upper end.
        hi: f64,
    },
    /// An option is out of range.
    #[error("option {name} = {value:.3e} is invalid: {why}")]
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
        "no controller passed its certificate (γ_opt = {gamma_opt:.3e}; last try at γ = {gamma:.3e}: {reason}); a larger gamma_backoff or max_raises may help, and so may rescaling the weights (see `inspect DESIGN.ron`)"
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

/// A ratio with 4 significant digits, or as `1 ± δ` when it is within 1e-3 of 1, so that a
/// small miss stays visible.
pub(crate) fn show_ratio(ratio: f64) -> String {
    let delta = ratio - 1.0;
    if delta != 0.0 && delta.abs() < 1e-3 {
        format!("1 {} {:.1e}", if delta > 0.0 { "+" } else { "−" }, delta.abs())
    } else {
        format!("{ratio:.4}")
    }
}
