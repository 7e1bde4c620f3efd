//! Small multiples along a sweep's axes: which axis makes the panel rows,
//! which the panel columns, which runs along each panel's x axis and which
//! picks the colour ([`choose`]), and the outcomes of the rows gathered into
//! that grid ([`FacetGrid`]). Axes given none of the four are pooled.

use super::axes::Axis;
use super::groups::GroupKey;
use super::row::EpisodeRow;
use crate::episode::Outcome;

/// The most values an axis may have to make panel rows or columns.
pub const MAX_PANEL_SIDE: usize = 8;
/// The most values an axis may have to pick colours.
pub const MAX_COLOURS: usize = 8;

/// Which axis goes where (`None`: nothing, one panel row, column, x value or colour).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FacetLayout {
    /// Panel rows.
    pub rows: Option<Axis>,
    /// Panel columns.
    pub cols: Option<Axis>,
    /// Along each panel's x axis.
    pub x: Option<Axis>,
    /// The colour of a series.
    pub colour: Option<Axis>,
}

impl FacetLayout {
    /// The slots in order rows, columns, x, colour.
    pub fn slots(&self) -> [Option<&Axis>; 4] {
        [
            self.rows.as_ref(),
            self.cols.as_ref(),
            self.x.as_ref(),
            self.colour.as_ref(),
        ]
    }

    /// Panel rows and columns (at least 1 each).
    pub fn grid(&self) -> (usize, usize) {
        let side = |a: &Option<Axis>| a.as_ref().map_or(1, |a| a.values.len());
        (side(&self.rows), side(&self.cols))
    }

    /// Number of x values and of colours (at least 1 each).
    pub fn series(&self) -> (usize, usize) {
        let side = |a: &Option<Axis>| a.as_ref().map_or(1, |a| a.values.len());
        (side(&self.x), side(&self.colour))
    }

    /// The names of the pooled axes among `axes`.
    pub fn pooled<'a>(&self, axes: &'a [Axis]) -> Vec<&'a str> {
        axes.iter()
            .filter(|a| !self.slots().iter().flatten().any(|s| s.key == a.key))
            .map(|a| a.key.name())
            .collect()
    }
}

fn take(free: &mut Vec<Axis>, pick: impl Fn(&Axis) -> bool) -> Option<Axis> {
    let at = free.iter().position(pick)?;
    Some(free.remove(at))
}

/// The layout for `axes`: the keys `asked` (`--facet`) fill rows, columns, x
/// and colour in that order; the slots left are filled from the other axes:
/// colour the policy (else the interaction mode, the depth), x the traffic
/// speed (else the gap, else the numeric axis with the most values), then
/// columns and rows the axes with the most values that fit a side of the grid.
pub fn choose(axes: &[Axis], asked: &[GroupKey]) -> Result<FacetLayout, String> {
    if asked.len() > 4 {
        return Err(format!(
            "expected at most 4 axes (rows, columns, x, colour), got {}",
            asked.len()
        ));
    }
    let mut free: Vec<Axis> = axes.to_vec();
    let mut given: Vec<Axis> = Vec::new();
    for key in asked {
        let Some(axis) = take(&mut free, |a| &a.key == key) else {
            let names: Vec<&str> = axes.iter().map(|a| a.key.name()).collect();
            return Err(format!(
                "'{}' is not an axis these rows vary along (they vary along: {})",
                key.name(),
                if names.is_empty() {
                    "none".to_string()
                } else {
                    names.join(", ")
                }
            ));
        };
        given.push(axis);
    }
    let mut given = given.into_iter();
    let (rows, cols, x, colour) = (given.next(), given.next(), given.next(), given.next());
    let explicit = asked.len();
    let colour = colour.or_else(|| {
        (explicit < 4)
            .then(|| {
                [GroupKey::Policy, GroupKey::Interaction, GroupKey::Depth]
                    .iter()
                    .find_map(|k| take(&mut free, |a| &a.key == k && a.values.len() <= MAX_COLOURS))
            })
            .flatten()
    });
    let x = x.or_else(|| {
        (explicit < 3)
            .then(|| {
                take(&mut free, |a| a.key == GroupKey::Speed)
                    .or_else(|| take(&mut free, |a| a.key == GroupKey::Gap))
                    .or_else(|| {
                        let most = free.iter().filter(|a| a.is_numeric()).map(|a| a.values.len()).max()?;
                        take(&mut free, |a| a.is_numeric() && a.values.len() == most)
                    })
            })
            .flatten()
    });
    let mut side = |allowed: bool| -> Option<Axis> {
        if !allowed {
            return None;
        }
        let most = free
            .iter()
            .map(|a| a.values.len())
            .filter(|&n| n <= MAX_PANEL_SIDE)
            .max()?;
        take(&mut free, |a| a.values.len() == most)
    };
    let cols = cols.or_else(|| side(explicit < 2));
    let rows = rows.or_else(|| side(explicit < 1));
    Ok(FacetLayout { rows, cols, x, colour })
}

/// The outcomes of one panel's series at one x value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Point {
    /// Episodes.
    pub episodes: usize,
    /// Merged episodes.
    pub merged: usize,
    /// Merge times of the merged ones, s.
    pub merge_times_s: Vec<f64>,
}

/// The rows gathered into a layout's panels: `points[panel][colour][x]`,
/// panels row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct FacetGrid {
    /// The layout.
    pub layout: FacetLayout,
    /// Per panel, per colour, per x value.
    pub points: Vec<Vec<Vec<Point>>>,
}

