//! Running a sweep: every (workload, seed) unit, in parallel, every
//! (strategy, checks) pair on the same seed.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::str::FromStr;
use std::time::Instant;

use ferret_core::CheckMode;
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, EpisodeReport, Exploration, Scenario, override_engine,
    run_episode_with,
};
use indicatif::{ParallelProgressIterator, ProgressBar, ProgressDrawTarget, ProgressStyle};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;
use rayon::prelude::*;

use super::checks::checks_name;
use super::error::{HarnessError, HarnessErrorKind, Setting};
use super::record::{EpisodeRecord, sort_records};
use super::registry::{self, METHOD_BRIDGE, METHOD_ENGINE, StrategyInfo};
use super::workload::{self, Kind, Source, Workload};
use crate::bridge::engine_cost_with;
use crate::dp::{Optimum, SolveOptions};
use crate::generate::Family;

/// `--shard i/n`: run only the episodes whose index modulo `count` is `index`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0 ≤ index < count`.
    pub index: u64,
    /// The number of shards (≥ 1).
    pub count: u64,
}

impl Shard {
    /// Whether episode `i` belongs to this shard.
    pub fn contains(&self, i: u64) -> bool {
        i % self.count == self.index
    }
}

impl FromStr for Shard {
    type Err = HarnessError;

    fn from_str(s: &str) -> Result<Shard, HarnessError> {
        let bad = || {
            HarnessError::new(
                HarnessErrorKind::BadShard,
                format!("bad shard `{s}`: expected i/n with 0 <= i < n, e.g. 0/4"),
            )
        };
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Shard { index, count })
    }
}

/// The most episodes per workload ([`Config::episodes`]): a sweep holds
/// every record in memory (up to one per strategy and checks per
/// episode), so past this a sweep is split with `--seed`.
pub const MAX_EPISODES: u64 = 100_000;

/// The most worker threads ([`Config::threads`]): far more than cores, and
/// few enough that the pool can always be built.
pub const MAX_THREADS: usize = 1024;

/// What to run.
#[derive(Clone, Debug)]
pub struct Config {
    /// The workloads, by name ([`workload::workload_names`]).
    pub workloads: Vec<String>,
    /// Scenario files, or directories of `.toml` scenario files, each file a
    /// workload named by its path ([`workload::scenario_workloads`]), run
    /// after the named workloads.
    pub scenarios: Vec<PathBuf>,
    /// The strategies, by name ([`registry::strategy_names`]).
    pub strategies: Vec<String>,
    /// How the engine weighs readings on simulator workloads: each value
    /// runs every strategy on the same seeds. Instance workloads are exact
    /// with perfect tests and run once, recorded as `perfect`.
    pub checks: Vec<CheckMode>,
    /// The target model of the engine on simulator workloads; `None` keeps
    /// each scenario's setting (by default the domain's `target`).
    pub target: Option<TargetModel>,
    /// Episodes (seeds) per workload.
    pub episodes: u64,
    /// The first seed: episode `k` of a workload has seed `seed + k`.
    pub seed: u64,
    /// Run one shard only.
    pub shard: Option<Shard>,
    /// Draw a progress bar on stderr (only when stderr is a terminal).
    pub progress: bool,
    /// Tests per instance of the instance families.
    pub family_tests: usize,
    /// Worker threads; `None`: rayon's default (all cores).
    pub threads: Option<usize>,
    /// Engine settings put on top of each scenario's on simulator
    /// workloads: TOML `key = value` lines with the keys of a scenario
    /// file's `[engine]` table ([`ferret_sim::override_engine`]), e.g.
    /// `accept-answer = 0.998`; empty: none. `checks` and `target` have
    /// their own fields.
    pub engine: String,
    /// How the simulator explores a sector; `None` keeps each scenario's.
    pub exploration: Option<Exploration>,
    /// Mismatch factors (`--mismatch`): on simulator workloads each episode
    /// runs at each factor on the same seed, the true sensors' check error
    /// rates that many times the scenario's own
    /// ([`ferret_sim::TrueSensor::with_errors_scaled`]); each a number from
    /// 0 to [`ferret_sim::MAX_MISMATCH`], repeats run once. Instance
    /// workloads ignore it. Default: `[1]`, the scenarios' own sensors.
    pub mismatch: Vec<f64>,
    /// Write each simulator episode's log (the engine's trace and the
    /// simulator's events, labels last, as `ferret run`'s trace.jsonl) to
    /// `DIR/WORKLOAD/CHECKS-STRATEGY-SEED.jsonl` (`CHECKS-STRATEGY-xK-SEED`
    /// at a mismatch factor K other than 1): the runs `ferret calibrate`
    /// reads. `None`: no log (and no trace recorded).
    pub logs: Option<PathBuf>,
}

