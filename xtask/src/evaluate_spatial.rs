//! `cargo xtask evaluate --scenario designs/spatial_scenario.ron [--json] [--monte-carlo N]
//! [--quiet]`: the spatial study over the scenario's designs, with the LPV/H∞ cost measured.

use anyhow::Context;
use sim::spatial::report;
use sim::spatial::{SpatialScenario, SpatialSetup};

use crate::evaluate::{Args, bring_up_to_date, monte_carlo_bar};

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
    let spinner = crate::step_spinner(args.quiet);
    spinner.set_message("checking the controller files");
    let synthesised = bring_up_to_date(&designs, &args.controllers, &spinner);
    spinner.finish_and_clear();
    let synthesised = synthesised.with_context(|| {
        format!(
            "bringing the controllers in {} up to date",
            args.controllers.display()
        )
    })?;
    let mut controllers = sim::spatial::study::controllers(&setup, &args.controllers, &crate::toolchain())
        .with_context(|| format!("reading the controllers in {}", args.controllers.display()))?;
    for c in &mut controllers {
        c.synthesised = synthesised.contains(&c.design_path);
    }
    let chatty = !args.quiet && !args.json;
    if chatty {
        for c in controllers.iter().filter(|c| c.synthesised) {
            println!(
                "synthesised  {} -> {}",
                c.design_path.display(),
                c.controller_path.display()
            );
        }
    }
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
            "claim_holds": study.hinf_over_mbpd().map(|(e, _)| e < report::CLAIM_ERROR_RATIO),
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
