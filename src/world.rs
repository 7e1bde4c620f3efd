//! The road-frame view a policy gets each step: the ego's own state, the
//! target-lane cars it can see (positions and speeds only: never any car's
//! hidden thresholds or mode) and the road.

/// The ego in the road frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EgoState {
    /// Centre along the road, m.
    pub s_m: f64,
    /// Centre offset from the marking, m (positive towards the target lane).
    pub d_m: f64,
    /// Heading relative to the road, rad (positive towards the target lane).
    pub heading_rad: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Front-wheel angle, rad (road-frame sign).
    pub steer_rad: f64,
}

/// A traffic car's identity for the whole episode: its place in the initial
/// queue (0 is the queue's leader). How SUMO names it is `sumo::ids`' business.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct CarId(pub u32);

impl std::fmt::Display for CarId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}", self.0)
    }
}

/// A visible target-lane car in the road frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CarState {
    /// The car.
    pub id: CarId,
    /// Centre along the road, m.
    pub s_m: f64,
    /// Centre lateral offset, m.
    pub d_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Acceleration, m/s².
    pub accel_mps2: f64,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
}

impl CarState {
    /// Front bumper `s`, m.
    pub fn front_s_m(&self) -> f64 {
        self.s_m + self.length_m / 2.0
    }
    /// Rear bumper `s`, m.
    pub fn rear_s_m(&self) -> f64 {
        self.s_m - self.length_m / 2.0
    }
}

/// Fixed facts about the road.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadInfo {
    /// Ego lane centre offset, m (−lane width / 2).
    pub ego_lane_d_m: f64,
    /// Target lane centre offset, m (+lane width / 2).
    pub target_lane_d_m: f64,
    /// Where the ego lane ends, m.
    pub ego_lane_end_s_m: f64,
    /// Speed of the traffic, m/s (known to drivers as the flow speed).
    pub traffic_speed_mps: f64,
    /// The ego lane's speed limit, m/s (SUMO's lane `speed`; ∞ when the
    /// network gives none).
    pub speed_limit_mps: f64,
}

/// Everything a policy is given for one step.
#[derive(Debug, Clone, Copy)]
pub struct WorldView<'a> {
    /// Episode time, s.
    pub time_s: f64,
    /// The ego.
    pub ego: EgoState,
    /// Ego length, m.
    pub ego_length_m: f64,
    /// Ego width, m.
    pub ego_width_m: f64,
    /// Visible target-lane cars, sorted by `s` (rear first).
    pub cars: &'a [CarState],
    /// The road.
    pub road: RoadInfo,
}
