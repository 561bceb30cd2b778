//! Abstract object-finding instances and their exact evaluation.
//!
//! The principal type is [`Instance`]: independent, perfect Bernoulli
//! tests (probability, cost, optionally a place in the plane) and
//! candidates whose features are AND/OR trees over them (a test may be
//! shared by several leaves), read
//! from JSON (`docs/instances.md`) and validated. The search ends when a
//! candidate is verified (its tree is 1) or all are eliminated. Around it:
//!
//! - [`Optimum`]: the exact optimal expected cost, a dynamic programme over
//!   canonical partial assignments and the robot's position;
//! - [`lower_bound`]: the clairvoyant bound E_x[cheapest certificate];
//! - [`evaluate`]: the exact expected cost of any policy `&State -> TestId`,
//!   by the same recursion, no sampling; [`policy`] holds reference
//!   policies (the paper's rule, `ratio`, ...);
//! - [`solve`]: all of it as a [`SolveReport`] (what `ferret solve` prints).
//!
//! ```
//! use ferret_eval::{Instance, Optimum, evaluate, lower_bound, policy, solve};
//!
//! // An AND of three tests: the paper's rule (most probable first) versus the optimum.
//! let inst = Instance::from_json(r#"{
//!     "tests": {"x0": {"p": 0.9, "cost": 1}, "x1": {"p": 0.5, "cost": 2}, "x2": {"p": 0.2, "cost": 3}},
//!     "candidates": [{"name": "K", "feature": {"and": [{"test": "x0"}, {"test": "x1"}, {"test": "x2"}]}}]
//! }"#)?;
//! let opt = Optimum::solve(&inst)?.cost();
//! assert!((opt - 3.5).abs() < 1e-9); // x2, x1, x0: ascending cost / (1 - p)
//! let paper = evaluate(&inst, &mut |s| policy::paper(s))?;
//! assert!((paper - 4.15).abs() < 1e-9); // x0, x1, x2
//! assert!(lower_bound(&inst)? <= opt);
//!
//! let report = solve(&inst)?;
//! assert_eq!(report.strategy("ratio"), Some(report.opt));
//! println!("{}", report.to_json());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod bound;
pub mod bridge;
mod dp;
mod error;
mod eval;
pub mod generate;
pub mod harness;
mod instance;
mod limits;
pub mod planner;
pub mod policy;
mod report;
pub mod rollout;
mod state;
pub mod wire;

pub use bound::{
    EXACT_ROUTE_TESTS, MAX_BOUND_TESTS, MAX_SHARED_BOUND_TESTS, certificate_cost, lower_bound,
};
pub use bridge::{Bridge, engine_cost, engine_cost_with, engine_stopping};
pub use dp::{MAX_SOLVE_STATES, Optimum, SolveOptions, state_bound};
pub use error::{InstanceError, InstanceErrorKind, SolveError, SolveErrorKind};
pub use eval::{Evaluation, Stopping, evaluate, evaluate_stopping, evaluate_tree, evaluate_with};
pub use instance::{Candidate, Instance, Node, NodeId, NodeKind, Test, TestId};
pub use limits::{MAX_COORDINATE, MAX_COST, MAX_FEATURE_DEPTH, MAX_JSON_BYTES, MAX_LEAVES};
pub use planner::{Planner, PlannerConfig, PlannerHandle, PlannerStats};
pub use report::{
    ENGINE_MAX_TESTS, ENGINE_STRATEGIES, REFERENCE_STRATEGIES, engine_strategy, reference_cost,
};
pub use report::{STRATEGIES, SolveReport, solve, solve_with, strategy_cost};
pub use rollout::Rollout;
pub use state::{Position, State, TestValue, Truth};
pub use wire::Point;
