//! The ego controller's robustness rules as named limits. The paper's controller
//! (PLANNER.md §4.5: track the target gap, steer to the intention's lateral
//! target; the fallback brakes home) gives the nominal acceleration. Each rule
//! that soaking found is a floor (the ego keeps at least this acceleration: a
//! standing car cannot steer) or a ceiling (at most this: a car ahead in its
//! path, the end of its lane, its waiting line). `intentions::command` clamps the
//! nominal acceleration between them and reports the [`Limit`] that bound it.

use super::intentions::{EgoModel, GapTrack};
use super::params::{IntentionSpec, PlannerParams};
use crate::geom::contact::{in_path, in_path_of_side, reach_d_m, trailing_d_m, EgoBody};
use crate::vehicle::bicycle::BicycleState;
use crate::vehicle::tracking::accel_to_stop_at;

/// How far before the end of the ego lane an ego still partly in it must stop, m.
pub const WALL_MARGIN_M: f64 = 0.5;

/// How far behind the car ahead a backing-out fallback stops, m.
pub const FALLBACK_GAP_M: f64 = 1.0;

/// How far behind the car ahead a move into the target lane creeps while the
/// body is still across the marking and the gap stands or crawls, m: closer
/// than the fallback's stop (every centimetre of travel straightens the body),
/// well outside the safety margin.
pub const CREEP_GAP_M: f64 = 0.5;

/// Near its lane's end a move into the target lane looks ahead at most the room
/// left divided by this (the lateral error decays about e-fold per look-ahead).
const END_LOOKAHEADS: f64 = 3.0;

/// The shortest such look-ahead, m.
const MIN_END_LOOKAHEAD_M: f64 = 2.0;

/// How far past its waiting line the ego must be for a waiting intention to
/// creep on instead of standing at the line, m (stopping there is exact to a
/// few centimetres).
const OVERSHOOT_M: f64 = 0.1;

/// A car ahead decelerating harder than this is braking, m/s².
const BRAKING_MPS2: f64 = 0.1;

/// The least room [`car_ahead`] assumes, m.
const MIN_CLOSING_ROOM_M: f64 = 0.1;

/// Within [`MIN_CLOSING_ROOM_M`] of its point behind the car ahead, the ego
/// matches that car's speed within this time at the least, s.
const MATCH_AT_THE_POINT_S: f64 = 0.5;

/// Inside its point behind the car ahead, the ego drives slower than that car
/// by the depth it is inside divided by this, s: back at its point in about
/// this time.
const REOPEN_S: f64 = 4.0;

/// Gain of the backing-out fallback's roll on its speed error, 1/s.
const ROLL_GAIN_PER_S: f64 = 0.5;

/// Deceleration below which a stop is not yet braked for, m/s² (the stops'
/// comfort threshold of [`accel_to_stop_at`]).
const STOP_COMFORT_MPS2: f64 = 0.5;

/// The deceleration at which a leading intention starts braking for its
/// waiting line, m/s² (a firm, comfortable stop).
pub const LEAD_STOP_MPS2: f64 = 2.0;

/// A named rule on the ego's acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, strum::IntoStaticStr, strum::VariantArray)]
#[strum(serialize_all = "snake_case")]
pub enum Limit {
    /// None bound: the nominal command (gap tracking; the fallback's braking).
    Nominal,
    /// Floor: a waiting intention away from its offset keeps `roll_share` of its
    /// gap's speed, so it can still steer while the gap catches up.
    Roll,
    /// Floor: a move into the target lane with its body across the marking
    /// creeps on at `fallback_roll_mps` in a gap that stands or crawls.
    Creep,
    /// Floor: a waiting intention past its waiting line creeps to its offset.
    Overshoot,
    /// Floor: the fallback with its body over the marking rolls home at
    /// `fallback_roll_mps` instead of standing.
    FallbackRoll,
    /// Ceiling on a floor: the roll or creep stops short of the car ahead.
    RollStop,
    /// Ceiling: with its body in the path of the target-lane car ahead, the ego
    /// sheds its speed excess over that car and stops behind where it would stop.
    CarAhead,
    /// Ceiling: the part of the body still in the ego lane stops
    /// [`WALL_MARGIN_M`] before the lane's end.
    LaneEndWall,
    /// Ceiling: a waiting intention stops at its waiting line (half the
    /// reserve before the lane's end once past it).
    WaitingLine,
}

impl Limit {
    /// The name in decision records and traces (`nominal`, `car_ahead`, …).
    #[inline]
    pub fn name(self) -> &'static str {
        self.into()
    }
}

/// An acceleration (m/s²) and the limit that set it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bound {
    /// The acceleration, m/s².
    pub accel_mps2: f64,
    /// What set it.
    pub limit: Limit,
}

impl Bound {
    /// `accel_mps2`, set by `limit`.
    #[inline]
    pub fn new(accel_mps2: f64, limit: Limit) -> Self {
        Self { accel_mps2, limit }
    }

    /// The nominal acceleration, m/s².
    #[inline]
    pub fn nominal(accel_mps2: f64) -> Self {
        Self::new(accel_mps2, Limit::Nominal)
    }

