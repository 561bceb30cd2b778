//! The candidates: objects partially matching the query, each with its
//! tree, and what the engine reports of them.

use ferret_lang::model::TargetModel;

use super::Engine;
use crate::belief::BeliefState;
use crate::config::{CheckMode, EngineConfig};
use crate::odds::{OddsTally, match_odds};
use crate::tree::Tree;
use crate::truth::Truth;

/// A candidate: an object partially matching the query, with its tree.
pub(super) struct Candidate {
    pub object: u32,
    pub tree: Tree,
    pub evaluations: u64,
    /// Its match odds P/(1-P), as last added into [`Engine::odds`].
    pub odds: f64,
    /// P(c) when it became a candidate.
    pub p_initial: f64,
}

/// A candidate's state, as [`Engine::candidates`] reports it: borrowed
/// from the engine, so that listing the candidates allocates nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CandidateSummary<'a> {
    /// The object's id.
    pub object: &'a str,
    /// The probability that this candidate is the object sought, as the
    /// strategies see it ([`crate::strategy::CandidateView::target_probability`]):
    /// P(c), Eq. (1), for independent candidates; for a unique target its
    /// share of all candidates' match odds (Blackwell's renormalisation),
    /// so that the shares sum to 1.
    pub target_share: f64,
    /// Eq. (1) alone, P(c matches), whatever the target model.
    pub p_match: f64,
    /// u while a candidate; 1 matched; 0 eliminated.
    pub truth: Truth,
    /// Whether any undecided feature can still be checked.
    pub checkable: bool,
    /// Node evaluations spent on this candidate so far.
    pub evaluations: u64,
}

impl Engine {
    /// Every object that became a candidate, in perception order, with its
    /// current state (eliminated and matched ones included), borrowed.
    pub fn candidates(&self) -> impl ExactSizeIterator<Item = CandidateSummary<'_>> + '_ {
        self.candidates.iter().map(|c| CandidateSummary {
            object: &self.belief.objects[c.object as usize].id,
            target_share: self.target_probability(c),
            p_match: c.tree.root().p,
            truth: c.tree.root().truth,
            checkable: c.tree.root().open > 0,
            evaluations: c.evaluations,
        })
    }

    /// P(c) in the search's target model (see [`CandidateSummary::target_share`]).
    pub(super) fn target_probability(&self, c: &Candidate) -> f64 {
        match self.target {
            TargetModel::Independent => c.tree.root().p,
            TargetModel::Unique => self.odds.share(c.odds),
        }
    }

    /// Re-adds candidate `c`'s match odds into the unique-target sum after
    /// its tree changed.
    pub(super) fn retally(&mut self, c: u32) {
        let cand = &mut self.candidates[c as usize];
        let root = cand.tree.root();
        let (old, odds) = (cand.odds, match_odds(root.p, root.truth));
        cand.odds = odds;
        if self.config.record_trace {
            self.changed.candidates.mark(c);
        }
        self.odds.add(old, -1.0);
        self.odds.add(odds, 1.0);
        // Taking a term much larger than what remains out of a running sum
        // loses the remainder's precision: add the remainder up again.
        if old.is_finite() && old > 1e4 * self.odds.sum.abs() {
            self.odds.sum = self
                .candidates
                .iter()
                .map(|c| c.odds)
                .filter(|o| o.is_finite())
                .sum();
        }
    }

    /// Soft elimination (under [`CheckMode::Bayes`], for candidates read by an
    /// imperfect sensor; the paper explores only when no candidate is
    /// left): while an unvisited sector remains, a candidate waits when its
    /// readings made it unlikely (P(c) below
    /// [`EngineConfig::explore_below`]), or when every open check has been
    /// read at least once and it became less likely than when it was
    /// perceived, so that the robot explores before looking again at what
    /// it has already seen.
    pub(super) fn set_aside(
        belief: &BeliefState,
        config: &EngineConfig,
        unvisited: bool,
        c: &Candidate,
    ) -> bool {
        if config.check_mode == CheckMode::Perfect || !unvisited {
            return false;
        }
        // Only imperfect readings set a candidate aside: a perfect one
        // decides its leaf, and the paper goes on with the candidate.
        let root = c.tree.root();
        c.tree.has_soft_reading(belief)
            && (root.p < config.explore_below
                || (root.p < c.p_initial && c.tree.all_open_leaves_read(belief)))
    }

    /// The unique-target sum, or `None` for independent candidates.
    pub(crate) fn unique_odds(&self) -> Option<OddsTally> {
        (self.target == TargetModel::Unique).then_some(self.odds)
    }
}
