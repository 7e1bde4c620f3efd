//! The game's admissibility checked from outside (issue #36, item 4): in
//! random worlds, the intention the game chooses is driven again, step by
//! step with every car simulated live (no recorded tape, no shortcuts), under
//! every response the game deems likely (`P ≥ min_intention_probability`),
//! and each step's ego body is measured against every car with the plain
//! oriented-box distance. The chosen intention either stays clear to the
//! horizon, or the fallback started at the time-to-reaction does — what the
//! game's `admissible` flag claims, not trusted here.

use super::game::{play, CellSteps};
use super::intentions::Controller;
use super::params::PlannerParams;
use super::prediction::AgentIntention;
use super::rollout::{simulate, Interaction, RunSpec, SimWorld};
use crate::geom::contact::car_box;
use crate::geom::obb::OrientedBox;
use crate::test_support::{car_at, ego_model};
use crate::vehicle::bicycle::BicycleState;
use crate::world::CarState;
use proptest::prelude::*;

const DT_S: f64 = 0.1;

/// The smallest plain box distance between the ego and any car of `w`, m
/// (negative never: 0 when they touch); 0 once the ego's body passes its lane's end.
fn plain_clearance(w: &SimWorld) -> f64 {
    let m = ego_model();
    let e = &w.ego;
    let ego = OrientedBox {
        x_m: e.x_m,
        y_m: e.y_m,
        heading_rad: e.heading_rad,
        length_m: m.length_m,
        width_m: m.width_m,
    };
    // The end of the ego lane is a wall for any corner still on the ego lane's side.
    let (c, s) = (e.heading_rad.cos(), e.heading_rad.sin());
    let corners = [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)].map(|(a, b)| {
        let (l, w) = (a * m.length_m / 2.0, b * m.width_m / 2.0);
        (e.x_m + l * c - w * s, e.y_m + l * s + w * c)
    });
    if corners.iter().any(|&(cs, cd)| cs > m.road.ego_lane_end_s_m && cd < 0.0) {
        return 0.0;
    }
    w.cars
        .iter()
        .map(|c| ego.distance(&car_box(c.car.s_m, c.car.d_m, c.car.length_m, c.car.width_m)))
        .fold(f64::INFINITY, f64::min)
}

/// Drives `controller` for `steps` single steps from `w` (changed in place) under
/// `it`, every car live; the smallest plain clearance seen.
fn drive(
    p: &PlannerParams,
    w: &mut SimWorld,
    controller: Controller,
    it: Interaction,
    steps: std::ops::Range<usize>,
) -> f64 {
    let model = ego_model();
    let mut scratch = Vec::new();
    let mut least = f64::INFINITY;
    for k in steps {
        let spec = RunSpec {
            controller,
            interaction: it,
            steps: 1,
            dt_s: DT_S,
            tape: None,
            start_step: k,
        };
        simulate(p, &model, w, &spec, &mut scratch);
        least = least.min(plain_clearance(w));
    }
    least
}

/// A world: the ego in its lane or reaching over the marking, and a queue of
/// cars in the target lane around it.
fn world(ego: (f64, f64, f64), gaps: &[f64], speeds: &[f64]) -> (SimWorld, Vec<CarState>) {
    let p = PlannerParams::default();
    let (d, v, heading) = ego;
    let mut s = 60.0;
    let cars: Vec<CarState> = gaps
        .iter()
        .zip(speeds)
        .enumerate()
        .map(|(i, (&gap, &speed))| {
            let car = CarState {
                speed_mps: speed,
                ..car_at(i as u32 + 1, s)
            };
            s += car.length_m + gap;
            car
        })
        .collect();
    let ego = BicycleState {
        x_m: 100.0,
        y_m: d,
        heading_rad: heading,
        speed_mps: v,
        ..Default::default()
    };
    (SimWorld::new(&p, ego, &cars), cars)
}

