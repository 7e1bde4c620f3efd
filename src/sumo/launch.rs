//! Starting SUMO for an episode: its command line from [`SumoOptions`], the
//! display check for sumo-gui, SUMO's standard error captured while it starts
//! (its refusal reported in one line, blamed on the user's route files when
//! they are the cause), and the warm-up until the ego is in.

use super::api::{CallError, CallResult, SumoApi};
use super::gui::GuiOptions;
use super::ids::EGO_ID;
use super::warmup_cache::WarmupCounts;
use crate::simulator::SimError;
use std::path::PathBuf;

/// How to start SUMO for an episode.
#[derive(Debug, Clone)]
pub struct SumoOptions {
    /// Base configuration (`.sumocfg`).
    pub sumocfg: PathBuf,
    /// Step length, s.
    pub step_s: f64,
    /// SUMO's `--seed`.
    pub seed: u32,
    /// The user's route files, after the episode's own (traffic from SUMO's demand).
    pub route_files: Vec<PathBuf>,
    /// When the ego departs, s (the demand's warm-up before it).
    pub ego_depart_s: f64,
    /// Where SUMO writes its FCD output, if anywhere (format by extension).
    pub fcd_output: Option<PathBuf>,
    /// Where SUMO writes its trip information, if anywhere.
    pub tripinfo_output: Option<PathBuf>,
    /// Where SUMO writes the collisions it detects, if anywhere.
    pub collision_output: Option<PathBuf>,
    /// Radius around the ego within which cars are reported, m.
    pub observe_range_m: f64,
    /// Ego length, m (front bumper ↔ centre).
    pub ego_length_m: f64,
    /// SUMO drives the ego itself (its speed and lane-change modes stay SUMO's).
    pub ego_driven_by_sumo: bool,
    /// `--lateral-resolution` (the sublane model), m; `None`: off.
    pub lateral_resolution_m: Option<f64>,
    /// `--lanechange.duration` (SUMO's continuous lane change), s; `None`: off.
    pub lane_change_duration_s: Option<f64>,
    /// The car-following model Rust drives SUMO's own cars with when it takes
    /// one over (the guard, the rear car, the hand-back): their IDM parameters
    /// come from their vType, this sets IDM or ACC.
    pub car_following: crate::vehicle::idm::CarFollowing,
    /// Run in sumo-gui through `traci` (the same API) instead of headless libsumo.
    pub gui: Option<GuiOptions>,
    /// A folder of warm-up states ([`super::warmup_cache`]): the episode loads
    /// the state of a warm-up it would repeat, or saves its own there.
    pub warmup_cache: Option<PathBuf>,
}

/// sumo-gui needs an X display: `DISPLAY` set, and for a local one (`:N`) its
/// socket present. Checked before starting it, which would otherwise wait.
pub(super) fn check_display() -> Result<(), SimError> {
    let display = std::env::var("DISPLAY").unwrap_or_default();
    match display_problem(&display, std::path::Path::new("/tmp/.X11-unix")) {
        Some(problem) => Err(SimError::setup(problem)),
        None => Ok(()),
    }
}

/// What keeps sumo-gui from the display `display` whose local sockets are in
/// `x11_dir` (None: nothing).
fn display_problem(display: &str, x11_dir: &std::path::Path) -> Option<String> {
    let headless = "sumo-gui needs a display; on a headless machine run the command under xvfb-run -a (apt-get install xvfb), see docs/reference.md";
    if display.is_empty() {
        return Some(format!("{headless} (DISPLAY is not set)"));
    }
    let local = display.strip_prefix("unix:").unwrap_or(display);
    let n = local.strip_prefix(':')?;
    let number = n.split('.').next().unwrap_or_default();
    let socket = x11_dir.join(format!("X{number}"));
    (!socket.exists()).then(|| {
        format!(
            "{headless} (DISPLAY={display}, but there is no X server at {})",
            socket.display()
        )
    })
}

