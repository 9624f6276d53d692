//! `cargo xtask sweep SWEEP.ron [--out DIR] [--reports DIR] [--json] [--quiet] [--sequential]
//! [--shard K/M]`: the trade-off sweep over a design's weights (`sim::sweep`), whole or one
//! shard of it (merged by `cargo xtask merge`).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::Context;
use formats::{ControllerFile, Design};
use indicatif::{ProgressBar, ProgressStyle};
use sim::sweep::{Destination, SweepPlan};

/// Arguments of `sweep`.
#[derive(clap::Args)]
pub struct Args {
    /// The sweep file (e.g. designs/sweep_mbpd_hinf.ron).
    pub(crate) sweep: PathBuf,
    /// The output directory (must not exist, or be empty); default the next free
    /// `<reports>/sweep-NNNN/`.
    #[arg(long)]
    pub(crate) out: Option<PathBuf>,
    /// Directory of the numbered outputs when --out is not given.
    #[arg(long, default_value = "reports")]
    pub(crate) reports: PathBuf,
    /// Print a JSON summary instead of the table.
    #[arg(long)]
    pub(crate) json: bool,
    /// Print nothing but errors (and the JSON with --json); no progress bar.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Evaluate the variants one after another instead of in parallel.
    #[arg(long)]
    pub(crate) sequential: bool,
    /// Evaluate only shard K of M of the variants (k ≡ K mod M; shard 0 also the base design)
    /// and write their files and `shard-K-of-M.json` into --out (shared by the shards; default
    /// a new `<reports>/sweep-NNNN/`) for `cargo xtask merge`; `auto` and `auto/M` as for
    /// `evaluate --shard`.
    #[arg(long, value_name = "K/M|auto|auto/M")]
    pub(crate) shard: Option<String>,
}

/// The progress bar over `total` designs: hidden with `--quiet` or when stderr is not a
/// terminal.
fn variant_bar(total: u64, quiet: bool) -> anyhow::Result<ProgressBar> {
    if quiet || !std::io::stderr().is_terminal() {
        return Ok(ProgressBar::hidden());
    }
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("sweep {bar:40} {pos}/{len} designs, {elapsed} (eta {eta})")
            .context("progress bar template")?,
    );
    Ok(bar)
}

/// Evaluates every variant and the base design, writes the output directory, prints.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let plan = SweepPlan::load(&args.sweep)
        .with_context(|| format!("reading the sweep {}", args.sweep.display()))?;
    let toolchain = crate::toolchain();
    let synthesize = |design: &Design| -> Result<ControllerFile, String> {
        synth::pipeline::synthesize_design(design, &toolchain).map_err(|e| formats::error_chain(&e))
    };
    let count = plan.sweep.len();
    if let Some(text) = &args.shard {
        let spec = crate::campaign::parse_shard(text)?;
        return run_shard(&plan, spec, &synthesize, args);
    }
    let bar = variant_bar(count as u64 + 1, args.quiet)?;
    let tick = || bar.inc(1);
    let base = sim::sweep::evaluate_base(&plan, &synthesize);
    tick();
    let ks: Vec<usize> = (0..count).collect();
    let runs = sim::sweep::evaluate_variants(&plan, &ks, &synthesize, !args.sequential, &tick)
        .with_context(|| format!("evaluating the variants of {}", args.sweep.display()))?;
    bar.finish_and_clear();
    let results = runs.iter().map(|r| r.result.clone()).collect();
    let report =
        sim::sweep::report(plan.parameter_paths(), base.result, results).context("the sweep's report")?;
    let destination = match &args.out {
        Some(dir) => Destination::Exact(dir.clone()),
        None => Destination::Numbered(args.reports.clone()),
    };
    let dir = sim::sweep::write(&destination, &plan, &runs, &report).with_context(|| match &destination {
        Destination::Exact(d) => format!("writing the sweep into {}", d.display()),
        Destination::Numbered(d) => format!("writing the sweep into {}", d.display()),
    })?;
    print_sweep(
        &plan,
        &report,
        &dir,
        start.elapsed().as_secs_f64(),
        args.json,
        args.quiet,
    )
}

