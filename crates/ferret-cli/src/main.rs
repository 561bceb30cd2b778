//! `ferret`: find an object that fits a description.
//!
//! Subcommands live in their own modules; this file parses the command line
//! and is the only place that turns outcomes into exit codes.

mod calibrate;
mod check;
mod eval;
mod explain;
mod figures;
mod help;
mod narrate;
mod run;
mod serve;
mod serve_log;
mod shown;
mod solve;
mod source;
mod values;

use std::io::Write;
use std::process::ExitCode;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};

/// The paper's domain, bundled so that `ferret` works from any directory.
pub const PAPER_DOMAIN: &str = include_str!("../../../domains/paper.fer");
/// The name the bundled domain is reported under.
pub const PAPER_DOMAIN_NAME: &str = "domains/paper.fer";

#[derive(Parser)]
#[command(
    name = "ferret",
    version,
    about = "Find an object that fits a description (Bouguerra's reactive approach, and beyond)"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand)]
enum Command {
    /// Check domain files: print diagnostics; exit 0 when clean, 1 on errors,
    /// 2 when a file cannot be read.
    Check(check::Args),
    /// Explain a domain: its templates, features, priors and queries, and how
    /// the engine instantiates each query for an example object.
    Explain(explain::Args),
    /// Run one simulated search, narrated; write its trace, chart and map.
    Run(run::Args),
    /// Solve an abstract instance exactly: the optimal expected cost, the
    /// clairvoyant lower bound, and every strategy's exact expected cost.
    Solve(solve::Args),
    /// Evaluate strategies: every strategy, with perfect and Bayes checks,
    /// on the same seeds over simulator scenarios and abstract instance
    /// families; summary, CSV, JSON, plots.
    Eval(eval::Args),
    /// Estimate the domain's sensor models from logged runs: by counting
    /// where the logs hold the truth, by expectation-maximisation where
    /// not; write them as `sensor` items or patch the domain.
    Calibrate(calibrate::Args),
    /// Serve the search as JSON-RPC 2.0, one message per line, over stdio
    /// or TCP (docs/protocol.md); SIGTERM / SIGINT stop it gracefully.
    Serve(serve::Args),
}

fn main() -> ExitCode {
    let matches = help::with_examples(Cli::command()).get_matches();
    let cli = Cli::from_arg_matches(&matches).unwrap_or_else(|e| e.exit());
    let result = match cli.command {
        Some(Command::Check(args)) => check::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Explain(args)) => explain::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Run(args)) => run::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Solve(args)) => solve::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Eval(args)) => eval::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Calibrate(args)) => calibrate::run(&args, &mut std::io::stdout().lock()),
        Some(Command::Serve(args)) => serve::run(&args),
        // The main job: the paper's first experiment, simulated.
        None => run::run(&run::Args::default(), &mut std::io::stdout().lock()),
    };
    match result {
        Ok(Outcome::Clean) => ExitCode::SUCCESS,
        Ok(Outcome::Rejected) => ExitCode::from(1),
        // The reader of our output went away (`ferret run | head`): not an
        // error of ours, and nothing left to tell anyone (as ripgrep does).
        Err(e) if broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            // Why not eprintln!: it panics when stderr is a closed pipe too.
            let text = shown::shown_lines(&format!("{e:#}"));
            let _ = writeln!(std::io::stderr(), "ferret: error: {text}");
            ExitCode::from(2)
        }
    }
}

/// Whether `e` comes from writing to a pipe whose reader has gone.
fn broken_pipe(e: &anyhow::Error) -> bool {
    e.chain().any(|c| {
        c.downcast_ref::<std::io::Error>()
            .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe)
    })
}

/// How a command ended, when it could run at all.
#[derive(Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Everything checked.
    Clean,
    /// The input has errors (already reported).
    Rejected,
}
