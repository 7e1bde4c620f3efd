//! Forward simulation of one ego controller against one response of the
//! interactive agent (PLANNER.md §4.6): the ego on the bicycle model, the agent
//! per its intention, every other car level-0 IDM on its leader, stepping at the
//! control step and recording the smallest box distance and the first contact.

use super::intentions::{command_in, Controller, EgoModel, GapTrack};
use super::limits::Situation;
use super::params::PlannerParams;
use super::prediction::{fitted_idm, AgentIntention};
use super::response_types::arrives_first;
use crate::geom::contact::{car_box, in_path, reach_d_m_at, EgoBody, HeadingTrig};
use crate::vehicle::bicycle::BicycleState;
use crate::vehicle::idm::{imposed_braking_mps2, EgoAhead, Leader, PreparedIdm};
use crate::world::CarState;

/// A predicted traffic car: its state as seen at the replan, advanced by the
/// rollout, and the IDM it is predicted with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimCar {
    /// The car's state (position and speed change as the rollout steps).
    pub car: CarState,
    /// Its prediction IDM.
    pub idm: PreparedIdm,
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
        Self::with_headway_cap(p, ego, cars, f64::INFINITY)
    }

    /// [`SimWorld::new`] with every fitted headway at most `cap_s` (a car
    /// that made room for the ego has a gap that is not its own: it may
    /// follow as closely as the traffic's closest follower, s).
    pub fn with_headway_cap(p: &PlannerParams, ego: BicycleState, cars: &[CarState], cap_s: f64) -> Self {
        let cars_behind_ego = cars.iter().filter(|c| c.s_m < ego.x_m).count();
        let cars: Vec<SimCar> = cars
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let gap = cars.get(i + 1).map(|l| l.rear_s_m() - c.front_s_m());
                let mut idm = fitted_idm(p, c.speed_mps, gap);
                if idm.time_headway_s > cap_s {
                    idm.time_headway_s = cap_s;
                }
                SimCar {
                    car: *c,
                    idm: PreparedIdm::new(idm),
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
    /// Cars (bit `i`: position `i` of `SimWorld::cars`) for which to record
    /// whether a yield would change them (`Stretch::binding`); 0: none.
    pub track_binding: u64,
}

impl Interaction {
    /// The agent between `follower` and `leader` with `intention`, nobody else interacting.
    pub fn single(follower: usize, leader: usize, intention: AgentIntention) -> Self {
        Self {
            follower,
            leader,
            intention,
            also_yielding: 0,
            track_binding: 0,
        }
    }

    fn yields(&self, i: usize) -> bool {
        (i == self.follower && self.intention == AgentIntention::Yield) || has_bit(self.also_yielding, i)
    }

    /// Whether car `i` is the agent under YieldIfFirst and the ego (centre at
    /// `ego_s_m`, moving as `ahead`) gets to the merge point, the end of the
    /// ego lane, before `car` does.
    fn yields_if_first(&self, i: usize, model: &EgoModel, ahead: &EgoAhead, ego_s_m: f64, car: &CarState) -> bool {
        i == self.follower
            && self.intention == AgentIntention::YieldIfFirst
            && arrives_first(
                model.road.ego_lane_end_s_m,
                (ego_s_m, ahead.speed_mps),
                (car.s_m, car.speed_mps),
            )
    }

    fn tracks_binding(&self, i: usize) -> bool {
        has_bit(self.track_binding, i)
    }
}

/// Whether bit `i` of `mask` is set (positions from 64 on have none).
fn has_bit(mask: u64, i: usize) -> bool {
    i < 64 && mask & (1 << i) != 0
}

/// What a stretch of simulation produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Smallest ego–car box distance, m, resolved up to where nothing depends
    /// on it (the larger of `risk_scale_m`, where the risk reward saturates,
    /// and the contact threshold): a larger distance reads as that.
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
    /// A yielding car (the agent under Yield, or under YieldIfFirst while the
    /// ego gets to the merge point first; the joint game's other yielding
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
    /// Cars (bit per position) that make the tape's step: where the tape has
    /// them, behind a leader where it has it, and no rule about the ego
    /// concerns them, so their IDM is the tape's (their acceleration is not computed).
    pub from_tape: u64,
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
    let pose = EgoPose::of(&world.ego, model);
    let traffic = StepTraffic {
        live,
        step,
        dt_s,
        ego: Some(&pose),
        tape_now: None,
    };
    accelerations_at(p, world, model, it, &traffic, out)
}

/// What a rollout step reads off the ego's pose more than once: its heading's
/// sine and cosine and how far towards the target lane its body reaches.
#[derive(Debug, Clone, Copy)]
struct EgoPose {
    trig: HeadingTrig,
    reach_m: f64,
}

impl EgoPose {
    fn of(ego: &BicycleState, model: &EgoModel) -> Self {
        let trig = HeadingTrig::of(ego.heading_rad);
        Self {
            trig,
            reach_m: reach_d_m_at(ego.y_m, trig, model.length_m, model.width_m),
        }
    }
}

/// One step of the traffic as [`accelerations_at`] takes it.
struct StepTraffic<'a> {
    /// The rearmost cars simulated.
    live: usize,
    /// Steps from the replan.
    step: usize,
    /// Step, s.
    dt_s: f64,
    /// The ego's pose (None: the cars ignore the ego, as on the tape).
    ego: Option<&'a EgoPose>,
    /// The tape's states at this step: a car that is where the tape has it,
    /// behind a leader where the tape has it, and that no rule about the ego
    /// concerns, makes the tape's step ([`StepFacts::from_tape`]).
    tape_now: Option<&'a [(f64, f64)]>,
}

