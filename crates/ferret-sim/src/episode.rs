//! One search from start to end: the engine and the world, stepped together.

use ferret_core::{Decision, Engine, EngineBuilder, Failed, Percept, TraceEvent};
use glam::Vec2;

use crate::event::{LogEvent, SimEvent};
use crate::scenario::Scenario;
use crate::world::World;

/// How to run an episode.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeOptions {
    /// Record the engine's trace and the simulator's events (off for mass runs).
    pub record: bool,
    /// A bound on decisions; `None`: the scenario's `max-decisions`.
    pub max_decisions: Option<u32>,
    /// Tell the engine what driving costs after every move
    /// ([`World::path_costs`]: path lengths round walls), so that the
    /// strategies weigh paths, not straight lines (on by default; off, the
    /// engine counts straight lines, as before issue 14).
    pub path_costs: bool,
}

impl Default for EpisodeOptions {
    fn default() -> EpisodeOptions {
        EpisodeOptions {
            record: true,
            max_decisions: None,
            path_costs: true,
        }
    }
}

impl EpisodeOptions {
    /// No trace, no log: for mass runs.
    pub fn fast() -> EpisodeOptions {
        EpisodeOptions {
            record: false,
            ..EpisodeOptions::default()
        }
    }
}

/// How an episode ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Outcome {
    /// The engine answered `object`; `correct` tells whether it truly
    /// answers the query (ground truth, [`Scenario::matches`]).
    Found {
        /// The answer.
        object: String,
        /// Whether it is right.
        correct: bool,
    },
    /// The engine's strategy answered `object` without verifying it
    /// ([`ferret_core::Decision::Accepted`]: further checks were not worth
    /// their cost); `correct` as for `Found`. Kept apart from `Found`, whose
    /// answer every check confirmed.
    Accepted {
        /// The answer.
        object: String,
        /// Whether it is right.
        correct: bool,
    },
    /// The engine gave up.
    Failed(Failed),
    /// The decision bound was reached (a safety net).
    DecisionLimit,
    /// The engine refused a report (an invariant breach on either side;
    /// never expected): the message.
    Refused(String),
}

impl Outcome {
    /// The object answered (found or accepted), if any.
    pub fn answer(&self) -> Option<&str> {
        match self {
            Outcome::Found { object, .. } | Outcome::Accepted { object, .. } => Some(object),
            Outcome::Failed(_) | Outcome::DecisionLimit | Outcome::Refused(_) => None,
        }
    }

    /// Its name in records and summaries: `found`, `wrong` (a wrong object
    /// found), `accepted`, `accepted-wrong`, `failed`, `decision-limit` or
    /// `refused`.
    pub fn name(&self) -> &'static str {
        match self {
            Outcome::Found { correct: true, .. } => "found",
            Outcome::Found { correct: false, .. } => "wrong",
            Outcome::Accepted { correct: true, .. } => "accepted",
            Outcome::Accepted { correct: false, .. } => "accepted-wrong",
            Outcome::Failed(_) => "failed",
            Outcome::DecisionLimit => "decision-limit",
            Outcome::Refused(_) => "refused",
        }
    }
}

/// An object's observation locations as the engine names and places them
/// ([`Engine::viewpoints`]).
pub type Viewpoints = Vec<(String, Option<Vec2>)>;

/// When an object was first perceived.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectRecord {
    /// The object.
    pub id: String,
    /// Whether it truly answers the query.
    pub answer: bool,
    /// Decisions made before it was perceived (`Some(0)`: at the start);
    /// `None`: never perceived.
    pub perceived_at_decision: Option<u32>,
    /// Checks reported before it was perceived.
    pub perceived_at_observation: Option<u32>,
    /// Where the robot was when it perceived it.
    pub perceived_from: Option<Vec2>,
}

/// Everything an episode produced.
#[derive(Clone, Debug, PartialEq)]
pub struct EpisodeReport {
    /// The scenario's name.
    pub scenario: String,
    /// The seed.
    pub seed: u64,
    /// How it ended.
    pub outcome: Outcome,
    /// How sure the engine was of its answer ([`ferret_core::Found::confidence`],
    /// or the target share of an answer accepted unverified); `None`
    /// without an answer.
    pub confidence: Option<f64>,
    /// Decisions the engine made (checks and explorations).
    pub decisions: u32,
    /// Checks reported (observation actions).
    pub observations: u32,
    /// Explorations done.
    pub explorations: u32,
    /// Metres driven.
    pub path_length: f64,
    /// Seconds driven at the robot's speed.
    pub travel_time: f64,
    /// Sum of the declared costs of the primitives executed (domain `cost`s).
    pub action_cost: f64,
    /// The robot's positions, from the start.
    pub trajectory: Vec<Vec2>,
    /// Every object of the scenario, in scenario order.
    pub objects: Vec<ObjectRecord>,
    /// The observation locations the engine used, per perceived object.
    pub viewpoints: Vec<(String, Viewpoints)>,
    /// The engine's trace and the simulator's events, interleaved in order
    /// (empty unless [`EpisodeOptions::record`]).
    pub events: Vec<LogEvent>,
}

