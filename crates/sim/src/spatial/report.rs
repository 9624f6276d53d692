//! The spatial study's report, `reports/run-NNNN/`: `report.md` with the scenario, the
//! designs and their certificates, the four criteria measured, the Monte Carlo percentiles,
//! the base attitude and the LPV/H∞ cost section; one CSV per controller; the SVG figures of
//! [`super::plot`].

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::plot;
use super::study::{SpatialOutcome, SpatialStudy};
use crate::SimError;
use crate::error::io;
use crate::metrics::worst_joint;
use crate::monte_carlo::Spread;

/// The requirement of the paper's claim on the spatial arm: MB-PD/H∞'s RMS error below this
/// fraction of MB-PD's.
pub const CLAIM_ERROR_RATIO: f64 = 0.1;

/// The designs table: gains, frequencies, the H∞ problem and its certificate.
pub fn designs_table(study: &SpatialStudy) -> String {
    let mut s = String::from(
        "| controller | K_P, K_D (each joint) | ω_res, ω_h (rad/s) | generalized plant | γ_opt, γ | certificate | synthesis |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for o in &study.outcomes {
        let c = &o.controller.file.controller;
        let pd = c.mbpd_design().map_or("–".into(), |d| {
            format!(
                "{:.4e}, {:.4e}",
                d.kp.first().copied().unwrap_or(f64::NAN),
                d.kd.first().copied().unwrap_or(f64::NAN)
            )
        });
        let freq = c
            .mbpd_design()
            .map_or("–".into(), |d| format!("{:.4}, {:.4}", d.omega_res, d.omega_h));
        let (plant, gamma, certificate) = match c.hinf() {
            Some(h) => (
                format!(
                    "{} states, {} inputs, {} outputs; controller order {}",
                    h.plant.a.nrows(),
                    h.plant.b.ncols(),
                    h.plant.c.nrows(),
                    h.controller.a.nrows()
                ),
                format!("{:.6e}, {:.6e}", h.gamma_opt, h.gamma),
                format!(
                    "closed-loop abscissa {:.3e}, ‖P⋆K‖∞/γ = {:.6}, {} decoupled blocks",
                    h.certificate.closed_loop_abscissa,
                    h.certificate.norm_over_gamma,
                    h.certificate.closed_loop_blocks
                ),
            ),
            None => ("–".into(), "–".into(), "–".into()),
        };
        let _ = writeln!(
            s,
            "| {} | {pd} | {freq} | {plant} | {gamma} | {certificate} | {:.1} ms |",
            o.controller.name,
            o.controller.file.synthesis_time_s * 1e3
        );
    }
    s
}

/// The four criteria, measured on the scenario's run (draw 0).
pub fn criteria_table(study: &SpatialStudy) -> String {
    let mut s = String::from(
        "| controller | RMS error (rad) | max error (rad), worst joint | RMS torque (N m) | peak torque (N m) | roughness (N m/sample) | step median, p99 (µs) | tuning parameters | controller order |\n\
         |---|---|---|---|---|---|---|---|---|\n",
    );
    for o in &study.outcomes {
        let m = &o.metrics;
        let worst = worst_joint(&m.max_error_per_joint_rad).0 + 1;
        let _ = writeln!(
            s,
            "| {} | {:.4e} | {:.4e}, {worst} | {:.4} | {:.4} | {:.3e} | {:.2}, {:.2} | {} | {} |",
            o.controller.name,
            m.rms_error_rad,
            m.max_error_rad,
            m.rms_torque_nm,
            m.peak_torque_nm,
            m.roughness_nm,
            m.step_time_median_us,
            m.step_time_p99_us,
            o.controller.complexity.tuning_parameters,
            o.controller.complexity.controller_order
        );
    }
    s
}

/// The joint-by-joint errors: RMS and max per joint, one row per controller.
pub fn joints_table(study: &SpatialStudy) -> String {
    let n = study.setup.robot.dof();
    let mut s = String::from("| controller | |");
    for k in 1..=n {
        let _ = write!(s, " joint {k} |");
    }
    s.push_str("\n|---|---|");
    s.push_str(&"---|".repeat(n));
    s.push('\n');
    for o in &study.outcomes {
        let m = &o.metrics;
        for (what, values) in [
            ("RMS error (rad)", &m.rms_error_per_joint_rad),
            ("max error (rad)", &m.max_error_per_joint_rad),
            ("RMS torque (N m)", &m.rms_torque_per_joint_nm),
        ] {
            let _ = write!(s, "| {} | {what} |", o.controller.name);
            for v in values {
                let _ = write!(s, " {v:.3e} |");
            }
            s.push('\n');
        }
    }
    s
}

