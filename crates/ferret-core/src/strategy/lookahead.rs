//! `lookahead`: a two-step lookahead over a few checks, valued by `ratio`
//! re-planned on where the robot may be, and the optimal policy once few
//! leaves are left: the best rule with travel.

use glam::Vec2;

use super::exact;
use super::formula::{Formula, NodeId};
use super::pool::{Given, Place, Pool};
use super::ratio::{Ratio, candidate_score};
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Ties, TravelBound};
use crate::tree::NodeKind;

/// `lookahead` (use as [`super::Steer`]`::new(Lookahead::default())`):
/// with travel, the check of least expected cost two checks ahead; with
/// fixed costs, `ratio` itself; over few leaves, with or without travel,
/// the optimal policy's first check.
///
/// `ratio` measures every check from where the robot is now, so it misses
/// that a far check may bring the robot next to others (a cluster), and
/// that a near one may leave the rest as far as before. `lookahead` looks
/// at what each check leaves:
///
/// Q₁(f) = c(robot → f) + p_f V(f holds) + (1 − p_f) V(f fails),
///
/// with V the expected cost of the rest of the search from f's site (the
/// robot is there after checking f), over the pool below, by `ratio`
/// played on where the robot may be: the next candidate is `ratio`'s from
/// the most probable place, then its leaves are checked in `ratio`'s order
/// from each place, each check measured from where the previous one left
/// the robot, which `ratio`'s mega-test (every check from here) ignores.
/// That is the exact expected cost of a real policy, cached per candidate
/// and place for the decision. Then, for the [`Lookahead::deep`] checks of
/// least Q₁, one step deeper:
///
/// Q₂(f) = c(robot → f) + Σ_o P(o) min_g Q₁(g | f = o, from f's site),
///
/// g among the [`Lookahead::follow`] best of the first step still open
/// and `ratio`'s choice from f's site. The choice is the least Q₂; its
/// score is −Q₂.
///
/// The first checks looked at are the first [`Lookahead::leaves`] of the
/// depth-first order of the [`Lookahead::candidates`] best candidates by
/// `ratio`'s score, and the [`Lookahead::nearest`] checks of least step
/// cost; the pool is their candidates. So a decision costs `ratio`'s scan
/// of every candidate plus a fixed amount of work on the pool, whatever
/// the number of candidates.
///
/// - Few leaves (at most [`Lookahead::exact`], no fact shared between
///   leaves; with travel, or with fixed costs): the first check of the
///   optimal policy over the rest of the search, by a dynamic programme
///   over which leaves are still relevant and where the robot is (2ⁿ ×
///   places values; 30 µs at 8 leaves and 182 µs at 10 in `cargo bench -p
///   ferret-core --bench engine -- decision/few-leaves`, idle). So the
///   engine scans up to that many candidates rather than asking its index
///   ([`super::Strategy::scan_up_to`]): with more, there are more leaves.
/// - Fixed costs, more leaves (the robot's position unknown, or no leaf
///   with a site): [`Ratio`]'s choice and candidate keys, which are
///   optimal on depth-2 formulas, not at depth 3; so the engine's index
///   serves it as it serves `ratio`.
/// - At scale (from [`Lookahead::bound_from`] checkable candidates on):
///   `ratio`'s travel bounds, and `ratio`'s choice among the candidates
///   they leave, so that a decision among 100 000 stays in microseconds.
/// - Ties: the checks looked at two deep are ranked by (Q₁, declaration
///   order); the final choice is [`Ties::best`] on −Q₂ in declaration
///   order (first declared under [`super::TieBreak::First`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Lookahead {
    /// How many candidates, best by `ratio`'s score, the first check is
    /// sought among (and the pool holds).
    pub candidates: usize,
    /// How many leaves of each of those, in its depth-first order.
    pub leaves: usize,
    /// How many checks of least step cost are added (with their candidates).
    pub nearest: usize,
    /// How many of the first checks, best after one step, are looked at two
    /// steps deep.
    pub deep: usize,
    /// How many of the first step's best checks are second checks.
    pub follow: usize,
    /// From how many checkable candidates on the engine prunes by
    /// `ratio`'s travel bounds and the choice is `ratio`'s
    /// ([`super::Strategy::bound_from`]).
    pub bound_from: usize,
    /// Up to how many open leaves (no fact shared between leaves) the rest
    /// of the search is solved exactly instead
    /// (a dynamic programme over which leaves are still relevant and the
    /// robot's place; at most 14 leaves, whatever is set); 0 never.
    pub exact: usize,
}

