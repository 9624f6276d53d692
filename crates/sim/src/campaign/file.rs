//! The shard file `shard-K-of-M.json`: what one shard of a campaign ran and measured, and the
//! checks that the shards of a directory make up one whole campaign.

use std::collections::BTreeMap;
use std::io::Write;
use std::path::{Path, PathBuf};

use formats::Toolchain;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use super::{CampaignError, ShardSpec};

/// The `format` of every shard file this version writes.
pub const SHARD_FORMAT: &str = "ffsms-shard/1";

/// What a campaign runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Campaign {
    /// `evaluate --monte-carlo N`: the items are the draws.
    MonteCarlo,
    /// `sweep SWEEP.ron`: the items are the variants.
    Sweep,
}

impl Campaign {
    /// The command that runs it.
    pub fn command(self) -> &'static str {
        match self {
            Self::MonteCarlo => "evaluate --monte-carlo N --shard K/M",
            Self::Sweep => "sweep SWEEP.ron --shard K/M",
        }
    }
}

/// One shard's file: the campaign's identity, which items this shard ran, and per item what it
/// measured (`items[j]` belongs to global index `indices[j]`). Wall-clock figures stay out
/// of the items: they are not reproducible, and the merged statistics must be.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardFile<C, T> {
    /// [`SHARD_FORMAT`].
    pub format: String,
    /// What the campaign runs.
    pub campaign: Campaign,
    /// `sha256:<hex>` of everything the results depend on (the files read, the item count).
    pub configuration: String,
    /// The build that ran it.
    pub toolchain: Toolchain,
    /// Which shard this is.
    pub shard: ShardSpec,
    /// The campaign's number of items (over all shards).
    pub total: usize,
    /// The global indices this shard ran, increasing.
    pub indices: Vec<usize>,
    /// Per-shard data of the campaign (e.g. shard 0's nominal run).
    pub context: C,
    /// What each item measured, in the order of `indices`.
    pub items: Vec<T>,
}

impl<C: Serialize, T: Serialize> ShardFile<C, T> {
    /// Writes the file as `dir/shard-K-of-M.json` (created with its directory; replaced
    /// atomically when present, so a re-run task overwrites its own shard) and returns the
    /// path. Floats are written so that they read back exactly.
    pub fn write(&self, dir: &Path) -> Result<PathBuf, CampaignError> {
        let io = |path: &Path| {
            let path = path.to_path_buf();
            move |source| CampaignError::Io { path, source }
        };
        std::fs::create_dir_all(dir).map_err(io(dir))?;
        let path = dir.join(self.shard.file_name());
        let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(io(dir))?;
        serde_json::to_writer_pretty(&mut tmp, self).map_err(|e| CampaignError::Io {
            path: path.clone(),
            source: e.into(),
        })?;
        tmp.write_all(b"\n").map_err(io(&path))?;
        tmp.persist(&path).map_err(|e| CampaignError::Io {
            path: path.clone(),
            source: e.error,
        })?;
        Ok(path)
    }
}

/// The shards of one campaign read from a directory and checked: one configuration, one
/// toolchain, one shard count, every index exactly once.
#[derive(Debug, Clone)]
pub struct MergedShards<C, T> {
    /// The shard files by shard index, with their paths.
    pub shards: Vec<(PathBuf, ShardFile<C, T>)>,
}

impl<C, T> MergedShards<C, T> {
    /// Shard 0 (it exists once the check has passed).
    pub fn first(&self) -> &ShardFile<C, T> {
        &self.shards[0].1
    }

    /// Every item in global index order, 0 … total − 1.
    pub fn into_items(self) -> Vec<T> {
        let total = self.shards.first().map_or(0, |(_, s)| s.total);
        let mut slots: Vec<Option<T>> = (0..total).map(|_| None).collect();
        for (_, shard) in self.shards {
            for (i, item) in shard.indices.into_iter().zip(shard.items) {
                slots[i] = Some(item);
            }
        }
        slots.into_iter().flatten().collect()
    }
}

