//! `[planner.robustness]`: the rules the paper does not state that soaking
//! showed the controller and the prediction need (each names the case it is
//! for in `docs/readings.md`). The rules' fixed constants are named where
//! the rules live: `planner::limits` (the controller's floors and ceilings)
//! and `planner::rollout` (the prediction's rules).

use crate::checks::{in_range, ParamError};
use serde::{Deserialize, Serialize};

/// The robustness rules' keys.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobustnessParams {
    /// The horizon also spans this distance at the speed of the ego or of its
    /// target gap (the faster), so that a lane change fits in it at any speed, m.
    pub horizon_distance_m: f64,
    /// The longest horizon the distance may ask for (slow and standing traffic), s.
    pub max_horizon_s: f64,
    /// An agent that neither yields nor closes while the ego's centre is at
    /// least this far over (offset from the marking, m) counts as not yielding
    /// (`o = 0`); set it above the target lane centre to never count so. At or
    /// below the marking it is capped at the deepest waiting offset less
    /// [`super::UNRESPONSIVE_TOLERANCE_M`], so that an ego probing at −0.51 m in a
    /// narrow lane still counts a car that ignores it.
    pub unresponsive_from_d_m: f64,
    /// While an intention waits for a gap behind, the ego keeps at least this
    /// share of the gap's speed (it rolls and can steer, rather than standing
    /// while the gap catches up); 0: it may stop.
    pub roll_share: f64,
    /// The roll is for steering: it fades out as the ego's lateral error to
    /// the intention's offset falls below this, so that an ego already at its
    /// offset waits standing and lets the traffic pass, m; 0: it always rolls.
    pub roll_until_m: f64,
    /// The gap tree measures a gap beside the ego that is longer than it from
    /// the nearest place where the ego fits in it with this much room to each
    /// of its cars, not from its centre (a gap it does not fit so, or not
    /// beside it: from its centre), m.
    pub slot_margin_m: f64,
    /// Fallback with any of the body over the marking: below this speed it
    /// rolls at it while steering home (a standing car cannot steer), m/s; 0: it stands.
    pub fallback_roll_mps: f64,
    /// The shortest pure-pursuit look-ahead of the ego's intentions and
    /// fallback, m (above it, 1.5 s of travel): at low speed a lateral move
    /// takes about this scale of distance, whatever the speed.
    pub steer_lookahead_min_m: f64,
    /// The ego's front stops this far before the end of its lane while any of it is in it, m.
    pub stop_margin_m: f64,
    /// A car behind the ego whose path the ego's box reaches into (within
    /// `geom::contact::IN_PATH_MARGIN_M`) is predicted to keep IDM's distance
    /// behind the ego whatever its intention, braking at most this, m/s²
    /// (nobody drives into a car in front of it); 0: it is predicted to ignore the ego.
    pub in_path_decel_mps2: f64,
    /// A car ahead of the interactive agent that is braking at the replan is
    /// predicted to keep braking at least as hard for this long, s (in a wave,
    /// what it brakes for may be beyond the sensing range); 0: IDM alone.
    pub braking_persists_s: f64,
}

impl Default for RobustnessParams {
    fn default() -> Self {
        Self {
            horizon_distance_m: 10.0,
            max_horizon_s: 10.0,
            unresponsive_from_d_m: -0.5,
            roll_share: 0.3,
            roll_until_m: 0.2,
            slot_margin_m: 3.0,
            fallback_roll_mps: 1.0,
            steer_lookahead_min_m: 6.0,
            stop_margin_m: 12.0,
            in_path_decel_mps2: 3.0,
            braking_persists_s: 1.0,
        }
    }
}

impl RobustnessParams {
    /// Checks every key, for a planner horizon of `horizon_s` seconds.
    pub fn validate(&self, horizon_s: f64) -> Result<(), ParamError> {
        in_range("horizon_distance_m", self.horizon_distance_m, 0.0, 1000.0)?;
        in_range("max_horizon_s", self.max_horizon_s, horizon_s, 60.0)?;
        in_range("unresponsive_from_d_m", self.unresponsive_from_d_m, -10.0, 10.0)?;
        in_range("roll_share", self.roll_share, 0.0, 1.0)?;
        in_range("roll_until_m", self.roll_until_m, 0.0, 10.0)?;
        in_range("slot_margin_m", self.slot_margin_m, 0.0, 1000.0)?;
        in_range("fallback_roll_mps", self.fallback_roll_mps, 0.0, 5.0)?;
        in_range("steer_lookahead_min_m", self.steer_lookahead_min_m, 0.5, 50.0)?;
        in_range("stop_margin_m", self.stop_margin_m, 0.0, 100.0)?;
        in_range("in_path_decel_mps2", self.in_path_decel_mps2, 0.0, 9.0)?;
        in_range("braking_persists_s", self.braking_persists_s, 0.0, 60.0)
    }
}
