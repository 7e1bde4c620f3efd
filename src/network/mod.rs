//! Reads a SUMO configuration and its `.net.xml` (plain XML, no SUMO needed) and
//! checks that it is a merge: the ego lane ends, the target lane is adjacent on
//! the same edge and continues. Yields the lane chain the traffic drives on and
//! the road frame built from its geometry. With the ego on a route
//! (`route.rs`), the merge is found on it and the lanes before it are the ego's
//! approach.

pub mod overlap;
mod route;

use crate::geom::RoadFrame;
use crate::traffic::feed::{ChainLane, LaneChain};
use crate::vehicle::path_follow::PathVertex;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// Lane widths a network may have, m.
pub const LANE_WIDTH_RANGE_M: (f64, f64) = (2.5, 5.0);

/// A lane as the network file describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct Lane {
    /// Lane id, e.g. `merge_1`.
    pub id: String,
    /// Edge id, e.g. `merge`.
    pub edge: String,
    /// Index on its edge (0 = rightmost).
    pub index: u32,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// Centre line, m.
    pub shape: Vec<(f64, f64)>,
    /// Speed limit, m/s (SUMO's `speed`; ∞ when the file gives none).
    pub speed_mps: f64,
    /// Passenger cars may drive on it (SUMO's `allow`/`disallow`): a footway,
    /// a cycleway or a sidewalk lane may not, and is no lane of the episode.
    pub allows_cars: bool,
}

/// A validated merge network.
#[derive(Debug, Clone)]
pub struct MergeNetwork {
    /// The `.net.xml` file.
    pub net_file: PathBuf,
    /// The lane that ends.
    pub ego_lane: Lane,
    /// Lanes the target-lane traffic drives on, upstream to downstream; the
    /// target lane beside the ego lane is `chain[target_index]`.
    pub chain: Vec<Lane>,
    /// Position of the target lane in `chain`.
    pub target_index: usize,
    /// Road frame along the chain, `s = 0` at the start of the target lane.
    pub frame: RoadFrame,
    /// `s` where the ego lane starts, m.
    pub ego_lane_start_s_m: f64,
    /// `s` where the ego lane ends, m.
    pub ego_lane_end_s_m: f64,
    /// Fingerprint of the `.net.xml` text (FNV-1a).
    pub text_fnv: u64,
    /// The ego's route (`ego.route`; empty: the ego starts on its lane).
    pub route: Vec<String>,
    /// The route's lanes before the ego lane, upstream first (e.g. an on-ramp).
    pub approach: Vec<Lane>,
    /// The ego and target lanes were found on the route (not named).
    pub merge_found_on_route: bool,
    /// How many car lanes of the episode's edges were checked for their width.
    pub lanes_checked: usize,
    /// How many lanes of the network were not checked: lanes of other edges,
    /// and lanes no car may use (footways, cycleways, sidewalks).
    pub lanes_skipped: usize,
}

/// Where a point of the chain lies in SUMO terms.
#[derive(Debug, Clone, PartialEq)]
pub struct LanePosition<'a> {
    /// Lane of the chain.
    pub lane: &'a Lane,
    /// Index of that lane in the chain.
    pub chain_index: usize,
    /// Distance from the lane's start as SUMO measures it (its `length`), m.
    pub pos_m: f64,
}

/// A network that cannot be used, with the file and what was expected.
#[derive(Debug, thiserror::Error)]
#[error("{}: {message}", file.display())]
pub struct NetworkError {
    /// The offending file.
    pub file: PathBuf,
    /// What was wrong or expected.
    pub message: String,
}

fn err(file: &Path, message: impl Into<String>) -> NetworkError {
    NetworkError {
        file: file.to_path_buf(),
        message: message.into(),
    }
}

/// The `.net.xml` a `.sumocfg` names, resolved relative to the configuration.
pub fn net_file_of_config(sumocfg: &Path) -> Result<PathBuf, NetworkError> {
    let text =
        crate::files::read_text(sumocfg).map_err(|e| err(sumocfg, format!("cannot read SUMO configuration: {e}")))?;
    let doc = roxmltree::Document::parse(&text).map_err(|e| err(sumocfg, format!("not valid XML: {e}")))?;
    let value = doc
        .descendants()
        .find(|n| n.has_tag_name("net-file"))
        .and_then(|n| n.attribute("value"))
        .ok_or_else(|| err(sumocfg, "expected <net-file value=\"…\"/> in <input>"))?;
    let dir = sumocfg.parent().unwrap_or(Path::new("."));
    Ok(dir.join(value))
}

