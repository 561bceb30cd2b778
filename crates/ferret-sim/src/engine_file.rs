//! The `[engine]` table of a scenario file, and the same keys given as
//! overrides of a scenario's settings (`ferret eval --engine KEY=VALUE`):
//! one parser, so a key means the same in both places.

use std::ops::Range;

use ferret_core::{CheckMode, DefaultStrategy};
use ferret_lang::model::TargetModel;
use serde::Deserialize;
use toml::Spanned;

use crate::error::{ScenarioError, ScenarioErrorKind as Kind};
use crate::settings::EngineSettings;
use crate::source::Source;

/// The largest count an `[engine]` key (`max-undecided`, `max-decisions`,
/// `max-readings`, `max-sector-visits`) may give: each bounds the work of
/// one episode.
pub const MAX_ENGINE_COUNT: u32 = 100_000;

#[derive(Deserialize, Default)]
#[serde(rename_all = "kebab-case", deny_unknown_fields)]
pub(crate) struct EngineFile {
    viewpoint_radius: Option<Spanned<f32>>,
    max_undecided: Option<Spanned<i64>>,
    max_decisions: Option<Spanned<i64>>,
    checks: Option<Spanned<String>>,
    accept: Option<Spanned<f64>>,
    reject: Option<Spanned<f64>>,
    max_readings: Option<Spanned<i64>>,
    repeat_correlation: Option<Spanned<f64>>,
    same_place: Option<Spanned<f32>>,
    adapt_sensors: Option<Spanned<f64>>,
    target: Option<Spanned<String>>,
    explore_below: Option<Spanned<f64>>,
    explore_coverage: Option<Spanned<f64>>,
    max_sector_visits: Option<Spanned<i64>>,
    accept_answer: Option<Spanned<f64>>,
    recover_floor: Option<Spanned<f64>>,
    exact_probabilities: Option<Spanned<bool>>,
    sensor_margin: Option<Spanned<f64>>,
    default_strategy: Option<Spanned<String>>,
}

impl EngineFile {
    /// The span of the value of `key` (as in the file), when given.
    fn span(&self, key: &str) -> Option<Range<usize>> {
        match key {
            "viewpoint-radius" => span(&self.viewpoint_radius),
            "max-undecided" => span(&self.max_undecided),
            "max-decisions" => span(&self.max_decisions),
            "checks" => span(&self.checks),
            "accept" => span(&self.accept),
            "reject" => span(&self.reject),
            "max-readings" => span(&self.max_readings),
            "repeat-correlation" => span(&self.repeat_correlation),
            "same-place" => span(&self.same_place),
            "adapt-sensors" => span(&self.adapt_sensors),
            "target" => span(&self.target),
            "explore-below" => span(&self.explore_below),
            "explore-coverage" => span(&self.explore_coverage),
            "max-sector-visits" => span(&self.max_sector_visits),
            "accept-answer" => span(&self.accept_answer),
            "recover-floor" => span(&self.recover_floor),
            "exact-probabilities" => span(&self.exact_probabilities),
            "sensor-margin" => span(&self.sensor_margin),
            "default-strategy" => span(&self.default_strategy),
            _ => None,
        }
    }
}

