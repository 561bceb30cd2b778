//! Selection: which candidate, which feature, which sub-feature to check.
//!
//! The paper makes three choices at every step (Figure 1): the best
//! candidate, the best of its undecided features, and inside a complex
//! feature the best sub-feature, recursively. A [`Strategy`] makes them. Its
//! one required method scores an option; the three choices default to the
//! highest score, ties broken by [`Ties`] (at random from the engine's seed,
//! or first-declared). A strategy may override any choice to look at all
//! options together.
//!
//! Two criteria ship here: [`Probability`], the paper's (Eq. 1 and 2), and
//! [`Nearest`], the distance criterion it discusses.

use ferret_lang::Domain;
use ferret_lang::model::Junction;
use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use crate::tree::{NodeKind, Tree};
use crate::truth::Truth;
use crate::world::World;

/// What a strategy sees of the engine's state: read-only.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub(crate) domain: &'a Domain,
    pub(crate) world: &'a World,
    pub(crate) leaf_costs: &'a [f64],
}

impl<'a> Context<'a> {
    /// The robot's last perceived position.
    pub fn robot(&self) -> Option<Vec2> {
        self.world.robot
    }

    /// The domain.
    pub fn domain(&self) -> &'a Domain {
        self.domain
    }
}

/// A candidate object, as a strategy sees it.
#[derive(Clone, Copy)]
pub struct CandidateView<'a> {
    pub(crate) ctx: Context<'a>,
    pub(crate) tree: &'a Tree,
    pub(crate) object: u32,
}

impl<'a> CandidateView<'a> {
    /// The object's id.
    pub fn object(&self) -> &'a str {
        &self.ctx.world.objects[self.object as usize].id
    }

    /// The object's class.
    pub fn class(&self) -> &'a str {
        &self.ctx.world.objects[self.object as usize].class
    }

    /// The object's position, if known.
    pub fn at(&self) -> Option<Vec2> {
        self.ctx.world.objects[self.object as usize].at
    }

    /// P(c), Eq. (1): the product of the probabilities of its undecided features.
    pub fn probability(&self) -> f64 {
        self.tree.root().p
    }

    /// The whole query for this candidate, as an `and` of its features.
    pub fn root(&self) -> FeatureView<'a> {
        FeatureView {
            ctx: self.ctx,
            tree: self.tree,
            node: 0,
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
}

impl<'a> FeatureView<'a> {
    /// A readable name, e.g. `marked(gb-1)` or `smell(cup-1) = ethanol`.
    pub fn label(&self) -> &'a str {
        &self.tree.nodes[self.node as usize].label
    }

    /// P(f), Eq. (2) for a complex feature, the prior for a simple one.
    pub fn probability(&self) -> f64 {
        self.tree.nodes[self.node as usize].p
    }

    /// The current truth value.
    pub fn truth(&self) -> Truth {
        self.tree.nodes[self.node as usize].truth
    }

    /// `Some(and/or)` for a complex feature, `None` for a simple one.
    pub fn junction(&self) -> Option<Junction> {
        match &self.tree.nodes[self.node as usize].kind {
            NodeKind::Leaf { .. } => None,
            NodeKind::Junction(j, _) => Some(*j),
        }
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
            NodeKind::Leaf { fact, .. } => self.ctx.world.fact_site(*fact),
            NodeKind::Junction(..) => None,
        }
    }

    /// For a simple feature: the declared cost of its observation action.
    /// For a complex one: the cheapest such cost among its open leaves.
    pub fn cost(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, _, fact| {
            let feature = self.ctx.world.facts[fact as usize].key.feature;
            acc.min(self.ctx.leaf_costs[feature.0 as usize])
        })
    }

    /// The distance from `from` to the nearest site among its open leaves.
    pub fn nearest(&self, from: Vec2) -> Option<f32> {
        let best = self.fold_open_leaves(f64::INFINITY, |acc, view, _| match view.site() {
            Some(at) => acc.min(f64::from(at.distance(from))),
            None => acc,
        });
        best.is_finite().then_some(best as f32)
    }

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

/// One option to score.
#[derive(Clone, Copy)]
pub enum Choice<'v, 'a> {
    /// A candidate, in the choice of the best candidate.
    Candidate(&'v CandidateView<'a>),
    /// One of the candidate's undecided query features.
    Feature {
        /// The candidate chosen.
        candidate: &'v CandidateView<'a>,
        /// The feature to score.
        feature: &'v FeatureView<'a>,
    },
    /// One sub-feature of a complex feature.
    SubFeature {
        /// The candidate chosen.
        candidate: &'v CandidateView<'a>,
        /// The complex feature being checked.
        parent: &'v FeatureView<'a>,
        /// The sub-feature to score.
        feature: &'v FeatureView<'a>,
    },
}

