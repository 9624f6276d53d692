//! The study's report: Table III (computational effort beside the paper's), Table IV (the
//! four criteria with measured numbers), the ranking ([`ranking`]: requirements, Pareto front,
//! weighted score, the paper's marks beside), the outcome, and
//! `reports/<run>/` with `report.md`, one CSV per controller and the SVG plots.
//!
//! Runs are numbered: `reports/run-0001`, `run-0002`, … (one more than the highest present).
//! Everything is written into a temporary directory inside `reports/` first and renamed
//! into place at the end, so a failed study leaves no partial report.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write as _};
use std::path::{Path, PathBuf};

use crate::SimError;
use crate::analysis::{self, AnalysisError, AnalysisOptions};
use crate::error::io;
use crate::plot;
use crate::study::{ControllerOutcome, Study};

pub mod describe;
pub mod frequency;
pub mod ranking;
mod tables;

use describe::DesignFacts;
pub use tables::{failure_text, paper_step_time_ms, ranking_text, table_iii, table_iv, table_iv_marks};

fn by_kind<'a>(study: &'a Study, kind: &str) -> Option<&'a ControllerOutcome> {
    study.outcomes.iter().find(|o| o.kind == kind)
}

/// Relative difference within which two RMS torques count as "similar" (25 %).
pub const SIMILAR_TORQUE: f64 = 0.25;

/// Whether MB-PD/H∞ tracks better than MB-PD at similar RMS torque in this study, with the
/// error and torque ratios (MB-PD/H∞ over MB-PD); `None` without both controllers.
pub fn hinf_tracks_better(study: &Study) -> Option<(bool, f64, f64)> {
    let (pd, hinf) = (by_kind(study, "mbpd")?, by_kind(study, "mbpd_hinf")?);
    let error_ratio = hinf.metrics.rms_error_rad / pd.metrics.rms_error_rad;
    let torque_ratio = hinf.metrics.rms_torque_nm / pd.metrics.rms_torque_nm;
    let better = error_ratio < 1.0 && (torque_ratio - 1.0).abs() <= SIMILAR_TORQUE;
    Some((better, error_ratio, torque_ratio))
}

/// The paper's W_e of (46).
const PAPER_W_E_46: &str = "1000 (0.0001 s + 1)/(0.5 s + 1) I4";

/// The paper's weights (49).
const PAPER_WEIGHTS_49: &str = "W_u = 1e-7 I2, W_e = (2 s + 1)/(s + 0.0001) I4, W_d = 1000 I2, W_n = 1e6 I4";

