//! One named test per regression that `docs/readings.md` records, each failing
//! on the behaviour before its fix.

mod common;

use densemerge::episode::Outcome;
use densemerge::geom::contact::{car_box, EgoBody};
use densemerge::planner::intentions::{Controller, EgoModel};
use densemerge::planner::params::PlannerParams;
use densemerge::planner::prediction::AgentIntention;
use densemerge::planner::rollout::{simulate, Interaction, RunSpec, SimWorld};
use densemerge::runner::{run_scenario, RunOptions};
use densemerge::scenario::PolicyKind;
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
/// belief, and the planner turns to another gap.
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
    let t_now = now.merge_time_s.expect("merge time");
    // The behaviour before the fix: an agent that does nothing is never counted as not yielding.
    let before = common::with(&sc, |raw| raw.planner.unresponsive_from_d_m = 10.0);
    let old = run_scenario(&before, 1003, &RunOptions::default(), Box::new(()), &mut ())
        .expect("runs")
        .result;
    let t_old = old.merge_time_s.unwrap_or(f64::INFINITY);
    eprintln!("seed 1003: merged at {t_now} s, before the fix at {t_old} s");
    assert!(t_now + 10.0 < t_old, "merged at {t_now} s, before the fix at {t_old} s");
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