impl EpisodeReport {
    /// The right object answered: found, or accepted unverified
    /// ([`Outcome::Accepted`]); [`Outcome::answer`] tells which.
    pub fn success(&self) -> bool {
        matches!(
            self.outcome,
            Outcome::Found { correct: true, .. } | Outcome::Accepted { correct: true, .. }
        )
    }

    /// Travel time plus action costs, seconds.
    pub fn total_cost(&self) -> f64 {
        self.travel_time + self.action_cost
    }

    /// The event log as JSON lines, one per event, each ending in `\n`.
    pub fn to_json_lines(&self) -> String {
        let mut s = String::new();
        for e in &self.events {
            s.push_str(&e.to_json_line());
            s.push('\n');
        }
        s
    }

    /// The engine's trace events alone, in order.
    pub fn trace(&self) -> impl Iterator<Item = &TraceEvent> {
        self.events.iter().filter_map(|e| match e {
            LogEvent::Engine(t) => Some(t),
            LogEvent::Sim(_) => None,
        })
    }

    /// The simulator's events alone, in order.
    pub fn sim_events(&self) -> impl Iterator<Item = &SimEvent> {
        self.events.iter().filter_map(|e| match e {
            LogEvent::Sim(s) => Some(s),
            LogEvent::Engine(_) => None,
        })
    }
}

impl Scenario {
    /// An engine builder for this scenario: its domain, query and engine
    /// settings, seeded with `seed`; set a strategy on it, then build.
    pub fn engine_builder(&self, seed: u64, record: bool) -> EngineBuilder {
        let config = self.engine.engine_config(record);
        Engine::builder(self.domain.clone(), self.query.clone())
            .seed(seed)
            .config(config)
    }
}

/// Runs one episode of `scenario` with the paper's engine (the default
/// [`ferret_core::Probability`] strategy): the engine seeded with `seed`,
/// the world's noise with a stream derived from it. The same scenario,
/// seed and options give the same report, event for event.
pub fn run_episode(scenario: &Scenario, seed: u64, options: &EpisodeOptions) -> EpisodeReport {
    run_episode_with(scenario, seed, options, Box::new(ferret_core::Probability))
}

/// [`run_episode`] with another selection criterion: the one path by which
/// `ferret run` and the evaluation harness run an episode.
pub fn run_episode_with(
    scenario: &Scenario,
    seed: u64,
    options: &EpisodeOptions,
    strategy: Box<dyn ferret_core::Strategy>,
) -> EpisodeReport {
    // A `Scenario` only exists once its query passed the engine's
    // `try_build` (Scenario::new), so building cannot fail here.
    let mut engine = scenario
        .engine_builder(seed, options.record)
        .boxed_strategy(strategy)
        .build();
    let mut world = World::new(scenario, seed, options.record);
    drive(&mut engine, &mut world, seed, options)
}

