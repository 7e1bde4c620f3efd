//! `densemerge report`: summaries of one or more result CSVs (batch outputs,
//! shards, single runs): a digest that fits a terminal, Markdown tables like
//! the paper's Table I, paired changes with 95 % CIs, a per-cell CSV, plots
//! faceted along the sweep's axes and one self-contained HTML page.

use super::{bad_input, outputs};
use anyhow::Context;
use clap::Args;
use densemerge::report::atomic::{AtomicFile, OutputSet};
use densemerge::report::axes::{sweep_axes, Axis};
use densemerge::report::digest::{digest, ReplaySource, FAILURES_SHOWN};
use densemerge::report::facet_plots::{self, FACET_FILES};
use densemerge::report::facets::{self, FacetGrid, FacetLayout};
use densemerge::report::groups::{self, GroupKey};
use densemerge::report::row::EpisodeRow;
use densemerge::report::summary::{cells, dedup, spread, Cell};
use densemerge::report::table::{fits_a_terminal, per_cell, table_one};
use densemerge::report::{html, merge_plots};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Summarise result CSVs into tables, confidence intervals, plots and a web page.
///
/// Standard output fits a terminal whatever the sweep's size: what was asked
/// first (`--by` groups; the paper's Table I and the paired changes between
/// depths with 95 % CIs across seed sets when they fit), else the outcomes
/// along each axis the rows vary, then a digest: totals, every collision,
/// off-road episode and error named by cell and seed with the command that
/// replays it, the worst cells by success and by the braking imposed on others.
/// Everything per cell goes to files in --out-dir: report.md (every table),
/// cells.csv, report.html (one self-contained page: the digest, sortable and
/// filterable tables, the pictures), small multiples along the sweep's axes
/// (facet_success, facet_merge_times, cdf_by_colour, imposed_vs_merge_time;
/// SVG and PNG) and, for reports of up to 60 cells, merge-time box plots per
/// cell and their CDFs (merge_times, merge_time_cdf).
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
    /// The pictures' layout: up to four keys (as for --by) for the panel rows,
    /// the panel columns, each panel's x axis and the colour, in that order;
    /// slots not given are filled from the axes the rows vary along (colour:
    /// the policy; x: the traffic speed, else the gap; then the axes with the
    /// most values up to 8), and the axes left over are pooled.
    #[arg(long, num_args = 1..=4, value_name = "KEY")]
    facet: Vec<String>,
    /// The batch spec that made the rows, written into the replay commands
    /// (`densemerge run SPEC --job …`); without it they say SPEC.toml.
    #[arg(long, value_name = "FILE")]
    spec: Option<PathBuf>,
    /// Result CSVs written by `batch` or `run`.
    #[arg(required = true)]
    results: Vec<PathBuf>,
    /// Folder for the report's files (default: next to the first CSV, named
    /// after it with "-report").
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
        c.gap_mean_m.map_or(String::new(), |g| g.to_string()),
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

/// Cells up to which the per-cell pictures are drawn (more do not read).
const SMALL_REPORT_CELLS: usize = 60;

/// Groups the terminal shows of `--by`; report.md has them all.
const GROUPS_SHOWN: usize = 100;

/// Axes with up to this many values get a table of their own on the terminal.
const AXIS_TABLE_VALUES: usize = 12;

/// Failing episodes report.md lists.
const FAILURES_IN_MARKDOWN: usize = 1000;

/// The files a report may write in its folder.
fn report_files() -> Vec<String> {
    let mut files: Vec<String> = ["report.md", "cells.csv", "report.html"].map(String::from).into();
    for stem in ["merge_times", "merge_time_cdf"].iter().chain(FACET_FILES.iter()) {
        files.extend(["svg", "png"].map(|ext| format!("{stem}.{ext}")));
    }
    files
}

/// What the report says, in its three forms.
struct Texts {
    /// Standard output.
    screen: String,
    /// report.md.
    markdown: String,
    /// The page's text part (Markdown).
    page: String,
}

/// The outcomes along each axis of at most [`AXIS_TABLE_VALUES`] values:
/// narrow tables (`compact`) or full ones.
fn along_axes(rows: &[EpisodeRow], axes: &[Axis], compact: bool) -> String {
    let mut out = String::new();
    for axis in axes.iter().filter(|a| !compact || a.values.len() <= AXIS_TABLE_VALUES) {
        let keys = [axis.key.clone()];
        let mut g = groups::groups(rows, &keys);
        g.sort_by_key(|g| axis.position(&g.key[0]));
        out.push_str(&if compact {
            groups::compact(&keys, &g, GROUPS_SHOWN)
        } else {
            groups::markdown(&keys, &g)
        });
    }
    out
}

