//! Steering the engine's three choices to one leaf chosen globally.
//!
//! The engine asks a [`Strategy`] three questions per decision: which
//! candidate, which of its query features, which sub-feature (down to a
//! simple one). A criterion that instead picks *one leaf of the whole
//! residual formula* (a [`LeafChoice`]: `ratio`, `infogain`, `utility`, the
//! exact `planner` and `rollout` of `ferret-eval`) is wrapped in [`Steer`],
//! whose answers are the options containing that leaf:
//!
//! 1. `best_candidate` builds the [`Formula`] of the candidates, calls
//!    [`LeafChoice::choose_leaf`] once, remembers the leaf for this
//!    decision ([`super::Context::decision`]) and returns its candidate;
//! 2. `best_feature` and `best_sub_feature` return the option that
//!    [contains](super::FeatureView::contains) the remembered leaf.
//!
//! When the engine chose the candidate from its index (the rule gave
//! [`LeafChoice::candidate_key`]s), `best_candidate` was not called: the
//! first `best_feature` of the decision asks `choose_leaf` on the formula of
//! that candidate alone. A rule with keys must therefore pick, on a
//! one-candidate formula, the leaf it would pick on the whole formula in
//! that candidate. (A rule that gave that very pick with the candidate's
//! key in this decision, [`LeafChoice::candidate_key_with_pick`], is not
//! asked again.) A leaf that is not in the candidate (a rule's bug) falls
//! back to the first option.
//!
//! ```
//! use ferret_core::strategy::{Formula, LeafChoice, LeafPick, Steer, Ties};
//!
//! /// Always the most expensive check (a toy).
//! struct Dearest;
//!
//! impl LeafChoice for Dearest {
//!     fn name(&self) -> &str { "dearest" }
//!     fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
//!         let leaves: Vec<_> = formula.leaves().collect();
//!         let scores: Vec<f64> = leaves.iter().map(|(_, l)| formula.step_cost(l)).collect();
//!         let pick = ties.best(&scores);
//!         LeafPick { leaf: leaves[pick.index].1.handle, score: pick.score, tied: pick.tied }
//!     }
//! }
//! let strategy = Steer::new(Dearest); // an `impl Strategy`
//! # let _ = strategy;
//! ```

use super::bound::TravelBound;
use super::formula::Formula;
use super::view::LeafHandle;
use super::{CandidateView, Choice, Context, FeatureView, Pick, Stop, Strategy, Ties};

/// The leaf a [`LeafChoice`] chose, with its score and how many leaves tied
/// (both only for the trace's explanation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafPick {
    /// The leaf to check next.
    pub leaf: LeafHandle,
    /// Its score, as the rule sees it.
    pub score: f64,
    /// How many options tied for it (1: no tie).
    pub tied: usize,
}

impl LeafPick {
    /// `leaf`, with score 0 and no tie.
    pub fn new(leaf: LeafHandle) -> LeafPick {
        LeafPick {
            leaf,
            score: 0.0,
            tied: 1,
        }
    }
}

/// A criterion that chooses one leaf of the residual formula; wrap it in
/// [`Steer`] to use it as a [`Strategy`].
pub trait LeafChoice: Send {
    /// A short name for traces and reports.
    fn name(&self) -> &str;

    /// The leaf to check next, among `formula`'s leaves (never empty: every
    /// candidate in it is checkable). Break ties with `ties` to honour the
    /// engine's [`super::TieBreak`].
    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick;

    /// See [`Strategy::candidate_key`] (same contract); default `None`.
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        let _ = candidate;
        None
    }
    /// [`LeafChoice::candidate_key`] with, when the rule has it at no extra
    /// cost, the pick [`LeafChoice::choose_leaf`] makes on the formula of
    /// `candidate` alone ([`Steer`] keeps it for the decision, so that the
    /// candidate the index then chooses is not reduced twice). The pick
    /// must be exactly `choose_leaf`'s there, and `choose_leaf` must not
    /// draw from its [`Ties`] on one candidate: it is not called, so the
    /// engine's generator must come out the same. Default: the key, no
    /// pick.
    fn candidate_key_with_pick(
        &mut self,
        candidate: &CandidateView<'_>,
    ) -> (Option<f64>, Option<LeafPick>) {
        (self.candidate_key(candidate), None)
    }

    /// See [`Strategy::candidate_bound`] (same contract, for the score of
    /// the candidate whose leaf the rule picks); default `None`.
    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        let _ = candidate;
        None
    }

    /// See [`Strategy::bound_from`]; default 0.
    fn bound_from(&self) -> usize {
        0
    }

    /// See [`Strategy::scan_up_to`]; default 0.
    fn scan_up_to(&self) -> usize {
        0
    }

    /// See [`Strategy::stop`]; default: never stop.
    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        let _ = (candidates, ctx);
        None
    }
}

