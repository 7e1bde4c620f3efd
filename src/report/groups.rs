//! `report --by KEY…`: outcomes summed over groups of rows that share the
//! chosen columns (scenario, policy, depth, interaction, gap, speed) or
//! `[[vary]]` axes (the `label` of `label=name` in the row's case): episodes,
//! merged share, collisions (the own check and SUMO's), timeouts and those in
//! which no car yielded to the ego, errors, the longest stall, how many
//! stalls passed [`STALL_LIMIT_S`], and the shares of episodes in which the ego
//! imposed braking above 4, above 4.5 and at least 8 m/s² on another car.

use super::row::EpisodeRow;
use super::table::{share_above, IMPOSED_THRESHOLDS};
use crate::episode::Outcome;
use std::collections::BTreeMap;
use std::fmt::Write;

/// A stall longer than this counts as a freeze, s (issue #12's limit).
pub const STALL_LIMIT_S: f64 = 3.0;

/// What rows are grouped by.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum GroupKey {
    /// The scenario name.
    Scenario,
    /// The policy with its interaction mode.
    Policy,
    /// The planner depth.
    Depth,
    /// The interaction mode.
    Interaction,
    /// The configured mean gap.
    Gap,
    /// The traffic speed.
    Speed,
    /// A `[[vary]]` axis of the row's case, by its label.
    Axis(String),
}

impl GroupKey {
    /// `scenario`, `policy`, `depth`, `interaction`, `gap`, `speed`, or any other
    /// word as a `[[vary]]` axis label.
    pub fn parse(word: &str) -> Self {
        match word {
            "scenario" => GroupKey::Scenario,
            "policy" => GroupKey::Policy,
            "depth" => GroupKey::Depth,
            "interaction" => GroupKey::Interaction,
            "gap" => GroupKey::Gap,
            "speed" => GroupKey::Speed,
            other => GroupKey::Axis(other.to_string()),
        }
    }

    /// Its name in table headers.
    pub fn name(&self) -> &str {
        match self {
            GroupKey::Scenario => "scenario",
            GroupKey::Policy => "policy",
            GroupKey::Depth => "depth",
            GroupKey::Interaction => "interaction",
            GroupKey::Gap => "gap (m)",
            GroupKey::Speed => "speed (m/s)",
            GroupKey::Axis(label) => label,
        }
    }

    /// The row's value of this key (`–` for an axis the row's case lacks).
    pub fn value_of(&self, row: &EpisodeRow) -> String {
        match self {
            GroupKey::Scenario => row.scenario.clone(),
            GroupKey::Policy => row.variant().to_string(),
            GroupKey::Depth => row.depth.to_string(),
            GroupKey::Interaction => row.interaction.to_string(),
            GroupKey::Gap => row.gap_mean_m.map_or("–".to_string(), |g| g.to_string()),
            GroupKey::Speed => row.traffic_speed_mps.to_string(),
            GroupKey::Axis(label) => row
                .case
                .split(' ')
                .find_map(|part| part.strip_prefix(label.as_str()).and_then(|r| r.strip_prefix('=')))
                .unwrap_or("–")
                .to_string(),
        }
    }
}

/// The outcomes of one group.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Group {
    /// Its key values, in the order of the keys.
    pub key: Vec<String>,
    /// Episodes.
    pub episodes: usize,
    /// Merged episodes.
    pub merged: usize,
    /// Timeouts.
    pub timeouts: usize,
    /// Timeouts in which no car yielded to the ego (the threshold model's
    /// Yield): the ego waited for a car that never came.
    pub timeouts_unyielded: usize,
    /// Episodes that ended in a collision.
    pub collisions: usize,
    /// Episodes in which the ego left the road.
    pub off_road: usize,
    /// Contacts the own check counted, summed.
    pub collisions_own: u64,
    /// Collisions SUMO reported, summed.
    pub collisions_sumo: u64,
    /// Error rows.
    pub errors: usize,
    /// Longest stall of any episode, s.
    pub max_stall_s: f64,
    /// Episodes with a stall longer than [`STALL_LIMIT_S`].
    pub stalls_over_limit: usize,
    /// Merge times of the merged episodes, s.
    pub merge_times_s: Vec<f64>,
    /// The braking the ego imposed (`imposed_max_decel_mps2`) of every
    /// episode that measured it, m/s².
    pub imposed_mps2: Vec<f64>,
}

