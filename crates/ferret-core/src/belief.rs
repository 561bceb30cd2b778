//! The engine's belief about the world (the paper's world model, not the
//! simulator's ground truth): perceived objects, the facts known about
//! them, observation locations and map sectors.
//!
//! This is the state the paper's monitoring process keeps. Facts are
//! interned: every leaf of every candidate's feature tree points at one
//! [`Fact`], and each fact lists the leaves that read it, so a new
//! observation touches exactly the leaves it is about.

use std::collections::{BTreeMap, BTreeSet};

use ferret_lang::Domain;
use ferret_lang::model::{FeatureId, FeatureKind, SimpleFeature, ValuePrior};
use glam::Vec2;

use crate::config::EngineConfig;
use crate::evidence::Evidence;
use crate::paths::{PathTable, PlaceKey, Undercut};

/// An argument of a fact, resolved to the world model.
///
/// Arguments are resolved by the type of the parameter they fill: a
/// `location` parameter takes an observation location (`OBJECT/lK`), any
/// other parameter a name (an object's id or a symbol), interned, so that a
/// symbol written in a query before the object of that name was perceived
/// still denotes it.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum ArgKey {
    /// An interned name: an object's id or any other symbol.
    Name(u32),
    /// Observation location `index` of object `object`.
    Location { object: u32, index: u32 },
}

/// A simple feature instance, e.g. `observed-mark(gb-1, gb-1/l2)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct FactKey {
    pub feature: FeatureId,
    pub args: Vec<ArgKey>,
}

/// The parameter type whose arguments are observation locations.
pub(crate) const LOCATION: &str = "location";

/// A leaf of a candidate's tree: candidate index and node index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct LeafRef {
    pub candidate: u32,
    pub node: u32,
}

/// What is known of one simple feature instance.
#[derive(Clone, Debug)]
pub(crate) struct Fact {
    pub key: FactKey,
    /// The decided readings and their likelihood; `None` before the first.
    pub evidence: Option<Box<Evidence>>,
    /// How many checks of this fact ended undecided.
    pub tries: u32,
    /// Where the robot stood at those undecided checks, when known, each
    /// place once.
    pub tried_at: Vec<Vec2>,
    /// A graded belief replacing the prior: P(value index = .0) = .1.
    pub belief: Option<(u32, f64)>,
    /// Leaves whose truth this fact decides.
    pub leaves: Vec<LeafRef>,
    /// Leaves whose prior is conditioned on this fact, directly or through
    /// a chain of conditional priors.
    pub dependents: Vec<LeafRef>,
    /// The facts this one's prior is conditioned on (its parents in the
    /// domain's network of priors, [`crate::network`]), in the order of its
    /// conditional prior, once [`BeliefState::link`] has run.
    pub parents: Vec<u32>,
}

/// A perceived object.
#[derive(Clone, Debug)]
pub(crate) struct Object {
    pub id: String,
    /// The interned name of `id`.
    pub name: u32,
    pub class: String,
    pub at: Option<Vec2>,
    /// Observation locations.
    pub viewpoints: Vec<Viewpoint>,
    /// Whether the world model chose the viewpoints (then their number is fixed).
    pub explicit_viewpoints: bool,
    /// The object's candidate, if its class fits the query.
    pub candidate: Option<u32>,
}

/// An observation location of an object.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Viewpoint {
    /// Chosen by the world model.
    Fixed(Vec2),
    /// Generated: on the circle around the object at this angle (radians),
    /// wherever the object is now.
    Around(f32),
}

/// A map sector that exploration may visit, possibly more than once: an
/// exploration may see only part of it.
#[derive(Clone, Debug)]
pub(crate) struct Sector {
    pub name: String,
    pub at: Vec2,
    /// How many explorations of it were reported.
    pub visits: u32,
    /// The fraction of its floor seen so far, as last reported
    /// ([`crate::Percept::Coverage`]); an exploration reported without one
    /// sets it to 1.
    pub coverage: f64,
    /// Whether its last exploration saw nothing new (its reported coverage
    /// did not grow).
    pub stalled: bool,
}

impl Sector {
    /// Whether exploring it again is pointless: covered to
    /// [`EngineConfig::explore_coverage`], explored
    /// [`EngineConfig::max_sector_visits`] times (the search stays
    /// bounded), or its last exploration saw nothing new (what the robot
    /// could not see, another visit would not see either).
    pub fn done(&self, config: &EngineConfig) -> bool {
        self.coverage >= config.explore_coverage
            || self.visits >= config.max_sector_visits
            || self.stalled
    }
}

