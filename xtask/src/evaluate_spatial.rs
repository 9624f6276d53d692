//! `cargo xtask evaluate --scenario designs/spatial_scenario.ron [--json] [--monte-carlo N]
//! [--quiet]`: the spatial study over the scenario's designs.

use anyhow::Context;
use sim::spatial::report;
use sim::spatial::{SpatialScenario, SpatialSetup};

use crate::evaluate::{Args, current_controllers, monte_carlo_bar};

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
    let dir = report::write(&study, None, &args.reports)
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
