//! Where the planner's decisions go: every [`Replan`] is handed, typed, to a
//! [`DecisionSink`]; `report::decisions` turns them into CSV rows.

use super::params::PlannerParams;
use super::Replan;

/// Receives every replan; `()` drops them.
pub trait DecisionSink {
    /// One replan, made with `params` (the intentions' names are there).
    fn record(&mut self, params: &PlannerParams, replan: &Replan);
}

impl DecisionSink for () {
    fn record(&mut self, _: &PlannerParams, _: &Replan) {}
}

/// Collects the replans in memory.
impl DecisionSink for Vec<Replan> {
    fn record(&mut self, _: &PlannerParams, replan: &Replan) {
        self.push(replan.clone());
    }
}
