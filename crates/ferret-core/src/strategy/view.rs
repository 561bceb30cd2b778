//! The views a strategy reads the engine's state through: read-only
//! windows onto the belief, a candidate's tree and one of its features.

use ferret_lang::Domain;
use ferret_lang::model::{Junction, Rates};
use glam::Vec2;

use crate::belief::BeliefState;
use crate::config::CheckMode;
use crate::odds::{OddsTally, match_odds};
use crate::tree::{NO_PARENT, NodeKind, Tree};
use crate::truth::Truth;

/// Names one simple feature instance of one candidate in the engine: stable
/// for the engine's lifetime (the candidate's index in perception order and
/// the node's index in its tree). Returned by a [`super::LeafChoice`] to
/// steer the engine to that leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct LeafHandle {
    pub(crate) candidate: u32,
    pub(crate) node: u32,
}

impl LeafHandle {
    /// The candidate's index ([`CandidateView::index`]).
    pub fn candidate(&self) -> u32 {
        self.candidate
    }

    /// The node's index in the candidate's tree.
    pub fn node(&self) -> u32 {
        self.node
    }

    /// One integer naming the leaf: `candidate << 32 | node`.
    pub fn id(&self) -> u64 {
        (u64::from(self.candidate) << 32) | u64::from(self.node)
    }
}

/// What a strategy sees of the engine's state: read-only.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub(crate) domain: &'a Domain,
    pub(crate) belief: &'a BeliefState,
    pub(crate) leaf_costs: &'a [f64],
    pub(crate) decision: u32,
    pub(crate) check_mode: CheckMode,
    /// [`crate::EngineConfig::sensor_margin`]: the rates a leaf's check is
    /// believed to have are the declared ones with this margin.
    pub(crate) sensor_margin: f64,
    /// The sum of all candidates' match odds when the target is unique.
    pub(crate) unique_odds: Option<OddsTally>,
    /// Whether the candidates were chosen by the index or by their bounds
    /// (see [`Context::bounded`]).
    pub(crate) bounded: bool,
}

impl<'a> Context<'a> {
    /// The robot's last perceived position.
    pub fn robot(&self) -> Option<Vec2> {
        self.belief.robot
    }

    /// The domain.
    pub fn domain(&self) -> &'a Domain {
        self.domain
    }

    /// How readings are weighed.
    pub fn check_mode(&self) -> CheckMode {
        self.check_mode
    }

    /// Whether exactly one object is the target (the candidates'
    /// probabilities are renormalised: [`CandidateView::target_probability`]).
    pub fn unique_target(&self) -> bool {
        self.unique_odds.is_some()
    }

    /// The number of the decision being made (from 1): every call a
    /// strategy receives while one decision is made sees the same number,
    /// so a strategy may keep what it computed for that decision.
    pub fn decision(&self) -> u32 {
        self.decision
    }

    /// Whether this decision is made on part of the candidates rather than
    /// on all of them: the index's best by key
    /// ([`super::Strategy::candidate_key`], above
    /// [`super::Strategy::scan_up_to`] candidates), or those the
    /// strategy's bounds leave ([`super::Strategy::candidate_bound`], from
    /// [`super::Strategy::bound_from`] checkable candidates on). A strategy
    /// whose choice weighs several candidates together must then choose by
    /// each candidate's own score, as its keys and bounds promise.
    pub fn bounded(&self) -> bool {
        self.bounded
    }
}

/// A candidate object, as a strategy sees it.
#[derive(Clone, Copy)]
pub struct CandidateView<'a> {
    pub(crate) ctx: Context<'a>,
    pub(crate) tree: &'a Tree,
    pub(crate) object: u32,
    pub(crate) index: u32,
}

