//! The ferret engine: reactive active inference over candidate objects.
//!
//! The principal type is [`Engine`]: a pure, step-driven state machine that
//! implements the monitoring, Active-Inference and Check-Feature processes of
//! Bouguerra's *A Reactive Approach for Object Finding in Real World
//! Environments*. It is fed [`Percept`]s, answers [`Decision`]s, and is told
//! the results of the actions it asked for. Its collaborators:
//!
//! - [`ferret_lang::Domain`]: the checked domain (templates, features, priors,
//!   costs) and the [`ferret_lang::model::Query`] to answer;
//! - [`Strategy`]: the selection criterion ([`Probability`], the paper's, by
//!   default; [`Nearest`]; `ratio`, `paper-ordered`, `utility`, `infogain`
//!   from [`strategy::by_name`]; or your own);
//! - [`TraceEvent`]: what happened and why, as JSON lines.
//!
//! The same three calls drive it from a simulator, a robot bridge, an
//! evaluation harness or a test: [`Engine::perceive`], [`Engine::next_decision`]
//! and [`Engine::report`].
//!
//! ```
//! use ferret_core::{Decision, Engine, ObjectPercept, Vec2};
//! use ferret_lang::Domain;
//!
//! // The paper's Example 2: which object is more likely marked?
//! let domain = Domain::parse(r#"
//!     look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
//!     feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
//!     prior observed-mark(?x, ?l) : 0.5;
//!     feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
//!     query marked = find(object(?x)):(<marked(?x)>).
//! "#).expect("the domain checks");
//! let query = domain.query("marked").unwrap().clone();
//! let mut engine = Engine::builder(domain, query).seed(42).build();
//!
//! // The world model chose 4 observation locations around box-1, 2 around gb-1.
//! let around = |n: usize| (0..n).map(|k| Vec2::new(k as f32, 1.0)).collect();
//! engine.perceive([
//!     ObjectPercept::new("box-1", "box").viewpoints(around(4)).into(),
//!     ObjectPercept::new("gb-1", "gas-bottle").viewpoints(around(2)).into(),
//! ])?;
//! let p: Vec<f64> = engine.candidates().map(|c| c.target_share).collect();
//! assert_eq!(p, [15.0 / 16.0, 3.0 / 4.0]);
//!
//! // box-1 is the best candidate: look for its mark from one of its locations.
//! let Decision::Check(check) = engine.next_decision() else { unreachable!() };
//! assert_eq!(check.candidate, "box-1");
//! engine.report(check.action, [check.answer(false)])?; // no mark there
//! assert_eq!(engine.candidates().next().unwrap().target_share, 7.0 / 8.0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **Purity.** The engine does no I/O, reads no clock and holds no global
//! state; its only randomness is a `ChaCha8Rng` seeded at construction, used
//! to break ties. The same seed and inputs give the same decisions and trace.
#![deny(missing_docs)]

mod belief;
mod config;
mod decision;
mod engine;
mod error;
mod evidence;
mod margin;
mod network;
mod odds;
mod paths;
mod percept;
pub mod strategy;
pub mod trace;
mod tree;
mod truth;

pub use config::{CheckMode, DefaultStrategy, EngineConfig};
pub use config::{ConfigProblem, MAX_SENSOR_MARGIN};
pub use decision::{
    Accepted, ActionArg, ActionId, Check, Decision, Explore, Failed, FailedKind, Found,
    LeftCandidate, LeftWhy, RobotAction,
};
pub use engine::builder::EngineBuilder;
pub use engine::{CandidateSummary, Engine};
pub use error::{EngineError, EngineErrorKind};
pub use glam::Vec2;
pub use margin::believed_rates;
pub use percept::{ObjectPercept, Observation, Observed, PathCosts, Percept, Place, PlaceCosts};
pub use strategy::{Nearest, Probability, Steer, Strategy, TieBreak};
pub use trace::TraceEvent;
pub use truth::{Junction, Truth, evaluate_truth, junction_truth};
