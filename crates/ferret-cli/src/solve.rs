//! `ferret solve INSTANCE [--json]`: exact expected costs of an abstract instance.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use ferret_eval::Instance;

use crate::Outcome;

/// Arguments of `ferret solve`.
#[derive(clap::Args)]
pub struct Args {
    /// The instance, a JSON file (docs/instances.md).
    instance: PathBuf,
    /// Print `{"opt": ..., "lower_bound": ..., "strategies": {...}}`.
    #[arg(long)]
    json: bool,
}

/// Runs the command, writing the report to `out`.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Outcome> {
    let name = args.instance.display().to_string();
    let instance = Instance::from_file(&args.instance)
        .with_context(|| format!("{name} is not a valid instance"))?;
    let report = ferret_eval::solve(&instance).with_context(|| format!("cannot solve {name}"))?;
    if args.json {
        writeln!(out, "{}", report.to_json())?;
        return Ok(Outcome::Clean);
    }
    writeln!(
        out,
        "{name}: {} tests, {} candidates ({} states explored)",
        instance.tests().len(),
        instance.candidates().len(),
        report.states
    )?;
    writeln!(out, "  {:<14} {:>12} {:>10}", "", "E[cost]", "/ optimum")?;
    writeln!(
        out,
        "  {:<14} {:>12.6} {:>10}",
        "optimum", report.opt, "1.0000"
    )?;
    writeln!(
        out,
        "  {:<14} {:>12.6} {:>10.4}",
        "lower bound",
        report.lower_bound,
        ratio(report.lower_bound, report.opt)
    )?;
    for (strategy, cost) in &report.strategies {
        writeln!(
            out,
            "  {strategy:<14} {cost:>12.6} {:>10.4}",
            ratio(*cost, report.opt)
        )?;
    }
    Ok(Outcome::Clean)
}

fn ratio(a: f64, b: f64) -> f64 {
    if b > 0.0 { a / b } else { 1.0 }
}
