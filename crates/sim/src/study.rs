//! The trade-off study of Section IV over the scenario's designs: read every controller file
//! (which must be up to date with its design), simulate each controller on the scenario,
//! optionally over Monte Carlo draws.

use std::path::{Path, PathBuf};

use formats::cache::current_controller;
use formats::{ControllerFile, Design, Toolchain};
use rayon::prelude::*;
use serde::Serialize;

use crate::SimError;
use crate::complexity::Complexity;
use crate::metrics::Metrics;
use crate::monte_carlo::{DrawMetrics, MonteCarloStats};
use crate::record::Record;
use crate::run::{RunOptions, Setup};

/// A controller of the study, up to date with its design.
#[derive(Debug, Clone)]
pub struct StudyController {
    /// The design file's stem (`mbpd`, `mbpd_hinf`).
    pub name: String,
    /// The design file.
    pub design_path: PathBuf,
    /// The parsed design (the report describes its settings).
    pub design: Design,
    /// The controller file.
    pub controller_path: PathBuf,
    /// Whether it was synthesised for this study (set by the caller that brought it up to
    /// date).
    pub synthesised: bool,
    /// The controller file's content.
    pub file: ControllerFile,
    /// Design-complexity numbers.
    pub complexity: Complexity,
}

/// The controllers of the scenario's designs, read from `controllers_dir`. Each must be up to
/// date with its design for `toolchain` (same format, design hash and toolchain, see
/// [`formats::cache`]);
/// otherwise [`SimError::StaleController`] says why and how to bring it up to date
/// (`cargo xtask evaluate` synthesises stale controllers before it calls this).
pub fn controllers(
    setup: &Setup,
    controllers_dir: &Path,
    toolchain: &Toolchain,
) -> Result<Vec<StudyController>, SimError> {
    load_controllers(&setup.scenario.designs(), controllers_dir, toolchain)
}

/// The controllers of the design files `designs`, read from `controllers_dir`, each up to
/// date with its design for `toolchain` or [`SimError::StaleController`]; a controller's name
/// is its design file's stem. Shared by the planar and the spatial study.
pub fn load_controllers(
    designs: &[PathBuf],
    controllers_dir: &Path,
    toolchain: &Toolchain,
) -> Result<Vec<StudyController>, SimError> {
    designs
        .iter()
        .map(|design_path| {
            let design = Design::load(design_path)?;
            let (controller_path, found) = current_controller(&design, controllers_dir, toolchain)?;
            let file = found.map_err(|stale| SimError::StaleController {
                design: design_path.clone(),
                controller: controller_path.clone(),
                reason: stale.to_string(),
            })?;
            let name = design_path
                .file_stem()
                .map_or_else(|| design.file.name.clone(), |s| s.to_string_lossy().into_owned());
            Ok(StudyController {
                name,
                complexity: Complexity::of(&design, &file),
                design_path: design_path.clone(),
                design,
                controller_path,
                synthesised: false,
                file,
            })
        })
        .collect()
}

