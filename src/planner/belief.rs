//! Yield beliefs `P(m|y)` per car id, kept for the whole episode, and their
//! update after each replan (PLANNER.md §4.8):
//! `P_t = α P_{t−1} + (1 − α) o`, `o = 1` if the car yielded (decelerated or its
//! gap to its leader grew), `o = 0` if it closed the gap (accelerated or its gap
//! shrank) — or did neither although the ego was well over towards it (the
//! paper's o is "yielding or not") — and no update otherwise. A signal the
//! car's own leader explains (braking or a shrinking gap while the leader
//! brakes, speeding up or a growing gap while it speeds up) is a car
//! following its leader through a wave, not a response to the ego
//! (`observe_leader_explained`). With `observe_following_as_neither`,
//! evidence that contradicts itself (braking while the gap shrinks, speeding
//! up while it grows) counts as neither too.

use super::params::PlannerParams;
use crate::world::CarId;
use std::collections::BTreeMap;

/// What was seen of the car beside the ego (the one its offset probes) when a
/// decision was made.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentSnapshot {
    /// The car.
    pub id: CarId,
    /// Its gap to its leader then, m.
    pub gap_m: f64,
    /// The ego's lateral offset then, m.
    pub ego_d_m: f64,
}

/// The agent as seen at the next decision.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AgentNow {
    /// Its gap to its leader, m.
    pub gap_m: f64,
    /// Its acceleration, m/s².
    pub accel_mps2: f64,
    /// Its leader's acceleration, m/s².
    pub leader_accel_mps2: f64,
}

/// What the agent did since.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Observation {
    /// It yielded: `o = 1`.
    Yielded,
    /// It closed the gap: `o = 0`.
    Closed,
    /// Neither, although the ego was well over towards it: `o = 0`.
    Unresponsive,
    /// Neither: no update.
    Nothing,
}

/// Classifies the agent's response from its snapshot, its gap now (m), its
/// acceleration now (m/s²), the ego's lateral offset now (m) and the ego's
/// length (m). Unresponsive needs the ego over by
/// [`PlannerParams::unresponsive_threshold_d_m`] both at the decision and now (the car had a whole replan to respond); a car
/// holding a gap the ego fits in with IDM's minimum gap at both ends is not
/// unresponsive: it is letting the ego in.
pub fn observe(
    p: &PlannerParams,
    before: &AgentSnapshot,
    now: AgentNow,
    ego_d_m: f64,
    ego_length_m: f64,
) -> Observation {
    let growth = now.gap_m - before.gap_m;
    let (mut braked, mut accelerated) = (
        now.accel_mps2 <= -p.observe_accel_mps2,
        now.accel_mps2 >= p.observe_accel_mps2,
    );
    let (mut grew, mut shrank) = (growth >= p.observe_gap_m, growth <= -p.observe_gap_m);
    // Optionally, what the car's leader does explains the car's signals.
    if p.ablation.observe_leader_explained {
        let leader_braking = now.leader_accel_mps2 <= -p.observe_accel_mps2;
        let leader_speeding_up = now.leader_accel_mps2 >= p.observe_accel_mps2;
        braked &= !leader_braking;
        shrank &= !leader_braking;
        accelerated &= !leader_speeding_up;
        grew &= !leader_speeding_up;
    }
    // Optionally, contradicting signals are a car following its leader.
    let (yielded, closed) = if p.ablation.observe_following_as_neither {
        (
            (braked && !shrank) || (grew && !accelerated),
            (accelerated && !grew) || (shrank && !braked),
        )
    } else {
        (braked || grew, accelerated || shrank)
    };
    if yielded {
        Observation::Yielded
    } else if closed {
        Observation::Closed
    } else if before.ego_d_m.min(ego_d_m) >= p.unresponsive_threshold_d_m()
        && now.gap_m < ego_length_m + 2.0 * p.prediction_idm.min_gap_m
    {
        Observation::Unresponsive
    } else {
        Observation::Nothing
    }
}

/// Beliefs of every car seen so far.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Beliefs {
    values: BTreeMap<CarId, f64>,
}

impl Beliefs {
    /// `P(m|y)` of car `car` (the initial belief if never updated).
    pub fn get(&self, p: &PlannerParams, car: CarId) -> f64 {
        self.values.get(&car).copied().unwrap_or(p.initial_belief)
    }

