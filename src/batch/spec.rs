//! Batch specs (TOML): which scenarios, policies, depths and seeds to run, and
//! their expansion into an ordered job list. Seeds are shared across policies
//! and depths, so every cell meets identical situations.

use crate::planner::params::InteractionMode;
use crate::scenario::{self, Scenario, ScenarioError};
use crate::scenario::{PolicyKind, PolicyVariant};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A batch spec as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    /// Name of the batch (default: file stem).
    pub name: Option<String>,
    /// Scenario files, relative to the spec.
    pub scenarios: Vec<PathBuf>,
    /// Policies (default: each scenario's own).
    #[serde(default)]
    pub policies: Vec<PolicyKind>,
    /// Planner depths for `game-tree` (default: each scenario's own); other
    /// policies run once per seed, at the scenario's depth.
    #[serde(default)]
    pub depths: Vec<u32>,
    /// Planner interaction modes for `game-tree` (default: each scenario's own):
    /// `single`, `all-gaps`, `joint`.
    #[serde(default)]
    pub interactions: Vec<InteractionMode>,
    /// Number of seed sets (for confidence intervals across sets).
    pub seed_sets: u32,
    /// Episodes per seed set and cell.
    pub episodes_per_set: u32,
    /// First seed; episode `k` of set `j` has seed `base_seed + j · episodes_per_set + k`.
    #[serde(default = "default_base_seed")]
    pub base_seed: u64,
}

fn default_base_seed() -> u64 {
    1
}

/// One episode to run.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Job {
    /// Position in the spec's order.
    pub index: usize,
    /// Scenario file.
    pub scenario: PathBuf,
    /// Scenario name (as in rows).
    pub scenario_name: String,
    /// Policy, with the planner's interaction mode.
    pub policy: PolicyVariant,
    /// Planner depth.
    pub depth: u32,
    /// Seed set.
    pub seed_set: u32,
    /// Seed.
    pub seed: u64,
    /// Fingerprint of the job's configuration (`Scenario::fingerprint` of the
    /// scenario with the job's policy and depth).
    pub config: String,
}

/// What identifies a finished row: scenario, policy, depth, seed, configuration fingerprint.
pub type JobKey = (String, PolicyVariant, u32, u64, String);

impl Job {
    /// Its key.
    pub fn key(&self) -> JobKey {
        (
            self.scenario_name.clone(),
            self.policy,
            self.depth,
            self.seed,
            self.config.clone(),
        )
    }
}

/// The key of a finished row, to match against [`Job::key`].
pub fn row_key(row: &crate::report::row::EpisodeRow) -> JobKey {
    (
        row.scenario.clone(),
        row.variant(),
        row.depth,
        row.seed,
        row.config.clone(),
    )
}

/// The most episodes one spec may expand to (each job costs ~1 kB before it runs).
pub const MAX_JOBS: usize = 10_000_000;

/// A validated spec.
#[derive(Debug, Clone)]
pub struct BatchSpec {
    /// Name.
    pub name: String,
    /// Every job, in order.
    pub jobs: Vec<Job>,
    /// The scenarios it names, by file.
    pub scenarios: std::collections::BTreeMap<PathBuf, crate::scenario::Scenario>,
}

/// `K/N`: run the jobs whose index is `K − 1` modulo `N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: usize,
    /// Number of shards.
    pub n: usize,
}

/// A `--shard` that is not `K/N` with whole numbers 1 ≤ K ≤ N.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("expected K/N with whole numbers 1 ≤ K ≤ N, got {0:?}")]
pub struct ShardError(String);