/// What the engine believes of the world: the paper's world model, built
/// from percepts alone.
#[derive(Clone, Debug, Default)]
pub(crate) struct BeliefState {
    pub objects: Vec<Object>,
    pub by_id: BTreeMap<String, u32>,
    /// Interned names, by id.
    pub names: Vec<String>,
    pub name_index: BTreeMap<String, u32>,
    /// The object a name denotes, by name id.
    pub object_of_name: Vec<Option<u32>>,
    /// Radius of the circle generated viewpoints lie on.
    pub viewpoint_radius: f32,
    pub facts: Vec<Fact>,
    pub fact_index: BTreeMap<FactKey, u32>,
    pub sectors: Vec<Sector>,
    pub robot: Option<Vec2>,
    /// The travel costs the world last gave, until the robot moves.
    pub paths: Option<PathTable>,
    /// The world's costs between places ([`crate::Percept::PlaceCosts`]),
    /// by (from, to).
    pub legs: BTreeMap<(PlaceKey, PlaceKey), f64>,
    /// Every place a leg of `legs` starts or ends at.
    pub leg_places: BTreeSet<PlaceKey>,
}

impl BeliefState {
    /// Whether a sector remains to explore (or to cover further): what
    /// soft elimination waits for.
    pub fn unexplored(&self, config: &EngineConfig) -> bool {
        self.sectors.iter().any(|s| !s.done(config))
    }

    /// The fact for `key`, created (unknown) if new.
    pub fn intern(&mut self, key: FactKey) -> u32 {
        if let Some(&i) = self.fact_index.get(&key) {
            return i;
        }
        let i = self.facts.len() as u32;
        self.facts.push(Fact {
            key: key.clone(),
            evidence: None,
            tries: 0,
            tried_at: Vec::new(),
            belief: None,
            leaves: Vec::new(),
            dependents: Vec::new(),
            parents: Vec::new(),
        });
        self.fact_index.insert(key, i);
        i
    }

    /// The id of name `name`, interned if new.
    pub fn name(&mut self, name: &str) -> u32 {
        if let Some(&n) = self.name_index.get(name) {
            return n;
        }
        let n = self.names.len() as u32;
        self.names.push(name.to_owned());
        self.name_index.insert(name.to_owned(), n);
        self.object_of_name.push(None);
        n
    }

    /// The object called `id`.
    pub fn object(&self, id: &str) -> Option<u32> {
        self.by_id.get(id).copied()
    }

    /// Parses an observation location's name `OBJECT/lK` (K from 1):
    /// the object's index and the location index, if the object exists.
    pub fn parse_location(&self, name: &str) -> Option<(u32, u32)> {
        let (obj, k) = name.rsplit_once("/l")?;
        let k: u32 = k.parse().ok().filter(|&k| k >= 1 && !k_has_sign(name))?;
        Some((self.object(obj)?, k - 1))
    }

    /// Resolves a percept's argument `name` for a parameter of type `ty`;
    /// `None` for a location that does not exist.
    pub fn resolve(&mut self, ty: &str, name: &str) -> Option<ArgKey> {
        if ty == LOCATION {
            let (object, index) = self.parse_location(name)?;
            let have = self.objects[object as usize].viewpoints.len() as u32;
            (index < have).then_some(ArgKey::Location { object, index })
        } else {
            Some(ArgKey::Name(self.name(name)))
        }
    }

    /// The name of a fact argument, as percepts and actions write it.
    pub fn arg_name(&self, arg: &ArgKey) -> String {
        match arg {
            ArgKey::Name(n) => self.names[*n as usize].clone(),
            ArgKey::Location { object, index } => {
                location_name(&self.objects[*object as usize].id, *index)
            }
        }
    }

    /// The object a fact argument denotes, if any.
    pub fn arg_object(&self, arg: &ArgKey) -> Option<u32> {
        match arg {
            ArgKey::Name(n) => self.object_of_name[*n as usize],
            ArgKey::Location { .. } => None,
        }
    }

    /// Where a fact argument is, if it is a place.
    pub fn arg_position(&self, arg: &ArgKey) -> Option<Vec2> {
        match arg {
            ArgKey::Name(_) => self
                .arg_object(arg)
                .and_then(|o| self.objects[o as usize].at),
            ArgKey::Location { object, index } => self.viewpoint(*object, *index),
        }
    }

