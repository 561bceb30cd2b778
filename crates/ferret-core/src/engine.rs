//! The engine: the paper's monitoring, Active-Inference and Check-Feature
//! processes as a step-driven state machine.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::{Query, TargetModel};
use glam::Vec2;
use rand::rngs::ChaCha8Rng;

use crate::belief::{BeliefState, location_name};
use crate::config::EngineConfig;
use crate::decision::{Accepted, ActionId, Decision, Failed, Found};
use crate::error::EngineError;
use crate::odds::{OddsTally, match_odds};
use crate::percept::Percept;
use crate::strategy::{DefaultChoice, Strategy};
use crate::trace::TraceEvent;
use crate::truth::Truth;

mod adapt;
pub(crate) mod builder;
mod candidate;
mod explore;
mod grow;
mod index;
mod marks;
mod monitor;
mod paths;
mod pending;
mod policy;
mod record;
mod recover;
mod select;
mod spatial;
mod validate;
mod verify;
mod watchers;

use candidate::Candidate;
pub use candidate::CandidateSummary;
use pending::{Chosen, Pending, Target};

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
///   produced and evaluates the checked feature: 0 eliminates the candidate
///   (under [`crate::CheckMode::Bayes`], sets it aside: see `recover.rs`),
///   1 moves the feature towards `sat(c)`, u leaves it undecided (at most
///   [`EngineConfig::max_undecided`] times).
///
/// The engine does no I/O, reads no clock and holds no global state; its
/// only randomness is a [`ChaCha8Rng`] seeded by [`crate::EngineBuilder::seed`].
///
/// # Example
///
/// ```
/// use ferret_core::{Decision, Engine, ObjectPercept};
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
/// engine.report(check.action, [check.answer(true)]).unwrap(); // the mark is seen
/// assert_eq!(engine.report(check.action, [check.answer(true)]).unwrap_err().kind(),
///            ferret_core::EngineErrorKind::UnknownAction); // closed once
/// assert!(matches!(engine.next_decision(), Decision::Found(f) if f.object == "gb-1"));
/// ```
pub struct Engine {
    domain: Arc<Domain>,
    query: Query,
    config: EngineConfig,
    strategy: Box<dyn Strategy>,
    /// Why the strategy is the one in use, when the builder was given none.
    default_choice: Option<DefaultChoice>,
    rng: ChaCha8Rng,
    belief: BeliefState,
    candidates: Vec<Candidate>,
    /// Declared cost of each simple feature's observation action, by feature id.
    leaf_costs: Vec<f64>,
    pending: Option<Pending>,
    next_action: u32,
    found: Option<u32>,
    /// Whether the `Found` decision has been traced (it is traced once).
    found_traced: bool,
    /// The action in flight when `Found` ended the search.
    cancelled: Option<ActionId>,
    /// An answer the strategy accepted unverified (final, unless a
    /// complete match arrives).
    accepted: Option<Accepted>,
    /// A failure already decided and traced, until new percepts arrive.
    failed: Option<Failed>,
    /// Candidates whose tree is satisfied but whose P(complete match) is
    /// below `accept_answer` (Bayes): to verify before answering.
    satisfied: Vec<u32>,
    /// Why the answer was given below `accept_answer`, for the trace.
    found_note: Option<String>,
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
    /// What changed since the last `Decided` event.
    changed: marks::Changed,
    /// The candidates whose trees go through each class of objects.
    watchers: watchers::Watchers,
    /// What the search learnt of its sensors (`EngineConfig::adapt_sensors`).
    adaptation: adapt::Adaptation,
}

impl Engine {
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

    /// Which default the engine uses and why, when it was built without a
    /// strategy ([`crate::EngineBuilder::strategy`]); `None` when the
    /// caller chose one.
    pub fn default_choice(&self) -> Option<&DefaultChoice> {
        self.default_choice.as_ref()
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
        self.belief.robot
    }

