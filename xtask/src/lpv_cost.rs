//! `cargo xtask lpv-cost [--scenario designs/spatial_scenario.ron] [--out
//! designs/spatial_lpv_cost.ron] [--budget S] [--machine TEXT] [--quiet]`: what one γ SDP of
//! LPV/H∞ would cost on the scenario's arm with the scenario's `lpv` settings
//! (`synth::spatial_lpv::measure_sdp_cost`), written to a file that the report reads.

use std::path::PathBuf;
use std::time::{SystemTime, UNIX_EPOCH};

use anyhow::Context;
use ffsms::nalgebra::Vector3;
use ffsms::spatial::Robot;
use ffsms::trajectory::JointTrajectory;
use formats::spatial_lpv::Provenance;
use sim::spatial::SpatialScenario;

/// Arguments of `lpv-cost`.
#[derive(clap::Args)]
pub struct Args {
    /// The spatial scenario: robot, h_cm, the trajectory and the `lpv` settings (weights,
    /// samples, budgets).
    #[arg(long, default_value = "designs/spatial_scenario.ron")]
    scenario: PathBuf,
    /// The cost file written (atomically, at the end).
    #[arg(long, default_value = "designs/spatial_lpv_cost.ron")]
    out: PathBuf,
    /// The budget of the per-iteration timing in seconds, instead of the settings' sdp_budget_s.
    #[arg(long)]
    budget: Option<f64>,
    /// The machine in words, recorded in the file.
    #[arg(long, default_value = "unnamed machine")]
    machine: String,
    /// Print nothing but errors; no spinner.
    #[arg(long)]
    quiet: bool,
}

/// Measures and writes the cost file, then prints a summary.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = SpatialScenario::load(&args.scenario)?;
    let mut settings = scenario.file.lpv.clone();
    if let Some(budget) = args.budget {
        settings.sdp_budget_s = budget;
    }
    let f = &scenario.file;
    let urdf = scenario.resolve(&f.robot);
    let robot = Robot::from_urdf_file(&urdf).with_context(|| format!("reading {}", urdf.display()))?;
    let trajectory = JointTrajectory::new(&f.q_in_rad, &f.q_fin_rad, f.duration_s)
        .with_context(|| format!("the trajectory of {}", args.scenario.display()))?;
    let toolchain = crate::toolchain();
    let provenance = Provenance::here(
        toolchain.commit.as_deref().unwrap_or("unknown"),
        &utc_date(SystemTime::now()),
        &args.machine,
    );
    let spinner = crate::step_spinner(args.quiet);
    let progress = |step: &str| spinner.set_message(step.to_string());
    let cost = synth::spatial_lpv::measure_sdp_cost(
        &robot,
        Vector3::from(f.h_cm),
        &trajectory,
        &settings,
        provenance,
        &progress,
    );
    spinner.finish_and_clear();
    let cost = cost.context("measuring the SDP cost of LPV/H∞")?;
    cost.write(&args.out)
        .with_context(|| format!("writing {}", args.out.display()))?;
    if !args.quiet {
        let full = &cost.full_solve;
        println!(
            "full γ SDP at m = 0: {} after {} iterations in {:.1} s",
            full.status, full.iterations, full.seconds
        );
        for p in &cost.points {
            println!(
                "m = {}: {} LMIs, {:.3} s per iteration{}",
                p.m,
                p.lmis,
                p.seconds_per_iteration,
                if p.complete {
                    ""
                } else {
                    " (stopped by the budget)"
                }
            );
        }
        if let Some(fit) = &cost.fit {
            println!("fit: t_it ≈ {:.3e} s · L^{:.3}", fit.a, fit.b);
        }
        for e in &cost.extrapolations {
            if let Some(t) = e.seconds {
                println!(
                    "{} % of the energy: m = {}, one γ SDP ≈ {}{t:.3e} s ({:.3e} h)",
                    e.fraction * 100.0,
                    e.m,
                    if e.iterations_lower_bound { "≥ " } else { "" },
                    t / 3_600.0
                );
            }
        }
        println!("written      {}", args.out.display());
    }
    Ok(())
}

/// The UTC date (YYYY-MM-DD) of `time` (days to the civil calendar, H. Hinnant's algorithm).
fn utc_date(time: SystemTime) -> String {
    let days = time
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs() / 86_400) as i64;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1_460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}-{month:02}-{day:02}")
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use super::*;

    #[test]
    fn dates_are_civil_utc_dates() {
        let at = |secs: u64| utc_date(UNIX_EPOCH + Duration::from_secs(secs));
        assert_eq!(at(0), "1970-01-01");
        assert_eq!(at(951_782_400), "2000-02-29");
        assert_eq!(at(1_767_225_599), "2025-12-31");
        assert_eq!(at(1_767_225_600), "2026-01-01");
    }
}