    /// Where observation location `index` of `object` is now.
    pub fn viewpoint(&self, object: u32, index: u32) -> Option<Vec2> {
        let obj = &self.objects[object as usize];
        match obj.viewpoints.get(index as usize)? {
            Viewpoint::Fixed(at) => Some(*at),
            Viewpoint::Around(angle) => obj
                .at
                .map(|c| c + self.viewpoint_radius * Vec2::from_angle(*angle)),
        }
    }

    /// Where checking a fact takes the robot: its first location argument
    /// with a known position, else its first object argument with one.
    pub fn fact_site(&self, fact: u32) -> Option<Vec2> {
        let arg = self.first_arg(fact, |a| self.arg_position(a).is_some())?;
        self.arg_position(arg)
    }

    /// What driving from the robot to where checking `fact` takes it
    /// costs: the world's path cost from the robot's position when it gave
    /// one, else the straight line; 0 when the robot's position or the
    /// place is unknown. The place is [`BeliefState::fact_site`]'s choice,
    /// the first location argument, else the first object argument, that
    /// the engine can place, a path cost placing it as well as a position
    /// (so that a world may give costs to places it gives no positions).
    pub fn travel(&self, fact: u32) -> f64 {
        let Some(robot) = self.robot else {
            return 0.0;
        };
        self.placed_arg(fact)
            .and_then(|a| self.leg(robot, self.arg_place(a), self.arg_position(a)))
            .unwrap_or(0.0)
    }

    /// The argument whose place checking `fact` takes the robot to, as
    /// [`BeliefState::travel`] measures it: the first location argument,
    /// else the first object argument, that the engine can place (a
    /// position, or a path cost from the robot's position).
    fn placed_arg(&self, fact: u32) -> Option<&ArgKey> {
        let costed = |a: &ArgKey| {
            let table = self.paths.as_ref();
            self.robot
                .zip(self.arg_place(a))
                .is_some_and(|(r, p)| table.and_then(|t| t.cost(r, p)).is_some())
        };
        self.first_arg(fact, |a| self.arg_position(a).is_some() || costed(a))
    }

    /// `fact`'s first location argument that `keep` keeps, else its first
    /// object argument that it keeps.
    fn first_arg(&self, fact: u32, keep: impl Fn(&ArgKey) -> bool) -> Option<&ArgKey> {
        let args = &self.facts[fact as usize].key.args;
        let first = |want_location: bool| {
            args.iter()
                .filter(|a| matches!(a, ArgKey::Location { .. }) == want_location)
                .find(|a| keep(a))
        };
        first(true).or_else(|| first(false))
    }

    /// What driving from the robot to sector `sector`'s point costs, as
    /// [`BeliefState::travel`] counts it.
    pub fn sector_travel(&self, sector: u32) -> f64 {
        let Some(robot) = self.robot else {
            return 0.0;
        };
        let at = self.sectors[sector as usize].at;
        self.leg(robot, Some(PlaceKey::Sector(sector)), Some(at))
            .unwrap_or(0.0)
    }

    /// How far the world's path costs from `robot` may undercut straight
    /// lines ([`Undercut`]); [`Undercut::NONE`] without them.
    pub fn undercut(&self, robot: Vec2) -> Undercut {
        self.paths
            .as_ref()
            .filter(|t| t.from == robot)
            .map_or(Undercut::NONE, |t| t.undercut)
    }

    /// The one rule of travel: the world's cost to `place` from `robot`
    /// if it gave one, else the straight line to `at`; `None` when
    /// neither is known.
    fn leg(&self, robot: Vec2, place: Option<PlaceKey>, at: Option<Vec2>) -> Option<f64> {
        let given = place.and_then(|p| self.paths.as_ref()?.cost(robot, p));
        given.or_else(|| at.map(|at| f64::from(robot.distance(at))))
    }

    /// The place checking `fact` takes the robot to, as
    /// [`BeliefState::travel`] chooses it (the first location argument, else
    /// the first object argument, with a position or a path cost from the
    /// robot); with no such argument, the first place argument (which then
    /// only a [`crate::Percept::PlaceCosts`] leg can place).
    pub fn fact_place(&self, fact: u32) -> Option<PlaceKey> {
        let arg = self
            .placed_arg(fact)
            .or_else(|| self.first_arg(fact, |a| self.arg_place(a).is_some()))?;
        self.arg_place(arg)
    }

