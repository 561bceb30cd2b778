//! Per-episode records: what one strategy did on one (workload, seed) with
//! one kind of checks, as one JSON line of a shard file or `episodes.jsonl`.

use serde::{Deserialize, Serialize};

/// One strategy, with one kind of checks, on one episode (at one mismatch
/// factor).
///
/// Scenario episodes fill every field from `ferret_sim::EpisodeReport`;
/// instance episodes are exact expectations: `total_cost` is the
/// strategy's exact expected cost, `optimum` the exact optimum,
/// `success` is always true (perfect tests), and the observation and path
/// fields are empty.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// The workload's name.
    pub workload: String,
    /// `scenario` or `instance`.
    pub kind: String,
    /// The episode's seed (shared by every strategy: common random numbers).
    pub seed: u64,
    /// The strategy's name.
    pub strategy: String,
    /// How the engine weighed readings: `perfect` (the paper-faithful
    /// engine) or `bayes` (the noise-aware engine); instances, exact with
    /// perfect tests, are always `perfect`.
    pub checks: String,
    /// The target model the engine searched with: `independent` or
    /// `unique` (the scenario's, or `--target`'s); instances are
    /// `independent`.
    pub target: String,
    /// How the numbers were obtained (`engine`, `reference-policy`, ...).
    pub method: String,
    /// The sweep's settings beyond checks and target, when it had any:
    /// `--engine` overrides and `--exploration`, e.g.
    /// `accept-answer = 0; exploration = point`; empty (and left out of the
    /// JSON line) for a sweep with the scenarios' own.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub settings: String,
    /// The mismatch factor (`--mismatch`): the simulator's true sensors had
    /// this many times the check error rates of the scenario's own
    /// ([`ferret_sim::TrueSensor::with_errors_scaled`]); 1 (left out of
    /// the JSON line, and the value of a line without it) for the
    /// scenario's own sensors and for instances.
    #[serde(
        default = "super::mismatch::unscaled",
        skip_serializing_if = "super::mismatch::is_unscaled"
    )]
    pub mismatch: f64,
    /// The right object answered (found, or accepted unverified).
    pub success: bool,
    /// How it ended ([`ferret_sim::Outcome::name`]): `found`, `wrong`,
    /// `accepted` (the right object answered unverified), `accepted-wrong`,
    /// `failed`, `decision-limit`, `refused`; or `exact` for instances.
    pub outcome: String,
    /// How sure the engine was of its answer (scenarios that ended with
    /// one: `ferret_sim::EpisodeReport::confidence`).
    #[serde(default)]
    pub confidence: Option<f64>,
    /// Decisions the engine made (scenarios).
    pub decisions: Option<u32>,
    /// Checks reported (scenarios).
    pub observations: Option<u32>,
    /// Metres driven (scenarios).
    pub path_length: Option<f64>,
    /// Travel time plus action costs (scenarios); the exact expected cost
    /// (instances).
    pub total_cost: f64,
    /// The exact optimal expected cost (instances).
    pub optimum: Option<f64>,
    /// Wall time of the episode (or of the exact evaluation), µs. Timing:
    /// varies from run to run.
    pub wall_us: f64,
    /// Replans, when the strategy reports them (the planner).
    pub planner_replans: Option<u64>,
    /// Planning time, µs, when the strategy reports it. Timing.
    pub planner_time_us: Option<f64>,
}

impl EpisodeRecord {
    /// `total_cost / optimum`, when the optimum is known (1 when both are 0).
    pub fn cost_ratio(&self) -> Option<f64> {
        let opt = self.optimum?;
        Some(if opt > 0.0 {
            self.total_cost / opt
        } else if self.total_cost == 0.0 {
            1.0
        } else {
            f64::INFINITY
        })
    }

    /// The record as one JSON line (no newline).
    pub fn to_json_line(&self) -> String {
        serde_json::to_string(self).expect("records serialise")
    }

    /// Parses one JSON line.
    pub fn from_json_line(line: &str) -> Result<EpisodeRecord, serde_json::Error> {
        serde_json::from_str(line)
    }

    /// The record as it reads back from its JSON line. Aggregation works
    /// on canonical records, so that a summary computed in memory equals
    /// one computed from shard files bit for bit (JSON float parsing need
    /// not round-trip every `f64`).
    pub fn canonical(&self) -> EpisodeRecord {
        EpisodeRecord::from_json_line(&self.to_json_line()).expect("records read back")
    }

    /// The sort key: (workload, seed, mismatch, strategy, checks) in
    /// report order.
    #[allow(clippy::type_complexity)]
    pub fn key(&self) -> (usize, &str, u64, u64, usize, &str, usize, &str) {
        (
            super::workload::order(&self.workload),
            &self.workload,
            self.seed,
            super::mismatch::order(self.mismatch),
            super::registry::order(&self.strategy),
            &self.strategy,
            super::checks::order(&self.checks),
            &self.checks,
        )
    }
}

/// Sorts records by (workload, seed, mismatch, strategy, checks), report
/// order.
pub fn sort_records(records: &mut [EpisodeRecord]) {
    records.sort_by(|a, b| a.key().cmp(&b.key()));
}

/// Records as JSON lines, each ending in `\n`.
pub fn to_json_lines(records: &[EpisodeRecord]) -> String {
    let mut s = String::new();
    for r in records {
        s.push_str(&r.to_json_line());
        s.push('\n');
    }
    s
}

/// Parses JSON lines (blank lines skipped); the error names the line.
pub fn from_json_lines(text: &str) -> Result<Vec<EpisodeRecord>, (usize, serde_json::Error)> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| EpisodeRecord::from_json_line(l).map_err(|e| (i + 1, e)))
        .collect()
}
