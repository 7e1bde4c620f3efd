//! Forward simulation of one ego controller against one response of the
//! interactive agent (PLANNER.md §4.6): the ego on the bicycle model, the agent
//! per its intention, every other car level-0 IDM on its leader, stepping at the
//! control step and recording the smallest box distance and the first contact.

use super::intentions::{command, Controller, EgoModel, GapTrack};
use super::params::PlannerParams;
use super::prediction::{fitted_idm, AgentIntention};
use crate::geom::contact::{car_box, in_path, reach_d_m, EgoBody};
use crate::vehicle::bicycle::BicycleState;
use crate::vehicle::idm::{acceleration_mps2, imposed_braking_mps2, EgoAhead, IdmParams, Leader};
use crate::world::CarState;

/// A predicted traffic car: its state as seen at the replan, advanced by the
/// rollout, and the IDM it is predicted with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimCar {
    /// The car's state (position and speed change as the rollout steps).
    pub car: CarState,
    /// Its prediction IDM.
    pub idm: IdmParams,
}

/// The predicted world: ego plus cars sorted by `s` (rear first).
#[derive(Debug, Clone, PartialEq)]
pub struct SimWorld {
    /// The ego in road coordinates (x = s, y = d).
    pub ego: BicycleState,
    /// Cars, rear first.
    pub cars: Vec<SimCar>,
    /// Cars behind the ego's centre at the replan (the rearmost ones): with
    /// the agent and those behind it, the cars that may brake for an ego in
    /// their path, simulated live.
    pub cars_behind_ego: usize,
    /// A box distance below this counts as contact: the safety margin, or
    /// less when the replan starts closer than that (then not getting closer
    /// is what counts; a standing ego already inside the margin of a standing
    /// car could otherwise never be admissible). Set by the first simulation.
    pub contact_below_m: Option<f64>,
}

impl SimWorld {
    /// The world a replan starts from: `cars` sorted by `s`, headways fitted.
    pub fn new(p: &PlannerParams, ego: BicycleState, cars: &[CarState]) -> Self {
        let cars_behind_ego = cars.iter().filter(|c| c.s_m < ego.x_m).count();
        let cars: Vec<SimCar> = cars
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let gap = cars.get(i + 1).map(|l| l.rear_s_m() - c.front_s_m());
                SimCar {
                    car: *c,
                    idm: fitted_idm(p, c.speed_mps, gap),
                }
            })
            .collect();
        Self {
            ego,
            cars,
            cars_behind_ego,
            contact_below_m: None,
        }
    }
}

impl SimWorld {
    /// How many of the rearmost cars may brake for the ego in their path:
    /// those at or behind the agent of `it` and those behind the ego at the replan.
    pub fn reacting_to_ego(&self, it: &Interaction) -> usize {
        (it.follower + 1).max(self.cars_behind_ego)
    }
}

/// Who is interacting, and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interaction {
    /// Position in `SimWorld::cars` of the target gap's follower (the agent).
    pub follower: usize,
    /// Position of the target gap's leader.
    pub leader: usize,
    /// The agent's intention.
    pub intention: AgentIntention,
    /// Other cars (bit `i`: position `i` of `SimWorld::cars`) that yield too —
    /// the joint game; 0 when only the agent interacts.
    pub also_yielding: u64,
    /// Record which cars a yield would change (`Stretch::binding`).
    pub track_binding: bool,
}

impl Interaction {
    /// The agent between `follower` and `leader` with `intention`, nobody else interacting.
    pub fn single(follower: usize, leader: usize, intention: AgentIntention) -> Self {
        Self {
            follower,
            leader,
            intention,
            also_yielding: 0,
            track_binding: false,
        }
    }

    fn yields(&self, i: usize) -> bool {
        (i == self.follower && self.intention == AgentIntention::Yield)
            || (i < 64 && self.also_yielding & (1 << i) != 0)
    }
}

/// What a stretch of simulation produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Smallest ego–car box distance, m.
    pub min_distance_m: f64,
    /// Step (from the stretch's start, 1-based) of the first contact, if any.
    pub first_contact: Option<usize>,
    /// Σ|a| over the steps, m/s².
    pub accel_effort: f64,
    /// Σ|δ| over the steps, rad.
    pub steer_effort: f64,
    /// Steps simulated.
    pub steps: usize,
    /// Cars (bit per position) for which yielding (IDM behind the ego) asked
    /// for less than their own IDM at some step: the cars whose intention
    /// changed or would change this stretch. Filled when tracking is on.
    pub binding: u64,
    /// The strongest braking the ego imposed on a car whose path its body is
    /// in (`vehicle::idm::imposed_braking_mps2`), m/s²; 0 with `b_safe_mps2` off.
    pub imposed_mps2: f64,
}

