//! Selection: which candidate, which feature, which sub-feature to check,
//! and whether to stop.
//!
//! The paper makes three choices at every step (Figure 1): the best
//! candidate, the best of its undecided features, and inside a complex
//! feature the best sub-feature, recursively. A [`Strategy`] makes them. Its
//! one required method scores an option; the three choices default to the
//! highest score, ties broken by [`Ties`] (at random from the engine's seed,
//! or first-declared). A strategy may override any choice to look at all
//! options together, may end the search ([`Strategy::stop`]) and may give
//! the engine a per-candidate key ([`Strategy::candidate_key`]) so that the
//! best candidate comes from an incremental index instead of a scan.
//!
//! Strategies that reason about the whole remaining search pick one leaf of
//! the residual [`Formula`] and let [`Steer`] drive the three choices to it
//! (a [`LeafChoice`]).
//!
//! The criteria shipped here, by [`NAMES`] (see [`by_name`]):
//!
//! | name | type | rule |
//! |---|---|---|
//! | `paper` | [`Probability`] | the paper's: most probable candidate, feature, sub-feature |
//! | `paper-ordered` | [`Steer`]`<`[`PaperOrdered`]`>` | the paper's candidate; inside it the depth-first order |
//! | `nearest` | [`Nearest`] | the cheapest next check, travel included |
//! | `ratio` | [`Steer`]`<`[`Ratio`]`>` | the depth-first algorithm on the residual formula |
//! | `utility` | [`Steer`]`<`[`Utility`]`>` | reward minus cost, with accept and give-up |
//! | `infogain` | [`Steer`]`<`[`InfoGain`]`>` | entropy reduction of the query's outcome per unit cost |
//! | `blackwell` | [`Blackwell`] | target probability × detection probability / cost (unique target) |

use ferret_lang::Domain;
use ferret_lang::model::Junction;
use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use ferret_lang::model::Rates;

use crate::engine::Checks;
use crate::tree::{NO_PARENT, NodeKind, Tree};
use crate::truth::Truth;
use crate::world::World;

mod blackwell;
mod formula;
mod infogain;
mod nearest;
mod paper;
mod ratio;
mod steer;
mod utility;

pub use blackwell::Blackwell;
pub use formula::{
    Formula, FormulaCandidate, FormulaKind, FormulaNode, Leaf, LeafHandle, MegaTest, NodeId,
    ratio_key,
};
pub use infogain::InfoGain;
pub use nearest::Nearest;
pub use paper::{PaperOrdered, Probability};
pub use ratio::Ratio;
pub use steer::{LeafChoice, LeafPick, Steer};
pub use utility::Utility;

/// The names of the core strategies, as [`by_name`] knows them.
pub const NAMES: &[&str] = &[
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "utility",
    "infogain",
    "blackwell",
];

/// The core strategy called `name` (one of [`NAMES`]), with default
/// settings (`utility`: [`Utility::default`]); `None` for another name.
pub fn by_name(name: &str) -> Option<Box<dyn Strategy>> {
    Some(match name {
        "paper" => Box::new(Probability),
        "paper-ordered" => Box::new(Steer::new(PaperOrdered)),
        "nearest" => Box::new(Nearest),
        "ratio" => Box::new(Steer::new(Ratio)),
        "utility" => Box::new(Steer::new(Utility::default())),
        "infogain" => Box::new(Steer::new(InfoGain)),
        "blackwell" => Box::new(Blackwell),
        _ => return None,
    })
}

