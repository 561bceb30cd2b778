//! The optimal policy over a small residual formula with travel: what
//! `lookahead` plays once few leaves are left.
//!
//! With perfect checks the rest of the search is a stochastic shortest
//! path over the leaves' outcomes and the robot's place, small enough to
//! solve exactly when few leaves are open:
//!
//! V(R, ℓ) = 0 when R is empty or a candidate holds; else
//! min over f in R of
//! d(ℓ, f) + c_f + p_f V(R ⊕ f = 1, ℓ_f) + (1 − p_f) V(R ⊕ f = 0, ℓ_f),
//!
//! R the open leaves still relevant (no node above them decided), ℓ the
//! robot's place (where it is now, or a leaf's site; ℓ_f is f's site, or ℓ
//! for a leaf without one). R is the whole state: a relevant junction's
//! decided children must have the value that did not decide it (an AND's
//! hold, an OR's fail), so what is left of the search depends on which
//! leaves are relevant, not on how the others came out. R ⊕ f = o drops f
//! and every leaf of the highest node its outcome decides (by deciding a
//! junction, or by being the junction's last relevant child).
//! d is what the formula gives from the robot ([`Leaf::travel`]: the
//! world's path cost when it gave one), and between places the world's
//! legs ([`crate::Percept::PlaceCosts`]) where it gave them, else the
//! straight line between sites, as the lookahead's pool measures it.
//! Leaves are independent (Eq. 2), as every strategy here takes them. Left
//! to the lookahead: a formula where two leaves read one fact (in one
//! candidate, or a relation's fact in several: the programme would count
//! it twice), and one where the travel between two places is unknown (a
//! place only a path cost from the robot places, no leg to the others).
//!
//! The table has 2ⁿ × places entries, filled on demand (the exact optimum
//! of `ferret-eval` has the same states); n is capped by [`MAX_LEAVES`]
//! and by the caller's [`super::Lookahead::exact`].

use glam::Vec2;

use crate::paths::PlaceKey;

use super::formula::{Formula, FormulaKind, NodeId};
use super::ties::{Pick, Ties};
use ferret_lang::model::Junction;

/// The most open leaves solved exactly, whatever the settings: 2¹⁴ × 15
/// places is 245 760 values (2 MB; about 8.5 ms).
pub const MAX_LEAVES: usize = 14;

/// A place the robot may stand at in the programme.
struct Stop {
    /// Its position, if known.
    at: Option<Vec2>,
    /// The world's place, when its costs place it (legs are between these).
    place: Option<PlaceKey>,
}

/// The programme over one formula.
struct Programme {
    /// The formula's leaves, in declaration order.
    leaves: Vec<NodeId>,
    /// By leaf: P(leaf holds).
    p: Vec<f64>,
    /// By leaf, its ancestors from its parent up, each as (the bit set of
    /// the leaves under it, whether it is an AND): `chain[from..to]` with
    /// `(from, to) = chain_of[leaf]`.
    chain: Vec<(u32, bool)>,
    chain_of: Vec<(usize, usize)>,
    /// By leaf: the place its check leaves the robot at (`None`: where it was).
    to: Vec<Option<usize>>,
    /// `step[place · n + leaf]`: travel from the place plus declared cost.
    step: Vec<f64>,
    places: usize,
    /// `values[R · places + ℓ]`, NaN until computed.
    values: Vec<f64>,
}

