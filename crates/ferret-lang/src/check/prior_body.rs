//! Checking the right-hand side of a prior: `: P`, or `given F(?x), ...
//! { ... }` with its conditioning facts and its table of cases, one case
//! per joint value of those facts (or `otherwise`).

use std::collections::HashMap;

use super::expr::unbound;
use super::prior_entry::Body;
use super::prior_entry::simple_values;
use super::prior_report::{check_p, unknown_feature, with_decl};
use super::sig::Sig;
use super::util::{count, list};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_PRIOR_CASES;
use crate::model::{Condition, FeatureId, GivenPrior};

/// Checks the right-hand side of a prior.
pub(super) fn check_body(
    decl: &ast::PriorDecl,
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Body> {
    match &decl.body {
        ast::PriorBody::Fixed(n) => check_p(n, diags).then_some(Body::Fixed(n.value)),
        ast::PriorBody::Given { on, cases } => {
            given(decl, on, cases, sigs, by_name, diags).map(Body::Given)
        }
    }
}

/// How many uncovered cases an `uncovered-case` message lists by name.
const SHOWN_MISSING: usize = 5;

/// One resolved conditioning fact: the model's form, its feature's values
/// and the source it came from.
struct Resolved<'a> {
    condition: Condition,
    values: &'a [String],
    index: HashMap<&'a str, usize>,
    source: &'a ast::Condition,
}

/// Checks `given ON { CASES }` of prior `decl` and resolves it.
pub(super) fn given(
    decl: &ast::PriorDecl,
    on: &[ast::Condition],
    cases: &[ast::PriorCase],
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    diags: &mut Vec<Diagnostic>,
) -> Option<GivenPrior> {
    let mut ok = true;
    let mut probs_ok = true;
    for c in cases {
        probs_ok &= check_p(&c.p, diags);
    }
    let bound: Vec<String> = decl.args.iter().map(|v| v.name.clone()).collect();
    let mut resolved: Vec<Resolved> = Vec::with_capacity(on.len());
    for c in on {
        if let Some(r) = condition(c, &bound, sigs, by_name, diags) {
            if let Some(first) = resolved.iter().find(|r2| r2.condition == r.condition) {
                ok = false;
                diags.push(
                    Diagnostic::error(
                        K::Duplicate,
                        c.feature.span,
                        format!("the prior is conditioned on `{}` twice", c.feature.text),
                    )
                    .with_label(first.source.feature.span, "first conditioned on here"),
                );
            }
            resolved.push(r);
        } else {
            ok = false;
        }
    }
    if resolved.len() != on.len() {
        return None;
    }
    let sizes: Vec<usize> = resolved.iter().map(|r| r.values.len()).collect();
    let total = sizes
        .iter()
        .try_fold(1usize, |acc, &n| acc.checked_mul(n))
        .filter(|&n| n <= MAX_PRIOR_CASES);
    let Some(total) = total else {
        diags.push(
            Diagnostic::error(
                K::Limit,
                on[0].feature.span,
                format!(
                    "conditional prior of `{}` has more than {MAX_PRIOR_CASES} cases (the product of the conditioning features' value counts)",
                    decl.feature.text
                ),
            )
            .with_help("condition on fewer features, or on features with fewer values"),
        );
        return None;
    };
    let mut table: Vec<Option<f64>> = vec![None; total];
    let mut seen: Vec<Option<Span>> = vec![None; total];
    let mut otherwise: Option<&ast::PriorCase> = None;
    for c in cases {
        let Some(values) = &c.values else {
            if let Some(first) = otherwise {
                ok = false;
                diags.push(
                    Diagnostic::error(K::Duplicate, c.span, "`otherwise` is given twice")
                        .with_label(first.span, "first given here"),
                );
            } else {
                otherwise = Some(c);
            }
            continue;
        };
        if values.len() != resolved.len() {
            ok = false;
            diags.push(
                Diagnostic::error(
                    K::WrongArity,
                    c.span,
                    format!(
                        "this case gives {}, but the prior is conditioned on {}",
                        count(values.len(), "value"),
                        count(resolved.len(), "feature")
                    ),
                )
                .with_help(format!(
                    "give one value of each, in order: ({})",
                    on.iter()
                        .map(|c| c.feature.text.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )),
            );
            continue;
        }
        let mut index = Some(0usize);
        for (v, r) in values.iter().zip(&resolved) {
            match r.index.get(v.text.as_str()) {
                Some(&i) => index = index.map(|k| k * r.values.len() + i),
                None => {
                    index = None;
                    let sig = &sigs[r.condition.feature.0 as usize];
                    diags.push(with_decl(
                        Diagnostic::error(
                            K::UnknownValue,
                            v.span,
                            format!("unknown value `{}` for feature `{}`", v.text, sig.name),
                        )
                        .with_help(format!(
                            "`{}` takes one of: {}",
                            sig.name,
                            list(r.values)
                        )),
                        sig,
                    ));
                }
            }
        }
        let Some(i) = index else {
            ok = false;
            continue;
        };
        // A bare value is named by itself, a tuple by the whole case.
        let at = match values.as_slice() {
            [one] if resolved.len() == 1 => one.span,
            _ => c.span,
        };
        if let Some(first) = seen[i] {
            ok = false;
            diags.push(
                Diagnostic::error(
                    K::Duplicate,
                    at,
                    format!("case `{}` is given twice", case_name(&resolved, i)),
                )
                .with_label(first, "first given here"),
            );
        } else {
            seen[i] = Some(at);
            table[i] = Some(c.p.value);
        }
    }
    let missing: Vec<usize> = (0..total).filter(|&i| table[i].is_none()).collect();
    if otherwise.is_none() && !missing.is_empty() {
        ok = false;
        diags.push(uncovered(decl, on, &resolved, &missing));
    }
    if !(ok && probs_ok) {
        return None;
    }
    let fallback = otherwise.map(|c| c.p.value).unwrap_or(0.0);
    Some(GivenPrior {
        on: resolved.into_iter().map(|r| r.condition).collect(),
        cases: table.into_iter().map(|p| p.unwrap_or(fallback)).collect(),
    })
}

/// Resolves one conditioning fact; `None` (with the error said) when it
/// is unknown, complex, of the wrong arity or uses an unbound variable.
fn condition<'a>(
    c: &'a ast::Condition,
    bound: &[String],
    sigs: &'a [Sig],
    by_name: &HashMap<String, usize>,
    diags: &mut Vec<Diagnostic>,
) -> Option<Resolved<'a>> {
    let mut ok = true;
    let mut args = Vec::with_capacity(c.args.len());
    for v in &c.args {
        match bound.iter().position(|b| *b == v.name) {
            Some(i) => args.push(i),
            None => {
                ok = false;
                diags.push(unbound(v, bound));
            }
        }
    }
    let Some(&id) = by_name.get(&c.feature.text) else {
        diags.push(unknown_feature(&c.feature, sigs));
        return None;
    };
    let sig = &sigs[id];
    let Some((values, _)) = simple_values(sig) else {
        diags.push(with_decl(
            Diagnostic::error(
                K::Invalid,
                c.feature.span,
                format!(
                    "conditioning feature `{}` must be a simple feature, but it is complex",
                    c.feature.text
                ),
            )
            .with_help("condition on the simple features it is made of"),
            sig,
        ));
        return None;
    };
    if c.args.len() != sig.params.len() {
        ok = false;
        diags.push(with_decl(
            Diagnostic::error(
                K::WrongArity,
                c.feature.span,
                format!(
                    "feature `{}` takes {}, given {}",
                    sig.name,
                    count(sig.params.len(), "argument"),
                    c.args.len()
                ),
            ),
            sig,
        ));
    }
    ok.then(|| Resolved {
        condition: Condition {
            feature: FeatureId(id as u32),
            args,
        },
        values,
        index: values
            .iter()
            .enumerate()
            .map(|(i, v)| (v.as_str(), i))
            .collect(),
        source: c,
    })
}