fn outcome_text(study: &Study, facts: &[DesignFacts]) -> String {
    let Some((better, error_ratio, torque_ratio)) = hinf_tracks_better(study) else {
        return "The study needs both an MB-PD and an MB-PD/H∞ controller to compare them.\n".into();
    };
    let mut s = format!(
        "MB-PD/H∞ has {error_ratio:.3e} times the RMS joint error of MB-PD at {torque_ratio:.3} times its RMS \
         torque. "
    );
    if better {
        s.push_str("So MB-PD/H∞ tracks better at similar torque, as the paper reports (Fig. 3, Table IV).\n");
    } else {
        s.push_str(&format!(
            "This does not show the paper's finding that MB-PD/H∞ tracks better at similar torque (here \
             \"similar\" means within ±{:.0} % RMS torque).\n",
            SIMILAR_TORQUE * 100.0
        ));
    }
    let (pd, hinf) = (by_kind(study, "mbpd"), by_kind(study, "mbpd_hinf"));
    if let (Some(pd), Some(hinf)) = (pd, hinf) {
        s.push_str(&format!(
            "Peak torques: {:.3} N m (MB-PD/H∞) against {:.3} N m (MB-PD); torque roughness {:.3e} against \
             {:.3e} N m per sample.\n",
            hinf.metrics.peak_torque_nm,
            pd.metrics.peak_torque_nm,
            hinf.metrics.roughness_nm,
            pd.metrics.roughness_nm
        ));
    }
    let pd_facts = facts
        .iter()
        .zip(&study.outcomes)
        .find_map(|(f, o)| (o.kind == "mbpd_hinf").then_some(f.pd).flatten());
    let hinf_weights = facts
        .iter()
        .zip(&study.outcomes)
        .find_map(|(f, o)| (o.kind == "mbpd_hinf").then(|| f.weights.clone()).flatten());
    let bandwidth = pd_facts.map_or("the bandwidth ω_h of (9)".to_string(), |p| {
        format!(
            "the bandwidth of (9), ω_h = ω_res / {} ({:.4} rad/s with the {} frequency)",
            describe::number(p.bandwidth_ratio),
            p.omega_h,
            p.limiting
        )
    });
    let w_e = hinf_weights.map_or("its weights".to_string(), |w| {
        format!(
            "W_e = {} in the design; the paper's (46) has {PAPER_W_E_46}",
            w.w_e
        )
    });
    s.push_str(&format!(
        "\nWhy: the PD part of both laws has {bandwidth}. Over a {:.0} s manoeuvre such a loop hardly corrects \
         anything, so MB-PD's error is the open-loop effect of its feed-forward error: the parameter error, the \
         panel's and the fuel's masses where its rigid model does not have them, and the appendages' reaction. \
         The H∞ term of (12) closes a high-gain loop around the error state ({w_e}) far above ω_h and removes \
         that disturbance. Whether that costs torque is what the numbers above show; the torque needed is \
         mostly the torque the motion needs, which both laws supply.\n",
        study.setup.scenario.file.duration_s
    ));
    if !better {
        s.push_str(
            "\nThis disagrees with the paper's finding. The scenario was not tuned towards the paper; T, the \
             control rate, the noise level and h_cm are our documented choices (the paper does not give them), \
             and any of them, or the paper's unstated simulation details, can change the comparison.\n",
        );
    }
    s.push_str("\n## Notes\n\n");
    if let Some(p) = pd_facts {
        s.push_str(&format!(
            "- ω_panel from (11) with Table II is {:.2} rad/s, not the 0.0917 rad/s printed in (42); ω_res = \
             {:.4} rad/s is the {} frequency.\n",
            p.omega_panel, p.omega_res, p.limiting
        ));
    }
    s.push_str(
        "- In the ideal run (plant = model, no noise) MB-PD's only error is the zero-order hold's, first order \
         in the period: about 2e-5 rad at 1 kHz over 60 s, below 1e-6 rad at 25 kHz (tested).\n- Our step \
         time is one call of the compiled on-board law; the paper's is a MATLAB control loop.\n",
    );
    s
}

fn metrics_table(study: &Study) -> String {
    let mut s = String::from(
        "| controller | RMS error j1, j2 (rad) | max error j1, j2 (rad) | RMS torque j1, j2 (N m) | peak torque (N m) | roughness j1, j2 (N m/sample) | synthesis (ms) | synthesised now |\n|---|---|---|---|---|---|---|---|\n",
    );
    for o in &study.outcomes {
        let m = &o.metrics;
        let _ = writeln!(
            s,
            "| {} | {:.3e}, {:.3e} | {:.3e}, {:.3e} | {:.4}, {:.4} | {:.4} | {:.3e}, {:.3e} | {:.3} | {} |",
            o.controller.name,
            m.rms_error_per_joint_rad[0],
            m.rms_error_per_joint_rad[1],
            m.max_error_per_joint_rad[0],
            m.max_error_per_joint_rad[1],
            m.rms_torque_per_joint_nm[0],
            m.rms_torque_per_joint_nm[1],
            m.peak_torque_nm,
            m.roughness_per_joint_nm[0],
            m.roughness_per_joint_nm[1],
            o.controller.file.synthesis_time_s * 1e3,
            if o.controller.synthesised { "yes" } else { "no" },
        );
    }
    s
}

