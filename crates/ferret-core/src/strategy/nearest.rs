//! `nearest`: the cheapest next check, travel included.

use super::formula::Formula;
use super::ratio::fixed_costs;
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Choice, Strategy, Ties, TravelBound};

/// `nearest`: the check that is cheapest to make next: the open leaf
/// minimising c_f = Euclidean travel from the robot to its site (0 when
/// either is unknown) + the declared cost of its observation action.
///
/// Each option (candidate, feature, sub-feature) scores −(its cheapest open
/// leaf's c_f), so the three default choices descend to that leaf; ties are
/// broken by [`Ties`] at each level (first perceived / declared under
/// [`super::TieBreak::First`]). Candidate key: the same score when the
/// candidate's costs are fixed (robot unknown, or no site); otherwise a
/// [`TravelBound`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Nearest;

impl Strategy for Nearest {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        let feature = match choice {
            Choice::Candidate(c) => c.root(),
            Choice::Feature { feature, .. } | Choice::SubFeature { feature, .. } => **feature,
        };
        -feature.step_cost()
    }

    fn name(&self) -> &str {
        "nearest"
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        fixed_costs(candidate).then(|| -candidate.root().step_cost())
    }

    /// With travel: −(the cheapest declared cost + the least travel to any
    /// open leaf), which the score is at most.
    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        let leaves = candidate.root().open_leaves();
        Some(TravelBound::around(
            candidate.root().cost(),
            1.0,
            candidate.at(),
            leaves.iter().map(|l| l.site()),
        ))
    }
}

impl LeafChoice for Nearest {
    fn name(&self) -> &str {
        "nearest"
    }

    /// The leaf with the least c_f, ties by [`Ties::best`] in declaration order.
    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let leaves: Vec<_> = formula.leaves().map(|(_, l)| l).collect();
        let scores: Vec<f64> = leaves.iter().map(|l| -formula.step_cost(l)).collect();
        let pick = ties.best(&scores);
        LeafPick {
            leaf: leaves[pick.index].handle,
            score: pick.score,
            tied: pick.tied,
        }
    }
}
