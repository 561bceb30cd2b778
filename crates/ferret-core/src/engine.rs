//! The engine: the paper's monitoring, Active-Inference and Check-Feature
//! processes as a step-driven state machine.

use std::collections::BTreeSet;
use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Query, Term};
use glam::Vec2;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

use crate::decision::{ActionArg, ActionId, Check, Decision, Explore, Failed, Found, RobotAction};
use crate::error::{EngineError, EngineErrorKind};
use crate::percept::{ObjectPercept, Observed, Percept};
use crate::strategy::{CandidateView, Context, FeatureView, Pick, Probability, Strategy, TieBreak, Ties};
use crate::trace::{CandidateRecord, DecisionRecord, FeatureRecord, TraceEvent};
use crate::tree::{NO_PARENT, NodeKind, Tree};
use crate::truth::Truth;
use crate::world::{ArgKey, FactKey, LeafRef, Object, Sector, World, location_name, simple};

/// Settings of an [`Engine`].
#[derive(Clone, Debug, PartialEq)]
pub struct EngineConfig {
    /// How many checks of one simple feature instance may end undecided (u)
    /// before it is given up. Bounds the search: it always terminates.
    pub max_undecided: u32,
    /// Radius in metres of the circle on which generated observation
    /// locations are placed around an object.
    pub viewpoint_radius: f32,
    /// How ties between equally good options are broken.
    pub tie_break: TieBreak,
    /// Whether to record the [`TraceEvent`]s (turn off for mass simulation).
    pub record_trace: bool,
}

impl Default for EngineConfig {
    fn default() -> EngineConfig {
        EngineConfig {
            max_undecided: 3,
            viewpoint_radius: 1.0,
            tie_break: TieBreak::Random,
            record_trace: true,
        }
    }
}

/// Builds an [`Engine`]; see [`Engine::builder`].
pub struct EngineBuilder {
    domain: Arc<Domain>,
    query: Query,
    seed: u64,
    config: EngineConfig,
    strategy: Box<dyn Strategy>,
}

impl EngineBuilder {
    /// The seed of the engine's only source of randomness (tie-breaks). Default 0.
    pub fn seed(mut self, seed: u64) -> EngineBuilder {
        self.seed = seed;
        self
    }

    /// The selection criterion. Default: [`Probability`], the paper's.
    pub fn strategy(mut self, strategy: impl Strategy + 'static) -> EngineBuilder {
        self.strategy = Box::new(strategy);
        self
    }

    /// A boxed selection criterion.
    pub fn boxed_strategy(mut self, strategy: Box<dyn Strategy>) -> EngineBuilder {
        self.strategy = strategy;
        self
    }

    /// The settings.
    pub fn config(mut self, config: EngineConfig) -> EngineBuilder {
        self.config = config;
        self
    }

    /// The engine, with no percept yet.
    pub fn build(self) -> Engine {
        let leaf_costs = self
            .domain
            .features
            .iter()
            .map(|f| match &f.kind {
                FeatureKind::Simple(s) => {
                    let t = self.domain.template(s.template);
                    t.actions.iter().map(|a| self.domain.cost(&a.name)).sum()
                }
                FeatureKind::Complex(_) => 0.0,
            })
            .collect();
        Engine {
            domain: self.domain,
            query: self.query,
            config: self.config,
            strategy: self.strategy,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            world: World::default(),
            candidates: Vec::new(),
            leaf_costs,
            pending: None,
            next_action: 1,
            found: None,
            decisions: 0,
            observations: 0,
            evaluations: 0,
            trace: Vec::new(),
        }
    }
}

/// A candidate: an object partially matching the query, with its tree.
struct Candidate {
    object: u32,
    tree: Tree,
    evaluations: u64,
}

enum Target {
    Leaf { candidate: u32, node: u32, fact: u32 },
    Sector(u32),
}

struct Pending {
    decision: Decision,
    target: Target,
}

