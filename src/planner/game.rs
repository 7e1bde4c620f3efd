//! The matrix game (PLANNER.md §4.6–4.7): every ego intention against both
//! responses of the interactive agent (three with response types on: the
//! arrival-order type's yield while the ego is first), forward-simulated over
//! the horizon.
//!
//! Safety: intention `e` is admissible iff, for every response `t` with
//! `P(t) ≥ min_intention_probability`, there is no contact within the
//! time-to-reaction and after it either `e` stays contact-free to the horizon or
//! the fallback started at that moment does. A cell's reward vector
//! (risk, success, comfort) ∈ [0, 1]³ is taken on the trajectory the ego would
//! really drive: `e`, or `e` switched to the fallback at the time-to-reaction
//! when `e` alone makes contact. Selection: the Pareto frontier of admissible
//! intentions' expected vectors, then the largest weighted L1 norm; ties go to
//! the earlier (more cautious) intention. Nothing admissible: the fallback.
//!
//! With `b_safe_mps2` on (MOBIL's safety criterion), imposing on a car whose
//! path the ego's body enters more braking than the limit ([`braking_limit_mps2`])
//! counts like contact: in admissibility, in the switch to the fallback, and a
//! cell's risk reward falls with the braking imposed.

use super::intentions::{command, Controller, EgoModel};
use super::params::PlannerParams;
use super::prediction::AgentIntention;
use super::rollout::{
    accelerations, gap_track, simulate, Interaction, RunSpec, SimWorld, Stretch, TrafficTape, MAX_DECEL_MPS2,
};

/// One cell of the matrix: ego intention × agent response.
#[derive(Debug, Clone, PartialEq)]
pub struct Cell {
    /// The response.
    pub response: AgentIntention,
    /// Its probability.
    pub probability: f64,
    /// No contact within the time-to-reaction, and an exit after it.
    pub safe: bool,
    /// The ego had to switch to the fallback at the time-to-reaction.
    pub rerouted: bool,
    /// (risk, success, comfort) of the trajectory driven.
    pub reward: [f64; 3],
    /// Smallest box distance on that trajectory, m, resolved up to
    /// `risk_scale_m` (where the risk reward saturates; [`Stretch::min_distance_m`]).
    pub min_distance_m: f64,
    /// Strongest braking that trajectory imposes on a car whose path the
    /// ego's body enters, m/s² (0 with `b_safe_mps2` off).
    pub imposed_mps2: f64,
}

/// One ego intention's row of the matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct IntentionEval {
    /// The intention.
    pub controller: Controller,
    /// Its cells, one per agent response.
    pub cells: Vec<Cell>,
    /// Safe against every likely response.
    pub admissible: bool,
    /// Σ_t P(t) r(e, t).
    pub expected: [f64; 3],
    /// Weighted L1 norm of `expected`.
    pub l1: f64,
    /// Admissible and not dominated by another admissible intention.
    pub on_frontier: bool,
}

/// The game's result.
#[derive(Debug, Clone, PartialEq)]
pub struct GameResult {
    /// Every intention, in the planner's order.
    pub evals: Vec<IntentionEval>,
    /// What to drive.
    pub chosen: Controller,
}

/// Lateral progress of an ego centre at `d_m`: 0 at the ego lane centre, 1 at the target lane centre.
pub fn lateral_progress(model: &EgoModel, d_m: f64) -> f64 {
    let road = &model.road;
    ((d_m - road.ego_lane_d_m) / (road.target_lane_d_m - road.ego_lane_d_m)).clamp(0.0, 1.0)
}

/// The lateral progress reachable at the horizon: the most lateral intention
/// driven from `world`'s ego for `steps` steps on an empty road, tracking the
/// target gap as it moves at its current speed. At speed this is the whole
/// lane change (1); at a crawl, what the ego's kinematics allow.
pub fn reachable_progress(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    it: &Interaction,
    steps: usize,
    dt_s: f64,
) -> f64 {
    let widest = (0..p.intentions.len())
        .max_by(|&a, &b| p.intentions[a].lateral_d_m.total_cmp(&p.intentions[b].lateral_d_m))
        .unwrap_or(0);
    let mut ego = world.ego;
    let mut gap = gap_track(world, it);
    let mut best = lateral_progress(model, ego.y_m);
    for _ in 0..steps {
        let input = command(p, model, Controller::Intention(widest), &ego, Some(gap));
        ego = model.bike.step(&ego, input, dt_s);
        gap.centre_s_m += gap.speed_mps * dt_s;
        best = best.max(lateral_progress(model, ego.y_m));
    }
    best
}

/// The risk reward of a stretch whose smallest box distance is `min_distance_m`:
/// 1 from `risk_scale_m` on, falling linearly to 0 at contact.
pub fn risk_of(p: &PlannerParams, min_distance_m: f64) -> f64 {
    (min_distance_m / p.risk_scale_m).clamp(0.0, 1.0)
}