impl Default for Lookahead {
    /// 5 candidates, 3 leaves each, 3 nearest checks, 3 looked at two deep,
    /// 2 followed, `ratio` at scale from 128 candidates, solved exactly up
    /// to 10 open leaves. On the travel family of `ferret eval` (exact cost
    /// / optimum, 2000 instances; docs/performance.md): 8 tests, the
    /// optimum on every instance of every seed set; 12 tests, mean 1.0004
    /// to 1.0006 and worst 1.042 to 1.060 on four seed sets. Without the
    /// exact programme (`exact: 0`, the rule before it): 8 tests, mean
    /// 1.00050 and worst 1.047 on seeds 0–1999, 1.00060 and 1.069 on seeds
    /// 100000–101999.
    fn default() -> Lookahead {
        Lookahead {
            candidates: 5,
            leaves: 3,
            nearest: 3,
            deep: 3,
            follow: 2,
            bound_from: 128,
            exact: 10,
        }
    }
}

/// Whether every cost of `formula` is fixed: no robot, or no site.
fn fixed_costs(formula: &Formula<'_>) -> bool {
    formula.robot().is_none() || formula.leaves().all(|(_, l)| l.site.is_none())
}

/// The indices of the `n` smallest of `keys` (ties: the earlier index),
/// in ascending order of key.
fn smallest(keys: &[f64], n: usize) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..keys.len()).collect();
    let by = |a: &usize, b: &usize| keys[*a].total_cmp(&keys[*b]).then(a.cmp(b));
    if n < idx.len() {
        // Why: an O(N) cut before the sort, at 100 000 candidates.
        idx.select_nth_unstable_by(n, by);
        idx.truncate(n);
    }
    idx.sort_by(by);
    idx
}

/// The `n` leaves of least step cost (ties: the first declared), in
/// ascending step cost, without sorting them all.
fn nearest(formula: &Formula<'_>, n: usize) -> Vec<NodeId> {
    let mut best: Vec<(f64, NodeId)> = Vec::with_capacity(n + 1);
    for (id, l) in formula.leaves() {
        let c = formula.step_cost(l);
        if best.len() == n && best.last().is_none_or(|w| c >= w.0) {
            continue;
        }
        let at = best.partition_point(|e| e.0 <= c);
        best.insert(at, (c, id));
        best.truncate(n);
    }
    best.into_iter().map(|e| e.1).collect()
}

/// Q₁: check `leaf` from place `from` under `given`, then the pool's
/// value from where it leaves the robot.
fn q1(pool: &mut Pool, leaf: u32, from: Place, given: Given) -> f64 {
    let p = pool.leaf(leaf).p;
    let to = pool.after(leaf, from);
    let mut q = pool.step(leaf, from);
    if p > 0.0 {
        q += p * pool.value(to, given.with(leaf, true));
    }
    if p < 1.0 {
        q += (1.0 - p) * pool.value(to, given.with(leaf, false));
    }
    q
}

impl Lookahead {
    /// The second checks after `f` = `holds`, from place `to`: the `follow`
    /// best of `ranked` still open and `ratio`'s choice from there.
    fn seconds(
        &self,
        pool: &mut Pool,
        ranked: &[u32],
        f: u32,
        to: Place,
        given: Given,
    ) -> Vec<u32> {
        let mut out: Vec<u32> = ranked
            .iter()
            .copied()
            .filter(|&g| g != f && pool.relevant(g, given))
            .take(self.follow)
            .collect();
        let mut best_item: Option<(f64, u32)> = None;
        for i in 0..pool.items().len() {
            let item = pool.items()[i];
            if pool.truth(item, given).is_some() {
                continue;
            }
            let k = pool.key(i, to, given);
            if best_item.is_none_or(|b| k < b.0) {
                best_item = Some((k, item));
            }
        }
        let mut firsts = Vec::new();
        if let Some((_, item)) = best_item {
            pool.first_leaves(item, to, given, 1, &mut firsts);
        }
        for g in firsts {
            if !out.contains(&g) {
                out.push(g);
            }
        }
        out
    }
}

