//! The candidates: objects partially matching the query, each with its
//! tree, and what the engine reports of them.

use crate::belief::BeliefState;
use crate::config::{CheckMode, EngineConfig};
use crate::tree::Tree;
use crate::truth::Truth;

/// A candidate: an object partially matching the query, with its tree.
pub(super) struct Candidate {
    pub object: u32,
    pub tree: Tree,
    pub evaluations: u64,
    /// Its match odds P/(1-P), as last added into [`crate::Engine::odds`].
    pub odds: f64,
    /// P(c) when it became a candidate.
    pub p_initial: f64,
}

/// A candidate's state, as [`crate::Engine::candidates`] reports it: borrowed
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

impl Candidate {
    /// Soft elimination (under [`CheckMode::Bayes`], for candidates read by an
    /// imperfect sensor; the paper explores only when no candidate is
    /// left): while an unvisited sector remains, a candidate waits when its
    /// readings made it unlikely (P(c) below
    /// [`EngineConfig::explore_below`]), or when every open check has been
    /// read at least once and it became less likely than when it was
    /// perceived, so that the robot explores before looking again at what
    /// it has already seen.
    pub(super) fn set_aside(
        &self,
        belief: &BeliefState,
        config: &EngineConfig,
        unvisited: bool,
    ) -> bool {
        let c = self;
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
}
