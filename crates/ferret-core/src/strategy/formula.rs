//! The residual formula: what is left to check of every candidate, as one
//! read-once AND/OR formula, for strategies that reason about the whole
//! remaining search (`ratio`, `infogain`, `utility`, and in `ferret-eval`
//! the exact `planner` and `rollout`).
//!
//! # Shape
//!
//! The search is the evaluation of Φ = φ_1 ∨ … ∨ φ_n, one φ_k per
//! checkable candidate, stopping at the first verified candidate (the
//! implicit top-level OR is [`Formula::candidates`]). Each φ_k is the
//! *undecided, still checkable* part of the candidate's feature tree:
//!
//! - only nodes that are undecided and still have a checkable leaf are
//!   kept (a leaf whose tries are used up, or an AND that contains one,
//!   can no longer change the outcome of checking and is left out; so is
//!   every decided node, whose value is already folded into its parent);
//! - a junction left with one child is replaced by that child;
//! - same-type junctions are flattened: AND(a, AND(b, c)) = AND(a, b, c),
//!   so levels alternate between AND and OR.
//!
//! The candidate's root is therefore a [`FormulaKind::Leaf`], an AND or an
//! OR. Children keep declaration order. Each [`Leaf`] carries its prior P
//! (the probability the engine computes for it, conditional priors
//! included, Eq. 2's leaves), its declared cost (the observation action's
//! cost, [`super::FeatureView::cost`]), its site (where checking it takes
//! the robot, [`super::FeatureView::site`]; may be `None`) and a
//! [`LeafHandle`] naming the engine's leaf. Junction probabilities are
//! recomputed from the kept children (AND: Π P_i; OR: 1 − Π (1 − P_i)),
//! except above a leaf whose fact other leaves of the candidate share
//! (issue 13, under [`crate::CheckMode::Bayes`]): there a junction that
//! kept every undecided child takes the engine's exact probability
//! ([`FormulaNode::exact`]), and the formula is no longer read-once: two
//! leaves may read one fact, and checking one decides both. The
//! strategies' expected costs still take children as independent.
//!
//! Nodes are stored in one arena in preorder, candidate after candidate;
//! [`NodeId`]s index it and are valid for this snapshot only. A
//! [`LeafHandle`] is stable: it names the same engine leaf at every
//! decision of one engine (candidate index, node index).

use ferret_lang::model::Junction;
use glam::Vec2;

use super::view::{CandidateView, LeafHandle, travel};
use crate::belief::BeliefState;
use crate::paths::PlaceKey;
use crate::tree::{Inference, NodeKind};

/// Junctions with at most this many children are reduced without a heap
/// buffer ([`Formula::mega_test`]).
const INLINE_CHILDREN: usize = 16;

/// What fills that buffer before the children's mega-tests do.
const BLANK: (MegaTest, NodeId) = (
    MegaTest {
        cost: 0.0,
        p: 0.0,
        first: NodeId(0),
    },
    NodeId(0),
);

/// Index of a node in one [`Formula`]'s arena.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(pub u32);

/// A simple feature instance still to check.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Leaf<'a> {
    /// The engine leaf it stands for.
    pub handle: LeafHandle,
    /// The engine's number of the fact it reads: two leaves with the same
    /// `fact` read it together (the same fact in two leaves of a
    /// candidate, or a relation's fact in several candidates' trees).
    pub fact: u32,
    /// Its label, e.g. `observed-mark(gb-1, gb-1/l2)` or `shape(cup-1) = cup`.
    pub label: &'a str,
    /// P(leaf holds): the prior, conditioned as the engine conditions it.
    pub p: f64,
    /// The declared cost of its observation action (travel excluded).
    pub cost: f64,
    /// Where checking it takes the robot, if known.
    pub site: Option<Vec2>,
    /// What driving there from the robot costs ([`super::FeatureView::travel`]:
    /// the world's path cost when it gave one, else the straight line to
    /// `site`; 0 when either end is unknown).
    pub travel: f64,
}

/// What a node is.
#[derive(Clone, Debug, PartialEq)]
pub enum FormulaKind<'a> {
    /// A simple feature instance.
    Leaf(Leaf<'a>),
    /// An AND / OR of two or more children, none of the same junction.
    Junction(Junction, Vec<NodeId>),
}

