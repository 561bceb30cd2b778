//! The [`Strategy`] trait: a selection criterion, what it scores
//! ([`Choice`]) and how it may end the search ([`Stop`]).

use super::bound::TravelBound;
use super::ties::{Pick, Ties, best_fresh};
use super::view::{CandidateView, Context, FeatureView};

/// One option to score.
#[derive(Clone, Copy)]
pub enum Choice<'v, 'a> {
    /// A candidate, in the choice of the best candidate.
    Candidate(&'v CandidateView<'a>),
    /// One of the candidate's undecided query features.
    Feature {
        /// The candidate chosen.
        candidate: &'v CandidateView<'a>,
        /// The feature to score.
        feature: &'v FeatureView<'a>,
    },
    /// One sub-feature of a complex feature.
    SubFeature {
        /// The candidate chosen.
        candidate: &'v CandidateView<'a>,
        /// The complex feature being checked.
        parent: &'v FeatureView<'a>,
        /// The sub-feature to score.
        feature: &'v FeatureView<'a>,
    },
}

/// How a strategy ends a search without a verified match.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Answer the candidate at this index of the `candidates` slice given
    /// to [`Strategy::stop`], unverified ([`crate::Decision::Accepted`]).
    Accept(usize),
    /// End the search without an answer ([`crate::FailedKind::GaveUp`]).
    GiveUp,
}

/// A selection criterion. Only [`Strategy::score`] is required.
///
/// `Send`, so that an engine holding one can move between
/// threads (a service, a Python binding).
pub trait Strategy: Send {
    /// Scores one option; the higher the better.
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64;

    /// A short name for traces and reports.
    fn name(&self) -> &str {
        "custom"
    }

    /// Chooses among the candidates that can still be checked (never empty).
    fn best_candidate(&mut self, candidates: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        let scores: Vec<f64> = candidates
            .iter()
            .map(|c| self.score(&Choice::Candidate(c)))
            .collect();
        ties.best(&scores)
    }

    /// Chooses among a candidate's undecided, checkable query features (never empty).
    fn best_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        features: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let scores: Vec<f64> = features
            .iter()
            .map(|feature| self.score(&Choice::Feature { candidate, feature }))
            .collect();
        best_fresh(&scores, features, ties)
    }

    /// Chooses among the undecided, checkable sub-features of a complex feature (never empty).
    fn best_sub_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        parent: &FeatureView<'_>,
        subs: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let scores: Vec<f64> = subs
            .iter()
            .map(|feature| {
                self.score(&Choice::SubFeature {
                    candidate,
                    parent,
                    feature,
                })
            })
            .collect();
        best_fresh(&scores, subs, ties)
    }

    /// Whether to end the search now, before choosing a check: accept one
    /// of the checkable `candidates` unverified, or give up. Default: never.
    ///
    /// Consulted at every decision on the scan path, i.e. when at least one
    /// checkable candidate has no [`Strategy::candidate_key`]; a strategy
    /// that stops should give no keys.
    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        let _ = (candidates, ctx);
        None
    }

    /// The candidate's key for the engine's incremental index, or `None`
    /// (the default) to have every decision scan all candidates.
    ///
    /// **Contract.** The key must equal the score the strategy's
    /// [`Strategy::best_candidate`] would compare for this candidate (the
    /// higher the better, ties as in [`Ties::best`], among candidates in
    /// perception order), and may depend only on the candidate's own tree
    /// (truth values, probabilities, declared costs), on whether the robot's
    /// position is known and on which of its leaves have a site, never on
    /// the robot's position itself or on other candidates. The engine
    /// recomputes a candidate's key when a percept or report changes its
    /// tree, and every key when the robot's position first becomes known or
    /// an object gets its first position. When every checkable candidate
    /// has a key, the engine takes the best one from its index and calls
    /// neither [`Strategy::best_candidate`] nor [`Strategy::stop`]; the
    /// feature choices are made as usual.
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        let _ = candidate;
        None
    }

    /// For a candidate without a key because its score depends on the
    /// robot's position (travel): an upper bound on that score wherever
    /// the robot stands, or `None` (the default) to have every decision
    /// scan all candidates.
    ///
    /// **Contract.** For every robot position, the score
    /// [`Strategy::best_candidate`] compares for this candidate is at most
    /// [`TravelBound::upper`]; the choice depends only on each candidate's
    /// own score (the best, ties as in [`Ties::best`] among candidates in
    /// perception order); and the bound depends only on what a key may
    /// depend on (never on the robot's position). When every checkable
    /// candidate has a key or a bound, the engine gives
    /// [`Strategy::best_candidate`] only the candidates whose bound reaches
    /// the best score found (which include every candidate tied for the
    /// best), possibly after asking it once on fewer of them with ties
    /// broken by order, and does not call [`Strategy::stop`].
    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        let _ = candidate;
        None
    }

    /// From how many checkable candidates on the engine uses the bounds of
    /// [`Strategy::candidate_bound`]; below, every decision scans all the
    /// candidates. Default 0: whenever every candidate has a key or a
    /// bound. A strategy whose choice weighs several candidates together
    /// (a lookahead) breaks the bounds' contract; it may still give bounds
    /// for its rule at scale, here from this many candidates, and decide
    /// by that rule when [`Context::bounded`] says so.
    fn bound_from(&self) -> usize {
        0
    }

    /// Up to how many checkable candidates the engine scans them all even
    /// when every one has a key ([`Strategy::candidate_key`]), rather than
    /// taking the best from its index. Default 0: the index whenever it is
    /// complete. A strategy that weighs every candidate together when few
    /// are left (`lookahead`'s exact tail, with fixed costs too) scans up
    /// to there; above, its choice must be the keys' (the index hands it
    /// one candidate).
    fn scan_up_to(&self) -> usize {
        0
    }
}

impl<S: Strategy + ?Sized> Strategy for Box<S> {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        (**self).score(choice)
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn best_candidate(&mut self, candidates: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        (**self).best_candidate(candidates, ties)
    }
    fn best_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        features: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        (**self).best_feature(candidate, features, ties)
    }
    fn best_sub_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        parent: &FeatureView<'_>,
        subs: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        (**self).best_sub_feature(candidate, parent, subs, ties)
    }
    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        (**self).stop(candidates, ctx)
    }
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        (**self).candidate_key(candidate)
    }
    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        (**self).candidate_bound(candidate)
    }
    fn bound_from(&self) -> usize {
        (**self).bound_from()
    }
    fn scan_up_to(&self) -> usize {
        (**self).scan_up_to()
    }
}
