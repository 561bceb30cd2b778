//! Checking `prior` items and filling each simple feature's priors.

use std::collections::HashMap;

use super::sig::Sig;
use super::util::{count, list};
use crate::ast;
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model::{TRUE, ValuePrior};

use super::prior_body::check_body;
use super::prior_cycles::prior_cycles;
use super::prior_entry::{Body, Entry, simple_values};
use super::prior_fill::fill;
use super::prior_report::{unknown_feature, with_decl};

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

    // Conditional priors form a network: no feature may be conditioned on
    // itself through others.
    for fid in prior_cycles(&entries, sigs, diags) {
        failed[fid] = true;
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
        Some(Body::Given(g)) if g.on.iter().any(|c| c.feature.0 as usize == fid) => {
            let ast::PriorBody::Given { on, .. } = &decl.body else {
                unreachable!("a Given body comes from a Given prior")
            };
            let at = on
                .iter()
                .find(|c| c.feature.text == sig.name)
                .map_or(decl.feature.span, |c| c.feature.span);
            diags.push(Diagnostic::error(
                K::Invalid,
                at,
                format!(
                    "the prior of `{}` cannot be conditioned on `{}` itself",
                    sig.name, sig.name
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
