//! Baselines in identical traffic: SUMO's own lane-change models (the ego is an
//! ordinary SUMO vehicle, Rust only observes it), gap acceptance, and the
//! planner, on the same seeds.

mod common;

use densemerge::episode::{DecisionRecord, Outcome, StepObserver, StepRecord};
use densemerge::report::row::EpisodeRow;
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::scenario::{PolicyKind, Scenario};
use std::collections::BTreeMap;
use std::process::Command;

fn with_policy(file: &str, policy: PolicyKind, timeout_s: f64) -> Scenario {
    common::with(&common::bundled(file), |raw| {
        raw.timeout_s = timeout_s;
        raw.policy = policy;
    })
}

#[test]
fn every_baseline_runs_at_every_density_and_yields_a_well_formed_row() {
    for file in ["gap-2.4.toml", "gap-4.8.toml", "gap-9.6.toml"] {
        for policy in [
            PolicyKind::SumoLc2013,
            PolicyKind::SumoSl2015,
            PolicyKind::GapAcceptance,
        ] {
            let sc = with_policy(file, policy, 20.0);
            let report = run_scenario(&sc, 2001, &RunOptions::default(), Box::new(()), &mut ()).expect("runs");
            let row = EpisodeRow::new(&sc, &report);
            assert_eq!(row.policy, policy);
            assert_eq!(row.sumo_version, "1.28.0");
            // The claim of docs/results/baselines.md: no baseline collides, in any density.
            assert!([Outcome::Merged, Outcome::Timeout].contains(&row.outcome), "{row:?}");
            assert_eq!((row.collisions_own, row.collisions_sumo), (0, 0), "{row:?}");
            assert_eq!(row.merge_time_s.is_none(), row.outcome != Outcome::Merged);
            assert!(row.sim_steps > 0 && row.sim_steps <= 200);
            assert!(row.min_distance_m.is_some_and(|d| d >= 0.0), "{row:?}");
        }
    }
}

#[test]
fn gap_acceptance_merges_at_9_6_m() {
    let sc = with_policy("gap-9.6.toml", PolicyKind::GapAcceptance, 120.0);
    for seed in [2000, 2001, 2002] {
        let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
            .expect("runs")
            .result;
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}");
    }
}

/// Every car's `s` per step, until the ego first influences the traffic: a rear
/// car leaves Ignore, the safety guard takes a car (the ego's box in its path, or
/// about to be), or SUMO sees the ego in the target lane (its front point over
/// the marking).
#[derive(Default)]
struct Unperturbed {
    positions: Vec<BTreeMap<densemerge::world::CarId, f64>>,
    influenced: bool,
}

impl StepObserver for Unperturbed {
    fn on_decision(&mut self, r: &DecisionRecord) {
        let reacting = r
            .traffic
            .rear
            .is_some_and(|d| d.mode != densemerge::traffic::threshold::Mode::Ignore);
        self.influenced |= reacting || !r.traffic.handing_back.is_empty();
    }
    fn on_step(&mut self, r: &StepRecord) {
        let front_d = r.ego.d_m + 2.4 * r.ego.heading_rad.sin();
        self.influenced |= front_d > 0.0;
        self.influenced |= densemerge::traffic::guard::threatened_car(&r.ego, 4.8, 1.9, r.cars).is_some();
        if !self.influenced {
            self.positions.push(r.cars.iter().map(|c| (c.id, c.s_m)).collect());
        }
    }
}

#[test]
fn identical_seeds_give_identical_traffic_across_policies_until_the_ego_interacts() {
    let opts = RunOptions {
        observe_range_m: Some(400.0),
        ..RunOptions::default()
    };
    let mut runs = Vec::new();
    for policy in [PolicyKind::GapAcceptance, PolicyKind::SumoLc2013, PolicyKind::GameTree] {
        let sc = with_policy("gap-4.8.toml", policy, 30.0);
        let mut obs = Unperturbed::default();
        run_scenario(&sc, 2003, &opts, Box::new(()), &mut obs).expect("runs");
        runs.push((policy, obs.positions));
    }
    let common_steps = runs.iter().map(|r| r.1.len()).min().unwrap_or(0);
    assert!(common_steps >= 5, "only {common_steps} unperturbed steps");
    let (_, first) = &runs[0];
    for (policy, other) in &runs[1..] {
        for k in 0..common_steps {
            for (car, s) in &first[k] {
                if let Some(s2) = other[k].get(car) {
                    assert!((s - s2).abs() < 1e-3, "{policy:?} step {k} car {car}: {s} vs {s2}");
                }
            }
            assert!(
                first[k].keys().filter(|c| other[k].contains_key(c)).count() > 20,
                "the same cars are seen"
            );
        }
    }
}

