//! The trade-off sweep as a campaign: shard K of M evaluates the variants k ≡ K (mod M) and
//! writes their design and controller files beside its shard file; shard 0 also evaluates the
//! base design. [`merge`] rebuilds the report a single `sweep` writes from the shards' results
//! in k order.

use std::path::{Path, PathBuf};

use formats::Toolchain;
use serde::{Deserialize, Serialize};

use super::{Campaign, CampaignError, ConfigurationHash, ShardFile, ShardSpec, merge_shards};
use crate::SimError;
use crate::sweep::{SweepPlan, SweepReport, Synthesize, VariantResult, VariantRun};

/// The per-shard part of a sweep shard file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepContext {
    /// The sweep file as given on the command line.
    pub sweep: PathBuf,
    /// Shard 0 only: the base design's result.
    pub base: Option<VariantResult>,
}

/// A sweep shard file: per variant k of the shard, its result.
pub type SweepShard = ShardFile<SweepContext, VariantResult>;

/// `sha256:<hex>` of what a sweep's results depend on: the sweep file, the base design's hash
/// (its text and the files it names), the scenario file and the plant file it names, and the
/// number of variants.
pub fn configuration(plan: &SweepPlan) -> Result<String, SimError> {
    let mut hash = ConfigurationHash::new("ffsms-sweep/1");
    hash.file(&plan.sweep.path)?;
    hash.text(&plan.sweep.base.hash()?);
    let scenario = &plan.setup.scenario;
    hash.file(&scenario.path)?;
    hash.file(&scenario.resolve(&scenario.file.plant))?;
    hash.count(plan.sweep.len());
    Ok(hash.finish())
}

/// Runs shard `spec` of the sweep `plan`: its variants (in parallel when `parallel`), calling
/// `progress` after each, and on shard 0 the base design first. Returns the shard file's
/// content and the runs, whose design and controller files the caller writes.
pub fn run_shard(
    plan: &SweepPlan,
    spec: ShardSpec,
    synthesize: &Synthesize<'_>,
    parallel: bool,
    toolchain: &Toolchain,
    progress: &(dyn Fn() + Sync),
) -> Result<(SweepShard, Vec<VariantRun>), SimError> {
    let configuration = configuration(plan)?;
    let base = (spec.index == 0).then(|| {
        let base = crate::sweep::evaluate_base(plan, synthesize).result;
        progress();
        base
    });
    let indices = spec.indices(plan.sweep.len());
    let runs = crate::sweep::evaluate_variants(plan, &indices, synthesize, parallel, progress)?;
    let shard = ShardFile {
        format: super::SHARD_FORMAT.to_string(),
        campaign: Campaign::Sweep,
        configuration,
        toolchain: toolchain.clone(),
        shard: spec,
        total: plan.sweep.len(),
        indices,
        context: SweepContext {
            sweep: plan.sweep.path.clone(),
            base,
        },
        items: runs.iter().map(|r| r.result.clone()).collect(),
    };
    Ok((shard, runs))
}

/// Merges the sweep shards in `dir` into the report a single run gives: checks them
/// ([`merge_shards`]) and that `plan` (this checkout's sweep, design and scenario files) is
/// the configuration they ran, takes the base design's result from shard 0 and the variants'
/// in k order.
pub fn merge(dir: &Path, plan: &SweepPlan) -> Result<SweepReport, SimError> {
    let merged = merge_shards::<SweepContext, VariantResult>(dir, Campaign::Sweep)?;
    let first = merged.first();
    let here = configuration(plan)?;
    if here != first.configuration {
        return Err(CampaignError::Stale {
            shards: first.configuration.clone(),
            here,
            reason: "the sweep file, the base design with its files, the scenario and the plant are hashed",
        }
        .into());
    }
    let base = first
        .context
        .base
        .clone()
        .ok_or_else(|| CampaignError::Inconsistent {
            path: merged.shards[0].0.clone(),
            reason: "shard 0 must hold the base design's result".into(),
        })?;
    let parameters = plan
        .sweep
        .file
        .parameters
        .iter()
        .map(|p| p.path.clone())
        .collect();
    crate::sweep::report(parameters, base, merged.into_items())
}