impl Default for Config {
    /// The default workloads ([`workload::default_workload_names`]: all
    /// but series 2 and the homes, which run when named), all strategies, both checks (`perfect`, `bayes`),
    /// the scenarios' target model and sensors (mismatch 1), 200 episodes
    /// from seed 0, no shard, no progress bar.
    fn default() -> Config {
        Config {
            workloads: workload::default_workload_names()
                .into_iter()
                .map(str::to_owned)
                .collect(),
            scenarios: vec![],
            strategies: registry::strategy_names()
                .into_iter()
                .map(str::to_owned)
                .collect(),
            checks: vec![CheckMode::Perfect, CheckMode::Bayes],
            target: None,
            episodes: 200,
            seed: 0,
            shard: None,
            progress: false,
            family_tests: workload::FAMILY_TESTS,
            threads: None,
            engine: String::new(),
            exploration: None,
            mismatch: vec![super::mismatch::NO_MISMATCH],
            logs: None,
        }
    }
}

/// A sweep's workloads, strategies and checks, resolved from their names.
type Resolved = (Vec<Workload>, Vec<StrategyInfo>, Vec<CheckMode>);

impl Config {
    /// Refuses, before any work, a setting out of range (0 episodes, 0
    /// threads, a family of 0 tests or more than [`workload::FAMILY_MAX_TESTS`]),
    /// a mismatch factor outside [0, [`ferret_sim::MAX_MISMATCH`]], an
    /// unknown workload or strategy, and an empty sweep (no mismatch factor
    /// is one).
    pub fn check(&self) -> Result<(), HarnessError> {
        self.check_ranges()?;
        self.resolved().map(|_| ())
    }

    fn check_ranges(&self) -> Result<(), HarnessError> {
        let range = |setting: Setting, value: u64, max: u64, limit: &str| {
            if (1..=max).contains(&value) {
                return Ok(());
            }
            Err(HarnessError::new(
                HarnessErrorKind::OutOfRange(setting),
                format!(
                    "{} {value} is out of range: it takes 1 to {max} ({limit})",
                    setting.option()
                ),
            ))
        };
        range(
            Setting::Episodes,
            self.episodes,
            MAX_EPISODES,
            "MAX_EPISODES; split a larger sweep with --seed",
        )?;
        range(
            Setting::FamilyTests,
            self.family_tests as u64,
            workload::FAMILY_MAX_TESTS as u64,
            "FAMILY_MAX_TESTS: rollout and planner plan at most that many tests",
        )?;
        for &k in &self.mismatch {
            super::mismatch::check_mismatch(k)?;
        }
        if let Some(t) = self.threads {
            range(
                Setting::Threads,
                t as u64,
                MAX_THREADS as u64,
                "MAX_THREADS",
            )?;
        }
        self.check_engine()
    }

    /// The engine overrides, checked once on the default settings before
    /// any work (each scenario's are checked again when it runs).
    fn check_engine(&self) -> Result<(), HarnessError> {
        if self.engine.is_empty() {
            return Ok(());
        }
        let bad = |message: String| {
            Err(HarnessError::new(
                HarnessErrorKind::BadSetting,
                format!("--engine: {message}"),
            ))
        };
        for own in ["checks", "target"] {
            let set = self.engine.lines().any(|l| {
                l.split('=')
                    .next()
                    .is_some_and(|k| k.trim().trim_matches('"') == own)
            });
            if set {
                return bad(format!("`{own}` has its own option, --{own}"));
            }
        }
        match override_engine(&EngineSettings::default(), &self.engine, "--engine") {
            Ok(_) => Ok(()),
            Err(e) => bad(e.message),
        }
    }

