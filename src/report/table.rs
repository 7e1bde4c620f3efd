//! Markdown tables of a report: mean merge time laid out like the paper's
//! Table I (depth × gap), the paired changes with their CIs, and the outcomes.

use super::row::EpisodeRow;
use super::summary::{paired_change, spread, Cell};
use crate::scenario::PolicyVariant;
use std::collections::BTreeSet;
use std::fmt::Write;

/// `2.4m gap`, or `–` for SUMO's own demand (no queue, no configured gap).
fn gap_label(gap_m: Option<f64>) -> String {
    gap_m.map_or("–".to_string(), |g| format!("{g}m gap"))
}

/// The scenarios of `cells` in order of their gap, with their gap.
fn columns(cells: &[Cell]) -> Vec<(String, Option<f64>)> {
    let mut seen = BTreeSet::new();
    cells
        .iter()
        .filter(|c| seen.insert(c.scenario.clone()))
        .map(|c| (c.scenario.clone(), c.gap_mean_m))
        .collect()
}

/// Row labels: (policy, depth) in order.
fn row_keys(cells: &[Cell]) -> Vec<(PolicyVariant, u32)> {
    let mut keys: Vec<(PolicyVariant, u32)> = cells.iter().map(|c| (c.policy, c.depth)).collect();
    keys.sort();
    keys.dedup();
    keys
}

/// Column labels: the gap, as in the paper's Table I, while every column has
/// a gap of its own; the cell names otherwise (never two equal labels).
fn column_labels(cols: &[(String, Option<f64>)]) -> Vec<String> {
    let gaps: BTreeSet<String> = cols.iter().map(|(_, g)| gap_label(*g)).collect();
    if gaps.len() == cols.len() && cols.iter().all(|(_, g)| g.is_some()) {
        cols.iter().map(|(_, g)| gap_label(*g)).collect()
    } else {
        cols.iter().map(|(name, _)| name.clone()).collect()
    }
}

fn header(out: &mut String, first: &str, cols: &[(String, Option<f64>)]) {
    let _ = write!(out, "| {first} |");
    for label in column_labels(cols) {
        let _ = write!(out, " {label} |");
    }
    let _ = write!(out, "\n|---|");
    for _ in cols {
        let _ = write!(out, "---|");
    }
    out.push('\n');
}

/// The whole Markdown report: [`table_one`], then [`per_cell`].
pub fn markdown(rows: &[EpisodeRow], cells: &[Cell]) -> String {
    let mut out = table_one(rows, cells);
    out.push_str(&per_cell(cells));
    out
}

/// The paper's Table I (mean merge time per policy and depth × scenario) and
/// the paired changes between depths with their 95 % CIs.
pub fn table_one(rows: &[EpisodeRow], cells: &[Cell]) -> String {
    let cols = columns(cells);
    let keys = row_keys(cells);
    let single_policy = keys.iter().map(|k| &k.0).collect::<BTreeSet<_>>().len() == 1;
    let label = |(policy, depth): &(PolicyVariant, u32)| {
        if single_policy {
            depth.to_string()
        } else if policy.policy.is_planner() {
            format!("{policy} d{depth}")
        } else {
            policy.to_string()
        }
    };
    let mut out = String::new();
    mean_times(&mut out, cells, &cols, &keys, single_policy, &label);
    paired_changes(&mut out, rows, &cols, &keys, &label);
    out
}

/// Whether [`table_one`]'s text fits a terminal: at most 60 lines of at most
/// 160 characters (the paper's small grid, not a sweep of hundreds of cells).
pub fn fits_a_terminal(text: &str) -> bool {
    text.lines().count() <= 60 && text.lines().all(|l| l.chars().count() <= 160)
}

/// The per-cell tables: outcomes, imposed braking, criticality.
pub fn per_cell(cells: &[Cell]) -> String {
    let mut out = String::new();
    outcomes(&mut out, cells);
    imposed_braking(&mut out, cells);
    criticality(&mut out, cells);
    out
}

