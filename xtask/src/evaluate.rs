//! `cargo xtask evaluate [--json] [--monte-carlo N [--shard K/M [--out DIR]]] [--quiet]`: the
//! trade-off study over the scenario's designs.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::Context;
use formats::Design;
use formats::cache::current_controller;
use indicatif::{ProgressBar, ProgressStyle};
use sim::report;
use sim::run::Setup;
use sim::scenario::Scenario;
use sim::study::StudyController;

/// Arguments of `evaluate`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario file; it lists the designs. A spatial scenario (one that names a robot,
    /// e.g. designs/spatial_scenario.ron) runs the spatial study.
    #[arg(long, default_value = "designs/scenario.ron")]
    pub(crate) scenario: PathBuf,
    /// Directory of the controller files (missing or out-of-date ones are synthesised here).
    #[arg(long, default_value = "controllers")]
    pub(crate) controllers: PathBuf,
    /// Directory of the reports; each run writes `<reports>/run-NNNN/`.
    #[arg(long, default_value = "reports")]
    pub(crate) reports: PathBuf,
    /// Print a JSON summary instead of the tables.
    #[arg(long)]
    pub(crate) json: bool,
    /// Also run N uncertainty and noise draws per controller, in parallel.
    #[arg(long, default_value_t = 0)]
    pub(crate) monte_carlo: usize,
    /// Print nothing but errors (and the JSON with --json); no progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Run only shard K of M of the Monte Carlo draws (those with index ≡ K mod M, K from 0)
    /// and write `shard-K-of-M.json` for `cargo xtask merge`; `auto` reads the Slurm array's
    /// task id and count, `auto/M` a Kubernetes Indexed Job's JOB_COMPLETION_INDEX.
    #[arg(long, value_name = "K/M|auto|auto/M")]
    pub(crate) shard: Option<String>,
    /// With --shard: the directory of the campaign's shard files (default: a new
    /// `<reports>/run-NNNN/`).
    #[arg(long, value_name = "DIR", requires = "shard")]
    pub(crate) out: Option<PathBuf>,
}

/// Synthesises (and writes into `dir`) every design whose controller file is missing, of
/// another format, unreadable, or written for another design hash or toolchain; returns the
/// design files it synthesised.
fn bring_up_to_date(designs: &[PathBuf], dir: &Path, spinner: &ProgressBar) -> anyhow::Result<Vec<PathBuf>> {
    let mut synthesised = Vec::new();
    for path in designs {
        let design = Design::load(path)?;
        let (_, found) = current_controller(&design, dir, &crate::toolchain())?;
        if let Err(stale) = found {
            let name = &design.file.name;
            spinner.set_message(format!("synthesising {name} ({stale})"));
            let step = |s: &str| spinner.set_message(format!("synthesising {name}: {s}"));
            let file = synth::pipeline::synthesize_design_reporting(&design, &crate::toolchain(), &step)?;
            file.write(dir)?;
            synthesised.push(path.clone());
        }
    }
    Ok(synthesised)
}

/// The controllers of `designs`, synthesised into `args.controllers` where stale and read
/// from there, each marked (and, unless quiet or JSON, listed) when synthesised now.
pub(crate) fn current_controllers(designs: &[PathBuf], args: &Args) -> anyhow::Result<Vec<StudyController>> {
    let spinner = crate::step_spinner(args.quiet);
    spinner.set_message("checking the controller files");
    let synthesised = bring_up_to_date(designs, &args.controllers, &spinner);
    spinner.finish_and_clear();
    let synthesised = synthesised.with_context(|| {
        format!(
            "bringing the controllers in {} up to date",
            args.controllers.display()
        )
    })?;
    let mut controllers = sim::study::load_controllers(designs, &args.controllers, &crate::toolchain())
        .with_context(|| format!("reading the controllers in {}", args.controllers.display()))?;
    for c in &mut controllers {
        c.synthesised = synthesised.contains(&c.design_path);
    }
    if !args.quiet && !args.json {
        for c in controllers.iter().filter(|c| c.synthesised) {
            println!(
                "synthesised  {} -> {}",
                c.design_path.display(),
                c.controller_path.display()
            );
        }
    }
    Ok(controllers)
}

