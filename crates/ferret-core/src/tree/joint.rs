//! Exact P(candidate) when a tree's leaves are not independent (issue 13):
//! enumeration over the joint assignments of the facts they share.
//!
//! Two leaves are dependent when the facts they read, with the chains of
//! facts their priors are conditioned on, meet: the same fact in two leaves
//! (`<shape(?x) = cup>` and `<shape(?x) = garbage-can>`, which exclude each
//! other), or two facts conditioned on a common one. The facts of every
//! such leaf and their ancestors (an ancestral set of the domain's network
//! of priors, [`crate::network`]) are enumerated jointly; given an assignment of them the other
//! leaves are independent, so Eq. (2) over the tree, with the enumerated
//! leaves at 0 or 1, is exact, and the sum of it weighed by the assignment's
//! posterior is P(candidate). Readings enter through each fact's likelihood:
//! the posterior is over the joint, not per leaf. The same sums give every
//! node above an enumerated leaf its exact probability (a feature, a
//! sub-feature, the leaf itself when a decision elsewhere excludes its
//! value), which the strategies read below the root; nodes with no
//! enumerated leaf keep Eq. (2), exact for them.
//!
//! Limits: at most [`crate::network::MAX_JOINT_STATES`] joint assignments;
//! a tree over more falls back to Eq. (2) with independent leaves
//! ([`Inference::TooLarge`]).
//! Readings of facts outside the tree that are conditioned on a fact of it
//! (a descendant in the network, read for another candidate) are not used.

use ferret_lang::Domain;
use ferret_lang::model::Junction;

use super::{NodeKind, Tree};
use crate::belief::BeliefState;
use crate::network::Family;
use crate::truth::Truth;

/// How a tree's root probability is computed.
#[derive(Clone, Debug)]
pub(crate) enum Inference {
    /// No two leaves share a fact (directly or up their networks of
    /// conditioning facts): Eq. (2) is exact. Always so under
    /// [`crate::CheckMode::Perfect`], which keeps the paper's Eq. (2).
    Independent,
    /// Enumerate the shared facts. (Boxed: a candidate without sharing
    /// keeps a small tree, which the strategies' scans over all
    /// candidates feel.)
    Joint(Box<Joint>),
    /// Shared facts with more than [`crate::network::MAX_JOINT_STATES`]
    /// joint assignments: Eq. (2), an approximation.
    TooLarge,
}

/// The facts of one tree enumerated jointly.
#[derive(Clone, Debug)]
pub(crate) struct Joint {
    /// The facts and their parents.
    family: Family,
    /// For each node, the position in the family of the fact of a leaf
    /// that is enumerated.
    slot: Vec<Option<usize>>,
    /// For each node, whether an enumerated leaf lies at or below it.
    touches: Vec<bool>,
}

impl Inference {
    /// How to evaluate `tree`, from the facts its leaves read and their
    /// ancestors (linked at instantiation).
    pub fn of(tree: &Tree, domain: &Domain, belief: &BeliefState) -> Inference {
        let leaves: Vec<(usize, u32, Vec<u32>)> = tree
            .nodes
            .iter()
            .enumerate()
            .filter_map(|(n, node)| match node.kind {
                NodeKind::Leaf { fact, .. } => {
                    let family = Family::closure(domain, belief, &[fact]);
                    Some((n, fact, family.facts))
                }
                NodeKind::Junction(..) => None,
            })
            .collect();
        let mut uses: std::collections::BTreeMap<u32, u32> = Default::default();
        for (_, _, c) in &leaves {
            for &f in c {
                *uses.entry(f).or_default() += 1;
            }
        }
        let shared = |c: &[u32]| c.iter().any(|f| uses[f] > 1);
        let roots: Vec<u32> = leaves
            .iter()
            .filter(|(_, _, c)| shared(c))
            .map(|&(_, f, _)| f)
            .collect();
        if roots.is_empty() {
            return Inference::Independent;
        }
        let family = Family::closure(domain, belief, &roots);
        if family.states().is_none() {
            return Inference::TooLarge;
        }
        let mut slot = vec![None; tree.nodes.len()];
        let mut touches = vec![false; tree.nodes.len()];
        for (n, fact, c) in &leaves {
            if shared(c) {
                slot[*n] = family.position(*fact);
                let mut at = *n as u32;
                while at != super::NO_PARENT && !touches[at as usize] {
                    touches[at as usize] = true;
                    at = tree.nodes[at as usize].parent;
                }
            }
        }
        Inference::Joint(Box::new(Joint {
            family,
            slot,
            touches,
        }))
    }
}

