//! [`SumoApi`]: the calls densemerge makes of a running SUMO, whichever way it
//! is driven — libsumo's C++ library in this process (headless,
//! [`super::cpp_api`]) or traci through Python (sumo-gui, [`super::py_api`]).
//! Everything that starts, steps, observes and commands an episode is written
//! once against it (`launch`, `warmup`, `bridge`).

/// A call SUMO refused, with what it said.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(super) struct CallError(pub(super) String);

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for CallError {}

/// What a call of [`SumoApi`] gives.
pub(super) type CallResult<T> = Result<T, CallError>;

/// A vehicle where SUMO has it: its front bumper's x and y (m), its angle
/// (navigation degrees: 0 north, clockwise) and its speed (m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RawPose {
    pub(super) x_m: f64,
    pub(super) y_m: f64,
    pub(super) angle_deg: f64,
    pub(super) speed_mps: f64,
}

/// A car of the context subscription around the ego.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RawCar {
    /// SUMO's vehicle id.
    pub(super) id: String,
    pub(super) pose: RawPose,
    /// Its acceleration in the last step, m/s².
    pub(super) accel_mps2: f64,
}

/// One observation as SUMO gives it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RawView {
    /// SUMO's clock, s.
    pub(super) time_s: f64,
    /// The ego, if it is in the simulation.
    pub(super) ego: Option<RawPose>,
    /// The cars the context subscription reports around the ego, in SUMO's order.
    pub(super) cars: Vec<RawCar>,
    /// The collisions SUMO detected in the last step: (collider, victim) ids.
    pub(super) collisions: Vec<(String, String)>,
}

/// A vehicle's type as SUMO has it.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RawType {
    pub(super) length_m: f64,
    pub(super) width_m: f64,
    /// The vehicle's own top speed, m/s.
    pub(super) max_speed_mps: f64,
    /// The lane's limit times the vehicle's speed factor, m/s.
    pub(super) allowed_speed_mps: f64,
    pub(super) tau_s: f64,
    pub(super) min_gap_m: f64,
    pub(super) accel_mps2: f64,
    pub(super) decel_mps2: f64,
    pub(super) type_id: String,
}

/// A vehicle to add now, on a route, placed as it is (SUMO's `vehicle.add`
/// then `moveTo`, so that no insertion check refuses a dense queue).
#[derive(Debug, Clone, Copy)]
pub(super) struct NewVehicle<'a> {
    pub(super) id: &'a str,
    pub(super) route: &'a str,
    pub(super) type_id: &'a str,
    pub(super) lane_index: &'a str,
    pub(super) lane_id: &'a str,
    /// Along the lane, m.
    pub(super) pos_m: f64,
    pub(super) speed_mps: f64,
}

/// The SUMO calls of an episode. One simulation at a time per implementation.
pub(super) trait SumoApi {
    /// Starts a simulation with SUMO's command line `args` (`args[0]`: the program).
    fn start(&mut self, args: &[String]) -> CallResult<()>;
    /// Ends the simulation.
    fn close(&mut self) -> CallResult<()>;
    /// One simulation step.
    fn step(&mut self) -> CallResult<()>;
    /// SUMO's version as it reports itself (`SUMO 1.28.0`).
    fn version(&mut self) -> CallResult<String>;
    /// The vehicles loaded and inserted in the last step.
    fn loaded_and_departed(&mut self) -> CallResult<(i64, i64)>;
    /// Whether vehicle `id` is in the simulation.
    fn has_vehicle(&mut self, id: &str) -> CallResult<bool>;
    /// Subscribes to the position, angle, speed and acceleration of every
    /// vehicle within `range_m` of vehicle `ego`.
    fn subscribe_context(&mut self, ego: &str, range_m: f64) -> CallResult<()>;
    /// The clock, the ego `ego`, its context subscription's cars and the collisions.
    fn observe(&mut self, ego: &str) -> CallResult<RawView>;
    /// Where vehicle `id` is (an error if it is not in the simulation).
    fn pose(&mut self, id: &str) -> CallResult<RawPose>;
    /// Vehicle `id`'s type.
    fn vehicle_type(&mut self, id: &str) -> CallResult<RawType>;
    fn set_speed_mode(&mut self, id: &str, mode: i32) -> CallResult<()>;
    fn set_lane_change_mode(&mut self, id: &str, mode: i32) -> CallResult<()>;
    fn lane_change_mode(&mut self, id: &str) -> CallResult<i32>;
    /// Holds vehicle `id` at `speed_mps` (−1: SUMO's own speed again).
    fn set_speed(&mut self, id: &str, speed_mps: f64) -> CallResult<()>;
    /// Vehicle `id` accelerates at `accel_mps2` for `duration_s`.
    fn set_acceleration(&mut self, id: &str, accel_mps2: f64, duration_s: f64) -> CallResult<()>;
    /// Places vehicle `id`'s front bumper at (`x_m`, `y_m`), heading `angle_deg`,
    /// anywhere (SUMO's `moveToXY` with no edge, no lane, `keepRoute` 2).
    fn move_to_xy(&mut self, id: &str, x_m: f64, y_m: f64, angle_deg: f64) -> CallResult<()>;
    fn add_vehicle(&mut self, v: NewVehicle<'_>) -> CallResult<()>;
}

/// A departure position or speed as `vehicle.add` takes it (text, 6 decimals).
pub(super) fn depart_value(x: f64) -> String {
    format!("{x:.6}")
}
