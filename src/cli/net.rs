//! `densemerge net`: generate a merge network and a scenario on it.

use super::{bad_input, sim_error};
use anyhow::Context;
use clap::{Args, ValueEnum};
use densemerge::netgen::{self, EndingSide, MergeNetParams};
use densemerge::report::atomic::AtomicFile;
use densemerge::scenario;
use densemerge::sumo::netconvert::{net_xml, PlainXml};
use densemerge::sumo::sumo_program;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// `--ending`: the side of the lane that ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Side {
    /// An added lane on the right (an on-ramp in right-hand traffic).
    Right,
    /// An added lane on the left.
    Left,
}

impl From<Side> for EndingSide {
    fn from(s: Side) -> Self {
        match s {
            Side::Right => EndingSide::Right,
            Side::Left => EndingSide::Left,
        }
    }
}

/// Generate a merge network (through SUMO's netconvert) and a scenario on it.
///
/// Writes to DIR: NAME.nod.xml, NAME.edg.xml, NAME.con.xml (plain XML), NAME.net.xml
/// (netconvert's), NAME.sumocfg and NAME.toml, a scenario with the planner whose
/// lanes, zone length and lateral intention targets fit the network. The main road
/// has LANES lanes; a lane on the ENDING side runs beside it for the merge zone and
/// ends; the main lane next to it is the target lane and carries the traffic.
#[derive(Debug, Args)]
pub struct NetArgs {
    /// Folder to write into (created if missing).
    #[arg(long, value_name = "DIR")]
    out: PathBuf,
    /// Base name of the files (default: the folder's name).
    #[arg(long)]
    name: Option<String>,
    /// Number of main lanes (1–4).
    #[arg(long, default_value_t = 1)]
    lanes: u32,
    /// Side of the lane that ends.
    #[arg(long, value_enum, default_value_t = Side::Right)]
    ending: Side,
    /// Merge-zone length (the ending lane), m.
    #[arg(long, default_value_t = 200.0)]
    merge_zone: f64,
    /// Main road before the zone, m (traffic must fit in it for the whole timeout).
    #[arg(long, default_value_t = 1000.0)]
    approach: f64,
    /// Main road after the zone, m.
    #[arg(long, default_value_t = 1000.0)]
    exit: f64,
    /// Speed limit, m/s.
    #[arg(long, default_value_t = 13.89)]
    speed_limit: f64,
    /// Lane width, m (2.5–5).
    #[arg(long, default_value_t = 3.7)]
    lane_width: f64,
    /// Angle of an on-ramp that feeds the ending lane, degrees (0: no ramp).
    #[arg(long, default_value_t = 0.0)]
    ramp_angle: f64,
    /// Length of that ramp, m.
    #[arg(long, default_value_t = 150.0)]
    ramp_length: f64,
}

fn write_atomically(path: &Path, text: &str) -> anyhow::Result<()> {
    let mut f = AtomicFile::create(path).with_context(|| format!("cannot create {}", path.display()))?;
    f.write_all(text.as_bytes())?;
    f.commit().with_context(|| format!("cannot write {}", path.display()))
}

pub(super) fn run(args: NetArgs) -> anyhow::Result<ExitCode> {
    let p = MergeNetParams {
        main_lanes: args.lanes,
        ending: args.ending.into(),
        merge_zone_m: args.merge_zone,
        approach_m: args.approach,
        exit_m: args.exit,
        speed_limit_mps: args.speed_limit,
        lane_width_m: args.lane_width,
        ramp_angle_deg: args.ramp_angle,
        ramp_length_m: args.ramp_length,
    };
    netgen::check(&p).map_err(bad_input)?;
    sumo_program("netconvert").map_err(sim_error)?;
    std::fs::create_dir_all(&args.out).with_context(|| format!("cannot create {}", args.out.display()))?;
    let dir = args
        .out
        .canonicalize()
        .with_context(|| format!("cannot resolve {}", args.out.display()))?;
    let name = args.name.clone().unwrap_or_else(|| {
        dir.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "merge".into())
    });
    let file = |ext: &str| dir.join(format!("{name}.{ext}"));
    let (nod, edg, con) = netgen::plain_xml(&p);
    write_atomically(&file("nod.xml"), &nod)?;
    write_atomically(&file("edg.xml"), &edg)?;
    write_atomically(&file("con.xml"), &con)?;
    let text = net_xml(
        &PlainXml {
            nodes: &file("nod.xml"),
            edges: &file("edg.xml"),
            connections: &file("con.xml"),
        },
        &file("net.xml"),
    )
    .map_err(sim_error)?;
    write_atomically(&file("net.xml"), &text)?;
    write_atomically(&file("sumocfg"), &netgen::sumocfg(&format!("{name}.net.xml")))?;
    let scenario_file = file("toml");
    write_atomically(
        &scenario_file,
        &netgen::scenario_toml(&p, &name, &format!("{name}.sumocfg")),
    )?;
    let sc = scenario::load(&scenario_file).map_err(bad_input)?;
    println!(
        "net: {} main lane(s), ego lane '{}' on the {:?} side ends after {:.1} m, target lane '{}' → {} (check: ok)",
        p.main_lanes,
        sc.network().ego_lane.id,
        p.ending,
        sc.network().merge_zone_m(),
        sc.network().target_lane().id,
        scenario_file.display()
    );
    Ok(ExitCode::SUCCESS)
}
