//! `ferret run [SCENARIO] [--seed N] [--out DIR] [--strategy NAME]
//! [--checks perfect|bayes] [--target independent|unique]`: one simulated
//! search, narrated, with its trace, chart and map written to a directory
//! (and, with `--mcap FILE`, a session log in MCAP: docs/logs.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferret_core::Strategy;
use ferret_sim::{EpisodeOptions, EpisodeReport, Exploration, Outcome, Scenario};

use crate::Outcome as Exit;
use crate::figures::{map_view, probability_chart};
use crate::narrate::narrate;
use crate::shown::shown;

/// The scenario `ferret run` runs when none is named.
pub const DEFAULT_SCENARIO: &str = "gas-bottles";
/// The seed it uses when none is given; with it the demo unfolds as the
/// paper's Figure 3 run (gb-2 is picked at the first tie).
pub const DEFAULT_SEED: u64 = 2;

/// Arguments of `ferret run`.
#[derive(clap::Args)]
pub struct Args {
    /// A built-in scenario (`gas-bottles`, `ethanol`), a generated one
    /// (`gen:SEED`, `gen-noise:SEED`, `gen-noise-harsh:SEED`, `gen2:SEED`,
    /// `gen2-noise:SEED`, `houses:SEED`, `houses-noise:SEED`: the
    /// evaluation's episode of that seed, unless --seed is given), or a
    /// scenario TOML file.
    #[arg(default_value = DEFAULT_SCENARIO)]
    scenario: String,
    /// The seed of the engine's tie-breaks and of the simulated sensors'
    /// noise [default: a generated scenario's seed, as `ferret eval` runs
    /// it; otherwise 2].
    #[arg(long, allow_negative_numbers = true, value_parser = crate::values::seed)]
    seed: Option<u64>,
    /// Where to write trace.jsonl, chart.svg/png and map.svg/png.
    #[arg(long, default_value = "ferret-out")]
    out: PathBuf,
    /// The selection criterion: `paper` (the paper's probability criterion),
    /// `ratio` (recommended when costs are known), `lookahead` (`ratio`
    /// looking two checks ahead with travel, optimal over the last 10
    /// leaves), `blackwell` (for the
    /// noise-aware engine with a unique target), `paper-ordered`,
    /// `nearest`, `utility`, `infogain`, `rollout` or `planner`.
    /// [default: the engine's for the scenario: the best measured one, or
    /// `paper` where the scenario keeps the paper's rule; the narration
    /// says which and why].
    #[arg(long)]
    strategy: Option<String>,
    /// How the engine weighs a reading: `perfect` (the paper-faithful
    /// engine: every reading is the truth) or `bayes` (the noise-aware
    /// engine: a posterior per feature from the domain's sensor models)
    /// [default: the scenario's `checks`].
    #[arg(long, value_parser = ["perfect", "bayes"])]
    checks: Option<String>,
    /// The target model: `independent` (any number of candidates may
    /// match, the paper's) or `unique` (exactly one object matches)
    /// [default: the scenario's `target`, else the domain's].
    #[arg(long, value_parser = ["independent", "unique"])]
    target: Option<String>,
    /// An engine setting on top of the scenario's, KEY=VALUE with a key of
    /// a scenario file's `[engine]` table, e.g. `accept-answer=0.998`
    /// (repeatable; as `ferret eval --engine`).
    #[arg(long = "engine", value_name = "KEY=VALUE")]
    engine: Vec<String>,
    /// How the simulator explores a sector: `coverage` or `point` (one
    /// look-around from its point) [default: the scenario's].
    #[arg(long, value_parser = ["coverage", "point"])]
    exploration: Option<String>,
    /// Print only the summary, not the narration.
    #[arg(long)]
    quiet: bool,
    /// Also write the episode as an MCAP session log to FILE (created or
    /// replaced): map, objects, path, candidates' P, decisions and the
    /// engine's records, for Foxglove (docs/logs.md).
    #[arg(long, value_name = "FILE")]
    mcap: Option<PathBuf>,
}

impl Default for Args {
    fn default() -> Args {
        Args {
            scenario: DEFAULT_SCENARIO.to_owned(),
            seed: None,
            out: PathBuf::from("ferret-out"),
            strategy: None,
            checks: None,
            target: None,
            engine: Vec::new(),
            exploration: None,
            quiet: false,
            mcap: None,
        }
    }
}

/// The strategy called `name`: any the evaluation harness knows that runs
/// in the engine (paper, paper-ordered, nearest, ratio, lookahead, utility,
/// infogain, blackwell, rollout, planner).
pub fn strategy(name: &str) -> Result<Box<dyn Strategy>> {
    match ferret_eval::harness::engine_strategy(name) {
        Some(s) => Ok((s.make)()),
        None => {
            let known = ferret_eval::harness::engine_strategy_names();
            bail!("unknown strategy `{name}`; known: {}", known.join(", "))
        }
    }
}

