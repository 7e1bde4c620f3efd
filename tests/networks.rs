//! Generated merge networks of other geometries run unchanged, and broken
//! networks are refused with the file named.

mod common;

use densemerge::episode::Outcome;
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::scenario;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn densemerge(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn generate(dir: &Path, name: &str, params: &[&str]) -> PathBuf {
    let out = dir.join(name);
    let o = densemerge(&[&["net", "--out", out.to_str().expect("utf8 path")], params].concat());
    assert!(
        o.status.success(),
        "net {params:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    out.join(format!("{name}.toml"))
}

#[test]
fn three_generated_geometries_run_an_episode_with_the_planner() {
    let dir = tempfile::tempdir().expect("dir");
    let sets: [(&str, &[&str]); 3] = [
        ("two_lanes", &["--lanes", "2", "--merge-zone", "150"]),
        (
            "left_narrow",
            &["--lanes", "3", "--ending", "left", "--lane-width", "3.2"],
        ),
        ("ramp", &["--lanes", "1", "--ramp-angle", "15", "--merge-zone", "250"]),
    ];
    for (name, params) in sets {
        let file = generate(dir.path(), name, params);
        let sc = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
        // A generated scenario merges considerately (MOBIL's 4 m/s²).
        assert_eq!(sc.planner().b_safe_mps2, Some(4.0), "{name}");
        assert_eq!(sc.gap_acceptance().b_safe_mps2, Some(4.0), "{name}");
        let r = run_scenario(&sc, 3, &RunOptions::default(), Box::new(()), &mut ())
            .expect("runs")
            .result;
        assert_eq!(r.outcome, Outcome::Merged, "{name}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{name}");
    }
    // The left-side network's frame: its ego lane centre is at d = −1.6 for 3.2 m lanes.
    let sc = scenario::load(&dir.path().join("left_narrow/left_narrow.toml")).expect("loads");
    let lane = &sc.network().ego_lane;
    let mid = lane.shape[lane.shape.len() / 2];
    let (_, d) = sc.network().frame.to_road(mid.0, mid.1);
    assert!((d + 1.6).abs() < 1e-6, "d = {d}");
    assert!((sc.network().merge_zone_m() - 200.0).abs() < 0.5);
}

/// `net --demand` writes a route file of flows on every main lane and a
/// scenario whose traffic comes from it; the planner merges there.
#[test]
fn a_generated_demand_drives_every_main_lane_and_the_planner_merges_into_it() {
    let dir = tempfile::tempdir().expect("dir");
    let file = generate(
        dir.path(),
        "ramp3",
        &[
            "--lanes",
            "3",
            "--ramp-angle",
            "15",
            "--approach",
            "400",
            "--exit",
            "400",
            "--demand",
            "2000",
        ],
    );
    let rou = std::fs::read_to_string(dir.path().join("ramp3/ramp3.rou.xml")).expect("route file");
    for lane in 0..3 {
        assert!(rou.contains(&format!("departLane=\"{lane}\"")), "lane {lane}: {rou}");
    }
    assert!(
        rou.contains("vehsPerHour=\"1800.0\"") && rou.contains("vehsPerHour=\"200.0\""),
        "{rou}"
    );
    let sc = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    assert!(sc.traffic().from_routes());
    let mut lanes_seen = std::collections::BTreeSet::new();
    let w = sc.network().target_lane().width_m;
    let mut obs = densemerge::episode::FnObserver(|r: &densemerge::episode::StepRecord| {
        for c in r.cars {
            lanes_seen.insert((c.d_m / w).floor() as i64);
        }
    });
    let r = run_scenario(&sc, 2, &RunOptions::default(), Box::new(()), &mut obs)
        .expect("runs")
        .result;
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0));
    assert!(
        lanes_seen.is_superset(&[0, 1, 2].into()),
        "cars on every main lane: {lanes_seen:?}"
    );
}

/// `net --demand-car-following eidm` writes SUMO's EIDM (the ACC model's
/// counterpart) into both vehicle types, and SUMO runs that demand.
#[test]
fn an_eidm_demand_is_written_for_every_type_and_sumo_runs_it() {
    let dir = tempfile::tempdir().expect("dir");
    let file = generate(
        dir.path(),
        "eidm",
        &[
            "--ramp-angle",
            "15",
            "--demand",
            "1800",
            "--demand-car-following",
            "eidm",
        ],
    );
    let rou = std::fs::read_to_string(dir.path().join("eidm/eidm.rou.xml")).expect("route file");
    assert_eq!(rou.matches("carFollowModel=\"EIDM\"").count(), 2, "{rou}");
    assert!(!rou.contains("carFollowModel=\"IDM\""), "{rou}");
    let sc = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let r = run_scenario(&sc, 2, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.sim_steps > 0, "{r:?}");
}

