//! Scenario files: TOML → validated [`Scenario`], in two phases. `parse` turns
//! text into the raw structs (unknown keys refused); `validate` checks each
//! section with its own parameter struct, then what ties sections together,
//! resolves paths relative to the file and loads the network it names.

pub mod demand_types;
mod error;
mod finite;
mod raw;
pub mod sensing;
mod validate;
mod variant;

pub use crate::traffic::queue::TrafficSpec;
pub use crate::traffic::TrafficModelKind;
pub use error::ScenarioError;
pub use raw::{EgoSpec, NetworkSpec, RawScenario, SumoLcSpec};
pub use validate::validate;
pub use variant::{PolicyKind, PolicyVariant, UnknownVariant};

use crate::network::MergeNetwork;
use crate::planner::params::PlannerParams;
use crate::policy::gap_acceptance::GapAcceptanceParams;
use crate::traffic::threshold::ThresholdParams;
use std::path::{Path, PathBuf};

/// A validated scenario. Only [`validate`] (through [`load`]) makes one, and
/// [`Scenario::with_variant`] changes one only through the same checks.
#[derive(Debug, Clone)]
pub struct Scenario {
    pub(crate) file: PathBuf,
    pub(crate) name: String,
    pub(crate) seed: u64,
    pub(crate) policy: PolicyKind,
    pub(crate) depth: u32,
    pub(crate) timeout_s: f64,
    pub(crate) step_s: f64,
    pub(crate) sensing_range_m: f64,
    pub(crate) merge_zone_m: f64,
    pub(crate) sumocfg: PathBuf,
    pub(crate) route_files: Vec<PathBuf>,
    pub(crate) network: MergeNetwork,
    pub(crate) traffic: TrafficSpec,
    pub(crate) ego: EgoSpec,
    pub(crate) gap_acceptance: GapAcceptanceParams,
    pub(crate) threshold: ThresholdParams,
    pub(crate) planner: PlannerParams,
    pub(crate) sumo_lc: SumoLcSpec,
    pub(crate) cidm: crate::traffic::cidm::CidmParams,
    /// What it was validated from (for re-validation with overrides).
    pub(crate) raw: RawScenario,
    /// Fingerprint of the SUMO configuration's text.
    pub(crate) sumocfg_fnv: u64,
}

impl Scenario {
    /// The file it came from.
    pub fn file(&self) -> &Path {
        &self.file
    }
    /// Name (the file stem unless given).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Master seed.
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// Ego policy.
    pub fn policy(&self) -> PolicyKind {
        self.policy
    }
    /// The policy with the planner's interaction mode.
    pub fn variant(&self) -> PolicyVariant {
        PolicyVariant::new(self.policy, self.planner.ablation.interaction)
    }
    /// Planner depth (recorded for every policy).
    pub fn depth(&self) -> u32 {
        self.depth
    }
    /// Timeout, s.
    pub fn timeout_s(&self) -> f64 {
        self.timeout_s
    }
    /// Step, s.
    pub fn step_s(&self) -> f64 {
        self.step_s
    }
    /// Sensing range, m (`auto` resolved: `scenario::sensing`).
    pub fn sensing_range_m(&self) -> f64 {
        self.sensing_range_m
    }
    /// Merge zone length, m (equal to the network's).
    pub fn merge_zone_m(&self) -> f64 {
        self.merge_zone_m
    }
    /// The SUMO configuration, resolved.
    pub fn sumocfg(&self) -> &Path {
        &self.sumocfg
    }
    /// With `traffic.source = "routes"`: the SUMO route files, resolved.
    pub fn route_files(&self) -> &[PathBuf] {
        &self.route_files
    }
    /// Every file the scenario reads, each with what it is: the scenario, the
    /// SUMO configuration, the network and any route files (an output must
    /// not be one of them).
    pub fn input_files(&self) -> Vec<(&'static str, &Path)> {
        let mut files = vec![
            ("the scenario", self.file()),
            ("the SUMO configuration", self.sumocfg()),
            ("the network", self.network.net_file.as_path()),
        ];
        files.extend(self.route_files.iter().map(|f| ("a route file", f.as_path())));
        files
    }
    /// The checked network.
    pub fn network(&self) -> &MergeNetwork {
        &self.network
    }
    /// Target-lane traffic.
    pub fn traffic(&self) -> &TrafficSpec {
        &self.traffic
    }
    /// The ego.
    pub fn ego(&self) -> &EgoSpec {
        &self.ego
    }
    /// Gap-acceptance parameters.
    pub fn gap_acceptance(&self) -> &GapAcceptanceParams {
        &self.gap_acceptance
    }
    /// Threshold traffic model parameters.
    pub fn threshold(&self) -> &ThresholdParams {
        &self.threshold
    }
    /// Planner parameters.
    pub fn planner(&self) -> &PlannerParams {
        &self.planner
    }
    /// SUMO's own lane changing, for the `sumo-*` policies.
    pub fn sumo_lc(&self) -> &SumoLcSpec {
        &self.sumo_lc
    }
    /// `[cidm]`.
    pub fn cidm(&self) -> &crate::traffic::cidm::CidmParams {
        &self.cidm
    }
    /// The scenario as it was written (defaults filled in).
    pub fn raw(&self) -> &RawScenario {
        &self.raw
    }