    /// The workloads, strategies and checks of the sweep, without repeats.
    fn resolved(&self) -> Result<Resolved, HarnessError> {
        let mut workloads = resolve_workloads(&self.workloads, self.family_tests)?;
        workloads.extend(workload::scenario_workloads(&self.scenarios)?);
        let strategies = resolve_strategies(&self.strategies)?;
        let mut checks: Vec<CheckMode> = vec![];
        for &c in &self.checks {
            if !checks.contains(&c) {
                checks.push(c);
            }
        }
        if workloads.is_empty()
            || strategies.is_empty()
            || checks.is_empty()
            || self.mismatch.is_empty()
        {
            return Err(HarnessError::new(
                HarnessErrorKind::Empty,
                "nothing to run: no workload, no strategy, no checks or no mismatch factor",
            ));
        }
        Ok((workloads, strategies, checks))
    }
}

/// The workloads of `names`, or an error listing the known ones.
pub fn resolve_workloads(names: &[String], tests: usize) -> Result<Vec<Workload>, HarnessError> {
    let mut out: Vec<Workload> = vec![];
    for n in names {
        let w = workload::workload_with(n, tests).ok_or_else(|| {
            HarnessError::new(
                HarnessErrorKind::UnknownWorkload,
                format!(
                    "unknown workload `{n}`; known: {}",
                    workload::workload_names().join(", ")
                ),
            )
        })?;
        if !out.iter().any(|o| o.name == w.name) {
            out.push(w);
        }
    }
    Ok(out)
}

/// The strategies of `names`, or an error listing the known ones.
pub fn resolve_strategies(names: &[String]) -> Result<Vec<StrategyInfo>, HarnessError> {
    let mut out: Vec<StrategyInfo> = vec![];
    for n in names {
        let s = registry::by_name(n).ok_or_else(|| {
            HarnessError::new(
                HarnessErrorKind::UnknownStrategy,
                format!(
                    "unknown strategy `{n}`; known: {}",
                    registry::strategy_names().join(", ")
                ),
            )
        })?;
        if !out.contains(&s) {
            out.push(s);
        }
    }
    Ok(out)
}

/// Runs the sweep: the episodes of `config` (its shard only, when set),
/// each (workload, seed) with every (strategy, checks) pair that can run
/// on it, at every mismatch factor. The records come back canonical
/// ([`EpisodeRecord::canonical`]) and sorted by (workload, seed, mismatch,
/// strategy, checks); apart from the timing
/// fields they do not depend on the number of threads.
pub fn run(config: &Config) -> Result<Vec<EpisodeRecord>, HarnessError> {
    config.check_ranges()?;
    let (workloads, strategies, checks) = config.resolved()?;
    let engine = EngineAxis {
        checks,
        target: config.target,
        overrides: config.engine.clone(),
        exploration: config.exploration,
        mismatch: mismatch_factors(&config.mismatch),
        logs: config.logs.clone(),
    };
    // The units, numbered workload-major; a shard keeps index % n == i.
    let units: Vec<(usize, u64)> = (0..workloads.len())
        .flat_map(|w| (0..config.episodes).map(move |k| (w, k)))
        .enumerate()
        .filter(|(i, _)| config.shard.is_none_or(|s| s.contains(*i as u64)))
        .map(|(_, u)| u)
        .collect();
    let bar = progress_bar(config.progress, units.len() as u64);
    let work = || -> Result<Vec<Vec<EpisodeRecord>>, HarnessError> {
        units
            .par_iter()
            .progress_with(bar.clone())
            .map(|&(w, k)| {
                run_unit(
                    &workloads[w],
                    config.seed.wrapping_add(k),
                    &strategies,
                    &engine,
                )
            })
            .collect()
    };
    let per_unit = match config.threads {
        Some(n) => rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .map_err(|e| HarnessError::new(HarnessErrorKind::Threads, e.to_string()))?
            .install(work)?,
        None => work()?,
    };
    bar.finish_and_clear();
    let mut records: Vec<EpisodeRecord> = per_unit
        .into_iter()
        .flatten()
        .map(|r| r.canonical())
        .collect();
    sort_records(&mut records);
    Ok(records)
}

/// The factors without repeats, -0 as 0, in the order given.
fn mismatch_factors(ks: &[f64]) -> Vec<f64> {
    let mut out: Vec<f64> = vec![];
    for &k in ks {
        let k = k + 0.0;
        if !out.contains(&k) {
            out.push(k);
        }
    }
    out
}

fn progress_bar(enabled: bool, len: u64) -> ProgressBar {
    if !enabled || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::with_draw_target(Some(len), ProgressDrawTarget::stderr());
    if let Ok(style) = ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} episodes ({per_sec}, eta {eta})",
    ) {
        bar.set_style(style);
    }
    bar
}

