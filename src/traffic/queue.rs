//! The initial target-lane queue. Each car's bumper-to-bumper gap to its leader
//! is drawn from `U(mean − noise, mean + noise)` and made that car's IDM
//! equilibrium by its own headway `T`; the queue's leader drives at exactly the
//! traffic speed (its desired speed), so every gap holds while nobody interacts.

use super::leader::{self, LeaderSpeed, LeaderWave};
use super::TrafficModelKind;
use crate::checks::{in_range, in_range_above, positive, ParamError};
use crate::vehicle::idm::{equilibrium_headway_s, CarFollowing, IdmParams};
use crate::world::CarId;
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Where the background traffic comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrafficSource {
    /// The parametric target-lane queue (`gap_mean_m`, `speed_mps`, …).
    #[default]
    Queue,
    /// The user's SUMO route and flow files (`route_files`), loaded by SUMO
    /// itself: their vehicle types, routes, lanes and lane changes.
    Routes,
}

impl TrafficSource {
    fn is_queue(&self) -> bool {
        *self == TrafficSource::Queue
    }
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// `[traffic]`: the target-lane queue and its SUMO IDM parameters, or the
/// user's own SUMO demand.
#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrafficSpec {
    /// What drives the rear car: the paper's threshold model, or SUMO's IDM alone.
    pub model: TrafficModelKind,
    /// Where the traffic comes from: `"queue"` (default) or `"routes"`.
    /// (The demand keys are left out of the configuration's fingerprint at
    /// their defaults, so that a queue scenario keeps its fingerprint.)
    #[serde(skip_serializing_if = "TrafficSource::is_queue")]
    pub source: TrafficSource,
    /// With `source = "routes"`: SUMO route/flow files (`.rou.xml`), paths
    /// relative to the scenario file, loaded as SUMO's `--route-files`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub route_files: Vec<String>,
    /// With `source = "routes"`: how long SUMO runs the demand before the ego
    /// departs (the road fills up), s. Merge times count from the ego's departure.
    #[serde(skip_serializing_if = "is_zero")]
    pub warmup_s: f64,
    /// Mean bumper-to-bumper gap, m.
    pub gap_mean_m: f64,
    /// Half-width of the uniform noise on each gap, m.
    pub gap_noise_m: f64,
    /// Speed at which the queue travels, m/s (its leader's speed at t = 0).
    pub speed_mps: f64,
    /// The queue leader's speed over time: `[[t_s, v_mps], …]`, linear from
    /// `speed_mps` at t = 0 through each point, then held (empty: constant).
    #[serde(deserialize_with = "super::leader::profile_points")]
    pub leader_profile: Vec<[f64; 2]>,
    /// Or a stop-and-go wave of the leader: `{ period_s, min_speed_mps }`.
    pub leader_wave: Option<LeaderWave>,
    /// IDM desired speed of every car but the queue's leader, m/s.
    pub desired_speed_mps: f64,
    /// Car length, m.
    pub car_length_m: f64,
    /// Car width, m.
    pub car_width_m: f64,
    /// IDM minimum gap `s0`, m.
    pub idm_min_gap_m: f64,
    /// IDM maximum acceleration, m/s².
    pub idm_accel_mps2: f64,
    /// IDM comfortable deceleration, m/s².
    pub idm_decel_mps2: f64,
    /// IDM acceleration exponent δ.
    pub idm_delta: f64,
    /// The car-following model of every car Rust drives (the rear car in every
    /// mode, C-IDM's cars, the guard, the hand-back) and that the planner
    /// predicts with: `"idm"` (the paper) or `"acc"` (IDM with the
    /// constant-acceleration heuristic). SUMO drives its own cars by their vType.
    #[serde(skip_serializing_if = "CarFollowing::is_idm")]
    pub car_following: CarFollowing,
}

impl Default for TrafficSpec {
    fn default() -> Self {
        Self {
            model: TrafficModelKind::Threshold,
            source: TrafficSource::Queue,
            route_files: Vec::new(),
            warmup_s: 0.0,
            gap_mean_m: 4.8,
            gap_noise_m: 0.8,
            speed_mps: 5.0,
            leader_profile: Vec::new(),
            leader_wave: None,
            desired_speed_mps: 10.0,
            car_length_m: 4.8,
            car_width_m: 1.9,
            idm_min_gap_m: 1.0,
            idm_accel_mps2: 1.5,
            idm_decel_mps2: 2.0,
            idm_delta: 4.0,
            car_following: CarFollowing::Idm,
        }
    }
}