/// One node of the residual formula.
#[derive(Clone, Debug, PartialEq)]
pub struct FormulaNode<'a> {
    /// Leaf or junction.
    pub kind: FormulaKind<'a>,
    /// P(node holds), from its leaves' priors.
    pub p: f64,
    /// Whether `p` is the engine's exact probability over facts its leaves
    /// share (issue 13) rather than Eq. (2) over its children: a junction
    /// above a shared leaf whose every undecided child is kept. Its
    /// mega-test then takes this `p`, and only the expected cost assumes
    /// independent children.
    pub exact: bool,
    /// The parent node; `None` at a candidate's root.
    pub parent: Option<NodeId>,
    /// The position of its candidate in [`Formula::candidates`].
    pub candidate: usize,
}

/// One disjunct of Φ: a checkable candidate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FormulaCandidate<'a> {
    /// Its position in the slice of views the formula was made from.
    pub view: usize,
    /// The engine's index of the candidate ([`super::CandidateView::index`]).
    pub index: u32,
    /// The object's id.
    pub object: &'a str,
    /// The engine's P(c), Eq. (1) (over all undecided features, checkable
    /// or not; the root's [`FormulaNode::p`] counts the checkable ones).
    pub p: f64,
    /// Its residual formula's root.
    pub root: NodeId,
}

/// A subtree reduced to one test (Greiner et al. 2006): `cost` is the
/// expected cost of deciding it in depth-first order, `p` the probability
/// that it holds, `first` the first leaf of that order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MegaTest {
    /// E\[C\] of the depth-first order.
    pub cost: f64,
    /// P(subtree holds).
    pub p: f64,
    /// The first leaf to check in that order.
    pub first: NodeId,
}

/// A snapshot of the residual formula of the search; see the module docs.
#[derive(Clone, Debug, PartialEq)]
pub struct Formula<'a> {
    robot: Option<Vec2>,
    /// Whether the engine gave only part of the candidates.
    bounded: bool,
    /// The belief, when the world gave costs between places
    /// ([`crate::Percept::PlaceCosts`]), for [`Formula::leg`].
    legs: Option<Legs<'a>>,
    nodes: Vec<FormulaNode<'a>>,
    candidates: Vec<FormulaCandidate<'a>>,
}

/// The belief a formula reads legs from: equal when it is the same one.
#[derive(Clone, Copy)]
struct Legs<'a>(&'a BeliefState);

impl PartialEq for Legs<'_> {
    fn eq(&self, other: &Self) -> bool {
        std::ptr::eq(self.0, other.0)
    }
}

impl std::fmt::Debug for Legs<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} legs", self.0.legs.len())
    }
}

/// `cost / q` as the depth-first algorithm sorts by it: a free test first
/// (0, even when `q` is 0), a test that cannot pay off last (∞ when
/// `q <= 0`), never NaN. AND children use q = 1 − P, OR children q = P.
pub fn ratio_key(cost: f64, q: f64) -> f64 {
    if cost == 0.0 {
        0.0
    } else if q <= 0.0 {
        f64::INFINITY
    } else {
        cost / q
    }
}

/// A subtree of the engine's tree, collapsed and flattened. A junction
/// names its (topmost) engine node when no undecided child was left out on
/// the way, so that it holds exactly when that node does. Its children are
/// a range of the arena's ([`Shapes::children_of`]).
#[derive(Clone, Copy)]
enum Shape {
    Leaf(u32),
    Junction(Junction, (u32, u32), Option<u32>),
}

/// The arena the shapes of a formula are made in, one candidate's at a
/// time. Why an arena: a vector per junction was the largest cost of a
/// relational decision (issue 13: a cup's tree has a branch per table).
#[derive(Default)]
struct Shapes {
    /// Every junction's children, each junction's a contiguous range.
    kids: Vec<Shape>,
    /// The children of the junctions being shaped, innermost last.
    stack: Vec<Shape>,
}

impl Shapes {
    /// The children of a junction shape, by its range.
    fn children_of(&self, (from, to): (u32, u32)) -> &[Shape] {
        &self.kids[from as usize..to as usize]
    }

