//! The report's tables: Table III (computational effort beside the paper's), Table IV (the
//! four criteria with measured numbers and the paper's marks) and the ranking's text.

use std::fmt::Write as _;

use super::ranking;
use crate::study::Study;

/// The paper's Table III: mean time of one control loop in MATLAB (ms), by law kind.
pub fn paper_step_time_ms(kind: &str) -> Option<f64> {
    match kind {
        "mbpd" => Some(7.25),
        "mbpd_hinf" => Some(8.92),
        "lpv_hinf" => Some(8.15),
        _ => None,
    }
}

/// The paper's Table IV marks, by law kind: design complexity, trajectory errors, required
/// torques, computational effort.
fn paper_marks(kind: &str) -> [&'static str; 4] {
    match kind {
        "mbpd" => ["++", "-", "++", "+++"],
        "mbpd_hinf" => ["+", "+++", "++", "+"],
        "lpv_hinf" => ["-", "++", "+", "++"],
        _ => ["?", "?", "?", "?"],
    }
}

/// Table III as markdown.
pub fn table_iii(study: &Study) -> String {
    let mut s = String::from(
        "| controller | paper, MATLAB (ms per loop) | ours: `step` median (µs) | ours: `step` p99 (µs) |\n|---|---|---|---|\n",
    );
    for o in &study.outcomes {
        let paper = paper_step_time_ms(o.kind).map_or("-".into(), |v| format!("{v:.2}"));
        let _ = writeln!(
            s,
            "| {} | {paper} | {:.3} | {:.3} |",
            o.controller.name, o.metrics.step_time_median_us, o.metrics.step_time_p99_us
        );
    }
    s
}

/// The ranking marks of one criterion: the best of n controllers gets n `+`, the next n − 1, …
fn marks(values: &[f64]) -> Vec<usize> {
    let n = values.len();
    ranking::ranks(values).into_iter().map(|r| n + 1 - r).collect()
}

/// The per-controller marks for the four criteria of Table IV, from the measured numbers:
/// design complexity (controllers, LMIs, order, tuning parameters; lexicographic), RMS joint
/// error, RMS torque and median step time (lower is better each).
pub fn table_iv_marks(study: &Study) -> Vec<[usize; 4]> {
    let o = &study.outcomes;
    let complexity: Vec<f64> =
        ranking::complexity_ranks(&o.iter().map(|c| c.controller.complexity).collect::<Vec<_>>())
            .into_iter()
            .map(|r| r as f64)
            .collect();
    let columns = [
        marks(&complexity),
        marks(&o.iter().map(|c| c.metrics.rms_error_rad).collect::<Vec<_>>()),
        marks(&o.iter().map(|c| c.metrics.rms_torque_nm).collect::<Vec<_>>()),
        marks(
            &o.iter()
                .map(|c| c.metrics.step_time_median_us)
                .collect::<Vec<_>>(),
        ),
    ];
    (0..o.len())
        .map(|i| std::array::from_fn(|k| columns[k][i]))
        .collect()
}

/// Table IV as markdown: measured numbers, our marks per criterion and the paper's.
pub fn table_iv(study: &Study) -> String {
    let all_marks = table_iv_marks(study);
    let plus = |n: usize| "+".repeat(n);
    let mut s = String::from(
        "| controller | design complexity (tuning parameters / LMIs / order / controllers) | RMS error (rad) | RMS / peak torque (N m) | roughness (N m/sample) | `step` (µs) | marks: complexity, errors, torques, effort | paper's marks |\n|---|---|---|---|---|---|---|---|\n",
    );
    for (o, m) in study.outcomes.iter().zip(&all_marks) {
        let c = o.controller.complexity;
        let x = &o.metrics;
        let _ = writeln!(
            s,
            "| {} | {} / {} / {} / {} | {:.3e} | {:.3} / {:.3} | {:.3e} | {:.3} | {} {} {} {} | {} |",
            o.controller.name,
            c.tuning_parameters,
            c.lmis_solved,
            c.controller_order,
            c.controllers,
            x.rms_error_rad,
            x.rms_torque_nm,
            x.peak_torque_nm,
            x.roughness_nm,
            x.step_time_median_us,
            plus(m[0]),
            plus(m[1]),
            plus(m[2]),
            plus(m[3]),
            paper_marks(o.kind).join(" "),
        );
    }
    s
}