/// Runs shard `spec` of the sweep and writes its variants' files and its shard file.
fn run_shard(
    plan: &SweepPlan,
    spec: sim::campaign::ShardSpec,
    synthesize: &sim::sweep::Synthesize<'_>,
    args: &Args,
) -> anyhow::Result<()> {
    let variants = spec.indices(plan.sweep.len()).len() + usize::from(spec.index == 0);
    let bar = variant_bar(variants as u64, args.quiet)?;
    let tick = || bar.inc(1);
    let outcome = sim::campaign::sweep::run_shard(
        plan,
        spec,
        synthesize,
        !args.sequential,
        &crate::toolchain(),
        &tick,
    );
    bar.finish_and_clear();
    let (shard, runs) =
        outcome.with_context(|| format!("running shard {spec} of {}", args.sweep.display()))?;
    let fill = |dir: &std::path::Path| -> Result<(), sim::SimError> {
        sim::sweep::output::write_variant_files(dir, &runs)?;
        shard.write(dir)?;
        Ok(())
    };
    let dir = match &args.out {
        Some(dir) => fill(dir).map(|()| dir.clone()),
        None => sim::report::write_numbered_dir(&args.reports, "sweep-", fill),
    }
    .context("writing the shard's files")?;
    let path = dir.join(spec.file_name());
    if args.json {
        let value = serde_json::json!({
            "shard_file": path,
            "shard": spec.to_string(),
            "variants": shard.indices,
            "configuration": shard.configuration,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if !args.quiet {
        println!(
            "shard {spec}: {} of {} variants -> {}",
            shard.indices.len(),
            plan.sweep.len(),
            path.display()
        );
    }
    Ok(())
}

/// Merges the sweep shards in `dir`: the report, plot, results and Pareto designs a single
/// `sweep` writes, into `dir`.
pub(crate) fn merge(
    dir: &std::path::Path,
    sweep: &std::path::Path,
    json: bool,
    quiet: bool,
) -> anyhow::Result<()> {
    let start = Instant::now();
    let spinner = crate::step_spinner(quiet);
    spinner.set_message(format!("merging the sweep shards in {}", dir.display()));
    let merged = merge_report(dir, sweep);
    spinner.finish_and_clear();
    let (plan, report) = merged?;
    print_sweep(&plan, &report, dir, start.elapsed().as_secs_f64(), json, quiet)
}

/// The sweep `sweep` the shards in `dir` ran, and its report merged from them, written into
/// `dir`.
fn merge_report(
    dir: &std::path::Path,
    sweep: &std::path::Path,
) -> anyhow::Result<(SweepPlan, sim::sweep::SweepReport)> {
    let plan = SweepPlan::load(sweep)
        .with_context(|| format!("reading the sweep {} the shards ran", sweep.display()))?;
    let report = sim::campaign::sweep::merge(dir, &plan)
        .with_context(|| format!("merging the shards in {}", dir.display()))?;
    sim::sweep::output::write_report_files(dir, &plan, &report)
        .with_context(|| format!("writing the report into {}", dir.display()))?;
    Ok((plan, report))
}

/// Prints a sweep's outcome: the JSON summary with `json`, otherwise (unless `quiet`) the
/// table, the front, the base design's place, the failures and the report's path.
fn print_sweep(
    plan: &SweepPlan,
    report: &sim::sweep::SweepReport,
    dir: &std::path::Path,
    elapsed: f64,
    json: bool,
    quiet: bool,
) -> anyhow::Result<()> {
    let count = plan.sweep.len();
    if json {
        let value = serde_json::json!({
            "out_dir": dir,
            "sweep": plan.sweep.path,
            "base_design": plan.sweep.base.path,
            "scenario": plan.setup.scenario.path,
            "variants": count,
            "evaluated": report.variants.iter().filter(|r| r.evaluation().is_some()).count(),
            "pareto": report.pareto,
            "base_position": report.base_position,
            "base": report.base,
            "results": report.variants,
            "elapsed_s": elapsed,
        });
        println!("{}", serde_json::to_string_pretty(&value)?);
    } else if !quiet {
        println!("{}", report.table());
        println!("Pareto-optimal: {:?}", report.pareto);
        println!("{}\n", report.base_text());
        for failure in report.failures() {
            println!("failed       {failure}");
        }
        println!("sweep        {count} variants and the base design in {elapsed:.1} s");
        println!("report       {}", dir.join("report.md").display());
    }
    Ok(())
}