fn check_error(scenario: &Path) -> String {
    let o = densemerge(&["check", scenario.to_str().expect("utf8")]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    err
}

#[test]
fn broken_networks_are_refused_naming_the_file() {
    let dir = tempfile::tempdir().expect("dir");
    let file = generate(dir.path(), "n", &[]);
    let net = dir.path().join("n/n.net.xml");
    let original = std::fs::read_to_string(&net).expect("net");

    std::fs::write(&net, "<net><edge id=").expect("write");
    let err = check_error(&file);
    assert!(err.contains("n.net.xml") && err.contains("XML"), "{err}");

    let no_drop = original.replace(
        "</net>",
        "    <connection from=\"merge\" to=\"downstream\" fromLane=\"0\" toLane=\"0\" dir=\"s\" state=\"M\"/>\n</net>",
    );
    std::fs::write(&net, no_drop).expect("write");
    let err = check_error(&file);
    assert!(err.contains("n.net.xml") && err.contains("lane drop"), "{err}");

    let wide = original.replacen("width=\"3.70\"", "width=\"6.00\"", 2);
    std::fs::write(&net, wide).expect("write");
    let err = check_error(&file);
    assert!(
        err.contains("n.net.xml")
            && err.contains("2 are not")
            && err.matches("(6.00 m)").count() == 2
            && err.contains("2.5"),
        "every offending lane named: {err}"
    );

    std::fs::write(&net, original).expect("write");
    assert!(densemerge(&["check", file.to_str().expect("utf8")]).status.success());
}

#[test]
fn net_refuses_impossible_parameters() {
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("x");
    for (flag, value) in [("--lanes", "5"), ("--lane-width", "6"), ("--merge-zone", "3")] {
        let o = densemerge(&["net", "--out", out.to_str().expect("utf8"), flag, value]);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(flag));
    }
    for (flag, value) in [("--demand", "0"), ("--truck-share", "1.5"), ("--demand-speed", "40")] {
        let mut args = vec!["net", "--out", out.to_str().expect("utf8"), flag, value];
        if flag != "--demand" {
            args.extend(["--demand", "1800"]);
        }
        let o = densemerge(&args);
        assert_eq!(o.status.code(), Some(2), "{flag}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(flag.trim_start_matches('-')), "{flag}: {err}");
    }
    assert!(!out.exists());
}

/// Soaking the ego on generated ramps: a 45° ramp into three lanes gave a
/// 199.2 m zone for `--merge-zone 200` (netconvert's junction), and `net`
/// refused its own scenario ("lengthen --approach or --exit"). The scenario now
/// states the zone as built; the ego departs on the ramp and the planner merges.
#[test]
fn net_lanes_3_ramp_angle_45_states_the_zone_as_built_and_merges_from_the_ramp() {
    let dir = tempfile::tempdir().expect("dir");
    let file = generate(
        dir.path(),
        "steep",
        &[
            "--lanes",
            "3",
            "--ramp-angle",
            "45",
            "--merge-zone",
            "200",
            "--ramp-length",
            "80",
            "--ego-on-ramp",
        ],
    );
    let text = std::fs::read_to_string(&file).expect("scenario");
    assert!(text.contains("merge_zone_m = 199.2"), "{text}");
    let sc = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    assert!(!sc.network().approach.is_empty(), "the ego departs on the ramp");
    let r = run_scenario(&sc, 2, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0));
}

