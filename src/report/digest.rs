//! The report's digest, short enough for a terminal whatever the sweep's
//! size: totals, every failing episode (collision, off road, error) named by
//! cell and seed with the command that replays it, and the worst cells by
//! success and by the braking the ego imposed on others.

use super::row::EpisodeRow;
use super::summary::Cell;
use super::table::share_above;
use crate::episode::Outcome;
use std::fmt::Write;
use std::path::Path;

/// Failing episodes listed in full on the terminal; the rest are counted.
pub const FAILURES_SHOWN: usize = 20;
/// Cells in each "worst cells" table.
pub const WORST_SHOWN: usize = 5;
/// The longest cell name in the digest, characters.
pub const CELL_NAME_CHARS: usize = 90;

/// Where a replay command finds the episode.
#[derive(Debug, Clone, Copy, Default)]
pub struct ReplaySource<'a> {
    /// The batch spec that made the rows (`report --spec`), if known.
    pub spec: Option<&'a Path>,
}

/// The placeholder for the batch spec when the report was not told it.
pub const SPEC_PLACEHOLDER: &str = "SPEC.toml";

/// The command that reruns `row`'s episode and writes its decision record:
/// `densemerge run SPEC --job STEM --seed N --decisions seedN.decisions.csv`
/// for a batch row, `densemerge run SCENARIO.toml --seed N …` for a single run.
pub fn replay_command(row: &EpisodeRow, source: ReplaySource) -> String {
    let stem = row.stem();
    if row.seed_set.is_empty() && row.case.is_empty() && source.spec.is_none() {
        return format!(
            "densemerge run {}.toml --seed {seed} --decisions seed{seed}.decisions.csv",
            row.scenario,
            seed = row.seed
        );
    }
    let spec = source
        .spec
        .map_or(SPEC_PLACEHOLDER.to_string(), |p| p.display().to_string());
    format!(
        "densemerge run {spec} --job {stem} --seed {seed} --decisions seed{seed}.decisions.csv",
        seed = row.seed
    )
}

/// `text` cut in the middle to at most `max` characters.
pub fn shorten(text: &str, max: usize) -> String {
    let chars: Vec<char> = text.chars().collect();
    if chars.len() <= max {
        return text.to_string();
    }
    let half = (max - 1) / 2;
    let head: String = chars[..half].iter().collect();
    let tail: String = chars[chars.len() - (max - 1 - half)..].iter().collect();
    format!("{head}…{tail}")
}

/// A cell's name with its policy and depth, shortened to [`CELL_NAME_CHARS`].
pub fn cell_title(scenario: &str, policy: impl std::fmt::Display, depth: u32) -> String {
    shorten(&format!("{scenario} · {policy} d{depth}"), CELL_NAME_CHARS)
}

fn percent(part: usize, whole: usize) -> f64 {
    100.0 * part as f64 / whole.max(1) as f64
}

fn totals(out: &mut String, rows: &[EpisodeRow], cells: &[Cell]) {
    let count = |o: Outcome| rows.iter().filter(|r| r.outcome == o).count();
    let merged = count(Outcome::Merged);
    let _ = writeln!(
        out,
        "{} episodes in {} cells: merged {merged} ({:.1} %), timeouts {}, collisions {}, off road {}, errors {}.",
        rows.len(),
        cells.len(),
        percent(merged, rows.len()),
        count(Outcome::Timeout),
        count(Outcome::Collision),
        count(Outcome::OffRoad),
        count(Outcome::Error),
    );
    let sumo: u64 = rows.iter().map(|r| u64::from(r.collisions_sumo)).sum();
    let own: u64 = rows.iter().map(|r| u64::from(r.collisions_own)).sum();
    let imposed: Vec<f64> = rows.iter().filter_map(|r| r.imposed_max_decel_mps2).collect();
    let share =
        |t: f64, inclusive: bool| share_above(&imposed, t, inclusive).map_or("–".into(), |p| format!("{p:.1} %"));
    let _ = writeln!(
        out,
        "Contacts: {own} by the own check, {sumo} reported by SUMO. Braking imposed on others ({} episodes measured): > 4 m/s² in {}, ≥ 8 m/s² in {}.",
        imposed.len(),
        share(4.0, false),
        share(8.0, true),
    );
}

