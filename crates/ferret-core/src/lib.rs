//! The ferret engine.
#![deny(missing_docs)]

mod decision;
mod engine;
mod error;
mod percept;
pub mod strategy;
pub mod trace;
mod tree;
mod truth;
mod world;

pub use decision::{ActionArg, ActionId, Check, Decision, Explore, Failed, Found, RobotAction};
pub use engine::{CandidateSummary, Engine, EngineBuilder, EngineConfig};
pub use error::{EngineError, EngineErrorKind};
pub use glam::Vec2;
pub use percept::{ObjectPercept, Observation, Observed, Percept};
pub use strategy::{Nearest, Probability, Strategy, TieBreak};
pub use trace::TraceEvent;
pub use truth::{Junction, Truth, evaluate_truth, junction_truth};
