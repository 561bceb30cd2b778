//! `ferret.sim.run`: one simulated episode of a built-in, generated or
//! TOML scenario, with its outcome and records.

use ferret_sim::{EpisodeOptions, EpisodeReport, Outcome, Scenario};
use pyo3::prelude::*;

use crate::errors::{ScenarioError, config_error, with_attrs};
use crate::guard::detached;
use crate::names;

/// The outcome of one simulated episode.
#[pyclass(module = "ferret.sim", frozen, get_all)]
pub struct SimResult {
    /// The scenario's name.
    pub scenario: String,
    /// The episode's seed.
    pub seed: u64,
    /// `found`, `wrong`, `accepted`, `accepted-wrong`, `failed`,
    /// `decision-limit` or `refused`.
    pub outcome: &'static str,
    /// The object answered, if any.
    pub answer: Option<String>,
    /// Whether the answer is right (ground truth); False without one.
    pub success: bool,
    /// The answer's confidence, if any.
    pub confidence: Option<f64>,
    /// Why the search failed (`no-candidate`, `undecidable`, `gave-up`), if it did.
    pub reason: Option<&'static str>,
    /// Decisions made.
    pub decisions: u32,
    /// Checks reported.
    pub observations: u32,
    /// Explorations reported.
    pub explorations: u32,
    /// Metres travelled.
    pub path_length: f64,
    /// Seconds of travel plus the declared costs of the actions.
    pub total_cost: f64,
    /// The event log (engine trace and simulator events interleaved) as
    /// dicts: the records of `ferret run`'s trace.jsonl.
    pub records: Vec<Py<PyAny>>,
    /// The same records as JSON lines.
    pub json_lines: String,
}

#[pymethods]
impl SimResult {
    fn __repr__(&self) -> String {
        format!(
            "SimResult(scenario={:?}, seed={}, outcome={:?}, answer={}, decisions={})",
            self.scenario,
            self.seed,
            self.outcome,
            self.answer
                .as_ref()
                .map_or("None".to_owned(), |a| format!("{a:?}")),
            self.decisions
        )
    }
}

/// Runs one simulated episode and returns its `SimResult`.
///
/// `scenario` is a built-in name (`gas-bottles`, `ethanol`, ...), a
/// generated scenario `WORKLOAD:SEED` (`gen:3`, `gen-noise:15`,
/// `gen-noise-harsh:15`) or a scenario TOML path. `checks` and `target`
/// override the scenario's engine settings (None keeps them); `strategy`
/// None takes the engine's default for the scenario. Runs without
/// the GIL.
#[pyfunction]
#[pyo3(signature = (scenario, *, seed=0, strategy=None, checks=None, target=None))]
pub fn run(
    py: Python<'_>,
    scenario: &str,
    seed: u64,
    strategy: Option<&str>,
    checks: Option<&str>,
    target: Option<&str>,
) -> PyResult<SimResult> {
    let mut s = resolve(py, scenario)?;
    if checks.is_some() || target.is_some() {
        let mut settings = s.engine_settings().clone();
        if let Some(c) = checks {
            settings.config.check_mode = names::checks(py, c)?;
        }
        if target.is_some() {
            settings.config.target = names::target(py, target)?;
        }
        let setting = if checks.is_some() { "checks" } else { "target" };
        s = s.with_engine(settings).map_err(|e| {
            config_error(
                py,
                setting,
                format!("the engine settings are refused: {}", e.message),
            )
        })?;
    }
    // None: the engine's default for the scenario's settings (the paper's
    // rule where the scenario keeps it).
    let config = &s.engine_settings().config;
    let name = strategy.unwrap_or(ferret_core::strategy::default_choice(s.domain(), config).name);
    let strategy = names::strategy(py, name)?;
    let report = detached(py, "sim.run", || {
        ferret_sim::run_episode_with(&s, seed, &EpisodeOptions::default(), strategy)
    })?;
    result(py, &report)
}

/// The names of the built-in scenarios.
#[pyfunction]
pub fn builtin_scenarios() -> Vec<&'static str> {
    ferret_sim::builtin_names()
}

fn result(py: Python<'_>, r: &EpisodeReport) -> PyResult<SimResult> {
    let json_lines = r.to_json_lines();
    Ok(SimResult {
        scenario: r.scenario.clone(),
        seed: r.seed,
        outcome: r.outcome.name(),
        answer: r.outcome.answer().map(str::to_owned),
        success: r.success(),
        confidence: r.confidence,
        reason: match &r.outcome {
            Outcome::Failed(f) => Some(f.kind.name()),
            _ => None,
        },
        decisions: r.decisions,
        observations: r.observations,
        explorations: r.explorations,
        path_length: r.path_length,
        total_cost: r.total_cost(),
        records: crate::json::lines_to_python(py, &json_lines)?,
        json_lines,
    })
}

/// The scenario `name` names: built-in, `WORKLOAD:SEED`, or a file (the
/// harness's lookup, as `ferret run` uses it).
fn resolve(py: Python<'_>, name: &str) -> PyResult<Scenario> {
    use ferret_eval::harness::{NamedScenarioError as E, named_scenario};
    named_scenario(name).map_err(|e| {
        let message = e.to_string();
        match e {
            E::BadSeed { .. } => scenario_error(py, "bad-seed", 0, message),
            E::NotGenerated { why, .. } => scenario_error(py, &names::kebab(&why.kind), 0, message),
            E::Unknown { .. } => scenario_error(py, "unknown-scenario", 0, message),
            E::File(f) => scenario_error(py, &names::kebab(&f.kind), f.line, f.to_string()),
        }
    })
}

fn scenario_error(py: Python<'_>, kind: &str, line: usize, message: String) -> PyErr {
    let attrs = (|| -> PyResult<_> {
        Ok([
            ("kind", kind.into_pyobject(py)?.into_any()),
            ("line", line.into_pyobject(py)?.into_any()),
        ])
    })();
    match attrs {
        Ok(a) => with_attrs::<ScenarioError>(py, message, &a),
        Err(e) => e,
    }
}