fn spread(s: &Spread) -> String {
    format!("{:.4e} [{:.4e}, {:.4e}]", s.mean, s.p5, s.p95)
}

/// Monte Carlo: mean [5th, 95th percentile] of each metric, when the study ran draws.
pub fn monte_carlo_table(study: &SpatialStudy) -> Option<String> {
    let mut s = String::from(
        "| controller | draws | RMS error (rad) | max error (rad) | RMS torque (N m) | peak torque (N m) |\n\
         |---|---|---|---|---|---|\n",
    );
    let mut any = false;
    for o in &study.outcomes {
        let Some(mc) = &o.monte_carlo else { continue };
        any = true;
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {} |",
            o.controller.name,
            mc.draws,
            spread(&mc.rms_error_rad),
            spread(&mc.max_error_rad),
            spread(&mc.rms_torque_nm),
            spread(&mc.peak_torque_nm)
        );
    }
    any.then_some(s)
}

/// The claim in a few sentences: MB-PD/H∞'s RMS error and torque as multiples of MB-PD's;
/// whether the error is below [`CLAIM_ERROR_RATIO`] of MB-PD's (on the scenario's run and, with
/// Monte Carlo, at the 95th percentile of MB-PD/H∞ against the 5th of MB-PD); and whether the
/// torques are "at the same level" as the paper has them (within
/// [`crate::report::SIMILAR_TORQUE`], the planar study's rule).
pub fn claim(study: &SpatialStudy) -> Option<String> {
    let (error, torque) = study.hinf_over_mbpd()?;
    let verdict = if error < CLAIM_ERROR_RATIO {
        "below a tenth of MB-PD's"
    } else {
        "not below a tenth of MB-PD's"
    };
    let mut s = format!("MB-PD/H∞'s RMS joint error is {error:.3e} × MB-PD's: {verdict}.");
    let find = |kind: &str| study.outcomes.iter().find(|o| o.record.kind == kind);
    if let (Some(pd), Some(hinf)) = (find("spatial_mbpd"), find("spatial_mbpd_hinf"))
        && let (Some(a), Some(b)) = (&pd.monte_carlo, &hinf.monte_carlo)
    {
        let worst = b.rms_error_rad.p95 / a.rms_error_rad.p5;
        let _ = write!(
            s,
            " Over {} Monte Carlo draws, MB-PD/H∞'s 95th-percentile RMS error is {worst:.3e} × MB-PD's \
             5th percentile ({}).",
            a.draws.min(b.draws),
            if worst < CLAIM_ERROR_RATIO {
                "below a tenth at the worst draws too"
            } else {
                "not below a tenth at the worst draws"
            }
        );
    }
    let similar = (torque - 1.0).abs() <= crate::report::SIMILAR_TORQUE;
    let _ = write!(
        s,
        " Its RMS torque is {torque:.3} × MB-PD's: {}.",
        if similar {
            "at the same level, as the paper finds on the planar arm"
        } else {
            "not at the same level (the planar study counts ±25 % as similar): on the spatial arm the \
             accuracy costs torque"
        }
    );
    Some(s)
}

/// The base attitude at the end of each controller's run, and its largest rotation from the
/// identity during the run.
pub fn attitude_table(study: &SpatialStudy) -> String {
    let mut s = String::from(
        "| controller | final roll, pitch, yaw (deg) | largest rotation from the start (deg) | final base position (m) |\n\
         |---|---|---|---|\n",
    );
    for o in &study.outcomes {
        let rows = &o.record.rows;
        let Some(last) = rows.last() else { continue };
        let [r, p, y] = last.roll_pitch_yaw().map(f64::to_degrees);
        let largest = rows
            .iter()
            .map(|row| (2.0 * row.quat[0].abs().min(1.0).acos()).to_degrees())
            .fold(0.0, f64::max);
        let _ = writeln!(
            s,
            "| {} | {r:.3}, {p:.3}, {y:.3} | {largest:.3} | ({:.4}, {:.4}, {:.4}) |",
            o.controller.name, last.base[0], last.base[1], last.base[2]
        );
    }
    s
}

