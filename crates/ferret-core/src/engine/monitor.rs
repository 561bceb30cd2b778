//! The paper's monitoring process: percepts are validated as a whole, then
//! recorded; a new object is matched against the query; a new fact touches
//! only the leaves that read it.

use std::collections::BTreeSet;

use ferret_lang::model::{FeatureId, FeatureKind};
use glam::Vec2;

use super::{Candidate, Engine};
use crate::error::{EngineError, EngineErrorKind};
use crate::percept::{ObjectPercept, Observed, Percept};
use crate::trace::TraceEvent;
use crate::tree::Tree;
use crate::truth::Truth;
use crate::world::{FactKey, LeafRef, Object, Sector, simple};

impl Engine {
    /// Checks every percept against the domain and the world model without
    /// changing anything.
    pub(super) fn validate(&self, percepts: &[Percept]) -> Result<(), EngineError> {
        let mut new_objects = BTreeSet::new();
        for (i, p) in percepts.iter().enumerate() {
            let err = |kind, what: String| Err(EngineError::percept(i, kind, what));
            match p {
                Percept::Robot { at } => finite(i, "the robot's position", *at)?,
                Percept::Sector { name, at } => {
                    if name.is_empty() {
                        return err(
                            EngineErrorKind::Invalid,
                            "a sector has an empty name".into(),
                        );
                    }
                    finite(i, &format!("sector `{name}`'s position"), *at)?;
                }
                Percept::Object(o) => {
                    if o.id.is_empty() {
                        return err(EngineErrorKind::Invalid, "an object has an empty id".into());
                    }
                    if let Some(at) = o.at {
                        finite(i, &format!("object `{}`'s position", o.id), at)?;
                    }
                    for v in o.viewpoints.iter().flatten() {
                        finite(i, &format!("a viewpoint of `{}`", o.id), *v)?;
                    }
                    for (feature, value) in &o.properties {
                        self.validate_fact(i, feature, 1, Some(value))?;
                    }
                    new_objects.insert(o.id.as_str());
                }
                Percept::Observation(obs) => {
                    let value = match &obs.value {
                        Observed::Value(v) => Some(v.as_str()),
                        Observed::Undecided => None,
                    };
                    self.validate_fact(i, &obs.feature, obs.args.len(), value)?;
                    self.validate_object(i, &obs.args[0], &new_objects)?;
                }
                Percept::Belief {
                    feature,
                    args,
                    value,
                    p,
                } => {
                    self.validate_fact(i, feature, args.len(), Some(value))?;
                    self.validate_object(i, &args[0], &new_objects)?;
                    if !(0.0..=1.0).contains(p) {
                        return err(
                            EngineErrorKind::ProbabilityOutOfRange,
                            format!("probability {p} of `{feature}` = {value} is outside [0, 1]"),
                        );
                    }
                }
            }
        }
        Ok(())
    }

    /// `feature` is simple, takes `arity` arguments, and can take `value`.
    pub(super) fn validate_fact(
        &self,
        i: usize,
        feature: &str,
        arity: usize,
        value: Option<&str>,
    ) -> Result<(), EngineError> {
        let err = |kind, what: String| Err(EngineError::percept(i, kind, what));
        let Some(id) = self.domain.feature_id(feature) else {
            return err(
                EngineErrorKind::UnknownFeature,
                format!("unknown feature `{feature}`"),
            );
        };
        let f = self.domain.feature(id);
        let FeatureKind::Simple(s) = &f.kind else {
            return err(
                EngineErrorKind::UnknownFeature,
                format!("`{feature}` is a complex feature; only simple features are observed"),
            );
        };
        if f.params.len() != arity {
            return err(
                EngineErrorKind::WrongArity,
                format!(
                    "feature `{feature}` takes {} argument(s), the percept gives {arity}",
                    f.params.len()
                ),
            );
        }
        if let Some(v) = value
            && s.value_index(v).is_none()
        {
            return err(
                EngineErrorKind::UnknownValue,
                format!(
                    "`{v}` is not a value of `{feature}` (values: {})",
                    s.values.join(", ")
                ),
            );
        }
        Ok(())
    }

    pub(super) fn validate_object(
        &self,
        i: usize,
        id: &str,
        new_objects: &BTreeSet<&str>,
    ) -> Result<(), EngineError> {
        if self.world.by_id.contains_key(id) || new_objects.contains(id) {
            Ok(())
        } else {
            Err(EngineError::percept(
                i,
                EngineErrorKind::UnknownObject,
                format!("object `{id}` was never perceived"),
            ))
        }
    }

