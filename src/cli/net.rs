//! `densemerge net`: generate a merge network and a scenario on it.

use super::{bad_input, outputs, sim_error};
use anyhow::Context;
use clap::{Args, ValueEnum};
use densemerge::netgen::{self, DemandCarFollowing, DemandParams, EndingSide, MergeNetParams};
use densemerge::report::atomic::{AtomicFile, OutputSet};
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
/// lanes, zone length and lateral intention targets fit the network; with
/// --demand also NAME.rou.xml, flows on every main lane that the scenario's
/// traffic comes from. The main road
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
    /// The scenario's ego departs on the ramp, 50 m before its end
    /// (`ego.route = ["ramp", "merge"]`; the merge is found on the route), and is
    /// driven along it into the zone. Needs --ramp-angle.
    #[arg(long)]
    ego_on_ramp: bool,
    /// Also write NAME.rou.xml, a SUMO demand of this many vehicles per hour on
    /// every main lane (cars and trucks, IDM, LC2013 lane changes), and make the
    /// scenario's traffic come from it (traffic.source = "routes").
    #[arg(long, value_name = "VEH_PER_H_PER_LANE")]
    demand: Option<f64>,
    /// With --demand: share of 12 m trucks, 0–1.
    #[arg(long, default_value_t = 0.1, requires = "demand")]
    truck_share: f64,
    /// With --demand: the cars' desired speed, m/s (trucks 0.9 of it).
    #[arg(long, default_value_t = 6.0, requires = "demand")]
    demand_speed: f64,
    /// With --demand: SUMO's car-following model of the demand's cars and
    /// trucks.
    #[arg(long, value_enum, default_value_t = DemandModel::Idm, requires = "demand")]
    demand_car_following: DemandModel,
}

/// `--demand-car-following`: SUMO's car-following model of the demand.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum DemandModel {
    /// SUMO's IDM.
    Idm,
    /// SUMO's EIDM, the counterpart of the ACC model (`traffic.car_following = "acc"`):
    /// a car cut in on at a short but not closing gap brakes mildly.
    Eidm,
}

impl From<DemandModel> for DemandCarFollowing {
    fn from(m: DemandModel) -> Self {
        match m {
            DemandModel::Idm => DemandCarFollowing::Idm,
            DemandModel::Eidm => DemandCarFollowing::Eidm,
        }
    }
}

/// `--name`: a plain file name, so that every file stays inside `--out`.
fn check_name(name: &str) -> anyhow::Result<()> {
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name.len() <= 100
        && name.chars().all(|c| c.is_ascii_alphanumeric() || "._-".contains(c));
    if plain {
        Ok(())
    } else {
        Err(bad_input(format!(
            "--name: expected a plain file name (letters, digits, '.', '_', '-'; not starting with '.'), got {name:?}"
        )))
    }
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
        ego_on_ramp: args.ego_on_ramp,
    };
    netgen::check(&p).map_err(bad_input)?;
    let demand = args.demand.map(|veh_per_h_per_lane| DemandParams {
        veh_per_h_per_lane,
        truck_share: args.truck_share,
        desired_speed_mps: args.demand_speed,
        car_following: args.demand_car_following.into(),
    });
    if let Some(d) = &demand {
        netgen::check_demand(&p, d).map_err(bad_input)?;
    }
    let dir = std::path::absolute(&args.out).map_err(|e| bad_input(format!("{}: --out: {e}", args.out.display())))?;
    let name = match &args.name {
        Some(n) => n.clone(),
        None => dir
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "merge".into()),
    };
    check_name(&name)?;
    outputs::check_folder("--out", &dir)?;
    sumo_program("netconvert").map_err(sim_error)?;
    let texts = build_in_staging(&p, demand.as_ref(), &name, &dir)?;
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    let mut files = OutputSet::new();
    for (ext, text) in &texts {
        let path = dir.join(format!("{name}.{ext}"));
        let mut f = AtomicFile::create(&path).with_context(|| format!("cannot create {}", path.display()))?;
        f.write_all(text.as_bytes())
            .with_context(|| format!("cannot write {}", path.display()))?;
        files.add(f);
    }
    files.commit()?;
    let scenario_file = dir.join(format!("{name}.toml"));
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

