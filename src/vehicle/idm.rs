//! The intelligent driver model (Treiber et al.), one acceleration function used
//! both to drive a car and to predict it; with a coolness above zero, Kesting,
//! Treiber and Helbing's ACC model (IDM blended with the constant-acceleration
//! heuristic, Phil. Trans. R. Soc. A 368, 2010), which brakes about its
//! comfortable deceleration, not its maximum, when cut in on at a short gap
//! that is not closing. Inside the blend is the plain IDM below (not the
//! paper's IIDM), so that coolness 0 is exactly the paper's IDM.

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
    /// Coolness `c` of the ACC model, in [0, 1]: 0 is plain IDM (the paper's
    /// traffic), [`ACC_COOLNESS`] Kesting et al.'s ACC. Left out of the
    /// configuration's fingerprint at 0.
    #[serde(skip_serializing_if = "is_plain_idm")]
    pub coolness: f64,
}

/// The coolness of Kesting et al.'s ACC model (their `c = 0.99`).
pub const ACC_COOLNESS: f64 = 0.99;

/// Which car-following model the traffic drives with (`traffic.car_following`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CarFollowing {
    /// The paper's intelligent driver model.
    #[default]
    Idm,
    /// Kesting et al.'s ACC model: IDM blended with the constant-acceleration
    /// heuristic at coolness [`ACC_COOLNESS`].
    Acc,
}

impl CarFollowing {
    /// The coolness this model sets in [`IdmParams::coolness`].
    pub fn coolness(self) -> f64 {
        match self {
            Self::Idm => 0.0,
            Self::Acc => ACC_COOLNESS,
        }
    }

    /// Whether it is the paper's IDM (left out of the configuration's fingerprint).
    pub fn is_idm(&self) -> bool {
        *self == Self::Idm
    }

    /// Its name as written in a scenario.
    pub fn name(self) -> &'static str {
        match self {
            Self::Idm => "idm",
            Self::Acc => "acc",
        }
    }
}

fn is_plain_idm(c: &f64) -> bool {
    *c == 0.0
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
            coolness: 0.0,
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
        in_range("delta", self.delta, 1.0, 10.0)?;
        in_range("coolness", self.coolness, 0.0, 1.0)
    }
}

/// What a car follows: bumper-to-bumper gap, m, the leader's speed, m/s, and
/// its acceleration, m/s² (only the ACC model's heuristic reads it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leader {
    /// Bumper-to-bumper distance to the leader, m.
    pub gap_m: f64,
    /// Speed of the leader, m/s.
    pub speed_mps: f64,
    /// Acceleration of the leader, m/s² (0 where it is not known).
    pub accel_mps2: f64,
}

impl Leader {
    /// The car `leader` as the leader of a car whose front bumper is at `front_s_m`, m.
    pub fn car(leader: &crate::world::CarState, front_s_m: f64) -> Self {
        Self {
            gap_m: leader.rear_s_m() - front_s_m,
            speed_mps: leader.speed_mps,
            accel_mps2: leader.accel_mps2,
        }
    }

    /// A leader `gap_m` ahead at `speed_mps`, its acceleration not known (0).
    pub fn at(gap_m: f64, speed_mps: f64) -> Self {
        Self {
            gap_m,
            speed_mps,
            accel_mps2: 0.0,
        }
    }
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
        Self::with_cos(s_m, length_m, speed_mps, heading_rad.cos())
    }

    /// [`EgoAhead::new`] given the cosine of the heading.
    #[inline]
    pub fn with_cos(s_m: f64, length_m: f64, speed_mps: f64, cos_heading: f64) -> Self {
        Self {
            rear_s_m: s_m - length_m / 2.0,
            speed_mps: speed_mps * cos_heading,
        }
    }

    /// The ego as the leader of a car whose front bumper is at `front_s_m`, m
    /// (its acceleration is not known to the traffic: 0).
    pub fn leader_of(&self, front_s_m: f64) -> Leader {
        Leader::at(self.rear_s_m - front_s_m, self.speed_mps)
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
    desired_gap_scaled_m(p, closing_scale(p), v, v_leader)
}

/// `2 √(a_max b)`, the scale of the desired gap's closing term, m/s².
#[inline]
fn closing_scale(p: &IdmParams) -> f64 {
    2.0 * (p.max_accel_mps2 * p.comfort_decel_mps2).sqrt()
}

/// [`desired_gap_m`] given `scale` = [`closing_scale`] of `p`.
#[inline]
fn desired_gap_scaled_m(p: &IdmParams, scale: f64, v: f64, v_leader: f64) -> f64 {
    let dv = v - v_leader;
    p.min_gap_m + (v * p.time_headway_s + v * dv / scale).max(0.0)
}

/// The smallest gap the formulas divide by, m: a gap at or below zero gives
/// the strongest braking they allow for a tiny gap rather than a division by zero.
const MIN_GAP_M: f64 = 0.1;

