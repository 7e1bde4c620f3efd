//! The kinematic bicycle model (Kong et al. 2015) with bounded inputs.
//!
//! State `(x, y, ψ, v)` of the centre of gravity plus the current front-wheel
//! angle `δ_f`; inputs are an acceleration and a steering-angle command, which
//! is followed at the bounded steering rate. Slip `β = atan(l_r/(l_f+l_r) tan δ_f)`,
//! `ẋ = v cos(ψ+β)`, `ẏ = v sin(ψ+β)`, `ψ̇ = (v/l_r) sin β`, `v̇ = a`.
//! Integrated with RK4 over each step, inputs held constant within a step.

use crate::checks::{in_range_above, positive, ParamError};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Geometry and input limits of the bicycle model.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(default)]
pub struct BicycleParams {
    /// Centre of gravity to front axle, m.
    pub lf_m: f64,
    /// Centre of gravity to rear axle, m.
    pub lr_m: f64,
    /// Largest acceleration, m/s².
    pub max_accel_mps2: f64,
    /// Largest braking deceleration (positive), m/s².
    pub max_brake_mps2: f64,
    /// Largest front-wheel angle magnitude, rad.
    pub max_steer_rad: f64,
    /// Largest steering rate magnitude, rad/s.
    pub max_steer_rate_radps: f64,
    /// Largest speed, m/s (the model never reverses).
    pub max_speed_mps: f64,
}

impl Default for BicycleParams {
    fn default() -> Self {
        Self {
            lf_m: 1.4,
            lr_m: 1.4,
            max_accel_mps2: 2.0,
            max_brake_mps2: 6.0,
            max_steer_rad: 0.5,
            max_steer_rate_radps: 0.8,
            max_speed_mps: 15.0,
        }
    }
}

/// State of the centre of gravity in a Cartesian frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BicycleState {
    /// Position, m.
    pub x_m: f64,
    /// Position, m.
    pub y_m: f64,
    /// Heading, rad, counter-clockwise from the x axis.
    pub heading_rad: f64,
    /// Speed, m/s (≥ 0).
    pub speed_mps: f64,
    /// Current front-wheel angle, rad (positive turns towards +y).
    pub steer_rad: f64,
}

/// One step's inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BicycleInput {
    /// Acceleration command, m/s² (clamped to the limits).
    pub accel_mps2: f64,
    /// Front-wheel angle command, rad (reached at the bounded steering rate).
    pub steer_rad: f64,
}

