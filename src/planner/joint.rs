//! The exact joint game: every visible target-lane car has a Maintain and a
//! Yield intention (independent, with its own probabilities), and each ego
//! intention is evaluated against all joint outcomes with their probabilities.
//!
//! Exploited exactly: a car's intention changes anything only at a step where
//! yielding (IDM behind the ego) would ask for less than its own IDM. A
//! simulation records those cars; if every car it has not yet decided is free
//! of such steps, all 2^(undecided) outcomes give that same trajectory, and one
//! simulation stands for their summed probability. Otherwise the first such car
//! is branched on — its Maintain branch is the simulation just run. So the
//! number of simulations is one per distinct trajectory, not 2^n; the
//! brute-force enumeration (`play_brute`) gives the same numbers.
//!
//! Safety over joint outcomes: an intention is admissible iff the probability
//! of the outcomes in which it is unsafe is below `min_intention_probability`
//! (with the single agent's two outcomes this is the matrix game's rule).
//! Once the unsafe mass reaches it, the intention is ruled out and its other
//! outcomes are not simulated (no choice depends on them).

use super::game::{
    braking_limit_mps2, reachable_progress, reference_speed_mps, reward, run_cell, select, CellRun, CellSteps,
    GameResult, IntentionEval,
};
use super::intentions::{Controller, EgoModel};
use super::params::PlannerParams;
use super::prediction::AgentIntention;
use super::rollout::{Interaction, SimWorld};

/// How much work a joint game took.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct JointWork {
    /// Forward simulations run.
    pub simulations: usize,
    /// Joint outcomes they stood for (2^cars per ego intention).
    pub outcomes: u128,
}

struct Accumulator {
    expected: [f64; 3],
    unsafe_mass: f64,
    /// Exploration stopped once the unsafe mass ruled the intention out.
    stopped: bool,
}

struct Ctx<'a> {
    p: &'a PlannerParams,
    model: &'a EgoModel,
    world: &'a SimWorld,
    follower: usize,
    leader: usize,
    probabilities: &'a [[f64; 2]],
    controller: Controller,
    steps: CellSteps,
    all: u64,
    /// Lateral progress reachable at the horizon (`game::reachable_progress`).
    reachable: f64,
    /// The braking a cell may impose (`game::braking_limit_mps2`), m/s².
    braking_limit: Option<f64>,
    /// Stop exploring an intention once its unsafe mass rules it out
    /// (`game::Shortcuts::decided`).
    rule_out_early: bool,
}