impl Stretch {
    /// The two stretches one after the other.
    pub fn then(&self, next: &Stretch) -> Stretch {
        Stretch {
            min_distance_m: self.min_distance_m.min(next.min_distance_m),
            first_contact: self.first_contact.or(next.first_contact.map(|s| s + self.steps)),
            accel_effort: self.accel_effort + next.accel_effort,
            steer_effort: self.steer_effort + next.steer_effort,
            steps: self.steps + next.steps,
            binding: self.binding | next.binding,
            imposed_mps2: self.imposed_mps2.max(next.imposed_mps2),
        }
    }
}

/// The target gap's track in `world`.
pub fn gap_track(world: &SimWorld, it: &Interaction) -> GapTrack {
    GapTrack::between(&world.cars[it.follower].car, &world.cars[it.leader].car)
}

/// The prediction's rules for a traffic car beyond level-0 IDM on its leader
/// (PLANNER.md §4.6), each a ceiling on that acceleration, applied in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredictionRule {
    /// A yielding car (the agent under Yield, the joint game's other yielding
    /// cars) with the ego ahead of it keeps IDM's distance behind the ego
    /// (braking at most `b_safe_mps2` when that is on).
    YieldBehindEgo,
    /// A car at or behind the agent, or behind the ego at the replan
    /// ([`SimWorld::reacting_to_ego`]), with the ego ahead of it and the ego's
    /// box in its path keeps IDM's distance behind the ego, braking at most
    /// `in_path_decel_mps2` for it, whatever its intention.
    InPathBraking,
    /// A car ahead of the agent that was braking at the replan keeps braking
    /// at least as hard for `braking_persists_s` (what it brakes for may be out
    /// of sight).
    BrakingPersists,
}

/// What one step of the traffic's accelerations tells beyond the accelerations.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepFacts {
    /// Cars (bit per position) for which yielding asked for less than their own IDM.
    pub binding: u64,
    /// The strongest braking imposed on a car whose path the ego's body is in
    /// (`vehicle::idm::imposed_braking_mps2`; only with `b_safe_mps2` on), m/s².
    pub imposed_mps2: f64,
}

/// Accelerations of the `live` rearmost cars (all when `live` is the car count)
/// at step `step` from the replan: each car's IDM on its leader under the
/// [`PredictionRule`]s, clamped to [−9 m/s², its maximum]; and the [`StepFacts`].
pub fn accelerations(
    p: &PlannerParams,
    world: &SimWorld,
    model: &EgoModel,
    it: &Interaction,
    (live, step, dt_s): (usize, usize, f64),
    out: &mut Vec<f64>,
) -> StepFacts {
    let persisting = (step as f64) * dt_s < p.braking_persists_s - 1e-9;
    let reacting = world.reacting_to_ego(it);
    out.clear();
    let mut binding = 0u64;
    let mut imposed = 0.0f64;
    let ego = &world.ego;
    let ahead = EgoAhead::new(ego.x_m, model.length_m, ego.speed_mps, ego.heading_rad);
    let reach = reach_d_m(ego.y_m, ego.heading_rad, model.length_m, model.width_m);
    for (i, sim) in world.cars.iter().enumerate().take(live) {
        let c = &sim.car;
        let leader = world.cars.get(i + 1).map(|l| Leader::car(&l.car, c.front_s_m()));
        let mut a = acceleration_mps2(&sim.idm, c.speed_mps, leader);
        let ego_ahead = ego.x_m > c.s_m;
        let yields = it.yields(i);
        let tracks_yield = ego_ahead && (yields || it.track_binding);
        let ego_in_path = ego_ahead && i < reacting && in_path(reach, c.d_m, c.width_m);
        let in_its_path = ego_in_path && p.in_path_decel_mps2 > 0.0;
        let judges_braking = ego_in_path && p.b_safe_mps2.is_some();
        // IDM with the ego as its leader, when a rule asks for it.
        let behind_ego = if tracks_yield || in_its_path || judges_braking {
            acceleration_mps2(&sim.idm, c.speed_mps, Some(ahead.leader_of(c.front_s_m())))
        } else {
            f64::INFINITY
        };
        if judges_braking {
            imposed = imposed.max(imposed_braking_mps2(a, behind_ego, MAX_DECEL_MPS2));
        }
        // PredictionRule::YieldBehindEgo (and which cars it binds, when tracked).
        if tracks_yield && behind_ego < a {
            if i < 64 {
                binding |= 1 << i;
            }
            if yields {
                // A considerate planner does not count on a yield harder than
                // it would impose: with `b_safe_mps2` on, a yielding car is
                // predicted to brake at most that.
                a = p.b_safe_mps2.map_or(behind_ego, |b| behind_ego.max(-b));
            }
        }
        // PredictionRule::InPathBraking.
        if in_its_path {
            a = a.min(behind_ego.max(-p.in_path_decel_mps2));
        }
        // PredictionRule::BrakingPersists.
        if persisting && i > it.follower && c.accel_mps2 < 0.0 {
            a = a.min(c.accel_mps2);
        }
        out.push(a.clamp(-MAX_DECEL_MPS2, sim.idm.max_accel_mps2.max(0.0)));
    }
    StepFacts {
        binding,
        imposed_mps2: imposed,
    }
}