fn scenario_text(study: &SpatialStudy) -> String {
    let f = &study.setup.scenario.file;
    let deg = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{:.1}", x.to_degrees()))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let a = &study.setup.appendages;
    format!(
        "- robot: {:?} from `{}`, N = {} joints; appendages from `{}`: panel {}, slosh {} (in the true plant: panel {}, slosh {})\n\
         - trajectory: rest-to-rest quintic (40)–(41) in joint space from q_in = ({}) deg to q_fin = ({}) deg in T = {} s\n\
         - control at {} Hz with zero-order-held torques, RK4 steps of at most {} s\n\
         - noise: q {:e} rad, q̇ {:e} rad/s, attitude {:e} rad per axis (seed {})\n\
         - h_cm = ({}, {}, {}) N m s (inertial axes); parameter spread ±{} % (seed {})\n",
        study.setup.robot.name,
        f.robot.display(),
        study.setup.robot.dof(),
        f.appendages.display(),
        if a.panel.is_some() { "yes" } else { "no" },
        if a.slosh.is_some() { "yes" } else { "no" },
        if f.panel { "yes" } else { "no" },
        if f.slosh { "yes" } else { "no" },
        deg(&f.q_in_rad),
        deg(&f.q_fin_rad),
        f.duration_s,
        f.control_rate_hz,
        f.integrator.max_step_s,
        f.noise.q_std_rad,
        f.noise.qd_std_rad_s,
        f.noise.attitude_std_rad,
        f.noise.seed,
        f.h_cm[0],
        f.h_cm[1],
        f.h_cm[2],
        f.uncertainty.spread * 100.0,
        f.uncertainty.seed,
    )
}

/// The report's Markdown; `lpv` is the LPV/H∞ cost section, when it was measured.
pub fn markdown(study: &SpatialStudy, lpv: Option<&str>) -> String {
    let mut s = format!(
        "# Spatial study: MB-PD and MB-PD/H∞ on {} (N = {})\n\n\
         The paper's comparison (Section IV) on a spatial free-floating robot: the same design rules, \
         weights and certificates, the full spatial model with panel and slosh as the true plant.\n\n\
         ## Scenario\n\n{}\n## Designs\n\n{}\n",
        study.setup.robot.name,
        study.setup.robot.dof(),
        scenario_text(study),
        designs_table(study)
    );
    let blocks = study
        .outcomes
        .iter()
        .filter_map(|o| o.controller.file.controller.hinf())
        .map(|h| h.certificate.closed_loop_blocks)
        .max();
    if let Some(blocks) = blocks.filter(|b| *b > 1) {
        let _ = write!(
            s,
            "\nThe generalized plant is the direct sum of {blocks} identical single-joint blocks after a \
             permutation (diagonal weights, decoupled error dynamics (14)). The synthesis found that from \
             its zero pattern, ran the γ-iteration on one block and assembled the block-diagonal \
             controller; the certificate is computed on the whole closed loop (poles, level-set norm, \
             bounded-real lemma and frequency sweep, each over the closed loop's own decoupled blocks).\n"
        );
    }
    s.push_str("\n## The four criteria, measured\n\n");
    s.push_str(&criteria_table(study));
    if let Some(c) = claim(study) {
        let _ = write!(s, "\n**The paper's claim on the spatial arm.** {c}\n");
    }
    s.push_str("\n### Joint by joint\n\n");
    s.push_str(&joints_table(study));
    if let Some(mc) = monte_carlo_table(study) {
        s.push_str("\n## Monte Carlo: mean [5th, 95th percentile]\n\n");
        s.push_str(&mc);
    }
    s.push_str("\n## Base attitude\n\n");
    s.push_str(&attitude_table(study));
    if let Some(lpv) = lpv {
        s.push('\n');
        s.push_str(lpv);
    }
    s.push_str("\n## Files\n\n- `<controller>.csv`: the time series (columns in the header).\n");
    for f in plot::FIGURES {
        let _ = writeln!(s, "- `{f}`");
    }
    s
}

/// Writes one record's time series as CSV to `path`.
fn write_csv(path: &Path, o: &SpatialOutcome) -> Result<(), SimError> {
    let mut out = BufWriter::new(File::create(path).map_err(io(path))?);
    o.record.write_csv(&mut out).map_err(io(path))?;
    out.flush().map_err(io(path))
}

/// Writes `reports/run-NNNN/` for `study` (with the LPV/H∞ section `lpv`, if any) and returns
/// its path.
pub fn write(study: &SpatialStudy, lpv: Option<&str>, reports: &Path) -> Result<PathBuf, SimError> {
    crate::report::write_run_dir(reports, |dir| {
        for o in &study.outcomes {
            write_csv(&dir.join(format!("{}.csv", o.controller.name)), o)?;
        }
        let records: Vec<_> = study.outcomes.iter().map(|o| &o.record).collect();
        plot::write_all(dir, &records)?;
        let md = dir.join("report.md");
        std::fs::write(&md, markdown(study, lpv)).map_err(io(&md))
    })
}
