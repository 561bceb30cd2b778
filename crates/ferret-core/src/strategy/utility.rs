//! `utility`: expected reward minus cost, with accept and give-up options.

use super::formula::{Formula, ratio_key};
use super::ratio::{candidate_score, first_leaf};
use super::steer::{LeafChoice, LeafPick};
use super::{CandidateView, Context, Stop, Ties};

/// `utility` (use as [`super::Steer`]`::new(Utility { .. })`): the search
/// earns `reward` R for a verified match, pays the cost of its checks, and
/// pays `penalty` F for answering a candidate that turns out wrong
/// (selection-theory §7).
///
/// Every candidate k is reduced to its mega-test (C_k, P_k) with the
/// current costs (travel + declared, as `ratio`). Then, at every decision:
///
/// - **include** candidate k only if R·P_k > C_k (checking it to the end is
///   worth it on its own);
/// - the value of **checking** is that of finishing the included candidates
///   one after another in `ratio`'s order (ascending C/P, first perceived
///   among equals), stopping at the first verified one:
///   EU = Σ_i (R·P_i − C_i) Π_{j<i} (1 − P_j);
/// - the value of **accepting** the candidate with the highest P(c) now
///   (first perceived among equals) unverified is A = R·P − F·(1 − P);
/// - the value of **giving up** is 0.
///
/// If EU > max(A, 0) it checks, like `ratio` restricted to the included
/// candidates. Otherwise it accepts when A ≥ 0, i.e. P ≥ F/(R + F) (ties
/// between checking and accepting go to accepting), else gives up. So with
/// no included candidate it accepts or gives up, and it gives up when no
/// check has positive expected utility and no candidate is probable enough.
/// The comparison is one-shot (no accept after partial checks is valued).
/// Only checkable candidates are considered. No candidate keys: the engine
/// scans, so that [`LeafChoice::stop`] is consulted at every decision.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Utility {
    /// R: the value of a verified match.
    pub reward: f64,
    /// F: the cost of answering a wrong candidate.
    pub penalty: f64,
}

impl Default for Utility {
    /// R = 1000, F = 9000, in the domain's cost unit (seconds in the paper
    /// domain): a verified answer is worth a quarter of an hour of robot
    /// time, and an unverified one is accepted only at P ≥ 0.9, when checking
    /// is not worth more. (With R and F of the order of one check's cost,
    /// accepting the first likely candidate unverified always wins.)
    fn default() -> Utility {
        Utility {
            reward: 1000.0,
            penalty: 9000.0,
        }
    }
}

impl Utility {
    /// (C_k, P_k) of every candidate of `formula`, with step costs.
    fn megas(formula: &Formula<'_>) -> Vec<(f64, f64)> {
        formula
            .candidates()
            .iter()
            .map(|c| {
                let m = formula.mega_test(c.root, &|l| formula.step_cost(l));
                (m.cost, m.p)
            })
            .collect()
    }

    /// Whether a candidate with mega-test (C, P) is worth checking.
    fn included(&self, (c, p): (f64, f64)) -> bool {
        self.reward * p > c
    }

    /// EU of checking the included candidates in ratio order.
    pub fn check_value(&self, formula: &Formula<'_>) -> f64 {
        let mut megas: Vec<(f64, f64)> = Utility::megas(formula)
            .into_iter()
            .filter(|&m| self.included(m))
            .collect();
        megas.sort_by(|a, b| ratio_key(a.0, a.1).total_cmp(&ratio_key(b.0, b.1)));
        let (mut eu, mut reach) = (0.0, 1.0);
        for (c, p) in megas {
            eu += reach * (self.reward * p - c);
            reach *= 1.0 - p;
        }
        eu
    }

    /// A = R·P − F·(1 − P).
    pub fn accept_value(&self, p: f64) -> f64 {
        self.reward * p - self.penalty * (1.0 - p)
    }
}

impl LeafChoice for Utility {
    fn name(&self) -> &str {
        "utility"
    }

    /// `ratio`'s choice among the included candidates (among all when none
    /// is included, which [`LeafChoice::stop`] prevents).
    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let megas = Utility::megas(formula);
        let any = megas.iter().any(|&m| self.included(m));
        let scores: Vec<f64> = (0..formula.candidates().len())
            .map(|k| {
                if !any || self.included(megas[k]) {
                    candidate_score(formula, k)
                } else {
                    f64::NEG_INFINITY
                }
            })
            .collect();
        let pick = ties.best(&scores);
        LeafPick {
            leaf: first_leaf(formula, pick.index),
            score: pick.score,
            tied: pick.tied,
        }
    }

    fn stop(&mut self, candidates: &[CandidateView<'_>], _ctx: Context<'_>) -> Option<Stop> {
        let formula = Formula::from_candidates(candidates);
        let eu = self.check_value(&formula);
        let mut best: Option<(usize, f64)> = None;
        for (i, c) in candidates.iter().enumerate() {
            let p = c.probability();
            if best.is_none_or(|(_, b)| p > b) {
                best = Some((i, p));
            }
        }
        let (k, p) = best?;
        let accept = self.accept_value(p);
        if eu > accept.max(0.0) {
            None
        } else if accept >= 0.0 {
            Some(Stop::Accept(k))
        } else {
            Some(Stop::GiveUp)
        }
    }
}
