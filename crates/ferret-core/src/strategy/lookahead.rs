//! `lookahead`: a two-step lookahead over a few checks, valued by `ratio`
//! re-planned on where the robot may be: the best rule with travel.

use glam::Vec2;

use super::formula::{Formula, NodeId};
use super::pool::{Given, Pool};
use super::ratio::{Ratio, candidate_score};
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Ties};

/// `lookahead` (use as [`super::Steer`]`::new(Lookahead::default())`):
/// with travel, the check of least expected cost two checks ahead; with
/// fixed costs, `ratio` itself.
///
/// `ratio` measures every check from where the robot is now, so it misses
/// that a far check may bring the robot next to others (a cluster), and
/// that a near one may leave the rest as far as before. `lookahead` looks
/// at what each check leaves:
///
/// Q₁(f) = c(robot → f) + p_f V(f holds) + (1 − p_f) V(f fails),
///
/// with V the expected cost of the rest of the search from f's site (the
/// robot is there after checking f), over the pool below: `ratio` run on
/// the *distribution* of the robot's position. At each junction the next
/// child is `ratio`'s, its leaf costs the expected travel from where the
/// robot may be plus the declared cost; a leaf charges each place its mass
/// × (travel from there + cost) and moves the mass to its site, split
/// p / 1 − p between holding and failing. That is the exact expected cost
/// of a real policy, measuring each check from where the previous one
/// left the robot, which `ratio`'s mega-test (every check from here)
/// ignores. Then, for the [`Lookahead::deep`] checks of least Q₁, one step
/// deeper:
///
/// Q₂(f) = c(robot → f) + Σ_o P(o) min_g Q₁(g | f = o, from f's site),
///
/// g among the [`Lookahead::follow`] best of the first step still open,
/// the first leaves of `ratio`'s best item from f's site, and the check
/// nearest to it. The choice is the least Q₂; its score is −Q₂.
///
/// The first checks looked at are the first [`Lookahead::leaves`] of the
/// depth-first order of the [`Lookahead::candidates`] best candidates by
/// `ratio`'s score, and the [`Lookahead::nearest`] checks of least step
/// cost; the pool is their candidates. So a decision costs `ratio`'s scan
/// of every candidate plus a fixed amount of work on the pool, whatever
/// the number of candidates.
///
/// - Fixed costs (the robot's position unknown, or no leaf with a site):
///   [`Ratio`]'s choice and candidate keys, which are optimal on depth-2
///   formulas; so the engine's index serves it as it serves `ratio`.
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
}

