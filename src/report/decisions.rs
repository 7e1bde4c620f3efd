//! `--decisions`: the planner's decision record as CSV — one row per replan and
//! ego intention, enough to explain every decision from the record alone —
//! built from the typed [`Replan`]s the planner hands its sink, written atomically.

use super::atomic::AtomicFile;
use crate::planner::decisions::DecisionSink;
use crate::planner::game::IntentionEval;
use crate::planner::intentions::Controller;
use crate::planner::params::PlannerParams;
use crate::planner::prediction::AgentIntention;
use crate::planner::Replan;
use crate::sumo::ids::vehicle_id;
use serde::Serialize;
use std::path::Path;

/// Writes `rows` (header first) for `path` into a file not yet committed.
pub fn write_decisions(path: &Path, rows: &[DecisionRow]) -> anyhow::Result<AtomicFile> {
    let mut w = csv::Writer::from_writer(AtomicFile::create(path)?);
    for r in rows {
        w.serialize(r)?;
    }
    if rows.is_empty() {
        w.write_record(["time_s"])?;
    }
    Ok(w.into_inner().map_err(|e| e.into_error())?)
}

/// Rows collected where the caller can still read them after the planner is gone.
#[derive(Debug, Clone, Default)]
pub struct SharedRows(pub std::rc::Rc<std::cell::RefCell<Vec<DecisionRow>>>);

impl DecisionSink for SharedRows {
    fn record(&mut self, params: &PlannerParams, replan: &Replan) {
        self.0.borrow_mut().extend(DecisionRow::rows_of(params, replan));
    }
}

/// One row of the decision record.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct DecisionRow {
    /// Replan time, s.
    pub time_s: String,
    /// Number of gaps searched.
    pub gaps: usize,
    /// Target gap: its follower's and leader's ids.
    pub target_follower: String,
    /// The target gap's leader.
    pub target_leader: String,
    /// Target gap length, m.
    pub target_length_m: String,
    /// Target gap centre relative to the ego, m.
    pub target_offset_m: String,
    /// `p_i` of the target gap from the ego.
    pub target_p: String,
    /// Tree value of the target gap.
    pub target_value: String,
    /// Interactive agent (the target gap's follower).
    pub agent: String,
    /// Its yield belief `P(m|y)`.
    pub agent_belief: String,
    /// `P(Maintain)`.
    pub p_maintain: String,
    /// `P(Yield)`.
    pub p_yield: String,
    /// Ego intention of this row (`fallback` when nothing was admissible).
    pub intention: String,
    /// Safe against every likely response.
    pub admissible: String,
    /// Safe if the agent maintains / yields.
    pub safe_if_maintain: String,
    /// Safe if the agent yields.
    pub safe_if_yield: String,
    /// Expected risk reward.
    pub risk: String,
    /// Expected success reward.
    pub success: String,
    /// Expected comfort reward.
    pub comfort: String,
    /// Weighted L1 norm.
    pub l1: String,
    /// On the Pareto frontier.
    pub frontier: String,
    /// The intention driven until the next replan.
    pub chosen: String,
    /// On the chosen row: what bound the acceleration commanded at the replan
    /// (`nominal`, `car_ahead`, `lane_end_wall`, … of `planner::limits::Limit`).
    pub binding_limit: String,
    /// `P(YieldIfFirst)`: the agent's share of the arrival-order type (empty
    /// with response types off).
    pub p_yield_if_first: String,
    /// Safe if the agent yields while the ego gets to the merge point first
    /// (empty when that response was not played).
    pub safe_if_yield_if_first: String,
    /// The agent's posterior over response types, `offset:arrival:ignores`
    /// (empty with response types off).
    pub agent_types: String,
}

/// `v` to four decimals; empty for NaN (an intention ruled out before all
/// its cells were played has no expected rewards).
fn f(v: f64) -> String {
    if v.is_nan() {
        String::new()
    } else {
        format!("{v:.4}")
    }
}

impl DecisionRow {
    /// The rows of one replan: one per intention, plus a fallback row if it was chosen.
    pub fn rows_of(p: &PlannerParams, r: &Replan) -> Vec<DecisionRow> {
        let mut head = DecisionRow {
            time_s: format!("{:.1}", r.time_s),
            gaps: r.tree.as_ref().map_or(0, |(g, _)| g.len()),
            ..DecisionRow::default()
        };
        if let Some((gaps, tree)) = &r.tree {
            let g = &gaps[tree.target];
            head.target_follower = vehicle_id(g.follower);
            head.target_leader = vehicle_id(g.leader);
            head.target_length_m = f(g.length_m);
            head.target_offset_m = f(g.centre_s_m - r.ego_s_m);
            head.target_p = f(tree.p_root[tree.target]);
            head.target_value = f(tree.values[tree.target]);
        }
        if let Some((agent, belief, probs)) = r.agent {
            head.agent = vehicle_id(agent);
            head.agent_belief = f(belief);
            head.p_maintain = f(probs[0]);
            head.p_yield = f(probs[1]);
        }
        if let Some(types) = r.agent_types {
            head.p_yield_if_first = f(r.agent.map_or(f64::NAN, |a| a.2[2]));
            head.agent_types = types.map(f).join(":");
        }
        let name = |c: Controller| match c {
            Controller::Intention(i) => p.intentions[i].name.clone(),
            Controller::Fallback => "fallback".to_string(),
        };
        let yes = |b: bool| if b { "yes" } else { "no" }.to_string();
        let safe = |e: &IntentionEval, t: AgentIntention| {
            e.cells
                .iter()
                .find(|c| c.response == t)
                .map_or(String::new(), |c| yes(c.safe))
        };
        let binding = |chosen: bool| match r.binding {
            Some(b) if chosen => b.name().to_string(),
            _ => String::new(),
        };
        let mut rows: Vec<DecisionRow> = match &r.game {
            Some(game) => game
                .evals
                .iter()
                .map(|e| DecisionRow {
                    intention: name(e.controller),
                    admissible: yes(e.admissible),
                    safe_if_maintain: safe(e, AgentIntention::Maintain),
                    safe_if_yield: safe(e, AgentIntention::Yield),
                    safe_if_yield_if_first: safe(e, AgentIntention::YieldIfFirst),
                    risk: f(e.expected[0]),
                    success: f(e.expected[1]),
                    comfort: f(e.expected[2]),
                    l1: f(e.l1),
                    frontier: yes(e.on_frontier),
                    chosen: yes(e.controller == r.chosen),
                    binding_limit: binding(e.controller == r.chosen),
                    ..head.clone()
                })
                .collect(),
            None => Vec::new(),
        };
        if !matches!(r.game.as_ref().map(|g| g.chosen), Some(Controller::Intention(_))) {
            rows.push(DecisionRow {
                intention: name(r.chosen),
                chosen: "yes".into(),
                binding_limit: binding(true),
                ..head
            });
        }
        rows
    }
}