/// Runs an episode with an engine built by the caller (any strategy; from
/// [`Scenario::engine_builder`]) in `world`, until the engine ends the
/// search or the decision bound is reached.
pub fn drive(
    engine: &mut Engine,
    world: &mut World<'_>,
    seed: u64,
    options: &EpisodeOptions,
) -> EpisodeReport {
    let scenario = world.scenario();
    let limit = options
        .max_decisions
        .unwrap_or(scenario.engine.max_decisions);
    let mut log = Log::new(options.record);
    let start = world.start();
    log.sim(world);
    perceive(engine, start);
    // Start percepts and path costs to places they name: always valid.
    let _ = tell_paths(engine, world, options);
    log.engine(engine);
    let mut explorations = 0;
    let mut decisions = 0;
    let mut confidence = None;
    let outcome = loop {
        if decisions >= limit {
            break Outcome::DecisionLimit;
        }
        let decision = engine.next_decision();
        log.engine(engine);
        world.set_step(decisions + 1, engine.observations());
        let (action, percepts) = match &decision {
            Decision::Check(c) => (c.action, world.execute_check(c)),
            Decision::Explore(e) => {
                explorations += 1;
                (e.action, world.execute_explore(e))
            }
            Decision::Found(f) => {
                confidence = Some(f.confidence);
                break Outcome::Found {
                    object: f.object.clone(),
                    correct: scenario.matches(&f.object),
                };
            }
            Decision::Accepted(a) => {
                confidence = Some(a.confidence);
                break Outcome::Accepted {
                    object: a.object.clone(),
                    correct: scenario.matches(&a.object),
                };
            }
            Decision::Failed(f) => break Outcome::Failed(f.clone()),
        };
        decisions += 1;
        log.sim(world);
        // The world only reports what the engine accepts (ids it announced,
        // values of the domain), so a refusal is an engine-side invariant
        // breach: end the episode rather than loop.
        if let Err(e) = engine.report(action, percepts) {
            break Outcome::Refused(e.to_string());
        }
        if let Err(e) = tell_paths(engine, world, options) {
            break Outcome::Refused(e.to_string());
        }
        log.engine(engine);
    };
    log.truth(world);
    let mut r = report(
        engine,
        world,
        seed,
        outcome,
        decisions,
        explorations,
        log.events,
    );
    r.confidence = confidence;
    r
}

/// Tells the engine the world's path costs from where the robot stands
/// (when `options` asks), to the sectors, the objects perceived and their
/// observation locations as the engine placed them.
fn tell_paths(
    engine: &mut Engine,
    world: &mut World<'_>,
    options: &EpisodeOptions,
) -> Result<(), ferret_core::EngineError> {
    if !options.path_costs {
        return Ok(());
    }
    let scenario = world.scenario();
    let locations: Vec<(String, Vec2)> = scenario
        .objects
        .iter()
        .zip(world.sightings())
        .filter(|(_, s)| s.is_some())
        .flat_map(|(o, _)| engine.viewpoints(&o.id))
        .filter_map(|(name, at)| Some((name, at?)))
        .collect();
    let paths = world.path_costs(&locations);
    engine.perceive([paths])
}

fn perceive(engine: &mut Engine, percepts: Vec<Percept>) {
    // Start percepts are positions, sectors and detections of scenario
    // objects: always valid.
    let _ = engine.perceive(percepts);
}

/// The interleaved event log.
struct Log {
    record: bool,
    events: Vec<LogEvent>,
}

impl Log {
    fn new(record: bool) -> Log {
        Log {
            record,
            events: Vec::new(),
        }
    }

    fn engine(&mut self, engine: &mut Engine) {
        if self.record {
            self.events
                .extend(engine.take_trace().into_iter().map(LogEvent::Engine));
        }
    }

    /// The labels, last: the truth of every fact sensed.
    fn truth(&mut self, world: &World<'_>) {
        if self.record {
            self.events.push(LogEvent::Sim(world.truth_event()));
        }
    }

    fn sim(&mut self, world: &mut World<'_>) {
        if self.record {
            self.events
                .extend(world.take_events().into_iter().map(LogEvent::Sim));
        }
    }
}

fn report(
    engine: &Engine,
    world: &World<'_>,
    seed: u64,
    outcome: Outcome,
    decisions: u32,
    explorations: u32,
    events: Vec<LogEvent>,
) -> EpisodeReport {
    let scenario = world.scenario();
    let objects = scenario
        .objects
        .iter()
        .zip(world.sightings())
        .map(|(o, s)| ObjectRecord {
            id: o.id.clone(),
            answer: scenario.matches(&o.id),
            perceived_at_decision: s.map(|s| s.decision),
            perceived_at_observation: s.map(|s| s.observation),
            perceived_from: s.map(|s| s.robot),
        })
        .collect();
    let viewpoints = scenario
        .objects
        .iter()
        .zip(world.sightings())
        .filter(|(_, s)| s.is_some())
        .map(|(o, _)| (o.id.clone(), engine.viewpoints(&o.id)))
        .filter(|(_, v)| !v.is_empty())
        .collect();
    EpisodeReport {
        scenario: scenario.name.clone(),
        seed,
        outcome,
        confidence: None,
        decisions,
        observations: engine.observations(),
        explorations,
        path_length: world.path_length(),
        travel_time: world.path_length() / f64::from(scenario.robot.speed),
        action_cost: world.action_cost(),
        trajectory: world.trajectory().to_vec(),
        objects,
        viewpoints,
        events,
    }
}
