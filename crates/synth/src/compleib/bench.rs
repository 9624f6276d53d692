//! Running the benchmark: one plant's synthesis timed and judged against its class, and the
//! summary over all plants.

use std::fmt;
use std::time::{Duration, Instant};

use super::*;

/// The outcome of one plant, with the verdict against its class.
#[derive(Debug, Clone, PartialEq)]
pub enum Verdict {
    /// The plant did what its class requires.
    Pass,
    /// It did not.
    Fail {
        /// Why.
        reason: String,
    },
}

impl Verdict {
    /// Whether the verdict is [`Verdict::Pass`].
    pub fn passed(&self) -> bool {
        matches!(self, Self::Pass)
    }
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Pass => f.write_str("pass"),
            Self::Fail { reason } => write!(f, "FAIL: {reason}"),
        }
    }
}

/// One plant run through [`synthesize`].
#[derive(Debug, Clone)]
pub struct BenchmarkRow {
    /// The plant's name.
    pub name: String,
    /// Number of states.
    pub nx: usize,
    /// Number of measurements.
    pub nmeas: usize,
    /// Number of controls.
    pub ncon: usize,
    /// The expected class (with γ_ref for regular plants).
    pub class: PlantClass,
    /// What [`synthesize`] returned.
    pub outcome: Result<HinfDesign, HinfError>,
    /// Wall-clock time of [`synthesize`].
    pub elapsed: Duration,
    /// SLICOT SB10AD's γ, from the data.
    pub gamma_sb10ad: Option<f64>,
    /// What is known to be wrong with SB10AD's result ([`BenchmarkPlant::sb10ad_notes`]).
    pub sb10ad_notes: Vec<Sb10adNote>,
    /// The verdict against the class.
    pub verdict: Verdict,
}

impl BenchmarkRow {
    /// The assumption of a refusal (`"A1"` … `"A4"`), if the outcome is one.
    pub fn refused_assumption(&self) -> Option<&'static str> {
        match &self.outcome {
            Err(HinfError::Assumption { assumption, .. }) => Some(*assumption),
            _ => None,
        }
    }
}

/// Synthesises a controller for `plant` with `options`, timing [`synthesize`], and judges
/// the outcome against the plant's class.
pub fn run(plant: &BenchmarkPlant, options: &HinfOptions) -> BenchmarkRow {
    let start = Instant::now();
    let outcome = synthesize(&plant.plant, plant.nmeas, plant.ncon, options);
    let elapsed = start.elapsed();
    let verdict = judge(&plant.class, &outcome);
    BenchmarkRow {
        name: plant.name.clone(),
        nx: plant.nx,
        nmeas: plant.nmeas,
        ncon: plant.ncon,
        class: plant.class.clone(),
        outcome,
        elapsed,
        gamma_sb10ad: plant.gamma_sb10ad,
        sb10ad_notes: plant.sb10ad_notes(),
        verdict,
    }
}

