//! A scenario by the name a user gives it (`ferret run NAME`,
//! `ferret.sim.run(NAME)`): a built-in, a generated workload's scenario of
//! one seed (`gen-noise:15`, the one `ferret eval` runs as episode 15), or
//! a scenario file. One lookup, so the binary and the Python package know
//! the same names.

use std::path::Path;

use ferret_sim::{Invalid, Scenario, ScenarioError};
use thiserror::Error;

use super::workload::{Source, workload, workload_names};

/// Why a scenario name gave no scenario ([`named_scenario`]).
#[derive(Debug, Error)]
pub enum NamedScenarioError {
    /// `WORKLOAD:SEED` whose seed is not a whole number from 0 to 2^64 − 1.
    #[error(
        "`{name}`: the generator seed `{seed}` is not a whole number from 0 to 18446744073709551615"
    )]
    BadSeed {
        /// The name given.
        name: String,
        /// Its seed part.
        seed: String,
    },
    /// The generator refused (a setting out of range, no layout fits).
    #[error("`{name}`: no scenario generated: {}", why.message)]
    NotGenerated {
        /// The name given.
        name: String,
        /// The generator's reason.
        why: Invalid,
    },
    /// No built-in, no generated workload, and no such file.
    #[error(
        "no built-in scenario `{name}` (built-in: {}; generated: {}), and no such file",
        ferret_sim::builtin_names().join(", "),
        generated_names().join(", ")
    )]
    Unknown {
        /// The name given.
        name: String,
    },
    /// The file was read and refused.
    #[error(transparent)]
    File(#[from] ScenarioError),
}

/// The generated workloads as `WORKLOAD:SEED`, in the harness's order.
pub fn generated_names() -> Vec<String> {
    workload_names()
        .into_iter()
        .filter(|n| matches!(workload(n).map(|w| w.source), Some(Source::Generated(_))))
        .map(|n| format!("{n}:SEED"))
        .collect()
}

/// The seed of a generated scenario's name (`gen-noise:15` → 15), or
/// `None` for any other name.
pub fn generated_seed(name: &str) -> Option<u64> {
    let (w, seed) = name.split_once(':')?;
    matches!(workload(w).map(|w| w.source), Some(Source::Generated(_)))
        .then(|| seed.parse().ok())
        .flatten()
}

/// The scenario `name` names: a built-in, `WORKLOAD:SEED`, or a file.
pub fn named_scenario(name: &str) -> Result<Scenario, NamedScenarioError> {
    if let Some(s) = ferret_sim::builtin(name) {
        return Ok(s);
    }
    if let Some((w, seed)) = name.split_once(':')
        && let Some(Source::Generated(generator)) = workload(w).map(|w| w.source)
    {
        let bad = || NamedScenarioError::BadSeed {
            name: name.to_owned(),
            seed: seed.to_owned(),
        };
        let seed: u64 = seed.parse().map_err(|_| bad())?;
        return generator
            .try_generate(seed)
            .map_err(|why| NamedScenarioError::NotGenerated {
                name: name.to_owned(),
                why,
            });
    }
    let path = Path::new(name);
    if !path.exists() {
        return Err(NamedScenarioError::Unknown {
            name: name.to_owned(),
        });
    }
    Ok(ferret_sim::load_file(path)?)
}
