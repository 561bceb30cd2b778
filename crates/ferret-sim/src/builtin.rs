//! The paper's experiments, embedded.

use crate::file::load;
use crate::scenario::Scenario;

const BUILTINS: &[(&str, &str)] = &[
    ("gas-bottles", include_str!("../scenarios/gas-bottles.toml")),
    ("ethanol", include_str!("../scenarios/ethanol.toml")),
    (
        "kitchen-tea-cup",
        include_str!("../scenarios/kitchen-tea-cup.toml"),
    ),
];

/// The names of the embedded scenarios: `gas-bottles`, `ethanol` (the
/// paper's) and `kitchen-tea-cup` (relations between objects).
pub fn builtin_names() -> Vec<&'static str> {
    BUILTINS.iter().map(|(n, _)| *n).collect()
}

/// The embedded scenario called `name`, or `None`.
pub fn builtin(name: &str) -> Option<Scenario> {
    let (n, text) = BUILTINS.iter().find(|(n, _)| *n == name)?;
    load(text, &format!("scenarios/{n}.toml")).ok()
}

/// The TOML text of the embedded scenario called `name`.
pub fn builtin_source(name: &str) -> Option<&'static str> {
    BUILTINS.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}
