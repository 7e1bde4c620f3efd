//! The paper's stochastic threshold model (section IV), as pure functions.
//!
//! Every target-lane car draws, once, a reaction threshold `ρ` and a yield
//! threshold `η` (m), both compared with the ego centre's lateral offset `d_e`
//! from the lane marking (0 on the marking, positive towards the target lane).
//! The rear car's mode: `d_e < ρ` Ignore; `ρ ≤ d_e < η` Block; `d_e ≥ ρ` and
//! `d_e ≥ η` Yield. Mode is a pure function of the current offset, so it
//! switches both ways as the ego moves over and back.

use crate::checks::{in_range, positive, ParamError};
use crate::vehicle::idm::{self, IdmParams, Leader};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// The threshold ranges of one vehicle type (`[threshold.vtypes.NAME]`), m.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ThresholdRanges {
    /// Lower end of the reaction threshold's uniform range, m.
    pub reaction_min_m: f64,
    /// Upper end of the reaction threshold's uniform range, m.
    pub reaction_max_m: f64,
    /// Lower end of the yield threshold's uniform range, m.
    pub yield_min_m: f64,
    /// Upper end of the yield threshold's uniform range, m.
    pub yield_max_m: f64,
}

impl ThresholdRanges {
    /// Both ranges within ±3.7 m (a lane), each min ≤ max.
    pub fn validate(&self) -> Result<(), ParamError> {
        for (lo_key, lo, hi_key, hi) in [
            (
                "reaction_min_m",
                self.reaction_min_m,
                "reaction_max_m",
                self.reaction_max_m,
            ),
            ("yield_min_m", self.yield_min_m, "yield_max_m", self.yield_max_m),
        ] {
            in_range(lo_key, lo, -3.7, 3.7)?;
            in_range(hi_key, hi, -3.7, 3.7)?;
            if lo > hi {
                return Err(ParamError::new(
                    lo_key,
                    format!("expected at most {hi_key} = {hi}, got {lo}"),
                ));
            }
        }
        Ok(())
    }
}

/// Parameters of the threshold model (scenario table `[threshold]`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct ThresholdParams {
    /// Lower end of the reaction threshold's uniform range, m.
    pub reaction_min_m: f64,
    /// Upper end of the reaction threshold's uniform range, m.
    pub reaction_max_m: f64,
    /// Lower end of the yield threshold's uniform range, m.
    pub yield_min_m: f64,
    /// Upper end of the yield threshold's uniform range, m.
    pub yield_max_m: f64,
    /// Block: IDM minimum gap to its leader, m (smaller than the car's own).
    pub block_min_gap_m: f64,
    /// Block: IDM time headway, s (the smaller of this and the car's own).
    pub block_time_headway_s: f64,
    /// Block: IDM maximum acceleration, m/s² (larger than the car's own).
    pub block_accel_mps2: f64,
    /// Yield: IDM minimum gap kept behind the ego's rear bumper, m.
    pub yield_min_gap_m: f64,
    /// Strongest deceleration the model commands, m/s² (positive).
    pub max_decel_mps2: f64,
    /// A car that stops being the rear car keeps its own IDM under Rust's
    /// control until its IDM acceleration is within ± this, m/s², and only then
    /// goes back to SUMO (so that SUMO's model picks it up without a jump).
    pub handback_accel_mps2: f64,
    /// Other threshold ranges for cars of these SUMO vehicle types (by type
    /// id, e.g. `[threshold.vtypes.truck]`); every other car draws from the ranges above.
    /// Left out of the configuration's fingerprint when empty.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    pub vtypes: BTreeMap<String, ThresholdRanges>,
}

impl ThresholdParams {
    /// Checks every key of `[threshold]`.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.ranges().validate()?;
        for (name, ranges) in &self.vtypes {
            ranges.validate().map_err(|e| e.within(&format!("vtypes.{name}")))?;
        }
        in_range("block_min_gap_m", self.block_min_gap_m, 0.0, 10.0)?;
        positive("block_time_headway_s", self.block_time_headway_s)?;
        positive("block_accel_mps2", self.block_accel_mps2)?;
        in_range("yield_min_gap_m", self.yield_min_gap_m, 0.0, 10.0)?;
        positive("max_decel_mps2", self.max_decel_mps2)?;
        in_range("handback_accel_mps2", self.handback_accel_mps2, 0.0, 10.0)
    }
}

