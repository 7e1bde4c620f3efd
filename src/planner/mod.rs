//! The game-tree planner (PLANNER.md §4), pure Rust, as an [`EgoPolicy`].
//!
//! Every replan (1 s): update the yield beliefs from what the car beside the
//! ego did since the last one; list the gaps and their merge probabilities; search the gap tree
//! to the configured depth for the target gap; predict its follower's two
//! intentions; play the matrix game of ego intentions against them with safety
//! pruning; drive the chosen intention's controller until the next replan.

#[cfg(test)]
mod admissibility_check;
pub mod belief;
pub mod decisions;
pub mod game;
pub mod gaps;
pub mod intentions;
pub mod joint;
pub mod limits;
pub mod open_road;
pub mod params;
pub mod prediction;
pub mod response_types;
pub mod rollout;
pub mod tree;

use crate::geom::contact::{in_path, reach_d_m};
use crate::policy::{EgoPolicy, PolicyStatus};
use crate::vehicle::bicycle::{BicycleInput, BicycleParams, BicycleState};
use crate::world::{CarId, CarState, WorldView};
use belief::{observe, AgentNow, AgentSnapshot, Beliefs};
use decisions::DecisionSink;
use game::GameResult;
use intentions::{command_limited, Controller, EgoModel, GapTrack};
use limits::Limit;
use params::{InteractionMode, PlannerParams};
use prediction::response_probabilities;
use response_types::{arrives_first, ResponseTypeParams, TypePosteriors};
use rollout::{Interaction, SimWorld};
use tree::TreeInput;

/// What the planner is doing between replans.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Plan {
    controller: Controller,
    /// (follower, leader) of the target gap.
    gap: Option<(CarId, CarId)>,
}

/// The result of one replan, before logging.
#[derive(Debug, Clone)]
pub struct Replan {
    /// Time of the replan, s.
    pub time_s: f64,
    /// Ego centre `s` then, m.
    pub ego_s_m: f64,
    /// The gaps, the tree's root values and `p_i`, and the target (None: no gap).
    pub tree: Option<(Vec<gaps::Gap>, tree::TreeResult)>,
    /// Interactive agent, its yield belief and `[P(Maintain), P(Yield),
    /// P(YieldIfFirst)]`.
    pub agent: Option<(CarId, f64, [f64; 3])>,
    /// The agent's posterior over (offset, arrival order, ignores) (None:
    /// response types off, or no agent).
    pub agent_types: Option<[f64; 3]>,
    /// The matrix game (None without a gap).
    pub game: Option<GameResult>,
    /// What is driven now.
    pub chosen: Controller,
    /// The limit that bound the acceleration commanded at the replan (None:
    /// the replan was made outside `act`, by a bench or a test).
    pub binding: Option<Limit>,
}

/// The game-tree planner.
pub struct GameTreePlanner {
    params: PlannerParams,
    depth: u32,
    bike: BicycleParams,
    step_s: f64,
    beliefs: Beliefs,
    types: TypePosteriors,
    plan: Plan,
    steps: u64,
    replan_every: u64,
    last_probed: Option<AgentSnapshot>,
    sink: Box<dyn DecisionSink>,
    /// The limit that bound the last command.
    binding: Limit,
}

impl GameTreePlanner {
    /// A planner searching to `depth` for an ego with bicycle limits `bike`,
    /// stepping every `step_s` seconds, logging decisions into `sink`.
    pub fn new(
        params: PlannerParams,
        depth: u32,
        bike: BicycleParams,
        step_s: f64,
        sink: Box<dyn DecisionSink>,
    ) -> Self {
        let replan_every = ((params.replan_period_s / step_s).round() as u64).max(1);
        let params = PlannerParams {
            intentions: params.played_intentions(),
            ..params
        };
        Self {
            params,
            depth: depth.max(1),
            bike,
            step_s,
            beliefs: Beliefs::default(),
            types: TypePosteriors::default(),
            plan: Plan {
                controller: Controller::Intention(0),
                gap: None,
            },
            steps: 0,
            replan_every,
            last_probed: None,
            sink,
            binding: Limit::Nominal,
        }
    }

