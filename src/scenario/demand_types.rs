//! The car-following values SUMO drives its own demand by: the `vType`s of a
//! scenario's route files. With `traffic.source = "routes"` the planner
//! predicts SUMO's cars with them where `planner.prediction_idm` leaves its
//! minimum gap, acceleration and deceleration at their defaults
//! (`planner.prediction_from_demand`, on in the OSM scenarios), since SUMO's
//! IDM keeps its `minGap` whatever the speed difference and a prediction with a
//! shorter one reads a cut-in 1 m ahead of a bumper as harmless.

use crate::vehicle::idm::IdmParams;
use std::path::Path;

/// SUMO's defaults for a passenger car's `vType` (`minGap`, `accel`, `decel`).
const SUMO_DEFAULT: DemandValues = DemandValues {
    min_gap_m: 2.5,
    accel_mps2: 2.6,
    decel_mps2: 4.5,
};

/// The largest of each value over the demand's car `vType`s (pedestrians and
/// bicycles left out; an attribute a `vType` leaves out takes SUMO's
/// passenger default, and so does a demand that defines no `vType`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DemandValues {
    /// `minGap`, m.
    pub min_gap_m: f64,
    /// `accel`, m/s².
    pub accel_mps2: f64,
    /// `decel`, m/s².
    pub decel_mps2: f64,
}

/// The first car `vType` of `text` (its id and model) that names a
/// `laneChangeModel` other than SL2015: SUMO's sublane model, which the
/// `sumo-sl2015` policy runs, refuses it ("not compatible with sublane
/// simulation"). A `vType` that leaves the model out gets SL2015 there.
pub fn sublane_refused_type(text: &str) -> Option<(String, String)> {
    let doc = roxmltree::Document::parse(text).ok()?;
    doc.descendants()
        .filter(|n| n.has_tag_name("vType"))
        .find_map(|t| match t.attribute("laneChangeModel") {
            Some(model) if model != "SL2015" => Some((t.attribute("id").unwrap_or("").to_owned(), model.to_owned())),
            _ => None,
        })
}

impl DemandValues {
    /// The values of the route files' texts.
    pub fn of_texts<'a>(texts: impl IntoIterator<Item = &'a str>) -> Self {
        let mut found: Option<Self> = None;
        for text in texts {
            let Ok(doc) = roxmltree::Document::parse(text) else {
                continue;
            };
            for t in doc.descendants().filter(|n| n.has_tag_name("vType")) {
                if matches!(t.attribute("vClass"), Some("pedestrian" | "bicycle")) {
                    continue;
                }
                let num = |key: &str, default: f64| {
                    t.attribute(key)
                        .and_then(|v| v.trim().parse::<f64>().ok())
                        .filter(|v| v.is_finite() && *v > 0.0)
                        .unwrap_or(default)
                };
                let v = Self {
                    min_gap_m: num("minGap", SUMO_DEFAULT.min_gap_m),
                    accel_mps2: num("accel", SUMO_DEFAULT.accel_mps2),
                    decel_mps2: num("decel", SUMO_DEFAULT.decel_mps2),
                };
                found = Some(found.map_or(v, |f| f.max(&v)));
            }
        }
        found.unwrap_or(SUMO_DEFAULT)
    }

    /// The values of the route files at `paths` (a file that cannot be read
    /// adds nothing; validation has already found each one).
    pub fn of_files(paths: &[impl AsRef<Path>]) -> Self {
        let texts: Vec<String> = paths
            .iter()
            .filter_map(|p| crate::files::read_text(p.as_ref()).ok())
            .collect();
        Self::of_texts(texts.iter().map(String::as_str))
    }

    fn max(&self, o: &Self) -> Self {
        Self {
            min_gap_m: self.min_gap_m.max(o.min_gap_m),
            accel_mps2: self.accel_mps2.max(o.accel_mps2),
            decel_mps2: self.decel_mps2.max(o.decel_mps2),
        }
    }

    /// `idm` predicting with these values where it keeps the defaults' minimum
    /// gap, acceleration and deceleration (all three; otherwise as it is).
    pub fn fill(&self, idm: IdmParams) -> IdmParams {
        let d = IdmParams::default();
        let at_defaults = idm.min_gap_m == d.min_gap_m
            && idm.max_accel_mps2 == d.max_accel_mps2
            && idm.comfort_decel_mps2 == d.comfort_decel_mps2;
        if !at_defaults {
            return idm;
        }
        IdmParams {
            min_gap_m: self.min_gap_m,
            max_accel_mps2: self.accel_mps2,
            comfort_decel_mps2: self.decel_mps2,
            ..idm
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_named_model_other_than_sl2015_is_refused_by_the_sublane_model() {
        let types = |attrs: &str| format!(r#"<routes><vType id="a"/><vType id="b" {attrs}/></routes>"#);
        assert_eq!(sublane_refused_type(&types("")), None);
        assert_eq!(sublane_refused_type(&types(r#"laneChangeModel="SL2015""#)), None);
        assert_eq!(
            sublane_refused_type(&types(r#"laneChangeModel="LC2013""#)),
            Some(("b".to_owned(), "LC2013".to_owned()))
        );
    }

    const OSM: &str = r#"<routes>
        <vType id="car" vClass="passenger" minGap="2.5" accel="2.0" decel="4.5" tau="1.2"/>
        <vType id="truck" vClass="truck" minGap="2.5" accel="1.0" decel="4.0" tau="1.5"/>
        <vType id="walker" vClass="pedestrian" minGap="9" accel="9" decel="9"/>
    </routes>"#;

    #[test]
    fn the_largest_value_of_the_car_types_is_taken() {
        let v = DemandValues::of_texts([OSM]);
        assert_eq!((v.min_gap_m, v.accel_mps2, v.decel_mps2), (2.5, 2.0, 4.5));
    }

    #[test]
    fn a_missing_attribute_or_type_takes_sumos_default() {
        let v = DemandValues::of_texts([r#"<routes><vType id="a" minGap="1.5"/></routes>"#]);
        assert_eq!((v.min_gap_m, v.accel_mps2, v.decel_mps2), (1.5, 2.6, 4.5));
        assert_eq!(DemandValues::of_texts(["<routes/>"]), SUMO_DEFAULT);
    }

    #[test]
    fn a_prediction_set_by_the_user_is_kept() {
        let v = DemandValues::of_texts([OSM]);
        let filled = v.fill(IdmParams::default());
        assert_eq!(filled.min_gap_m, 2.5);
        assert_eq!(filled.desired_speed_mps, IdmParams::default().desired_speed_mps);
        let own = IdmParams {
            min_gap_m: 1.2,
            ..IdmParams::default()
        };
        assert_eq!(v.fill(own), own);
    }
}