    /// The open part of node `n` (which must be open), collapsed and
    /// flattened.
    fn shape(&mut self, c: &CandidateView<'_>, n: u32) -> Shape {
        let NodeKind::Junction(j, children) = &c.tree.nodes[n as usize].kind else {
            return Shape::Leaf(n);
        };
        let base = self.stack.len();
        // Left out: an undecided child changes what the junction means; a
        // decided one is already folded into it.
        let mut complete = true;
        for &k in children {
            let child = &c.tree.nodes[k as usize];
            if child.open == 0 {
                complete &= child.truth.is_decided();
                continue;
            }
            match self.shape(c, k) {
                Shape::Junction(kj, (from, to), e) if kj == *j => {
                    complete &= e.is_some();
                    self.stack
                        .extend_from_slice(&self.kids[from as usize..to as usize]);
                }
                s => self.stack.push(s),
            }
        }
        if self.stack.len() - base == 1 {
            return self.stack.pop().unwrap_or(Shape::Leaf(n));
        }
        let from = self.kids.len() as u32;
        self.kids.extend(self.stack.drain(base..));
        Shape::Junction(*j, (from, self.kids.len() as u32), complete.then_some(n))
    }
}

impl<'a> Formula<'a> {
    /// The residual formula of `candidates` (in that order; each one
    /// checkable, as the engine hands them to a strategy), with the robot's
    /// position of their context.
    pub fn from_candidates(candidates: &[CandidateView<'a>]) -> Formula<'a> {
        let mut f = Formula {
            robot: candidates.first().and_then(|c| c.ctx.robot()),
            bounded: candidates.first().is_some_and(|c| c.ctx.bounded()),
            legs: candidates
                .first()
                .map(|c| c.ctx.belief)
                .filter(|b| !b.legs.is_empty())
                .map(Legs),
            // The open nodes are at most the trees' nodes: one allocation.
            nodes: Vec::with_capacity(candidates.iter().map(|c| c.tree.nodes.len()).sum()),
            candidates: Vec::with_capacity(candidates.len()),
        };
        let mut shapes = Shapes::default();
        for (view, c) in candidates.iter().enumerate() {
            if c.tree.root().open == 0 {
                continue;
            }
            shapes.kids.clear();
            let shape = shapes.shape(c, 0);
            let k = f.candidates.len();
            let root = f.emit(c, &shapes, shape, None, k);
            f.candidates.push(FormulaCandidate {
                view,
                index: c.index,
                object: c.object(),
                p: c.probability(),
                root,
            });
        }
        f
    }

    /// What the world says driving from place `from` to place `to` costs
    /// ([`crate::Percept::PlaceCosts`]); `None` when it gave no such leg
    /// (nor the one back).
    pub(crate) fn leg(&self, from: PlaceKey, to: PlaceKey) -> Option<f64> {
        self.legs?.0.leg_between(from, to)
    }

    /// The place leaf `id`'s check takes the robot to when the world gave
    /// legs and its costs place it ([`BeliefState::costed_place`]); `None`
    /// otherwise.
    pub(crate) fn costed_place(&self, id: NodeId) -> Option<PlaceKey> {
        self.legs?.0.costed_place(self.leaf(id)?.fact)
    }

    /// The robot's position, if known.
    pub fn robot(&self) -> Option<Vec2> {
        self.robot
    }

    /// Whether the candidates are part of them, the index's best or those
    /// the strategy's bounds left ([`super::Context::bounded`]), not all
    /// of them.
    pub fn bounded(&self) -> bool {
        self.bounded
    }

    /// The disjuncts of Φ, in the order of the views given.
    pub fn candidates(&self) -> &[FormulaCandidate<'a>] {
        &self.candidates
    }

    /// Every node, in preorder, candidate after candidate.
    pub fn nodes(&self) -> &[FormulaNode<'a>] {
        &self.nodes
    }

    /// Node `id`.
    pub fn node(&self, id: NodeId) -> &FormulaNode<'a> {
        &self.nodes[id.0 as usize]
    }

    /// The children of `id` (none for a leaf).
    pub fn children(&self, id: NodeId) -> &[NodeId] {
        match &self.node(id).kind {
            FormulaKind::Leaf(_) => &[],
            FormulaKind::Junction(_, c) => c,
        }
    }

    /// The leaf at `id`, if it is one.
    pub fn leaf(&self, id: NodeId) -> Option<&Leaf<'a>> {
        match &self.node(id).kind {
            FormulaKind::Leaf(l) => Some(l),
            FormulaKind::Junction(..) => None,
        }
    }