/// Monte Carlo over the draws `indices` (global draw numbers) of each of `controllers`
/// controllers, in parallel: `run(c, draw)` gives controller c's metrics on one draw;
/// `progress` is called after each. Returns, per draw in the order of `indices`, the metrics
/// of every controller.
pub(crate) fn monte_carlo_draws(
    controllers: usize,
    indices: &[u64],
    run: &(dyn Fn(usize, u64) -> Result<Metrics, SimError> + Sync),
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<Vec<DrawMetrics>>, SimError> {
    let jobs: Vec<(usize, u64)> = indices
        .iter()
        .flat_map(|&d| (0..controllers).map(move |c| (c, d)))
        .collect();
    let results: Vec<DrawMetrics> = jobs
        .par_iter()
        .map(|&(c, draw)| {
            let m = DrawMetrics::of(&run(c, draw)?);
            progress();
            Ok(m)
        })
        .collect::<Result<_, SimError>>()?;
    Ok(results.chunks(controllers.max(1)).map(<[_]>::to_vec).collect())
}

/// The statistics of each of `controllers` controllers over `draws` (per draw, per
/// controller), reduced in draw order.
pub fn monte_carlo_stats(controllers: usize, draws: &[Vec<DrawMetrics>]) -> Vec<MonteCarloStats> {
    (0..controllers)
        .map(|c| MonteCarloStats::of(&draws.iter().map(|d| d[c]).collect::<Vec<_>>()))
        .collect()
}

/// Monte Carlo over draws 0 … draws − 1 of each of `controllers` controllers, in parallel
/// ([`monte_carlo_draws`]), reduced to statistics per controller.
pub(crate) fn monte_carlo(
    controllers: usize,
    draws: usize,
    run: &(dyn Fn(usize, u64) -> Result<Metrics, SimError> + Sync),
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<MonteCarloStats>, SimError> {
    let indices: Vec<u64> = (0..draws as u64).collect();
    let per_draw = monte_carlo_draws(controllers, &indices, run, progress)?;
    Ok(monte_carlo_stats(controllers, &per_draw))
}

/// The outcome for one controller.
#[derive(Debug, Clone)]
pub struct ControllerOutcome {
    /// The controller.
    pub controller: StudyController,
    /// The law's kind (`kind_name` of the controller file).
    pub kind: &'static str,
    /// The scenario run (draw 0); `None` in a study merged from shards, whose time series
    /// shard 0 wrote.
    pub record: Option<Record>,
    /// Its metrics.
    pub metrics: Metrics,
    /// Monte Carlo statistics, when asked for.
    pub monte_carlo: Option<MonteCarloStats>,
}

/// The study's result.
#[derive(Debug, Clone)]
pub struct Study {
    /// The scenario and true plant.
    pub setup: Setup,
    /// One outcome per design, in the scenario's order.
    pub outcomes: Vec<ControllerOutcome>,
}

/// Summary numbers of one controller, the `controllers` entries of `evaluate --json`.
#[derive(Debug, Clone, Serialize)]
pub struct ControllerSummary {
    /// Design file stem.
    pub name: String,
    /// Law kind.
    pub kind: &'static str,
    /// RMS joint error over both joints (rad).
    pub rms_error_rad: f64,
    /// Maximum joint error (rad).
    pub max_error_rad: f64,
    /// RMS torque over both joints (N m).
    pub rms_torque_nm: f64,
    /// Peak torque (N m).
    pub peak_torque_nm: f64,
    /// Median `step` time (µs).
    pub step_time_us: f64,
    /// 99th percentile `step` time (µs).
    pub step_time_p99_us: f64,
    /// Torque roughness (N m per sample).
    pub roughness_nm: f64,
    /// Per-joint metrics and step times.
    pub metrics: Metrics,
    /// Synthesis time from the controller file (s).
    pub synthesis_time_s: f64,
    /// Whether this run synthesised the controller.
    pub synthesised: bool,
    /// Design complexity.
    pub complexity: Complexity,
    /// Monte Carlo statistics, when asked for.
    pub monte_carlo: Option<MonteCarloStats>,
}

impl ControllerOutcome {
    /// The summary of this outcome.
    pub fn summary(&self) -> ControllerSummary {
        let m = &self.metrics;
        ControllerSummary {
            name: self.controller.name.clone(),
            kind: self.kind,
            rms_error_rad: m.rms_error_rad,
            max_error_rad: m.max_error_rad,
            rms_torque_nm: m.rms_torque_nm,
            peak_torque_nm: m.peak_torque_nm,
            step_time_us: m.step_time_median_us,
            step_time_p99_us: m.step_time_p99_us,
            roughness_nm: m.roughness_nm,
            metrics: m.clone(),
            synthesis_time_s: self.controller.file.synthesis_time_s,
            synthesised: self.controller.synthesised,
            complexity: self.controller.complexity,
            monte_carlo: self.monte_carlo,
        }
    }
}

/// Runs the study: every controller on the scenario (draw 0, one after the other so that step
/// times are not disturbed), then, if `draws > 0`, every controller on draws 0 … draws−1 in
/// parallel, calling `progress` after each finished run.
pub fn run(
    setup: Setup,
    controllers: Vec<StudyController>,
    draws: usize,
    progress: &(dyn Fn() + Sync),
) -> Result<Study, SimError> {
    let mut outcomes = Vec::with_capacity(controllers.len());
    for c in controllers {
        let record = setup.run(&c.name, &c.file, &RunOptions::default())?;
        let metrics = Metrics::of(&record);
        outcomes.push(ControllerOutcome {
            controller: c,
            kind: record.kind,
            record: Some(record),
            metrics,
            monte_carlo: None,
        });
    }
    if draws > 0 {
        let run = |c: usize, draw: u64| {
            let ctl: &StudyController = &outcomes[c].controller;
            let options = RunOptions {
                draw,
                ..RunOptions::default()
            };
            setup.run_metrics(&ctl.name, &ctl.file, &options)
        };
        let stats = monte_carlo(outcomes.len(), draws, &run, progress)?;
        for (outcome, stats) in outcomes.iter_mut().zip(stats) {
            outcome.monte_carlo = Some(stats);
        }
    }
    Ok(Study { setup, outcomes })
}
