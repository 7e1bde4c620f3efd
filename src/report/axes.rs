//! The axes a sweep varies: the row columns (scenario, policy, depth,
//! interaction, gap, speed) and `[[vary]]` labels that take two or more values
//! over the rows, each once (an axis that splits the rows exactly as an
//! earlier one does, such as a `gap` label beside the gap column, is left out),
//! with its values in a readable order (numbers by size).

use super::groups::GroupKey;
use super::row::EpisodeRow;
use std::collections::{BTreeMap, BTreeSet};

/// One axis of a sweep and the values it takes.
#[derive(Debug, Clone, PartialEq)]
pub struct Axis {
    /// What it is.
    pub key: GroupKey,
    /// Its values over the rows, in order ([`ordered`]).
    pub values: Vec<String>,
}

impl Axis {
    /// Whether every value is a number (a quantity to draw along an x axis).
    pub fn is_numeric(&self) -> bool {
        self.values.iter().all(|v| v.parse::<f64>().is_ok())
    }

    /// The position of `value` among the values.
    pub fn position(&self, value: &str) -> Option<usize> {
        self.values.iter().position(|v| v == value)
    }
}

/// `values` without repeats, by number where every one is a number, else as text.
pub fn ordered(values: impl IntoIterator<Item = String>) -> Vec<String> {
    let set: BTreeSet<String> = values.into_iter().collect();
    let mut v: Vec<String> = set.into_iter().collect();
    if v.iter().all(|s| s.parse::<f64>().is_ok()) {
        v.sort_by(|a, b| {
            a.parse::<f64>()
                .unwrap_or(0.0)
                .total_cmp(&b.parse::<f64>().unwrap_or(0.0))
        });
    }
    v
}

/// The `[[vary]]` labels of the rows' cases, in the order they first appear.
pub fn vary_labels(rows: &[EpisodeRow]) -> Vec<String> {
    let mut labels: Vec<String> = Vec::new();
    for r in rows {
        for part in r.case.split(' ') {
            if let Some((label, _)) = part.split_once('=') {
                if !labels.iter().any(|l| l == label) {
                    labels.push(label.to_string());
                }
            }
        }
    }
    labels
}

/// Whether `a` and `b` split `rows` into the same groups.
fn same_split(rows: &[EpisodeRow], a: &GroupKey, b: &GroupKey) -> bool {
    let mut forward: BTreeMap<String, String> = BTreeMap::new();
    let mut backward: BTreeMap<String, String> = BTreeMap::new();
    rows.iter().all(|r| {
        let (va, vb) = (a.value_of(r), b.value_of(r));
        let seen_b = forward.entry(va.clone()).or_insert_with(|| vb.clone()).clone();
        let seen_a = backward.entry(vb.clone()).or_insert_with(|| va.clone()).clone();
        seen_b == vb && seen_a == va
    })
}

/// The axes the rows vary along: the columns first, then the `[[vary]]` labels.
pub fn sweep_axes(rows: &[EpisodeRow]) -> Vec<Axis> {
    let mut candidates = vec![
        GroupKey::Scenario,
        GroupKey::Policy,
        GroupKey::Depth,
        GroupKey::Interaction,
        GroupKey::Gap,
        GroupKey::Speed,
    ];
    candidates.extend(vary_labels(rows).into_iter().map(GroupKey::Axis));
    let mut axes: Vec<Axis> = Vec::new();
    for key in candidates {
        let values = ordered(rows.iter().map(|r| key.value_of(r)));
        if values.len() < 2 || axes.iter().any(|a| same_split(rows, &a.key, &key)) {
            continue;
        }
        axes.push(Axis { key, values });
    }
    axes
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scenario: &str, case: &str, gap: f64, depth: u32) -> EpisodeRow {
        EpisodeRow {
            scenario: scenario.into(),
            case: case.into(),
            gap_mean_m: Some(gap),
            depth,
            ..EpisodeRow::default()
        }
    }

    #[test]
    fn axes_are_what_varies_each_once_with_numbers_in_order() {
        let rows = vec![
            row("env", "regime=paper gap=9.6 wave=on", 9.6, 1),
            row("env", "regime=paper gap=2.4 wave=on", 2.4, 2),
            row("env", "regime=none gap=10 wave=on", 10.0, 1),
        ];
        let axes = sweep_axes(&rows);
        let names: Vec<&str> = axes.iter().map(|a| a.key.name()).collect();
        // The `gap` label splits the rows as the gap column does; `wave` and
        // the scenario never vary.
        assert_eq!(names, ["depth", "gap (m)", "regime"]);
        assert_eq!(axes[1].values, ["2.4", "9.6", "10"], "numbers by size, not as text");
        assert!(axes[1].is_numeric() && !axes[2].is_numeric());
        assert_eq!(axes[2].values, ["none", "paper"]);
    }
}
