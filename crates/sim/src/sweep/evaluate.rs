//! One variant of a sweep: its design, the synthesis (through the caller's synthesiser: `sim`
//! does not depend on the solvers), the certificate read back, the nominal run and the Monte
//! Carlo draws; and the variants of a set in parallel.

use formats::controller_file::ControllerFile;
use formats::sweep::SetValue;
use formats::{Design, error_chain};
use rayon::prelude::*;

use super::SweepPlan;
use super::result::{CertificateCheck, Evaluation, Failure, Outcome, Stage, VariantResult};
use crate::SimError;
use crate::metrics::Metrics;
use crate::monte_carlo::{DrawMetrics, MonteCarloStats};
use crate::report::ranking;
use crate::run::RunOptions;

/// Synthesises a design into a certified controller file, or says why not (the error with
/// its causes). `xtask` passes `synth::pipeline::synthesize_design`.
pub type Synthesize<'a> = dyn Fn(&Design) -> Result<ControllerFile, String> + Sync + 'a;

/// What evaluating one variant gives: the result, and the files to write.
#[derive(Debug, Clone)]
pub struct VariantRun {
    /// The result.
    pub result: VariantResult,
    /// The variant's design (`None` when it could not be built, and for the base design,
    /// which is not written again).
    pub design: Option<Design>,
    /// Its certified controller (`None` when the synthesis or the certificate failed, and for
    /// the base design, whose controller file is not touched).
    pub controller: Option<ControllerFile>,
}

/// Evaluates variant `k` of the plan's sweep: a function of the plan and `k` alone (the same
/// numbers in every process: synthesis and runs are deterministic). A failure at any stage
/// is a [`Outcome::Failed`] result, not an error; the error is a `k` out of range.
pub fn evaluate_variant(
    plan: &SweepPlan,
    k: usize,
    synthesize: &Synthesize<'_>,
) -> Result<VariantRun, SimError> {
    let values = plan.sweep.values(k)?;
    let name = plan.sweep.variant_name(k);
    let failed = |stage, reason| VariantRun {
        result: VariantResult {
            k: Some(k),
            name: name.clone(),
            values: values.clone(),
            outcome: Outcome::Failed(Failure { stage, reason }),
        },
        design: None,
        controller: None,
    };
    let design = match plan.sweep.variant(k) {
        Ok(d) => d,
        Err(e) => return Ok(failed(Stage::Design, error_chain(&e))),
    };
    let (outcome, controller) = synthesise_and_run(plan, &design, synthesize);
    Ok(VariantRun {
        result: VariantResult {
            k: Some(k),
            name,
            values,
            outcome,
        },
        design: Some(design),
        controller,
    })
}

/// Evaluates the base design as [`evaluate_variant`] does a variant (synthesised afresh in
/// memory; no file of it is written).
pub fn evaluate_base(plan: &SweepPlan, synthesize: &Synthesize<'_>) -> VariantRun {
    let values = plan
        .sweep
        .base_values()
        .into_iter()
        .filter_map(|(path, value)| Some(SetValue { path, value: value? }))
        .collect();
    let (outcome, _) = synthesise_and_run(plan, &plan.sweep.base, synthesize);
    VariantRun {
        result: VariantResult {
            k: None,
            name: plan.sweep.base.file.name.clone(),
            values,
            outcome,
        },
        design: None,
        controller: None,
    }
}