#[test]
fn the_report_lists_every_policy_side_by_side() {
    let dir = tempfile::tempdir().expect("dir");
    let sc = format!("{:?}", common::root().join("scenarios/gap-9.6.toml").to_string_lossy());
    let spec = common::write(
        dir.path(),
        "b.toml",
        &format!(
            "scenarios = [{sc}]\npolicies = [\"gap-acceptance\", \"sumo-lc2013\", \"sumo-sl2015\", \"game-tree\"]\ndepths = [1, 2]\nseed_sets = 1\nepisodes_per_set = 1\nbase_seed = 2002\n"
        ),
    );
    let out = dir.path().join("b.csv");
    let status = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("batch")
        .arg(&spec)
        .arg("--out")
        .arg(&out)
        .status()
        .expect("batch");
    assert!(status.success());
    let rows = std::fs::read_to_string(&out).expect("csv");
    assert_eq!(
        rows.lines().count(),
        1 + 5,
        "gap acceptance, two SUMO models, planner at two depths"
    );
    let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("report")
        .arg(&out)
        .arg("--out-dir")
        .arg(dir.path().join("r"))
        .output()
        .expect("report");
    assert!(o.status.success());
    let md = String::from_utf8_lossy(&o.stdout);
    for name in [
        "| gap-acceptance |",
        "| sumo-lc2013 |",
        "| sumo-sl2015 |",
        "| game-tree d1 |",
        "| game-tree d2 |",
    ] {
        assert!(md.contains(name), "{name} missing in\n{md}");
    }
}

#[test]
fn sumo_s_own_models_time_out_in_dense_traffic() {
    for policy in [PolicyKind::SumoLc2013, PolicyKind::SumoSl2015] {
        let sc = with_policy("gap-2.4.toml", policy, 60.0);
        for seed in [2001, 2002] {
            let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
                .expect("runs")
                .result;
            assert_eq!(r.outcome, Outcome::Timeout, "{policy:?} seed {seed}: {r:?}");
            assert_eq!((r.collisions_own, r.collisions_sim), (0, 0));
        }
    }
}