impl<'a> CandidateView<'a> {
    /// The object's id.
    pub fn object(&self) -> &'a str {
        &self.ctx.belief.objects[self.object as usize].id
    }

    /// The candidate's index in the engine: its rank in perception order
    /// among all candidates ever made (stable for the engine's lifetime;
    /// the engine's `candidates()` lists them in this order).
    pub fn index(&self) -> u32 {
        self.index
    }

    /// The object's class.
    pub fn class(&self) -> &'a str {
        &self.ctx.belief.objects[self.object as usize].class
    }

    /// The object's position, if known.
    pub fn at(&self) -> Option<Vec2> {
        self.ctx.belief.objects[self.object as usize].at
    }

    /// P(c), Eq. (1): the product of the probabilities of its undecided
    /// features (posteriors under noisy checks). Independent of the other
    /// candidates, whatever the target model.
    pub fn probability(&self) -> f64 {
        self.tree.root().p
    }

    /// The probability that this candidate is the object sought: P(c) for
    /// independent candidates; for a unique target its match odds
    /// P(c)/(1-P(c)) over the sum of all candidates' odds (the independent
    /// model conditioned on exactly one match, renormalised after every
    /// observation as in Blackwell's search).
    pub fn target_probability(&self) -> f64 {
        match self.ctx.unique_odds {
            None => self.probability(),
            Some(tally) => {
                let root = self.tree.root();
                tally.share(match_odds(root.p, root.truth))
            }
        }
    }

    /// The whole query for this candidate, as an `and` of its features.
    pub fn root(&self) -> FeatureView<'a> {
        FeatureView {
            ctx: self.ctx,
            tree: self.tree,
            node: 0,
            candidate: self.index,
        }
    }

    /// The distance from `from` to the nearest place where one of its
    /// undecided features can be checked.
    pub fn nearest(&self, from: Vec2) -> Option<f32> {
        self.root().nearest(from)
    }

    /// The context this view was made in.
    pub fn context(&self) -> Context<'a> {
        self.ctx
    }
}

/// A feature of a candidate, simple or complex, as a strategy sees it.
#[derive(Clone, Copy)]
pub struct FeatureView<'a> {
    pub(crate) ctx: Context<'a>,
    pub(crate) tree: &'a Tree,
    pub(crate) node: u32,
    pub(crate) candidate: u32,
}