/// The reactive object-finding engine.
///
/// It holds the world model the paper's monitoring process builds, the
/// candidates with their feature trees, and the search state. It is driven
/// from outside, by a simulator, a robot bridge or a test, through three calls:
///
/// - [`Engine::perceive`] records percepts at any time. A new object is
///   matched against the query at once: no match, complete match (the
///   answer) or partial match (a new candidate). Only the percepts' own
///   objects and facts are touched: other candidates are not re-evaluated.
/// - [`Engine::next_decision`] makes the paper's three choices with the
///   [`Strategy`] and returns a [`Decision`]: check one simple feature of
///   the best candidate, explore an unvisited sector, or end
///   ([`Decision::Found`], [`Decision::Failed`]). Asking again before the
///   report returns the same decision.
/// - [`Engine::report`] closes the pending action with the percepts it
///   produced and evaluates the checked feature: 0 eliminates the candidate,
///   1 moves the feature towards `sat(c)`, u leaves it undecided (at most
///   [`EngineConfig::max_undecided`] times).
///
/// The engine does no I/O, reads no clock and holds no global state; its
/// only randomness is a [`ChaCha8Rng`] seeded by [`EngineBuilder::seed`].
///
/// # Example
///
/// ```
/// use ferret_core::{Decision, Engine, ObjectPercept, Observation, Observed};
/// use ferret_lang::Domain;
///
/// let domain = Domain::parse(r#"
///     look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
///     feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
///     feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
/// "#).unwrap();
/// let query = domain.parse_query("find(object(?x)):(<marked(?x)>)").unwrap();
/// let mut engine = Engine::builder(domain, query).seed(1).build();
///
/// engine.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()]).unwrap();
/// let Decision::Check(check) = engine.next_decision() else { panic!() };
/// assert_eq!(check.candidate, "gb-1");
/// assert_eq!(check.robot_actions[0].to_string(), "move-to(gb-1/l1)");
///
/// let seen = Observation::new("observed-mark", &["gb-1", &check.args[1]], Observed::bool(true));
/// engine.report(check.action, [seen.into()]).unwrap();
/// assert!(matches!(engine.next_decision(), Decision::Found(f) if f.object == "gb-1"));
/// ```
pub struct Engine {
    domain: Arc<Domain>,
    query: Query,
    config: EngineConfig,
    strategy: Box<dyn Strategy>,
    rng: ChaCha8Rng,
    world: World,
    candidates: Vec<Candidate>,
    /// Declared cost of each simple feature's observation action, by feature id.
    leaf_costs: Vec<f64>,
    pending: Option<Pending>,
    next_action: u32,
    found: Option<u32>,
    decisions: u32,
    observations: u32,
    evaluations: u64,
    trace: Vec<TraceEvent>,
}

/// A candidate's state, as [`Engine::candidates`] reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct CandidateSummary {
    /// The object's id.
    pub object: String,
    /// P(c).
    pub p: f64,
    /// u while a candidate; 1 matched; 0 eliminated.
    pub truth: Truth,
    /// Whether any undecided feature can still be checked.
    pub checkable: bool,
    /// Node evaluations spent on this candidate so far.
    pub evaluations: u64,
}

