//! Short, distinct labels for a report's cells: each cell's scenario name,
//! `[[vary]]` case tokens, policy and depth, without the words every cell
//! shares; long labels are shortened in the middle, and any two that would
//! still read the same get their cell number.

use super::summary::Cell;
use std::collections::BTreeSet;

/// The longest label, characters.
pub const MAX_LABEL_CHARS: usize = 36;

fn words(c: &Cell) -> Vec<String> {
    let mut w: Vec<String> = vec![c.scenario.split(" [").next().unwrap_or_default().to_string()];
    if let Some(case) = c.scenario.split_once(" [").map(|(_, rest)| rest.trim_end_matches(']')) {
        w.extend(case.split_whitespace().map(str::to_string));
    }
    w.push(c.policy.to_string());
    if c.policy.policy.is_planner() {
        w.push(format!("d{}", c.depth));
    }
    w
}

fn shorten(label: &str) -> String {
    let chars: Vec<char> = label.chars().collect();
    if chars.len() <= MAX_LABEL_CHARS {
        return label.to_string();
    }
    let half = (MAX_LABEL_CHARS - 1) / 2;
    let head: String = chars[..half].iter().collect();
    let tail: String = chars[chars.len() - half..].iter().collect();
    format!("{head}…{tail}")
}

/// One label per cell, in order: readable, at most [`MAX_LABEL_CHARS`] long, never two alike.
pub fn cell_labels(cells: &[Cell]) -> Vec<String> {
    let all: Vec<Vec<String>> = cells.iter().map(words).collect();
    let shared: BTreeSet<&String> = match all.first() {
        Some(first) if all.len() > 1 => first.iter().filter(|w| all.iter().all(|ws| ws.contains(w))).collect(),
        _ => BTreeSet::new(),
    };
    let mut labels: Vec<String> = all
        .iter()
        .map(|ws| {
            let kept: Vec<&str> = ws.iter().filter(|w| !shared.contains(w)).map(String::as_str).collect();
            shorten(&if kept.is_empty() { ws.join(" ") } else { kept.join(" ") })
        })
        .collect();
    let repeated: BTreeSet<String> = labels
        .iter()
        .filter(|l| labels.iter().filter(|m| m == l).count() > 1)
        .cloned()
        .collect();
    for (i, l) in labels.iter_mut().enumerate() {
        if repeated.contains(l) {
            *l = format!(
                "{} #{}",
                shorten(l).chars().take(MAX_LABEL_CHARS - 4).collect::<String>(),
                i + 1
            );
        }
    }
    labels
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{PolicyKind, PolicyVariant};

    fn cell(scenario: &str, policy: PolicyKind, depth: u32) -> Cell {
        Cell {
            scenario: scenario.into(),
            gap_mean_m: Some(2.4),
            policy: PolicyVariant::new(policy, Default::default()),
            depth,
            episodes: 1,
            merged: 1,
            timeouts: 0,
            collisions: 0,
            off_road: 0,
            errors: 0,
            mean_merge_s: None,
            sd_merge_s: None,
            mean_min_distance_m: None,
            merge_times_s: vec![],
            metrics: vec![],
        }
    }

    #[test]
    fn scenarios_sharing_a_gap_keep_distinct_labels_without_the_shared_words() {
        let cells: Vec<Cell> = (0..7)
            .map(|i| cell(&format!("dense-{i}"), PolicyKind::GameTree, 2))
            .chain([cell("dense-0", PolicyKind::GapAcceptance, 2)])
            .collect();
        let labels = cell_labels(&cells);
        let distinct: BTreeSet<&String> = labels.iter().collect();
        assert_eq!(distinct.len(), cells.len(), "{labels:?}");
        assert_eq!(labels[1], "dense-1 game-tree d2");
        assert_eq!(labels[7], "dense-0 gap-acceptance");
        let planner_only = cell_labels(&cells[..7]);
        assert_eq!(
            planner_only[1], "dense-1",
            "what every cell shares is left out: {planner_only:?}"
        );
    }

    #[test]
    fn vary_cases_are_labelled_by_what_varies_and_long_labels_stay_short_and_distinct() {
        let cells = vec![
            cell("env1 [regime=paper speed=1.0 gap=2.4 wave=on]", PolicyKind::GameTree, 1),
            cell("env1 [regime=paper speed=1.0 gap=3.6 wave=on]", PolicyKind::GameTree, 1),
            cell("env1 [regime=paper speed=2.0 gap=2.4 wave=on]", PolicyKind::GameTree, 1),
        ];
        assert_eq!(
            cell_labels(&cells),
            vec!["speed=1.0 gap=2.4", "speed=1.0 gap=3.6", "speed=2.0 gap=2.4"]
        );
        let long: Vec<Cell> = (0..30)
            .map(|i| {
                cell(
                    &format!("a-very-long-scenario-name-for-testing-labels-{i:02}-x"),
                    PolicyKind::GameTree,
                    2,
                )
            })
            .collect();
        let labels = cell_labels(&long);
        assert!(
            labels.iter().all(|l| l.chars().count() <= MAX_LABEL_CHARS),
            "{labels:?}"
        );
        assert_eq!(labels.iter().collect::<BTreeSet<_>>().len(), 30, "{labels:?}");
    }
}
