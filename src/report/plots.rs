//! An episode's time-space diagram (SVG and PNG, the same drawing on both
//! backends); the merge-time plots of a report are `merge_plots`.

use super::atomic::AtomicFile;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn err<E: std::fmt::Display>(e: E) -> anyhow::Error {
    anyhow::anyhow!("plot: {e}")
}

fn stem_file(stem: &Path, ext: &str) -> anyhow::Result<AtomicFile> {
    let path = stem.with_extension(ext);
    AtomicFile::create(&path).map_err(|e| anyhow::anyhow!("cannot create {}: {e}", path.display()))
}

/// One sample of a time-space diagram.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpaceTimePoint {
    /// Time, s.
    pub time_s: f64,
    /// Position along the road, m.
    pub s_m: f64,
}

/// What a time-space diagram shows.
#[derive(Debug, Clone, Default)]
pub struct SpaceTime {
    /// Title.
    pub title: String,
    /// Each target-lane car's samples.
    pub cars: Vec<Vec<SpaceTimePoint>>,
    /// Rear-car samples with their mode name (`ignore`, `block`, `yield`, `handback`).
    pub rear: Vec<(SpaceTimePoint, &'static str)>,
    /// The ego's samples and whether it was (partly) over the marking.
    pub ego: Vec<(SpaceTimePoint, bool)>,
    /// Merge or collision: time, s, and the label.
    pub end: Option<(SpaceTimePoint, String)>,
}

fn mode_colour(mode: &str) -> RGBColor {
    use crate::palette;
    use crate::traffic::threshold::Mode;
    let (r, g, b) = match mode {
        "block" => palette::mode(Mode::Block),
        "yield" => palette::mode(Mode::Yield),
        "handback" => palette::HANDBACK,
        _ => palette::mode(Mode::Ignore),
    };
    RGBColor(r, g, b)
}

/// The diagram's extent: last time (at least 1 s), lowest and highest `s`.
fn extent(d: &SpaceTime) -> (f64, f64, f64) {
    let all = d.cars.iter().flatten().copied().chain(d.ego.iter().map(|e| e.0));
    let (mut t1, mut s0, mut s1) = (1.0f64, f64::INFINITY, f64::NEG_INFINITY);
    for p in all {
        t1 = t1.max(p.time_s);
        s0 = s0.min(p.s_m);
        s1 = s1.max(p.s_m);
    }
    if !s0.is_finite() {
        (s0, s1) = (0.0, 1.0);
    }
    (t1, s0, s1)
}

fn draw_space_time<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, d: &SpaceTime) -> anyhow::Result<()> {
    root.fill(&WHITE).map_err(err)?;
    let (t1, s0, s1) = extent(d);
    let area = super::title::draw_title(root, &d.title, 20)?;
    let mut chart = ChartBuilder::on(&area)
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0.0..t1, s0..s1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("time (s)")
        .y_desc("s along the road (m)")
        .draw()
        .map_err(err)?;
    for car in &d.cars {
        chart
            .draw_series(LineSeries::new(
                car.iter().map(|p| (p.time_s, p.s_m)),
                RGBColor(170, 170, 170),
            ))
            .map_err(err)?;
    }
    for mode in ["ignore", "block", "yield", "handback"] {
        let colour = mode_colour(mode);
        chart
            .draw_series(
                d.rear
                    .iter()
                    .filter(|r| r.1 == mode)
                    .map(|(p, _)| Circle::new((p.time_s, p.s_m), 2, colour.filled())),
            )
            .map_err(err)?
            .label(format!("rear car: {mode}"))
            .legend(move |(x, y)| Circle::new((x, y), 4, colour.filled()));
    }
    chart
        .draw_series(LineSeries::new(
            d.ego.iter().map(|(p, _)| (p.time_s, p.s_m)),
            RED.stroke_width(3),
        ))
        .map_err(err)?
        .label("ego")
        .legend(|(x, y)| PathElement::new(vec![(x - 8, y), (x + 8, y)], RED.stroke_width(3)));
    chart
        .draw_series(
            d.ego
                .iter()
                .filter(|e| e.1)
                .map(|(p, _)| Circle::new((p.time_s, p.s_m), 2, BLACK.filled())),
        )
        .map_err(err)?
        .label("ego over the marking")
        .legend(|(x, y)| Circle::new((x, y), 3, BLACK.filled()));
    if let Some((p, label)) = &d.end {
        chart
            .draw_series(std::iter::once(Cross::new((p.time_s, p.s_m), 8, BLACK.stroke_width(3))))
            .map_err(err)?;
        chart
            .draw_series(std::iter::once(Text::new(
                label.clone(),
                (p.time_s, p.s_m),
                ("sans-serif", 16),
            )))
            .map_err(err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(err)?;
    root.present().map_err(err)?;
    Ok(())
}

/// Draws `stem.svg` and `stem.png` with the time-space diagram `d`, into files not yet committed.
pub fn space_time(stem: &Path, d: &SpaceTime) -> anyhow::Result<[AtomicFile; 2]> {
    let (svg, png) = (stem_file(stem, "svg")?, stem_file(stem, "png")?);
    draw_space_time(&SVGBackend::new(svg.temp_path(), (1000, 650)).into_drawing_area(), d)?;
    draw_space_time(&BitMapBackend::new(png.temp_path(), (1000, 650)).into_drawing_area(), d)?;
    Ok([svg, png])
}