    /// Applies one observation of car `car`.
    pub fn update(&mut self, p: &PlannerParams, car: CarId, o: Observation) {
        let o = match o {
            Observation::Yielded => 1.0,
            Observation::Closed | Observation::Unresponsive => 0.0,
            Observation::Nothing => return,
        };
        let prev = self.get(p, car);
        self.values
            .insert(car, p.belief_alpha * prev + (1.0 - p.belief_alpha) * o);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The agent now with a leader that holds its speed.
    fn steady(gap_m: f64, accel_mps2: f64) -> AgentNow {
        AgentNow {
            gap_m,
            accel_mps2,
            leader_accel_mps2: 0.0,
        }
    }

    #[test]
    fn belief_sequence_follows_the_difference_equation() {
        let p = PlannerParams::default();
        let mut b = Beliefs::default();
        let seq = [
            Observation::Yielded,
            Observation::Nothing,
            Observation::Closed,
            Observation::Closed,
            Observation::Yielded,
        ];
        let mut expect = 0.5;
        let mut got = Vec::new();
        for o in seq {
            b.update(&p, CarId(7), o);
            expect = match o {
                Observation::Yielded => 0.7 * expect + 0.3,
                Observation::Closed | Observation::Unresponsive => 0.7 * expect,
                Observation::Nothing => expect,
            };
            got.push(b.get(&p, CarId(7)));
            assert!((b.get(&p, CarId(7)) - expect).abs() < 1e-12);
        }
        // By hand: 0.65, 0.65, 0.455, 0.3185, 0.52295
        let hand = [0.65, 0.65, 0.455, 0.3185, 0.52295];
        for (g, h) in got.iter().zip(hand) {
            assert!((g - h).abs() < 1e-12, "{got:?}");
        }
        assert_eq!(b.get(&p, CarId(8)), 0.5, "other cars keep the prior");
    }

    #[test]
    fn a_probe_deeper_back_than_the_threshold_still_counts_an_ignoring_car() {
        // A 3.08 m lane: the probe waits at −0.51, below the default −0.5.
        let mut p = PlannerParams::default();
        p.intentions[2].lateral_d_m = -0.51;
        p.intentions[1].lateral_d_m = -0.59;
        assert!((p.unresponsive_threshold_d_m() - (-0.56)).abs() < 1e-12);
        let before = AgentSnapshot {
            ego_d_m: -0.51,
            id: CarId(1),
            gap_m: 2.0,
        };
        assert_eq!(
            observe(&p, &before, steady(2.0, 0.0), -0.51, 4.8),
            Observation::Unresponsive
        );
        assert_eq!(
            observe(&p, &before, steady(2.0, 0.0), -0.59, 4.8),
            Observation::Nothing,
            "at the nudge: not probing"
        );
        // The default lanes keep −0.5; a threshold set above the marking is kept as given.
        assert_eq!(PlannerParams::default().unresponsive_threshold_d_m(), -0.5);
        p.robustness.unresponsive_from_d_m = 5.0;
        assert_eq!(p.unresponsive_threshold_d_m(), 5.0);
    }

    #[test]
    fn observations_classify_yield_close_and_nothing() {
        let p = PlannerParams::default();
        let before = AgentSnapshot {
            ego_d_m: -0.2,
            id: CarId(1),
            gap_m: 2.4,
        };
        assert_eq!(
            observe(&p, &before, steady(2.4, -1.0), -1.85, 4.8),
            Observation::Yielded
        );
        assert_eq!(observe(&p, &before, steady(3.0, 0.0), -1.85, 4.8), Observation::Yielded);
        assert_eq!(observe(&p, &before, steady(1.5, 0.0), -1.85, 4.8), Observation::Closed);
        assert_eq!(observe(&p, &before, steady(2.4, 1.0), -1.85, 4.8), Observation::Closed);
        assert_eq!(observe(&p, &before, steady(2.5, 0.1), -1.85, 4.8), Observation::Nothing);
        // The paper's rule: either signal alone counts, yield first.
        assert_eq!(observe(&p, &before, steady(3.0, 1.0), -1.85, 4.8), Observation::Yielded);
        assert_eq!(
            observe(&p, &before, steady(1.5, -1.0), -1.85, 4.8),
            Observation::Yielded
        );
        // With `observe_following_as_neither`, both at once still count
        // (braking and opening its gap yields, speeding up while closing it
        // closes), but evidence that contradicts itself is a car following
        // its leader through a stop-and-go wave, not a response to the ego:
        // speeding up as its leader pulls away (the gap grows), braking behind
        // a braking leader (the gap shrinks).
        let mut following = PlannerParams::default();
        following.ablation.observe_following_as_neither = true;
        let q = &following;
        assert_eq!(observe(q, &before, steady(3.0, -1.0), -1.85, 4.8), Observation::Yielded);
        assert_eq!(observe(q, &before, steady(1.5, 1.0), -1.85, 4.8), Observation::Closed);
        assert_eq!(observe(q, &before, steady(2.4, -1.0), -1.85, 4.8), Observation::Yielded);
        assert_eq!(observe(q, &before, steady(2.4, 1.0), -1.85, 4.8), Observation::Closed);
        assert_eq!(observe(q, &before, steady(3.0, 1.0), -1.85, 4.8), Observation::Nothing);
        assert_eq!(observe(q, &before, steady(1.5, -1.0), -1.85, 4.8), Observation::Nothing);
        assert_eq!(
            observe(q, &before, steady(3.0, 1.0), -0.2, 4.8),
            Observation::Unresponsive,
            "probed, it follows its leader"
        );
        assert_eq!(
            observe(&p, &before, steady(2.5, 0.1), -0.2, 4.8),
            Observation::Unresponsive,
            "probed, no response"
        );
        let wide = AgentSnapshot { gap_m: 6.8, ..before };
        assert_eq!(
            observe(&p, &wide, steady(6.8, 0.1), -0.2, 4.8),
            Observation::Nothing,
            "probed, holding a gap the ego fits in: letting it in"
        );
        assert_eq!(
            observe(&p, &AgentSnapshot { gap_m: 6.7, ..before }, steady(6.7, 0.1), -0.2, 4.8),
            Observation::Unresponsive,
            "a gap the ego fits in only bumper to bumper is not an invitation"
        );
        // The invitation is the ego's length and IDM's minimum gap at both ends.
        let mut roomy = PlannerParams::default();
        roomy.prediction_idm.min_gap_m = 2.0;
        let at = |gap_m: f64| {
            observe(
                &roomy,
                &AgentSnapshot { gap_m, ..before },
                steady(gap_m, 0.1),
                -0.2,
                4.8,
            )
        };
        assert_eq!(at(8.8), Observation::Nothing, "4.8 m + 2 × 2 m");
        assert_eq!(at(8.7), Observation::Unresponsive);
    }

    /// Network 3, 2 m/s, 1.5 m, stop-and-go, seed 160000: the ego went along
    /// for 214 s beside the same two cars, one blocking, one never reacting.
    /// The second's gap grew each time the queue set off (its leader first)
    /// and it braked each time the queue stopped, both read as yielding, so
    /// its belief rose to 0.96 and the ego kept to its gap.
    #[test]
    fn what_the_leader_explains_is_no_response_to_the_ego() {
        let p = PlannerParams::default();
        assert!(p.ablation.observe_leader_explained);
        let before = AgentSnapshot {
            ego_d_m: -1.85,
            id: CarId(1),
            gap_m: 2.4,
        };
        let behind = |gap_m: f64, accel_mps2: f64, leader_accel_mps2: f64| AgentNow {
            gap_m,
            accel_mps2,
            leader_accel_mps2,
        };
        // Its leader sets off first: the gap grows while both speed up.
        assert_eq!(
            observe(&p, &before, behind(3.0, 1.0, 2.0), -1.85, 4.8),
            Observation::Nothing
        );
        // Its leader stops: the gap shrinks while both brake.
        assert_eq!(
            observe(&p, &before, behind(1.5, -1.0, -2.0), -1.85, 4.8),
            Observation::Nothing
        );
        // A car that opens its gap while its leader brakes yields; one that
        // closes it while its leader speeds up closes.
        assert_eq!(
            observe(&p, &before, behind(3.0, -2.0, -1.0), -1.85, 4.8),
            Observation::Yielded
        );
        assert_eq!(
            observe(&p, &before, behind(1.5, 2.0, 1.0), -1.85, 4.8),
            Observation::Closed
        );
        // Following its leader with the ego well over towards it: no response.
        let probed = AgentSnapshot {
            ego_d_m: -0.2,
            ..before
        };
        assert_eq!(
            observe(&p, &probed, behind(1.5, -1.0, -2.0), -0.2, 4.8),
            Observation::Unresponsive
        );
        // The paper's rule reads the first as yielding.
        let mut paper = PlannerParams::default();
        paper.ablation.observe_leader_explained = false;
        assert_eq!(
            observe(&paper, &before, behind(3.0, 1.0, 2.0), -1.85, 4.8),
            Observation::Yielded
        );
    }
}
