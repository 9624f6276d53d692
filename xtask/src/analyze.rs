//! `cargo xtask analyze CONTROLLER.ron [--out DIR] [--json] [--frequency-range LO,HI]
//! [--vertex K]`: the frequency-domain views of an H∞ controller file.

use std::path::{Path, PathBuf};

use anyhow::Context;
use formats::ControllerFile;
use sim::analysis::{Analysis, AnalysisOptions, LoopPoint, analyze, figures, margin_text};

/// Arguments of `analyze`.
#[derive(clap::Args)]
pub struct Args {
    /// The controller file.
    file: PathBuf,
    /// Directory for the figures `<name>_sigma.svg`, `<name>_specification.svg`,
    /// `<name>_weights.svg`.
    #[arg(long, default_value = "reports/analysis")]
    out: PathBuf,
    /// Print the peaks, weighted peaks and margins as JSON.
    #[arg(long)]
    json: bool,
    /// The plotting grid's range in rad/s, `LO,HI` (default: a decade beyond the poles).
    #[arg(long, value_parser = parse_range)]
    frequency_range: Option<(f64, f64)>,
    /// For a polytopic or LPV file: the vertex to analyse (default 0).
    #[arg(long)]
    vertex: Option<usize>,
}

/// Widest `--frequency-range`, in decades.
const MAX_RANGE_DECADES: f64 = 24.0;

/// `LO,HI` with `0 < LO < HI`, both finite, at most [`MAX_RANGE_DECADES`] apart.
fn parse_range(text: &str) -> Result<(f64, f64), String> {
    let (lo, hi) = text
        .split_once(',')
        .ok_or_else(|| format!("{text:?} is not LO,HI (two frequencies in rad/s separated by a comma)"))?;
    let number = |s: &str| {
        s.trim()
            .parse::<f64>()
            .map_err(|_| format!("{s:?} in {text:?} is not a number"))
    };
    let (lo, hi) = (number(lo)?, number(hi)?);
    if !(lo > 0.0 && hi > lo && hi.is_finite()) {
        return Err(format!(
            "the range {lo},{hi} is invalid: it needs 0 < LO < HI, both finite (rad/s)"
        ));
    }
    if hi.log10() - lo.log10() > MAX_RANGE_DECADES {
        return Err(format!(
            "the range {lo},{hi} spans {:.0} decades, more than {MAX_RANGE_DECADES}: narrow it",
            hi.log10() - lo.log10()
        ));
    }
    Ok((lo, hi))
}

/// Analyses the file, writes the figures, prints the summary or JSON.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let file = ControllerFile::load(&args.file)?;
    if args.vertex.is_some() && file.controller.polytopic().is_none() {
        anyhow::bail!(
            "{}: --vertex applies to polytopic and LPV controllers; a {} controller has one closed loop",
            args.file.display(),
            file.controller.kind_name()
        );
    }
    let options = AnalysisOptions {
        vertex: args.vertex.unwrap_or(0),
        frequency_range: args.frequency_range,
    };
    let analysis = analyze(&file, options).with_context(|| format!("analysing {}", args.file.display()))?;
    let written = write_figures(&args.out, &analysis)?;
    if args.json {
        let mut v = analysis.to_json();
        v["figures"] = serde_json::json!(
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
        );
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    print_summary(&analysis);
    for path in &written {
        println!("written      {}", path.display());
    }
    Ok(())
}

/// Writes the figures into a temporary directory inside `out`, then moves them in place, so
/// that a failure leaves no partial figure.
fn write_figures(out: &Path, analysis: &Analysis) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let staging = tempfile::Builder::new()
        .prefix(".analysis-")
        .tempdir_in(out)
        .with_context(|| format!("creating a temporary directory in {}", out.display()))?;
    let drafts = figures::write(staging.path(), analysis)?;
    drafts
        .iter()
        .map(|draft| {
            let name = draft.file_name().context("a figure without a file name")?;
            let target = out.join(name);
            std::fs::rename(draft, &target)
                .with_context(|| format!("moving the figure to {}", target.display()))?;
            Ok(target)
        })
        .collect()
}

fn print_summary(a: &Analysis) {
    println!("name         {} ({})", a.name, a.kind);
    if let Some(k) = a.vertex {
        println!("vertex       {k}");
    }
    println!("gamma        {:.9e}", a.gamma);
    println!(
        "closed loop  ‖T_zw‖∞ {:.9e} at ω = {:.4e} rad/s (level set); ratio to γ {:.8}",
        a.closed_loop_peak.value,
        a.closed_loop_peak.frequency,
        a.closed_loop_peak.value / a.gamma
    );
    for f in &a.functions {
        let weighted = f.weighted_peak_over_gamma.map_or_else(
            || "unweighted".to_string(),
            |p| format!("max σ̄(W·{})/γ {:.8} at ω = {:.4e}", f.name, p.value, p.frequency),
        );
        println!(
            "{:<12} peak {:.6e} at ω = {:.4e} rad/s; {weighted}  ({})",
            f.name, f.peak.value, f.peak.frequency, f.description
        );
    }
    if !a.convention.is_empty() {
        println!("loop         {}", a.convention);
    }
    for point in &a.margins {
        print_loop_point(point);
    }
    for note in &a.notes {
        println!("note         {note}");
    }
}

fn print_loop_point(p: &LoopPoint) {
    for m in &p.loop_at_a_time {
        println!(
            "margins      at {}, loop {}: {}; disk {}",
            p.name,
            m.channel,
            margin_text::classical(&m.classical),
            margin_text::disk(&m.disk)
        );
    }
    if let Some(multi) = &p.multiloop {
        println!(
            "margins      at {}, all loops at once: disk {} (μ bounds: α ≤ {:.6})",
            p.name,
            margin_text::disk(&multi.guaranteed),
            multi.alpha_upper
        );
    }
}
