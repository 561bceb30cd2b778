//! `ferret calibrate LOG... [--domain FILE]`: the domain's sensor models
//! estimated from logged runs (docs/calibrate.md).

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferret_calibrate::{Calibration, EmOptions, Episode, Holders, MAX_LOG_BYTES, Method};
use ferret_lang::Domain;

use crate::shown::shown_path;
use crate::{Outcome, PAPER_DOMAIN, PAPER_DOMAIN_NAME};

/// Arguments of `ferret calibrate`.
#[derive(clap::Args)]
pub struct Args {
    /// Logs: trace files (`trace.jsonl` of `ferret run`, a served session's
    /// records, `ferret eval --logs`), or directories of `.jsonl` files
    /// (read recursively, in name order). Each file is one run, or several
    /// separated by the simulator's `start` records.
    #[arg(required = true)]
    logs: Vec<PathBuf>,
    /// The domain the runs were made with [default: the bundled paper domain].
    #[arg(long)]
    domain: Option<PathBuf>,
    /// Estimate without labels (expectation-maximisation), even where the
    /// logs hold `truth` records [default: labelled when the logs hold
    /// labels, else unlabelled].
    #[arg(long)]
    unlabelled: bool,
    /// Bootstrap resamples for the intervals of an unlabelled calibration.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(0..=10_000))]
    bootstrap: u32,
    /// The seed of the bootstrap.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Unlabelled: a boolean feature at most one object per world holds
    /// (`observed-mark` where each world has one marked object), or a
    /// value at most one object has (`smell=ethanol`), fitted per run
    /// rather than fact by fact (docs/calibrate.md). Repeat it for
    /// several features. [default: chosen from the logs, feature by
    /// feature]
    #[arg(long, value_name = "FEATURE[=VALUE]", conflicts_with = "independent")]
    unique: Vec<String>,
    /// Unlabelled: fit every fact on its own (the model of Dawid and
    /// Skene), none per run; the choice calibrate made before it chose.
    #[arg(long)]
    independent: bool,
    /// Write the calibrated `sensor` items to FILE (created or replaced).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Write the domain with its `sensor` items replaced by the calibrated
    /// ones to FILE (created or replaced; checked before it is written).
    #[arg(long, value_name = "FILE")]
    patch: Option<PathBuf>,
    /// Print the calibration as JSON instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs the command, writing the report to `out`.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Outcome> {
    let (name, src) = match &args.domain {
        Some(path) => (shown_path(path), crate::source::read(path)?),
        None => (PAPER_DOMAIN_NAME.to_owned(), PAPER_DOMAIN.to_owned()),
    };
    let domain = Domain::parse(&src)
        .map_err(|_| anyhow::anyhow!("{name} has errors: run `ferret check {name}`"))?;
    let mut files = Vec::new();
    for path in &args.logs {
        collect(path, &mut files)?;
    }
    if files.is_empty() {
        bail!("no `.jsonl` log in {}", list(&args.logs));
    }
    let mut episodes: Vec<Episode> = Vec::new();
    for f in &files {
        let shown = shown_path(f);
        let text = ferret_lang::read_bounded(f, MAX_LOG_BYTES, "MAX_LOG_BYTES")
            .map_err(|e| anyhow::anyhow!("cannot read {shown}: {e}"))?;
        episodes.extend(ferret_calibrate::episodes(&shown, &text)?);
    }
    let labelled = !args.unlabelled && episodes.iter().any(|e| !e.truths.is_empty());
    if labelled && (!args.unique.is_empty() || args.independent) {
        bail!(
            "--{} chooses how an unlabelled calibration models the truths it cannot see; these logs hold labels, so they are counted: add --unlabelled to use it",
            if args.independent {
                "independent"
            } else {
                "unique"
            }
        );
    }
    let method = if labelled {
        Method::Labelled
    } else {
        Method::Unlabelled(EmOptions {
            bootstrap: args.bootstrap as usize,
            seed: args.seed,
            holders: if args.unique.is_empty() && !args.independent {
                Holders::Chosen
            } else {
                Holders::Given(args.unique.clone())
            },
            ..EmOptions::default()
        })
    };
    let c = Calibration::new(&domain, &episodes, method)
        .with_context(|| format!("cannot calibrate {name} from {} logs", files.len()))?;
    if let Some(path) = &args.out {
        write(path, &c.fragment(&domain))?;
    }
    if let Some(path) = &args.patch {
        let patched = c
            .patch(&domain, &src)
            .with_context(|| format!("cannot patch {name}"))?;
        write(path, &patched)?;
    }
    if args.json {
        writeln!(out, "{}", serde_json::to_string(&c)?)?;
    } else {
        write!(out, "{name}: {}", c.report())?;
        for path in [&args.out, &args.patch].into_iter().flatten() {
            writeln!(out, "wrote {}", shown_path(path))?;
        }
    }
    Ok(Outcome::Clean)
}

/// `path`, or the `.jsonl` files under it, in name order; a directory
/// reached twice (through a link) is read once, so a link loop ends.
fn collect(path: &Path, into: &mut Vec<PathBuf>) -> Result<()> {
    collect_once(path, into, &mut std::collections::BTreeSet::new())
}

fn collect_once(
    path: &Path,
    into: &mut Vec<PathBuf>,
    seen: &mut std::collections::BTreeSet<PathBuf>,
) -> Result<()> {
    let meta =
        std::fs::metadata(path).with_context(|| format!("cannot read {}", shown_path(path)))?;
    if !meta.is_dir() {
        into.push(path.to_owned());
        return Ok(());
    }
    let real =
        std::fs::canonicalize(path).with_context(|| format!("cannot read {}", shown_path(path)))?;
    if !seen.insert(real) {
        return Ok(());
    }
    let mut entries: Vec<PathBuf> = std::fs::read_dir(path)
        .with_context(|| format!("cannot list {}", shown_path(path)))?
        .map(|e| e.map(|e| e.path()))
        .collect::<std::io::Result<_>>()
        .with_context(|| format!("cannot list {}", shown_path(path)))?;
    entries.sort();
    for e in entries {
        if e.is_dir() {
            collect_once(&e, into, seen)?;
        } else if e.extension().is_some_and(|x| x == "jsonl") {
            into.push(e);
        }
    }
    Ok(())
}

fn write(path: &Path, text: &str) -> Result<()> {
    std::fs::write(path, text).with_context(|| format!("cannot write {}", shown_path(path)))
}

fn list(paths: &[PathBuf]) -> String {
    let shown: Vec<String> = paths.iter().map(|p| shown_path(p)).collect();
    shown.join(", ")
}
