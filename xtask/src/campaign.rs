//! The sharded Monte Carlo of the planar study: `cargo xtask evaluate --monte-carlo N --shard
//! K/M [--out DIR]` runs one shard and writes `shard-K-of-M.json`; `cargo xtask merge DIR
//! [--json] [--quiet]` checks the shards and writes the report a single run writes.

use std::path::{Path, PathBuf};

use anyhow::Context;
use sim::campaign::{self, ShardSpec};
use sim::report;
use sim::run::Setup;
use sim::scenario::Scenario;
use sim::study::StudyController;

use crate::evaluate::{Args, monte_carlo_bar, print_study};

/// Arguments of `merge`.
#[derive(clap::Args)]
pub struct MergeArgs {
    /// The directory of the shard files (the shards' --out).
    pub(crate) dir: PathBuf,
    /// Directory of the controller files the shards ran (they must be the same files).
    #[arg(long, default_value = "controllers")]
    pub(crate) controllers: PathBuf,
    /// Print the JSON summary `evaluate --json` prints instead of the tables.
    #[arg(long)]
    pub(crate) json: bool,
    /// Print nothing but errors (and the JSON with --json); no progress indicator.
    #[arg(long)]
    pub(crate) quiet: bool,
}

/// The shard `text` (`K/M`, `auto`, `auto/M`), the process's environment read for `auto`.
pub(crate) fn parse_shard(text: &str) -> anyhow::Result<ShardSpec> {
    Ok(ShardSpec::parse(text, &|name| std::env::var(name).ok())?)
}

/// The shard `text` of a campaign of `draws` draws, checked before anything runs.
pub(crate) fn shard_spec(text: &str, draws: usize) -> anyhow::Result<ShardSpec> {
    let spec = parse_shard(text)?;
    if draws == 0 {
        anyhow::bail!(
            "--shard {text}: a shard runs Monte Carlo draws; give their number with --monte-carlo N (N ≥ 1)"
        );
    }
    Ok(spec)
}

/// Runs shard `spec` of `args.monte_carlo` draws and writes its file into `args.out`
/// (default: a new run directory under `args.reports`); shard 0 also writes the nominal runs'
/// CSV files and plots there.
pub(crate) fn run_shard(
    setup: Setup,
    controllers: Vec<StudyController>,
    spec: ShardSpec,
    args: &Args,
) -> anyhow::Result<()> {
    let runs = spec.indices(args.monte_carlo).len() * controllers.len();
    let bar = monte_carlo_bar(runs as u64, args.quiet)?;
    let tick = || bar.inc(1);
    let outcome = campaign::monte_carlo::run_shard(
        setup,
        controllers,
        args.monte_carlo,
        spec,
        &crate::toolchain(),
        &tick,
    );
    bar.finish_and_clear();
    let outcome = outcome.with_context(|| format!("running shard {spec} of the Monte Carlo"))?;
    let fill = |dir: &Path| -> Result<(), sim::SimError> {
        if let Some(nominal) = &outcome.nominal {
            report::write_time_series(nominal, dir)?;
        }
        outcome.shard.write(dir)?;
        Ok(())
    };
    let dir = match &args.out {
        Some(dir) => {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
            fill(dir).map(|()| dir.clone())
        }
        None => report::write_run_dir(&args.reports, fill),
    }
    .context("writing the shard file")?;
    let path = dir.join(spec.file_name());
    if args.json {
        let value = serde_json::json!({
            "shard_file": path,
            "shard": spec.to_string(),
            "draws": outcome.shard.indices,
            "configuration": outcome.shard.configuration,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if !args.quiet {
        println!(
            "shard {spec}: {} of {} draws -> {}",
            outcome.shard.indices.len(),
            args.monte_carlo,
            path.display()
        );
    }
    Ok(())
}

/// Merges the shards in `args.dir` (a Monte Carlo's or a sweep's, as the shard files say) and
/// writes the report into that directory.
pub fn merge(args: &MergeArgs) -> anyhow::Result<()> {
    let first = campaign::file::first_shard_path(&args.dir)?;
    if campaign::file::campaign_of(&first)? == campaign::Campaign::Sweep {
        let shard: campaign::sweep::SweepShard = campaign::file::read_shard(&first)?;
        return crate::sweep::merge(&args.dir, &shard.context.sweep, args.json, args.quiet);
    }
    let spinner = crate::step_spinner(args.quiet);
    spinner.set_message(format!("merging the shards in {}", args.dir.display()));
    let study = merge_study(args, &first);
    spinner.finish_and_clear();
    let study = study?;
    report::write_text(&study, &args.dir)
        .with_context(|| format!("writing the report into {}", args.dir.display()))?;
    let draws = study
        .outcomes
        .first()
        .and_then(|o| o.monte_carlo)
        .map_or(0, |m| m.draws);
    print_study(&study, &args.dir, draws, args.json, args.quiet)
}

/// The study merged from the Monte Carlo shards in `args.dir`, on the scenario the shard file
/// `first` names.
fn merge_study(args: &MergeArgs, first: &Path) -> anyhow::Result<sim::study::Study> {
    let context: campaign::monte_carlo::MonteCarloShard = campaign::file::read_shard(first)?;
    let scenario_path = &context.context.scenario;
    let scenario = Scenario::load(scenario_path)
        .with_context(|| format!("reading the scenario {} the shards ran", scenario_path.display()))?;
    let setup = Setup::new(scenario).with_context(|| format!("setting up {}", scenario_path.display()))?;
    let controllers = sim::study::controllers(&setup, &args.controllers, &crate::toolchain())
        .with_context(|| format!("reading the controllers in {}", args.controllers.display()))?;
    campaign::monte_carlo::merge(&args.dir, setup, controllers)
        .with_context(|| format!("merging the shards in {}", args.dir.display()))
}
