//! The pictures of a sweep of any size (SVG and PNG, the same drawing on both
//! backends), laid out by `facets`: success rate against the x axis per colour
//! in small multiples, merge times (median and quartiles) the same way, merge
//! time CDFs per colour, and the braking each merge imposed on others against
//! its merge time.

use super::atomic::AtomicFile;
use super::axes::Axis;
use super::box_stats::box_stats;
use super::facets::FacetGrid;
use super::row::EpisodeRow;
use super::title::draw_title;
use crate::episode::Outcome;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {e}")
}

use super::merge_plots::{cdf_chart, cdf_steps, colour, Chart};

/// A panel's size, px.
const PANEL: (u32, u32) = (300, 240);
/// Room above the panels for the title and the legend, px.
const HEADER: u32 = 96;

/// The picture's size for `grid`.
fn size(grid: &FacetGrid) -> (u32, u32) {
    let (rows, cols) = grid.layout.grid();
    ((cols as u32 * PANEL.0 + 24).max(720), rows as u32 * PANEL.1 + HEADER)
}

fn series_names(axis: &Option<Axis>) -> Vec<String> {
    match axis {
        Some(a) => a.values.iter().map(|v| format!("{} = {v}", a.key.name())).collect(),
        None => vec!["all".to_string()],
    }
}

fn x_names(axis: &Option<Axis>) -> (String, Vec<String>) {
    match axis {
        Some(a) => (a.key.name().to_string(), a.values.clone()),
        None => (String::new(), vec!["all".to_string()]),
    }
}

/// The title, what is pooled, and one legend entry per colour; returns the area under them.
fn header<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &FacetGrid,
    title: &str,
    pooled: &[&str],
) -> anyhow::Result<DrawingArea<DB, Shift>> {
    root.fill(&WHITE).map_err(err)?;
    let pooled = if pooled.is_empty() {
        String::new()
    } else {
        format!(" (pooled over {})", pooled.join(", "))
    };
    let area = draw_title(root, &format!("{title}{pooled}"), 17)?;
    let (legend, panels) = area.split_vertically(34);
    let mut x = 16;
    for (i, name) in series_names(&grid.layout.colour).iter().enumerate() {
        legend
            .draw(&Rectangle::new([(x, 10), (x + 18, 22)], colour(i).filled()))
            .map_err(err)?;
        legend
            .draw(&Text::new(name.clone(), (x + 24, 9), ("sans-serif", 14)))
            .map_err(err)?;
        x += 34 + 8 * name.chars().count() as i32;
    }
    Ok(panels)
}

/// One panel: its caption, the x values as category labels, y from 0 to `y_max`.
fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    x_desc: &str,
    x_values: &[String],
    y_max: f64,
    y_desc: &str,
) -> anyhow::Result<Chart<'a, DB>> {
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 14))
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(40)
        .build_cartesian_2d(-0.5f64..(x_values.len() as f64 - 0.5), 0f64..y_max)
        .map_err(err)?;
    let label = |v: &f64| {
        let k = v.round();
        if (v - k).abs() < 1e-6 && k >= 0.0 {
            x_values.get(k as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(x_values.len())
        .x_label_formatter(&label)
        .y_labels(5)
        .y_label_formatter(&|v| format!("{v:.0}"))
        .light_line_style(WHITE)
        .y_desc(y_desc)
        .x_desc(x_desc)
        .label_style(("sans-serif", 12))
        .draw()
        .map_err(err)?;
    Ok(chart)
}

fn draw_success<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &FacetGrid,
    pooled: &[&str],
) -> anyhow::Result<()> {
    let panels = header(root, grid, "Merged (% of episodes) per panel", pooled)?;
    let (rows, cols) = grid.layout.grid();
    let (x_desc, x_values) = x_names(&grid.layout.x);
    for (i, area) in panels.split_evenly((rows, cols)).iter().enumerate() {
        let mut chart = panel(area, &grid.caption(i), &x_desc, &x_values, 104.0, "merged (%)")?;
        for (k, series) in grid.points[i].iter().enumerate() {
            let line: Vec<(f64, f64)> = series
                .iter()
                .enumerate()
                .filter(|(_, p)| p.episodes > 0)
                .map(|(x, p)| (x as f64, 100.0 * p.merged as f64 / p.episodes as f64))
                .collect();
            let col = colour(k);
            chart
                .draw_series(LineSeries::new(line.clone(), col.stroke_width(2)))
                .map_err(err)?;
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 3, col.filled())))
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

fn upper_time(grid: &FacetGrid) -> f64 {
    grid.points
        .iter()
        .flatten()
        .flatten()
        .flat_map(|p| p.merge_times_s.iter().copied())
        .fold(1.0f64, f64::max)
        * 1.05
}

fn draw_times<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &FacetGrid,
    pooled: &[&str],
) -> anyhow::Result<()> {
    let panels = header(
        root,
        grid,
        "Merge time per panel: median (dot) and quartiles (bar) of the merged episodes",
        pooled,
    )?;
    let (rows, cols) = grid.layout.grid();
    let (x_desc, x_values) = x_names(&grid.layout.x);
    let (_, colours) = grid.layout.series();
    let y_max = upper_time(grid);
    for (i, area) in panels.split_evenly((rows, cols)).iter().enumerate() {
        let mut chart = panel(area, &grid.caption(i), &x_desc, &x_values, y_max, "merge time (s)")?;
        for (k, series) in grid.points[i].iter().enumerate() {
            let offset = (k as f64 + 0.5) / colours as f64 * 0.7 - 0.35;
            let col = colour(k);
            for (x, p) in series.iter().enumerate() {
                let Some(b) = box_stats(&p.merge_times_s) else { continue };
                let at = x as f64 + offset;
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(at, b.q1), (at, b.q3)],
                        col.stroke_width(3),
                    )))
                    .map_err(err)?;
                chart
                    .draw_series(std::iter::once(Circle::new((at, b.median), 3, col.filled())))
                    .map_err(err)?;
            }
        }
    }
    root.present().map_err(err)?;
    Ok(())
}