/// The (risk, success, comfort) reward of the stretch `run` ending in `world`.
/// Success is the lateral progress as a share of the `reachable` progress
/// ([`reachable_progress`]), times the share of the ego's length inside the
/// target gap's free stretch; 0 on contact.
pub fn reward(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    it: &Interaction,
    run: &Stretch,
    reachable: f64,
) -> [f64; 3] {
    let risk = risk_of(p, run.min_distance_m);
    let risk = if p.b_safe_mps2.is_some() {
        risk.min(1.0 - (run.imposed_mps2 / MAX_DECEL_MPS2).clamp(0.0, 1.0))
    } else {
        risk
    };
    let e = &world.ego;
    let progress = lateral_progress(model, e.y_m);
    let progress = if progress > 0.0 {
        (progress / reachable.max(progress)).min(1.0)
    } else {
        0.0
    };
    let f = &world.cars[it.follower];
    let l = &world.cars[it.leader];
    let (free_lo, free_hi) = (f.car.front_s_m(), l.car.rear_s_m());
    let (body_lo, body_hi) = (e.x_m - model.length_m / 2.0, e.x_m + model.length_m / 2.0);
    let aligned = ((free_hi.min(body_hi) - free_lo.max(body_lo)).max(0.0) / model.length_m).min(1.0);
    let success = if run.first_contact.is_some() {
        0.0
    } else {
        progress * aligned
    };
    let n = run.steps.max(1) as f64;
    let accel_scale = model.bike.max_accel_mps2.max(model.bike.max_brake_mps2);
    let effort = 0.5 * (run.accel_effort / n / accel_scale + run.steer_effort / n / model.bike.max_steer_rad);
    [risk, success, 1.0 - effort.clamp(0.0, 1.0)]
}

/// The speed that sets the horizon's length: the faster of the ego and the
/// target gap of `it`, m/s.
pub fn reference_speed_mps(world: &SimWorld, it: &Interaction) -> f64 {
    world.ego.speed_mps.max(gap_track(world, it).speed_mps)
}

/// Plays the game from `world` for the target gap between the cars at
/// `follower` and `leader` of `world.cars`, with response probabilities
/// `[P(Maintain), P(Yield), P(YieldIfFirst)]` (a response of probability 0
/// beyond the first two is not played).
pub fn play(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    follower: usize,
    leader: usize,
    probabilities: [f64; 3],
    dt_s: f64,
) -> GameResult {
    play_with(p, model, world, (follower, leader), probabilities, dt_s, Shortcuts::ALL)
}

/// Which exact shortcuts a game takes. Each gives the results of the plain
/// computation (tests compare them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shortcuts {
    /// The maintaining traffic recorded once ([`TrafficTape`]) instead of
    /// simulated live in every cell.
    pub tape: bool,
    /// A Yield cell is the Maintain cell when nothing in that cell would have
    /// changed had the agent yielded ([`CellRun::binding`]).
    pub shared_response: bool,
    /// An intention whose Maintain cell already rules it out (unsafe, and
    /// Maintain likely) is not played against Yield: it is inadmissible
    /// whatever the yield, so no choice depends on that cell. Its eval keeps
    /// the one cell and has no expected vector ([`IntentionEval::ruled_out`]).
    pub decided: bool,
}

impl Shortcuts {
    /// Every shortcut (what the planner plays).
    pub const ALL: Self = Self {
        tape: true,
        shared_response: true,
        decided: true,
    };
    /// None: the brute-force reference.
    pub const NONE: Self = Self {
        tape: false,
        shared_response: false,
        decided: false,
    };
}

/// [`play`] with the chosen [`Shortcuts`] (the same choice, admissibility
/// and frontier; the same evals but for those [`Shortcuts::decided`] rules out).
pub fn play_with(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    (follower, leader): (usize, usize),
    probabilities: [f64; 3],
    dt_s: f64,
    shortcuts: Shortcuts,
) -> GameResult {
    let base = Interaction::single(follower, leader, AgentIntention::Maintain);
    let steps = CellSteps::of(p, dt_s, reference_speed_mps(world, &base));
    let mut scratch = Vec::with_capacity(world.cars.len());
    let tape = shortcuts
        .tape
        .then(|| TrafficTape::record(p, world, model, &base, steps.horizon(), dt_s));
    let reachable = reachable_progress(p, model, world, &base, steps.horizon(), dt_s);
    let limit = braking_limit_mps2(p, model, world, &base, dt_s);
    // The agent's bit, tracked on the Maintain cell when its Yield cell may be shared.
    let agent_bit = if shortcuts.shared_response && follower < 64 {
        1u64 << follower
    } else {
        0
    };
    let evals: Vec<IntentionEval> = (0..p.intentions.len())
        .map(|i| {
            let controller = Controller::Intention(i);
            let mut run = |it: Interaction| {
                let cells = (tape.as_ref(), limit);
                run_cell(p, model, world, controller, it, cells, steps, &mut scratch)
            };
            let cell = |response, probability, it: &Interaction, c: &CellRun| Cell {
                response,
                probability,
                safe: c.safe,
                rerouted: c.rerouted,
                reward: reward(p, model, &c.end, it, &c.run, reachable),
                min_distance_m: c.run.min_distance_m,
                imposed_mps2: c.run.imposed_mps2,
            };
            let [p_maintain, p_yield, p_first] = probabilities;
            let maintain = run(Interaction {
                track_binding: agent_bit,
                ..base
            });
            let maintain_cell = cell(AgentIntention::Maintain, p_maintain, &base, &maintain);
            if shortcuts.decided && !maintain.safe && p_maintain >= p.min_intention_probability {
                return IntentionEval::ruled_out(controller, vec![maintain_cell]);
            }
            // A yield that binds nowhere on the Maintain cell's trajectory
            // changes nothing: the cell is the Maintain cell (and so is a
            // yield only while first, which yields on fewer steps).
            let shared = agent_bit != 0 && maintain.binding & agent_bit == 0;
            let mut response_cell = |response, probability| {
                let it = Interaction::single(follower, leader, response);
                let c = if shared { maintain.clone() } else { run(it) };
                cell(response, probability, &it, &c)
            };
            let mut cells = vec![maintain_cell, response_cell(AgentIntention::Yield, p_yield)];
            // The arrival-order type's cell, when the agent may be of that type.
            if p_first > 0.0 {
                cells.push(response_cell(AgentIntention::YieldIfFirst, p_first));
            }
            let admissible = cells
                .iter()
                .all(|c| c.safe || c.probability < p.min_intention_probability);
            let mut expected = [0.0; 3];
            for c in &cells {
                for (e, r) in expected.iter_mut().zip(c.reward) {
                    *e += c.probability * r;
                }
            }
            IntentionEval::new(p, controller, cells, admissible, expected)
        })
        .collect();
    select(evals)
}

