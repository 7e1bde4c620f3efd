//! Aggregates episode rows into cells (scenario × policy × depth) and the
//! paired change of mean merge time between two depths (or policies) with a
//! 95 % confidence interval across seed sets. Pure arithmetic on rows.

use super::row::EpisodeRow;
use crate::episode::Outcome;
use crate::scenario::PolicyVariant;
use std::collections::BTreeMap;

/// A cell of the report.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Cell {
    /// Scenario name, with its `[[vary]]` case ([`EpisodeRow::cell_name`]).
    pub scenario: String,
    /// Configured mean gap of the built-in queue, m (`None` with SUMO's own demand).
    pub gap_mean_m: Option<f64>,
    /// Policy (with the planner's interaction mode).
    pub policy: PolicyVariant,
    /// Depth.
    pub depth: u32,
    /// Episodes.
    pub episodes: usize,
    /// Merged episodes.
    pub merged: usize,
    /// Timeouts.
    pub timeouts: usize,
    /// Collisions.
    pub collisions: usize,
    /// Episodes in which the ego left the road.
    pub off_road: usize,
    /// Errors.
    pub errors: usize,
    /// Mean merge time of the merged episodes, s.
    pub mean_merge_s: Option<f64>,
    /// Their standard deviation, s.
    pub sd_merge_s: Option<f64>,
    /// Mean of the episodes' minimum distances, m.
    pub mean_min_distance_m: Option<f64>,
    /// Merge times, s.
    pub merge_times_s: Vec<f64>,
    /// Each per-episode metric ([`EpisodeRow::metrics`]): its name and the
    /// episodes' values where measured.
    pub metrics: Vec<(&'static str, Vec<f64>)>,
}

/// Mean, 5th and 95th percentile of `v` (`None` when empty).
pub fn spread(v: &[f64]) -> Option<(f64, f64, f64)> {
    let m = mean(v)?;
    let s = ascending(v);
    Some((m, crate::stats::quantile(&s, 0.05), crate::stats::quantile(&s, 0.95)))
}

impl Cell {
    /// The episodes' values of the per-episode metric `name` (empty when none measured it).
    pub fn metric(&self, name: &str) -> &[f64] {
        self.metrics
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(&[][..], |(_, v)| v.as_slice())
    }

    /// Merged / episodes.
    pub fn success_rate(&self) -> f64 {
        if self.episodes == 0 {
            0.0
        } else {
            self.merged as f64 / self.episodes as f64
        }
    }
}

/// Identifies a cell: (scenario, policy, depth).
pub type CellKey = (String, PolicyVariant, u32);

/// `v` in ascending order: sums over it do not depend on the order of the
/// rows (a batch's shards, its workers), so neither do the report's figures.
fn ascending(v: &[f64]) -> Vec<f64> {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    s
}

/// Mean of `v`, the same for every order of its values (`None` when empty).
pub(super) fn mean(v: &[f64]) -> Option<f64> {
    let s = ascending(v);
    (!s.is_empty()).then(|| s.iter().sum::<f64>() / s.len() as f64)
}

fn sd(v: &[f64]) -> Option<f64> {
    let m = mean(v)?;
    let s = ascending(v);
    (s.len() > 1).then(|| (s.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (s.len() - 1) as f64).sqrt())
}

/// Rows with duplicate (scenario, policy, depth, seed) removed, the first kept.
pub fn dedup(rows: Vec<EpisodeRow>) -> Vec<EpisodeRow> {
    let mut seen = std::collections::BTreeSet::new();
    rows.into_iter()
        .filter(|r| seen.insert((r.cell_name(), r.variant(), r.depth, r.seed)))
        .collect()
}

