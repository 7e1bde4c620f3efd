//! How SUMO names the vehicles of an episode: the ego is `ego`, traffic car
//! [`CarId`]`(n)` is `car` followed by `n` in four digits. Nothing outside
//! `src/sumo/` spells a SUMO id.

use crate::simulator::Vehicle;
use crate::world::CarId;

/// The SUMO vehicle id of the ego.
pub const EGO_ID: &str = "ego";

/// The SUMO vehicle id of traffic car `car`.
pub fn vehicle_id(car: CarId) -> String {
    format!("car{:04}", car.0)
}

/// The traffic car of a SUMO vehicle id, if it is one.
pub fn car_of(id: &str) -> Option<CarId> {
    id.strip_prefix("car")?.parse().ok().map(CarId)
}

/// The vehicle a SUMO id names.
pub fn vehicle_of(id: String) -> Vehicle {
    if id == EGO_ID {
        Vehicle::Ego
    } else {
        car_of(&id).map_or(Vehicle::Other(id), Vehicle::Car)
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
        assert_eq!(car_of("carx"), None);
        assert_eq!(vehicle_of("ego".into()), Vehicle::Ego);
        assert_eq!(vehicle_of("car0003".into()), Vehicle::Car(CarId(3)));
        assert_eq!(vehicle_of("truck".into()), Vehicle::Other("truck".into()));
    }
}
