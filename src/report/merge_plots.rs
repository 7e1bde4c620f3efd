//! The report's pictures of merge times per cell (SVG and PNG, the same
//! drawing on both backends): box plots of the merged episodes' times (Tukey
//! whiskers, `box_stats`) above bars of each cell's share of merged episodes,
//! and an empirical CDF of merge times per cell. A cell with no merged episode
//! is drawn as such ("0 % merged"). Labels come from `cell_labels`.

use super::atomic::AtomicFile;
use super::box_stats::box_stats;
use super::cell_labels::cell_labels;
use super::summary::Cell;
use super::title::draw_title;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {e}")
}

/// The colour of series `i`.
pub(super) fn colour(i: usize) -> RGBColor {
    const P: [RGBColor; 10] = [
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
        RGBColor(127, 127, 127),
        RGBColor(188, 189, 34),
        RGBColor(23, 190, 207),
    ];
    P[i % P.len()]
}

/// Room under the bars for labels written at 90°, px.
fn label_room(labels: &[String]) -> u32 {
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(1) as u32;
    (longest * 8 + 16).clamp(40, 320)
}

fn upper_limit(cells: &[Cell]) -> f64 {
    cells
        .iter()
        .flat_map(|c| c.merge_times_s.iter().copied())
        .fold(1.0f64, f64::max)
        * 1.08
}

fn draw_boxes<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, cells: &[Cell]) -> anyhow::Result<()> {
    let n = cells.len().max(1);
    let y_max = upper_limit(cells);
    let area = draw_title(
        area,
        "Merge time per cell — box: quartiles and median; whiskers: the furthest merge within 1.5 IQR; dots: beyond",
        17,
    )?;
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(8)
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), 0f64..y_max)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc("merge time (s)")
        .draw()
        .map_err(err)?;
    let half = 0.3;
    for (i, c) in cells.iter().enumerate() {
        let x = i as f64;
        let col = colour(i);
        let Some(b) = box_stats(&c.merge_times_s) else {
            chart
                .draw_series(std::iter::once(Text::new(
                    "0 % merged".to_string(),
                    (x, y_max * 0.05),
                    ("sans-serif", 14)
                        .into_font()
                        .transform(FontTransform::Rotate270)
                        .color(&RED)
                        .pos(Pos::new(HPos::Left, VPos::Center)),
                )))
                .map_err(err)?;
            continue;
        };
        let line = col.stroke_width(2);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x - half, b.q1), (x + half, b.q3)],
                col.mix(0.25).filled(),
            )))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [(x - half, b.q1), (x + half, b.q3)],
                line,
            )))
            .map_err(err)?;
        let segments = [
            vec![(x - half, b.median), (x + half, b.median)],
            vec![(x, b.q3), (x, b.hi_whisker)],
            vec![(x, b.q1), (x, b.lo_whisker)],
            vec![(x - half / 2.0, b.hi_whisker), (x + half / 2.0, b.hi_whisker)],
            vec![(x - half / 2.0, b.lo_whisker), (x + half / 2.0, b.lo_whisker)],
        ];
        for s in segments {
            chart
                .draw_series(std::iter::once(PathElement::new(s, line)))
                .map_err(err)?;
        }
        chart
            .draw_series(b.outliers.iter().map(|&y| Circle::new((x, y), 3, col.stroke_width(1))))
            .map_err(err)?;
    }
    Ok(())
}

fn draw_success<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    cells: &[Cell],
    labels: &[String],
) -> anyhow::Result<()> {
    let n = cells.len().max(1);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(label_room(labels))
        .y_label_area_size(60)
        .build_cartesian_2d(-0.5f64..(n as f64 - 0.5), 0f64..100.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_labels(5)
        .y_desc("merged (% of episodes)")
        .draw()
        .map_err(err)?;
    // The cell labels, written downwards from just under each bar.
    let (base_x, base_y) = area.get_base_pixel();
    let style = ("sans-serif", 13)
        .into_font()
        .transform(FontTransform::Rotate90)
        .into_text_style(area)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, label) in labels.iter().enumerate() {
        let (x, y) = chart.backend_coord(&(i as f64, 0.0));
        area.draw(&Text::new(label.clone(), (x - base_x, y - base_y + 6), style.clone()))
            .map_err(err)?;
    }
    chart
        .draw_series(cells.iter().enumerate().map(|(i, c)| {
            let (x, pct) = (i as f64, 100.0 * c.success_rate());
            Rectangle::new([(x - 0.3, 0.0), (x + 0.3, pct)], colour(i).mix(0.7).filled())
        }))
        .map_err(err)?;
    Ok(())
}

