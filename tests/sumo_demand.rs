//! Traffic from the user's own SUMO route files (`traffic.source = "routes"`),
//! in the real SUMO: vehicles keep their SUMO ids and sizes, only target-lane
//! cars are the planner's and the threshold model's, episodes are
//! deterministic, and bad demand files are refused by `check` naming the key.

mod common;

use densemerge::episode::{DecisionRecord, Outcome, StepObserver, StepRecord};
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::world::CarState;
use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

/// Both the cars each step and the cars each decision saw.
struct Seen<'a> {
    all: &'a mut Vec<CarState>,
    visible: &'a mut Vec<CarState>,
}

impl StepObserver for Seen<'_> {
    fn on_decision(&mut self, r: &DecisionRecord) {
        self.visible.extend_from_slice(r.visible);
    }
    fn on_step(&mut self, r: &StepRecord) {
        self.all.extend_from_slice(r.cars);
    }
}

#[test]
fn the_bundled_demand_drives_cars_and_trucks_on_both_lanes_and_the_planner_merges() {
    let sc = common::bundled("routes.toml");
    let (mut all, mut visible) = (Vec::new(), Vec::new());
    let mut seen = Seen {
        all: &mut all,
        visible: &mut visible,
    };
    let report = run_scenario(&sc, 3, &RunOptions::default(), Box::new(()), &mut seen).expect("episode runs");
    let r = &report.result;
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    let target_d = sc.network().target_lane().width_m / 2.0;
    // Cars on the far main lane are seen (and checked for contact)...
    assert!(all.iter().any(|c| c.d_m > 2.0 * target_d), "no car on the far lane");
    // ...but the planner and the threshold model get only the target lane's.
    assert!(!visible.is_empty());
    assert!(
        visible.iter().all(|c| c.d_m > 0.0 && c.d_m < 2.0 * target_d),
        "a car off the target lane was visible"
    );
    // Each car's size is its SUMO vehicle type's: 4.8 m cars and 12 m trucks.
    let mut sizes: BTreeMap<u32, (f64, f64)> = BTreeMap::new();
    for c in &all {
        sizes.insert(c.id.0, (c.length_m, c.width_m));
    }
    assert!(sizes.values().any(|&s| s == (4.8, 1.9)), "{sizes:?}");
    assert!(sizes.values().any(|&s| s == (12.0, 2.5)), "no truck: {sizes:?}");
}

#[test]
fn a_route_file_episode_is_deterministic_and_names_the_sumo_vehicles() {
    let dir = tempfile::tempdir().expect("tmp");
    let scenario = common::root().join("scenarios/routes.toml");
    let run = |name: &str| {
        let out = dir.path().join(format!("{name}.csv"));
        let trace = dir.path().join(format!("{name}.trace.csv"));
        let st = Command::new(env!("CARGO_BIN_EXE_densemerge"))
            .args(["run", "--seed", "5"])
            .arg(&scenario)
            .arg("--out")
            .arg(&out)
            .arg("--trace")
            .arg(&trace)
            .status()
            .expect("binary runs");
        assert!(st.success());
        let row = std::fs::read_to_string(&out).expect("row");
        // Every column but the wall-clock ones, by name.
        let kept = common::rows_by_name(&row, &[]);
        (kept, std::fs::read_to_string(&trace).expect("trace"))
    };
    let (a, trace_a) = run("a");
    let (b, trace_b) = run("b");
    assert_eq!(a, b, "same seed, same row");
    assert_eq!(trace_a, trace_b, "same seed, same trace");
    let cars: Vec<&str> = trace_a.lines().skip(1).filter_map(|l| l.split(',').nth(1)).collect();
    assert!(
        cars.iter().all(|c| c.starts_with("car_") || c.starts_with("truck_")),
        "{:?}",
        &cars[..5]
    );
}

