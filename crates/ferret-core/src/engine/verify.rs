//! Answer-level acceptance under [`crate::CheckMode::Bayes`]: a satisfied
//! tree is the answer only when P(complete match) reaches
//! [`crate::EngineConfig::accept_answer`]; otherwise the engine reads the
//! leaf the answer most depends on again.

use super::Engine;
use super::pending::{Pending, Target};
use crate::config::CheckMode;
use crate::decision::Decision;
use crate::tree::NodeKind;
use crate::truth::Truth;

impl Engine {
    /// Whether candidate `c`, whose tree is satisfied, is the answer at
    /// once: always under [`CheckMode::Perfect`] (the paper), and under
    /// Bayes when its P(complete match) reaches `accept_answer`.
    pub(super) fn answers_at_once(&self, c: u32) -> bool {
        self.config.check_mode == CheckMode::Perfect
            || self.confidence(c) >= self.config.accept_answer
    }

    /// P(complete match) of candidate `c`, every leaf at its posterior.
    pub(super) fn confidence(&self, c: u32) -> f64 {
        match self.config.check_mode {
            CheckMode::Perfect => 1.0,
            CheckMode::Bayes => self.candidates[c as usize]
                .tree
                .match_probability(&self.domain, &self.belief),
        }
    }

    /// The satisfied candidates not yet the answer, best P(match) first:
    /// the first one sure enough becomes the answer; otherwise the weakest
    /// leaf of the best one is read again (the pending check returned), or,
    /// when none of its leaves can be read again, it is the answer at the
    /// confidence it has, the trace saying so. `None`: nothing satisfied.
    ///
    /// Bounded: each verification is a check of a leaf with readings or
    /// tries left, and each check uses one of them up.
    pub(super) fn verify(&mut self) -> Option<Decision> {
        self.satisfied
            .retain(|&c| self.candidates[c as usize].tree.root().truth == Truth::True);
        let best = self
            .satisfied
            .iter()
            .map(|&c| (c, self.confidence(c)))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))?;
        let (c, confidence) = best;
        let object = self.candidates[c as usize].object;
        if confidence >= self.config.accept_answer {
            self.satisfied.clear();
            self.found = Some(object);
            return Some(self.found_decision(object));
        }
        let tree = &self.candidates[c as usize].tree;
        let Some(leaf) = tree.weakest_holding(&self.domain, &self.config, &self.belief) else {
            self.satisfied.clear();
            self.found = Some(object);
            self.found_note = Some(format!(
                "P(complete match) = {confidence:.4} < accept_answer {}, but no leaf of the answer can be read again: the answer at that confidence",
                self.config.accept_answer
            ));
            return Some(self.found_decision(object));
        };
        let NodeKind::Leaf { fact, .. } = tree.nodes[leaf as usize].kind else {
            return None;
        };
        // The path from the query feature down to the leaf.
        let mut path = Vec::new();
        let mut n = leaf;
        while n != 0 {
            path.push(tree.nodes[n as usize].label.clone());
            n = tree.nodes[n as usize].parent;
        }
        path.reverse();
        let feature = path.first().cloned().unwrap_or_default();
        let label = tree.nodes[leaf as usize].label.clone();
        let cand = &mut self.candidates[c as usize];
        let evaluations = cand
            .tree
            .reopen(&[leaf], true, &self.domain, &self.config, &self.belief);
        cand.evaluations += evaluations;
        self.evaluations += evaluations;
        self.retally(c);
        self.index.touch(c);
        let id = self.belief.objects[object as usize].id.clone();
        let check = self.instantiate(fact, &id, &feature, path);
        self.decisions += 1;
        let reason = format!(
            "verify the answer: {id} is satisfied but P(complete match) = {confidence:.4} < accept_answer {}: read {label} again, the least certain leaf it rests on",
            self.config.accept_answer
        );
        let decision = Decision::Check(check);
        self.trace_decision(&decision, reason);
        self.pending = Some(Pending {
            decision: decision.clone(),
            target: Target::Leaf {
                candidate: c,
                node: leaf,
                fact,
            },
        });
        Some(decision)
    }
}
