//! Filling each simple feature's priors: one per value, the undeclared
//! values sharing what the declared ones leave (case by case for
//! conditional priors), as [`ValuePrior`] documents.

use super::prior_entry::{Body, Entry, simple_values};
use super::sig::Sig;
use super::util::{SUM_TOLERANCE, prob};
use crate::ast;
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model::{FeatureId, GivenPrior, ValuePrior};

fn complement(g: &GivenPrior) -> GivenPrior {
    GivenPrior {
        on: g.on.clone(),
        cases: g.cases.iter().map(|p| 1.0 - p).collect(),
    }
}

/// Fills one prior per value, as [`ValuePrior`] documents.
pub(super) fn fill(
    sigs: &[Sig],
    sig: &Sig,
    values: &[String],
    boolean: bool,
    entries: &[&Entry],
    diags: &mut Vec<Diagnostic>,
) -> Option<Vec<ValuePrior>> {
    if boolean {
        let Some(e) = entries.first() else {
            return Some(vec![ValuePrior::Fixed(0.5), ValuePrior::Fixed(0.5)]);
        };
        let (t, f) = match e.body.as_ref()? {
            Body::Fixed(p) => (ValuePrior::Fixed(*p), ValuePrior::Fixed(1.0 - p)),
            Body::Given(g) => (
                ValuePrior::Given(g.clone()),
                ValuePrior::Given(complement(g)),
            ),
        };
        return Some(if e.negated { vec![f, t] } else { vec![t, f] });
    }
    let mut out: Vec<Option<ValuePrior>> = vec![None; values.len()];
    let mut fixed_sum = 0.0;
    let mut fixed: Vec<&Entry> = Vec::new();
    for e in entries {
        match e.body.as_ref()? {
            Body::Fixed(p) => {
                fixed_sum += p;
                fixed.push(e);
                out[e.value] = Some(ValuePrior::Fixed(*p));
            }
            Body::Given(g) => out[e.value] = Some(ValuePrior::Given(g.clone())),
        }
    }
    let mut ok = true;
    if fixed_sum > 1.0 + SUM_TOLERANCE {
        ok = false;
        let last = fixed
            .last()
            .map(|e| e.decl.feature.span)
            .unwrap_or_default();
        let mut d = Diagnostic::error(
            K::ProbabilityOutOfRange,
            last,
            format!(
                "unconditional priors of `{}` sum to {}, more than 1",
                sig.name,
                prob(fixed_sum)
            ),
        )
        .with_help("the priors of one feature's values are a distribution: they sum to at most 1");
        for e in &fixed {
            if let ast::PriorBody::Fixed(n) = &e.decl.body {
                d = d.with_label(n.span, format!("`{}`: {}", values[e.value], n.value));
            }
        }
        diags.push(d);
    }
    // Several conditional priors on the same feature: each case must still sum to at most 1.
    let mut groups: Vec<(&GivenPrior, Vec<&Entry>)> = Vec::new();
    for e in entries {
        if let Some(Body::Given(g)) = &e.body {
            match groups.iter_mut().find(|(h, _)| h.on == g.on) {
                Some((_, es)) => es.push(e),
                None => groups.push((g, vec![e])),
            }
        }
    }
    // One feature's values must be conditioned on the same facts:
    // otherwise no case table makes them a distribution (and the engine
    // weighs one set of conditioning facts per feature).
    if let [(first, first_es), (_, es), ..] = groups.as_slice() {
        let names = |g: &GivenPrior| {
            g.on.iter()
                .map(|c| {
                    sigs.get(c.feature.0 as usize)
                        .map_or("?", |s| s.name.as_str())
                })
                .collect::<Vec<_>>()
                .join("`, `")
        };
        let name = |g: &GivenPrior| names(g);
        let g = match &es[0].body {
            Some(Body::Given(g)) => g,
            _ => first,
        };
        let features = |g: &GivenPrior| g.on.iter().map(|c| c.feature).collect::<Vec<FeatureId>>();
        let same_feature = features(g) == features(first);
        diags.push(
            Diagnostic::error(
                K::Invalid,
                es[0].decl.feature.span,
                if same_feature {
                    format!(
                        "priors of `{}` are conditioned on `{}` of different arguments",
                        sig.name,
                        name(g)
                    )
                } else {
                    format!(
                        "priors of `{}` are conditioned on different features, `{}` and `{}`",
                        sig.name,
                        name(first),
                        name(g)
                    )
                },
            )
            .with_label(
                first_es[0].decl.feature.span,
                "first conditional prior here",
            )
            .with_help("condition every value of one feature on the same feature and arguments"),
        );
        return None;
    }
    for (g, es) in &groups {
        if es.len() < 2 && fixed.is_empty() {
            continue;
        }
        for case in 0..g.cases.len() {
            let sum: f64 = fixed_sum
                + es.iter()
                    .map(|e| match &e.body {
                        Some(Body::Given(h)) => h.cases[case],
                        _ => 0.0,
                    })
                    .sum::<f64>();
            if sum > 1.0 + SUM_TOLERANCE {
                ok = false;
                let last = es.last().map(|e| e.decl.feature.span).unwrap_or_default();
                let (on, case_value) = case_of(sigs, g, case);
                diags.push(
                    Diagnostic::error(
                        K::ProbabilityOutOfRange,
                        last,
                        format!(
                            "priors of `{}` sum to {} when `{}` is `{}`, more than 1",
                            sig.name,
                            prob(sum),
                            on,
                            case_value
                        ),
                    )
                    .with_label(es[0].decl.span, "first conditional prior here"),
                );
                break;
            }
        }
    }
    if !ok {
        return None;
    }
    let undeclared = out.iter().filter(|p| p.is_none()).count();
    let remainder = |declared: f64| {
        if undeclared == 0 {
            0.0
        } else {
            (1.0 - declared).max(0.0) / undeclared as f64
        }
    };
    // Values without a prior share what the declared ones leave. When the
    // declared conditional priors are all conditioned on the same feature,
    // they leave a different remainder in each case: share it case by case,
    // so that every case is a distribution.
    let filler = match groups.as_slice() {
        [(g, es)] => ValuePrior::Given(GivenPrior {
            on: g.on.clone(),
            cases: (0..g.cases.len())
                .map(|case| {
                    let given: f64 = es
                        .iter()
                        .map(|e| match &e.body {
                            Some(Body::Given(h)) => h.cases[case],
                            _ => 0.0,
                        })
                        .sum();
                    remainder(fixed_sum + given)
                })
                .collect(),
        }),
        _ => ValuePrior::Fixed(remainder(fixed_sum)),
    };
    Some(
        out.into_iter()
            .map(|p| p.unwrap_or_else(|| filler.clone()))
            .collect(),
    )
}

/// The conditioning features of `g` and the values of its case `case`, as
/// a message shows them: `shape` and `cup`, or `(shape, content)` and
/// `(cup, tea)`.
fn case_of(sigs: &[Sig], g: &GivenPrior, mut case: usize) -> (String, String) {
    let mut names = Vec::with_capacity(g.on.len());
    let mut values = vec![String::new(); g.on.len()];
    for c in &g.on {
        names.push(
            sigs.get(c.feature.0 as usize)
                .map_or("?", |s| s.name.as_str()),
        );
    }
    for (k, c) in g.on.iter().enumerate().rev() {
        let vs = sigs
            .get(c.feature.0 as usize)
            .and_then(simple_values)
            .map_or(&[][..], |(vs, _)| vs);
        let n = vs.len().max(1);
        values[k] = vs.get(case % n).cloned().unwrap_or_else(|| "?".into());
        case /= n;
    }
    if g.on.len() == 1 {
        (names[0].to_owned(), values.remove(0))
    } else {
        (
            format!("({})", names.join(", ")),
            format!("({})", values.join(", ")),
        )
    }
}