fn judge(class: &PlantClass, outcome: &Result<HinfDesign, HinfError>) -> Verdict {
    let fail = |reason: String| Verdict::Fail { reason };
    let refusal = |assumption: &str, needles: &[&[&str]], what: &str| match outcome {
        Ok(design) => fail(format!(
            "expected a refusal with {assumption}, got a certified controller (γ_opt = {:.9e})",
            design.gamma_opt
        )),
        Err(e @ HinfError::Assumption { assumption: a, .. }) if *a == assumption => {
            let text = e.to_string();
            if needles.iter().any(|all| all.iter().all(|n| text.contains(n))) {
                Verdict::Pass
            } else {
                fail(format!(
                    "refused with {assumption} but the message does not name {what}: {e}"
                ))
            }
        }
        Err(e) => fail(format!("expected a refusal with {assumption}, got: {e}")),
    };
    match class {
        &PlantClass::Regular { gamma_ref } => match outcome {
            Ok(design) => {
                let rel = design.gamma_opt / gamma_ref - 1.0;
                if rel.abs() <= GAMMA_REL_TOL {
                    Verdict::Pass
                } else {
                    fail(format!(
                        "γ_opt = {:.9e} is {rel:+.2e} relative to γ_ref = {gamma_ref:.9e} (tolerance {GAMMA_REL_TOL:.0e})",
                        design.gamma_opt
                    ))
                }
            }
            Err(e) => fail(format!("not certified (γ_ref = {gamma_ref:.9e}): {e}")),
        },
        PlantClass::Uncontrollable => refusal("A1", &[&["not stabilisable", "λ ="]], "the mode"),
        PlantClass::Singular { bound } => match (outcome, bound) {
            (Ok(design), Some(b)) if design.gamma_opt <= b.gamma_max => Verdict::Pass,
            (Ok(design), Some(b)) => fail(format!(
                "γ_opt = {:.9e} is above {:.9e} ({}; {:+.2e} relative)",
                design.gamma_opt,
                b.gamma_max,
                b.basis,
                design.gamma_opt / b.gamma_max - 1.0
            )),
            (Ok(_), None) => Verdict::Pass,
            (Err(e), _) => fail(format!("not certified: {e}")),
        },
    }
}

/// Passed and total counts of one class.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Tally {
    /// Plants whose verdict passed.
    pub passed: usize,
    /// Plants of the class.
    pub total: usize,
}

/// The verdicts of a run, by class.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Regular plants certified within [`GAMMA_REL_TOL`] of γ_ref.
    pub regular: Tally,
    /// Uncontrollable plants refused with A1 naming the mode.
    pub uncontrollable: Tally,
    /// The names of the uncontrollable plants.
    pub uncontrollable_names: Vec<String>,
    /// Singular plants certified within their bound.
    pub singular: Tally,
    /// The plants whose verdict failed.
    pub failed: Vec<String>,
    /// Sum of the synthesis times.
    pub total_time: Duration,
}

impl Summary {
    /// Tallies the rows.
    pub fn of(rows: &[BenchmarkRow]) -> Self {
        let mut s = Self {
            regular: Tally::default(),
            uncontrollable: Tally::default(),
            uncontrollable_names: Vec::new(),
            singular: Tally::default(),
            failed: Vec::new(),
            total_time: Duration::ZERO,
        };
        for row in rows {
            let tally = match row.class {
                PlantClass::Regular { .. } => &mut s.regular,
                PlantClass::Uncontrollable => {
                    s.uncontrollable_names.push(row.name.clone());
                    &mut s.uncontrollable
                }
                PlantClass::Singular { .. } => &mut s.singular,
            };
            tally.total += 1;
            if row.verdict.passed() {
                tally.passed += 1;
            } else {
                s.failed.push(row.name.clone());
            }
            s.total_time += row.elapsed;
        }
        s
    }

    /// Whether every verdict passed.
    pub fn all_passed(&self) -> bool {
        self.failed.is_empty()
    }
}

impl fmt::Display for Summary {
    /// `regular 8/8 certified within 1e-4 · REA4 refused (A1) · singular 58/58 certified
    /// within their bounds · total time 0.12 s` (classes without plants left out).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        if self.regular.total > 0 {
            parts.push(format!(
                "regular {}/{} certified within {GAMMA_REL_TOL:.0e}",
                self.regular.passed, self.regular.total
            ));
        }
        let u = self.uncontrollable;
        if u.total > 0 {
            parts.push(if u.passed == u.total {
                format!("{} refused (A1)", self.uncontrollable_names.join(", "))
            } else {
                format!("uncontrollable {}/{} refused (A1)", u.passed, u.total)
            });
        }
        if self.singular.total > 0 {
            parts.push(format!(
                "singular {}/{} certified within their bounds",
                self.singular.passed, self.singular.total
            ));
        }
        parts.push(format!("total time {:.2} s", self.total_time.as_secs_f64()));
        f.write_str(&parts.join(" · "))
    }
}
