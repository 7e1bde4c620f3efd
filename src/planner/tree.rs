//! The intention-class (gap) tree search with a Bellman backup (PLANNER.md §4.3):
//! `V_0 = 0`, `V_k(A, r) = max_{i ∉ A} [ p_i(r) R + (1 − p_i(r)) γ V_{k−1}(A ∪ {i}, c_i) ]`.
//! After a failed attempt at gap `i` the search continues from its centre `c_i`,
//! so only `P(m|d)` changes with the reference: it is tabulated once per search
//! for the ego and every gap centre, and the recursion multiplies table entries.

use super::params::PlannerParams;

/// A gap as the tree sees it: its centre, `P(m|y) · P(m|g)` and the `P(m|d)` row.
#[derive(Debug, Clone)]
pub struct TreeInput {
    /// `P(m|y) P(m|g) / P(m)` per gap.
    pub base: Vec<f64>,
    /// `dist[r][i]`: `P(m|d)` of gap `i` from reference `r` (row 0: the ego,
    /// row `j + 1`: the centre of gap `j`).
    pub dist: Vec<Vec<f64>>,
}

/// Result of the search.
#[derive(Debug, Clone, PartialEq)]
pub struct TreeResult {
    /// Index of the target gap (root argmax).
    pub target: usize,
    /// Root value of each gap (its term of the root max).
    pub values: Vec<f64>,
    /// `p_i` from the ego.
    pub p_root: Vec<f64>,
}

/// Largest number of gaps the search takes (sets are `u64` bitmasks).
pub const MAX_GAPS: usize = 64;

fn p_of(input: &TreeInput, reference: usize, i: usize) -> f64 {
    (input.base[i] * input.dist[reference][i]).min(1.0)
}

fn value(input: &TreeInput, p: &PlannerParams, tried: u64, reference: usize, depth: u32) -> f64 {
    if depth == 0 {
        return 0.0;
    }
    let n = input.base.len();
    let mut best = 0.0f64;
    for i in 0..n {
        if tried & (1u64 << i) != 0 {
            continue;
        }
        let pi = p_of(input, reference, i);
        let v =
            pi * p.success_reward + (1.0 - pi) * p.discount * value(input, p, tried | (1u64 << i), i + 1, depth - 1);
        best = best.max(v);
    }
    best
}