fn texts(rows: &[EpisodeRow], cells: &[Cell], keys: &[GroupKey], axes: &[Axis], source: ReplaySource) -> Texts {
    let by = (!keys.is_empty()).then(|| groups::groups(rows, keys));
    let t1 = table_one(rows, cells);
    let t1_fits = fits_a_terminal(&t1);
    let mut screen = String::new();
    if let Some(g) = &by {
        screen.push_str(&groups::compact(keys, g, GROUPS_SHOWN));
    }
    if t1_fits {
        screen.push_str(&t1);
    } else if by.is_none() {
        screen.push_str(&along_axes(rows, axes, true));
    }
    let short_digest = digest(rows, cells, source, FAILURES_SHOWN);
    screen.push_str(&short_digest);
    let mut markdown = format!("{t1}{}", per_cell(cells));
    if let Some(g) = &by {
        markdown.push_str(&groups::markdown(keys, g));
    }
    let axis_tables = along_axes(rows, axes, false);
    markdown.push_str(&axis_tables);
    markdown.push_str(&digest(rows, cells, source, FAILURES_IN_MARKDOWN));
    let mut page = short_digest;
    if let Some(g) = &by {
        page.push_str(&groups::markdown(keys, g));
    }
    if t1_fits {
        page.push_str(&t1);
    }
    page.push_str(&axis_tables);
    Texts { screen, markdown, page }
}

/// Checks the report's arguments against the rows: the `--by` keys, the
/// `--facet` layout, the `--spec`.
fn layout(args: &ReportArgs, rows: &[EpisodeRow], axes: &[Axis]) -> anyhow::Result<(Vec<GroupKey>, FacetLayout)> {
    let first = &args.results[0];
    let keys: Vec<GroupKey> = args.by.iter().map(|k| GroupKey::parse(k)).collect();
    check_axes(first, &keys, rows)?;
    let asked: Vec<GroupKey> = args.facet.iter().map(|k| GroupKey::parse(k)).collect();
    let layout = facets::choose(axes, &asked).map_err(|e| bad_input(format!("{}: --facet: {e}", first.display())))?;
    if let Some(spec) = &args.spec {
        densemerge::batch::spec::load(spec).map_err(|e| bad_input(format!("--spec: {e}")))?;
    }
    Ok((keys, layout))
}

/// The report's outputs: what [`Outputs::write`] needs.
struct Outputs<'a> {
    rows: &'a [EpisodeRow],
    cells: &'a [Cell],
    grid: &'a FacetGrid,
    texts: &'a Texts,
    pooled: &'a [&'a str],
    source: ReplaySource<'a>,
}

fn write_outputs(out_dir: &Path, o: &Outputs) -> anyhow::Result<()> {
    let (rows, cells, grid, texts, pooled) = (o.rows, o.cells, o.grid, o.texts, o.pooled);
    std::fs::create_dir_all(out_dir).with_context(|| format!("cannot create {}", out_dir.display()))?;
    // Every output is written to its temporary file first; all appear together.
    let mut files = OutputSet::new();
    let mut f = AtomicFile::create(&out_dir.join("report.md"))?;
    f.write_all(texts.markdown.as_bytes())?;
    files.add(f);
    let mut w = csv::Writer::from_writer(AtomicFile::create(&out_dir.join("cells.csv"))?);
    w.write_record(cells_header(cells))?;
    for c in cells {
        w.write_record(cell_record(c))?;
    }
    files.add(w.into_inner().map_err(|e| e.into_error())?);
    let facet = facet_plots::draw_all(out_dir, grid, rows, pooled)?;
    let mut pictures = Vec::new();
    for f in facet
        .iter()
        .filter(|f| f.temp_path().extension().is_some_and(|e| e == "png"))
    {
        let name = f
            .target()
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        pictures.push((name, std::fs::read(f.temp_path())?));
    }
    files.extend(facet);
    if cells.len() <= SMALL_REPORT_CELLS {
        files.extend(merge_plots::merge_times(&out_dir.join("merge_times"), cells)?);
        files.extend(merge_plots::merge_time_cdf(&out_dir.join("merge_time_cdf"), cells)?);
    }
    let title = format!("densemerge report: {} episodes in {} cells", rows.len(), cells.len());
    let page = html::page(&title, &texts.page, rows, cells, o.source, &pictures);
    let mut f = AtomicFile::create(&out_dir.join("report.html"))?;
    f.write_all(page.as_bytes())?;
    files.add(f);
    files.commit()?;
    Ok(())
}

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
    let written: Vec<PathBuf> = report_files().iter().map(|f| out_dir.join(f)).collect();
    let written: Vec<(&str, &Path)> = written.iter().map(|p| ("--out-dir", p.as_path())).collect();
    let read: Vec<(&str, &Path)> = args.results.iter().map(|p| ("a result CSV", p.as_path())).collect();
    outputs::check_not_inputs(&written, &read)?;
    let axes = sweep_axes(&rows);
    let (keys, layout) = layout(&args, &rows, &axes)?;
    let pooled = layout.pooled(&axes);
    let cells = cells(&rows);
    let source = ReplaySource {
        spec: args.spec.as_deref(),
    };
    let texts = texts(&rows, &cells, &keys, &axes, source);
    let grid = FacetGrid::new(layout.clone(), &rows);
    let outputs = Outputs {
        rows: &rows,
        cells: &cells,
        grid: &grid,
        texts: &texts,
        pooled: &pooled,
        source,
    };
    write_outputs(&out_dir, &outputs)?;
    print!("{}", texts.screen);
    let pictures = if cells.len() <= SMALL_REPORT_CELLS {
        ", merge_times, merge_time_cdf"
    } else {
        ""
    };
    eprintln!(
        "report: {} rows in {} cells → {}/: report.html, report.md, cells.csv; pictures (svg, png): {}{pictures}",
        rows.len(),
        cells.len(),
        out_dir.display(),
        FACET_FILES.join(", ")
    );
    Ok(ExitCode::SUCCESS)
}
