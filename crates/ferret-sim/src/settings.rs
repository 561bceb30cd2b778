//! The engine settings a scenario runs with: the engine's own configuration
//! plus the simulator's bound on decisions.

use ferret_core::EngineConfig;

/// What the engine is configured with when running this scenario:
/// [`ferret_core::EngineConfig`] itself (one definition of every engine
/// setting, its default and its range) plus what only the simulator has.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// The engine's configuration. Its `record_trace` and
    /// `trace_all_candidates` are not used: each episode records as its
    /// [`crate::EpisodeOptions::record`] says.
    pub config: EngineConfig,
    /// A bound on decisions per episode (a safety net, never reached normally).
    pub max_decisions: u32,
}

impl Default for EngineSettings {
    fn default() -> EngineSettings {
        EngineSettings {
            config: EngineConfig::default(),
            max_decisions: 500,
        }
    }
}

impl EngineSettings {
    /// The engine's settings for an episode (tracing as `record` says). A
    /// recorded episode is charted and narrated, so its trace lists every
    /// candidate at every decision.
    pub fn engine_config(&self, record: bool) -> EngineConfig {
        EngineConfig {
            record_trace: record,
            trace_all_candidates: record,
            ..self.config.clone()
        }
    }
}
