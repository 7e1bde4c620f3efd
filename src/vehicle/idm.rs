//! The intelligent driver model (Treiber et al.), one acceleration function used
//! both to drive a car and to predict it.

use crate::checks::{in_range, positive, ParamError};
use serde::{Deserialize, Serialize};

/// IDM parameters.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct IdmParams {
    /// Desired speed `v0`, m/s.
    pub desired_speed_mps: f64,
    /// Safe time headway `T`, s.
    pub time_headway_s: f64,
    /// Minimum bumper-to-bumper gap `s0`, m.
    pub min_gap_m: f64,
    /// Maximum acceleration `a_max`, m/s².
    pub max_accel_mps2: f64,
    /// Comfortable deceleration `b` (positive), m/s².
    pub comfort_decel_mps2: f64,
    /// Acceleration exponent `δ`.
    pub delta: f64,
}

impl Default for IdmParams {
    fn default() -> Self {
        Self {
            desired_speed_mps: 10.0,
            time_headway_s: 1.0,
            min_gap_m: 1.0,
            max_accel_mps2: 1.5,
            comfort_decel_mps2: 2.0,
            delta: 4.0,
        }
    }
}

impl IdmParams {
    /// Checks every parameter (keys relative to the IDM's table).
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("desired_speed_mps", self.desired_speed_mps)?;
        positive("time_headway_s", self.time_headway_s)?;
        in_range("min_gap_m", self.min_gap_m, 0.0, 10.0)?;
        positive("max_accel_mps2", self.max_accel_mps2)?;
        positive("comfort_decel_mps2", self.comfort_decel_mps2)?;
        in_range("delta", self.delta, 1.0, 10.0)
    }
}

/// What a car follows: bumper-to-bumper gap, m, and the leader's speed, m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leader {
    /// Bumper-to-bumper distance to the leader, m.
    pub gap_m: f64,
    /// Speed of the leader, m/s.
    pub speed_mps: f64,
}

/// The ego seen from a target-lane car behind it — "IDM with the ego as
/// leader" (HighwayEnv's `front_vehicle=self`): where its rear bumper is and how
/// fast it moves along the road. The threshold model's Yield and the planner's
/// prediction of a yielding car both take the ego as leader through this.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EgoAhead {
    /// The ego's rear bumper `s`, m.
    pub rear_s_m: f64,
    /// The ego's speed along the road, m/s.
    pub speed_mps: f64,
}

impl EgoAhead {
    /// The ego centred at `s_m`, `length_m` long, at `speed_mps` with heading
    /// `heading_rad` relative to the road.
    pub fn new(s_m: f64, length_m: f64, speed_mps: f64, heading_rad: f64) -> Self {
        Self {
            rear_s_m: s_m - length_m / 2.0,
            speed_mps: speed_mps * heading_rad.cos(),
        }
    }

    /// The ego as the leader of a car whose front bumper is at `front_s_m`, m.
    pub fn leader_of(&self, front_s_m: f64) -> Leader {
        Leader {
            gap_m: self.rear_s_m - front_s_m,
            speed_mps: self.speed_mps,
        }
    }
}

/// `x^δ`, with integer exponents (the usual δ = 4) taken by multiplication.
fn pow_delta(x: f64, delta: f64) -> f64 {
    if delta == 4.0 {
        let x2 = x * x;
        x2 * x2
    } else if delta.fract() == 0.0 && delta.abs() < 64.0 {
        x.powi(delta as i32)
    } else {
        x.powf(delta)
    }
}

/// Desired gap `s*`, m, at speed `v` closing on a leader at `v_leader`.
pub fn desired_gap_m(p: &IdmParams, v: f64, v_leader: f64) -> f64 {
    let dv = v - v_leader;
    p.min_gap_m + (v * p.time_headway_s + v * dv / (2.0 * (p.max_accel_mps2 * p.comfort_decel_mps2).sqrt())).max(0.0)
}

/// IDM acceleration, m/s², of a car at speed `v` m/s behind `leader` (free road
/// when `None`). A gap at or below zero gives the strongest braking the formula
/// allows for a tiny gap rather than a division by zero.
pub fn acceleration_mps2(p: &IdmParams, v: f64, leader: Option<Leader>) -> f64 {
    let free = 1.0 - pow_delta(v.max(0.0) / p.desired_speed_mps, p.delta);
    let interaction = match leader {
        Some(l) => {
            let s = l.gap_m.max(0.1);
            let ratio = desired_gap_m(p, v, l.speed_mps) / s;
            ratio * ratio
        }
        None => 0.0,
    };
    p.max_accel_mps2 * (free - interaction)
}

/// Time headway `T`, s, that makes `gap_m` the equilibrium gap at speed `v`:
/// `T = (gap · sqrt(1 − (v/v0)^δ) − s0) / v`. `None` when no positive headway does.
pub fn equilibrium_headway_s(p: &IdmParams, v: f64, gap_m: f64) -> Option<f64> {
    if v <= 0.0 || v >= p.desired_speed_mps {
        return None;
    }
    let t = (gap_m * (1.0 - pow_delta(v / p.desired_speed_mps, p.delta)).sqrt() - p.min_gap_m) / v;
    (t > 0.0).then_some(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equilibrium_headway_gives_zero_acceleration() {
        let p = IdmParams::default();
        let v = 5.0;
        for gap in [2.0, 2.4, 4.8, 9.6] {
            let t = equilibrium_headway_s(&p, v, gap).expect("positive headway");
            let q = IdmParams { time_headway_s: t, ..p };
            let a = acceleration_mps2(
                &q,
                v,
                Some(Leader {
                    gap_m: gap,
                    speed_mps: v,
                }),
            );
            assert!(a.abs() < 1e-9, "gap {gap}: a = {a}");
        }
    }

    #[test]
    fn closing_in_brakes_and_free_road_accelerates() {
        let p = IdmParams::default();
        assert!(acceleration_mps2(&p, 5.0, None) > 0.0);
        let near = Leader {
            gap_m: 2.0,
            speed_mps: 0.0,
        };
        assert!(acceleration_mps2(&p, 5.0, Some(near)) < -p.comfort_decel_mps2);
    }

    #[test]
    fn headway_refused_when_gap_too_small() {
        let p = IdmParams::default();
        assert_eq!(equilibrium_headway_s(&p, 5.0, 0.9), None);
        assert_eq!(equilibrium_headway_s(&p, 12.0, 5.0), None);
    }
}
