//! `ferret explain [FILE]`: what a domain declares and what the engine makes of it.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use ferret_core::{
    Decision, Engine, EngineConfig, EngineError, ObjectPercept, Percept, TieBreak, Vec2,
};
use ferret_lang::ast::{File, Item, Span};
use ferret_lang::model::{FeatureKind, Query};
use ferret_lang::{Diagnostic, DiagnosticKind, Domain, Severity};

use crate::shown::shown_lines;
use crate::{Outcome, PAPER_DOMAIN, PAPER_DOMAIN_NAME};

/// Arguments of `ferret explain`.
#[derive(clap::Args, Default)]
pub struct Args {
    /// The domain file; the bundled paper domain when left out.
    file: Option<PathBuf>,
    /// Explain only this query.
    #[arg(long)]
    query: Option<String>,
}

/// Runs the command, writing the explanation to `out`.
pub fn run(args: &Args, out: &mut impl Write) -> Result<Outcome> {
    let (name, src) = match &args.file {
        Some(path) => {
            let src = crate::source::read(path)?;
            (crate::shown::shown_path(path), src)
        }
        None => (PAPER_DOMAIN_NAME.to_owned(), PAPER_DOMAIN.to_owned()),
    };
    let diagnostics = crate::check::diagnose(&src);
    let text = ferret_lang::SourceText::new(&name, &src);
    for d in &diagnostics {
        write!(out, "{}", shown_lines(&text.render(d)))?;
    }
    if diagnostics.iter().any(|d| d.severity == Severity::Error) {
        return Ok(Outcome::Rejected);
    }
    let (Ok(file), Ok(domain)) = (ferret_lang::parse(&src), Domain::parse(&src)) else {
        bail!("{name} checked clean but could not be loaded");
    };
    if let Some(q) = &args.query
        && domain.query(q).is_none()
    {
        let known: Vec<&str> = domain.queries().iter().map(|q| q.name()).collect();
        bail!(
            "{name} has no query `{q}`; its queries: {}",
            known.join(", ")
        );
    }
    // The engine may refuse what the checker accepts: say so as a
    // diagnostic at the query, before explaining anything.
    let mut engines = Vec::new();
    let mut refused = 0;
    for query in domain.queries() {
        if args.query.as_ref().is_some_and(|q| q != query.name()) {
            continue;
        }
        match engine(&domain, query) {
            Ok(engine) => engines.push((query.name(), engine)),
            Err(e) => {
                refused += 1;
                let d = refusal(&file, query.name(), &e);
                write!(out, "{}", shown_lines(&text.render(&d)))?;
            }
        }
    }
    if refused > 0 {
        writeln!(
            out,
            "{name}: checked, but the engine refuses {refused} quer{}",
            if refused == 1 { "y" } else { "ies" }
        )?;
        return Ok(Outcome::Rejected);
    }
    writeln!(
        out,
        "{name}: checked, no errors ({} warning(s))",
        diagnostics.len()
    )?;
    describe(&file, &domain, out)?;
    let choice = ferret_core::strategy::default_choice(&domain, &EngineConfig::default());
    writeln!(
        out,
        "\nStrategy: {}, the engine's default (a run without --strategy): {}.",
        choice.name, choice.why
    )?;
    for (query, engine) in engines {
        first_step(&file, query, engine, out)?;
    }
    Ok(Outcome::Clean)
}

/// The engine `explain` runs for `query`: first-listed tie-breaks, so the
/// explanation does not depend on a seed.
fn engine(domain: &Domain, query: &Query) -> Result<Engine, EngineError> {
    let config = EngineConfig {
        tie_break: TieBreak::First,
        ..EngineConfig::default()
    };
    Engine::builder(domain.clone(), query.clone())
        .config(config)
        .try_build()
}

/// The engine's refusal of `query`, as an error at the query's name.
fn refusal(file: &File, query: &str, e: &EngineError) -> Diagnostic {
    let span = file
        .items
        .iter()
        .find_map(|i| match i {
            Item::Query(q) if q.name.text == query => Some(q.name.span),
            _ => None,
        })
        .unwrap_or(Span::new(0, 0));
    Diagnostic::error(DiagnosticKind::Invalid, span, e.to_string())
        .with_help("the checker accepts this query, but the engine cannot run it as written")
}

fn item_text(item: &Item) -> String {
    ferret_lang::print(&File {
        items: vec![item.clone()],
    })
    .trim()
    .to_owned()
}

fn describe(file: &File, domain: &Domain, out: &mut impl Write) -> Result<()> {
    writeln!(
        out,
        "\nObservation-action templates (cost = sum of the robot actions' costs):"
    )?;
    for t in domain.templates() {
        let cost: f64 = t.actions().iter().map(|a| domain.cost(a.name())).sum();
        let actions: Vec<&str> = t.actions().iter().map(|a| a.name()).collect();
        writeln!(
            out,
            "  {:<16} {} -> cost {cost}",
            t.name(),
            actions.join("; ")
        )?;
    }
    writeln!(out, "\nFeatures:")?;
    for f in domain.features() {
        match &f.kind() {
            FeatureKind::Simple(s) => {
                let template = &domain.template(s.template()).name();
                let values = if s.boolean() {
                    "boolean".to_owned()
                } else {
                    format!("{{{}}}", s.values().join(", "))
                };
                writeln!(
                    out,
                    "  {:<16} simple, {values}, checked by {template}",
                    f.name()
                )?;
            }
            FeatureKind::Complex(_) => {
                let text = file
                    .items
                    .iter()
                    .find(|i| matches!(i, Item::Feature(d) if d.name.text == f.name()))
                    .map(item_text)
                    .unwrap_or_default();
                writeln!(out, "  {:<16} complex: {text}", f.name())?;
            }
        }
    }
    Ok(())
}

/// Shows how `engine` instantiates `query` for one perceived object, and
/// the first check it would make.
fn first_step(file: &File, query: &str, mut engine: Engine, out: &mut impl Write) -> Result<()> {
    let text = file
        .items
        .iter()
        .find(|i| matches!(i, Item::Query(q) if q.name.text == query))
        .map(item_text)
        .unwrap_or_default();
    writeln!(out, "\n{text}")?;
    let class = match engine.query().class() {
        "object" => "thing".to_owned(),
        class => class.to_owned(),
    };
    engine
        .perceive([
            Percept::Robot { at: Vec2::ZERO },
            ObjectPercept::new("obj-1", class.as_str())
                .at(Vec2::new(3.0, 0.0))
                .into(),
        ])
        .context("the example object was refused")?;
    let Some(c) = engine.candidates().next() else {
        writeln!(out, "  an object of class `{class}` does not match")?;
        return Ok(());
    };
    writeln!(
        out,
        "  an object obj-1 perceived with nothing else known: P(c) = {:.4} (Eq. 1)",
        c.target_share
    )?;
    match engine.next_decision() {
        Decision::Check(check) => {
            let actions: Vec<String> = check.robot_actions.iter().map(|a| a.to_string()).collect();
            writeln!(
                out,
                "  first check: {} via {}: {}",
                check.path.join(" > "),
                check.template,
                actions.join("; ")
            )?;
        }
        Decision::Found(_) => writeln!(out, "  it matches completely: answered at once")?,
        other => writeln!(out, "  next: {other:?}")?,
    }
    Ok(())
}
