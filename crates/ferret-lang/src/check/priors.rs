//! Checking `prior` items and filling each simple feature's priors.

use std::collections::HashMap;

use super::expr::unbound;
use super::sig::Sig;
use super::util::{count, list, suggest};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model::{FeatureId, GivenPrior, TRUE, ValuePrior};

use super::prior_entry::{Body, Entry, simple_values};
use super::prior_fill::fill;

pub(super) fn check_p(n: &ast::Number, diags: &mut Vec<Diagnostic>) -> bool {
    if (0.0..=1.0).contains(&n.value) {
        true
    } else {
        diags.push(
            Diagnostic::error(
                K::ProbabilityOutOfRange,
                n.span,
                format!("probability {} is outside [0, 1]", n.value),
            )
            .with_help("a probability is a number from 0 to 1, such as 0.25"),
        );
        false
    }
}

pub(super) fn unknown_feature(name: &ast::Name, sigs: &[Sig]) -> Diagnostic {
    let mut d = Diagnostic::error(
        K::UnknownFeature,
        name.span,
        format!("unknown feature `{}`", name.text),
    );
    if let Some(help) = suggest(&name.text, sigs.iter().map(|s| s.name.as_str()), "feature") {
        d = d.with_help(help);
    }
    d
}

pub(super) fn with_decl(d: Diagnostic, sig: &Sig) -> Diagnostic {
    match sig.decl {
        Some(span) => d.with_label(span, "declared here"),
        None => d,
    }
}

/// Checks every prior and returns, for each feature, its filled priors
/// (`Some` for each simple feature whose priors have no error).
pub(super) fn resolve(
    decls: &[&ast::PriorDecl],
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    diags: &mut Vec<Diagnostic>,
) -> Vec<Option<Vec<ValuePrior>>> {
    // Why maps and groups here: scans of the entries for each entry (or for
    // each feature) are quadratic in the size of the file.
    let mut entries: Vec<Entry> = Vec::new();
    let mut first_of: HashMap<(usize, usize), usize> = HashMap::new();
    let mut failed = vec![false; sigs.len()];
    let value_index: Vec<HashMap<&str, usize>> = sigs
        .iter()
        .map(|sig| match simple_values(sig) {
            Some((values, _)) => values
                .iter()
                .enumerate()
                .map(|(i, v)| (v.as_str(), i))
                .collect(),
            None => HashMap::new(),
        })
        .collect();
    for decl in decls {
        if let Some(e) = entry(decl, sigs, by_name, &value_index, diags) {
            if e.body.is_none() {
                failed[e.feature] = true;
            }
            let first = first_of.get(&(e.feature, e.value)).map(|&i| &entries[i]);
            if let Some(first) = first {
                failed[e.feature] = true;
                let sig = &sigs[e.feature];
                let (values, boolean) = simple_values(sig).unwrap_or((&[], false));
                let what = if boolean {
                    format!("duplicate prior for `{}`", sig.name)
                } else {
                    format!(
                        "duplicate prior for `{}` = `{}`",
                        sig.name,
                        values.get(e.value).map(String::as_str).unwrap_or("?")
                    )
                };
                let mut d = Diagnostic::error(K::Duplicate, decl.feature.span, what)
                    .with_label(first.decl.feature.span, "first declared here");
                if boolean {
                    d = d.with_help(format!(
                        "`{}` is boolean: one prior gives P(true), and P(false) is its complement",
                        sig.name
                    ));
                }
                diags.push(d);
            } else {
                first_of.insert((e.feature, e.value), entries.len());
                entries.push(e);
            }
        } else if let Some(&fid) = by_name.get(&decl.feature.text) {
            failed[fid] = true;
        }
    }

    // The conditioning feature's own priors must be unconditional.
    let mut conditional: HashMap<usize, &Entry> = HashMap::new();
    for e in &entries {
        if matches!(e.body, Some(Body::Given(_))) {
            conditional.entry(e.feature).or_insert(e);
        }
    }
    for e in &entries {
        let (Some(Body::Given(g)), ast::PriorBody::Given { on, .. }) = (&e.body, &e.decl.body)
        else {
            continue;
        };
        let on_id = g.on.0 as usize;
        if let Some(cond) = conditional.get(&on_id) {
            failed[e.feature] = true;
            diags.push(
                Diagnostic::error(
                    K::Invalid,
                    on.span,
                    format!(
                        "conditioning feature `{}` must be a simple feature with unconditional priors, but its prior is conditional",
                        on.text
                    ),
                )
                .with_label(cond.decl.span, "conditional prior declared here")
                .with_help("condition on a feature whose priors are plain numbers"),
            );
        }
    }

    let mut by_feature: Vec<Vec<&Entry>> = vec![Vec::new(); sigs.len()];
    for e in &entries {
        by_feature[e.feature].push(e);
    }
    let mut out = Vec::with_capacity(sigs.len());
    for (fid, sig) in sigs.iter().enumerate() {
        let Some((values, boolean)) = simple_values(sig) else {
            out.push(None);
            continue;
        };
        if failed[fid] {
            out.push(None);
            continue;
        }
        out.push(fill(sigs, sig, values, boolean, &by_feature[fid], diags));
    }
    out
}