/// How ties between equal best scores are broken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TieBreak {
    /// Uniformly at random, from the engine's seeded generator (the paper:
    /// "gb-2 is randomly selected").
    #[default]
    Random,
    /// The first option in declaration / perception order.
    First,
}

/// The outcome of one choice.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pick {
    /// Index of the chosen option.
    pub index: usize,
    /// Its score.
    pub score: f64,
    /// How many options shared the best score (1: no tie).
    pub tied: usize,
}

/// Breaks ties; handed to strategies by the engine.
pub struct Ties<'r> {
    pub(crate) rng: &'r mut ChaCha8Rng,
    pub(crate) mode: TieBreak,
}

impl Ties<'_> {
    /// The best of `scores` (NaN counts as the worst); equal scores within a
    /// relative 1e-12 are tied. `scores` must not be empty.
    pub fn best(&mut self, scores: &[f64]) -> Pick {
        let clean = |s: f64| if s.is_nan() { f64::NEG_INFINITY } else { s };
        let max = scores
            .iter()
            .copied()
            .map(clean)
            .fold(f64::NEG_INFINITY, f64::max);
        let eps = if max.is_finite() {
            1e-12 * max.abs().max(1.0)
        } else {
            0.0
        };
        let tied: Vec<usize> = (0..scores.len())
            .filter(|&i| {
                let s = clean(scores[i]);
                s == max || (max - s) <= eps
            })
            .collect();
        let index = match (self.mode, tied.len()) {
            (_, 0) => 0,
            (TieBreak::First, _) | (_, 1) => tied[0],
            (TieBreak::Random, n) => tied[self.rng.random_range(0..n)],
        };
        Pick {
            index,
            score: scores.get(index).copied().unwrap_or(f64::NEG_INFINITY),
            tied: tied.len().max(1),
        }
    }
}

/// A selection criterion. Only [`Strategy::score`] is required.
pub trait Strategy {
    /// Scores one option; the higher the better.
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64;

    /// A short name for traces and reports.
    fn name(&self) -> &str {
        "custom"
    }

    /// Chooses among the candidates that can still be checked (never empty).
    fn best_candidate(&mut self, candidates: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        let scores: Vec<f64> = candidates
            .iter()
            .map(|c| self.score(&Choice::Candidate(c)))
            .collect();
        ties.best(&scores)
    }

    /// Chooses among a candidate's undecided, checkable query features (never empty).
    fn best_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        features: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let scores: Vec<f64> = features
            .iter()
            .map(|feature| self.score(&Choice::Feature { candidate, feature }))
            .collect();
        ties.best(&scores)
    }

    /// Chooses among the undecided, checkable sub-features of a complex feature (never empty).
    fn best_sub_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        parent: &FeatureView<'_>,
        subs: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        let scores: Vec<f64> = subs
            .iter()
            .map(|feature| {
                self.score(&Choice::SubFeature {
                    candidate,
                    parent,
                    feature,
                })
            })
            .collect();
        ties.best(&scores)
    }
}

/// The paper's criterion: the most probable candidate (Eq. 1), then its most
/// probable undecided feature and sub-feature (Eq. 2).
#[derive(Clone, Copy, Debug, Default)]
pub struct Probability;

impl Strategy for Probability {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        match choice {
            Choice::Candidate(c) => c.probability(),
            Choice::Feature { feature, .. } | Choice::SubFeature { feature, .. } => {
                feature.probability()
            }
        }
    }

    fn name(&self) -> &str {
        "paper"
    }
}

/// The distance criterion: the candidate, feature and sub-feature whose
/// nearest observation location is closest to the robot. Options whose
/// location is unknown come last.
#[derive(Clone, Copy, Debug, Default)]
pub struct Nearest;

impl Strategy for Nearest {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        let distance = match choice {
            Choice::Candidate(c) => c.root().nearest_from_robot(),
            Choice::Feature { feature, .. } | Choice::SubFeature { feature, .. } => {
                feature.nearest_from_robot()
            }
        };
        distance.map_or(f64::NEG_INFINITY, |d| -f64::from(d))
    }

    fn name(&self) -> &str {
        "nearest"
    }
}

impl FeatureView<'_> {
    fn nearest_from_robot(&self) -> Option<f32> {
        self.ctx.robot().and_then(|r| self.nearest(r))
    }
}