/// A built-in scenario by name, a generated one (`gen-noise:7`: the
/// evaluation workload `gen-noise`'s scenario of seed 7), or a scenario file.
pub fn scenario(name: &str) -> Result<Scenario> {
    Ok(ferret_eval::harness::named_scenario(name)?)
}

/// The episode's seed: `--seed`, else a generated scenario's own seed (so
/// that `ferret run gen-noise:15` is episode 15 of `ferret eval`), else
/// [`DEFAULT_SEED`].
fn episode_seed(args: &Args) -> u64 {
    let generated = ferret_eval::harness::generated_seed(&args.scenario);
    args.seed.or(generated).unwrap_or(DEFAULT_SEED)
}

/// `scenario` with the engine settings `--engine`, `--checks` and
/// `--target` override, and the exploration mode `--exploration` names.
fn configured(scenario: Scenario, args: &Args) -> Result<Scenario> {
    let scenario = match args.exploration.as_deref() {
        Some("point") => scenario.with_exploration(Exploration::Point),
        Some(_) => scenario.with_exploration(Exploration::Coverage),
        None => scenario,
    };
    if args.checks.is_none() && args.target.is_none() && args.engine.is_empty() {
        return Ok(scenario);
    }
    let mut settings = scenario.engine_settings().clone();
    if !args.engine.is_empty() {
        let lines = ferret_eval::harness::engine_assignments(&args.engine)?;
        settings = ferret_sim::override_engine(&settings, &lines, "--engine")
            .map_err(|e| anyhow::anyhow!("--engine: {}", e.message))?;
    }
    if let Some(c) = &args.checks {
        settings.config.check_mode = ferret_eval::harness::parse_checks(c)?;
    }
    if let Some(t) = &args.target {
        settings.config.target = ferret_eval::harness::parse_target(t)?;
    }
    scenario
        .with_engine(settings)
        .map_err(|e| anyhow::anyhow!("the engine settings are refused: {}", e.message))
}

/// Runs the command, narrating to `out`.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Exit> {
    let scenario = configured(scenario(&args.scenario)?, args)?;
    let (name, why) = chosen(&scenario, args);
    let strategy = strategy(&name)?;
    let report = ferret_sim::run_episode_with(
        &scenario,
        episode_seed(args),
        &EpisodeOptions::default(),
        strategy,
    );

    match scenario.description() {
        "" => writeln!(out, "{}", shown(scenario.name()))?,
        d => writeln!(out, "{}: {}", shown(scenario.name()), shown(d))?,
    }
    writeln!(out, "query: {}", query_text(&scenario))?;
    writeln!(out, "engine: {}", engine_text(&scenario, &name))?;
    if let Some(why) = why {
        writeln!(out, "strategy: {name}, the default: {why}")?;
    }
    if !args.quiet {
        write!(out, "\n{}", narrate(&report.events))?;
    }
    summary(&scenario, &report, out)?;
    write_outputs(&scenario, &report, &args.out)?;
    writeln!(
        out,
        "wrote {}/{{trace.jsonl, chart.svg, chart.png, map.svg, map.png}}",
        crate::shown::shown_path(&args.out)
    )?;
    if let Some(path) = &args.mcap {
        write_mcap(path, &scenario, &report, args)?;
        writeln!(out, "wrote {}", crate::shown::shown_path(path))?;
    }
    Ok(Exit::Clean)
}

/// The strategy the run uses: `--strategy`, else the engine's default for
/// the scenario's settings, with why.
fn chosen(scenario: &Scenario, args: &Args) -> (String, Option<String>) {
    match &args.strategy {
        Some(name) => (name.clone(), None),
        None => {
            let config = &scenario.engine_settings().config;
            let choice = ferret_core::strategy::default_choice(scenario.domain(), config);
            (choice.name.to_owned(), Some(choice.why))
        }
    }
}

/// The engine's settings in a line: strategy, checks, target model.
fn engine_text(scenario: &Scenario, strategy: &str) -> String {
    let e = &scenario.engine_settings().config;
    let checks = match e.check_mode {
        ferret_core::CheckMode::Perfect => "perfect checks (the paper's)".to_owned(),
        ferret_core::CheckMode::Bayes => format!(
            "Bayes checks (accept at P >= {}, reject at P <= {})",
            e.accept, e.reject
        ),
    };
    let target = match e.target.unwrap_or(scenario.domain().target()) {
        ferret_lang::model::TargetModel::Independent => "independent candidates",
        ferret_lang::model::TargetModel::Unique => "a unique target",
    };
    format!("{strategy} strategy, {checks}, {target}")
}

