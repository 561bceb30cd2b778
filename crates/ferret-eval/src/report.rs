//! What `ferret solve` reports: the optimum, the lower bound, every engine
//! strategy's exact expected cost (through [`crate::bridge`]) and, as a
//! cross-check, every reference policy's.

use ferret_core::Strategy;
use ferret_core::strategy::by_name;
use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::bound::lower_bound;
use crate::bridge::engine_cost_with;
use crate::dp::{Optimum, SolveOptions};
use crate::error::SolveError;
use crate::eval::evaluate_with;
use crate::instance::Instance;
use crate::planner::{Planner, PlannerConfig};
use crate::policy::{StaticRatio, nearest, paper, paper_ordered, ratio};
use crate::rollout::Rollout;

/// The strategies a report lists, in order: the engine strategies
/// (evaluated exactly through [`crate::bridge`]), then `static-ratio`, a
/// plan computed once that the engine has no counterpart of (reference
/// policy).
pub const STRATEGIES: [&str; 9] = [
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "lookahead",
    "infogain",
    "rollout",
    "planner",
    "static-ratio",
];

/// The engine strategies of [`STRATEGIES`]. (`utility` is reported apart,
/// in [`SolveReport::stopping`]: it may accept or give up before the search
/// is over, so its cost is not comparable with the optimum's.)
pub const ENGINE_STRATEGIES: [&str; 9] = [
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "lookahead",
    "infogain",
    "blackwell",
    "rollout",
    "planner",
];

/// The reference policies on abstract states ([`crate::policy`]), in the
/// order reports list them (under `reference`, a cross-check).
pub const REFERENCE_STRATEGIES: [&str; 5] =
    ["paper", "paper-ordered", "nearest", "ratio", "static-ratio"];

/// Above this many tests, [`solve`] does not run the engine strategies
/// (an engine per state is too slow; `rollout` and `planner` plan at every
/// state) and lists the reference policies under `strategies` instead
/// ([`SolveReport::engine`] is false).
pub const ENGINE_MAX_TESTS: usize = 12;

/// A factory of fresh engine strategies called `name` (one of
/// [`ENGINE_STRATEGIES`]), as the bridge builds one engine per state.
///
/// `paper`, `paper-ordered`, `nearest`, `ratio`, `lookahead` and `infogain`
/// are the core strategies ([`ferret_core::strategy::by_name`]); `rollout`
/// is [`Rollout`] (h = 2) and `planner` is [`Planner`] (default limits; its
/// clones share the plan).
pub fn engine_strategy(name: &str) -> Option<Box<dyn Fn() -> Box<dyn Strategy>>> {
    Some(match name {
        "paper" | "paper-ordered" | "nearest" | "ratio" | "lookahead" | "infogain" => {
            let name = name.to_owned();
            Box::new(move || by_name(&name).expect("a core strategy"))
        }
        "rollout" => Box::new(|| Rollout::default().boxed()),
        "planner" => {
            let planner = Planner::new(PlannerConfig::default());
            Box::new(move || planner.boxed())
        }
        _ => return None,
    })
}

/// The exact expected cost of the named strategy (one of [`STRATEGIES`]):
/// an engine strategy through the bridge, `static-ratio` by its reference
/// policy; `None` for an unknown name.
pub fn strategy_cost(
    inst: &Instance,
    name: &str,
    opts: SolveOptions,
) -> Option<Result<f64, SolveError>> {
    match engine_strategy(name) {
        Some(make) => Some(engine_cost_with(inst, opts, &*make).map(|e| e.cost)),
        None if name == "static-ratio" => reference_cost(inst, name, opts),
        None => None,
    }
}

/// The exact expected cost of the named reference policy (one of
/// [`REFERENCE_STRATEGIES`]); `None` for an unknown name.
pub fn reference_cost(
    inst: &Instance,
    name: &str,
    opts: SolveOptions,
) -> Option<Result<f64, SolveError>> {
    let cost = match name {
        "paper" => evaluate_with(inst, opts, &mut |s| paper(s)),
        "paper-ordered" => evaluate_with(inst, opts, &mut |s| paper_ordered(s)),
        "nearest" => evaluate_with(inst, opts, &mut |s| nearest(s)),
        "ratio" => evaluate_with(inst, opts, &mut |s| ratio(s)),
        "static-ratio" => {
            let plan = StaticRatio::new(inst);
            evaluate_with(inst, opts, &mut |s| plan.choose(s))
        }
        _ => return None,
    };
    Some(cost.map(|e| e.cost))
}

