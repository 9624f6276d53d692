//! Which part of a campaign one process runs: shard K of M takes the items (Monte Carlo
//! draws, sweep variants) whose global index i has i ≡ K (mod M).

use std::fmt;

use super::CampaignError;

/// Shard `index` of `count` (0 ≤ index < count).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ShardSpec {
    /// K, from 0.
    pub index: usize,
    /// M ≥ 1.
    pub count: usize,
}

/// The environment variables `--shard auto` reads: Slurm job arrays and Kubernetes Indexed
/// Jobs.
pub const SLURM_TASK_ID: &str = "SLURM_ARRAY_TASK_ID";
/// The smallest task id of the Slurm array (`--array=1-8` starts at 1).
pub const SLURM_TASK_MIN: &str = "SLURM_ARRAY_TASK_MIN";
/// The number of tasks of the Slurm array.
pub const SLURM_TASK_COUNT: &str = "SLURM_ARRAY_TASK_COUNT";
/// The index of a Kubernetes Indexed Job's pod (0 … completions − 1).
pub const KUBERNETES_INDEX: &str = "JOB_COMPLETION_INDEX";

impl ShardSpec {
    /// The whole campaign in one process.
    pub const WHOLE: Self = Self { index: 0, count: 1 };

    /// Parses `K/M`, `auto` or `auto/M`. `auto` takes K = `SLURM_ARRAY_TASK_ID` −
    /// `SLURM_ARRAY_TASK_MIN` and M = `SLURM_ARRAY_TASK_COUNT` (a Slurm array), or
    /// K = `JOB_COMPLETION_INDEX` with M from `auto/M` (a Kubernetes Indexed Job, whose pods
    /// do not see the completion count); `env` looks a variable up.
    pub fn parse(text: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Self, CampaignError> {
        let bad = |reason: String| CampaignError::ShardSpec {
            text: text.to_string(),
            reason,
        };
        let (index, count) = text.split_once('/').map_or((text, None), |(k, m)| (k, Some(m)));
        let count = count
            .map(|m| {
                m.trim()
                    .parse::<usize>()
                    .map_err(|_| bad(format!("the shard count `{m}` is not a whole number")))
            })
            .transpose()?;
        let spec = if index.trim() == "auto" {
            Self::from_environment(count, env).map_err(bad)?
        } else {
            let index = index.trim().parse::<usize>().map_err(|_| {
                bad(format!(
                    "the shard index `{index}` is not a whole number or `auto`"
                ))
            })?;
            let count = count.ok_or_else(|| bad("give the shard as K/M, e.g. 0/4".into()))?;
            Self { index, count }
        };
        if spec.count == 0 {
            return Err(bad("the shard count must be at least 1".into()));
        }
        if spec.index >= spec.count {
            return Err(bad(format!(
                "shard index {} is not below the count {} (shards are numbered from 0)",
                spec.index, spec.count
            )));
        }
        Ok(spec)
    }

    fn from_environment(count: Option<usize>, env: &dyn Fn(&str) -> Option<String>) -> Result<Self, String> {
        let number = |name: &str| -> Result<Option<usize>, String> {
            env(name)
                .map(|v| {
                    v.trim()
                        .parse::<usize>()
                        .map_err(|_| format!("{name}={v} is not a whole number"))
                })
                .transpose()
        };
        if let Some(id) = number(SLURM_TASK_ID)? {
            let min = number(SLURM_TASK_MIN)?.unwrap_or(0);
            let index = id
                .checked_sub(min)
                .ok_or_else(|| format!("{SLURM_TASK_ID}={id} is below {SLURM_TASK_MIN}={min}"))?;
            let array_count = number(SLURM_TASK_COUNT)?;
            let count = match (array_count, count) {
                (Some(a), Some(m)) if a != m => {
                    return Err(format!(
                        "{SLURM_TASK_COUNT}={a} but the command gives {m} shards; drop `/{m}` or make them agree"
                    ));
                }
                (Some(a), _) => a,
                (None, Some(m)) => m,
                (None, None) => {
                    return Err(format!("{SLURM_TASK_COUNT} is not set; give the count as auto/M"));
                }
            };
            return Ok(Self { index, count });
        }
        if let Some(index) = number(KUBERNETES_INDEX)? {
            let count = count.ok_or_else(|| {
                format!(
                    "{KUBERNETES_INDEX}={index} is set but a Kubernetes pod does not see the number of \
                     completions: give it as auto/M"
                )
            })?;
            return Ok(Self { index, count });
        }
        Err(format!(
            "neither {SLURM_TASK_ID} (a Slurm job array) nor {KUBERNETES_INDEX} (a Kubernetes Indexed Job) \
             is set; outside a job array give the shard as K/M"
        ))
    }

    /// Whether global index `i` belongs to this shard.
    pub fn owns(&self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// The global indices among 0 … total − 1 this shard runs, in increasing order.
    pub fn indices(&self, total: usize) -> Vec<usize> {
        (self.index..total).step_by(self.count).collect()
    }

    /// The shard file's name, `shard-K-of-M.json`.
    pub fn file_name(&self) -> String {
        format!("shard-{}-of-{}.json", self.index, self.count)
    }
}

impl fmt::Display for ShardSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(vars: &'static [(&'static str, &'static str)]) -> impl Fn(&str) -> Option<String> {
        move |name| vars.iter().find(|(n, _)| *n == name).map(|(_, v)| v.to_string())
    }

    #[test]
    fn explicit_shards_parse_and_partition_the_indices() {
        let none = env(&[]);
        let shards: Vec<_> = (0..4)
            .map(|k| ShardSpec::parse(&format!("{k}/4"), &none).unwrap())
            .collect();
        let mut all: Vec<usize> = shards.iter().flat_map(|s| s.indices(10)).collect();
        all.sort_unstable();
        assert_eq!(all, (0..10).collect::<Vec<_>>());
        assert_eq!(shards[1].indices(10), vec![1, 5, 9]);
        assert!(shards[2].owns(6) && !shards[2].owns(7));
        assert_eq!(shards[3].file_name(), "shard-3-of-4.json");
    }

    #[test]
    fn bad_shards_say_why() {
        let none = env(&[]);
        for (text, needle) in [
            ("4/4", "not below the count 4"),
            ("1/0", "at least 1"),
            ("x/2", "`x` is not a whole number"),
            ("1", "K/M"),
            ("1/y", "`y`"),
            ("auto", "neither SLURM_ARRAY_TASK_ID"),
        ] {
            let e = ShardSpec::parse(text, &none).unwrap_err().to_string();
            assert!(e.contains(needle), "{text}: {e}");
        }
    }

    #[test]
    fn auto_reads_slurm_arrays_from_their_minimum() {
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            ShardSpec::parse("auto", &slurm).unwrap(),
            ShardSpec { index: 2, count: 4 }
        );
        assert_eq!(
            ShardSpec::parse("auto/4", &slurm).unwrap(),
            ShardSpec { index: 2, count: 4 }
        );
        let e = ShardSpec::parse("auto/3", &slurm).unwrap_err().to_string();
        assert!(
            e.contains("SLURM_ARRAY_TASK_COUNT=4 but the command gives 3"),
            "{e}"
        );
    }

    #[test]
    fn auto_reads_kubernetes_indexed_jobs_with_the_count_given() {
        let k8s = env(&[("JOB_COMPLETION_INDEX", "3")]);
        assert_eq!(
            ShardSpec::parse("auto/8", &k8s).unwrap(),
            ShardSpec { index: 3, count: 8 }
        );
        let e = ShardSpec::parse("auto", &k8s).unwrap_err().to_string();
        assert!(e.contains("auto/M"), "{e}");
        let past = env(&[("JOB_COMPLETION_INDEX", "8")]);
        assert!(ShardSpec::parse("auto/8", &past).is_err());
    }
}
