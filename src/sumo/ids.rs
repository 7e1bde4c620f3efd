//! How SUMO names the vehicles of an episode: the ego is `ego`, the parametric
//! queue's car [`CarId`]`(n)` is `car` followed by `n` in four digits, and any
//! other vehicle (from the user's route files) keeps its own SUMO id, given a
//! [`CarId`] from [`FOREIGN_BASE`] on in the order it is first seen. Nothing
//! outside `src/sumo/` spells a SUMO id.
//!
//! libsumo runs one simulation per process at a time, so the names of foreign
//! vehicles live in one process-wide table, cleared when a simulation starts.

use crate::simulator::Vehicle;
use crate::world::CarId;
use std::collections::BTreeMap;
use std::sync::Mutex;

/// The SUMO vehicle id of the ego.
pub const EGO_ID: &str = "ego";

/// The first [`CarId`] given to a vehicle that is not the queue's.
pub const FOREIGN_BASE: u32 = 1_000_000;

/// Foreign vehicles seen in the current simulation, both ways.
#[derive(Default)]
struct ForeignNames {
    by_name: BTreeMap<String, CarId>,
    names: Vec<String>,
}

static FOREIGN: Mutex<ForeignNames> = Mutex::new(ForeignNames {
    by_name: BTreeMap::new(),
    names: Vec::new(),
});

fn foreign() -> std::sync::MutexGuard<'static, ForeignNames> {
    FOREIGN.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// Forgets every foreign vehicle (a new simulation starts).
pub fn reset_foreign_names() {
    let mut f = foreign();
    f.by_name.clear();
    f.names.clear();
}

/// The SUMO vehicle id of traffic car `car` (the planner's stand-ins for the
/// open road, which SUMO never sees, are named for what they are).
pub fn vehicle_id(car: CarId) -> String {
    if car == crate::planner::open_road::OPEN_ROAD_AHEAD {
        return "open-road-ahead".into();
    }
    if car == crate::planner::open_road::OPEN_ROAD_BEHIND {
        return "open-road-behind".into();
    }
    if car.0 >= FOREIGN_BASE {
        if let Some(name) = foreign().names.get((car.0 - FOREIGN_BASE) as usize) {
            return name.clone();
        }
    }
    format!("car{:04}", car.0)
}

/// The queue car a SUMO id names, if it is one (`car` and at least four
/// digits, exactly as [`vehicle_id`] spells it).
fn queue_car_of(id: &str) -> Option<CarId> {
    let digits = id.strip_prefix("car")?;
    // `{n:04}` spells n in ASCII digits, at least four, with no leading zero
    // beyond the padding to four.
    let spelled = digits.len() >= 4
        && digits.bytes().all(|b| b.is_ascii_digit())
        && (digits.len() == 4 || !digits.starts_with('0'));
    let n: u32 = digits.parse().ok().filter(|_| spelled)?;
    (n < FOREIGN_BASE).then_some(CarId(n))
}

/// The traffic car of a SUMO id: a queue car by its number, any other
/// vehicle but the ego by the table of foreign names (entered if new).
pub fn car_of(id: &str) -> Option<CarId> {
    if id == EGO_ID {
        return None;
    }
    if let Some(car) = queue_car_of(id) {
        return Some(car);
    }
    let mut f = foreign();
    if let Some(&car) = f.by_name.get(id) {
        return Some(car);
    }
    let car = CarId(FOREIGN_BASE + f.names.len() as u32);
    f.names.push(id.to_string());
    f.by_name.insert(id.to_string(), car);
    Some(car)
}

/// The vehicle a SUMO id names.
pub fn vehicle_of(id: String) -> Vehicle {
    match car_of(&id) {
        Some(car) => Vehicle::Car(car),
        None => Vehicle::Ego,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_round_trip() {
        assert_eq!(vehicle_id(CarId(17)), "car0017");
        assert_eq!(car_of(&vehicle_id(CarId(17))), Some(CarId(17)));
        assert_eq!(car_of(EGO_ID), None);
        assert_eq!(vehicle_of("ego".into()), Vehicle::Ego);
        assert_eq!(vehicle_of("car0003".into()), Vehicle::Car(CarId(3)));
    }

    #[test]
    fn a_queue_car_is_named_exactly_as_vehicle_id_spells_it() {
        for n in [0, 7, 42, 999, 1000, 9999, 10_000, 123_456, FOREIGN_BASE - 1] {
            assert_eq!(queue_car_of(&format!("car{n:04}")), Some(CarId(n)), "car{n:04}");
        }
        for id in [
            "car",
            "car1",
            "car012",
            "car00001",
            "car01234",
            "car+123",
            "car 123",
            "car12a4",
            "cars0001",
            "car١٢٣٤",
            "car1000000",
        ] {
            assert_eq!(queue_car_of(id), None, "{id}");
        }
    }

    #[test]
    fn foreign_vehicles_keep_their_names_and_get_ids_in_the_order_seen() {
        // One test owns the process-wide table (tests run in parallel).
        reset_foreign_names();
        let truck = car_of("flow_main.3").expect("a car");
        let odd = car_of("car5").expect("a car");
        assert!(truck.0 >= FOREIGN_BASE && odd.0 == truck.0 + 1, "{truck} {odd}");
        assert_eq!(car_of("flow_main.3"), Some(truck), "the same name, the same car");
        assert_eq!(vehicle_id(truck), "flow_main.3");
        assert_eq!(vehicle_id(odd), "car5", "not the queue's car0005");
        assert_eq!(car_of("car0005"), Some(CarId(5)));
        assert_eq!(vehicle_of("carx".into()), Vehicle::Car(CarId(truck.0 + 2)));
        reset_foreign_names();
        assert_eq!(car_of("other"), Some(CarId(FOREIGN_BASE)), "numbering restarts");
        reset_foreign_names();
    }
}
