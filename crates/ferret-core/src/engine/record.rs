//! Trace assembly: the [`TraceEvent`]s of decisions and checks, built from
//! the engine's state when tracing is on.

use ferret_lang::model::TargetModel;

use super::Engine;
use super::candidate::Candidate;
use crate::decision::{ActionId, Decision};
use crate::trace::{CandidateRecord, DecisionRecord, FeatureRecord, TraceEvent};
use crate::tree::{NO_PARENT, NodeKind};

impl Engine {
    /// Traces the report of a check of leaf `node` (fact `fact`) of
    /// `candidate`: its result, posterior and what it folded into.
    pub(super) fn trace_checked(&mut self, action: ActionId, candidate: u32, node: u32, fact: u32) {
        if !self.config.record_trace {
            return;
        }
        let c = &self.candidates[candidate as usize];
        let result = c.tree.nodes[node as usize].truth;
        let mut folded = Vec::new();
        let mut n = c.tree.nodes[node as usize].parent;
        while n != NO_PARENT && n != 0 {
            let nd = &c.tree.nodes[n as usize];
            folded.push(FeatureRecord {
                feature: nd.label.clone(),
                truth: nd.truth,
                p: nd.p,
            });
            n = nd.parent;
        }
        let posterior = match c.tree.nodes[node as usize].kind {
            NodeKind::Leaf { wanted, .. } => self.belief.posterior(&self.domain, fact, wanted),
            NodeKind::Junction(..) => c.tree.nodes[node as usize].p,
        };
        let event = TraceEvent::Checked {
            step: self.decisions,
            action: action.0,
            observation: self.observations,
            candidate: self.belief.objects[c.object as usize].id.clone(),
            leaf: c.tree.nodes[node as usize].label.clone(),
            result,
            posterior,
            readings: self.belief.readings(fact) as u32,
            folded,
            p: self.target_probability(c),
            truth: c.tree.root().truth,
        };
        self.trace.push(event);
    }

    pub(super) fn trace_decision(&mut self, decision: &Decision, reason: String) {
        if self.config.record_trace {
            let event = TraceEvent::Decided {
                step: self.decisions,
                observation: self.observations,
                candidates: self.candidate_records(),
                decision: DecisionRecord::from(decision),
                reason,
            };
            self.trace.push(event);
        }
    }

    /// The candidates a `Decided` event lists (see its docs), unmarking
    /// them.
    fn candidate_records(&mut self) -> Vec<CandidateRecord> {
        let odds_moved = self.target == TargetModel::Unique && self.changed.odds != self.odds;
        self.changed.odds = self.odds;
        if self.config.trace_all_candidates || odds_moved {
            self.changed.candidates.clear();
            return self
                .candidates
                .iter()
                .map(|c| self.candidate_record(c))
                .collect();
        }
        let mut changed = self.changed.candidates.take();
        changed.sort_unstable();
        changed
            .into_iter()
            .map(|c| self.candidate_record(&self.candidates[c as usize]))
            .collect()
    }

    pub(super) fn candidate_record(&self, c: &Candidate) -> CandidateRecord {
        CandidateRecord {
            object: self.belief.objects[c.object as usize].id.clone(),
            p: self.target_probability(c),
            truth: c.tree.root().truth,
            checkable: c.tree.root().open > 0,
        }
    }
}