/// `KEY=VALUE` settings (`ferret eval --engine`) as the TOML lines of
/// [`Config::engine`]; an error for one without `=`.
pub fn engine_assignments(pairs: &[String]) -> Result<String, HarnessError> {
    let bad = |pair: &str, why: String| {
        Err(HarnessError::new(
            HarnessErrorKind::BadSetting,
            format!("--engine {pair:?}: {why}"),
        ))
    };
    let mut lines = String::new();
    let mut seen: Vec<&str> = Vec::new();
    for pair in pairs {
        let Some((key, value)) = pair.split_once('=') else {
            return bad(pair, "expected KEY=VALUE, e.g. accept-answer=0.998".into());
        };
        let (key, value) = (key.trim(), value.trim());
        // One key, one plain value: the text goes into a TOML table, and
        // anything else (a newline, a table header) would set more.
        if key.is_empty() || !key.bytes().all(|b| b.is_ascii_lowercase() || b == b'-') {
            return bad(
                pair,
                format!(
                    "`{key}` is not a setting's name (lower-case words joined by `-`, as in a scenario file's [engine] table)"
                ),
            );
        }
        if ["checks", "target"].contains(&key) {
            return bad(pair, format!("`{key}` has its own option, --{key}"));
        }
        let number = !value.is_empty()
            && value
                .bytes()
                .all(|b| b.is_ascii_digit() || b"+-.eE_".contains(&b));
        // A switch (`exact-probabilities`) takes a TOML boolean.
        if !number && !["true", "false"].contains(&value) {
            return bad(
                pair,
                format!("`{value}` is not a number, `true` or `false`"),
            );
        }
        if seen.contains(&key) {
            return bad(pair, format!("`{key}` is given twice"));
        }
        seen.push(key);
        lines.push_str(&format!("{key} = {value}\n"));
    }
    Ok(lines)
}

/// The engine settings a sweep varies on simulator workloads.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineAxis {
    /// Each value runs every strategy on the same seed ([`Config::checks`]).
    pub checks: Vec<CheckMode>,
    /// The target model; `None` keeps the scenario's ([`Config::target`]).
    pub target: Option<TargetModel>,
    /// Engine settings on top of the scenario's ([`Config::engine`]).
    pub overrides: String,
    /// The exploration mode; `None` keeps the scenario's ([`Config::exploration`]).
    pub exploration: Option<Exploration>,
    /// The mismatch factors ([`Config::mismatch`]): each runs every
    /// (checks, strategy) pair on the same seed with the true sensors'
    /// check error rates scaled; an empty list runs none.
    pub mismatch: Vec<f64>,
    /// Where episode logs go ([`Config::logs`]).
    pub logs: Option<PathBuf>,
}

impl EngineAxis {
    /// The settings beyond checks and target, as records carry them
    /// ([`EpisodeRecord::settings`]): the overrides' lines joined by `; `,
    /// then the exploration mode; empty when there are none.
    pub fn settings(&self) -> String {
        let mut parts: Vec<String> = self.overrides.lines().map(str::to_owned).collect();
        match self.exploration {
            Some(Exploration::Point) => parts.push("exploration = point".into()),
            Some(Exploration::Coverage) => parts.push("exploration = coverage".into()),
            None => {}
        }
        parts.join("; ")
    }
}

/// One (workload, seed) with every (strategy, checks) pair that can run on
/// it, at each mismatch factor (instances: every strategy, once, as
/// `perfect`, whatever the factors).
pub fn run_unit(
    workload: &Workload,
    seed: u64,
    strategies: &[StrategyInfo],
    engine: &EngineAxis,
) -> Result<Vec<EpisodeRecord>, HarnessError> {
    match &workload.source {
        Source::Fixed(s) | Source::File(s) => scenario_unit(workload, s, seed, strategies, engine),
        Source::Generated(cfg) => {
            let s = cfg.generate(seed);
            scenario_unit(workload, &s, seed, strategies, engine)
        }
        Source::Family(f) => instance_unit(workload, f, seed, strategies),
    }
}

