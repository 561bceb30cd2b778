//! What `ferret solve` reports: the optimum, the lower bound and every
//! reference strategy's exact expected cost.

use serde::Serialize;
use serde::ser::{SerializeMap, Serializer};

use crate::bound::lower_bound;
use crate::dp::{Optimum, SolveOptions};
use crate::error::SolveError;
use crate::eval::evaluate_with;
use crate::instance::Instance;
use crate::policy::{StaticRatio, nearest, paper, paper_ordered, ratio};

/// The reference strategies, in the order reports list them.
pub const STRATEGIES: [&str; 5] = ["paper", "paper-ordered", "nearest", "ratio", "static-ratio"];

/// The exact expected cost of the named reference strategy
/// (one of [`STRATEGIES`]); `None` for an unknown name.
pub fn strategy_cost(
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
    /// Each reference strategy's exact expected cost, in [`STRATEGIES`] order.
    pub strategies: Vec<(String, f64)>,
    /// The number of states the optimal programme explored.
    pub states: usize,
}

impl SolveReport {
    /// The report as JSON: `{"opt": ..., "lower_bound": ...,
    /// "strategies": {"paper": ..., ...}, "states": ...}`, strategies in
    /// [`STRATEGIES`] order.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a report serialises")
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
        let mut m = serializer.serialize_map(Some(4))?;
        m.serialize_entry("opt", &self.opt)?;
        m.serialize_entry("lower_bound", &self.lower_bound)?;
        m.serialize_entry("strategies", &Ordered(&self.strategies))?;
        m.serialize_entry("states", &self.states)?;
        m.end()
    }
}

/// Solves an instance: the exact optimum, the lower bound, and every
/// reference strategy by exact policy evaluation (default limits).
pub fn solve(inst: &Instance) -> Result<SolveReport, SolveError> {
    solve_with(inst, SolveOptions::default())
}

/// [`solve`] within limits.
pub fn solve_with(inst: &Instance, opts: SolveOptions) -> Result<SolveReport, SolveError> {
    let optimum = Optimum::solve_with(inst, opts)?;
    let strategies = STRATEGIES
        .iter()
        .map(|&name| {
            let c = strategy_cost(inst, name, opts).expect("a known strategy")?;
            Ok((name.to_string(), c))
        })
        .collect::<Result<_, SolveError>>()?;
    Ok(SolveReport {
        opt: optimum.cost(),
        lower_bound: lower_bound(inst)?,
        strategies,
        states: optimum.states(),
    })
}