    /// Raised to `floor` where that is higher.
    #[inline]
    pub fn at_least(self, floor: Option<Bound>) -> Self {
        match floor {
            Some(f) => self.replaced_by(self.accel_mps2.max(f.accel_mps2), f.limit),
            None => self,
        }
    }

    /// Lowered to `ceiling` where that is lower.
    #[inline]
    pub fn at_most(self, ceiling: Option<Bound>) -> Self {
        match ceiling {
            Some(c) => self.replaced_by(self.accel_mps2.min(c.accel_mps2), c.limit),
            None => self,
        }
    }

    #[inline]
    fn replaced_by(self, accel_mps2: f64, limit: Limit) -> Self {
        if accel_mps2 == self.accel_mps2 {
            self
        } else {
            Self { accel_mps2, limit }
        }
    }
}

/// What the limits read off the ego and its target gap at one instant.
#[derive(Debug, Clone, Copy)]
pub struct Situation<'a> {
    /// The planner's parameters.
    pub p: &'a PlannerParams,
    /// The ego's fixed data and the road.
    pub model: &'a EgoModel,
    /// The ego, road frame.
    pub ego: &'a BicycleState,
    /// The target gap as tracked (None: no gap in sight).
    pub gap: Option<GapTrack>,
    /// Some of the body (centre ± half the width) is in the ego lane.
    pub in_ego_lane: bool,
    /// How far towards the target lane the body reaches, m.
    pub reach_m: f64,
    /// The body is in the path of the target-lane cars.
    pub in_its_path: bool,
    /// Where a waiting intention's centre waits ([`waiting_line_s_m`]), m.
    pub waiting_line_s_m: f64,
}

impl<'a> Situation<'a> {
    /// The situation of `ego` tracking `gap`.
    #[inline]
    pub fn new(p: &'a PlannerParams, model: &'a EgoModel, ego: &'a BicycleState, gap: Option<GapTrack>) -> Self {
        let reach_m = reach_d_m(ego.y_m, ego.heading_rad, model.length_m, model.width_m);
        Self::with_reach(p, model, ego, gap, reach_m)
    }

    /// [`Situation::new`] given the body's [`reach_d_m`], m.
    #[inline]
    pub fn with_reach(
        p: &'a PlannerParams,
        model: &'a EgoModel,
        ego: &'a BicycleState,
        gap: Option<GapTrack>,
        reach_m: f64,
    ) -> Self {
        Self {
            p,
            model,
            ego,
            gap,
            in_ego_lane: ego.y_m - model.width_m / 2.0 < 0.0,
            reach_m,
            in_its_path: in_path(reach_m, model.road.target_lane_d_m, model.width_m),
            waiting_line_s_m: waiting_line_s_m(p, model, gap),
        }
    }

    /// A waiting intention (`spec` into no lane) is past its line: a move into
    /// the target lane was given up there.
    #[inline]
    pub fn overshot(&self, spec: &IntentionSpec) -> bool {
        spec.lateral_d_m <= 0.0 && self.in_ego_lane && self.ego.x_m > self.waiting_line_s_m + OVERSHOOT_M
    }

    /// A move into the target lane (`spec`) with the body across the marking in
    /// a gap that stands or crawls: it creeps on ([`Limit::Creep`]).
    #[inline]
    pub fn creeping(&self, spec: &IntentionSpec) -> bool {
        spec.lateral_d_m > 0.0
            && self.in_its_path
            && self
                .gap
                .is_some_and(|g| g.speed_mps < self.p.robustness.fallback_roll_mps)
            && trailing_d_m(self.ego.y_m, self.reach_m) < 0.0
    }
}

/// The fallback's nominal acceleration: brake at `fallback_decel_mps2`, m/s².
#[inline]
pub fn fallback_brake(s: &Situation) -> f64 {
    if s.ego.speed_mps > 0.0 {
        -s.p.fallback_decel_mps2
    } else {
        0.0
    }
}

/// [`Limit::FallbackRoll`]: with any of its body over the marking and a gap in
/// sight, below `fallback_roll_mps` the fallback rolls at that speed.
#[inline]
pub fn fallback_roll(s: &Situation) -> Option<Bound> {
    let over = s.ego.y_m + s.model.width_m / 2.0 > 0.0;
    (s.gap.is_some() && over && s.ego.speed_mps < s.p.robustness.fallback_roll_mps).then(|| {
        Bound::new(
            ROLL_GAIN_PER_S * (s.p.robustness.fallback_roll_mps - s.ego.speed_mps),
            Limit::FallbackRoll,
        )
    })
}

/// The floor of an intention tracking a gap ([`Limit::Roll`],
/// [`Limit::Creep`], [`Limit::Overshoot`]): it keeps rolling at a speed that
/// fades with its distance to its offset (`steering_share`), so it can steer;
/// `overshot` and `creeping` as [`Situation::overshot`] and [`Situation::creeping`] say.
#[inline]
pub fn intention_floor(
    s: &Situation,
    spec: &IntentionSpec,
    g: &GapTrack,
    steering_share: f64,
    (overshot, creeping): (bool, bool),
) -> Bound {
    let (speed, limit) = if overshot {
        (s.p.robustness.fallback_roll_mps * steering_share, Limit::Overshoot)
    } else {
        let roll = s.p.robustness.roll_share * steering_share * g.speed_mps;
        if creeping {
            let speed = roll.max(s.p.robustness.fallback_roll_mps * steering_share);
            (speed, if speed == roll { Limit::Roll } else { Limit::Creep })
        } else {
            (roll, Limit::Roll)
        }
    };
    Bound::new(spec.speed_gain_per_s * (speed - s.ego.speed_mps), limit)
}

