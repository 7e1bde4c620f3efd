//! Fuzzing the scenario loader: the bundled scenarios' text under random
//! edits — TOML punctuation, tables, non-finite and huge numbers, deleted and
//! duplicated lines — must load or be refused with an error, never panic.
//! Runs 256 cases here; `scripts/fuzz.sh` runs many more for a bounded time.

mod common;

use densemerge::scenario;
use proptest::prelude::*;

const SNIPPETS: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e400",
    "-1e308",
    "0",
    "-0.0",
    "1e-320",
    "18446744073709551615",
    "\"x\"",
    "[",
    "]",
    "=",
    "\n",
    "[traffic]\n",
    "[ego]\n",
    "[planner]\n",
    "[[planner.intentions]]\n",
    "[threshold]\n",
    "[network]\n",
    "sumocfg = \"/dev/null\"\n",
    "weights = [1, 2, 3, 4]\n",
    "depth = 99\n",
    "step_s = 1e-9\n",
    "timeout_s = 1e300\n",
    "speed_mps = 1e-12\n",
    "gap_noise_m = 100\n",
    "{",
    "}",
    ",",
    ".",
    "#",
    "'",
    "\\u0000",
];

const VALUES: &[&str] = &[
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0",
    "-1",
    "1e-300",
    "9223372036854775807",
    "-9223372036854775808",
    "\"\"",
    "\"game-tree\"",
    "\"joint\"",
    "true",
    "[]",
    "[1.0, 2.0, 3.0]",
    "{}",
    "0.0001",
    "3.7",
    "-3.7",
    "100000",
];

#[derive(Debug, Clone)]
enum Edit {
    Insert(usize, usize),
    Delete(usize, usize),
    DuplicateLine(usize),
    /// The value of the k-th `key = value` line replaced by a snippet.
    ReplaceValue(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0..SNIPPETS.len()).prop_map(|(at, s)| Edit::Insert(at, s)),
        (any::<usize>(), 1usize..40).prop_map(|(at, n)| Edit::Delete(at, n)),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), 0..VALUES.len()).prop_map(|(k, v)| Edit::ReplaceValue(k, v)),
    ]
}

fn apply(text: &str, edits: &[Edit]) -> String {
    let mut t: Vec<char> = text.chars().collect();
    for e in edits {
        let n = t.len().max(1);
        match *e {
            Edit::Insert(at, s) => {
                let at = at % n;
                t.splice(at..at, SNIPPETS[s].chars());
            }
            Edit::Delete(at, len) => {
                let at = at % n;
                let end = (at + len).min(t.len());
                t.drain(at..end);
            }
            Edit::ReplaceValue(k, v) => {
                let s: String = t.iter().collect();
                let mut lines: Vec<String> = s.lines().map(String::from).collect();
                let keyed: Vec<usize> = (0..lines.len()).filter(|&i| lines[i].contains('=')).collect();
                if !keyed.is_empty() {
                    let i = keyed[k % keyed.len()];
                    let key = lines[i].split('=').next().unwrap_or_default().to_string();
                    lines[i] = format!("{key}= {}", VALUES[v]);
                    t = lines.join("\n").chars().collect();
                }
            }
            Edit::DuplicateLine(k) => {
                let s: String = t.iter().collect();
                let lines: Vec<&str> = s.lines().collect();
                if !lines.is_empty() {
                    let line = lines[k % lines.len()];
                    t.extend(format!("\n{line}\n").chars());
                }
            }
        }
    }
    t.into_iter().collect()
}

proptest! {
    #[test]
    fn edited_scenarios_load_or_are_refused_without_panicking(
        file in prop::sample::select(vec!["gap-2.4.toml", "gap-4.8.toml", "gap-9.6.toml"]),
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let dir = common::root().join("scenarios");
        let original = std::fs::read_to_string(dir.join(file)).expect("bundled");
        let text = apply(&original, &edits);
        // A path beside the bundled ones, so that the relative network path resolves.
        let path = dir.join("fuzzed.toml");
        if let Ok(raw) = scenario::parse(&path, &text) {
            if let Err(e) = scenario::validate(&path, raw) {
                let message = e.to_string();
                prop_assert!(!message.contains('\n'), "one line: {message}");
                prop_assert!(message.contains("fuzzed.toml"), "names the file: {message}");
            }
        }
    }
}
