//! The report's section per H∞ design: its specification plot, the closed-loop peak against
//! γ, the weighted peaks and the loop margins ([`crate::analysis`]).

use std::fmt::Write as _;

use crate::analysis::Analysis;
use crate::analysis::margin_text;

/// A ratio to γ: six decimals near 1, scientific notation for the small ones (which six
/// decimals would print as 0).
fn ratio_text(x: f64) -> String {
    if x >= 1e-2 {
        format!("{x:.6}")
    } else {
        format!("{x:.3e}")
    }
}

/// The frequency-domain section of one H∞ design.
#[derive(Debug, Clone)]
pub enum Section {
    /// The views, with the file names of their figures beside `report.md`.
    View(Box<Analysis>, Vec<String>),
    /// The analysis failed: the design's name and why (the rest of the report stands).
    Failed {
        /// The controller's name.
        name: String,
        /// Why, with its causes.
        message: String,
    },
}

/// One section per H∞ design.
pub fn sections(sections: &[Section]) -> String {
    let mut s = String::new();
    for section in sections {
        let (a, figures) = match section {
            Section::View(a, figures) => (a, figures),
            Section::Failed { name, message } => {
                let _ = writeln!(
                    s,
                    "\n## Frequency domain: {name}\n\nThe analysis failed: {message}."
                );
                continue;
            }
        };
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
                    "- {} ({}): weighted peak {} γ at {:.3e} rad/s.",
                    f.name,
                    f.description,
                    ratio_text(w.value),
                    w.frequency
                );
            }
        }
        let _ = writeln!(s, "- Loop: {}.", a.convention);
        for point in &a.margins {
            for m in &point.loop_at_a_time {
                let _ = writeln!(
                    s,
                    "- Margins at {}, loop {} (the others closed): {}; disk {}.",
                    point.name,
                    m.channel,
                    margin_text::classical(&m.classical),
                    margin_text::disk(&m.disk)
                );
            }
            if let Some(multi) = &point.multiloop {
                let _ = writeln!(
                    s,
                    "- Simultaneous disk margin at {} (all loops at once): {}; μ bounds give α ≤ {:.4}.",
                    point.name,
                    margin_text::disk(&multi.guaranteed),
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