/// How much of its roll an intention keeps: its lateral error over
/// `roll_until_m`, at most 1 (once at its offset it needs no steering and may stand).
#[inline]
pub fn steering_share(p: &PlannerParams, spec: &IntentionSpec, ego: &BicycleState) -> f64 {
    let error = (spec.lateral_d_m - ego.y_m).abs();
    if p.robustness.roll_until_m > 0.0 {
        (error / p.robustness.roll_until_m).min(1.0)
    } else {
        1.0
    }
}

/// [`Limit::RollStop`]: the braking that stops the ego's front `behind_m`
/// behind the rear of the car ahead in the gap track (None: none needed yet).
#[inline]
pub fn roll_stop(s: &Situation, behind_m: f64) -> Option<Bound> {
    let g = s.gap?;
    let stop = g.ahead_rear_s_m - behind_m - s.model.length_m / 2.0;
    accel_to_stop_at(s.ego.x_m, s.ego.speed_mps, stop, STOP_COMFORT_MPS2).map(|a| Bound::new(a, Limit::RollStop))
}

/// [`Limit::CarAhead`]: with the body in its path (that of a car of the ego's
/// width in the target lane, or the car ahead's own where that is wider), the
/// braking (m/s², < 0) that keeps the ego's front `behind_m` behind the rear
/// of the car ahead: it sheds the ego's speed excess over that car within the
/// room to that point and, while that car brakes, stops behind where that car
/// would stop at its present deceleration (at least [`MIN_CLOSING_ROOM_M`] of
/// room is assumed, so a small excess close behind it is shed gently; at the
/// point, within [`MATCH_AT_THE_POINT_S`]; inside it, falling back to it within
/// about [`REOPEN_S`]). None
/// when neither applies, the body is beside its path or there is no car ahead.
#[inline]
pub fn car_ahead(s: &Situation, behind_m: f64) -> Option<Bound> {
    let g = s
        .gap
        .filter(|g| (s.in_its_path || in_path_of_side(s.reach_m, g.ahead_side_d_m)) && g.ahead_rear_s_m.is_finite())?;
    let (ego, length_m) = (s.ego, s.model.length_m);
    let room = g.ahead_rear_s_m - behind_m - (ego.x_m + length_m / 2.0);
    // Inside its point (steered into the car's path closer than `behind_m`
    // behind it) a moving ego falls back to it, not merely holds its place:
    // held, a car ahead that slows by hundredths of a m/s² closes the rest.
    // A standing one stays (the roll's stop keeps it there).
    let inside_m = if ego.speed_mps > 0.0 { (-room).max(0.0) } else { 0.0 };
    let excess = ego.speed_mps - g.ahead_speed_mps + inside_m / REOPEN_S;
    let closing = if excess <= 0.0 {
        0.0
    } else if room > MIN_CLOSING_ROOM_M {
        excess * excess / (2.0 * room)
    } else {
        // At (or inside) the point: no more closing. The gentle shedding alone
        // lets a car ahead that slows by hundredths of a m/s² draw the ego
        // on, a few centimetres a second, into its rear.
        (excess * excess / (2.0 * MIN_CLOSING_ROOM_M)).max(excess / MATCH_AT_THE_POINT_S)
    };
    let stopping = if g.ahead_accel_mps2 < -BRAKING_MPS2 && ego.speed_mps > 0.0 {
        let its_stop = g.ahead_speed_mps * g.ahead_speed_mps / (2.0 * -g.ahead_accel_mps2);
        ego.speed_mps * ego.speed_mps / (2.0 * (room + its_stop).max(MIN_CLOSING_ROOM_M))
    } else {
        0.0
    };
    let needed = closing.max(stopping);
    (needed > 0.0).then_some(Bound::new(-needed, Limit::CarAhead))
}

/// [`Limit::LaneEndWall`]: the braking that stops the part of the body still
/// in the ego lane [`WALL_MARGIN_M`] before the lane's end (None: none
/// needed, or the body is wholly beyond the marking). Yawed across the
/// marking, that part ends well behind the front; a standing car cannot steer,
/// so stopping the front there would hold it across the marking for good. No
/// part of the body reaches further than half its diagonal from the centre:
/// while even that stop needs no braking, the exact one needs none, and the
/// box is not built (most steps of a rollout).
#[inline]
pub fn lane_end_wall(s: &Situation) -> Option<Bound> {
    let (model, ego) = (s.model, s.ego);
    let wall_s = model.road.ego_lane_end_s_m - WALL_MARGIN_M;
    let half_diagonal = model.length_m.hypot(model.width_m) / 2.0;
    accel_to_stop_at(ego.x_m, ego.speed_mps, wall_s - half_diagonal, STOP_COMFORT_MPS2)?;
    let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, model.length_m, model.width_m);
    let part_front = body.ego_lane_part_front_s_m()?;
    accel_to_stop_at(
        ego.x_m,
        ego.speed_mps,
        ego.x_m + (wall_s - part_front),
        STOP_COMFORT_MPS2,
    )
    .map(|a| Bound::new(a, Limit::LaneEndWall))
}