/// Drives the engine's three choices to the leaf a [`LeafChoice`] picks;
/// see the module docs.
#[derive(Clone, Debug, Default)]
pub struct Steer<L> {
    rule: L,
    /// The decision number and the leaf chosen for it: by `best_candidate`,
    /// or the pick that came with the key of the candidate last keyed
    /// ([`LeafChoice::candidate_key_with_pick`]). Why the decision number
    /// suffices: the engine keys and then chooses within one choice of a
    /// check, changing no tree in between, and counts a decision before
    /// each new choice (recovery, which chooses again under the same
    /// number, keys its reopened candidate again first, which replaces or
    /// clears the entry).
    chosen: Option<(u32, LeafPick)>,
}

impl<L: LeafChoice> Steer<L> {
    /// Wraps `rule`.
    pub fn new(rule: L) -> Steer<L> {
        Steer { rule, chosen: None }
    }

    /// The wrapped rule.
    pub fn rule(&self) -> &L {
        &self.rule
    }

    /// The wrapped rule, mutably.
    pub fn rule_mut(&mut self) -> &mut L {
        &mut self.rule
    }

    /// The leaf chosen for this decision inside `candidate`, choosing it on
    /// the candidate's own formula if none was.
    fn leaf_in(&mut self, candidate: &CandidateView<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let decision = candidate.ctx.decision;
        match self.chosen {
            Some((d, pick)) if d == decision && pick.leaf.candidate == candidate.index => pick,
            _ => {
                let formula = Formula::from_candidates(std::slice::from_ref(candidate));
                let pick = self.rule.choose_leaf(&formula, ties);
                self.chosen = Some((decision, pick));
                pick
            }
        }
    }
}

/// The option containing `pick`'s leaf (the first one if none does).
fn containing(options: &[FeatureView<'_>], pick: LeafPick) -> Pick {
    let index = options
        .iter()
        .position(|f| f.contains(pick.leaf))
        .unwrap_or(0);
    Pick {
        index,
        score: pick.score,
        tied: pick.tied,
    }
}

impl<L: LeafChoice> Strategy for Steer<L> {
    /// Unused: the three choices are overridden.
    fn score(&mut self, _: &Choice<'_, '_>) -> f64 {
        0.0
    }

    fn name(&self) -> &str {
        self.rule.name()
    }

    fn best_candidate(&mut self, candidates: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        let formula = Formula::from_candidates(candidates);
        let pick = self.rule.choose_leaf(&formula, ties);
        let decision = candidates.first().map_or(0, |c| c.ctx.decision);
        self.chosen = Some((decision, pick));
        let index = candidates
            .iter()
            .position(|c| c.index == pick.leaf.candidate)
            .unwrap_or(0);
        Pick {
            index,
            score: pick.score,
            tied: pick.tied,
        }
    }

    fn best_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        features: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let pick = self.leaf_in(candidate, ties);
        containing(features, pick)
    }

    fn best_sub_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        _parent: &FeatureView<'_>,
        subs: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let pick = self.leaf_in(candidate, ties);
        containing(subs, pick)
    }

    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        self.rule.stop(candidates, ctx)
    }

    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        self.rule.candidate_bound(candidate)
    }
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        let (key, pick) = self.rule.candidate_key_with_pick(candidate);
        match pick {
            Some(pick) => self.chosen = Some((candidate.ctx.decision, pick)),
            // Keyed again without a pick: an earlier one may be stale.
            None if self
                .chosen
                .is_some_and(|(_, p)| p.leaf.candidate == candidate.index) =>
            {
                self.chosen = None;
            }
            None => {}
        }
        key
    }
    fn bound_from(&self) -> usize {
        self.rule.bound_from()
    }
    fn scan_up_to(&self) -> usize {
        self.rule.scan_up_to()
    }
}