/// Acceleration, m/s², of a car at speed `v` m/s behind `leader` (free road
/// when `None`): IDM, or with `p.coolness` > 0 the ACC model's blend of IDM
/// and the constant-acceleration heuristic ([`cah_acceleration_mps2`]).
pub fn acceleration_mps2(p: &IdmParams, v: f64, leader: Option<Leader>) -> f64 {
    PreparedIdm::new(*p).acceleration_mps2(v, leader)
}

/// Plain IDM acceleration, m/s², of a car at speed `v` m/s behind `leader`.
pub fn idm_acceleration_mps2(p: &IdmParams, v: f64, leader: Option<Leader>) -> f64 {
    PreparedIdm::new(*p).idm_acceleration_mps2(v, leader)
}

/// IDM parameters with what every call would recompute taken once (a
/// prediction asks thousands of accelerations of one car per replan); the
/// same numbers as the plain functions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedIdm {
    /// The parameters.
    pub params: IdmParams,
    /// `2 √(a_max b)`, m/s².
    closing_scale: f64,
}

impl PreparedIdm {
    /// `params` prepared.
    pub fn new(params: IdmParams) -> Self {
        Self {
            closing_scale: closing_scale(&params),
            params,
        }
    }

    /// [`acceleration_mps2`], m/s².
    #[inline]
    pub fn acceleration_mps2(&self, v: f64, leader: Option<Leader>) -> f64 {
        let p = &self.params;
        let a_idm = self.idm_acceleration_mps2(v, leader);
        match leader {
            Some(l) if p.coolness > 0.0 => acc_blend_mps2(p, a_idm, cah_acceleration_mps2(p, v, l)),
            _ => a_idm,
        }
    }

    /// [`idm_acceleration_mps2`], m/s².
    #[inline]
    pub fn idm_acceleration_mps2(&self, v: f64, leader: Option<Leader>) -> f64 {
        let p = &self.params;
        let free = 1.0 - pow_delta(v.max(0.0) / p.desired_speed_mps, p.delta);
        let interaction = match leader {
            Some(l) => {
                let s = l.gap_m.max(MIN_GAP_M);
                let ratio = desired_gap_scaled_m(p, self.closing_scale, v, l.speed_mps) / s;
                ratio * ratio
            }
            None => 0.0,
        };
        p.max_accel_mps2 * (free - interaction)
    }
}

/// The constant-acceleration heuristic, m/s²: the acceleration that just
/// avoids a collision if the leader kept its acceleration `ã = min(a_l, a_max)`
/// and both drivers reacted at once —
/// `v² ã / (v_l² − 2 s ã)` when `v_l (v − v_l) ≤ −2 s ã` (the leader stops,
/// or the car is not closing), else `ã − (v − v_l)² Θ(v − v_l) / (2 s)`.
pub fn cah_acceleration_mps2(p: &IdmParams, v: f64, l: Leader) -> f64 {
    let s = l.gap_m.max(MIN_GAP_M);
    let a_l = l.accel_mps2.min(p.max_accel_mps2);
    let dv = v - l.speed_mps;
    if l.speed_mps * dv <= -2.0 * s * a_l {
        let denominator = l.speed_mps * l.speed_mps - 2.0 * s * a_l;
        if denominator > 1e-9 {
            v * v * a_l / denominator
        } else {
            a_l.min(0.0)
        }
    } else {
        let closing = dv.max(0.0);
        a_l - closing * closing / (2.0 * s)
    }
}

/// The ACC model's acceleration, m/s², from its IDM and CAH terms: IDM where
/// it asks for no less than CAH, else `(1 − c) a_IDM + c [a_CAH + b tanh((a_IDM − a_CAH) / b)]`.
pub fn acc_blend_mps2(p: &IdmParams, a_idm: f64, a_cah: f64) -> f64 {
    if a_idm >= a_cah {
        return a_idm;
    }
    let c = p.coolness;
    let b = p.comfort_decel_mps2;
    (1.0 - c) * a_idm + c * (a_cah + b * ((a_idm - a_cah) / b).tanh())
}