impl Joint {
    /// Whether node `n` is at or above an enumerated leaf.
    pub fn touches(&self, n: usize) -> bool {
        self.touches[n]
    }

    /// P(the tree holds | every reading), summed over the joint
    /// assignments of the enumerated facts. With `decided`, leaves decided
    /// at a threshold are taken as certain, as Eq. (2) takes them: the
    /// assignments are conditioned on them, and the other leaves stand at
    /// their node probabilities; without, every leaf is at its posterior
    /// ([`Tree::match_probability`]). `None` when no assignment is possible
    /// (decisions contradicting the model), for the caller to fall back on.
    pub fn probability(
        &self,
        tree: &Tree,
        domain: &Domain,
        belief: &BeliefState,
        decided: bool,
    ) -> Option<f64> {
        self.marginals(tree, domain, belief, decided).map(|m| m[0])
    }

    /// P(node n holds | every reading) for every node at or above an
    /// enumerated leaf (the root included), as [`Joint::probability`] gives
    /// the root's, from the same enumeration; the other nodes' entries are
    /// 0 (their Eq. 2 value is exact: they share no fact). The strategies
    /// read a feature's probability below the root (the paper's feature
    /// and sub-feature choices), so these must be exact too.
    pub fn marginals(
        &self,
        tree: &Tree,
        domain: &Domain,
        belief: &BeliefState,
        decided: bool,
    ) -> Option<Vec<f64>> {
        // The parts with no enumerated leaf (children of a node with one),
        // at their probability, computed once.
        let fixed: Vec<f64> = (0..tree.nodes.len())
            .map(|n| {
                let parent = tree.nodes[n].parent;
                let needed = !self.touches[n]
                    && (parent == super::NO_PARENT || self.touches[parent as usize]);
                match (needed, decided) {
                    (false, _) => 0.0,
                    (true, true) => tree.nodes[n].p,
                    (true, false) => tree.probability(n as u32, domain, belief),
                }
            })
            .collect();
        // The decisions the assignments must agree with.
        let required: Vec<(usize, u32, bool)> = if decided {
            tree.nodes
                .iter()
                .enumerate()
                .filter_map(|(n, node)| match (&node.kind, self.slot[n], node.truth) {
                    (NodeKind::Leaf { wanted, .. }, Some(s), t) if t.is_decided() => {
                        Some((s, *wanted, t == Truth::True))
                    }
                    _ => None,
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut total = 0.0;
        let mut holds = vec![0.0; tree.nodes.len()];
        let mut values = vec![0.0; tree.nodes.len()];
        self.family.for_each(domain, belief, |assign, w| {
            if required
                .iter()
                .all(|&(s, v, want)| (assign[s] == v) == want)
            {
                total += w;
                self.value(tree, 0, assign, &fixed, &mut values);
                for (n, h) in holds.iter_mut().enumerate() {
                    if self.touches[n] {
                        *h += w * values[n];
                    }
                }
            }
        });
        (total > 0.0 && total.is_finite()).then(|| {
            for h in &mut holds {
                *h = (*h / total).clamp(0.0, 1.0);
            }
            holds
        })
    }

    /// P(node `n` holds | the assignment): an enumerated leaf holds or not,
    /// the rest is Eq. (2) over independent parts. Stores each touched
    /// node's value in `out`.
    fn value(&self, tree: &Tree, n: u32, assign: &[u32], fixed: &[f64], out: &mut [f64]) -> f64 {
        if !self.touches[n as usize] {
            return fixed[n as usize];
        }
        let v = match &tree.nodes[n as usize].kind {
            NodeKind::Leaf { wanted, .. } => match self.slot[n as usize] {
                Some(s) => f64::from(u8::from(assign[s] == *wanted)),
                None => fixed[n as usize],
            },
            NodeKind::Junction(Junction::And, c) => c
                .iter()
                .map(|&k| self.value(tree, k, assign, fixed, out))
                .product(),
            NodeKind::Junction(Junction::Or, c) => {
                1.0 - c
                    .iter()
                    .map(|&k| 1.0 - self.value(tree, k, assign, fixed, out))
                    .product::<f64>()
            }
        };
        out[n as usize] = v;
        v
    }
}