    /// Current yield belief of car `index`.
    pub fn belief(&self, car: CarId) -> f64 {
        self.beliefs.get(&self.params, car)
    }

    fn model(&self, view: &WorldView) -> EgoModel {
        EgoModel {
            bike: self.bike,
            length_m: view.ego_length_m,
            width_m: view.ego_width_m,
            road: view.road,
        }
    }

    /// Observes the response of the car the ego was beside at the last
    /// decision ([`probed_car`]), only when the ego is still between it and its
    /// leader: a car further away cannot be responding to the ego, and its gap
    /// changes are the traffic's own.
    fn update_beliefs(&mut self, cars: &[CarState], ego_s_m: f64, ego_d_m: f64, ego_length_m: f64) {
        let Some(before) = self.last_probed.take() else {
            return;
        };
        let Some(i) = cars.iter().position(|c| c.id == before.id) else {
            return;
        };
        let Some(leader) = cars.get(i + 1) else {
            return;
        };
        if !aligned(&cars[i], leader, ego_s_m) {
            return;
        }
        let gap_now = gaps::length_between(&cars[i], leader);
        let now = AgentNow {
            gap_m: gap_now,
            accel_mps2: cars[i].accel_mps2,
            leader_accel_mps2: leader.accel_mps2,
        };
        let o = observe(&self.params, &before, now, ego_d_m, ego_length_m);
        self.beliefs.update(&self.params, before.id, o);
    }

    /// Car `car`'s posterior over (offset, arrival order, ignores); None
    /// with response types off.
    pub fn types_of(&self, car: CarId) -> Option<[f64; 3]> {
        self.params.response_types.as_ref().map(|rt| self.types.get(rt, car))
    }

    /// The response probabilities of the car at `i` of `view.cars`
    /// ([`response_probabilities`]).
    fn responses_of(&self, view: &WorldView, i: usize) -> [f64; 3] {
        let c = &view.cars[i];
        response_probabilities(
            &self.params,
            c.accel_mps2,
            self.beliefs.get(&self.params, c.id),
            self.types_of(c.id),
        )
    }

    /// One replan on `view` (also used by benches and tests).
    pub fn replan(&mut self, view: &WorldView) -> Replan {
        self.update_beliefs(view.cars, view.ego.s_m, view.ego.d_m, view.ego_length_m);
        // The traffic's closest follower serves the observation of the probed
        // car (response types) and the predicted world's headway cap.
        let closest = (self.params.response_types.is_some() || self.params.caps_headway())
            .then(|| response_types::closest_following_idm(&self.params, view.cars));
        if let (Some(rt), Some(own)) = (&self.params.response_types, &closest) {
            self.types.observe(&self.params, rt, view, own);
        }
        let ego = bicycle_state(view);
        let gap_list = gaps::gaps(view.cars);
        let gap_list = &gap_list[..gap_list.len().min(tree::MAX_GAPS)];
        let (length, margin) = (view.ego_length_m, self.params.robustness.slot_margin_m);
        let offsets: Vec<f64> = gap_list
            .iter()
            .map(|g| g.aim_s_m(ego.x_m, length, margin) - ego.x_m)
            .collect();
        let Some(mut result) = tree::search(&self.tree_input(view, gap_list), &self.params, self.depth, &offsets)
        else {
            self.plan = Plan {
                controller: Controller::Intention(0),
                gap: None,
            };
            return Replan {
                time_s: view.time_s,
                ego_s_m: ego.x_m,
                tree: None,
                agent: None,
                agent_types: None,
                game: None,
                chosen: self.plan.controller,
                binding: None,
            };
        };
        if let Some(kept) = self.kept_target(gap_list, &result) {
            result.target = kept;
        }
        if let Some(inside) = gap_containing_ego(view) {
            result.target = inside.min(gap_list.len() - 1);
        }
        let cap = closest.filter(|_| self.params.caps_headway());
        let world = self.sim_world(view, cap.map(|idm| idm.time_headway_s));
        let (chosen_gap, game) = self.play(view, &world, result.target, &offsets);
        result.target = chosen_gap;
        let target = gap_list[chosen_gap];
        let agent = view.cars[chosen_gap];
        let belief = self.beliefs.get(&self.params, agent.id);
        let probabilities = self.responses_of(view, chosen_gap);
        self.plan = Plan {
            controller: game.chosen,
            gap: Some((target.follower, target.leader)),
        };
        self.last_probed = probed_car(view);
        Replan {
            time_s: view.time_s,
            ego_s_m: ego.x_m,
            tree: Some((gap_list.to_vec(), result)),
            agent: Some((agent.id, belief, probabilities)),
            agent_types: self.types_of(agent.id),
            game: Some(game),
            chosen: self.plan.controller,
            binding: None,
        }
    }