/// Checks one prior item; `None` when it cannot even be attached to a value.
fn entry<'a>(
    decl: &'a ast::PriorDecl,
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    value_index: &[HashMap<&str, usize>],
    diags: &mut Vec<Diagnostic>,
) -> Option<Entry<'a>> {
    // The right-hand side is checked in any case, so that every error shows.
    let Some(&fid) = by_name.get(&decl.feature.text) else {
        diags.push(unknown_feature(&decl.feature, sigs));
        check_body(decl, sigs, by_name, diags);
        return None;
    };
    let sig = &sigs[fid];
    let Some((values, boolean)) = simple_values(sig) else {
        diags.push(with_decl(
            Diagnostic::error(
                K::Invalid,
                decl.feature.span,
                format!(
                    "prior on complex feature `{}`: priors are given for simple features only",
                    sig.name
                ),
            )
            .with_help("the probability of a complex feature follows from its sub-features"),
            sig,
        ));
        check_body(decl, sigs, by_name, diags);
        return None;
    };
    let mut ok = true;
    if decl.args.len() != sig.params.len() {
        ok = false;
        diags.push(with_decl(
            Diagnostic::error(
                K::WrongArity,
                decl.feature.span,
                format!(
                    "feature `{}` takes {}, given {}",
                    sig.name,
                    count(sig.params.len(), "argument"),
                    decl.args.len()
                ),
            ),
            sig,
        ));
    }
    for (i, v) in decl.args.iter().enumerate() {
        if let Some(first) = decl.args[..i].iter().find(|o| o.name == v.name) {
            ok = false;
            diags.push(
                Diagnostic::error(
                    K::Duplicate,
                    v.span,
                    format!(
                        "variable `?{}` appears twice in the prior's arguments",
                        v.name
                    ),
                )
                .with_label(first.span, "first used here")
                .with_help("each argument of a prior is a distinct variable"),
            );
        }
    }
    let (value, negated) = match &decl.value {
        None if boolean || values.iter().any(|v| v == TRUE) => {
            (values.iter().position(|v| v == TRUE).unwrap_or(0), false)
        }
        None => {
            diags.push(with_decl(
                Diagnostic::error(
                    K::UnknownValue,
                    decl.feature.span,
                    format!(
                        "feature `{}` is not boolean: say which value the prior is for",
                        sig.name
                    ),
                )
                .with_help(format!(
                    "write `prior {}(...) = VALUE : P;` with VALUE one of: {}",
                    sig.name,
                    list(values)
                )),
                sig,
            ));
            check_body(decl, sigs, by_name, diags);
            return None;
        }
        Some(v) => match value_index[fid].get(v.text.as_str()).copied() {
            Some(i) if boolean => (0, i == 1),
            Some(i) => (i, false),
            None => {
                let help = if boolean {
                    format!(
                        "`{}` is boolean: its values are `true` and `false`",
                        sig.name
                    )
                } else {
                    format!("`{}` takes one of: {}", sig.name, list(values))
                };
                diags.push(with_decl(
                    Diagnostic::error(
                        K::UnknownValue,
                        v.span,
                        format!("unknown value `{}` for feature `{}`", v.text, sig.name),
                    )
                    .with_help(help),
                    sig,
                ));
                check_body(decl, sigs, by_name, diags);
                return None;
            }
        },
    };
    let body = check_body(decl, sigs, by_name, diags);
    let body = match body {
        Some(Body::Given(g)) if g.on.0 as usize == fid => {
            let ast::PriorBody::Given { on, .. } = &decl.body else {
                unreachable!("a Given body comes from a Given prior")
            };
            diags.push(Diagnostic::error(
                K::Invalid,
                on.span,
                format!(
                    "the prior of `{}` cannot be conditioned on `{}` itself",
                    sig.name, on.text
                ),
            ));
            None
        }
        other => other,
    };
    Some(Entry {
        decl,
        feature: fid,
        value,
        negated,
        body: if ok { body } else { None },
    })
}

