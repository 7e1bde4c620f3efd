//! The co-simulation safety invariant in the real SUMO: no car that SUMO
//! drives moves into the ego's body. A scripted ego stops straddling the
//! marking, its box reaching into the target lane, and stands there for 20 s
//! while the traffic behind it is free to go (nobody reacts to the ego, or
//! SUMO's IDM drives every car). Under the guard nobody touches it; without
//! the guard SUMO drives the car behind into it (the failure signal fires).

mod common;

use densemerge::episode::{EgoDriver, FnObserver, Outcome, SafetyFilters, StepRecord};
use densemerge::geom::contact::reach_d_m;
use densemerge::policy::Scripted;
use densemerge::runner::{make_filters, make_traffic, run_in_sumo, RunOptions};
use densemerge::scenario::{Scenario, TrafficModelKind};
use densemerge::traffic::rear_car::TrafficModel;
use densemerge::vehicle::bicycle::BicycleInput;
use densemerge::vehicle::tracking::{steer_towards_offset, TrackingGains};
use densemerge::world::WorldView;

/// Where the scripted ego stops: its centre 4 cm short of the marking, so its
/// front point (SUMO's lane view) stays in the ego lane and SUMO's cars do not
/// see it, while its side reaches 0.91 m over, into the path of 1.9 m cars
/// centred 1.85 m over.
const STOP_D_M: f64 = -0.04;

/// A scenario of 9.6 m gaps in which `model` drives the rear car; with the
/// threshold model nobody ever reacts to the ego.
fn scenario(model: TrafficModelKind) -> Scenario {
    common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.traffic.model = model;
        raw.threshold.reaction_min_m = 3.0;
        raw.threshold.reaction_max_m = 3.0;
        raw.timeout_s = 45.0;
    })
}

/// Centres on a gap, moves over to `STOP_D_M`, then brakes to a stop and
/// stands, the traffic driven by `traffic` under `filters`: the result, when
/// it stopped (s) and the closest the car behind came to its rear bumper while
/// it stood (m).
fn straddle_and_stand(
    sc: &Scenario,
    seed: u64,
    traffic: &mut dyn TrafficModel,
    filters: SafetyFilters,
) -> (densemerge::episode::EpisodeResult, Option<f64>, f64) {
    let bike = sc.ego().bicycle;
    let gains = TrackingGains::default();
    let mut policy = Scripted(move |v: &WorldView| {
        let ahead = v.cars.iter().find(|c| c.s_m > v.ego.s_m);
        let behind = v.cars.iter().rev().find(|c| c.s_m <= v.ego.s_m);
        let over = v.ego.d_m > STOP_D_M - 0.03;
        let centre = match (ahead, behind) {
            (Some(a), Some(b)) => (a.rear_s_m() + b.front_s_m()) / 2.0,
            _ => v.ego.s_m,
        };
        let accel = if over {
            -3.0
        } else {
            (0.5 * (centre - v.ego.s_m) - 1.0 * (v.ego.speed_mps - v.road.traffic_speed_mps)).clamp(-3.0, 2.0)
        };
        let centred = (centre - v.ego.s_m).abs() < 1.0;
        let target = if centred || over { STOP_D_M } else { v.road.ego_lane_d_m };
        BicycleInput {
            accel_mps2: accel,
            steer_rad: steer_towards_offset(&bike, &gains, v.ego.d_m, v.ego.heading_rad, v.ego.speed_mps, target),
        }
    });
    let mut stopped_at = None;
    let mut closest_follower_m = f64::INFINITY;
    let mut obs = FnObserver(|r: &StepRecord| {
        if r.ego.speed_mps < 0.01 && r.ego.d_m > -0.5 {
            stopped_at.get_or_insert(r.time_s);
            let reach = reach_d_m(r.ego.d_m, r.ego.heading_rad, 4.8, 1.9);
            assert!(
                reach > 0.9,
                "standing with its box in the target cars' path: reach {reach:.3} m"
            );
            if let Some(b) = r.cars.iter().rev().find(|c| c.s_m < r.ego.s_m) {
                closest_follower_m = closest_follower_m.min(r.ego.s_m - 2.4 - b.front_s_m());
            }
        }
    });
    let result = run_in_sumo(
        sc,
        seed,
        &RunOptions::default(),
        EgoDriver::Rust(&mut policy),
        traffic,
        filters,
        &mut obs,
    )
    .expect("episode runs")
    .result;
    (result, stopped_at, closest_follower_m)
}

#[test]
fn no_car_drives_into_an_ego_that_stands_straddling_the_marking() {
    for model in [TrafficModelKind::Threshold, TrafficModelKind::Idm] {
        let sc = scenario(model);
        for seed in [1, 2, 3] {
            let mut traffic = make_traffic(&sc, seed);
            let (r, stopped_at, closest) = straddle_and_stand(&sc, seed, traffic.as_mut(), make_filters(&sc, seed));
            let stopped_at =
                stopped_at.unwrap_or_else(|| panic!("{model} seed {seed}: the ego never stopped over: {r:?}"));
            // It stands at least 20 s before the 45 s timeout.
            assert!(
                stopped_at <= 25.0,
                "{model} seed {seed}: stopped late, at {stopped_at} s"
            );
            assert_eq!(r.outcome, Outcome::Timeout, "{model} seed {seed}: {r:?}");
            assert_eq!(
                (r.collisions_own, r.collisions_sim),
                (0, 0),
                "{model} seed {seed}: {r:?}"
            );
            // Standing across the marking in the target cars' path to the timeout
            // is a stand, whatever the policy says (a scripted one cannot say).
            assert!(
                r.straddle_stand_s >= 45.0 - stopped_at - 0.5,
                "{model} seed {seed}: stood from {stopped_at} s, stand {} s",
                r.straddle_stand_s
            );
            // The traffic behind came up and was held behind the ego, not far away.
            assert!(
                closest < 6.0 && closest > 0.0,
                "{model} seed {seed}: closest follower {closest:.2} m behind the ego"
            );
        }
    }
}

#[test]
fn without_the_guard_sumo_drives_the_car_behind_into_the_ego() {
    let sc = scenario(TrafficModelKind::Idm);
    let hits = [1, 2, 3]
        .iter()
        .filter(|&&seed| {
            let (r, _, _) = straddle_and_stand(&sc, seed, &mut (), SafetyFilters::new(None));
            r.outcome == Outcome::Collision
        })
        .count();
    assert!(
        hits >= 1,
        "SUMO's IDM alone never touched a straddling ego: the test could not fail"
    );
}