    /// With response types on, the previous replan's target gap where the
    /// tree values it within `keep_target_margin` of the best and its chance
    /// is at least `keep_target_min_chance` of the best's ([`kept_gap`]).
    fn kept_target(&self, gap_list: &[gaps::Gap], result: &tree::TreeResult) -> Option<usize> {
        let rt = self.params.response_types.as_ref()?;
        kept_gap(
            (rt.keep_target_margin, rt.keep_target_min_chance),
            self.plan.gap?,
            gap_list,
            result,
        )
    }

    /// The gap tree's input: each gap's base merge probability and `P(m|d)`
    /// from the ego (row 0) and from every gap (rows 1..).
    fn tree_input(&self, view: &WorldView, gap_list: &[gaps::Gap]) -> TreeInput {
        let p = &self.params;
        let (ego_s, length, margin) = (view.ego.s_m, view.ego_length_m, p.robustness.slot_margin_m);
        let base = gap_list
            .iter()
            .map(|g| match &p.response_types {
                None => self.beliefs.get(p, g.follower) * gaps::p_gap(p, g.length_m, view.ego_length_m) / p.merge_prior,
                Some(rt) => self.typed_base(view, rt, g),
            })
            .collect();
        let mut dist = Vec::with_capacity(gap_list.len() + 1);
        dist.push(
            gap_list
                .iter()
                .map(|g| gaps::p_distance(p, g.aim_s_m(ego_s, length, margin), ego_s))
                .collect(),
        );
        for r in gap_list {
            dist.push(
                gap_list
                    .iter()
                    .map(|g| gaps::p_distance(p, g.aim_s_m(r.centre_s_m, length, margin), r.centre_s_m))
                    .collect(),
            );
        }
        TreeInput { base, dist }
    }

    /// A gap's `P(m|y) · P(m|g) / P(m)` mixed over its follower's response
    /// types: the offset type's yield belief on the gap as it is; the arrival
    /// type's yield belief when the ego could get to the merge point before
    /// the follower ([`response_types::gap_winnable`]) — on the gap the ego's centre is in, the gap such a yield
    /// opens behind it (at least its length and a slot margin at each end),
    /// on another the gap as it is; the ignoring type's none.
    fn typed_base(&self, view: &WorldView, rt: &ResponseTypeParams, g: &gaps::Gap) -> f64 {
        let p = &self.params;
        let [offset, arrival, _] = self.types.get(rt, g.follower);
        let (ego, length) = (&view.ego, view.ego_length_m);
        let (follower, leader) = (&view.cars[g.index], &view.cars[g.index + 1]);
        let top = view.road.speed_limit_mps.min(self.bike.max_speed_mps);
        let first = response_types::gap_winnable(rt, view, (follower, leader), p.robustness.slot_margin_m, top);
        let paper = offset * self.beliefs.get(p, g.follower) * gaps::p_gap(p, g.length_m, length);
        let by_arrival = if first {
            // Its yield opens the gap the ego's centre is in; another gap it
            // would have to reach as it is.
            let opened = if aligned(follower, leader, ego.s_m) {
                g.length_m.max(length + 2.0 * p.robustness.slot_margin_m)
            } else {
                g.length_m
            };
            arrival * self.beliefs.get(p, g.follower) * gaps::p_gap(p, opened, length)
        } else {
            0.0
        };
        (paper + by_arrival) / p.merge_prior
    }