/// [`Limit::WaitingLine`]: while some of its body is in the ego lane, a waiting
/// intention's centre stops at its waiting line — or, once past it
/// (`overshot`), [`last_waiting_margin_m`] before the lane's end. A leading
/// intention (`leads`) brakes for it only once it must brake at
/// [`LEAD_STOP_MPS2`]: it keeps its speed, and its place ahead of the follower, longer.
#[inline]
pub fn waiting_line(s: &Situation, overshot: bool, leads: bool) -> Option<Bound> {
    if !s.in_ego_lane {
        return None;
    }
    let (p, model) = (s.p, s.model);
    let end = model.road.ego_lane_end_s_m;
    let margin = if overshot {
        last_waiting_margin_m(p)
    } else {
        end - model.length_m / 2.0 - s.waiting_line_s_m
    };
    let stop_centre = end - margin - model.length_m / 2.0;
    let comfort = if leads { LEAD_STOP_MPS2 } else { STOP_COMFORT_MPS2 };
    accel_to_stop_at(s.ego.x_m, s.ego.speed_mps, stop_centre, comfort).map(|a| Bound::new(a, Limit::WaitingLine))
}

/// The steering look-ahead's ceiling, m: a move into the target lane with the
/// body still in the ego lane, or a waiting intention past its line
/// (`overshot`), steers within the room left before the lane's end (∞ otherwise).
#[inline]
pub fn end_lookahead_max_m(s: &Situation, into_target_lane: bool, overshot: bool) -> f64 {
    if s.in_ego_lane && (into_target_lane || overshot) {
        let room = s.model.road.ego_lane_end_s_m - (s.ego.x_m + s.model.length_m / 2.0);
        (room / END_LOOKAHEADS).max(MIN_END_LOOKAHEAD_M)
    } else {
        f64::INFINITY
    }
}

/// Where a waiting intention's centre stops before the end of the ego lane,
/// m: `stop_margin_m` before it — or, while the target gap's follower is slower
/// than `fallback_roll_mps` (it stands or crawls), further on, up to
/// [`last_waiting_margin_m`] before it, as far as the ego's rear must be to be
/// `FALLBACK_GAP_M` ahead of that follower. A yielding follower can stop beside
/// the ego's rear with its gap open ahead; from beside it, a move into the gap
/// would steer the body into it, so the ego waits where that move is clear.
#[inline]
pub fn waiting_line_s_m(p: &PlannerParams, model: &EgoModel, gap: Option<GapTrack>) -> f64 {
    let end = model.road.ego_lane_end_s_m - model.length_m / 2.0;
    let line = end - p.robustness.stop_margin_m;
    match gap {
        Some(g) if g.follower_speed_mps < p.robustness.fallback_roll_mps => {
            line.max((g.follower_front_s_m + FALLBACK_GAP_M + model.length_m / 2.0).min(end - last_waiting_margin_m(p)))
        }
        _ => line,
    }
}