/// The check on one world (the property's arguments): the chosen intention,
/// or its fallback from the time-to-reaction, stays clear of every car.
fn chosen_stays_clear(
    d: f64,
    (traffic_mps, ego_mps): (f64, f64),
    heading: f64,
    gaps: &[f64],
    spread: &[f64],
    p_yield: f64,
) -> Result<(), TestCaseError> {
    let p = PlannerParams::default();
    let model = ego_model();
    // Dense traffic at one speed, each car a little off it; the ego near that speed.
    let speeds: Vec<f64> = spread.iter().map(|x| (traffic_mps + x).max(0.0)).collect();
    let v = (traffic_mps + ego_mps).max(0.0);
    let (start, cars) = world((d, v, heading), gaps, &speeds);
    // The gap the ego is beside: its follower is the last car behind the ego's centre.
    let follower = cars
        .iter()
        .rposition(|c| c.s_m < 100.0)
        .unwrap_or(0)
        .min(cars.len() - 2);
    // No car may overlap the ego at the start (the world would be a collision
    // already). Starts with the ego's front point in the target lane beside a
    // car are kept: there SUMO's lane view overlaps already, and the game
    // judges physical contact (found by this test).
    prop_assume!(plain_clearance(&start) > 0.05);
    let probabilities = [1.0 - p_yield, p_yield, 0.0];
    let game = play(&p, &model, &start, follower, follower + 1, probabilities, DT_S);
    let Controller::Intention(_) = game.chosen else {
        return Ok(()); // Nothing admissible: the fallback, judged elsewhere.
    };
    let speed = start.ego.speed_mps.max(start.cars[follower + 1].car.speed_mps);
    let steps = CellSteps::of(&p, DT_S, speed);
    for (response, probability) in AgentIntention::ALL.iter().zip(probabilities) {
        if probability < p.min_intention_probability {
            continue;
        }
        let it = Interaction::single(follower, follower + 1, *response);
        let mut w = start.clone();
        let before = drive(&p, &mut w, game.chosen, it, 0..steps.to_reaction);
        prop_assert!(before > 0.0, "contact before the time to react: {response:?} {game:?}");
        let mut on = w.clone();
        let own = drive(&p, &mut on, game.chosen, it, steps.to_reaction..steps.horizon());
        if own > 0.0 {
            continue;
        }
        let fallback = drive(&p, &mut w, Controller::Fallback, it, steps.to_reaction..steps.horizon());
        prop_assert!(
            fallback > 0.0,
            "{:?} against {response:?} (P = {probability:.2}) touches a car, and so does its fallback ({fallback:.3} m)",
            game.chosen
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn the_chosen_intention_or_its_fallback_stays_clear_under_every_likely_response(
        d in -1.85f64..-0.3,
        traffic_mps in 0.0f64..8.0,
        ego_mps in -1.0f64..1.0,
        heading in -0.05f64..0.15,
        gaps in proptest::collection::vec(0.8f64..8.0, 12),
        spread in proptest::collection::vec(-0.5f64..0.5, 12),
        p_yield in 0.0f64..1.0,
    ) {
        chosen_stays_clear(d, (traffic_mps, ego_mps), heading, &gaps, &spread, p_yield)?;
    }
}

/// Found by the property: standing, yawed 0.15 rad with its front point just
/// past the marking, beside a car that SUMO's lane view already overlaps. The
/// game's contact threshold started at 0 and it drove into the car within the
/// time-to-reaction (the build before counted no contact there at all).
#[test]
fn an_ego_whose_front_point_is_in_the_target_lane_beside_a_car_does_not_drive_into_it() {
    let gaps = [6.294, 3.168, 6.719, 0.8, 7.5, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8, 0.8];
    let (start, _) = world((-0.3, 0.0, 0.1497), &gaps, &[5.29; 12]);
    assert!(plain_clearance(&start) > 0.05, "apart at the start");
    chosen_stays_clear(-0.3, (5.29, -5.29), 0.1497, &gaps, &[0.0; 12], 0.0).expect("clear");
}
