//! Keys of `[planner]` that moved into a group of their own (or became
//! derived): a scenario that still sets one is refused with the key's new
//! place, instead of serde's bare "unknown field".

/// `(old key under [planner], its new place)`.
pub const MOVED: [(&str, &str); 16] = [
    ("horizon_distance_m", "planner.robustness.horizon_distance_m"),
    ("max_horizon_s", "planner.robustness.max_horizon_s"),
    ("unresponsive_from_d_m", "planner.robustness.unresponsive_from_d_m"),
    ("roll_share", "planner.robustness.roll_share"),
    ("roll_until_m", "planner.robustness.roll_until_m"),
    ("slot_margin_m", "planner.robustness.slot_margin_m"),
    ("fallback_roll_mps", "planner.robustness.fallback_roll_mps"),
    ("steer_lookahead_min_m", "planner.robustness.steer_lookahead_min_m"),
    ("stop_margin_m", "planner.robustness.stop_margin_m"),
    ("in_path_decel_mps2", "planner.robustness.in_path_decel_mps2"),
    ("braking_persists_s", "planner.robustness.braking_persists_s"),
    ("interaction", "planner.ablation.interaction"),
    (
        "observe_following_as_neither",
        "planner.ablation.observe_following_as_neither",
    ),
    ("observe_leader_explained", "planner.ablation.observe_leader_explained"),
    ("monitor", "planner.ablation.monitor"),
    ("open_road_m", "sensing_range_m"),
];

/// The first key of `scenario` (a parsed scenario file) that moved:
/// `(its dotted old name, what to write instead)`.
pub fn first_moved(scenario: &toml::Table) -> Option<(String, String)> {
    let planner = scenario.get("planner")?.as_table()?;
    MOVED
        .iter()
        .find(|(old, _)| planner.contains_key(*old))
        .map(|(old, new)| {
            let instead = if *new == "sensing_range_m" {
                "expected no such key: the planner's open road is the scenario's sensing range, \
             set it with sensing_range_m"
                    .to_string()
            } else {
                format!("expected it under its new name {new} (the key moved there)")
            };
            (format!("planner.{old}"), instead)
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn table(text: &str) -> toml::Table {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn a_moved_key_is_named_with_its_new_place() {
        let (key, expected) = first_moved(&table("[planner]\nroll_share = 0.2\n")).unwrap();
        assert_eq!(key, "planner.roll_share");
        assert!(expected.contains("planner.robustness.roll_share"), "{expected}");
        let (key, expected) = first_moved(&table("[planner]\nmonitor = false\n")).unwrap();
        assert_eq!(key, "planner.monitor");
        assert!(expected.contains("planner.ablation.monitor"), "{expected}");
        let (_, expected) = first_moved(&table("[planner]\nopen_road_m = 60\n")).unwrap();
        assert!(expected.contains("sensing_range_m"), "{expected}");
    }

    #[test]
    fn keys_in_their_place_are_not_moved() {
        let text = "[planner]\nhorizon_s = 2\n[planner.robustness]\nroll_share = 0.2\n[traffic]\nmonitor = 1\n";
        assert_eq!(first_moved(&table(text)), None);
    }

    #[test]
    fn every_moved_key_names_a_key_that_exists() {
        let grouped = serde_json::to_value(super::super::PlannerParams::default()).unwrap();
        for (old, new) in MOVED {
            assert!(grouped.get(old).is_none(), "{old} is still a key of [planner]");
            if let Some(rest) = new.strip_prefix("planner.") {
                let (group, key) = rest.split_once('.').unwrap();
                assert!(grouped[group].get(key).is_some(), "{new} is not a key");
            }
        }
    }
}
