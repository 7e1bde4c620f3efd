//! The game-tree planner end to end in SUMO with the threshold model, and its
//! decision record.

mod common;

use densemerge::episode::Outcome;
use densemerge::report::decisions::SharedRows;
use densemerge::runner::{run_scenario, RunOptions};
use std::collections::BTreeMap;

#[test]
fn twenty_episodes_per_density_at_depth_two_all_merge_without_collision() {
    for file in ["gap-2.4.toml", "gap-4.8.toml", "gap-9.6.toml"] {
        let sc = common::with(&common::bundled(file), |raw| raw.depth = 2);
        for seed in 1..=20 {
            let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
                .expect("episode runs")
                .result;
            assert_eq!(r.outcome, Outcome::Merged, "{file} seed {seed}");
            assert!(r.merge_time_s.is_some_and(|t| t < sc.timeout_s()));
            assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{file} seed {seed}");
        }
    }
}

#[test]
fn every_replan_has_one_explained_choice() {
    let sc = common::bundled("gap-2.4.toml");
    let rows = SharedRows::default();
    run_scenario(&sc, 3, &RunOptions::default(), Box::new(rows.clone()), &mut ()).expect("runs");
    let rows = rows.0.borrow();
    let mut by_time: BTreeMap<String, Vec<_>> = BTreeMap::new();
    for r in rows.iter() {
        by_time.entry(r.time_s.clone()).or_default().push(r);
    }
    assert!(by_time.len() > 2, "replans every second");
    for (t, rs) in &by_time {
        let chosen: Vec<_> = rs.iter().filter(|r| r.chosen == "yes").collect();
        assert_eq!(chosen.len(), 1, "one choice at {t}");
        let c = chosen[0];
        if c.intention != "fallback" && !c.agent.is_empty() {
            assert_eq!((c.admissible.as_str(), c.frontier.as_str()), ("yes", "yes"), "at {t}");
            let best = rs
                .iter()
                .filter(|r| r.frontier == "yes")
                .map(|r| r.l1.parse::<f64>().expect("l1"))
                .fold(f64::MIN, f64::max);
            assert!(
                c.l1.parse::<f64>().expect("l1") >= best - 1e-4,
                "max L1 on the frontier at {t}"
            );
        }
        if c.intention == "fallback" {
            assert!(
                rs.iter().all(|r| r.admissible != "yes"),
                "fallback only when nothing is admissible at {t}"
            );
        }
        assert!(rs.iter().all(|r| r.target_follower == rs[0].target_follower));
    }
    // The planner did interact: some intention other than holding was chosen.
    assert!(rows.iter().any(|r| r.chosen == "yes" && r.intention != "hold"));
}

#[test]
fn every_interaction_mode_merges_in_sumo_without_collision() {
    use densemerge::planner::params::InteractionMode;
    for mode in [InteractionMode::AllGaps, InteractionMode::Joint] {
        for file in ["gap-4.8.toml", "gap-9.6.toml"] {
            let sc = common::with(&common::bundled(file), |raw| raw.planner.ablation.interaction = mode);
            for seed in 1..=3 {
                let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
                    .expect("runs")
                    .result;
                assert_eq!(r.outcome, Outcome::Merged, "{mode:?} {file} seed {seed}");
                assert_eq!(
                    (r.collisions_own, r.collisions_sim),
                    (0, 0),
                    "{mode:?} {file} seed {seed}"
                );
            }
        }
    }
}