/// Above this much more braking than a car already must apply at the replan,
/// m/s², an intention imposes it.
pub const IMPOSED_TOLERANCE_MPS2: f64 = 0.1;

/// The braking a cell may impose on a car whose path the ego's body enters,
/// m/s² (`None`: `b_safe_mps2` off): `b_safe_mps2`, or — when a car already
/// has the ego in its path and must brake harder than that at the replan —
/// that braking plus [`IMPOSED_TOLERANCE_MPS2`] (what is already so cannot be
/// undone; making it worse can be avoided).
pub fn braking_limit_mps2(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    base: &Interaction,
    dt_s: f64,
) -> Option<f64> {
    let b_safe = p.b_safe_mps2?;
    let mut scratch = Vec::with_capacity(world.cars.len());
    let now = accelerations(p, world, model, base, (world.cars.len(), 0, dt_s), &mut scratch).imposed_mps2;
    Some(b_safe.max(now + IMPOSED_TOLERANCE_MPS2))
}

/// Step counts of a cell: to the time-to-reaction, then to the horizon.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CellSteps {
    /// Steps until the time-to-reaction.
    pub to_reaction: usize,
    /// Steps from there to the horizon.
    pub rest: usize,
    /// Step, s.
    pub dt_s: f64,
}

impl CellSteps {
    /// The step counts of `p` at step `dt_s` when the ego or its target gap
    /// moves at `speed_mps` (the faster of the two): the horizon is
    /// `horizon_s`, or the time to cover `horizon_distance_m` at that speed if
    /// longer, at most `max_horizon_s`.
    pub fn of(p: &PlannerParams, dt_s: f64, speed_mps: f64) -> Self {
        let to_reaction = (p.time_to_reaction_s / dt_s).round() as usize;
        let by_distance = if speed_mps > 0.0 {
            (p.robustness.horizon_distance_m / speed_mps).min(p.robustness.max_horizon_s)
        } else {
            p.robustness.max_horizon_s
        };
        let horizon_s = p.horizon_s.max(by_distance);
        let horizon = ((horizon_s / dt_s).round() as usize).max(to_reaction);
        Self {
            to_reaction,
            rest: horizon - to_reaction,
            dt_s,
        }
    }

    /// Steps to the horizon.
    pub fn horizon(&self) -> usize {
        self.to_reaction + self.rest
    }
}

/// The trajectory a cell's ego drives and the world it ends in.
#[derive(Debug, Clone)]
pub struct CellRun {
    /// The stretch driven: the intention, or the intention then the fallback.
    pub run: Stretch,
    /// The world at the horizon.
    pub end: SimWorld,
    /// Whether the ego had to switch to the fallback at the time-to-reaction.
    pub rerouted: bool,
    /// The stretch driven makes no contact and imposes no more braking than the limit.
    pub safe: bool,
    /// [`Stretch::binding`] over everything simulated: the intention to the
    /// horizon and, when rerouted, the fallback. A car without its bit would
    /// have given this very cell had it yielded.
    pub binding: u64,
}

/// Simulates `controller` against the interaction `it` from `world`: to the
/// time-to-reaction, then on to the horizon; if that makes contact or imposes
/// more braking than `braking_limit` (m/s², [`braking_limit_mps2`]), the
/// fallback from the time-to-reaction instead.
#[allow(clippy::too_many_arguments)]
pub fn run_cell(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    controller: Controller,
    it: Interaction,
    (tape, braking_limit): (Option<&TrafficTape>, Option<f64>),
    steps: CellSteps,
    scratch: &mut Vec<f64>,
) -> CellRun {
    let safe = |r: &Stretch| r.first_contact.is_none() && braking_limit.is_none_or(|b| r.imposed_mps2 <= b);
    let dt_s = steps.dt_s;
    let spec = |controller, n, start_step| RunSpec {
        controller,
        interaction: it,
        steps: n,
        dt_s,
        tape,
        start_step,
    };
    let mut w = world.clone();
    let first = simulate(p, model, &mut w, &spec(controller, steps.to_reaction, 0), scratch);
    let mut exit = w.clone();
    let own = first.then(&simulate(
        p,
        model,
        &mut w,
        &spec(controller, steps.rest, steps.to_reaction),
        scratch,
    ));
    if safe(&own) {
        return CellRun {
            binding: own.binding,
            run: own,
            end: w,
            rerouted: false,
            safe: true,
        };
    }
    let fb = simulate(
        p,
        model,
        &mut exit,
        &spec(Controller::Fallback, steps.rest, steps.to_reaction),
        scratch,
    );
    let run = first.then(&fb);
    CellRun {
        safe: safe(&run),
        binding: own.binding | fb.binding,
        run,
        end: exit,
        rerouted: true,
    }
}