impl Engine {
    /// Starts building an engine that answers `query` in `domain`.
    pub fn builder(domain: impl Into<Arc<Domain>>, query: Query) -> EngineBuilder {
        EngineBuilder {
            domain: domain.into(),
            query,
            seed: 0,
            config: EngineConfig::default(),
            strategy: Box::new(Probability),
        }
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The query.
    pub fn query(&self) -> &Query {
        &self.query
    }

    /// The settings.
    pub fn config(&self) -> &EngineConfig {
        &self.config
    }

    /// The strategy's name.
    pub fn strategy_name(&self) -> &str {
        self.strategy.name()
    }

    /// The events recorded so far (empty when tracing is off).
    pub fn trace(&self) -> &[TraceEvent] {
        &self.trace
    }

    /// Takes the events recorded so far, leaving none.
    pub fn take_trace(&mut self) -> Vec<TraceEvent> {
        std::mem::take(&mut self.trace)
    }

    /// Node evaluations performed so far, all candidates together: the cost
    /// measure of the reactive claim.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Checks reported so far.
    pub fn observations(&self) -> u32 {
        self.observations
    }

    /// The pending decision, if an action awaits its report.
    pub fn pending(&self) -> Option<&Decision> {
        self.pending.as_ref().map(|p| &p.decision)
    }

    /// The robot's last perceived position.
    pub fn robot(&self) -> Option<Vec2> {
        self.world.robot
    }

    /// Every object that became a candidate, in perception order, with its
    /// current state (eliminated and matched ones included).
    pub fn candidates(&self) -> Vec<CandidateSummary> {
        self.candidates
            .iter()
            .map(|c| CandidateSummary {
                object: self.world.objects[c.object as usize].id.clone(),
                p: c.tree.root().p,
                truth: c.tree.root().truth,
                checkable: c.tree.root().open > 0,
                evaluations: c.evaluations,
            })
            .collect()
    }

    /// The observation locations of object `id`, by name, with positions
    /// where known.
    pub fn viewpoints(&self, id: &str) -> Vec<(String, Option<Vec2>)> {
        let Some(&o) = self.world.by_id.get(id) else {
            return Vec::new();
        };
        let obj = &self.world.objects[o as usize];
        (0..obj.viewpoints.len() as u32)
            .map(|k| (location_name(&obj.id, k), obj.viewpoints[k as usize]))
            .collect()
    }

    /// Records percepts. All are validated first: on error none is applied.
    pub fn perceive(&mut self, percepts: impl IntoIterator<Item = Percept>) -> Result<(), EngineError> {
        let percepts: Vec<Percept> = percepts.into_iter().collect();
        self.validate(&percepts)?;
        self.apply(&percepts);
        Ok(())
    }

    /// Closes the pending action `action` with the percepts it produced and,
    /// for a check, evaluates the checked feature. Returns the checked simple
    /// feature's truth (`None` after an exploration). On error nothing changes.
    pub fn report(
        &mut self,
        action: ActionId,
        percepts: impl IntoIterator<Item = Percept>,
    ) -> Result<Option<Truth>, EngineError> {
        let pending_id = self.pending.as_ref().and_then(|p| p.decision.action());
        if pending_id != Some(action) {
            return Err(EngineError::unknown_action(action, pending_id));
        }
        let percepts: Vec<Percept> = percepts.into_iter().collect();
        self.validate(&percepts)?;
        self.apply(&percepts);
        let Some(pending) = self.pending.take() else {
            return Err(EngineError::unknown_action(action, None));
        };
        match pending.target {
            Target::Sector(s) => {
                self.world.sectors[s as usize].visited = true;
                if self.config.record_trace {
                    self.trace.push(TraceEvent::Explored {
                        step: self.decisions,
                        action: action.0,
                        sector: self.world.sectors[s as usize].name.clone(),
                    });
                }
                Ok(None)
            }
            Target::Leaf { candidate, node, fact } => {
                self.observations += 1;
                if self.world.facts[fact as usize].value.is_none() {
                    // Undecided: count the try; the leaf may now be given up.
                    self.world.facts[fact as usize].tries += 1;
                    self.refresh_fact(fact);
                }
                let c = &self.candidates[candidate as usize];
                let result = c.tree.nodes[node as usize].truth;
                if self.config.record_trace {
                    let mut folded = Vec::new();
                    let mut n = c.tree.nodes[node as usize].parent;
                    while n != NO_PARENT && n != 0 {
                        let nd = &c.tree.nodes[n as usize];
                        folded.push(FeatureRecord {
                            feature: nd.label.clone(),
                            truth: nd.truth,
                            p: nd.p,
                        });
                        n = nd.parent;
                    }
                    let event = TraceEvent::Checked {
                        step: self.decisions,
                        action: action.0,
                        observation: self.observations,
                        candidate: self.world.objects[c.object as usize].id.clone(),
                        leaf: c.tree.nodes[node as usize].label.clone(),
                        result,
                        folded,
                        p: c.tree.root().p,
                        truth: c.tree.root().truth,
                    };
                    self.trace.push(event);
                }
                Ok(Some(result))
            }
        }
    }

    /// What to do next. Returns the pending decision again until it is
    /// reported; `Found` once an object completely matches.
    pub fn next_decision(&mut self) -> Decision {
        if let Some(o) = self.found {
            if self.pending.is_some() {
                // A complete match makes the pending action moot.
                self.pending = None;
            }
            return Decision::Found(Found {
                object: self.world.objects[o as usize].id.clone(),
            });
        }
        if let Some(p) = &self.pending {
            return p.decision.clone();
        }
        self.decisions += 1;
        let (decision, target, reason) = match self.choose_check() {
            Some((check, target, reason)) => (Decision::Check(check), Some(target), reason),
            None => self.explore_or_fail(),
        };
        if self.config.record_trace {
            let record = self.decision_record(&decision);
            let event = TraceEvent::Decided {
                step: self.decisions,
                observation: self.observations,
                candidates: self.candidate_records(),
                decision: record,
                reason,
            };
            self.trace.push(event);
        }
        if let Some(target) = target {
            self.pending = Some(Pending {
                decision: decision.clone(),
                target,
            });
        }
        decision
    }

    /// The paper's Active-Inference steps 2–4 and Check-Feature's descent:
    /// best candidate, best feature, best sub-feature down to a simple one.
    fn choose_check(&mut self) -> Option<(Check, Target, String)> {
        let ctx = Context {
            domain: &self.domain,
            world: &self.world,
            leaf_costs: &self.leaf_costs,
        };
        let (indices, views): (Vec<u32>, Vec<CandidateView<'_>>) = self
            .candidates
            .iter()
            .enumerate()
            .filter(|(_, c)| c.tree.root().truth == Truth::Undecided && c.tree.root().open > 0)
            .map(|(i, c)| {
                let view = CandidateView {
                    ctx,
                    tree: &c.tree,
                    object: c.object,
                };
                (i as u32, view)
            })
            .unzip();
        if views.is_empty() {
            return None;
        }
        let mut ties = Ties {
            rng: &mut self.rng,
            mode: self.config.tie_break,
        };
        let strategy = &mut self.strategy;
        let name = strategy.name().to_owned();
        let pick = strategy.best_candidate(&views, &mut ties);
        let cand = views[pick.index];
        let mut reason = format!("{name}: candidate {}{}", cand.object(), explain(&pick, views.len()));
        let features = cand.root().open_children();
        let fpick = strategy.best_feature(&cand, &features, &mut ties);
        let top: FeatureView<'_> = features[fpick.index];
        reason.push_str(&format!("; feature {}{}", top.label(), explain(&fpick, features.len())));
        let mut node = top;
        let mut path = vec![node.label().to_owned()];
        while node.junction().is_some() {
            let subs = node.open_children();
            let spick = strategy.best_sub_feature(&cand, &node, &subs, &mut ties);
            node = subs[spick.index];
            path.push(node.label().to_owned());
            reason.push_str(&format!("; sub-feature {}{}", node.label(), explain(&spick, subs.len())));
        }
        let NodeKind::Leaf { fact, .. } = cand.tree.nodes[node.node as usize].kind else {
            return None;
        };
        let candidate = indices[pick.index];
        let (object, feature, leaf) = (cand.object().to_owned(), top.label().to_owned(), node.node);
        let check = self.instantiate(fact, &object, &feature, path);
        Some((
            check,
            Target::Leaf {
                candidate,
                node: leaf,
                fact,
            },
            reason,
        ))
    }

    /// The paper's `instantiate-action`: binds the simple feature's template.
    fn instantiate(&mut self, fact: u32, candidate: &str, feature: &str, path: Vec<String>) -> Check {
        let key = &self.world.facts[fact as usize].key;
        let s = simple(&self.domain, key.feature);
        let f = self.domain.feature(key.feature);
        let template = self.domain.template(s.template);
        let bind = |t: &Term, params: &[(String, ActionArg)]| -> ActionArg {
            match t {
                Term::Var(v) => params
                    .iter()
                    .find(|(n, _)| n == v)
                    .map(|(_, a)| a.clone())
                    .unwrap_or_else(|| ActionArg::Symbol(v.clone())),
                Term::Symbol(s) => ActionArg::Symbol(s.clone()),
                Term::Number(x) => ActionArg::Number(*x),
            }
        };
        let feature_params: Vec<(String, ActionArg)> = f
            .params
            .iter()
            .zip(&key.args)
            .map(|(p, a)| (p.name.clone(), self.action_arg(a)))
            .collect();
        let template_params: Vec<(String, ActionArg)> = template
            .params
            .iter()
            .zip(&s.template_args)
            .map(|(p, t)| (p.name.clone(), bind(t, &feature_params)))
            .collect();
        let robot_actions: Vec<RobotAction> = template
            .actions
            .iter()
            .map(|a| RobotAction {
                name: a.name.clone(),
                args: a.args.iter().map(|t| bind(t, &template_params)).collect(),
            })
            .collect();
        let args: Vec<String> = key.args.iter().map(|a| self.world.arg_name(a)).collect();
        let leaf = path.last().cloned().unwrap_or_default();
        let action = ActionId(self.next_action);
        self.next_action += 1;
        Check {
            action,
            candidate: candidate.to_owned(),
            feature: feature.to_owned(),
            path,
            leaf,
            simple_feature: f.name.clone(),
            args,
            template: template.name.clone(),
            cost: robot_actions.iter().map(|a| self.domain.cost(&a.name)).sum(),
            robot_actions,
        }
    }

    fn action_arg(&self, a: &ArgKey) -> ActionArg {
        match a {
            ArgKey::Object(_) => ActionArg::Object {
                id: self.world.arg_name(a),
                at: self.world.arg_position(a),
            },
            ArgKey::Location { .. } => ActionArg::Location {
                name: self.world.arg_name(a),
                at: self.world.arg_position(a),
            },
            ArgKey::Symbol(s) => ActionArg::Symbol(s.clone()),
        }
    }

    /// No candidate can be checked: the paper's exploration task, or failure.
    fn explore_or_fail(&mut self) -> (Decision, Option<Target>, String) {
        let robot = self.world.robot;
        let unvisited = self.world.sectors.iter().enumerate().filter(|(_, s)| !s.visited);
        let best = match robot {
            Some(r) => unvisited.min_by(|a, b| a.1.at.distance(r).total_cmp(&b.1.at.distance(r))),
            None => unvisited.min_by_key(|(i, _)| *i),
        };
        if let Some((i, sector)) = best {
            let action = ActionId(self.next_action);
            self.next_action += 1;
            let reason = match robot {
                Some(_) => format!("no checkable candidate: explore the nearest unvisited sector {}", sector.name),
                None => format!("no checkable candidate: explore unvisited sector {}", sector.name),
            };
            let decision = Decision::Explore(Explore {
                action,
                sector: sector.name.clone(),
                at: sector.at,
            });
            return (decision, Some(Target::Sector(i as u32)), reason);
        }
        let undecidable = self.candidates.iter().any(|c| c.tree.root().truth == Truth::Undecided);
        if undecidable {
            let reason = "every remaining candidate has only features that stayed undecided, and no sector is left".to_owned();
            (Decision::Failed(Failed::Undecidable), None, reason)
        } else {
            let reason = "no candidate is left and every sector was visited".to_owned();
            (Decision::Failed(Failed::NoCandidate), None, reason)
        }
    }

    fn decision_record(&self, d: &Decision) -> DecisionRecord {
        match d {
            Decision::Check(c) => DecisionRecord::Check {
                action: c.action.0,
                candidate: c.candidate.clone(),
                feature: c.feature.clone(),
                path: c.path.clone(),
                robot_actions: c.robot_actions.iter().map(|a| a.to_string()).collect(),
            },
            Decision::Explore(e) => DecisionRecord::Explore {
                action: e.action.0,
                sector: e.sector.clone(),
            },
            Decision::Found(f) => DecisionRecord::Found {
                object: f.object.clone(),
            },
            Decision::Failed(f) => DecisionRecord::Failed {
                reason: format!("{f:?}"),
            },
        }
    }

    fn candidate_records(&self) -> Vec<CandidateRecord> {
        self.candidates.iter().map(|c| self.candidate_record(c)).collect()
    }

    fn candidate_record(&self, c: &Candidate) -> CandidateRecord {
        CandidateRecord {
            object: self.world.objects[c.object as usize].id.clone(),
            p: c.tree.root().p,
            truth: c.tree.root().truth,
            checkable: c.tree.root().open > 0,
        }
    }

    // ---- percepts ----------------------------------------------------------

    /// Checks every percept against the domain and the world model without
    /// changing anything.
    fn validate(&self, percepts: &[Percept]) -> Result<(), EngineError> {
        let mut new_objects = BTreeSet::new();
        for (i, p) in percepts.iter().enumerate() {
            let err = |kind, what: String| Err(EngineError::percept(i, kind, what));
            match p {
                Percept::Robot { at } => finite(i, "the robot's position", *at)?,
                Percept::Sector { name, at } => {
                    if name.is_empty() {
                        return err(EngineErrorKind::Invalid, "a sector has an empty name".into());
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
                Percept::Belief { feature, args, value, p } => {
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
    fn validate_fact(&self, i: usize, feature: &str, arity: usize, value: Option<&str>) -> Result<(), EngineError> {
        let err = |kind, what: String| Err(EngineError::percept(i, kind, what));
        let Some(id) = self.domain.feature_id(feature) else {
            return err(EngineErrorKind::UnknownFeature, format!("unknown feature `{feature}`"));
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
                format!("feature `{feature}` takes {} argument(s), the percept gives {arity}", f.params.len()),
            );
        }
        if let Some(v) = value
            && s.value_index(v).is_none()
        {
            return err(
                EngineErrorKind::UnknownValue,
                format!("`{v}` is not a value of `{feature}` (values: {})", s.values.join(", ")),
            );
        }
        Ok(())
    }

    fn validate_object(&self, i: usize, id: &str, new_objects: &BTreeSet<&str>) -> Result<(), EngineError> {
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
    fn apply(&mut self, percepts: &[Percept]) {
        let before = self.evaluations;
        let candidates_before = self.candidates.len();
        let mut new_objects = Vec::new();
        let mut touched = BTreeSet::new();
        for p in percepts {
            match p {
                Percept::Robot { at } => self.world.robot = Some(*at),
                Percept::Sector { name, at } => match self.world.sectors.iter_mut().find(|s| &s.name == name) {
                    Some(s) => s.at = *at,
                    None => self.world.sectors.push(Sector {
                        name: name.clone(),
                        at: *at,
                        visited: false,
                    }),
                },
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
                Percept::Belief { feature, args, value, p } => {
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

    fn perceive_object(&mut self, o: &ObjectPercept, touched: &mut BTreeSet<u32>) {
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
                let viewpoints: Vec<Option<Vec2>> = o.viewpoints.iter().flatten().map(|v| Some(*v)).collect();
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
            let (tree, evaluations) =
                Tree::instantiate(&self.domain, &self.config, &self.query, &mut self.world, idx, c);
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
    fn fact(&mut self, feature: &str, args: &[String]) -> u32 {
        let feature = self.domain.feature_id(feature).unwrap_or(ferret_lang::model::FeatureId(0));
        let args = args.iter().map(|a| self.world.arg_key(a)).collect();
        self.world.intern(FactKey { feature, args })
    }

    /// Records an observed value. The first observed value of a fact stands:
    /// with the paper's perfect checks, facts do not change.
    fn observe(&mut self, fact: u32, value: &str, touched: &mut BTreeSet<u32>) {
        let s = simple(&self.domain, self.world.facts[fact as usize].key.feature);
        let Some(v) = s.value_index(value) else { return };
        if self.world.facts[fact as usize].value.is_some() {
            return;
        }
        self.world.facts[fact as usize].value = Some(v as u32);
        touched.extend(self.refresh_fact(fact));
    }

    /// Re-evaluates every leaf reading `fact` or conditioned on it; returns
    /// the candidates touched.
    fn refresh_fact(&mut self, fact: u32) -> Vec<u32> {
        let f = &self.world.facts[fact as usize];
        let leaves: Vec<LeafRef> = f.leaves.iter().chain(&f.dependents).copied().collect();
        let mut touched = Vec::new();
        for LeafRef { candidate, node } in leaves {
            let c = &mut self.candidates[candidate as usize];
            let n = c.tree.propagate(&self.domain, &self.config, &self.world, node);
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

fn explain(pick: &Pick, options: usize) -> String {
    let mut s = format!(" (score {:.4}", pick.score);
    if options > 1 {
        s.push_str(&format!(", best of {options}"));
    }
    if pick.tied > 1 {
        s.push_str(&format!(", tie among {} broken", pick.tied));
    }
    s.push(')');
    s
}