/// The result of [`solve`].
#[derive(Clone, Debug, PartialEq)]
pub struct SolveReport {
    /// The optimal expected cost.
    pub opt: f64,
    /// The clairvoyant lower bound.
    pub lower_bound: f64,
    /// Each strategy's exact expected cost, in [`STRATEGIES`] order: the
    /// engine strategies through the bridge (when [`SolveReport::engine`]),
    /// else the reference policies of [`REFERENCE_STRATEGIES`].
    pub strategies: Vec<(String, f64)>,
    /// Whether `strategies` are the engine's (the instance has at most
    /// [`ENGINE_MAX_TESTS`] tests and no shared tests, which the bridge
    /// refuses).
    pub engine: bool,
    /// Each reference policy's exact expected cost, in
    /// [`REFERENCE_STRATEGIES`] order: the cross-check.
    pub reference: Vec<(String, f64)>,
    /// The number of states the optimal programme explored.
    pub states: usize,
    /// Strategies that may end the search themselves (`utility`), when
    /// [`SolveReport::engine`]: name, the expected cost of the tests they
    /// perform, and the probability that they stop (accept or give up)
    /// before the formula is decided.
    pub stopping: Vec<(String, f64, f64)>,
    /// The name of the engine's default strategy for perfect tests
    /// ([`ferret_core::strategy::measured_default`]): what a user who names
    /// none gets; its cost is among `strategies` when [`SolveReport::engine`].
    pub default: String,
}

impl SolveReport {
    /// The report as JSON: `{"opt": ..., "lower_bound": ..., "default":
    /// "lookahead", "strategies": {"paper": ..., ...}, "states": ..., "engine": true,
    /// "reference": {"paper": ..., ...}}`, strategies in [`STRATEGIES`]
    /// order, reference policies in [`REFERENCE_STRATEGIES`] order.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report serialises")
    }

    /// The expected cost of one reference policy.
    pub fn reference(&self, name: &str) -> Option<f64> {
        self.reference
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| *c)
    }

    /// The expected cost of one strategy.
    pub fn strategy(&self, name: &str) -> Option<f64> {
        self.strategies
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| *c)
    }
}

impl Serialize for SolveReport {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        struct Ordered<'a>(&'a [(String, f64)]);
        impl Serialize for Ordered<'_> {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                let mut m = serializer.serialize_map(Some(self.0.len()))?;
                for (k, v) in self.0 {
                    m.serialize_entry(k, v)?;
                }
                m.end()
            }
        }
        // `strategies` also lists the stopping ones by their expected cost;
        // `stopped` gives how likely each ends the search itself.
        let mut all = self.strategies.clone();
        all.extend(self.stopping.iter().map(|(n, c, _)| (n.clone(), *c)));
        let stopped: Vec<(String, f64)> = self
            .stopping
            .iter()
            .map(|(n, _, p)| (n.clone(), *p))
            .collect();
        let mut m = serializer.serialize_map(Some(8))?;
        m.serialize_entry("opt", &self.opt)?;
        m.serialize_entry("lower_bound", &self.lower_bound)?;
        m.serialize_entry("default", &self.default)?;
        m.serialize_entry("strategies", &Ordered(&all))?;
        m.serialize_entry("stopped", &Ordered(&stopped))?;
        m.serialize_entry("states", &self.states)?;
        m.serialize_entry("engine", &self.engine)?;
        m.serialize_entry("reference", &Ordered(&self.reference))?;
        m.end()
    }
}

/// Solves an instance: the exact optimum, the lower bound, every strategy
/// of [`STRATEGIES`] (engine strategies through the bridge) and every
/// reference policy, by exact policy evaluation (default limits).
pub fn solve(inst: &Instance) -> Result<SolveReport, SolveError> {
    solve_with(inst, SolveOptions::default())
}

/// [`solve`] within limits.
pub fn solve_with(inst: &Instance, opts: SolveOptions) -> Result<SolveReport, SolveError> {
    let optimum = Optimum::solve_with(inst, opts)?;
    let reference: Vec<(String, f64)> = REFERENCE_STRATEGIES
        .iter()
        .map(|&name| {
            let c = reference_cost(inst, name, opts).expect("a known policy")?;
            Ok((name.to_string(), c))
        })
        .collect::<Result<_, SolveError>>()?;
    let engine = inst.tests().len() <= ENGINE_MAX_TESTS && !inst.has_shared_tests();
    let strategies = if engine {
        STRATEGIES
            .iter()
            .map(|&name| {
                let c = strategy_cost(inst, name, opts).expect("a known strategy")?;
                Ok((name.to_string(), c))
            })
            .collect::<Result<_, SolveError>>()?
    } else {
        reference.clone()
    };
    let stopping = if engine {
        let make = || by_name("utility").expect("a core strategy");
        let s = crate::bridge::engine_stopping(inst, &make)?;
        vec![("utility".to_owned(), s.cost, s.p_stopped)]
    } else {
        Vec::new()
    };
    Ok(SolveReport {
        opt: optimum.cost(),
        lower_bound: lower_bound(inst)?,
        strategies,
        engine,
        reference,
        states: optimum.states(),
        stopping,
        // An instance's tests are perfect checks.
        default: ferret_core::strategy::measured_default(false).to_owned(),
    })
}