impl Ctx<'_> {
    fn interaction(&self, yielding: u64) -> Interaction {
        Interaction {
            follower: self.follower,
            leader: self.leader,
            intention: AgentIntention::Maintain,
            also_yielding: yielding,
            track_binding: self.all,
        }
    }

    fn simulate(&self, yielding: u64, work: &mut JointWork, scratch: &mut Vec<f64>) -> CellRun {
        work.simulations += 1;
        run_cell(
            self.p,
            self.model,
            self.world,
            self.controller,
            self.interaction(yielding),
            (None, self.braking_limit),
            self.steps,
            scratch,
        )
    }

    fn add(&self, acc: &mut Accumulator, yielding: u64, probability: f64, cell: &CellRun) {
        let r = reward(
            self.p,
            self.model,
            &cell.end,
            &self.interaction(yielding),
            &cell.run,
            self.reachable,
        );
        for (e, x) in acc.expected.iter_mut().zip(r) {
            *e += probability * x;
        }
        if !cell.safe {
            acc.unsafe_mass += probability;
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn explore(
        &self,
        decided: u64,
        yielding: u64,
        probability: f64,
        cell: CellRun,
        acc: &mut Accumulator,
        work: &mut JointWork,
        scratch: &mut Vec<f64>,
    ) {
        if self.rule_out_early && acc.unsafe_mass >= self.p.min_intention_probability {
            acc.stopped = true;
            return;
        }
        let open = cell.run.binding & self.all & !decided;
        if open == 0 {
            self.add(acc, yielding, probability, &cell);
            return;
        }
        let k = open.trailing_zeros() as usize;
        let [p_maintain, p_yield] = self.probabilities[k];
        let bit = 1u64 << k;
        self.explore(
            decided | bit,
            yielding,
            probability * p_maintain,
            cell,
            acc,
            work,
            scratch,
        );
        if acc.stopped {
            return;
        }
        let yield_cell = self.simulate(yielding | bit, work, scratch);
        self.explore(
            decided | bit,
            yielding | bit,
            probability * p_yield,
            yield_cell,
            acc,
            work,
            scratch,
        );
    }
}

fn finish(p: &PlannerParams, controller: Controller, acc: Accumulator) -> IntentionEval {
    if acc.stopped {
        return IntentionEval::ruled_out(controller, Vec::new());
    }
    IntentionEval::new(
        p,
        controller,
        Vec::new(),
        acc.unsafe_mass < p.min_intention_probability,
        acc.expected,
    )
}

/// Evaluates every ego intention with `explore`, which fills its accumulator.
#[allow(clippy::too_many_arguments)]
fn evaluate(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    (follower, leader): (usize, usize),
    probabilities: &[[f64; 2]],
    dt_s: f64,
    (n, rule_out_early): (usize, bool),
    mut explore: impl FnMut(&Ctx, &mut Accumulator, &mut Vec<f64>),
) -> GameResult {
    let mut scratch = Vec::with_capacity(n);
    let base = Interaction::single(follower, leader, AgentIntention::Maintain);
    let steps = CellSteps::of(p, dt_s, reference_speed_mps(world, &base));
    let reachable = reachable_progress(p, model, world, &base, steps.horizon(), dt_s);
    let braking_limit = braking_limit_mps2(p, model, world, &base, dt_s);
    let evals = (0..p.intentions.len())
        .map(|i| {
            let ctx = Ctx {
                p,
                model,
                world,
                follower,
                leader,
                probabilities,
                controller: Controller::Intention(i),
                steps,
                all: (1u64 << n) - 1,
                reachable,
                braking_limit,
                rule_out_early,
            };
            let mut acc = Accumulator {
                expected: [0.0; 3],
                unsafe_mass: 0.0,
                stopped: false,
            };
            explore(&ctx, &mut acc, &mut scratch);
            finish(p, ctx.controller, acc)
        })
        .collect();
    select(evals)
}

/// Plays the joint game for the target gap between `follower` and `leader`;
/// `probabilities[i]` is `[P(Maintain), P(Yield)]` of `world.cars[i]`.
pub fn play(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    gap: (usize, usize),
    probabilities: &[[f64; 2]],
    dt_s: f64,
) -> (GameResult, JointWork) {
    let n = world.cars.len().min(63);
    let mut work = JointWork::default();
    let result = evaluate(
        p,
        model,
        world,
        gap,
        probabilities,
        dt_s,
        (n, true),
        |ctx, acc, scratch| {
            let first = ctx.simulate(0, &mut work, scratch);
            ctx.explore(0, 0, 1.0, first, acc, &mut work, scratch);
            work.outcomes += 1u128 << n;
        },
    );
    (result, work)
}

/// The same game by enumerating all 2^n joint outcomes (for tests; n ≤ 16).
pub fn play_brute(
    p: &PlannerParams,
    model: &EgoModel,
    world: &SimWorld,
    gap: (usize, usize),
    probabilities: &[[f64; 2]],
    dt_s: f64,
) -> GameResult {
    let n = world.cars.len().min(16);
    let mut work = JointWork::default();
    evaluate(
        p,
        model,
        world,
        gap,
        probabilities,
        dt_s,
        (n, false),
        |ctx, acc, scratch| {
            for mask in 0..(1u64 << n) {
                let probability: f64 = (0..n)
                    .map(|k| probabilities[k][usize::from(mask & (1 << k) != 0)])
                    .product();
                let cell = ctx.simulate(mask, &mut work, scratch);
                ctx.add(acc, mask, probability, &cell);
            }
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_intention_is_admissible_only_below_the_unsafe_mass_threshold() {
        let p = PlannerParams::default();
        let at = |mass: f64| {
            finish(
                &p,
                Controller::Intention(0),
                Accumulator {
                    expected: [0.0; 3],
                    unsafe_mass: mass,
                    stopped: false,
                },
            )
            .admissible
        };
        let t = p.min_intention_probability;
        assert!(at(0.0));
        assert!(at(t - 1e-9), "just below");
        assert!(!at(t), "at the threshold");
        assert!(!at(t + 1e-9), "just above");
    }
    use crate::vehicle::bicycle::BicycleState;
    use crate::world::CarState;
    use rand::{Rng, SeedableRng};

    use crate::test_support::{car_at, ego_model as model};

    #[test]
    fn the_pruned_enumeration_equals_brute_force() {
        let p = PlannerParams::default();
        let m = model();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let mut saved = 0usize;
        for _ in 0..40 {
            let n = rng.random_range(3..7);
            let mut s = 0.0;
            let mut cars = Vec::new();
            for i in 0..n {
                cars.push(CarState {
                    id: crate::world::CarId(50 - i as u32),
                    speed_mps: rng.random_range(2.0..7.0),
                    ..car_at(0, s)
                });
                s += 4.8 + rng.random_range(1.0..9.0);
            }
            let ego = BicycleState {
                x_m: rng.random_range(2.0..s),
                y_m: rng.random_range(-1.85..0.3),
                speed_mps: rng.random_range(1.0..7.0),
                ..Default::default()
            };
            let world = SimWorld::new(&p, ego, &cars);
            let probs: Vec<[f64; 2]> = (0..n)
                .map(|_| {
                    let y = rng.random_range(0.0..1.0);
                    [1.0 - y, y]
                })
                .collect();
            let f = rng.random_range(0..n - 1);
            let (fast, work) = play(&p, &m, &world, (f, f + 1), &probs, 0.1);
            let brute = play_brute(&p, &m, &world, (f, f + 1), &probs, 0.1);
            assert_eq!(fast.chosen, brute.chosen);
            for (a, b) in fast.evals.iter().zip(&brute.evals) {
                assert_eq!(a.admissible, b.admissible);
                assert_eq!(a.on_frontier, b.on_frontier);
                if a.is_ruled_out() {
                    continue;
                }
                for (x, y) in a.expected.iter().zip(b.expected) {
                    assert!((x - y).abs() < 1e-9, "{:?} vs {:?}", a.expected, b.expected);
                }
            }
            saved += p.intentions.len() * (1 << n) - work.simulations;
        }
        assert!(saved > 0, "the pruning saved simulations");
    }
}