/// The largest coordinate a network may use, m (±10 000 km; NaN and infinity are refused too).
pub const MAX_COORDINATE_M: f64 = 1e7;

fn parse_shape(file: &Path, id: &str, shape: &str) -> Result<Vec<(f64, f64)>, NetworkError> {
    shape
        .split_whitespace()
        .map(|pair| {
            let mut it = pair.split(',');
            let x = it.next().and_then(|v| v.parse::<f64>().ok());
            let y = it.next().and_then(|v| v.parse::<f64>().ok());
            match (x, y) {
                (Some(x), Some(y)) if x.abs() <= MAX_COORDINATE_M && y.abs() <= MAX_COORDINATE_M => Ok((x, y)),
                (Some(_), Some(_)) => Err(err(
                    file,
                    format!("lane '{id}': shape point '{pair}': expected coordinates within ±{MAX_COORDINATE_M} m"),
                )),
                _ => Err(err(file, format!("lane '{id}': shape point '{pair}' is not x,y"))),
            }
        })
        .collect()
}

fn num(file: &Path, node: roxmltree::Node, attr: &str, what: &str) -> Result<f64, NetworkError> {
    node.attribute(attr)
        .and_then(|v| v.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .ok_or_else(|| err(file, format!("{what}: expected a finite number in attribute '{attr}'")))
}

/// Lanes and lane-to-lane connections of a network file.
struct NetFile {
    /// Fingerprint of the text.
    text_fnv: u64,
    lanes: BTreeMap<String, Lane>,
    /// from lane id → to lane ids
    successors: BTreeMap<String, Vec<String>>,
    predecessors: BTreeMap<String, Vec<String>>,
    /// `(from lane, to lane)` of the connections SUMO marks as straight on (`dir="s"`).
    straight: std::collections::BTreeSet<(String, String)>,
}

impl NetFile {
    /// The lane `id` (its `role` named in the error when there is none).
    fn lane(&self, file: &Path, id: &str, role: &str) -> Result<Lane, NetworkError> {
        self.lanes.get(id).cloned().ok_or_else(|| {
            err(
                file,
                format!("expected the {role} lane '{id}', but the network has no such lane"),
            )
        })
    }
}

fn read_net(file: &Path) -> Result<NetFile, NetworkError> {
    let text = crate::files::read_text(file).map_err(|e| err(file, format!("cannot read network: {e}")))?;
    let doc = roxmltree::Document::parse(&text)
        .map_err(|e| err(file, format!("not a valid SUMO network (XML error: {e})")))?;
    if !doc.root_element().has_tag_name("net") {
        return Err(err(file, "not a SUMO network: expected a <net> root element"));
    }
    let lanes = read_lanes(file, &doc)?;
    let mut successors: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut predecessors: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut straight = std::collections::BTreeSet::new();
    for c in doc.root_element().children().filter(|n| n.has_tag_name("connection")) {
        let (Some(from), Some(to), Some(fl), Some(tl)) = (
            c.attribute("from"),
            c.attribute("to"),
            c.attribute("fromLane"),
            c.attribute("toLane"),
        ) else {
            continue;
        };
        if from.starts_with(':') || to.starts_with(':') {
            continue;
        }
        let a = format!("{from}_{fl}");
        let b = format!("{to}_{tl}");
        if c.attribute("dir") == Some("s") {
            straight.insert((a.clone(), b.clone()));
        }
        successors.entry(a.clone()).or_default().push(b.clone());
        predecessors.entry(b).or_default().push(a);
    }
    Ok(NetFile {
        text_fnv: crate::files::fnv1a64(text.as_bytes()),
        lanes,
        successors,
        predecessors,
        straight,
    })
}

/// The lanes of the network's edges (internal ones aside), by id; an edge
/// whose `from` or `to` node the network lacks is refused naming both.
fn read_lanes(file: &Path, doc: &roxmltree::Document) -> Result<BTreeMap<String, Lane>, NetworkError> {
    let junctions: std::collections::BTreeSet<&str> = doc
        .root_element()
        .children()
        .filter(|n| n.has_tag_name("junction"))
        .filter_map(|n| n.attribute("id"))
        .collect();
    let mut lanes = BTreeMap::new();
    for edge in doc.root_element().children().filter(|n| n.has_tag_name("edge")) {
        if edge.attribute("function") == Some("internal") {
            continue;
        }
        let edge_id = edge.attribute("id").unwrap_or_default().to_string();
        for end in ["from", "to"] {
            if let Some(node) = edge.attribute(end).filter(|n| !junctions.contains(n)) {
                return Err(err(
                    file,
                    format!("edge '{edge_id}': its '{end}' node '{node}' is not in the network (expected a <junction id=\"{node}\">)"),
                ));
            }
        }
        for lane in edge.children().filter(|n| n.has_tag_name("lane")) {
            let id = lane
                .attribute("id")
                .ok_or_else(|| err(file, format!("edge '{edge_id}': a lane without id")))?
                .to_string();
            let what = format!("lane '{id}'");
            let shape = parse_shape(file, &id, lane.attribute("shape").unwrap_or_default())?;
            lanes.insert(
                id.clone(),
                Lane {
                    index: num(file, lane, "index", &what)? as u32,
                    length_m: num(file, lane, "length", &what)?,
                    width_m: lane
                        .attribute("width")
                        .map_or(Ok(3.2), |_| num(file, lane, "width", &what))?,
                    edge: edge_id.clone(),
                    allows_cars: allows_cars(lane),
                    speed_mps: lane
                        .attribute("speed")
                        .map_or(Ok(f64::INFINITY), |_| num(file, lane, "speed", &what))?,
                    id,
                    shape,
                },
            );
        }
    }
    Ok(lanes)
}

/// Whether SUMO lets a passenger car drive on `lane` (its `allow` list names
/// `passenger` or `all`, or its `disallow` list does not name `passenger`).
fn allows_cars(lane: roxmltree::Node) -> bool {
    let names = |attr: &str| {
        lane.attribute(attr)
            .map(|v| v.split_whitespace().any(|c| c == "passenger" || c == "all"))
    };
    match (names("allow"), names("disallow")) {
        (Some(allowed), _) => allowed,
        (None, Some(disallowed)) => !disallowed,
        (None, None) => true,
    }
}

/// Every car lane of `edges` (the episode's: the ego's route, the merge, the
/// target lane's chain, and so the lanes beside them) is of a usable width;
/// every offending lane is named. Returns `(checked, skipped)`: the car lanes
/// checked, and the network's other lanes (other edges, footways, cycleways).
fn check_widths(net_file: &Path, net: &NetFile, edges: &[&str]) -> Result<(usize, usize), NetworkError> {
    let (lo, hi) = LANE_WIDTH_RANGE_M;
    let used: Vec<&Lane> = net
        .lanes
        .values()
        .filter(|l| l.allows_cars && edges.contains(&l.edge.as_str()))
        .collect();
    let bad: Vec<String> = used
        .iter()
        .filter(|l| !(lo..=hi).contains(&l.width_m))
        .map(|l| format!("'{}' ({:.2} m)", l.id, l.width_m))
        .collect();
    if !bad.is_empty() {
        return Err(err(
            net_file,
            format!(
                "expected every car lane the episode uses to be {lo}–{hi} m wide; {} {} not: {}",
                bad.len(),
                if bad.len() == 1 { "is" } else { "are" },
                bad.join(", ")
            ),
        ));
    }
    Ok((used.len(), net.lanes.len() - used.len()))
}

/// Both lanes allow cars; the target lane lies beside the ego lane
/// on the same edge; the ego lane ends and the target lane continues.
fn check_merge(net_file: &Path, net: &NetFile, ego: &Lane, target: &Lane) -> Result<(), NetworkError> {
    for (l, role) in [(ego, "ego"), (target, "target")] {
        if !l.allows_cars {
            return Err(err(
                net_file,
                format!(
                    "expected the {role} lane '{}' to allow passenger cars (SUMO's allow/disallow)",
                    l.id
                ),
            ));
        }
    }
    let (ego_lane, target_lane) = (&ego.id, &target.id);
    if ego.edge != target.edge || ego.index.abs_diff(target.index) != 1 {
        return Err(err(
            net_file,
            format!("expected target lane '{target_lane}' beside ego lane '{ego_lane}' on the same edge"),
        ));
    }
    if net.successors.get(ego_lane).is_some_and(|s| !s.is_empty()) {
        return Err(err(
            net_file,
            format!("expected ego lane '{ego_lane}' to end (a lane drop), but it continues"),
        ));
    }
    if net.successors.get(target_lane).is_none_or(|s| s.is_empty()) {
        return Err(err(
            net_file,
            format!("expected target lane '{target_lane}' to continue after the merge zone, but it ends"),
        ));
    }
    Ok(())
}

/// The target lane's chain, upstream to downstream, and the target lane's place in it.
fn target_chain(net_file: &Path, net: &NetFile, target: &Lane) -> Result<(Vec<Lane>, usize), NetworkError> {
    let walk = |links: &BTreeMap<String, Vec<String>>, downstream: bool| -> Result<Vec<Lane>, NetworkError> {
        let mut out = Vec::new();
        let mut cur = target.id.clone();
        while let Some(next) = links.get(&cur) {
            let Some(next) = chain_link(net_file, net, &cur, next, downstream)? else {
                break;
            };
            cur = next;
            if out.iter().any(|l: &Lane| l.id == cur) || cur == target.id {
                return Err(err(net_file, format!("lane chain loops at '{cur}'")));
            }
            out.push(net.lane(net_file, &cur, "chain")?);
        }
        Ok(out)
    };
    let mut chain = walk(&net.predecessors, false)?;
    chain.reverse();
    let target_index = chain.len();
    chain.push(target.clone());
    chain.extend(walk(&net.successors, true)?);
    Ok((chain, target_index))
}

/// The lane the target chain goes on to from `cur` (downstream, else
/// upstream) among the lanes `links` names: the one car lane, else the one
/// SUMO connects straight on (a lane that also leads to an exit, or is joined
/// by a lane from the side); `None` where no car lane goes on.
fn chain_link(
    net_file: &Path,
    net: &NetFile,
    cur: &str,
    links: &[String],
    downstream: bool,
) -> Result<Option<String>, NetworkError> {
    let cars: Vec<&String> = links
        .iter()
        .filter(|l| net.lanes.get(*l).is_none_or(|l| l.allows_cars))
        .collect();
    if cars.len() <= 1 {
        return Ok(cars.first().map(|l| l.to_string()));
    }
    let straight: Vec<&&String> = cars
        .iter()
        .filter(|l| {
            let pair = if downstream {
                (cur.to_string(), l.to_string())
            } else {
                (l.to_string(), cur.to_string())
            };
            net.straight.contains(&pair)
        })
        .collect();
    match straight.as_slice() {
        [one] => Ok(Some(one.to_string())),
        _ => Err(err(
            net_file,
            format!(
                "lane '{cur}' {} {}, none of them (or more than one) straight on; expected one lane chain for the target traffic",
                if downstream { "leads to" } else { "is entered from" },
                cars.iter().map(|l| format!("'{l}'")).collect::<Vec<_>>().join(", ")
            ),
        )),
    }
}

impl MergeNetwork {
    /// Loads `net_file` and checks it as a merge of `ego_lane` into `target_lane`.
    pub fn load(net_file: &Path, ego_lane: &str, target_lane: &str) -> Result<Self, NetworkError> {
        let net = read_net(net_file)?;
        let ego = net.lane(net_file, ego_lane, "ego")?;
        let target = net.lane(net_file, target_lane, "target")?;
        let mut merge = Self::build(net_file, &net, ego, target)?;
        merge.check_lane_widths(&net)?;
        Ok(merge)
    }

    /// Loads `net_file` for an ego driving `route` (edge ids): the merge is
    /// `lanes` (ego, target) if given, else found on the route; the route's
    /// lanes before the ego lane are its approach.
    pub fn load_on_route(net_file: &Path, route: &[String], lanes: Option<(&str, &str)>) -> Result<Self, NetworkError> {
        let net = read_net(net_file)?;
        route::check_route(net_file, &net, route)?;
        let (ego, target) = match lanes {
            Some((ego, target)) => (net.lane(net_file, ego, "ego")?, net.lane(net_file, target, "target")?),
            None => route::find_merge(net_file, &net, route)?,
        };
        let approach = route::approach(net_file, &net, route, &ego)?;
        if let Some(l) = approach.iter().find(|l| l.shape.len() < 2) {
            return Err(err(net_file, format!("lane '{}' has no shape", l.id)));
        }
        let mut merge = Self::build(net_file, &net, ego, target)?;
        merge.route = route.to_vec();
        merge.approach = approach;
        merge.merge_found_on_route = lanes.is_none();
        merge.check_lane_widths(&net)?;
        Ok(merge)
    }

    /// The width check on the edges the episode uses (its route, the ego
    /// lane's and the chain's), counting what was checked and skipped.
    fn check_lane_widths(&mut self, net: &NetFile) -> Result<(), NetworkError> {
        let mut edges: Vec<&str> = self.route.iter().map(String::as_str).collect();
        edges.extend(self.chain.iter().chain([&self.ego_lane]).map(|l| l.edge.as_str()));
        edges.extend(self.approach.iter().map(|l| l.edge.as_str()));
        let (checked, skipped) = check_widths(&self.net_file, net, &edges)?;
        self.lanes_checked = checked;
        self.lanes_skipped = skipped;
        Ok(())
    }

    fn build(net_file: &Path, net: &NetFile, ego: Lane, target: Lane) -> Result<Self, NetworkError> {
        check_merge(net_file, net, &ego, &target)?;
        let (chain, target_index) = target_chain(net_file, net, &target)?;
        for l in chain.iter().chain([&ego]) {
            if l.shape.len() < 2 {
                return Err(err(net_file, format!("lane '{}' has no shape", l.id)));
            }
        }
        let points: Vec<(f64, f64)> = chain.iter().flat_map(|l| l.shape.iter().copied()).collect();
        let origin: f64 = chain[..target_index].iter().map(|l| shape_length(&l.shape)).sum();
        let frame = RoadFrame::new(points, origin, target.index > ego.index, target.width_m)
            .map_err(|e| err(net_file, format!("target lane chain: {e}")))?;
        let (first, last) = (ego.shape[0], ego.shape[ego.shape.len() - 1]);
        let (ego_lane_start_s_m, _) = frame.to_road(first.0, first.1);
        let (ego_lane_end_s_m, _) = frame.to_road(last.0, last.1);
        Ok(Self {
            net_file: net_file.to_path_buf(),
            ego_lane: ego,
            chain,
            target_index,
            frame,
            ego_lane_start_s_m,
            ego_lane_end_s_m,
            text_fnv: net.text_fnv,
            route: Vec::new(),
            approach: Vec::new(),
            merge_found_on_route: false,
            lanes_checked: 0,
            lanes_skipped: 0,
        })
    }

    /// The furthest upstream the ego can start, m along the road: its
    /// approach's start, or the ego lane's.
    pub fn ego_start_bound_s_m(&self) -> f64 {
        self.approach_path()
            .iter()
            .map(|p| p.0)
            .fold(self.ego_lane_start_s_m, f64::min)
    }

    /// The ego's approach as a road-frame polyline `(s, d)`, m: the approach
    /// lanes' centre lines, then the ego lane's to its end (empty without `ego.route`).
    pub fn approach_path(&self) -> Vec<(f64, f64)> {
        self.approach_vertices()
            .into_iter()
            .map(|v| self.frame.to_road(v.at.0, v.at.1))
            .collect()
    }

    /// The approach's lanes' centre line in world coordinates, m, with the
    /// speed limit and half-width of the lane each point starts a segment of
    /// (the junction between two lanes takes the next lane's limit and the
    /// wider half-width); empty without `ego.route`.
    pub fn approach_vertices(&self) -> Vec<PathVertex> {
        if self.route.is_empty() {
            return Vec::new();
        }
        let lanes: Vec<&Lane> = self.approach.iter().chain([&self.ego_lane]).collect();
        let mut out = Vec::new();
        for (i, l) in lanes.iter().enumerate() {
            let next = lanes.get(i + 1).copied().unwrap_or(l);
            for (k, &(x, y)) in l.shape.iter().enumerate() {
                let last = k + 1 == l.shape.len();
                out.push(PathVertex {
                    at: (x, y),
                    limit_mps: if last { next.speed_mps } else { l.speed_mps },
                    half_width_m: if last {
                        l.width_m.max(next.width_m) / 2.0
                    } else {
                        l.width_m / 2.0
                    },
                });
            }
        }
        out
    }

    /// The length of the ego's approach along its lanes, from the route's
    /// first lane's start to the ego lane's, m (0 without a route).
    pub fn approach_length_m(&self) -> f64 {
        let points = self
            .approach
            .iter()
            .flat_map(|l| l.shape.iter().copied())
            .chain(self.ego_lane.shape.first().copied());
        shape_length(&points.collect::<Vec<_>>())
    }

    /// The approach's lanes drawn over lanes of the target chain (an OSM ramp
    /// joining the motorway's centre line): where SUMO's own drivers touch
    /// the cars beside them as drawn ([`overlap`]).
    pub fn approach_overlaps(&self) -> Vec<overlap::LaneOverlap> {
        overlap::drawn_overlaps(&self.approach, &self.chain)
    }

    /// The ego lane's first point in world coordinates, m: where its approach ends.
    pub fn ego_lane_start(&self) -> (f64, f64) {
        self.ego_lane.shape[0]
    }

    /// Length of the merge zone (the ego lane), m.
    pub fn merge_zone_m(&self) -> f64 {
        self.ego_lane_end_s_m - self.ego_lane_start_s_m
    }

    /// The target lane.
    pub fn target_lane(&self) -> &Lane {
        &self.chain[self.target_index]
    }

    /// The chain lane and lane position of the road-frame point `s_m`
    /// (clamped into the chain).
    pub fn locate(&self, s_m: f64) -> LanePosition<'_> {
        let (chain_index, pos_m) = self.lane_chain().locate(s_m);
        LanePosition {
            lane: &self.chain[chain_index],
            chain_index,
            pos_m,
        }
    }

    /// The target lane's chain as the queue's feed places cars on it.
    pub fn lane_chain(&self) -> LaneChain {
        LaneChain {
            start_s_m: -self.chain[..self.target_index]
                .iter()
                .map(|l| shape_length(&l.shape))
                .sum::<f64>(),
            lanes: self
                .chain
                .iter()
                .map(|l| ChainLane {
                    id: l.id.clone(),
                    index: l.index,
                    drawn_length_m: shape_length(&l.shape),
                    length_m: l.length_m,
                })
                .collect(),
        }
    }
}

