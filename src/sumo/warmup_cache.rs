//! The warm-up state's file and key. An episode of SUMO's own demand starts
//! from SUMO's whole state (vehicles, flows, random number generators) one
//! step before the ego departs (`super::warmup`); with a cache folder that
//! state is saved once and loaded by every later episode that would run the
//! same warm-up. The key is a SHA-256 of everything that decides the warm-up:
//! SUMO's version, its command line, the text of the configuration and of
//! every input file it names, of the user's route files and of the episode's
//! own route file, and the number of steps. A changed demand file, seed, step
//! length or network is a new key, so a stale state is never loaded.

use super::launch::SumoOptions;
use crate::simulator::SimError;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};

/// The fewest warm-up steps worth a state file (shorter warm-ups are run).
pub const MIN_CACHED_STEPS: u64 = 50;

/// What the warm-up had counted when its state was saved.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct WarmupCounts {
    /// Steps run.
    pub steps: u64,
    /// Vehicles SUMO loaded in them (the ego included).
    pub loaded: i64,
    /// Vehicles SUMO inserted in them.
    pub departed: i64,
}

/// Where one episode's warm-up state is, and whether it is there yet.
#[derive(Debug, Clone)]
pub struct CachePlan {
    /// The state file.
    pub state: PathBuf,
    /// Its counts beside it.
    counts_file: PathBuf,
    /// Steps of the warm-up that the state covers.
    pub steps: u64,
    /// The counts of a state already saved (None: this episode warms up and saves it).
    pub hit: Option<WarmupCounts>,
}

/// The options that make SUMO's saved state complete (its random number
/// generators) and its numbers exact.
pub const SAVE_OPTIONS: [&str; 4] = ["--save-state.rng", "true", "--save-state.precision", "17"];

impl CachePlan {
    /// The warm-up state of an episode whose warm-up SUMO runs with `args`
    /// (of which `route_file` holds `routes_xml`) under `opts`: in the cache
    /// folder of `opts` under its key, or else in `scratch` (the episode's own
    /// temporary folder, for this episode alone); None for a warm-up shorter
    /// than [`MIN_CACHED_STEPS`], which every episode runs itself.
    pub fn new(
        opts: &SumoOptions,
        args: &[String],
        (route_file, routes_xml): (&Path, &str),
        sumo_version: &str,
        scratch: &Path,
    ) -> Option<Self> {
        let steps = steps_before_departure(opts.ego_depart_s, opts.step_s);
        if steps < MIN_CACHED_STEPS {
            return None;
        }
        let (dir, key) = match &opts.warmup_cache {
            Some(dir) => (dir.as_path(), key(args, route_file, routes_xml, sumo_version, steps)),
            None => (scratch, "warmup".to_string()),
        };
        let state = dir.join(format!("{key}.state.xml"));
        let counts_file = dir.join(format!("{key}.counts.json"));
        let hit = read_counts(&state, &counts_file);
        Some(Self {
            state,
            counts_file,
            steps,
            hit,
        })
    }

    /// The episode's command line `args` starting from this plan's state.
    pub fn loading(&self, mut args: Vec<String>) -> Vec<String> {
        args.extend(["--load-state".to_string(), self.state.to_string_lossy().into_owned()]);
        args
    }

    /// This plan, its state given up (it could not be loaded): the episode
    /// runs the warm-up and saves it again.
    pub fn missed(self) -> Self {
        let _ = std::fs::remove_file(&self.counts_file);
        let _ = std::fs::remove_file(&self.state);
        Self { hit: None, ..self }
    }

    /// Makes the state through `make` (which writes it to the path it is given
    /// and returns the warm-up's counts) and keeps it with its counts,
    /// atomically: temporary files in the folder renamed into place, the
    /// counts before the state, so a reader that sees the state sees its counts.
    pub fn store(&self, make: impl FnOnce(&Path) -> Result<WarmupCounts, SimError>) -> Result<WarmupCounts, SimError> {
        let dir = self.state.parent().unwrap_or(Path::new("."));
        std::fs::create_dir_all(dir)
            .map_err(|e| SimError::setup(format!("cannot create the warm-up cache {}: {e}", dir.display())))?;
        let unique = format!("tmp-{}-{}", std::process::id(), self.steps);
        let state_tmp = self.state.with_extension(format!("{unique}.xml"));
        let counts_tmp = self.counts_file.with_extension(format!("{unique}.json"));
        let counts = make(&state_tmp).inspect_err(|_| {
            let _ = std::fs::remove_file(&state_tmp);
        })?;
        let text = serde_json::to_string(&counts).unwrap_or_default();
        let written = std::fs::write(&counts_tmp, text)
            .and_then(|_| std::fs::rename(&counts_tmp, &self.counts_file))
            .and_then(|_| std::fs::rename(&state_tmp, &self.state));
        written.map_err(|e| {
            let _ = std::fs::remove_file(&state_tmp);
            let _ = std::fs::remove_file(&counts_tmp);
            SimError::setup(format!("cannot write the warm-up state {}: {e}", self.state.display()))
        })?;
        Ok(counts)
    }
}

