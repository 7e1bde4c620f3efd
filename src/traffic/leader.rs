//! The queue leader's speed over time: constant (the traffic speed), a
//! piecewise-linear profile (`traffic.leader_profile`), or a stop-and-go wave
//! (`traffic.leader_wave`). The queue's IDM turns the leader's changes into
//! waves that travel back through the traffic.

use crate::checks::{in_range, ParamError};
use serde::{Deserialize, Serialize};

/// `traffic.leader_wave`: the leader's speed swings between the traffic speed
/// and `min_speed_mps` as a raised cosine, starting at the traffic speed.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct LeaderWave {
    /// Period of one slow-down and recovery, s.
    pub period_s: f64,
    /// Slowest speed, reached half a period in, m/s (0: the queue stops).
    pub min_speed_mps: f64,
}

/// The queue leader's speed profile.
#[derive(Debug, Clone, PartialEq)]
pub enum LeaderSpeed {
    /// Always the traffic speed, m/s.
    Constant(f64),
    /// From the traffic speed at t = 0, linearly through each `(t_s, v_mps)`,
    /// then held at the last speed.
    Points {
        /// Speed at t = 0, m/s.
        start_mps: f64,
        /// `(t_s, v_mps)`, times increasing.
        points: Vec<(f64, f64)>,
    },
    /// A stop-and-go wave from the traffic speed `top_mps`, m/s.
    Wave {
        /// Top speed, m/s.
        top_mps: f64,
        /// The wave.
        wave: LeaderWave,
    },
}

impl LeaderSpeed {
    /// The profile of a queue at `speed_mps` with the scenario's `profile`
    /// points and `wave` (at most one of them).
    pub fn new(speed_mps: f64, profile: &[[f64; 2]], wave: Option<LeaderWave>) -> Self {
        match (profile.is_empty(), wave) {
            (false, _) => LeaderSpeed::Points {
                start_mps: speed_mps,
                points: profile.iter().map(|p| (p[0], p[1])).collect(),
            },
            (true, Some(wave)) => LeaderSpeed::Wave {
                top_mps: speed_mps,
                wave,
            },
            (true, None) => LeaderSpeed::Constant(speed_mps),
        }
    }

    /// Whether the speed ever changes (a constant leader needs no commands).
    pub fn varies(&self) -> bool {
        !matches!(self, LeaderSpeed::Constant(_))
    }

    /// The leader's speed at time `t_s` from the episode start, m/s.
    pub fn speed_at(&self, t_s: f64) -> f64 {
        match self {
            LeaderSpeed::Constant(v) => *v,
            LeaderSpeed::Points { start_mps, points } => {
                let mut prev = (0.0, *start_mps);
                for &(t, v) in points {
                    if t_s < t {
                        let share = if t > prev.0 { (t_s - prev.0) / (t - prev.0) } else { 1.0 };
                        return prev.1 + share * (v - prev.1);
                    }
                    prev = (t, v);
                }
                prev.1
            }
            LeaderSpeed::Wave { top_mps, wave } => {
                let phase = (std::f64::consts::TAU * t_s / wave.period_s).cos();
                wave.min_speed_mps + (top_mps - wave.min_speed_mps) * (1.0 + phase) / 2.0
            }
        }
    }

    /// The fastest the leader ever goes, m/s.
    pub fn max_speed_mps(&self) -> f64 {
        match self {
            LeaderSpeed::Constant(v) => *v,
            LeaderSpeed::Points { start_mps, points } => points.iter().map(|p| p.1).fold(*start_mps, f64::max),
            LeaderSpeed::Wave { top_mps, .. } => *top_mps,
        }
    }

    /// How far the leader travels in the first `duration_s` seconds, m
    /// (trapezoidal at 0.1 s; exact for the constant and piecewise-linear profiles
    /// up to the sampling of their corners).
    pub fn travel_m(&self, duration_s: f64) -> f64 {
        if let LeaderSpeed::Constant(v) = self {
            return v * duration_s;
        }
        let dt = 0.1;
        let n = (duration_s / dt).ceil() as u64;
        (0..n)
            .map(|k| {
                let (a, b) = (k as f64 * dt, ((k + 1) as f64 * dt).min(duration_s));
                0.5 * (self.speed_at(a) + self.speed_at(b)) * (b - a)
            })
            .sum()
    }
}

/// Reads `traffic.leader_profile` as `[[t_s, v_mps], …]`, refusing a point
/// that is not exactly two numbers (serde's fixed-size array would drop a third).
pub fn profile_points<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Vec<[f64; 2]>, D::Error> {
    let raw: Vec<Vec<f64>> = serde::Deserialize::deserialize(d)?;
    raw.into_iter()
        .enumerate()
        .map(|(i, point)| {
            <[f64; 2]>::try_from(point.as_slice()).map_err(|_| {
                serde::de::Error::custom(format!(
                    "point {i}: expected [t_s, v_mps], two numbers, got {}",
                    point.len()
                ))
            })
        })
        .collect()
}

