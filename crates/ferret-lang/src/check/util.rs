//! Small helpers shared by the checks: message formatting and suggestions.

use crate::ast::Span;
use crate::diag::{Diagnostic, DiagnosticKind as K};

/// How far past 1 a sum of probabilities may go before it is refused: the
/// rounding of decimal probabilities (0.1 + 0.2 + 0.7), not a real excess.
pub(super) const SUM_TOLERANCE: f64 = 1e-9;

/// "{what} is declared twice" at `span`, pointing at the first declaration.
pub(super) fn declared_twice(what: &str, span: Span, first: Span) -> Diagnostic {
    Diagnostic::error(K::Duplicate, span, format!("{what} is declared twice"))
        .with_label(first, "first declared here")
}

/// `1 argument`, `2 arguments`.
pub(super) fn count(n: usize, noun: &str) -> String {
    if n == 1 {
        format!("{n} {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

/// `?x, ?l`, or `none` when nothing is bound.
pub(super) fn bound_list(vars: &[String]) -> String {
    if vars.is_empty() {
        "none".to_string()
    } else {
        vars.iter()
            .map(|v| format!("?{v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// `cup, box, gas-bottle`.
pub(super) fn list(names: &[String]) -> String {
    names.join(", ")
}

/// Formats a probability (or a sum of them) without floating-point noise.
pub(super) fn prob(p: f64) -> String {
    let rounded = (p * 1e9).round() / 1e9;
    format!("{rounded}")
}

/// Edit distance between two short names.
fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            let subst = prev + usize::from(ca != *cb);
            row[j + 1] = subst.min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// How many known names of a plausible length a suggestion compares with
/// `unknown` at most (the first declared): the edit distance is quadratic
/// in the names' lengths, so this bounds a lookup's work at 64 · 256².
const MAX_COMPARED: usize = 64;

/// The known name closest to `unknown`, if it is plausibly a misspelling.
pub(super) fn closest<'a>(
    unknown: &str,
    known: impl IntoIterator<Item = &'a str>,
) -> Option<&'a str> {
    let len = unknown.chars().count();
    let limit = (len / 3).max(1);
    known
        .into_iter()
        // Names whose lengths differ by more than the limit are farther
        // than it: skip them before the quadratic distance.
        .filter(|k| k.chars().count().abs_diff(len) <= limit)
        .take(MAX_COMPARED)
        .map(|k| (distance(unknown, k), k))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, k)| k)
}

/// A help line for an unknown name: the closest known name if there is a
/// plausible one, else the list of known names when it is short.
pub(super) fn suggest<'a>(
    unknown: &str,
    known: impl IntoIterator<Item = &'a str>,
    what: &str,
) -> Option<String> {
    let known: Vec<&str> = known.into_iter().collect();
    if let Some(name) = closest(unknown, known.iter().copied()) {
        return Some(format!("did you mean `{name}`?"));
    }
    match known.len() {
        0 => Some(format!("no {what} is declared")),
        1..=12 => Some(format!("declared {what}s: {}", known.join(", "))),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_counts_edits() {
        assert_eq!(distance("colour", "color"), 1);
        assert_eq!(distance("shape", "shape"), 0);
        assert_eq!(distance("", "abc"), 3);
        assert_eq!(distance("smell-of", "smel-off"), 2);
    }

    #[test]
    fn suggest_prefers_close_names() {
        assert_eq!(
            suggest("colour", ["color", "shape"], "feature").as_deref(),
            Some("did you mean `color`?")
        );
        assert_eq!(
            suggest("zzz", ["color", "shape"], "feature").as_deref(),
            Some("declared features: color, shape")
        );
        assert_eq!(
            suggest("zzz", [], "feature").as_deref(),
            Some("no feature is declared")
        );
    }

    /// A name of another length is never compared; of the names of a
    /// plausible length only the first `MAX_COMPARED` are (so a file of
    /// thousands of similar names cannot make each lookup quadratic in it).
    #[test]
    fn closest_compares_a_bounded_number_of_names() {
        assert_eq!(
            closest("colour", ["colours-and-shapes", "color"]),
            Some("color")
        );
        let fillers: Vec<String> = (0..MAX_COMPARED).map(|i| format!("zz{i:04}")).collect();
        let mut known: Vec<&str> = fillers.iter().map(String::as_str).collect();
        known.push("colr");
        assert_eq!(closest("color", known.iter().copied()), None);
        known.insert(0, "colr");
        assert_eq!(closest("color", known.iter().copied()), Some("colr"));
    }

    #[test]
    fn probabilities_print_without_noise() {
        assert_eq!(prob(0.6 + 0.5 + 0.1), "1.2");
        assert_eq!(prob(1.0 - 0.8), "0.2");
    }
}