/// The hardest braking a predicted car applies, m/s².
pub const MAX_DECEL_MPS2: f64 = 9.0;

/// Moves each car with its acceleration in `accel` (rearmost first) over one step.
fn advance_cars(cars: &mut [SimCar], accel: &[f64], dt_s: f64) {
    for (c, &a) in cars.iter_mut().map(|sim| &mut sim.car).zip(accel) {
        let v = (c.speed_mps + a * dt_s).max(0.0);
        c.s_m += 0.5 * (c.speed_mps + v) * dt_s;
        c.speed_mps = v;
    }
}

/// The traffic over the horizon with the agent maintaining: every car level-0,
/// none reacting to the ego, so one recording serves every ego intention.
/// Under Yield only the agent and the cars behind it differ from it (cars
/// ahead of the agent never look back), so those alone are simulated live.
#[derive(Debug, Clone, PartialEq)]
pub struct TrafficTape {
    /// `states[k][i]`: (s, v) of car `i` after `k` steps.
    states: Vec<Vec<(f64, f64)>>,
}

impl TrafficTape {
    /// Records `steps` steps of `world`'s traffic with the agent of `it` maintaining.
    pub fn record(
        p: &PlannerParams,
        world: &SimWorld,
        model: &EgoModel,
        it: &Interaction,
        steps: usize,
        dt_s: f64,
    ) -> Self {
        let maintain = Interaction {
            also_yielding: 0,
            intention: AgentIntention::Maintain,
            ..*it
        };
        let mut w = world.clone();
        let mut scratch = Vec::with_capacity(w.cars.len());
        let snapshot = |w: &SimWorld| w.cars.iter().map(|c| (c.car.s_m, c.car.speed_mps)).collect::<Vec<_>>();
        let mut states = vec![snapshot(&w)];
        for k in 0..steps {
            accelerations(p, &w, model, &maintain, (w.cars.len(), k, dt_s), &mut scratch);
            advance_cars(&mut w.cars, &scratch, dt_s);
            states.push(snapshot(&w));
        }
        Self { states }
    }
}

/// Distance from the ego's box to the nearest car within `within_m`, m (0 on
/// overlap, when the ego has run past the end of its lane while still partly
/// in it, or when SUMO's lane view of the ego overlaps a car). Cars whose axis-aligned separation already exceeds `within_m` are
/// skipped without an exact test.
fn clearance(world: &SimWorld, model: &EgoModel, within_m: f64) -> f64 {
    let e = &world.ego;
    let body = EgoBody::new(e.x_m, e.y_m, e.heading_rad, model.length_m, model.width_m);
    if body.past_lane_end(model.road.ego_lane_end_s_m) {
        return 0.0;
    }
    let bounds = body.bounds();
    // SUMO's view: once the ego's front point is in the target lane, SUMO has it
    // on that lane as the stretch [front − length, front], and its cars (and its
    // collision check) see it there. Keep that stretch clear of every car too.
    let (front_s, front_d) = (
        e.x_m + model.length_m / 2.0 * e.heading_rad.cos(),
        e.y_m + model.length_m / 2.0 * e.heading_rad.sin(),
    );
    let in_target_lane = front_d > 0.0;
    let mut best = within_m;
    for c in world.cars.iter().map(|sim| &sim.car) {
        if in_target_lane {
            let hl = c.length_m / 2.0;
            let lane_gap = (c.s_m - hl - front_s).max(front_s - model.length_m - (c.s_m + hl));
            best = best.min(lane_gap.max(0.0));
        }
        let car = car_box(c.s_m, c.d_m, c.length_m, c.width_m);
        if body.bounds_gap(bounds, &car) >= best {
            continue;
        }
        best = best.min(body.distance_to(&car));
    }
    best
}