/// Runs `f` with the process's standard error (file descriptor 2, where SUMO
/// writes its complaints) sent to a temporary file, so that nothing lands in a
/// CSV on standard output or scrolls past; returns `f`'s result and what was written.
fn with_stderr_captured<T>(f: impl FnOnce() -> T) -> std::io::Result<(T, String)> {
    use std::io::{Read, Seek, Write};
    use std::os::fd::AsRawFd;
    let mut sink = tempfile::tempfile()?;
    std::io::stderr().flush()?;
    // SAFETY: dup of the process's own standard error; checked below.
    let saved = unsafe { libc::dup(2) };
    if saved < 0 {
        return Err(std::io::Error::last_os_error());
    }
    // SAFETY: both descriptors are open (the sink's for the duration).
    if unsafe { libc::dup2(sink.as_raw_fd(), 2) } < 0 {
        let e = std::io::Error::last_os_error();
        // SAFETY: `saved` is ours.
        unsafe { libc::close(saved) };
        return Err(e);
    }
    let result = f();
    // SAFETY: puts the saved standard error back and closes the copy.
    unsafe {
        libc::dup2(saved, 2);
        libc::close(saved);
    }
    let mut bytes = Vec::new();
    sink.rewind()?;
    sink.read_to_end(&mut bytes)?;
    Ok((result, String::from_utf8_lossy(&bytes).into_owned()))
}

/// An error of a SUMO call (or of Python, for the sumo-gui view) as a
/// simulator error naming `what` was done.
pub(super) fn cmd_err<E: std::error::Error + Send + Sync + 'static>(what: &str) -> impl Fn(E) -> SimError + '_ {
    move |e| SimError::command(what, Some(Box::new(e)))
}

/// `start` of SUMO through `api` with `args`; SUMO's complaints on standard
/// error are kept in the error (one line), and repeated on standard error otherwise.
pub(super) fn start_sumo(api: &mut dyn SumoApi, args: Vec<String>, opts: &SumoOptions) -> Result<(), SimError> {
    let (started, said) = with_stderr_captured(|| api.start(&args))
        .map_err(|e| SimError::setup(format!("cannot capture SUMO's messages: {e}")))?;
    started.map_err(|e| {
        let reason = said
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect::<Vec<_>>()
            .join(" ");
        let reason = if reason.is_empty() {
            String::new()
        } else {
            format!(" ({reason})")
        };
        SimError::rejected(
            format!("SUMO refused to start with {}{reason}", opts.sumocfg.display()),
            e,
        )
    })?;
    if !said.is_empty() {
        eprint!("{said}");
    }
    Ok(())
}

/// `opts` headless and without outputs (FCD, trip information, collisions):
/// a simulation run only for what it tells, not as the episode.
pub(super) fn headless_without_outputs(opts: &SumoOptions) -> SumoOptions {
    SumoOptions {
        gui: None,
        fcd_output: None,
        tripinfo_output: None,
        collision_output: None,
        ..opts.clone()
    }
}

/// A refusal with the user's route files blames them (`traffic.route_files`)
/// when SUMO takes the same start without them.
pub(super) fn blame_route_files(
    api: &mut dyn SumoApi,
    refused: SimError,
    opts: &SumoOptions,
    route_file: &std::path::Path,
    settings_file: &std::path::Path,
) -> SimError {
    if opts.route_files.is_empty() || refused.key().is_none() {
        return refused;
    }
    let without = SumoOptions {
        route_files: Vec::new(),
        ..headless_without_outputs(opts)
    };
    let Ok(args) = sumo_args(&without, route_file, settings_file) else {
        return refused;
    };
    match start_sumo(api, args, &without) {
        Ok(()) => {
            let _ = api.close();
            refused.blaming("traffic.route_files")
        }
        Err(_) => refused,
    }
}

/// How often traci retries connecting to sumo-gui (waits 1 + 2 + … s).
pub(super) const GUI_CONNECT_RETRIES: u32 = 4;

/// SUMO's command line for `opts` with the episode's route file `route_file`
/// (headless; what `libsumo.start` or `traci.start` take).
pub fn command_line(opts: &SumoOptions, route_file: &std::path::Path) -> Result<Vec<String>, SimError> {
    let headless = SumoOptions {
        gui: None,
        ..opts.clone()
    };
    let mut args = sumo_args(&headless, route_file, route_file)?;
    if let Ok(program) = super::python::sumo_program("sumo") {
        args[0] = program.to_string_lossy().into_owned();
    }
    Ok(args)
}