impl Default for ThresholdParams {
    fn default() -> Self {
        Self {
            reaction_min_m: -1.5,
            reaction_max_m: 0.4,
            yield_min_m: -2.2,
            yield_max_m: 1.1,
            block_min_gap_m: 0.5,
            block_time_headway_s: 0.1,
            block_accel_mps2: 2.5,
            yield_min_gap_m: 1.0,
            max_decel_mps2: 4.5,
            handback_accel_mps2: 0.3,
            vtypes: BTreeMap::new(),
        }
    }
}

impl ThresholdParams {
    /// The default ranges (every car whose type has none of its own).
    pub fn ranges(&self) -> ThresholdRanges {
        ThresholdRanges {
            reaction_min_m: self.reaction_min_m,
            reaction_max_m: self.reaction_max_m,
            yield_min_m: self.yield_min_m,
            yield_max_m: self.yield_max_m,
        }
    }

    /// The ranges of a car of SUMO vehicle type `vtype` (`None`: not known).
    pub fn ranges_of(&self, vtype: Option<&str>) -> ThresholdRanges {
        vtype
            .and_then(|t| self.vtypes.get(t))
            .copied()
            .unwrap_or_else(|| self.ranges())
    }
}

/// One car's thresholds, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// Reaction threshold ρ, m.
    pub reaction_m: f64,
    /// Yield threshold η, m.
    pub yield_m: f64,
}

impl Thresholds {
    /// Draws ρ then η from `rng` (the car's own stream).
    pub fn sample<R: Rng>(p: &ThresholdRanges, rng: &mut R) -> Self {
        let uniform = |rng: &mut R, lo: f64, hi: f64| {
            if hi > lo {
                rng.random_range(lo..hi)
            } else {
                lo
            }
        };
        let reaction_m = uniform(rng, p.reaction_min_m, p.reaction_max_m);
        let yield_m = uniform(rng, p.yield_min_m, p.yield_max_m);
        Self { reaction_m, yield_m }
    }
}

/// What the rear car does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, strum::Display, strum::IntoStaticStr)]
#[strum(serialize_all = "kebab-case")]
pub enum Mode {
    /// Ordinary IDM on its leader; the ego is ignored.
    Ignore,
    /// Aggressive IDM on its leader: closes the gap.
    Block,
    /// IDM with the ego as its leader: opens room.
    Yield,
}

/// The mode of a car with thresholds `th` when the ego's centre is at offset `ego_d_m`.
pub fn mode(th: &Thresholds, ego_d_m: f64) -> Mode {
    if ego_d_m < th.reaction_m {
        Mode::Ignore
    } else if ego_d_m < th.yield_m {
        Mode::Block
    } else {
        Mode::Yield
    }
}

/// The rear car's situation: its speed, its leader, and the ego ahead of it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RearSituation {
    /// Its speed, m/s.
    pub speed_mps: f64,
    /// Its own leader in the target lane.
    pub leader: Leader,
    /// The ego as its leader: gap from its front bumper to the ego's rear
    /// bumper (m, may be negative) and the ego's speed along the road.
    pub ego_as_leader: Leader,
    /// Some of the ego's body (a corner, if it is yawed) reaches into the rear
    /// car's path, in front of it.
    pub ego_in_path: bool,
}