/// The groups of `rows` under `keys`, in key order.
pub fn groups(rows: &[EpisodeRow], keys: &[GroupKey]) -> Vec<Group> {
    let mut by: BTreeMap<Vec<String>, Group> = BTreeMap::new();
    for r in rows {
        let key: Vec<String> = keys.iter().map(|k| k.value_of(r)).collect();
        let g = by.entry(key.clone()).or_insert_with(|| Group {
            key,
            ..Group::default()
        });
        g.episodes += 1;
        match r.outcome {
            Outcome::Merged => g.merged += 1,
            Outcome::Timeout => {
                g.timeouts += 1;
                g.timeouts_unyielded += usize::from(r.cars_yielded == 0);
            }
            Outcome::Collision => g.collisions += 1,
            Outcome::OffRoad => g.off_road += 1,
            Outcome::Error => g.errors += 1,
        }
        g.collisions_own += u64::from(r.collisions_own);
        g.collisions_sumo += u64::from(r.collisions_sumo);
        let stall = r.straddle_stall_s.unwrap_or(0.0);
        g.max_stall_s = g.max_stall_s.max(stall);
        g.stalls_over_limit += usize::from(stall > STALL_LIMIT_S);
        if let (Outcome::Merged, Some(t)) = (r.outcome, r.merge_time_s) {
            g.merge_times_s.push(t);
        }
        g.imposed_mps2.extend(r.imposed_max_decel_mps2);
    }
    by.into_values().collect()
}

/// The Markdown table of `groups` under `keys`.
pub fn markdown(keys: &[GroupKey], groups: &[Group]) -> String {
    let mut out = String::new();
    let names: Vec<&str> = keys.iter().map(GroupKey::name).collect();
    let _ = writeln!(out, "\n### Outcomes by {}\n", names.join(", "));
    let _ = writeln!(
        out,
        "| {} | Episodes | Merged | Collisions (episodes / own / SUMO) | Off road | Timeouts | Timeouts, no car yielded | Errors | Max stall (s) | Stalls > {STALL_LIMIT_S} s | Mean merge (s) | Imposed braking {} m/s² |",
        names.join(" | "),
        IMPOSED_THRESHOLDS.map(|(label, _, _)| label).join(" / ")
    );
    let _ = writeln!(
        out,
        "|{}---|---|---|---|---|---|---|---|---|---|---|",
        "---|".repeat(keys.len())
    );
    for g in groups {
        let mean = super::summary::mean(&g.merge_times_s).map_or("–".to_string(), |m| format!("{m:.1}"));
        let imposed = if g.imposed_mps2.is_empty() {
            "–".to_string()
        } else {
            let shares: Vec<String> = IMPOSED_THRESHOLDS
                .iter()
                .filter_map(|&(_, threshold, inclusive)| share_above(&g.imposed_mps2, threshold, inclusive))
                .map(|p| format!("{p:.1}"))
                .collect();
            format!("{} %", shares.join(" / "))
        };
        let _ = writeln!(
            out,
            "| {} | {} | {:.1} % | {} / {} / {} | {} | {} | {} | {} | {:.1} | {} | {mean} | {imposed} |",
            g.key.join(" | "),
            g.episodes,
            100.0 * g.merged as f64 / g.episodes.max(1) as f64,
            g.collisions,
            g.collisions_own,
            g.collisions_sumo,
            g.off_road,
            g.timeouts,
            g.timeouts_unyielded,
            g.errors,
            g.max_stall_s,
            g.stalls_over_limit,
        );
    }
    out
}

