//! The paper's monitoring process: percepts are validated as a whole, then
//! recorded; a new object is matched against the query; a new fact touches
//! only the leaves that read it.

use std::collections::{BTreeMap, BTreeSet};

use ferret_lang::model::{FeatureKind, Rates, TRUE, TemplateId};
use glam::Vec2;

use super::Engine;
use super::adapt;
use super::candidate::Candidate;
use crate::belief::{FactKey, LOCATION, LeafRef, Object, Sector, Viewpoint, simple};
use crate::config::CheckMode;
use crate::error::{EngineError, EngineErrorKind};
use crate::evidence::{Evidence, ReadingModel};
use crate::margin::believed_rates;
use crate::percept::{ObjectPercept, Observed, Percept};
use crate::trace::TraceEvent;
use crate::tree::Tree;
use crate::truth::Truth;

/// The candidates a batch of percepts touched, with their truth before it.
type Touched = BTreeMap<u32, Truth>;

impl Engine {
    /// Checks every percept against the domain and the world model without
    /// changing anything.
    pub(super) fn validate(&self, percepts: &[Percept]) -> Result<(), EngineError> {
        let mut new_objects = BTreeSet::new();
        for (i, p) in percepts.iter().enumerate() {
            let err = |kind, what: String| Err(EngineError::percept(i, kind, what));
            match p {
                Percept::Robot { at } => finite(i, "the robot's position", *at)?,
                Percept::PathCosts(paths) => self.validate_paths(i, paths, percepts)?,
                Percept::PlaceCosts(costs) => self.validate_place_costs(i, costs, percepts)?,
                Percept::Sector { name, at } => {
                    if name.is_empty() {
                        return err(
                            EngineErrorKind::Invalid,
                            "a sector has an empty name".into(),
                        );
                    }
                    finite(i, &format!("sector `{name}`'s position"), *at)?;
                }
                Percept::Coverage { sector, coverage } => {
                    let known = self.belief.sectors.iter().any(|s| &s.name == sector)
                        || percepts[..i]
                            .iter()
                            .any(|p| matches!(p, Percept::Sector { name, .. } if name == sector));
                    if !known {
                        return err(
                            EngineErrorKind::Invalid,
                            format!("coverage of sector `{sector}`, which was never perceived"),
                        );
                    }
                    if !(0.0..=1.0).contains(coverage) {
                        return err(
                            EngineErrorKind::ProbabilityOutOfRange,
                            format!(
                                "coverage {coverage} of sector `{sector}` is outside [0, 1]: it is a fraction of its floor"
                            ),
                        );
                    }
                }
                Percept::Object(o) => {
                    if o.id.is_empty() {
                        return err(EngineErrorKind::Invalid, "an object has an empty id".into());
                    }
                    if let Some(at) = o.at {
                        finite(i, &format!("object `{}`'s position", o.id), at)?;
                    }
                    if let Some(vs) = &o.viewpoints {
                        let new = !self.belief.by_id.contains_key(&o.id);
                        if new && vs.is_empty() {
                            return err(
                                EngineErrorKind::Invalid,
                                format!("object `{}` comes with an empty list of viewpoints", o.id),
                            );
                        }
                        for v in vs {
                            finite(i, &format!("a viewpoint of `{}`", o.id), *v)?;
                        }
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
                    self.validate_args(i, &obs.feature, &obs.args, &new_objects)?;
                }
                Percept::Belief {
                    feature,
                    args,
                    value,
                    p,
                } => {
                    self.validate_fact(i, feature, args.len(), Some(value))?;
                    self.validate_args(i, feature, args, &new_objects)?;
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
    fn validate_fact(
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
        let FeatureKind::Simple(s) = &f.kind() else {
            return err(
                EngineErrorKind::UnknownFeature,
                format!("`{feature}` is a complex feature; only simple features are observed"),
            );
        };
        if f.params().len() != arity || arity == 0 {
            return err(
                EngineErrorKind::WrongArity,
                format!(
                    "feature `{feature}` takes {} argument(s), the percept gives {arity}",
                    f.params().len()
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
                    s.values().join(", ")
                ),
            );
        }
        Ok(())
    }

    /// The first argument is a perceived object; every location argument
    /// names an observation location of a perceived object.
    fn validate_args(
        &self,
        i: usize,
        feature: &str,
        args: &[String],
        new_objects: &BTreeSet<&str>,
    ) -> Result<(), EngineError> {
        let known = |id: &str| self.belief.by_id.contains_key(id) || new_objects.contains(id);
        let first = args.first().map(String::as_str).unwrap_or_default();
        if !known(first) {
            return Err(EngineError::percept(
                i,
                EngineErrorKind::UnknownObject,
                format!("object `{first}` was never perceived"),
            ));
        }
        let params = self
            .domain
            .feature_id(feature)
            .map(|id| self.domain.feature(id).params())
            .unwrap_or_default();
        for (param, arg) in params.iter().zip(args) {
            if param.ty() != LOCATION {
                continue;
            }
            let exists = match self.belief.parse_location(arg) {
                Some((o, k)) => (k as usize) < self.belief.objects[o as usize].viewpoints.len(),
                // A location of an object new in this batch: its locations
                // are placed when it is perceived, so only the name is checked.
                None => arg.rsplit_once("/l").is_some_and(|(o, k)| {
                    new_objects.contains(o) && k.parse::<u32>().is_ok_and(|k| k >= 1)
                }),
            };
            if !exists {
                return Err(EngineError::percept(
                    i,
                    EngineErrorKind::UnknownObject,
                    format!("`{arg}` is not an observation location of a perceived object"),
                ));
            }
        }
        Ok(())
    }

    /// Applies validated percepts.
    pub(super) fn apply(&mut self, percepts: &[Percept]) {
        let before = self.evaluations;
        let candidates_before = self.candidates.len();
        let mut new_objects = Vec::new();
        let mut touched = Touched::new();
        for p in percepts {
            match p {
                Percept::Robot { at } => {
                    // Keys may depend on whether the robot's position is known.
                    self.index.rebuild |= self.belief.robot.is_none();
                    self.robot_moved(*at);
                    self.belief.robot = Some(*at);
                }
                Percept::PathCosts(paths) => self.perceive_paths(paths),
                Percept::PlaceCosts(costs) => self.perceive_place_costs(costs),
                Percept::Sector { name, at } => self.perceive_sector(name, *at),
                Percept::Coverage { sector, coverage } => self.perceive_coverage(sector, *coverage),
                Percept::Object(o) => {
                    if !self.belief.by_id.contains_key(&o.id) {
                        new_objects.push(o.id.clone());
                    }
                    self.perceive_object(o, &mut touched);
                }
                Percept::Observation(obs) => {
                    if let Some(fact) = self.fact(&obs.feature, &obs.args) {
                        match &obs.value {
                            Observed::Value(v) => self.observe(fact, v, false, &mut touched),
                            Observed::Undecided => self.record_read(fact, None, false),
                        }
                    }
                }
                Percept::Belief {
                    feature,
                    args,
                    value,
                    p,
                } => {
                    if let Some(fact) = self.fact(feature, args) {
                        let s = simple(&self.domain, self.belief.facts[fact as usize].key.feature);
                        let v = s.value_index(value).unwrap_or(0) as u32;
                        self.belief.facts[fact as usize].belief = Some((v, *p));
                        self.refresh_fact(fact, &mut touched);
                    }
                }
            }
        }
        if percepts
            .iter()
            .any(|p| matches!(p, Percept::Object(_) | Percept::Sector { .. }))
        {
            // Places the held path costs lead to may have moved.
            self.measure_undercut();
        }
        if !percepts.is_empty() {
            // New information may give a failed search something to do.
            self.failed = None;
        }
        for &c in touched.keys() {
            let root = self.candidates[c as usize].tree.root();
            if root.truth == Truth::True && self.found.is_none() {
                // Under Bayes an answer must be sure as a whole; one that is
                // not is verified first (see `Engine::verify`).
                if self.answers_at_once(c) {
                    self.found = Some(self.candidates[c as usize].object);
                } else if !self.satisfied.contains(&c) {
                    self.satisfied.push(c);
                }
            }
        }
        if self.config.record_trace && (!new_objects.is_empty() || !touched.is_empty()) {
            let new_candidates = self.candidates[candidates_before..]
                .iter()
                .map(|c| self.candidate_record(c))
                .collect();
            // Candidates this batch decided (new ones included).
            let decided = touched
                .iter()
                .filter(|&(_, was)| *was == Truth::Undecided)
                .map(|(&c, _)| &self.candidates[c as usize])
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

    /// Records how much of `sector` has been seen. A sector may become done
    /// (or explorable again), so candidates set aside are reconsidered.
    pub(super) fn perceive_coverage(&mut self, sector: &str, coverage: f64) {
        if let Some(s) = self.belief.sectors.iter_mut().find(|s| s.name == sector) {
            s.coverage = coverage;
            self.index.rebuild = true;
        }
    }

    fn perceive_sector(&mut self, name: &str, at: Vec2) {
        match self.belief.sectors.iter_mut().find(|s| s.name == name) {
            Some(s) => s.at = at,
            None => {
                self.belief.sectors.push(Sector {
                    name: name.to_owned(),
                    at,
                    visits: 0,
                    coverage: 0.0,
                    stalled: false,
                });
                // Candidates may now be set aside (soft elimination).
                self.index.rebuild = true;
            }
        }
    }

    fn perceive_object(&mut self, o: &ObjectPercept, touched: &mut Touched) {
        let is_new = !self.belief.by_id.contains_key(&o.id);
        let idx = match self.belief.by_id.get(&o.id) {
            Some(&idx) => {
                let obj = &mut self.belief.objects[idx as usize];
                // Keys may depend on which leaves have a site.
                self.index.rebuild |= obj.at.is_none() && o.at.is_some();
                if o.at.is_some() {
                    obj.at = o.at;
                }
                idx
            }
            None => {
                // A name already used by some fact may now give it a site.
                self.index.rebuild |= self.belief.name_index.contains_key(&o.id);
                self.new_object(o)
            }
        };
        for (feature, value) in &o.properties {
            if let Some(fact) = self.fact(feature, std::slice::from_ref(&o.id)) {
                self.observe(fact, value, true, touched);
            }
        }
        let obj = &self.belief.objects[idx as usize];
        let fits = self.query.class() == "object" || self.query.class() == obj.class;
        if obj.candidate.is_none() && fits {
            // The monitoring process: match the new object against the query.
            let c = self.candidates.len() as u32;
            let (tree, evaluations) = Tree::instantiate(
                &self.domain,
                &self.config,
                &self.query,
                &mut self.belief,
                idx,
                c,
            );
            self.belief.objects[idx as usize].candidate = Some(c);
            self.evaluations += evaluations;
            self.candidates.push(Candidate {
                object: idx,
                tree,
                evaluations,
                odds: 0.0,
                p_initial: 0.0,
            });
            let cand = &mut self.candidates[c as usize];
            cand.p_initial = cand.tree.root().p;
            self.retally(c);
            touched.insert(c, Truth::Undecided);
            self.index.touch(c);
            self.watch(c);
        }
        if is_new {
            // A new object may be the one a relation of another candidate needs.
            for (c, before) in self.grow_trees(idx) {
                touched.entry(c).or_insert(before);
            }
        }
    }

    fn new_object(&mut self, o: &ObjectPercept) -> u32 {
        let idx = self.belief.objects.len() as u32;
        let name = self.belief.name(&o.id);
        self.belief.object_of_name[name as usize] = Some(idx);
        self.belief.objects.push(Object {
            id: o.id.clone(),
            name,
            class: o.class.clone(),
            at: o.at,
            explicit_viewpoints: o.viewpoints.is_some(),
            viewpoints: o
                .viewpoints
                .iter()
                .flatten()
                .map(|v| Viewpoint::Fixed(*v))
                .collect(),
            candidate: None,
        });
        self.belief.by_id.insert(o.id.clone(), idx);
        idx
    }

    /// The fact `feature(args)`, interned, arguments resolved by their
    /// parameters' types; `None` only for input validation refused.
    fn fact(&mut self, feature: &str, args: &[String]) -> Option<u32> {
        let feature = self.domain.feature_id(feature)?;
        let params = &self.domain.feature(feature).params();
        let args = params
            .iter()
            .zip(args)
            .map(|(p, a)| self.belief.resolve(p.ty(), a))
            .collect::<Option<Vec<_>>>()?;
        Some(self.belief.intern(FactKey { feature, args }))
    }

    /// Records a reading of `value`: under [`CheckMode::Perfect`] the first one
    /// decides the fact and later ones are ignored; under [`CheckMode::Bayes`]
    /// it is evidence weighed by the template's sensor model at the
    /// distance from the robot to the object.
    /// `passing`: the value came with a perceived object.
    fn observe(&mut self, fact: u32, value: &str, passing: bool, touched: &mut Touched) {
        let feature = self.belief.facts[fact as usize].key.feature;
        let Some(v) = simple(&self.domain, feature).value_index(value) else {
            return;
        };
        self.record_read(fact, Some(value), passing);
        let s = simple(&self.domain, feature);
        let at = self.belief.robot;
        let distance = self.reading_distance(fact);
        let model = match self.config.check_mode {
            CheckMode::Perfect => ReadingModel {
                rates: Rates::PERFECT,
                true_index: None,
                correlation: 0.0,
                same_place: 0.0,
            },
            CheckMode::Bayes => ReadingModel {
                rates: self.reading_rates(s.template(), distance),
                true_index: s
                    .boolean()
                    .then(|| s.value_index(TRUE).map(|t| t as u32))
                    .flatten(),
                correlation: self.config.repeat_correlation,
                same_place: self.config.same_place,
            },
        };
        let n = s.values().len();
        let f = &mut self.belief.facts[fact as usize];
        let evidence = f.evidence.get_or_insert_with(|| Box::new(Evidence::new(n)));
        if evidence.add(&model, v as u32, at) {
            self.refresh_fact(fact, touched);
            if self.config.check_mode == CheckMode::Bayes && self.config.adapt_sensors > 0.0 {
                self.adapt(fact, model);
            }
        }
    }

    /// The rates a reading of `template` at `distance` is weighed by: the
    /// declared ones, or what the search learnt of them.
    fn reading_rates(&self, template: TemplateId, distance: Option<f64>) -> Rates {
        let model = self.domain.sensor(template);
        let declared = believed_rates(model.at(distance), self.config.sensor_margin);
        if self.config.adapt_sensors > 0.0 {
            let key = (template, model.slot(distance));
            self.adaptation
                .rates(key, declared, self.config.adapt_sensors)
        } else {
            declared
        }
    }

    /// Counts what `fact`'s readings say of its sensor, once other readings
    /// settled it (`engine/adapt.rs`); `model` as its latest reading was
    /// taken, its rates aside.
    fn adapt(&mut self, fact: u32, model: ReadingModel) {
        let Some(e) = &self.belief.facts[fact as usize].evidence else {
            return;
        };
        let key = &self.belief.facts[fact as usize].key;
        let template = simple(&self.domain, key.feature).template();
        let object = key.args.first().and_then(|a| self.belief.arg_position(a));
        let seen: Vec<adapt::Seen> = e
            .readings
            .iter()
            .map(|r| {
                let distance = r.at.zip(object).map(|(a, o)| f64::from(a.distance(o)));
                adapt::Seen {
                    value: r.value,
                    key: (template, self.domain.sensor(template).slot(distance)),
                    model: ReadingModel {
                        rates: self.reading_rates(template, distance),
                        correlation: 0.0,
                        ..model
                    },
                }
            })
            .collect();
        let priors = self.belief.priors(&self.domain, fact);
        let (accept, reject) = (self.config.accept, self.config.reject);
        self.adaptation
            .settle(fact, &priors, &seen, model.true_index, accept, reject);
    }

    /// Metres from the robot to the object `fact` is about (its first
    /// argument), when both are known: the distance of a reading taken now.
    fn reading_distance(&self, fact: u32) -> Option<f64> {
        let key = &self.belief.facts[fact as usize].key;
        let object = key.args.first().and_then(|a| self.belief.arg_position(a));
        self.belief
            .robot
            .zip(object)
            .map(|(r, o)| f64::from(r.distance(o)))
    }

    /// Notes a reading of `fact` (`None`: undecided) in the trace, whatever
    /// the engine makes of it.
    fn record_read(&mut self, fact: u32, value: Option<&str>, passing: bool) {
        if !self.config.record_trace {
            return;
        }
        let key = &self.belief.facts[fact as usize].key;
        let s = simple(&self.domain, key.feature);
        let template = self.domain.template(s.template()).name().to_owned();
        let args: Vec<String> = key.args.iter().map(|a| self.belief.arg_name(a)).collect();
        let feature = self.domain.feature(key.feature).name();
        self.trace.push(TraceEvent::Read {
            step: self.decisions,
            template,
            fact: format!("{feature}({})", args.join(", ")),
            value: value.map(str::to_owned),
            distance: self.reading_distance(fact),
            passing,
        });
    }

    /// Re-evaluates every leaf reading `fact` or conditioned on it, noting
    /// the candidates touched with their truth before.
    pub(super) fn refresh_fact(&mut self, fact: u32, touched: &mut Touched) {
        let f = &self.belief.facts[fact as usize];
        let (reading, conditioned) = (f.leaves.len(), f.dependents.len());
        for k in 0..reading + conditioned {
            let f = &self.belief.facts[fact as usize];
            let LeafRef { candidate, node } = if k < reading {
                f.leaves[k]
            } else {
                f.dependents[k - reading]
            };
            let c = &mut self.candidates[candidate as usize];
            touched.entry(candidate).or_insert(c.tree.root().truth);
            self.index.touch(candidate);
            let n = c
                .tree
                .propagate(&self.domain, &self.config, &self.belief, node);
            c.evaluations += n;
            self.evaluations += n;
            self.retally(candidate);
        }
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
