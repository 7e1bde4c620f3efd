//! Episodes in the real SUMO through libsumo: traffic gaps, ego placement,
//! collision detection, the gap-acceptance baseline and determinism.

mod common;

use densemerge::episode::{EgoDriver, SafetyFilters};
use densemerge::episode::{FnObserver, Outcome};
use densemerge::policy::Scripted;
use densemerge::runner::{make_policy, run_in_sumo, run_scenario, RunOptions};
use densemerge::scenario::{PolicyKind, TrafficModelKind};
use densemerge::vehicle::bicycle::BicycleInput;
use densemerge::vehicle::tracking::{steer_towards_offset, TrackingGains};
use std::process::Command;

#[test]
fn each_density_holds_its_gaps_in_the_merge_zone() {
    for file in ["gap-2.4.toml", "gap-4.8.toml", "gap-9.6.toml"] {
        assert_gaps_held(file, &common::bundled_with_timeout(file, 30.0));
    }
}

/// Envelope network 2 (ego lane on the left, 100 m zone): `densemerge net`
/// had made its merge lanes 106.4 m long for a 100 m shape, and SUMO's 1.5 m
/// queue measured 0.9 m gaps there (38635f4). Regenerated, and positions in
/// SUMO's lane length, it holds them.
#[test]
fn envelope_network_2_holds_its_gaps_at_1_5_m() {
    let sc = common::with(&common::bundled("envelope/env2.toml"), |raw| {
        raw.timeout_s = 20.0;
        raw.traffic.speed_mps = 3.5;
        raw.traffic.gap_mean_m = 1.5;
        raw.traffic.gap_noise_m = 0.25;
    });
    assert_gaps_held("envelope/env2.toml at 1.5 m", &sc);
}

/// Runs `sc` with the ego holding its lane and checks the gaps SUMO's cars keep
/// in the merge zone against the scenario's distribution.
fn assert_gaps_held(file: &str, sc: &densemerge::scenario::Scenario) {
    {
        let zone_end = sc.network().ego_lane_end_s_m;
        let mut gaps = Vec::new();
        let mut obs = FnObserver(|r: &densemerge::episode::StepRecord| {
            let in_zone: Vec<_> = r
                .cars
                .iter()
                .filter(|c| c.rear_s_m() >= 0.0 && c.front_s_m() <= zone_end)
                .collect();
            for w in in_zone.windows(2) {
                gaps.push(w[1].rear_s_m() - w[0].front_s_m());
            }
        });
        // Keep the ego in its lane, at traffic speed: nothing interacts.
        let mut hold = Scripted(|_: &densemerge::world::WorldView| BicycleInput::default());
        let opts = RunOptions {
            observe_range_m: Some(400.0),
            ..RunOptions::default()
        };
        let report = run_in_sumo(
            sc,
            11,
            &opts,
            EgoDriver::Rust(&mut hold),
            &mut (),
            SafetyFilters::new(None),
            &mut obs,
        )
        .expect("episode runs");
        assert_eq!(report.result.outcome, Outcome::Timeout, "{file}");
        let n = gaps.len() as f64;
        let mean = gaps.iter().sum::<f64>() / n;
        let sd = (gaps.iter().map(|g| (g - mean).powi(2)).sum::<f64>() / n).sqrt();
        let (m, noise) = (sc.traffic().gap_mean_m, sc.traffic().gap_noise_m);
        assert!(
            (mean - m).abs() <= 0.1 * m,
            "{file}: measured mean gap {mean:.3} vs {m}"
        );
        // Uniform noise of half-width `noise` has sd noise/sqrt(3); the spread must show.
        let expected_sd = noise / 3f64.sqrt();
        assert!(
            sd > 0.5 * expected_sd && sd < 1.5 * expected_sd,
            "{file}: sd {sd:.3} vs {expected_sd:.3}"
        );
        let (lo, hi) = gaps
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &g| (a.min(g), b.max(g)));
        assert!(
            lo >= m - noise - 0.05 && hi <= m + noise + 0.05,
            "{file}: gaps in [{lo:.3}, {hi:.3}]"
        );
    }
}