impl LeafChoice for Lookahead {
    fn name(&self) -> &str {
        "lookahead"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        // At scale the engine gives the index's best candidate by ratio's
        // key (fixed costs, above `scan_up_to` candidates) or those ratio's
        // bounds leave (`bound_from`): ratio's choice among them, as the
        // keys and bounds promise.
        if formula.bounded() {
            return Ratio.choose_leaf(formula, ties);
        }
        // Few leaves left: the optimal policy's first check, with travel
        // from the robot (travel that only the world's costs place, no
        // site, counts), or with fixed costs, where no check moves the
        // robot and its place does not matter. (A robot of unknown
        // position with sites to go to: fixed costs for every strategy,
        // `ratio`'s.)
        let unsited = formula.leaves().all(|(_, l)| l.site.is_none());
        if (formula.robot().is_some() || unsited)
            && let Some((id, choice)) = exact::first_check(
                formula,
                formula.robot().unwrap_or(Vec2::ZERO),
                self.exact,
                ties,
            )
        {
            return LeafPick {
                leaf: formula.leaf(id).expect("a first check is a leaf").handle,
                score: choice.score,
                tied: choice.tied,
            };
        }
        let Some(robot) = formula.robot().filter(|_| !fixed_costs(formula)) else {
            return Ratio.choose_leaf(formula, ties);
        };
        // The first checks: the best candidates' first leaves, the nearest.
        let n = formula.candidates().len();
        let keys: Vec<f64> = (0..n).map(|k| -candidate_score(formula, k)).collect();
        let best = smallest(&keys, self.candidates);
        let cost = |l: &super::Leaf<'_>| formula.step_cost(l);
        let mut firsts: Vec<NodeId> = Vec::new();
        for &k in &best {
            let order = formula.order(formula.candidates()[k].root, &cost);
            firsts.extend(order.into_iter().take(self.leaves));
        }
        let mut members = best.clone();
        for id in nearest(formula, self.nearest) {
            firsts.push(id);
            let k = formula.node(id).candidate;
            if !members.contains(&k) {
                members.push(k);
            }
        }
        firsts.sort_unstable();
        firsts.dedup();
        let mut pool = Pool::new(formula, &members, robot);
        // A candidate past the pool's size is left out with its leaves.
        firsts.retain(|&id| pool.leaf_node(id).is_some());
        let at: Vec<u32> = firsts.iter().filter_map(|&id| pool.leaf_node(id)).collect();
        if at.is_empty() {
            return Ratio.choose_leaf(formula, ties);
        }
        let pick = |i: usize, score: f64, tied: usize| LeafPick {
            leaf: formula
                .leaf(firsts[i])
                .expect("first checks are leaves")
                .handle,
            score,
            tied,
        };
        if at.len() == 1 {
            return pick(0, 0.0, 1);
        }
        // One step deep for all, ranked by (Q₁, declaration order).
        let q1s: Vec<f64> = at
            .iter()
            .map(|&f| q1(&mut pool, f, 0, Given::default()))
            .collect();
        let ranked_idx = smallest(&q1s, at.len());
        let ranked: Vec<u32> = ranked_idx.iter().map(|&i| at[i]).collect();
        // Two steps deep for the best few, in declaration order.
        let mut deep: Vec<usize> = ranked_idx.iter().copied().take(self.deep.max(1)).collect();
        deep.sort_unstable();
        let mut scores = Vec::with_capacity(deep.len());
        for &i in &deep {
            let f = at[i];
            let p = pool.leaf(f).p;
            let to = pool.after(f, 0);
            let mut q = pool.step(f, 0);
            for (holds, w) in [(true, p), (false, 1.0 - p)] {
                let given = Given::default().with(f, holds);
                if w <= 0.0 || pool.over(given) {
                    continue;
                }
                let mut rest = f64::INFINITY;
                for g in self.seconds(&mut pool, &ranked, f, to, given) {
                    rest = rest.min(q1(&mut pool, g, to, given));
                }
                q += w * rest;
            }
            scores.push(-q);
        }
        let choice = ties.best(&scores);
        pick(deep[choice.index], choice.score, choice.tied)
    }

    /// `ratio`'s, except for a candidate with travel that no site places
    /// once the world gave legs between places
    /// ([`crate::Percept::PlaceCosts`]): no key, so that the engine hands
    /// every candidate to [`LeafChoice::choose_leaf`] and the exact tail
    /// plans over all of them (ratio's key, for candidates without sites,
    /// would have the index hand it one).
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        let belief = candidate.ctx.belief;
        let placed_by_legs = !belief.legs.is_empty()
            && candidate.tree.nodes.iter().any(|n| match n.kind {
                NodeKind::Leaf { fact, .. } => {
                    n.open > 0
                        && belief.fact_site(fact).is_none()
                        && belief.costed_place(fact).is_some()
                }
                NodeKind::Junction(..) => false,
            });
        if placed_by_legs {
            return None;
        }
        Ratio.candidate_key(candidate)
    }

    /// `ratio`'s: they hold for the choice at scale.
    fn candidate_bound(&mut self, candidate: &CandidateView<'_>) -> Option<TravelBound> {
        Ratio.candidate_bound(candidate)
    }

    fn bound_from(&self) -> usize {
        self.bound_from
    }

    /// As many candidates as the exact tail takes leaves: with more, it
    /// has more leaves than that, and the choice is `ratio`'s, the index's.
    fn scan_up_to(&self) -> usize {
        self.exact.min(exact::MAX_LEAVES)
    }
}