/// What a strategy sees of the engine's state: read-only.
#[derive(Clone, Copy)]
pub struct Context<'a> {
    pub(crate) domain: &'a Domain,
    pub(crate) world: &'a World,
    pub(crate) leaf_costs: &'a [f64],
    pub(crate) decision: u32,
    pub(crate) checks: Checks,
    /// The sum of all candidates' match odds when the target is unique.
    pub(crate) unique_odds: Option<crate::engine::OddsTally>,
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

    /// How readings are weighed.
    pub fn checks(&self) -> Checks {
        self.checks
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
        &self.ctx.world.objects[self.object as usize].id
    }

    /// The candidate's index in the engine: its rank in perception order
    /// among all candidates ever made (stable for the engine's lifetime;
    /// [`crate::Engine::candidates`] lists them in this order).
    pub fn index(&self) -> u32 {
        self.index
    }

    /// The object's class.
    pub fn class(&self) -> &'a str {
        &self.ctx.world.objects[self.object as usize].class
    }

    /// The object's position, if known.
    pub fn at(&self) -> Option<Vec2> {
        self.ctx.world.objects[self.object as usize].at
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
                tally.share(crate::engine::match_odds(root.p, root.truth))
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

    /// P(f), Eq. (2) for a complex feature, the prior for a simple one.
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
            NodeKind::Leaf { fact, .. } => self.ctx.world.fact_site(*fact),
            NodeKind::Junction(..) => None,
        }
    }

    /// For a simple feature: the rates its check is believed to have, from
    /// the template's sensor model at the distance from the check's site to
    /// the object ([`Rates::PERFECT`] under [`Checks::Perfect`]). For a
    /// complex one: `None`.
    pub fn rates(&self) -> Option<Rates> {
        let NodeKind::Leaf { fact, .. } = &self.tree.nodes[self.node as usize].kind else {
            return None;
        };
        if self.ctx.checks == Checks::Perfect {
            return Some(Rates::PERFECT);
        }
        let world = self.ctx.world;
        let key = &world.facts[*fact as usize].key;
        let template = crate::world::simple(self.ctx.domain, key.feature).template();
        let object = key.args.first().and_then(|a| world.arg_position(a));
        let distance = world
            .fact_site(*fact)
            .zip(object)
            .map(|(s, o)| f64::from(s.distance(o)));
        Some(self.ctx.domain.sensor(template).at(distance))
    }

    /// For a simple feature: how many of its checks ended undecided (u);
    /// for a complex one, the sum over its open leaves.
    pub fn undecided_tries(&self) -> u32 {
        let mut total = 0;
        self.fold_open_leaves(0.0, |acc, _, fact| {
            total += self.ctx.world.facts[fact as usize].tries;
            acc
        });
        total
    }

    /// For a simple feature: how often it was checked (decided readings and
    /// undecided tries); for a complex one, the sum over its open leaves.
    pub fn checks(&self) -> u32 {
        let mut total = 0;
        self.fold_open_leaves(0.0, |acc, _, fact| {
            let f = &self.ctx.world.facts[fact as usize];
            total += f.tries + self.ctx.world.readings(fact) as u32;
            acc
        });
        total
    }

    /// For a simple feature: the declared cost of its observation action.
    /// For a complex one: the cheapest such cost among its open leaves.
    pub fn cost(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, _, fact| {
            let feature = self.ctx.world.facts[fact as usize].key.feature;
            acc.min(self.ctx.leaf_costs[feature.index()])
        })
    }

    /// For a simple feature: its declared cost plus the Euclidean travel
    /// from the robot to its site (no travel when either is unknown). For a
    /// complex one: the smallest such cost among its open leaves.
    pub fn step_cost(&self) -> f64 {
        self.fold_open_leaves(f64::INFINITY, |acc, view, fact| {
            let feature = self.ctx.world.facts[fact as usize].key.feature;
            let travel = travel(self.ctx.robot(), view.site());
            acc.min(travel + self.ctx.leaf_costs[feature.index()])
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

    /// The distance from `from` to the nearest site among its open leaves.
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

/// Euclidean distance from `robot` to `site`, 0 when either is unknown.
pub(crate) fn travel(robot: Option<Vec2>, site: Option<Vec2>) -> f64 {
    match (robot, site) {
        (Some(r), Some(s)) => f64::from(r.distance(s)),
        _ => 0.0,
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
        let index = match tied.len() {
            0 => 0,
            n => tied[self.among(n)],
        };
        Pick {
            index,
            score: scores.get(index).copied().unwrap_or(f64::NEG_INFINITY),
            tied: tied.len().max(1),
        }
    }

    /// Which of `n` tied options (in declaration order) to take: the first
    /// under [`TieBreak::First`] or when `n` is 1, else one drawn from the
    /// engine's generator. The engine's index and [`Ties::best`] share it,
    /// so the same ties draw the same numbers.
    pub fn among(&mut self, n: usize) -> usize {
        match (self.mode, n) {
            (TieBreak::First, _) | (_, 0 | 1) => 0,
            (TieBreak::Random, n) => self.rng.random_range(0..n),
        }
    }

    /// How ties are broken.
    pub fn mode(&self) -> TieBreak {
        self.mode
    }

    /// Whether score `s` ties the best score `max` in the sense of
    /// [`Ties::best`] (NaN counts as -∞; relative tolerance 1e-12).
    pub fn is_tied(max: f64, s: f64) -> bool {
        let clean = |s: f64| if s.is_nan() { f64::NEG_INFINITY } else { s };
        let (max, s) = (clean(max), clean(s));
        let eps = if max.is_finite() {
            1e-12 * max.abs().max(1.0)
        } else {
            0.0
        };
        s == max || (max - s) <= eps
    }
}

/// The best of `scores`; under [`Checks::Bayes`], among equal best scores,
/// the features checked least often: after an undecided check, another
/// observation location (a sibling leaf) before the same one again. (Under
/// [`Checks::Perfect`] ties are broken as the paper's engine breaks them.)
pub fn best_fresh(scores: &[f64], features: &[FeatureView<'_>], ties: &mut Ties<'_>) -> Pick {
    if features
        .first()
        .is_none_or(|f| f.ctx.checks == Checks::Perfect)
    {
        return ties.best(scores);
    }
    let max = scores.iter().copied().fold(
        f64::NEG_INFINITY,
        |m, s| {
            if s.is_nan() { m } else { m.max(s) }
        },
    );
    let tied: Vec<usize> = (0..scores.len())
        .filter(|&i| Ties::is_tied(max, scores[i]))
        .collect();
    let checks = |i: usize| features.get(i).map_or(0, FeatureView::checks);
    let fewest = tied.iter().map(|&i| checks(i)).min().unwrap_or(0);
    if tied.iter().all(|&i| checks(i) == fewest) {
        return ties.best(scores);
    }
    let fresh: Vec<f64> = (0..scores.len())
        .map(|i| {
            if tied.contains(&i) && checks(i) > fewest {
                f64::NEG_INFINITY
            } else {
                scores[i]
            }
        })
        .collect();
    let mut pick = ties.best(&fresh);
    pick.score = scores.get(pick.index).copied().unwrap_or(pick.score);
    pick
}

/// Under [`Checks::Bayes`], inside an `or` (such as the observation
/// locations of `marked`): when the strategy's pick was tried and came back
/// undecided every time, a sibling never checked goes first, the first
/// declared. The engine applies it to every strategy's sub-feature choice.
pub(crate) fn another_location(
    parent: &FeatureView<'_>,
    subs: &[FeatureView<'_>],
    pick: Pick,
) -> Pick {
    let bayes = parent.ctx.checks == Checks::Bayes;
    let chosen = subs.get(pick.index);
    if !bayes
        || parent.junction() != Some(Junction::Or)
        // Only a pick never read but tried: undecided every time.
        || chosen.is_none_or(|c| c.undecided_tries() == 0 || c.checks() > c.undecided_tries())
    {
        return pick;
    }
    match subs.iter().position(|s| s.checks() == 0) {
        Some(index) => Pick {
            index,
            tied: 1,
            ..pick
        },
        None => pick,
    }
}

/// How a strategy ends a search without a verified match.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// Answer the candidate at this index of the `candidates` slice given
    /// to [`Strategy::stop`], unverified ([`crate::Decision::Accepted`]).
    Accept(usize),
    /// End the search without an answer ([`crate::Failed::GaveUp`]).
    GiveUp,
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
        best_fresh(&scores, features, ties)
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
        best_fresh(&scores, subs, ties)
    }

    /// Whether to end the search now, before choosing a check: accept one
    /// of the checkable `candidates` unverified, or give up. Default: never.
    ///
    /// Consulted at every decision on the scan path, i.e. when at least one
    /// checkable candidate has no [`Strategy::candidate_key`]; a strategy
    /// that stops should give no keys.
    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        let _ = (candidates, ctx);
        None
    }

    /// The candidate's key for the engine's incremental index, or `None`
    /// (the default) to have every decision scan all candidates.
    ///
    /// **Contract.** The key must equal the score the strategy's
    /// [`Strategy::best_candidate`] would compare for this candidate (the
    /// higher the better, ties as in [`Ties::best`], among candidates in
    /// perception order), and may depend only on the candidate's own tree
    /// (truth values, probabilities, declared costs), on whether the robot's
    /// position is known and on which of its leaves have a site, never on
    /// the robot's position itself or on other candidates. The engine
    /// recomputes a candidate's key when a percept or report changes its
    /// tree, and every key when the robot's position first becomes known or
    /// an object gets its first position. When every checkable candidate
    /// has a key, the engine takes the best one from its index and calls
    /// neither [`Strategy::best_candidate`] nor [`Strategy::stop`]; the
    /// feature choices are made as usual.
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        let _ = candidate;
        None
    }
}

impl<S: Strategy + ?Sized> Strategy for Box<S> {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        (**self).score(choice)
    }
    fn name(&self) -> &str {
        (**self).name()
    }
    fn best_candidate(&mut self, candidates: &[CandidateView<'_>], ties: &mut Ties<'_>) -> Pick {
        (**self).best_candidate(candidates, ties)
    }
    fn best_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        features: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        (**self).best_feature(candidate, features, ties)
    }
    fn best_sub_feature(
        &mut self,
        candidate: &CandidateView<'_>,
        parent: &FeatureView<'_>,
        subs: &[FeatureView<'_>],
        ties: &mut Ties<'_>,
    ) -> Pick {
        (**self).best_sub_feature(candidate, parent, subs, ties)
    }
    fn stop(&mut self, candidates: &[CandidateView<'_>], ctx: Context<'_>) -> Option<Stop> {
        (**self).stop(candidates, ctx)
    }
    fn candidate_key(&mut self, candidate: &CandidateView<'_>) -> Option<f64> {
        (**self).candidate_key(candidate)
    }
}
