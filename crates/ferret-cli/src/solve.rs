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
    /// Print `{"opt": ..., "lower_bound": ..., "default": NAME, "strategies": {...}}`.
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
        let default = if *strategy == report.default {
            "  (the default)"
        } else {
            ""
        };
        writeln!(
            out,
            "  {strategy:<14} {cost:>12.6} {:>10.4}{default}",
            ratio(*cost, report.opt)
        )?;
    }
    Ok(Outcome::Clean)
}

/// `a / b`, with 0 / 0 = 1 (a free search costs what the optimum costs);
/// a positive cost against a free optimum is infinitely worse.
fn ratio(a: f64, b: f64) -> f64 {
    match (a > 0.0, b > 0.0) {
        (_, true) => a / b,
        (false, false) => 1.0,
        (true, false) => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::ratio;

    #[test]
    fn a_cost_against_a_free_optimum_is_infinitely_worse() {
        for (a, b, want) in [
            (3.0, 2.0, 1.5),
            (0.0, 0.0, 1.0),
            (2.0, 0.0, f64::INFINITY),
            (0.0, 4.0, 0.0),
        ] {
            assert_eq!(ratio(a, b), want, "{a} / {b}");
        }
    }
}
