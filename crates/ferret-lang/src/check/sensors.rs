//! Sensor declarations: the template exists and has one sensor, every rate
//! is a probability, a multi-valued feature's rates are consistent, the
//! bands are disjoint and cover every distance, and the sensor is better
//! than chance.

use std::collections::HashMap;

use super::prior_report::check_p;
use super::util::{SUM_TOLERANCE, declared_twice, prob, suggest};
use crate::ast::{self, Span};
use crate::diag::{Diagnostic, DiagnosticKind as K};
use crate::model::{Band, Bound, Rates, SensorModel};

/// Resolves the sensor declarations: the model of each template index.
pub(super) fn resolve(
    sensors: &[&ast::SensorDecl],
    template_ids: &HashMap<String, usize>,
    features: &[&ast::FeatureDecl],
    diags: &mut Vec<Diagnostic>,
) -> HashMap<usize, SensorModel> {
    let mut out = HashMap::new();
    let mut first: HashMap<usize, Span> = HashMap::new();
    for s in sensors {
        let Some(&tid) = template_ids.get(&s.template.text) else {
            let mut d = Diagnostic::error(
                K::UnknownTemplate,
                s.template.span,
                format!("unknown template `{}`", s.template.text),
            );
            let known = template_ids.keys().map(String::as_str);
            if let Some(help) = suggest(&s.template.text, known, "template") {
                d = d.with_help(help);
            }
            diags.push(d);
            continue;
        };
        if let Some(f) = first.get(&tid) {
            diags.push(declared_twice(
                &format!("the sensor of template `{}`", s.template.text),
                s.template.span,
                *f,
            ));
            continue;
        }
        first.insert(tid, s.template.span);
        // The multi-valued features this template checks: (name, values).
        let valued: Vec<(&str, usize)> = features
            .iter()
            .filter_map(|f| match &f.body {
                ast::FeatureBody::Simple {
                    values: Some(vs),
                    by,
                } if by.name.text == s.template.text => Some((f.name.text.as_str(), vs.len())),
                _ => None,
            })
            .collect();
        if let Some(model) = sensor(s, &valued, diags) {
            out.insert(tid, model);
        }
    }
    out
}

fn sensor(
    s: &ast::SensorDecl,
    valued: &[(&str, usize)],
    diags: &mut Vec<Diagnostic>,
) -> Option<SensorModel> {
    let name = &s.template.text;
    match &s.body {
        ast::SensorBody::Fixed(r) => rates(r, name, valued, diags).map(SensorModel::fixed),
        ast::SensorBody::Bands(cases) => {
            let mut ok = true;
            let mut bands: Vec<(Band, Span)> = Vec::new();
            let mut otherwise: Option<(Rates, Span)> = None;
            for c in cases {
                let r = rates(&c.rates, name, valued, diags);
                ok &= r.is_some();
                let r = r.unwrap_or(Rates::PERFECT);
                match &c.band {
                    None => match &otherwise {
                        Some((_, first)) => {
                            ok = false;
                            diags.push(
                                Diagnostic::error(
                                    K::Duplicate,
                                    c.span,
                                    format!("sensor `{name}` has two `otherwise` cases"),
                                )
                                .with_label(*first, "first declared here"),
                            );
                        }
                        None => otherwise = Some((r, c.span)),
                    },
                    Some(b) => {
                        let band = Band {
                            lower: b.lower.as_ref().map(bound),
                            upper: b.upper.as_ref().map(bound),
                            rates: r,
                        };
                        if empty(&band) {
                            ok = false;
                            diags.push(
                                Diagnostic::error(
                                    K::Invalid,
                                    b.span,
                                    format!("band `{}` holds no distance", show(&band)),
                                )
                                .with_help(
                                    "distances are metres from 0 up; write the smaller bound first",
                                ),
                            );
                            continue;
                        }
                        for (other, span) in &bands {
                            if overlap(&band, other) {
                                ok = false;
                                diags.push(
                                    Diagnostic::error(
                                        K::OverlappingBands,
                                        b.span,
                                        format!(
                                            "band `{}` overlaps band `{}` of sensor `{name}`",
                                            show(&band),
                                            show(other)
                                        ),
                                    )
                                    .with_label(*span, "the other band")
                                    .with_help("the bands of a sensor must be disjoint: make one bound strict, e.g. `<` instead of `<=`"),
                                );
                                break;
                            }
                        }
                        bands.push((band, b.span));
                    }
                }
            }
            if otherwise.is_none()
                && let Some(gap) = gap(bands.iter().map(|(b, _)| b))
            {
                ok = false;
                diags.push(
                    Diagnostic::error(
                        K::UncoveredDistance,
                        s.template.span,
                        format!("sensor `{name}` gives no rates for distances `{gap}`"),
                    )
                    .with_help("add a band for them, or an `otherwise { ... }` case"),
                );
            }
            ok.then(|| SensorModel {
                bands: bands.into_iter().map(|(b, _)| b).collect(),
                otherwise: otherwise.map(|(r, _)| r),
            })
        }
    }
}

