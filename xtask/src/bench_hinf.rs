//! `cargo xtask bench-hinf [--json] [--data PATH] [--only NAME,…] [--gamma-backoff B]`: runs the H∞ synthesis on
//! the COMPleib plants and judges every result against the plant's class (see
//! `synth::compleib`).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use serde_json::{Value, json};
use synth::compleib::{self, BenchmarkPlant, BenchmarkRow, Summary, Tally};
use synth::hinf::{HinfError, HinfOptions};

/// Arguments of `bench-hinf`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the rows as JSON (`{"rows": […], "summary": {…}}`) instead of the table.
    #[arg(long)]
    json: bool,
    /// The benchmark data (relative paths from the current directory, the workspace root for
    /// `cargo xtask`).
    #[arg(long, default_value = "crates/synth/data/compleib/compleib.json")]
    data: PathBuf,
    /// Run only these plants (comma-separated COMPleib names, e.g. `REA4,AC4`).
    #[arg(long, value_name = "NAME,…", value_delimiter = ',')]
    only: Vec<String>,
    /// Relative back-off of the delivered γ above γ_opt (`hinf: (gamma_backoff: …)`, default
    /// 0.01): a larger one trades γ for slower controller poles and lower gains.
    #[arg(long, value_name = "B")]
    gamma_backoff: Option<f64>,
}

/// Runs the selected plants, prints the table (or JSON) and the summary; fails when any
/// verdict fails.
pub fn run(args: &Args) -> Result<()> {
    if !args.data.exists() {
        bail!(
            "the COMPleib benchmark {} does not exist: run from the workspace root or pass --data PATH",
            args.data.display()
        );
    }
    let plants = compleib::load(&args.data)
        .with_context(|| format!("loading the COMPleib benchmark from {}", args.data.display()))?;
    let plants = select(plants, &args.only)?;
    let mut options = HinfOptions::default();
    if let Some(b) = args.gamma_backoff {
        options.gamma_backoff = b;
        synth::hinf::options::validate(&options).context("--gamma-backoff")?;
    }
    let rows: Vec<BenchmarkRow> = plants.iter().map(|p| compleib::run(p, &options)).collect();
    let summary = Summary::of(&rows);
    let text = if args.json {
        let value = json!({
            "rows": rows.iter().map(row_json).collect::<Vec<_>>(),
            "summary": summary_json(&summary),
        });
        serde_json::to_string_pretty(&value).context("encoding JSON")?
    } else {
        table(&rows, &summary)
    };
    writeln!(std::io::stdout().lock(), "{text}").context("writing to standard output")?;
    if !summary.all_passed() {
        bail!(
            "{} of {} verdicts failed: {}",
            summary.failed.len(),
            rows.len(),
            summary.failed.join(", ")
        );
    }
    Ok(())
}

/// The plants named in `only` (all when empty), in the data's order; unknown names are an
/// error.
fn select(plants: Vec<BenchmarkPlant>, only: &[String]) -> Result<Vec<BenchmarkPlant>> {
    if only.is_empty() {
        return Ok(plants);
    }
    let unknown: Vec<&str> = only
        .iter()
        .map(|n| n.trim())
        .filter(|n| !plants.iter().any(|p| p.name == *n))
        .collect();
    if !unknown.is_empty() {
        let known: Vec<&str> = plants.iter().map(|p| p.name.as_str()).collect();
        bail!(
            "--only: no plant named {} in the data (known: {})",
            unknown.join(", "),
            known.join(", ")
        );
    }
    Ok(plants
        .into_iter()
        .filter(|p| only.iter().any(|n| n.trim() == p.name))
        .collect())
}

/// The certificate column: `norm/γ` of a certified controller, the assumption of a refusal,
/// or the kind of failure.
fn certificate_cell(row: &BenchmarkRow) -> String {
    match &row.outcome {
        Ok(d) => format!("{:.9}", d.certificate.norm_over_gamma),
        Err(e) => error_kind(e).to_string(),
    }
}

fn error_kind(e: &HinfError) -> &'static str {
    match e {
        HinfError::Assumption { assumption, .. } => assumption,
        HinfError::Partition { .. } => "partition",
        HinfError::Infeasible { .. } => "infeasible",
        HinfError::BadRange { .. } | HinfError::BadOption { .. } => "options",
        HinfError::Certificate { .. } => "certificate",
        HinfError::IllPosed { .. } => "ill-posed",
        HinfError::Numerical { .. } => "numerical",
    }
}

/// A γ with 7 significant digits (γ of singular plants spans 1e-8 … 1e4).
fn opt_g(v: Option<f64>) -> String {
    v.map_or_else(|| "—".to_string(), |g| format!("{g:.6e}"))
}

fn opt(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".to_string(), |g| format!("{g:.digits$}"))
}

/// The reference column: γ_ref of a regular plant, the bound of a singular one.
fn reference_cell(row: &BenchmarkRow) -> String {
    match (row.class.gamma_ref(), row.class.singular_bound()) {
        (Some(g), _) => format!("{g:.6}"),
        (None, Some(b)) => format!("≤{:.6e}", b.gamma_max),
        _ => "—".into(),
    }
}

/// The method column: `Riccati`, `Regularized`, `Lmi` (or `—` without a controller).
fn method_cell(row: &BenchmarkRow) -> &'static str {
    row.outcome.as_ref().map_or("—", |d| d.certificate.method.name())
}

