//! Box-plot statistics of a sample, Tukey's way: quartiles (linear
//! interpolation between order statistics), whiskers at the most extreme data
//! point within 1.5 IQR of the box, and every point beyond them. Whiskers are
//! always data: a cell whose fastest merge took 6 s has its lower whisker at 6 s
//! or above, never at 0.

use crate::stats::quantile;

/// The statistics of one box.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxStats {
    /// First quartile.
    pub q1: f64,
    /// Median.
    pub median: f64,
    /// Third quartile.
    pub q3: f64,
    /// Lower whisker: the smallest value ≥ q1 − 1.5 IQR.
    pub lo_whisker: f64,
    /// Upper whisker: the largest value ≤ q3 + 1.5 IQR.
    pub hi_whisker: f64,
    /// The values beyond the whiskers, ascending.
    pub outliers: Vec<f64>,
}

/// The box of `values` (`None` for an empty sample).
pub fn box_stats(values: &[f64]) -> Option<BoxStats> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let (q1, median, q3) = (quantile(&v, 0.25), quantile(&v, 0.5), quantile(&v, 0.75));
    let iqr = q3 - q1;
    let (lo_fence, hi_fence) = (q1 - 1.5 * iqr, q3 + 1.5 * iqr);
    let inside = || v.iter().copied().filter(|&x| x >= lo_fence && x <= hi_fence);
    Some(BoxStats {
        q1,
        median,
        q3,
        lo_whisker: inside().fold(f64::INFINITY, f64::min),
        hi_whisker: inside().fold(f64::NEG_INFINITY, f64::max),
        outliers: v.iter().copied().filter(|&x| x < lo_fence || x > hi_fence).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whiskers_are_data_points_within_one_and_a_half_iqr() {
        // 1..=9 and 30: q1 = 3.25, q3 = 7.75, IQR 4.5, fences −3.5 and 14.5.
        let v = [6.0, 1.0, 2.0, 3.0, 4.0, 5.0, 7.0, 8.0, 9.0, 30.0];
        let b = box_stats(&v).expect("a box");
        assert_eq!((b.q1, b.median, b.q3), (3.25, 5.5, 7.75));
        assert_eq!((b.lo_whisker, b.hi_whisker), (1.0, 9.0));
        assert_eq!(b.outliers, vec![30.0]);
    }

    #[test]
    fn a_cell_of_slow_merges_has_its_lower_whisker_at_its_fastest_merge() {
        let b = box_stats(&[6.2, 7.0, 7.5, 9.1]).expect("a box");
        assert_eq!(b.lo_whisker, 6.2, "not 0 and not the fence q1 − 1.5 IQR");
        assert_eq!(b.hi_whisker, 9.1);
        assert!(b.outliers.is_empty());
        let one = box_stats(&[4.0]).expect("a box");
        assert_eq!(
            (one.q1, one.median, one.q3, one.lo_whisker, one.hi_whisker),
            (4.0, 4.0, 4.0, 4.0, 4.0)
        );
        assert_eq!(box_stats(&[]), None);
    }
}