/// SUMO options every episode runs with, passed on the command line so that a
/// user's own `.sumocfg` cannot leave them out (docs/reference.md#sumo-configuration).
pub const REQUIRED_OPTIONS: [(&str, &str); 4] = [
    ("collision.action", "warn"),
    ("collision.mingap-factor", "0"),
    ("collision.check-junctions", "true"),
    ("time-to-teleport", "-1"),
];

pub(super) fn sumo_args(
    opts: &SumoOptions,
    route_file: &std::path::Path,
    settings_file: &std::path::Path,
) -> Result<Vec<String>, SimError> {
    let program = if opts.gui.is_some() {
        super::python::sumo_program("sumo-gui")?.to_string_lossy().into_owned()
    } else {
        "sumo".into()
    };
    let mut args: Vec<String> = vec![
        program,
        "-c".into(),
        opts.sumocfg.to_string_lossy().into_owned(),
        "--route-files".into(),
        std::iter::once(route_file)
            .chain(opts.route_files.iter().map(PathBuf::as_path))
            .map(|f| f.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(","),
        "--step-length".into(),
        format!("{}", opts.step_s),
        "--seed".into(),
        opts.seed.to_string(),
        "--no-warnings".into(),
        "true".into(),
        "--no-step-log".into(),
        "true".into(),
    ];
    // What the episode relies on, whatever the user's .sumocfg says (the
    // command line overrides it): collisions detected and kept (warned, not
    // teleported away; on junctions too, at zero gap), no vehicle teleported.
    args.extend(
        REQUIRED_OPTIONS
            .iter()
            .flat_map(|(k, v)| [format!("--{k}"), v.to_string()]),
    );
    if let Some(g) = &opts.gui {
        let delay_ms = g.delay_ms.unwrap_or(opts.step_s * 1000.0);
        args.extend(["--start".to_string(), "--window-size".into(), "1280,800".into()]);
        args.extend(["--delay".to_string(), format!("{delay_ms}")]);
        args.extend([
            "--gui-settings-file".to_string(),
            settings_file.to_string_lossy().into_owned(),
        ]);
        if g.close_at_end {
            args.push("--quit-on-end".into());
        }
    }
    if !opts.route_files.is_empty() {
        // Every route read at the start, so that a bad one is refused there
        // and not when its vehicle is due.
        args.extend(["--route-steps".to_string(), "0".into()]);
    }
    if let Some(res) = opts.lateral_resolution_m {
        args.push("--lateral-resolution".into());
        args.push(format!("{res}"));
    }
    if let Some(duration) = opts.lane_change_duration_s {
        args.push("--lanechange.duration".into());
        args.push(format!("{duration}"));
    }
    args.extend(output_args(opts));
    Ok(args)
}

/// The options of the files SUMO writes for the user (FCD, trips, collisions).
fn output_args(opts: &SumoOptions) -> Vec<String> {
    let mut args = Vec::new();
    if let Some(fcd) = &opts.fcd_output {
        args.push("--fcd-output".into());
        args.push(fcd.to_string_lossy().into_owned());
        if opts.ego_depart_s > 0.0 {
            // The warm-up is no part of the episode.
            args.extend(["--device.fcd.begin".to_string(), format!("{}", opts.ego_depart_s)]);
        }
    }
    if let Some(trips) = &opts.tripinfo_output {
        // The episode ends before the traffic arrives: unfinished trips too.
        args.extend(["--tripinfo-output".to_string(), trips.to_string_lossy().into_owned()]);
        args.extend(["--tripinfo-output.write-unfinished".to_string(), "true".into()]);
    }
    if let Some(collisions) = &opts.collision_output {
        args.extend([
            "--collision-output".to_string(),
            collisions.to_string_lossy().into_owned(),
        ]);
    }
    args
}

/// Steps SUMO until the ego is in (its departure step, after any warm-up, or
/// later while the user's own vehicles hold its place, at most
/// [`MAX_DEPARTURE_WAIT_S`]), from where `warmed` leaves it: the counts of the
/// warm-up whose state SUMO started from (`super::warmup`).
/// A warm-up of the user's demand in which SUMO inserted none of the vehicles
/// it loaded is an error: the demand cannot enter the network.
fn step_until_ego_departs(api: &mut dyn SumoApi, opts: &SumoOptions, warmed: Option<WarmupCounts>) -> CallResult<()> {
    let wait_s = MAX_DEPARTURE_WAIT_S;
    let steps = ((opts.ego_depart_s + wait_s) / opts.step_s).ceil() as u64 + 1;
    let warmed = warmed.unwrap_or_default();
    let (counts, ego_in) = step_counting(api, warmed, steps)?;
    let (loaded, departed) = (counts.loaded, counts.departed);
    if !ego_in {
        return Err(CallError(format!(
            "SUMO did not insert the ego within {wait_s} s of its departure ({} s): its place on the ego lane stayed occupied (by the route files' vehicles?)",
            opts.ego_depart_s
        )));
    }
    // The ego itself is one of the loaded and departed.
    if loaded > 1 && departed <= 1 && opts.ego_depart_s >= MIN_WARMUP_TO_JUDGE_S {
        return Err(CallError(format!(
            "SUMO inserted none of the {} vehicles the route files loaded in the {} s warm-up (is their depart lane, position or speed possible?)",
            loaded - 1,
            opts.ego_depart_s
        )));
    }
    Ok(())
}

/// Steps SUMO from `counts` until `until_steps` steps are done or the ego is
/// in, counting the vehicles loaded and inserted; returns the counts and
/// whether the ego is in.
fn step_counting(
    api: &mut dyn SumoApi,
    mut counts: WarmupCounts,
    until_steps: u64,
) -> CallResult<(WarmupCounts, bool)> {
    while counts.steps < until_steps {
        api.step()?;
        counts.steps += 1;
        let (loaded, departed) = api.loaded_and_departed()?;
        counts.loaded += loaded;
        counts.departed += departed;
        if api.has_vehicle(EGO_ID)? {
            return Ok((counts, true));
        }
    }
    Ok((counts, false))
}

/// How long after its departure time SUMO may hold the ego back while its
/// place is taken by the user's own vehicles, s (the episode starts when it is in).
const MAX_DEPARTURE_WAIT_S: f64 = 60.0;

/// The shortest warm-up after which a demand with no inserted vehicle is refused, s.
const MIN_WARMUP_TO_JUDGE_S: f64 = 10.0;

/// The insertion step, the ego's modes (Rust drives it unless SUMO does), the
/// context subscription around the ego; returns SUMO's version.
pub(super) fn prepare_episode(
    api: &mut dyn SumoApi,
    opts: &SumoOptions,
    warmed: Option<WarmupCounts>,
) -> CallResult<String> {
    step_until_ego_departs(api, opts, warmed)?;
    if !opts.ego_driven_by_sumo {
        api.set_speed_mode(EGO_ID, 0)?;
        api.set_lane_change_mode(EGO_ID, 0)?;
    }
    api.subscribe_context(EGO_ID, opts.observe_range_m)?;
    Ok(api.version()?.trim_start_matches("SUMO ").to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn options() -> SumoOptions {
        SumoOptions {
            sumocfg: PathBuf::from("nets/m.sumocfg"),
            step_s: 0.1,
            seed: 7,
            route_files: Vec::new(),
            ego_depart_s: 0.0,
            fcd_output: None,
            tripinfo_output: None,
            collision_output: None,
            observe_range_m: 100.0,
            ego_length_m: 4.8,
            ego_driven_by_sumo: false,
            lateral_resolution_m: None,
            lane_change_duration_s: None,
            car_following: Default::default(),
            gui: None,
            warmup_cache: None,
        }
    }

    /// The value after `flag` in `args`.
    fn value_of<'a>(args: &'a [String], flag: &str) -> Option<&'a str> {
        args.iter().position(|a| a == flag).map(|i| args[i + 1].as_str())
    }

    #[test]
    fn the_headless_command_line_names_the_config_the_routes_the_step_and_the_seed() {
        let route = std::path::Path::new("/tmp/ep/routes.rou.xml");
        let args = sumo_args(&options(), route, route).expect("args");
        assert_eq!(args[0], "sumo");
        assert_eq!(value_of(&args, "-c"), Some("nets/m.sumocfg"));
        assert_eq!(value_of(&args, "--route-files"), Some("/tmp/ep/routes.rou.xml"));
        assert_eq!(value_of(&args, "--step-length"), Some("0.1"));
        assert_eq!(value_of(&args, "--seed"), Some("7"));
        for (option, value) in REQUIRED_OPTIONS {
            assert_eq!(
                value_of(&args, &format!("--{option}")),
                Some(value),
                "whatever the .sumocfg says"
            );
        }
        for absent in [
            "--route-steps",
            "--lateral-resolution",
            "--fcd-output",
            "--tripinfo-output",
            "--start",
        ] {
            assert!(!args.iter().any(|a| a == absent), "{absent} in {args:?}");
        }
    }

    #[test]
    fn the_users_routes_outputs_and_sublanes_reach_the_command_line() {
        let opts = SumoOptions {
            route_files: vec![PathBuf::from("demand.rou.xml"), PathBuf::from("more.rou.xml")],
            fcd_output: Some(PathBuf::from("out/fcd.xml")),
            tripinfo_output: Some(PathBuf::from("out/trips.xml")),
            collision_output: Some(PathBuf::from("out/col.xml")),
            lateral_resolution_m: Some(0.8),
            lane_change_duration_s: None,
            car_following: Default::default(),
            ego_depart_s: 157.0,
            ..options()
        };
        let route = std::path::Path::new("ep.rou.xml");
        let args = sumo_args(&opts, route, route).expect("args");
        assert_eq!(
            value_of(&args, "--route-files"),
            Some("ep.rou.xml,demand.rou.xml,more.rou.xml"),
            "the episode's own first"
        );
        assert_eq!(
            value_of(&args, "--route-steps"),
            Some("0"),
            "every route read at the start"
        );
        assert_eq!(value_of(&args, "--lateral-resolution"), Some("0.8"));
        assert_eq!(value_of(&args, "--fcd-output"), Some("out/fcd.xml"));
        assert_eq!(
            value_of(&args, "--device.fcd.begin"),
            Some("157"),
            "no warm-up in the FCD"
        );
        assert_eq!(value_of(&args, "--tripinfo-output"), Some("out/trips.xml"));
        assert_eq!(value_of(&args, "--tripinfo-output.write-unfinished"), Some("true"));
        assert_eq!(value_of(&args, "--collision-output"), Some("out/col.xml"));
    }

    #[test]
    fn the_display_check_names_what_is_missing() {
        let dir = std::env::temp_dir().join(format!("densemerge-x11-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("scratch");
        std::fs::write(dir.join("X3"), "").expect("socket stand-in");
        let unset = display_problem("", &dir).expect("unset");
        assert!(
            unset.contains("DISPLAY is not set") && unset.contains("xvfb-run"),
            "{unset}"
        );
        let none = display_problem(":4", &dir).expect("no server");
        assert!(none.contains("DISPLAY=:4") && none.contains("X4"), "{none}");
        assert_eq!(display_problem(":3", &dir), None);
        assert_eq!(display_problem("unix:3.0", &dir), None, "a screen of a local display");
        assert_eq!(
            display_problem("remote:0", &dir),
            None,
            "a remote display is not looked for"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn what_is_written_to_standard_error_is_captured_and_the_result_kept() {
        let (result, said) = with_stderr_captured(|| {
            let text = b"Error: no such file\n";
            // SAFETY: writes a buffer of its own length to standard error.
            unsafe { libc::write(2, text.as_ptr().cast(), text.len()) };
            42
        })
        .expect("capture");
        assert_eq!(result, 42);
        assert!(said.contains("Error: no such file"), "{said:?}");
        let (_, nothing) = with_stderr_captured(|| ()).expect("capture");
        assert_eq!(
            nothing, "",
            "standard error is back: nothing from before is captured again"
        );
    }
}
