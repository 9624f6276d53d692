//! Campaigns split over processes or machines (Slurm job arrays, Kubernetes Indexed Jobs):
//! shard K of M runs the items (Monte Carlo draws, sweep variants) with global index
//! i ≡ K (mod M) and writes `shard-K-of-M.json`; the merge checks the shards (every index
//! exactly once, one configuration, one toolchain) and reduces them in index order, so the
//! result never depends on M.
//!
//! * [`shard`] — `--shard K/M | auto | auto/M`.
//! * [`file`] — the shard file and the merge checks.
//! * [`monte_carlo`] — the Monte Carlo campaign of the planar study.
//! * [`sweep`] — the trade-off sweep's variants.

pub mod file;
pub mod monte_carlo;
pub mod shard;
pub mod sweep;

use std::path::{Path, PathBuf};

use sha2::{Digest, Sha256};
use thiserror::Error;

use crate::SimError;

pub use file::{Campaign, MergedShards, SHARD_FORMAT, ShardFile, merge_shards};
pub use shard::ShardSpec;

/// The hash behind a campaign's configuration: a tag, then files (each with its length) and
/// values, as `sha256:<hex>` at the end.
pub(crate) struct ConfigurationHash(Sha256);

impl ConfigurationHash {
    /// A hash of the campaign `tag` (`ffsms-monte-carlo/1`, `ffsms-sweep/1`).
    pub(crate) fn new(tag: &str) -> Self {
        let mut hasher = Sha256::new();
        hasher.update(tag.as_bytes());
        hasher.update(b"\0");
        Self(hasher)
    }

    /// Adds the content of the file `path`.
    pub(crate) fn file(&mut self, path: &Path) -> Result<(), SimError> {
        let bytes = std::fs::read(path).map_err(crate::error::io(path))?;
        self.0.update((bytes.len() as u64).to_le_bytes());
        self.0.update(&bytes);
        Ok(())
    }

    /// Adds `text` (ended by a NUL, so that neighbours cannot run together).
    pub(crate) fn text(&mut self, text: &str) {
        self.0.update(text.as_bytes());
        self.0.update(b"\0");
    }

    /// Adds a count.
    pub(crate) fn count(&mut self, n: usize) {
        self.0.update((n as u64).to_le_bytes());
    }

    /// `sha256:<hex>`.
    pub(crate) fn finish(self) -> String {
        format!("sha256:{:x}", self.0.finalize())
    }
}

/// Why shards cannot be run or merged.
#[derive(Debug, Error)]
pub enum CampaignError {
    /// `--shard` is malformed or the job array's environment does not say the shard.
    #[error("--shard {text}: {reason}")]
    ShardSpec {
        /// The option's value.
        text: String,
        /// What is wrong.
        reason: String,
    },
    /// A file or directory cannot be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A shard file is not valid JSON of the shard format.
    #[error("{}:{line}:{col}: not a shard file: {message}", path.display())]
    Parse {
        /// The file.
        path: PathBuf,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        col: usize,
        /// What is wrong.
        message: String,
    },
    /// A shard file of another format version.
    #[error(
        "{}: shard format `{found}`, this build reads `{}`: run the shards and the merge with the same build",
        path.display(),
        file::SHARD_FORMAT
    )]
    Format {
        /// The file.
        path: PathBuf,
        /// Its format.
        found: String,
    },
    /// A shard file whose indices do not match its shard.
    #[error("{}: {reason}; the file is damaged: run this shard again", path.display())]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What does not match.
        reason: String,
    },
    /// No shard file in the directory.
    #[error(
        "{}: no shard files (shard-K-of-M.json) here: give the directory the shards wrote (their --out)",
        dir.display()
    )]
    NoShards {
        /// The directory.
        dir: PathBuf,
    },
    /// A shard file of another campaign.
    #[error("{}: a {found:?} shard, not a {expected:?} one: merge each campaign's directory on its own", path.display())]
    WrongCampaign {
        /// The file.
        path: PathBuf,
        /// Its campaign.
        found: Campaign,
        /// The campaign being merged.
        expected: Campaign,
    },
    /// Two shard files disagree on what they belong to.
    #[error(
        "the shards do not belong to one campaign: {} has {what} {first_value}, {} has {other_value}; \
         merge only shards of one run (same files, same build, same --monte-carlo and shard count)",
        first.display(),
        other.display()
    )]
    Mixed {
        /// What differs: configuration, toolchain or shard count.
        what: &'static str,
        /// The first shard file.
        first: PathBuf,
        /// Its value.
        first_value: String,
        /// The shard file that differs.
        other: PathBuf,
        /// Its value.
        other_value: String,
    },
    /// The same shard twice.
    #[error(
        "shard {shard} is there twice: {} and {}; remove one (they may come from different runs)",
        first.display(),
        second.display()
    )]
    Duplicate {
        /// The shard.
        shard: ShardSpec,
        /// One file.
        first: PathBuf,
        /// The other.
        second: PathBuf,
    },
    /// Shards are missing.
    #[error(
        "{}: {found} of {count} shards found; missing {list}: run them (or wait for them) before merging",
        dir.display(),
        count = missing.first().map_or(0, |s| s.count),
        list = missing.iter().map(|s| s.file_name()).collect::<Vec<_>>().join(", ")
    )]
    Missing {
        /// The directory.
        dir: PathBuf,
        /// The shards not found.
        missing: Vec<ShardSpec>,
        /// How many were found.
        found: usize,
    },
    /// The merge's checkout is not the configuration the shards ran.
    #[error(
        "the shards ran configuration {shards}, these files give {here}: {reason}; merge on a checkout with the \
         shards' scenario, designs and controller files"
    )]
    Stale {
        /// The shards' configuration hash.
        shards: String,
        /// This checkout's.
        here: String,
        /// What was compared.
        reason: &'static str,
    },
}
