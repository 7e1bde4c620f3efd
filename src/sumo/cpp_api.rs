//! [`CppApi`]: [`SumoApi`] through libsumo's C++ library (`libsumocpp.so` of
//! the pinned eclipse-sumo) in this process, by the C shim
//! `src/sumo/cpp/libsumo_shim.cpp` that `build.rs` compiles against the
//! venv's SUMO. No Python runs per step: one call observes everything.
//! Built only when `build.rs` found that library (`cfg(libsumo_cpp)`).

use super::api::{depart_value, CallError, CallResult, NewVehicle, RawCar, RawPose, RawType, RawView, SumoApi};
use std::ffi::{c_char, c_int, CStr, CString};

/// The shim's one observation (`DmView` in libsumo_shim.cpp).
#[repr(C)]
struct DmView {
    time_s: f64,
    ego_present: i32,
    ego: [f64; 4],
    n_cars: usize,
    cars: *const f64,
    car_ids: *const c_char,
    n_collisions: usize,
    collisions: *const c_char,
}

extern "C" {
    fn dm_error() -> *const c_char;
    fn dm_start(argv: *const *const c_char, argc: usize) -> c_int;
    fn dm_close() -> c_int;
    fn dm_step() -> c_int;
    fn dm_version(text: *mut *const c_char) -> c_int;
    fn dm_counts(loaded: *mut i64, departed: *mut i64) -> c_int;
    fn dm_has_vehicle(id: *const c_char, present: *mut i32) -> c_int;
    fn dm_subscribe_context(ego: *const c_char, range_m: f64) -> c_int;
    fn dm_pose(id: *const c_char, pose: *mut f64) -> c_int;
    fn dm_observe(ego: *const c_char, view: *mut DmView) -> c_int;
    fn dm_vehicle_type(id: *const c_char, values: *mut f64, type_id: *mut *const c_char) -> c_int;
    fn dm_set_speed_mode(id: *const c_char, mode: i32) -> c_int;
    fn dm_set_lane_change_mode(id: *const c_char, mode: i32) -> c_int;
    fn dm_lane_change_mode(id: *const c_char, mode: *mut i32) -> c_int;
    fn dm_set_speed(id: *const c_char, speed_mps: f64) -> c_int;
    fn dm_set_acceleration(id: *const c_char, accel_mps2: f64, duration_s: f64) -> c_int;
    fn dm_move_to_xy(
        id: *const c_char,
        edge: *const c_char,
        lane: i32,
        x: f64,
        y: f64,
        angle: f64,
        keep_route: i32,
    ) -> c_int;
    fn dm_add_vehicle(
        id: *const c_char,
        route: *const c_char,
        type_id: *const c_char,
        lane: *const c_char,
        pos: *const c_char,
        speed: *const c_char,
    ) -> c_int;
    fn dm_move_to(id: *const c_char, lane: *const c_char, pos_m: f64) -> c_int;
}

/// libsumo's C++ library, driven through the shim.
#[derive(Debug, Default)]
pub(super) struct CppApi;

/// `text` as a C string (SUMO's ids and file names hold no NUL).
fn c(text: &str) -> CallResult<CString> {
    CString::new(text).map_err(|_| CallError(format!("{text:?} holds a NUL character")))
}

/// The shim's status `status` as a result (its message when SUMO raised).
fn checked(status: c_int) -> CallResult<()> {
    if status == 0 {
        return Ok(());
    }
    // SAFETY: dm_error returns a NUL-terminated string owned by the shim.
    let said = unsafe { CStr::from_ptr(dm_error()) };
    Err(CallError(said.to_string_lossy().into_owned()))
}

/// The text at `at` up to its NUL, and what follows it.
///
/// # Safety
/// `at` points to a NUL-terminated string whose NUL is followed by `rest` more.
unsafe fn next_text(at: *const c_char) -> (String, *const c_char) {
    let text = CStr::from_ptr(at);
    let len = text.to_bytes().len();
    (text.to_string_lossy().into_owned(), at.add(len + 1))
}