impl TrafficSpec {
    /// Checks every key of `[traffic]` (keys relative to the table).
    pub fn validate(&self) -> Result<(), ParamError> {
        self.validate_source()?;
        in_range_above("gap_mean_m", self.gap_mean_m, 0.0, 1000.0)?;
        in_range("gap_noise_m", self.gap_noise_m, 0.0, f64::MAX)?;
        if self.gap_noise_m >= self.gap_mean_m {
            return Err(ParamError::new(
                "gap_noise_m",
                format!(
                    "expected noise below the mean gap {} m, got {}",
                    self.gap_mean_m, self.gap_noise_m
                ),
            ));
        }
        // SUMO rounds speeds to 0.01 m/s in its inputs; a queue must move.
        in_range("speed_mps", self.speed_mps, 0.1, 70.0)?;
        leader::validate(self.speed_mps, &self.leader_profile, self.leader_wave)?;
        in_range("car_length_m", self.car_length_m, 1.0, 20.0)?;
        in_range("car_width_m", self.car_width_m, 0.5, 3.5)?;
        in_range("idm_min_gap_m", self.idm_min_gap_m, 0.0, 10.0)?;
        positive("idm_accel_mps2", self.idm_accel_mps2)?;
        positive("idm_decel_mps2", self.idm_decel_mps2)?;
        in_range("idm_delta", self.idm_delta, 1.0, 10.0)?;
        if self.from_routes() {
            // No queue: its speeds and gaps are not held against each other.
            return positive("desired_speed_mps", self.desired_speed_mps);
        }
        self.validate_queue()
    }

    /// The checks that only the built-in queue needs: its desired speed above
    /// its fastest speed, its smallest gap holdable at its speed.
    fn validate_queue(&self) -> Result<(), ParamError> {
        let fastest = self.leader_speed().max_speed_mps();
        if !(self.desired_speed_mps.is_finite() && self.desired_speed_mps > fastest) {
            return Err(ParamError::new(
                "desired_speed_mps",
                format!(
                    "expected more than the queue's fastest speed ({fastest} m/s, speed_mps or its leader's profile), got {}",
                    self.desired_speed_mps
                ),
            ));
        }
        let smallest_gap = self.gap_mean_m - self.gap_noise_m;
        let idm = traffic_idm(self, self.desired_speed_mps, 1.0);
        if equilibrium_headway_s(&idm, self.speed_mps, smallest_gap).is_none() {
            return Err(ParamError::new(
                "idm_min_gap_m",
                format!(
                    "expected a minimum gap the smallest traffic gap ({smallest_gap} m) can hold at {} m/s, got {}",
                    self.speed_mps, self.idm_min_gap_m
                ),
            ));
        }
        Ok(())
    }
}