/// Per colour: the merge times (sorted) and its episodes.
fn pooled_by_colour(grid: &FacetGrid) -> Vec<(Vec<f64>, usize)> {
    let (_, colours) = grid.layout.series();
    (0..colours)
        .map(|k| {
            let points = grid.points.iter().flat_map(|panel| panel[k].iter());
            let (mut times, mut episodes) = (Vec::new(), 0);
            for p in points {
                times.extend_from_slice(&p.merge_times_s);
                episodes += p.episodes;
            }
            times.sort_by(f64::total_cmp);
            (times, episodes)
        })
        .collect()
}

fn draw_cdf<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &FacetGrid,
    pooled: &[&str],
) -> anyhow::Result<()> {
    let area = header(
        root,
        grid,
        "Merged by time t, per colour (share of all its episodes)",
        pooled,
    )?;
    let x_max = upper_time(grid);
    let mut chart = cdf_chart(&area, x_max)?;
    for (k, (times, episodes)) in pooled_by_colour(grid).iter().enumerate() {
        let steps = cdf_steps(times, *episodes, x_max);
        chart
            .draw_series(LineSeries::new(steps, colour(k).stroke_width(2)))
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

fn draw_imposed<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    grid: &FacetGrid,
    rows: &[EpisodeRow],
    pooled: &[&str],
) -> anyhow::Result<()> {
    let area = header(
        root,
        grid,
        "Braking the merge imposed on others against its merge time, one dot per merged episode",
        pooled,
    )?;
    let colour_of = |r: &EpisodeRow| {
        grid.layout
            .colour
            .as_ref()
            .and_then(|a| a.position(&a.key.value_of(r)))
            .unwrap_or(0)
    };
    let dots: Vec<(f64, f64, usize)> = rows
        .iter()
        .filter(|r| r.outcome == Outcome::Merged)
        .filter_map(|r| Some((r.merge_time_s?, r.imposed_max_decel_mps2?, colour_of(r))))
        .collect();
    let y_max = dots.iter().map(|d| d.1).fold(1.0f64, f64::max) * 1.05;
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..upper_time(grid), 0f64..y_max)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("merge time (s)")
        .y_desc("imposed braking (m/s²)")
        .draw()
        .map_err(err)?;
    chart
        .draw_series(
            dots.iter()
                .map(|&(t, b, k)| Circle::new((t, b), 2, colour(k).mix(0.5).filled())),
        )
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// The names (without extension) of the files [`draw_all`] writes.
pub const FACET_FILES: [&str; 4] = [
    "facet_success",
    "facet_merge_times",
    "cdf_by_colour",
    "imposed_vs_merge_time",
];

/// Draws every faceted picture of `grid` into `dir` (`.svg` and `.png` each),
/// into files not yet committed.
pub fn draw_all(dir: &Path, grid: &FacetGrid, rows: &[EpisodeRow], pooled: &[&str]) -> anyhow::Result<Vec<AtomicFile>> {
    let mut files = Vec::new();
    let panel_size = size(grid);
    let single = (1000, 640);
    for (name, dims) in FACET_FILES.iter().zip([panel_size, panel_size, single, single]) {
        for ext in ["svg", "png"] {
            let path = dir.join(format!("{name}.{ext}"));
            let file =
                AtomicFile::create(&path).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", path.display()))?;
            let target = file.temp_path().to_path_buf();
            if ext == "svg" {
                draw_one(
                    &SVGBackend::new(&target, dims).into_drawing_area(),
                    name,
                    grid,
                    rows,
                    pooled,
                )?;
            } else {
                draw_one(
                    &BitMapBackend::new(&target, dims).into_drawing_area(),
                    name,
                    grid,
                    rows,
                    pooled,
                )?;
            }
            files.push(file);
        }
    }
    Ok(files)
}

fn draw_one<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    name: &str,
    grid: &FacetGrid,
    rows: &[EpisodeRow],
    pooled: &[&str],
) -> anyhow::Result<()> {
    match name {
        "facet_success" => draw_success(root, grid, pooled),
        "facet_merge_times" => draw_times(root, grid, pooled),
        "cdf_by_colour" => draw_cdf(root, grid, pooled),
        _ => draw_imposed(root, grid, rows, pooled),
    }
}