impl IntentionEval {
    /// An intention ruled out before all its cells were played (`cells`: those
    /// that were): inadmissible, with no expected vector or L1 norm (NaN).
    pub fn ruled_out(controller: Controller, cells: Vec<Cell>) -> Self {
        Self {
            controller,
            cells,
            admissible: false,
            expected: [f64::NAN; 3],
            l1: f64::NAN,
            on_frontier: false,
        }
    }

    /// Whether it was ruled out before all its cells were played ([`IntentionEval::ruled_out`]).
    pub fn is_ruled_out(&self) -> bool {
        self.l1.is_nan()
    }

    /// An evaluated intention, its L1 norm taken with `p.weights`; not yet on the frontier.
    pub fn new(
        p: &PlannerParams,
        controller: Controller,
        cells: Vec<Cell>,
        admissible: bool,
        expected: [f64; 3],
    ) -> Self {
        let l1 = expected.iter().zip(p.weights).map(|(e, w)| e * w).sum();
        Self {
            controller,
            cells,
            admissible,
            expected,
            l1,
            on_frontier: false,
        }
    }
}

/// Marks the Pareto frontier of the admissible intentions and picks the largest
/// L1 norm on it (ties: the earlier); nothing admissible: the fallback.
pub fn select(mut evals: Vec<IntentionEval>) -> GameResult {
    let dominated =
        |a: &[f64; 3], b: &[f64; 3]| b.iter().zip(a).all(|(y, x)| y >= x) && b.iter().zip(a).any(|(y, x)| y > x);
    for i in 0..evals.len() {
        evals[i].on_frontier = evals[i].admissible
            && !evals
                .iter()
                .enumerate()
                .any(|(j, other)| j != i && other.admissible && dominated(&evals[i].expected, &other.expected));
    }
    let chosen = evals
        .iter()
        .filter(|e| e.on_frontier)
        .fold(None::<&IntentionEval>, |best, e| match best {
            Some(b) if b.l1 >= e.l1 - 1e-12 => Some(b),
            _ => Some(e),
        })
        .map_or(Controller::Fallback, |e| e.controller);
    GameResult { evals, chosen }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::bicycle::BicycleState;
    use crate::world::CarState;
    use rand::{Rng, SeedableRng};

    use crate::test_support::ego_model as model;

    fn eval(i: usize, admissible: bool, expected: [f64; 3]) -> IntentionEval {
        IntentionEval::new(
            &PlannerParams::default(),
            Controller::Intention(i),
            Vec::new(),
            admissible,
            expected,
        )
    }

    #[test]
    fn select_keeps_the_admissible_frontier_and_takes_its_largest_l1() {
        // 1 dominates 0; 2 is off in another direction; 3 dominates all but is inadmissible.
        let r = select(vec![
            eval(0, true, [0.5, 0.5, 0.5]),
            eval(1, true, [0.6, 0.6, 0.5]),
            eval(2, true, [0.9, 0.1, 0.4]),
            eval(3, false, [1.0, 1.0, 1.0]),
        ]);
        let frontier: Vec<bool> = r.evals.iter().map(|e| e.on_frontier).collect();
        assert_eq!(
            frontier,
            [false, true, true, false],
            "an inadmissible intention dominates nothing"
        );
        let w = PlannerParams::default().weights;
        let l1 = |e: [f64; 3]| e[0] * w[0] + e[1] * w[1] + e[2] * w[2];
        let want = if l1([0.6, 0.6, 0.5]) >= l1([0.9, 0.1, 0.4]) {
            1
        } else {
            2
        };
        assert_eq!(r.chosen, Controller::Intention(want));
        assert!((r.evals[1].l1 - l1([0.6, 0.6, 0.5])).abs() < 1e-12);
    }

    #[test]
    fn select_breaks_ties_to_the_earlier_and_falls_back_with_nothing_admissible() {
        let tie = select(vec![eval(0, true, [0.2, 0.8, 0.5]), eval(1, true, [0.8, 0.2, 0.5])]);
        let w = PlannerParams::default().weights;
        if (w[0] - w[1]).abs() < 1e-12 {
            assert_eq!(tie.chosen, Controller::Intention(0), "equal L1: the earlier");
        }
        assert!(tie.evals.iter().all(|e| e.on_frontier), "neither dominates the other");
        let none = select(vec![eval(0, false, [1.0, 1.0, 1.0]), eval(1, false, [0.0, 0.0, 0.0])]);
        assert_eq!(none.chosen, Controller::Fallback);
        assert!(none.evals.iter().all(|e| !e.on_frontier));
        let equal = select(vec![eval(0, true, [0.5, 0.5, 0.5]), eval(1, true, [0.5, 0.5, 0.5])]);
        assert_eq!(
            equal.chosen,
            Controller::Intention(0),
            "identical rewards: neither dominates, the earlier wins"
        );
        assert!(equal.evals.iter().all(|e| e.on_frontier));
    }

    fn car(index: u32, s: f64, v: f64) -> CarState {
        CarState {
            speed_mps: v,
            ..crate::test_support::car_at(index, s)
        }
    }

    fn ego(s: f64, d: f64, v: f64) -> BicycleState {
        BicycleState {
            x_m: s,
            y_m: d,
            speed_mps: v,
            ..Default::default()
        }
    }

    /// Envelope network 1, 2 m/s, stop-and-go, seed 80000: the probe waits
    /// 0.15 m from the car beside, and at a risk scale of 0.15 a few
    /// millimetres of drift cost it risk, so the nudge won the L1 choice for
    /// 88 of 108 replans beside cars that ignored it. The scale sits below the
    /// probe's clearance: waiting at the probe costs no risk.
    #[test]
    fn waiting_at_the_probe_costs_no_risk_even_drifted_towards_the_car_beside() {
        let p = PlannerParams::default();
        let m = model();
        let probe = p.intentions.iter().find(|i| i.name == "probe").expect("probe");
        let car_side = m.road.target_lane_d_m - crate::test_support::car_at(1, 0.0).width_m / 2.0;
        let clearance = car_side - (probe.lateral_d_m + m.width_m / 2.0);
        assert!(
            (clearance - 0.15).abs() < 1e-9,
            "the bundled probe's clearance: {clearance}"
        );
        assert_eq!(risk_of(&p, clearance - 0.005), 1.0, "5 mm of drift");
        let old = PlannerParams {
            risk_scale_m: 0.15,
            ..p.clone()
        };
        assert!(
            risk_of(&old, clearance - 0.005) < 1.0,
            "the old scale charged the drift"
        );
        assert_eq!(risk_of(&p, 0.0), 0.0);
    }

    #[test]
    fn the_horizon_also_spans_a_distance_at_low_speed() {
        let p = PlannerParams::default();
        let horizon = |v: f64| CellSteps::of(&p, 0.1, v).horizon();
        assert_eq!(horizon(5.0), 20, "10 m at 5 m/s is the 2 s horizon");
        assert_eq!(horizon(10.0), 20, "never shorter than horizon_s");
        assert_eq!(horizon(2.0), 50, "10 m at 2 m/s");
        assert_eq!(horizon(0.5), 100, "at most max_horizon_s");
        assert_eq!(horizon(0.0), 100, "standing: max_horizon_s");
        assert_eq!(
            CellSteps::of(&p, 0.1, 2.0).to_reaction,
            10,
            "the reaction time is not stretched"
        );
    }

    #[test]
    fn success_is_progress_as_a_share_of_what_is_reachable() {
        let p = PlannerParams::default();
        let m = model();
        // The gap's free stretch is [2.4, 17.6]; the ego (7.6–12.4) lies inside it.
        let cars = [car(1, 0.0, 5.0), car(0, 20.0, 5.0)];
        let e = ego(10.0, -1.85 + 0.25 * 3.7, 5.0);
        let world = SimWorld::new(&p, e, &cars);
        let it = Interaction::single(0, 1, AgentIntention::Maintain);
        let run = Stretch {
            min_distance_m: 1.0,
            first_contact: None,
            accel_effort: 0.0,
            steer_effort: 0.0,
            steps: 20,
            binding: 0,
            imposed_mps2: 0.0,
        };
        let success = |reachable: f64| reward(&p, &m, &world, &it, &run, reachable)[1];
        assert!(
            (success(1.0) - 0.25).abs() < 1e-12,
            "the whole lane reachable: plain progress"
        );
        assert!((success(0.5) - 0.5).abs() < 1e-12, "half of what is reachable");
        assert!(
            (success(0.2) - 1.0).abs() < 1e-12,
            "beyond what was thought reachable: 1"
        );
        let touched = Stretch {
            first_contact: Some(3),
            ..run
        };
        assert_eq!(
            reward(&p, &m, &world, &it, &touched, 0.5)[1],
            0.0,
            "contact: no success"
        );
    }

    /// Every component of one cell's reward, computed here by hand.
    #[test]
    fn the_reward_of_a_stretch_by_hand() {
        let p = PlannerParams::default();
        let m = model();
        assert_eq!(
            (
                p.risk_scale_m,
                m.bike.max_accel_mps2,
                m.bike.max_brake_mps2,
                m.bike.max_steer_rad
            ),
            (0.1, 2.0, 6.0, 0.5)
        );
        // Free stretch [2.4, 17.6]; the ego's body [14.0, 18.8] hangs 1.2 m past
        // the leader's rear: 3.6 of its 4.8 m are in the gap. Centre on the marking.
        let cars = [car(1, 0.0, 5.0), car(0, 20.0, 5.0)];
        let world = SimWorld::new(&p, ego(16.4, 0.0, 5.0), &cars);
        let it = Interaction::single(0, 1, AgentIntention::Maintain);
        let run = Stretch {
            min_distance_m: 0.06,
            first_contact: None,
            accel_effort: 20.0,
            steer_effort: 2.0,
            steps: 20,
            binding: 0,
            imposed_mps2: 0.0,
        };
        let [risk, success, comfort] = reward(&p, &m, &world, &it, &run, 1.0);
        assert!((risk - 0.6).abs() < 1e-12, "0.06 m of a 0.1 m scale: {risk}");
        assert!(
            (success - 0.5 * 0.75).abs() < 1e-12,
            "half-way across, 3/4 aligned: {success}"
        );
        // Mean |a| 1 m/s² of the 6 m/s² scale, mean |δ| 0.1 of 0.5 rad, averaged.
        let want = 1.0 - 0.5 * (1.0 / 6.0 + 0.1 / 0.5);
        assert!((comfort - want).abs() < 1e-12, "{comfort} vs {want}");
        // Hanging 1.2 m out behind the follower's front instead: body [1.2, 6.0].
        let behind = SimWorld::new(&p, ego(3.6, 0.0, 5.0), &cars);
        let success = reward(&p, &m, &behind, &it, &run, 1.0)[1];
        assert!(
            (success - 0.5 * 0.75).abs() < 1e-12,
            "3/4 aligned at the back: {success}"
        );
        // On the ego lane's centre nothing is reached, even when nothing is reachable.
        let home = SimWorld::new(&p, ego(16.4, -1.85, 5.0), &cars);
        assert_eq!(reward(&p, &m, &home, &it, &run, 0.0)[1], 0.0);
        // With `b_safe` on, the braking imposed costs risk too: 1 − 2.25 / 9 for 2.25 m/s².
        let considerate = PlannerParams {
            b_safe_mps2: Some(4.0),
            ..p.clone()
        };
        let far = Stretch {
            min_distance_m: 1.0,
            imposed_mps2: 2.25,
            ..run
        };
        assert_eq!(crate::planner::rollout::MAX_DECEL_MPS2, 9.0);
        assert!((reward(&considerate, &m, &world, &it, &far, 1.0)[0] - 0.75).abs() < 1e-12);
        assert_eq!(reward(&p, &m, &world, &it, &far, 1.0)[0], 1.0, "off: no such cost");
        let harsh = Stretch {
            imposed_mps2: 12.0,
            ..far
        };
        assert_eq!(reward(&considerate, &m, &world, &it, &harsh, 1.0)[0], 0.0);
    }

    #[test]
    fn the_horizon_speed_is_the_faster_of_the_ego_and_its_gap() {
        let p = PlannerParams::default();
        let cars = [car(1, 0.0, 5.0), car(0, 20.0, 7.0)];
        let it = Interaction::single(0, 1, AgentIntention::Maintain);
        let slow = SimWorld::new(&p, ego(10.0, -1.85, 3.0), &cars);
        assert_eq!(reference_speed_mps(&slow, &it), 6.0);
        let fast = SimWorld::new(&p, ego(10.0, -1.85, 8.0), &cars);
        assert_eq!(reference_speed_mps(&fast, &it), 8.0);
    }

    #[test]
    fn what_is_reachable_depends_on_the_distance_driven_not_the_speed() {
        let p = PlannerParams::default();
        let m = model();
        let cars = [car(1, 0.0, 5.0), car(0, 60.0, 5.0)];
        let reach = |v: f64, steps: usize| {
            let mut slow_cars = cars;
            for c in &mut slow_cars {
                c.speed_mps = v;
            }
            let world = SimWorld::new(&p, ego(30.0, -1.85, v), &slow_cars);
            let it = Interaction::single(0, 1, AgentIntention::Maintain);
            reachable_progress(&p, &m, &world, &it, steps, 0.1)
        };
        let (fast, slow_same_time, slow_same_distance) = (reach(5.0, 20), reach(1.0, 20), reach(1.0, 100));
        assert!(
            slow_same_time < 0.5 * fast,
            "2 s at 1 m/s reaches less: {slow_same_time} vs {fast}"
        );
        assert!(
            (slow_same_distance - fast).abs() < 0.15,
            "the same 10 m reach about as far: {slow_same_distance} vs {fast}"
        );
        assert!(fast > 0.3 && fast <= 1.0, "{fast}");
    }

    /// The paper's figure: the ego is already probing right behind the gap's
    /// leader; the follower's front still overlaps the ego's rear by 0.3 m.
    /// Committing pays most if the follower brakes, and hits it if it does not.
    #[test]
    fn an_aggressive_intention_that_needs_the_other_to_brake_is_pruned() {
        let p = PlannerParams::default();
        let m = model();
        let leader_rear = 40.0;
        let cars = [car(2, leader_rear - 4.8 - 2.4, 5.0), car(1, leader_rear + 2.4, 5.0)];
        let e = ego(leader_rear - 0.3 - 2.4, -0.6, 5.0);
        let world = SimWorld::new(&p, e, &cars);
        let g = play_every_cell(&p, &m, &world, [0.5, 0.5, 0.0]);
        let commit = g
            .evals
            .iter()
            .position(|e| p.intentions[index_of(e)].name == "commit")
            .expect("commit");
        let c = &g.evals[commit];
        let yield_cell = |e: &IntentionEval| {
            e.cells
                .iter()
                .find(|c| c.response == AgentIntention::Yield)
                .cloned()
                .expect("cell")
        };
        let maintain_cell = |e: &IntentionEval| {
            e.cells
                .iter()
                .find(|c| c.response == AgentIntention::Maintain)
                .cloned()
                .expect("cell")
        };
        assert!(yield_cell(c).safe, "safe if the follower brakes");
        assert!(!maintain_cell(c).safe, "collides if it does not");
        for (i, other) in g.evals.iter().enumerate() {
            if i != commit {
                assert!(
                    yield_cell(c).reward[1] > yield_cell(other).reward[1],
                    "commit pays most if it brakes"
                );
            }
        }
        assert!(!c.admissible, "pruned");
        assert_ne!(g.chosen, Controller::Intention(commit));
        assert!(
            matches!(g.chosen, Controller::Intention(_)),
            "a cautious intention remains"
        );
    }

    /// The expected reward weighs each cell by its response's probability, and
    /// an unsafe cell prunes its intention unless its response is less likely
    /// than `min_intention_probability` (the paper's figure again).
    #[test]
    fn expectation_and_pruning_follow_the_response_probabilities() {
        let p = PlannerParams::default();
        let m = model();
        let leader_rear = 40.0;
        let cars = [car(2, leader_rear - 4.8 - 2.4, 5.0), car(1, leader_rear + 2.4, 5.0)];
        let world = SimWorld::new(&p, ego(leader_rear - 0.3 - 2.4, -0.6, 5.0), &cars);
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let g = play_every_cell(&p, &m, &world, [0.3, 0.7, 0.0]);
        for e in &g.evals {
            let [ma, yi] = [AgentIntention::Maintain, AgentIntention::Yield].map(|r| {
                e.cells
                    .iter()
                    .find(|c| c.response == r)
                    .map(|c| c.reward)
                    .expect("cell")
            });
            for k in 0..3 {
                let want = 0.3 * ma[k] + 0.7 * yi[k];
                assert!((e.expected[k] - want).abs() < 1e-12, "{k}: {} vs {want}", e.expected[k]);
            }
        }
        let min = p.min_intention_probability;
        let at = play(&p, &m, &world, 0, 1, [min, 1.0 - min, 0.0], 0.1);
        assert!(!at.evals[commit].admissible, "a response exactly that likely counts");
        let every = play_every_cell(&p, &m, &world, [min, 1.0 - min, 0.0]);
        assert!(!every.evals[commit].admissible, "so it does when every cell is played");
        let below = play(&p, &m, &world, 0, 1, [0.8 * min, 1.0 - 0.8 * min, 0.0], 0.1);
        assert!(below.evals[commit].admissible, "a less likely one does not");
    }

    /// The game between the first two cars of `world` with every cell played
    /// (none ruled out early: [`Shortcuts::decided`] off).
    fn play_every_cell(p: &PlannerParams, m: &EgoModel, world: &SimWorld, probabilities: [f64; 3]) -> GameResult {
        let shortcuts = Shortcuts {
            decided: false,
            ..Shortcuts::ALL
        };
        play_with(p, m, world, (0, 1), probabilities, 0.1, shortcuts)
    }

    fn index_of(e: &IntentionEval) -> usize {
        match e.controller {
            Controller::Intention(i) => i,
            Controller::Fallback => usize::MAX,
        }
    }

    #[test]
    fn every_shortcut_gives_exactly_the_plain_results() {
        let m = model();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let mut ruled_out = 0;
        for k in 0..200 {
            let p = PlannerParams {
                b_safe_mps2: (k % 2 == 1).then_some(4.0),
                ..PlannerParams::default()
            };
            let mut s = 0.0;
            let mut cars = Vec::new();
            for i in 0..8u32 {
                cars.push(car(10 - i, s, rng.random_range(2.0..7.0)));
                s += 4.8 + rng.random_range(1.0..10.0);
            }
            let e = ego(
                rng.random_range(5.0..s - 5.0),
                rng.random_range(-1.85..0.5),
                rng.random_range(1.0..7.0),
            );
            let world = SimWorld::new(&p, e, &cars);
            let f = rng.random_range(0..7);
            let probs = [
                [0.4, 0.6, 0.0],
                [0.8, 0.2, 0.0],
                [0.99, 0.01, 0.0],
                [0.3, 0.3, 0.4],
                [0.9, 0.04, 0.06],
            ][k % 5];
            let live = play_with(&p, &m, &world, (f, f + 1), probs, 0.1, Shortcuts::NONE);
            for bits in 1..8 {
                let shortcuts = Shortcuts {
                    tape: bits & 1 != 0,
                    shared_response: bits & 2 != 0,
                    decided: bits & 4 != 0,
                };
                let fast = play_with(&p, &m, &world, (f, f + 1), probs, 0.1, shortcuts);
                assert_eq!(fast.chosen, live.chosen, "{shortcuts:?}");
                for (a, b) in fast.evals.iter().zip(&live.evals) {
                    if a.is_ruled_out() {
                        assert!(!b.admissible && !a.admissible, "{shortcuts:?}: {b:?}");
                        assert_eq!(a.cells[..], b.cells[..a.cells.len()], "{shortcuts:?}");
                        ruled_out += 1;
                    } else {
                        assert_eq!(a, b, "{shortcuts:?}");
                    }
                }
            }
        }
        assert!(ruled_out > 0, "some intention was ruled out by its Maintain cell");
    }

    #[test]
    fn the_arrival_types_cell_is_played_only_when_it_is_likely() {
        let p = PlannerParams::default();
        let m = model();
        // The agent just behind the ego, which is level with it and as fast.
        let cars = [car(2, 40.0, 5.0), car(1, 52.0, 5.0)];
        let world = SimWorld::new(&p, ego(46.5, -0.6, 5.0), &cars);
        let responses = |g: &GameResult| -> Vec<AgentIntention> {
            let all: Vec<_> = g.evals.iter().filter(|e| !e.is_ruled_out()).collect();
            all[0].cells.iter().map(|c| c.response).collect()
        };
        let paper = play(&p, &m, &world, 0, 1, [0.5, 0.5, 0.0], 0.1);
        assert_eq!(responses(&paper), [AgentIntention::Maintain, AgentIntention::Yield]);
        let typed = play(&p, &m, &world, 0, 1, [0.4, 0.3, 0.3], 0.1);
        assert_eq!(
            responses(&typed),
            [
                AgentIntention::Maintain,
                AgentIntention::Yield,
                AgentIntention::YieldIfFirst
            ]
        );
        for e in typed.evals.iter().filter(|e| !e.is_ruled_out()) {
            let total: f64 = e.cells.iter().map(|c| c.probability).sum();
            assert!((total - 1.0).abs() < 1e-12, "{total}");
        }
    }

    #[test]
    fn nothing_admissible_means_the_fallback() {
        let p = PlannerParams::default();
        let m = model();
        // Half in the target lane with a fast follower right behind: whatever the
        // ego does, a follower closing at 7 m/s hits it within a second, even
        // braking for it as a car with the ego in its path is predicted to.
        let cars = [car(2, 10.0, 12.0), car(1, 24.0, 5.0)];
        let e = ego(17.0, 0.4, 5.0);
        let world = SimWorld::new(&p, e, &cars);
        let g = play(&p, &m, &world, 0, 1, [0.9, 0.1, 0.0], 0.1);
        assert!(g.evals.iter().all(|e| !e.admissible));
        assert_eq!(g.chosen, Controller::Fallback);
    }

    #[test]
    fn the_chosen_intention_is_never_dominated() {
        let p = PlannerParams::default();
        let m = model();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
        let mut chosen_intentions = 0;
        for _ in 0..200 {
            let mut s = 0.0;
            let mut cars = Vec::new();
            for i in 0..6u32 {
                cars.push(car(10 - i, s, rng.random_range(3.0..7.0)));
                s += 4.8 + rng.random_range(1.5..12.0);
            }
            let e = ego(
                rng.random_range(5.0..s - 5.0),
                rng.random_range(-1.85..0.0),
                rng.random_range(2.0..7.0),
            );
            let world = SimWorld::new(&p, e, &cars);
            let f = rng.random_range(0..5);
            let py = rng.random_range(0.0..1.0);
            let g = play(&p, &m, &world, f, f + 1, [1.0 - py, py, 0.0], 0.1);
            let Controller::Intention(c) = g.chosen else {
                assert!(g.evals.iter().all(|e| !e.admissible));
                continue;
            };
            chosen_intentions += 1;
            let chosen = &g.evals[c];
            assert!(chosen.admissible && chosen.on_frontier);
            for other in g.evals.iter().filter(|o| o.admissible) {
                let dominates = other.expected.iter().zip(chosen.expected).all(|(o, c)| *o >= c)
                    && other.expected != chosen.expected;
                assert!(
                    !dominates,
                    "chosen {:?} dominated by {:?}",
                    chosen.expected, other.expected
                );
                if other.on_frontier {
                    assert!(chosen.l1 >= other.l1 - 1e-12);
                }
            }
        }
        assert!(
            chosen_intentions > 100,
            "most random worlds have an admissible intention"
        );
    }

    /// MOBIL's safety criterion: the follower 7.5 m behind the ego's rear
    /// bumper at the ego's speed, headway fitted to its 27 m gap (3 s, the
    /// cap): committing into its path makes its IDM brake about 6 m/s² for the
    /// ego if it maintains. Contact-free, so the paper's planner keeps it;
    /// with `b_safe_mps2` = 4 it is pruned, and 1.5 m further back (under
    /// 4 m/s²) it is kept again.
    #[test]
    fn an_intention_that_would_force_6_mps2_on_the_follower_is_pruned_only_with_b_safe() {
        let m = model();
        let commit_with = |b_safe: Option<f64>, g: f64| {
            let p = PlannerParams {
                b_safe_mps2: b_safe,
                ..PlannerParams::default()
            };
            let cars = [
                car(1, 100.0 - 2.4 - g - 2.4, 5.0),
                car(2, 100.0 + 2.4 + 2.0 * g + 2.4, 5.0),
            ];
            let world = SimWorld::new(&p, ego(100.0, -0.6, 5.0), &cars);
            let g = play(&p, &m, &world, 0, 1, [1.0, 0.0, 0.0], 0.1);
            let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
            g.evals[commit].clone()
        };
        let off = commit_with(None, 7.5);
        assert!(off.admissible, "contact-free: the paper's planner keeps it");
        assert!(
            off.cells.iter().all(|c| c.imposed_mps2 == 0.0),
            "off: nothing is measured"
        );
        let on = commit_with(Some(4.0), 7.5);
        assert!(!on.admissible, "b_safe 4 prunes it");
        let maintain = on
            .cells
            .iter()
            .find(|c| c.response == AgentIntention::Maintain)
            .expect("cell");
        assert!(
            (5.0..7.0).contains(&maintain.imposed_mps2) && !maintain.safe,
            "about 6 m/s² imposed: {maintain:?}"
        );
        let further = commit_with(Some(4.0), 9.0);
        assert!(further.admissible, "under 4 m/s² further back: kept");
        assert!(further.cells.iter().all(|c| c.imposed_mps2 <= 4.0));
    }

    #[test]
    fn a_braking_already_imposed_at_the_replan_raises_the_limit_to_it() {
        // The ego's body already 0.2 m into the path of a car 1 m behind it:
        // every intention imposes what is imposed now; the limit is that, not
        // 4 m/s² (which nothing could meet), so an intention that makes it no
        // worse stays admissible.
        let m = model();
        let p = PlannerParams {
            b_safe_mps2: Some(4.0),
            ..PlannerParams::default()
        };
        let cars = [car(1, 100.0 - 2.4 - 1.0 - 2.4, 5.0), car(2, 130.0, 5.0)];
        let world = SimWorld::new(&p, ego(100.0, 0.15, 5.0), &cars);
        let base = Interaction::single(0, 1, AgentIntention::Maintain);
        let limit = braking_limit_mps2(&p, &m, &world, &base, 0.1).expect("on");
        assert!(limit > 8.0, "IDM behind an ego 1 m ahead brakes at the cap: {limit}");
        let mut scratch = Vec::new();
        let now = accelerations(&p, &world, &m, &base, (world.cars.len(), 0, 0.1), &mut scratch).imposed_mps2;
        assert_eq!(
            limit,
            now + IMPOSED_TOLERANCE_MPS2,
            "what is imposed now and a little more"
        );
        let off = PlannerParams::default();
        assert_eq!(braking_limit_mps2(&off, &m, &world, &base, 0.1), None);
    }
}