    /// The place checking `fact` takes the robot to when the world's costs
    /// place it (a path cost from the robot, or a leg to or from it):
    /// then it is a place of its own, even at no cost from the robot.
    pub fn costed_place(&self, fact: u32) -> Option<PlaceKey> {
        let p = self.fact_place(fact)?;
        let from_robot = self
            .robot
            .and_then(|r| self.paths.as_ref()?.cost(r, p))
            .is_some();
        (from_robot || self.leg_places.contains(&p)).then_some(p)
    }

    /// The world's cost of driving from place `from` to place `to`: the
    /// leg given, else the leg back; `None` when neither was given.
    pub fn leg_between(&self, from: PlaceKey, to: PlaceKey) -> Option<f64> {
        if from == to {
            return Some(0.0);
        }
        self.legs
            .get(&(from, to))
            .or_else(|| self.legs.get(&(to, from)))
            .copied()
    }

    /// The place a fact argument denotes, if it is one.
    pub fn arg_place(&self, arg: &ArgKey) -> Option<PlaceKey> {
        match arg {
            ArgKey::Name(_) => self.arg_object(arg).map(PlaceKey::Object),
            &ArgKey::Location { object, index } => Some(PlaceKey::Location { object, index }),
        }
    }

    /// Makes sure object `o` has at least `count` observation locations
    /// (unless the world model fixed them) and returns how many a
    /// `locations(?x, count)` generator binds: all the fixed ones, or `count`.
    ///
    /// Generated locations lie on a circle around the object, evenly spaced,
    /// the first one on the side facing the robot (as seen when generated).
    pub fn ensure_viewpoints(&mut self, o: u32, count: u32) -> u32 {
        let robot = self.robot;
        let obj = &mut self.objects[o as usize];
        if obj.explicit_viewpoints {
            return obj.viewpoints.len() as u32;
        }
        if obj.viewpoints.len() as u32 >= count {
            return count;
        }
        let start = match (obj.at, robot) {
            (Some(at), Some(r)) if r.distance_squared(at) > 0.0 => (r - at).to_angle(),
            _ => 0.0,
        };
        // Why regenerate all: points spaced for a smaller count would
        // crowd; generation happens before any leaf refers to them.
        obj.viewpoints = (0..count)
            .map(|k| Viewpoint::Around(start + std::f32::consts::TAU * k as f32 / count as f32))
            .collect();
        count
    }

    /// P(fact `fact` takes value `value` | its parents take values `on`):
    /// the domain's (conditional) prior, or the graded belief that replaces
    /// it. `on` is `None` for a fact without linked parents; a conditional
    /// prior is then marginalised over its conditioning features' priors,
    /// taken as independent.
    pub fn cpt(&self, domain: &Domain, fact: u32, value: u32, on: Option<&[u32]>) -> f64 {
        let f = &self.facts[fact as usize];
        let feature = simple(domain, f.key.feature);
        if let Some((v, p)) = f.belief {
            return spread(p, v == value, feature.values().len());
        }
        match &feature.priors()[value as usize] {
            ValuePrior::Fixed(p) => *p,
            ValuePrior::Given(g) => {
                let sizes: Vec<u32> = g
                    .on()
                    .iter()
                    .map(|c| simple(domain, c.feature()).values().len() as u32)
                    .collect();
                match on {
                    Some(values) => g.case(values, &sizes),
                    None => {
                        let weights: Vec<Vec<f64>> = g
                            .on()
                            .iter()
                            .map(|c| unconditional(domain, c.feature()))
                            .collect();
                        let mut total = 0.0;
                        let mut values = vec![0u32; sizes.len()];
                        for (i, &p) in g.cases().iter().enumerate() {
                            let mut rest = i;
                            for k in (0..sizes.len()).rev() {
                                values[k] = (rest % sizes[k].max(1) as usize) as u32;
                                rest /= sizes[k].max(1) as usize;
                            }
                            let w: f64 = values
                                .iter()
                                .zip(&weights)
                                .map(|(&v, ws)| ws.get(v as usize).copied().unwrap_or(0.0))
                                .product();
                            total += w * p;
                        }
                        total
                    }
                }
            }
        }
    }

    /// How many decided readings fact `fact` has taken.
    pub fn readings(&self, fact: u32) -> usize {
        self.facts[fact as usize]
            .evidence
            .as_ref()
            .map_or(0, |e| e.readings.len())
    }

