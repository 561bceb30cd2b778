//! `ferret eval`: the evaluation harness. Every strategy, with each kind of
//! checks, on the same seeds, over simulator scenarios and abstract
//! instance families; a summary table on stdout, CSV, JSON, per-episode
//! JSON lines and comparison plots in `--out`. `ferret eval merge` merges
//! shard files.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use anyhow::{Context, Result};
use ferret_eval::harness::{self, Config, Shard, Summary};
use ferret_sim::Exploration;

use crate::Outcome;
use crate::shown::shown_lines;

/// Arguments of `ferret eval`.
#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    command: Option<Sub>,
    /// Workloads, comma-separated [default: gas-bottles, ethanol, gen,
    /// gen-noise, gen-noise-harsh, depth2, depth3, travel]; also, when
    /// named: gen2, gen2-noise (series 2), houses, houses-noise (homes),
    /// kitchen-tea-cup, relations, relations-noise (relations between objects),
    /// relations-shared, relations-shared-noise (the same, a cup of tea or
    /// coffee: two leaves of one fact).
    #[arg(long, value_delimiter = ',')]
    workloads: Vec<String>,
    /// A scenario file, or a directory of `.toml` scenario files, each file
    /// a workload named by its path (repeatable); with no --workloads only
    /// these run.
    #[arg(long = "scenario", value_name = "PATH")]
    scenarios: Vec<PathBuf>,
    /// Episodes (seeds) per workload, 1 to 100000.
    #[arg(long, default_value_t = 200)]
    episodes: u64,
    /// The first seed: episode k has seed S + k.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Strategies, comma-separated [default: all known].
    #[arg(long, value_delimiter = ',')]
    strategies: Vec<String>,
    /// How the engine weighs a reading on simulator workloads,
    /// comma-separated: `perfect` (the paper-faithful engine) and/or
    /// `bayes` (the noise-aware engine); each runs every strategy on the
    /// same seeds. Instance workloads are exact and run once, as `perfect`
    /// [default: perfect,bayes].
    #[arg(long, value_delimiter = ',', value_parser = ["perfect", "bayes"])]
    checks: Vec<String>,
    /// The target model on simulator workloads: `independent`, `unique`
    /// (exactly one object matches), or `domain` (each scenario's, by
    /// default its domain's).
    #[arg(long, default_value = "domain", value_parser = ["independent", "unique", "domain"])]
    target: String,
    /// Run only episodes whose index % n == i, and write them to
    /// OUT/shard-i-of-n.jsonl (merge with `ferret eval merge`).
    #[arg(long, value_name = "i/n")]
    shard: Option<String>,
    /// Output directory.
    #[arg(long, default_value = "ferret-eval")]
    out: PathBuf,
    /// Tests per instance in the instance families, 1 to 16 (what
    /// `rollout` and `planner` plan).
    #[arg(long, default_value_t = harness::FAMILY_TESTS)]
    tests: usize,
    /// Worker threads, 1 to 1024 [default: all cores].
    #[arg(long)]
    threads: Option<usize>,
    /// An engine setting on top of each scenario's, KEY=VALUE with a key of
    /// a scenario file's `[engine]` table, e.g. `accept-answer=0.998`
    /// (repeatable; docs/scenarios.md).
    #[arg(long = "engine", value_name = "KEY=VALUE")]
    engine: Vec<String>,
    /// How the simulator explores a sector: `coverage` (viewpoints that see
    /// the sector's floor) or `point` (one look-around from its point, as
    /// before coverage) [default: each scenario's].
    #[arg(long, value_parser = ["coverage", "point"])]
    exploration: Option<String>,
    /// Also write every simulator episode's log (engine trace, simulator
    /// events, the labels last) to DIR/WORKLOAD/CHECKS-STRATEGY-SEED.jsonl,
    /// the runs `ferret calibrate` reads (slower: every episode is traced)
    #[arg(long, value_name = "DIR")]
    logs: Option<PathBuf>,
    /// Mismatch factors, comma-separated, each 0 to 10: every simulator
    /// episode runs at each factor on the same seed (same world, same
    /// engine), the true sensors' check error rates (marks missed and
    /// imagined, misread values, the nose's errors and undecided readings)
    /// that many times the scenario's own, while the engine believes the
    /// domain's `sensor` items; object detection is unchanged. Instance
    /// workloads ignore it [default: 1, the scenarios' own sensors].
    #[arg(long, value_name = "K,K,...", allow_hyphen_values = true)]
    mismatch: Option<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// Merge shard files into the summary of the whole sweep.
    Merge(MergeArgs),
}

