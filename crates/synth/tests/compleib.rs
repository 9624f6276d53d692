//! The COMPleib benchmark (`data/compleib/compleib.json`, 67 plants), all of them (12 s in
//! release): every regular plant is certified by the Riccati route with γ_opt within 1e-4 of
//! its reference; REA4 (an unreachable unstable mode) is refused naming the mode; at least 56
//! of the 58 singular plants are certified by a singular route within their bounds (γ_opt at
//! most 1e-3 above `gamma_singular_est`, or at most 1.05 times the smallest valid
//! `gamma_regularized` and the `optimal` `gamma_lmi`), and none is refused for being
//! singular. Each certified controller is re-checked on the plant by a route independent of
//! the certificate's level-set method: the closed-loop poles and a dense frequency sweep of
//! σ̄, at most γ (1 + 1e-6).

use std::fmt::Write as _;
use std::path::Path;

use lti::interconnect::lft_lower;
use lti::linalg::sigma_max_complex;
use synth::compleib::{self, BenchmarkPlant, BenchmarkRow, PlantClass, Summary};
use synth::hinf::{CERTIFICATE_SLACK, HinfDesign, HinfError, HinfMethod, HinfOptions};

/// Frequencies of the sweep (log-spaced), besides ω = 0 and the high-frequency limit.
const SWEEP_POINTS: usize = 2000;

fn plants() -> Vec<BenchmarkPlant> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/compleib/compleib.json");
    compleib::load(&path).unwrap_or_else(|e| panic!("loading {}: {e}", path.display()))
}

/// Largest σ̄ of `P ⋆ K` at ω = 0, at `SWEEP_POINTS` log-spaced frequencies from 1e-3 times
/// the slowest to 1e3 times the fastest closed-loop pole, and of `D` (ω → ∞); `Err` when the
/// loop is not stable.
fn swept_norm(plant: &BenchmarkPlant, design: &HinfDesign) -> Result<f64, String> {
    let closed = lft_lower(&plant.plant, &design.controller, plant.nmeas, plant.ncon)
        .map_err(|e| format!("closed loop: {e}"))?;
    let poles = closed.poles().map_err(|e| format!("closed-loop poles: {e}"))?;
    let abscissa = poles.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    if abscissa.is_nan() || abscissa >= 0.0 {
        return Err(format!("closed loop not stable (abscissa {abscissa:.3e})"));
    }
    let (slow, fast) = poles
        .iter()
        .map(|l| l.norm())
        .fold((f64::INFINITY, 0.0f64), |(s, f), m| {
            (if m > 0.0 { s.min(m) } else { s }, f.max(m))
        });
    let (lo, hi) = ((slow.min(1.0) * 1e-3).ln(), (fast.max(1.0) * 1e3).ln());
    let at = |w: f64| -> Result<f64, String> {
        let g = closed.freq_response(w).map_err(|e| format!("G(j{w:e}): {e}"))?;
        sigma_max_complex(g.as_ref()).map_err(|e| format!("σ̄ at {w:e}: {e}"))
    };
    let mut peak = lti::linalg::sigma_max(closed.d().as_ref())
        .map_err(|e| format!("σ̄(D): {e}"))?
        .max(at(0.0)?);
    for k in 0..SWEEP_POINTS {
        let w = (lo + (hi - lo) * k as f64 / (SWEEP_POINTS - 1) as f64).exp();
        peak = peak.max(at(w)?);
    }
    Ok(peak)
}

fn describe(row: &BenchmarkRow) -> String {
    let gamma_opt = row
        .outcome
        .as_ref()
        .map_or_else(|_| "—".to_string(), |d| format!("{:.9e}", d.gamma_opt));
    let gamma_ref = row
        .class
        .gamma_ref()
        .map_or_else(|| "—".to_string(), |g| format!("{g:.9e}"));
    let error = row
        .outcome
        .as_ref()
        .err()
        .map_or_else(|| "—".to_string(), ToString::to_string);
    format!(
        "{} ({}): γ_opt {gamma_opt}, γ_ref {gamma_ref}, error: {error}; {}",
        row.name,
        row.class.label(),
        row.verdict
    )
}

#[test]
fn compleib_verdicts_and_independent_closed_loop_check() {
    let plants = plants();
    assert_eq!(plants.len(), 67, "the data set has 67 plants");
    let options = HinfOptions::default();
    let rows: Vec<BenchmarkRow> = plants.iter().map(|p| compleib::run(p, &options)).collect();
    let summary = Summary::of(&rows);
    println!("{summary}");
    let counts = [
        summary.regular.total,
        summary.uncontrollable.total,
        summary.singular.total,
    ];
    assert_eq!(counts, [8, 1, 58], "class sizes");
    assert_eq!(summary.uncontrollable_names, ["REA4"]);

    let mut failures = String::new();
    for row in rows.iter().filter(|r| !r.verdict.passed()) {
        let singular_miss = matches!(row.class, PlantClass::Singular { .. }) && row.outcome.is_ok();
        if !singular_miss {
            writeln!(failures, "  {}", describe(row)).unwrap();
        }
    }
    assert!(
        summary.singular.passed >= 56,
        "only {} of 58 singular plants certified within their bounds ({summary})",
        summary.singular.passed
    );
    for (plant, row) in plants.iter().zip(&rows) {
        match (&plant.class, &row.outcome) {
            (PlantClass::Regular { .. }, Ok(d)) if d.certificate.method != HinfMethod::Riccati => writeln!(
                failures,
                "  {}: a regular plant solved by {:?} ({})",
                plant.name, d.certificate.method, d.certificate.method_reason
            )
            .unwrap(),
            (PlantClass::Singular { .. }, Ok(d)) if d.certificate.method == HinfMethod::Riccati => {
                writeln!(failures, "  {}: a singular plant solved by Riccati", plant.name).unwrap()
            }
            (PlantClass::Singular { .. }, Err(e @ HinfError::Assumption { assumption: "A2", .. })) => {
                writeln!(failures, "  {}: refused for being singular: {e}", plant.name).unwrap()
            }
            _ => {}
        }
        let Ok(design) = &row.outcome else {
            continue;
        };
        match swept_norm(plant, design) {
            Ok(peak) if peak <= design.gamma * (1.0 + CERTIFICATE_SLACK) => {}
            Ok(peak) => writeln!(
                failures,
                "  {}: swept closed-loop norm {peak:.9e} exceeds γ = {:.9e} (ratio {:.9})",
                plant.name,
                design.gamma,
                peak / design.gamma
            )
            .unwrap(),
            Err(e) => writeln!(failures, "  {}: {e}", plant.name).unwrap(),
        }
        if design.gamma_opt > design.gamma {
            writeln!(
                failures,
                "  {}: γ_opt {:.9e} above the delivered γ {:.9e}",
                plant.name, design.gamma_opt, design.gamma
            )
            .unwrap();
        }
    }
    assert!(
        failures.is_empty(),
        "{} of 67 verdicts failed ({summary}):\n{failures}",
        summary.failed.len()
    );
}