    /// This scenario with the policy, interaction mode and depth of a batch job
    /// (the interaction mode only for the planner), checked again like a file.
    pub fn with_variant(&self, variant: PolicyVariant, depth: u32) -> Result<Scenario, ScenarioError> {
        self.with_raw(|raw| {
            raw.policy = variant.policy;
            if variant.policy.is_planner() {
                raw.planner.ablation.interaction = variant.interaction;
            }
            raw.depth = depth;
        })
    }

    /// This scenario with `edit` applied to what it was written as, checked
    /// again like a file (its network is not read again).
    pub fn with_raw(&self, edit: impl FnOnce(&mut RawScenario)) -> Result<Scenario, ScenarioError> {
        let mut raw = self.raw.clone();
        edit(&mut raw);
        validate::validate_on(&self.file, raw, &self.network, self.sumocfg_fnv)
    }

    /// A fingerprint of everything that decides an episode of this scenario
    /// but the seed: every key as validated (defaults filled in, policy,
    /// interaction and depth included), the network's and the SUMO
    /// configuration's text. 16 hex digits; the same on every platform.
    /// The sensing range enters as resolved, so `auto` and the distance it
    /// resolves to are one configuration.
    pub fn fingerprint(&self) -> String {
        let mut raw = self.raw.clone();
        raw.sensing_range_m = sensing::SensingRange::Fixed(self.sensing_range_m);
        let keys = serde_json::to_vec(&raw).unwrap_or_default();
        let mut bytes = keys;
        bytes.extend_from_slice(&self.network.text_fnv.to_le_bytes());
        bytes.extend_from_slice(&self.sumocfg_fnv.to_le_bytes());
        for f in &self.route_files {
            let text = crate::files::read_text(f).unwrap_or_default();
            bytes.extend_from_slice(&crate::files::fnv1a64(text.as_bytes()).to_le_bytes());
        }
        bytes.extend_from_slice(env!("CARGO_PKG_VERSION").as_bytes());
        format!("{:016x}", crate::files::fnv1a64(&bytes))
    }
}

/// Phase one: text → raw structs. Unknown keys, wrong types and non-finite
/// numbers (in any key) are refused.
/// A key that moved to a group of its own is refused with its new place.
pub fn parse(file: &Path, text: &str) -> Result<RawScenario, ScenarioError> {
    if let Ok(table) = toml::from_str::<toml::Table>(text) {
        if let Some((key, expected)) = crate::planner::params::moved_keys::first_moved(&table) {
            return Err(ScenarioError::Invalid {
                file: file.to_path_buf(),
                key,
                expected,
            });
        }
    }
    parse_toml(file, text)
}

/// Any TOML document of densemerge's (scenario, batch spec) → its raw struct:
/// syntax, unknown keys and wrong types refused with the line and key, then
/// every non-finite float refused with its key.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(file: &Path, text: &str) -> Result<T, ScenarioError> {
    let raw = toml::from_str(text).map_err(|e| ScenarioError::from_toml(file.to_path_buf(), text, &e))?;
    let table: toml::Table =
        toml::from_str(text).map_err(|e| ScenarioError::from_toml(file.to_path_buf(), text, &e))?;
    if let Some((key, v)) = finite::first_non_finite(&table) {
        return Err(ScenarioError::Invalid {
            file: file.to_path_buf(),
            key,
            expected: format!("expected a finite number, got {v}"),
        });
    }
    Ok(raw)
}

/// One key of a scenario set from outside its file: a dotted path
/// (`traffic.speed_mps`) and the TOML value it takes.
pub type Override = (String, toml::Value);

/// Reads a scenario file, sets each of `overrides` in it (creating tables as
/// needed), then parses and validates the result like a file.
pub fn load_with(file: &Path, overrides: &[Override]) -> Result<Scenario, ScenarioError> {
    if overrides.is_empty() {
        return load(file);
    }
    let text = crate::files::read_text(file).map_err(|source| ScenarioError::Unreadable {
        file: file.to_path_buf(),
        source,
    })?;
    let mut table: toml::Table =
        toml::from_str(&text).map_err(|e| ScenarioError::from_toml(file.to_path_buf(), &text, &e))?;
    for (key, value) in overrides {
        set_dotted(&mut table, key, value.clone()).map_err(|expected| ScenarioError::Invalid {
            file: file.to_path_buf(),
            key: key.clone(),
            expected,
        })?;
    }
    let text = toml::to_string(&table).map_err(|e| ScenarioError::Invalid {
        file: file.to_path_buf(),
        key: overrides[0].0.clone(),
        expected: format!("expected values TOML can hold ({e})"),
    })?;
    validate(file, parse(file, &text)?)
}

/// Sets `key` (dotted) in `table` to `value`; an existing non-table on the way is an error.
fn set_dotted(table: &mut toml::Table, key: &str, value: toml::Value) -> Result<(), String> {
    let mut parts: Vec<&str> = key.split('.').collect();
    let last = parts
        .pop()
        .filter(|k| !k.is_empty())
        .ok_or("expected a dotted key such as traffic.speed_mps")?;
    let mut at = table;
    for part in parts {
        let next = at
            .entry(part.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = next
            .as_table_mut()
            .ok_or_else(|| format!("expected '{part}' to be a table in the scenario"))?;
    }
    at.insert(last.to_string(), value);
    Ok(())
}

/// Reads, parses and validates a scenario file.
pub fn load(file: &Path) -> Result<Scenario, ScenarioError> {
    let text = crate::files::read_text(file).map_err(|source| ScenarioError::Unreadable {
        file: file.to_path_buf(),
        source,
    })?;
    validate(file, parse(file, &text)?)
}