impl SumoApi for CppApi {
    fn start(&mut self, args: &[String]) -> CallResult<()> {
        let owned: Vec<CString> = args.iter().map(|a| c(a)).collect::<CallResult<_>>()?;
        let argv: Vec<*const c_char> = owned.iter().map(|a| a.as_ptr()).collect();
        // SAFETY: argv holds argv.len() NUL-terminated strings that outlive the call.
        checked(unsafe { dm_start(argv.as_ptr(), argv.len()) })
    }

    fn close(&mut self) -> CallResult<()> {
        // SAFETY: no arguments.
        checked(unsafe { dm_close() })
    }

    fn step(&mut self) -> CallResult<()> {
        // SAFETY: no arguments.
        checked(unsafe { dm_step() })
    }

    fn version(&mut self) -> CallResult<String> {
        let mut text = std::ptr::null();
        // SAFETY: text is written with a NUL-terminated string owned by the shim.
        checked(unsafe { dm_version(&mut text) })?;
        // SAFETY: set by the successful call above.
        Ok(unsafe { CStr::from_ptr(text) }.to_string_lossy().into_owned())
    }

    fn loaded_and_departed(&mut self) -> CallResult<(i64, i64)> {
        let (mut loaded, mut departed) = (0, 0);
        // SAFETY: two valid out-pointers.
        checked(unsafe { dm_counts(&mut loaded, &mut departed) })?;
        Ok((loaded, departed))
    }

    fn has_vehicle(&mut self, id: &str) -> CallResult<bool> {
        let id = c(id)?;
        let mut present = 0;
        // SAFETY: a NUL-terminated id and a valid out-pointer.
        checked(unsafe { dm_has_vehicle(id.as_ptr(), &mut present) })?;
        Ok(present != 0)
    }

    fn subscribe_context(&mut self, ego: &str, range_m: f64) -> CallResult<()> {
        let ego = c(ego)?;
        // SAFETY: a NUL-terminated id.
        checked(unsafe { dm_subscribe_context(ego.as_ptr(), range_m) })
    }

    fn observe(&mut self, ego: &str) -> CallResult<RawView> {
        let ego = c(ego)?;
        let mut v = DmView {
            time_s: 0.0,
            ego_present: 0,
            ego: [0.0; 4],
            n_cars: 0,
            cars: std::ptr::null(),
            car_ids: std::ptr::null(),
            n_collisions: 0,
            collisions: std::ptr::null(),
        };
        // SAFETY: a NUL-terminated id and a DmView to fill.
        checked(unsafe { dm_observe(ego.as_ptr(), &mut v) })?;
        let pose = |p: &[f64]| RawPose {
            x_m: p[0],
            y_m: p[1],
            angle_deg: p[2],
            speed_mps: p[3],
        };
        let mut cars = Vec::with_capacity(v.n_cars);
        if v.n_cars > 0 {
            // SAFETY: the shim hands out 5 values and one NUL-terminated id per car.
            let values = unsafe { std::slice::from_raw_parts(v.cars, 5 * v.n_cars) };
            let mut at = v.car_ids;
            for car in values.chunks_exact(5) {
                // SAFETY: as above; one id per car.
                let (id, next) = unsafe { next_text(at) };
                at = next;
                cars.push(RawCar {
                    id,
                    pose: pose(car),
                    accel_mps2: car[4],
                });
            }
        }
        let mut collisions = Vec::with_capacity(v.n_collisions);
        let mut at = v.collisions;
        for _ in 0..v.n_collisions {
            // SAFETY: the shim hands out two NUL-terminated ids per collision.
            let (collider, next) = unsafe { next_text(at) };
            // SAFETY: as above.
            let (victim, next) = unsafe { next_text(next) };
            at = next;
            collisions.push((collider, victim));
        }
        Ok(RawView {
            time_s: v.time_s,
            ego: (v.ego_present != 0).then(|| pose(&v.ego)),
            cars,
            collisions,
        })
    }

