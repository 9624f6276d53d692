//! The planar study's Monte Carlo as a campaign: shard K of M runs the draws with global index
//! i ≡ K (mod M) (each draw's seeds are the scenario's plus i, as in a single run), and shard 0
//! also the nominal runs; [`merge`] rebuilds the study a single `evaluate --monte-carlo N`
//! gives, with the same statistics bit for bit.

use std::path::{Path, PathBuf};

use formats::Toolchain;
use serde::{Deserialize, Serialize};

use super::{Campaign, CampaignError, ConfigurationHash, ShardFile, ShardSpec, merge_shards};
use crate::SimError;
use crate::metrics::Metrics;
use crate::monte_carlo::DrawMetrics;
use crate::run::{RunOptions, Setup};
use crate::study::{self, ControllerOutcome, Study, StudyController};

/// The per-shard part of a Monte Carlo shard file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MonteCarloContext {
    /// The scenario file as given on the command line.
    pub scenario: PathBuf,
    /// The controllers, in the scenario's order (the order of each draw's metrics).
    pub controllers: Vec<String>,
    /// Shard 0 only: the nominal run's metrics per controller, step times included (the
    /// only wall-clock figures of a campaign, measured once).
    pub nominal: Option<Vec<Metrics>>,
}

/// A Monte Carlo shard file: per draw, the metrics of every controller.
pub type MonteCarloShard = ShardFile<MonteCarloContext, Vec<DrawMetrics>>;

/// What one shard produced: its file's content and, on shard 0, the nominal study (whose
/// time series and plots it writes).
#[derive(Debug)]
pub struct ShardRun {
    /// The shard file's content.
    pub shard: MonteCarloShard,
    /// Shard 0's nominal study.
    pub nominal: Option<Study>,
}

/// `sha256:<hex>` of what a Monte Carlo campaign's results depend on: the scenario file and
/// the plant file it names, every controller's name, design hash and controller file, and the
/// number of draws.
pub fn configuration(
    setup: &Setup,
    controllers: &[StudyController],
    draws: usize,
) -> Result<String, SimError> {
    let mut hash = ConfigurationHash::new("ffsms-monte-carlo/1");
    let scenario = &setup.scenario;
    hash.file(&scenario.path)?;
    hash.file(&scenario.resolve(&scenario.file.plant))?;
    for c in controllers {
        hash.text(&c.name);
        hash.text(&c.design.hash()?);
        hash.file(&c.controller_path)?;
    }
    hash.count(draws);
    Ok(hash.finish())
}

/// Runs shard `spec` of a campaign of `draws` draws of every controller: the draws it owns, in
/// parallel, calling `progress` after each run, and on shard 0 then the nominal runs (one
/// after the other, so that their step times are not disturbed).
pub fn run_shard(
    setup: Setup,
    controllers: Vec<StudyController>,
    draws: usize,
    spec: ShardSpec,
    toolchain: &Toolchain,
    progress: &(dyn Fn() + Sync),
) -> Result<ShardRun, SimError> {
    let configuration = configuration(&setup, &controllers, draws)?;
    let indices = spec.indices(draws);
    let draw_numbers: Vec<u64> = indices.iter().map(|&i| i as u64).collect();
    let run = |c: usize, draw: u64| {
        let ctl = &controllers[c];
        let options = RunOptions {
            draw,
            ..RunOptions::default()
        };
        setup.run_metrics(&ctl.name, &ctl.file, &options)
    };
    let items = study::monte_carlo_draws(controllers.len(), &draw_numbers, &run, progress)?;
    let context = MonteCarloContext {
        scenario: setup.scenario.path.clone(),
        controllers: controllers.iter().map(|c| c.name.clone()).collect(),
        nominal: None,
    };
    let mut shard = ShardFile {
        format: super::SHARD_FORMAT.to_string(),
        campaign: Campaign::MonteCarlo,
        configuration,
        toolchain: toolchain.clone(),
        shard: spec,
        total: draws,
        indices,
        context,
        items,
    };
    let nominal = if spec.index == 0 {
        let study = study::run(setup, controllers, 0, &|| {})?;
        shard.context.nominal = Some(study.outcomes.iter().map(|o| o.metrics.clone()).collect());
        Some(study)
    } else {
        None
    };
    Ok(ShardRun { shard, nominal })
}

/// Merges the Monte Carlo shards in `dir` into the study a single run gives: checks them
/// ([`merge_shards`]), checks that `setup` and `controllers` (this checkout's scenario and
/// controller files) are the configuration they ran, takes the nominal metrics from shard 0
/// and reduces the draws in draw order. The outcomes carry no time series (shard 0 wrote
/// them into `dir`).
pub fn merge(dir: &Path, setup: Setup, controllers: Vec<StudyController>) -> Result<Study, SimError> {
    let merged = merge_shards::<MonteCarloContext, Vec<DrawMetrics>>(dir, Campaign::MonteCarlo)?;
    let first = merged.first();
    let here = configuration(&setup, &controllers, first.total)?;
    if here != first.configuration {
        return Err(CampaignError::Stale {
            shards: first.configuration.clone(),
            here,
            reason: "the scenario, the plant, the designs and the controller files are hashed",
        }
        .into());
    }
    let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
    let shard0 = &merged.shards[0].0;
    let nominal = first
        .context
        .nominal
        .clone()
        .filter(|n| n.len() == controllers.len() && first.context.controllers == names)
        .ok_or_else(|| CampaignError::Inconsistent {
            path: shard0.clone(),
            reason: format!(
                "shard 0 must hold the nominal metrics of the controllers {}",
                names.join(", ")
            ),
        })?;
    let per_draw = merged.into_items();
    if let Some(bad) = per_draw.iter().position(|d| d.len() != controllers.len()) {
        return Err(CampaignError::Inconsistent {
            path: dir.to_path_buf(),
            reason: format!(
                "draw {bad} has results for another number of controllers than {}",
                names.len()
            ),
        }
        .into());
    }
    let stats = study::monte_carlo_stats(controllers.len(), &per_draw);
    let outcomes = controllers
        .into_iter()
        .zip(nominal)
        .zip(stats)
        .map(|((controller, metrics), stats)| ControllerOutcome {
            kind: controller.file.controller.kind_name(),
            controller,
            record: None,
            metrics,
            monte_carlo: (!per_draw.is_empty()).then_some(stats),
        })
        .collect();
    Ok(Study { setup, outcomes })
}
