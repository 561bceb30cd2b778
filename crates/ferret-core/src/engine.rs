//! The engine: the paper's monitoring, Active-Inference and Check-Feature
//! processes as a step-driven state machine.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Query, TargetModel};
use glam::Vec2;
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

use crate::decision::{Accepted, ActionId, Decision, Failed, Found};
use crate::error::EngineError;
use crate::percept::Percept;
use crate::strategy::{Probability, Strategy, TieBreak};
use crate::trace::{CandidateRecord, DecisionRecord, FeatureRecord, TraceEvent};
use crate::tree::{NO_PARENT, NodeKind, Tree};
use crate::truth::Truth;
use crate::world::{World, location_name};

mod index;
mod monitor;
mod select;
mod validate;

pub use validate::ConfigProblem;

/// The candidates' match odds summed, for a unique target: certain
/// candidates (infinite odds) are counted apart so that they never swamp the
/// finite odds of the others.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct OddsTally {
    /// The sum of the finite odds.
    pub sum: f64,
    /// How many candidates are certain.
    pub certain: u32,
}

impl OddsTally {
    /// The probability that the candidate with match odds `odds` is the
    /// target: `odds / sum`, or an equal share among the certain ones.
    pub fn share(&self, odds: f64) -> f64 {
        if self.certain > 0 {
            if odds.is_infinite() {
                1.0 / f64::from(self.certain)
            } else {
                0.0
            }
        } else if self.sum > 0.0 {
            (odds / self.sum).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Takes `odds` into the tally (`sign` +1) or out of it (-1).
    fn add(&mut self, odds: f64, sign: f64) {
        if odds.is_infinite() {
            self.certain = if sign > 0.0 {
                self.certain + 1
            } else {
                self.certain.saturating_sub(1)
            };
        } else {
            self.sum += sign * odds;
        }
    }
}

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
    /// How a reading is weighed: taken as the truth (the paper) or as
    /// evidence under the template's declared sensor model.
    pub checks: Checks,
    /// A simple feature instance with at least one reading is decided true
    /// (1) once P(it holds | readings) reaches this threshold.
    pub accept: f64,
    /// ... and decided false (0) once that posterior falls to this threshold.
    pub reject: f64,
    /// How many decided readings one simple feature instance may take while
    /// it stays undecided; with [`EngineConfig::max_undecided`] this bounds
    /// the search under noisy checks.
    pub max_readings: u32,
    /// ρ in [0, 1) of the repeated-look model: a reading taken within
    /// [`EngineConfig::same_place`] of an earlier reading of the same fact
    /// repeats that reading with probability ρ and is a fresh, independent
    /// reading otherwise (see [`Checks::Bayes`]).
    pub repeat_correlation: f64,
    /// Readings of one fact taken within this many metres of each other
    /// count as taken from the same place.
    pub same_place: f32,
    /// Independent candidates or a unique target; `None` takes the domain's
    /// (`target unique;`), whose default is the paper's independent candidates.
    pub target: Option<TargetModel>,
    /// Soft elimination under [`Checks::Bayes`]: while an unvisited sector
    /// remains, a candidate whose readings left P(c) below this waits, and
    /// the robot explores first.
    pub explore_below: f64,
}

/// How the engine weighs a reading of a simple feature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Checks {
    /// The paper's: every check is perfect (TPR 1, FPR 0). The first reading
    /// of a fact decides it and later readings are ignored; declared sensor
    /// models are not used. This is the paper-faithful engine.
    Perfect,
    /// Bayes' rule with the template's declared sensor model at the reading's
    /// distance (a template without one is perfect, so a domain without
    /// `sensor` items makes the decisions of [`Checks::Perfect`], except
    /// that a check that came back undecided is retried from another
    /// observation location first). Each fact keeps the
    /// likelihood of its readings under each value; a leaf's probability is
    /// the posterior P(value | readings) from its (conditional) prior; it is
    /// decided at [`EngineConfig::accept`] / [`EngineConfig::reject`] and
    /// otherwise stays undecided and may be checked again.
    ///
    /// Repeated looks from the same place are not independent: a reading
    /// taken within [`EngineConfig::same_place`] of an earlier reading of the
    /// same fact copies the latest such reading with probability ρ
    /// ([`EngineConfig::repeat_correlation`]) and is fresh otherwise, so its
    /// likelihood is `ρ·[same value as before] + (1-ρ)·P(value | truth)`.
    /// Confirming the same value from the same place thus counts for less
    /// than an independent look; a different value counts in full.
    #[default]
    Bayes,
}

