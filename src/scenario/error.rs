//! Errors of loading a scenario: each names the file, and the key and what was
//! expected where there is one, on one line.

use std::path::PathBuf;

/// A scenario that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("{}: cannot read scenario: {source}", file.display())]
    Unreadable {
        /// The scenario file.
        file: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The file is not valid TOML of the scenario's shape.
    #[error("{}: {message}", file.display())]
    Syntax {
        /// The scenario file.
        file: PathBuf,
        /// Line, key and what the parser expected.
        message: String,
    },
    /// A key has a value outside its range.
    #[error("{}: key '{key}': {expected}", file.display())]
    Invalid {
        /// The scenario file.
        file: PathBuf,
        /// Dotted key, e.g. `traffic.gap_noise_m`.
        key: String,
        /// What was expected, with the value found.
        expected: String,
    },
    /// The network the scenario names is missing or not a merge.
    #[error("{}: key 'network.sumocfg': {source}", file.display())]
    Network {
        /// The scenario file.
        file: PathBuf,
        /// The network's own error (it names the network file).
        source: crate::network::NetworkError,
    },
}

impl ScenarioError {
    /// Turns a TOML error into one line: `line N: key 'k': message`.
    pub(crate) fn from_toml(file: PathBuf, text: &str, e: &toml::de::Error) -> Self {
        let mut message = e.message().replace('\n', " ");
        if let Some(span) = e.span() {
            let line_no = text[..span.start.min(text.len())].matches('\n').count() + 1;
            let line = text.lines().nth(line_no - 1).unwrap_or_default();
            let table = text
                .lines()
                .take(line_no - 1)
                .filter_map(|l| l.trim().strip_prefix('[').and_then(|l| l.split(']').next()))
                .last()
                .map(|t| format!("{}.", t.trim_matches(['[', ']', ' '])))
                .unwrap_or_default();
            let key = line.split('=').next().unwrap_or_default().trim();
            let header = line.trim().strip_prefix('[').and_then(|l| l.split(']').next());
            let missing = e
                .message()
                .strip_prefix("missing field `")
                .and_then(|m| m.split('`').next());
            message = if let Some(field) = missing {
                // The span is the whole table that lacks the field.
                let line_start = text[..span.start.min(text.len())].rfind('\n').map_or(0, |i| i + 1);
                let inline = line
                    .find('=')
                    .is_some_and(|eq| span.start >= line_start + eq && !key.is_empty());
                let within = match header.filter(|_| !line.contains('=')) {
                    Some(name) => format!("{}.", name.trim_matches(['[', ']', ' '])),
                    // An inline table (`key = { … }`) lacks the field.
                    None if inline => format!("{table}{key}."),
                    None => table,
                };
                format!("key '{within}{field}': missing, expected a value for it")
            } else if let Some(name) = header.filter(|_| !line.contains('=')) {
                format!(
                    "line {line_no}: table '{}': {message}",
                    name.trim_matches(['[', ']', ' '])
                )
            } else if line.contains('=') && !key.is_empty() {
                format!("line {line_no}: key '{table}{key}': {message}")
            } else {
                format!("line {line_no}: {message}")
            };
        }
        Self::Syntax { file, message }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn message_of(text: &str) -> String {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Shape {
            name: String,
            seed_sets: u32,
            traffic: Option<Traffic>,
        }
        #[derive(Debug, serde::Deserialize)]
        #[serde(deny_unknown_fields)]
        #[allow(dead_code)]
        struct Traffic {
            speed_mps: f64,
        }
        let e = toml::from_str::<Shape>(text).expect_err("refused");
        ScenarioError::from_toml(PathBuf::from("s.toml"), text, &e).to_string()
    }

    #[test]
    fn a_missing_key_is_named_not_the_first_key_of_its_table() {
        assert_eq!(
            message_of("name = \"x\"\n"),
            "s.toml: key 'seed_sets': missing, expected a value for it"
        );
        assert_eq!(
            message_of("name = \"x\"\nseed_sets = 1\n[traffic]\n"),
            "s.toml: key 'traffic.speed_mps': missing, expected a value for it"
        );
        assert_eq!(
            message_of("name = \"x\"\nseed_sets = 1\ntraffic = { }\n"),
            "s.toml: key 'traffic.speed_mps': missing, expected a value for it",
            "an inline table"
        );
        let unknown = message_of("name = \"x\"\nseed_sets = 1\n[traffic]\nspeed_mps = 1.0\nbogus = 2\n");
        assert!(
            unknown.starts_with("s.toml: line 5: key 'traffic.bogus': unknown field"),
            "{unknown}"
        );
    }
}