    /// The matrix game(s) of the interaction mode, for the tree's target gap
    /// `target`: the gap played and its result.
    fn play(&self, view: &WorldView, world: &SimWorld, target: usize, offsets: &[f64]) -> (usize, GameResult) {
        let p = &self.params;
        let model = self.model(view);
        let single = |g: usize| game::play(p, &model, world, g, g + 1, self.responses_of(view, g), self.step_s);
        match p.ablation.interaction {
            InteractionMode::Single => (target, single(target)),
            InteractionMode::AllGaps => best_of_all_gaps(offsets, single).unwrap_or_else(|| (target, single(target))),
            InteractionMode::Joint => {
                let probabilities: Vec<[f64; 2]> =
                    (0..view.cars.len()).map(|i| self.joint_responses(view, i)).collect();
                let (game, _) = joint::play(p, &model, world, (target, target + 1), &probabilities, self.step_s);
                (target, game)
            }
        }
    }

    /// `[P(Maintain), P(Yield)]` of the car at `i` for the joint game, which
    /// plays two responses per car: the arrival type's share yields if the
    /// ego gets to the merge point first now, else maintains.
    fn joint_responses(&self, view: &WorldView, i: usize) -> [f64; 2] {
        let [m, y, f] = self.responses_of(view, i);
        if f == 0.0 {
            return [m, y];
        }
        let c = &view.cars[i];
        if arrives_first(
            view.road.ego_lane_end_s_m,
            (view.ego.s_m, response_types::along_road_mps(&view.ego)),
            (c.s_m, c.speed_mps),
        ) {
            [m, y + f]
        } else {
            [m + f, y]
        }
    }

    /// The predicted world of `view`, no car in it keeping a longer time
    /// headway than `headway_cap_s` (s; where the prediction caps headways,
    /// `PlannerParams::caps_headway`, the headway of the traffic's closest
    /// follower, `response_types::closest_following_idm`).
    fn sim_world(&self, view: &WorldView, headway_cap_s: Option<f64>) -> SimWorld {
        let p = &self.params;
        match headway_cap_s {
            None => SimWorld::new(p, bicycle_state(view), view.cars),
            Some(cap) => SimWorld::with_headway_cap(p, bicycle_state(view), view.cars, cap),
        }
    }

    /// The predicted world's headway cap for `view` (see [`Self::sim_world`]), s.
    fn headway_cap_s(&self, view: &WorldView) -> Option<f64> {
        let p = &self.params;
        p.caps_headway()
            .then(|| response_types::closest_following_idm(p, view.cars).time_headway_s)
    }

    /// The live track of the planned gap in `view`, if both its cars are still seen.
    fn live_gap(&self, view: &WorldView) -> Option<(GapTrack, usize)> {
        let (f, l) = self.plan.gap?;
        let fi = view.cars.iter().position(|c| c.id == f)?;
        let li = view.cars.iter().position(|c| c.id == l)?;
        Some((
            GapTrack::between(&view.cars[fi], &view.cars[li]).with_car_ahead_of(view.ego.s_m, view.cars),
            fi,
        ))
    }

    /// Between replans: would the current intention make contact within the
    /// time-to-reaction if the agent kept its lane? Then fall back now.
    fn monitor(&mut self, view: &WorldView) {
        let Controller::Intention(_) = self.plan.controller else {
            return;
        };
        let Some((_, fi)) = self.live_gap(view) else {
            return;
        };
        if fi + 1 >= view.cars.len() {
            return;
        }
        let p = &self.params;
        let mut world = self.sim_world(view, self.headway_cap_s(view));
        let it = Interaction::single(fi, fi + 1, prediction::AgentIntention::Maintain);
        let steps = (p.time_to_reaction_s / self.step_s).round() as usize;
        let mut scratch = Vec::new();
        let spec = rollout::RunSpec {
            controller: self.plan.controller,
            interaction: it,
            steps,
            dt_s: self.step_s,
            tape: None,
            start_step: 0,
        };
        let run = rollout::simulate(p, &self.model(view), &mut world, &spec, &mut scratch);
        if run.first_contact.is_some() {
            self.plan.controller = Controller::Fallback;
        }
    }
}