/// Acceleration, m/s², of the rear car in `mode`, given its own IDM parameters
/// `own`, bounded to `[-max_decel, a_max of the mode]` and never below a stop.
pub fn acceleration_mps2(p: &ThresholdParams, own: &IdmParams, mode: Mode, sit: &RearSituation, dt_s: f64) -> f64 {
    let (a, a_max) = match mode {
        Mode::Ignore => (
            idm::acceleration_mps2(own, sit.speed_mps, Some(sit.leader)),
            own.max_accel_mps2,
        ),
        Mode::Block => {
            let block = IdmParams {
                min_gap_m: p.block_min_gap_m.min(own.min_gap_m),
                time_headway_s: p.block_time_headway_s.min(own.time_headway_s),
                max_accel_mps2: p.block_accel_mps2.max(own.max_accel_mps2),
                ..*own
            };
            (
                idm::acceleration_mps2(&block, sit.speed_mps, Some(sit.leader)),
                block.max_accel_mps2,
            )
        }
        Mode::Yield => {
            let behind_ego = IdmParams {
                min_gap_m: p.yield_min_gap_m,
                ..*own
            };
            let to_ego = idm::acceleration_mps2(&behind_ego, sit.speed_mps, Some(sit.ego_as_leader));
            let to_leader = idm::acceleration_mps2(own, sit.speed_mps, Some(sit.leader));
            (to_ego.min(to_leader), own.max_accel_mps2)
        }
    };
    // Nobody drives into a car that is already in front of it: with the ego's
    // body in its path, every mode also keeps IDM's distance behind the ego.
    let a = if sit.ego_in_path && mode != Mode::Yield {
        let behind_ego = IdmParams {
            min_gap_m: p.yield_min_gap_m.min(own.min_gap_m),
            ..*own
        };
        a.min(idm::acceleration_mps2(
            &behind_ego,
            sit.speed_mps,
            Some(sit.ego_as_leader),
        ))
    } else {
        a
    };
    let stop = -sit.speed_mps / dt_s;
    a.clamp(-p.max_decel_mps2, a_max).max(stop.max(-p.max_decel_mps2))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds;

    #[test]
    fn ranges_are_checked_with_their_keys() {
        assert!(ThresholdParams::default().validate().is_ok());
        let key = |p: ThresholdParams| p.validate().map_err(|e| e.key).err();
        let d = ThresholdParams::default();
        assert_eq!(
            key(ThresholdParams {
                reaction_min_m: 0.5,
                ..d.clone()
            }),
            Some("reaction_min_m".into()),
            "min above max"
        );
        assert_eq!(
            key(ThresholdParams {
                yield_min_m: -3.7,
                ..d.clone()
            }),
            None,
            "the lower bound is −3.7 m"
        );
        assert_eq!(
            key(ThresholdParams {
                yield_min_m: -3.8,
                ..d.clone()
            }),
            Some("yield_min_m".into())
        );
        assert_eq!(
            key(ThresholdParams {
                reaction_max_m: 3.8,
                ..d.clone()
            }),
            Some("reaction_max_m".into())
        );
        let equal = ThresholdParams {
            reaction_min_m: 0.2,
            reaction_max_m: 0.2,
            ..d.clone()
        };
        assert_eq!(key(equal), None, "an empty range is a fixed threshold");
        assert_eq!(
            key(ThresholdParams {
                max_decel_mps2: 0.0,
                ..d.clone()
            }),
            Some("max_decel_mps2".into())
        );
        assert_eq!(
            key(ThresholdParams {
                handback_accel_mps2: -0.1,
                ..d.clone()
            }),
            Some("handback_accel_mps2".into())
        );
        let truck = |reaction_min_m| ThresholdParams {
            vtypes: BTreeMap::from([(
                "truck".to_string(),
                ThresholdRanges {
                    reaction_min_m,
                    ..d.ranges()
                },
            )]),
            ..d.clone()
        };
        assert_eq!(key(truck(-1.0)), None);
        assert_eq!(
            key(truck(1.0)),
            Some("vtypes.truck.reaction_min_m".into()),
            "min above max"
        );
    }

    #[test]
    fn a_vehicle_type_with_ranges_of_its_own_draws_from_them() {
        let p = ThresholdParams {
            vtypes: BTreeMap::from([(
                "truck".to_string(),
                ThresholdRanges {
                    reaction_min_m: 3.0,
                    reaction_max_m: 3.0,
                    yield_min_m: 3.5,
                    yield_max_m: 3.5,
                },
            )]),
            ..ThresholdParams::default()
        };
        let truck = Thresholds::sample(&p.ranges_of(Some("truck")), &mut seeds::stream(1, "x"));
        assert_eq!((truck.reaction_m, truck.yield_m), (3.0, 3.5));
        for other in [None, Some("car")] {
            let t = Thresholds::sample(&p.ranges_of(other), &mut seeds::stream(1, "x"));
            assert!(
                (-1.5..0.4).contains(&t.reaction_m) && (-2.2..1.1).contains(&t.yield_m),
                "{t:?}"
            );
        }
    }

    #[test]
    fn each_mode_is_the_idm_with_its_own_parameters() {
        let p = ThresholdParams::default();
        let own = IdmParams {
            desired_speed_mps: 10.0,
            time_headway_s: 1.2,
            min_gap_m: 2.0,
            max_accel_mps2: 1.5,
            comfort_decel_mps2: 2.0,
            delta: 4.0,
            coolness: 0.0,
        };
        let leader = Leader::at(6.0, 5.0);
        let ego = Leader::at(4.0, 5.0);
        let sit = |in_path| RearSituation {
            speed_mps: 5.0,
            leader,
            ego_as_leader: ego,
            ego_in_path: in_path,
        };
        let idm = |q: &IdmParams, l: Leader| idm::acceleration_mps2(q, 5.0, Some(l));
        let block = IdmParams {
            min_gap_m: 0.5,
            time_headway_s: 0.1,
            max_accel_mps2: 2.5,
            ..own
        };
        let got = |m, in_path| acceleration_mps2(&p, &own, m, &sit(in_path), 0.1);
        let close = |a: f64, b: f64| (a - b).abs() < 1e-12;
        assert!(
            close(got(Mode::Block, false), idm(&block, leader).min(2.5)),
            "block: s0, T and a_max of [threshold]"
        );
        assert!(close(got(Mode::Ignore, false), idm(&own, leader).clamp(-4.5, 1.5)));
        let behind = IdmParams { min_gap_m: 1.0, ..own };
        let want_yield = idm(&behind, ego).min(idm(&own, leader)).clamp(-4.5, 1.5);
        assert!(
            close(got(Mode::Yield, false), want_yield),
            "yield: IDM behind the ego with yield_min_gap_m"
        );
        // With the ego in its path, a blocking car also keeps IDM's distance behind it.
        let guarded = idm(&block, leader).min(idm(&behind, ego)).clamp(-4.5, 2.5);
        assert!(
            close(got(Mode::Block, true), guarded),
            "{} vs {guarded}",
            got(Mode::Block, true)
        );
        assert!(got(Mode::Block, true) < got(Mode::Block, false));
    }

    #[test]
    fn an_empty_range_gives_its_one_value_and_modes_switch_at_the_thresholds() {
        let p = ThresholdParams {
            reaction_min_m: 0.2,
            reaction_max_m: 0.2,
            ..ThresholdParams::default()
        };
        assert_eq!(
            Thresholds::sample(&p.ranges(), &mut seeds::stream(1, "x")).reaction_m,
            0.2
        );
        let t = th(-0.5, 0.3);
        assert_eq!(mode(&t, -0.5), Mode::Block, "at ρ the car reacts");
        assert_eq!(mode(&t, -0.5 - 1e-9), Mode::Ignore);
        assert_eq!(mode(&t, 0.3), Mode::Yield, "at η it yields");
        assert_eq!(mode(&t, 0.3 - 1e-9), Mode::Block);
    }

    fn th(r: f64, y: f64) -> Thresholds {
        Thresholds {
            reaction_m: r,
            yield_m: y,
        }
    }

    #[test]
    fn modes_follow_the_offsets_and_switch_both_ways() {
        let t = th(-1.0, -0.3);
        let path = [-1.85, -1.2, -0.9, -0.5, -0.2, 0.1, -0.2, -0.6, -1.1, -1.85];
        let modes: Vec<Mode> = path.iter().map(|&d| mode(&t, d)).collect();
        use Mode::*;
        assert_eq!(
            modes,
            [Ignore, Ignore, Block, Block, Yield, Yield, Yield, Block, Ignore, Ignore]
        );
        // A car whose yield threshold lies below its reaction threshold yields as soon as it reacts.
        assert_eq!(mode(&th(-0.5, -2.0), -0.6), Ignore);
        assert_eq!(mode(&th(-0.5, -2.0), -0.5), Yield);
    }

    /// Kolmogorov–Smirnov statistic of `xs` against U(lo, hi).
    fn ks_uniform(xs: &mut [f64], lo: f64, hi: f64) -> f64 {
        xs.sort_by(f64::total_cmp);
        let n = xs.len() as f64;
        xs.iter()
            .enumerate()
            .map(|(i, &x)| {
                let f = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
                (f - i as f64 / n).abs().max(((i + 1) as f64 / n - f).abs())
            })
            .fold(0.0, f64::max)
    }

    fn sample_cars(n: u32, seed: u64) -> Vec<Thresholds> {
        let p = ThresholdParams::default();
        (0..n)
            .map(|i| Thresholds::sample(&p.ranges(), &mut seeds::car_stream(seed, i)))
            .collect()
    }

    #[test]
    fn thresholds_are_uniform_on_their_ranges() {
        let p = ThresholdParams::default();
        let cars = sample_cars(2000, 42);
        let mut rho: Vec<f64> = cars.iter().map(|t| t.reaction_m).collect();
        let mut eta: Vec<f64> = cars.iter().map(|t| t.yield_m).collect();
        assert!(rho.iter().all(|r| (p.reaction_min_m..p.reaction_max_m).contains(r)));
        assert!(eta.iter().all(|e| (p.yield_min_m..p.yield_max_m).contains(e)));
        // KS critical value at α = 0.01: 1.63 / sqrt(n).
        let crit = 1.63 / (cars.len() as f64).sqrt();
        let d_rho = ks_uniform(&mut rho, p.reaction_min_m, p.reaction_max_m);
        let d_eta = ks_uniform(&mut eta, p.yield_min_m, p.yield_max_m);
        assert!(d_rho < crit, "ρ KS {d_rho} ≥ {crit}");
        assert!(d_eta < crit, "η KS {d_eta} ≥ {crit}");
        // ρ and η are independent: their correlation is near zero.
        let n = cars.len() as f64;
        let (mr, me) = (rho.iter().sum::<f64>() / n, eta.iter().sum::<f64>() / n);
        let cov: f64 = cars.iter().map(|t| (t.reaction_m - mr) * (t.yield_m - me)).sum::<f64>() / n;
        let sd = |v: &[f64], m: f64| (v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n).sqrt();
        assert!((cov / (sd(&rho, mr) * sd(&eta, me))).abs() < 3.0 / n.sqrt() + 0.01);
    }

    #[test]
    fn yield_fraction_matches_the_product_of_the_two_cdfs() {
        let p = ThresholdParams::default();
        let cars = sample_cars(4000, 7);
        let cdf = |x: f64, lo: f64, hi: f64| ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
        for d in [-1.3, -0.9, -0.5, -0.05, 0.3] {
            let yielding = cars.iter().filter(|t| mode(t, d) == Mode::Yield).count() as f64;
            let n = cars.len() as f64;
            let expect = cdf(d, p.reaction_min_m, p.reaction_max_m) * cdf(d, p.yield_min_m, p.yield_max_m);
            let sigma = (expect * (1.0 - expect) / n).sqrt();
            let got = yielding / n;
            assert!(
                (got - expect).abs() <= 3.0 * sigma + 1e-12,
                "d = {d}: {got} vs {expect} ± {sigma}"
            );
        }
    }

    #[test]
    fn same_seed_same_thresholds() {
        assert_eq!(sample_cars(50, 9), sample_cars(50, 9));
        assert_ne!(sample_cars(50, 9), sample_cars(50, 10));
    }

    #[test]
    fn block_accelerates_yield_brakes_ignore_holds() {
        let p = ThresholdParams::default();
        let v = 5.0;
        let own = IdmParams {
            desired_speed_mps: 10.0,
            time_headway_s: crate::vehicle::idm::equilibrium_headway_s(&IdmParams::default(), v, 4.8).expect("T"),
            ..IdmParams::default()
        };
        let sit = RearSituation {
            speed_mps: v,
            leader: Leader::at(4.8, v),
            ego_as_leader: Leader::at(0.5, v),
            ego_in_path: false,
        };
        let a = |m| acceleration_mps2(&p, &own, m, &sit, 0.1);
        assert!(a(Mode::Ignore).abs() < 1e-9);
        assert!(a(Mode::Block) > 0.5);
        assert!(a(Mode::Yield) < -1.0);
        assert!(a(Mode::Yield) >= -p.max_decel_mps2);
        // With the ego's body already in its path, a blocking car does not ram it.
        let in_path = RearSituation {
            ego_in_path: true,
            ..sit
        };
        assert!(acceleration_mps2(&p, &own, Mode::Block, &in_path, 0.1) < 0.0);
    }
}