impl Default for EngineConfig {
    fn default() -> EngineConfig {
        EngineConfig {
            max_undecided: 3,
            viewpoint_radius: 1.0,
            tie_break: TieBreak::Random,
            record_trace: true,
            checks: Checks::Bayes,
            accept: 0.99,
            reject: 0.03,
            max_readings: 6,
            repeat_correlation: 0.2,
            same_place: 0.5,
            target: None,
            explore_below: 0.1,
        }
    }
}

impl EngineConfig {
    /// The paper-faithful settings: [`Checks::Perfect`], everything else
    /// default.
    pub fn paper() -> EngineConfig {
        EngineConfig {
            checks: Checks::Perfect,
            ..EngineConfig::default()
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
    ///
    /// # Panics
    /// If the query was minted by another domain or the settings are
    /// invalid; [`EngineBuilder::try_build`] returns the reason instead. A
    /// query from [`Domain::query`] or [`Domain::parse_query`] of the same
    /// domain always belongs to it, and the checker has refused every query
    /// the engine could not run.
    pub fn build(self) -> Engine {
        match self.try_build() {
            Ok(engine) => engine,
            Err(e) => panic!("{e}"),
        }
    }

    /// The engine, or why the query or the settings are refused: a query
    /// checked against another domain ([`Domain::owns`]); a `max_undecided`
    /// of 0; a viewpoint radius that is not a positive number.
    pub fn try_build(self) -> Result<Engine, EngineError> {
        validate::query(&self.domain, &self.query)?;
        validate::config(&self.config)?;
        let leaf_costs = self
            .domain
            .features()
            .iter()
            .map(|f| match &f.kind() {
                FeatureKind::Simple(s) => {
                    let t = self.domain.template(s.template());
                    t.actions().iter().map(|a| self.domain.cost(a.name())).sum()
                }
                FeatureKind::Complex(_) => 0.0,
            })
            .collect();
        let world = World {
            viewpoint_radius: self.config.viewpoint_radius,
            ..World::default()
        };
        let target = self.config.target.unwrap_or(self.domain.target());
        Ok(Engine {
            domain: self.domain,
            query: self.query,
            config: self.config,
            strategy: self.strategy,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            world,
            candidates: Vec::new(),
            leaf_costs,
            pending: None,
            next_action: 1,
            found: None,
            found_traced: false,
            accepted: None,
            failed: None,
            index: index::CandidateIndex::default(),
            target,
            odds: OddsTally::default(),
            decisions: 0,
            observations: 0,
            evaluations: 0,
            trace: Vec::new(),
        })
    }
}

/// A candidate: an object partially matching the query, with its tree.
struct Candidate {
    object: u32,
    tree: Tree,
    evaluations: u64,
    /// Its match odds P/(1-P), as last added into [`Engine::odds`].
    odds: f64,
    /// P(c) when it became a candidate.
    p_initial: f64,
}

/// The match odds P/(1-P) of a candidate's root: 0 eliminated, infinite
/// when certain (matched, or P = 1).
pub(crate) fn match_odds(p: f64, truth: Truth) -> f64 {
    match truth {
        Truth::False => 0.0,
        Truth::True => f64::INFINITY,
        Truth::Undecided if p >= 1.0 => f64::INFINITY,
        Truth::Undecided => p.max(0.0) / (1.0 - p),
    }
}

enum Target {
    Leaf {
        candidate: u32,
        node: u32,
        fact: u32,
    },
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
/// assert_eq!(check.template, "look-for-mark");
/// assert!(check.robot_actions[0].to_string().starts_with("move-to(gb-1/l")); // one of 3 locations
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
    /// Whether the `Found` decision has been traced (it is traced once).
    found_traced: bool,
    /// An answer the strategy accepted unverified (final, unless a
    /// complete match arrives).
    accepted: Option<Accepted>,
    /// A failure already decided and traced, until new percepts arrive.
    failed: Option<Failed>,
    /// Candidates by the strategy's key.
    index: index::CandidateIndex,
    /// Independent candidates or a unique target.
    target: TargetModel,
    /// The candidates' match odds, kept up to date (unique target).
    odds: OddsTally,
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
    /// P(c): Eq. (1) for independent candidates; for a unique target the
    /// probability that this candidate is the one, its match odds
    /// normalised over all candidates (Blackwell's renormalisation).
    pub p: f64,
    /// Eq. (1) alone, P(c matches), whatever the target model.
    pub p_match: f64,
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
                p: self.target_probability(c),
                p_match: c.tree.root().p,
                truth: c.tree.root().truth,
                checkable: c.tree.root().open > 0,
                evaluations: c.evaluations,
            })
            .collect()
    }

    /// The observation locations of object `id`, by name, with positions
    /// where known.
    pub fn viewpoints(&self, id: &str) -> Vec<(String, Option<Vec2>)> {
        let Some(o) = self.world.object(id) else {
            return Vec::new();
        };
        let obj = &self.world.objects[o as usize];
        (0..obj.viewpoints.len() as u32)
            .map(|k| (location_name(&obj.id, k), self.world.viewpoint(o, k)))
            .collect()
    }

    /// Records percepts. All are validated first: on error none is applied.
    pub fn perceive(
        &mut self,
        percepts: impl IntoIterator<Item = Percept>,
    ) -> Result<(), EngineError> {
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
        let readings_before = match &self.pending {
            Some(Pending {
                target: Target::Leaf { fact, .. },
                ..
            }) => self.world.readings(*fact),
            _ => 0,
        };
        self.apply(&percepts);
        let Some(pending) = self.pending.take() else {
            return Err(EngineError::unknown_action(action, None));
        };
        match pending.target {
            Target::Sector(s) => {
                self.world.sectors[s as usize].visited = true;
                // Candidates set aside may come back (soft elimination).
                self.index.rebuild = true;
                if self.config.record_trace {
                    self.trace.push(TraceEvent::Explored {
                        step: self.decisions,
                        action: action.0,
                        sector: self.world.sectors[s as usize].name.clone(),
                    });
                }
                Ok(None)
            }
            Target::Leaf {
                candidate,
                node,
                fact,
            } => {
                self.observations += 1;
                if self.world.readings(fact) == readings_before {
                    // No decided reading: count the try; the leaf may now be given up.
                    let robot = self.world.robot;
                    let f = &mut self.world.facts[fact as usize];
                    f.tries += 1;
                    f.tried_at.extend(robot);
                    self.refresh_fact(fact, &mut Default::default());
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
                    let posterior = match c.tree.nodes[node as usize].kind {
                        NodeKind::Leaf { wanted, given, .. } => {
                            self.world.posterior(&self.domain, fact, wanted, given)
                        }
                        NodeKind::Junction(..) => c.tree.nodes[node as usize].p,
                    };
                    let event = TraceEvent::Checked {
                        step: self.decisions,
                        action: action.0,
                        observation: self.observations,
                        candidate: self.world.objects[c.object as usize].id.clone(),
                        leaf: c.tree.nodes[node as usize].label.clone(),
                        result,
                        posterior,
                        readings: self.world.readings(fact) as u32,
                        folded,
                        p: self.target_probability(c),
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
            return self.found_decision(o);
        }
        if let Some(a) = &self.accepted {
            return Decision::Accepted(a.clone());
        }
        if let Some(p) = &self.pending {
            return p.decision.clone();
        }
        if let Some(f) = self.failed {
            return Decision::Failed(f);
        }
        self.decisions += 1;
        let (decision, target, reason) = match self.choose_check() {
            Some(select::Chosen::Check(check, target, reason)) => {
                (Decision::Check(check), Some(target), reason)
            }
            Some(select::Chosen::Stop(decision, reason)) => (decision, None, reason),
            None => self.explore_or_fail(),
        };
        self.trace_decision(&decision, reason);
        match (target, &decision) {
            (Some(target), _) => {
                self.pending = Some(Pending {
                    decision: decision.clone(),
                    target,
                });
            }
            (None, Decision::Failed(f)) => self.failed = Some(*f),
            (None, Decision::Accepted(a)) => self.accepted = Some(a.clone()),
            (None, _) => {}
        }
        decision
    }

    /// `Found`, traced the first time; a pending action is moot.
    fn found_decision(&mut self, o: u32) -> Decision {
        let decision = Decision::Found(Found {
            object: self.world.objects[o as usize].id.clone(),
        });
        if !self.found_traced {
            self.found_traced = true;
            self.decisions += 1;
            let reason = match self.pending.take().and_then(|p| p.decision.action()) {
                Some(a) => {
                    format!("a complete match: the answer (pending action {a} is cancelled)")
                }
                None => "a complete match: the answer".to_owned(),
            };
            self.trace_decision(&decision, reason);
        }
        decision
    }

    fn trace_decision(&mut self, decision: &Decision, reason: String) {
        if self.config.record_trace {
            let event = TraceEvent::Decided {
                step: self.decisions,
                observation: self.observations,
                candidates: self.candidate_records(),
                decision: self.decision_record(decision),
                reason,
            };
            self.trace.push(event);
        }
    }

    fn decision_record(&self, d: &Decision) -> DecisionRecord {
        match d {
            Decision::Check(c) => DecisionRecord::Check {
                action: c.action.0,
                candidate: c.candidate.clone(),
                feature: c.feature.clone(),
                path: c.path.clone(),
                simple_feature: c.simple_feature.clone(),
                args: c.args.clone(),
                robot_actions: c.robot_actions.iter().map(|a| a.to_string()).collect(),
            },
            Decision::Explore(e) => DecisionRecord::Explore {
                action: e.action.0,
                sector: e.sector.clone(),
            },
            Decision::Found(f) => DecisionRecord::Found {
                object: f.object.clone(),
            },
            Decision::Accepted(a) => DecisionRecord::Accepted {
                object: a.object.clone(),
                p: a.p,
            },
            Decision::Failed(f) => DecisionRecord::Failed {
                reason: match f {
                    Failed::NoCandidate => "no-candidate",
                    Failed::Undecidable => "undecidable",
                    Failed::GaveUp => "gave-up",
                }
                .to_owned(),
            },
        }
    }

    fn candidate_records(&self) -> Vec<CandidateRecord> {
        self.candidates
            .iter()
            .map(|c| self.candidate_record(c))
            .collect()
    }

    /// P(c) in the search's target model (see [`CandidateSummary::p`]).
    fn target_probability(&self, c: &Candidate) -> f64 {
        match self.target {
            TargetModel::Independent => c.tree.root().p,
            TargetModel::Unique => self.odds.share(c.odds),
        }
    }

    /// Re-adds candidate `c`'s match odds into the unique-target sum after
    /// its tree changed.
    fn retally(&mut self, c: u32) {
        let cand = &mut self.candidates[c as usize];
        let root = cand.tree.root();
        let (old, odds) = (cand.odds, match_odds(root.p, root.truth));
        cand.odds = odds;
        self.odds.add(old, -1.0);
        self.odds.add(odds, 1.0);
        // Taking a term much larger than what remains out of a running sum
        // loses the remainder's precision: add the remainder up again.
        if old.is_finite() && old > 1e4 * self.odds.sum.abs() {
            self.odds.sum = self
                .candidates
                .iter()
                .map(|c| c.odds)
                .filter(|o| o.is_finite())
                .sum();
        }
    }

    /// Soft elimination (under [`Checks::Bayes`], for candidates read by an
    /// imperfect sensor; the paper explores only when no candidate is
    /// left): while an unvisited sector remains, a candidate waits when its
    /// readings made it unlikely (P(c) below
    /// [`EngineConfig::explore_below`]), or when every open check has been
    /// read at least once and it became less likely than when it was
    /// perceived, so that the robot explores before looking again at what
    /// it has already seen.
    fn set_aside(world: &World, config: &EngineConfig, unvisited: bool, c: &Candidate) -> bool {
        if config.checks == Checks::Perfect || !unvisited {
            return false;
        }
        // Only imperfect readings set a candidate aside: a perfect one
        // decides its leaf, and the paper goes on with the candidate.
        let root = c.tree.root();
        c.tree.has_soft_reading(world)
            && (root.p < config.explore_below
                || (root.p < c.p_initial && c.tree.all_open_leaves_read(world)))
    }

    /// The unique-target sum, or `None` for independent candidates.
    pub(crate) fn unique_odds(&self) -> Option<OddsTally> {
        (self.target == TargetModel::Unique).then_some(self.odds)
    }

    fn candidate_record(&self, c: &Candidate) -> CandidateRecord {
        CandidateRecord {
            object: self.world.objects[c.object as usize].id.clone(),
            p: self.target_probability(c),
            truth: c.tree.root().truth,
            checkable: c.tree.root().open > 0,
        }
    }
}