/// Evaluates the variants `ks` of the plan, in parallel (one variant per task) when
/// `parallel`, calling `progress` after each; the runs come back in the order of `ks`.
pub fn evaluate_variants(
    plan: &SweepPlan,
    ks: &[usize],
    synthesize: &Synthesize<'_>,
    parallel: bool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<VariantRun>, SimError> {
    let one = |&k: &usize| {
        let run = evaluate_variant(plan, k, synthesize);
        progress();
        run
    };
    if parallel {
        ks.par_iter().map(one).collect()
    } else {
        ks.iter().map(one).collect()
    }
}

fn synthesise_and_run(
    plan: &SweepPlan,
    design: &Design,
    synthesize: &Synthesize<'_>,
) -> (Outcome, Option<ControllerFile>) {
    let fail = |stage, reason| Outcome::Failed(Failure { stage, reason });
    let file = match synthesize(design) {
        Ok(f) => f,
        Err(reason) => return (fail(Stage::Synthesis, reason), None),
    };
    let certificate = certificate_check(&file);
    if let Some(c) = certificate.filter(|c| !c.ok) {
        let reason = format!(
            "the controller file's certificate does not hold: ‖T_zw‖∞/γ = {:.9}, closed-loop abscissa {:.3e}",
            c.norm_over_gamma, c.closed_loop_abscissa
        );
        return (fail(Stage::Certificate, reason), None);
    }
    let outcome = match run(plan, design, &file) {
        Ok((metrics, monte_carlo)) => evaluation(plan, &file, certificate, &metrics, monte_carlo),
        Err(e) => fail(Stage::Simulation, error_chain(&e)),
    };
    (outcome, Some(file))
}

/// The nominal run's metrics and, when the sweep asks for draws, their statistics (draw i
/// with the scenario's seeds plus i, as `evaluate --monte-carlo` runs them).
fn run(
    plan: &SweepPlan,
    design: &Design,
    file: &ControllerFile,
) -> Result<(Metrics, Option<MonteCarloStats>), SimError> {
    let name = &design.file.name;
    let nominal = Metrics::of(&plan.setup.run(name, file, &RunOptions::default())?);
    let draws = plan.sweep.file.monte_carlo as u64;
    let monte_carlo = if draws == 0 {
        None
    } else {
        let metrics = (0..draws)
            .map(|draw| {
                let options = RunOptions {
                    draw,
                    ..RunOptions::default()
                };
                Ok(DrawMetrics::of(&plan.setup.run_metrics(name, file, &options)?))
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Some(MonteCarloStats::of(&metrics))
    };
    Ok((nominal, monte_carlo))
}

fn evaluation(
    plan: &SweepPlan,
    file: &ControllerFile,
    certificate: Option<CertificateCheck>,
    m: &Metrics,
    monte_carlo: Option<MonteCarloStats>,
) -> Outcome {
    let numbers = [
        m.rms_error_rad,
        m.max_error_rad,
        m.rms_torque_nm,
        m.peak_torque_nm,
    ];
    if numbers.iter().any(|x| !x.is_finite()) {
        return Outcome::Failed(Failure {
            stage: Stage::Simulation,
            reason: format!(
                "the run's metrics are not finite (RMS error, max error, RMS torque, peak torque: {numbers:?})"
            ),
        });
    }
    let kind = file.controller.kind_name();
    let (gamma, gamma_opt) = match (file.controller.hinf(), file.controller.polytopic()) {
        (Some(h), _) => (Some(h.gamma), Some(h.gamma_opt)),
        (None, Some(p)) => (Some(p.gamma), Some(p.gamma_opt)),
        (None, None) => (None, None),
    };
    let requirement_failures = ranking::check(&plan.setup.scenario.file.requirements, m)
        .iter()
        .map(|f| {
            format!(
                "{} {:.4} on joint {} > {}",
                f.requirement.label(),
                f.measured,
                f.joint,
                f.limit
            )
        })
        .collect();
    Outcome::Evaluated(Box::new(Evaluation {
        kind: kind.into(),
        gamma,
        gamma_opt,
        certificate,
        rms_error_rad: m.rms_error_rad,
        max_error_rad: m.max_error_rad,
        rms_torque_nm: m.rms_torque_nm,
        peak_torque_nm: m.peak_torque_nm,
        requirement_failures,
        monte_carlo,
    }))
}

/// The relative slack of a certified norm over γ (as `synth` certifies it).
const NORM_SLACK: f64 = 1e-6;

/// The certificate of `file`'s H∞ part (or of every vertex of a polytopic part), checked
/// again: stable, and the norm by the level set and by the dense sweep at most γ (1 + 1e-6).
pub fn certificate_check(file: &ControllerFile) -> Option<CertificateCheck> {
    if let Some(h) = file.controller.hinf() {
        let c = &h.certificate;
        let norm_over_gamma = c.norm_over_gamma.max(c.swept_norm / h.gamma);
        return Some(CertificateCheck {
            ok: c.closed_loop_abscissa < 0.0 && norm_over_gamma <= 1.0 + NORM_SLACK,
            norm_over_gamma,
            closed_loop_abscissa: c.closed_loop_abscissa,
        });
    }
    let p = file.controller.polytopic()?;
    let vertices = &p.certificate.vertices;
    let norm_over_gamma = vertices
        .iter()
        .map(|v| v.norm_over_gamma)
        .fold(f64::NEG_INFINITY, f64::max);
    let closed_loop_abscissa = vertices
        .iter()
        .map(|v| v.closed_loop_abscissa)
        .fold(f64::NEG_INFINITY, f64::max);
    Some(CertificateCheck {
        ok: !vertices.is_empty() && closed_loop_abscissa < 0.0 && norm_over_gamma <= 1.0 + NORM_SLACK,
        norm_over_gamma,
        closed_loop_abscissa,
    })
}
