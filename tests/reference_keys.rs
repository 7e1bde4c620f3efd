//! The scenario key reference (`docs/reference.md`, "Scenario keys" and the
//! sections under it) cannot drift from the structs: every key a scenario
//! may set is documented, every documented key exists, and every default the
//! tables state is the struct's `Default`.

mod common;

use densemerge::planner::params::PlannerParams;
use densemerge::planner::response_types::ResponseTypeParams;
use densemerge::scenario::RawScenario;
use serde_json::Value;
use std::collections::BTreeMap;

/// Every key of a scenario, dotted, with its default where the default
/// struct serializes it (`Some(Null)`: none): the default `RawScenario` (its
/// planner grouped, as a file writes it) flattened, and the fields serde
/// lists for each table (which include the keys left out at their defaults).
fn struct_keys() -> BTreeMap<String, Option<Value>> {
    let planner = PlannerParams {
        b_safe_mps2: Some(0.0),
        response_types: Some(ResponseTypeParams::default()),
        ..PlannerParams::default()
    };
    let mut top = serde_json::to_value(RawScenario::default()).expect("json");
    top["planner"] = serde_json::to_value(&planner).expect("json");
    top["planner"]["b_safe_mps2"] = Value::Null;
    let mut out = BTreeMap::new();
    flatten("", &top, &mut out);
    out.insert("planner.response_types".into(), Some(Value::Null));
    let tables: Vec<String> = std::iter::once(String::new())
        .chain(fields_of(""))
        .chain(
            [
                "planner.robustness",
                "planner.ablation",
                "planner.prediction_idm",
                "planner.response_types",
            ]
            .map(String::from),
        )
        .collect();
    for table in tables {
        for field in fields_of(&table) {
            let key = if table.is_empty() {
                field
            } else {
                format!("{table}.{field}")
            };
            out.entry(key).or_insert(None);
        }
    }
    // Set from traffic.car_following, refused as a key.
    out.remove("planner.prediction_idm.coolness");
    // A table is documented by its keys (an optional one by a row of its own).
    let all: Vec<String> = out.keys().cloned().collect();
    out.retain(|k, _| k == "planner.response_types" || !all.iter().any(|o| o.starts_with(&format!("{k}."))));
    out.retain(|k, _| k != "threshold.vtypes");
    out
}

/// The fields serde names for the table `table` ("" the top level), from the
/// error an unknown key gets ("expected one of …"); none where it names none.
fn fields_of(table: &str) -> Vec<String> {
    let text = if table.is_empty() {
        "__x = 1".to_string()
    } else {
        format!("[{table}]\n__x = 1")
    };
    let message = toml::from_str::<RawScenario>(&text).unwrap_err().message().to_string();
    if !message.starts_with("unknown field") {
        return Vec::new();
    }
    let list = message.split("expected one of ").nth(1).unwrap_or("");
    list.split(", ")
        .map(|f| f.trim_matches('`').to_string())
        .filter(|f| !f.is_empty())
        .collect()
}

/// Whether a scenario may set `key`: the parser does not call it unknown.
fn is_a_key(key: &str) -> bool {
    let (table, name) = key.rsplit_once('.').unwrap_or(("", key));
    let text = if table.is_empty() {
        format!("{name} = \"__\"")
    } else {
        format!("[{table}]\n{name} = \"__\"")
    };
    match toml::from_str::<RawScenario>(&text) {
        Ok(_) => true,
        Err(e) => !e.message().starts_with("unknown field"),
    }
}

/// Tables become dotted keys; arrays and scalars are leaves.
fn flatten(prefix: &str, v: &Value, out: &mut BTreeMap<String, Option<Value>>) {
    match v {
        Value::Object(m) => {
            for (k, v) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, v, out);
            }
        }
        _ => {
            out.insert(prefix.to_string(), Some(v.clone()));
        }
    }
}

/// Keys the tables name though no default struct serializes them: optional
/// keys whose default is none, and per-type tables.
fn optional(key: &str) -> bool {
    key.starts_with("threshold.vtypes.") || key == "traffic.leader_wave" || key.starts_with("traffic.leader_wave.")
}

/// `(keys, default cell)` of every key row in the reference's scenario tables.
fn documented() -> Vec<(Vec<String>, String)> {
    let text = std::fs::read_to_string(common::root().join("docs/reference.md")).expect("reference");
    let start = text.find("\n## Scenario keys").expect("the Scenario keys section");
    let rest = &text[start + 1..];
    let end = rest[3..].find("\n## ").map_or(rest.len(), |i| i + 3);
    let mut rows = Vec::new();
    for line in rest[..end].lines().filter(|l| l.starts_with("| `")) {
        let cells: Vec<&str> = line.split(" | ").collect();
        let keys: Vec<String> = cells[0]
            .trim_start_matches("| ")
            .split(", ")
            .map(|k| k.trim_matches('`').to_string())
            .collect();
        rows.push((keys, cells.get(1).copied().unwrap_or("").to_string()));
    }
    rows
}

/// The table rows of a section that document `[planner.response_types]`,
/// `[cidm]` and the like carry full dotted keys, so `name` and `seed` are
/// the only keys without a dot; a `…suffix` key takes the first key's prefix.
fn expand(keys: &[String]) -> Vec<String> {
    let first = keys[0].clone();
    keys.iter()
        .map(|k| match k.strip_prefix('…') {
            Some(suffix) => {
                let prefix = &first[..first.rfind('.').unwrap_or(0)];
                format!("{prefix}.{suffix}")
            }
            None => k.clone(),
        })
        .collect()
}

/// A default cell's value, where it states one plainly.
fn stated(cell: &str) -> Option<Value> {
    let c = cell.trim().replace('−', "-");
    if c.starts_with("none") {
        return Some(Value::Null);
    }
    let c = c.trim_matches('`');
    serde_json::from_str(c).ok()
}

fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => (x.as_f64().unwrap() - y.as_f64().unwrap()).abs() < 1e-12,
        (Value::Array(x), Value::Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same(a, b)),
        _ => a == b,
    }
}

#[test]
fn every_scenario_key_is_documented_and_every_documented_key_exists() {
    let keys = struct_keys();
    let mut seen = std::collections::BTreeSet::new();
    let mut unknown = Vec::new();
    for (cell, _) in documented() {
        for k in expand(&cell) {
            if keys.contains_key(&k) {
                seen.insert(k);
            } else if !optional(&k) && !is_a_key(&k) {
                unknown.push(k);
            }
        }
    }
    let undocumented: Vec<&String> = keys.keys().filter(|k| !seen.contains(*k)).collect();
    assert!(unknown.is_empty(), "documented keys that do not exist: {unknown:?}");
    assert!(
        undocumented.is_empty(),
        "keys docs/reference.md does not document: {undocumented:?}"
    );
}

#[test]
fn every_stated_default_is_the_structs() {
    let keys = struct_keys();
    let mut wrong = Vec::new();
    for (cell, default) in documented() {
        let names = expand(&cell);
        let values: Vec<&str> = if names.len() > 1 {
            default.split(", ").collect()
        } else {
            vec![default.as_str()]
        };
        if values.len() != names.len() {
            continue;
        }
        for (k, v) in names.iter().zip(values) {
            if let (Some(Some(actual)), Some(doc)) = (keys.get(k), stated(v)) {
                if !same(actual, &doc) {
                    wrong.push(format!("{k}: docs say {v}, the struct has {actual}"));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "defaults docs/reference.md states wrongly: {wrong:#?}"
    );
}