    fn pose(&mut self, id: &str) -> CallResult<RawPose> {
        let id = c(id)?;
        let mut p = [0.0; 4];
        // SAFETY: a NUL-terminated id and room for 4 values.
        checked(unsafe { dm_pose(id.as_ptr(), p.as_mut_ptr()) })?;
        Ok(RawPose {
            x_m: p[0],
            y_m: p[1],
            angle_deg: p[2],
            speed_mps: p[3],
        })
    }

    fn vehicle_type(&mut self, id: &str) -> CallResult<RawType> {
        let id = c(id)?;
        let mut v = [0.0; 8];
        let mut type_id = std::ptr::null();
        // SAFETY: a NUL-terminated id, room for 8 values and a string out-pointer.
        checked(unsafe { dm_vehicle_type(id.as_ptr(), v.as_mut_ptr(), &mut type_id) })?;
        Ok(RawType {
            length_m: v[0],
            width_m: v[1],
            max_speed_mps: v[2],
            allowed_speed_mps: v[3],
            tau_s: v[4],
            min_gap_m: v[5],
            accel_mps2: v[6],
            decel_mps2: v[7],
            // SAFETY: set by the successful call above.
            type_id: unsafe { CStr::from_ptr(type_id) }.to_string_lossy().into_owned(),
        })
    }

    fn set_speed_mode(&mut self, id: &str, mode: i32) -> CallResult<()> {
        let id = c(id)?;
        // SAFETY: a NUL-terminated id.
        checked(unsafe { dm_set_speed_mode(id.as_ptr(), mode) })
    }

    fn set_lane_change_mode(&mut self, id: &str, mode: i32) -> CallResult<()> {
        let id = c(id)?;
        // SAFETY: a NUL-terminated id.
        checked(unsafe { dm_set_lane_change_mode(id.as_ptr(), mode) })
    }

    fn lane_change_mode(&mut self, id: &str) -> CallResult<i32> {
        let id = c(id)?;
        let mut mode = 0;
        // SAFETY: a NUL-terminated id and a valid out-pointer.
        checked(unsafe { dm_lane_change_mode(id.as_ptr(), &mut mode) })?;
        Ok(mode)
    }

    fn set_speed(&mut self, id: &str, speed_mps: f64) -> CallResult<()> {
        let id = c(id)?;
        // SAFETY: a NUL-terminated id.
        checked(unsafe { dm_set_speed(id.as_ptr(), speed_mps) })
    }

    fn set_acceleration(&mut self, id: &str, accel_mps2: f64, duration_s: f64) -> CallResult<()> {
        let id = c(id)?;
        // SAFETY: a NUL-terminated id.
        checked(unsafe { dm_set_acceleration(id.as_ptr(), accel_mps2, duration_s) })
    }

    fn move_to_xy(&mut self, id: &str, x_m: f64, y_m: f64, angle_deg: f64) -> CallResult<()> {
        let id = c(id)?;
        // SAFETY: NUL-terminated id and edge.
        checked(unsafe { dm_move_to_xy(id.as_ptr(), c"".as_ptr(), -1, x_m, y_m, angle_deg, 2) })
    }

    fn add_vehicle(&mut self, v: NewVehicle<'_>) -> CallResult<()> {
        let (id, route, type_id) = (c(v.id)?, c(v.route)?, c(v.type_id)?);
        let (lane, lane_id) = (c(v.lane_index)?, c(v.lane_id)?);
        let (pos, speed) = (c(&depart_value(v.pos_m))?, c(&depart_value(v.speed_mps))?);
        // SAFETY: NUL-terminated strings that outlive the calls.
        checked(unsafe {
            dm_add_vehicle(
                id.as_ptr(),
                route.as_ptr(),
                type_id.as_ptr(),
                lane.as_ptr(),
                pos.as_ptr(),
                speed.as_ptr(),
            )
        })?;
        // SAFETY: as above.
        checked(unsafe { dm_move_to(id.as_ptr(), lane_id.as_ptr(), v.pos_m) })
    }
}
