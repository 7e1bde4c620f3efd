//! Ego intentions as closed-loop controllers on the bicycle model (PLANNER.md
//! §4.5): track the target gap's centre longitudinally with the intention's
//! aggressiveness while steering to its lateral target; the fallback brakes and
//! returns to the ego lane centre (rolling slowly while any of the body is over
//! the marking: a standing car cannot steer; a move into the target lane creeps
//! on across the marking in a standing gap for the same reason). With the body
//! in the path of the target-lane car ahead, every controller keeps behind that
//! car. The same function drives the real ego and the predicted one.

use super::limits::{self, Bound, Limit, Situation, CREEP_GAP_M, FALLBACK_GAP_M};
use super::params::{IntentionSpec, PlannerParams, LEAD_MARGIN_M};
use crate::vehicle::bicycle::{BicycleInput, BicycleParams, BicycleState};
use crate::vehicle::tracking::{steer_towards_offset, TrackingGains};
use crate::world::{CarState, RoadInfo};

/// Which controller drives the ego.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Controller {
    /// Intention `i` of the planner's list.
    Intention(usize),
    /// Brake and return to the ego lane centre.
    Fallback,
}

/// The target gap as the controller sees it at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GapTrack {
    /// Centre of the gap, m.
    pub centre_s_m: f64,
    /// Speed of the gap (mean of its two cars), m/s.
    pub speed_mps: f64,
    /// Front of the gap's follower (where the gap's free stretch begins), m.
    pub follower_front_s_m: f64,
    /// Speed of the gap's follower, m/s.
    pub follower_speed_mps: f64,
    /// Rear of the nearest target-lane car ahead of the ego's centre, m (∞: none
    /// seen, or not looked for: only the fallback and an intention's roll with
    /// the body over the marking need it).
    pub ahead_rear_s_m: f64,
    /// Speed of that car, m/s (0 when there is none).
    pub ahead_speed_mps: f64,
    /// Acceleration of that car, m/s² (as last observed: a prediction keeps
    /// the replan's; 0 when there is none).
    pub ahead_accel_mps2: f64,
    /// That car's side towards the ego lane (its centre `d` less half its
    /// width), m (∞ when there is none): a car wider than the ego (a truck)
    /// has the ego in its path before the ego reaches a car of its own width.
    pub ahead_side_d_m: f64,
}

impl GapTrack {
    /// The gap between `follower` and `leader`, with no car ahead looked for.
    pub fn between(follower: &CarState, leader: &CarState) -> Self {
        Self {
            centre_s_m: (leader.rear_s_m() + follower.front_s_m()) / 2.0,
            speed_mps: (leader.speed_mps + follower.speed_mps) / 2.0,
            follower_front_s_m: follower.front_s_m(),
            follower_speed_mps: follower.speed_mps,
            ahead_rear_s_m: f64::INFINITY,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        }
    }

    /// This track with the nearest car of `cars` ahead of `s_m` as its car
    /// ahead (none: its rear at ∞).
    pub fn with_car_ahead_of<'c>(self, s_m: f64, cars: impl IntoIterator<Item = &'c CarState>) -> Self {
        let ahead = cars
            .into_iter()
            .filter(|c| c.s_m > s_m)
            .min_by(|a, b| a.rear_s_m().total_cmp(&b.rear_s_m()));
        match ahead {
            Some(c) => Self {
                ahead_rear_s_m: c.rear_s_m(),
                ahead_speed_mps: c.speed_mps,
                ahead_accel_mps2: c.accel_mps2,
                ahead_side_d_m: c.d_m - c.width_m / 2.0,
                ..self
            },
            None => Self {
                ahead_rear_s_m: f64::INFINITY,
                ahead_speed_mps: 0.0,
                ahead_accel_mps2: 0.0,
                ahead_side_d_m: f64::INFINITY,
                ..self
            },
        }
    }
}

/// Everything fixed about the ego during an episode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoModel {
    /// Bicycle limits.
    pub bike: BicycleParams,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// The road.
    pub road: RoadInfo,
}

/// The ego's input and the limit that bound its acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Command {
    /// What the ego is given.
    pub input: BicycleInput,
    /// The rule that set the acceleration ([`Limit::Nominal`]: none did).
    pub binding: Limit,
}

/// The input `controller` gives the ego in road-frame state `ego`, tracking `gap`
/// (if there is one; else holding the traffic speed).
pub fn command(
    p: &PlannerParams,
    model: &EgoModel,
    controller: Controller,
    ego: &BicycleState,
    gap: Option<GapTrack>,
) -> BicycleInput {
    command_limited(p, model, controller, ego, gap).input
}

/// [`command`] with the limit that bound it: the nominal acceleration (the
/// gap tracking of PLANNER.md §4.5, or the fallback's braking) clamped between
/// the floors and ceilings of [`super::limits`].
pub fn command_limited(
    p: &PlannerParams,
    model: &EgoModel,
    controller: Controller,
    ego: &BicycleState,
    gap: Option<GapTrack>,
) -> Command {
    command_in(controller, Situation::new(p, model, ego, gap))
}