/// The Monte Carlo table (mean [5th, 95th percentile]), when the study has draws.
pub fn monte_carlo_table(study: &Study) -> Option<String> {
    let mut s = String::from(
        "| controller | draws | RMS error (rad) mean [p5, p95] | max error (rad) | RMS torque (N m) | peak torque (N m) | roughness (N m/sample) |\n|---|---|---|---|---|---|---|\n",
    );
    let mut any = false;
    for o in &study.outcomes {
        let Some(mc) = &o.monte_carlo else { continue };
        any = true;
        let f = |x: &crate::monte_carlo::Spread| format!("{:.3e} [{:.3e}, {:.3e}]", x.mean, x.p5, x.p95);
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} | {} |",
            o.controller.name,
            mc.draws,
            f(&mc.rms_error_rad),
            f(&mc.max_error_rad),
            f(&mc.rms_torque_nm),
            f(&mc.peak_torque_nm),
            f(&mc.roughness_nm),
        );
    }
    any.then_some(s)
}

fn scenario_text(study: &Study) -> String {
    let f = &study.setup.scenario.file;
    format!(
        "Scenario `{}`: T = {} s, control at {} Hz (zero-order hold), third-order Runge–Kutta (Ralston) with steps ≤ {} s, reference \
         acceleration {:?}, noise σ_q = {} rad, σ_q̇ = {} rad/s (seed {}), h_cm = {:?} ({} N m s in the \
         plant description), parameters ±{} % (seed {}), panel {}, slosh {}, appendage masses {:?}, H∞ part \
         discretised by {:?}.\n",
        study.setup.scenario.path.display(),
        f.duration_s,
        f.control_rate_hz,
        f.integrator.max_step_s,
        f.reference_acceleration,
        f.noise.q_std_rad,
        f.noise.qd_std_rad_s,
        f.noise.seed,
        f.h_cm,
        study.setup.description.h_cm,
        f.uncertainty.spread * 100.0,
        f.uncertainty.seed,
        if f.panel { "on" } else { "off" },
        if f.slosh { "on" } else { "off" },
        f.mass_accounting,
        f.hinf_discretisation,
    )
}

/// The LPV/H∞ section: PSM singular values, m and reconstruction error, γ, the LMI count,
/// and where the weights come from (with the paper's (49) for comparison).
fn lpv_text(study: &Study, facts: &[DesignFacts]) -> String {
    let mut s = String::new();
    for (o, f) in study.outcomes.iter().zip(facts) {
        let formats::ControllerKind::LpvHinf(l) = &o.controller.file.controller else {
            continue;
        };
        let psm = &l.psm;
        let c = &l.polytopic.certificate;
        let sv: Vec<String> = psm.singular_values.iter().map(|v| format!("{v:.4}")).collect();
        s.push_str(&format!(
            "\n## LPV/H∞ ({}): PSM and LMIs\n\n- PSM on ρ(x) of (48) along the desired trajectory, {} samples, \
             normalised by {:?}: singular values {}.\n- Kept m = {} directions; relative reconstruction error \
             {:.3e}; θ box from the data with a {} margin: 2^{} = {} vertices.\n- {} LMIs (2^(m+1) + 1); γ problem \
             {}; γ = {:.6e} (LMI optimum {:.6e}; largest vertex Riccati γ_opt {:.6e}).\n\
             - Weights of `{}`: {} (the paper's (49): {PAPER_WEIGHTS_49}).\n\
             - On board, the vertex controllers are blended in continuous time (36) and the blend is \
             discretised by backward Euler at every sample: blending separately discretised vertex \
             controllers does not commute with discretisation for stiff modes and large output gains, \
             and can leave the sampled loop unstable at interior points of the box.\n",
            o.controller.name,
            psm.samples,
            psm.scaling,
            sv.join(", "),
            psm.order,
            psm.reconstruction_error,
            psm.margin,
            psm.order,
            l.polytopic.vertices.len(),
            c.lmi_count,
            c.gamma_problem_summary(),
            l.polytopic.gamma,
            c.gamma_lmi,
            c.gamma_vertex_max,
            o.controller.design_path.display(),
            f.weights.as_ref().map_or("-".to_string(), describe::WeightsText::list),
        ));
    }
    s
}