/// Thresholds of the imposed-braking table, m/s², and how each is compared:
/// MOBIL's `b_safe` (4), the threshold model's yield cap (4.5) and SUMO's
/// emergency braking (8).
pub const IMPOSED_THRESHOLDS: [(&str, f64, bool); 3] = [("> 4", 4.0, false), ("> 4.5", 4.5, false), ("≥ 8", 8.0, true)];

/// Share of the measured episodes of `values` whose value is above
/// `threshold` (or at least it, when `inclusive`), in %.
pub fn share_above(values: &[f64], threshold: f64, inclusive: bool) -> Option<f64> {
    let above = values
        .iter()
        .filter(|&&v| if inclusive { v >= threshold } else { v > threshold })
        .count();
    (!values.is_empty()).then(|| 100.0 * above as f64 / values.len() as f64)
}

/// Per cell, the share of episodes whose ego imposed braking above MOBIL's
/// `b_safe` and above emergency braking on some car (`imposed_max_decel_mps2`).
fn imposed_braking(out: &mut String, cells: &[Cell]) {
    let _ = writeln!(
        out,
        "\n### Braking the ego imposed on others: share of episodes (imposed_max_decel_mps2)\n"
    );
    let _ = write!(out, "| Scenario | Policy | Depth | Measured |");
    for (label, _, _) in IMPOSED_THRESHOLDS {
        let _ = write!(out, " {label} m/s² |");
    }
    let _ = writeln!(out, "\n|---|---|---|---|---|---|---|");
    for c in cells {
        let values = c.metric("imposed_max_decel_mps2");
        let _ = write!(
            out,
            "| {} | {} | {} | {} |",
            c.scenario,
            c.policy,
            c.depth,
            values.len()
        );
        for (_, threshold, inclusive) in IMPOSED_THRESHOLDS {
            let text = share_above(values, threshold, inclusive).map_or("–".to_string(), |p| format!("{p:.1} %"));
            let _ = write!(out, " {text} |");
        }
        out.push('\n');
    }
}

/// Every cell's per-episode metrics: mean [p5, p95].
fn criticality(out: &mut String, cells: &[Cell]) {
    let Some(first) = cells.first() else {
        return;
    };
    let _ = writeln!(
        out,
        "\n### Criticality and traffic impact per episode: mean [p5, p95] (columns as in the CSV; docs/reference.md)\n"
    );
    let _ = write!(out, "| Scenario | Policy | Depth |");
    for (name, _) in &first.metrics {
        let _ = write!(out, " {name} |");
    }
    let _ = write!(out, "\n|---|---|---|");
    for _ in &first.metrics {
        out.push_str("---|");
    }
    out.push('\n');
    for c in cells {
        let _ = write!(out, "| {} | {} | {} |", c.scenario, c.policy, c.depth);
        for (_, values) in &c.metrics {
            let text = spread(values).map_or("–".to_string(), |(m, lo, hi)| format!("{m:.2} [{lo:.2}, {hi:.2}]"));
            let _ = write!(out, " {text} |");
        }
        out.push('\n');
    }
}

type Key = (PolicyVariant, u32);

/// Table I: mean merge time per (policy, depth) row and scenario column.
fn mean_times(
    out: &mut String,
    cells: &[Cell],
    cols: &[(String, Option<f64>)],
    keys: &[Key],
    single_policy: bool,
    label: &dyn Fn(&Key) -> String,
) {
    let find = |scenario: &str, key: &(PolicyVariant, u32)| {
        cells
            .iter()
            .find(|c| c.scenario == scenario && c.policy == key.0 && c.depth == key.1)
    };
    let _ = writeln!(out, "### Mean merge time (s), merged episodes\n");
    header(out, if single_policy { "Depth" } else { "Policy" }, cols);
    for key in keys {
        let _ = write!(out, "| {} |", label(key));
        for (sc, _) in cols {
            let text = find(sc, key)
                .and_then(|c| c.mean_merge_s)
                .map_or("–".to_string(), |t| format!("{t:.1}s"));
            let _ = write!(out, " {text} |");
        }
        out.push('\n');
    }
}