/// The Monte Carlo progress bar over `total` runs: hidden for none, with `--quiet` or when
/// stderr is not a terminal.
pub(crate) fn monte_carlo_bar(total: u64, quiet: bool) -> anyhow::Result<ProgressBar> {
    if total == 0 || quiet || !std::io::stderr().is_terminal() {
        return Ok(ProgressBar::hidden());
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("monte carlo {bar:40} {pos}/{len} runs, {elapsed} (eta {eta})")
            .context("progress bar template")?,
    );
    Ok(bar)
}

/// Synthesises what is stale, simulates, prints the tables and writes the report.
pub fn run(args: &Args) -> anyhow::Result<()> {
    if args.monte_carlo > sim::monte_carlo::MAX_DRAWS {
        anyhow::bail!(
            "--monte-carlo {}: more than the limit of {} draws per controller (each draw is a full run); \
             ask for fewer draws",
            args.monte_carlo,
            sim::monte_carlo::MAX_DRAWS
        );
    }
    let text = std::fs::read_to_string(&args.scenario)
        .with_context(|| format!("reading the scenario {}", args.scenario.display()))?;
    if sim::spatial::is_spatial_scenario(&text) {
        if args.shard.is_some() {
            anyhow::bail!(
                "--shard: {} is a spatial scenario, and only the planar study's Monte Carlo is sharded so far; \
                 run the spatial study in one process (drop --shard)",
                args.scenario.display()
            );
        }
        return crate::evaluate_spatial::run(args);
    }
    let shard = args
        .shard
        .as_deref()
        .map(|text| crate::campaign::shard_spec(text, args.monte_carlo))
        .transpose()?;
    let scenario = Scenario::load(&args.scenario)?;
    let setup = Setup::new(scenario).with_context(|| format!("setting up {}", args.scenario.display()))?;
    let controllers = current_controllers(&setup.scenario.designs(), args)?;
    if let Some(spec) = shard {
        return crate::campaign::run_shard(setup, controllers, spec, args);
    }
    let bar = monte_carlo_bar((args.monte_carlo * controllers.len()) as u64, args.quiet)?;
    let tick = || bar.inc(1);
    let study = sim::study::run(setup, controllers, args.monte_carlo, &tick).context("running the study")?;
    bar.finish_and_clear();
    let dir = report::write(&study, &args.reports)
        .with_context(|| format!("writing the report into {}", args.reports.display()))?;
    print_study(&study, &dir, args.monte_carlo, args.json, args.quiet)
}

/// Prints a study's outcome: the JSON summary with `json`, otherwise (unless `quiet`) Tables
/// III and IV, the ranking, the Monte Carlo table and the report's path `dir`. Shared by
/// `evaluate` and `merge`, which print the same for the same draws.
pub(crate) fn print_study(
    study: &sim::study::Study,
    dir: &Path,
    draws: usize,
    json: bool,
    quiet: bool,
) -> anyhow::Result<()> {
    if json {
        let value = serde_json::json!({
            "report_dir": dir,
            "scenario": study.setup.scenario.path,
            "monte_carlo": draws,
            "hinf_tracks_better": report::hinf_tracks_better(study).map(|(b, _, _)| b),
            "ranking": report::ranking::of_study(study),
            "controllers": study.outcomes.iter().map(|o| o.summary()).collect::<Vec<_>>(),
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if !quiet {
        println!(
            "\nTable III: computational effort\n\n{}",
            report::table_iii(study)
        );
        println!(
            "Table IV: the four criteria, measured\n\n{}",
            report::table_iv(study)
        );
        println!(
            "Ranking: requirements, Pareto front, weighted score\n\n{}",
            report::ranking_text(study)
        );
        if let Some(mc) = report::monte_carlo_table(study) {
            println!("Monte Carlo: mean [5th, 95th percentile]\n\n{mc}");
        }
        if let Some((better, e, t)) = report::hinf_tracks_better(study) {
            println!(
                "MB-PD/H∞ vs MB-PD: {e:.3e} x the RMS error at {t:.3} x the RMS torque: {}",
                if better {
                    "tracks better at similar torque"
                } else {
                    "not better at similar torque"
                }
            );
        }
        println!("report       {}", dir.join("report.md").display());
    }
    Ok(())
}
