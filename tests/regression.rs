//! One named test per regression that `docs/readings.md` records: the episode
//! (or the world) that showed it, asserting the safety and the outcome due
//! there. The rule each fix added is guarded at the decision level by a unit
//! test in a hand-built world where it binds, named in the test's comment, so
//! that harmless drift of the episode does not read as a regression.

mod common;

use densemerge::episode::Outcome;
use densemerge::geom::contact::{car_box, EgoBody};
use densemerge::planner::intentions::{Controller, EgoModel};
use densemerge::planner::params::PlannerParams;
use densemerge::planner::prediction::AgentIntention;
use densemerge::planner::response_types::ResponseTypeParams;
use densemerge::planner::rollout::{simulate, Interaction, RunSpec, SimWorld};
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::scenario::{PolicyKind, TrafficModelKind};
use densemerge::vehicle::bicycle::{BicycleParams, BicycleState};
use densemerge::world::{CarId, CarState, RoadInfo};

/// Gap acceptance at 9.6 m, seed 16: a rear car whose reaction threshold is near
/// its upper end reacted when the ego was half over and, blocking, accelerated
/// into its side. Nobody rams an ego already in its path.
#[test]
fn seed_16_a_blocking_car_does_not_ram_an_ego_already_in_its_path() {
    let sc = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance
    });
    let r = run_scenario(&sc, 16, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_ne!(r.outcome, Outcome::Collision, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// Planner at 2.4 m, seed 1003: an agent that neither yielded nor closed was
/// probed for 35 s until the ego lane ran out. An unresponsive agent now loses
/// belief, and the planner turns to another gap. The rule itself is guarded at
/// the decision level (`planner::belief::tests::
/// a_probe_deeper_back_than_the_threshold_still_counts_an_ignoring_car`,
/// `observations_classify_yield_close_and_nothing`); this is the episode's
/// safety check.
#[test]
fn seed_1003_an_unresponsive_agent_loses_belief_and_is_not_probed_for_ever() {
    let sc = common::with(&common::bundled("gap-2.4.toml"), |raw| {
        raw.policy = PolicyKind::GameTree;
        raw.depth = 2;
    });
    let now = run_scenario(&sc, 1003, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert_eq!(now.outcome, Outcome::Merged, "{now:?}");
    assert_eq!((now.collisions_own, now.collisions_sim), (0, 0), "{now:?}");
    assert!(now.straddle_stand_s <= 3.0, "stood across the marking: {now:?}");
}

/// SUMO's lane view: once the ego's front point is in the target lane SUMO has
/// the ego there as the stretch [front − length, front]; a yawed ego's front point
/// passing a leader's rear made SUMO report a collision 0.13 m from the ego's box.
/// The planner's rollout counts that stretch as part of the ego.
#[test]
fn sumo_lane_view_a_front_point_at_a_leaders_rear_counts_as_contact() {
    let road = RoadInfo {
        ego_lane_d_m: -1.85,
        target_lane_d_m: 1.85,
        ego_lane_end_s_m: 200.0,
        traffic_speed_mps: 5.0,
        speed_limit_mps: 13.89,
    };
    let model = EgoModel {
        bike: BicycleParams::default(),
        length_m: 4.8,
        width_m: 1.9,
        road,
    };
    let ego = BicycleState {
        x_m: 100.0,
        y_m: 0.3,
        heading_rad: 0.1,
        speed_mps: 5.0,
        steer_rad: 0.0,
    };
    let front_s = ego.x_m + 2.4 * ego.heading_rad.cos();
    // The leader's rear bumper 0.085 m ahead of the ego's front point.
    let leader_s = front_s + 0.085 + 2.4;
    let car = |id: u32, s_m: f64| CarState {
        id: CarId(id),
        s_m,
        d_m: 1.85,
        speed_mps: 5.0,
        accel_mps2: 0.0,
        length_m: 4.8,
        width_m: 1.9,
    };
    let cars = [car(2, 60.0), car(1, leader_s)];
    let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, 4.8, 1.9);
    let box_distance = body.distance_to(&car_box(leader_s, 1.85, 4.8, 1.9));
    let p = PlannerParams::default();
    assert!(
        box_distance > p.safety_margin_m,
        "the boxes alone are {box_distance} m apart: the old check saw no contact"
    );
    let mut world = SimWorld::new(&p, ego, &cars);
    // Judged against the plain safety margin, as from a replan that started
    // outside it (one that starts inside counts getting closer instead).
    world.contact_below_m = Some(p.safety_margin_m);
    let run = RunSpec {
        controller: Controller::Intention(0),
        interaction: Interaction::single(0, 1, AgentIntention::Maintain),
        steps: 1,
        dt_s: 0.001,
        tape: None,
        start_step: 0,
    };
    let stretch = simulate(&p, &model, &mut world, &run, &mut Vec::new());
    assert!(stretch.min_distance_m < p.safety_margin_m, "{stretch:?}");
    assert_eq!(stretch.first_contact, Some(1));
}

/// Runs `sc` under `seed` with its own policy and the guarded traffic.
fn episode(sc: &densemerge::scenario::Scenario, seed: u64) -> densemerge::episode::EpisodeResult {
    run_scenario(sc, seed, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result
}

/// The strongest braking `r` imposed on another car, m/s² (0 if none measured).
fn imposed_mps2(r: &densemerge::episode::EpisodeResult) -> f64 {
    r.metrics.imposed_max_decel_mps2.unwrap_or(0.0)
}

/// `r` merged, touched nothing and made no car brake at 8 m/s² or more.
fn merges_without_emergency_braking(r: &densemerge::episode::EpisodeResult) {
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    let imposed = imposed_mps2(r);
    assert!(imposed < 8.0, "no emergency braking: {imposed} m/s²");
}

/// Depth 1 at 9.6 m, seed 20389 (issue #12): the ego stood with its centre short
/// of the marking, every intention inadmissible (a maintaining follower was
/// predicted to ram it), `fallback` for 11 s; then the car behind it, no longer
/// the rear car once its leader left the sensing range, went back to SUMO, which
/// drove it into the ego's front corner. Before (de1bb3e): collision at 19.7 s.
#[test]
fn gap_9_6_depth_1_seed_20389_the_straddling_freeze_that_ended_in_a_collision() {
    let sc = common::with(&common::bundled("gap-9.6.toml"), |raw| raw.depth = 1);
    let r = episode(&sc, 20389);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.straddle_stall_s <= 3.0, "{r:?}");
    assert!(r.straddle_stand_s <= 3.0, "stood across the marking: {r:?}");
}

/// Depth 1 at 4.8 m, seed 20540: the ego waited to the timeout. Before (de1bb3e): timeout.
#[test]
fn gap_4_8_depth_1_seed_20540_no_longer_waits_to_the_timeout() {
    let sc = common::with(&common::bundled("gap-4.8.toml"), |raw| raw.depth = 1);
    let r = episode(&sc, 20540);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// A queue at 1 m/s (issue #12): `hold` won every replan — 2 s at 1 m/s reach
/// 0.3 m of lateral motion, so success stayed near 0 against comfort 0.98 — and
/// the ego waited to its lane's end; beliefs then fell for gaps the ego was not
/// beside. Before (de1bb3e): 0 of 3 merged (seeds 500–502 at 2.4 and 4.8 m).
#[test]
fn slow_queue_1_mps_seeds_500_to_502_merge_at_2_4_and_4_8_m() {
    for file in ["gap-2.4.toml", "gap-4.8.toml"] {
        let sc = common::with(&common::bundled(file), |raw| raw.traffic.speed_mps = 1.0);
        for seed in 500..503 {
            let r = episode(&sc, seed);
            assert_eq!(r.outcome, Outcome::Merged, "{file} seed {seed}: {r:?}");
            assert_eq!(
                (r.collisions_own, r.collisions_sim),
                (0, 0),
                "{file} seed {seed}: {r:?}"
            );
        }
    }
}

/// The slow queue, 4.8 m, seeds 500–505: with the paper's 2 s horizon and a
/// maintaining agent that ignores the ego in its path some of them timed out.
/// The two rules are guarded at the decision level
/// (`planner::game::tests::the_horizon_also_spans_a_distance_at_low_speed`,
/// `planner::rollout::tests::a_car_with_the_ego_in_its_path_is_predicted_to_keep_behind_it`);
/// this is the episodes' safety check.
#[test]
fn slow_queue_1_mps_4_8_m_seeds_500_to_505_all_merge_without_contact() {
    let sc = common::with(&common::bundled("gap-4.8.toml"), |raw| raw.traffic.speed_mps = 1.0);
    for seed in 500..506 {
        let r = episode(&sc, seed);
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
    }
}

/// Stop-and-go (`scenarios/stop-and-go.toml`): the queue really stops, and the
/// planner merges without contact or a stall across the marking.
#[test]
fn stop_and_go_the_queue_stands_still_and_the_planner_merges() {
    let sc = common::with(&common::bundled("stop-and-go.toml"), criterion_off);
    let mut slowest = f64::INFINITY;
    let opts = RunOptions {
        observe_range_m: Some(400.0),
        ..RunOptions::default()
    };
    let mut obs = densemerge::episode::FnObserver(|r: &densemerge::episode::StepRecord| {
        for c in r.cars {
            slowest = slowest.min(c.speed_mps);
        }
    });
    let r = run_scenario(&sc, 3, &opts, Box::new(()), &mut obs)
        .expect("runs")
        .result;
    assert!(slowest < 0.05, "the queue never stopped: slowest {slowest} m/s");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    for seed in 1..6 {
        let r = episode(&sc, seed);
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
        assert!(r.straddle_stall_s <= 3.0, "seed {seed}: {r:?}");
        assert!(
            r.straddle_stand_s <= 3.0,
            "seed {seed}: stood across the marking: {r:?}"
        );
    }
}

/// Envelope, network 1, 3.5 m/s, 1.5 m gaps, stop-and-go, depth 3 joint, seed
/// 40000 (the envelope soak's one collision): the gap leader stopped in a wave
/// while the ego, mostly over the marking, crept behind it at 0.1 m/s; from a
/// start within 1 cm of it the contact threshold was zero, so no prediction
/// could see contact and the ego drove into its rear. Before (38635f4): collision at 17.3 s.
#[test]
fn envelope_env1_3_5_mps_1_5_m_wave_depth_3_joint_seed_40000_no_creep_into_a_stopped_leader() {
    let sc = common::with(&common::bundled("envelope/env1.toml"), |raw| {
        raw.depth = 3;
        raw.planner.ablation.interaction = densemerge::planner::params::InteractionMode::Joint;
        raw.traffic.speed_mps = 3.5;
        raw.traffic.gap_mean_m = 1.5;
        raw.traffic.gap_noise_m = 0.25;
        raw.traffic.leader_wave = Some(densemerge::traffic::leader::LeaderWave {
            period_s: 40.0,
            min_speed_mps: 0.0,
        });
    });
    let r = episode(&sc, 40000);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert!(r.straddle_stall_s <= 3.0, "{r:?}");
    // In the wave it stands in its gap across the marking while the queue
    // stands (6.5 s here): a stand, but one that ends in the merge.
}

/// Envelope, network 2, every car blocks, 8 m/s, 3.6 m gaps, stop-and-go,
/// depth 3 joint, seed 40001 (the soak's one stall over 3 s): standing at its
/// probe near its lane's end, the ego committed as the queue restarted, found
/// nothing admissible and stood across the marking under a fallback that only
/// braked — a standing car cannot steer home. Before (e53281e): a 4.5 s stall to the timeout.
#[test]
fn envelope_env2_block_8_mps_3_6_m_wave_depth_3_joint_seed_40001_backs_out_rolling() {
    let sc = common::with(&common::bundled("envelope/env2.toml"), |raw| {
        raw.depth = 3;
        raw.planner.ablation.interaction = densemerge::planner::params::InteractionMode::Joint;
        raw.traffic.speed_mps = 8.0;
        raw.traffic.gap_mean_m = 3.6;
        raw.traffic.gap_noise_m = 0.6;
        raw.traffic.leader_wave = Some(densemerge::traffic::leader::LeaderWave {
            period_s: 40.0,
            min_speed_mps: 0.0,
        });
        every_car_blocks(raw);
    });
    let r = episode(&sc, 40001);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.straddle_stall_s <= 3.0, "{r:?}");
    assert!(r.straddle_stand_s <= 3.0, "stood across the marking: {r:?}");
}

/// SUMO's own demand, 900 veh/h over two lanes (`traffic.source = "routes"`,
/// seed 1): with no car within sight on the target lane the planner had no gap
/// at all, held its lane for 120 s and timed out. The open road beyond the
/// visible cars is a gap of its own (`planner::open_road`).
#[test]
fn sparse_demand_seed_1_an_empty_target_lane_is_a_gap_to_merge_into() {
    let dir = tempfile::tempdir().expect("tmp");
    common::write(
        dir.path(),
        "sparse.rou.xml",
        "<routes>\n    <vType id=\"car\" length=\"4.8\" width=\"1.9\" carFollowModel=\"IDM\"/>\n    <route id=\"main\" edges=\"upstream merge downstream\"/>\n    <flow id=\"f\" type=\"car\" route=\"main\" begin=\"0\" end=\"100\" vehsPerHour=\"900\" departLane=\"random\" departSpeed=\"random\"/>\n</routes>\n",
    );
    let net = common::root().join("sumo_nets/twolane/twolane.sumocfg");
    let file = common::write(
        dir.path(),
        "sparse.toml",
        &format!(
            "merge_zone_m = 200\npolicy = \"game-tree\"\n[network]\nsumocfg = {:?}\nego_lane = \"merge_0\"\ntarget_lane = \"merge_1\"\n[traffic]\nsource = \"routes\"\nroute_files = [\"sparse.rou.xml\"]\nwarmup_s = 60\n",
            net.to_string_lossy()
        ),
    );
    let sc = densemerge::scenario::load(&file).unwrap_or_else(|e| panic!("{e}"));
    let r = episode(&sc, 1);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert!(r.merge_time_s.expect("merged") < 10.0, "{r:?}");
}

/// C-IDM with every car cooperating at 9.6 m, gap acceptance, seed 80000: a
/// car ahead of the ego counted as yielding to it, followed the ego "projected"
/// behind it, stopped, and the ego drove into it (7 of 20 episodes). Only a car
/// behind the ego can take it as its leader.
#[test]
fn cidm_9_6_c_1_gap_acceptance_seed_80000_no_car_ahead_stops_for_the_ego() {
    let sc = common::with(&common::bundled("cidm-9.6.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance;
        raw.cidm.c = Some(1.0);
    });
    let r = episode(&sc, 80000);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// The planner in the C-IDM lane drop (`scenarios/cidm-2.4.toml`, c = 1, seed
/// 80000): every car passes the ego within a replan or two, so a car learnt on
/// its own is gone before its posterior leaves the prior (the offset type); the
/// ego probed gap after gap behind it, slowing, and timed out. A car first seen
/// now starts from what the cars before it showed (`pooled_prior_cars`), and
/// the ego merges; with each car learnt alone it still does not (both with the
/// previous target let go each replan, the paper's argmax).
#[test]
fn cidm_2_4_c_1_seed_80000_the_next_car_is_expected_to_cooperate_as_the_last_ones_did() {
    let set = |rt: &mut ResponseTypeParams, pooled_prior_cars: f64| {
        rt.pooled_prior_cars = pooled_prior_cars;
        // The target kept or not: the prior alone decides.
        rt.keep_target_margin = 0.0;
    };
    cidm_2_4_merges_with_and_not_without(80000, |raw| raw.cidm.c = Some(1.0), set, (1.0, 0.0));
}

/// The planner in the C-IDM lane drop with cooperation drawn per car
/// (`scenarios/cidm-2.4.toml`, Bernoulli(0.5), seed 80003): the car beside the
/// ego did not cooperate, and from 6 s to 33 s the gap tree chose, replan
/// after replan, the gap ahead of it and the gap behind it in turn, worth
/// about the same; driving with the queue, the ego won neither and timed out.
/// Keeping the previous target while it is worth 1/1.5 of the best
/// (`keep_target_margin`, set in the scenario), it merges.
#[test]
fn cidm_2_4_p_0_5_seed_80003_two_gaps_of_equal_worth_are_not_chased_in_turn() {
    let set = |rt: &mut ResponseTypeParams, margin: f64| rt.keep_target_margin = margin;
    cidm_2_4_merges_with_and_not_without(80003, |_| {}, set, (0.5, 0.0));
}

/// The same world at depth 3 (Bernoulli(0.5), seed 71000, found by a
/// 2,700-episode soak of the lane drop at depths 1–3): the previous target,
/// kept while its tree value was within the margin, was held on to after its
/// follower had refused, because at depth 3 the back-ups make every gap worth
/// about as much; half the episodes timed out. A target is now kept only
/// while its own chance of success is at least `keep_target_min_chance` of
/// the best's.
#[test]
fn cidm_2_4_p_0_5_depth_3_seed_71000_a_refused_target_is_let_go() {
    let set = |rt: &mut ResponseTypeParams, share: f64| rt.keep_target_min_chance = share;
    cidm_2_4_merges_with_and_not_without(71000, |raw| raw.depth = 3, set, (0.25, 1e-9));
}

/// The planner's episode `seed` of `scenarios/cidm-2.4.toml` edited by
/// `edit`, with `set` giving a response-type key the value `with` and then
/// `without`: it merges without contact with the one and times out with the
/// other (the control).
fn cidm_2_4_merges_with_and_not_without(
    seed: u64,
    edit: impl Fn(&mut densemerge::scenario::RawScenario),
    set: impl Fn(&mut ResponseTypeParams, f64),
    (with, without): (f64, f64),
) {
    let run = |value: f64| {
        let sc = common::with(&common::bundled("cidm-2.4.toml"), |raw| {
            edit(raw);
            set(
                raw.planner
                    .response_types
                    .as_mut()
                    .expect("cidm-2.4.toml turns response types on"),
                value,
            );
        });
        episode(&sc, seed)
    };
    let on = run(with);
    assert_eq!(on.outcome, Outcome::Merged, "{on:?}");
    assert_eq!((on.collisions_own, on.collisions_sim), (0, 0), "{on:?}");
    let off = run(without);
    assert_eq!(off.outcome, Outcome::Timeout, "the control: {off:?}");
}

/// Gap acceptance in the C-IDM lane drop (`scenarios/cidm-2.4.toml`, c = 1,
/// seed 71002, found by the lane-drop batch on seeds it does not bundle): the
/// ego turned towards a gap that was then refused, braked to its waiting
/// position with its nose across the marking, and stood there 81.9 s, because
/// a standing car cannot steer back. It now rolls at a crawl into its reserve
/// while it steers back, and waits in its lane.
#[test]
fn cidm_2_4_c_1_gap_acceptance_seed_71002_rolls_to_steer_back_instead_of_standing_across_the_marking() {
    let sc = common::with(&common::bundled("cidm-2.4.toml"), |raw| {
        raw.policy = PolicyKind::GapAcceptance;
        raw.cidm.c = Some(1.0);
    });
    let r = episode(&sc, 71002);
    assert!(
        r.straddle_stall_s <= 3.0,
        "stood across the marking {} s: {r:?}",
        r.straddle_stall_s
    );
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// The ego on the on-ramp route under SUMO's LC2013 (`scenarios/onramp-route.toml`,
/// seed 1): it departs at 6 m/s, above its SUMO type's desired speed (the traffic's
/// 4.8 m/s), and SUMO refused the departure ("Departure speed for vehicle 'ego' is
/// too high"): every episode an error row. A SUMO-driven ego now departs at most at
/// its desired speed. (In SUMO's own traffic, where its cars make room for a
/// SUMO lane changer, it then merges; among the threshold model's blocking rear
/// cars it rarely does.)
#[test]
fn onramp_route_sumo_lc2013_seed_1_departs_at_most_at_its_desired_speed() {
    let sc = common::with(&common::bundled("onramp-route.toml"), |raw| {
        raw.policy = PolicyKind::SumoLc2013;
        raw.traffic.model = TrafficModelKind::Idm;
    });
    let r = run_scenario(&sc, 1, &RunOptions::default(), Box::new(()), &mut ())
        .unwrap_or_else(|e| panic!("{e}"))
        .result;
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// The point merge with the published C-IDM traffic, every car cooperating
/// (`scenarios/cidm-published.toml`, c = 1), seed 95028: a cooperating car
/// stopped just behind the ego, which stood inside the long gap ahead of that
/// car. The gap tree measured each gap from its centre, 25 m ahead of the ego,
/// and preferred a closed gap behind; the ego waited for it to the timeout. A
/// long gap beside the ego is now measured from the nearest place the ego fits
/// in it.
#[test]
fn cidm_published_c_1_seed_95028_merges_into_the_long_gap_it_stands_in() {
    let sc = common::with(&common::bundled("cidm-published.toml"), |raw| {
        raw.cidm.c = Some(1.0);
    });
    let r = episode(&sc, 95028);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    // Aiming every gap at its centre (the behaviour before the fix) timed out
    // here until beliefs were read from the car beside the ego; it now merges
    // too (at 16.8 s), so it is no longer a control for this fix.
}

/// Depth 3 at 9.6 m with `b_safe` = 4 m/s², seeds 30010 and 30021 (issue #38):
/// the planner predicted the yielding car behind the ego to brake as hard as its
/// model asked, up to 9 m/s², so it committed to a gap that only an emergency
/// yield could open, and the car did brake 9 m/s². A considerate planner counts
/// on a yield of at most `b_safe`. Before (the yield not bounded): imposed
/// braking 9.0 m/s² in both, merged at 4.5 and 5.4 s.
#[test]
fn gap_9_6_depth_3_b_safe_4_seeds_30010_30021_a_yield_is_not_counted_on_beyond_b_safe() {
    let sc = common::with(&common::bundled("gap-9.6.toml"), |raw| {
        raw.depth = 3;
        raw.planner.b_safe_mps2 = Some(4.0);
    });
    for seed in [30010, 30021] {
        let r = episode(&sc, seed);
        assert_eq!(r.outcome, Outcome::Merged, "seed {seed}: {r:?}");
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "seed {seed}: {r:?}");
        let imposed = r.metrics.imposed_max_decel_mps2.expect("a car is behind the ego");
        assert!(
            imposed < 8.0,
            "seed {seed}: a car braked {imposed} m/s² for the ego: {r:?}"
        );
    }
}

/// Envelope, network 1, every car yields, 8 m/s, 2.4 m gaps, depth 1, seed
/// 40002 (issue #38's envelope soak, imposed braking ≥ 8 m/s² with `b_safe`
/// on): the ego probed near its lane's end and the car ahead of it left the
/// sensing range; with no car ahead in view the threshold model had no rear car
/// and handed the yielding car behind the ego back to SUMO, which does not see
/// an ego beside it: it accelerated to 0.5 m behind the ego's rear, and when
/// the ego's body entered its path the guard braked it at 9 m/s². The rear car
/// now stays the rear car on a free road. Before: imposed 9.0 m/s², the rear
/// car braked 9 m/s², min headway 0.20 s. (Since the prediction caps headways at
/// the closest follower's, the ego merges sooner, 0.24 s ahead of the yielding
/// car, squeezing past it at 0.03 s while crossing, as the paper's planner does:
/// the headway no longer tells the fix apart, the rear car's braking does.)
#[test]
fn envelope_env1_yield_8_mps_2_4_m_seed_40002_the_rear_car_is_not_released_when_no_car_ahead_is_in_view() {
    let sc = common::with(&common::bundled("envelope/env1.toml"), |raw| {
        raw.depth = 1;
        raw.timeout_s = 240.0;
        raw.traffic.speed_mps = 8.0;
        raw.traffic.gap_mean_m = 2.4;
        raw.traffic.gap_noise_m = 0.4;
        raw.threshold.reaction_min_m = -1.5;
        raw.threshold.reaction_max_m = -1.5;
        raw.threshold.yield_min_m = -2.2;
        raw.threshold.yield_max_m = -2.2;
    });
    let r = episode(&sc, 40002);
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    let imposed = r.metrics.imposed_max_decel_mps2.expect("a car is behind the ego");
    assert!(imposed <= 4.5 + 1e-9, "a car braked {imposed} m/s² for the ego: {r:?}");
    let rear = r.metrics.rear_max_decel_mps2.expect("a rear car");
    assert!(rear < 8.0, "the guard held the rear car at {rear} m/s²: {r:?}");
}

/// The planner without MOBIL's criterion (`b_safe_mps2` unset), as when the
/// rule a test guards was found: with the criterion on (the envelope's and
/// `stop-and-go.toml`'s default since issue #38) the ego rightly waits in these
/// episodes rather than make the car behind it brake harder than 4 m/s², and
/// the rule under test is never reached.
fn criterion_off(raw: &mut densemerge::scenario::RawScenario) {
    raw.planner.b_safe_mps2 = None;
}

/// `sc` without MOBIL's criterion ([`criterion_off`]).
fn off(sc: &densemerge::scenario::Scenario) -> densemerge::scenario::Scenario {
    common::with(sc, criterion_off)
}

/// The envelope's "every car blocks" regime: every car reacts at −1.5 m and
/// never yields.
fn every_car_blocks(raw: &mut densemerge::scenario::RawScenario) {
    raw.threshold.reaction_min_m = -1.5;
    raw.threshold.reaction_max_m = -1.5;
    raw.threshold.yield_min_m = 3.7;
    raw.threshold.yield_max_m = 3.7;
}

/// The envelope's "nobody reacts" regime: every car keeps its IDM on its leader.
fn nobody_reacts(raw: &mut densemerge::scenario::RawScenario) {
    raw.threshold.reaction_min_m = 3.7;
    raw.threshold.reaction_max_m = 3.7;
}

/// `sc` with joint interaction.
fn joint(sc: &densemerge::scenario::Scenario) -> densemerge::scenario::Scenario {
    common::with(sc, |raw| {
        raw.planner.ablation.interaction = densemerge::planner::params::InteractionMode::Joint
    })
}

/// Runs `sc` at `seed` and asserts it merged without a collision of either kind.
fn merges_cleanly(sc: &densemerge::scenario::Scenario, seed: u64) {
    let r = episode(sc, seed);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// An envelope case: `env` at `speed_mps`, gaps of `gap_m` ± `noise_m`, a steady
/// queue, paper thresholds, at `depth` (single interaction).
fn envelope_steady(env: &str, speed_mps: f64, gap_m: f64, noise_m: f64, depth: u32) -> densemerge::scenario::Scenario {
    common::with(&common::bundled(&format!("envelope/{env}.toml")), |raw| {
        raw.depth = depth;
        raw.traffic.speed_mps = speed_mps;
        raw.traffic.gap_mean_m = gap_m;
        raw.traffic.gap_noise_m = noise_m;
    })
}

/// [`envelope_steady`] with stop-and-go: the queue's leader stops every 40 s.
fn envelope_wave(env: &str, speed_mps: f64, gap_m: f64, noise_m: f64, depth: u32) -> densemerge::scenario::Scenario {
    common::with(&envelope_steady(env, speed_mps, gap_m, noise_m, depth), |raw| {
        raw.traffic.leader_wave = Some(densemerge::traffic::leader::LeaderWave {
            period_s: 40.0,
            min_speed_mps: 0.0,
        });
    })
}

/// Envelope, network 2, paper thresholds, 1 m/s, 2.4 m gaps, steady queue, depth 1,
/// seed 40001 (a soak timeout, also at depth 3): beliefs were read only from the
/// tree's target follower, and only while the ego was beside it. With every gap's
/// `p` between 0.27 and 0.32 the tree chose the gap ahead, then the one behind, then
/// the one behind that, in an 8 s cycle from 58 s to the timeout, so the blocking
/// car beside the ego (η = +0.57) and the yielding car behind it were never
/// observed and kept the initial belief. Now the car beside the ego is observed
/// whatever gap the tree chose. Before (adb73e4): a timeout.
#[test]
fn envelope_env2_paper_1_mps_2_4_m_depth_1_seed_40001_observes_the_car_beside_the_ego() {
    let r = episode(&envelope_steady("env2", 1.0, 2.4, 0.4, 1), 40001);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// Envelope, network 1, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go, depth 2,
/// seed 80000 (a timeout of the envelope on seeds it does not use): the ego chose
/// its nudge (d = −0.9) at 88 of 108 replans, beside cars that ignored it, where
/// a car counts as not yielding only with the ego past −0.5. The nudge won the
/// L1 choice over the probe by about 0.01: the probe waits 0.15 m from the car
/// beside, exactly the risk reward's scale then, so a few millimetres of drift
/// cost it risk (0.96 against 1.0). With the scale below the probe's clearance
/// (`risk_scale_m` 0.1) the ego probes, and a car that ignores the probe counts.
/// Before (0.15): a timeout. The rule is guarded at the decision level
/// (`planner::game::tests::waiting_at_the_probe_costs_no_risk_even_drifted_towards_the_car_beside`).
#[test]
fn envelope_env1_paper_2_mps_1_5_m_wave_depth_2_seed_80000_probes_instead_of_nudging_for_ever() {
    // Under the paper's observation rule, as when it was found: reading what a
    // car's leader explains as no response changes this episode (the ego
    // merges at 215.6 s in the envelope's 240 s, and the old scale at 138.5 s).
    let sc = common::with(&envelope_wave("env1", 2.0, 1.5, 0.25, 2), |raw| {
        raw.planner.ablation.observe_leader_explained = false;
        criterion_off(raw);
    });
    let r = episode(&sc, 80000);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// Envelope, network 2, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go, depth 2,
/// seed 40002 (a soak timeout): waiting at its probe for a gap behind, the ego kept
/// rolling at 30 % of the gap's speed though it needed no more steering, so the
/// queue passed it slowly and the car that yields came by too late. The roll now
/// fades out within `roll_until_m` of the intention's offset. Before
/// (`roll_until_m = 0`, the old behaviour): merged 55 s later. The rule is
/// guarded at the decision level (`planner::intentions::tests::
/// waiting_for_a_gap_behind_the_ego_rolls_to_steer_and_stands_once_at_its_offset`).
#[test]
fn envelope_env2_paper_2_mps_1_5_m_wave_depth_2_seed_40002_waits_standing_at_its_probe() {
    // The envelope's 240 s: since what a car's leader explains is no response,
    // the ego merges here at 125.7 s (rolling all the way, at 180.6 s).
    let sc = common::with(&envelope_wave("env2", 2.0, 1.5, 0.25, 2), |raw| raw.timeout_s = 240.0);
    let now = episode(&sc, 40002);
    assert_eq!(now.outcome, Outcome::Merged, "{now:?}");
    assert_eq!((now.collisions_own, now.collisions_sim), (0, 0), "{now:?}");
}

/// Envelope, network 2, paper thresholds, 5 m/s, 1.5 m gaps, stop-and-go, depth 3,
/// seed 40002 (the soak's collision once the ego could stand at its offset): mostly
/// over the marking inside its gap, the ego rolled at about 1 cm/s into the
/// standing gap leader 9 cm ahead; every replan found the contact beyond the
/// time-to-reaction. The roll now stops 1 m behind a car ahead whose path the ego
/// is in, and a standing car closer than its minimum gap is predicted to hold it.
#[test]
fn envelope_env2_paper_5_mps_1_5_m_wave_depth_3_seed_40002_no_roll_into_a_standing_leader() {
    let r = episode(&envelope_wave("env2", 5.0, 1.5, 0.25, 3), 40002);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// Envelope, network 1, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go, depth 3,
/// seed 40002, with the roll fading within 0.1 m (a soak collision while that
/// setting was tried): its nose 7 cm past a standing car's rear and 2 mm from its
/// side, the ego set off as the wave restarted; the planner predicted that car,
/// 0.75 m behind its own leader, to pull away at once (its fitted minimum gap was
/// half its gap), SUMO's car waited. Now such a car holds its gap until its leader
/// leaves, and the ego does not roll into a car ahead in its path.
#[test]
fn envelope_env1_paper_2_mps_1_5_m_wave_depth_3_seed_40002_a_compressed_car_is_not_predicted_to_pull_away() {
    let sc = common::with(&envelope_wave("env1", 2.0, 1.5, 0.25, 3), |raw| {
        raw.planner.robustness.roll_until_m = 0.1
    });
    let r = episode(&sc, 40002);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.straddle_stall_s <= 3.0, "{r:?}");
    assert!(r.straddle_stand_s <= 3.0, "stood across the marking: {r:?}");
}

/// Envelope, network 2 (100 m zone), paper thresholds, 8 m/s, 1.5 m gaps,
/// stop-and-go, depth 1 joint, seed 40002 (a soak timeout): committing 10 m before
/// its lane's end, the ego's lateral move (6 m look-ahead) was not done when it
/// reached the end; it stopped there with its body 0.18 m short of the marking,
/// and a standing car cannot steer: it stood to the timeout. A move into the
/// target lane now looks ahead at most a third of the room left.
#[test]
fn envelope_env2_paper_8_mps_1_5_m_wave_depth_1_joint_seed_40002_does_not_stand_at_its_lane_end() {
    merges_cleanly(&joint(&envelope_wave("env2", 8.0, 1.5, 0.25, 1)), 40002);
}

/// Envelope, network 1, paper thresholds, 8 m/s, 3.6 m gaps, stop-and-go, depth 3
/// joint, seed 40002 (a soak timeout): a commit begun at the waiting line was
/// given up 1.1 m past it at d = −1.49. Past the line every waiting intention
/// braked to a standstill, so none could steer to its offset; the ego stood
/// there 60 s, where almost no car's thresholds reach, to the timeout. Past its
/// line a waiting intention now creeps to its offset within half the reserve.
#[test]
fn envelope_env1_paper_8_mps_3_6_m_wave_depth_3_joint_seed_40002_creeps_to_its_offset_past_the_waiting_line() {
    merges_cleanly(&joint(&envelope_wave("env1", 8.0, 3.6, 0.6, 3)), 40002);
}

/// Envelope, network 3, nobody reacts, 5 m/s, 2.4 m gaps, stop-and-go, depth 1,
/// seed 60000 (an unseen-seed soak's collision, at every depth and mode): nearly
/// merged at 10.7 m/s as the wave braked the car ahead at 4 m/s², the ego found
/// nothing admissible; its fallback braked at 2 m/s² only and ran into that car.
/// The fallback now brakes at least as hard as keeping behind the car ahead
/// whose path it is in needs.
#[test]
fn envelope_env3_nobody_reacts_5_mps_2_4_m_wave_depth_1_seed_60000_the_fallback_brakes_for_the_car_ahead() {
    let sc = common::with(&envelope_wave("env3", 5.0, 2.4, 0.4, 1), |raw| {
        nobody_reacts(raw);
    });
    let r = episode(&sc, 60000);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_ne!(r.outcome, Outcome::Collision, "{r:?}");
}

/// Envelope, network 1, every car blocks, 3.5 m/s, 9.6 m gaps, depth 1, seed
/// 60002 (an unseen-seed soak's SUMO collision, at every depth and mode): the
/// ego started with its rear at the front of the car behind and steered across
/// at 17° while that car, blocking, accelerated. The guard took it once the
/// ego's box was in its path, when SUMO, which sees the ego as the stretch
/// [front − length, front] of the target lane once its front point is over,
/// already had the two overlapping by 5 cm. The guard now takes a car the model
/// drives half a second before the ego's box would reach its path at its
/// lateral speed, if it would have to brake hard for the ego.
#[test]
fn envelope_env1_every_car_blocks_3_5_mps_9_6_m_depth_1_seed_60002_the_guard_anticipates_the_ego() {
    let sc = common::with(&common::bundled("envelope/env1.toml"), |raw| {
        raw.depth = 1;
        raw.traffic.speed_mps = 3.5;
        raw.traffic.gap_mean_m = 9.6;
        raw.traffic.gap_noise_m = 1.6;
        every_car_blocks(raw);
    });
    let r = episode(&sc, 60002);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
}

/// Envelope, network 1, nobody reacts, 2 m/s, 1.5 m gaps, stop-and-go, depth 3,
/// seed 40002 (a collision in a trial run of braking for the car ahead): braking
/// only to shed its speed excess over the car ahead, the ego, falling back,
/// braked as hard as that car (3.3 m/s² for the wave) and no harder; the excess
/// never went and it touched that car. It now also stops behind where a braking
/// car ahead would stop.
#[test]
fn envelope_env1_nobody_reacts_2_mps_1_5_m_wave_depth_3_seed_40002_keeps_behind_a_braking_car_ahead() {
    let sc = common::with(&envelope_wave("env1", 2.0, 1.5, 0.25, 3), |raw| {
        nobody_reacts(raw);
    });
    for sc in [sc.clone(), joint(&sc)] {
        let r = episode(&sc, 40002);
        assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
        assert_ne!(r.outcome, Outcome::Collision, "{r:?}");
    }
}

/// Envelope, network 3, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go, depth
/// 1, seed 60000 (an unseen-seed soak's timeout): committing into a 12 m gap whose
/// follower yielded, the ego's commit (tracking the gap's centre) was predicted
/// to run into the gap leader braking at 3.6 m/s² for the wave; only backing out
/// stayed admissible, and the ego gave the gap up. Then it braked behind that
/// leader and merged at 115 s (the controller's side is
/// `every_intention_brakes_to_keep_behind_the_car_ahead_in_its_path`). Since the
/// belief is read from the car beside the ego, depth 1 no longer meets that gap:
/// of the seven cars it meets only one could yield to its probe (ρ = −0.26 against
/// the probe's −0.3), and it times out safely, while depth 3, which timed out
/// before, merges at 91 s.
#[test]
fn envelope_env3_paper_2_mps_1_5_m_wave_seed_60000_merges_at_depth_3_and_waits_safely_at_depth_1() {
    let depth_1 = episode(&off(&envelope_wave("env3", 2.0, 1.5, 0.25, 1)), 60000);
    assert_eq!((depth_1.collisions_own, depth_1.collisions_sim), (0, 0), "{depth_1:?}");
    assert!(depth_1.straddle_stall_s <= 3.0, "{depth_1:?}");
    assert!(depth_1.straddle_stand_s <= 3.0, "stood across the marking: {depth_1:?}");
    merges_cleanly(&off(&envelope_wave("env3", 2.0, 1.5, 0.25, 3)), 60000);
}

/// Envelope, network 2, paper thresholds, 1 m/s, 1.5 m gaps, stop-and-go, depth 2
/// joint, seed 120002 (a timeout on seeds the envelope does not use, at five of the
/// six planner variants): with the pure-pursuit look-ahead at least 6 m (the
/// default), the ego's lateral error decays e-fold per 6 m of travel, and at
/// 1 m/s, in a queue that stands for much of each wave, it took 56 s to steer from
/// −1.6 to its probe (−0.45) while the cars it could have probed went by; the
/// first that yields came beside it 13 s before the timeout. With
/// `steer_lookahead_min_m` = 4 m and `observe_following_as_neither` (a car
/// following its leader through the wave is not read as yielding) it merges at
/// 106 s; with either alone it timed out. Not the defaults: they cost the depth
/// ablation its significant depth-2 gain (`docs/readings.md`). The two rules
/// are guarded at the decision level (`planner::intentions::tests::
/// at_low_speed_the_look_ahead_floor_sets_how_fast_the_ego_steers_to_its_offset`,
/// `planner::belief::tests::observations_classify_yield_close_and_nothing`).
#[test]
fn envelope_env2_paper_1_mps_1_5_m_wave_depth_2_joint_seed_120002_merges_with_the_slow_traffic_options() {
    let sc = joint(&off(&envelope_wave("env2", 1.0, 1.5, 0.25, 2)));
    let both = common::with(&sc, |raw| {
        raw.planner.robustness.steer_lookahead_min_m = 4.0;
        raw.planner.ablation.observe_following_as_neither = true;
    });
    merges_cleanly(&both, 120002);
}

/// Envelope, network 3, paper thresholds, 5 m/s, 3.6 m gaps, stop-and-go, depth 3
/// joint, seed 40001 (the spec's one timeout in this world): the first car that
/// yields came at 112 s and stopped with its front 1.2 m ahead of the ego's rear
/// and a gap of 20–25 m open ahead of it. The ego stood at its waiting line, 12 m
/// before its lane's end, where every move into that gap steered its body into the
/// yielding car: the commit was inadmissible at every replan to the timeout. Now,
/// while its gap's follower stands or crawls, a waiting intention pulls its rear
/// 1 m ahead of that car (within half the reserve) and the ego merges, at 118.9 s.
/// Before (3d78259): a timeout.
#[test]
fn envelope_env3_paper_5_mps_3_6_m_wave_depth_3_joint_seed_40001_pulls_ahead_of_a_yielding_car_beside_its_rear() {
    merges_cleanly(&joint(&envelope_wave("env3", 5.0, 3.6, 0.6, 3)), 40001);
}

/// Envelope, network 3 (300 m zone), paper thresholds, 1 m/s, 9.6 m gaps, steady
/// queue, depth 2, seed 80002 (a timeout on seeds the envelope does not use, in
/// both modes, with and without the wave): committing at 4 s into a 9.8 m gap,
/// the ego tracked the gap at its crawl and its lateral move stalled with its
/// nose across the marking when the follower (η = −0.51) blocked and the gap
/// closed; from there it probed cars that ignored it to the timeout. Across the
/// marking in a gap that stands or crawls a move into the target lane now creeps
/// on at `fallback_roll_mps` (a standing car cannot steer): the ego's centre
/// passed that car's η, the car yielded, and the ego merged at 20 s.
/// Before (df022d5): a timeout.
#[test]
fn envelope_env3_paper_1_mps_9_6_m_depth_2_seed_80002_creeps_on_across_the_marking_and_merges() {
    merges_cleanly(&off(&envelope_steady("env3", 1.0, 9.6, 1.6, 2)), 80002);
}

/// Envelope, network 1, paper thresholds, 5 m/s, 3.6 m gaps, stop-and-go, depth 2,
/// seed 40002 (the spec's slowest merge in its world): committed into the gap a car
/// yielded, the ego stood from 80 s to 90 s 1 m behind the standing gap leader,
/// its heading 0.2 rad and its rear corner 3 cm short of the marking, until the
/// wave moved the queue on. It now creeps to half a metre behind that car, which
/// straightens it over the marking. Before (df022d5): merged at 90.7 s.
#[test]
fn envelope_env1_paper_5_mps_3_6_m_wave_depth_2_seed_40002_does_not_stand_yawed_short_of_the_marking() {
    let r = episode(&envelope_wave("env1", 5.0, 3.6, 0.6, 2), 40002);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    let t = r.merge_time_s.unwrap_or(f64::INFINITY);
    assert!(t < 88.0, "merged at {t} s: {r:?}");
}

/// Envelope, network 2, paper thresholds, 8 m/s, 2.4 m gaps, stop-and-go, depth 1,
/// seed 80002 (a 7.6 s stall while the creep was tried alone): creeping on, the
/// ego's nose was 0.5 m behind the standing gap leader with its centre 2 cm short
/// of the marking. The target stayed with the gap the ego's body was in only once
/// its centre was over, so the tree switched to the 0.9 m gap ahead (its follower's
/// belief was higher), where nothing was admissible. A body in the path of the
/// cars beside it is now in their gap whatever its centre, as a centre over the
/// marking is.
#[test]
fn envelope_env2_paper_8_mps_2_4_m_wave_depth_1_seed_80002_a_nose_in_its_gap_keeps_that_gap_as_target() {
    let r = episode(&envelope_wave("env2", 8.0, 2.4, 0.4, 1), 80002);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert!(r.straddle_stall_s <= 3.0, "{r:?}");
    // Its nose in its gap, it stands across the marking through the wave's
    // stand (18.5 s here) and merges as the queue sets off.
}

/// Envelope, network 3, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go, depth 1,
/// seed 160000 (a timeout at 120 s and at 240 s): the ego went along beside the
/// same two cars from 26 s to the end, one blocking, one that never reacts at the
/// probe's −0.30. Each time the queue set off, that car's leader went first and
/// its gap grew; each time the queue stopped, it braked behind its leader. Both
/// read as yielding, its belief rose to 0.96, and the tree kept to its gap, which
/// opened to 7.7 m for a second at 4 m/s² and closed again, so no car came by.
/// What a car's own leader explains is no longer read as a response to the ego.
#[test]
fn envelope_env3_paper_2_mps_1_5_m_wave_depth_1_seed_160000_does_not_read_following_its_leader_as_yielding() {
    let r = episode(&off(&envelope_wave("env3", 2.0, 1.5, 0.25, 1)), 160000);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// Network 4 (4 main lanes, ego lane on the right, 180 m zone, 3.3 m lanes; a soak
/// of generated networks that the envelope spec does not run), paper thresholds,
/// 8 m/s, 4.8 m gaps, stop-and-go, depth 3 joint, seed 300000 (240 s): standing
/// 5.4 m before its lane's end, the ego committed into the gap a yielding car
/// opened, steered to 32° and stopped at 111.5 s with its centre 0.6 m over the
/// marking and its front 0.5 m before the end, where the wall stops a body aligned
/// with the road. The part of its body still in the ego lane was 2.2 m before the
/// end; standing, it could not steer, and it stood there to the timeout with the
/// commit admissible (so no stall was counted). The wall now stops the part of the
/// body in the ego lane. Before (1c89fea): a timeout.
#[test]
fn envelope_env4_paper_8_mps_4_8_m_wave_depth_3_joint_seed_300000_steers_on_past_a_wall_only_its_rear_could_meet() {
    let sc = common::with(&envelope_wave("env4", 8.0, 4.8, 0.8, 3), |raw| {
        raw.planner.ablation.interaction = densemerge::planner::params::InteractionMode::Joint;
        raw.timeout_s = 240.0;
    });
    let r = episode(&sc, 300000);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// The OSM junction's loop ramp, seed 4: the ramp's OSM way runs its last
/// 60 m on the motorway's right lane; followed as drawn, the ego's body
/// crossed the marking 40–60 m before the zone, the rear car braked at
/// 9 m/s² and the own check counted a collision. The approach now keeps the
/// ego's side off the marking before the zone, and hands over to the policy
/// before any of its body crosses it.
#[test]
fn osm_loop_seed_4_the_approach_keeps_the_body_off_the_marking_before_the_zone() {
    use densemerge::episode::{DecisionRecord, FnDecisionObserver, APPROACH};
    let sc = common::bundled("osm-loop.toml");
    let mut crossed: Vec<(f64, f64)> = Vec::new();
    let mut handed_over_at: Option<f64> = None;
    let mut observer = FnDecisionObserver(|d: &DecisionRecord| {
        if d.binding_limit != Some(APPROACH) {
            handed_over_at.get_or_insert(d.ego.s_m);
        } else if d.ego.heading_rad.abs() < std::f64::consts::FRAC_PI_4 {
            let reach = densemerge::geom::contact::reach_d_m(d.ego.d_m, d.ego.heading_rad, 4.8, 1.9);
            if reach > 0.0 {
                crossed.push((d.time_s, reach));
            }
        }
    });
    let r = run_scenario(&sc, 4, &RunOptions::default(), Box::new(()), &mut observer)
        .expect("runs")
        .result;
    assert_eq!(
        (r.collisions_own, r.collisions_sim),
        (0, 0),
        "{:?}",
        (r.outcome, r.sim_steps)
    );
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
    assert!(crossed.is_empty(), "over the marking on the approach: {crossed:?}");
    let zone = sc.network().ego_lane_start_s_m;
    let at = handed_over_at.expect("the policy drove");
    assert!(
        at >= zone - 2.0 * 4.8,
        "handed over at s = {at:.1} m, the zone starts at {zone:.1} m"
    );
    let dev = r.approach_max_dev_m.expect("an approach");
    assert!(dev < 1.0, "within 1 m of its lanes: {dev}");
}

/// The OSM junction's straight ramp in dense 5 m/s traffic with SUMO's IDM,
/// seed 70006 (the real-network envelope): SUMO's own ramp cars drive the
/// ego's approach too, and the approach followed its path at its speed law
/// alone; the ego ran into a ramp car (own check and SUMO). The approach now
/// follows the car ahead on its lanes.
#[test]
fn osm_straight_dense_5_seed_70006_the_approach_follows_the_ramp_car_ahead() {
    let sc = common::with(&common::bundled("osm-straight.toml"), |raw| {
        raw.traffic.route_files = vec!["../sumo_nets/osm-junction/demand/dense-5.rou.xml".into()];
        raw.traffic.speed_mps = 5.0;
        raw.traffic.warmup_s = 560.0;
        raw.traffic.model = TrafficModelKind::Idm;
        raw.timeout_s = 260.0;
        raw.depth = 1;
    });
    let r = run_scenario(&sc, 70006, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    assert!(
        !matches!(r.outcome, Outcome::Collision | Outcome::OffRoad),
        "{:?}",
        (r.outcome, r.sim_steps)
    );
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.min_distance_m > 0.05, "kept behind: {}", r.min_distance_m);
}

/// The point merge, C-IDM with c = 1, 2.4 m gaps, seed 90000 (issue #39): a
/// C-IDM car yields only to an ego that will reach the merge point first. The
/// paper's planner tracked the long gaps behind it that the cars it had passed
/// opened, slowed below the traffic, and stood at its waiting line to the
/// timeout, where nobody yields to a standing car. With response types the
/// car behind learns to be of the arrival type, the gap tree counts its yield
/// where the ego can stay first, and the ego keeps up and merges (with them
/// off, it timed out). The rules are guarded at the decision level
/// (`planner::response_types::tests`, `planner::rollout::tests::
/// yield_if_first_yields_only_while_the_ego_gets_to_the_merge_point_first`).
#[test]
fn cidm_point_c_1_2_4_seed_90000_response_types_keep_the_ego_first_and_it_merges() {
    let with = |types: bool| {
        common::with(&common::bundled("cidm-point.toml"), |raw| {
            raw.cidm.c = Some(1.0);
            raw.traffic.gap_mean_m = 2.4;
            raw.planner.response_types = types.then(Default::default);
        })
    };
    let on = episode(&with(true), 90000);
    assert_eq!(on.outcome, Outcome::Merged, "{on:?}");
    assert_eq!((on.collisions_own, on.collisions_sim), (0, 0), "{on:?}");
    let imposed = on.metrics.imposed_max_decel_mps2.unwrap_or(0.0);
    assert!(imposed < 4.5, "a considerate merge: {imposed} m/s²");
}

/// The paper's lane drop at 4.8 m, IDM traffic, `b_safe` = 4 m/s², seed 30000
/// (issue #38): the rear car yielded, and the prediction, fitting its headway
/// to the gap it had opened, had it brake 9 m/s² for the merge into that very
/// gap; the ego waited 42.2 s. Capped at the traffic's closest follower's
/// headway (`planner.prediction_headway`, `auto` with `b_safe` on), the yielded
/// gap is taken at once, asking no more of the car than its yield already does.
#[test]
fn gap_4_8_b_safe_4_seed_30000_a_yielded_gap_is_no_long_headway() {
    let (capped, fitted) = capped_and_fitted("gap-4.8.toml", 30000, |raw| raw.planner.b_safe_mps2 = Some(4.0));
    assert!(capped.merge_time_s.expect("merged") < 20.0, "{capped:?}");
    // The control: fitted to the gap, the same episode waits (42.2 s when found).
    assert!(fitted.merge_time_s.is_none_or(|t| t > 30.0), "{fitted:?}");
}

/// A bundled scenario edited by `edit`, run at `seed` with the prediction's
/// headway capped (`auto`, with `b_safe` on) and fitted to each car's gap;
/// asserts that the capped run merges, collision-free, imposing at most the
/// threshold model's yield (4.5 m/s²).
fn capped_and_fitted(
    name: &str,
    seed: u64,
    edit: impl Fn(&mut densemerge::scenario::RawScenario),
) -> (densemerge::episode::EpisodeResult, densemerge::episode::EpisodeResult) {
    use densemerge::planner::params::PredictionHeadway;
    let run = |headway| {
        let sc = common::with(&common::bundled(name), |raw| {
            edit(raw);
            raw.planner.prediction_headway = headway;
        });
        episode(&sc, seed)
    };
    let capped = run(PredictionHeadway::Auto);
    assert_eq!(capped.outcome, Outcome::Merged, "{capped:?}");
    assert_eq!((capped.collisions_own, capped.collisions_sim), (0, 0), "{capped:?}");
    let imposed = capped.metrics.imposed_max_decel_mps2.expect("a car is behind the ego");
    assert!(
        imposed <= 4.5 + 1e-9,
        "no more than the threshold model's yield: {capped:?}"
    );
    (capped, run(PredictionHeadway::Fitted))
}

/// The published C-IDM world, c = 0, seed 95009 (issue #38): the ego probed
/// beside a 14.5 m gap whose follower drove free behind its leader; fitted to
/// that gap, the follower was predicted to keep a 3 s headway behind the ego and
/// brake 9 m/s² for any merge, and the ego waited at its line to the timeout.
/// Capped at the closest follower's headway, it merges, imposing little.
#[test]
fn cidm_published_c_0_seed_95009_a_free_driving_follower_is_no_long_headway() {
    let (_, fitted) = capped_and_fitted("cidm-published.toml", 95009, |raw| raw.cidm.c = Some(0.0));
    assert_eq!(fitted.outcome, Outcome::Timeout, "the control: {fitted:?}");
}

/// The bundled on-ramp, threshold model, depth 3 joint, seed 60037 (found by the
/// on-ramp soak once the prediction capped headways, issue #38): the ego probed
/// up to a 12 m truck's rear, its body 0.65 m over the marking, and ran into the
/// truck's corner at 4.5 m/s. The car-ahead limit asked whether the body was in
/// the path of a car as wide as the ego (from 0.85 m over the marking); the
/// truck, 2.5 m wide, starts at 0.5 m. It now asks of the car ahead's own side.
#[test]
fn onramp_threshold_depth_3_joint_seed_60037_keeps_behind_a_truck_wider_than_the_ego() {
    use densemerge::planner::params::InteractionMode;
    let sc = common::with(&common::bundled("onramp.toml"), |raw| {
        raw.depth = 3;
        raw.traffic.model = TrafficModelKind::Threshold;
        raw.planner.ablation.interaction = InteractionMode::Joint;
    });
    let r = episode(&sc, 60037);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert_eq!(r.outcome, Outcome::Merged, "{r:?}");
}

/// The bundled on-ramp, SUMO's IDM demand, response types on with the target
/// kept (`keep_target_margin = 0.5`), depth 2, seed 60016 (found by a 120-episode
/// probe of the types on the on-ramp): a truck overtook the waiting ego, which
/// then steered into the truck's path 0.1 m behind its rear. Holding the truck's
/// speed, it let the 0.1 m shrink by the truck's slowing over 16 s until its
/// corner touched. Inside its point behind a car ahead a moving ego now falls
/// back to it.
#[test]
fn onramp_idm_types_kept_target_seed_60016_falls_back_behind_a_truck_it_steered_in_behind() {
    let sc = common::with(&common::bundled("onramp.toml"), |raw| {
        raw.traffic.model = TrafficModelKind::Idm;
        raw.planner.response_types = Some(ResponseTypeParams {
            keep_target_margin: 0.5,
            ..Default::default()
        });
    });
    let r = episode(&sc, 60016);
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.min_distance_m > 0.05, "{r:?}");
}

/// The OSM junction's straight ramp into free flow at 28 m/s, SUMO's IDM
/// behind the ego, seed 70007 (issue #38): the ego probed with its body in the
/// path of the stream, and a truck closing at 18 m/s from about 60 m back,
/// beyond the 50 m sensing range, was never judged by the criterion and braked
/// at 9 m/s² once it came into view 40 m behind. The `auto` range (106 m here)
/// sees it while it can still stop at `b_safe`; with 50 m and the prediction's
/// defaults (the build before) the episode imposed 9 m/s² again. The range is
/// guarded at the decision level by `scenario::sensing::tests`.
#[test]
fn osm_straight_free_28_idm_seed_70007_sees_a_truck_closing_from_beyond_50_m() {
    use densemerge::scenario::sensing::SensingRange;
    let sc = osm_straight_on("free-28", 28.0, 130.0, 150.0, TrafficModelKind::Idm);
    assert_eq!(sc.sensing_range_m(), 106.0);
    merges_without_emergency_braking(&episode(&sc, 70007));
    let before = common::with(&sc, |raw| {
        raw.sensing_range_m = SensingRange::Fixed(50.0);
        raw.planner.prediction_idm = PlannerParams::default().prediction_idm;
        raw.planner.prediction_from_demand = false;
    });
    let imposed = imposed_mps2(&episode(&before, 70007));
    assert!(imposed >= 8.0, "the control: 50 m missed the truck ({imposed} m/s²)");
}

/// The OSM junction's straight ramp into dense flow at 20 m/s, SUMO's IDM
/// behind the ego, seed 70005 (issue #38): at its lane's end the ego, 3.5 m/s
/// faster than the follower, committed with its rear 1.1 m ahead of the
/// follower's bumper. The prediction IDM (`s0` 1 m) read a car it pulls away
/// from as no threat; SUMO's IDM, with the demand's `minGap` of 2.5 m, braked
/// at 9 m/s². Predicting SUMO's cars with their `vType`s' values
/// (`planner.prediction_from_demand`) it merges without an emergency brake;
/// with the keys' defaults (the control) it imposed 9 m/s² again. The values
/// are guarded by `scenario::demand_types::tests`.
#[test]
fn osm_straight_dense_20_idm_seed_70005_predicts_sumos_cars_with_their_min_gap() {
    let sc = osm_straight_on("dense-20", 20.0, 170.0, 150.0, TrafficModelKind::Idm);
    assert_eq!(sc.planner().prediction_idm.min_gap_m, 2.5, "the demand's minGap");
    merges_without_emergency_braking(&episode(&sc, 70005));
    let keys = common::with(&sc, |raw| {
        raw.planner.prediction_from_demand = false;
        raw.planner.prediction_idm = PlannerParams::default().prediction_idm;
    });
    assert_eq!(keys.planner().prediction_idm.min_gap_m, 1.0);
    let imposed = imposed_mps2(&episode(&keys, 70005));
    assert!(imposed >= 8.0, "the control: a 1 m s0 cut in at 1.1 m ({imposed} m/s²)");
}

/// The OSM junction's straight ramp into dense flow at 5 m/s, the threshold
/// model, depth 2, seed 70004 (issue #38): probing beside the blocking rear car,
/// the ego reached its point 1 m behind a 12 m truck's rear and went on at
/// 0.03 m/s over the truck's speed for 30 s until its corner touched the
/// truck's (own check). At its point the car-ahead limit now matches the car
/// ahead's speed within 0.5 s (`planner::limits::tests::
/// at_its_point_behind_the_car_ahead_a_small_excess_is_shed_at_once`).
#[test]
fn osm_straight_dense_5_threshold_seed_70004_is_not_drawn_into_a_slowing_truck() {
    let sc = osm_straight_on("dense-5", 5.0, 560.0, 260.0, TrafficModelKind::Threshold);
    let r = episode(&sc, 70004);
    assert!(!matches!(r.outcome, Outcome::Collision | Outcome::OffRoad), "{r:?}");
    assert_eq!((r.collisions_own, r.collisions_sim), (0, 0), "{r:?}");
    assert!(r.min_distance_m > 0.05, "kept behind: {}", r.min_distance_m);
}

/// The OSM junction's straight ramp with `scenarios/osm-envelope.toml`'s
/// `demand` (its speed, warm-up and timeout) and traffic `model`.
fn osm_straight_on(
    demand: &str,
    speed_mps: f64,
    warmup_s: f64,
    timeout_s: f64,
    model: TrafficModelKind,
) -> densemerge::scenario::Scenario {
    common::with(&common::bundled("osm-straight.toml"), |raw| {
        raw.traffic.route_files = vec![format!("../sumo_nets/osm-junction/demand/{demand}.rou.xml")];
        raw.traffic.speed_mps = speed_mps;
        raw.traffic.warmup_s = warmup_s;
        raw.traffic.model = model;
        raw.timeout_s = timeout_s;
    })
}