/// The braking, m/s² (≥ 0), that a car whose own model commands `own` on its
/// leader is made to apply by a `demand` (its model with the ego as leader,
/// at most `max_decel_mps2`): its deceleration with the ego less its
/// deceleration without (MOBIL's new-follower braking, counted from what the
/// car would brake anyway).
pub fn imposed_braking_mps2(own: f64, demand: f64, max_decel_mps2: f64) -> f64 {
    (own.min(0.0) - demand.max(-max_decel_mps2).min(0.0)).max(0.0)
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
            let a = acceleration_mps2(&q, v, Some(Leader::at(gap, v)));
            assert!(a.abs() < 1e-9, "gap {gap}: a = {a}");
        }
    }

    #[test]
    fn closing_in_brakes_and_free_road_accelerates() {
        let p = IdmParams::default();
        assert!(acceleration_mps2(&p, 5.0, None) > 0.0);
        let near = Leader::at(2.0, 0.0);
        assert!(acceleration_mps2(&p, 5.0, Some(near)) < -p.comfort_decel_mps2);
    }

    fn acc() -> IdmParams {
        IdmParams {
            coolness: ACC_COOLNESS,
            ..IdmParams::default()
        }
    }

    #[test]
    fn acc_cut_in_at_equal_speed_brakes_about_the_comfortable_deceleration() {
        // v = v_l = 10 m/s, s = 2 m, leader not accelerating: CAH = 10²·0/10² = 0;
        // IDM: s* = 1 + 10·1 = 11 m, free term 1 − (10/10)⁴ = 0, so
        // a_IDM = 1.5 (0 − (11/2)²) = −45.375; ACC = 0.01·(−45.375) +
        // 0.99·(0 + 2 tanh(−45.375/2)).
        let p = acc();
        let l = Leader::at(2.0, 10.0);
        assert!((idm_acceleration_mps2(&p, 10.0, Some(l)) + 45.375).abs() < 1e-9);
        assert_eq!(cah_acceleration_mps2(&p, 10.0, l), 0.0);
        let expected = 0.01 * -45.375 + 0.99 * (2.0 * (-45.375f64 / 2.0).tanh());
        let got = acceleration_mps2(&p, 10.0, Some(l));
        assert!((got - expected).abs() < 1e-9, "{got} vs {expected}");
        assert!((got + 2.434).abs() < 1e-3, "about −2.43 m/s², not IDM's −45: {got}");
    }

    #[test]
    fn acc_closing_on_a_steady_leader_follows_the_kinematic_heuristic() {
        // v = 8, v_l = 5, s = 10, ã = 0: v_l (v − v_l) = 15 > 0, so
        // CAH = 0 − 3²/(2·10) = −0.45. IDM: s* = 1 + 8 + 8·3/(2·√3) = 15.928…,
        // a_IDM = 1.5 (1 − 0.8⁴ − (s*/10)²).
        let p = acc();
        let l = Leader::at(10.0, 5.0);
        assert!((cah_acceleration_mps2(&p, 8.0, l) + 0.45).abs() < 1e-12);
        let s_star = 1.0 + 8.0 + 8.0 * 3.0 / (2.0 * 3.0f64.sqrt());
        let a_idm = 1.5 * (1.0 - 0.8f64.powi(4) - (s_star / 10.0).powi(2));
        assert!((idm_acceleration_mps2(&p, 8.0, Some(l)) - a_idm).abs() < 1e-9);
        let expected = 0.01 * a_idm + 0.99 * (-0.45 + 2.0 * ((a_idm + 0.45) / 2.0).tanh());
        assert!((acceleration_mps2(&p, 8.0, Some(l)) - expected).abs() < 1e-9);
    }

    #[test]
    fn acc_behind_a_braking_leader_that_stops_takes_the_stopping_branch() {
        // v = v_l = 10, s = 20, a_l = −2: v_l (v − v_l) = 0 ≤ −2·20·(−2) = 80, so
        // CAH = 10²·(−2) / (10² + 80) = −1.111…
        let p = acc();
        let l = Leader {
            gap_m: 20.0,
            speed_mps: 10.0,
            accel_mps2: -2.0,
        };
        assert!((cah_acceleration_mps2(&p, 10.0, l) + 200.0 / 180.0).abs() < 1e-12);
        // The leader's acceleration counts at most the car's own maximum.
        let fast = Leader { accel_mps2: 5.0, ..l };
        let capped = Leader { accel_mps2: 1.5, ..l };
        assert_eq!(
            cah_acceleration_mps2(&p, 10.0, fast),
            cah_acceleration_mps2(&p, 10.0, capped)
        );
    }

    #[test]
    fn coolness_zero_is_exactly_idm_and_acc_never_brakes_harder_than_idm_when_idm_brakes() {
        let idm = IdmParams::default();
        let p = acc();
        for (gap, v, vl, al) in [
            (0.5, 5.0, 5.0, 0.0),
            (3.0, 6.0, 4.0, -1.0),
            (30.0, 5.0, 5.0, 0.5),
            (1.0, 0.0, 0.0, 0.0),
        ] {
            let l = Leader {
                gap_m: gap,
                speed_mps: vl,
                accel_mps2: al,
            };
            assert_eq!(
                acceleration_mps2(&idm, v, Some(l)),
                idm_acceleration_mps2(&idm, v, Some(l))
            );
            let (a_idm, a_acc) = (idm_acceleration_mps2(&p, v, Some(l)), acceleration_mps2(&p, v, Some(l)));
            assert!(a_acc.is_finite());
            if a_idm < 0.0 {
                assert!(a_acc >= a_idm - 1e-12, "gap {gap}: ACC {a_acc} below IDM {a_idm}");
            }
        }
        assert!(IdmParams { coolness: 1.5, ..idm }.validate().is_err());
    }

    #[test]
    fn headway_refused_when_gap_too_small() {
        let p = IdmParams::default();
        assert_eq!(equilibrium_headway_s(&p, 5.0, 0.9), None);
        assert_eq!(equilibrium_headway_s(&p, 12.0, 5.0), None);
    }
}