/// Reads one shard file and checks that its indices are its shard's.
pub fn read_shard<C: DeserializeOwned, T: DeserializeOwned>(
    path: &Path,
) -> Result<ShardFile<C, T>, CampaignError> {
    let text = std::fs::read_to_string(path).map_err(|source| CampaignError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let format = serde_json::from_str::<serde_json::Value>(&text)
        .ok()
        .and_then(|v| v.get("format").and_then(|f| f.as_str()).map(str::to_string));
    if let Some(format) = format.filter(|f| f != SHARD_FORMAT) {
        return Err(CampaignError::Format {
            path: path.to_path_buf(),
            found: format,
        });
    }
    let shard: ShardFile<C, T> = serde_json::from_str(&text).map_err(|e| CampaignError::Parse {
        path: path.to_path_buf(),
        line: e.line(),
        col: e.column(),
        message: e.to_string(),
    })?;
    if shard.indices.len() != shard.items.len() || shard.indices != shard.shard.indices(shard.total) {
        return Err(CampaignError::Inconsistent {
            path: path.to_path_buf(),
            reason: format!(
                "it claims shard {} of {} items but lists {} indices and {} results (shard {} of {} items \
                 runs {} of them)",
                shard.shard,
                shard.total,
                shard.indices.len(),
                shard.items.len(),
                shard.shard,
                shard.total,
                shard.shard.indices(shard.total).len()
            ),
        });
    }
    Ok(shard)
}

/// The shard files `shard-*.json` of `dir`.
fn shard_paths(dir: &Path) -> Result<Vec<PathBuf>, CampaignError> {
    let io = |source| CampaignError::Io {
        path: dir.to_path_buf(),
        source,
    };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        let name = path.file_name().and_then(|n| n.to_str()).unwrap_or_default();
        if name.starts_with("shard-") && name.ends_with(".json") {
            paths.push(path);
        }
    }
    paths.sort();
    Ok(paths)
}

/// The first shard file of `dir` by name (to learn the campaign's scenario before the
/// merge), or [`CampaignError::NoShards`].
pub fn first_shard_path(dir: &Path) -> Result<PathBuf, CampaignError> {
    shard_paths(dir)?
        .into_iter()
        .next()
        .ok_or_else(|| CampaignError::NoShards {
            dir: dir.to_path_buf(),
        })
}

