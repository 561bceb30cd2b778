//! Reference policies, written directly on [`State`]: the paper's rule,
//! its cost-ordered variant, the nearest check, and the depth-first
//! algorithm of Greiner, Hayward, Jankowska and Molloy (2006), re-planned
//! (`ratio`) or computed once (`static-ratio`).
//!
//! Costs are *current* costs: c_f := d(ℓ, v_f) + s_f from the robot's
//! position ℓ ([`State::step_cost`]). Ties go to the first declared
//! (candidate, child or test).

use crate::instance::{Instance, NodeId, NodeKind, TestId};
use crate::state::{State, Truth};

/// A subtree reduced to one test: its expected cost `cost` when tested
/// in depth-first order, and its probability `p` of coming out 1.
#[derive(Clone, Debug, PartialEq)]
pub struct MegaTest {
    /// Expected cost of deciding the subtree in `order`.
    pub cost: f64,
    /// Probability that the subtree comes out 1.
    pub p: f64,
    /// The subtree's relevant tests in depth-first order.
    pub order: Vec<TestId>,
}

/// The paper's rule: the undecided candidate with the highest P(c)
/// (Eqs. 1–2 on the residual formula), then its most probable undecided
/// feature, then, inside a complex feature, the most probable undecided
/// sub-feature, recursively.
///
/// Panics when the search is over (`state.is_terminal()`).
pub fn paper(state: &State<'_>) -> TestId {
    most_probable_leaf(state, best_candidate(state))
}

/// The paper's candidate; inside it, the depth-first order (AND children
/// ascending C/(1 − P), OR children ascending C/P, complex children as
/// mega-tests), with current costs.
///
/// Panics when the search is over.
pub fn paper_ordered(state: &State<'_>) -> TestId {
    mega_test(state, best_candidate(state)).order[0]
}

/// The cheapest next check, travel included.
///
/// Panics when the search is over.
pub fn nearest(state: &State<'_>) -> TestId {
    let mut best: Option<(f64, TestId)> = None;
    for t in state.relevant() {
        let c = state.step_cost(t);
        if best.is_none_or(|(b, _)| c < b) {
            best = Some((c, t));
        }
    }
    best.expect("the search is not over").1
}

/// The depth-first algorithm on the residual formula with current costs,
/// re-planned at every state: execute the first test of its order.
///
/// Panics when the search is over.
pub fn ratio(state: &State<'_>) -> TestId {
    depth_first_order(state)[0]
}

/// The whole depth-first order of the residual formula at `state`: the
/// candidates (the root's children, candidates that are disjunctions
/// spliced in) in descending P/E\[C\], each finished in its own order.
pub fn depth_first_order(state: &State<'_>) -> Vec<TestId> {
    mega_test(state, state.instance().root()).order
}

/// `static-ratio`: the depth-first order computed once, on the initial
/// formula with the costs seen from `start`, and never re-planned; it
/// performs the first test of that order that is still relevant.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticRatio {
    order: Vec<TestId>,
}

impl StaticRatio {
    /// Plans once on the initial state.
    pub fn new(inst: &Instance) -> StaticRatio {
        StaticRatio {
            order: depth_first_order(&State::initial(inst)),
        }
    }

    /// The planned order.
    pub fn order(&self) -> &[TestId] {
        &self.order
    }

    /// The first still-relevant test of the order.
    ///
    /// Panics when the search is over.
    pub fn choose(&self, state: &State<'_>) -> TestId {
        *self
            .order
            .iter()
            .find(|&&t| state.is_relevant(t))
            .expect("the search is not over")
    }
}

/// The undecided candidate with the highest P(c); ties: first declared.
pub fn best_candidate(state: &State<'_>) -> NodeId {
    let mut best: Option<(f64, NodeId)> = None;
    for c in state.instance().candidates() {
        if state.truth(c.root()) != Truth::Undecided {
            continue;
        }
        let p = state.probability(c.root());
        if best.is_none_or(|(b, _)| p > b) {
            best = Some((p, c.root()));
        }
    }
    best.expect("the search is not over").1
}

