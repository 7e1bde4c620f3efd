//! The ego on a route of the user's network (`ego.route`): the route's edges
//! must follow one another; the merge is found on it — the first lane of its
//! edges that ends beside a lane of the same edge that continues — unless
//! `network.ego_lane` names it; and the route's lanes before the ego lane are
//! the ego's approach (an on-ramp), upstream first.

use super::{err, Lane, NetFile, NetworkError};
use std::path::Path;

/// The route's key in the scenario, named by every error here.
const KEY: &str = "ego.route";

/// The lanes of `edge`, by index.
fn lanes_of<'n>(net: &'n NetFile, edge: &str) -> Vec<&'n Lane> {
    let mut lanes: Vec<&Lane> = net.lanes.values().filter(|l| l.edge == edge).collect();
    lanes.sort_by_key(|l| l.index);
    lanes
}

/// Whether a lane of `from` leads to a lane of `to`.
fn leads_to(net: &NetFile, from: &str, to: &str) -> bool {
    lanes_of(net, from).iter().any(|l| {
        net.successors
            .get(&l.id)
            .is_some_and(|s| s.iter().any(|t| net.lanes.get(t).is_some_and(|t| t.edge == to)))
    })
}

/// Checks that every edge of `route` is in the network and leads to the next.
pub(super) fn check_route(file: &Path, net: &NetFile, route: &[String]) -> Result<(), NetworkError> {
    if route.is_empty() {
        return Err(err(file, format!("{KEY}: expected at least one edge")));
    }
    for edge in route {
        if lanes_of(net, edge).is_empty() {
            return Err(err(file, format!("{KEY}: edge '{edge}' is not in the network")));
        }
    }
    for w in route.windows(2) {
        if !leads_to(net, &w[0], &w[1]) {
            return Err(err(
                file,
                format!(
                    "{KEY}: edge '{}' does not lead to edge '{}' (no lane connects them)",
                    w[0], w[1]
                ),
            ));
        }
    }
    Ok(())
}

/// The merge on `route`: `(ego lane, target lane)`, the first lane along the
/// route that ends beside a lane of its edge that continues.
pub(super) fn find_merge(file: &Path, net: &NetFile, route: &[String]) -> Result<(Lane, Lane), NetworkError> {
    let continues = |l: &Lane| net.successors.get(&l.id).is_some_and(|s| !s.is_empty());
    // Only car lanes: a sidewalk or a bike lane that ends is no merge.
    let car_lanes = |edge| -> Vec<&Lane> { lanes_of(net, edge).into_iter().filter(|l| l.allows_cars).collect() };
    for edge in route {
        let lanes = car_lanes(edge);
        for ego in lanes.iter().filter(|l| !continues(l)) {
            let beside = lanes
                .iter()
                .filter(|t| t.index.abs_diff(ego.index) == 1 && continues(t))
                .min_by_key(|t| t.index);
            if let Some(target) = beside {
                return Ok(((*ego).clone(), (*target).clone()));
            }
        }
    }
    Err(err(
        file,
        format!(
            "{KEY}: expected a lane of the route's edges ({}) that ends beside a lane that continues (a merge); there is none",
            route.join(", ")
        ),
    ))
}

/// The route's lanes before `ego` (its approach), upstream first: on each
/// earlier edge, the lane that leads into the next one.
pub(super) fn approach(file: &Path, net: &NetFile, route: &[String], ego: &Lane) -> Result<Vec<Lane>, NetworkError> {
    let at = route.iter().position(|e| *e == ego.edge).ok_or_else(|| {
        err(
            file,
            format!(
                "{KEY}: expected the route to reach the ego lane '{}' (edge '{}')",
                ego.id, ego.edge
            ),
        )
    })?;
    let mut lanes: Vec<Lane> = Vec::new();
    let mut next = ego.clone();
    for edge in route[..at].iter().rev() {
        let into = lanes_of(net, edge)
            .into_iter()
            .find(|l| net.successors.get(&l.id).is_some_and(|s| s.contains(&next.id)))
            .ok_or_else(|| {
                err(
                    file,
                    format!(
                        "{KEY}: no lane of edge '{edge}' leads into lane '{}' on the way to the ego lane",
                        next.id
                    ),
                )
            })?;
        next = into.clone();
        lanes.push(into.clone());
    }
    lanes.reverse();
    Ok(lanes)
}
