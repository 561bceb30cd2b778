//! The paper's criterion and its cost-ordered variant.

use super::formula::Formula;
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Choice, Strategy, Ties};

/// `paper`: the paper's criterion: the most probable candidate (Eq. 1), then
/// its most probable undecided feature and sub-feature (Eq. 2), ties broken
/// by the engine's [`super::TieBreak`].
///
/// Its candidate key is P(c), so the engine takes the best candidate from
/// its incremental index.
#[derive(Clone, Copy, Debug, Default)]
pub struct Probability;

impl Strategy for Probability {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        match choice {
            Choice::Candidate(c) => c.probability(),
            Choice::Feature { feature, .. } | Choice::SubFeature { feature, .. } => {
                feature.probability()
            }
        }
    }

    fn name(&self) -> &str {
        "paper"
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        Some(candidate.probability())
    }
}

/// `paper-ordered` (use as [`super::Steer`]`::new(PaperOrdered)`): the
/// paper's candidate choice (highest P(c), ties by [`Ties`]); inside the
/// candidate, the first leaf of its depth-first order on the residual
/// formula: AND children in ascending C/(1 − P), OR children in ascending
/// C/P ([`super::ratio_key`]; ties: first declared), complex children
/// reduced to mega-tests ([`Formula::mega_test`]), leaf costs
/// c_f = travel from the robot to the leaf's site (0 if either is unknown)
/// + declared cost. Candidate key: P(c).
#[derive(Clone, Copy, Debug, Default)]
pub struct PaperOrdered;

impl LeafChoice for PaperOrdered {
    fn name(&self) -> &str {
        "paper-ordered"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let scores: Vec<f64> = formula.candidates().iter().map(|c| c.p).collect();
        let pick = ties.best(&scores);
        let root = formula.candidates()[pick.index].root;
        let mega = formula.mega_test(root, &|l| formula.step_cost(l));
        let leaf = formula.leaf(mega.first).map(|l| l.handle);
        LeafPick {
            leaf: leaf.expect("a mega-test starts with a leaf"),
            score: pick.score,
            tied: pick.tied,
        }
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        Some(candidate.probability())
    }
}