/// A generated network with 3.08 m lanes (`net --lanes 3 --lane-width 3.08
/// --ramp-angle 20 --ego-on-ramp`, traffic at 1.5 m/s with 2 m gaps, seed
/// 33000, found by a soak over random generated networks): the probe waits at
/// d = −0.51, just short of `unresponsive_from_d_m` (−0.5), so a car that
/// ignored the probe never counted as not yielding. The ego paced that one car
/// for 75 s and timed out, at every depth and mode. The threshold now follows
/// the deepest waiting offset; the ego moves on to the next cars and merges.
#[test]
fn net_lane_width_3_08_ramp_20_seed_33000_a_probe_below_the_unresponsive_line_still_counts_an_ignoring_car() {
    let dir = tempfile::tempdir().expect("dir");
    let file = generate(
        dir.path(),
        "narrow",
        &[
            "--lanes",
            "3",
            "--lane-width",
            "3.08",
            "--ramp-angle",
            "20",
            "--ego-on-ramp",
        ],
    );
    let sc = scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let sc = common::with(&sc, |raw| {
        raw.traffic.speed_mps = 1.5;
        raw.traffic.gap_mean_m = 2.0;
        raw.traffic.gap_noise_m = 0.3;
    });
    let r = run_scenario(&sc, 33000, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// An uncut import through netconvert's OSM importer (footways, cycleways,
/// sidewalks and bike lanes beside the motorway junction; issue 37: the width
/// check refused any such network for its first footway) passes `check`,
/// which says what it skipped; a problem on the route is still refused,
/// naming every offending lane.
#[test]
fn an_uncut_osm_import_passes_check_and_a_narrow_lane_on_the_route_is_refused() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for name in ["osm-straight", "osm-loop"] {
        let o = densemerge(&[
            "check",
            root.join(format!("scenarios/{name}.toml")).to_str().expect("utf8"),
        ]);
        let out = String::from_utf8_lossy(&o.stdout);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(out.contains("other lanes (other edges, footways"), "{out}");
        // The OSM ramps join the motorway's centre line: their lanes are drawn
        // over the motorway's right lane before the junction node.
        let (ramp, motorway) = if name == "osm-loop" {
            ("8_0", "2_0")
        } else {
            ("4_0", "1_0")
        };
        assert!(
            out.contains(&format!(
                "note — approach lanes drawn over target lanes: '{ramp}' over '{motorway}'"
            )),
            "{out}"
        );
    }
    let clear = densemerge(&[
        "check",
        root.join("scenarios/onramp-route.toml").to_str().expect("utf8"),
    ]);
    assert!(
        String::from_utf8_lossy(&clear.stdout)
            .contains("ok — the approach's lanes are drawn clear of the target lanes"),
        "{}",
        String::from_utf8_lossy(&clear.stdout)
    );
    let net_text = std::fs::read_to_string(root.join("sumo_nets/osm-junction/junction.net.xml")).expect("net");
    assert!(net_text.contains("highway.footway") && net_text.contains("allow=\"pedestrian\""));
    let dir = tempfile::tempdir().expect("dir");
    for f in ["junction.sumocfg", "junction.rou.xml"] {
        std::fs::copy(root.join("sumo_nets/osm-junction").join(f), dir.path().join(f)).expect("copy");
    }
    // The loop ramp's lane and the acceleration lane made 2 m wide.
    let narrow = ["8_0", "3-AddedOnRampEdge_0"].iter().fold(net_text, |t, id| {
        let at = t.find(&format!("<lane id=\"{id}\"")).expect("lane");
        let end = at + t[at..].find(['/', '>']).expect("tag end");
        format!("{} width=\"2.00\"{}", &t[..end], &t[end..])
    });
    std::fs::write(dir.path().join("junction.net.xml"), narrow).expect("write");
    let scenario = std::fs::read_to_string(root.join("scenarios/osm-loop.toml"))
        .expect("scenario")
        .replace("../sumo_nets/osm-junction/", "");
    let file = dir.path().join("osm-loop.toml");
    std::fs::write(&file, scenario).expect("write");
    let err = check_error(&file);
    assert!(
        err.contains("junction.net.xml")
            && err.contains("'8_0' (2.00 m)")
            && err.contains("'3-AddedOnRampEdge_0' (2.00 m)"),
        "{err}"
    );
}

/// SUMO's coordinate library finds the database SUMO ships: an episode on the
/// geo-referenced OSM import printed "pj_obj_create: Cannot find proj.db" three
/// times (every SUMO that loads the network), and a batch once per episode.
#[test]
fn an_osm_episode_finds_sumos_proj_database() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().expect("dir");
    let out = dir.path().join("osm.csv");
    let o = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .args(["run", root.join("scenarios/osm-straight.toml").to_str().expect("utf8")])
        .args(["--seed", "3", "--out", out.to_str().expect("utf8")])
        .env_remove("PROJ_DATA")
        .env_remove("PROJ_LIB")
        .output()
        .expect("binary runs");
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    assert!(!stderr.contains("proj.db"), "{stderr}");
    assert!(std::fs::read_to_string(&out).expect("csv").lines().count() == 2);
}

/// With SUMO's own demand the queue's keys are not demanded (the code before
/// refused a 25 m/s scenario: "traffic.desired_speed_mps: expected more than
/// the queue's fastest speed"); what a scenario leaves out is taken from the
/// network: the zone's length, intentions fitted to its 3.2 m lanes, and a top
/// speed for its 100 km/h motorway.
#[test]
fn route_traffic_takes_the_zone_the_intentions_and_the_top_speed_from_the_network() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sc = scenario::load(&root.join("scenarios/osm-straight.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        sc.traffic().speed_mps > sc.traffic().desired_speed_mps,
        "no queue to keep above"
    );
    assert!((sc.merge_zone_m() - sc.network().merge_zone_m()).abs() < 0.05);
    assert!((sc.network().ego_lane.width_m - 3.2).abs() < 1e-9);
    let d: Vec<f64> = sc.planner().intentions.iter().map(|i| i.lateral_d_m).collect();
    assert_eq!(
        d,
        [-1.6, -0.65, -0.45, 1.6],
        "hold and commit on the lane centres, nudge and probe fitted"
    );
    let limit = sc.network().target_lane().speed_mps;
    assert!((limit - 100.0 / 3.6).abs() < 0.01, "the 100 km/h motorway: {limit}");
    assert!((sc.ego().bicycle.max_speed_mps - (1.2 * limit * 100.0).round() / 100.0).abs() < 1e-9);
    let paper = scenario::load(&root.join("scenarios/gap-4.8.toml")).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(
        paper.planner().intentions,
        densemerge::planner::params::PlannerParams::default().intentions
    );
    assert_eq!(paper.merge_zone_m(), 200.0);
}