fn failures(out: &mut String, rows: &[EpisodeRow], source: ReplaySource, shown: usize) {
    let failed: Vec<&EpisodeRow> = rows
        .iter()
        .filter(|r| matches!(r.outcome, Outcome::Collision | Outcome::OffRoad | Outcome::Error))
        .collect();
    if failed.is_empty() {
        let _ = writeln!(out, "\nNo collision, no off-road episode, no error.");
        return;
    }
    let _ = writeln!(
        out,
        "\nFailing episodes (collision, off road or error): {}; the command under each replays it with its decision record:\n",
        failed.len()
    );
    for r in failed.iter().take(shown) {
        let why = if r.error.is_empty() {
            String::new()
        } else {
            format!(" · {}", shorten(&r.error, 60))
        };
        let _ = writeln!(
            out,
            "- {} · {} · seed {}{why}",
            r.outcome,
            cell_title(&r.cell_name(), r.variant(), r.depth),
            r.seed
        );
        let _ = writeln!(out, "  `{}`", replay_command(r, source));
    }
    if failed.len() > shown {
        let _ = writeln!(out, "- … and {} more (report.md lists them all)", failed.len() - shown);
    }
    if source.spec.is_none() && failed.iter().any(|r| !r.seed_set.is_empty() || !r.case.is_empty()) {
        let _ = writeln!(
            out,
            "\n{SPEC_PLACEHOLDER}: the batch spec that made the rows (`report --spec FILE` writes it in)."
        );
    }
}

fn imposed_of(c: &Cell) -> &[f64] {
    c.metric("imposed_max_decel_mps2")
}

fn worst_by_success(out: &mut String, cells: &[Cell]) {
    let mut order: Vec<&Cell> = cells.iter().collect();
    order.sort_by(|a, b| {
        a.success_rate()
            .total_cmp(&b.success_rate())
            .then(b.episodes.cmp(&a.episodes))
    });
    if order.first().is_some_and(|c| c.merged == c.episodes) {
        let _ = writeln!(out, "\nEvery one of the {} cells merged every episode.", cells.len());
        return;
    }
    let _ = writeln!(out, "\nLowest success, of {} cells:\n", cells.len());
    let _ = writeln!(out, "| Cell | Episodes | Merged | Timeouts | Failures |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    for c in order.iter().take(WORST_SHOWN) {
        let _ = writeln!(
            out,
            "| {} | {} | {:.0} % | {} | {} |",
            cell_title(&c.scenario, c.policy, c.depth),
            c.episodes,
            100.0 * c.success_rate(),
            c.timeouts,
            c.collisions + c.off_road + c.errors
        );
    }
}

fn worst_by_braking(out: &mut String, cells: &[Cell]) {
    let mut measured: Vec<(&Cell, f64, f64)> = cells
        .iter()
        .filter_map(|c| {
            let v = imposed_of(c);
            let hard = share_above(v, 8.0, true)?;
            Some((c, hard, super::summary::mean(v)?))
        })
        .collect();
    if measured.is_empty() {
        return;
    }
    measured.sort_by(|a, b| b.1.total_cmp(&a.1).then(b.2.total_cmp(&a.2)));
    let _ = writeln!(
        out,
        "\nHardest braking imposed on others (imposed_max_decel_mps2), by cell:\n"
    );
    let _ = writeln!(out, "| Cell | Measured | ≥ 8 m/s² | > 4 m/s² | Mean (m/s²) |");
    let _ = writeln!(out, "|---|---|---|---|---|");
    for (c, hard, mean) in measured.iter().take(WORST_SHOWN) {
        let soft = share_above(imposed_of(c), 4.0, false).unwrap_or(0.0);
        let _ = writeln!(
            out,
            "| {} | {} | {hard:.1} % | {soft:.1} % | {mean:.2} |",
            cell_title(&c.scenario, c.policy, c.depth),
            imposed_of(c).len(),
        );
    }
}