    /// Every leaf with its id, in declaration order (candidate after
    /// candidate).
    pub fn leaves(&self) -> impl Iterator<Item = (NodeId, &Leaf<'a>)> + '_ {
        self.nodes
            .iter()
            .enumerate()
            .filter_map(|(i, n)| match &n.kind {
                FormulaKind::Leaf(l) => Some((NodeId(i as u32), l)),
                FormulaKind::Junction(..) => None,
            })
    }

    /// The node of the leaf named `handle`, if it is in the formula.
    pub fn find(&self, handle: LeafHandle) -> Option<NodeId> {
        self.leaves()
            .find(|(_, l)| l.handle == handle)
            .map(|(id, _)| id)
    }

    /// The cost of checking `leaf` next: the travel from the robot to its
    /// site ([`Leaf::travel`]) plus its declared cost.
    pub fn step_cost(&self, leaf: &Leaf<'_>) -> f64 {
        leaf.travel + leaf.cost
    }

    /// The mega-test of node `id` with leaf costs `cost` (e.g.
    /// [`Formula::step_cost`]): AND children sorted by [`ratio_key`]`(C,
    /// 1 − P)` give C = Σ C_i Π_{j<i} P_j, P = Π P_i; OR children sorted by
    /// [`ratio_key`]`(C, P)` give C = Σ C_i Π_{j<i} (1 − P_j), P = 1 − Π (1 −
    /// P_i). The sort is stable: among equal keys the first declared comes
    /// first.
    pub fn mega_test(&self, id: NodeId, cost: &dyn Fn(&Leaf<'_>) -> f64) -> MegaTest {
        self.reduce(id, cost, None)
    }

    /// The whole depth-first order of node `id`'s leaves (the order the
    /// mega-test of [`Formula::mega_test`] performs them in).
    pub fn order(&self, id: NodeId, cost: &dyn Fn(&Leaf<'_>) -> f64) -> Vec<NodeId> {
        let mut out = Vec::new();
        self.reduce(id, cost, Some(&mut out));
        out
    }

    fn reduce(
        &self,
        id: NodeId,
        cost: &dyn Fn(&Leaf<'_>) -> f64,
        order: Option<&mut Vec<NodeId>>,
    ) -> MegaTest {
        let (j, children) = match &self.node(id).kind {
            FormulaKind::Leaf(l) => {
                if let Some(o) = order {
                    o.push(id);
                }
                return MegaTest {
                    cost: cost(l),
                    p: l.p,
                    first: id,
                };
            }
            FormulaKind::Junction(j, c) => (*j, c),
        };
        let is_and = j == Junction::And;
        let key = |m: &MegaTest| ratio_key(m.cost, if is_and { 1.0 - m.p } else { m.p });
        // Why on the stack when small: a decision reduces every junction
        // of a candidate once or twice, and a heap buffer per junction was
        // a third of a relational decision's instructions (issue 13).
        let mut inline = [BLANK; INLINE_CHILDREN];
        let mut heap = Vec::new();
        let megas: &mut [(MegaTest, NodeId)] = if children.len() <= INLINE_CHILDREN {
            &mut inline[..children.len()]
        } else {
            heap.resize(children.len(), BLANK);
            &mut heap
        };
        for (slot, &c) in megas.iter_mut().zip(children) {
            *slot = (self.reduce(c, cost, None), c);
        }
        megas.sort_by(|a, b| key(&a.0).total_cmp(&key(&b.0)));
        let (mut c, mut reach) = (0.0, 1.0);
        for (m, _) in megas.iter() {
            c += reach * m.cost;
            reach *= if is_and { m.p } else { 1.0 - m.p };
        }
        if let Some(o) = order {
            for (_, child) in megas.iter() {
                self.reduce(*child, cost, Some(o));
            }
        }
        let node = self.node(id);
        MegaTest {
            cost: c,
            p: match (node.exact, is_and) {
                (true, _) => node.p,
                (false, true) => reach,
                (false, false) => 1.0 - reach,
            },
            first: megas[0].0.first,
        }
    }

    /// The top-level items of candidate `k` as the depth-first algorithm
    /// sorts them among all candidates: its root, or the root's children
    /// when the root is an OR (spliced into Φ's top-level OR).
    pub fn top_items(&self, k: usize) -> &[NodeId] {
        let root = &self.candidates[k].root;
        match &self.node(*root).kind {
            FormulaKind::Junction(Junction::Or, c) => c,
            _ => std::slice::from_ref(root),
        }
    }

    fn emit(
        &mut self,
        c: &CandidateView<'a>,
        shapes: &Shapes,
        shape: Shape,
        parent: Option<NodeId>,
        candidate: usize,
    ) -> NodeId {
        let id = NodeId(self.nodes.len() as u32);
        match shape {
            Shape::Leaf(n) => {
                let node = &c.tree.nodes[n as usize];
                let NodeKind::Leaf { fact, .. } = node.kind else {
                    unreachable!("shapes of leaves are made from leaves")
                };
                let feature = c.ctx.belief.facts[fact as usize].key.feature;
                self.nodes.push(FormulaNode {
                    kind: FormulaKind::Leaf(Leaf {
                        handle: LeafHandle {
                            candidate: c.index,
                            node: n,
                        },
                        fact,
                        label: &node.label,
                        p: node.p,
                        cost: c.ctx.leaf_costs[feature.index()],
                        site: c.ctx.belief.fact_site(fact),
                        travel: travel(c.ctx.belief, fact),
                    }),
                    p: node.p,
                    exact: false,
                    parent,
                    candidate,
                });
            }
            Shape::Junction(j, kids, whole) => {
                // The engine's P of a node above a shared leaf is exact
                // over the shared facts (Π of the children is not).
                let exact = whole.filter(|&n| match &c.tree.inference {
                    Inference::Joint(joint) => joint.touches(n as usize),
                    _ => false,
                });
                self.nodes.push(FormulaNode {
                    kind: FormulaKind::Junction(j, Vec::new()),
                    p: 1.0,
                    exact: exact.is_some(),
                    parent,
                    candidate,
                });
                let ids: Vec<NodeId> = shapes
                    .children_of(kids)
                    .iter()
                    .map(|&k| self.emit(c, shapes, k, Some(id), candidate))
                    .collect();
                let ps = ids.iter().map(|&i| self.nodes[i.0 as usize].p);
                let p = match (exact, j) {
                    (Some(n), _) => c.tree.nodes[n as usize].p,
                    (None, Junction::And) => ps.product(),
                    (None, Junction::Or) => 1.0 - ps.map(|p| 1.0 - p).product::<f64>(),
                };
                let node = &mut self.nodes[id.0 as usize];
                node.p = p;
                node.kind = FormulaKind::Junction(j, ids);
            }
        }
        id
    }
}

impl Formula<'_> {
    fn write_node(&self, f: &mut std::fmt::Formatter<'_>, id: NodeId) -> std::fmt::Result {
        match &self.node(id).kind {
            FormulaKind::Leaf(l) => f.write_str(l.label),
            FormulaKind::Junction(j, children) => {
                let op = match j {
                    Junction::And => "and",
                    Junction::Or => "or",
                };
                write!(f, "({op}")?;
                for (i, &c) in children.iter().enumerate() {
                    f.write_str(if i == 0 { " " } else { ", " })?;
                    self.write_node(f, c)?;
                }
                f.write_str(")")
            }
        }
    }
}

/// One line per candidate: `object: formula`, leaves by label, e.g.
/// `cup-1: (and x0(cup-1), (or x2(cup-1), x3(cup-1)))`.
impl std::fmt::Display for Formula<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        for (k, c) in self.candidates.iter().enumerate() {
            if k > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{}: ", c.object)?;
            self.write_node(f, c.root)?;
        }
        Ok(())
    }
}
