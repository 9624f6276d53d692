//! `cargo xtask evaluate --scenario designs/spatial_scenario.ron [--json] [--monte-carlo N]
//! [--quiet]`: the spatial study over the scenario's designs.

use anyhow::Context;
use ffsms::nalgebra::Vector3;
use ffsms::trajectory::JointTrajectory;
use formats::spatial_lpv::SpatialLpvCost;
use sim::spatial::report;
use sim::spatial::{SpatialScenario, SpatialSetup, SpatialStudy};

use crate::evaluate::{Args, current_controllers, monte_carlo_bar};

/// The report's LPV/H∞ section: the reduction measured now (the factorisation along the
/// trajectory, PSM, the orders m), the SDP cost from the scenario's `lpv_cost` file when it
/// names one, and MB-PD/H∞'s synthesis time beside it.
fn lpv_section(study: &SpatialStudy, quiet: bool) -> anyhow::Result<String> {
    let setup = &study.setup;
    let f = &setup.scenario.file;
    let spinner = crate::step_spinner(quiet);
    spinner.set_message("LPV/H∞: the quasi-LPV model along the trajectory");
    let trajectory =
        JointTrajectory::new(&f.q_in_rad, &f.q_fin_rad, f.duration_s).context("the scenario's trajectory")?;
    let reduction = synth::spatial_lpv::measure_reduction(
        &setup.robot,
        Vector3::from(f.h_cm),
        &trajectory,
        &f.lpv,
        &|s: &str| spinner.set_message(format!("LPV/H∞: {s}")),
    );
    spinner.finish_and_clear();
    let reduction = reduction.context("measuring the LPV/H∞ reduction on the spatial arm")?;
    let cost = f
        .lpv_cost
        .as_ref()
        .map(|p| {
            let path = setup.scenario.resolve(p);
            SpatialLpvCost::load(&path).with_context(|| {
                format!(
                    "reading the LPV/H∞ cost {} that the scenario's lpv_cost names (measure it with \
                     `cargo xtask lpv-cost --out {}`, or leave lpv_cost out)",
                    path.display(),
                    path.display()
                )
            })
        })
        .transpose()?;
    let mut text = reduction.markdown(cost.as_ref());
    let hinf = study
        .outcomes
        .iter()
        .find(|o| o.record.kind == "spatial_mbpd_hinf");
    if let Some(o) = hinf {
        let states = o
            .controller
            .file
            .controller
            .hinf()
            .map_or(0, |h| h.plant.a.nrows());
        text.push_str(&format!(
            " MB-PD/H∞ took {:.1} ms here ({states}-state generalized plant, certificate included).\n",
            o.controller.file.synthesis_time_s * 1e3
        ));
    }
    Ok(text)
}

/// Synthesises what is stale, simulates, prints the tables and writes the report.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let scenario = SpatialScenario::load(&args.scenario)?;
    let setup =
        SpatialSetup::new(scenario).with_context(|| format!("setting up {}", args.scenario.display()))?;
    let designs: Vec<_> = setup
        .scenario
        .file
        .designs
        .iter()
        .map(|d| setup.scenario.resolve(d))
        .collect();
    let controllers = current_controllers(&designs, args)?;
    let chatty = !args.quiet && !args.json;
    let bar = monte_carlo_bar((args.monte_carlo * controllers.len()) as u64, args.quiet)?;
    let tick = || bar.inc(1);
    let study = sim::spatial::study::run(setup, controllers, args.monte_carlo, &tick)
        .context("running the spatial study")?;
    bar.finish_and_clear();
    let lpv = lpv_section(&study, args.quiet)?;
    let dir = report::write(&study, Some(&lpv), &args.reports)
        .with_context(|| format!("writing the report into {}", args.reports.display()))?;
    if args.json {
        let value = serde_json::json!({
            "report_dir": dir,
            "scenario": study.setup.scenario.path,
            "monte_carlo": args.monte_carlo,
            "hinf_tracks_better": study.hinf_tracks_better().map(|(b, _, _)| b),
            "hinf_error_ratio": study.hinf_over_mbpd().map(|(e, _)| e),
            "hinf_error_below_a_tenth": study.hinf_over_mbpd().map(|(e, _)| e < report::CLAIM_ERROR_RATIO),
            "ranking": study.ranking(),
            "controllers": study.outcomes.iter().map(|o| o.summary()).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if chatty {
        println!("\nDesigns\n\n{}", report::designs_table(&study));
        println!(
            "The four criteria, measured\n\n{}",
            report::criteria_table(&study)
        );
        if let Some(mc) = report::monte_carlo_table(&study) {
            println!("Monte Carlo: mean [5th, 95th percentile]\n\n{mc}");
        }
        if let Some(claim) = report::claim(&study) {
            println!("{claim}\n");
        }
        println!("report       {}", dir.join("report.md").display());
    }
    Ok(())
}
