//! `ferret._native`, the native half of the Python package `ferret`
//! (python/ferret): the engine's step API, the bundled paper domain, the
//! simulator and the typed exceptions, as Python classes converted to and
//! from ferret-core's types at the edge (wire types: nothing here is
//! derived on the core types, which stay free of Python).
//!
//! Layout, one concept a file: `errors` (the exception hierarchy),
//! `guard` (panics become `ferret.InternalError`; GIL release), `domain`
//! (`Domain`, `DomainError`'s diagnostics), `percepts` (what a bridge
//! reports), `decisions` (what the engine asks), `engine` (`Engine`,
//! `Candidate`), `sim` (`ferret.sim.run`), `names` (strategy / checks /
//! target words), `json` (trace records as dicts), `served` (a served
//! session's replies as the same native objects, for `ferret.Client`).
#![deny(missing_docs)]

use pyo3::prelude::*;

mod decisions;
mod domain;
mod engine;
mod errors;
mod guard;
mod json;
mod names;
mod percepts;
mod served;
mod sim;

/// The native module; python/ferret/__init__.py re-exports it.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    errors::register(m)?;
    m.add_class::<domain::Domain>()?;
    m.add_class::<domain::Diagnostic>()?;
    m.add_function(wrap_pyfunction!(domain::paper_domain, m)?)?;
    m.add_class::<percepts::ObjectPercept>()?;
    m.add_class::<percepts::Sector>()?;
    m.add_class::<percepts::RobotPose>()?;
    m.add_class::<percepts::Observation>()?;
    m.add_class::<percepts::Coverage>()?;
    m.add_class::<percepts::PathCosts>()?;
    m.add_class::<percepts::Legs>()?;
    m.add_class::<percepts::Belief>()?;
    m.add_class::<percepts::Undecided>()?;
    m.add("UNDECIDED", percepts::undecided(m.py())?.clone_ref(m.py()))?;
    m.add_class::<decisions::RobotAction>()?;
    m.add_class::<decisions::Check>()?;
    m.add_class::<decisions::Explore>()?;
    m.add_class::<decisions::Found>()?;
    m.add_class::<decisions::Accepted>()?;
    m.add_class::<decisions::Failed>()?;
    m.add_class::<decisions::LeftCandidate>()?;
    m.add_class::<engine::Engine>()?;
    m.add_class::<engine::Candidate>()?;
    m.add_class::<sim::SimResult>()?;
    m.add_function(wrap_pyfunction!(sim::run, m)?)?;
    m.add_function(wrap_pyfunction!(sim::builtin_scenarios, m)?)?;
    m.add_function(wrap_pyfunction!(guard::_panic_for_test, m)?)?;
    m.add_function(wrap_pyfunction!(served::_served_decision, m)?)?;
    m.add_function(wrap_pyfunction!(served::_served_candidates, m)?)?;
    m.add_function(wrap_pyfunction!(served::_served_diagnostics, m)?)?;
    Ok(())
}
