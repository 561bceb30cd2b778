//! The engine settings a scenario runs with.

use ferret_core::{Checks, EngineConfig};
use ferret_lang::model::TargetModel;

/// What the engine is configured with when running this scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// Radius of the circle on which observation locations are placed (metres).
    pub viewpoint_radius: f32,
    /// Tries of an undecided check before it is given up.
    pub max_undecided: u32,
    /// A bound on decisions per episode (a safety net, never reached normally).
    pub max_decisions: u32,
    /// How the engine weighs readings ([`ferret_core::Checks`]): the paper's
    /// perfect checks or Bayes' rule with the domain's sensor models.
    pub checks: Checks,
    /// [`ferret_core::EngineConfig::accept`].
    pub accept: f64,
    /// [`ferret_core::EngineConfig::reject`].
    pub reject: f64,
    /// [`ferret_core::EngineConfig::max_readings`].
    pub max_readings: u32,
    /// [`ferret_core::EngineConfig::repeat_correlation`].
    pub repeat_correlation: f64,
    /// [`ferret_core::EngineConfig::same_place`].
    pub same_place: f32,
    /// [`ferret_core::EngineConfig::target`]: `None` takes the domain's.
    pub target: Option<TargetModel>,
    /// [`ferret_core::EngineConfig::explore_below`].
    pub explore_below: f64,
}

impl Default for EngineSettings {
    fn default() -> EngineSettings {
        let core = EngineConfig::default();
        EngineSettings {
            viewpoint_radius: 1.0,
            max_undecided: 3,
            max_decisions: 500,
            checks: core.checks,
            accept: core.accept,
            reject: core.reject,
            max_readings: core.max_readings,
            repeat_correlation: core.repeat_correlation,
            same_place: core.same_place,
            target: core.target,
            explore_below: core.explore_below,
        }
    }
}

impl EngineSettings {
    /// The engine's settings for an episode (tracing as `record` says).
    pub fn engine_config(&self, record: bool) -> EngineConfig {
        EngineConfig {
            max_undecided: self.max_undecided,
            viewpoint_radius: self.viewpoint_radius,
            record_trace: record,
            checks: self.checks,
            accept: self.accept,
            reject: self.reject,
            max_readings: self.max_readings,
            repeat_correlation: self.repeat_correlation,
            same_place: self.same_place,
            target: self.target,
            explore_below: self.explore_below,
            ..EngineConfig::default()
        }
    }
}