/// The text of `report.md`; the prose about the designs comes from their design and
/// controller files. `frequency` are the frequency-domain sections of the H∞ designs (empty:
/// none).
pub fn markdown(study: &Study, frequency: &[frequency::Section]) -> String {
    let facts: Vec<_> = study
        .outcomes
        .iter()
        .map(|o| describe::of(&o.controller))
        .collect();
    let mut s = String::from("# Trade-off study: MB-PD, MB-PD/H∞ and LPV/H∞ (Section IV)\n\n");
    s.push_str(&scenario_text(study));
    s.push_str("\n## Table III: computational effort\n\n");
    s.push_str(&table_iii(study));
    s.push_str(
        "\nOurs is the wall time of one `step` call of the on-board law (compiled Rust, one core), \
         measured with `std::time::Instant` around each call; the paper's is one control loop in MATLAB \
         on a 3.59 GHz PC. The ratio says nothing about the laws beyond that both are cheap.\n",
    );
    s.push_str("\n## Table IV: the four criteria, measured\n\n");
    s.push_str(&table_iv(study));
    s.push_str(
        "\nMarks: for each criterion the best of n controllers gets n `+`, the next n − 1 (lower is \
         better; design complexity compares number of controllers, LMIs, controller order, then tuning \
         parameters). Marks are not added up: the ranking below is how the criteria are combined.\n",
    );
    s.push_str("\n## Ranking: requirements, Pareto front, weighted score\n\n");
    s.push_str(&ranking_text(study));
    s.push_str(&lpv_text(study, &facts));
    s.push_str(&frequency::sections(frequency));
    s.push_str("\n## Metrics per joint\n\n");
    s.push_str(&metrics_table(study));
    if let Some(mc) = monte_carlo_table(study) {
        s.push_str("\n## Monte Carlo over uncertainty and noise draws\n\n");
        s.push_str(&mc);
        s.push_str(
            "\nDraw i uses uncertainty seed and noise seed of the scenario plus i; every controller sees the \
             same draws.\n",
        );
    }
    s.push_str("\n## Outcome\n\n");
    s.push_str(&outcome_text(study, &facts));
    s.push_str(
        "\n## Files\n\n- `<controller>.csv`: time series at the scenario's record rate (SI, radians; \
         `panel_tip` = 2 η).\n- `fig3a_joint_angles.svg`, `fig3b_torques.svg`, `fig4_errors.svg`: as the \
         paper's Figs. 3a, 3b and 4.\n- `base_attitude.svg`, `appendages.svg`: base attitude and rate, \
         panel tip deflection and slosh displacement.\n- `<controller>_sigma.svg`, \
         `<controller>_specification.svg`, `<controller>_weights.svg`: the frequency-domain views of each \
         H∞ design (`cargo xtask analyze`).\n",
    );
    s
}

fn next_run_name(reports: &Path, prefix: &str) -> Result<String, SimError> {
    let mut highest = 0;
    for entry in std::fs::read_dir(reports).map_err(io(reports))? {
        let entry = entry.map_err(io(reports))?;
        if let Some(n) = entry
            .file_name()
            .to_str()
            .and_then(|n| n.strip_prefix(prefix))
            .and_then(|n| n.parse::<u32>().ok())
        {
            highest = highest.max(n);
        }
    }
    Ok(format!("{prefix}{:04}", highest + 1))
}