/// Whether the ego's body touches a car of `world` (the plain box distance,
/// without SUMO's lane view). Where a run starts at zero clearance — SUMO's
/// lane view of an ego whose front point is already in the target lane
/// overlaps a car beside it — no distance is below its threshold, and this is
/// what still counts as contact.
fn touches_a_car(world: &SimWorld, model: &EgoModel) -> bool {
    let e = &world.ego;
    let body = EgoBody::new(e.x_m, e.y_m, e.heading_rad, model.length_m, model.width_m);
    world
        .cars
        .iter()
        .any(|c| body.distance_to(&car_box(c.car.s_m, c.car.d_m, c.car.length_m, c.car.width_m)) <= 0.0)
}

/// Starting inside the safety margin, getting closer by more than this counts as contact, m.
const CLOSER_TOLERANCE_M: f64 = 0.01;

/// The box distance below which a run starting `start_m` from the nearest car
/// makes contact, m: the safety margin, or — from a start already inside it —
/// getting `CLOSER_TOLERANCE_M` closer than the start, and from a start within
/// twice that tolerance, getting closer by half the start. It stays above zero
/// for any start apart from touching, so a creep into a car a few millimetres
/// away is contact (the distance is never below zero; a threshold of zero
/// could never fire).
fn contact_threshold_m(margin_m: f64, start_m: f64) -> f64 {
    let threshold = if start_m >= 2.0 * CLOSER_TOLERANCE_M {
        start_m - CLOSER_TOLERANCE_M
    } else {
        start_m / 2.0
    };
    margin_m.min(threshold).max(0.0)
}

/// Distance beyond which clearances are not resolved (risk saturates well before), m.
const FAR_M: f64 = 50.0;

/// What to simulate: which controller against which interaction, how long.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec<'a> {
    /// The ego's controller.
    pub controller: Controller,
    /// The agent and its intention.
    pub interaction: Interaction,
    /// Number of steps.
    pub steps: usize,
    /// Step, s.
    pub dt_s: f64,
    /// The maintaining traffic, recorded from the same start world (exactly
    /// what live simulation would give; saves re-simulating it).
    pub tape: Option<&'a TrafficTape>,
    /// Steps already simulated from the tape's start.
    pub start_step: usize,
}