/// No gap selection: every gap's matrix game (`play` of the gap), the best
/// choice overall — the largest L1; ties to the tree's order of preference, then
/// the nearer gap (`offsets`: gap centres relative to the ego, m). `None` when
/// there is no gap.
fn best_of_all_gaps(offsets: &[f64], play: impl Fn(usize) -> GameResult) -> Option<(usize, GameResult)> {
    let score = |gm: &GameResult| match gm.chosen {
        Controller::Intention(i) => Some(gm.evals[i].l1),
        Controller::Fallback => None,
    };
    let mut best: Option<(usize, GameResult)> = None;
    for g in 0..offsets.len() {
        let game = play(g);
        let better = match &best {
            None => true,
            Some((bg, bgame)) => match (score(&game), score(bgame)) {
                (Some(a), Some(b)) => {
                    a > b + 1e-12 || ((a - b).abs() <= 1e-12 && offsets[g].abs() < offsets[*bg].abs())
                }
                (Some(_), None) => true,
                _ => false,
            },
        };
        if better {
            best = Some((g, game));
        }
    }
    best
}

/// The index in `gap_list` of the gap `previous` (follower, leader) if its
/// tree value is positive and within `margin` (a share) of the best's
/// (`result.values`), and its own chance of success from the ego
/// (`result.p_root`) is positive and at least `min_chance` times the best's:
/// two gaps of about equal worth on either side of the ego are then not chased
/// in turn, replan after replan, and a gap whose follower has refused is let
/// go however much its back-ups are worth. `None` with `margin` = 0 (the
/// paper's argmax every replan) or the gap gone.
fn kept_gap(
    (margin, min_chance): (f64, f64),
    previous: (CarId, CarId),
    gap_list: &[gaps::Gap],
    result: &tree::TreeResult,
) -> Option<usize> {
    if margin <= 0.0 {
        return None;
    }
    let kept = gap_list.iter().position(|g| (g.follower, g.leader) == previous)?;
    let (value, best_value) = (result.values[kept], result.values[result.target]);
    let (chance, best_chance) = (result.p_root[kept], result.p_root[result.target]);
    let worth_it = value > 0.0 && value * (1.0 + margin) >= best_value;
    let still_open = chance > 0.0 && chance >= min_chance * best_chance;
    (worth_it && still_open).then_some(kept)
}

/// Once the ego's centre is over the marking, or its body is in the path of
/// the target-lane cars behind or ahead of it (its nose between them: neither
/// can pass it), it is in a gap: the gap between those cars (their index in
/// `view.cars`), the only sensible target from there.
fn gap_containing_ego(view: &WorldView) -> Option<usize> {
    let i = gap_beside_ego(view)?;
    let e = &view.ego;
    let reach = reach_d_m(e.d_m, e.heading_rad, view.ego_length_m, view.ego_width_m);
    let in_their_path = view.cars[i..=i + 1].iter().any(|c| in_path(reach, c.d_m, c.width_m));
    (e.d_m > 0.0 || in_their_path).then_some(i)
}

/// The gap the ego's centre is alongside, whichever lane it is in: the index in
/// `view.cars` of its follower (its leader is the next car). None when the ego
/// is not between two cars.
fn gap_beside_ego(view: &WorldView) -> Option<usize> {
    let ahead = view.cars.iter().position(|c| c.s_m >= view.ego.s_m)?;
    ahead.checked_sub(1)
}

/// The car the ego is probing: the target-lane car its centre is alongside
/// the gap ahead of — between that car and its leader — whatever gap the tree
/// chose. Its response is what the ego's lateral offset tests; when the ego is
/// in its target gap, it is the interactive agent. None when the ego is not
/// between two cars.
fn probed_car(view: &WorldView) -> Option<AgentSnapshot> {
    let i = gap_beside_ego(view)?;
    let (follower, leader) = (&view.cars[i], &view.cars[i + 1]);
    Some(AgentSnapshot {
        id: follower.id,
        ego_d_m: view.ego.d_m,
        gap_m: gaps::length_between(follower, leader),
    })
}

/// The ego's centre at `ego_s_m` is between `follower` and its `leader`.
fn aligned(follower: &CarState, leader: &CarState, ego_s_m: f64) -> bool {
    follower.s_m < ego_s_m && ego_s_m <= leader.s_m
}

