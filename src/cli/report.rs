//! `densemerge report`: summaries of one or more result CSVs (batch outputs,
//! shards, single runs): Markdown tables like the paper's Table I, paired
//! changes with 95 % CIs, a per-cell CSV and merge-time plots.

use super::{bad_input, outputs};
use anyhow::Context;
use clap::Args;
use densemerge::report::atomic::{AtomicFile, OutputSet};
use densemerge::report::groups::{self, GroupKey};
use densemerge::report::merge_plots;
use densemerge::report::row::EpisodeRow;
use densemerge::report::summary::{cells, dedup, spread, Cell};
use densemerge::report::table::markdown;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Summarise result CSVs into tables, confidence intervals and plots.
///
/// Per cell (scenario and its `[[vary]]` case × policy × depth): mean merge time, success rate,
/// collisions, timeouts; the paired change between depths with a
/// 95 % CI across seed sets; a Markdown table laid out like the paper's Table I;
/// SVG and PNG plots: merge-time box plots (Tukey whiskers, at the data) over
/// each cell's share of merged episodes, and the empirical CDF of merge times.
///
/// Several CSVs (for example the shards of one batch) are read as one; a row
/// that appears twice (same scenario, case, policy, depth, seed) counts once.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Also sum the outcomes over groups sharing these keys: scenario, policy,
    /// depth, interaction, gap, speed, or a batch `[[vary]]` axis label (e.g.
    /// `--by regime`): episodes, merged %, collisions (own and SUMO's),
    /// timeouts, errors, longest stall, stalls over 3 s, mean merge time.
    #[arg(long, num_args = 1.., value_name = "KEY")]
    by: Vec<String>,
    /// Result CSVs written by `batch` or `run`.
    #[arg(required = true)]
    results: Vec<PathBuf>,
    /// Folder for report.md, cells.csv, merge_times.{svg,png} and
    /// merge_time_cdf.{svg,png} (default: next
    /// to the first CSV, named after it with "-report").
    #[arg(long, value_name = "DIR")]
    out_dir: Option<PathBuf>,
}

/// cells.csv's header: the outcome columns, then mean, p5 and p95 of each metric.
fn cells_header(cells: &[Cell]) -> Vec<String> {
    let mut h: Vec<String> = [
        "scenario",
        "gap_mean_m",
        "policy",
        "depth",
        "episodes",
        "merged",
        "success_rate",
        "timeouts",
        "collisions",
        "off_road",
        "errors",
        "mean_merge_s",
        "sd_merge_s",
        "mean_min_distance_m",
    ]
    .map(String::from)
    .into();
    if let Some(c) = cells.first() {
        for (name, _) in &c.metrics {
            h.extend(["mean", "p5", "p95"].map(|s| format!("{name}_{s}")));
        }
    }
    h
}

fn cell_record(c: &Cell) -> Vec<String> {
    let mut r = vec![
        c.scenario.clone(),
        c.gap_mean_m.to_string(),
        c.policy.to_string(),
        c.depth.to_string(),
        c.episodes.to_string(),
        c.merged.to_string(),
        format!("{:.4}", c.success_rate()),
        c.timeouts.to_string(),
        c.collisions.to_string(),
        c.off_road.to_string(),
        c.errors.to_string(),
        opt(c.mean_merge_s, 3),
        opt(c.sd_merge_s, 3),
        opt(c.mean_min_distance_m, 3),
    ];
    for (_, values) in &c.metrics {
        let s = spread(values);
        r.extend([s.map(|s| s.0), s.map(|s| s.1), s.map(|s| s.2)].map(|v| opt(v, 3)));
    }
    r
}

fn opt(v: Option<f64>, decimals: usize) -> String {
    v.map(|x| format!("{x:.decimals$}")).unwrap_or_default()
}

/// Every row of every results CSV, checked: a densemerge row with finite numbers.
fn read_rows(results: &[PathBuf]) -> anyhow::Result<Vec<EpisodeRow>> {
    let mut rows = Vec::new();
    for path in results {
        let text = densemerge::files::read_text(path)
            .map_err(|e| bad_input(format!("{}: cannot read results: {e}", path.display())))?;
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        for (i, r) in reader.deserialize::<EpisodeRow>().enumerate() {
            let row = r.map_err(|e| {
                bad_input(format!(
                    "{}: record {}: expected a densemerge result row ({e})",
                    path.display(),
                    i + 1
                ))
            })?;
            if let Some((column, v)) = row.first_non_finite() {
                return Err(bad_input(format!(
                    "{}: record {}: column '{column}': expected a finite number, got {v}",
                    path.display(),
                    i + 1
                )));
            }
            rows.push(row);
        }
    }
    Ok(rows)
}