/// The paired change between consecutive depths of each policy (and 1 → 3), 95 % CI.
fn paired_changes(
    out: &mut String,
    rows: &[EpisodeRow],
    cols: &[(String, Option<f64>)],
    keys: &[Key],
    label: &dyn Fn(&Key) -> String,
) {
    let mut changes = Vec::new();
    for w in keys.windows(2) {
        if w[0].0 == w[1].0 {
            changes.push((w[0], w[1]));
        }
    }
    let variants: BTreeSet<PolicyVariant> = keys.iter().map(|k| k.0).collect();
    for v in variants {
        if keys.iter().filter(|k| k.0 == v).count() >= 3 {
            changes.push(((v, 1), (v, 3)));
        }
    }
    if !changes.is_empty() {
        let _ = writeln!(
            out,
            "\n### Paired change of mean merge time (s), 95 % CI across seed sets\n"
        );
        header(out, "Change", cols);
        // Each scenario's rows, gathered once (a sweep has thousands of columns).
        let mut by_cell: std::collections::BTreeMap<String, Vec<EpisodeRow>> = Default::default();
        for r in rows {
            by_cell.entry(r.cell_name()).or_default().push(r.clone());
        }
        for (a, b) in &changes {
            let _ = write!(out, "| {} → {} |", label(a), label(b));
            for (sc, _) in cols {
                let own = by_cell.get(sc).map_or(&[][..], Vec::as_slice);
                let text = match paired_change(own, sc, *a, *b) {
                    Some(ch) => match ch.ci95_s {
                        Some(h) => format!("{:+.2} ± {:.2} ({} sets)", ch.mean_s, h, ch.seed_sets),
                        None => format!("{:+.2} (1 set)", ch.mean_s),
                    },
                    None => "–".into(),
                };
                let _ = write!(out, " {text} |");
            }
            out.push('\n');
        }
    }
}

/// Every cell's outcomes.
fn outcomes(out: &mut String, cells: &[Cell]) {
    let _ = writeln!(out, "\n### Outcomes\n");
    let _ = writeln!(
        out,
        "| Scenario | Policy | Depth | Gap | Episodes | Success | Timeouts | Collisions | Off road | Errors | Merge time (s) | Min distance (m) |"
    );
    let _ = writeln!(out, "|---|---|---|---|---|---|---|---|---|---|---|---|");
    for c in cells {
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {:.0} % | {} | {} | {} | {} | {} | {} |",
            c.scenario,
            c.policy,
            c.depth,
            gap_label(c.gap_mean_m),
            c.episodes,
            100.0 * c.success_rate(),
            c.timeouts,
            c.collisions,
            c.off_road,
            c.errors,
            match (c.mean_merge_s, c.sd_merge_s) {
                (Some(m), Some(s)) => format!("{m:.1} ± {s:.1} sd"),
                (Some(m), None) => format!("{m:.1}"),
                _ => "–".into(),
            },
            c.mean_min_distance_m.map_or("–".into(), |d| format!("{d:.2}")),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell_with_imposed(values: Vec<f64>) -> Cell {
        Cell {
            scenario: "s".into(),
            depth: 2,
            episodes: values.len(),
            merged: values.len(),
            metrics: vec![("imposed_max_decel_mps2", values)],
            ..Cell::default()
        }
    }

    #[test]
    fn the_imposed_braking_table_counts_shares_above_4_and_at_least_8() {
        let mut out = String::new();
        imposed_braking(
            &mut out,
            &[cell_with_imposed(vec![0.0, 4.0, 4.2, 4.6, 8.0, 9.0, 1.0, 2.0])],
        );
        let row = out.lines().last().unwrap();
        let policy = PolicyVariant::default();
        assert_eq!(
            row,
            format!("| s | {policy} | 2 | 8 | 50.0 % | 37.5 % | 25.0 % |"),
            "{out}"
        );
    }

    #[test]
    fn a_cell_without_the_column_shows_dashes() {
        let mut out = String::new();
        imposed_braking(&mut out, &[cell_with_imposed(vec![])]);
        assert!(out.lines().last().unwrap().ends_with("| 0 | – | – | – |"), "{out}");
    }
}
