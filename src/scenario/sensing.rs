//! The sensing range: how far along the road the ego sees target-lane cars.
//! Either a fixed distance, or `auto`: the paper's 50 m, widened where the
//! braking a merge imposes is judged (`b_safe_mps2`) to the distance a car at
//! the traffic's top speed needs to stop at that braking behind a standing
//! ego, so that no car the criterion should judge is still out of sight.

use crate::checks::{in_range, ParamError};
use serde::de::{self, Deserializer, Visitor};
use serde::{Deserialize, Serialize, Serializer};
use std::fmt;

/// The fixed range `auto` never goes below, m (the paper's sensing range).
pub const AUTO_FLOOR_M: f64 = 50.0;

/// `sensing_range_m` as written: a distance, m, or `"auto"`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum SensingRange {
    /// [`AUTO_FLOOR_M`], or the stopping sight distance at `b_safe_mps2`
    /// ([`stopping_sight_m`]) where that is longer.
    #[default]
    Auto,
    /// This distance, m (centre to centre along s).
    Fixed(f64),
}

/// What the `auto` range is made from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SightInputs {
    /// The fastest a target-lane car drives, m/s.
    pub traffic_top_speed_mps: f64,
    /// The strongest braking a merge may impose (the smallest `b_safe_mps2`
    /// set), m/s²; None: not judged, the range stays at the floor.
    pub b_safe_mps2: Option<f64>,
    /// The gap a stopped car keeps to its leader, m (the prediction IDM's `s0`).
    pub min_gap_m: f64,
    /// The ego's length, m.
    pub ego_length_m: f64,
    /// A target-lane car's length, m.
    pub car_length_m: f64,
}

/// The distance, centre to centre, m, from which a car at the traffic's top
/// speed stops at `b_safe` behind a standing ego: `v²/(2 b) + s0 + (L_ego + L)/2`,
/// rounded up to the metre. None without a `b_safe`.
pub fn stopping_sight_m(i: &SightInputs) -> Option<f64> {
    let b = i.b_safe_mps2?;
    let v = i.traffic_top_speed_mps;
    let d = v * v / (2.0 * b) + i.min_gap_m + (i.ego_length_m + i.car_length_m) / 2.0;
    Some(d.ceil())
}

impl SensingRange {
    /// The range, m.
    pub fn resolve(&self, inputs: &SightInputs) -> f64 {
        match *self {
            Self::Fixed(m) => m,
            Self::Auto => stopping_sight_m(inputs).map_or(AUTO_FLOOR_M, |d| d.max(AUTO_FLOOR_M)),
        }
    }

    /// A fixed range must lie in 5–500 m.
    pub fn validate(&self) -> Result<(), ParamError> {
        match *self {
            Self::Fixed(m) => in_range("sensing_range_m", m, 5.0, 500.0),
            Self::Auto => Ok(()),
        }
    }
}

impl Serialize for SensingRange {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match *self {
            Self::Auto => s.serialize_str("auto"),
            Self::Fixed(m) => s.serialize_f64(m),
        }
    }
}

impl<'de> Deserialize<'de> for SensingRange {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct RangeVisitor;
        impl Visitor<'_> for RangeVisitor {
            type Value = SensingRange;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a distance in metres (5–500) or \"auto\"")
            }
            fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
                Ok(SensingRange::Fixed(v))
            }
            fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
                Ok(SensingRange::Fixed(v as f64))
            }
            fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
                Ok(SensingRange::Fixed(v as f64))
            }
            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                if v == "auto" {
                    Ok(SensingRange::Auto)
                } else {
                    Err(E::invalid_value(de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(RangeVisitor)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn inputs(v: f64, b: Option<f64>) -> SightInputs {
        SightInputs {
            traffic_top_speed_mps: v,
            b_safe_mps2: b,
            min_gap_m: 1.0,
            ego_length_m: 4.8,
            car_length_m: 4.8,
        }
    }

    #[test]
    fn auto_is_the_papers_range_where_no_braking_is_judged() {
        assert_eq!(SensingRange::Auto.resolve(&inputs(28.0, None)), 50.0);
    }

    #[test]
    fn auto_is_the_papers_range_in_slow_traffic() {
        // 10²/8 + 1 + 4.8 = 18.3 m: within the floor.
        assert_eq!(SensingRange::Auto.resolve(&inputs(10.0, Some(4.0))), 50.0);
    }

    #[test]
    fn auto_grows_with_the_traffic_speed_where_braking_is_judged() {
        // 28²/8 + 1 + 4.8 = 103.8 → 104 m.
        assert_eq!(SensingRange::Auto.resolve(&inputs(28.0, Some(4.0))), 104.0);
        // A looser bound sees less far: 28²/12 + 5.8 = 71.1 → 72 m.
        assert_eq!(SensingRange::Auto.resolve(&inputs(28.0, Some(6.0))), 72.0);
    }

    #[test]
    fn a_fixed_range_is_kept_whatever_the_speed() {
        assert_eq!(SensingRange::Fixed(50.0).resolve(&inputs(28.0, Some(4.0))), 50.0);
        assert!(SensingRange::Fixed(4.0).validate().is_err());
    }

    #[test]
    fn it_reads_a_number_or_auto_and_refuses_other_words() {
        #[derive(Deserialize)]
        struct T {
            r: SensingRange,
        }
        let read = |s: &str| toml::from_str::<T>(s).map(|t| t.r);
        assert_eq!(read("r = 60").unwrap(), SensingRange::Fixed(60.0));
        assert_eq!(read("r = 60.5").unwrap(), SensingRange::Fixed(60.5));
        assert_eq!(read("r = \"auto\"").unwrap(), SensingRange::Auto);
        let e = read("r = \"far\"").unwrap_err().to_string();
        assert!(e.contains("\"auto\""), "{e}");
    }
}