/// Every `[[vary]]` axis named by `--by` is one some row's case has (a typo would
/// otherwise put every row in one group named "–").
fn check_axes(first: &Path, keys: &[GroupKey], rows: &[EpisodeRow]) -> anyhow::Result<()> {
    let labels: std::collections::BTreeSet<&str> = rows
        .iter()
        .flat_map(|r| {
            r.case
                .split(' ')
                .filter_map(|part| part.split_once('=').map(|(label, _)| label))
        })
        .collect();
    for key in keys {
        if let GroupKey::Axis(label) = key {
            if !labels.contains(label.as_str()) {
                let axes = if labels.is_empty() {
                    "none: these rows have no [[vary]] case".to_string()
                } else {
                    labels.iter().copied().collect::<Vec<_>>().join(", ")
                };
                return Err(bad_input(format!(
                    "{}: --by {label}: expected scenario, policy, depth, interaction, gap, speed or a [[vary]] axis of these results ({axes})",
                    first.display()
                )));
            }
        }
    }
    Ok(())
}

/// The files a report writes in its folder.
const REPORT_FILES: [&str; 6] = [
    "report.md",
    "cells.csv",
    "merge_times.svg",
    "merge_times.png",
    "merge_time_cdf.svg",
    "merge_time_cdf.png",
];

pub(super) fn run(args: ReportArgs) -> anyhow::Result<ExitCode> {
    let rows = read_rows(&args.results)?;
    let rows = dedup(rows);
    if rows.is_empty() {
        return Err(bad_input(format!(
            "{}: expected result rows, found none",
            args.results[0].display()
        )));
    }
    let out_dir = args.out_dir.clone().unwrap_or_else(|| {
        let first = &args.results[0];
        let stem = first
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        first.with_file_name(format!("{stem}-report"))
    });
    outputs::check_folder("--out-dir", &out_dir)?;
    let written: Vec<PathBuf> = REPORT_FILES.iter().map(|f| out_dir.join(f)).collect();
    let written: Vec<(&str, &Path)> = written.iter().map(|p| ("--out-dir", p.as_path())).collect();
    let read: Vec<(&str, &Path)> = args.results.iter().map(|p| ("a result CSV", p.as_path())).collect();
    outputs::check_not_inputs(&written, &read)?;
    let cells = cells(&rows);
    let mut md = markdown(&rows, &cells);
    if !args.by.is_empty() {
        let keys: Vec<GroupKey> = args.by.iter().map(|k| GroupKey::parse(k)).collect();
        check_axes(&args.results[0], &keys, &rows)?;
        md.push_str(&groups::markdown(&keys, &groups::groups(&rows, &keys)));
    }
    std::fs::create_dir_all(&out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    // Every output is written to its temporary file first; all appear together.
    let mut files = OutputSet::new();
    let mut f = AtomicFile::create(&out_dir.join("report.md"))?;
    f.write_all(md.as_bytes())?;
    files.add(f);
    let mut w = csv::Writer::from_writer(AtomicFile::create(&out_dir.join("cells.csv"))?);
    w.write_record(cells_header(&cells))?;
    for c in &cells {
        w.write_record(cell_record(c))?;
    }
    files.add(w.into_inner().map_err(|e| e.into_error())?);
    files.extend(merge_plots::merge_times(&out_dir.join("merge_times"), &cells)?);
    files.extend(merge_plots::merge_time_cdf(&out_dir.join("merge_time_cdf"), &cells)?);
    files.commit()?;
    print!("{md}");
    eprintln!(
        "report: {} rows in {} cells → {}/report.md, cells.csv, merge_times.{{svg,png}}, merge_time_cdf.{{svg,png}}",
        rows.len(),
        cells.len(),
        out_dir.display()
    );
    Ok(ExitCode::SUCCESS)
}