/// The digest of `rows` (and their `cells`), listing at most `failures_shown` failing episodes.
pub fn digest(rows: &[EpisodeRow], cells: &[Cell], source: ReplaySource, failures_shown: usize) -> String {
    let mut out = String::from("\n### Digest\n\n");
    totals(&mut out, rows, cells);
    failures(&mut out, rows, source, failures_shown);
    if cells.len() > 1 {
        worst_by_success(&mut out, cells);
        worst_by_braking(&mut out, cells);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::summary::cells;

    fn row(case: &str, seed: u64, outcome: Outcome) -> EpisodeRow {
        EpisodeRow {
            scenario: "env1".into(),
            case: case.into(),
            seed_set: "0".into(),
            seed,
            policy: crate::scenario::PolicyKind::GameTree,
            depth: 2,
            outcome,
            merge_time_s: (outcome == Outcome::Merged).then_some(9.0),
            imposed_max_decel_mps2: Some(seed as f64 % 10.0),
            ..EpisodeRow::default()
        }
    }

    #[test]
    fn a_collision_is_named_by_cell_and_seed_with_its_replay_command() {
        let mut rows: Vec<EpisodeRow> = (0..50).map(|s| row("regime=paper", s, Outcome::Merged)).collect();
        rows.push(row("regime=none", 77, Outcome::Collision));
        let cells = cells(&rows);
        let spec = Path::new("scenarios/envelope.toml");
        let text = digest(&rows, &cells, ReplaySource { spec: Some(spec) }, FAILURES_SHOWN);
        assert!(text.contains("collisions 1"), "{text}");
        assert!(
            text.contains("- collision · env1 [regime=none] · game-tree d2 · seed 77"),
            "{text}"
        );
        assert!(
            text.contains("`densemerge run scenarios/envelope.toml --job env1-regime=none-game-tree-d2-seed77 --seed 77 --decisions seed77.decisions.csv`"),
            "{text}"
        );
        let no_spec = digest(&rows, &cells, ReplaySource::default(), FAILURES_SHOWN);
        assert!(
            no_spec.contains("run SPEC.toml --job") && no_spec.contains("report --spec"),
            "{no_spec}"
        );
    }

    #[test]
    fn thousands_of_failures_keep_the_digest_short() {
        let rows: Vec<EpisodeRow> = (0..5000)
            .map(|s| row(&format!("regime=r{} gap={}", s % 7, s % 11), s, Outcome::Error))
            .collect();
        let cells = cells(&rows);
        let text = digest(&rows, &cells, ReplaySource::default(), FAILURES_SHOWN);
        let lines = text.lines().count();
        assert!(lines < 80, "{lines} lines");
        assert!(text.contains("and 4980 more"), "{text}");
        assert!(text.lines().all(|l| l.chars().count() <= 160), "{text}");
    }

    #[test]
    fn where_every_cell_merged_every_episode_no_lowest_cells_are_listed() {
        let rows: Vec<EpisodeRow> = (0..4)
            .map(|s| row(&format!("regime=r{}", s % 2), s, Outcome::Merged))
            .collect();
        let text = digest(&rows, &cells(&rows), ReplaySource::default(), FAILURES_SHOWN);
        assert!(
            text.contains("Every one of the 2 cells merged every episode."),
            "{text}"
        );
        assert!(!text.contains("Lowest success"), "{text}");
    }

    #[test]
    fn shortening_keeps_both_ends() {
        assert_eq!(shorten("abcdefghij", 5), "ab…ij");
        assert_eq!(shorten("abc", 5), "abc");
    }
}