fn check(scenario: &Path) -> (Option<i32>, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("check")
        .arg(scenario)
        .output()
        .expect("binary runs");
    (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
}

/// A scenario on the two-lane network whose `[traffic]` table is `traffic`.
fn routes_scenario(dir: &Path, traffic: &str) -> std::path::PathBuf {
    let net = common::root().join("sumo_nets/twolane/twolane.sumocfg");
    common::write(
        dir,
        "demand.toml",
        &format!(
            "merge_zone_m = 200\n[network]\nsumocfg = {:?}\nego_lane = \"merge_0\"\ntarget_lane = \"merge_1\"\n[traffic]\n{traffic}\n",
            net.to_string_lossy()
        ),
    )
}

fn flows(vehicle: &str) -> String {
    format!(
        "<routes>\n    <vType id=\"car\" length=\"4.8\" width=\"1.9\" carFollowModel=\"IDM\"/>\n    <route id=\"main\" edges=\"upstream merge downstream\"/>\n    {vehicle}\n</routes>\n"
    )
}

#[test]
fn check_refuses_bad_demand_naming_traffic_route_files_and_sumos_reason() {
    let dir = tempfile::tempdir().expect("tmp");
    let good = "<flow id=\"f\" type=\"car\" route=\"main\" begin=\"0\" end=\"100\" vehsPerHour=\"900\"/>";
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "unknown edge",
            "<vehicle id=\"v\" depart=\"5\"><route edges=\"upstream nowhere\"/></vehicle>",
            &["nowhere"],
        ),
        (
            "unknown vType",
            "<flow id=\"f\" type=\"bus\" route=\"main\" begin=\"0\" end=\"100\" vehsPerHour=\"900\"/>",
            &["bus"],
        ),
        (
            "unknown route",
            "<flow id=\"f\" type=\"car\" route=\"elsewhere\" begin=\"0\" end=\"100\" vehsPerHour=\"900\"/>",
            &["elsewhere"],
        ),
        ("not XML", "<flow id=", &[]),
    ];
    for (what, vehicle, needles) in cases {
        common::write(dir.path(), "demand.rou.xml", &flows(vehicle));
        let sc = routes_scenario(dir.path(), "source = \"routes\"\nroute_files = [\"demand.rou.xml\"]");
        let (code, err) = check(&sc);
        assert_eq!(code, Some(2), "{what}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{what}: one line: {err}");
        assert!(
            err.contains("demand.toml") && err.contains("traffic.route_files"),
            "{what}: {err}"
        );
        for n in *needles {
            assert!(err.contains(n), "{what}: {n:?} not in {err}");
        }
    }
    // The same files with good demand pass.
    common::write(dir.path(), "demand.rou.xml", &flows(good));
    let sc = routes_scenario(dir.path(), "source = \"routes\"\nroute_files = [\"demand.rou.xml\"]");
    let (code, err) = check(&sc);
    assert_eq!(code, Some(0), "{err}");
}

#[test]
fn demand_keys_that_do_not_fit_the_source_are_refused() {
    let dir = tempfile::tempdir().expect("tmp");
    common::write(dir.path(), "demand.rou.xml", &flows(""));
    let cases: &[(&str, &str)] = &[
        ("source = \"routes\"", "traffic.route_files"),
        ("source = \"routes\"\nroute_files = [\"missing.rou.xml\"]", "traffic.route_files"),
        ("route_files = [\"demand.rou.xml\"]", "traffic.route_files"),
        (
            "source = \"routes\"\nroute_files = [\"demand.rou.xml\"]\nleader_wave = { period_s = 40.0, min_speed_mps = 0.0 }",
            "traffic.leader_wave",
        ),
        ("warmup_s = 30.0", "traffic.warmup_s"),
        ("source = \"flows\"", "traffic.source"),
    ];
    for (traffic, key) in cases {
        let sc = routes_scenario(dir.path(), traffic);
        let (code, err) = check(&sc);
        assert_eq!(code, Some(2), "{traffic}: {err}");
        assert!(err.contains(key), "{traffic}: {key} not in {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{traffic}: {err}");
    }
}

/// The bundled on-ramp, 20 seeds: the planner merges every time, with no contact.
#[test]
fn the_bundled_on_ramp_merges_among_three_lanes_of_flows() {
    let sc = common::bundled("onramp.toml");
    for seed in 1..=20 {
        let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
            .expect("episode runs")
            .result;
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}");
    }
}