/// [`command_limited`] in a situation already read off the ego (the rollout
/// has the body's reach at hand).
pub fn command_in(controller: Controller, s: Situation) -> Command {
    let (p, model, ego, gap) = (s.p, s.model, s.ego, s.gap);
    let (target_d, overshot, accel) = match controller {
        Controller::Fallback => {
            let rolling = limits::fallback_roll(&s);
            let accel = Bound::nominal(limits::fallback_brake(&s))
                .at_least(rolling)
                .at_most(rolling.and_then(|_| limits::roll_stop(&s, FALLBACK_GAP_M)))
                .at_most(limits::car_ahead(&s, FALLBACK_GAP_M))
                .at_most(limits::lane_end_wall(&s));
            (model.road.ego_lane_d_m, false, accel)
        }
        Controller::Intention(i) => {
            let spec = &p.intentions[i];
            let (overshot, creeping) = (s.overshot(spec), s.creeping(spec));
            let behind_m = if creeping { CREEP_GAP_M } else { FALLBACK_GAP_M };
            let nominal = match gap {
                Some(g) => {
                    let share = limits::steering_share(p, spec, ego);
                    let floor = limits::intention_floor(&s, spec, &g, share, (overshot, creeping))
                        .at_most(s.in_its_path.then(|| limits::roll_stop(&s, behind_m)).flatten());
                    Bound::nominal(if overshot {
                        f64::NEG_INFINITY
                    } else {
                        track(spec, &g, ego, model.length_m)
                    })
                    .at_least(Some(floor))
                }
                None => Bound::nominal(spec.speed_gain_per_s * (model.road.traffic_speed_mps - ego.speed_mps)),
            };
            let end = if spec.lateral_d_m > 0.0 {
                limits::lane_end_wall(&s)
            } else {
                limits::waiting_line(&s, overshot, spec.leads)
            };
            let accel = nominal.at_most(limits::car_ahead(&s, behind_m)).at_most(end);
            (spec.lateral_d_m, overshot, accel)
        }
    };
    let gains = TrackingGains {
        lookahead_max_m: limits::end_lookahead_max_m(&s, target_d > 0.0, overshot),
        lookahead_min_m: p.robustness.steer_lookahead_min_m,
        ..TrackingGains::default()
    };
    Command {
        input: BicycleInput {
            accel_mps2: accel.accel_mps2,
            steer_rad: steer_towards_offset(&model.bike, &gains, ego.y_m, ego.heading_rad, ego.speed_mps, target_d),
        },
        binding: accel.limit,
    }
}

/// The paper's gap tracking (PLANNER.md §4.5): the intention's gains on the
/// distance to the gap's centre and on the speed difference to it, m/s²; a
/// leading intention ([`IntentionSpec::leads`]) aims ahead of the follower
/// instead (the ego `length_m` long).
#[inline]
fn track(spec: &IntentionSpec, g: &GapTrack, ego: &BicycleState, length_m: f64) -> f64 {
    if spec.leads {
        let aim = g.centre_s_m.max(g.follower_front_s_m + LEAD_MARGIN_M + length_m / 2.0);
        let speed = g.speed_mps.max(g.follower_speed_mps);
        return spec.position_gain_per_s2 * (aim - ego.x_m) + spec.speed_gain_per_s * (speed - ego.speed_mps);
    }
    spec.position_gain_per_s2 * (g.centre_s_m - ego.x_m) + spec.speed_gain_per_s * (g.speed_mps - ego.speed_mps)
}