impl BicycleParams {
    /// Checks every limit (keys as in `[ego]`).
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("lf_m", self.lf_m)?;
        positive("lr_m", self.lr_m)?;
        positive("max_accel_mps2", self.max_accel_mps2)?;
        positive("max_brake_mps2", self.max_brake_mps2)?;
        in_range_above("max_steer_rad", self.max_steer_rad, 0.0, 1.2)?;
        positive("max_steer_rate_radps", self.max_steer_rate_radps)?;
        positive("max_speed_mps", self.max_speed_mps)
    }

    /// The input actually applied: acceleration clamped, steering angle moved
    /// towards the command at most `max_steer_rate · dt` and clamped.
    pub fn limit(&self, current_steer_rad: f64, input: BicycleInput, dt_s: f64) -> BicycleInput {
        let max_step = self.max_steer_rate_radps * dt_s;
        let steer = current_steer_rad + (input.steer_rad - current_steer_rad).clamp(-max_step, max_step);
        BicycleInput {
            accel_mps2: input.accel_mps2.clamp(-self.max_brake_mps2, self.max_accel_mps2),
            steer_rad: steer.clamp(-self.max_steer_rad, self.max_steer_rad),
        }
    }

    /// Slip angle β, rad, for front-wheel angle `steer_rad`.
    pub fn slip_rad(&self, steer_rad: f64) -> f64 {
        if steer_rad == 0.0 {
            // tan and atan keep a zero (and its sign) as it is.
            return steer_rad;
        }
        (self.lr_m / (self.lf_m + self.lr_m) * steer_rad.tan()).atan()
    }

    /// Advances `state` by `dt_s` seconds under `input` (limited first).
    pub fn step(&self, state: &BicycleState, input: BicycleInput, dt_s: f64) -> BicycleState {
        self.step_applied(state, self.limit(state.steer_rad, input, dt_s), dt_s)
    }

    /// Advances `state` by `dt_s` seconds under `applied`, an input already
    /// limited from `state` ([`BicycleParams::limit`]).
    #[inline]
    pub fn step_applied(&self, state: &BicycleState, applied: BicycleInput, dt_s: f64) -> BicycleState {
        let beta = self.slip_rad(applied.steer_rad);
        // Speed is piecewise linear: integrate to the stop (or the speed cap) exactly.
        let a = applied.accel_mps2;
        let v0 = state.speed_mps;
        let sin_beta = beta.sin();
        // d/dt of (x, y, heading): the velocity along heading + β, and the yaw rate.
        let deriv = |heading: f64, v: f64| -> Vector3<f64> {
            let (sin, cos) = (heading + beta).sin_cos();
            Vector3::new(v * cos, v * sin, v / self.lr_m * sin_beta)
        };
        let speed_at = |t: f64| (v0 + a * t).clamp(0.0, self.max_speed_mps);
        let h = dt_s;
        let k1 = deriv(state.heading_rad, speed_at(0.0));
        let k2 = deriv(state.heading_rad + 0.5 * h * k1.z, speed_at(0.5 * h));
        let k3 = deriv(state.heading_rad + 0.5 * h * k2.z, speed_at(0.5 * h));
        let k4 = deriv(state.heading_rad + h * k3.z, speed_at(h));
        let pose = Vector3::new(state.x_m, state.y_m, state.heading_rad) + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
        BicycleState {
            x_m: pose.x,
            y_m: pose.y,
            heading_rad: wrap_pi(pose.z),
            speed_mps: speed_at(h),
            steer_rad: applied.steer_rad,
        }
    }
}

