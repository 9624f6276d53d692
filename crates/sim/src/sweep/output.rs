//! The sweep's output directory, written through a staging directory and renamed at the end
//! (a failure leaves none):
//!
//! - `report.md` — the table, the front, the base design's place, failures, the plot;
//! - `pareto.svg` — the Pareto plot;
//! - `results.json` — the [`SweepReport`] (every [`super::VariantResult`]), to read back;
//! - `designs/NAME_sweep_k.ron` — every variant's design file;
//! - `controllers/NAME_sweep_k.controller.ron` — every certified variant's controller;
//! - `pareto/NAME_sweep_k.ron` — the design files of the Pareto-optimal variants.

use std::path::{Path, PathBuf};

use formats::ron_text::write_text_atomically;

use super::SweepPlan;
use super::evaluate::VariantRun;
use super::summary::SweepReport;
use crate::SimError;
use crate::error::io;

/// Where the output goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Destination {
    /// The next free `DIR/sweep-NNNN/` (numbered one above the highest present).
    Numbered(PathBuf),
    /// Exactly this directory, which must not exist or be empty.
    Exact(PathBuf),
}

/// Writes the files of `runs` and the report into `destination`; returns the directory.
pub fn write(
    destination: &Destination,
    plan: &SweepPlan,
    runs: &[VariantRun],
    report: &SweepReport,
) -> Result<PathBuf, SimError> {
    let fill = |dir: &Path| {
        write_variant_files(dir, runs)?;
        write_report_files(dir, plan, report)
    };
    match destination {
        Destination::Numbered(reports) => crate::report::write_numbered_dir(reports, "sweep-", fill),
        Destination::Exact(dir) => write_exact(dir, fill),
    }
}

/// Writes each run's design file into `dir/designs/` and its controller file (if any) into
/// `dir/controllers/`.
pub fn write_variant_files(dir: &Path, runs: &[VariantRun]) -> Result<(), SimError> {
    for run in runs {
        if let Some(design) = &run.design {
            let path = dir.join("designs").join(format!("{}.ron", design.file.name));
            write_text_atomically(&design.source, &path)?;
        }
        if let Some(controller) = &run.controller {
            controller.write(&dir.join("controllers"))?;
        }
    }
    Ok(())
}

/// Writes `report.md`, `pareto.svg`, `results.json` and the Pareto-optimal designs
/// (`pareto/`, rebuilt from the plan) into `dir`.
pub fn write_report_files(dir: &Path, plan: &SweepPlan, report: &SweepReport) -> Result<(), SimError> {
    for &k in &report.pareto {
        let design = plan.sweep.variant(k)?;
        let path = dir.join("pareto").join(format!("{}.ron", design.file.name));
        write_text_atomically(&design.source, &path)?;
    }
    let title = format!(
        "Trade-off sweep of {}: RMS error against RMS torque",
        plan.sweep.base.file.name
    );
    super::plot::write(&dir.join("pareto.svg"), report, &title)?;
    let json = serde_json::to_string_pretty(report).map_err(|e| SimError::Io {
        path: dir.join("results.json"),
        source: std::io::Error::other(e.to_string()),
    })?;
    write_text_atomically(&format!("{json}\n"), &dir.join("results.json"))?;
    write_text_atomically(&super::markdown::of(plan, report), &dir.join("report.md"))?;
    Ok(())
}

/// Fills a staging directory next to `dir` and renames it to `dir`.
fn write_exact(dir: &Path, fill: impl FnOnce(&Path) -> Result<(), SimError>) -> Result<PathBuf, SimError> {
    let occupied = |d: &Path| std::fs::read_dir(d).is_ok_and(|mut entries| entries.next().is_some());
    if occupied(dir) || dir.is_file() {
        return Err(SimError::OutputExists {
            path: dir.to_path_buf(),
        });
    }
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    std::fs::create_dir_all(&parent).map_err(io(&parent))?;
    let tmp = tempfile::Builder::new()
        .prefix(".incomplete-sweep-")
        .tempdir_in(&parent)
        .map_err(io(&parent))?;
    fill(tmp.path())?;
    std::fs::rename(tmp.path(), dir).map_err(|e| {
        if occupied(dir) {
            SimError::OutputExists {
                path: dir.to_path_buf(),
            }
        } else {
            SimError::Io {
                path: dir.to_path_buf(),
                source: e,
            }
        }
    })?;
    // The staging directory is now `dir`; keep it from being removed.
    let _ = tmp.keep();
    Ok(dir.to_path_buf())
}
