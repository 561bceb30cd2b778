//! `infogain`: the expected reduction of the entropy of the query's outcome
//! per unit cost.

use ferret_lang::model::Junction;

use super::Ties;
use super::formula::{Formula, FormulaKind, NodeId};
use super::steer::{LeafChoice, LeafPick};

/// `infogain` (use as [`super::Steer`]`::new(InfoGain)`): the leaf f
/// maximising IG(f)/c_f (selection-theory §8), where Φ = OR of the
/// candidates' residual formulas (independent), H the binary entropy in
/// bits, IG(f) = H(Φ) − P_f·H(Φ | f = 1) − (1 − P_f)·H(Φ | f = 0), and
/// c_f = travel from the robot to f's site (0 if either is unknown) +
/// declared cost. P(Φ | f = v) = 1 − (1 − P_k | f = v)·Π_{j≠k}(1 − P_j) for f
/// in candidate k, with P_k | f = v recomputed up f's ancestors (the
/// siblings taken as independent: an approximation where they share f's
/// fact, issue 13).
///
/// Degenerate cases: IG is clamped at 0 (rounding); c_f = 0 scores +∞ when
/// IG > 0 and 0 otherwise. Ties: [`Ties::best`] over the leaves in
/// declaration order (first perceived candidate, first declared leaf under
/// [`super::TieBreak::First`]). No optimality guarantee; a comparison point.
/// No candidate keys (a leaf's value depends on the other candidates).
#[derive(Clone, Copy, Debug, Default)]
pub struct InfoGain;

/// Binary entropy in bits; 0 at 0 and 1.
pub(crate) fn entropy(p: f64) -> f64 {
    let p = p.clamp(0.0, 1.0);
    let h = |x: f64| if x <= 0.0 { 0.0 } else { -x * x.log2() };
    h(p) + h(1.0 - p)
}

/// P(candidate root holds | leaf `leaf` = `value`).
fn conditioned(formula: &Formula<'_>, leaf: NodeId, value: f64) -> f64 {
    let (mut node, mut p) = (leaf, value);
    while let Some(parent) = formula.node(node).parent {
        let FormulaKind::Junction(j, children) = &formula.node(parent).kind else {
            unreachable!("a parent is a junction")
        };
        let others = children.iter().filter(|&&c| c != node);
        p = match j {
            Junction::And => p * others.map(|&c| formula.node(c).p).product::<f64>(),
            Junction::Or => {
                1.0 - (1.0 - p) * others.map(|&c| 1.0 - formula.node(c).p).product::<f64>()
            }
        };
        node = parent;
    }
    p
}

impl InfoGain {
    /// IG(f)/c_f for every leaf of `formula`, in [`Formula::leaves`] order.
    pub fn scores(formula: &Formula<'_>) -> Vec<f64> {
        let misses: Vec<f64> = formula
            .candidates()
            .iter()
            .map(|c| 1.0 - formula.node(c.root).p)
            .collect();
        // Π_{j≠k} (1 − P_j) from prefix and suffix products.
        let n = misses.len();
        let mut rest = vec![1.0; n];
        let mut acc = 1.0;
        for k in 0..n {
            rest[k] = acc;
            acc *= misses[k];
        }
        acc = 1.0;
        for k in (0..n).rev() {
            rest[k] *= acc;
            acc *= misses[k];
        }
        let h = entropy(1.0 - acc);
        formula
            .leaves()
            .map(|(id, leaf)| {
                let q = rest[formula.node(id).candidate];
                let after = |v: f64| entropy(1.0 - (1.0 - conditioned(formula, id, v)) * q);
                let gain = (h - leaf.p * after(1.0) - (1.0 - leaf.p) * after(0.0)).max(0.0);
                let cost = formula.step_cost(leaf);
                if cost > 0.0 {
                    gain / cost
                } else if gain > 0.0 {
                    f64::INFINITY
                } else {
                    0.0
                }
            })
            .collect()
    }
}

impl LeafChoice for InfoGain {
    fn name(&self) -> &str {
        "infogain"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let scores = InfoGain::scores(formula);
        let pick = ties.best(&scores);
        let leaf = formula
            .leaves()
            .nth(pick.index)
            .map(|(_, l)| l.handle)
            .expect("the formula has a leaf");
        LeafPick {
            leaf,
            score: pick.score,
            tied: pick.tied,
        }
    }
}