    /// The observation locations of object `id`, by name, with positions
    /// where known.
    pub fn viewpoints(&self, id: &str) -> Vec<(String, Option<Vec2>)> {
        let Some(o) = self.belief.object(id) else {
            return Vec::new();
        };
        let obj = &self.belief.objects[o as usize];
        (0..obj.viewpoints.len() as u32)
            .map(|k| (location_name(&obj.id, k), self.belief.viewpoint(o, k)))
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
            if let (Some(o), true) = (self.found, self.cancelled == Some(action)) {
                let object = &self.belief.objects[o as usize].id;
                return Err(EngineError::cancelled(action, object));
            }
            return Err(EngineError::unknown_action(action, pending_id));
        }
        let percepts: Vec<Percept> = percepts.into_iter().collect();
        self.validate(&percepts)?;
        if let Some(Pending {
            decision: Decision::Check(check),
            ..
        }) = &self.pending
        {
            let answered = percepts
                .iter()
                .any(|p| matches!(p, Percept::Observation(o) if check.is_answered_by(o)));
            if !answered {
                let fact = format!("{}({})", check.simple_feature, check.args.join(", "));
                return Err(EngineError::unanswered(action, fact));
            }
        }
        let readings_before = match &self.pending {
            Some(Pending {
                target: Target::Leaf { fact, .. },
                ..
            }) => self.belief.readings(*fact),
            _ => 0,
        };
        let coverage_before = match &self.pending {
            Some(Pending {
                target: Target::Sector(s),
                ..
            }) => self.belief.sectors[*s as usize].coverage,
            _ => 0.0,
        };
        self.apply(&percepts);
        let Some(pending) = self.pending.take() else {
            return Err(EngineError::unknown_action(action, None));
        };
        match pending.target {
            Target::Sector(s) => {
                let sector = &mut self.belief.sectors[s as usize];
                let reported = percepts.iter().any(
                    |p| matches!(p, Percept::Coverage { sector: name, .. } if *name == sector.name),
                );
                sector.visits += 1;
                // Why 1 without a report: a bridge that knows nothing of
                // coverage explores a sector once, as the paper does.
                if !reported {
                    sector.coverage = 1.0;
                }
                sector.stalled = sector.coverage <= coverage_before;
                // Candidates set aside may come back (soft elimination).
                self.index.rebuild = true;
                if self.config.record_trace {
                    let sector = &self.belief.sectors[s as usize];
                    self.trace.push(TraceEvent::Explored {
                        step: self.decisions,
                        action: action.0,
                        sector: sector.name.clone(),
                        coverage: sector.coverage,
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
                if self.belief.readings(fact) == readings_before {
                    // No decided reading: count the try; the leaf may now be given up.
                    let robot = self.belief.robot;
                    let f = &mut self.belief.facts[fact as usize];
                    f.tries += 1;
                    // A place tried again is still one place to avoid: the
                    // list stays as long as the places, not the tries.
                    if let Some(at) = robot
                        && !f.tried_at.contains(&at)
                    {
                        f.tried_at.push(at);
                    }
                    self.refresh_fact(fact, &mut Default::default());
                }
                let result = self.candidates[candidate as usize].tree.nodes[node as usize].truth;
                self.trace_checked(action, candidate, node, fact);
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
        if let Some(f) = &self.failed {
            return Decision::Failed(f.clone());
        }
        if let Some(d) = self.verify() {
            return d;
        }
        self.decisions += 1;
        let (decision, target, reason) = match self.choose_check() {
            Some(Chosen::Check(check, target, reason)) => {
                (Decision::Check(check), Some(target), reason)
            }
            Some(Chosen::Stop(decision, reason)) => (decision, None, reason),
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
            (None, Decision::Failed(f)) => self.failed = Some(f.clone()),
            (None, Decision::Accepted(a)) => self.accepted = Some(a.clone()),
            (None, _) => {}
        }
        decision
    }

    /// `Found`, traced the first time, when the action in flight (if any)
    /// is cancelled.
    fn found_decision(&mut self, o: u32) -> Decision {
        let first = !self.found_traced;
        if first {
            self.found_traced = true;
            self.decisions += 1;
            self.cancelled = self.pending.take().and_then(|p| p.decision.action());
        }
        let confidence = self
            .candidates
            .iter()
            .position(|c| c.object == o)
            .map_or(1.0, |c| self.confidence(c as u32));
        let decision = Decision::Found(Found {
            object: self.belief.objects[o as usize].id.clone(),
            cancelled: self.cancelled,
            confidence,
        });
        if first {
            let mut reason = match self.cancelled {
                Some(a) => {
                    format!("a complete match: the answer (pending action {a} is cancelled)")
                }
                None => "a complete match: the answer".to_owned(),
            };
            if let Some(note) = self.found_note.take() {
                reason.push_str("; ");
                reason.push_str(&note);
            }
            self.trace_decision(&decision, reason);
        }
        decision
    }
}

impl Engine {
    /// Every object that became a candidate, in perception order, with its
    /// current state (eliminated and matched ones included), borrowed.
    pub fn candidates(&self) -> impl ExactSizeIterator<Item = CandidateSummary<'_>> + '_ {
        self.candidates.iter().map(|c| CandidateSummary {
            object: &self.belief.objects[c.object as usize].id,
            target_share: self.target_probability(c),
            p_match: c.tree.root().p,
            truth: c.tree.root().truth,
            checkable: c.tree.root().open > 0,
            evaluations: c.evaluations,
        })
    }

    /// P(c) in the search's target model (see [`CandidateSummary::target_share`]).
    fn target_probability(&self, c: &Candidate) -> f64 {
        match self.target {
            TargetModel::Independent => c.tree.root().p,
            TargetModel::Unique => self.odds.share(c.odds),
        }
    }

    /// Re-adds candidate `c`'s match odds into the unique-target sum after
    /// its tree changed.
    pub(crate) fn retally(&mut self, c: u32) {
        let cand = &mut self.candidates[c as usize];
        let root = cand.tree.root();
        let (old, odds) = (cand.odds, match_odds(root.p, root.truth));
        cand.odds = odds;
        if self.config.record_trace {
            self.changed.candidates.mark(c);
        }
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

    /// The unique-target sum, or `None` for independent candidates.
    pub(crate) fn unique_odds(&self) -> Option<OddsTally> {
        (self.target == TargetModel::Unique).then_some(self.odds)
    }
}