impl TrafficSpec {
    /// The demand keys agree with `source`.
    fn validate_source(&self) -> Result<(), ParamError> {
        in_range("warmup_s", self.warmup_s, 0.0, 3600.0)?;
        match self.source {
            TrafficSource::Queue => {
                if !self.route_files.is_empty() {
                    return Err(ParamError::new(
                        "route_files",
                        "expected no route files with source = \"queue\" (set traffic.source = \"routes\" to drive SUMO's own demand)",
                    ));
                }
                if self.warmup_s > 0.0 {
                    return Err(ParamError::new(
                        "warmup_s",
                        "expected no warm-up with source = \"queue\" (the queue is in place at t = 0)",
                    ));
                }
            }
            TrafficSource::Routes => {
                if self.route_files.is_empty() {
                    return Err(ParamError::new(
                        "route_files",
                        "expected at least one SUMO route file with source = \"routes\", e.g. route_files = [\"demand.rou.xml\"]",
                    ));
                }
                if let Some(f) = self.route_files.iter().find(|f| f.trim().is_empty() || f.contains(',')) {
                    return Err(ParamError::new(
                        "route_files",
                        format!(
                            "expected file paths without commas (SUMO separates its route files by commas), got '{f}'"
                        ),
                    ));
                }
                if !self.leader_profile.is_empty() || self.leader_wave.is_some() {
                    let key = if self.leader_wave.is_some() {
                        "leader_wave"
                    } else {
                        "leader_profile"
                    };
                    return Err(ParamError::new(
                        key,
                        "expected no queue-leader profile with source = \"routes\" (the route files' vehicles drive as SUMO has them)",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Whether the traffic is the user's SUMO demand rather than the queue.
    pub fn from_routes(&self) -> bool {
        self.source == TrafficSource::Routes
    }

    /// The queue leader's speed over time.
    pub fn leader_speed(&self) -> LeaderSpeed {
        LeaderSpeed::new(self.speed_mps, &self.leader_profile, self.leader_wave)
    }
}

/// The IDM parameters of a target-lane car with desired speed `desired_mps` and headway `headway_s`.
pub fn traffic_idm(t: &TrafficSpec, desired_mps: f64, headway_s: f64) -> IdmParams {
    IdmParams {
        desired_speed_mps: desired_mps,
        time_headway_s: headway_s,
        min_gap_m: t.idm_min_gap_m,
        max_accel_mps2: t.idm_accel_mps2,
        comfort_decel_mps2: t.idm_decel_mps2,
        delta: t.idm_delta,
        coolness: t.car_following.coolness(),
    }
}

/// One car of the initial queue.
#[derive(Debug, Clone, PartialEq)]
pub struct QueuedCar {
    /// The car (its place in the queue: 0 is the leader).
    pub id: CarId,
    /// Road-frame `s` of the front bumper at t = 0, m.
    pub front_s_m: f64,
    /// Drawn gap to the car ahead, m (`None` for the leader).
    pub gap_ahead_m: Option<f64>,
    /// This car's IDM parameters.
    pub idm: IdmParams,
}

/// Builds the queue covering `[back_s_m, front_s_m]`, leader first. The leader's
/// front is placed at `front_s_m` minus a random phase in `[0, mean gap + length)`,
/// so that the ego's position relative to the gaps differs between seeds.
pub fn build_queue<R: Rng>(spec: &TrafficSpec, front_s_m: f64, back_s_m: f64, rng: &mut R) -> Vec<QueuedCar> {
    let pitch = spec.gap_mean_m + spec.car_length_m;
    let mut front = front_s_m - rng.random_range(0.0..pitch);
    let mut cars = vec![QueuedCar {
        id: CarId(0),
        front_s_m: front,
        gap_ahead_m: None,
        idm: traffic_idm(spec, spec.leader_speed().max_speed_mps(), 1.0),
    }];
    loop {
        let gap = if spec.gap_noise_m > 0.0 {
            rng.random_range(spec.gap_mean_m - spec.gap_noise_m..=spec.gap_mean_m + spec.gap_noise_m)
        } else {
            spec.gap_mean_m
        };
        front -= spec.car_length_m + gap;
        if front - spec.car_length_m < back_s_m {
            break;
        }
        let base = traffic_idm(spec, spec.desired_speed_mps, 1.0);
        // Validation guarantees a positive headway for the smallest gap.
        let headway = equilibrium_headway_s(&base, spec.speed_mps, gap).unwrap_or(base.time_headway_s);
        cars.push(QueuedCar {
            id: CarId(cars.len() as u32),
            front_s_m: front,
            gap_ahead_m: Some(gap),
            idm: IdmParams {
                time_headway_s: headway,
                ..base
            },
        });
    }
    cars
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds;

    #[test]
    fn gaps_follow_the_spec_and_positions_match_them() {
        let spec = TrafficSpec {
            gap_mean_m: 2.4,
            gap_noise_m: 0.4,
            ..TrafficSpec::default()
        };
        let cars = build_queue(&spec, 300.0, -700.0, &mut seeds::stream(3, "traffic"));
        assert!(cars.len() > 100);
        let gaps: Vec<f64> = cars.iter().filter_map(|c| c.gap_ahead_m).collect();
        assert!(gaps.iter().all(|g| (2.0..=2.8).contains(g)));
        let mean = gaps.iter().sum::<f64>() / gaps.len() as f64;
        assert!((mean - 2.4).abs() < 0.1, "mean {mean}");
        for w in cars.windows(2) {
            let gap = w[0].front_s_m - spec.car_length_m - w[1].front_s_m;
            assert!((gap - w[1].gap_ahead_m.unwrap_or_default()).abs() < 1e-9);
        }
        assert_eq!(cars[0].idm.desired_speed_mps, spec.speed_mps);
        assert!(cars.last().is_some_and(|c| c.front_s_m - spec.car_length_m >= -700.0));
    }
}