/// Arguments of `ferret eval merge`.
#[derive(clap::Args)]
struct MergeArgs {
    /// Shard files (JSON lines of episode records).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "ferret-eval")]
    out: PathBuf,
}

/// Runs the command, writing the summary to `out`.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Outcome> {
    if let Some(Sub::Merge(m)) = &args.command {
        return merge(m, out);
    }
    // Names, ranges and the shard first, so that a bad option fails before
    // any work, as bad input (exit 1).
    let config = match config_of(args) {
        Ok(config) => config,
        Err(e) if e.kind().is_bad_input() => {
            // Not eprintln!: it panics when stderr is a closed pipe.
            let _ = writeln!(
                std::io::stderr(),
                "ferret: error: {}",
                shown_lines(&e.to_string())
            );
            return Ok(Outcome::Rejected);
        }
        Err(e) => return Err(e.into()),
    };

    let t = Instant::now();
    let records = harness::run(&config)?;
    let wall = t.elapsed();
    let summary = Summary::from_records(&records);
    write!(out, "{}", summary.to_table())?;
    let threads = config.threads.unwrap_or_else(rayon_threads);
    writeln!(
        out,
        "{} episode records in {:.2} s on {threads} threads",
        records.len(),
        wall.as_secs_f64()
    )?;
    if let Some(s) = config.shard {
        let path = args.out.join(harness::shard_file_name(s.index, s.count));
        harness::write_records(&path, &records)?;
        writeln!(
            out,
            "shard {}/{}: wrote {} (merge with `ferret eval merge`)",
            s.index,
            s.count,
            path.display()
        )?;
    } else {
        report_written(&args.out, &records, &summary, out)?;
    }
    Ok(Outcome::Clean)
}

/// The sweep the arguments describe, checked.
fn config_of(args: &Args) -> Result<Config, harness::HarnessError> {
    let mut config = Config {
        episodes: args.episodes,
        seed: args.seed,
        progress: !args.quiet,
        family_tests: args.tests,
        threads: args.threads,
        ..Config::default()
    };
    if !args.workloads.is_empty() || !args.scenarios.is_empty() {
        config.workloads = args.workloads.clone();
    }
    config.scenarios = args.scenarios.clone();
    if !args.strategies.is_empty() {
        config.strategies = args.strategies.clone();
    }
    if !args.checks.is_empty() {
        config.checks = args
            .checks
            .iter()
            .map(|c| harness::parse_checks(c))
            .collect::<Result<_, _>>()?;
    }
    config.target = harness::parse_target(&args.target)?;
    config.shard = args.shard.as_deref().map(str::parse::<Shard>).transpose()?;
    config.engine = harness::engine_assignments(&args.engine)?;
    if let Some(list) = &args.mismatch {
        config.mismatch = harness::parse_mismatch(list)?;
    }
    config.exploration = args.exploration.as_deref().map(|m| match m {
        "point" => Exploration::Point,
        _ => Exploration::Coverage,
    });
    config.logs = args.logs.clone();
    config.check()?;
    Ok(config)
}

fn merge(args: &MergeArgs, out: &mut impl Write) -> Result<Outcome> {
    let records = harness::read_shards(&args.files)?;
    let summary = Summary::from_records(&records);
    write!(out, "{}", summary.to_table())?;
    writeln!(
        out,
        "{} episode records from {} files",
        records.len(),
        args.files.len()
    )?;
    report_written(&args.out, &records, &summary, out)?;
    Ok(Outcome::Clean)
}

fn report_written(
    dir: &std::path::Path,
    records: &[harness::EpisodeRecord],
    summary: &Summary,
    out: &mut impl Write,
) -> Result<()> {
    let written = harness::write_outputs(dir, records, summary)
        .with_context(|| format!("cannot write the results to {}", dir.display()))?;
    let names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name().map(|n| n.to_string_lossy().into_owned()))
        .collect();
    writeln!(out, "wrote {}: {}", dir.display(), names.join(", "))?;
    Ok(())
}

fn rayon_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}