/// `base` with the settings of an `[engine]` table on top, checked.
pub(crate) fn engine(
    src: &Source<'_>,
    e: &EngineFile,
    base: EngineSettings,
) -> Result<EngineSettings, ScenarioError> {
    let mut s = base;
    let c = &mut s.config;
    // Ranges are checked once, on the whole settings, by
    // `validate::engine_problem`; here only what cannot be represented.
    let count = |name: &str, v: &Option<Spanned<i64>>, into: &mut u32| {
        if let Some(v) = v {
            let n = *v.get_ref();
            *into = u32::try_from(n)
                .ok()
                .filter(|&n| n <= MAX_ENGINE_COUNT)
                .ok_or_else(|| {
                    src.err(
                        Some(v.span()),
                        Kind::OutOfRange,
                        format!(
                            "{name} = {n} is outside 1..={MAX_ENGINE_COUNT} (at least 1; limit MAX_ENGINE_COUNT)"
                        ),
                    )
                })?;
        }
        Ok::<(), ScenarioError>(())
    };
    count("max-undecided", &e.max_undecided, &mut c.max_undecided)?;
    count("max-readings", &e.max_readings, &mut c.max_readings)?;
    count("max-decisions", &e.max_decisions, &mut s.max_decisions)?;
    count(
        "max-sector-visits",
        &e.max_sector_visits,
        &mut c.max_sector_visits,
    )?;
    fn set<T: Copy>(v: &Option<Spanned<T>>, into: &mut T) {
        if let Some(v) = v {
            *into = *v.get_ref();
        }
    }
    let c = &mut s.config;
    set(&e.viewpoint_radius, &mut c.viewpoint_radius);
    set(&e.accept, &mut c.accept);
    set(&e.reject, &mut c.reject);
    set(&e.repeat_correlation, &mut c.repeat_correlation);
    set(&e.same_place, &mut c.same_place);
    set(&e.adapt_sensors, &mut c.adapt_sensors);
    set(&e.explore_below, &mut c.explore_below);
    set(&e.explore_coverage, &mut c.explore_coverage);
    set(&e.accept_answer, &mut c.accept_answer);
    set(&e.recover_floor, &mut c.recover_floor);
    set(&e.exact_probabilities, &mut c.exact_probabilities);
    set(&e.sensor_margin, &mut c.sensor_margin);
    if let Some(v) = &e.checks {
        c.check_mode = match v.get_ref().as_str() {
            "perfect" => CheckMode::Perfect,
            "bayes" => CheckMode::Bayes,
            other => {
                return Err(src.err(
                    Some(v.span()),
                    Kind::Invalid,
                    format!("unknown checks = `{other}` (checks: perfect, bayes)"),
                ));
            }
        };
    }
    if let Some(v) = &e.default_strategy {
        c.default_strategy = match v.get_ref().as_str() {
            "measured" => DefaultStrategy::Measured,
            "paper" => DefaultStrategy::Paper,
            other => {
                return Err(src.err(
                    Some(v.span()),
                    Kind::Invalid,
                    format!(
                        "unknown default-strategy = `{other}` (default strategies: measured, paper)"
                    ),
                ));
            }
        };
    }
    if let Some(t) = &e.target {
        c.target = match t.get_ref().as_str() {
            "independent" => Some(TargetModel::Independent),
            "unique" => Some(TargetModel::Unique),
            other => {
                return Err(src.err(
                    Some(t.span()),
                    Kind::Invalid,
                    format!("unknown target = `{other}` (targets: independent, unique)"),
                ));
            }
        };
    }
    if let Some((key, message)) = crate::validate::engine_problem(&s) {
        return Err(src.err(e.span(&key), Kind::OutOfRange, message));
    }
    Ok(s)
}

/// `base` with `assignments` on top: TOML `key = value` lines with the
/// keys of a scenario file's `[engine]` table (docs/scenarios.md), e.g.
/// `accept-answer = 0.998`. The result is checked as a file's settings are;
/// an error names the key and why, with `name` as the file.
pub fn override_engine(
    base: &EngineSettings,
    assignments: &str,
    name: &str,
) -> Result<EngineSettings, ScenarioError> {
    let src = Source {
        file: name,
        text: assignments,
    };
    let table: EngineFile = toml::from_str(assignments)
        .map_err(|e| src.err(e.span(), Kind::Toml, e.message().trim_end().to_owned()))?;
    engine(&src, &table, base.clone())
}

/// The span of an optional field's value.
fn span<T>(v: &Option<Spanned<T>>) -> Option<Range<usize>> {
    v.as_ref().map(Spanned::span)
}