#[test]
fn lc_keys_reach_sumo_and_are_read_back_from_it() {
    let sc = common::with(&common::bundled("gap-4.8.toml"), |raw| {
        raw.policy = PolicyKind::SumoLc2013;
        raw.sumo_lc.lc_assertive = 3.5;
    });
    let dir = tempfile::tempdir().expect("dir");
    let routes = common::write(dir.path(), "ego.rou.xml", &densemerge::runner::routes_for(&sc, 5));
    let venv = std::env::var_os("DENSEMERGE_VENV").map_or(common::root().join(".venv"), std::path::PathBuf::from);
    let site = std::fs::read_dir(venv.join("lib"))
        .expect("venv lib")
        .filter_map(|e| e.ok().map(|e| e.path().join("site-packages")))
        .find(|p| p.is_dir())
        .expect("site-packages");
    let script = format!(
        "import libsumo\nlibsumo.start(['sumo', '-c', {cfg:?}, '--route-files', {rou:?}, '--no-step-log', 'true', '--no-warnings', 'true'])\nlibsumo.simulationStep()\nprint(libsumo.vehicle.getParameter('ego', 'laneChangeModel.lcAssertive'))\nlibsumo.close()\n",
        cfg = sc.sumocfg().to_string_lossy(),
        rou = routes.to_string_lossy(),
    );
    let out = Command::new(venv.join("bin/python"))
        .arg("-c")
        .arg(script)
        .env("SUMO_HOME", site.join("sumo"))
        .output()
        .expect("python runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let values: Vec<f64> = text.split_whitespace().filter_map(|v| v.parse().ok()).collect();
    assert_eq!(values, [3.5], "SUMO's ego has lcAssertive as given: {text}");
}

/// Every car's `s` per step, for cars more than 10 m ahead of the ego's front
/// all episode long (nobody reacts to a car behind it, so the ego never meets them).
#[derive(Default)]
struct AheadOfTheEgo {
    positions: Vec<BTreeMap<densemerge::world::CarId, f64>>,
}

impl StepObserver for AheadOfTheEgo {
    fn on_step(&mut self, r: &StepRecord) {
        let front = r.ego.s_m + 2.4;
        self.positions.push(
            r.cars
                .iter()
                .filter(|c| c.rear_s_m() > front + 10.0)
                .map(|c| (c.id, c.s_m))
                .collect(),
        );
    }
}

#[test]
fn cars_the_ego_never_meets_drive_the_same_whatever_the_policy() {
    let opts = RunOptions {
        observe_range_m: Some(300.0),
        ..RunOptions::default()
    };
    let mut runs = Vec::new();
    for policy in [PolicyKind::GapAcceptance, PolicyKind::GameTree, PolicyKind::SumoLc2013] {
        let sc = with_policy("gap-4.8.toml", policy, 20.0);
        let mut obs = AheadOfTheEgo::default();
        run_scenario(&sc, 2004, &opts, Box::new(()), &mut obs).expect("runs");
        runs.push((policy, obs.positions));
    }
    let steps = runs.iter().map(|r| r.1.len()).min().unwrap_or(0);
    assert!(steps > 50, "{steps} common steps");
    let (_, first) = &runs[0];
    let mut compared = 0;
    for (policy, other) in &runs[1..] {
        for k in 0..steps {
            for (car, s) in &first[k] {
                if let Some(s2) = other[k].get(car) {
                    assert!((s - s2).abs() < 1e-6, "{policy:?} step {k} {car:?}: {s} vs {s2}");
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 1000, "{compared} positions compared");
}

/// SUMO's LC2013 changes lanes within one step unless `--lanechange.duration`
/// is given (`sumo_lc.lane_change_duration_s`): in the published C-IDM world
/// (c = 1, seed 95001) its ego was wholly in the target lane 0.1 s after it
/// left the ramp, 4.2 m sideways; crossing over 2 s it merges later, and only
/// the sumo-lc2013 policy's SUMO gets the option.
#[test]
fn lc2013_with_a_lane_change_duration_crosses_over_time() {
    let merge_time = |duration_s: f64, policy: PolicyKind| {
        let sc = common::with(&common::bundled("cidm-published.toml"), |raw| {
            raw.policy = policy;
            raw.cidm.c = Some(1.0);
            raw.sumo_lc.lane_change_duration_s = duration_s;
        });
        let report = run_scenario(&sc, 95001, &RunOptions::default(), Box::new(()), &mut ()).expect("runs");
        let row = EpisodeRow::new(&sc, &report);
        assert_eq!(row.outcome, Outcome::Merged, "{row:?}");
        row.merge_time_s.expect("merged")
    };
    let (instant, over_2_s) = (
        merge_time(0.0, PolicyKind::SumoLc2013),
        merge_time(2.0, PolicyKind::SumoLc2013),
    );
    assert!(over_2_s >= instant + 1.0, "{instant} s → {over_2_s} s");
    let rust_ego = merge_time(0.0, PolicyKind::GapAcceptance);
    assert_eq!(
        merge_time(2.0, PolicyKind::GapAcceptance),
        rust_ego,
        "Rust's ego ignores the key"
    );
}

/// SL2015 needs SUMO's sublane model, which refuses a vType that names
/// LC2013: every row of `sumo-sl2015` on a bundled SUMO demand was an error
/// ("Lane change model 'LC2013' is not compatible with sublane simulation").
/// The bundled demands leave the model to SUMO (LC2013 without the sublane
/// model, SL2015 with it), and SL2015 merges in the published world.
#[test]
fn sumo_sl2015_runs_on_the_bundled_sumo_demand() {
    let sc = common::with(&common::bundled("cidm-published.toml"), |raw| {
        raw.policy = PolicyKind::SumoSl2015;
        raw.cidm.c = Some(1.0);
    });
    let report = run_scenario(&sc, 95001, &RunOptions::default(), Box::new(()), &mut ()).expect("runs");
    let row = EpisodeRow::new(&sc, &report);
    assert_eq!(row.outcome, Outcome::Merged, "{row:?}");
    for demand in [
        "point/point.rou.xml",
        "onramp/onramp.rou.xml",
        "osm-junction/junction.rou.xml",
    ] {
        let text = std::fs::read_to_string(common::root().join("sumo_nets").join(demand)).expect("demand");
        assert!(!text.contains("laneChangeModel"), "{demand} names a lane-change model");
    }
}