fn shape_length(shape: &[(f64, f64)]) -> f64 {
    shape.windows(2).map(|w| (w[1].0 - w[0].0).hypot(w[1].1 - w[0].1)).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds;
    use crate::traffic::feed::QueueFeed;
    use crate::traffic::queue::{build_queue, TrafficSpec};
    use crate::world::CarId;

    fn bundled() -> MergeNetwork {
        let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/merge/merge.sumocfg");
        let net = net_file_of_config(&cfg).expect("net file");
        MergeNetwork::load(&net, "merge_0", "merge_1").expect("valid merge")
    }

    /// A network whose edge names a node it lacks is the network's fault, said
    /// of the `.net.xml` (SUMO's refusal would be blamed on the configuration).
    #[test]
    fn an_edge_naming_a_missing_node_is_refused_naming_the_network() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("sumo_nets/merge/merge.net.xml")).expect("net");
        let at = text.find("<junction id=\"").expect("a junction");
        let id_end = at + 14 + text[at + 14..].find('"').expect("id");
        let broken = format!("{}<junction id=\"gone{}", &text[..at], &text[at + 14..]);
        let node = &text[at + 14..id_end];
        let dir = tempfile::tempdir().expect("dir");
        let net = dir.path().join("m.net.xml");
        std::fs::write(&net, broken).expect("write");
        let e = MergeNetwork::load(&net, "merge_0", "merge_1").expect_err("refused");
        let msg = e.to_string();
        assert!(
            msg.contains("m.net.xml") && msg.contains(&format!("node '{node}'")),
            "{msg}"
        );
    }

    #[test]
    fn bundled_network_is_a_200_m_merge_with_3_7_m_lanes() {
        let n = bundled();
        assert!((n.merge_zone_m() - 200.0).abs() < 1e-9);
        assert!(n.ego_lane_start_s_m.abs() < 1e-9);
        assert_eq!(
            n.chain.iter().map(|l| l.id.as_str()).collect::<Vec<_>>(),
            ["upstream_0", "merge_1", "downstream_0"]
        );
        assert!(n.chain.iter().all(|l| (l.width_m - 3.7).abs() < 1e-9));
        let p = n.locate(-10.0);
        assert_eq!((p.lane.id.as_str(), p.pos_m), ("upstream_0", 990.0));
        let p = n.locate(250.0);
        assert_eq!((p.lane.id.as_str(), p.pos_m), ("downstream_0", 50.0));
        let (_, d) = n.frame.to_road(100.0, -5.55);
        assert!((d + 1.85).abs() < 1e-9);
    }

    /// `densemerge net --ending left` once made a 100 m zone's lanes 106.4 m
    /// long on a 100 m shape (envelope network 2): SUMO positions are in that
    /// length, so a car placed by the shape's distance stood 6 % short and dense
    /// queues overlapped. Here env2 with its lengths stretched so again.
    #[test]
    fn positions_are_in_the_lanes_own_length_when_it_differs_from_the_shape() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(root.join("sumo_nets/envelope/env2/env2.net.xml")).expect("env2");
        let stretched = text.replace("length=\"100.00\"", "length=\"106.40\"");
        assert_ne!(stretched, text, "the merge lanes are 100 m");
        let dir = tempfile::tempdir().expect("temp dir");
        let net = dir.path().join("stretched.net.xml");
        std::fs::write(&net, stretched).expect("write");
        let n = MergeNetwork::load(&net, "merge_2", "merge_1").expect("valid merge");
        let p = n.locate(50.0);
        assert_eq!(p.lane.id, "merge_1");
        assert!((p.pos_m - 53.2).abs() < 1e-9, "{}", p.pos_m);
        let up = n.locate(-10.0);
        // 10 m before the zone on the 2,000 m approach.
        assert!((up.pos_m - 1990.0).abs() < 1e-9, "{}", up.pos_m);
        let plain = MergeNetwork::load(&root.join("sumo_nets/envelope/env2/env2.net.xml"), "merge_2", "merge_1")
            .expect("valid merge");
        assert!(
            (plain.locate(50.0).pos_m - 50.0).abs() < 1e-9,
            "regenerated env2 is unstretched"
        );
    }

    fn onramp_net() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/onramp/onramp.net.xml")
    }

    fn route(edges: &[&str]) -> Vec<String> {
        edges.iter().map(|e| e.to_string()).collect()
    }

    #[test]
    fn the_merge_is_found_on_the_route_and_the_ramp_is_its_approach() {
        let n = MergeNetwork::load_on_route(&onramp_net(), &route(&["ramp", "merge"]), None).expect("a merge");
        assert!(n.merge_found_on_route);
        assert_eq!(
            (n.ego_lane.id.as_str(), n.target_lane().id.as_str()),
            ("merge_0", "merge_1")
        );
        assert_eq!(n.approach.iter().map(|l| l.id.as_str()).collect::<Vec<_>>(), ["ramp_0"]);
        let path = n.approach_path();
        let (first, last) = (path[0], path[path.len() - 1]);
        assert!(
            first.0 < n.ego_lane_start_s_m - 100.0,
            "the ramp starts upstream: {first:?}"
        );
        assert!(
            first.1 < n.frame.to_road(0.0, 0.0).1.min(-5.0),
            "and off to the side: {first:?}"
        );
        assert!(
            (last.0 - n.ego_lane_end_s_m).abs() < 1e-6,
            "the path runs to the lane's end"
        );
        assert!(n.ego_start_bound_s_m() <= first.0);
        // Named lanes are taken as named; a route that starts on the ego lane has no approach.
        let named = MergeNetwork::load_on_route(&onramp_net(), &route(&["merge"]), Some(("merge_0", "merge_1")))
            .expect("merge");
        assert!(!named.merge_found_on_route && named.approach.is_empty());
        assert_eq!(named.approach_path().len(), named.ego_lane.shape.len());
    }

    #[test]
    fn routes_that_do_not_reach_a_merge_are_refused() {
        let refused = |edges: &[&str], needle: &str| {
            let e = MergeNetwork::load_on_route(&onramp_net(), &route(edges), None).expect_err("refused");
            assert!(
                e.to_string().contains(needle) && e.to_string().contains("ego.route"),
                "{e}"
            );
        };
        refused(&["ramp", "nowhere"], "'nowhere' is not in the network");
        refused(&["ramp", "downstream"], "does not lead to edge 'downstream'");
        refused(&["ramp"], "ends beside a lane that continues");
        let e = MergeNetwork::load_on_route(&onramp_net(), &route(&["downstream"]), Some(("merge_0", "merge_1")))
            .expect_err("the route misses the ego lane");
        assert!(e.to_string().contains("reach the ego lane"), "{e}");
    }

    #[test]
    fn swapped_lanes_are_refused() {
        let cfg = Path::new(env!("CARGO_MANIFEST_DIR")).join("sumo_nets/merge/merge.sumocfg");
        let net = net_file_of_config(&cfg).expect("net file");
        let e = MergeNetwork::load(&net, "merge_1", "merge_0").expect_err("ego lane continues");
        assert!(e.to_string().contains("to end"), "{e}");
        let e = MergeNetwork::load(&net, "merge_7", "merge_1").expect_err("no such lane");
        assert!(e.to_string().contains("no such lane"), "{e}");
    }

    // The queue's feed (traffic::feed) on the bundled network's lane chain.
    #[test]
    fn the_fed_queue_is_the_whole_queue_entering_at_the_edge() {
        let net = bundled();
        let spec = TrafficSpec {
            gap_mean_m: 2.4,
            gap_noise_m: 0.4,
            ..TrafficSpec::default()
        };
        let queue = build_queue(&spec, 260.0, -600.0, &mut seeds::stream(3, "traffic"));
        let (placed, feed) = QueueFeed::split(queue.clone(), 2.4, 64.0, 4.8, net.lane_chain());
        let mut feed = feed.unwrap_or_else(|| panic!("cars wait"));
        assert!(placed.iter().all(|c| c.front_s_m - 4.8 >= 2.4 - 64.0));
        assert_eq!(placed.len() + feed.pending(), queue.len());
        assert_eq!(feed.tail(), placed[placed.len() - 1].id);
        // The queue moves at 5 m/s; the ego stands. Each car enters exactly
        // where the whole queue would have it by then.
        let front_at = |id: CarId, t: f64| {
            queue
                .iter()
                .find(|c| c.id == id)
                .map_or(f64::NAN, |c| c.front_s_m + 5.0 * t)
        };
        let mut entered = Vec::new();
        for k in 1..=400 {
            let t = k as f64 * 0.1;
            for ins in feed.due(2.4, front_at(feed.tail(), t), 5.0) {
                let expected = front_at(ins.id, t);
                let lane = net.locate(expected);
                assert_eq!((ins.chain_index, ins.lane_index), (lane.chain_index, lane.lane.index));
                assert!((ins.pos_m - lane.pos_m).abs() < 1e-9, "{ins:?} vs {expected}");
                assert_eq!(ins.speed_mps, 5.0);
                assert!(
                    expected - 4.8 >= 2.4 - 64.0 - 1e-9,
                    "entered behind the edge: {expected}"
                );
                assert!(expected - 4.8 < 2.4 - 64.0 + 0.5 + 1e-9, "entered late: {expected}");
                entered.push(ins.id.0);
            }
        }
        assert!(entered.len() > 20, "{}", entered.len());
        assert!(
            entered.windows(2).all(|w| w[1] == w[0] + 1),
            "in queue order: {entered:?}"
        );
    }

    #[test]
    fn a_standing_queue_lets_nobody_in_and_a_lost_tail_stops_the_feed() {
        let net = bundled();
        let queue = build_queue(&TrafficSpec::default(), 260.0, -600.0, &mut seeds::stream(4, "traffic"));
        let (placed, feed) = QueueFeed::split(queue, 2.4, 64.0, 4.8, net.lane_chain());
        let mut feed = feed.unwrap_or_else(|| panic!("cars wait"));
        let tail_front = placed[placed.len() - 1].front_s_m;
        assert!(feed.due(2.4, tail_front, 0.0).is_empty());
        let waiting = feed.pending();
        feed.stop();
        assert_eq!((feed.pending(), waiting > 0), (0, true));
        assert!(feed.due(2.4, tail_front + 100.0, 5.0).is_empty());
    }
}