impl std::str::FromStr for Shard {
    type Err = ShardError;
    fn from_str(s: &str) -> Result<Self, ShardError> {
        let bad = || ShardError(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        if n == 0 || k == 0 || k > n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl Shard {
    /// True when this shard runs job `index`.
    pub fn takes(&self, index: usize) -> bool {
        index % self.n == self.k - 1
    }
}

fn invalid(file: &Path, key: &str, expected: String) -> ScenarioError {
    ScenarioError::Invalid {
        file: file.to_path_buf(),
        key: key.to_string(),
        expected,
    }
}

/// Reads and validates a spec; every scenario it names is loaded and checked.
pub fn load(file: &Path) -> Result<BatchSpec, ScenarioError> {
    let text = crate::files::read_text(file).map_err(|source| ScenarioError::Unreadable {
        file: file.to_path_buf(),
        source,
    })?;
    let raw: RawSpec = scenario::parse_toml(file, &text)?;
    check_counts(file, &raw)?;
    let base = file.parent().unwrap_or(Path::new("."));
    let mut jobs = Vec::new();
    let mut scenarios = std::collections::BTreeMap::new();
    for path in &raw.scenarios {
        let path = base.join(path);
        let sc = scenario::load(&path)?;
        add_jobs(&raw, &path, &sc, &mut jobs)?;
        scenarios.insert(path, sc);
    }
    let name = raw.name.unwrap_or_else(|| {
        file.file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default()
    });
    Ok(BatchSpec { name, jobs, scenarios })
}

/// Non-empty lists and counts, depths 1–3, seeds within 64 bits, and at most
/// [`MAX_JOBS`] episodes — checked before anything is expanded.
fn check_counts(file: &Path, raw: &RawSpec) -> Result<(), ScenarioError> {
    if raw.scenarios.is_empty() {
        return Err(invalid(file, "scenarios", "expected at least one scenario file".into()));
    }
    if raw.seed_sets == 0 {
        return Err(invalid(file, "seed_sets", "expected at least 1".into()));
    }
    if raw.episodes_per_set == 0 {
        return Err(invalid(file, "episodes_per_set", "expected at least 1".into()));
    }
    if let Some(d) = raw.depths.iter().find(|d| !(1..=3).contains(*d)) {
        return Err(invalid(file, "depths", format!("expected depths 1, 2 or 3, got {d}")));
    }
    let per_cell = u64::from(raw.seed_sets) * u64::from(raw.episodes_per_set);
    if raw.base_seed.checked_add(per_cell - 1).is_none() {
        return Err(invalid(
            file,
            "base_seed",
            format!(
                "expected seeds up to base_seed + seed_sets × episodes_per_set − 1 to fit in 64 bits, got base_seed = {}",
                raw.base_seed
            ),
        ));
    }
    let cells = raw.scenarios.len().max(1) as u128
        * raw.policies.len().max(1) as u128
        * (raw.interactions.len().max(1) * raw.depths.len().max(1)) as u128;
    let episodes = cells * u128::from(per_cell);
    if episodes > MAX_JOBS as u128 {
        return Err(invalid(
            file,
            "episodes_per_set",
            format!(
                "expected at most {MAX_JOBS} episodes in a spec, got up to {episodes} ({cells} cell(s) × {} seed sets × {} episodes)",
                raw.seed_sets, raw.episodes_per_set
            ),
        ));
    }
    Ok(())
}

/// The jobs of scenario `sc` (file `path`): its policy variants × depths × seed sets × episodes.
fn add_jobs(raw: &RawSpec, path: &Path, sc: &Scenario, jobs: &mut Vec<Job>) -> Result<(), ScenarioError> {
    let policies = if raw.policies.is_empty() {
        vec![sc.policy]
    } else {
        raw.policies.clone()
    };
    let modes = if raw.interactions.is_empty() {
        vec![sc.planner.interaction]
    } else {
        raw.interactions.clone()
    };
    let variants = policies.iter().flat_map(|&p| {
        let modes = if p.is_planner() {
            &modes[..]
        } else {
            &[InteractionMode::Single][..]
        };
        modes.iter().map(move |&m| PolicyVariant::new(p, m))
    });
    for policy in variants {
        // Depth is the planner's: other policies run once, at the scenario's depth.
        let depths = if raw.depths.is_empty() || !policy.policy.is_planner() {
            vec![sc.depth]
        } else {
            raw.depths.clone()
        };
        for depth in depths {
            let config = sc.with_variant(policy, depth)?.fingerprint();
            for set in 0..raw.seed_sets {
                for k in 0..raw.episodes_per_set {
                    jobs.push(Job {
                        index: jobs.len(),
                        scenario: path.to_path_buf(),
                        scenario_name: sc.name.clone(),
                        policy,
                        depth,
                        seed_set: set,
                        seed: raw.base_seed + u64::from(set) * u64::from(raw.episodes_per_set) + u64::from(k),
                        config: config.clone(),
                    });
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_jobs() {
        let a: Shard = "1/3".parse().expect("shard");
        let b: Shard = "2/3".parse().expect("shard");
        let c: Shard = "3/3".parse().expect("shard");
        for i in 0..30 {
            assert_eq!([a, b, c].iter().filter(|s| s.takes(i)).count(), 1);
        }
        assert!("0/2".parse::<Shard>().is_err());
        assert!("3/2".parse::<Shard>().is_err());
        assert!("x".parse::<Shard>().is_err());
    }
}
