//! The harness's strategy registry: which strategies exist, and how each
//! runs on each kind of workload.
//!
//! Every engine strategy runs on both kinds of workload: on simulator
//! scenarios through `ferret_sim::drive`, on abstract instances through
//! the engine-strategy bridge ([`crate::bridge`]: the exact expected cost
//! of the engine driven by that strategy). The engine strategies are the
//! engine's own `paper` ([`Probability`]) and `nearest` ([`Nearest`]),
//! then ferret-eval's (`paper-ordered`, `ratio` as residual policies,
//! `rollout`, `planner`: [`crate::engine_strategy`]). `static-ratio` has
//! no engine counterpart: it runs on instances only, by its reference
//! policy. A strategy that cannot run on a workload is left out of that
//! workload's rows.

use ferret_core::{Nearest, Probability, Strategy};

use crate::planner::{Planner, PlannerConfig, PlannerHandle};

/// `method` of an engine strategy on a simulator scenario.
pub const METHOD_ENGINE: &str = "engine";
/// `method` of an engine strategy on an instance (exact, through the bridge).
pub const METHOD_BRIDGE: &str = "engine-bridge";
/// `method` of a reference policy on an instance (exact).
pub const METHOD_REFERENCE: &str = "reference-policy";

/// The engine's own strategies, then ferret-eval's engine strategies.
const ENGINE: &[&str] = &[
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "rollout",
    "planner",
];
/// Instance-only strategies, by their reference policy.
const REFERENCE_ONLY: &[&str] = &["static-ratio"];

/// A strategy known to the harness.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StrategyInfo {
    /// Its name, as on the command line.
    pub name: &'static str,
    /// Whether the engine has it (it runs on simulator scenarios).
    pub engine: bool,
    /// How its exact expected cost on an instance is computed
    /// ([`METHOD_BRIDGE`] or [`METHOD_REFERENCE`]).
    pub instance: Option<&'static str>,
}

/// Every strategy the harness knows, in report order.
pub fn strategies() -> Vec<StrategyInfo> {
    strategy_names().into_iter().filter_map(by_name).collect()
}

/// The names of [`strategies`], in report order.
pub fn strategy_names() -> Vec<&'static str> {
    ENGINE.iter().chain(REFERENCE_ONLY).copied().collect()
}

/// The strategy called `name`, or `None`.
pub fn by_name(name: &str) -> Option<StrategyInfo> {
    if let Some(&name) = ENGINE.iter().find(|&&n| n == name) {
        return Some(StrategyInfo {
            name,
            engine: true,
            instance: Some(METHOD_BRIDGE),
        });
    }
    let &name = REFERENCE_ONLY.iter().find(|&&n| n == name)?;
    Some(StrategyInfo {
        name,
        engine: false,
        instance: Some(METHOD_REFERENCE),
    })
}

/// An engine strategy for one episode: a factory of fresh strategies (the
/// bridge builds one engine per state) and, for the planner, the handle
/// to its statistics.
pub struct EngineStrategy {
    /// Makes a fresh strategy; clones of the planner share its plan and statistics.
    pub make: Box<dyn Fn() -> Box<dyn Strategy>>,
    /// The planner's statistics, when the strategy is the planner.
    pub planner: Option<PlannerHandle>,
}

/// The engine strategy called `name`, fresh for one episode, or `None`
/// when the engine has none.
pub fn engine_strategy(name: &str) -> Option<EngineStrategy> {
    let make: Box<dyn Fn() -> Box<dyn Strategy>> = match name {
        "paper" => Box::new(|| Box::new(Probability) as Box<dyn Strategy>),
        "nearest" => Box::new(|| Box::new(Nearest) as Box<dyn Strategy>),
        "planner" => {
            let planner = Planner::new(PlannerConfig::default());
            let handle = planner.handle();
            return Some(EngineStrategy {
                make: Box::new(move || planner.boxed()),
                planner: Some(handle),
            });
        }
        other if ENGINE.contains(&other) => crate::engine_strategy(other)?,
        _ => return None,
    };
    Some(EngineStrategy {
        make,
        planner: None,
    })
}

/// The position of `name` in report order (unknown names last).
pub(crate) fn order(name: &str) -> usize {
    strategy_names()
        .iter()
        .position(|&n| n == name)
        .unwrap_or(usize::MAX)
}