/// Simulates `run.steps` steps from `world` (mutated in place).
pub fn simulate(
    p: &PlannerParams,
    model: &EgoModel,
    world: &mut SimWorld,
    run: &RunSpec,
    scratch: &mut Vec<f64>,
) -> Stretch {
    let RunSpec {
        controller,
        interaction: it,
        steps,
        dt_s,
        tape,
        start_step,
    } = *run;
    let it = &it;
    let n = world.cars.len();
    let live = match (tape, it.intention) {
        (None, _) => n,
        // The agent, the cars behind it and those behind the ego may brake
        // for the ego in their path.
        (Some(_), _) => world.reacting_to_ego(it).min(n),
    };
    let contact_below = match world.contact_below_m {
        Some(c) => c,
        None => {
            let c = contact_threshold_m(p.safety_margin_m, clearance(world, model, FAR_M));
            world.contact_below_m = Some(c);
            c
        }
    };
    let mut out = Stretch {
        min_distance_m: FAR_M,
        first_contact: None,
        accel_effort: 0.0,
        steer_effort: 0.0,
        steps,
        binding: 0,
        imposed_mps2: 0.0,
    };
    for k in 1..=steps {
        // The fallback, and an intention with the body over the marking (or
        // yawed towards it), keep behind the car ahead.
        let reach = reach_d_m(world.ego.y_m, world.ego.heading_rad, model.length_m, model.width_m);
        let gap = if controller == Controller::Fallback || reach > 0.0 {
            gap_track(world, it).with_car_ahead_of(world.ego.x_m, world.cars.iter().map(|c| &c.car))
        } else {
            gap_track(world, it)
        };
        let input = command(p, model, controller, &world.ego, Some(gap));
        let facts = accelerations(p, world, model, it, (live, start_step + k - 1, dt_s), scratch);
        out.binding |= facts.binding;
        out.imposed_mps2 = out.imposed_mps2.max(facts.imposed_mps2);
        let applied = model.bike.limit(world.ego.steer_rad, input, dt_s);
        world.ego = model.bike.step(&world.ego, input, dt_s);
        advance_cars(&mut world.cars[..live], scratch, dt_s);
        if let Some(t) = tape {
            for (c, &(s, v)) in world.cars[live..].iter_mut().zip(&t.states[start_step + k][live..]) {
                c.car.s_m = s;
                c.car.speed_mps = v;
            }
        }
        out.accel_effort += applied.accel_mps2.abs();
        out.steer_effort += applied.steer_rad.abs();
        let dist = clearance(world, model, out.min_distance_m);
        out.min_distance_m = out.min_distance_m.min(dist);
        let contact = dist < contact_below || (contact_below <= 0.0 && touches_a_car(world, model));
        if contact && out.first_contact.is_none() {
            out.first_contact = Some(k);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::contact::car_box;
    use crate::test_support::{car_at, ego_model};
    use rand::{Rng, SeedableRng};

    #[test]
    fn a_creep_into_a_car_millimetres_away_is_contact() {
        // Envelope, network 1, 3.5 m/s, 1.5 m gaps, stop-and-go, seed 40000: the
        // ego crept at 0.1 m/s into a stopped gap leader 2 cm ahead; from a start
        // within 1 cm the old threshold was zero, which no distance is below.
        // (The ego's own roll now stops short of a car ahead in its path, and
        // every controller brakes to keep behind it; here it tracks a gap
        // beyond that car at 0.5 m/s, more than it can shed in 5 cm.)
        let p = PlannerParams::default();
        let model = ego_model();
        for start_m in [0.004, 0.015, 0.05] {
            let mut ahead = car_at(1, 100.0 + 2.4 + start_m + 2.4);
            ahead.speed_mps = 0.0;
            let beyond = car_at(2, 130.0);
            let ego = BicycleState {
                x_m: 100.0,
                y_m: 1.85,
                speed_mps: 0.5,
                ..Default::default()
            };
            let mut world = SimWorld::new(&p, ego, &[ahead, beyond]);
            let run = RunSpec {
                controller: Controller::Intention(3),
                interaction: Interaction::single(0, 1, AgentIntention::Maintain),
                steps: 10,
                dt_s: 0.1,
                tape: None,
                start_step: 0,
            };
            let creep = simulate(&p, &model, &mut world, &run, &mut Vec::new());
            assert!(creep.first_contact.is_some(), "start {start_m} m: {creep:?}");
            assert!(world.contact_below_m.unwrap_or(0.0) > 0.0);
        }
    }

    #[test]
    fn the_contact_threshold_is_positive_and_continuous() {
        assert_eq!(contact_threshold_m(0.1, 0.5), 0.1);
        assert!((contact_threshold_m(0.1, 0.05) - 0.04).abs() < 1e-12);
        assert!((contact_threshold_m(0.1, 0.02) - 0.01).abs() < 1e-12);
        assert!((contact_threshold_m(0.1, 0.006) - 0.003).abs() < 1e-12);
        assert_eq!(contact_threshold_m(0.1, 0.0), 0.0);
        let below = contact_threshold_m(0.1, 0.02 - 1e-9);
        assert!((below - 0.01).abs() < 1e-8, "{below}");
    }

    #[test]
    fn starting_inside_the_margin_only_getting_closer_counts_as_contact() {
        let p = PlannerParams::default();
        let model = ego_model();
        // Both standing in the target lane, the ego's front 5 cm behind the car's rear.
        let mut ahead = car_at(1, 100.0 + 2.4 + 0.05 + 2.4);
        ahead.speed_mps = 0.0;
        let mut behind = car_at(0, 60.0);
        behind.speed_mps = 0.0;
        let ego = BicycleState {
            x_m: 100.0,
            y_m: 1.85,
            ..Default::default()
        };
        let run = RunSpec {
            controller: Controller::Fallback,
            interaction: Interaction::single(0, 1, AgentIntention::Maintain),
            steps: 10,
            dt_s: 0.1,
            tape: None,
            start_step: 0,
        };
        let mut world = SimWorld::new(&p, ego, &[behind, ahead]);
        let standing = simulate(&p, &model, &mut world, &run, &mut Vec::new());
        assert_eq!(
            standing.first_contact, None,
            "standing still is not getting closer: {standing:?}"
        );
        assert!((world.contact_below_m.unwrap_or(1.0) - 0.04).abs() < 1e-9);
        let mut fresh = SimWorld::new(&p, ego, &[behind, ahead]);
        fresh.contact_below_m = Some(p.safety_margin_m);
        let judged_by_margin = simulate(&p, &model, &mut fresh, &run, &mut Vec::new());
        assert_eq!(
            judged_by_margin.first_contact,
            Some(1),
            "by the plain margin it would be contact"
        );
    }

    #[test]
    fn a_car_with_the_ego_in_its_path_is_predicted_to_keep_behind_it() {
        let p = PlannerParams::default();
        let model = ego_model();
        // A car 3 m behind the ego's rear bumper, closing at 3 m/s, its leader far ahead.
        let mut follower = car_at(1, 100.0 - 2.4 - 3.0 - 2.4);
        follower.speed_mps = 5.0;
        let cars = [follower, car_at(0, 160.0)];
        let accel_with_ego_at = |d_m: f64| {
            let ego = BicycleState {
                x_m: 100.0,
                y_m: d_m,
                speed_mps: 2.0,
                ..Default::default()
            };
            let world = SimWorld::new(&p, ego, &cars);
            let mut out = Vec::new();
            let it = Interaction::single(0, 1, AgentIntention::Maintain);
            accelerations(&p, &world, &model, &it, (2, 0, 0.1), &mut out);
            out[0]
        };
        let in_lane = accel_with_ego_at(-1.85);
        let in_path = accel_with_ego_at(-0.04);
        assert!(
            in_lane > 0.0,
            "ego in its own lane: the car follows its far leader ({in_lane})"
        );
        assert!(
            (in_path + p.in_path_decel_mps2).abs() < 1e-12,
            "ego's side 1 cm in its path: it brakes, at most in_path_decel ({in_path})"
        );
        let ignoring = PlannerParams {
            in_path_decel_mps2: 0.0,
            ..p.clone()
        };
        let world = SimWorld::new(
            &ignoring,
            BicycleState {
                x_m: 100.0,
                y_m: -0.04,
                speed_mps: 2.0,
                ..Default::default()
            },
            &cars,
        );
        let mut out = Vec::new();
        accelerations(
            &ignoring,
            &world,
            &model,
            &Interaction::single(0, 1, AgentIntention::Maintain),
            (2, 0, 0.1),
            &mut out,
        );
        assert!(
            out[0] > 0.0,
            "in_path_decel_mps2 = 0: the paper's maintain ignores the ego"
        );
    }

    #[test]
    fn the_bounds_skip_gives_the_exact_clearance_on_random_worlds() {
        let model = ego_model();
        let p = PlannerParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(23);
        for _ in 0..3000 {
            let ego = BicycleState {
                x_m: 100.0,
                y_m: rng.random_range(-2.0..-0.5),
                heading_rad: rng.random_range(-0.3..0.3),
                speed_mps: 5.0,
                steer_rad: 0.0,
            };
            let mut cars: Vec<CarState> = (0..6)
                .map(|i| car_at(i, 100.0 + rng.random_range(-30.0..30.0)))
                .collect();
            cars.sort_by(|a, b| a.s_m.total_cmp(&b.s_m));
            let world = SimWorld::new(&p, ego, &cars);
            let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, 4.8, 1.9);
            let front_d = ego.y_m + 2.4 * ego.heading_rad.sin();
            if front_d > 0.0 {
                continue; // SUMO's lane view adds to the boxes there; compared elsewhere.
            }
            let exact = cars
                .iter()
                .map(|c| body.distance_to(&car_box(c.s_m, c.d_m, c.length_m, c.width_m)))
                .fold(FAR_M, f64::min);
            assert_eq!(clearance(&world, &model, FAR_M), exact, "{ego:?} {cars:?}");
        }
    }
}
