//! Closed-loop controllers on the bicycle model, in the road frame: a pure-pursuit
//! lateral tracker towards a target offset `d`, and longitudinal laws for a
//! target speed, a target point, and a stop line. Policies and the planner's
//! ego intentions are compositions of these.

use super::bicycle::BicycleParams;
use serde::{Deserialize, Serialize};

/// Gains of the tracking controllers.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackingGains {
    /// Shortest pure-pursuit look-ahead, m.
    pub lookahead_min_m: f64,
    /// Look-ahead per unit speed, s.
    pub lookahead_time_s: f64,
    /// Longest look-ahead, m (∞: none): a lateral move that must be done
    /// within a short distance steers harder.
    pub lookahead_max_m: f64,
    /// Speed error gain, 1/s.
    pub speed_gain_per_s: f64,
    /// Position error gain for point tracking, 1/s².
    pub position_gain_per_s2: f64,
}

impl Default for TrackingGains {
    fn default() -> Self {
        Self {
            lookahead_min_m: 6.0,
            lookahead_time_s: 1.5,
            lookahead_max_m: f64::INFINITY,
            speed_gain_per_s: 1.0,
            position_gain_per_s2: 0.25,
        }
    }
}

/// Front-wheel angle, rad, that steers a car at lateral offset `d_m` with
/// heading `heading_rad` (relative to the road) and speed `speed_mps` towards the
/// lateral offset `target_d_m` (pure pursuit on a straight reference).
pub fn steer_towards_offset(
    bike: &BicycleParams,
    gains: &TrackingGains,
    d_m: f64,
    heading_rad: f64,
    speed_mps: f64,
    target_d_m: f64,
) -> f64 {
    let lookahead = gains.lookahead_m(speed_mps);
    let alpha = (target_d_m - d_m).atan2(lookahead) - heading_rad;
    let wheelbase = bike.lf_m + bike.lr_m;
    (2.0 * wheelbase * alpha.sin() / lookahead).atan()
}

impl TrackingGains {
    /// The pure-pursuit look-ahead at `speed_mps`, m.
    pub fn lookahead_m(&self, speed_mps: f64) -> f64 {
        self.lookahead_min_m
            .max(speed_mps * self.lookahead_time_s)
            .min(self.lookahead_max_m)
    }
}

/// Acceleration, m/s², that tracks `target_mps`.
pub fn accel_towards_speed(gains: &TrackingGains, speed_mps: f64, target_mps: f64) -> f64 {
    gains.speed_gain_per_s * (target_mps - speed_mps)
}

/// Acceleration, m/s², that brings a car at `s_m` with `speed_mps` to the point
/// `target_s_m` moving at `target_speed_mps` (a PD law on the relative motion).
pub fn accel_towards_point(
    gains: &TrackingGains,
    s_m: f64,
    speed_mps: f64,
    target_s_m: f64,
    target_speed_mps: f64,
) -> f64 {
    gains.position_gain_per_s2 * (target_s_m - s_m) + gains.speed_gain_per_s * (target_speed_mps - speed_mps)
}

/// Constant deceleration (negative acceleration, m/s²) that stops a car at
/// `speed_mps` exactly at `stop_s_m`; `None` while no braking is needed yet
/// (more than `comfort_mps2` of deceleration would be needed only closer).
pub fn accel_to_stop_at(s_m: f64, speed_mps: f64, stop_s_m: f64, comfort_mps2: f64) -> Option<f64> {
    let remaining = stop_s_m - s_m;
    if remaining <= 0.05 {
        return Some(f64::NEG_INFINITY);
    }
    let needed = speed_mps * speed_mps / (2.0 * remaining);
    (needed >= comfort_mps2).then_some(-needed)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::bicycle::{BicycleInput, BicycleState};

    #[test]
    fn lateral_tracker_settles_on_the_target_without_large_overshoot() {
        let bike = BicycleParams::default();
        let gains = TrackingGains::default();
        let mut st = BicycleState {
            x_m: 0.0,
            y_m: -1.85,
            speed_mps: 5.0,
            ..Default::default()
        };
        let mut max_d: f64 = -10.0;
        for _ in 0..100 {
            let steer = steer_towards_offset(&bike, &gains, st.y_m, st.heading_rad, st.speed_mps, 1.85);
            st = bike.step(
                &st,
                BicycleInput {
                    accel_mps2: 0.0,
                    steer_rad: steer,
                },
                0.1,
            );
            max_d = max_d.max(st.y_m);
        }
        assert!((st.y_m - 1.85).abs() < 0.05, "final d {}", st.y_m);
        assert!(max_d < 1.85 + 0.2, "overshoot to {max_d}");
        assert!(st.heading_rad.abs() < 0.02);
    }

    #[test]
    fn stop_law_brakes_only_when_needed() {
        assert_eq!(accel_to_stop_at(0.0, 5.0, 100.0, 1.0), None);
        let a = accel_to_stop_at(90.0, 5.0, 100.0, 1.0).expect("brakes");
        assert!((a + 1.25).abs() < 1e-12);
    }
}
