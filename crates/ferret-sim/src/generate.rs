//! Random scenarios following the paper's protocol.

use crate::scenario::Scenario;

/// Settings of the random generator.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratorConfig {
    /// At most this many candidates (gas bottles); the paper used up to 5.
    pub max_candidates: usize,
}

/// A random scenario.
pub fn generate(_config: &GeneratorConfig, _seed: u64) -> Scenario {
    unimplemented!()
}
