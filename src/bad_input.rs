//! [`BadInput`]: an error in what the user gave (a scenario, a spec, an output
//! path), theirs to fix. The command line exits with code 2 on it; the Python
//! package raises `densemerge.ScenarioError`.

/// An error in what the user gave, as one line.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadInput(pub String);

/// Wraps any displayable error as [`BadInput`].
pub fn bad_input(e: impl std::fmt::Display) -> anyhow::Error {
    anyhow::Error::new(BadInput(e.to_string()))
}

/// Whether `e` (or anything in its chain) is [`BadInput`].
pub fn is_bad_input(e: &anyhow::Error) -> bool {
    e.chain().any(|c| c.is::<BadInput>())
}

/// A simulator error as an error of the run: [`BadInput`] when the
/// installation or the scenario's files are the cause, a failure otherwise.
pub fn sim_error(e: crate::simulator::SimError) -> anyhow::Error {
    if e.is_bad_input() {
        anyhow::Error::new(BadInput(e.chain()))
    } else {
        anyhow::Error::new(e)
    }
}

/// A simulator error while running `scenario`: as [`sim_error`], with the
/// scenario file named; SUMO refusing the scenario's files is blamed on its
/// `network.sumocfg` key (or the key the error names).
pub fn sim_error_in(scenario: &std::path::Path, e: crate::simulator::SimError) -> anyhow::Error {
    use crate::simulator::SimErrorKind;
    match e.kind() {
        SimErrorKind::Rejected => anyhow::Error::new(BadInput(format!(
            "{}: key '{}': {}",
            scenario.display(),
            e.key().unwrap_or("network.sumocfg"),
            e.chain()
        ))),
        SimErrorKind::Setup => anyhow::Error::new(BadInput(e.chain())),
        SimErrorKind::Command => anyhow::Error::new(e).context(format!("{}", scenario.display())),
    }
}