/// The campaign a shard file belongs to (read before its content's type is known).
pub fn campaign_of(path: &Path) -> Result<Campaign, CampaignError> {
    #[derive(Deserialize)]
    struct Head {
        campaign: Campaign,
    }
    let text = std::fs::read_to_string(path).map_err(|source| CampaignError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str::<Head>(&text)
        .map(|h| h.campaign)
        .map_err(|e| CampaignError::Parse {
            path: path.to_path_buf(),
            line: e.line(),
            col: e.column(),
            message: e.to_string(),
        })
}

/// Reads every shard file of `dir` and checks that they are the shards of one `campaign`:
/// the same configuration, toolchain, item count and shard count, and every index
/// 0 … total − 1 exactly once.
pub fn merge_shards<C: DeserializeOwned, T: DeserializeOwned>(
    dir: &Path,
    campaign: Campaign,
) -> Result<MergedShards<C, T>, CampaignError> {
    let paths = shard_paths(dir)?;
    if paths.is_empty() {
        return Err(CampaignError::NoShards {
            dir: dir.to_path_buf(),
        });
    }
    let mut shards = Vec::with_capacity(paths.len());
    for path in paths {
        let shard: ShardFile<C, T> = read_shard(&path)?;
        shards.push((path, shard));
    }
    let (first_path, first) = &shards[0];
    for (path, shard) in &shards {
        if shard.campaign != campaign {
            return Err(CampaignError::WrongCampaign {
                path: path.clone(),
                found: shard.campaign,
                expected: campaign,
            });
        }
        let mixed = |what: &'static str, a: String, b: String| CampaignError::Mixed {
            what,
            first: first_path.clone(),
            first_value: a,
            other: path.clone(),
            other_value: b,
        };
        if shard.configuration != first.configuration || shard.total != first.total {
            return Err(mixed(
                "configuration",
                format!("{} ({} items)", first.configuration, first.total),
                format!("{} ({} items)", shard.configuration, shard.total),
            ));
        }
        if shard.toolchain != first.toolchain {
            return Err(mixed(
                "toolchain",
                format!("{:?}", first.toolchain),
                format!("{:?}", shard.toolchain),
            ));
        }
        if shard.shard.count != first.shard.count {
            return Err(mixed(
                "shard count",
                first.shard.count.to_string(),
                shard.shard.count.to_string(),
            ));
        }
    }
    let mut owner: BTreeMap<usize, &Path> = BTreeMap::new();
    for (path, shard) in &shards {
        if let Some(previous) = owner.insert(shard.shard.index, path) {
            return Err(CampaignError::Duplicate {
                shard: shard.shard,
                first: previous.to_path_buf(),
                second: path.clone(),
            });
        }
    }
    let count = first.shard.count;
    let missing: Vec<ShardSpec> = (0..count)
        .filter(|k| !owner.contains_key(k))
        .map(|index| ShardSpec { index, count })
        .collect();
    if !missing.is_empty() {
        return Err(CampaignError::Missing {
            dir: dir.to_path_buf(),
            missing,
            found: shards.len(),
        });
    }
    shards.sort_by_key(|(_, s)| s.shard.index);
    Ok(MergedShards { shards })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shard(index: usize, count: usize, total: usize, configuration: &str) -> ShardFile<(), f64> {
        let spec = ShardSpec { index, count };
        let indices = spec.indices(total);
        ShardFile {
            format: SHARD_FORMAT.into(),
            campaign: Campaign::MonteCarlo,
            configuration: configuration.into(),
            toolchain: Toolchain::new("abc", "rustc 1"),
            shard: spec,
            total,
            items: indices.iter().map(|&i| (i as f64).sqrt() / 3.0).collect(),
            indices,
            context: (),
        }
    }

    fn merge(dir: &Path) -> Result<MergedShards<(), f64>, CampaignError> {
        merge_shards(dir, Campaign::MonteCarlo)
    }

    #[test]
    fn shards_merge_in_index_order_with_exact_floats() {
        let dir = tempfile::tempdir().unwrap();
        for k in [2, 0, 3, 1] {
            shard(k, 4, 10, "sha256:a").write(dir.path()).unwrap();
        }
        let items = merge(dir.path()).unwrap().into_items();
        let expected: Vec<f64> = (0..10).map(|i| (i as f64).sqrt() / 3.0).collect();
        assert_eq!(
            items.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            expected.iter().map(|v| v.to_bits()).collect::<Vec<_>>()
        );
    }

    #[test]
    fn more_shards_than_items_leave_empty_shards_that_still_count() {
        let dir = tempfile::tempdir().unwrap();
        for k in 0..3 {
            shard(k, 3, 2, "sha256:a").write(dir.path()).unwrap();
        }
        assert_eq!(merge(dir.path()).unwrap().into_items().len(), 2);
    }

    #[test]
    fn a_missing_shard_is_named() {
        let dir = tempfile::tempdir().unwrap();
        for k in [0, 1, 3] {
            shard(k, 4, 10, "sha256:a").write(dir.path()).unwrap();
        }
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(
            e.contains("3 of 4 shards found; missing shard-2-of-4.json"),
            "{e}"
        );
    }

    #[test]
    fn a_duplicated_shard_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        for k in 0..2 {
            shard(k, 2, 5, "sha256:a").write(dir.path()).unwrap();
        }
        std::fs::copy(
            dir.path().join("shard-1-of-2.json"),
            dir.path().join("shard-1-of-2-copy.json"),
        )
        .unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(e.contains("shard 1/2 is there twice"), "{e}");
    }

    type Change = Box<dyn Fn(&mut ShardFile<(), f64>)>;

    #[test]
    fn mixed_configurations_toolchains_and_counts_are_refused() {
        let cases: [(&str, Change); 3] = [
            (
                "configuration sha256:a",
                Box::new(|s| s.configuration = "sha256:b".into()),
            ),
            (
                "toolchain",
                Box::new(|s| s.toolchain = Toolchain::new("def", "rustc 1")),
            ),
            ("configuration", Box::new(|s| *s = shard(1, 2, 6, "sha256:a"))),
        ];
        for (needle, change) in cases {
            let dir = tempfile::tempdir().unwrap();
            shard(0, 2, 5, "sha256:a").write(dir.path()).unwrap();
            let mut other = shard(1, 2, 5, "sha256:a");
            change(&mut other);
            other.write(dir.path()).unwrap();
            let e = merge(dir.path()).unwrap_err().to_string();
            assert!(
                e.contains("do not belong to one campaign") && e.contains(needle),
                "{e}"
            );
        }
        let dir = tempfile::tempdir().unwrap();
        shard(0, 2, 5, "sha256:a").write(dir.path()).unwrap();
        shard(1, 3, 5, "sha256:a").write(dir.path()).unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(e.contains("shard count 2") && e.contains("has 3"), "{e}");
    }

    #[test]
    fn damaged_empty_and_foreign_directories_say_what_is_wrong() {
        let dir = tempfile::tempdir().unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(e.contains("no shard files"), "{e}");
        let mut damaged = shard(0, 1, 3, "sha256:a");
        damaged.items.pop();
        damaged.write(dir.path()).unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(e.contains("damaged"), "{e}");
        std::fs::write(
            dir.path().join("shard-0-of-1.json"),
            "{\"format\": \"ffsms-shard/1\", \"campaign\": 3}",
        )
        .unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(
            e.contains("shard-0-of-1.json:1:") && e.contains("not a shard file"),
            "{e}"
        );
        let mut sweep = shard(0, 1, 3, "sha256:a");
        sweep.campaign = Campaign::Sweep;
        sweep.write(dir.path()).unwrap();
        let e = merge(dir.path()).unwrap_err().to_string();
        assert!(e.contains("a Sweep shard, not a MonteCarlo one"), "{e}");
    }
}