/// Writes one record's time series as CSV to `path`.
pub fn write_csv(path: &Path, record: &crate::record::Record) -> Result<(), SimError> {
    let mut out = BufWriter::new(File::create(path).map_err(io(path))?);
    record.write_csv(&mut out).map_err(io(path))?;
    out.flush().map_err(io(path))
}

/// The frequency-domain sections of every design with an H∞ part (vertex 0 for LPV/H∞), with
/// their figures written into `dir`. An analysis that fails becomes a section that says why.
fn frequency_views(study: &Study, dir: &Path) -> Result<Vec<frequency::Section>, SimError> {
    let mut sections = Vec::new();
    for o in &study.outcomes {
        let analysis = match analysis::analyze(&o.controller.file, AnalysisOptions::default()) {
            Ok(a) => a,
            Err(AnalysisError::NoHinfPart { .. }) => continue,
            Err(e) => {
                sections.push(frequency::Section::Failed {
                    name: o.controller.name.clone(),
                    message: formats::error_chain(&e),
                });
                continue;
            }
        };
        let names = analysis::figures::write(dir, &analysis)?
            .iter()
            .filter_map(|p| p.file_name().and_then(|n| n.to_str()).map(str::to_string))
            .collect();
        sections.push(frequency::Section::View(Box::new(analysis), names));
    }
    Ok(sections)
}

/// Writes `reports/<run>/` for `study` ([`write_time_series`] and [`write_text`]) and
/// returns its path.
pub fn write(study: &Study, reports: &Path) -> Result<PathBuf, SimError> {
    write_run_dir(reports, |dir| {
        write_time_series(study, dir)?;
        write_text(study, dir)
    })
}

/// Writes the nominal runs' time series into `dir`: one CSV per controller and the plots
/// (nothing for a study merged from shards: shard 0 wrote them).
pub fn write_time_series(study: &Study, dir: &Path) -> Result<(), SimError> {
    let records: Vec<_> = study.outcomes.iter().filter_map(|o| o.record.as_ref()).collect();
    if records.is_empty() {
        return Ok(());
    }
    for r in &records {
        write_csv(&dir.join(format!("{}.csv", r.name)), r)?;
    }
    plot::write_all(dir, &records)
}

/// Writes `dir/report.md` and the frequency-domain figures it shows.
pub fn write_text(study: &Study, dir: &Path) -> Result<(), SimError> {
    let analyses = frequency_views(study, dir)?;
    let md = dir.join("report.md");
    std::fs::write(&md, markdown(study, &analyses)).map_err(io(&md))
}

/// Fills a staging directory in `reports` with `fill`, then renames it to the next free
/// `reports/run-NNNN/` and returns that path: a failed report leaves no run directory, and
/// processes started at once never share one.
pub fn write_run_dir(
    reports: &Path,
    fill: impl FnOnce(&Path) -> Result<(), SimError>,
) -> Result<PathBuf, SimError> {
    write_numbered_dir(reports, "run-", fill)
}

/// [`write_run_dir`] for directories named `<prefix>NNNN` (`run-`, `sweep-`).
pub fn write_numbered_dir(
    reports: &Path,
    prefix: &str,
    fill: impl FnOnce(&Path) -> Result<(), SimError>,
) -> Result<PathBuf, SimError> {
    std::fs::create_dir_all(reports).map_err(io(reports))?;
    let tmp = tempfile::Builder::new()
        .prefix(".incomplete-")
        .tempdir_in(reports)
        .map_err(io(reports))?;
    fill(tmp.path())?;
    let staged = tmp.keep();
    loop {
        let target = reports.join(next_run_name(reports, prefix)?);
        if target.exists() {
            continue;
        }
        match std::fs::rename(&staged, &target) {
            Ok(()) => return Ok(target),
            Err(_) if target.exists() => continue,
            Err(e) => {
                let _ = std::fs::remove_dir_all(&staged);
                return Err(SimError::Io {
                    path: target,
                    source: e,
                });
            }
        }
    }
}
