//! Checking where-priors (`prior in-sector(?x, SECTOR) ...;`): the
//! probability that the object sought is in a sector, possibly given one
//! feature of it.

use std::collections::HashMap;

use super::prior_body::check_body;
use super::prior_entry::{Body, simple_values};
use super::prior_report::with_decl;
use super::sig::Sig;
use super::util::{SUM_TOLERANCE, declared_twice, prob};
use crate::ast::{self, IN_SECTOR, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::limits::MAX_WHERE_PRIORS;
use crate::model::{FeatureId, ValuePrior, WherePrior};

/// Refuses a feature that takes the built-in name `in-sector`: a prior on
/// it could not be told from a where-prior.
pub(super) fn reserved(sigs: &[Sig], diags: &mut Vec<Diagnostic>) {
    for sig in sigs.iter().filter(|s| s.name == IN_SECTOR) {
        if let Some(span) = sig.decl {
            diags.push(
                Diagnostic::error(
                    K::Invalid,
                    span,
                    format!("`{IN_SECTOR}` is a built-in name: a feature cannot take it"),
                )
                .with_help(format!(
                    "`prior {IN_SECTOR}(?x, SECTOR) ...;` says where the object sought is likely to be; rename the feature"
                )),
            );
        }
    }
}

/// Checks every where-prior and resolves them, in declaration order
/// (those with an error left out: the domain is refused anyway).
/// `filled` holds each feature's checked priors, for the marginal.
pub(super) fn resolve(
    decls: &[&ast::WherePriorDecl],
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    filled: &[Option<Vec<ValuePrior>>],
    diags: &mut Vec<Diagnostic>,
) -> Vec<WherePrior> {
    if decls.len() > MAX_WHERE_PRIORS {
        diags.push(Diagnostic::error(
            K::Limit,
            decls[MAX_WHERE_PRIORS].keyword,
            format!(
                "{} where-priors, past the limit of {MAX_WHERE_PRIORS} (MAX_WHERE_PRIORS)",
                decls.len()
            ),
        ));
        return Vec::new();
    }
    let mut out = Vec::with_capacity(decls.len());
    let mut first_of: HashMap<&str, Span> = HashMap::new();
    // The feature every conditional where-prior is conditioned on, and where.
    let mut on_first: Option<(FeatureId, &ast::Name)> = None;
    for decl in decls {
        match first_of.get(decl.sector.text.as_str()) {
            Some(&first) => diags.push(
                declared_twice(
                    &format!("the where-prior of sector `{}`", decl.sector.text),
                    decl.sector.span,
                    first,
                )
                .with_help("give one where-prior per sector"),
            ),
            None => {
                first_of.insert(&decl.sector.text, decl.sector.span);
            }
        }
        let Some(w) = one(decl, sigs, by_name, filled, diags) else {
            continue;
        };
        if let (Some(on), ast::PriorBody::Given { on: conds, .. }) = (w.on, &decl.body) {
            let Some(name) = conds.first().map(|c| &c.feature) else {
                continue;
            };
            match on_first {
                Some((first, first_name)) if first != on => {
                    diags.push(
                        Diagnostic::error(
                            K::Invalid,
                            name.span,
                            format!(
                                "where-priors are conditioned on one feature: `{}` here, `{}` before",
                                name.text, first_name.text
                            ),
                        )
                        .with_label(first_name.span, "first conditioned here")
                        .with_help(format!(
                            "condition every where-prior on `{}`, or give a plain probability `: P`",
                            first_name.text
                        )),
                    );
                    continue;
                }
                Some(_) => {}
                None => on_first = Some((on, name)),
            }
        }
        out.push(w);
    }
    check_sums(decls, &out, sigs, on_first, diags);
    out
}

/// Checks one where-prior on its own.
fn one(
    decl: &ast::WherePriorDecl,
    sigs: &[Sig],
    by_name: &HashMap<String, usize>,
    filled: &[Option<Vec<ValuePrior>>],
    diags: &mut Vec<Diagnostic>,
) -> Option<WherePrior> {
    // Why a feature prior's form: the right-hand side is checked exactly as
    // a feature prior's (cases, `otherwise`, variables, probabilities).
    let as_prior = ast::PriorDecl {
        feature: ast::Name {
            text: IN_SECTOR.to_owned(),
            span: decl.keyword,
        },
        args: vec![decl.var.clone()],
        value: None,
        body: decl.body.clone(),
        span: decl.span,
    };
    let sector = decl.sector.text.clone();
    match check_body(&as_prior, sigs, by_name, diags)? {
        Body::Fixed(p) => Some(WherePrior {
            sector,
            on: None,
            cases: vec![p],
            marginal: p,
        }),
        Body::Given(g) => {
            let ast::PriorBody::Given { on, .. } = &decl.body else {
                unreachable!("a Given body comes from a Given prior")
            };
            let on = &on[0].feature;
            let [condition] = g.on() else {
                diags.push(
                    Diagnostic::error(
                        K::Invalid,
                        on.span,
                        format!(
                            "a where-prior is conditioned on one feature, but this one names {}",
                            g.on().len()
                        ),
                    )
                    .with_help("condition on one feature of the object, such as `shape(?x)`"),
                );
                return None;
            };
            let sig = &sigs[condition.feature().0 as usize];
            let boolean = simple_values(sig).is_some_and(|(_, b)| b);
            if sig.params.len() != 1 || boolean {
                diags.push(with_decl(
                    Diagnostic::error(
                        K::Invalid,
                        on.span,
                        format!(
                            "a where-prior is conditioned on a feature of the object alone with a value list, but `{}` {}",
                            on.text,
                            if boolean { "is boolean" } else { "takes several arguments" }
                        ),
                    )
                    .with_help("condition on a feature such as `shape(?x) : {cup, box}`"),
                    sig,
                ));
                return None;
            }
            let priors = filled.get(condition.feature().0 as usize)?.as_ref()?;
            let mut marginal = 0.0;
            for (p, case) in priors.iter().zip(g.cases()) {
                let ValuePrior::Fixed(p) = p else {
                    diags.push(Diagnostic::error(
                        K::Invalid,
                        on.span,
                        format!(
                            "conditioning feature `{}` must be a simple feature with unconditional priors, but its prior is conditional",
                            on.text
                        ),
                    ));
                    return None;
                };
                marginal += p * case;
            }
            Some(WherePrior {
                sector,
                on: Some(condition.feature()),
                cases: g.cases().to_vec(),
                marginal,
            })
        }
    }
}

/// For each value of the conditioning feature (or once, when none), the
/// probabilities of all sectors sum to at most 1.
fn check_sums(
    decls: &[&ast::WherePriorDecl],
    priors: &[WherePrior],
    sigs: &[Sig],
    on: Option<(FeatureId, &ast::Name)>,
    diags: &mut Vec<Diagnostic>,
) {
    let Some(last) = decls.last() else {
        return;
    };
    let (values, name): (Vec<String>, Option<&str>) = match on {
        Some((f, _)) => {
            let sig = &sigs[f.0 as usize];
            let values = simple_values(sig).map_or(Vec::new(), |(v, _)| v.to_vec());
            (values, Some(sig.name.as_str()))
        }
        None => (vec![String::new()], None),
    };
    let mut sums = vec![0.0; values.len()];
    for w in priors {
        for (v, sum) in sums.iter_mut().enumerate() {
            *sum += w.probability(Some(v));
        }
    }
    let over: Vec<usize> = (0..sums.len())
        .filter(|&v| sums[v] > 1.0 + SUM_TOLERANCE)
        .collect();
    let Some(&v) = over.first() else {
        return;
    };
    let what = match name {
        Some(f) => format!("for `{f}` = `{}`", values[v]),
        None => "over the sectors".to_owned(),
    };
    let others = match over.len() {
        1 => String::new(),
        n => format!(" (and for {} other values)", n - 1),
    };
    diags.push(
        Diagnostic::error(
            K::ProbabilityOutOfRange,
            last.keyword,
            format!(
                "the where-priors {what} sum to {}, past 1{others}: the object is in one sector",
                prob(sums[v])
            ),
        )
        .with_help("lower some probabilities; what is left below 1 goes to the sectors not named"),
    );
}