/// `heading_rad` within (−π, π], rad (a car round a loop ramp turns more
/// than a half turn; policies read its heading relative to the road). Left
/// as it is when already there.
pub fn wrap_pi(heading_rad: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    if heading_rad > PI {
        heading_rad - TAU * ((heading_rad - PI) / TAU).ceil()
    } else if heading_rad <= -PI {
        heading_rad + TAU * ((-PI - heading_rad) / TAU).floor().max(0.0) + TAU
    } else {
        heading_rad
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn headings_are_kept_within_a_half_turn_either_way() {
        use std::f64::consts::PI;
        for (h, want) in [
            (0.1, 0.1),
            (PI, PI),
            (-PI, PI),
            (-6.26, -6.26 + 2.0 * PI),
            (7.0, 7.0 - 2.0 * PI),
            (-10.0, -10.0 + 4.0 * PI),
        ] {
            assert!((super::wrap_pi(h) - want).abs() < 1e-12, "{h} -> {}", super::wrap_pi(h));
        }
        assert_eq!(super::wrap_pi(0.3), 0.3, "unchanged within the half turn");
    }

    use super::*;

    #[test]
    fn unequal_axle_distances_give_the_slip_and_yaw_rate_of_the_formula() {
        let p = BicycleParams {
            lf_m: 1.0,
            lr_m: 1.8,
            max_steer_rate_radps: 10.0,
            ..BicycleParams::default()
        };
        let (delta, v, dt) = (0.2f64, 5.0, 0.001);
        let beta = (1.8 / (1.0 + 1.8) * delta.tan()).atan();
        assert!((p.slip_rad(delta) - beta).abs() < 1e-15);
        let start = BicycleState {
            speed_mps: v,
            steer_rad: delta,
            ..BicycleState::default()
        };
        let next = p.step(
            &start,
            BicycleInput {
                accel_mps2: 0.0,
                steer_rad: delta,
            },
            dt,
        );
        let yaw_rate = (next.heading_rad - start.heading_rad) / dt;
        assert!((yaw_rate - v / 1.8 * beta.sin()).abs() < 1e-6, "yaw rate {yaw_rate}");
        let course = next.y_m.atan2(next.x_m);
        assert!(
            (course - beta).abs() < 1e-3,
            "moves along heading + β: {course} vs {beta}"
        );
        // lf and lr swapped give another slip: the test above would fail.
        let swapped = BicycleParams {
            lf_m: 1.8,
            lr_m: 1.0,
            ..p
        };
        assert!((swapped.slip_rad(delta) - beta).abs() > 0.01);
    }

    fn params() -> BicycleParams {
        BicycleParams::default()
    }

    #[test]
    fn straight_line_at_constant_speed() {
        let p = params();
        let mut s = BicycleState {
            speed_mps: 5.0,
            heading_rad: 0.3,
            ..Default::default()
        };
        for _ in 0..100 {
            s = p.step(&s, BicycleInput::default(), 0.1);
        }
        let dist = 5.0 * 10.0;
        assert!((s.x_m - dist * 0.3f64.cos()).abs() < 1e-9);
        assert!((s.y_m - dist * 0.3f64.sin()).abs() < 1e-9);
        assert!((s.heading_rad - 0.3).abs() < 1e-12);
    }

    #[test]
    fn constant_steer_follows_a_circle_of_the_model_radius() {
        let p = params();
        let steer = 0.2;
        let beta = p.slip_rad(steer);
        // Radius of the centre-of-gravity path: R = l_r / sin β.
        let radius = p.lr_m / beta.sin();
        let mut s = BicycleState {
            speed_mps: 4.0,
            steer_rad: steer,
            ..Default::default()
        };
        // Centre of the circle: perpendicular to the velocity direction ψ+β.
        let (cx, cy) = (-radius * beta.sin(), radius * beta.cos());
        let input = BicycleInput {
            accel_mps2: 0.0,
            steer_rad: steer,
        };
        for _ in 0..200 {
            s = p.step(&s, input, 0.1);
            let r = ((s.x_m - cx).powi(2) + (s.y_m - cy).powi(2)).sqrt();
            assert!((r - radius).abs() < 1e-4, "r = {r}, R = {radius}");
        }
        let expected_heading = 4.0 * 20.0 / p.lr_m * beta.sin();
        assert!(
            wrap_pi(s.heading_rad - expected_heading).abs() < 1e-9,
            "the heading, within a half turn"
        );
    }

    #[test]
    fn input_limits_are_respected() {
        let p = params();
        let mut s = BicycleState {
            speed_mps: 3.0,
            ..Default::default()
        };
        let wild = BicycleInput {
            accel_mps2: 50.0,
            steer_rad: 3.0,
        };
        let mut prev = s;
        for _ in 0..50 {
            s = p.step(&s, wild, 0.1);
            assert!(s.steer_rad <= p.max_steer_rad + 1e-12);
            assert!(s.steer_rad - prev.steer_rad <= p.max_steer_rate_radps * 0.1 + 1e-12);
            assert!(s.speed_mps - prev.speed_mps <= p.max_accel_mps2 * 0.1 + 1e-12);
            assert!(s.speed_mps <= p.max_speed_mps);
            prev = s;
        }
        assert!((s.steer_rad - p.max_steer_rad).abs() < 1e-12);
        let brake = BicycleInput {
            accel_mps2: -100.0,
            steer_rad: 0.0,
        };
        let before = s.speed_mps;
        s = p.step(&s, brake, 0.1);
        assert!((before - s.speed_mps - p.max_brake_mps2 * 0.1).abs() < 1e-12);
        for _ in 0..100 {
            s = p.step(&s, brake, 0.1);
            assert!(s.speed_mps >= 0.0, "never reverses");
        }
        assert_eq!(s.speed_mps, 0.0);
    }
}