impl Default for Lookahead {
    /// 8 candidates, 3 leaves each, 4 nearest checks, 3 looked at two deep,
    /// 2 followed. On the travel family of `ferret eval` (exact cost /
    /// optimum, 2000 instances; docs/performance.md): 8 tests, mean 1.00044
    /// and worst 1.047 on seeds 0–1999, 1.00052 and 1.069 on the never-tuned
    /// seeds 100000–101999; 12 tests, 1.00089 and 1.042, then 1.00117 and
    /// 1.063.
    fn default() -> Lookahead {
        Lookahead {
            candidates: 8,
            leaves: 3,
            nearest: 4,
            deep: 3,
            follow: 2,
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

/// One step of the lookahead: check `leaf` from `from` under `given`.
struct Step<'p> {
    pool: &'p Pool,
}

impl Step<'_> {
    /// Where the robot is after checking `leaf` from `from`.
    fn after(&self, leaf: u32, from: Vec2) -> Vec2 {
        self.pool.leaf(leaf).site.unwrap_or(from)
    }

    /// Travel from `from` + declared cost of `leaf`.
    fn cost(&self, leaf: u32, from: Vec2) -> f64 {
        let l = self.pool.leaf(leaf);
        l.site.map_or(0.0, |s| f64::from(from.distance(s))) + l.cost
    }

    /// Q₁: `leaf`, then the pool's value from its site.
    fn q1(&self, leaf: u32, from: Vec2, given: Given) -> f64 {
        let p = self.pool.leaf(leaf).p;
        let to = self.after(leaf, from);
        let mut q = self.cost(leaf, from);
        if p > 0.0 {
            q += p * self.pool.value(to, given.with(leaf, true));
        }
        if p < 1.0 {
            q += (1.0 - p) * self.pool.value(to, given.with(leaf, false));
        }
        q
    }
}

impl Lookahead {
    /// The second checks after `f` = `holds`, from `to`: the `follow` best
    /// of `ranked` still open, the first leaves of `ratio`'s best item and
    /// the nearest open check.
    fn seconds(&self, pool: &Pool, ranked: &[u32], f: u32, to: Vec2, given: Given) -> Vec<u32> {
        let mut out: Vec<u32> = ranked
            .iter()
            .copied()
            .filter(|&g| g != f && pool.relevant(g, given))
            .take(self.follow)
            .collect();
        let best_item = pool
            .items()
            .iter()
            .copied()
            .filter(|&i| pool.truth(i, given).is_none())
            .map(|i| (pool.key(i, to, given), i))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        let mut firsts = Vec::new();
        if let Some((_, item)) = best_item {
            pool.first_leaves(item, to, given, self.leaves, &mut firsts);
        }
        let step = Step { pool };
        let nearest = pool
            .leaves()
            .filter(|&g| pool.relevant(g, given))
            .map(|g| (step.cost(g, to), g))
            .min_by(|a, b| a.0.total_cmp(&b.0));
        for g in firsts.into_iter().chain(nearest.map(|e| e.1)) {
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
        let robot = match formula.robot() {
            Some(r) if !fixed_costs(formula) => r,
            _ => return Ratio.choose_leaf(formula, ties),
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
        let leaves: Vec<(NodeId, f64)> = formula
            .leaves()
            .map(|(id, l)| (id, formula.step_cost(l)))
            .collect();
        let near_costs: Vec<f64> = leaves.iter().map(|e| e.1).collect();
        let mut members = best.clone();
        for i in smallest(&near_costs, self.nearest) {
            let id = leaves[i].0;
            firsts.push(id);
            let k = formula.node(id).candidate;
            if !members.contains(&k) {
                members.push(k);
            }
        }
        firsts.sort_unstable();
        firsts.dedup();
        let pool = Pool::new(formula, &members);
        let at: Vec<u32> = firsts
            .iter()
            .map(|&id| {
                pool.leaf_node(id)
                    .expect("a first check's candidate is pooled")
            })
            .collect();
        let step = Step { pool: &pool };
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
        let q1: Vec<f64> = at
            .iter()
            .map(|&f| step.q1(f, robot, Given::default()))
            .collect();
        let ranked_idx = smallest(&q1, at.len());
        let ranked: Vec<u32> = ranked_idx.iter().map(|&i| at[i]).collect();
        // Two steps deep for the best few, in declaration order.
        let mut deep: Vec<usize> = ranked_idx.iter().copied().take(self.deep.max(1)).collect();
        deep.sort_unstable();
        let scores: Vec<f64> = deep
            .iter()
            .map(|&i| {
                let f = at[i];
                let p = pool.leaf(f).p;
                let to = step.after(f, robot);
                let mut q = step.cost(f, robot);
                for (holds, w) in [(true, p), (false, 1.0 - p)] {
                    if w <= 0.0 {
                        continue;
                    }
                    let given = Given::default().with(f, holds);
                    if pool.over(given) {
                        continue;
                    }
                    let rest = self
                        .seconds(&pool, &ranked, f, to, given)
                        .into_iter()
                        .map(|g| step.q1(g, to, given))
                        .fold(f64::INFINITY, f64::min);
                    q += w * rest;
                }
                -q
            })
            .collect();
        let choice = ties.best(&scores);
        pick(deep[choice.index], choice.score, choice.tied)
    }

    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        Ratio.candidate_key(candidate)
    }
}
