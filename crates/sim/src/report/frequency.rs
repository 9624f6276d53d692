//! The report's section per H∞ design: its specification plot, the closed-loop peak against
//! γ, the weighted peaks and the loop margins ([`crate::analysis`]).

use std::fmt::Write as _;

use lti::margins::DiskMargin;

use crate::analysis::Analysis;

fn disk_text(d: &DiskMargin) -> String {
    let (lo, hi) = d.gain_interval_db();
    let bound = |x: f64| {
        if x.is_finite() {
            format!("{x:+.2}")
        } else {
            "∞".into()
        }
    };
    format!(
        "α = {:.4} (gain {} to {} dB, phase ±{:.1}°, at {:.3e} rad/s)",
        d.alpha,
        bound(lo),
        bound(hi),
        d.phase_margin_deg,
        d.frequency
    )
}

/// One section per analysis; `figures` are the file names written beside `report.md`.
pub fn sections(analyses: &[(Analysis, Vec<String>)]) -> String {
    let mut s = String::new();
    for (a, figures) in analyses {
        let _ = writeln!(s, "\n## Frequency domain: {} ({})\n", a.name, a.kind);
        if let Some(spec) = figures.iter().find(|f| f.ends_with("_specification.svg")) {
            let _ = writeln!(s, "![specification of {}]({spec})\n", a.name);
        }
        let _ = writeln!(
            s,
            "- Closed loop: ‖T_zw‖∞ = {:.6e} at {:.3e} rad/s (level set), {:.6} γ with γ = {:.6e}.",
            a.closed_loop_peak.value,
            a.closed_loop_peak.frequency,
            a.closed_loop_peak.value / a.gamma,
            a.gamma
        );
        for f in &a.functions {
            if let Some(w) = f.weighted_peak_over_gamma {
                let _ = writeln!(
                    s,
                    "- {} ({}): weighted peak {:.6} γ at {:.3e} rad/s.",
                    f.name, f.description, w.value, w.frequency
                );
            }
        }
        let _ = writeln!(s, "- Loop: {}.", a.convention);
        for point in &a.margins {
            for m in &point.loop_at_a_time {
                let gm = m.classical.gain_margin().map_or("∞".to_string(), |g| {
                    format!(
                        "{:.3} ({:+.2} dB) at {:.3e} rad/s",
                        g.margin,
                        20.0 * g.margin.log10(),
                        g.frequency
                    )
                });
                let pm = m.classical.phase_margin().map_or("∞".to_string(), |p| {
                    format!("{:.2}° at {:.3e} rad/s", p.margin, p.frequency)
                });
                let _ = writeln!(
                    s,
                    "- Margins at the {}, loop {} (the others closed): gain margin {gm}, phase margin {pm}; disk {}.",
                    point.name,
                    m.channel,
                    disk_text(&m.disk)
                );
            }
            if let Some(multi) = &point.multiloop {
                let _ = writeln!(
                    s,
                    "- Simultaneous disk margin at the {} (all loops at once): {}; μ bounds give α ≤ {:.4}.",
                    point.name,
                    disk_text(&multi.guaranteed),
                    multi.alpha_upper
                );
            }
        }
        for note in &a.notes {
            let _ = writeln!(s, "- Note: {note}.");
        }
        let _ = writeln!(
            s,
            "- Figures: {}.",
            figures
                .iter()
                .map(|f| format!("`{f}`"))
                .collect::<Vec<_>>()
                .join(", ")
        );
    }
    s
}