/// `[threshold.vtypes.truck]`: trucks draw their thresholds from ranges of
/// their own. Here every truck reacts and yields at once, every other car
/// never reacts; the rear cars' thresholds show which is which, and a truck
/// as the rear car is modelled with its own 12 m length.
#[test]
fn vehicle_types_draw_thresholds_from_their_own_ranges() {
    let sc = common::with(&common::bundled("routes.toml"), |raw| {
        raw.timeout_s = 60.0;
        raw.threshold.reaction_min_m = 3.7;
        raw.threshold.reaction_max_m = 3.7;
        raw.threshold.vtypes.insert(
            "truck".into(),
            densemerge::traffic::threshold::ThresholdRanges {
                reaction_min_m: -3.7,
                reaction_max_m: -3.7,
                yield_min_m: -3.7,
                yield_max_m: -3.7,
            },
        );
    });
    struct Rears<'a> {
        vtypes: &'a mut BTreeMap<u32, String>,
        rears: &'a mut Vec<(u32, f64, f64)>,
    }
    impl StepObserver for Rears<'_> {
        fn on_decision(&mut self, r: &DecisionRecord) {
            if let Some(d) = &r.traffic.rear {
                let length = r
                    .visible
                    .iter()
                    .find(|c| c.id == d.car)
                    .map_or(f64::NAN, |c| c.length_m);
                self.rears.push((d.car.0, d.thresholds.reaction_m, length));
            }
        }
        fn on_step(&mut self, r: &StepRecord) {
            for c in &r.snapshot.cars {
                if let Some(t) = c.kind.as_ref().and_then(|k| k.vtype.clone()) {
                    self.vtypes.insert(c.id.0, t);
                }
            }
        }
    }
    let (mut vtypes, mut rears) = (BTreeMap::new(), Vec::new());
    let mut kinds = std::collections::BTreeSet::new();
    for seed in 1..=6 {
        // Ids of route-file vehicles are numbered per run.
        rears.clear();
        vtypes.clear();
        let mut obs = Rears {
            vtypes: &mut vtypes,
            rears: &mut rears,
        };
        run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut obs).expect("runs");
        for &(car, reaction, length) in &rears {
            let t = vtypes.get(&car).expect("a rear car's type is known").as_str();
            kinds.insert(t.to_string());
            let (want, long) = if t == "truck" { (-3.7, 12.0) } else { (3.7, 4.8) };
            assert_eq!(reaction, want, "seed {seed}: {t} car {car}");
            assert_eq!(
                length, long,
                "seed {seed}: {t} car {car} as the rear car is its own length"
            );
        }
    }
    assert!(
        kinds.contains("truck") && kinds.contains("car"),
        "both kinds were rear cars: {kinds:?}"
    );
}

/// A scripted cut-in (issue #14): a car on the left main lane that must leave
/// by the target lane (`arrivalLane`) changes into it in the zone, ahead of
/// the ego, while the ego merges. Before, it is no car of the planner's (another
/// lane); once its centre is on the target lane it is in the planner's view at
/// the next step; the ego merges with no contact.
#[test]
fn a_car_cutting_in_ahead_is_seen_from_the_next_step_and_survived() {
    let dir = tempfile::tempdir().expect("dir");
    let mut vehicles = String::new();
    // A queue on the target lane, 7 m apart, around the ego's start.
    for (i, pos) in (0..12)
        .map(|i| (i, 996.0 - 7.0 * i as f64 + 35.0))
        .filter(|(_, p)| *p <= 1000.0)
    {
        vehicles.push_str(&format!(
            "<vehicle id=\"q{i}\" type=\"car\" route=\"main\" depart=\"0\" departLane=\"0\" departPos=\"{pos:.1}\" departSpeed=\"5\"/>\n    "
        ));
    }
    vehicles.push_str(
        "<vType id=\"slow\" length=\"4.8\" width=\"1.9\" carFollowModel=\"IDM\" maxSpeed=\"5\" lcStrategic=\"100\" lcLookaheadLeft=\"100\"/>\n    <route id=\"out\" edges=\"merge downstream\"/>\n    <vehicle id=\"cutter\" type=\"slow\" route=\"out\" depart=\"1.5\" departLane=\"2\" departPos=\"22\" departSpeed=\"5\" arrivalLane=\"0\"/>",
    );
    let routes = common::write(dir.path(), "cutin.rou.xml", &flows(&vehicles));
    let net = common::root().join("sumo_nets/twolane/twolane.sumocfg");
    let sc_file = common::write(
        dir.path(),
        "cutin.toml",
        &format!(
            "policy = \"game-tree\"\nmerge_zone_m = 200\n[network]\nsumocfg = {:?}\n[traffic]\nsource = \"routes\"\nroute_files = [{:?}]\nwarmup_s = 0.5\nspeed_mps = 5.0\nmodel = \"idm\"\n",
            net.to_string_lossy(),
            routes.to_string_lossy()
        ),
    );
    let sc = densemerge::load_scenario(&sc_file).unwrap_or_else(|e| panic!("{e}"));
    struct CutIn {
        /// Per decision: whether the cutter was on the target lane (its centre) and in the view.
        seen: Vec<(bool, bool)>,
        on_target_now: bool,
        /// The cutter's `s` less the ego's when it first had its centre on the target lane, m.
        ahead_m: Option<f64>,
    }
    impl StepObserver for CutIn {
        fn on_decision(&mut self, r: &DecisionRecord) {
            let visible = r
                .visible
                .iter()
                .any(|c| densemerge::sumo::ids::vehicle_id(c.id) == "cutter");
            self.seen.push((self.on_target_now, visible));
        }
        fn on_step(&mut self, r: &StepRecord) {
            let cutter = r
                .cars
                .iter()
                .find(|c| densemerge::sumo::ids::vehicle_id(c.id) == "cutter");
            self.on_target_now = cutter.is_some_and(|c| c.d_m > 0.0 && c.d_m < 3.7);
            if self.on_target_now && self.ahead_m.is_none() {
                self.ahead_m = cutter.map(|c| c.s_m - r.ego.s_m);
            }
        }
    }
    let mut obs = CutIn {
        seen: Vec::new(),
        on_target_now: false,
        ahead_m: None,
    };
    let report = run_scenario(&sc, 1, &RunOptions::default(), Box::new(()), &mut obs).expect("runs");
    let r = &report.result;
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    let first_on = obs
        .seen
        .iter()
        .position(|&(on, _)| on)
        .expect("the cutter changed into the target lane");
    assert!(first_on > 0, "it starts on the left lane");
    assert!(
        obs.seen[..first_on].iter().all(|&(_, v)| !v),
        "not the planner's before it cuts in"
    );
    assert!(
        obs.seen[first_on].1,
        "in the planner's view from the step its centre is on the target lane"
    );
    let ahead = obs.ahead_m.expect("cut in");
    assert!((0.0..30.0).contains(&ahead), "it cut in ahead of the ego: {ahead} m");
    let merged_at = r.merge_time_s.expect("merged");
    assert!(
        merged_at > first_on as f64 * sc.step_s(),
        "the ego merged after the cut-in"
    );
}

