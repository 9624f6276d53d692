//! `report.md` of a sweep.

use super::SweepPlan;
use super::result::VariantResult;
use super::summary::SweepReport;

/// The report's text.
pub fn of(plan: &SweepPlan, report: &SweepReport) -> String {
    let sweep = &plan.sweep;
    let mut s = format!("# Trade-off sweep of {}\n\n", sweep.base.file.name);
    s.push_str(&format!(
        "- sweep file: `{}`\n- base design: `{}`\n- scenario: `{}` (the nominal run, draw 0)\n\
         - variants: {} (the grid over the parameters, first parameter slowest), {} evaluated\n\
         - Monte Carlo draws per variant: {}\n\n",
        sweep.path.display(),
        sweep.base.path.display(),
        plan.setup.scenario.path.display(),
        report.variants.len(),
        report
            .variants
            .iter()
            .filter(|r| r.evaluation().is_some())
            .count(),
        sweep.file.monte_carlo,
    ));
    for p in &sweep.file.parameters {
        let values: Vec<String> = p.values.iter().map(ToString::to_string).collect();
        s.push_str(&format!("- `{}`: {}\n", p.path, values.join(", ")));
    }
    s.push_str("\n## Results\n\n");
    s.push_str(&report.table());
    s.push_str(&format!(
        "\n**◆** Pareto-optimal over RMS joint error and RMS torque (both lower is better) among the \
         evaluated variants: {}.\n",
        if report.pareto.is_empty() {
            "none".to_string()
        } else {
            report
                .pareto
                .iter()
                .map(ToString::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        }
    ));
    s.push_str("\n## The base design against the front\n\n");
    s.push_str(&report.base_text());
    s.push_str("\n\n![RMS error against RMS torque, the Pareto front marked](pareto.svg)\n");
    if let Some(table) = monte_carlo_table(report) {
        s.push_str("\n## Monte Carlo: mean [5th, 95th percentile]\n\n");
        s.push_str(&table);
    }
    let requirements = report.requirement_failures();
    if !requirements.is_empty() {
        s.push_str("\n## Requirements not met (nominal run)\n\n");
        for f in requirements {
            s.push_str(&format!("- {f}\n"));
        }
    }
    let failures = report.failures();
    if !failures.is_empty() {
        s.push_str("\n## Failed\n\n");
        for f in failures {
            s.push_str(&format!("- {f}\n"));
        }
    }
    s.push_str(
        "\n## Files\n\n- `results.json`: every result (values, γ, certificate, metrics, Monte Carlo), \
         the front and the base design's place.\n- `designs/`: every variant's design file; \
         `controllers/`: their certified controllers; `pareto/`: the Pareto-optimal designs.\n\
         - `pareto.svg`: the plot above.\n",
    );
    s
}

fn monte_carlo_table(report: &SweepReport) -> Option<String> {
    let rows: Vec<String> = std::iter::once(&report.base)
        .chain(&report.variants)
        .filter_map(|r: &VariantResult| {
            let mc = r.evaluation()?.monte_carlo?;
            let k = r.k.map_or_else(|| "base".to_string(), |k| k.to_string());
            let e = mc.rms_error_rad;
            let t = mc.rms_torque_nm;
            Some(format!(
                "| {k} | {} | {:.4e} [{:.4e}, {:.4e}] | {:.4} [{:.4}, {:.4}] | {:.4e} | {:.4} |\n",
                mc.draws,
                e.mean,
                e.p5,
                e.p95,
                t.mean,
                t.p5,
                t.p95,
                mc.max_error_rad.p95,
                mc.peak_torque_nm.p95
            ))
        })
        .collect();
    (!rows.is_empty()).then(|| {
        format!(
            "| k | draws | RMS error (rad) | RMS torque (N m) | max error p95 (rad) | peak torque p95 (N m) |\n\
             | --- | --- | --- | --- | --- | --- |\n{}",
            rows.concat()
        )
    })
}