/// The ego of `view` as a bicycle state in road coordinates.
fn bicycle_state(view: &WorldView) -> BicycleState {
    BicycleState {
        x_m: view.ego.s_m,
        y_m: view.ego.d_m,
        heading_rad: view.ego.heading_rad,
        speed_mps: view.ego.speed_mps,
        steer_rad: view.ego.steer_rad,
    }
}

impl EgoPolicy for GameTreePlanner {
    fn falling_back(&self) -> bool {
        self.plan.controller == Controller::Fallback
    }

    fn status(&self) -> Option<PolicyStatus> {
        let intention = match self.plan.controller {
            Controller::Intention(i) => self.params.intentions[i].name.clone(),
            Controller::Fallback => "fallback".to_string(),
        };
        Some(PolicyStatus {
            intention,
            target: self.plan.gap,
        })
    }

    fn replanned(&self) -> bool {
        // `act` counts its step after deciding: the last one replanned when it
        // was a multiple of the replan period.
        self.steps > 0 && (self.steps - 1) % self.replan_every == 0
    }

    fn act(&mut self, view: &WorldView) -> BicycleInput {
        let cars = open_road::with_open_road(&self.params, view);
        let view = &WorldView { cars: &cars, ..*view };
        let replan = if self.steps % self.replan_every == 0 {
            Some(self.replan(view))
        } else {
            if self.params.ablation.monitor {
                self.monitor(view);
            }
            None
        };
        self.steps += 1;
        let gap = self.live_gap(view).map(|(g, _)| g);
        let controller = if gap.is_none() && self.plan.gap.is_some() {
            Controller::Fallback
        } else {
            self.plan.controller
        };
        let cmd = command_limited(&self.params, &self.model(view), controller, &bicycle_state(view), gap);
        self.binding = cmd.binding;
        if let Some(mut replan) = replan {
            replan.binding = Some(cmd.binding);
            self.sink.record(&self.params, &replan);
        }
        cmd.input
    }

    fn binding_limit(&self) -> Option<&'static str> {
        Some(self.binding.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::EgoState;

    fn car(index: u32, s: f64, accel: f64) -> CarState {
        CarState {
            accel_mps2: accel,
            ..crate::test_support::car_at(index, s)
        }
    }

    fn view(cars: &[CarState], t: f64) -> WorldView<'_> {
        WorldView {
            time_s: t,
            ego: EgoState {
                s_m: 50.0,
                d_m: -0.5,
                speed_mps: 5.0,
                ..Default::default()
            },
            ego_length_m: 4.8,
            ego_width_m: 1.9,
            cars,
            road: crate::test_support::road(),
        }
    }

    #[test]
    fn the_previous_target_is_kept_only_within_the_margin_and_only_while_it_exists() {
        let gap = |index: usize, follower: u32| gaps::Gap {
            index,
            follower: CarId(follower),
            leader: CarId(follower + 1),
            length_m: 2.4,
            centre_s_m: 10.0 * index as f64,
        };
        let list = [gap(0, 1), gap(1, 2), gap(2, 3)];
        let previous = (CarId(2), CarId(3));
        let result = |values: [f64; 3], p_root: [f64; 3]| tree::TreeResult {
            target: 0,
            values: values.to_vec(),
            p_root: p_root.to_vec(),
        };
        let even = result([0.30, 0.25, 0.10], [0.30, 0.25, 0.10]);
        assert_eq!(
            kept_gap((0.5, 0.25), previous, &list, &even),
            Some(1),
            "0.25 · 1.5 ≥ 0.30"
        );
        assert_eq!(kept_gap((0.1, 0.25), previous, &list, &even), None, "0.25 · 1.1 < 0.30");
        assert_eq!(kept_gap((0.0, 0.25), previous, &list, &even), None, "off: the argmax");
        assert_eq!(
            kept_gap((0.5, 0.25), (CarId(7), CarId(8)), &list, &even),
            None,
            "the gap is gone"
        );
        let refused = result([0.30, 0.28, 0.10], [0.30, 0.02, 0.10]);
        assert_eq!(
            kept_gap((0.5, 0.25), previous, &list, &refused),
            None,
            "worth as much by its back-ups, but its own chance is gone"
        );
        let weaker = result([0.30, 0.28, 0.10], [0.30, 0.10, 0.10]);
        assert_eq!(
            kept_gap((0.5, 0.25), previous, &list, &weaker),
            Some(1),
            "its chance a third of the best's: kept"
        );
        let worthless = result([0.30, 0.0, 0.10], [0.30, 0.0, 0.10]);
        assert_eq!(
            kept_gap((10.0, 0.25), previous, &list, &worthless),
            None,
            "a gap worth nothing is let go"
        );
    }

