//! The settings callers name by a word (strategy, checks, target), read
//! the way `ferret run` reads them, and kebab-case names of Rust kinds.

use ferret_core::{CheckMode, Strategy};
use ferret_lang::model::TargetModel;
use pyo3::prelude::*;

use crate::errors::config_error;

/// The strategy called `name` (paper, ratio, lookahead, blackwell,
/// paper-ordered, nearest, utility, infogain, rollout, planner).
pub fn strategy(py: Python<'_>, name: &str) -> PyResult<Box<dyn Strategy>> {
    match ferret_eval::harness::engine_strategy(name) {
        Some(s) => Ok((s.make)()),
        None => {
            let known = ferret_eval::harness::engine_strategy_names();
            Err(config_error(
                py,
                "strategy",
                format!("unknown strategy `{name}`; known: {}", known.join(", ")),
            ))
        }
    }
}

/// `perfect` or `bayes`.
pub fn checks(py: Python<'_>, name: &str) -> PyResult<CheckMode> {
    ferret_eval::harness::parse_checks(name)
        .map_err(|e| config_error(py, "checks", e.message().to_owned()))
}

/// `independent`, `unique`, or `domain` / None (the domain's own).
pub fn target(py: Python<'_>, name: Option<&str>) -> PyResult<Option<TargetModel>> {
    match name {
        None => Ok(None),
        Some(n) => ferret_eval::harness::parse_target(n)
            .map_err(|e| config_error(py, "target", e.message().to_owned())),
    }
}

/// `UnknownAction` as `unknown-action`: a Rust kind's `Debug` name in the
/// kebab-case Python callers compare with, kept in step with the enum.
pub fn kebab(kind: &impl std::fmt::Debug) -> String {
    let debug = format!("{kind:?}");
    let mut out = String::with_capacity(debug.len() + 4);
    for (i, c) in debug.chars().enumerate() {
        if c.is_ascii_uppercase() {
            if i > 0 {
                out.push('-');
            }
            out.push(c.to_ascii_lowercase());
        } else if c.is_ascii_alphanumeric() {
            out.push(c);
        } else {
            break;
        }
    }
    out
}
