//! The engine's world model: perceived objects, the facts known about them,
//! observation locations and map sectors.
//!
//! This is the state the paper's monitoring process keeps. Facts are
//! interned: every leaf of every candidate's feature tree points at one
//! [`Fact`], and each fact lists the leaves that read it, so a new
//! observation touches exactly the leaves it is about.

use std::collections::BTreeMap;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureId, FeatureKind, SimpleFeature, ValuePrior};
use glam::Vec2;

/// An argument of a fact, resolved to the world model.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum ArgKey {
    /// A perceived object, by index.
    Object(u32),
    /// Observation location `index` of object `object`.
    Location { object: u32, index: u32 },
    /// Any other symbol.
    Symbol(String),
}

/// A simple feature instance, e.g. `observed-mark(gb-1, gb-1/l2)`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) struct FactKey {
    pub feature: FeatureId,
    pub args: Vec<ArgKey>,
}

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
    /// The observed value, as an index into the feature's values.
    pub value: Option<u32>,
    /// How many checks of this fact ended undecided.
    pub tries: u32,
    /// A graded belief replacing the prior: P(value index = .0) = .1.
    pub belief: Option<(u32, f64)>,
    /// Leaves whose truth this fact decides.
    pub leaves: Vec<LeafRef>,
    /// Leaves whose prior is conditioned on this fact.
    pub dependents: Vec<LeafRef>,
}

/// A perceived object.
#[derive(Clone, Debug)]
pub(crate) struct Object {
    pub id: String,
    pub class: String,
    pub at: Option<Vec2>,
    /// Observation locations; `None` entries when the object's position is unknown.
    pub viewpoints: Vec<Option<Vec2>>,
    /// Whether the world model chose the viewpoints (then their number is fixed).
    pub explicit_viewpoints: bool,
    /// The object's candidate, if its class fits the query.
    pub candidate: Option<u32>,
}

/// A map sector that exploration may visit.
#[derive(Clone, Debug)]
pub(crate) struct Sector {
    pub name: String,
    pub at: Vec2,
    pub visited: bool,
}

/// The world model.
#[derive(Clone, Debug, Default)]
pub(crate) struct World {
    pub objects: Vec<Object>,
    pub by_id: BTreeMap<String, u32>,
    pub facts: Vec<Fact>,
    pub fact_index: BTreeMap<FactKey, u32>,
    pub sectors: Vec<Sector>,
    pub robot: Option<Vec2>,
}

impl World {
    /// The fact for `key`, created (unknown) if new.
    pub fn intern(&mut self, key: FactKey) -> u32 {
        if let Some(&i) = self.fact_index.get(&key) {
            return i;
        }
        let i = self.facts.len() as u32;
        self.facts.push(Fact {
            key: key.clone(),
            value: None,
            tries: 0,
            belief: None,
            leaves: Vec::new(),
            dependents: Vec::new(),
        });
        self.fact_index.insert(key, i);
        i
    }

    /// Resolves a name used as a fact argument: an object id, a location
    /// name `OBJECT/lK` (K from 1), or else a symbol.
    pub fn arg_key(&self, name: &str) -> ArgKey {
        if let Some(&o) = self.by_id.get(name) {
            return ArgKey::Object(o);
        }
        if let Some((obj, k)) = name.rsplit_once("/l")
            && let (Some(&o), Ok(k)) = (self.by_id.get(obj), k.parse::<u32>())
            && k >= 1
        {
            return ArgKey::Location {
                object: o,
                index: k - 1,
            };
        }
        ArgKey::Symbol(name.to_owned())
    }

    /// The name of a fact argument, as percepts and actions write it.
    pub fn arg_name(&self, arg: &ArgKey) -> String {
        match arg {
            ArgKey::Object(o) => self.objects[*o as usize].id.clone(),
            ArgKey::Location { object, index } => {
                location_name(&self.objects[*object as usize].id, *index)
            }
            ArgKey::Symbol(s) => s.clone(),
        }
    }