    #[test]
    fn the_monitor_falls_back_when_the_intention_would_touch_a_car_within_the_reaction_time() {
        let mut planner =
            GameTreePlanner::new(PlannerParams::default(), 2, BicycleParams::default(), 0.1, Box::new(()));
        let commit = planner
            .params
            .intentions
            .iter()
            .position(|i| i.name == "commit")
            .expect("commit");
        let plan = Plan {
            controller: Controller::Intention(commit),
            gap: Some((CarId(7), CarId(6))),
        };
        // Its gap's follower is right beside the ego: committing now would touch it.
        let beside = [car(7, 50.5, 0.0), car(6, 62.0, 0.0)];
        planner.plan = plan;
        planner.monitor(&view(&beside, 0.1));
        assert_eq!(planner.plan.controller, Controller::Fallback);
        // A wide gap around the ego: committing is safe, the plan stays.
        let wide = [car(7, 35.0, 0.0), car(6, 65.0, 0.0)];
        planner.plan = plan;
        planner.monitor(&view(&wide, 0.1));
        assert_eq!(planner.plan.controller, Controller::Intention(commit));
    }

    /// The published C-IDM world, c = 1, seed 95028: a cooperating car stood
    /// just behind the ego, which was inside the long gap ahead of that car; the
    /// tree measured that gap from its centre far ahead and chose a closed gap
    /// behind. Measured from where the ego fits in it, the long gap is the target.
    #[test]
    fn a_long_gap_the_ego_is_in_is_measured_from_where_it_fits_not_its_centre() {
        let standing = |index, s| CarState {
            speed_mps: 0.0,
            ..car(index, s, 0.0)
        };
        // Behind the ego (at 50 m): two closed 2 m gaps, then a car standing 1.7 m
        // behind its rear; ahead, the next car 50 m on, at the edge of sight.
        let cars = [
            standing(9, 30.0),
            standing(8, 36.8),
            standing(7, 43.5),
            car(6, 100.0, 0.0),
        ];
        let target = |p: PlannerParams| {
            let mut planner = GameTreePlanner::new(p, 2, BicycleParams::default(), 0.1, Box::new(()));
            let r = planner.replan(&view(&cars, 0.0));
            let (gaps, tree) = r.tree.expect("gaps");
            (gaps[tree.target].follower, gaps[tree.target].leader)
        };
        assert_eq!(target(PlannerParams::default()), (CarId(7), CarId(6)));
        let mut centres = PlannerParams::default();
        centres.robustness.slot_margin_m = 1000.0;
        assert_ne!(
            target(centres),
            (CarId(7), CarId(6)),
            "from the centres, the gap behind"
        );
    }

    /// The published C-IDM world (issue #38): a car that drives free, or has
    /// made room, behind a wide gap has no 3 s headway to keep once the ego is
    /// its leader. Fitted to its gap, the prediction had it brake at 9 m/s² for
    /// any merge in front of it, and the ego waited at its line until the
    /// timeout; capped at the traffic's closest follower's headway, the same
    /// merge asks little of it.
    #[test]
    fn a_wide_gap_is_no_long_headway_where_the_braking_imposed_is_judged() {
        use params::PredictionHeadway;
        // The queue behind follows at 5.7 m (about 0.9 s at 5 m/s); the gap's
        // follower (7) trails the ego's rear by 5.2 m with 21 m to its leader (6).
        let cars = [
            car(9, 20.0, 0.0),
            car(8, 30.5, 0.0),
            car(7, 40.0, 0.0),
            car(6, 66.0, 0.0),
        ];
        let commit_admissible = |headway: PredictionHeadway| {
            let p = PlannerParams {
                b_safe_mps2: Some(4.0),
                prediction_headway: headway,
                ..PlannerParams::default()
            };
            let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
            let mut planner = GameTreePlanner::new(p, 1, BicycleParams::default(), 0.1, Box::new(()));
            let r = planner.replan(&view(&cars, 0.0));
            let agent = r.agent.expect("an agent").0;
            assert_eq!(agent, CarId(7), "the gap around the ego");
            r.game.expect("a game").evals[commit].admissible
        };
        assert!(
            !commit_admissible(PredictionHeadway::Fitted),
            "fitted: 3 s behind the ego"
        );
        assert!(
            commit_admissible(PredictionHeadway::Auto),
            "auto caps it with b_safe on"
        );
        assert!(commit_admissible(PredictionHeadway::ClosestFollower));
    }

