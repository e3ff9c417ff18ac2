//! Which samples a process runs: shard K of N takes samples `i` with `i % N == K - 1`
//! (round robin, so that every shard gets its share of the long runs and of each Sobol
//! block). The shard comes from `--shard K/N`, from a Slurm array task
//! (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_MIN`, `SLURM_ARRAY_TASK_COUNT`) or from a
//! Kubernetes Indexed Job (`JOB_COMPLETION_INDEX`, with `--shards N`).

use std::fmt;

use crate::ScenarioError;

/// Shard `index` (from 1) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// From 1.
    pub index: usize,
    /// Number of shards, >= 1.
    pub count: usize,
}

impl Shard {
    /// Shard `index` of `count`.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming `what` unless 1 <= index <= count.
    pub fn new(index: usize, count: usize, what: &str) -> Result<Self, ScenarioError> {
        if count == 0 || index == 0 || index > count {
            return Err(ScenarioError::Invalid {
                path: what.into(),
                message: format!("shard {index} of {count}: need 1 <= K <= N with N >= 1"),
            });
        }
        Ok(Self { index, count })
    }

    /// `K/N` as on the command line.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] for `--shard` that is not `K/N` with 1 <= K <= N.
    pub fn parse(text: &str) -> Result<Self, ScenarioError> {
        let bad = || ScenarioError::Invalid {
            path: "--shard".into(),
            message: format!("give K/N with whole numbers 1 <= K <= N (shard K of N), got `{text}`"),
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        Self::new(k, n, "--shard")
    }

    /// The shard the environment names, if any: a Slurm array task, or (with `shards`) a
    /// Kubernetes Indexed Job's completion index. `shards` given without an index in the
    /// environment is an error.
    ///
    /// # Errors
    /// [`ScenarioError::Invalid`] naming the variable that is not a whole number or out of range.
    pub fn from_env(
        shards: Option<usize>,
        var: &dyn Fn(&str) -> Option<String>,
    ) -> Result<Option<Self>, ScenarioError> {
        let number = |name: &str| -> Result<Option<usize>, ScenarioError> {
            var(name)
                .map(|v| {
                    v.trim().parse::<usize>().map_err(|_| ScenarioError::Invalid {
                        path: name.into(),
                        message: format!("must be a whole number >= 0, got `{v}`"),
                    })
                })
                .transpose()
        };
        if let Some(count) = shards {
            let Some(index) = number("JOB_COMPLETION_INDEX")? else {
                return Err(ScenarioError::Invalid {
                    path: "--shards".into(),
                    message: "takes the shard from JOB_COMPLETION_INDEX (a Kubernetes Indexed Job), which is not set; use --shard K/N elsewhere".into(),
                });
            };
            return Self::new(index + 1, count, "JOB_COMPLETION_INDEX").map(Some);
        }
        let Some(id) = number("SLURM_ARRAY_TASK_ID")? else { return Ok(None) };
        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
        let Some(count) = number("SLURM_ARRAY_TASK_COUNT")? else {
            return Err(ScenarioError::Invalid {
                path: "SLURM_ARRAY_TASK_COUNT".into(),
                message: "is not set beside SLURM_ARRAY_TASK_ID".into(),
            });
        };
        let Some(offset) = id.checked_sub(min) else {
            return Err(ScenarioError::Invalid {
                path: "SLURM_ARRAY_TASK_ID".into(),
                message: format!("{id} is below SLURM_ARRAY_TASK_MIN = {min}"),
            });
        };
        // Arrays with a step (--array=0-9:2) have gaps: their ids do not map onto 1..=count.
        Self::new(offset + 1, count, "SLURM_ARRAY_TASK_ID (less SLURM_ARRAY_TASK_MIN, plus 1)").map(Some)
    }

    /// Whether sample `sample` is this shard's.
    #[must_use]
    pub fn owns(&self, sample: usize) -> bool {
        sample % self.count == self.index - 1
    }

    /// This shard's samples among `runs`.
    pub fn samples(&self, runs: usize) -> impl Iterator<Item = usize> + use<> {
        (self.index - 1..runs).step_by(self.count)
    }

    /// `part-K-of-N.json`.
    #[must_use]
    pub fn file_name(&self) -> String {
        format!("part-{}-of-{}.json", self.index, self.count)
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}