#[test]
fn a_headless_episode_runs_sumos_cpp_library_and_never_imports_pythons_libsumo() {
    let sc = common::bundled_with_timeout("gap-9.6.toml", 3.0);
    let mut steps = 0;
    let mut obs = FnObserver(|_: &densemerge::episode::StepRecord| steps += 1);
    run_scenario(&sc, 1, &RunOptions::default(), Box::new(()), &mut obs).expect("episode runs");
    assert!(steps > 10, "{steps} steps");
    let maps = std::fs::read_to_string("/proc/self/maps").expect("this process's mappings");
    assert!(maps.contains("/libsumocpp.so"), "SUMO's C++ library is not mapped");
    // The Python module is a second copy of SUMO; in this process its symbols
    // would resolve to the C++ library's.
    use pyo3::types::PyAnyMethods;
    let imported: Vec<String> = pyo3::Python::attach(|py| -> pyo3::PyResult<Vec<String>> {
        let modules = py.import("sys")?.getattr("modules")?;
        let mut found = Vec::new();
        for name in ["libsumo", "libsumo._libsumo", "traci"] {
            if modules.contains(name)? {
                found.push(name.to_string());
            }
        }
        Ok(found)
    })
    .expect("sys.modules");
    assert!(imported.is_empty(), "imported by a headless episode: {imported:?}");
}

#[test]
fn the_ego_is_where_rust_put_it_every_step() {
    let sc = common::bundled_with_timeout("gap-9.6.toml", 20.0);
    let mut worst: f64 = 0.0;
    let mut steps = 0;
    let mut obs = FnObserver(|r: &densemerge::episode::StepRecord| {
        let got = r.ego_reported.expect("SUMO has the ego");
        worst = worst.max((got.x_m - r.ego_pose.x_m).hypot(got.y_m - r.ego_pose.y_m));
        steps += 1;
    });
    run_scenario(&sc, 3, &RunOptions::default(), Box::new(()), &mut obs).expect("episode runs");
    assert!(steps > 10);
    assert!(worst < 0.01, "largest placement error {worst} m");
}

#[test]
fn a_scripted_side_swipe_is_a_collision_by_the_own_check() {
    let sc = common::bundled_with_timeout("gap-2.4.toml", 30.0);
    let bike = sc.ego().bicycle;
    let gains = TrackingGains::default();
    // Steer straight into the dense target lane at traffic speed.
    let mut swipe = Scripted(move |v: &densemerge::world::WorldView| BicycleInput {
        accel_mps2: 0.0,
        steer_rad: steer_towards_offset(&bike, &gains, v.ego.d_m, v.ego.heading_rad, v.ego.speed_mps, 1.85),
    });
    let report = run_in_sumo(
        &sc,
        5,
        &RunOptions::default(),
        EgoDriver::Rust(&mut swipe),
        &mut (),
        SafetyFilters::new(None),
        &mut (),
    )
    .expect("episode runs");
    let r = report.result;
    assert_eq!(r.outcome, Outcome::Collision);
    assert!(r.collisions_own >= 1);
    assert_eq!(r.min_distance_m, 0.0);
    assert!(
        r.sim_steps < 60,
        "contact within a few seconds, took {} steps",
        r.sim_steps
    );
    eprintln!(
        "side swipe: own check {} contact(s), SUMO reported {}",
        r.collisions_own, r.collisions_sim
    );
}