/// `scenario` with the sweep's engine overrides, the engine weighing
/// readings by `checks`, and `target` and the exploration mode when given.
fn configured(
    workload: &Workload,
    scenario: &Scenario,
    checks: CheckMode,
    engine: &EngineAxis,
) -> Result<Scenario, HarnessError> {
    let mut settings = scenario.engine_settings().clone();
    if !engine.overrides.is_empty() {
        settings = override_engine(&settings, &engine.overrides, "--engine").map_err(|e| {
            HarnessError::new(
                HarnessErrorKind::BadSetting,
                format!("{}: --engine: {}", workload.name, e.message),
            )
        })?;
    }
    settings.config.check_mode = checks;
    if engine.target.is_some() {
        settings.config.target = engine.target;
    }
    let scenario = match engine.exploration {
        Some(mode) => scenario.with_exploration(mode),
        None => scenario.clone(),
    };
    scenario.with_engine(settings).map_err(|e| {
        HarnessError::new(
            HarnessErrorKind::BadSetting,
            format!(
                "{}: the engine settings are refused: {}",
                workload.name, e.message
            ),
        )
    })
}

fn scenario_unit(
    workload: &Workload,
    scenario: &Scenario,
    seed: u64,
    strategies: &[StrategyInfo],
    engine: &EngineAxis,
) -> Result<Vec<EpisodeRecord>, HarnessError> {
    let mut out = vec![];
    for &k in &engine.mismatch {
        let scaled = mismatched(workload, scenario, k)?;
        for &checks in &engine.checks {
            let scenario = configured(workload, &scaled, checks, engine)?;
            for s in strategies {
                out.extend(strategy_run(workload, &scenario, seed, s, engine, k)?);
            }
        }
    }
    Ok(out)
}

/// `scenario` with its true sensors' check error rates `k` times its own
/// (the scenario itself at 1).
pub(crate) fn mismatched(
    workload: &Workload,
    scenario: &Scenario,
    k: f64,
) -> Result<Scenario, HarnessError> {
    if k == super::mismatch::NO_MISMATCH {
        return Ok(scenario.clone());
    }
    let refused = |why: String| {
        HarnessError::new(
            HarnessErrorKind::BadMismatch,
            format!("{}: --mismatch {k}: {why}", workload.name),
        )
    };
    let sensors = scenario
        .sensors()
        .with_errors_scaled(k)
        .map_err(|e| refused(e.to_string()))?;
    scenario
        .with_sensors(sensors)
        .map_err(|e| refused(format!("the scaled sensors are refused: {}", e.message)))
}

/// One strategy on one configured scenario and seed at factor `k`; `None`
/// for a strategy the engine does not run.
fn strategy_run(
    workload: &Workload,
    scenario: &Scenario,
    seed: u64,
    s: &StrategyInfo,
    engine: &EngineAxis,
    k: f64,
) -> Result<Option<EpisodeRecord>, HarnessError> {
    let Some(strategy) = registry::engine_strategy(s.name) else {
        return Ok(None);
    };
    let checks = scenario.engine_settings().config.check_mode;
    let options = EpisodeOptions {
        record: engine.logs.is_some(),
        ..EpisodeOptions::fast()
    };
    let t = Instant::now();
    let report = run_episode_with(scenario, seed, &options, (strategy.make)());
    let wall_us = t.elapsed().as_secs_f64() * 1e6;
    if let Some(dir) = &engine.logs {
        let run = match k == super::mismatch::NO_MISMATCH {
            true => format!("{}-{}-{seed}", checks_name(checks), s.name),
            false => format!("{}-{}-x{k}-{seed}", checks_name(checks), s.name),
        };
        write_log(dir, workload, &run, &report)?;
    }
    let mut r = scenario_record(workload, s.name, checks, &report, wall_us);
    r.target = target_name(
        scenario
            .engine_settings()
            .config
            .target
            .unwrap_or(scenario.domain().target()),
    )
    .to_owned();
    r.settings = engine.settings();
    r.mismatch = k;
    planner_fields(&mut r, strategy.planner.as_ref());
    Ok(Some(r))
}

/// Writes an episode's log under `dir`, as `WORKLOAD/RUN.jsonl` (see
/// [`Config::logs`]).
fn write_log(
    dir: &std::path::Path,
    workload: &Workload,
    run: &str,
    report: &ferret_sim::EpisodeReport,
) -> Result<(), HarnessError> {
    // A workload named by a scenario file's path must not make folders.
    let folder: String = workload
        .name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let dir = dir.join(folder);
    let path = dir.join(format!("{run}.jsonl"));
    std::fs::create_dir_all(&dir)
        .and_then(|()| std::fs::write(&path, report.to_json_lines()))
        .map_err(|e| {
            HarnessError::new(
                HarnessErrorKind::Output,
                format!("cannot write {}: {e}", path.display()),
            )
        })
}