    /// Applies validated percepts.
    pub(super) fn apply(&mut self, percepts: &[Percept]) {
        let before = self.evaluations;
        let candidates_before = self.candidates.len();
        let mut new_objects = Vec::new();
        let mut touched = BTreeSet::new();
        for p in percepts {
            match p {
                Percept::Robot { at } => self.world.robot = Some(*at),
                Percept::Sector { name, at } => {
                    match self.world.sectors.iter_mut().find(|s| &s.name == name) {
                        Some(s) => s.at = *at,
                        None => self.world.sectors.push(Sector {
                            name: name.clone(),
                            at: *at,
                            visited: false,
                        }),
                    }
                }
                Percept::Object(o) => {
                    if !self.world.by_id.contains_key(&o.id) {
                        new_objects.push(o.id.clone());
                    }
                    self.perceive_object(o, &mut touched);
                }
                Percept::Observation(obs) => {
                    if let Observed::Value(v) = &obs.value {
                        let fact = self.fact(&obs.feature, &obs.args);
                        self.observe(fact, v, &mut touched);
                    }
                }
                Percept::Belief {
                    feature,
                    args,
                    value,
                    p,
                } => {
                    let fact = self.fact(feature, args);
                    let s = simple(&self.domain, self.world.facts[fact as usize].key.feature);
                    let v = s.value_index(value).unwrap_or(0) as u32;
                    self.world.facts[fact as usize].belief = Some((v, *p));
                    touched.extend(self.refresh_fact(fact));
                }
            }
        }
        for &c in &touched {
            let root = self.candidates[c as usize].tree.root();
            if root.truth == Truth::True && self.found.is_none() {
                self.found = Some(self.candidates[c as usize].object);
            }
        }
        if self.config.record_trace && (!new_objects.is_empty() || !touched.is_empty()) {
            let new_candidates = self.candidates[candidates_before..]
                .iter()
                .map(|c| self.candidate_record(c))
                .collect();
            let decided = touched
                .iter()
                .map(|&c| &self.candidates[c as usize])
                .filter(|c| c.tree.root().truth.is_decided())
                .map(|c| self.candidate_record(c))
                .collect();
            self.trace.push(TraceEvent::Perceived {
                step: self.decisions,
                new_objects,
                new_candidates,
                decided,
                evaluations: self.evaluations - before,
            });
        }
    }

    pub(super) fn perceive_object(&mut self, o: &ObjectPercept, touched: &mut BTreeSet<u32>) {
        let idx = match self.world.by_id.get(&o.id) {
            Some(&idx) => {
                let obj = &mut self.world.objects[idx as usize];
                if o.at.is_some() {
                    obj.at = o.at;
                }
                idx
            }
            None => {
                let idx = self.world.objects.len() as u32;
                let viewpoints: Vec<Option<Vec2>> =
                    o.viewpoints.iter().flatten().map(|v| Some(*v)).collect();
                self.world.objects.push(Object {
                    id: o.id.clone(),
                    class: o.class.clone(),
                    at: o.at,
                    explicit_viewpoints: o.viewpoints.is_some(),
                    viewpoints,
                    candidate: None,
                });
                self.world.by_id.insert(o.id.clone(), idx);
                idx
            }
        };
        for (feature, value) in &o.properties {
            let fact = self.fact(feature, std::slice::from_ref(&o.id));
            self.observe(fact, value, touched);
        }
        let obj = &self.world.objects[idx as usize];
        let fits = self.query.class == "object" || self.query.class == obj.class;
        if obj.candidate.is_none() && fits && !self.candidates.iter().any(|c| c.object == idx) {
            // The monitoring process: match the new object against the query.
            let c = self.candidates.len() as u32;
            let (tree, evaluations) = Tree::instantiate(
                &self.domain,
                &self.config,
                &self.query,
                &mut self.world,
                idx,
                c,
            );
            self.world.objects[idx as usize].candidate = Some(c);
            self.evaluations += evaluations;
            self.candidates.push(Candidate {
                object: idx,
                tree,
                evaluations,
            });
            touched.insert(c);
        }
    }

    /// The fact `feature(args)`, interned; the percept was validated.
    pub(super) fn fact(&mut self, feature: &str, args: &[String]) -> u32 {
        let feature = self.domain.feature_id(feature).unwrap_or(FeatureId(0));
        let args = args.iter().map(|a| self.world.arg_key(a)).collect();
        self.world.intern(FactKey { feature, args })
    }

    /// Records an observed value. The first observed value of a fact stands:
    /// with the paper's perfect checks, facts do not change.
    pub(super) fn observe(&mut self, fact: u32, value: &str, touched: &mut BTreeSet<u32>) {
        let s = simple(&self.domain, self.world.facts[fact as usize].key.feature);
        let Some(v) = s.value_index(value) else {
            return;
        };
        if self.world.facts[fact as usize].value.is_some() {
            return;
        }
        self.world.facts[fact as usize].value = Some(v as u32);
        touched.extend(self.refresh_fact(fact));
    }

    /// Re-evaluates every leaf reading `fact` or conditioned on it; returns
    /// the candidates touched.
    pub(super) fn refresh_fact(&mut self, fact: u32) -> Vec<u32> {
        let f = &self.world.facts[fact as usize];
        let leaves: Vec<LeafRef> = f.leaves.iter().chain(&f.dependents).copied().collect();
        let mut touched = Vec::new();
        for LeafRef { candidate, node } in leaves {
            let c = &mut self.candidates[candidate as usize];
            let n = c
                .tree
                .propagate(&self.domain, &self.config, &self.world, node);
            c.evaluations += n;
            self.evaluations += n;
            if !touched.contains(&candidate) {
                touched.push(candidate);
            }
        }
        touched
    }
}

fn finite(i: usize, what: &str, at: Vec2) -> Result<(), EngineError> {
    if at.is_finite() {
        Ok(())
    } else {
        Err(EngineError::percept(
            i,
            EngineErrorKind::InvalidPosition,
            format!("{what} ({}, {}) is not finite", at.x, at.y),
        ))
    }
}