fn query_text(scenario: &Scenario) -> String {
    let q = scenario.query();
    format!(
        "{} ({})",
        shown(q.name()),
        shown(scenario.domain().name().unwrap_or("domain"))
    )
}

fn summary(scenario: &Scenario, report: &EpisodeReport, out: &mut impl Write) -> Result<()> {
    let verdict = match &report.outcome {
        Outcome::Found {
            object,
            correct: true,
        } => format!("found {}, which is right", shown(object)),
        Outcome::Found {
            object,
            correct: false,
        } => {
            format!(
                "answered {}, which is WRONG (the answer: {})",
                shown(object),
                shown(&scenario.answers().join(", "))
            )
        }
        Outcome::Accepted {
            object,
            correct: true,
        } => format!("accepted {object} unverified, which is right"),
        Outcome::Accepted {
            object,
            correct: false,
        } => format!(
            "accepted {object} unverified, which is WRONG (the answer: {})",
            scenario.answers().join(", ")
        ),
        Outcome::Failed(f) => format!("failed ({:?})", f.kind),
        Outcome::DecisionLimit => "stopped at the decision limit".to_owned(),
        Outcome::Refused(m) => format!("stopped: the engine refused a report: {}", shown(m)),
    };
    writeln!(
        out,
        "\nResult: {verdict}. {} observations, {} explorations, {:.1} m driven, cost {:.1} s.",
        report.observations,
        report.explorations,
        report.path_length,
        report.total_cost()
    )?;
    Ok(())
}

/// The episode as an MCAP session log at `path`, with the run's settings as
/// its metadata.
fn write_mcap(path: &Path, scenario: &Scenario, report: &EpisodeReport, args: &Args) -> Result<()> {
    let metadata = [
        ("scenario", args.scenario.clone()),
        ("scenario-name", scenario.name().to_owned()),
        ("seed", report.seed.to_string()),
        ("strategy", chosen(scenario, args).0),
        ("query", scenario.query().name().to_owned()),
        ("outcome", report.outcome.name().to_owned()),
        ("log-time", "decision step k at k seconds".to_owned()),
    ]
    .into_iter()
    .map(|(k, v)| (k.to_owned(), v))
    .collect();
    // The file named as every other path ferret prints (invisible
    // characters escaped), then why.
    let named = |e: ferret_mcap::LogError| {
        anyhow::anyhow!("{}: {}", crate::shown::shown_path(path), e.message)
    };
    let mut log = ferret_mcap::SessionLog::create(path, metadata).map_err(named)?;
    ferret_mcap::record_episode(&mut log, scenario, report).map_err(named)?;
    log.finish().map_err(named)?;
    Ok(())
}

fn write_outputs(scenario: &Scenario, report: &EpisodeReport, dir: &Path) -> Result<()> {
    let printable = crate::shown::shown_path;
    std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", printable(dir)))?;
    let write = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).with_context(|| format!("cannot write {}", printable(&path)))
    };
    write("trace.jsonl", report.to_json_lines().as_bytes())?;
    let chart = probability_chart(scenario, report);
    write(
        "chart.svg",
        chart.svg().context("drawing the chart")?.as_bytes(),
    )?;
    write(
        "chart.png",
        &chart.png(900, 560).context("drawing the chart")?,
    )?;
    let map = map_view(scenario, report);
    write("map.svg", map.svg().context("drawing the map")?.as_bytes())?;
    write("map.png", &map.png(900, 700).context("drawing the map")?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `ferret run` tells an answer accepted unverified apart from one found.
    #[test]
    fn the_result_line_says_accepted_apart_from_found() {
        let s = ferret_sim::builtin(DEFAULT_SCENARIO).expect("embedded");
        let mut report = ferret_sim::run_episode(&s, DEFAULT_SEED, &EpisodeOptions::fast());
        let cases = [
            (
                Outcome::Found {
                    object: "gb-3".into(),
                    correct: true,
                },
                "Result: found gb-3, which is right.",
            ),
            (
                Outcome::Accepted {
                    object: "gb-3".into(),
                    correct: true,
                },
                "Result: accepted gb-3 unverified, which is right.",
            ),
            (
                Outcome::Accepted {
                    object: "gb-1".into(),
                    correct: false,
                },
                "Result: accepted gb-1 unverified, which is WRONG (the answer: gb-3).",
            ),
        ];
        for (outcome, line) in cases {
            report.outcome = outcome;
            let mut out = Vec::new();
            summary(&s, &report, &mut out).expect("writes");
            let text = String::from_utf8(out).expect("UTF-8");
            assert!(text.contains(line), "{text}");
        }
    }
}