/// The cells of `rows`, ordered by (gap, scenario, policy, depth).
pub fn cells(rows: &[EpisodeRow]) -> Vec<Cell> {
    let mut by: BTreeMap<CellKey, Vec<&EpisodeRow>> = BTreeMap::new();
    for r in rows {
        by.entry((r.cell_name(), r.variant(), r.depth)).or_default().push(r);
    }
    let mut out: Vec<Cell> = by
        .into_iter()
        .map(|((scenario, policy, depth), rs)| {
            let times: Vec<f64> = rs
                .iter()
                .filter(|r| r.outcome == Outcome::Merged)
                .filter_map(|r| r.merge_time_s)
                .collect();
            let dists: Vec<f64> = rs.iter().filter_map(|r| r.min_distance_m).collect();
            let count = |o: Outcome| rs.iter().filter(|r| r.outcome == o).count();
            let metrics = EpisodeRow::default()
                .metrics()
                .iter()
                .enumerate()
                .map(|(k, (name, _))| (*name, rs.iter().filter_map(|r| r.metrics()[k].1).collect()))
                .collect();
            Cell {
                gap_mean_m: rs[0].gap_mean_m,
                scenario,
                policy,
                depth,
                episodes: rs.len(),
                merged: count(Outcome::Merged),
                timeouts: count(Outcome::Timeout),
                collisions: count(Outcome::Collision),
                off_road: count(Outcome::OffRoad),
                errors: count(Outcome::Error),
                mean_merge_s: mean(&times),
                sd_merge_s: sd(&times),
                mean_min_distance_m: mean(&dists),
                merge_times_s: times,
                metrics,
            }
        })
        .collect();
    out.sort_by(|a, b| {
        gap_order(a.gap_mean_m, b.gap_mean_m)
            .then(a.scenario.cmp(&b.scenario))
            .then(a.policy.cmp(&b.policy))
            .then(a.depth.cmp(&b.depth))
    });
    out
}

/// Cells without a queue gap (SUMO's own demand) first, then by gap.
fn gap_order(a: Option<f64>, b: Option<f64>) -> std::cmp::Ordering {
    match (a, b) {
        (Some(a), Some(b)) => a.total_cmp(&b),
        _ => a.is_some().cmp(&b.is_some()),
    }
}

/// Two-sided 97.5 % quantile of Student's t with `df` degrees of freedom.
pub fn t_975(df: usize) -> f64 {
    const TABLE: [f64; 30] = [
        12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
        2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
    ];
    match df {
        0 => f64::NAN,
        1..=30 => TABLE[df - 1],
        _ => 1.96,
    }
}

/// Mean and 95 % CI half-width of `values` (half-width `None` with fewer than two).
pub fn mean_ci95(values: &[f64]) -> Option<(f64, Option<f64>)> {
    let m = mean(values)?;
    let half = sd(values).map(|s| t_975(values.len() - 1) * s / (values.len() as f64).sqrt());
    Some((m, half))
}

/// The paired change of mean merge time from cell `a` to cell `b` of one
/// scenario: per seed set, the mean over seeds merged in both of `b − a`;
/// then the mean over seed sets and its 95 % CI.
#[derive(Debug, Clone, PartialEq)]
pub struct PairedChange {
    /// Scenario.
    pub scenario: String,
    /// Mean gap of the built-in queue, m (`None` with SUMO's own demand).
    pub gap_mean_m: Option<f64>,
    /// From (policy, depth).
    pub from: (PolicyVariant, u32),
    /// To (policy, depth).
    pub to: (PolicyVariant, u32),
    /// Seed sets that contributed.
    pub seed_sets: usize,
    /// Episode pairs that contributed.
    pub pairs: usize,
    /// Mean change, s (negative: `to` is faster).
    pub mean_s: f64,
    /// 95 % CI half-width, s.
    pub ci95_s: Option<f64>,
}