fn bound(b: &ast::BoundDecl) -> Bound {
    Bound {
        metres: b.metres.value,
        inclusive: b.inclusive,
    }
}

/// Checks one rates block; warns when it is no better than chance.
fn rates(
    r: &ast::RatesDecl,
    name: &str,
    valued: &[(&str, usize)],
    diags: &mut Vec<Diagnostic>,
) -> Option<Rates> {
    let mut ok = check_p(&r.tpr, diags);
    ok &= check_p(&r.fpr, diags);
    if let Some(u) = &r.undecided {
        ok &= check_p(u, diags);
    }
    if !ok {
        return None;
    }
    let rates = Rates {
        tpr: r.tpr.value,
        fpr: r.fpr.value,
        undecided: r.undecided.as_ref().map_or(0.0, |u| u.value),
    };
    for (feature, n) in valued {
        let total = rates.tpr + (*n as f64 - 1.0) * rates.fpr;
        if total > 1.0 + SUM_TOLERANCE {
            diags.push(
                Diagnostic::error(
                    K::ProbabilityOutOfRange,
                    r.span,
                    format!(
                        "sensor `{name}` reads feature `{feature}` ({n} values): tpr + {}·fpr = {}, more than 1",
                        n - 1,
                        prob(total)
                    ),
                )
                .with_help("for a feature with values, `fpr` is the probability of reading one given wrong value"),
            );
            return None;
        }
    }
    if rates.undecided >= 1.0 {
        diags.push(Diagnostic::warning(
            K::UninformativeSensor,
            r.span,
            format!("sensor `{name}` is always undecided"),
        ));
    } else if rates.fpr >= rates.tpr {
        diags.push(
            Diagnostic::warning(
                K::UninformativeSensor,
                r.span,
                format!(
                    "sensor `{name}` is no better than chance: fpr {} is not below tpr {}",
                    rates.fpr, rates.tpr
                ),
            )
            .with_help("a reading is evidence for the feature only when tpr > fpr"),
        );
    }
    Some(rates)
}

/// A lower end: the value and whether it is excluded (an excluded lower end
/// starts later than an included one at the same value). Distances start at 0.
fn lower(b: &Band) -> (f64, bool) {
    match b.lower {
        Some(l) if l.metres >= 0.0 => (l.metres, !l.inclusive),
        _ => (0.0, false),
    }
}

/// An upper end: the value and whether it is included; `None` is unbounded.
fn upper(b: &Band) -> Option<(f64, bool)> {
    b.upper.map(|u| (u.metres, u.inclusive))
}

/// Whether the distances from lower end `lo` to upper end `hi` are none.
fn none_between(lo: (f64, bool), hi: Option<(f64, bool)>) -> bool {
    match hi {
        None => false,
        Some((u, closed)) => u < lo.0 || (u == lo.0 && (lo.1 || !closed)),
    }
}

fn empty(b: &Band) -> bool {
    none_between(lower(b), upper(b))
}

fn overlap(a: &Band, b: &Band) -> bool {
    let (la, lb) = (lower(a), lower(b));
    let lo = if la.0 > lb.0 || (la.0 == lb.0 && la.1) {
        la
    } else {
        lb
    };
    let hi = match (upper(a), upper(b)) {
        (None, h) | (h, None) => h,
        (Some(x), Some(y)) => Some(if x.0 < y.0 || (x.0 == y.0 && !x.1) {
            x
        } else {
            y
        }),
    };
    !none_between(lo, hi)
}

/// The first distances no band holds, as a band's text.
fn gap<'a>(bands: impl Iterator<Item = &'a Band>) -> Option<String> {
    let mut sorted: Vec<&Band> = bands.filter(|b| !empty(b)).collect();
    sorted.sort_by(|a, b| {
        lower(a)
            .partial_cmp(&lower(b))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    // Covered so far: [0, x] when `closed`, [0, x) otherwise.
    let (mut x, mut closed) = (0.0, false);
    for b in sorted {
        let (lx, lopen) = lower(b);
        if lx > x || (lx == x && !closed && lopen) {
            let from = if closed { "<" } else { "<=" };
            let to = if lopen { "<=" } else { "<" };
            return Some(format!("{x} {from} distance {to} {lx}"));
        }
        match upper(b) {
            None => return None,
            Some((ux, uc)) => {
                if ux > x || (ux == x && uc) {
                    (x, closed) = (ux, uc);
                }
            }
        }
    }
    let from = if closed { ">" } else { ">=" };
    Some(format!("distance {from} {x}"))
}

/// A band as written (canonically).
fn show(b: &Band) -> String {
    let le = |i: bool| if i { "<=" } else { "<" };
    match (b.lower, b.upper) {
        (Some(l), Some(u)) => format!(
            "{} {} distance {} {}",
            l.metres,
            le(l.inclusive),
            le(u.inclusive),
            u.metres
        ),
        (None, Some(u)) => format!("distance {} {}", le(u.inclusive), u.metres),
        (Some(l), None) => format!(
            "distance {} {}",
            if l.inclusive { ">=" } else { ">" },
            l.metres
        ),
        (None, None) => "distance >= 0".to_string(),
    }
}
