//! The harness's strategy registry: which strategies exist, and how each
//! runs on each kind of workload.
//!
//! A strategy runs on simulator scenarios when the engine has it (a
//! `ferret_core::Strategy`), and on abstract instances when its exact
//! expected cost can be computed: today through the reference policies of
//! [`crate::policy`] ([`crate::strategy_cost`]); the engine-strategy
//! bridge (`crate::bridge`) will replace them when it lands. A strategy
//! that cannot run on a workload is left out of that workload's rows.

use ferret_core::{Nearest, Probability, Strategy};

/// How a strategy's numbers were obtained on abstract instances.
pub const METHOD_REFERENCE: &str = "reference-policy";
/// How a strategy's numbers were obtained on simulator scenarios.
pub const METHOD_ENGINE: &str = "engine";

/// The strategies the engine has (simulator scenarios).
const ENGINE: &[&str] = &["paper", "nearest"];

/// A strategy known to the harness.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StrategyInfo {
    /// Its name, as on the command line.
    pub name: &'static str,
    /// Whether the engine has it (it runs on simulator scenarios).
    pub engine: bool,
    /// How its exact expected cost on an instance is computed, when it can be.
    pub instance: Option<&'static str>,
}

/// Every strategy the harness knows, in report order.
pub fn strategies() -> Vec<StrategyInfo> {
    let mut names: Vec<&'static str> = ENGINE.to_vec();
    for n in crate::STRATEGIES {
        if !names.contains(&n) {
            names.push(n);
        }
    }
    names.into_iter().filter_map(by_name).collect()
}

/// The names of [`strategies`], in report order.
pub fn strategy_names() -> Vec<&'static str> {
    strategies().into_iter().map(|s| s.name).collect()
}

/// The strategy called `name`, or `None`.
pub fn by_name(name: &str) -> Option<StrategyInfo> {
    let engine = ENGINE.iter().find(|&&n| n == name).copied();
    let reference = crate::STRATEGIES.iter().find(|&&n| n == name).copied();
    let name = engine.or(reference)?;
    Some(StrategyInfo {
        name,
        engine: engine.is_some(),
        instance: reference.map(|_| METHOD_REFERENCE),
    })
}

/// A fresh engine strategy called `name`, or `None` when the engine has none.
pub fn engine_strategy(name: &str) -> Option<Box<dyn Strategy>> {
    match name {
        "paper" => Some(Box::new(Probability)),
        "nearest" => Some(Box::new(Nearest)),
        _ => None,
    }
}

/// The position of `name` in report order (unknown names last).
pub(crate) fn order(name: &str) -> usize {
    strategy_names()
        .iter()
        .position(|&n| n == name)
        .unwrap_or(usize::MAX)
}