/// The paired change between (policy, depth) `from` and `to` in `scenario`.
pub fn paired_change(
    rows: &[EpisodeRow],
    scenario: &str,
    from: (PolicyVariant, u32),
    to: (PolicyVariant, u32),
) -> Option<PairedChange> {
    let pick = |(policy, depth): (PolicyVariant, u32)| -> BTreeMap<u64, (&EpisodeRow, f64)> {
        rows.iter()
            .filter(|r| {
                r.cell_name() == scenario && r.variant() == policy && r.depth == depth && r.outcome == Outcome::Merged
            })
            .filter_map(|r| r.merge_time_s.map(|t| (r.seed, (r, t))))
            .collect()
    };
    let (a, b) = (pick(from), pick(to));
    let mut per_set: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    for (seed, (ra, ta)) in &a {
        if let Some((_, tb)) = b.get(seed) {
            per_set.entry(ra.seed_set.clone()).or_default().push(tb - ta);
        }
    }
    let pairs = per_set.values().map(Vec::len).sum();
    let set_means: Vec<f64> = per_set.values().filter_map(|v| mean(v)).collect();
    let (mean_s, ci95_s) = mean_ci95(&set_means)?;
    let gap_mean_m = rows
        .iter()
        .find(|r| r.cell_name() == scenario)
        .and_then(|r| r.gap_mean_m);
    Some(PairedChange {
        scenario: scenario.to_string(),
        gap_mean_m,
        from,
        to,
        seed_sets: set_means.len(),
        pairs,
        mean_s,
        ci95_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_and_sd_do_not_depend_on_the_order_of_the_rows() {
        // Summed in row order these give 0 and 1: a report of a batch's shards
        // read in another order than the whole printed other figures.
        let (a, b) = ([1e16, 1.0, -1e16], [-1e16, 1e16, 1.0]);
        assert_eq!(mean(&a).map(f64::to_bits), mean(&b).map(f64::to_bits));
        assert_eq!(sd(&a).map(f64::to_bits), sd(&b).map(f64::to_bits));
        assert_eq!(spread(&a), spread(&b));
    }

    fn row(seed_set: u32, seed: u64, depth: u32, t: f64) -> EpisodeRow {
        EpisodeRow {
            scenario: "gap-2.4".into(),
            seed_set: seed_set.to_string(),
            seed,
            policy: crate::scenario::PolicyKind::GameTree,
            depth,
            gap_mean_m: Some(2.4),
            outcome: Outcome::Merged,
            merge_time_s: Some(t),
            ..EpisodeRow::default()
        }
    }

    #[test]
    fn paired_change_and_its_ci_match_a_hand_computation() {
        // Five seed sets, two episodes each; depth 2 is faster by these per-set means:
        let set_changes = [-0.8, -0.5, -1.1, -0.6, -1.0];
        let mut rows = Vec::new();
        for (j, c) in set_changes.iter().enumerate() {
            for k in 0..2u64 {
                let seed = 100 + 2 * j as u64 + k;
                let base = 15.0 + k as f64;
                rows.push(row(j as u32, seed, 1, base));
                rows.push(row(j as u32, seed, 2, base + c));
            }
        }
        let planner = PolicyVariant::new(crate::scenario::PolicyKind::GameTree, Default::default());
        let ch = paired_change(&rows, "gap-2.4", (planner, 1), (planner, 2)).expect("pairs");
        // mean −0.8; sample sd sqrt(0.26/4) = 0.254951; t(4) = 2.776; half-width 0.316513
        assert_eq!((ch.seed_sets, ch.pairs), (5, 10));
        assert!((ch.mean_s + 0.8).abs() < 1e-9, "{}", ch.mean_s);
        let half = ch.ci95_s.expect("ci");
        assert!((half - 2.776 * (0.26f64 / 4.0).sqrt() / 5f64.sqrt()).abs() < 1e-9);
        assert!((half - 0.316_513).abs() < 1e-5, "{half}");
    }

    #[test]
    fn cells_count_outcomes_and_average_merged_times() {
        let mut rows = vec![row(0, 1, 1, 10.0), row(0, 2, 1, 20.0)];
        rows.push(EpisodeRow {
            outcome: Outcome::Timeout,
            merge_time_s: None,
            ..row(0, 3, 1, 0.0)
        });
        let c = &cells(&rows)[0];
        assert_eq!((c.episodes, c.merged, c.timeouts), (3, 2, 1));
        assert_eq!(c.mean_merge_s, Some(15.0));
        assert!((c.success_rate() - 2.0 / 3.0).abs() < 1e-12);
        assert_eq!(dedup([rows.clone(), rows].concat()).len(), 3);
    }
}