fn table(rows: &[BenchmarkRow], summary: &Summary) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<6} {:>3} {:>5} {:>4}  {:<14} {:<11} {:>13} {:>13}  {:<12} {:>9}  {:>10} {:>10}  {:>14} {:>13}  verdict",
        "plant",
        "nx",
        "nmeas",
        "ncon",
        "class",
        "method",
        "γ_opt",
        "γ",
        "certificate",
        "time ms",
        "max |λ_K|",
        "peak |K|",
        "γ_ref / bound",
        "SB10AD γ"
    );
    for row in rows {
        let design = row.outcome.as_ref().ok();
        let flag = if row.sb10ad_notes.is_empty() { " " } else { "*" };
        let _ = writeln!(
            out,
            "{:<6} {:>3} {:>5} {:>4}  {:<14} {:<11} {:>13} {:>13}  {:<12} {:>9.2}  {:>10} {:>10}  {:>14} {:>12}{flag}  {}",
            row.name,
            row.nx,
            row.nmeas,
            row.ncon,
            row.class.label(),
            method_cell(row),
            opt_g(design.map(|d| d.gamma_opt)),
            opt_g(design.map(|d| d.gamma)),
            certificate_cell(row),
            row.elapsed.as_secs_f64() * 1e3,
            design.map_or_else(
                || "—".to_string(),
                |d| format!("{:.2e}", d.certificate.conditioning.fastest_pole)
            ),
            design.map_or_else(
                || "—".to_string(),
                |d| format!("{:.2e}", d.certificate.conditioning.peak_gain)
            ),
            reference_cell(row),
            opt(row.gamma_sb10ad, 6),
            if row.verdict.passed() { "pass" } else { "FAIL" },
        );
    }
    let noted: Vec<&BenchmarkRow> = rows.iter().filter(|r| !r.sb10ad_notes.is_empty()).collect();
    if !noted.is_empty() {
        let _ = writeln!(out, "\n* SB10AD is wrong here:");
        for row in noted {
            let notes: Vec<String> = row.sb10ad_notes.iter().map(ToString::to_string).collect();
            let _ = writeln!(out, "  {:<6} {}", row.name, notes.join("; "));
        }
    }
    let failed: Vec<&BenchmarkRow> = rows.iter().filter(|r| !r.verdict.passed()).collect();
    if !failed.is_empty() {
        let _ = writeln!(out, "\nfailed:");
        for row in failed {
            let _ = writeln!(out, "  {:<6} {}", row.name, row.verdict);
        }
    }
    let _ = write!(out, "\n{summary}");
    out
}

fn row_json(row: &BenchmarkRow) -> Value {
    let design = row.outcome.as_ref().ok();
    json!({
        "name": row.name,
        "nx": row.nx,
        "nmeas": row.nmeas,
        "ncon": row.ncon,
        "class": row.class.label(),
        "gamma_opt": design.map(|d| d.gamma_opt),
        "gamma": design.map(|d| d.gamma),
        "norm_over_gamma": design.map(|d| d.certificate.norm_over_gamma),
        "closed_loop_abscissa": design.map(|d| d.certificate.closed_loop_abscissa),
        "closed_loop_hinf_norm": design.map(|d| d.certificate.closed_loop_hinf_norm),
        "method": design.map(|d| d.certificate.method.name()),
        "method_reason": design.map(|d| d.certificate.method_reason.clone()),
        "gamma_opt_kind": design.map(|d| format!("{:?}", d.certificate.gamma_opt_kind)),
        "gamma_lower": design.map(|d| d.certificate.gamma_lower),
        "epsilon_z": design.and_then(|d| d.certificate.regularization.and_then(|r| r.epsilon_z)),
        "epsilon_w": design.and_then(|d| d.certificate.regularization.and_then(|r| r.epsilon_w)),
        "controller_fastest_pole": design.map(|d| d.certificate.conditioning.fastest_pole),
        "controller_peak_gain": design.map(|d| d.certificate.conditioning.peak_gain),
        "gamma_bound": row.class.singular_bound().map(|b| b.gamma_max),
        "gamma_bound_basis": row.class.singular_bound().map(|b| b.basis.clone()),
        "refused": row.refused_assumption(),
        "error_kind": row.outcome.as_ref().err().map(error_kind),
        "error": row.outcome.as_ref().err().map(ToString::to_string),
        "time_ms": row.elapsed.as_secs_f64() * 1e3,
        "gamma_ref": row.class.gamma_ref(),
        "gamma_sb10ad": row.gamma_sb10ad,
        "sb10ad_notes": row.sb10ad_notes.iter().map(ToString::to_string).collect::<Vec<_>>(),
        "verdict": if row.verdict.passed() { "pass" } else { "fail" },
        "reason": match &row.verdict {
            compleib::Verdict::Pass => None,
            compleib::Verdict::Fail { reason } => Some(reason),
        },
    })
}

fn summary_json(s: &Summary) -> Value {
    let tally = |t: Tally| json!({ "passed": t.passed, "total": t.total });
    json!({
        "regular": tally(s.regular),
        "uncontrollable": tally(s.uncontrollable),
        "uncontrollable_names": s.uncontrollable_names,
        "singular": tally(s.singular),
        "failed": s.failed,
        "total_time_s": s.total_time.as_secs_f64(),
        "line": s.to_string(),
    })
}