    /// Where a fact argument is, if it is a place.
    pub fn arg_position(&self, arg: &ArgKey) -> Option<Vec2> {
        match arg {
            ArgKey::Object(o) => self.objects[*o as usize].at,
            ArgKey::Location { object, index } => self.objects[*object as usize]
                .viewpoints
                .get(*index as usize)
                .copied()
                .flatten(),
            ArgKey::Symbol(_) => None,
        }
    }

    /// Where checking a fact takes the robot: its first location argument,
    /// else its first object argument.
    pub fn fact_site(&self, fact: u32) -> Option<Vec2> {
        let key = &self.facts[fact as usize].key;
        let located = key
            .args
            .iter()
            .find(|a| matches!(a, ArgKey::Location { .. }));
        located
            .or_else(|| key.args.iter().find(|a| matches!(a, ArgKey::Object(_))))
            .and_then(|a| self.arg_position(a))
    }

    /// Makes sure object `o` has at least `count` observation locations
    /// (unless the world model fixed them) and returns how many it has.
    ///
    /// Generated locations lie on a circle of `radius` around the object,
    /// evenly spaced, the first one on the side facing the robot.
    pub fn ensure_viewpoints(&mut self, o: u32, count: u32, radius: f32) -> u32 {
        let robot = self.robot;
        let obj = &mut self.objects[o as usize];
        if obj.explicit_viewpoints {
            return obj.viewpoints.len() as u32;
        }
        let start = match (obj.at, robot) {
            (Some(at), Some(r)) if r.distance_squared(at) > 0.0 => (r - at).to_angle(),
            _ => 0.0,
        };
        while (obj.viewpoints.len() as u32) < count {
            let k = obj.viewpoints.len() as f32;
            let angle = start + std::f32::consts::TAU * k / count as f32;
            let at = obj.at.map(|c| c + radius * Vec2::from_angle(angle));
            obj.viewpoints.push(at);
        }
        count
    }

    /// The prior probability that fact `fact` takes value `wanted`, conditioned
    /// on what is known of the object.
    pub fn prior(&self, domain: &Domain, fact: u32, wanted: u32) -> f64 {
        let f = &self.facts[fact as usize];
        let feature = simple(domain, f.key.feature);
        if let Some((v, p)) = f.belief {
            return spread(p, v == wanted, feature.values.len());
        }
        match &feature.priors[wanted as usize] {
            ValuePrior::Fixed(p) => *p,
            ValuePrior::Given(g) => {
                let args = g.on_args.iter().map(|&i| f.key.args[i].clone()).collect();
                let key = FactKey {
                    feature: g.on,
                    args,
                };
                let on = simple_feature_values(domain, g.on);
                match self.fact_index.get(&key).map(|&i| &self.facts[i as usize]) {
                    Some(Fact { value: Some(v), .. }) => g.cases[*v as usize],
                    Some(Fact {
                        belief: Some((bv, bp)),
                        ..
                    }) => (0..on)
                        .map(|k| spread(*bp, k as u32 == *bv, on) * g.cases[k])
                        .sum(),
                    _ => {
                        // Marginalise over the conditioning feature's own
                        // (unconditional, checked by ferret-lang) priors.
                        let on_feature = simple(domain, g.on);
                        on_feature
                            .priors
                            .iter()
                            .zip(&g.cases)
                            .map(|(p, c)| match p {
                                ValuePrior::Fixed(p) => p * c,
                                ValuePrior::Given(_) => c / on as f64,
                            })
                            .sum()
                    }
                }
            }
        }
    }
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

fn simple_feature_values(domain: &Domain, id: FeatureId) -> usize {
    simple(domain, id).values.len()
}

/// The simple feature `id`. Facts are only ever made of simple features.
pub(crate) fn simple(domain: &Domain, id: FeatureId) -> &SimpleFeature {
    match &domain.feature(id).kind {
        FeatureKind::Simple(s) => s,
        FeatureKind::Complex(_) => unreachable!("facts are made of simple features only"),
    }
}

/// The name of observation location `index` (from 0) of object `object`: `gb-1/l1`.
pub(crate) fn location_name(object: &str, index: u32) -> String {
    format!("{object}/l{}", index + 1)
}
