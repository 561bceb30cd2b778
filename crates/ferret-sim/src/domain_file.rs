//! The domain a scenario runs in: read from the file it names, inlined in
//! the scenario, or the bundled paper domain; checked, and refused when a
//! template names a robot primitive the simulator lacks or calls one wrongly.

use std::path::Path;

use ferret_lang::Domain;
use ferret_lang::ast::{Item, Term};
use toml::Spanned;

use crate::error::{ScenarioError, ScenarioErrorKind as Kind};
use crate::primitives::{ArgView, PRIMITIVES};
use crate::source::{Source, read_text};

/// The bundled paper domain, used when a scenario names none.
pub const PAPER_DOMAIN: &str = include_str!("../../../domains/paper.fer");

/// The domain a scenario names: a file (`domain`, relative to the scenario
/// file's directory), inline text (`domain-source`), or the bundled paper
/// domain when it names none.
pub(crate) fn load_domain(
    src: &Source<'_>,
    domain: &Option<Spanned<String>>,
    domain_source: &Option<Spanned<String>>,
) -> Result<Domain, ScenarioError> {
    match (domain, domain_source) {
        (Some(_), Some(s)) => Err(src.err(
            Some(s.span()),
            Kind::Toml,
            "give either `domain` (a path) or `domain-source` (the text), not both",
        )),
        (Some(path), None) => {
            let base = Path::new(src.file).parent().unwrap_or(Path::new(""));
            let full = base.join(path.get_ref());
            let name = full.display().to_string();
            let text = read_text(&full, &name, "domain").map_err(|e| match e.kind {
                Kind::Io => src.err(Some(path.span()), Kind::Domain, e.message),
                _ => e,
            })?;
            check_domain(
                &Source {
                    file: &name,
                    text: &text,
                },
                0,
            )
        }
        (None, Some(s)) => {
            let offset = src.content_line(&s.span()) - 1;
            check_domain(
                &Source {
                    file: src.file,
                    text: s.get_ref(),
                },
                offset,
            )
        }
        (None, None) => check_domain(
            &Source {
                file: "domains/paper.fer",
                text: PAPER_DOMAIN,
            },
            0,
        ),
    }
}

/// Checks domain text; `offset` lines are added (for text inlined in the
/// scenario file). Refuses templates naming unknown primitives or calling
/// one with arguments it does not accept.
fn check_domain(src: &Source<'_>, offset: usize) -> Result<Domain, ScenarioError> {
    let at = |start: usize, kind, message: String| ScenarioError {
        file: src.file.to_owned(),
        line: src.line(start) + offset,
        kind,
        message,
    };
    let domain = Domain::parse(src.text).map_err(|diags| {
        match diags.iter().find(|d| d.is_error()).or(diags.first()) {
            Some(d) => at(
                d.span.start,
                Kind::Domain,
                format!("the domain does not check: {}", d.message),
            ),
            None => at(0, Kind::Domain, "the domain does not check".into()),
        }
    })?;
    if let Ok(ast) = ferret_lang::parse(src.text) {
        for item in &ast.items {
            let Item::Template(t) = item else { continue };
            let params: Vec<(&str, &str)> = t
                .params
                .iter()
                .map(|p| (p.var.name.as_str(), p.ty.text.as_str()))
                .collect();
            for a in &t.actions {
                if !PRIMITIVES.contains(&a.name.text.as_str()) {
                    let message = crate::primitives::primitive_message(&t.name.text, &a.name.text);
                    return Err(at(a.span.start, Kind::UnknownPrimitive, message));
                }
                let args: Vec<ArgView> = a
                    .args
                    .iter()
                    .map(|t| match t {
                        Term::Var(v) => ArgView::Var(v.name.clone()),
                        Term::Symbol(s) => ArgView::Constant(s.text.clone()),
                        Term::Number(x) => ArgView::Constant(x.value.to_string()),
                    })
                    .collect();
                if let Some(message) =
                    crate::primitives::arguments_message(&t.name.text, &params, &a.name.text, &args)
                {
                    return Err(at(a.span.start, Kind::PrimitiveArguments, message));
                }
            }
        }
    }
    Ok(domain)
}