/// Checks the right-hand side of a prior.
pub(super) fn check_body(
    decl: &ast::PriorDecl,
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Body> {
    let (on, on_args, cases) = match &decl.body {
        ast::PriorBody::Fixed(n) => return check_p(n, diags).then_some(Body::Fixed(n.value)),
        ast::PriorBody::Given { on, on_args, cases } => (on, on_args, cases),
    };
    let mut ok = true;
    // Arguments must be among the prior's own arguments.
    let bound: Vec<String> = decl.args.iter().map(|v| v.name.clone()).collect();
    let mut arg_ix = Vec::with_capacity(on_args.len());
    for v in on_args {
        match bound.iter().position(|b| *b == v.name) {
            Some(i) => arg_ix.push(i),
            None => {
                ok = false;
                diags.push(unbound(v, &bound));
            }
        }
    }
    let mut probs_ok = true;
    for c in cases {
        probs_ok &= check_p(&c.p, diags);
    }
    let Some(&on_id) = by_name.get(&on.text) else {
        diags.push(unknown_feature(on, sigs));
        return None;
    };
    let sig = &sigs[on_id];
    let Some((values, _)) = simple_values(sig) else {
        diags.push(with_decl(
            Diagnostic::error(
                K::Invalid,
                on.span,
                format!(
                    "conditioning feature `{}` must be a simple feature with unconditional priors, but it is complex",
                    on.text
                ),
            ),
            sig,
        ));
        return None;
    };
    if on_args.len() != sig.params.len() {
        ok = false;
        diags.push(with_decl(
            Diagnostic::error(
                K::WrongArity,
                on.span,
                format!(
                    "feature `{}` takes {}, given {}",
                    sig.name,
                    count(sig.params.len(), "argument"),
                    on_args.len()
                ),
            ),
            sig,
        ));
    }
    let mut table: Vec<Option<f64>> = vec![None; values.len()];
    let mut otherwise: Option<&ast::PriorCase> = None;
    // Why maps: a scan of the values (or of the cases seen) for each case is
    // quadratic in the number of values, up to MAX_VALUES.
    let index: HashMap<&str, usize> = values
        .iter()
        .enumerate()
        .map(|(i, v)| (v.as_str(), i))
        .collect();
    let mut seen: Vec<Option<Span>> = vec![None; values.len()];
    for c in cases {
        match &c.value {
            None => {
                if let Some(first) = otherwise {
                    ok = false;
                    diags.push(
                        Diagnostic::error(K::Duplicate, c.span, "`otherwise` is given twice")
                            .with_label(first.span, "first given here"),
                    );
                } else {
                    otherwise = Some(c);
                }
            }
            Some(v) => match index.get(v.text.as_str()).copied() {
                None => {
                    ok = false;
                    diags.push(with_decl(
                        Diagnostic::error(
                            K::UnknownValue,
                            v.span,
                            format!("unknown value `{}` for feature `{}`", v.text, sig.name),
                        )
                        .with_help(format!(
                            "`{}` takes one of: {}",
                            sig.name,
                            list(values)
                        )),
                        sig,
                    ));
                }
                Some(i) => {
                    if let Some(first) = &seen[i] {
                        ok = false;
                        diags.push(
                            Diagnostic::error(
                                K::Duplicate,
                                v.span,
                                format!("case `{}` is given twice", v.text),
                            )
                            .with_label(*first, "first given here"),
                        );
                    } else {
                        seen[i] = Some(v.span);
                        table[i] = Some(c.p.value);
                    }
                }
            },
        }
    }
    let missing: Vec<String> = values
        .iter()
        .zip(&table)
        .filter(|(_, p)| p.is_none())
        .map(|(v, _)| format!("`{v}`"))
        .collect();
    if otherwise.is_none() && !missing.is_empty() {
        ok = false;
        diags.push(
            Diagnostic::error(
                K::UncoveredCase,
                on.span,
                format!(
                    "conditional prior of `{}` given `{}` does not cover {}; add a case or `otherwise`",
                    decl.feature.text,
                    on.text,
                    missing.join(", ")
                ),
            )
            .with_help(format!(
                "`{}` takes one of: {}; give a case for each, or end with `otherwise: P`",
                on.text,
                list(values)
            )),
        );
    }
    if !(ok && probs_ok) {
        return None;
    }
    let fallback = otherwise.map(|c| c.p.value).unwrap_or(0.0);
    Some(Body::Given(GivenPrior {
        on: FeatureId(on_id as u32),
        on_args: arg_ix,
        cases: table.into_iter().map(|p| p.unwrap_or(fallback)).collect(),
    }))
}