/// Descends from `node` to a leaf by the most probable undecided child.
fn most_probable_leaf(state: &State<'_>, mut node: NodeId) -> TestId {
    let inst = state.instance();
    loop {
        let n = inst.node(node);
        if let NodeKind::Test(t) = n.kind() {
            return t;
        }
        let mut best: Option<(f64, NodeId)> = None;
        for &c in n.children() {
            if state.truth(c) != Truth::Undecided {
                continue;
            }
            let p = state.probability(c);
            if best.is_none_or(|(b, _)| p > b) {
                best = Some((p, c));
            }
        }
        node = best
            .expect("an undecided junction has an undecided child")
            .1;
    }
}

/// `cost / q`, with a free test first and an impossible ratio last.
fn ratio_key(cost: f64, q: f64) -> f64 {
    if cost == 0.0 {
        0.0
    } else if q <= 0.0 {
        f64::INFINITY
    } else {
        cost / q
    }
}

/// The mega-test of an undecided node of the residual formula: leaves
/// cost their current step cost; AND children are sorted by C/(1 − P)
/// and give C = Σ C_i Π_{j<i} P_j, P = Π P_i; OR children (and the root's
/// candidates) by C/P and give C = Σ C_i Π_{j<i} (1 − P_j),
/// P = 1 − Π (1 − P_i). The residual formula is flattened first: decided
/// children are dropped, junctions left with one undecided child are
/// replaced by it, and same-type children are spliced in.
pub fn mega_test(state: &State<'_>, node: NodeId) -> MegaTest {
    let inst = state.instance();
    let node = collapse(state, node);
    let kind = inst.node(node).kind();
    if let NodeKind::Test(t) = kind {
        return MegaTest {
            cost: state.step_cost(t),
            p: inst.test(t).p(),
            order: vec![t],
        };
    }
    let is_and = kind == NodeKind::And;
    let mut kids = vec![];
    effective_children(state, node, kind, &mut kids);
    let mut megas: Vec<MegaTest> = kids.into_iter().map(|c| mega_test(state, c)).collect();
    let key = |m: &MegaTest| {
        if is_and {
            ratio_key(m.cost, 1.0 - m.p)
        } else {
            ratio_key(m.cost, m.p)
        }
    };
    // A stable sort keeps declaration order among ties.
    megas.sort_by(|a, b| key(a).total_cmp(&key(b)));
    let (mut cost, mut reach, mut order) = (0.0, 1.0, vec![]);
    for m in &megas {
        cost += reach * m.cost;
        reach *= if is_and { m.p } else { 1.0 - m.p };
        order.extend_from_slice(&m.order);
    }
    MegaTest {
        cost,
        p: if is_and { reach } else { 1.0 - reach },
        order,
    }
}

/// Follows junctions that have exactly one undecided child.
fn collapse(state: &State<'_>, mut node: NodeId) -> NodeId {
    let inst = state.instance();
    loop {
        let n = inst.node(node);
        let mut open = n
            .children()
            .iter()
            .filter(|&&c| state.truth(c) == Truth::Undecided);
        match (open.next(), open.next()) {
            (Some(&only), None) => node = only,
            _ => return node,
        }
    }
}

/// The undecided children of `node`, collapsed, with same-kind junctions
/// spliced in (in order).
fn effective_children(state: &State<'_>, node: NodeId, kind: NodeKind, out: &mut Vec<NodeId>) {
    let inst = state.instance();
    for &c in inst.node(node).children() {
        if state.truth(c) != Truth::Undecided {
            continue;
        }
        let c = collapse(state, c);
        if inst.node(c).kind() == kind {
            effective_children(state, c, kind, out);
        } else {
            out.push(c);
        }
    }
}
