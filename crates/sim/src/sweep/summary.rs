//! The sweep's report computed from the results: the Pareto front of RMS joint error against
//! RMS torque over the evaluated variants, where the base design sits against it, and the
//! table.

use serde::{Deserialize, Serialize};

use super::pareto;
use super::result::{Outcome, VariantResult};
use crate::SimError;

/// The sweep's report: the results, the front and the base design's place.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepReport {
    /// The parameters' paths, in the sweep file's order.
    pub parameters: Vec<String>,
    /// The base design's result.
    pub base: VariantResult,
    /// The variants' results, in k order.
    pub variants: Vec<VariantResult>,
    /// The variants on the Pareto front (RMS error and RMS torque, both minimised, over the
    /// evaluated variants), ascending k.
    pub pareto: Vec<usize>,
    /// Where the base design sits against the front.
    pub base_position: BasePosition,
}

/// The base design against the variants.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BasePosition {
    /// Whether the base design was evaluated.
    pub evaluated: bool,
    /// The variants whose values are the base design's own.
    pub same_values_as: Vec<usize>,
    /// The variants that dominate it (no larger RMS error and RMS torque, one smaller).
    pub dominated_by: Vec<usize>,
    /// Whether no variant dominates it.
    pub on_front: bool,
}

/// The report of `base` and the `variants` (each once, in increasing k; missing k are
/// allowed, a partial sweep): the front, the base design's place.
pub fn report(
    parameters: Vec<String>,
    base: VariantResult,
    variants: Vec<VariantResult>,
) -> Result<SweepReport, SimError> {
    let label = |r: &VariantResult| {
        r.k.map_or_else(|| "the base design".to_string(), |k| format!("variant {k}"))
    };
    for pair in variants.windows(2) {
        if !matches!((pair[0].k, pair[1].k), (Some(a), Some(b)) if a < b) {
            return Err(SimError::SweepOrder {
                after: label(&pair[0]),
                found: label(&pair[1]),
            });
        }
    }
    if let Some(r) = variants.iter().find(|r| r.k.is_none()) {
        return Err(SimError::SweepOrder {
            after: "the variants".into(),
            found: label(r),
        });
    }
    let points: Vec<(f64, f64)> = variants
        .iter()
        .map(|r| r.point().unwrap_or((f64::NAN, f64::NAN)))
        .collect();
    let on_front = pareto::front(&points);
    let pareto: Vec<usize> = variants
        .iter()
        .zip(&on_front)
        .filter(|(_, on)| **on)
        .filter_map(|(r, _)| r.k)
        .collect();
    let base_point = base.point();
    let dominated_by: Vec<usize> = match base_point {
        Some(b) => variants
            .iter()
            .filter(|r| r.point().is_some_and(|p| pareto::dominates(p, b)))
            .filter_map(|r| r.k)
            .collect(),
        None => Vec::new(),
    };
    let same_values_as = variants
        .iter()
        .filter(|r| !base.values.is_empty() && r.values == base.values)
        .filter_map(|r| r.k)
        .collect();
    Ok(SweepReport {
        parameters,
        base_position: BasePosition {
            evaluated: base_point.is_some(),
            same_values_as,
            on_front: base_point.is_some() && dominated_by.is_empty(),
            dominated_by,
        },
        base,
        variants,
        pareto,
    })
}

impl SweepReport {
    /// The short name of each parameter in the table: its last three steps, or the whole path
    /// where those are not unique.
    fn columns(&self) -> Vec<String> {
        let short = |p: &str| {
            let steps: Vec<&str> = p.split('.').collect();
            steps[steps.len().saturating_sub(3)..].join(".")
        };
        let shorts: Vec<String> = self.parameters.iter().map(|p| short(p)).collect();
        let unique = shorts
            .iter()
            .all(|s| shorts.iter().filter(|t| *t == s).count() == 1);
        if unique { shorts } else { self.parameters.clone() }
    }

    /// The table (markdown): the base design first, then every variant; a failed variant's
    /// row says at which stage (the reasons are in [`Self::failures`]).
    pub fn table(&self) -> String {
        let columns = self.columns();
        let mut s = format!(
            "| k | design | {} | γ | certificate | RMS error (rad) | max error (rad) | RMS torque (N m) | peak torque (N m) | requirements | Pareto |\n|",
            columns.join(" | ")
        );
        s.push_str(&" --- |".repeat(columns.len() + 10));
        s.push('\n');
        for r in std::iter::once(&self.base).chain(&self.variants) {
            s.push_str(&self.row(r));
        }
        s
    }