fn index_of(axis: &Option<Axis>, row: &EpisodeRow) -> usize {
    axis.as_ref()
        .and_then(|a| a.position(&a.key.value_of(row)))
        .unwrap_or(0)
}

impl FacetGrid {
    /// `rows` gathered under `layout`.
    pub fn new(layout: FacetLayout, rows: &[EpisodeRow]) -> Self {
        let (panel_rows, panel_cols) = layout.grid();
        let (xs, colours) = layout.series();
        let mut points = vec![vec![vec![Point::default(); xs]; colours]; panel_rows * panel_cols];
        for r in rows {
            let panel = index_of(&layout.rows, r) * panel_cols + index_of(&layout.cols, r);
            let p = &mut points[panel][index_of(&layout.colour, r)][index_of(&layout.x, r)];
            p.episodes += 1;
            if r.outcome == Outcome::Merged {
                p.merged += 1;
                p.merge_times_s.extend(r.merge_time_s);
            }
        }
        Self { layout, points }
    }

    /// The caption of panel `i`: its row and column values.
    pub fn caption(&self, i: usize) -> String {
        let (_, panel_cols) = self.layout.grid();
        let part = |axis: &Option<Axis>, k: usize| axis.as_ref().map(|a| format!("{} = {}", a.key.name(), a.values[k]));
        [
            part(&self.layout.rows, i / panel_cols),
            part(&self.layout.cols, i % panel_cols),
        ]
        .into_iter()
        .flatten()
        .collect::<Vec<_>>()
        .join(" · ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(key: GroupKey, n: usize) -> Axis {
        Axis {
            key,
            values: (0..n).map(|i| i.to_string()).collect(),
        }
    }

    fn envelope_axes() -> Vec<Axis> {
        vec![
            axis(GroupKey::Scenario, 3),
            axis(GroupKey::Policy, 2),
            axis(GroupKey::Depth, 3),
            axis(GroupKey::Gap, 5),
            axis(GroupKey::Speed, 5),
            Axis {
                key: GroupKey::Axis("regime".into()),
                values: ["paper", "yield", "block", "none"].map(String::from).to_vec(),
            },
            Axis {
                key: GroupKey::Axis("wave".into()),
                values: ["off", "on"].map(String::from).to_vec(),
            },
        ]
    }

    #[test]
    fn the_envelope_is_drawn_by_policy_along_speed_in_panels_of_gap_and_regime() {
        let axes = envelope_axes();
        let l = choose(&axes, &[]).unwrap();
        let name = |a: &Option<Axis>| a.as_ref().map(|a| a.key.name().to_string());
        assert_eq!(name(&l.colour).as_deref(), Some("policy"));
        assert_eq!(name(&l.x).as_deref(), Some("speed (m/s)"));
        assert_eq!(name(&l.cols).as_deref(), Some("gap (m)"));
        // Of the 3-valued (scenario, depth) and 4-valued regime, the most values first.
        assert_eq!(name(&l.rows).as_deref(), Some("regime"));
        assert_eq!(l.pooled(&axes), ["scenario", "depth", "wave"]);
        assert_eq!(l.grid(), (4, 5));
    }

    #[test]
    fn asked_axes_take_their_slots_and_the_rest_is_filled_around_them() {
        let axes = envelope_axes();
        let l = choose(&axes, &[GroupKey::Depth, GroupKey::Axis("regime".into())]).unwrap();
        assert_eq!(l.rows.as_ref().unwrap().key, GroupKey::Depth);
        assert_eq!(l.cols.as_ref().unwrap().key, GroupKey::Axis("regime".into()));
        assert_eq!(l.x.as_ref().unwrap().key, GroupKey::Speed);
        assert_eq!(l.colour.as_ref().unwrap().key, GroupKey::Policy);
        let err = choose(&axes, &[GroupKey::Interaction]).unwrap_err();
        assert!(
            err.contains("'interaction' is not an axis") && err.contains("regime"),
            "{err}"
        );
        // Too many values for a side: an axis of 30 cases is pooled, not drawn as 30 panels.
        let wide = vec![axis(GroupKey::Scenario, 30), axis(GroupKey::Depth, 2)];
        let l = choose(&wide, &[]).unwrap();
        assert_eq!(l.colour.as_ref().unwrap().key, GroupKey::Depth);
        assert!(l.rows.is_none() && l.cols.is_none(), "{l:?}");
        assert_eq!(
            l.x.as_ref().unwrap().key,
            GroupKey::Scenario,
            "numeric: the most values"
        );
    }

    #[test]
    fn rows_land_in_their_panel_series_and_x() {
        let axes = envelope_axes();
        let l = choose(&axes, &[]).unwrap();
        let row = EpisodeRow {
            case: "regime=block wave=on".into(),
            gap_mean_m: Some(3.0),
            traffic_speed_mps: 4.0,
            outcome: Outcome::Merged,
            merge_time_s: Some(7.0),
            ..EpisodeRow::default()
        };
        let g = FacetGrid::new(l, &[row]);
        // regime "block" is row 2; gap "3" is column 3 of 5; speed "4" is x 4; policy "0"… is not a
        // value, so colour 0.
        let p = &g.points[2 * 5 + 3][0][4];
        assert_eq!((p.episodes, p.merged, p.merge_times_s.clone()), (1, 1, vec![7.0]));
        assert_eq!(g.caption(2 * 5 + 3), "regime = block · gap (m) = 3");
    }
}