/// The values of case `i` of the table, as written: `cup` or `(cup, tea)`.
fn case_name(resolved: &[Resolved], mut i: usize) -> String {
    let mut names = vec![""; resolved.len()];
    for (k, r) in resolved.iter().enumerate().rev() {
        names[k] = r.values[i % r.values.len()].as_str();
        i /= r.values.len();
    }
    match names.as_slice() {
        [one] => (*one).to_owned(),
        many => format!("({})", many.join(", ")),
    }
}

/// "conditional prior of `smell` given `shape` does not cover `box`, ...".
fn uncovered(
    decl: &ast::PriorDecl,
    on: &[ast::Condition],
    resolved: &[Resolved],
    missing: &[usize],
) -> Diagnostic {
    let mut shown: Vec<String> = missing
        .iter()
        .take(SHOWN_MISSING)
        .map(|&i| format!("`{}`", case_name(resolved, i)))
        .collect();
    if missing.len() > SHOWN_MISSING {
        shown.push(format!("and {} more", missing.len() - SHOWN_MISSING));
    }
    let names: Vec<String> = on.iter().map(|c| format!("`{}`", c.feature.text)).collect();
    let help = match resolved {
        [r] => format!(
            "{} takes one of: {}; give a case for each, or end with `otherwise: P`",
            names[0],
            list(r.values)
        ),
        _ => {
            "give a case `(v1, v2, ...)` for each combination of values, or end with `otherwise: P`"
                .to_owned()
        }
    };
    Diagnostic::error(
        K::UncoveredCase,
        on[0].feature.span,
        format!(
            "conditional prior of `{}` given {} does not cover {}; add a case or `otherwise`",
            decl.feature.text,
            names.join(", "),
            shown.join(", ")
        ),
    )
    .with_help(help)
}
