//! `ratio`: the depth-first algorithm of Greiner, Hayward, Jankowska and
//! Molloy (2006) on the residual formula, re-planned at every decision.

use super::formula::{Formula, NodeId, ratio_key};
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Ties, TravelBound};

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
/// a [`TravelBound`] (`travel_bound`), so that the engine scores only the
/// candidates that can still be best.
#[derive(Clone, Copy, Debug, Default)]
pub struct Ratio;

/// −min over candidate `k`'s top-level items of ratio_key(C, P), with step
/// costs.
pub(crate) fn candidate_score(formula: &Formula<'_>, k: usize) -> f64 {
    score_and_first(formula, k).0
}

/// The first leaf of candidate `k`'s depth-first order, with step costs.
pub(crate) fn first_leaf(formula: &Formula<'_>, k: usize) -> super::LeafHandle {
    score_and_first(formula, k).1
}

/// [`candidate_score`] and [`first_leaf`] in one pass. Why they agree with
/// reducing the root: an OR root sorts its children (the top-level items)
/// stably by the same key, so its first leaf is that of the first item of
/// least key, the one kept here; any other root is the only item.
pub(crate) fn score_and_first(formula: &Formula<'_>, k: usize) -> (f64, super::LeafHandle) {
    let cost = |l: &super::Leaf<'_>| formula.step_cost(l);
    // The score as a fold of `f64::min` (which passes over a NaN), the
    // first item as the root's sort finds it (`total_cmp`, first of least).
    let mut least = f64::INFINITY;
    let mut first: Option<(f64, NodeId)> = None;
    for &item in formula.top_items(k) {
        let m = formula.mega_test(item, &cost);
        let key = ratio_key(m.cost, m.p);
        least = least.min(key);
        if first.is_none_or(|(b, _)| key.total_cmp(&b).is_lt()) {
            first = Some((key, m.first));
        }
    }
    let leaf = first
        .and_then(|(_, id)| formula.leaf(id))
        .map(|l| l.handle)
        .expect("a candidate's first item starts with a leaf");
    // + 0.0 turns −0 into 0, so free candidates tie with each other.
    (-least + 0.0, leaf)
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
        let (scores, firsts): (Vec<f64>, Vec<_>) = (0..formula.candidates().len())
            .map(|k| score_and_first(formula, k))
            .unzip();
        let pick = ties.best(&scores);
        LeafPick {
            leaf: firsts[pick.index],
            score: pick.score,
            tied: pick.tied,
        }
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        self.candidate_key_with_pick(candidate).0
    }

    /// The key is the score of `choose_leaf` on the candidate alone, so its
    /// pick comes with it at no cost: one score, no tie, nothing drawn.
    fn candidate_key_with_pick(
        &mut self,
        candidate: &CandidateView<'_>,
    ) -> (Option<f64>, Option<LeafPick>) {
        if !fixed_costs(candidate) {
            return (None, None);
        }
        let formula = Formula::from_candidates(std::slice::from_ref(candidate));
        if formula.candidates().is_empty() {
            return (None, None);
        }
        let (score, leaf) = score_and_first(&formula, 0);
        let pick = LeafPick {
            leaf,
            score,
            tied: 1,
        };
        (Some(score), Some(pick))
    }

    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        let formula = Formula::from_candidates(std::slice::from_ref(candidate));
        Some(travel_bound(&formula, candidate.at()))
    }
}

/// The [`TravelBound`] of a one-candidate formula: each leaf's step cost is
/// its declared cost plus at least L, the least travel to any of the
/// candidate's leaves, so each top-level item's mega-test costs at least
/// C + L (C its cost without travel: the depth-first order's cost is
/// monotone in its leaves' costs, and some test is always performed), and
/// its key (C + L)/P ≥ C/P + L/P. Hence the score, −min over items of the
/// key, is at most −(min C/P + L · min 1/P). An item that costs nothing
/// without travel may key 0 (L = 0) and contributes 0 to the base; one
/// that cannot hold (P = 0) keys ∞ unless free, and adds nothing per metre.
pub(crate) fn travel_bound(formula: &Formula<'_>, anchor: Option<glam::Vec2>) -> TravelBound {
    let declared = |l: &super::Leaf<'_>| l.cost;
    let (mut base, mut per_metre) = (f64::INFINITY, f64::INFINITY);
    for &item in formula.top_items(0) {
        let m = formula.mega_test(item, &declared);
        base = base.min(ratio_key(m.cost, m.p));
        per_metre = per_metre.min(if m.p > 0.0 { 1.0 / m.p } else { 0.0 });
    }
    if !per_metre.is_finite() {
        per_metre = 0.0;
    }
    let sites = formula.leaves().map(|(_, l)| l.site);
    TravelBound::around(base, per_metre, anchor, sites)
}