/// The two-lane network with a demand that has cars of its own on the ego lane:
/// an on-ramp flow departing standing at the start of the added lane (600
/// veh/h) beside two main-lane flows of 1,620 veh/h each.
fn ramp_flow_scenario(dir: &Path, policy: densemerge::PolicyKind) -> densemerge::Scenario {
    common::write(
        dir,
        "ramp.rou.xml",
        "<routes>\n    <vType id=\"car\" length=\"4.8\" width=\"1.9\" minGap=\"1.5\" carFollowModel=\"IDM\" accel=\"1.5\" decel=\"2.0\" tau=\"0.5\" speedFactor=\"normc(0.4320,0.0432,0.2592,0.6048)\"/>\n    <route id=\"main\" edges=\"upstream merge downstream\"/>\n    <route id=\"ramp\" edges=\"merge downstream\"/>\n    <flow id=\"c0\" type=\"car\" route=\"main\" begin=\"0\" end=\"3600\" vehsPerHour=\"1620\" departLane=\"0\" departPos=\"last\" departSpeed=\"max\"/>\n    <flow id=\"c1\" type=\"car\" route=\"main\" begin=\"0\" end=\"3600\" vehsPerHour=\"1620\" departLane=\"1\" departPos=\"last\" departSpeed=\"max\"/>\n    <flow id=\"e\" type=\"car\" route=\"ramp\" begin=\"0\" end=\"3600\" vehsPerHour=\"600\" departLane=\"0\" departPos=\"base\" departSpeed=\"0\"/>\n</routes>\n",
    );
    let file = routes_scenario(
        dir,
        "source = \"routes\"\nroute_files = [\"ramp.rou.xml\"]\nwarmup_s = 220.0\nspeed_mps = 5.0",
    );
    let sc = densemerge::load_scenario(&file).unwrap_or_else(|e| panic!("{e}"));
    common::with(&sc, |raw| raw.policy = policy)
}