/// `p` with the merge zone netconvert built (to 0.1 m) where it is more than
/// the scenario check's 0.5 m from the one asked for: a steep ramp's junction
/// shortens the zone.
fn zone_as_built(p: &MergeNetParams, net_file: &Path) -> MergeNetParams {
    let (ego, target) = netgen::lanes(p);
    match densemerge::network::MergeNetwork::load(net_file, &ego, &target) {
        Ok(n) if (n.merge_zone_m() - p.merge_zone_m).abs() > 0.4 => MergeNetParams {
            merge_zone_m: (n.merge_zone_m() * 10.0).round() / 10.0,
            ..*p
        },
        _ => *p,
    }
}

/// Every file of the network `name`, built and checked in a staging folder
/// beside `dir` (nothing is written into `dir`): `(extension, text)`, with
/// the staging folder's path replaced by `dir` in netconvert's header.
fn build_in_staging(
    p: &MergeNetParams,
    demand: Option<&DemandParams>,
    name: &str,
    dir: &Path,
) -> anyhow::Result<Vec<(&'static str, String)>> {
    let parent = dir.parent().filter(|d| d.is_dir()).unwrap_or(Path::new("."));
    let staging = tempfile::Builder::new()
        .prefix(".densemerge-net.")
        .tempdir_in(parent)
        .with_context(|| format!("cannot create a staging folder in {}", parent.display()))?;
    let file = |ext: &str| staging.path().join(format!("{name}.{ext}"));
    let (nod, edg, con) = netgen::plain_xml(p);
    for (ext, text) in [("nod.xml", &nod), ("edg.xml", &edg), ("con.xml", &con)] {
        std::fs::write(file(ext), text).with_context(|| format!("cannot write {}", file(ext).display()))?;
    }
    let plain = PlainXml {
        nodes: &file("nod.xml"),
        edges: &file("edg.xml"),
        connections: &file("con.xml"),
    };
    let net = net_xml(&plain, &dir.join(format!("{name}.net.xml"))).map_err(sim_error)?;
    let net = net.replace(&staging.path().display().to_string(), &dir.display().to_string());
    let cfg = netgen::sumocfg(&format!("{name}.net.xml"));
    let rou_file = format!("{name}.rou.xml");
    std::fs::write(file("net.xml"), &net).with_context(|| format!("cannot write {}", file("net.xml").display()))?;
    let zoned = zone_as_built(p, &file("net.xml"));
    let toml = netgen::scenario_toml_with(
        &zoned,
        name,
        &format!("{name}.sumocfg"),
        demand.map(|d| (rou_file.as_str(), d)),
    );
    let rou = demand.map(|d| netgen::demand_xml(p, d));
    for (ext, text) in [("net.xml", &net), ("sumocfg", &cfg), ("toml", &toml)] {
        std::fs::write(file(ext), text).with_context(|| format!("cannot write {}", file(ext).display()))?;
    }
    if let Some(rou) = &rou {
        std::fs::write(file("rou.xml"), rou).with_context(|| format!("cannot write {}", file("rou.xml").display()))?;
    }
    scenario::load(&file("toml")).map_err(|e| {
        bad_input(format!(
            "the network these parameters make does not hold the generated scenario ({e}); lengthen --approach or --exit"
        ))
    })?;
    let mut texts = vec![
        ("nod.xml", nod),
        ("edg.xml", edg),
        ("con.xml", con),
        ("net.xml", net),
        ("sumocfg", cfg),
        ("toml", toml),
    ];
    texts.extend(rou.map(|r| ("rou.xml", r)));
    Ok(texts)
}