#[test]
fn gap_acceptance_merges_at_9_6_m_and_times_out_at_2_4_m() {
    // Against SUMO's IDM alone (nobody reacts to the ego) it always merges at 9.6 m.
    let sparse = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance;
        raw.traffic.model = TrafficModelKind::Idm;
    });
    for seed in 1..=5 {
        let mut policy = make_policy(&sparse).expect("a Rust policy");
        let r = run_in_sumo(
            &sparse,
            seed,
            &RunOptions::default(),
            EgoDriver::Rust(policy.as_mut()),
            &mut (),
            SafetyFilters::new(None),
            &mut (),
        )
        .expect("runs")
        .result;
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0));
        assert!(r.merge_time_s.is_some_and(|t| t > 0.0 && t < 60.0));
    }
    // Against the threshold model's blocking cars it still merges mostly, never collides.
    let sparse = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance
    });
    let mut merged = 0;
    for seed in 1..=10 {
        let r = run_scenario(&sparse, seed, &RunOptions::default(), Box::new(()), &mut ())
            .expect("runs")
            .result;
        assert_ne!(r.outcome, Outcome::Collision, "seed {seed}");
        assert_eq!(
            (r.collisions_own, r.collisions_sim),
            (0, 0),
            "seed {seed}: no contact by either check: {r:?}"
        );
        merged += usize::from(r.outcome == Outcome::Merged);
    }
    assert!(merged >= 6, "merged {merged} of 10");
    let dense = common::with(&common::bundled("gap-2.4.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance
    });
    let r = run_scenario(&dense, 1, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_eq!(
        r.outcome,
        Outcome::Timeout,
        "the baseline waits indefinitely in dense traffic"
    );
    assert_eq!(r.sim_steps, 1200);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

fn csv_without_wall_columns(path: &std::path::Path) -> String {
    let text = std::fs::read_to_string(path).expect("csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let keep: Vec<usize> = (0..header.len()).filter(|&i| !header[i].starts_with("wall_")).collect();
    std::iter::once(header.join(","))
        .chain(lines.map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            keep.iter().map(|&i| cells[i]).collect::<Vec<_>>().join(",")
        }))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn same_scenario_and_seed_give_identical_csv() {
    let dir = tempfile::tempdir().expect("dir");
    let scenario = common::root().join("scenarios/gap-9.6.toml");
    let mut outs = Vec::new();
    for i in 0..2 {
        let out = dir.path().join(format!("run{i}.csv"));
        let status = Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .arg("run")
            .arg(&scenario)
            .args(["--seed", "7", "--out"])
            .arg(&out)
            .status()
            .expect("binary runs");
        assert!(status.success());
        outs.push(csv_without_wall_columns(&out));
    }
    assert_eq!(outs[0], outs[1]);
    assert!(
        outs[0].contains("gap-9.6,,,7,game-tree"),
        "scenario, empty case and seed set, seed: {}",
        outs[0]
    );
}

#[test]
fn fcd_output_is_sumo_xml_with_the_ego() {
    let dir = tempfile::tempdir().expect("dir");
    let fcd = dir.path().join("fcd.xml");
    let status = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("run")
        .arg(common::root().join("scenarios/gap-9.6.toml"))
        .arg("--fcd")
        .arg(&fcd)
        .arg("--out")
        .arg(dir.path().join("row.csv"))
        .status()
        .expect("binary runs");
    assert!(status.success());
    let text = std::fs::read_to_string(&fcd).expect("fcd written");
    let doc = roxmltree::Document::parse(&text).expect("valid XML");
    assert!(doc.root_element().has_tag_name("fcd-export"));
    let ego_points = doc
        .descendants()
        .filter(|n| n.has_tag_name("vehicle") && n.attribute("id") == Some("ego"))
        .count();
    assert!(ego_points > 10, "{ego_points} ego samples");
}

#[test]
fn at_time_zero_every_car_and_the_ego_are_where_the_scenario_puts_them() {
    use densemerge::episode::{DecisionRecord, FnDecisionObserver};
    use densemerge::runner::traffic_queue;
    let sc = common::bundled_with_timeout("gap-2.4.toml", 1.0);
    let seed = 11;
    let planned: std::collections::BTreeMap<_, _> = traffic_queue(&sc, seed)
        .into_iter()
        .map(|c| (c.id, c.front_s_m))
        .collect();
    let mut first: Option<(densemerge::world::EgoState, Vec<densemerge::world::CarState>)> = None;
    let mut obs = FnDecisionObserver(|r: &DecisionRecord| {
        if first.is_none() {
            first = Some((r.ego, r.visible.to_vec()));
        }
    });
    let opts = RunOptions {
        observe_range_m: Some(60.0),
        ..RunOptions::default()
    };
    run_scenario(&sc, seed, &opts, Box::new(()), &mut obs).expect("runs");
    let (ego, cars) = first.expect("a first decision");
    assert!(cars.len() > 5, "{} cars seen", cars.len());
    for c in &cars {
        let want = planned[&c.id];
        assert!(
            (c.front_s_m() - want).abs() < 1e-3,
            "{:?}: front at {} m, planned {want} m",
            c.id,
            c.front_s_m()
        );
        assert!(
            (c.d_m - 1.85).abs() < 1e-3,
            "{:?} on the target lane's centre: d = {}",
            c.id,
            c.d_m
        );
    }
    let net = sc.network();
    let front = ego.s_m + sc.ego().length_m / 2.0;
    let want = net.ego_lane_start_s_m + sc.ego().start_offset_m + sc.ego().length_m;
    assert!(
        (front - want).abs() < 1e-3,
        "ego front at {front} m, the scenario puts it at {want} m"
    );
    assert!(
        (ego.d_m + net.ego_lane.width_m / 2.0).abs() < 1e-3,
        "ego on its lane's centre: d = {}",
        ego.d_m
    );
}

/// The ego, straddling with its front point over the marking (so SUMO has it on
/// the target lane), accelerates into the car ahead of it.
fn rear_end_into_the_leader(seed: u64, opts: &RunOptions) -> densemerge::episode::EpisodeResult {
    let sc = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance;
        raw.traffic.model = TrafficModelKind::Idm;
        raw.timeout_s = 30.0;
    });
    let bike = sc.ego().bicycle;
    let gains = TrackingGains::default();
    // Centre the ego on a gap first (no car alongside), then move over and ram its leader.
    let mut ram = Scripted(move |v: &densemerge::world::WorldView| {
        let ahead = v.cars.iter().find(|c| c.s_m > v.ego.s_m);
        let behind = v.cars.iter().rev().find(|c| c.s_m <= v.ego.s_m);
        let (front, rear) = (v.ego.s_m + 2.4, v.ego.s_m - 2.4);
        let centred = match (ahead, behind) {
            (Some(a), Some(b)) => a.rear_s_m() - front > 1.0 && rear - b.front_s_m() > 1.0,
            _ => false,
        };
        let over = v.ego.d_m > -0.3;
        let accel = if over {
            2.0
        } else {
            let centre = match (ahead, behind) {
                (Some(a), Some(b)) => (a.rear_s_m() + b.front_s_m()) / 2.0,
                _ => v.ego.s_m,
            };
            (0.5 * (centre - v.ego.s_m) - 1.0 * (v.ego.speed_mps - v.road.traffic_speed_mps)).clamp(-3.0, 2.0)
        };
        let target = if centred || over { 0.25 } else { v.road.ego_lane_d_m };
        BicycleInput {
            accel_mps2: accel,
            steer_rad: steer_towards_offset(&bike, &gains, v.ego.d_m, v.ego.heading_rad, v.ego.speed_mps, target),
        }
    });
    run_in_sumo(
        &sc,
        seed,
        opts,
        EgoDriver::Rust(&mut ram),
        &mut (),
        SafetyFilters::new(None),
        &mut (),
    )
    .expect("episode runs")
    .result
}