impl<'a> FeatureView<'a> {
    /// A readable name, e.g. `marked(gb-1)` or `smell(cup-1) = ethanol`.
    pub fn label(&self) -> &'a str {
        &self.tree.nodes[self.node as usize].label
    }

    /// P(f): for a simple feature its prior (posterior once read); for a
    /// complex one Eq. (2), or under [`crate::CheckMode::Bayes`], when its
    /// leaves share facts with each other or with the rest of the
    /// candidate, the exact probability over the joint of those facts (the
    /// same enumeration as the candidate's P).
    pub fn probability(&self) -> f64 {
        self.tree.nodes[self.node as usize].p
    }

    /// The current truth value.
    pub fn truth(&self) -> Truth {
        self.tree.nodes[self.node as usize].truth
    }

    /// Whether it is undecided and still has a leaf that may be checked.
    pub fn is_open(&self) -> bool {
        self.tree.nodes[self.node as usize].open > 0
    }

    /// `Some(and/or)` for a complex feature, `None` for a simple one.
    pub fn junction(&self) -> Option<Junction> {
        match &self.tree.nodes[self.node as usize].kind {
            NodeKind::Leaf { .. } => None,
            NodeKind::Junction(j, _) => Some(*j),
        }
    }

    /// For a simple feature: the handle naming it (see [`LeafHandle`]).
    pub fn handle(&self) -> Option<LeafHandle> {
        match &self.tree.nodes[self.node as usize].kind {
            NodeKind::Leaf { .. } => Some(LeafHandle {
                candidate: self.candidate,
                node: self.node,
            }),
            NodeKind::Junction(..) => None,
        }
    }

    /// Whether the simple feature `leaf` is this feature or lies under it.
    pub fn contains(&self, leaf: LeafHandle) -> bool {
        if leaf.candidate != self.candidate || leaf.node as usize >= self.tree.nodes.len() {
            return false;
        }
        let mut n = leaf.node;
        while n != NO_PARENT {
            if n == self.node {
                return true;
            }
            n = self.tree.nodes[n as usize].parent;
        }
        false
    }

    /// The undecided sub-features that can still be checked.
    pub fn open_children(&self) -> Vec<FeatureView<'a>> {
        self.tree
            .children(self.node)
            .iter()
            .filter(|&&c| self.tree.nodes[c as usize].open > 0)
            .map(|&c| FeatureView { node: c, ..*self })
            .collect()
    }

    /// For a simple feature: where checking it takes the robot.
    pub fn site(&self) -> Option<Vec2> {
        match &self.tree.nodes[self.node as usize].kind {
            NodeKind::Leaf { fact, .. } => self.ctx.belief.fact_site(*fact),
            NodeKind::Junction(..) => None,
        }
    }

    /// For a simple feature: the rates its check is believed to have, from
    /// the template's sensor model at the distance from the check's site to
    /// the object, with the engine's margin ([`crate::believed_rates`]) ([`Rates::PERFECT`] under [`CheckMode::Perfect`]). For a
    /// complex one: `None`.
    pub fn rates(&self) -> Option<Rates> {
        let NodeKind::Leaf { fact, .. } = &self.tree.nodes[self.node as usize].kind else {
            return None;
        };
        if self.ctx.check_mode == CheckMode::Perfect {
            return Some(Rates::PERFECT);
        }
        let belief = self.ctx.belief;
        let key = &belief.facts[*fact as usize].key;
        let template = crate::belief::simple(self.ctx.domain, key.feature).template();
        let object = key.args.first().and_then(|a| belief.arg_position(a));
        let distance = belief
            .fact_site(*fact)
            .zip(object)
            .map(|(s, o)| f64::from(s.distance(o)));
        let declared = self.ctx.domain.sensor(template).at(distance);
        Some(crate::margin::believed_rates(
            declared,
            self.ctx.sensor_margin,
        ))
    }

    /// For a simple feature: how many of its checks ended undecided (u);
    /// for a complex one, the sum over its open leaves.
    pub fn undecided_tries(&self) -> u32 {
        let mut total = 0;
        self.fold_open_leaves(0.0, |acc, _, fact| {
            total += self.ctx.belief.facts[fact as usize].tries;
            acc
        });
        total
    }

    /// For a simple feature: how often it was checked (decided readings and
    /// undecided tries); for a complex one, the sum over its open leaves.
    pub fn times_checked(&self) -> u32 {
        let mut total = 0;
        self.fold_open_leaves(0.0, |acc, _, fact| {
            let f = &self.ctx.belief.facts[fact as usize];
            total += f.tries + self.ctx.belief.readings(fact) as u32;
            acc
        });
        total
    }

    /// For a simple feature: the declared cost of its observation action.
    /// For a complex one: the cheapest such cost among its open leaves.
    pub fn cost(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, _, fact| {
            let feature = self.ctx.belief.facts[fact as usize].key.feature;
            acc.min(self.ctx.leaf_costs[feature.index()])
        })
    }

    /// For a simple feature: its declared cost plus the travel from the
    /// robot to its site ([`FeatureView::travel`]). For a complex one: the
    /// smallest such cost among its open leaves.
    pub fn step_cost(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, _, fact| {
            let feature = self.ctx.belief.facts[fact as usize].key.feature;
            let travel = travel(self.ctx.belief, fact);
            acc.min(travel + self.ctx.leaf_costs[feature.index()])
        })
    }

    /// For a simple feature: what driving from the robot to its site
    /// costs: the world's path cost from the robot's position when it gave
    /// one ([`crate::Percept::PathCosts`]), else the straight line; 0 when
    /// the robot's position or the site is unknown. For a complex one: the
    /// least among its open leaves.
    pub fn travel(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, _, fact| {
            acc.min(travel(self.ctx.belief, fact))
        })
    }

    /// The open simple features under it (itself if simple and open), in
    /// declaration order.
    pub fn open_leaves(&self) -> Vec<FeatureView<'a>> {
        let mut out = Vec::new();
        self.fold_open_leaves(0.0, |acc, view, _| {
            out.push(view);
            acc
        });
        out
    }

    /// The straight-line distance from `from` to the nearest site among
    /// its open leaves (a point of the strategy's choosing, so no path cost
    /// applies: see [`FeatureView::travel`] for the robot's).
    pub fn nearest(&self, from: Vec2) -> Option<f32> {
        let best = self.fold_open_leaves(f64::INFINITY, |acc, view, _| match view.site() {
            Some(at) => acc.min(f64::from(at.distance(from))),
            None => acc,
        });
        best.is_finite().then_some(best as f32)
    }

    /// Folds `f` over the open leaves in declaration order.
    fn fold_open_leaves(
        &self,
        init: f64,
        mut f: impl FnMut(f64, FeatureView<'a>, u32) -> f64,
    ) -> f64 {
        let mut acc = init;
        let mut stack = vec![self.node];
        while let Some(n) = stack.pop() {
            let node = &self.tree.nodes[n as usize];
            if node.open == 0 {
                continue;
            }
            match &node.kind {
                NodeKind::Leaf { fact, .. } => {
                    acc = f(acc, FeatureView { node: n, ..*self }, *fact)
                }
                NodeKind::Junction(_, children) => stack.extend(children.iter().rev()),
            }
        }
        acc
    }
}

/// The travel the strategies count from the robot to where checking
/// `fact` takes it: the world's path cost from the robot's position when
/// it gave one, else the straight line, 0 when either end is unknown
/// ([`BeliefState::travel`]; every strategy's travel comes from here).
pub(crate) fn travel(belief: &BeliefState, fact: u32) -> f64 {
    belief.travel(fact)
}