/// The ego was inserted with SUMO's insertion checks off, on top of a standing
/// ramp car, and every such episode was a collision at its first step (seeds
/// 3, 4 and 6 of 6). Among the user's own vehicles SUMO now inserts the ego
/// where its place is safe, a little later if need be.
#[test]
fn a_ramp_flow_on_the_ego_lane_seeds_3_4_6_the_ego_departs_where_its_place_is_free() {
    let dir = tempfile::tempdir().expect("dir");
    let sc = ramp_flow_scenario(dir.path(), densemerge::PolicyKind::GameTree);
    for seed in [3, 4, 6] {
        let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"))
            .result;
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
        assert!(r.sim_steps > 1, "seed {seed}: {r:?}");
    }
}

/// Gap acceptance in the same demand, seeds 44016 and 44054 (found by a
/// 960-episode soak of it): as the ego crossed the marking, a car on the far
/// main lane changed lanes onto it (SUMO saw the ego on its own lane only, and
/// its lane changes are instantaneous): a collision SUMO reported, and at
/// 44054 the own check too. Cars near an ego crossing the marking now keep
/// their lanes.
#[test]
fn a_ramp_flow_on_the_ego_lane_gap_acceptance_seeds_44016_44054_no_car_changes_lanes_onto_the_ego() {
    let dir = tempfile::tempdir().expect("dir");
    let sc = ramp_flow_scenario(dir.path(), densemerge::PolicyKind::GapAcceptance);
    for seed in [44016, 44054] {
        let r = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ())
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"))
            .result;
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
    }
}

/// Issue #37: a SUMO car's desired speed was taken as `getSpeedFactor ×
/// getAllowedSpeed`, but SUMO's allowed speed already applies the speed factor:
/// a car with speed factor 0.25 on a 13.89 m/s road was given 0.87 m/s instead
/// of 3.47 m/s, and every car Rust drove braked towards that. The desired speed
/// of each SUMO car is its own maximum or the lane's limit times its factor.
#[test]
fn a_sumo_cars_desired_speed_applies_its_speed_factor_once() {
    let dir = tempfile::tempdir().expect("dir");
    common::write(
        dir.path(),
        "slow.rou.xml",
        "<routes>\n    <vType id=\"slow\" length=\"4.8\" width=\"1.9\" carFollowModel=\"IDM\" speedFactor=\"0.25\" speedDev=\"0\"/>\n    <vType id=\"capped\" length=\"4.8\" width=\"1.9\" carFollowModel=\"IDM\" maxSpeed=\"2.5\" speedFactor=\"1\" speedDev=\"0\"/>\n    <route id=\"zone\" edges=\"merge downstream\"/>\n    <flow id=\"s\" type=\"slow\" route=\"zone\" begin=\"0\" end=\"600\" vehsPerHour=\"600\" departLane=\"1\" departSpeed=\"max\"/>\n    <flow id=\"c\" type=\"capped\" route=\"zone\" begin=\"0\" end=\"600\" vehsPerHour=\"300\" departLane=\"1\" departSpeed=\"max\"/>\n</routes>\n",
    );
    let file = routes_scenario(
        dir.path(),
        "source = \"routes\"\nroute_files = [\"slow.rou.xml\"]\nwarmup_s = 20.0\nspeed_mps = 2.0\ndesired_speed_mps = 3.0",
    );
    let sc = densemerge::load_scenario(&file).unwrap_or_else(|e| panic!("{e}"));
    let sc = common::with(&sc, |raw| raw.timeout_s = 3.0);
    let mut desired: Vec<(String, f64)> = Vec::new();
    let mut obs = densemerge::episode::FnObserver(|r: &densemerge::episode::StepRecord| {
        for c in &r.snapshot.cars {
            if let Some(k) = &c.kind {
                desired.push((k.vtype.clone().unwrap_or_default(), k.idm.desired_speed_mps));
            }
        }
    });
    run_scenario(&sc, 1, &RunOptions::default(), Box::new(()), &mut obs).expect("runs");
    let of = |t: &str| {
        desired
            .iter()
            .filter(|(v, _)| v == t)
            .map(|(_, d)| *d)
            .collect::<Vec<_>>()
    };
    let (slow, capped) = (of("slow"), of("capped"));
    assert!(!slow.is_empty() && !capped.is_empty(), "both types seen: {desired:?}");
    assert!(
        slow.iter().all(|d| (d - 0.25 * 13.89).abs() < 1e-6),
        "a quarter of the 13.89 m/s limit: {slow:?}"
    );
    assert!(
        capped.iter().all(|d| (d - 2.5).abs() < 1e-6),
        "its own maximum: {capped:?}"
    );
}