fn draw_merge_times<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, cells: &[Cell]) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let labels = cell_labels(cells);
    let (_, h) = root.dim_in_pixel();
    let (top, bottom) = root.split_vertically(h * 55 / 100);
    draw_boxes(&top, cells)?;
    draw_success(&bottom, cells, &labels)?;
    root.present().map_err(err)?;
    Ok(())
}

/// A chart with real numbers along both axes.
pub(super) type Chart<'a, DB> =
    ChartContext<'a, DB, Cartesian2d<plotters::coord::types::RangedCoordf64, plotters::coord::types::RangedCoordf64>>;

/// The axes of a merge-time CDF on `area`.
pub(super) fn cdf_chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x_max: f64,
) -> anyhow::Result<Chart<'a, DB>> {
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(0f64..x_max, 0f64..100.0)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("merge time t (s)")
        .y_desc("merged by t (% of episodes)")
        .draw()
        .map_err(err)?;
    Ok(chart)
}

/// The staircase of merged share, %, by time for `sorted` merge times of `episodes`, to `x_max` s.
pub(super) fn cdf_steps(sorted: &[f64], episodes: usize, x_max: f64) -> Vec<(f64, f64)> {
    let per = 100.0 / episodes.max(1) as f64;
    let mut steps = vec![(0.0, 0.0)];
    for (k, &x) in sorted.iter().enumerate() {
        steps.push((x, k as f64 * per));
        steps.push((x, (k + 1) as f64 * per));
    }
    steps.push((x_max, sorted.len() as f64 * per));
    steps
}

fn draw_cdf<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, cells: &[Cell]) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let labels = cell_labels(cells);
    let x_max = upper_limit(cells);
    let area = draw_title(
        root,
        "Merged by time t (share of all episodes of the cell; it ends at the cell's success rate)",
        17,
    )?;
    let mut chart = cdf_chart(&area, x_max)?;
    for (i, c) in cells.iter().enumerate() {
        let mut t = c.merge_times_s.clone();
        t.sort_by(f64::total_cmp);
        let steps = cdf_steps(&t, c.episodes, x_max);
        let col = colour(i);
        chart
            .draw_series(LineSeries::new(steps, col.stroke_width(2)))
            .map_err(err)?
            .label(labels[i].clone())
            .legend(move |(x, y)| PathElement::new(vec![(x - 8, y), (x + 8, y)], col.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .label_font(("sans-serif", 12))
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

fn stem_file(stem: &Path, ext: &str) -> anyhow::Result<AtomicFile> {
    let path = stem.with_extension(ext);
    AtomicFile::create(&path).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", path.display()))
}

/// Draws `stem.svg` and `stem.png` (merge-time boxes over success bars) of
/// `cells`, into files not yet committed.
pub fn merge_times(stem: &Path, cells: &[Cell]) -> anyhow::Result<[AtomicFile; 2]> {
    let labels = cell_labels(cells);
    let w = (60 * cells.len().min(1000) as u32 + 120).clamp(720, 2400);
    let h = 560 + label_room(&labels);
    let (svg, png) = (stem_file(stem, "svg")?, stem_file(stem, "png")?);
    draw_merge_times(&SVGBackend::new(svg.temp_path(), (w, h)).into_drawing_area(), cells)?;
    draw_merge_times(&BitMapBackend::new(png.temp_path(), (w, h)).into_drawing_area(), cells)?;
    Ok([svg, png])
}

/// Draws `stem.svg` and `stem.png`, the empirical CDF of merge times per cell,
/// into files not yet committed.
pub fn merge_time_cdf(stem: &Path, cells: &[Cell]) -> anyhow::Result<[AtomicFile; 2]> {
    let h = (560 + 16 * cells.len().min(60) as u32).min(1400);
    let (svg, png) = (stem_file(stem, "svg")?, stem_file(stem, "png")?);
    draw_cdf(&SVGBackend::new(svg.temp_path(), (1000, h)).into_drawing_area(), cells)?;
    draw_cdf(
        &BitMapBackend::new(png.temp_path(), (1000, h)).into_drawing_area(),
        cells,
    )?;
    Ok([svg, png])
}
