//! Margins as one line of text, for `cargo xtask analyze` and the report.

use lti::margins::{ClassicalMargins, DiskMargin};

/// `GM … (… dB) at … rad/s, PM …° at … rad/s`, with `∞` for a margin without crossing and a
/// warning when the nominal closed loop is unstable.
pub fn classical(c: &ClassicalMargins) -> String {
    let gm = c.gain_margin().map_or_else(
        || "GM ∞".to_string(),
        |g| {
            format!(
                "GM {:.4} ({:+.2} dB) at {:.4e} rad/s",
                g.margin,
                20.0 * g.margin.log10(),
                g.frequency
            )
        },
    );
    let pm = c.phase_margin().map_or_else(
        || "PM ∞ (|L| never crosses 1)".to_string(),
        |p| format!("PM {:.2}° at {:.4e} rad/s", p.margin, p.frequency),
    );
    let stability = if c.closed_loop_stable {
        ""
    } else {
        " (closed loop UNSTABLE)"
    };
    format!("{gm}, {pm}{stability}")
}

/// `α = …: gain [lo, hi] dB, phase ±…° at ω = … rad/s`.
pub fn disk(d: &DiskMargin) -> String {
    let (lo, hi) = d.gain_interval_db();
    let hi_text = if hi.is_finite() {
        format!("{hi:+.2}")
    } else {
        "+∞".into()
    };
    let lo_text = if lo.is_finite() {
        format!("{lo:+.2}")
    } else {
        "−∞".into()
    };
    format!(
        "α = {:.4}: gain [{lo_text}, {hi_text}] dB, phase ±{:.2}° at ω = {:.4e} rad/s",
        d.alpha, d.phase_margin_deg, d.frequency
    )
}
