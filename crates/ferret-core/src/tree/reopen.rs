//! Taking a leaf up again under noisy checks: the leaves a rejected
//! candidate could be brought back by, the leaves an answer rests on, and
//! re-opening them (issue 10, recovery and answer-level acceptance).

use ferret_lang::Domain;
use ferret_lang::model::Junction;

use super::{NodeKind, Tree};
use crate::belief::BeliefState;
use crate::config::EngineConfig;
use crate::truth::Truth;

impl Tree {
    /// Whether leaf `n` may be read again: its readings are imperfect (a
    /// perfect one stays decisive), they left some doubt (0 < P < 1) and
    /// its fact still has readings and tries left.
    pub fn readable_again(
        &self,
        n: u32,
        domain: &Domain,
        config: &EngineConfig,
        belief: &BeliefState,
    ) -> bool {
        let NodeKind::Leaf { fact, wanted } = self.nodes[n as usize].kind else {
            return false;
        };
        let f = &belief.facts[fact as usize];
        let soft = f.evidence.as_ref().is_some_and(|e| e.soft);
        let q = belief.posterior(domain, fact, wanted);
        soft && q > 0.0
            && q < 1.0
            && f.tries < config.max_undecided
            && belief.readings(fact) < config.max_readings as usize
    }

    /// The rejected (0) leaves that may be read again.
    pub fn rejected_readable(
        &self,
        domain: &Domain,
        config: &EngineConfig,
        belief: &BeliefState,
    ) -> Vec<u32> {
        (0..self.nodes.len() as u32)
            .filter(|&n| self.nodes[n as usize].truth == Truth::False)
            .filter(|&n| self.readable_again(n, domain, config, belief))
            .collect()
    }

    /// Whether some leaf was rejected by imperfect readings that left a
    /// doubt (budget or not): the candidate is not eliminated for certain.
    pub fn rejected_softly(&self, domain: &Domain, belief: &BeliefState) -> bool {
        let unlimited = EngineConfig {
            max_readings: u32::MAX,
            max_undecided: u32::MAX,
            ..EngineConfig::default()
        };
        (0..self.nodes.len() as u32).any(|n| {
            self.nodes[n as usize].truth == Truth::False
                && self.readable_again(n, domain, &unlimited, belief)
        })
    }

    /// The leaves a satisfied tree rests on: under an `and` every child,
    /// under an `or` the children that hold.
    pub fn holding_leaves(&self) -> Vec<u32> {
        let mut out = Vec::new();
        let mut stack = vec![0u32];
        while let Some(n) = stack.pop() {
            match &self.nodes[n as usize].kind {
                NodeKind::Leaf { .. } => out.push(n),
                NodeKind::Junction(j, children) => stack.extend(children.iter().filter(|&&k| {
                    *j == Junction::And || self.nodes[k as usize].truth == Truth::True
                })),
            }
        }
        out.sort_unstable();
        out
    }

    /// The leaf to read again before answering: the least certain of those
    /// the answer rests on that may be read again (fewer readings first on
    /// a tie); `None` when none may be. The least certain rather than the
    /// one whose doubt costs P(match) most: that one is the shape read in
    /// passing rather than a mark seen once in an `or` (docs/noise.md,
    /// "Which leaf to verify"), and verifying the shape alone let imagined
    /// marks through (0.7 % wrong answers on `gen-noise` against 0).
    pub fn weakest_holding(
        &self,
        domain: &Domain,
        config: &EngineConfig,
        belief: &BeliefState,
    ) -> Option<u32> {
        let mut best: Option<(f64, usize, u32)> = None;
        for n in self.holding_leaves() {
            if !self.readable_again(n, domain, config, belief) {
                continue;
            }
            let NodeKind::Leaf { fact, wanted } = self.nodes[n as usize].kind else {
                continue;
            };
            let q = belief.posterior(domain, fact, wanted);
            let readings = belief.readings(fact);
            let better = best.is_none_or(|(p, r, _)| q < p || (q == p && readings < r));
            if better {
                best = Some((q, readings, n));
            }
        }
        best.map(|(_, _, n)| n)
    }

    /// Re-opens `leaves` (see [`super::Node::reopened`]), or closes them
    /// again when `open` is false (a recovery they were of no use to), and
    /// re-evaluates them and their ancestors; returns the node evaluations.
    pub fn reopen(
        &mut self,
        leaves: &[u32],
        open: bool,
        domain: &Domain,
        config: &EngineConfig,
        belief: &BeliefState,
    ) -> u64 {
        let mut evaluations = 0;
        for &n in leaves {
            if let NodeKind::Leaf { fact, .. } = self.nodes[n as usize].kind {
                self.nodes[n as usize].reopened = open.then(|| belief.readings(fact));
                evaluations += self.propagate(domain, config, belief, n);
            }
        }
        evaluations
    }
}
