//! `ratio`: the depth-first algorithm of Greiner, Hayward, Jankowska and
//! Molloy (2006) on the residual formula, re-planned at every decision.

use super::formula::{Formula, ratio_key};
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Ties};

/// `ratio` (use as [`super::Steer`]`::new(Ratio)`): at every decision, the
/// first check of the depth-first order of the residual [`Formula`] with
/// the current costs c_f = travel from the robot to the leaf's site (0 if
/// either is unknown) + declared cost.
///
/// - Each subtree is reduced to a mega-test (C, P) ([`Formula::mega_test`]):
///   AND children sorted by C_i/(1 − P_i), C = Σ C_i Π_{j<i} P_j,
///   P = Π P_i; OR children by C_i/P_i, C = Σ C_i Π_{j<i} (1 − P_j),
///   P = 1 − Π (1 − P_i). Nested same-type junctions are flattened first.
/// - The candidates are Φ's top-level OR: sorted by ascending C/P, i.e.
///   descending P/E\[C\]; a candidate whose residual formula is an OR has
///   its children spliced into that OR. A candidate's score is therefore
///   −min over its top-level items of [`ratio_key`]`(C, P)`.
/// - Degenerate ratios never give NaN ([`ratio_key`]): C = 0 gives 0 (first,
///   even with P = 0 in an OR or P = 1 in an AND); otherwise q = 0 (P = 1
///   in an AND, P = 0 in an OR) gives ∞ (last).
/// - Ties: inside a candidate, a stable sort (first declared wins, exact
///   equality); between candidates, [`Ties::best`] on their scores (first
///   perceived under [`super::TieBreak::First`], seeded draw under
///   `Random`; scores within [`super::TIE_TOLERANCE`] are tied: [`Ties::is_tied`]).
///
/// This agrees with `ferret_eval::policy::ratio` on abstract instances
/// (whose ties are first declared): it is optimal on depth-2 formulas with
/// fixed costs. Candidate key: its score, when the robot's position is
/// unknown or none of its leaves has a site (then costs are fixed); else
/// `None`, and the engine scans.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ratio;

/// −min over candidate `k`'s top-level items of ratio_key(C, P), with step
/// costs, and the first leaf of its order.
pub(crate) fn candidate_score(formula: &Formula<'_>, k: usize) -> f64 {
    let cost = |l: &super::Leaf<'_>| formula.step_cost(l);
    let best = formula
        .top_items(k)
        .iter()
        .map(|&item| {
            let m = formula.mega_test(item, &cost);
            ratio_key(m.cost, m.p)
        })
        .fold(f64::INFINITY, f64::min);
    // + 0.0 turns −0 into 0, so free candidates tie with each other.
    -best + 0.0
}

/// The first leaf of candidate `k`'s depth-first order, with step costs.
pub(crate) fn first_leaf(formula: &Formula<'_>, k: usize) -> super::LeafHandle {
    let root = formula.candidates()[k].root;
    let m = formula.mega_test(root, &|l| formula.step_cost(l));
    formula
        .leaf(m.first)
        .map(|l| l.handle)
        .expect("a mega-test starts with a leaf")
}

/// Whether `candidate`'s costs are fixed: the robot's position is unknown
/// or none of its open leaves has a site.
pub(crate) fn fixed_costs(candidate: &CandidateView<'_>) -> bool {
    candidate.ctx.robot().is_none()
        || candidate
            .root()
            .open_leaves()
            .iter()
            .all(|l| l.site().is_none())
}

impl LeafChoice for Ratio {
    fn name(&self) -> &str {
        "ratio"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let scores: Vec<f64> = (0..formula.candidates().len())
            .map(|k| candidate_score(formula, k))
            .collect();
        let pick = ties.best(&scores);
        LeafPick {
            leaf: first_leaf(formula, pick.index),
            score: pick.score,
            tied: pick.tied,
        }
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        if !fixed_costs(candidate) {
            return None;
        }
        let formula = Formula::from_candidates(std::slice::from_ref(candidate));
        Some(candidate_score(&formula, 0))
    }
}