#[test]
fn a_scripted_rear_end_is_reported_by_sumo_and_by_the_own_check() {
    let dir = tempfile::tempdir().expect("dir");
    for seed in [1, 2, 3] {
        let collisions = dir.path().join(format!("collisions-{seed}.xml"));
        let opts = RunOptions {
            collision_output: Some(collisions.clone()),
            ..RunOptions::default()
        };
        let r = rear_end_into_the_leader(seed, &opts);
        assert_eq!(r.outcome, Outcome::Collision, "seed {seed}: {r:?}");
        assert!(r.collisions_own >= 1, "seed {seed}: {r:?}");
        assert!(r.collisions_sim >= 1, "seed {seed}: SUMO must report it: {r:?}");
        // SUMO's own collision output names the ego as one of the two.
        let xml = std::fs::read_to_string(&collisions).expect("SUMO wrote its collision output");
        assert!(
            xml.contains("<collision") && (xml.contains("collider=\"ego\"") || xml.contains("victim=\"ego\"")),
            "seed {seed}: {xml}"
        );
    }
}

#[test]
fn holding_the_lane_to_its_end_hits_the_wall() {
    let sc = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.traffic.model = TrafficModelKind::Idm;
        raw.timeout_s = 80.0;
    });
    let mut hold = Scripted(|_: &densemerge::world::WorldView| BicycleInput::default());
    let r = run_in_sumo(
        &sc,
        4,
        &RunOptions::default(),
        EgoDriver::Rust(&mut hold),
        &mut (),
        SafetyFilters::new(None),
        &mut (),
    )
    .expect("episode runs")
    .result;
    assert_eq!(r.outcome, Outcome::Collision, "{r:?}");
    assert_eq!(r.collisions_own, 1, "the wall alone: {r:?}");
    // The front passes the lane end when the ego has driven zone − length at the traffic speed.
    let net = sc.network();
    let travel = net.ego_lane_end_s_m - (net.ego_lane_start_s_m + sc.ego().start_offset_m + sc.ego().length_m);
    let t = r.sim_steps as f64 * sc.step_s();
    assert!(
        (t - travel / sc.traffic().speed_mps).abs() <= 0.2,
        "hit at {t} s, expected {} s",
        travel / sc.traffic().speed_mps
    );
}