/// Checks `traffic.leader_profile` and `traffic.leader_wave` for a queue at
/// `speed_mps` (keys relative to `[traffic]`).
pub fn validate(speed_mps: f64, profile: &[[f64; 2]], wave: Option<LeaderWave>) -> Result<(), ParamError> {
    if !profile.is_empty() && wave.is_some() {
        return Err(ParamError::new(
            "leader_wave",
            "expected either leader_profile or leader_wave, got both",
        ));
    }
    let mut last_t = -1.0;
    for (i, [t, v]) in profile.iter().copied().enumerate() {
        let key = format!("leader_profile[{i}]");
        if !(t.is_finite() && t > last_t && t >= 0.0) {
            return Err(ParamError::new(
                &key,
                format!("expected [t_s, v_mps] with t_s ≥ 0 and later than the point before ({last_t}), got t_s = {t}"),
            ));
        }
        in_range(&key, v, 0.0, 70.0)?;
        last_t = t;
    }
    if let Some(w) = wave {
        in_range("leader_wave.period_s", w.period_s, 1.0, 3600.0)?;
        if !(w.min_speed_mps.is_finite() && (0.0..speed_mps).contains(&w.min_speed_mps)) {
            return Err(ParamError::new(
                "leader_wave.min_speed_mps",
                format!(
                    "expected a speed from 0 up to below speed_mps = {speed_mps}, got {}",
                    w.min_speed_mps
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn points_interpolate_from_the_traffic_speed_and_hold_the_last() {
        let p = LeaderSpeed::new(5.0, &[[10.0, 0.0], [20.0, 0.0], [30.0, 4.0]], None);
        assert_eq!(p.speed_at(0.0), 5.0);
        assert!((p.speed_at(5.0) - 2.5).abs() < 1e-12);
        assert_eq!(p.speed_at(15.0), 0.0);
        assert!((p.speed_at(25.0) - 2.0).abs() < 1e-12);
        assert_eq!(p.speed_at(100.0), 4.0);
        assert_eq!(p.max_speed_mps(), 5.0);
        // 25 m (to 10 s) + 0 + 20 m (20–30 s) + 4 m/s × 10 s.
        assert!((p.travel_m(40.0) - 85.0).abs() < 1e-6, "{}", p.travel_m(40.0));
        assert!(p.varies());
    }

    #[test]
    fn the_wave_swings_between_top_and_minimum() {
        let w = LeaderSpeed::new(
            6.0,
            &[],
            Some(LeaderWave {
                period_s: 20.0,
                min_speed_mps: 0.0,
            }),
        );
        assert!((w.speed_at(0.0) - 6.0).abs() < 1e-12);
        assert!(w.speed_at(10.0).abs() < 1e-12);
        assert!((w.speed_at(20.0) - 6.0).abs() < 1e-12);
        assert!((w.speed_at(5.0) - 3.0).abs() < 1e-12);
        // The mean speed is the middle: 3 m/s over whole periods.
        assert!((w.travel_m(40.0) - 120.0).abs() < 1e-6);
        assert!(!LeaderSpeed::new(6.0, &[], None).varies());
    }

    #[test]
    fn bad_profiles_name_their_key() {
        let key = |p: &[[f64; 2]], w| validate(5.0, p, w).map_err(|e| e.key).err();
        let wave = Some(LeaderWave {
            period_s: 20.0,
            min_speed_mps: 0.0,
        });
        assert_eq!(key(&[[1.0, 2.0]], None), None);
        assert_eq!(key(&[[1.0, 2.0], [1.0, 3.0]], None), Some("leader_profile[1]".into()));
        assert_eq!(key(&[[-1.0, 2.0]], None), Some("leader_profile[0]".into()));
        assert_eq!(key(&[[1.0, -2.0]], None), Some("leader_profile[0]".into()));
        assert_eq!(key(&[[1.0, 2.0]], wave), Some("leader_wave".into()));
        assert_eq!(key(&[], wave), None);
        let slow = Some(LeaderWave {
            period_s: 20.0,
            min_speed_mps: 5.0,
        });
        assert_eq!(key(&[], slow), Some("leader_wave.min_speed_mps".into()));
        let short = Some(LeaderWave {
            period_s: 0.5,
            min_speed_mps: 0.0,
        });
        assert_eq!(key(&[], short), Some("leader_wave.period_s".into()));
    }
}
