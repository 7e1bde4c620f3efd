//! A plot's title, wrapped to the width of its picture: plotters centres a
//! caption on one line, so a caption wider than the image loses both ends.
//! Lines are broken at spaces from a conservative estimate of a sans-serif
//! glyph's width, drawn centred, and the chart gets the area below them.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Estimated width of one sans-serif glyph, as a share of the font size.
const GLYPH_WIDTH_PER_PX: f64 = 0.6;

/// Line height, as a multiple of the font size.
const LINE_HEIGHT: f64 = 1.3;

/// Horizontal room kept free on each side of a title line, px.
const SIDE_MARGIN_PX: u32 = 12;

/// `text` broken at spaces into lines of at most `width_px` pixels at a font
/// of `font_px` pixels (a single word wider than that gets a line of its own).
pub fn wrap(text: &str, width_px: u32, font_px: u32) -> Vec<String> {
    let room = width_px.saturating_sub(2 * SIDE_MARGIN_PX) as f64;
    let per_line = ((room / (GLYPH_WIDTH_PER_PX * font_px as f64)).floor() as usize).max(1);
    let mut lines: Vec<String> = Vec::new();
    for word in text.split_whitespace() {
        match lines.last_mut() {
            Some(line) if line.chars().count() + 1 + word.chars().count() <= per_line => {
                line.push(' ');
                line.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Draws `text` wrapped and centred at the top of `area` at `font_px`, and
/// returns the area below it for the chart.
pub fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    text: &str,
    font_px: u32,
) -> anyhow::Result<DrawingArea<DB, Shift>> {
    let (width, _) = area.dim_in_pixel();
    let lines = wrap(text, width, font_px);
    let line_px = (font_px as f64 * LINE_HEIGHT).ceil() as i32;
    let style = ("sans-serif", font_px)
        .into_font()
        .into_text_style(area)
        .pos(Pos::new(HPos::Center, VPos::Top));
    for (k, line) in lines.iter().enumerate() {
        area.draw(&Text::new(
            line.clone(),
            (width as i32 / 2, 6 + k as i32 * line_px),
            style.clone(),
        ))
        .map_err(|e| anyhow::anyhow!("plot: {e}"))?;
    }
    let used = (6 + lines.len() as i32 * line_px + 4).max(0) as u32;
    Ok(area.split_vertically(used).1)
}

#[cfg(test)]
mod tests {
    use super::*;

    const BOX_TITLE: &str =
        "Merge time per cell — box: quartiles and median; whiskers: the furthest merge within 1.5 IQR; dots: beyond";

    #[test]
    fn a_long_title_on_the_narrowest_plot_wraps_into_lines_that_fit() {
        let lines = wrap(BOX_TITLE, 720, 17);
        assert!(lines.len() >= 2, "{lines:?}");
        for line in &lines {
            let px = line.chars().count() as f64 * GLYPH_WIDTH_PER_PX * 17.0;
            assert!(px <= (720 - 2 * SIDE_MARGIN_PX) as f64, "{line:?} is {px} px");
        }
        assert_eq!(lines.join(" "), BOX_TITLE, "no word lost or reordered");
    }

    #[test]
    fn a_title_that_fits_stays_on_one_line() {
        assert_eq!(
            wrap("Merge time per cell", 720, 17),
            vec!["Merge time per cell".to_string()]
        );
    }

    #[test]
    fn a_word_wider_than_the_picture_gets_a_line_of_its_own() {
        assert_eq!(wrap("a verylongword b", 60, 10), vec!["a", "verylongword", "b"]);
    }
}