/// The sentence for one failed requirement: what, the measured value on which joint, the limit.
pub fn failure_text(f: &ranking::Failure) -> String {
    let (what, unit, degrees) = match f.requirement {
        ranking::Requirement::Accuracy => ("accuracy", "rad", true),
        ranking::Requirement::Torque => ("torque", "N m", false),
    };
    let deg = |v: f64| {
        if degrees {
            format!(" ({:.2}°)", v.to_degrees())
        } else {
            String::new()
        }
    };
    let quantity = match f.requirement {
        ranking::Requirement::Accuracy => "maximum joint error",
        ranking::Requirement::Torque => "peak torque",
    };
    format!(
        "fails the {what} requirement: {quantity} {:.3e} {unit}{} on joint {} > limit {:.3e} {unit}{}",
        f.measured,
        deg(f.measured),
        f.joint,
        f.limit,
        deg(f.limit)
    )
}

/// The requirements of the scenario as text.
fn requirements_text(r: &crate::scenario::Requirements) -> String {
    let mut parts = Vec::new();
    if let Some(e) = r.max_joint_error_rad {
        parts.push(format!(
            "maximum joint error ≤ {e:.3e} rad ({:.2}°)",
            e.to_degrees()
        ));
    }
    if let Some(t) = r.peak_torque_nm {
        parts.push(format!("peak torque ≤ {t} N m per joint"));
    }
    if parts.is_empty() {
        "none (every controller is ranked)".into()
    } else {
        parts.join(", ")
    }
}

/// The paper's Table IV total, as printed.
fn paper_total(kind: &str) -> &'static str {
    match kind {
        "mbpd" | "mbpd_hinf" => "++++++",
        "lpv_hinf" => "++++",
        _ => "?",
    }
}

/// The ranking section: requirements, failures, Pareto front and weighted score, with the
/// paper's marks beside.
pub fn ranking_text(study: &Study) -> String {
    let ranked = ranking::of_study(study);
    let f = &study.setup.scenario.file;
    let w = f.criterion_weights;
    let mut s = format!(
        "Requirements of the scenario: {}. Weights of the score (complexity, errors, torques, effort): {}, {}, {}, {}.\n\n",
        requirements_text(&f.requirements),
        w.design_complexity,
        w.trajectory_error,
        w.required_torque,
        w.computational_effort,
    );
    s.push_str(
        "| rank | controller | requirements | Pareto-optimal | normalised costs: complexity, errors, torques, effort | score | paper's marks | paper's total |\n|---|---|---|---|---|---|---|---|\n",
    );
    let mut order: Vec<usize> = (0..ranked.len()).collect();
    order.sort_by_key(|&i| ranked[i].rank.unwrap_or(usize::MAX));
    for i in order {
        let r = &ranked[i];
        let kind = study.outcomes[i].kind;
        let requirements = if r.is_ranked() {
            "met".to_string()
        } else {
            r.failures
                .iter()
                .map(|f| format!("fails {}", f.requirement.label()))
                .collect::<Vec<_>>()
                .join("; ")
        };
        let pareto = if !r.is_ranked() {
            "-".to_string()
        } else if r.dominated_by.is_empty() {
            "yes".to_string()
        } else {
            format!("no (dominated by {})", r.dominated_by.join(", "))
        };
        let normalised = r.normalised.map_or("-".to_string(), |n| {
            n.iter().map(|v| format!("{v:.3}")).collect::<Vec<_>>().join(", ")
        });
        let _ = writeln!(
            s,
            "| {} | {} | {requirements} | {pareto} | {normalised} | {} | {} | {} |",
            r.rank.map_or("not ranked".to_string(), |k| k.to_string()),
            r.name,
            r.score.map_or("-".to_string(), |v| format!("{v:.3}")),
            paper_marks(kind).join(" "),
            paper_total(kind),
        );
    }
    s.push('\n');
    for r in ranked.iter().filter(|r| !r.is_ranked()) {
        for f in &r.failures {
            let _ = writeln!(s, "- {} {}.", r.name, failure_text(f));
        }
    }
    s.push_str(
        "\nMethod: a controller that fails a requirement is not ranked. Among the others, A dominates B \
         when A is no worse on all four criteria and better on one (lower is better: design complexity \
         by its rank, compared on controllers, LMIs, order, then tuning parameters; RMS error; RMS \
         torque; median `step` time); the Pareto-optimal ones are dominated by none. Each criterion's \
         cost is normalised over the ranked controllers by min–max, (v − min)/(max − min), 0 for the \
         best and 1 for the worst, and the score is the weighted mean of the four normalised costs \
         (lower is better; equal scores share a rank). The paper's marks are beside; the paper reads \
         \"-\" as −1 in its totals (MB-PD: 2 − 1 + 2 + 3 = 6), and its MB-PD/H∞ marks add to 7, \
         not the 6 it prints.\n",
    );
    s
}