/// The gap of `cars` (sorted by `s`) whose centre is nearest `ego_s_m`, as
/// the controllers track it (`None`: fewer than two cars).
pub fn nearest_gap(ego_s_m: f64, cars: &[CarState]) -> Option<GapTrack> {
    cars.windows(2)
        .map(|w| GapTrack::between(&w[0], &w[1]).with_car_ahead_of(ego_s_m, cars))
        .min_by(|a, b| {
            (a.centre_s_m - ego_s_m)
                .abs()
                .total_cmp(&(b.centre_s_m - ego_s_m).abs())
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::contact::EgoBody;
    use crate::planner::limits::WALL_MARGIN_M;
    use crate::test_support::{car_at, ego_model};

    fn fallback_at(p: &PlannerParams, d_m: f64, speed_mps: f64, gap: Option<GapTrack>) -> f64 {
        let ego = BicycleState {
            x_m: 50.0,
            y_m: d_m,
            speed_mps,
            ..Default::default()
        };
        command(p, &ego_model(), Controller::Fallback, &ego, gap).accel_mps2
    }

    /// A standing gap centred at `centre_s_m`, its follower's front at
    /// `follower_front_s_m`, no car ahead.
    fn standing_gap(centre_s_m: f64, follower_front_s_m: f64) -> GapTrack {
        GapTrack {
            centre_s_m,
            speed_mps: 0.0,
            follower_front_s_m,
            follower_speed_mps: 0.0,
            ahead_rear_s_m: f64::INFINITY,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        }
    }

    fn gap_with_car_ahead_at(rear_s_m: f64) -> Option<GapTrack> {
        Some(GapTrack {
            centre_s_m: 40.0,
            speed_mps: 5.0,
            follower_front_s_m: 40.0 - 5.0,
            follower_speed_mps: 0.0,
            ahead_rear_s_m: rear_s_m,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        })
    }

    #[test]
    fn the_lead_keeps_ahead_of_the_follower_and_brakes_late_for_its_waiting_line() {
        let p = PlannerParams {
            response_types: Some(Default::default()),
            ..PlannerParams::default()
        };
        let intentions = p.played_intentions();
        let p = PlannerParams { intentions, ..p };
        let index = |name: &str| p.intentions.iter().position(|i| i.name == name).expect(name);
        let (probe, lead) = (index("probe"), index("lead"));
        assert!(p.intentions[lead].leads && p.intentions[lead].lateral_d_m == p.intentions[probe].lateral_d_m);
        // A 2 m gap whose centre is level with the ego, its follower's front 1 m
        // behind it, both at 5 m/s, far from the lane's end.
        let gap = GapTrack {
            centre_s_m: 50.0,
            speed_mps: 5.0,
            follower_front_s_m: 49.0,
            follower_speed_mps: 5.0,
            ahead_rear_s_m: f64::INFINITY,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        };
        let ego = BicycleState {
            x_m: 50.0,
            y_m: -0.2,
            speed_mps: 5.0,
            ..Default::default()
        };
        let accel = |i: usize, ego: &BicycleState| {
            command(&p, &ego_model(), Controller::Intention(i), ego, Some(gap)).accel_mps2
        };
        assert!(accel(probe, &ego).abs() < 1e-12, "the probe holds the gap's centre");
        // The lead aims at the ego's rear 1 m ahead of the follower's front: 3.4 m on.
        let want = p.intentions[lead].position_gain_per_s2 * (49.0 + LEAD_MARGIN_M + 2.4 - 50.0);
        assert!(
            (accel(lead, &ego) - want).abs() < 1e-12,
            "{} vs {want}",
            accel(lead, &ego)
        );
        // 16 m before the probe's waiting line at 5 m/s the probe brakes for it
        // (0.78 m/s² needed), the lead not yet (it waits for 2).
        let end = ego_model().road.ego_lane_end_s_m;
        let near = BicycleState {
            x_m: end - 2.4 - p.robustness.stop_margin_m - 16.0,
            ..ego
        };
        let bound = |i| {
            command_limited(
                &p,
                &ego_model(),
                Controller::Intention(i),
                &near,
                Some(GapTrack {
                    centre_s_m: near.x_m,
                    follower_front_s_m: near.x_m - 1.0,
                    ..gap
                }),
            )
            .binding
        };
        assert_eq!(bound(probe), Limit::WaitingLine);
        assert_ne!(bound(lead), Limit::WaitingLine);
        // Behind a faster gap, the lead also matches the faster of the gap and its follower.
        let faster = GapTrack { speed_mps: 6.0, ..gap };
        let lead_accel = command(&p, &ego_model(), Controller::Intention(lead), &ego, Some(faster)).accel_mps2;
        let spec = &p.intentions[lead];
        let want = spec.position_gain_per_s2 * (49.0 + LEAD_MARGIN_M + 2.4 - 50.0) + spec.speed_gain_per_s * 1.0;
        assert!((lead_accel - want).abs() < 1e-12, "{lead_accel} vs {want}");
    }

    /// An intention aiming exactly at the marking (`lateral_d_m` 0) is a
    /// waiting one: it brakes for its waiting line and steers with the
    /// look-ahead of one, as one just short of the marking does, not as one
    /// just across it.
    #[test]
    fn an_intention_aiming_at_the_marking_waits_as_one_short_of_it() {
        let base = PlannerParams::default();
        let probe = base.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let end = ego_model().road.ego_lane_end_s_m;
        let at = |x_m: f64, y_m: f64| BicycleState {
            x_m,
            y_m,
            speed_mps: 5.0,
            ..Default::default()
        };
        let command_aiming_at = |lateral_d_m: f64, ego: &BicycleState| {
            let mut p = base.clone();
            p.intentions[probe].lateral_d_m = lateral_d_m;
            // A gap level with the ego, at its speed.
            let gap = GapTrack {
                speed_mps: 5.0,
                follower_speed_mps: 5.0,
                ..standing_gap(ego.x_m, ego.x_m - 1.0)
            };
            command_limited(&p, &ego_model(), Controller::Intention(probe), ego, Some(gap))
        };
        let braking = at(end - 2.4 - base.robustness.stop_margin_m - 16.0, -0.2);
        let [zero, short, across] = [0.0, -1e-12, 1e-12].map(|d| command_aiming_at(d, &braking));
        assert_eq!((zero.binding, short.binding), (Limit::WaitingLine, Limit::WaitingLine));
        assert_ne!(
            across.binding,
            Limit::WaitingLine,
            "one across the marking brakes for the lane's end"
        );
        let steering = at(end - 15.0, -1.0);
        let [zero, short, across] = [0.0, -1e-12, 1e-12].map(|d| command_aiming_at(d, &steering).input.steer_rad);
        assert!((zero - short).abs() < 1e-9, "{zero} vs {short}");
        assert!(
            (zero - across).abs() > 1e-3,
            "the look-ahead differs across the marking: {zero} vs {across}"
        );
    }

    /// Without a gap an intention holds the traffic speed by its speed gain.
    #[test]
    fn without_a_gap_an_intention_holds_the_traffic_speed() {
        let p = PlannerParams::default();
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let ego = BicycleState {
            x_m: 20.0,
            y_m: -1.85,
            speed_mps: 3.0,
            ..Default::default()
        };
        let c = command_limited(&p, &ego_model(), Controller::Intention(probe), &ego, None);
        let want = p.intentions[probe].speed_gain_per_s * (ego_model().road.traffic_speed_mps - 3.0);
        assert_eq!(c.binding, Limit::Nominal);
        assert!(
            (c.input.accel_mps2 - want).abs() < 1e-12,
            "{} vs {want}",
            c.input.accel_mps2
        );
    }

    /// The car ahead is the nearest strictly ahead of the point; with none
    /// there, whatever was known of one before is cleared.
    #[test]
    fn the_car_ahead_is_the_nearest_strictly_ahead_and_none_clears_it() {
        let mut ahead = car_at(2, 60.0);
        ahead.speed_mps = 3.0;
        ahead.accel_mps2 = -1.5;
        let cars = [car_at(0, 20.0), car_at(1, 40.0), ahead];
        let g = GapTrack::between(&cars[0], &cars[1]).with_car_ahead_of(40.0, &cars);
        assert_eq!(
            (g.ahead_rear_s_m, g.ahead_speed_mps, g.ahead_accel_mps2),
            (ahead.rear_s_m(), 3.0, -1.5),
            "the car exactly at 40 m is not ahead of it"
        );
        let none = g.with_car_ahead_of(60.0, &cars);
        assert_eq!(
            (none.ahead_rear_s_m, none.ahead_speed_mps, none.ahead_accel_mps2),
            (f64::INFINITY, 0.0, 0.0)
        );
    }

    #[test]
    fn the_nearest_gap_is_the_one_whose_centre_is_nearest_the_ego() {
        let cars = [car_at(0, 0.0), car_at(1, 20.0), car_at(2, 40.0), car_at(3, 60.0)];
        let centre = |ego_s_m: f64| nearest_gap(ego_s_m, &cars).map(|g| g.centre_s_m);
        assert_eq!(centre(45.0), Some(50.0));
        assert_eq!(centre(27.0), Some(30.0));
        assert_eq!(centre(-5.0), Some(10.0));
        assert_eq!(
            nearest_gap(10.0, &cars[..1]).map(|g| g.centre_s_m),
            None,
            "one car: no gap"
        );
    }

    /// Envelope network 2, every car blocks, 8 m/s, 3.6 m gaps, stop-and-go,
    /// depth 3 joint, seed 40001: standing across the marking under a fallback
    /// that only braked, the ego could not steer home and stood 4.5 s.
    #[test]
    fn a_standing_fallback_over_the_marking_rolls_home_but_not_into_the_car_ahead() {
        let p = PlannerParams::default();
        let clear = gap_with_car_ahead_at(f64::INFINITY);
        assert!(
            (fallback_at(&p, -0.5, 0.0, clear) - 0.5).abs() < 1e-12,
            "rolls from a standstill"
        );
        assert!((fallback_at(&p, -0.5, 0.6, clear) - 0.2).abs() < 1e-12, "up to 1 m/s");
        assert_eq!(
            fallback_at(&p, -0.5, 3.0, clear),
            -p.fallback_decel_mps2,
            "brakes above it"
        );
        // Front at 52.4; stopping 1 m behind a rear at 53.5 leaves 0.1 m.
        assert!(
            fallback_at(&p, -0.5, 0.6, gap_with_car_ahead_at(53.5)) < -1.0,
            "stops for the car ahead"
        );
        assert_eq!(fallback_at(&p, -1.85, 0.0, clear), 0.0, "in its own lane it stands");
        assert_eq!(fallback_at(&p, -0.5, 0.0, None), 0.0, "with no gap in sight it stands");
        let mut standing = PlannerParams::default();
        standing.robustness.fallback_roll_mps = 0.0;
        assert_eq!(
            fallback_at(&standing, -0.5, 0.0, clear),
            0.0,
            "fallback_roll_mps = 0 stands"
        );
    }

    /// Envelope network 3, nobody reacts, 5 m/s, 2.4 m gaps, stop-and-go, seed
    /// 60000: nearly merged at 10.7 m/s as the wave braked the car ahead, the
    /// ego fell back braking at 2 m/s² and ran into that car.
    #[test]
    fn the_fallback_brakes_as_hard_as_keeping_behind_the_car_ahead_in_its_path_needs() {
        let p = PlannerParams::default();
        // Front at 52.4; the car ahead's rear 3 m ahead at 2 m/s: 6 m/s to
        // shed within 2 m needs 9 m/s².
        let ahead = GapTrack {
            centre_s_m: 40.0,
            speed_mps: 5.0,
            follower_front_s_m: 40.0 - 5.0,
            follower_speed_mps: 0.0,
            ahead_rear_s_m: 55.4,
            ahead_speed_mps: 2.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        };
        assert!((fallback_at(&p, 0.9, 8.0, Some(ahead)) + 9.0).abs() < 1e-9);
        assert_eq!(
            fallback_at(&p, -1.85, 8.0, Some(ahead)),
            -p.fallback_decel_mps2,
            "not in its path"
        );
        let faster = Some(GapTrack {
            ahead_speed_mps: 9.0,
            ..ahead
        });
        assert_eq!(
            fallback_at(&p, 0.9, 8.0, faster),
            -p.fallback_decel_mps2,
            "it pulls away"
        );
        let far = Some(GapTrack {
            ahead_rear_s_m: 200.0,
            ..ahead
        });
        assert_eq!(fallback_at(&p, 0.9, 8.0, far), -p.fallback_decel_mps2, "far ahead");
    }

    /// Envelope network 3, paper thresholds, 2 m/s, 1.5 m gaps, stop-and-go,
    /// seed 60000: committing behind a gap leader that braked at 3.6 m/s² for
    /// the wave, the commit (which tracks the gap's centre) was predicted to run
    /// into it; nothing but backing out stayed admissible, and the ego gave up a
    /// 12 m gap whose follower was yielding.
    #[test]
    fn every_intention_brakes_to_keep_behind_the_car_ahead_in_its_path() {
        let p = PlannerParams::default();
        let model = ego_model();
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let gap = Some(GapTrack {
            centre_s_m: 52.0,
            speed_mps: 8.0,
            follower_front_s_m: 52.0 - 5.0,
            follower_speed_mps: 0.0,
            ahead_rear_s_m: 55.4,
            ahead_speed_mps: 2.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        });
        let at = |d_m: f64| {
            let ego = BicycleState {
                x_m: 50.0,
                y_m: d_m,
                speed_mps: 8.0,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(commit), &ego, gap).accel_mps2
        };
        assert!((at(1.0) + 9.0).abs() < 1e-9, "in its path: {}", at(1.0));
        assert!(
            at(-1.85) > -1.0,
            "beside its lane it only tracks the gap: {}",
            at(-1.85)
        );
        // Envelope network 1, nobody reacts, 2 m/s, 1.5 m gaps, stop-and-go,
        // depth 3, seed 40002: shedding only the speed excess, the fallback
        // braked no harder than the car ahead, which was braking at 3.3 m/s²
        // for the wave, and the excess never went; it touched that car.
        // At its speed 1 m behind a car braking at 3 m/s², the ego brakes as hard.
        let braking = Some(GapTrack {
            centre_s_m: 52.0,
            speed_mps: 6.0,
            follower_front_s_m: 52.0 - 5.0,
            follower_speed_mps: 0.0,
            ahead_rear_s_m: 53.4,
            ahead_speed_mps: 6.0,
            ahead_accel_mps2: -3.0,
            ahead_side_d_m: f64::INFINITY,
        });
        let ego = BicycleState {
            x_m: 50.0,
            y_m: 1.0,
            speed_mps: 6.0,
            ..Default::default()
        };
        let a = command(&p, &model, Controller::Intention(commit), &ego, braking).accel_mps2;
        assert!((a + 3.0).abs() < 1e-9, "{a}");
        let fallback = command(&p, &model, Controller::Fallback, &ego, braking).accel_mps2;
        assert!((fallback + 3.0).abs() < 1e-9, "{fallback}");
    }

    /// The probe's acceleration for an ego at `d_m` and `speed_mps`, centre at
    /// s = 50, waiting for a gap 10 m behind that moves at 2 m/s.
    fn probe_accel_at(d_m: f64, speed_mps: f64, ahead_rear_s_m: f64) -> f64 {
        let p = PlannerParams::default();
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let ego = BicycleState {
            x_m: 50.0,
            y_m: d_m,
            speed_mps,
            ..Default::default()
        };
        let gap = GapTrack {
            centre_s_m: 40.0,
            speed_mps: 2.0,
            follower_front_s_m: 40.0 - 5.0,
            follower_speed_mps: 0.0,
            ahead_rear_s_m,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        };
        command(&p, &ego_model(), Controller::Intention(probe), &ego, Some(gap)).accel_mps2
    }

    #[test]
    fn waiting_for_a_gap_behind_the_ego_rolls_to_steer_and_stands_once_at_its_offset() {
        let p = PlannerParams::default();
        let probe_d = p
            .intentions
            .iter()
            .find(|i| i.name == "probe")
            .expect("probe")
            .lateral_d_m;
        // Far from its offset it keeps `roll_share` of the gap's speed.
        let rolling = probe_accel_at(-1.85, 0.0, f64::INFINITY);
        assert!((rolling - p.robustness.roll_share * 2.0).abs() < 1e-12, "{rolling}");
        // At its offset it needs no steering: it stands and lets the traffic pass.
        assert!(probe_accel_at(probe_d, 0.0, f64::INFINITY) <= 0.0);
        // Half-way in the fade: half the roll.
        let half = probe_accel_at(probe_d - p.robustness.roll_until_m / 2.0, 0.0, f64::INFINITY);
        assert!((half - p.robustness.roll_share * 2.0 / 2.0).abs() < 1e-9, "{half}");
    }

    /// The probe's lateral error to its offset after `seconds` of driving it
    /// from d = −1.6 at 1 m/s (its gap beside it, at 1 m/s too), with a
    /// pure-pursuit look-ahead floor of `lookahead_min_m`.
    fn probe_error_after(lookahead_min_m: f64, seconds: f64) -> f64 {
        let mut p = PlannerParams::default();
        p.robustness.steer_lookahead_min_m = lookahead_min_m;
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let target = p.intentions[probe].lateral_d_m;
        let model = ego_model();
        let mut ego = BicycleState {
            x_m: 50.0,
            y_m: -1.6,
            speed_mps: 1.0,
            ..Default::default()
        };
        let mut gap = GapTrack {
            centre_s_m: 50.0,
            speed_mps: 1.0,
            follower_front_s_m: 45.0,
            follower_speed_mps: 1.0,
            ahead_rear_s_m: f64::INFINITY,
            ahead_speed_mps: 1.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        };
        for _ in 0..(seconds / 0.1).round() as usize {
            let input = command(&p, &model, Controller::Intention(probe), &ego, Some(gap));
            ego = model.bike.step(&ego, input, 0.1);
            gap.centre_s_m += gap.speed_mps * 0.1;
            gap.follower_front_s_m += gap.speed_mps * 0.1;
        }
        (ego.y_m - target).abs()
    }

    /// Envelope network 2, 1 m/s, stop-and-go, seed 120002: with the default
    /// 6 m look-ahead floor the ego took 56 s to steer from −1.6 to its probe.
    /// The floor sets how fast a slow ego steers: a shorter one gets there in
    /// fewer metres of travel (`steer_lookahead_min_m`).
    #[test]
    fn at_low_speed_the_look_ahead_floor_sets_how_fast_the_ego_steers_to_its_offset() {
        let (short, default) = (probe_error_after(4.0, 10.0), probe_error_after(6.0, 10.0));
        assert!(
            short < default * 0.8,
            "after 10 m: {short:.3} m with 4 m, {default:.3} m with 6 m"
        );
        assert!(default < 1.4, "it steers at all: {default:.3} m");
    }

    /// Envelope network 2, paper thresholds, 5 m/s, 1.5 m gaps, stop-and-go,
    /// depth 3, seed 40002: over the marking in its gap, the ego rolled at 1 cm/s
    /// into the standing gap leader 9 cm ahead.
    #[test]
    fn the_roll_never_drives_into_the_car_ahead_whose_path_the_ego_is_in() {
        // Front at 52.4, the car ahead's rear at 52.5: in its path, it brakes.
        assert!(probe_accel_at(1.0, 0.01, 52.5) < 0.0);
        // With the car ahead 20 m away it still rolls.
        assert!(probe_accel_at(1.0, 0.0, 72.4) > 0.0);
        // Beside the car ahead's lane (its own lane), the car ahead is not in its path.
        assert!(probe_accel_at(-1.85, 0.0, 52.5) > 0.0);
    }

    /// Envelope network 2, paper thresholds, 8 m/s, 1.5 m gaps, stop-and-go,
    /// depth 1 joint, seed 40002: committing 10 m before its lane's end, the ego
    /// stopped against the end with its body 0.18 m short of the marking, where a
    /// standing car cannot steer, and stood there to the timeout.
    #[test]
    fn near_its_lane_end_a_move_into_the_target_lane_steers_harder() {
        let p = PlannerParams::default();
        let model = ego_model();
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let steer_at = |s_m: f64| {
            let ego = BicycleState {
                x_m: s_m,
                y_m: -0.7,
                speed_mps: 2.0,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(commit), &ego, None).steer_rad
        };
        let far = steer_at(100.0);
        let near = steer_at(200.0 - 2.4 - 9.0);
        assert!(far > 0.0 && near > 1.5 * far, "far {far}, near {near}");
        // A waiting intention (into no lane) before its line keeps its look-ahead.
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let ego = BicycleState {
            x_m: 200.0 - 2.4 - p.robustness.stop_margin_m - 0.5,
            y_m: -0.7,
            speed_mps: 2.0,
            ..Default::default()
        };
        let far_ego = BicycleState { x_m: 100.0, ..ego };
        assert_eq!(
            command(&p, &model, Controller::Intention(probe), &ego, None).steer_rad,
            command(&p, &model, Controller::Intention(probe), &far_ego, None).steer_rad
        );
    }

    /// Envelope network 4 (4 lanes, 3.3 m, 180 m zone), paper thresholds, 8 m/s,
    /// 4.8 m gaps, stop-and-go, depth 3 joint, seed 300000: committing from a
    /// stand 5.4 m before its lane's end, the ego steered to 32° and stopped with
    /// its centre 2.9 m before the end, where the wall stops a body aligned with
    /// the road, though the part of its body still in the ego lane was 2.2 m
    /// before it; a standing car cannot steer, and it stood there to the timeout.
    #[test]
    fn a_body_yawed_across_the_marking_meets_the_wall_with_its_part_in_the_ego_lane() {
        let p = PlannerParams::default();
        let model = ego_model();
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let accel_at = |x_m: f64, heading_rad: f64| {
            let ego = BicycleState {
                x_m,
                y_m: 0.6,
                heading_rad,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(commit), &ego, None).accel_mps2
        };
        // Where the wall stops the centre of a body aligned with the road.
        let stop_centre = 200.0 - WALL_MARGIN_M - model.length_m / 2.0;
        assert_eq!(
            accel_at(stop_centre - 0.01, 0.0),
            f64::NEG_INFINITY,
            "aligned: at the wall"
        );
        assert!(accel_at(stop_centre - 0.01, 0.566) > 0.0, "yawed: room before the wall");
        // Once its part in the ego lane reaches the wall's margin, it stops too.
        let body = EgoBody::new(0.0, 0.6, 0.566, model.length_m, model.width_m);
        let part_ahead_of_centre = body.ego_lane_part_front_s_m().expect("the rear is in the ego lane");
        let at_its_wall = 200.0 - WALL_MARGIN_M - part_ahead_of_centre + 0.01;
        assert_eq!(accel_at(at_its_wall, 0.566), f64::NEG_INFINITY);
    }

    /// Envelope network 1, paper thresholds, 8 m/s, 3.6 m gaps, stop-and-go,
    /// depth 3 joint, seed 40002: a commit begun at the waiting line was given
    /// up 1.1 m past it, at d = −1.49; past the line every waiting intention
    /// braked to a standstill, so none could steer to its offset, and the ego
    /// stood there, out of reach of almost every car's thresholds, to the timeout.
    #[test]
    fn past_its_waiting_line_a_waiting_intention_creeps_to_its_offset_within_half_the_reserve() {
        let p = PlannerParams::default();
        let model = ego_model();
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let probe_d = p.intentions[probe].lateral_d_m;
        let line = 200.0 - p.robustness.stop_margin_m - 2.4;
        // The gap is 10 m behind and stands: before its line the ego stands too.
        let standing_gap = |x_m: f64| standing_gap(x_m - 10.0, x_m - 15.0);
        let at = |x_m: f64, d_m: f64| {
            let ego = BicycleState {
                x_m,
                y_m: d_m,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(probe), &ego, Some(standing_gap(x_m)))
        };
        assert!(
            at(line - 1.0, -1.5).accel_mps2 <= 0.0,
            "before the line it waits standing"
        );
        let past = at(line + 1.1, -1.5);
        assert!(past.accel_mps2 > 0.0, "past it, it creeps: {}", past.accel_mps2);
        let far = at(100.0, -1.5).steer_rad;
        assert!(
            past.steer_rad > 1.2 * far,
            "and steers within the room left: {} vs {far}",
            past.steer_rad
        );
        assert!(at(line + 1.1, probe_d).accel_mps2 <= 0.0, "at its offset it stands");
        let half = 200.0 - p.robustness.stop_margin_m / 2.0 - 2.4;
        assert!(at(half, -1.5).accel_mps2 < 0.0, "and never beyond half the reserve");
        // The fallback and a move into the target lane are not waiting.
        let creeping = BicycleState {
            x_m: line + 1.1,
            y_m: -1.5,
            speed_mps: 0.5,
            ..Default::default()
        };
        assert!(command(&p, &model, Controller::Fallback, &creeping, Some(standing_gap(line))).accel_mps2 < 0.0);
    }

    /// Envelope network 3, paper thresholds, 5 m/s, 3.6 m gaps, stop-and-go,
    /// depth 3 joint, seed 40001: a car that yielded stopped with its front
    /// 1.2 m ahead of the ego's rear and a 20 m gap open ahead of it. The ego
    /// stood at its waiting line, where every move into that gap steered its
    /// body into the yielding car, to the timeout. A follower that moves on is
    /// not waited beside: the gap comes to the ego.
    #[test]
    fn a_waiting_intention_pulls_ahead_of_its_gaps_follower_within_half_the_reserve() {
        let p = PlannerParams::default();
        let model = ego_model();
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let line = 200.0 - p.robustness.stop_margin_m - 2.4;
        let half = 200.0 - p.robustness.stop_margin_m / 2.0 - 2.4;
        // A standing gap whose follower's front is at `front_m`, open 20 m ahead.
        let gap = |front_m: f64| standing_gap(front_m + 10.0, front_m);
        let accel_with = |x_m: f64, g: GapTrack| {
            let ego = BicycleState {
                x_m,
                y_m: p.intentions[probe].lateral_d_m,
                ..Default::default()
            };
            command(&p, &model, Controller::Intention(probe), &ego, Some(g)).accel_mps2
        };
        let accel_at = |x_m: f64, front_m: f64| accel_with(x_m, gap(front_m));
        // The follower's front 1.2 m ahead of the ego's rear at the line.
        let beside = line - 2.4 + 1.2;
        assert!(accel_at(line, beside) > 0.0, "beside the follower it rolls on");
        let clear = beside + FALLBACK_GAP_M + 2.4;
        assert!(accel_at(clear, beside) <= 0.0, "its rear 1 m ahead of it, it stands");
        assert!(
            accel_at(line, line - 10.0) <= 0.0,
            "a follower behind: it waits at the line"
        );
        let moving = GapTrack {
            follower_speed_mps: p.robustness.fallback_roll_mps,
            ..gap(beside)
        };
        assert!(
            accel_with(line, moving) <= 0.0,
            "a follower that moves on: it waits at the line"
        );
        assert!(
            accel_at(half - 0.3, half) > 0.0 && accel_at(half, half) <= 0.0,
            "never beyond half the reserve"
        );
    }

    /// Envelope network 1, paper thresholds, 5 m/s, 3.6 m gaps, stop-and-go,
    /// depth 2, seed 40002: committed, the ego stood 1 m behind the standing gap
    /// leader with its heading 0.2 rad and its rear corner 3 cm short of the
    /// marking for 10 s. Across the marking in a standing gap a move into the
    /// target lane now creeps on to `CREEP_GAP_M` behind the car ahead; a body
    /// beyond the marking, or a waiting intention, stands.
    #[test]
    fn a_commit_across_the_marking_creeps_on_in_a_standing_gap_to_half_a_metre_behind_the_car_ahead() {
        let p = PlannerParams::default();
        let model = ego_model();
        let commit = p.intentions.iter().position(|i| i.name == "commit").expect("commit");
        let probe = p.intentions.iter().position(|i| i.name == "probe").expect("probe");
        let leader_rear = 60.0;
        // The ego's centre when its front is `room_m` behind the leader's rear.
        let centre = |room_m: f64| leader_rear - room_m - model.length_m / 2.0;
        // A standing gap centred where the ego stands 0.9 m behind its leader:
        // tracking it asks for nothing.
        let gap = GapTrack {
            ahead_rear_s_m: leader_rear,
            ..standing_gap(centre(0.9), centre(0.9) - 3.4)
        };
        let at = |room_m: f64, d_m: f64, heading_rad: f64| BicycleState {
            x_m: centre(room_m),
            y_m: d_m,
            heading_rad,
            ..Default::default()
        };
        let accel =
            |c: usize, ego: &BicycleState| command(&p, &model, Controller::Intention(c), ego, Some(gap)).accel_mps2;
        assert!(
            accel(commit, &at(0.9, 1.38, 0.2)) > 0.0,
            "0.9 m behind it, it creeps on"
        );
        assert!(
            accel(commit, &at(CREEP_GAP_M, 1.38, 0.2)) <= 0.0,
            "it stops half a metre behind it"
        );
        assert!(
            accel(commit, &at(0.9, 1.85, 0.0)) <= 0.0,
            "beyond the marking it stands"
        );
        assert!(
            accel(probe, &at(0.9, -0.1, 0.2)) <= 0.0,
            "a waiting intention does not creep"
        );
    }

    #[test]
    fn the_car_ahead_is_the_nearest_in_front_of_the_ego_centre() {
        let cars = [car_at(0, 30.0), car_at(1, 49.0), car_at(2, 60.0), car_at(3, 80.0)];
        let gap = GapTrack::between(&cars[0], &cars[1]);
        let ahead = gap.with_car_ahead_of(50.0, &cars);
        assert_eq!((ahead.ahead_rear_s_m, ahead.ahead_speed_mps), (60.0 - 2.4, 5.0));
        assert_eq!(gap.with_car_ahead_of(90.0, &cars).ahead_rear_s_m, f64::INFINITY);
        assert_eq!(ahead.centre_s_m, gap.centre_s_m, "the gap itself is kept");
    }
}
