//! One generic check over a parsed TOML document: every float in every key,
//! at any depth, must be finite. TOML allows `nan` and `inf`; no parameter
//! of densemerge means anything with them.

/// The dotted key and value of the first non-finite float in `table`, if any
/// (array elements as `key[i]`).
pub fn first_non_finite(table: &toml::Table) -> Option<(String, f64)> {
    table.iter().find_map(|(k, v)| in_value(k, v))
}

fn in_value(key: &str, value: &toml::Value) -> Option<(String, f64)> {
    match value {
        toml::Value::Float(f) if !f.is_finite() => Some((key.to_string(), *f)),
        toml::Value::Table(t) => t.iter().find_map(|(k, v)| in_value(&format!("{key}.{k}"), v)),
        toml::Value::Array(items) => items
            .iter()
            .enumerate()
            .find_map(|(i, v)| in_value(&format!("{key}[{i}]"), v)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first(text: &str) -> Option<(String, f64)> {
        first_non_finite(&toml::from_str(text).unwrap_or_else(|e| panic!("{e}")))
    }

    #[test]
    fn every_nan_and_infinity_is_found_with_its_key() {
        assert_eq!(first("a = 1.0\n[t]\nb = 2"), None);
        assert_eq!(
            first("[ego]\nmax_speed_mps = inf").map(|f| f.0),
            Some("ego.max_speed_mps".into())
        );
        assert_eq!(
            first("[planner]\nweights = [1.0, -inf, 0.0]").map(|f| f.0),
            Some("planner.weights[1]".into())
        );
        let (key, v) = first("[[planner.intentions]]\nname = \"x\"\nlateral_d_m = nan").expect("found");
        assert_eq!(key, "planner.intentions[0].lateral_d_m");
        assert!(v.is_nan());
    }
}
