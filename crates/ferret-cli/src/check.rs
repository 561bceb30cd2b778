//! `ferret check FILE...`

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Result, bail};
use ferret_lang::{Diagnostic, Severity};
use serde_json::json;

use crate::Outcome;
use crate::shown::{shown, shown_lines};

/// Arguments of `ferret check`.
#[derive(clap::Args)]
pub struct Args {
    /// Domain files to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Print machine-readable diagnostics (one JSON document) instead of text.
    #[arg(long)]
    json: bool,
}

/// The diagnostics of one source text: parse errors, else the checker's.
pub fn diagnose(src: &str) -> Vec<Diagnostic> {
    match ferret_lang::parse(src) {
        Ok(file) => ferret_lang::check(&file).1,
        Err(diagnostics) => diagnostics,
    }
}

/// Runs the command, writing the report to `out`. Every readable file is
/// reported before the files that could not be read fail the command.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Outcome> {
    let mut reports = Vec::new();
    let mut unreadable = Vec::new();
    let (mut errors, mut warnings) = (0, 0);
    for path in &args.files {
        let name = path.display().to_string();
        let src = match crate::source::read(path) {
            Ok(src) => src,
            Err(e) => {
                unreadable.push((name, format!("{e:#}")));
                continue;
            }
        };
        let diagnostics = diagnose(&src);
        errors += diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count();
        warnings += diagnostics
            .iter()
            .filter(|d| d.severity == Severity::Warning)
            .count();
        reports.push((name, src, diagnostics));
    }
    if args.json {
        let files: Vec<_> = reports
            .iter()
            .map(|(name, src, ds)| {
                let text = ferret_lang::SourceText::new(name, src);
                json!({"file": name, "diagnostics": ds.iter().map(|d| text.to_json(d)).collect::<Vec<_>>()})
            })
            .collect();
        let unreadable: Vec<_> = unreadable
            .iter()
            .map(|(name, why)| json!({"file": name, "error": why}))
            .collect();
        let doc = json!({"files": files, "errors": errors, "warnings": warnings, "unreadable": unreadable});
        writeln!(out, "{}", serde_json::to_string_pretty(&doc)?)?;
    } else {
        for (name, src, ds) in &reports {
            // The JSON above names the file as given; the text, printable.
            let name = &shown(name).into_owned();
            let text = ferret_lang::SourceText::new(name, src);
            for d in ds {
                write!(out, "{}", shown_lines(&text.render(d)))?;
            }
            if ds.is_empty() {
                writeln!(out, "{name}: ok")?;
            }
        }
        if errors + warnings > 0 {
            writeln!(
                out,
                "{errors} error(s), {warnings} warning(s) in {} file(s)",
                reports.len()
            )?;
        }
    }
    match unreadable.as_slice() {
        [] => {}
        [(_, why)] => bail!("{why}"),
        all => {
            let whys: Vec<&str> = all.iter().map(|(_, why)| why.as_str()).collect();
            bail!(
                "{} files cannot be read:\n  {}",
                all.len(),
                whys.join("\n  ")
            )
        }
    }
    Ok(if errors > 0 {
        Outcome::Rejected
    } else {
        Outcome::Clean
    })
}