/// The groups as a narrow Markdown table for a terminal (under 160 columns
/// for short key values): at most `max_rows` groups, then how many more there are.
pub fn compact(keys: &[GroupKey], groups: &[Group], max_rows: usize) -> String {
    let mut out = String::new();
    let names: Vec<&str> = keys.iter().map(GroupKey::name).collect();
    let _ = writeln!(out, "\n### Outcomes by {}\n", names.join(", "));
    let _ = writeln!(
        out,
        "| {} | Episodes | Merged | Timeouts | Collisions | Off road | Errors | Stalls > {STALL_LIMIT_S} s | Merge (s) | Imposed ≥ 8 m/s² |",
        names.join(" | ")
    );
    let _ = writeln!(
        out,
        "|{}---|---|---|---|---|---|---|---|---|",
        "---|".repeat(keys.len())
    );
    for g in groups.iter().take(max_rows) {
        let mean = super::summary::mean(&g.merge_times_s).map_or("–".to_string(), |m| format!("{m:.1}"));
        let hard = share_above(&g.imposed_mps2, 8.0, true).map_or("–".to_string(), |p| format!("{p:.1} %"));
        let key: Vec<String> = g.key.iter().map(|k| super::digest::shorten(k, 60)).collect();
        let _ = writeln!(
            out,
            "| {} | {} | {:.1} % | {} | {} | {} | {} | {} | {mean} | {hard} |",
            key.join(" | "),
            g.episodes,
            100.0 * g.merged as f64 / g.episodes.max(1) as f64,
            g.timeouts,
            g.collisions,
            g.off_road,
            g.errors,
            g.stalls_over_limit,
        );
    }
    if groups.len() > max_rows {
        let _ = writeln!(out, "| … {} more groups in report.md |", groups.len() - max_rows);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(scenario: &str, case: &str, outcome: Outcome, stall: f64) -> EpisodeRow {
        EpisodeRow {
            cars_yielded: u32::from(case.ends_with("speed=3")),
            scenario: scenario.into(),
            case: case.into(),
            outcome,
            merge_time_s: (outcome == Outcome::Merged).then_some(10.0),
            straddle_stall_s: Some(stall),
            collisions_own: u32::from(outcome == Outcome::Collision),
            ..EpisodeRow::default()
        }
    }

    #[test]
    fn rows_group_by_a_vary_axis_and_count_outcomes_and_stalls() {
        let mut rows = [
            row("env", "regime=paper speed=1", Outcome::Merged, 0.0),
            row("env", "regime=paper speed=2", Outcome::Timeout, 3.5),
            row("env", "regime=paper speed=3", Outcome::Timeout, 0.0),
            row("env", "regime=none speed=1", Outcome::Collision, 1.0),
            row("other", "", Outcome::Merged, 0.0),
        ];
        for (r, imposed) in rows.iter_mut().zip([4.5, 4.0, 8.0]) {
            r.imposed_max_decel_mps2 = Some(imposed);
        }
        let g = groups(&rows, &[GroupKey::parse("regime")]);
        let keys: Vec<&str> = g.iter().map(|g| g.key[0].as_str()).collect();
        assert_eq!(keys, ["none", "paper", "–"]);
        assert_eq!((g[1].episodes, g[1].merged, g[1].timeouts), (3, 1, 2));
        assert_eq!(g[1].timeouts_unyielded, 1, "one timeout had a car yield");
        assert_eq!((g[1].max_stall_s, g[1].stalls_over_limit), (3.5, 1));
        assert_eq!((g[0].collisions, g[0].collisions_own), (1, 1));
        let md = markdown(&[GroupKey::parse("regime")], &g);
        assert!(
            md.contains("| paper | 3 | 33.3 % | 0 / 0 / 0 | 0 | 2 | 1 | 0 | 3.5 | 1 | 10.0 | 66.7 / 33.3 / 33.3 % |"),
            "{md}"
        );
        assert!(
            md.contains("| none | 1 |") && md.contains("| – |\n"),
            "not measured: {md}"
        );
        // "speed" is the row's traffic speed column, not the axis.
        assert_eq!(GroupKey::parse("speed"), GroupKey::Speed);
        assert_eq!(GroupKey::Axis("speed".into()).value_of(&rows[1]), "2");
    }
}