    fn row(&self, r: &VariantResult) -> String {
        let k = r.k.map_or_else(|| "base".to_string(), |k| k.to_string());
        let values: Vec<String> = self
            .parameters
            .iter()
            .map(|p| {
                r.values
                    .iter()
                    .find(|v| &v.path == p)
                    .map_or_else(|| "–".to_string(), |v| v.value.to_string())
            })
            .collect();
        let mut s = format!("| {k} | {} | {} |", r.name, values.join(" | "));
        match &r.outcome {
            Outcome::Failed(f) => {
                s.push_str(&format!(" failed ({}) |", f.stage.label()));
                s.push_str(&" |".repeat(8));
            }
            Outcome::Evaluated(e) => {
                let gamma = e.gamma.map_or_else(|| "–".to_string(), |g| format!("{g:.4e}"));
                let certificate = e.certificate.map_or_else(
                    || "– (no H∞ part)".to_string(),
                    |c| {
                        if c.ok {
                            format!("ok ({:.6})", c.norm_over_gamma)
                        } else {
                            format!("fails ({:.6})", c.norm_over_gamma)
                        }
                    },
                );
                let requirements = if e.requirement_failures.is_empty() {
                    "met".to_string()
                } else {
                    format!("fails {}", e.requirement_failures.len())
                };
                let mark = match r.k {
                    Some(k) if self.pareto.contains(&k) => "**◆**",
                    None if self.base_position.on_front => "(on the front)",
                    _ => "",
                };
                s.push_str(&format!(
                    " {gamma} | {certificate} | {:.4e} | {:.4e} | {:.4} | {:.4} | {requirements} | {mark} |",
                    e.rms_error_rad, e.max_error_rad, e.rms_torque_nm, e.peak_torque_nm
                ));
            }
        }
        s.push('\n');
        s
    }

    /// Each failed variant (and the base design, if it failed) with its stage and reason.
    pub fn failures(&self) -> Vec<String> {
        std::iter::once(&self.base)
            .chain(&self.variants)
            .filter_map(|r| match &r.outcome {
                Outcome::Failed(f) => Some(format!("{} failed at {}: {}", r.name, f.stage.label(), f.reason)),
                Outcome::Evaluated(_) => None,
            })
            .collect()
    }

    /// Each requirement a variant fails, as `name: failure`.
    pub fn requirement_failures(&self) -> Vec<String> {
        std::iter::once(&self.base)
            .chain(&self.variants)
            .filter_map(|r| r.evaluation().map(|e| (r, e)))
            .flat_map(|(r, e)| {
                e.requirement_failures
                    .iter()
                    .map(move |f| format!("{}: {f}", r.name))
            })
            .collect()
    }

    /// Where the base design sits against the front, in words with the numbers.
    pub fn base_text(&self) -> String {
        let b = &self.base;
        let Some((torque, error)) = b.point() else {
            return format!("The base design {} could not be evaluated.", b.name);
        };
        let mut s = format!(
            "The base design {} has RMS error {error:.4e} rad at RMS torque {torque:.4} N m",
            b.name
        );
        if !self.base_position.same_values_as.is_empty() {
            s.push_str(&format!(
                " (its values are those of variant {}, {})",
                list(&self.base_position.same_values_as),
                if self
                    .base_position
                    .same_values_as
                    .iter()
                    .all(|&k| self.variant(k).and_then(VariantResult::point) == Some((torque, error)))
                {
                    "with the same numbers"
                } else {
                    "but other numbers"
                }
            ));
        }
        if self.base_position.on_front {
            s.push_str(": no variant dominates it; it is on the front.");
            let (lower_torque, higher_torque): (Vec<_>, Vec<_>) = self
                .pareto
                .iter()
                .filter_map(|&k| self.variant(k).and_then(|r| r.point()).map(|p| (k, p)))
                .filter(|(_, p)| *p != (torque, error))
                .partition(|(_, p)| p.0 < torque);
            for (side, points) in [("less", lower_torque), ("more", higher_torque)] {
                if let Some((k, p)) = points
                    .iter()
                    .min_by(|a, b| (a.1.0 - torque).abs().total_cmp(&(b.1.0 - torque).abs()))
                {
                    s.push_str(&format!(
                        " The nearest front variant with {side} torque, {k}, has {:.3} × its RMS torque at {:.3} × its RMS error.",
                        p.0 / torque,
                        p.1 / error
                    ));
                }
            }
        } else {
            s.push_str(&format!(
                ": it is dominated by variant {}.",
                list(&self.base_position.dominated_by)
            ));
            for &k in self
                .base_position
                .dominated_by
                .iter()
                .filter(|k| self.pareto.contains(k))
            {
                if let Some(p) = self.variant(k).and_then(VariantResult::point) {
                    s.push_str(&format!(
                        " Variant {k} (on the front) has {:.3} × its RMS torque at {:.3} × its RMS error.",
                        p.0 / torque,
                        p.1 / error
                    ));
                }
            }
        }
        s
    }

    /// The result of variant `k`.
    pub fn variant(&self, k: usize) -> Option<&VariantResult> {
        self.variants.iter().find(|r| r.k == Some(k))
    }
}

fn list(ks: &[usize]) -> String {
    ks.iter().map(ToString::to_string).collect::<Vec<_>>().join(", ")
}
