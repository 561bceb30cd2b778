//! The values asked of valued complex features (`contains(?x) = ?v :=`):
//! which values each can take, checked once every feature is resolved.

use std::collections::BTreeSet;

use super::sig::{Pending, Sig, SigKind};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model;

/// The values each valued complex feature can be asked for: the values
/// accepted by every feature its value variable is passed to, or `None` when
/// unconstrained (and for simple or boolean complex features).
pub(super) fn value_domains(
    sigs: &[Sig],
    bodies: &[Option<&model::Expr>],
) -> Vec<Option<BTreeSet<String>>> {
    let mut memo: Vec<Option<Option<BTreeSet<String>>>> = (0..sigs.len()).map(|_| None).collect();
    let mut visiting = vec![false; sigs.len()];
    for i in 0..sigs.len() {
        domain_of(i, sigs, bodies, &mut memo, &mut visiting);
    }
    memo.into_iter().map(Option::flatten).collect()
}

fn domain_of(
    i: usize,
    sigs: &[Sig],
    bodies: &[Option<&model::Expr>],
    memo: &mut Vec<Option<Option<BTreeSet<String>>>>,
    visiting: &mut Vec<bool>,
) -> Option<BTreeSet<String>> {
    if let Some(done) = &memo[i] {
        return done.clone();
    }
    if visiting[i] {
        return None;
    }
    let SigKind::Complex {
        value_param: Some(vp),
    } = &sigs[i].kind
    else {
        memo[i] = Some(None);
        return None;
    };
    let Some(body) = bodies.get(i).copied().flatten() else {
        memo[i] = Some(None);
        return None;
    };
    visiting[i] = true;
    let mut targets = Vec::new();
    value_targets(body, vp, &mut targets);
    let mut dom: Option<BTreeSet<String>> = None;
    for t in targets {
        let Some(sig) = sigs.get(t) else { continue };
        let d = match &sig.kind {
            SigKind::Simple { values, .. } => Some(values.iter().cloned().collect()),
            SigKind::Complex { .. } => domain_of(t, sigs, bodies, memo, visiting),
        };
        if let Some(d) = d {
            dom = Some(match dom {
                None => d,
                Some(prev) => prev.intersection(&d).cloned().collect(),
            });
        }
    }
    visiting[i] = false;
    memo[i] = Some(dom.clone());
    dom
}

/// The features whose atoms ask for the value variable `vp`.
fn value_targets(e: &model::Expr, vp: &str, out: &mut Vec<usize>) {
    match e {
        model::Expr::Atom(a) => {
            if matches!(&a.value, model::Term::Var(v) if v == vp) {
                out.push(a.feature.0 as usize);
            }
        }
        model::Expr::Junction(_, items) => {
            for item in items {
                value_targets(item, vp, out);
            }
        }
        model::Expr::Each(each) => value_targets(&each.body, vp, out),
    }
}

/// Reports the pending values that their valued complex feature cannot take.
pub(super) fn check_pending(
    pending: &[Pending],
    sigs: &[Sig],
    domains: &[Option<BTreeSet<String>>],
    diags: &mut Vec<Diagnostic>,
) {
    for p in pending {
        let Some(Some(dom)) = domains.get(p.feature) else {
            continue;
        };
        if dom.contains(&p.value) {
            continue;
        }
        let name = &sigs[p.feature].name;
        let help = if dom.is_empty() {
            format!("no value is accepted by every feature `{name}` passes its value to")
        } else {
            format!(
                "`{name}` passes its value on to features that take one of: {}",
                dom.iter().cloned().collect::<Vec<_>>().join(", ")
            )
        };
        let mut d = Diagnostic::error(
            K::UnknownValue,
            p.span,
            format!("unknown value `{}` for feature `{name}`", p.value),
        )
        .with_help(help);
        if let Some(decl) = sigs[p.feature].decl {
            d = d.with_label(decl, "declared here");
        }
        diags.push(d);
    }
}

/// Whether `body` asks some atom for the value variable `v`.
pub(super) fn uses_value(body: &model::Expr, v: &str) -> bool {
    match body {
        model::Expr::Atom(a) => matches!(&a.value, model::Term::Var(x) if x == v),
        model::Expr::Junction(_, items) => items.iter().any(|i| uses_value(i, v)),
        model::Expr::Each(each) => uses_value(&each.body, v),
    }
}