impl Programme {
    /// The programme over `formula`, whose leaves are `leaves` (all of
    /// them, in declaration order, at most [`MAX_LEAVES`]); `None` when
    /// the travel between two of the places is unknown (a place the world
    /// gave a path cost to but no position, and no leg to or from it).
    fn new(formula: &Formula<'_>, leaves: Vec<NodeId>, robot: Vec2) -> Option<Programme> {
        let n = leaves.len();
        // Children follow their parent in the arena: from the end, each
        // node's set is complete before its parent takes it.
        let mut under = vec![0u32; formula.nodes().len()];
        for (i, id) in leaves.iter().enumerate() {
            under[id.0 as usize] = 1 << i;
        }
        for k in (0..under.len()).rev() {
            if let Some(parent) = formula.nodes()[k].parent {
                under[parent.0 as usize] |= under[k];
            }
        }
        // One place per position: where the robot is, then each site; with
        // the world's legs, one per place they name (two places at one
        // position may have different legs), and a leaf only the world's
        // costs place is a place of its own, even at no cost from the
        // robot (a leaf without a position whose travel is not 0 too).
        let mut sites: Vec<Stop> = vec![Stop {
            at: Some(robot),
            place: None,
        }];
        let to: Vec<Option<usize>> = leaves
            .iter()
            .map(|&id| {
                let leaf = formula.leaf(id).expect("a leaf");
                let place = formula.costed_place(id);
                if leaf.site.is_none() && place.is_none() && leaf.travel <= 0.0 {
                    return None;
                }
                let stop = Stop {
                    at: leaf.site,
                    place,
                };
                let same = sites.iter().position(|s| match (stop.place, s.place) {
                    (Some(a), Some(b)) => a == b,
                    (None, None) => stop.at.is_some() && s.at == stop.at,
                    _ => false,
                });
                Some(same.unwrap_or_else(|| {
                    sites.push(stop);
                    sites.len() - 1
                }))
            })
            .collect();
        let mut chain = Vec::new();
        let chain_of = leaves
            .iter()
            .map(|&id| {
                let from = chain.len();
                let mut up = formula.node(id).parent;
                while let Some(a) = up {
                    let is_and = match &formula.node(a).kind {
                        FormulaKind::Junction(j, _) => *j == Junction::And,
                        FormulaKind::Leaf(_) => unreachable!("a parent is a junction"),
                    };
                    chain.push((under[a.0 as usize], is_and));
                    up = formula.node(a).parent;
                }
                (from, chain.len())
            })
            .collect();
        let p = leaves
            .iter()
            .map(|&id| formula.leaf(id).expect("a leaf").p)
            .collect();
        let places = sites.len();
        let mut step = vec![0.0; places * n];
        for (i, &id) in leaves.iter().enumerate() {
            let leaf = formula.leaf(id).expect("a leaf");
            for (from, at) in sites.iter().enumerate() {
                let travel = match (from, to[i]) {
                    (_, None) => 0.0,
                    (0, Some(_)) => leaf.travel,
                    (_, Some(t)) if t == from => 0.0,
                    (_, Some(t)) => {
                        let given = at
                            .place
                            .zip(sites[t].place)
                            .and_then(|(a, b)| formula.leg(a, b));
                        // f64: an f32 distance overflows past 1.8e19.
                        let line = at
                            .at
                            .zip(sites[t].at)
                            .map(|(a, b)| a.as_dvec2().distance(b.as_dvec2()));
                        given.or(line)?
                    }
                };
                step[from * n + i] = travel + leaf.cost;
            }
        }
        Some(Programme {
            values: vec![f64::NAN; (1usize << n) * places],
            leaves,
            p,
            chain,
            chain_of,
            to,
            step,
            places,
        })
    }

    /// R ⊕ leaf `i` = `holds`: `None` when that verifies a candidate.
    fn after(&self, r: u32, i: usize, holds: bool) -> Option<u32> {
        let mut r = r & !(1 << i);
        // The node reached is decided, with value `holds`: up while that
        // decides its parent too (by its value, or as its last relevant
        // child).
        let (from, to) = self.chain_of[i];
        for &(under, is_and) in &self.chain[from..to] {
            if is_and == holds && r & under != 0 {
                return Some(r);
            }
            r &= !under;
        }
        // A candidate's root decided: verified, or out of the search.
        (!holds).then_some(r)
    }

    /// The expected cost of checking leaf `i` next from place `at` with
    /// relevant leaves `r`, then playing optimally.
    fn q(&mut self, r: u32, at: usize, i: usize) -> f64 {
        let p = self.p[i];
        let to = self.to[i].unwrap_or(at);
        let mut q = self.step[at * self.leaves.len() + i];
        for (holds, w) in [(true, p), (false, 1.0 - p)] {
            if w > 0.0
                && let Some(next) = self.after(r, i, holds)
            {
                q += w * self.value(next, to);
            }
        }
        q
    }

    /// V(r, at).
    fn value(&mut self, r: u32, at: usize) -> f64 {
        if r == 0 {
            return 0.0;
        }
        let k = r as usize * self.places + at;
        if !self.values[k].is_nan() {
            return self.values[k];
        }
        let mut best = f64::INFINITY;
        let mut rest = r;
        while rest != 0 {
            let i = rest.trailing_zeros() as usize;
            rest &= rest - 1;
            best = best.min(self.q(r, at, i));
        }
        self.values[k] = best;
        best
    }
}

/// The first check of the optimal policy over `formula` from `robot` (the
/// robot at its position, every open leaf's outcome to come), by `ties`
/// on −(expected cost to the end of the search); `None` when the formula
/// has more than `max_leaves` leaves (or [`MAX_LEAVES`]), two leaves read
/// one fact, the travel between two of its places is unknown (a place only
/// a path cost from the robot places, with no leg to the others), or
/// nothing is left to check.
pub fn first_check(
    formula: &Formula<'_>,
    robot: Vec2,
    max_leaves: usize,
    ties: &mut Ties<'_>,
) -> Option<(NodeId, Pick)> {
    // Why `take`: a large formula is refused without walking it all.
    let leaves: Vec<(NodeId, &super::Leaf<'_>)> = formula.leaves().take(MAX_LEAVES + 1).collect();
    let n = leaves.len();
    if n == 0 || n > max_leaves.min(MAX_LEAVES) {
        return None;
    }
    let shared = leaves
        .iter()
        .enumerate()
        .any(|(i, a)| leaves[..i].iter().any(|b| b.1.fact == a.1.fact));
    if shared {
        return None;
    }
    let ids = leaves.into_iter().map(|(id, _)| id).collect();
    let mut programme = Programme::new(formula, ids, robot)?;
    let all = u32::MAX >> (32 - n);
    let scores: Vec<f64> = (0..n).map(|i| -programme.q(all, 0, i)).collect();
    let pick = ties.best(&scores);
    Some((programme.leaves[pick.index], pick))
}