    /// The likelihood of `fact`'s readings under value `value` (1 before
    /// any reading).
    pub fn likelihood(&self, fact: u32, value: u32) -> f64 {
        self.facts[fact as usize]
            .evidence
            .as_ref()
            .map_or(1.0, |e| e.lik.get(value as usize).copied().unwrap_or(0.0))
    }

    /// Interns the facts `fact`'s prior is conditioned on, directly or
    /// not, and links each fact to its parents; returns those ancestors.
    /// The checker refuses cyclic conditioning; a fact met again is not
    /// walked twice, so the walk ends whatever it is given.
    pub fn link(&mut self, domain: &Domain, fact: u32) -> Vec<u32> {
        let mut ancestors: Vec<u32> = Vec::new();
        let mut todo = vec![fact];
        while let Some(at) = todo.pop() {
            let parents = self.parents_of(domain, at);
            for &p in &parents {
                if p != fact && !ancestors.contains(&p) {
                    ancestors.push(p);
                    todo.push(p);
                }
            }
            // A parent that is the fact itself (a cycle the checker would
            // have refused) is dropped, so evaluation always ends.
            self.facts[at as usize].parents = parents.into_iter().filter(|&p| p != fact).collect();
        }
        ancestors
    }

    /// The facts the conditional priors of `fact` depend on, interned, in
    /// order; none when its priors are unconditional. (The checker makes
    /// every conditional prior of one feature name the same facts.)
    fn parents_of(&mut self, domain: &Domain, fact: u32) -> Vec<u32> {
        let key = &self.facts[fact as usize].key;
        let Some(g) = simple(domain, key.feature)
            .priors()
            .iter()
            .find_map(|p| match p {
                ValuePrior::Given(g) => Some(g),
                ValuePrior::Fixed(_) => None,
            })
        else {
            return Vec::new();
        };
        let keys: Vec<FactKey> = g
            .on()
            .iter()
            .map(|c| FactKey {
                feature: c.feature(),
                args: c
                    .args()
                    .iter()
                    .filter_map(|&i| key.args.get(i).cloned())
                    .collect(),
            })
            .collect();
        keys.into_iter().map(|k| self.intern(k)).collect()
    }
}

/// The priors of `feature`'s values, a conditional one counted as uniform.
fn unconditional(domain: &Domain, feature: FeatureId) -> Vec<f64> {
    let priors = &simple(domain, feature).priors();
    let n = priors.len();
    priors
        .iter()
        .map(|p| match p {
            ValuePrior::Fixed(p) => *p,
            ValuePrior::Given(_) => 1.0 / n as f64,
        })
        .collect()
}

/// P(value) from a belief `p` about one value among `n`: `p` for that value,
/// the rest shared equally by the others.
fn spread(p: f64, same: bool, n: usize) -> f64 {
    if same {
        p
    } else if n > 1 {
        (1.0 - p) / (n - 1) as f64
    } else {
        0.0
    }
}

/// The simple feature `id`. Facts are only ever made of simple features.
pub(crate) fn simple(domain: &Domain, id: FeatureId) -> &SimpleFeature {
    match &domain.feature(id).kind() {
        FeatureKind::Simple(s) => s,
        FeatureKind::Complex(_) => unreachable!("facts are made of simple features only"),
    }
}

/// The name of observation location `index` (from 0) of object `object`: `gb-1/l1`.
pub(crate) fn location_name(object: &str, index: u32) -> String {
    format!("{object}/l{}", index + 1)
}

/// Whether the location index of `name` is written with a sign (`l+1`),
/// which is not the canonical spelling.
fn k_has_sign(name: &str) -> bool {
    name.rsplit_once("/l")
        .is_some_and(|(_, k)| k.starts_with('+') || k.starts_with('0'))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A leg given one way stands for the way back until that is given;
    /// staying put costs nothing; no leg, no cost.
    #[test]
    fn a_leg_given_one_way_stands_for_the_way_back_unless_that_is_given() {
        let mut b = BeliefState::default();
        let (a, c) = (PlaceKey::Object(0), PlaceKey::Sector(1));
        assert_eq!(b.leg_between(a, c), None);
        b.legs.insert((a, c), 7.0);
        assert_eq!(
            (b.leg_between(a, c), b.leg_between(c, a)),
            (Some(7.0), Some(7.0))
        );
        b.legs.insert((c, a), 9.0);
        assert_eq!(
            (b.leg_between(a, c), b.leg_between(c, a)),
            (Some(7.0), Some(9.0))
        );
        assert_eq!(b.leg_between(a, a), Some(0.0));
    }
}