    #[test]
    fn the_headway_is_capped_where_the_braking_imposed_is_judged_or_types_are_on() {
        use params::PredictionHeadway::{Auto, ClosestFollower, Fitted};
        let with = |b_safe: Option<f64>, types: bool, headway| PlannerParams {
            b_safe_mps2: b_safe,
            response_types: types.then(ResponseTypeParams::default),
            prediction_headway: headway,
            ..PlannerParams::default()
        };
        assert!(!with(None, false, Auto).caps_headway(), "the paper's planner");
        assert!(with(Some(4.0), false, Auto).caps_headway());
        assert!(with(None, true, Auto).caps_headway());
        assert!(!with(Some(4.0), true, Fitted).caps_headway());
        assert!(with(None, false, ClosestFollower).caps_headway());
    }

    #[test]
    fn beliefs_follow_the_agent_replan_after_replan() {
        let mut planner =
            GameTreePlanner::new(PlannerParams::default(), 2, BicycleParams::default(), 0.1, Box::new(()));
        // One gap around the ego: follower 7 behind, leader 6 ahead.
        let first = [car(7, 45.0, 0.0), car(6, 57.0, 0.0)];
        let r = planner.replan(&view(&first, 0.0));
        assert_eq!(r.agent.map(|a| a.0), Some(CarId(7)));
        assert_eq!(planner.belief(CarId(7)), 0.5);
        // It brakes: yielded, 0.7·0.5 + 0.3 = 0.65.
        let braking = [car(7, 44.0, -1.0), car(6, 57.0, 0.0)];
        planner.replan(&view(&braking, 1.0));
        assert!((planner.belief(CarId(7)) - 0.65).abs() < 1e-12);
        // Its gap shrinks by 2 m: closed, 0.7·0.65 = 0.455.
        let closing = [car(7, 46.0, 0.0), car(6, 57.0, 0.0)];
        planner.replan(&view(&closing, 2.0));
        assert!((planner.belief(CarId(7)) - 0.455).abs() < 1e-12);
        assert_eq!(planner.belief(CarId(6)), 0.5, "the leader was never the agent");
    }

    #[test]
    fn the_car_beside_the_ego_is_observed_whatever_gap_the_tree_chose() {
        let mut planner =
            GameTreePlanner::new(PlannerParams::default(), 1, BicycleParams::default(), 0.1, Box::new(()));
        // The ego (s = 50) is beside a 1.2 m gap (7 → 6); a 20 m gap (8 → 7) is behind it.
        let first = [car(8, 20.0, 0.0), car(7, 45.0, 0.0), car(6, 51.0, 0.0)];
        let r = planner.replan(&view(&first, 0.0));
        assert_eq!(
            r.agent.map(|a| a.0),
            Some(CarId(8)),
            "the tree chose the open gap behind"
        );
        // The car beside the ego brakes for its probe: yielded, 0.7·0.5 + 0.3 = 0.65.
        let braking = [car(8, 21.0, 0.0), car(7, 45.0, -1.0), car(6, 51.0, 0.0)];
        planner.replan(&view(&braking, 1.0));
        assert!((planner.belief(CarId(7)) - 0.65).abs() < 1e-12);
        assert_eq!(
            planner.belief(CarId(8)),
            0.5,
            "the target's follower was not beside the ego"
        );
    }
}
