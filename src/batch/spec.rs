//! Batch specs (TOML): which scenarios, policies, depths and seeds to run, and
//! their expansion into an ordered job list. Seeds are shared across policies
//! and depths, so every cell meets identical situations.

use crate::planner::params::InteractionMode;
use crate::scenario::{self, Override, Scenario, ScenarioError};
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
    /// Axes along which every scenario is varied (`[[vary]]`); the cases are
    /// their product, each a cell of its own.
    #[serde(default)]
    pub vary: Vec<VaryAxis>,
}

/// One axis of `[[vary]]`: either one scenario `key` and its `values`, or
/// `values` that are tables of dotted keys, one per name in `names`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VaryAxis {
    /// The axis' name in case labels (default: the key's last part).
    pub label: Option<String>,
    /// The scenario key it sets (dotted, e.g. `traffic.speed_mps`).
    pub key: Option<String>,
    /// The values (of `key`), or tables of `"dotted.key" = value` overrides.
    pub values: Vec<toml::Value>,
    /// With tables: each case's name in labels.
    #[serde(default)]
    pub names: Vec<String>,
}

/// One case of the `[[vary]]` product: its label (`speed=1 regime=yield`) and overrides.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Case {
    /// `label=name` per axis, space-separated (empty without `[[vary]]`).
    pub label: String,
    /// The scenario keys it sets.
    pub overrides: Vec<Override>,
}

fn default_base_seed() -> u64 {
    1
}

/// One episode to run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Position in the spec's order.
    pub index: usize,
    /// Scenario file.
    pub scenario: PathBuf,
    /// Scenario name (as in rows).
    pub scenario_name: String,
    /// Its `[[vary]]` case label (empty without `[[vary]]`).
    #[serde(default)]
    pub case: String,
    /// The scenario keys its case sets.
    #[serde(default)]
    pub overrides: Vec<Override>,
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
    /// Where the worker writes this episode's SUMO FCD output (`batch
    /// --fcd-dir`); not part of the job's identity.
    #[serde(default)]
    pub fcd_output: Option<PathBuf>,
    /// The folder of warm-up states the episode loads from and saves to
    /// (`sumo::warmup_cache`); not part of the job's identity.
    #[serde(default)]
    pub warmup_cache: Option<PathBuf>,
}

/// What identifies a finished row: scenario, case, policy, depth, seed, configuration fingerprint.
pub type JobKey = (String, String, PolicyVariant, u32, u64, String);

impl Job {
    /// A file name for this episode's outputs: scenario, case, policy, depth
    /// and seed, with anything but letters, digits, '.', '-' and '=' made '_'.
    pub fn file_stem(&self) -> String {
        crate::report::row::episode_stem(&self.scenario_name, &self.case, self.policy, self.depth, self.seed)
    }

    /// The error row of this job, which gave none (`message`: why), from its
    /// scenario among `scenarios` (by file and case) when it is there.
    pub fn failed_row(
        &self,
        scenarios: &std::collections::BTreeMap<(PathBuf, String), crate::scenario::Scenario>,
        message: &str,
    ) -> crate::report::row::EpisodeRow {
        let mut row = match scenarios.get(&(self.scenario.clone(), self.case.clone())) {
            Some(sc) => crate::report::row::EpisodeRow::failed(sc, self.seed, message),
            None => crate::report::row::EpisodeRow {
                scenario: self.scenario_name.clone(),
                seed: self.seed,
                outcome: crate::episode::Outcome::Error,
                error: message.to_string(),
                ..crate::report::row::EpisodeRow::default()
            },
        };
        row.depth = self.depth;
        row.case = self.case.clone();
        row.set_variant(self.policy);
        row.config = self.config.clone();
        row.seed_set = self.seed_set.to_string();
        row
    }

    /// Its key.
    pub fn key(&self) -> JobKey {
        (
            self.scenario_name.clone(),
            self.case.clone(),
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
        row.case.clone(),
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
    /// The scenarios it names, by file and case label.
    pub scenarios: std::collections::BTreeMap<(PathBuf, String), crate::scenario::Scenario>,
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
    let cases = cases(file, &raw.vary)?;
    for path in &raw.scenarios {
        let path = base.join(path);
        for case in &cases {
            let sc = scenario::load_with(&path, &case.overrides).map_err(|e| match case.label.as_str() {
                "" => e,
                label => invalid(file, "vary", format!("case '{label}': {e}")),
            })?;
            add_jobs(&raw, &path, &sc, case, &mut jobs)?;
            scenarios.insert((path.clone(), case.label.clone()), sc);
        }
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
    let cases: u128 = raw.vary.iter().map(|a| a.values.len().max(1) as u128).product();
    let cells = cases
        * raw.scenarios.len().max(1) as u128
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
fn add_jobs(raw: &RawSpec, path: &Path, sc: &Scenario, case: &Case, jobs: &mut Vec<Job>) -> Result<(), ScenarioError> {
    let policies = if raw.policies.is_empty() {
        vec![sc.policy]
    } else {
        raw.policies.clone()
    };
    let modes = if raw.interactions.is_empty() {
        vec![sc.planner.ablation.interaction]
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
                        case: case.label.clone(),
                        overrides: case.overrides.clone(),
                        policy,
                        depth,
                        seed_set: set,
                        seed: raw.base_seed + u64::from(set) * u64::from(raw.episodes_per_set) + u64::from(k),
                        config: config.clone(),
                        fcd_output: None,
                        warmup_cache: None,
                    });
                }
            }
        }
    }
    Ok(())
}