/// The least room a waiting intention keeps before the end of the ego lane: half
/// of `stop_margin_m` (at least `WALL_MARGIN_M`), m.
#[inline]
pub fn last_waiting_margin_m(p: &PlannerParams) -> f64 {
    (p.robustness.stop_margin_m / 2.0).max(WALL_MARGIN_M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geom::contact::IN_PATH_MARGIN_M;
    use crate::planner::intentions::{command_limited, Controller};
    use crate::test_support::ego_model;

    /// The limit that binds `name`'s command (`fallback` for the fallback) for
    /// an ego at (`x_m`, `y_m`) with `heading_rad` and `speed_mps` tracking `gap`.
    fn binding(name: &str, (x_m, y_m, heading_rad, speed_mps): (f64, f64, f64, f64), gap: Option<GapTrack>) -> Limit {
        let p = PlannerParams::default();
        let controller = match p.intentions.iter().position(|i| i.name == name) {
            Some(i) => Controller::Intention(i),
            None => Controller::Fallback,
        };
        let ego = BicycleState {
            x_m,
            y_m,
            heading_rad,
            speed_mps,
            ..Default::default()
        };
        command_limited(&p, &ego_model(), controller, &ego, gap).binding
    }

    /// A gap centred at `centre_s_m` moving at `speed_mps` whose follower's
    /// front is 5 m behind that centre, with the car ahead's rear at
    /// `ahead_rear_s_m` (∞: none), standing.
    fn gap(centre_s_m: f64, speed_mps: f64, ahead_rear_s_m: f64) -> Option<GapTrack> {
        Some(GapTrack {
            centre_s_m,
            speed_mps,
            follower_front_s_m: centre_s_m - 5.0,
            follower_speed_mps: speed_mps,
            ahead_rear_s_m,
            ahead_speed_mps: 0.0,
            ahead_accel_mps2: 0.0,
            ahead_side_d_m: f64::INFINITY,
        })
    }

    #[test]
    fn a_bound_keeps_its_limit_unless_the_other_side_moves_it() {
        let a = Bound::nominal(1.0);
        assert_eq!(a.at_least(Some(Bound::new(0.5, Limit::Roll))), a);
        assert_eq!(a.at_least(Some(Bound::new(1.0, Limit::Roll))), a, "a tie keeps it");
        assert_eq!(
            a.at_least(Some(Bound::new(2.0, Limit::Roll))),
            Bound::new(2.0, Limit::Roll)
        );
        assert_eq!(a.at_most(Some(Bound::new(2.0, Limit::CarAhead))), a);
        assert_eq!(
            a.at_most(Some(Bound::new(-1.0, Limit::CarAhead))),
            Bound::new(-1.0, Limit::CarAhead)
        );
        assert_eq!(a.at_most(None).at_least(None), a);
        let names: Vec<&str> = <Limit as strum::VariantArray>::VARIANTS
            .iter()
            .map(|l| l.name())
            .collect();
        assert!(
            names.contains(&"lane_end_wall") && names.contains(&"nominal"),
            "{names:?}"
        );
    }

    #[test]
    fn tracking_a_gap_ahead_in_the_open_no_limit_binds() {
        assert_eq!(
            binding("commit", (50.0, -1.85, 0.0, 5.0), gap(52.0, 5.0, f64::INFINITY)),
            Limit::Nominal
        );
    }

    #[test]
    fn the_roll_binds_while_a_waiting_intention_waits_for_a_gap_behind_it() {
        // Tracking a gap 10 m behind would brake; it rolls at 0.3 of the gap's speed.
        assert_eq!(
            binding("probe", (50.0, -1.85, 0.0, 0.0), gap(40.0, 2.0, f64::INFINITY)),
            Limit::Roll
        );
        assert_eq!(
            binding("probe", (50.0, -1.85, 0.0, 0.0), gap(60.0, 2.0, f64::INFINITY)),
            Limit::Nominal
        );
    }

    #[test]
    fn the_creep_binds_across_the_marking_in_a_standing_gap_not_beyond_it() {
        // A standing leader's rear at 60, the ego's front 0.9 m behind it.
        let centre = 60.0 - 0.9 - 2.4;
        let standing = gap(centre, 0.0, 60.0);
        assert_eq!(binding("commit", (centre, 1.38, 0.2, 0.0), standing), Limit::Creep);
        assert_eq!(binding("commit", (centre, 1.85, 0.0, 0.0), standing), Limit::Nominal);
    }

    #[test]
    fn the_overshoot_creep_binds_past_the_waiting_line_only() {
        let p = PlannerParams::default();
        let line = 200.0 - p.robustness.stop_margin_m - 2.4;
        let behind = |x_m: f64| gap(x_m - 10.0, 0.0, f64::INFINITY);
        assert_eq!(
            binding("probe", (line + 1.1, -1.5, 0.0, 0.0), behind(line + 1.1)),
            Limit::Overshoot
        );
        assert_ne!(
            binding("probe", (line - 1.0, -1.5, 0.0, 0.0), behind(line - 1.0)),
            Limit::Overshoot
        );
    }

    #[test]
    fn the_fallback_rolls_home_only_with_its_body_over_the_marking() {
        let clear = gap(40.0, 5.0, f64::INFINITY);
        assert_eq!(binding("fallback", (50.0, -0.5, 0.0, 0.0), clear), Limit::FallbackRoll);
        assert_eq!(binding("fallback", (50.0, -1.85, 0.0, 0.0), clear), Limit::Nominal);
    }

    #[test]
    fn the_roll_stop_binds_a_roll_close_behind_the_car_ahead() {
        // The front 1.03 m behind the car ahead: the fallback's roll stops at 1 m.
        let close = gap(40.0, 5.0, 52.4 + FALLBACK_GAP_M + 0.03);
        assert_eq!(binding("fallback", (50.0, -0.5, 0.0, 0.0), close), Limit::RollStop);
        assert_eq!(
            binding("fallback", (50.0, -0.5, 0.0, 0.0), gap(40.0, 5.0, 80.0)),
            Limit::FallbackRoll
        );
    }

    #[test]
    fn the_car_ahead_binds_with_the_body_in_its_path_not_beside_it() {
        // 8 m/s, 2 m behind the rear of a car at 0 m/s.
        let ahead = gap(52.0, 5.0, 55.4);
        assert_eq!(binding("commit", (50.0, 1.0, 0.0, 8.0), ahead), Limit::CarAhead);
        assert_eq!(binding("commit", (50.0, -1.85, 0.0, 8.0), ahead), Limit::Nominal);
    }

    /// The command (acceleration, m/s², and its binding limit) of `intention`
    /// for an ego at 50 m, 1 m over the marking, at `speed_mps`, its front
    /// `front_behind_rear_m` behind the rear of a car ahead at
    /// `ahead_speed_mps` (the gap's speed too).
    fn behind_the_car_ahead(
        intention: &str,
        speed_mps: f64,
        ahead_speed_mps: f64,
        front_behind_rear_m: f64,
    ) -> (f64, Limit) {
        let p = PlannerParams::default();
        let model = ego_model();
        let i = p.intentions.iter().position(|i| i.name == intention).unwrap();
        let ego = BicycleState {
            x_m: 50.0,
            y_m: 1.0,
            speed_mps,
            ..Default::default()
        };
        let rear = 50.0 + model.length_m / 2.0 + front_behind_rear_m;
        let g = gap(50.0, ahead_speed_mps, rear).map(|g| GapTrack { ahead_speed_mps, ..g });
        let c = command_limited(&p, &model, Controller::Intention(i), &ego, g);
        (c.input.accel_mps2, c.binding)
    }

    /// The OSM junction's straight ramp, dense 5 m/s flow, threshold model,
    /// depth 2, seed 70004: probing beside the rear car, the ego's front
    /// reached its point 1 m behind a truck's rear and went on, 0.03 m/s
    /// faster than the truck, whose slight slowing the gentle shedding never
    /// caught up with; 30 s later its corner touched the truck's.
    #[test]
    fn at_its_point_behind_the_car_ahead_a_small_excess_is_shed_at_once() {
        let accel_at = |front_behind_rear_m: f64| behind_the_car_ahead("commit", 3.73, 3.70, front_behind_rear_m);
        // At its point (0.5 or 1 m behind the rear, as the commit creeps or
        // not) and inside it: the 0.03 m/s within 0.5 s.
        for behind in [CREEP_GAP_M, 0.01] {
            let (a, binding) = accel_at(behind);
            assert_eq!(binding, Limit::CarAhead, "{behind} m behind");
            assert!(a <= -0.03 / MATCH_AT_THE_POINT_S + 1e-12, "{behind} m behind: {a}");
        }
        // Well short of it the same excess is shed gently: the gap tracking
        // (0.036 m/s² here) brakes harder than the car ahead asks.
        assert_eq!(accel_at(FALLBACK_GAP_M + 2.0).1, Limit::Nominal);
    }

    /// The bundled on-ramp, SUMO's IDM demand, response types on with the
    /// target kept, depth 2, seed 60016: a truck overtook the waiting ego,
    /// which then steered into the truck's path 0.1 m behind its rear. At the
    /// truck's speed nothing was shed, the held 0.1 m shrank by the truck's
    /// slowing over 16 s, and the ego's corner touched it. Inside its point it
    /// now falls back to it.
    #[test]
    fn inside_its_point_behind_the_car_ahead_the_ego_falls_back() {
        let accel_at = |front_behind_rear_m: f64| behind_the_car_ahead("probe", 4.2, 4.2, front_behind_rear_m);
        let (a, binding) = accel_at(0.1);
        assert_eq!(binding, Limit::CarAhead);
        let fall_back = (FALLBACK_GAP_M - 0.1) / REOPEN_S;
        assert!(a <= -fall_back / MATCH_AT_THE_POINT_S + 1e-12, "{a}");
        // At its point, at the car's speed: held, no more.
        let (a, _) = accel_at(FALLBACK_GAP_M + 1e-9);
        assert!(a > -0.1, "{a}");
    }

    /// The bundled on-ramp, threshold model, depth 3 joint, seed 60037: the
    /// ego probed 0.06 m behind a truck's rear, its body 0.65 m over the
    /// marking: short of the path of a car as wide as the ego (0.85 m), but
    /// 0.15 m into the 2.5 m truck's, and it ran into the truck's corner.
    #[test]
    fn the_car_ahead_binds_in_the_path_of_a_truck_wider_than_the_ego() {
        // Probing 0.3 m short of the marking (reach 0.65 m), 8 m/s, 2 m behind
        // the rear of a standing car ahead.
        let with_side = |side_d_m: f64| {
            gap(52.0, 5.0, 55.4).map(|g| GapTrack {
                ahead_side_d_m: side_d_m,
                ..g
            })
        };
        let probing = (50.0, -0.3, 0.0, 8.0);
        let truck_side = 1.85 - 2.5 / 2.0;
        let car_side = 1.85 - 1.9 / 2.0;
        assert_eq!(binding("probe", probing, with_side(truck_side)), Limit::CarAhead);
        assert_eq!(binding("probe", probing, with_side(car_side)), Limit::Nominal);
        // Only the car ahead's side counts: a truck's at 0.65 + margin is beside.
        assert_eq!(
            binding("probe", probing, with_side(0.65 + IN_PATH_MARGIN_M)),
            Limit::Nominal
        );
        assert_eq!(
            binding("probe", probing, with_side(0.65 + IN_PATH_MARGIN_M - 1e-9)),
            Limit::CarAhead
        );
    }

    #[test]
    fn the_lane_end_wall_binds_a_move_into_the_target_lane_at_the_lane_end() {
        let at_wall = 200.0 - WALL_MARGIN_M - 2.4 - 0.01;
        assert_eq!(binding("commit", (at_wall, 0.6, 0.0, 0.0), None), Limit::LaneEndWall);
        assert_eq!(binding("commit", (100.0, 0.6, 0.0, 0.0), None), Limit::Nominal);
        assert_eq!(binding("fallback", (at_wall, 0.6, 0.0, 1.0), None), Limit::LaneEndWall);
    }

    #[test]
    fn the_waiting_line_binds_a_waiting_intention_at_its_line() {
        let p = PlannerParams::default();
        let line = 200.0 - p.robustness.stop_margin_m - 2.4;
        assert_eq!(
            binding("probe", (line - 0.01, -1.85, 0.0, 1.0), None),
            Limit::WaitingLine
        );
        assert_eq!(binding("probe", (100.0, -1.85, 0.0, 1.0), None), Limit::Nominal);
    }

    fn ego_at(x_m: f64, y_m: f64, speed_mps: f64) -> BicycleState {
        BicycleState {
            x_m,
            y_m,
            speed_mps,
            ..Default::default()
        }
    }

    fn intention(p: &PlannerParams, name: &str) -> IntentionSpec {
        p.intentions.iter().find(|i| i.name == name).cloned().expect(name)
    }

    /// Some of the body is in the ego lane while its side towards the ego
    /// lane (`y − width/2`) is strictly below the marking: not once that side
    /// lies on it.
    #[test]
    fn the_body_is_in_the_ego_lane_while_its_ego_lane_side_is_below_the_marking() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let in_ego_lane = |y_m: f64| Situation::new(&p, &model, &ego_at(50.0, y_m, 1.0), None).in_ego_lane;
        assert!(in_ego_lane(-1.85) && in_ego_lane(0.5) && in_ego_lane(model.width_m / 2.0 - 0.01));
        assert!(!in_ego_lane(model.width_m / 2.0), "its side on the marking");
        assert!(!in_ego_lane(1.0) && !in_ego_lane(1.85));
    }

    /// A waiting intention has overshot its line only once strictly more than
    /// `OVERSHOOT_M` past it, and only with some of its body in the ego lane.
    #[test]
    fn a_waiting_intention_overshoots_strictly_past_its_line_and_in_its_lane() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let probe = intention(&p, "probe");
        let line = Situation::new(&p, &model, &ego_at(0.0, -1.85, 0.0), None).waiting_line_s_m;
        let overshot = |x_m: f64, y_m: f64| Situation::new(&p, &model, &ego_at(x_m, y_m, 0.0), None).overshot(&probe);
        assert!(overshot(line + OVERSHOOT_M + 0.01, -1.85));
        assert!(!overshot(line + OVERSHOOT_M, -1.85), "exactly at the tolerance");
        assert!(!overshot(line + 1.0, 1.0), "the body wholly beyond the marking");
    }

    /// The creep needs a move into the target lane (an offset strictly
    /// beyond the marking), a gap strictly slower than `fallback_roll_mps`
    /// and the body's trailing side strictly below the marking.
    #[test]
    fn the_creep_needs_a_move_a_slow_gap_and_the_body_across_the_marking() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let commit = intention(&p, "commit");
        assert!(commit.lateral_d_m > 0.0);
        let creeping = |y_m: f64, gap_speed: f64, spec: &IntentionSpec| {
            Situation::new(&p, &model, &ego_at(50.0, y_m, 0.0), gap(55.0, gap_speed, f64::INFINITY)).creeping(spec)
        };
        assert!(creeping(0.5, 0.0, &commit));
        let at_the_marking = IntentionSpec {
            lateral_d_m: 0.0,
            ..commit.clone()
        };
        assert!(
            !creeping(0.5, 0.0, &at_the_marking),
            "an offset on the marking is a waiting one"
        );
        let roll = p.robustness.fallback_roll_mps;
        assert!(creeping(0.5, roll - 0.01, &commit));
        assert!(!creeping(0.5, roll, &commit), "a gap at the roll speed");
        // Heading 0: the trailing side is y − width/2.
        assert!(creeping(model.width_m / 2.0 - 0.01, 0.0, &commit));
        assert!(
            !creeping(model.width_m / 2.0, 0.0, &commit),
            "the trailing side on the marking"
        );
    }

    /// The fallback rolls only with its body strictly over the marking and
    /// strictly slower than `fallback_roll_mps`.
    #[test]
    fn the_fallback_roll_needs_the_body_over_the_marking_and_less_than_the_roll_speed() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let clear = gap(40.0, 5.0, f64::INFINITY);
        let roll = |y_m: f64, speed: f64| fallback_roll(&Situation::new(&p, &model, &ego_at(50.0, y_m, speed), clear));
        let edge = -model.width_m / 2.0;
        assert!(roll(edge + 0.01, 0.0).is_some());
        assert_eq!(roll(edge, 0.0), None, "its side towards the target lane on the marking");
        let v = p.robustness.fallback_roll_mps;
        let slow = v - 0.2;
        assert_eq!(
            roll(-0.5, slow),
            Some(Bound::new(ROLL_GAIN_PER_S * (v - slow), Limit::FallbackRoll))
        );
        assert_eq!(roll(-0.5, v), None, "at the roll speed");
    }

    /// The roll floor keeps `roll_share` × the steering share of the gap's
    /// speed, the creep `fallback_roll_mps` × that share where that is more,
    /// each reached at the intention's speed gain.
    #[test]
    fn the_roll_floor_is_the_share_of_the_gaps_speed() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let probe = intention(&p, "probe");
        let g = gap(40.0, 2.0, f64::INFINITY).unwrap();
        let ego = ego_at(50.0, -1.85, 0.1);
        let floor = intention_floor(
            &Situation::new(&p, &model, &ego, Some(g)),
            &probe,
            &g,
            0.5,
            (false, false),
        );
        let want = probe.speed_gain_per_s * (p.robustness.roll_share * 0.5 * 2.0 - 0.1);
        assert_eq!(floor, Bound::new(want, Limit::Roll));
        // Creeping in a crawling gap: the roll speed's share, above the gap's.
        let commit = intention(&p, "commit");
        let crawling = gap(55.0, 0.2, f64::INFINITY).unwrap();
        let at_marking = ego_at(50.0, 0.5, 0.1);
        let s = Situation::new(&p, &model, &at_marking, Some(crawling));
        let creep = intention_floor(&s, &commit, &crawling, 0.5, (false, true));
        let want = commit.speed_gain_per_s * (p.robustness.fallback_roll_mps * 0.5 - 0.1);
        assert_eq!(creep, Bound::new(want, Limit::Creep));
    }

    /// With the body in its path, the car-ahead braking sheds the speed
    /// excess within the room to `behind_m` behind its rear: v²/(2 room)
    /// behind a standing car; a car ahead counts as braking only strictly
    /// harder than `BRAKING_MPS2`.
    #[test]
    fn the_car_ahead_braking_sheds_the_excess_within_the_room() {
        let (p, model) = (PlannerParams::default(), ego_model());
        // 8 m/s, the front 4 m behind a standing car's rear; 1 m kept.
        let ego = ego_at(50.0, 1.0, 8.0);
        let s = Situation::new(&p, &model, &ego, gap(52.0, 5.0, 52.4 + 4.0));
        let got = car_ahead(&s, 1.0).map(|b| b.accel_mps2);
        assert_eq!(got, Some(-(8.0 * 8.0) / (2.0 * 3.0)));
        // Slower than the car ahead: only its braking can bind.
        let slower = ego_at(50.0, 1.0, 2.0);
        let braking_at = |accel_mps2: f64| {
            let ahead = GapTrack {
                ahead_speed_mps: 5.0,
                ahead_accel_mps2: accel_mps2,
                ahead_side_d_m: f64::INFINITY,
                ..gap(52.0, 5.0, 52.4 + 4.0).unwrap()
            };
            car_ahead(&Situation::new(&p, &model, &slower, Some(ahead)), 1.0)
        };
        assert_eq!(braking_at(-BRAKING_MPS2), None, "exactly the threshold is not braking");
        assert!(braking_at(-BRAKING_MPS2 - 0.1).is_some());
    }

    /// The lane-end wall stops the part of the body still in the ego lane
    /// `WALL_MARGIN_M` before the lane's end: for a yawed body that part ends
    /// behind the front, and the centre's stop moves by as much.
    #[test]
    fn the_lane_end_wall_stops_the_ego_lane_part_at_the_margin() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let ego = BicycleState {
            x_m: 192.0,
            y_m: 0.8,
            heading_rad: 0.2,
            speed_mps: 3.0,
            ..Default::default()
        };
        let body = EgoBody::new(ego.x_m, ego.y_m, ego.heading_rad, model.length_m, model.width_m);
        let part_front = body
            .ego_lane_part_front_s_m()
            .expect("part of the body in the ego lane");
        assert!(part_front < ego.x_m + 1.0, "{part_front}");
        let wall = 200.0 - WALL_MARGIN_M;
        let want = accel_to_stop_at(ego.x_m, 3.0, ego.x_m + (wall - part_front), STOP_COMFORT_MPS2);
        assert!(want.is_some());
        let got = lane_end_wall(&Situation::new(&p, &model, &ego, None));
        assert_eq!(got, want.map(|a| Bound::new(a, Limit::LaneEndWall)));
    }

    /// Near its lane's end a move into the target lane looks ahead a third
    /// of the room left, at least `MIN_END_LOOKAHEAD_M`.
    #[test]
    fn the_steering_lookahead_near_the_end_is_a_third_of_the_room() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let at =
            |x_m: f64| end_lookahead_max_m(&Situation::new(&p, &model, &ego_at(x_m, -1.85, 1.0), None), true, false);
        assert!(
            (at(150.0) - (200.0 - 152.4) / END_LOOKAHEADS).abs() < 1e-12,
            "{}",
            at(150.0)
        );
        assert_eq!(at(197.0), MIN_END_LOOKAHEAD_M);
        assert_eq!(
            end_lookahead_max_m(
                &Situation::new(&p, &model, &ego_at(150.0, -1.85, 1.0), None),
                false,
                false
            ),
            f64::INFINITY
        );
    }

    /// Behind a slow follower near the lane's end, a waiting intention's line
    /// moves up to `FALLBACK_GAP_M` ahead of that follower's front (centre
    /// half a length on), never past the last waiting margin.
    #[test]
    fn the_waiting_line_moves_up_ahead_of_a_slow_follower() {
        let (p, model) = (PlannerParams::default(), ego_model());
        let line = 200.0 - 2.4 - p.robustness.stop_margin_m;
        let slow_follower_at = |front_s_m: f64| {
            Some(GapTrack {
                follower_front_s_m: front_s_m,
                follower_speed_mps: 0.0,
                ..gap(front_s_m + 5.0, 0.0, f64::INFINITY).unwrap()
            })
        };
        assert_eq!(waiting_line_s_m(&p, &model, None), line);
        let front = line - 1.0;
        assert_eq!(
            waiting_line_s_m(&p, &model, slow_follower_at(front)),
            front + FALLBACK_GAP_M + 2.4
        );
        assert_eq!(
            waiting_line_s_m(&p, &model, slow_follower_at(195.0)),
            200.0 - 2.4 - last_waiting_margin_m(&p)
        );
    }
}
