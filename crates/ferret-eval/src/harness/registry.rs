//! The harness's strategy registry: which strategies exist, and how each
//! runs on each kind of workload.
//!
//! The engine strategies are the core's ([`ferret_core::strategy::NAMES`],
//! [`ferret_core::strategy::by_name`]: `paper`, `paper-ordered`,
//! `nearest`, `ratio`, `utility`, `infogain`) and ferret-eval's `rollout`
//! and `planner`. Each runs on simulator scenarios through
//! `ferret_sim::drive`, and on abstract instances through the
//! engine-strategy bridge ([`crate::bridge`]: the exact expected cost of
//! the engine driven by that strategy), except `utility`, which may stop
//! or accept before the search is over, an outcome instances do not price
//! ([`crate::ENGINE_STRATEGIES`]). `static-ratio` has no engine
//! counterpart: it runs on instances only, by its reference policy. A
//! strategy that cannot run on a workload is left out of that workload's
//! rows.

use ferret_core::Strategy;
use ferret_core::strategy::{NAMES as CORE, by_name as core_strategy};

use crate::planner::{Planner, PlannerConfig, PlannerHandle};

/// `method` of an engine strategy on a simulator scenario.
pub const METHOD_ENGINE: &str = "engine";
/// `method` of an engine strategy on an instance (exact, through the bridge).
pub const METHOD_BRIDGE: &str = "engine-bridge";
/// `method` of a reference policy on an instance (exact).
pub const METHOD_REFERENCE: &str = "reference-policy";

/// ferret-eval's engine strategies, after the core's.
const EVAL_ENGINE: &[&str] = &["rollout", "planner"];
/// Instance-only strategies, by their reference policy.
const REFERENCE_ONLY: &[&str] = &["static-ratio"];

fn is_engine(name: &str) -> bool {
    CORE.contains(&name) || EVAL_ENGINE.contains(&name)
}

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
    CORE.iter()
        .chain(EVAL_ENGINE)
        .chain(REFERENCE_ONLY)
        .copied()
        .collect()
}

/// The names [`engine_strategy`] knows, in [`strategy_names`] order: what
/// an error for an unknown strategy lists.
pub fn engine_strategy_names() -> Vec<&'static str> {
    strategy_names()
        .into_iter()
        .filter(|n| engine_strategy(n).is_some())
        .collect()
}

/// The strategy called `name`, or `None`.
pub fn by_name(name: &str) -> Option<StrategyInfo> {
    let &name = strategy_names().iter().find(|&&n| n == name)?;
    let engine = is_engine(name);
    let instance = if engine {
        crate::ENGINE_STRATEGIES
            .contains(&name)
            .then_some(METHOD_BRIDGE)
    } else {
        crate::REFERENCE_STRATEGIES
            .contains(&name)
            .then_some(METHOD_REFERENCE)
    };
    Some(StrategyInfo {
        name,
        engine,
        instance,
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
        "planner" => {
            // Records must not depend on the machine's speed: no time
            // budget, only the size limit decides when the planner falls
            // back to `ratio` (16 tests plan in well under a second), the
            // same size as the largest family.
            let planner = Planner::new(PlannerConfig {
                budget: std::time::Duration::MAX,
                max_tests: super::workload::FAMILY_MAX_TESTS,
                ..PlannerConfig::default()
            });
            let handle = planner.handle();
            return Some(EngineStrategy {
                make: Box::new(move || planner.boxed()),
                planner: Some(handle),
            });
        }
        core if CORE.contains(&core) => {
            let name = core.to_owned();
            Box::new(move || core_strategy(&name).expect("a core strategy"))
        }
        other if EVAL_ENGINE.contains(&other) => crate::engine_strategy(other)?,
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
