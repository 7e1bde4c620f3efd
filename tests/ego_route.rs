//! The ego on a route of the user's network (`ego.route`): it departs on the
//! bundled on-ramp, Rust drives it along the ramp into the acceleration lane,
//! and the planner merges from there, with no contact, in real SUMO. The merge
//! is found on the route; bad routes are refused in one line naming the key.

mod common;

use densemerge::runner::{run_scenario, RunOptions};
use densemerge::simulator::Pose;
use densemerge::{episode::FnObserver, Outcome};
use std::process::Command;

#[test]
fn an_ego_departing_on_the_ramp_follows_it_and_merges() {
    let sc = common::bundled("onramp-route.toml");
    let net = sc.network();
    assert!(net.merge_found_on_route);
    assert_eq!(
        (net.ego_lane.id.as_str(), net.target_lane().id.as_str()),
        ("merge_0", "merge_1")
    );
    assert_eq!(
        net.approach.iter().map(|l| l.id.as_str()).collect::<Vec<_>>(),
        ["ramp_0"]
    );
    let ramp = net.approach[0].shape.clone();
    let off_ramp = |p: &Pose| -> f64 {
        // Distance from the centre to the ramp lane's centre line.
        ramp.windows(2)
            .map(|w| {
                let ((ax, ay), (bx, by)) = (w[0], w[1]);
                let (dx, dy) = (bx - ax, by - ay);
                let t = (((p.x_m - ax) * dx + (p.y_m - ay) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
                (p.x_m - ax - t * dx).hypot(p.y_m - ay - t * dy)
            })
            .fold(f64::INFINITY, f64::min)
    };
    for seed in 1..=6 {
        let mut worst_on_ramp: f64 = 0.0;
        let mut first_s = None;
        let mut observer = FnObserver(|r: &densemerge::episode::StepRecord| {
            first_s.get_or_insert(r.ego.s_m);
            if r.ego.s_m < net.ego_lane_start_s_m - 10.0 {
                worst_on_ramp = worst_on_ramp.max(off_ramp(&r.ego_pose));
            }
        });
        let report = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut observer)
            .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
        let r = &report.result;
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {:?}", r.outcome);
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}");
        let start = first_s.expect("steps");
        assert!(
            start < net.ego_lane_start_s_m - 80.0,
            "seed {seed}: starts up the ramp at s = {start}"
        );
        assert!(
            worst_on_ramp < 0.3,
            "seed {seed}: on the ramp within 0.3 m of its centre: {worst_on_ramp}"
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_row_on_the_route() {
    let sc = common::bundled("onramp-route.toml");
    let row = |seed| {
        let report = run_scenario(&sc, seed, &RunOptions::default(), Box::new(()), &mut ()).expect("runs");
        densemerge::EpisodeRow::new(&sc, &report).without_wall_times()
    };
    let a = densemerge::report::row::to_csv(&[row(4)]).expect("csv");
    let b = densemerge::report::row::to_csv(&[row(4)]).expect("csv");
    assert_eq!(a, b);
}

#[test]
fn bad_routes_are_refused_naming_the_key() {
    let dir = tempfile::tempdir().expect("dir");
    let base = std::fs::read_to_string(common::root().join("scenarios/onramp-route.toml")).expect("scenario");
    let cfg = format!(
        "sumocfg = {:?}",
        common::root().join("sumo_nets/onramp/onramp.sumocfg").to_string_lossy()
    );
    let routes = format!(
        "route_files = [{:?}]",
        common::root().join("sumo_nets/onramp/onramp.rou.xml").to_string_lossy()
    );
    let fixed = base
        .replace("sumocfg = \"../sumo_nets/onramp/onramp.sumocfg\"", &cfg)
        .replace("route_files = [\"../sumo_nets/onramp/onramp.rou.xml\"]", &routes);
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "route = [\"ramp\", \"merge\"]",
            "route = [\"ramp\", \"nowhere\"]",
            &["ego.route", "'nowhere' is not in the network"],
        ),
        (
            "route = [\"ramp\", \"merge\"]",
            "route = [\"ramp\", \"downstream\"]",
            &["ego.route", "does not lead to edge 'downstream'"],
        ),
        (
            "route = [\"ramp\", \"merge\"]",
            "route = [\"ramp\"]",
            &["ego.route", "ends beside a lane that continues"],
        ),
        (
            "route = [\"ramp\", \"merge\"]",
            "route = []",
            &["ego.depart_pos_m", "expected only with ego.route"],
        ),
        (
            "depart_pos_m = 50.0",
            "depart_pos_m = 900.0",
            &["ego.depart_pos_m", "ramp_0"],
        ),
        (
            "depart_pos_m = 50.0",
            "depart_pos_m = 50.0\nstart_offset_m = 10.0",
            &["ego.start_offset_m", "ego.route"],
        ),
        (
            "depart_speed_mps = 6.0",
            "depart_speed_mps = -1.0",
            &["ego.depart_speed_mps"],
        ),
    ];
    for (from, to, needles) in cases {
        let text = fixed.replace(from, to);
        assert_ne!(text, fixed, "{to}");
        refused_by_check(&common::write(dir.path(), "bad-route.toml", &text), needles);
    }
    // The departure keys belong to a route, and with one the lanes are named together.
    let queue = common::root().join("scenarios/gap-4.8.toml");
    let plain = std::fs::read_to_string(&queue).expect("scenario");
    for (edits, needle) in [
        (
            &[("[ego]", "[ego]\ndepart_speed_mps = 3.0")][..],
            "ego.depart_speed_mps",
        ),
        (
            &[
                ("target_lane = \"merge_1\"", ""),
                ("[ego]", "[ego]\nroute = [\"merge\"]"),
            ][..],
            "network.target_lane",
        ),
    ] {
        let mut text = plain.clone();
        for (from, to) in edits {
            assert!(text.contains(from), "{from}");
            text = text.replacen(from, to, 1);
        }
        let text = text.replace(
            "sumocfg = \"../sumo_nets/merge/merge.sumocfg\"",
            &format!(
                "sumocfg = {:?}",
                common::root().join("sumo_nets/merge/merge.sumocfg").to_string_lossy()
            ),
        );
        refused_by_check(&common::write(dir.path(), "bad-keys.toml", &text), &[needle]);
    }
}

/// `densemerge check file` exits 2 with one line holding every needle.
fn refused_by_check(file: &std::path::Path, needles: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_densemerge"))
        .arg("check")
        .arg(file)
        .output()
        .expect("runs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{}: {stderr}", file.display());
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    for n in needles {
        assert!(stderr.contains(n), "{n:?} not in {stderr}");
    }
}