/// The steps of a warm-up that ends at the ego's departure `depart_s` with
/// steps of `step_s`, s, that surely come before it: the state is saved one
/// step short of the departure.
pub fn steps_before_departure(depart_s: f64, step_s: f64) -> u64 {
    if !(depart_s > 0.0 && step_s > 0.0) {
        return 0;
    }
    ((depart_s / step_s + 1e-6).floor() as u64).saturating_sub(1)
}

/// The counts saved beside `state`, if both files are there.
fn read_counts(state: &Path, counts_file: &Path) -> Option<WarmupCounts> {
    if !state.is_file() {
        return None;
    }
    let text = std::fs::read_to_string(counts_file).ok()?;
    serde_json::from_str(&text).ok()
}

/// The cache key of a start with `args`: 32 hex digits.
fn key(args: &[String], route_file: &Path, routes_xml: &str, sumo_version: &str, steps: u64) -> String {
    let mut h = Sha256::new();
    let mut field = |bytes: &[u8]| {
        h.update((bytes.len() as u64).to_le_bytes());
        h.update(bytes);
    };
    field(b"densemerge warm-up state 1");
    field(sumo_version.as_bytes());
    field(&steps.to_le_bytes());
    // The program (sumo or sumo-gui) is never part of what SUMO computes.
    let mut rest = args.iter().skip(1);
    while let Some(arg) = rest.next() {
        field(arg.as_bytes());
        if !matches!(arg.as_str(), "-c" | "--route-files") {
            continue;
        }
        let Some(value) = rest.next() else { break };
        for file in value.split(',') {
            let path = Path::new(file);
            if path == route_file {
                field(routes_xml.as_bytes());
            } else if arg == "-c" {
                field(&configuration_digest(path));
            } else {
                field(&file_digest(path));
            }
        }
    }
    let digest = h.finalize();
    digest[..16].iter().map(|b| format!("{b:02x}")).collect()
}

/// The digest of a file's bytes (of its name, when it cannot be read: SUMO
/// would then refuse it anyway).
fn file_digest(path: &Path) -> Vec<u8> {
    match std::fs::read(path) {
        Ok(bytes) => Sha256::digest(&bytes).to_vec(),
        Err(_) => Sha256::digest(path.to_string_lossy().as_bytes()).to_vec(),
    }
}