/// The product of the `[[vary]]` axes, in order (the last axis varies fastest);
/// one empty case without axes.
fn cases(file: &Path, axes: &[VaryAxis]) -> Result<Vec<Case>, ScenarioError> {
    let mut out = vec![Case::default()];
    let mut axis_labels: Vec<String> = Vec::new();
    for (i, axis) in axes.iter().enumerate() {
        let key = |k: &str| format!("vary[{i}].{k}");
        let steps = axis_cases(axis).map_err(|(k, expected)| invalid(file, &key(k), expected))?;
        // Labels name the cells of reports and the rows of resumed batches: each must be one case's.
        let axis_label = steps[0].label.split('=').next().unwrap_or_default().to_string();
        if axis_labels.contains(&axis_label) {
            return Err(invalid(
                file,
                &key("label"),
                format!("expected a label no other axis has, got \"{axis_label}\" twice"),
            ));
        }
        axis_labels.push(axis_label);
        if let Some(twice) = steps
            .iter()
            .enumerate()
            .find_map(|(j, a)| steps[..j].iter().any(|b| b.label == a.label).then_some(&a.label))
        {
            let what = if axis.key.is_some() { "values" } else { "names" };
            return Err(invalid(
                file,
                &key(what),
                format!("expected each case once, got '{twice}' twice"),
            ));
        }
        out = out
            .iter()
            .flat_map(|c| {
                steps.iter().map(move |step| Case {
                    label: if c.label.is_empty() {
                        step.label.clone()
                    } else {
                        format!("{} {}", c.label, step.label)
                    },
                    overrides: c.overrides.iter().chain(&step.overrides).cloned().collect(),
                })
            })
            .collect();
    }
    Ok(out)
}

/// One axis' cases: `label=name` and the overrides of each; errors name the axis' key.
fn axis_cases(axis: &VaryAxis) -> Result<Vec<Case>, (&'static str, String)> {
    if axis.values.is_empty() {
        return Err(("values", "expected at least one value".into()));
    }
    let name_of = |v: &toml::Value| match v {
        toml::Value::String(s) => s.clone(),
        other => other.to_string(),
    };
    match &axis.key {
        Some(key) => {
            let label = axis
                .label
                .clone()
                .unwrap_or_else(|| key.rsplit('.').next().unwrap_or(key).to_string());
            Ok(axis
                .values
                .iter()
                .map(|v| Case {
                    label: format!("{label}={}", name_of(v)),
                    overrides: vec![(key.clone(), v.clone())],
                })
                .collect())
        }
        None => {
            let label = axis
                .label
                .clone()
                .ok_or(("label", "expected a label for an axis of override tables".to_string()))?;
            if axis.names.len() != axis.values.len() {
                return Err((
                    "names",
                    format!(
                        "expected one name per value ({}), got {}",
                        axis.values.len(),
                        axis.names.len()
                    ),
                ));
            }
            axis.values
                .iter()
                .zip(&axis.names)
                .map(|(v, name)| {
                    let table = v.as_table().ok_or((
                        "values",
                        format!("expected tables of \"dotted.key\" = value without `key`, got {v}"),
                    ))?;
                    Ok(Case {
                        label: format!("{label}={name}"),
                        overrides: table.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
                    })
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vary_axes_expand_to_their_product_in_order() {
        let axes: Vec<VaryAxis> = toml::from_str::<toml::Table>(
            r#"
            [[vary]]
            key = "traffic.speed_mps"
            values = [1.0, 2.0]
            [[vary]]
            label = "regime"
            names = ["paper", "none"]
            values = [{}, { "threshold.reaction_min_m" = 3.7, "threshold.reaction_max_m" = 3.7 }]
            "#,
        )
        .ok()
        .and_then(|t| t.get("vary").cloned())
        .and_then(|v| v.try_into().ok())
        .expect("axes parse");
        let product = cases(Path::new("s.toml"), &axes).expect("cases");
        let labels: Vec<&str> = product.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "speed_mps=1.0 regime=paper",
                "speed_mps=1.0 regime=none",
                "speed_mps=2.0 regime=paper",
                "speed_mps=2.0 regime=none"
            ]
        );
        assert_eq!(product[1].overrides.len(), 3);
        assert_eq!(
            product[1].overrides[0],
            ("traffic.speed_mps".to_string(), toml::Value::Float(1.0))
        );
        assert_eq!(cases(Path::new("s.toml"), &[]).expect("none"), vec![Case::default()]);
    }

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