/// Searches to `depth` (≥ 1) over the gaps of `input`; `None` without gaps.
/// Ties (within 1e-12) go to the gap nearest the ego, then the lower index.
pub fn search(input: &TreeInput, p: &PlannerParams, depth: u32, offsets_m: &[f64]) -> Option<TreeResult> {
    let n = input.base.len().min(MAX_GAPS);
    if n == 0 {
        return None;
    }
    let mut values = Vec::with_capacity(n);
    let mut p_root = Vec::with_capacity(n);
    for i in 0..n {
        let pi = p_of(input, 0, i);
        p_root.push(pi);
        values.push(pi * p.success_reward + (1.0 - pi) * p.discount * value(input, p, 1u64 << i, i + 1, depth - 1));
    }
    let mut target = 0;
    for i in 1..n {
        let (vi, vt) = (values[i], values[target]);
        let nearer = offsets_m[i].abs() < offsets_m[target].abs();
        if vi > vt + 1e-12 || ((vi - vt).abs() <= 1e-12 && nearer) {
            target = i;
        }
    }
    Some(TreeResult { target, values, p_root })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tree input from explicit `p_i(r)` values (P(m|d) rows carry them, base = 1).
    fn explicit(rows: Vec<Vec<f64>>) -> TreeInput {
        TreeInput {
            base: vec![1.0; rows[0].len()],
            dist: rows,
        }
    }

    #[test]
    fn a_tried_gap_is_not_tried_again_and_the_reward_scales_the_values() {
        // Gap 0 is hopeless from anywhere, gap 1 likely (0.6) from the ego and from itself.
        let input = explicit(vec![vec![0.0, 0.6], vec![0.0, 0.6], vec![0.0, 0.6]]);
        let p = PlannerParams::default();
        let r = search(&input, &p, 2, &[1.0, 2.0]).expect("gaps");
        assert!(
            (r.values[1] - 0.6).abs() < 1e-12,
            "after failing gap 1 only gap 0 is left: {:?}",
            r.values
        );
        let doubled = PlannerParams {
            success_reward: 2.0,
            ..p.clone()
        };
        let r = search(&input, &doubled, 1, &[1.0, 2.0]).expect("gaps");
        assert!((r.values[1] - 1.2).abs() < 1e-12, "p R with R = 2: {:?}", r.values);
        let r = search(&input, &doubled, 2, &[1.0, 2.0]).expect("gaps");
        assert!((r.values[1] - 1.2).abs() < 1e-12, "{:?}", r.values);
        let two = explicit(vec![vec![0.5, 0.5], vec![0.0, 0.5], vec![0.5, 0.0]]);
        let r = search(&two, &doubled, 2, &[1.0, 2.0]).expect("gaps");
        // 0.5 · 2 + 0.5 · 0.9 · (0.5 · 2) = 1.45 for either gap.
        assert!(
            (r.values[0] - 1.45).abs() < 1e-12 && (r.values[1] - 1.45).abs() < 1e-12,
            "{:?}",
            r.values
        );
        // Depth 3: after gaps 0 then 1 failed, neither is tried a third time.
        let retry = explicit(vec![vec![0.5, 0.0], vec![0.5, 0.0], vec![0.0, 0.5]]);
        let r = search(&retry, &p, 3, &[1.0, 2.0]).expect("gaps");
        assert!((r.values[0] - 0.5).abs() < 1e-12, "{:?}", r.values);
    }

    #[test]
    fn depth_one_is_greedy_and_depth_two_prefers_a_gap_with_back_ups() {
        let p = PlannerParams::default();
        // Gap 0: isolated, most likely (0.6), but from there nothing else is reachable.
        // Gap 1: slightly less likely (0.55); after failing there gap 2 is near (0.5).
        // Gap 2: 0.3 from the ego.
        let input = explicit(vec![
            vec![0.6, 0.55, 0.3],
            vec![0.0, 0.05, 0.05],
            vec![0.05, 0.0, 0.5],
            vec![0.05, 0.5, 0.0],
        ]);
        let offsets = [-30.0, -5.0, -12.0];
        let d1 = search(&input, &p, 1, &offsets).expect("gaps");
        let d2 = search(&input, &p, 2, &offsets).expect("gaps");
        assert_eq!(d1.target, 0, "greedy takes the most likely gap");
        assert_eq!(d2.target, 1, "depth 2 takes the gap with a good back-up");
        // Hand-computed root values at depth 2:
        // gap 0: 0.6 + 0.4·0.9·max(0.05, 0.05) = 0.618
        // gap 1: 0.55 + 0.45·0.9·max(0.05, 0.5) = 0.7525
        assert!((d2.values[0] - 0.618).abs() < 1e-12);
        assert!((d2.values[1] - 0.7525).abs() < 1e-12);
    }

    #[test]
    fn depth_three_can_differ_from_two_and_can_equal_it() {
        let p = PlannerParams::default();
        // Gap 2 is likely (0.4) with a strong back-up (gap 0, 0.8 from its centre);
        // gap 1 is hopeless by itself but from its centre gap 2 is near certain
        // (0.9), and from there gap 0 is still 0.8: only three steps see that.
        let differs = explicit(vec![
            vec![0.3, 0.0, 0.4],
            vec![0.0, 0.0, 0.1],
            vec![0.1, 0.0, 0.9],
            vec![0.8, 0.0, 0.0],
        ]);
        let offsets = [-5.0, -10.0, -15.0];
        let d2 = search(&differs, &p, 2, &offsets).expect("gaps");
        let d3 = search(&differs, &p, 3, &offsets).expect("gaps");
        // depth 2: gap 0 0.3 + 0.63·0.1 = 0.363; gap 1 0.9·0.9 = 0.81; gap 2 0.4 + 0.54·0.8 = 0.832
        assert_eq!(d2.target, 2);
        assert!((d2.values[1] - 0.81).abs() < 1e-12 && (d2.values[2] - 0.832).abs() < 1e-12);
        // depth 3: gap 1 0.9·(0.9 + 0.1·0.9·0.8) = 0.8748 beats gap 2, still 0.832
        assert_eq!(d3.target, 1);
        assert!((d3.values[1] - 0.8748).abs() < 1e-12 && (d3.values[2] - 0.832).abs() < 1e-12);
        // A back-up whose own back-ups are worthless: depth 3 adds nothing.
        let equal = explicit(vec![
            vec![0.6, 0.55, 0.3],
            vec![0.0, 0.0, 0.0],
            vec![0.0, 0.0, 0.7],
            vec![0.0, 0.0, 0.0],
        ]);
        let offsets = [-30.0, -5.0, -12.0];
        let e1 = search(&equal, &p, 1, &offsets).expect("gaps");
        let e2 = search(&equal, &p, 2, &offsets).expect("gaps");
        let e3 = search(&equal, &p, 3, &offsets).expect("gaps");
        assert_eq!((e1.target, e2.target, e3.target), (0, 1, 1));
        // gap 0 at depth 3: 0.6 + 0.4·0.9·(0.9·0.7) = 0.8268 < gap 1: 0.55 + 0.405·0.7 = 0.8335
        assert!((e3.values[0] - 0.8268).abs() < 1e-12 && (e3.values[1] - 0.8335).abs() < 1e-12);
    }

    #[test]
    fn ties_break_towards_the_nearer_gap() {
        let p = PlannerParams::default();
        let input = explicit(vec![vec![0.5, 0.5], vec![0.0, 0.0], vec![0.0, 0.0]]);
        assert_eq!(search(&input, &p, 2, &[-8.0, 3.0]).expect("gaps").target, 1);
        assert_eq!(search(&input, &p, 2, &[-3.0, 3.0]).expect("gaps").target, 0);
        assert!(search(&explicit(vec![vec![]]), &p, 1, &[]).is_none());
    }
}