/// The digest of a SUMO configuration: its text and the bytes of every file
/// its `<input>` names (network, routes, additional files), relative to it.
fn configuration_digest(sumocfg: &Path) -> Vec<u8> {
    let mut h = Sha256::new();
    h.update(file_digest(sumocfg));
    let text = std::fs::read_to_string(sumocfg).unwrap_or_default();
    let dir = sumocfg.parent().unwrap_or(Path::new("."));
    if let Ok(doc) = roxmltree::Document::parse(&text) {
        let inputs = doc.descendants().filter(|n| n.has_tag_name("input"));
        for input in inputs {
            for option in input.children().filter(|n| n.is_element()) {
                let Some(value) = option.attribute("value") else {
                    continue;
                };
                h.update(option.tag_name().name().as_bytes());
                for file in value.split(',').map(str::trim).filter(|f| !f.is_empty()) {
                    h.update(file_digest(&dir.join(file)));
                }
            }
        }
    }
    h.finalize().to_vec()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(route_file: &Path, sumocfg: &Path, seed: u32) -> Vec<String> {
        [
            "sumo",
            "-c",
            &sumocfg.to_string_lossy(),
            "--route-files",
            &route_file.to_string_lossy(),
            "--seed",
            &seed.to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    }

    struct Files {
        _dir: tempfile::TempDir,
        sumocfg: PathBuf,
        net: PathBuf,
    }

    fn files() -> Files {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let net = dir.path().join("m.net.xml");
        std::fs::write(&net, "<net/>").unwrap_or_else(|e| panic!("{e}"));
        let sumocfg = dir.path().join("m.sumocfg");
        let cfg = "<configuration><input><net-file value=\"m.net.xml\"/></input></configuration>";
        std::fs::write(&sumocfg, cfg).unwrap_or_else(|e| panic!("{e}"));
        Files {
            _dir: dir,
            sumocfg,
            net,
        }
    }

    #[test]
    fn the_key_follows_the_episode_route_files_text_not_its_temporary_path() {
        let f = files();
        let (a, b) = (Path::new("/tmp/a/episode.rou.xml"), Path::new("/tmp/b/episode.rou.xml"));
        let ka = key(&args(a, &f.sumocfg, 1), a, "<routes/>", "1.28.0", 100);
        let kb = key(&args(b, &f.sumocfg, 1), b, "<routes/>", "1.28.0", 100);
        assert_eq!(ka, kb);
        let other_text = key(&args(b, &f.sumocfg, 1), b, "<routes> </routes>", "1.28.0", 100);
        assert_ne!(ka, other_text);
    }

    #[test]
    fn a_changed_seed_network_version_or_step_count_is_a_new_key() {
        let f = files();
        let r = Path::new("/tmp/a/episode.rou.xml");
        let base = key(&args(r, &f.sumocfg, 1), r, "<routes/>", "1.28.0", 100);
        assert_ne!(base, key(&args(r, &f.sumocfg, 2), r, "<routes/>", "1.28.0", 100));
        assert_ne!(base, key(&args(r, &f.sumocfg, 1), r, "<routes/>", "1.29.0", 100));
        assert_ne!(base, key(&args(r, &f.sumocfg, 1), r, "<routes/>", "1.28.0", 101));
        std::fs::write(&f.net, "<net version=\"2\"/>").unwrap_or_else(|e| panic!("{e}"));
        assert_ne!(base, key(&args(r, &f.sumocfg, 1), r, "<routes/>", "1.28.0", 100));
    }

    #[test]
    fn a_changed_demand_file_is_a_new_key() {
        let f = files();
        let demand = f.net.with_file_name("demand.rou.xml");
        std::fs::write(&demand, "<routes/>").unwrap_or_else(|e| panic!("{e}"));
        let r = Path::new("/tmp/a/episode.rou.xml");
        let mut a = args(r, &f.sumocfg, 1);
        a[4] = format!("{},{}", r.display(), demand.display());
        let before = key(&a, r, "<routes/>", "1.28.0", 100);
        assert_eq!(before, key(&a, r, "<routes/>", "1.28.0", 100));
        std::fs::write(&demand, "<routes><flow/></routes>").unwrap_or_else(|e| panic!("{e}"));
        assert_ne!(before, key(&a, r, "<routes/>", "1.28.0", 100));
    }

    #[test]
    fn the_state_is_saved_one_step_short_of_the_departure() {
        assert_eq!(steps_before_departure(157.0, 0.1), 1569);
        assert_eq!(steps_before_departure(220.0, 0.1), 2199);
        assert_eq!(steps_before_departure(0.0, 0.1), 0);
        assert_eq!(steps_before_departure(0.05, 0.1), 0);
    }

    #[test]
    fn a_state_is_seen_only_with_its_counts() {
        let dir = tempfile::tempdir().unwrap_or_else(|e| panic!("{e}"));
        let plan = CachePlan {
            state: dir.path().join("k.state.xml"),
            counts_file: dir.path().join("k.counts.json"),
            steps: 1569,
            hit: None,
        };
        assert_eq!(read_counts(&plan.state, &plan.counts_file), None);
        let counts = WarmupCounts {
            steps: 1569,
            loaded: 200,
            departed: 190,
        };
        plan.store(|p| {
            std::fs::write(p, "<snapshot/>").map_err(|e| SimError::setup(e.to_string()))?;
            Ok(counts)
        })
        .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(read_counts(&plan.state, &plan.counts_file), Some(counts));
        let names: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap_or_else(|e| panic!("{e}"))
            .filter_map(|e| e.ok())
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names.len(), 2, "no temporary file left: {names:?}");
        let failed = plan.missed().store(|_| Err(SimError::setup("disk full")));
        assert!(failed.is_err());
        assert_eq!(
            read_counts(&dir.path().join("k.state.xml"), &dir.path().join("k.counts.json")),
            None
        );
    }
}