/// A target model's name in records.
fn target_name(t: TargetModel) -> &'static str {
    match t {
        TargetModel::Independent => "independent",
        TargetModel::Unique => "unique",
    }
}

fn planner_fields(r: &mut EpisodeRecord, planner: Option<&crate::planner::PlannerHandle>) {
    if let Some(h) = planner {
        let stats = h.stats();
        r.planner_replans = Some(stats.replans);
        r.planner_time_us = Some(stats.planning_time.as_secs_f64() * 1e6);
    }
}

fn scenario_record(
    workload: &Workload,
    strategy: &str,
    checks: CheckMode,
    report: &EpisodeReport,
    wall_us: f64,
) -> EpisodeRecord {
    let outcome = report.outcome.name();
    EpisodeRecord {
        workload: workload.name.clone(),
        kind: Kind::Scenario.as_str().to_owned(),
        seed: report.seed,
        strategy: strategy.to_owned(),
        checks: checks_name(checks).to_owned(),
        target: target_name(TargetModel::Independent).to_owned(),
        method: METHOD_ENGINE.to_owned(),
        settings: String::new(),
        mismatch: super::mismatch::NO_MISMATCH,
        success: report.success(),
        outcome: outcome.to_owned(),
        confidence: report.confidence,
        decisions: Some(report.decisions),
        observations: Some(report.observations),
        path_length: Some(report.path_length),
        total_cost: report.total_cost(),
        optimum: None,
        wall_us,
        planner_replans: None,
        planner_time_us: None,
    }
}

/// The instance of `family` for `seed` (an error for a family of no tests
/// or too many: [`Family::draw`]).
pub fn draw_instance(family: &Family, seed: u64) -> Result<crate::Instance, HarnessError> {
    family
        .draw(&mut ChaCha8Rng::seed_from_u64(seed))
        .map_err(|e| {
            HarnessError::new(
                HarnessErrorKind::OutOfRange(Setting::FamilyTests),
                e.to_string(),
            )
        })
}

fn instance_unit(
    workload: &Workload,
    family: &Family,
    seed: u64,
    strategies: &[StrategyInfo],
) -> Result<Vec<EpisodeRecord>, HarnessError> {
    let inst = draw_instance(family, seed)?;
    let solve_err = |e: crate::SolveError| {
        HarnessError::new(
            HarnessErrorKind::Solve,
            format!("{} seed {seed}: {e}", workload.name),
        )
    };
    let opt = Optimum::solve(&inst).map_err(solve_err)?.cost();
    let mut out = vec![];
    for s in strategies {
        let Some(method) = s.instance else { continue };
        let t = Instant::now();
        let (cost, planner) = if method == METHOD_BRIDGE {
            let Some(strategy) = registry::engine_strategy(s.name) else {
                continue;
            };
            let e = engine_cost_with(&inst, SolveOptions::default(), &*strategy.make);
            (e.map(|e| e.cost), strategy.planner)
        } else {
            let Some(cost) = crate::reference_cost(&inst, s.name, SolveOptions::default()) else {
                continue;
            };
            (cost, None)
        };
        let cost = cost.map_err(solve_err)?;
        let wall_us = t.elapsed().as_secs_f64() * 1e6;
        let mut r = EpisodeRecord {
            workload: workload.name.clone(),
            kind: Kind::Instance.as_str().to_owned(),
            seed,
            strategy: s.name.to_owned(),
            checks: checks_name(CheckMode::Perfect).to_owned(),
            target: target_name(TargetModel::Independent).to_owned(),
            method: method.to_owned(),
            settings: String::new(),
            mismatch: super::mismatch::NO_MISMATCH,
            success: true,
            outcome: "exact".to_owned(),
            confidence: None,
            decisions: None,
            observations: None,
            path_length: None,
            total_cost: cost,
            optimum: Some(opt),
            wall_us,
            planner_replans: None,
            planner_time_us: None,
        };
        planner_fields(&mut r, planner.as_ref());
        out.push(r);
    }
    Ok(out)
}