/// Whether `car` is exactly at the tape's `(s, v)`.
fn on_tape(car: &CarState, taped: (f64, f64)) -> bool {
    car.s_m.to_bits() == taped.0.to_bits() && car.speed_mps.to_bits() == taped.1.to_bits()
}

/// Whether `sim` with the ego as its leader is sure to ask for no less than
/// with its own `leader` (then no rule about the ego changes anything: a
/// yield does not bind, the in-path braking is not lower, nothing is
/// imposed). Plain IDM (coolness 0) asks for no less behind a leader that is
/// no nearer and no slower, and so does each of its rounded operations: the
/// ego's rear no nearer than the leader's, its speed along the road no lower.
fn ego_asks_no_less(sim: &SimCar, leader: Option<&CarState>, ego: &EgoAhead) -> bool {
    sim.idm.params.coolness == 0.0
        && leader.is_some_and(|l| ego.rear_s_m >= l.rear_s_m() && ego.speed_mps >= l.speed_mps)
}

/// [`accelerations`] for one [`StepTraffic`]; a car that makes the tape's
/// step gets NaN in `out` and its bit in [`StepFacts::from_tape`].
fn accelerations_at(
    p: &PlannerParams,
    world: &SimWorld,
    model: &EgoModel,
    it: &Interaction,
    traffic: &StepTraffic,
    out: &mut Vec<f64>,
) -> StepFacts {
    let persisting = (traffic.step as f64) * traffic.dt_s < p.robustness.braking_persists_s - 1e-9;
    let reacting = world.reacting_to_ego(it);
    out.clear();
    let mut facts = StepFacts::default();
    let ego = &world.ego;
    let (ahead, reach) = match traffic.ego {
        Some(pose) => (
            EgoAhead::with_cos(ego.x_m, model.length_m, ego.speed_mps, pose.trig.cos),
            pose.reach_m,
        ),
        None => (EgoAhead::with_cos(ego.x_m, model.length_m, 0.0, 1.0), f64::NEG_INFINITY),
    };
    let sees_ego = traffic.ego.is_some();
    for (i, sim) in world.cars.iter().enumerate().take(traffic.live) {
        let c = &sim.car;
        let ego_ahead = sees_ego && ego.x_m > c.s_m;
        let yields = it.yields(i) || (ego_ahead && it.yields_if_first(i, model, &ahead, ego.x_m, c));
        let tracks_yield = ego_ahead && (yields || it.tracks_binding(i));
        let ego_in_path = ego_ahead && i < reacting && in_path(reach, c.d_m, c.width_m);
        let in_its_path = ego_in_path && p.robustness.in_path_decel_mps2 > 0.0;
        let judges_braking = ego_in_path && p.b_safe_mps2.is_some();
        let leader_car = world.cars.get(i + 1).map(|l| &l.car);
        let ego_rules = (tracks_yield || in_its_path || judges_braking) && !ego_asks_no_less(sim, leader_car, &ahead);
        if let Some(now) = traffic.tape_now {
            let taped = |k: usize| world.cars.get(k).is_none_or(|l| on_tape(&l.car, now[k]));
            if !ego_rules && i < 64 && taped(i) && taped(i + 1) {
                facts.from_tape |= 1 << i;
                out.push(f64::NAN);
                continue;
            }
        }
        let leader = leader_car.map(|l| Leader::car(l, c.front_s_m()));
        let mut a = sim.idm.acceleration_mps2(c.speed_mps, leader);
        // IDM with the ego as its leader, when a rule asks for it.
        let behind_ego = if ego_rules {
            sim.idm
                .acceleration_mps2(c.speed_mps, Some(ahead.leader_of(c.front_s_m())))
        } else {
            f64::INFINITY
        };
        if judges_braking {
            facts.imposed_mps2 = facts
                .imposed_mps2
                .max(imposed_braking_mps2(a, behind_ego, MAX_DECEL_MPS2));
        }
        // PredictionRule::YieldBehindEgo (and which cars it binds, when tracked).
        if tracks_yield && behind_ego < a {
            if i < 64 {
                facts.binding |= 1 << i;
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
            a = a.min(behind_ego.max(-p.robustness.in_path_decel_mps2));
        }
        // PredictionRule::BrakingPersists.
        if persisting && i > it.follower && c.accel_mps2 < 0.0 {
            a = a.min(c.accel_mps2);
        }
        out.push(a.clamp(-MAX_DECEL_MPS2, sim.idm.params.max_accel_mps2.max(0.0)));
    }
    facts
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

/// [`advance_cars`], except that a car with its bit in `from_tape` takes the
/// tape's `next` state (what its taped acceleration gives).
fn advance_cars_or_replay(cars: &mut [SimCar], accel: &[f64], from_tape: u64, next: &[(f64, f64)], dt_s: f64) {
    for (i, (c, &a)) in cars.iter_mut().map(|sim| &mut sim.car).zip(accel).enumerate() {
        if has_bit(from_tape, i) {
            (c.s_m, c.speed_mps) = next[i];
        } else {
            let v = (c.speed_mps + a * dt_s).max(0.0);
            c.s_m += 0.5 * (c.speed_mps + v) * dt_s;
            c.speed_mps = v;
        }
    }
}

/// One step of the traffic: the `live` rearmost cars with their accelerations
/// (or the tape's step, for the cars in `from_tape`), the others to the tape's
/// `next` states (without a tape every car is live).
fn advance_traffic(
    cars: &mut [SimCar],
    (live, accel, from_tape): (usize, &[f64], u64),
    next: Option<&[(f64, f64)]>,
    dt_s: f64,
) {
    let Some(next) = next else {
        return advance_cars(&mut cars[..live], accel, dt_s);
    };
    advance_cars_or_replay(&mut cars[..live], accel, from_tape, next, dt_s);
    for (c, &(s, v)) in cars[live..].iter_mut().zip(&next[live..]) {
        c.car.s_m = s;
        c.car.speed_mps = v;
    }
}

/// The traffic over the horizon ignoring the ego: every car level-0 IDM on its
/// leader, so one recording serves every ego intention. Only the agent, the
/// cars behind it and the cars behind the ego can react to the ego (cars ahead
/// of the agent and the ego never look back): those alone are simulated live,
/// and even they make the tape's step while nothing about the ego concerns
/// them ([`StepFacts::from_tape`]).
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
        for step in 0..steps {
            let traffic = StepTraffic {
                live: w.cars.len(),
                step,
                dt_s,
                ego: None,
                tape_now: None,
            };
            accelerations_at(p, &w, model, &maintain, &traffic, &mut scratch);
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
fn clearance(world: &SimWorld, model: &EgoModel, within_m: f64, trig: HeadingTrig) -> f64 {
    let e = &world.ego;
    let body = EgoBody::at(e.x_m, e.y_m, e.heading_rad, trig, model.length_m, model.width_m);
    if body.past_lane_end(model.road.ego_lane_end_s_m) {
        return 0.0;
    }
    let bounds = body.bounds();
    // SUMO's view: once the ego's front point is in the target lane, SUMO has it
    // on that lane as the stretch [front − length, front], and its cars (and its
    // collision check) see it there. Keep that stretch clear of every car too.
    let (front_s, front_d) = (
        e.x_m + model.length_m / 2.0 * trig.cos,
        e.y_m + model.length_m / 2.0 * trig.sin,
    );
    let in_target_lane = front_d > 0.0;
    // The exact distance below the best so far, if the bounds allow it.
    let closer = |c: &CarState, best: f64| {
        let car = car_box(c.s_m, c.d_m, c.length_m, c.width_m);
        let lower = body.bounds_gap(bounds, &car);
        if lower >= best {
            None
        } else if lower > 0.0 {
            Some(body.distance_to_apart(&car))
        } else {
            Some(body.distance_to(&car))
        }
    };
    let mut best = within_m;
    for c in world.cars.iter().map(|sim| &sim.car) {
        if in_target_lane {
            let hl = c.length_m / 2.0;
            let lane_gap = (c.s_m - hl - front_s).max(front_s - model.length_m - (c.s_m + hl));
            best = best.min(lane_gap.max(0.0));
        }
        if let Some(d) = closer(c, best) {
            best = best.min(d);
        }
    }
    best
}

/// Whether the ego's body touches a car of `world` (the plain box distance,
/// without SUMO's lane view). Where a run starts at zero clearance — SUMO's
/// lane view of an ego whose front point is already in the target lane
/// overlaps a car beside it — no distance is below its threshold, and this is
/// what still counts as contact.
fn touches_a_car(world: &SimWorld, model: &EgoModel, trig: HeadingTrig) -> bool {
    let e = &world.ego;
    let body = EgoBody::at(e.x_m, e.y_m, e.heading_rad, trig, model.length_m, model.width_m);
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
    // With a tape, only the agent, the cars behind it and those behind the
    // ego are simulated (they may brake for the ego in their path).
    let live = match tape {
        None => world.cars.len(),
        Some(_) => world.reacting_to_ego(it).min(world.cars.len()),
    };
    let mut pose = EgoPose::of(&world.ego, model);
    let contact_below = match world.contact_below_m {
        Some(c) => c,
        None => {
            let c = contact_threshold_m(p.safety_margin_m, clearance(world, model, FAR_M, pose.trig));
            world.contact_below_m = Some(c);
            c
        }
    };
    // Nothing depends on a distance beyond this: risk saturates at
    // `risk_scale_m`, contact is below the threshold (at most the margin).
    let resolved_m = p.risk_scale_m.max(p.safety_margin_m).max(contact_below);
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
        let gap = if controller == Controller::Fallback || pose.reach_m > 0.0 {
            gap_track(world, it).with_car_ahead_of(world.ego.x_m, world.cars.iter().map(|c| &c.car))
        } else {
            gap_track(world, it)
        };
        let situation = Situation::with_reach(p, model, &world.ego, Some(gap), pose.reach_m);
        let input = command_in(controller, situation).input;
        let traffic = StepTraffic {
            live,
            step: start_step + k - 1,
            dt_s,
            ego: Some(&pose),
            tape_now: tape.map(|t| t.states[start_step + k - 1].as_slice()),
        };
        let facts = accelerations_at(p, world, model, it, &traffic, scratch);
        out.binding |= facts.binding;
        out.imposed_mps2 = out.imposed_mps2.max(facts.imposed_mps2);
        let applied = model.bike.limit(world.ego.steer_rad, input, dt_s);
        world.ego = model.bike.step_applied(&world.ego, applied, dt_s);
        pose = EgoPose::of(&world.ego, model);
        let next = tape.map(|t| t.states[start_step + k].as_slice());
        advance_traffic(&mut world.cars, (live, scratch, facts.from_tape), next, dt_s);
        out.accel_effort += applied.accel_mps2.abs();
        out.steer_effort += applied.steer_rad.abs();
        let dist = clearance(world, model, out.min_distance_m.min(resolved_m), pose.trig);
        out.min_distance_m = out.min_distance_m.min(dist);
        let contact = dist < contact_below || (contact_below <= 0.0 && touches_a_car(world, model, pose.trig));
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

    /// A run of `steps` steps of 0.1 s from `start_step`, without a tape,
    /// against the gap (`follower`, `leader`) maintaining.
    fn maintained_run(
        controller: Controller,
        (follower, leader): (usize, usize),
        steps: usize,
        start_step: usize,
    ) -> RunSpec<'static> {
        RunSpec {
            controller,
            interaction: Interaction::single(follower, leader, AgentIntention::Maintain),
            steps,
            dt_s: 0.1,
            tape: None,
            start_step,
        }
    }

    /// The acceleration at the replan of the rearmost car of `world` (of two
    /// live), the agent of the gap behind the next one, under `intention`.
    fn rearmost_accel(p: &PlannerParams, world: &SimWorld, intention: AgentIntention) -> f64 {
        let mut out = Vec::new();
        let it = Interaction::single(0, 1, intention);
        accelerations(p, world, &ego_model(), &it, (2, 0, 0.1), &mut out);
        out[0]
    }

    #[test]
    fn two_stretches_one_after_the_other_add_up() {
        let a = Stretch {
            min_distance_m: 0.4,
            first_contact: None,
            accel_effort: 3.0,
            steer_effort: 0.5,
            steps: 10,
            binding: 0b01,
            imposed_mps2: 2.0,
        };
        let b = Stretch {
            min_distance_m: 0.0,
            first_contact: Some(3),
            accel_effort: 2.0,
            steer_effort: 0.25,
            steps: 5,
            binding: 0b10,
            imposed_mps2: 1.0,
        };
        let want = Stretch {
            min_distance_m: 0.0,
            first_contact: Some(13),
            accel_effort: 5.0,
            steer_effort: 0.75,
            steps: 15,
            binding: 0b11,
            imposed_mps2: 2.0,
        };
        assert_eq!(a.then(&b), want);
        assert_eq!(b.then(&a).first_contact, Some(3), "the first contact stays the first");
    }

    #[test]
    fn a_car_is_on_the_tape_only_where_both_its_position_and_speed_are() {
        let c = car_at(1, 20.0);
        assert!(on_tape(&c, (20.0, 5.0)));
        assert!(!on_tape(&c, (20.0, 5.5)) && !on_tape(&c, (20.5, 5.0)));
    }

    /// PredictionRule::BrakingPersists: a car ahead of the agent braking at
    /// the replan is predicted to brake at least as hard for
    /// `braking_persists_s` (1 s) from it, and on its own IDM after.
    #[test]
    fn a_braking_car_ahead_of_the_agent_keeps_braking_for_the_persistence_time() {
        let p = PlannerParams::default();
        assert_eq!(p.robustness.braking_persists_s, 1.0);
        let mut braking = car_at(1, 30.0);
        braking.accel_mps2 = -2.0;
        let cars = [car_at(0, 0.0), braking];
        let ego = BicycleState {
            x_m: -100.0,
            y_m: -1.85,
            speed_mps: 5.0,
            ..Default::default()
        };
        let world = SimWorld::new(&p, ego, &cars);
        let it = Interaction::single(0, 1, AgentIntention::Maintain);
        let at_step = |step: usize| {
            let mut out = Vec::new();
            accelerations(&p, &world, &ego_model(), &it, (2, step, 0.1), &mut out);
            out[1]
        };
        assert_eq!(at_step(0), -2.0);
        assert_eq!(at_step(5), -2.0, "half a second on");
        // From 1 s on, its own IDM: on a free road at the speed it was fitted to, about 0.
        assert!(at_step(10).abs() < 0.5, "{}", at_step(10));
        assert!(at_step(15).abs() < 0.5, "{}", at_step(15));
        // The agent itself is not held to its braking: it is the one the game plays.
        let mut agent = car_at(0, 0.0);
        agent.accel_mps2 = -2.0;
        let world = SimWorld::new(&p, ego, &[agent, car_at(1, 30.0)]);
        let mut out = Vec::new();
        accelerations(&p, &world, &ego_model(), &it, (2, 5, 0.1), &mut out);
        assert!(out[0] > 0.0, "its own IDM behind its leader: {out:?}");
        // A car ahead of the agent that was not braking is not held at 0.
        let world = SimWorld::new(&p, ego, &[car_at(0, 0.0), car_at(1, 30.0), car_at(2, 80.0)]);
        accelerations(&p, &world, &ego_model(), &it, (3, 5, 0.1), &mut out);
        assert!(out[1] > 0.0, "its own IDM behind its leader: {out:?}");
    }

    /// Only the agent, the cars behind it and the cars behind the ego at the
    /// replan brake for an ego in their path: a car ahead of those that the
    /// ego passes during the rollout keeps to its own IDM.
    #[test]
    fn a_car_ahead_of_those_reacting_does_not_brake_for_the_ego_in_its_path() {
        let p = PlannerParams::default();
        assert!(p.robustness.in_path_decel_mps2 > 0.0);
        let cars = [car_at(0, 0.0), car_at(1, 20.0), car_at(2, 60.0)];
        let at_replan = BicycleState {
            x_m: 10.0,
            y_m: -1.85,
            speed_mps: 5.0,
            ..Default::default()
        };
        let mut world = SimWorld::new(&p, at_replan, &cars);
        let it = Interaction::single(0, 1, AgentIntention::Maintain);
        assert_eq!(world.reacting_to_ego(&it), 1);
        // Later in the rollout: the ego 4 m ahead of car 1's centre, its body over the marking.
        world.ego = BicycleState {
            x_m: 24.0,
            y_m: 0.5,
            ..at_replan
        };
        let mut out = Vec::new();
        accelerations(&p, &world, &ego_model(), &it, (3, 20, 0.1), &mut out);
        let mut own = Vec::new();
        let far = SimWorld::new(
            &p,
            BicycleState {
                x_m: -100.0,
                ..at_replan
            },
            &cars,
        );
        accelerations(&p, &far, &ego_model(), &it, (3, 20, 0.1), &mut own);
        assert_eq!(out[1], own[1], "car 1 on its own IDM: {out:?} {own:?}");
    }

    /// The world a replan starts from counts the cars strictly behind the
    /// ego's centre and caps every fitted headway at the cap, leaving shorter ones.
    #[test]
    fn the_start_world_counts_the_cars_behind_the_ego_and_caps_the_headways() {
        let p = PlannerParams::default();
        let ego = BicycleState {
            x_m: 30.0,
            y_m: -1.85,
            speed_mps: 5.0,
            ..Default::default()
        };
        // Gaps of 1.2 m, then 15.2 m and 5.2 m: short and long fitted headways.
        let cars = [car_at(0, 10.0), car_at(1, 16.0), car_at(2, 36.0), car_at(3, 46.0)];
        let free = SimWorld::new(&p, ego, &cars);
        assert_eq!(free.cars_behind_ego, 2);
        let at_ego = [car_at(0, 10.0), car_at(1, 30.0), car_at(2, 40.0)];
        assert_eq!(
            SimWorld::new(&p, ego, &at_ego).cars_behind_ego,
            1,
            "a car level with the ego is not behind it"
        );
        let headways: Vec<f64> = free.cars.iter().map(|c| c.idm.params.time_headway_s).collect();
        let cap = (headways[0] + headways[1]) / 2.0;
        assert!(headways[0] < cap && cap < headways[1], "{headways:?}");
        let capped = SimWorld::with_headway_cap(&p, ego, &cars, cap);
        for (c, own) in capped.cars.iter().zip(&headways) {
            assert_eq!(c.idm.params.time_headway_s, own.min(cap));
        }
    }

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
            let run = maintained_run(Controller::Intention(3), (0, 1), 10, 0);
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
        let run = maintained_run(Controller::Fallback, (0, 1), 10, 0);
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

    /// Three cars 12 m apart behind an ego at 100 m (all live with a tape):
    /// the tape's step for each car that no rule about the ego concerns or
    /// whose own leader is nearer and no faster than the ego; IDM for the rest.
    #[test]
    fn cars_where_the_tape_has_them_and_unconcerned_by_the_ego_make_the_tapes_step() {
        let p = PlannerParams::default();
        let model = ego_model();
        let cars = [car_at(0, 70.0), car_at(1, 82.0), car_at(2, 94.0), car_at(3, 130.0)];
        let from_tape_with_ego_at = |(d_m, speed_mps): (f64, f64), intention| {
            let ego = BicycleState {
                x_m: 100.0,
                y_m: d_m,
                speed_mps,
                ..Default::default()
            };
            let world = SimWorld::new(&p, ego, &cars);
            let it = Interaction::single(2, 3, intention);
            let tape = TrafficTape::record(&p, &world, &model, &it, 3, 0.1);
            let pose = EgoPose::of(&world.ego, &model);
            let traffic = StepTraffic {
                live: world.reacting_to_ego(&it),
                step: 0,
                dt_s: 0.1,
                ego: Some(&pose),
                tape_now: Some(&tape.states[0]),
            };
            let mut out = Vec::new();
            let facts = accelerations_at(&p, &world, &model, &it, &traffic, &mut out);
            assert_eq!(out.len(), 3);
            facts.from_tape
        };
        assert_eq!(
            from_tape_with_ego_at((-1.85, 5.0), AgentIntention::Maintain),
            0b111,
            "ego in its own lane"
        );
        assert_eq!(
            from_tape_with_ego_at((-1.85, 5.0), AgentIntention::Yield),
            0b011,
            "the agent yields to the ego ahead of it"
        );
        assert_eq!(
            from_tape_with_ego_at((0.0, 5.0), AgentIntention::Maintain),
            0b011,
            "the body in every car's path: behind a leader no nearer and no slower than the ego, nothing changes"
        );
        assert_eq!(
            from_tape_with_ego_at((0.0, 4.0), AgentIntention::Maintain),
            0b000,
            "an ego slower than their leaders may make every car brake"
        );
    }

    #[test]
    fn yield_if_first_yields_only_while_the_ego_gets_to_the_merge_point_first() {
        let p = PlannerParams::default();
        // The agent 3.2 m behind the ego's rear, its leader 20 m on; the merge point at 200 m.
        let cars = [car_at(1, 40.0), car_at(2, 65.0)];
        let accel_of = |ego_speed_mps: f64, intention| {
            let ego = BicycleState {
                x_m: 48.0,
                y_m: -1.85,
                speed_mps: ego_speed_mps,
                ..Default::default()
            };
            rearmost_accel(&p, &SimWorld::new(&p, ego, &cars), intention)
        };
        use AgentIntention::{Maintain, Yield, YieldIfFirst};
        // Ahead at its speed: first (152 m / 5 against 160 m / 5), so it yields.
        assert_eq!(accel_of(5.0, YieldIfFirst), accel_of(5.0, Yield));
        assert!(accel_of(5.0, Yield) < accel_of(5.0, Maintain));
        // At 4 m/s the ego gets there after it (38 s against 32 s): it maintains.
        assert_eq!(accel_of(4.0, YieldIfFirst), accel_of(4.0, Maintain));
        assert!(accel_of(4.0, Yield) < accel_of(4.0, Maintain));
    }

    /// What `ego_asks_no_less` claims, on random cars, leaders and egos: IDM
    /// with the ego as leader is never below IDM on the car's own leader.
    #[test]
    fn behind_a_nearer_no_faster_leader_the_ego_asks_for_no_less() {
        let p = PlannerParams::default();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(41);
        let mut checked = 0;
        for _ in 0..20_000 {
            let mut car = car_at(0, 0.0);
            car.speed_mps = rng.random_range(0.0..15.0);
            let mut leader = car_at(1, rng.random_range(4.0..40.0));
            leader.speed_mps = rng.random_range(0.0..15.0);
            leader.length_m = rng.random_range(3.0..6.0);
            let gap = Some(leader.rear_s_m() - car.front_s_m());
            let sim = SimCar {
                car,
                idm: PreparedIdm::new(fitted_idm(&p, rng.random_range(0.0..15.0), gap)),
            };
            let ego = EgoAhead {
                rear_s_m: leader.rear_s_m() + rng.random_range(-1.0..30.0),
                speed_mps: leader.speed_mps + rng.random_range(-1.0..5.0),
            };
            if !ego_asks_no_less(&sim, Some(&leader), &ego) {
                continue;
            }
            checked += 1;
            let own = sim
                .idm
                .acceleration_mps2(car.speed_mps, Some(Leader::car(&leader, car.front_s_m())));
            let behind_ego = sim
                .idm
                .acceleration_mps2(car.speed_mps, Some(ego.leader_of(car.front_s_m())));
            assert!(behind_ego >= own, "{sim:?} {leader:?} {ego:?}: {behind_ego} < {own}");
        }
        assert!(checked > 5_000, "{checked}");
    }

    #[test]
    fn a_car_with_the_ego_in_its_path_is_predicted_to_keep_behind_it() {
        let p = PlannerParams::default();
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
            rearmost_accel(&p, &SimWorld::new(&p, ego, &cars), AgentIntention::Maintain)
        };
        let in_lane = accel_with_ego_at(-1.85);
        let in_path = accel_with_ego_at(-0.04);
        assert!(
            in_lane > 0.0,
            "ego in its own lane: the car follows its far leader ({in_lane})"
        );
        assert!(
            (in_path + p.robustness.in_path_decel_mps2).abs() < 1e-12,
            "ego's side 1 cm in its path: it brakes, at most in_path_decel ({in_path})"
        );
        let mut ignoring = p.clone();
        ignoring.robustness.in_path_decel_mps2 = 0.0;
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
        assert!(
            rearmost_accel(&ignoring, &world, AgentIntention::Maintain) > 0.0,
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
            assert_eq!(
                clearance(&world, &model, FAR_M, HeadingTrig::of(ego.heading_rad)),
                exact,
                "{ego:?} {cars:?}"
            );
        }
    }

    #[test]
    fn a_bit_mask_has_no_bits_from_64_on() {
        assert!(has_bit(1 << 63, 63));
        assert!(!has_bit(1 << 63, 62));
        assert!(!has_bit(u64::MAX, 64), "position 64 is past the mask, not bit 0 again");
    }

    /// 70 cars 8 m apart, the agent (index 64) yielding to the ego just ahead
    /// of it: the masks have no bit for it, so it is simulated, never replayed,
    /// and the taped run equals the plain one.
    #[test]
    fn cars_from_the_64th_on_are_simulated_without_a_bit() {
        let p = PlannerParams::default();
        let model = ego_model();
        let cars: Vec<CarState> = (0..70).map(|i| car_at(i, 8.0 * i as f64)).collect();
        let ego = BicycleState {
            x_m: 8.0 * 64.0 + 5.0,
            y_m: 0.5,
            speed_mps: 4.0,
            ..Default::default()
        };
        let run_with = |ego: BicycleState, it: Interaction, tape: bool| {
            let world = SimWorld::new(&p, ego, &cars);
            let tape = tape.then(|| TrafficTape::record(&p, &world, &model, &it, 10, 0.1));
            let tape = tape.as_ref();
            let mut w = world.clone();
            let spec = RunSpec {
                controller: Controller::Fallback,
                interaction: it,
                steps: 10,
                dt_s: 0.1,
                tape,
                start_step: 0,
            };
            let stretch = simulate(&p, &model, &mut w, &spec, &mut Vec::new());
            (
                stretch,
                w.cars.iter().map(|c| (c.car.s_m, c.car.speed_mps)).collect::<Vec<_>>(),
            )
        };
        let yielding = Interaction::single(64, 65, AgentIntention::Yield);
        let (plain, plain_cars) = run_with(ego, yielding, false);
        let (taped, taped_cars) = run_with(ego, yielding, true);
        assert_eq!(plain.binding, 0, "no bit for car 64, though its yield binds");
        assert_eq!(plain, taped);
        assert_eq!(plain_cars, taped_cars);
        let yielded = plain_cars[64].1;
        assert!(yielded < 4.9, "car 64 brakes behind the ego: {yielded}");
        // Cars 64 and 65 behind the agent (66), nothing about the ego
        // concerning them: the tape would have them, but they have no bit.
        let in_own_lane = BicycleState { y_m: -1.85, ..ego };
        let maintaining = Interaction::single(66, 67, AgentIntention::Maintain);
        assert_eq!(
            run_with(in_own_lane, maintaining, false),
            run_with(in_own_lane, maintaining, true)
        );
    }

    /// PredictionRule::YieldBehindEgo binds a car only with the ego ahead of
    /// its centre: a yielding agent ahead of the ego, or level with it, keeps
    /// its own IDM.
    #[test]
    fn a_yielding_agent_ahead_of_the_ego_or_level_with_it_keeps_its_own_idm() {
        let p = PlannerParams::default();
        for agent_s in [100.0, 103.0] {
            let cars = [car_at(0, agent_s), car_at(1, 130.0)];
            let ego = BicycleState {
                x_m: 100.0,
                y_m: -1.85,
                speed_mps: 5.0,
                ..Default::default()
            };
            let world = SimWorld::new(&p, ego, &cars);
            let accel = |intention| rearmost_accel(&p, &world, intention);
            assert_eq!(
                accel(AgentIntention::Yield),
                accel(AgentIntention::Maintain),
                "agent at {agent_s} m"
            );
            assert!(accel(AgentIntention::Yield) > -1.0, "agent at {agent_s} m");
        }
    }

    /// PredictionRule::BrakingPersists counts its time from the replan, not
    /// from the start of a stretch: a stretch that starts at step 9 still
    /// brakes the car, one that starts at step 10 does not.
    #[test]
    fn a_stretch_later_in_the_rollout_counts_the_persistence_from_the_replan() {
        let p = PlannerParams::default();
        let model = ego_model();
        let mut braking = car_at(1, 30.0);
        braking.accel_mps2 = -2.0;
        let ego = BicycleState {
            x_m: -100.0,
            y_m: -1.85,
            speed_mps: 5.0,
            ..Default::default()
        };
        let world = SimWorld::new(&p, ego, &[car_at(0, 0.0), braking]);
        let speed_after_one_step_from = |start_step: usize| {
            let mut w = world.clone();
            let run = maintained_run(Controller::Fallback, (0, 1), 1, start_step);
            simulate(&p, &model, &mut w, &run, &mut Vec::new());
            w.cars[1].car.speed_mps
        };
        assert!((speed_after_one_step_from(9) - 4.8).abs() < 1e-12);
        assert!(speed_after_one_step_from(10) > 4.9, "{}", speed_after_one_step_from(10));
    }

    /// The efforts are the sums of the applied inputs' magnitudes: per step,
    /// |Δv| / dt and the applied wheel angle.
    #[test]
    fn the_efforts_are_the_magnitudes_of_the_applied_inputs() {
        let p = PlannerParams::default();
        let model = ego_model();
        let cars = [car_at(0, 60.0), car_at(1, 140.0)];
        let mut world = SimWorld::new(
            &p,
            BicycleState {
                x_m: 100.0,
                y_m: -1.85,
                speed_mps: 2.0,
                ..Default::default()
            },
            &cars,
        );
        let merge = p
            .intentions
            .iter()
            .position(|i| i.lateral_d_m > 0.0)
            .expect("a merging intention");
        let (mut accel_seen, mut steer_seen) = (0.0, 0.0);
        for k in 0..5 {
            let before = world.ego;
            let run = maintained_run(Controller::Intention(merge), (0, 1), 1, k);
            let one = simulate(&p, &model, &mut world, &run, &mut Vec::new());
            let dv = (world.ego.speed_mps - before.speed_mps) / 0.1;
            assert!((one.accel_effort - dv.abs()).abs() < 1e-9, "step {k}: {one:?} {dv}");
            assert_eq!(one.steer_effort, world.ego.steer_rad.abs(), "step {k}");
            (accel_seen, steer_seen) = (accel_seen + one.accel_effort, steer_seen + one.steer_effort);
        }
        assert!(accel_seen > 0.1 && steer_seen > 0.01, "{accel_seen} {steer_seen}");
    }

    /// An intention whose body reaches over the marking keeps behind the
    /// nearest car ahead of the ego, not only behind its gap's leader: with
    /// its body in the path of a slower car 3.6 m ahead of its front, it
    /// brakes, although the gap ahead of that car draws it on. Beside that
    /// car's path, it follows its gap.
    #[test]
    fn an_intention_over_the_marking_keeps_behind_the_car_ahead_of_the_ego() {
        let p = PlannerParams::default();
        let model = ego_model();
        let mut slower = car_at(1, 108.4);
        slower.speed_mps = 2.0;
        let cars = [car_at(0, 80.0), slower, car_at(2, 140.0)];
        let keep = p
            .intentions
            .iter()
            .position(|i| i.lateral_d_m < 0.0)
            .expect("an intention in the ego lane");
        let accel = |y_m: f64| {
            let mut world = SimWorld::new(
                &p,
                BicycleState {
                    x_m: 100.0,
                    y_m,
                    speed_mps: 5.0,
                    ..Default::default()
                },
                &cars,
            );
            let run = maintained_run(Controller::Intention(keep), (1, 2), 1, 0);
            simulate(&p, &model, &mut world, &run, &mut Vec::new());
            (world.ego.speed_mps - 5.0) / 0.1
        };
        assert!(
            accel(-1.85) > 0.0,
            "in its own lane: towards its gap ({})",
            accel(-1.85)
        );
        assert!(accel(0.0) < -1.0, "body in car 1's path: behind it ({})", accel(0.0));
    }

    /// An ego yawed 0.2 rad towards the target lane with its front point
    /// 0.18 m past the marking: SUMO has it on that lane as the stretch
    /// [front − length, front], so a car there is as near as that stretch.
    fn ego_with_its_front_point_in_the_target_lane() -> (BicycleState, f64) {
        let ego = BicycleState {
            x_m: 100.0,
            y_m: -0.3,
            heading_rad: 0.2,
            speed_mps: 3.0,
            ..Default::default()
        };
        let front_s = ego.x_m + 2.4 * ego.heading_rad.cos();
        assert!(ego.y_m + 2.4 * ego.heading_rad.sin() > 0.1);
        (ego, front_s)
    }

    #[test]
    fn sumos_lane_view_of_the_ego_is_the_stretch_behind_its_front_point() {
        let p = PlannerParams::default();
        let model = ego_model();
        let (ego, front_s) = ego_with_its_front_point_in_the_target_lane();
        let trig = HeadingTrig::of(ego.heading_rad);
        let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, 4.8, 1.9);
        // A car ahead whose rear is 1 m ahead of the front point, and a car
        // behind whose front is 0.55 m behind the stretch's rear.
        let ahead = car_at(1, front_s + 1.0 + 2.4);
        let behind = car_at(0, front_s - 4.8 - 0.55 - 2.4);
        for (car, lane_gap) in [(ahead, 1.0), (behind, 0.55)] {
            let world = SimWorld::new(&p, ego, &[car]);
            let by_body = body.distance_to(&car_box(car.s_m, car.d_m, car.length_m, car.width_m));
            assert!(by_body > lane_gap + 0.1, "the body alone is further: {by_body}");
            let got = clearance(&world, &model, FAR_M, trig);
            assert!((got - lane_gap).abs() < 1e-9, "{got} for {lane_gap}");
        }
    }

    /// The front point exactly on the marking is not yet on the target lane:
    /// the body's own distance counts, not the lane stretch.
    #[test]
    fn an_ego_with_its_front_point_on_the_marking_is_still_in_its_own_lane() {
        let p = PlannerParams::default();
        let model = ego_model();
        let ego = BicycleState {
            x_m: 100.0,
            y_m: 0.0,
            ..Default::default()
        };
        // 0.05 m ahead of the front, 0.1 m beside the body.
        let mut car = car_at(1, 102.4 + 0.05 + 2.4);
        car.d_m = 0.95 + 0.1 + 0.95;
        let world = SimWorld::new(&p, ego, &[car]);
        let got = clearance(&world, &model, FAR_M, HeadingTrig::of(0.0));
        assert!((got - 0.05f64.hypot(0.1)).abs() < 1e-9, "{got}");
    }

    /// Two boxes crossing like a plus sign share area though no corner of
    /// either is inside the other: the clearance is 0, not a corner's distance.
    #[test]
    fn a_body_crossing_a_car_with_no_corner_inside_it_has_no_clearance() {
        let p = PlannerParams::default();
        let model = ego_model();
        let ego = BicycleState {
            x_m: 100.0,
            y_m: -1.85,
            heading_rad: -1.2,
            ..Default::default()
        };
        let mut car = car_at(0, 100.0);
        car.d_m = -1.85;
        let world = SimWorld::new(&p, ego, &[car]);
        // A point inside a box centred at (100, −1.85), heading h, m.
        let inside = |(s, d): (f64, f64), h: f64, (hl, hw): (f64, f64)| {
            let (ds, dd) = (s - 100.0, d + 1.85);
            let (along, across) = (ds * h.cos() + dd * h.sin(), -ds * h.sin() + dd * h.cos());
            along.abs() < hl && across.abs() < hw
        };
        let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, 4.8, 1.9);
        let car_corners = [(-2.4, -0.95), (2.4, -0.95), (2.4, 0.95), (-2.4, 0.95)].map(|(s, d)| (100.0 + s, -1.85 + d));
        assert!(!body.corners().iter().any(|&q| inside(q, 0.0, (2.4, 0.95))));
        assert!(!car_corners.iter().any(|&q| inside(q, ego.heading_rad, (2.4, 0.95))));
        assert_eq!(clearance(&world, &model, FAR_M, HeadingTrig::of(ego.heading_rad)), 0.0);
    }

    /// Where a run starts at zero clearance only because SUMO's lane view of
    /// the ego overlaps a car, the body's own contact is what counts: a
    /// fallback drawing the body away from a car beside it is no contact.
    #[test]
    fn from_a_lane_view_overlap_only_the_bodys_own_contact_counts() {
        let p = PlannerParams::default();
        let model = ego_model();
        let (ego, _) = ego_with_its_front_point_in_the_target_lane();
        // Beside the ego, its near side 0.4 m beyond the body's reach.
        let mut beside = car_at(1, 100.0);
        beside.d_m = 1.12 + 0.4 + 0.95;
        let mut world = SimWorld::new(&p, ego, &[beside]);
        let run = maintained_run(Controller::Fallback, (0, 0), 10, 0);
        let away = simulate(&p, &model, &mut world, &run, &mut Vec::new());
        assert_eq!(world.contact_below_m, Some(0.0), "the start is at zero clearance");
        assert_eq!(away.first_contact, None, "{away:?}");
    }
}
