//! One bad snippet per static check: the kind, the message and the text
//! under the primary span of the diagnostic it produces.

use ferret_lang::ast::{FeatureBody, Item};
use ferret_lang::{Diagnostic, DiagnosticKind as K, Severity, check, parse};

/// A small valid domain every snippet is appended to.
const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
sniff(?o : object){ robot-actions: (approach(?o);smell(?o)) }
feature shape(?x : object) : {cup, box, garbage-can} by look(?x);
feature smell(?x : object) : {ethanol, none} by sniff(?x);
feature marked(?x : object) by look(?x);
feature container(?x : object) := (or <shape(?x) = cup>, <shape(?x) = garbage-can>);
";

struct Case {
    snippet: &'static str,
    kind: K,
    severity: Severity,
    message: &'static str,
    span_text: &'static str,
}

const fn err(
    snippet: &'static str,
    kind: K,
    message: &'static str,
    span_text: &'static str,
) -> Case {
    Case {
        snippet,
        kind,
        severity: Severity::Error,
        message,
        span_text,
    }
}

const fn warn(snippet: &'static str, message: &'static str, span_text: &'static str) -> Case {
    Case {
        snippet,
        kind: K::Unused,
        severity: Severity::Warning,
        message,
        span_text,
    }
}

const fn warn_k(
    snippet: &'static str,
    kind: K,
    message: &'static str,
    span_text: &'static str,
) -> Case {
    Case {
        snippet,
        kind,
        severity: Severity::Warning,
        message,
        span_text,
    }
}

const CASES: &[Case] = &[
    // Unknown names.
    err(
        "query q = find(object(?x)):(<colour(?x) = red>).",
        K::UnknownFeature,
        "unknown feature `colour`",
        "colour",
    ),
    err(
        "prior colour(?x) = red : 0.1;",
        K::UnknownFeature,
        "unknown feature `colour`",
        "colour",
    ),
    err(
        "feature size(?x : object) : {big, small} by measure(?x);",
        K::UnknownTemplate,
        "unknown template `measure`",
        "measure",
    ),
    err(
        "query q = find(object(?x)):(<shape(?x) = bowl>).",
        K::UnknownValue,
        "unknown value `bowl` for feature `shape`",
        "bowl",
    ),
    err(
        "query q = find(object(?x)):(<marked(?x) = yes>).",
        K::UnknownValue,
        "unknown value `yes` for feature `marked`",
        "yes",
    ),
    err(
        "query q = find(object(?x)):(<shape(?x)>).",
        K::UnknownValue,
        "feature `shape` is not boolean: say which value is asked for",
        "<shape(?x)>",
    ),
    err(
        "prior smell(?x) = beer : 0.1;",
        K::UnknownValue,
        "unknown value `beer` for feature `smell`",
        "beer",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { bowl: 0.5, otherwise: 0.1 };",
        K::UnknownValue,
        "unknown value `bowl` for feature `shape`",
        "bowl",
    ),
    err(
        "feature holds(?x : object) = ?v := (<shape(?x) = ?v>);\n\
         query q = find(object(?x)):(<holds(?x) = tea>).",
        K::UnknownValue,
        "unknown value `tea` for feature `holds`",
        "tea",
    ),
    err(
        "feature m(?x : object) := (or for ?l in places(?x) : <marked(?x)>);",
        K::UnknownGenerator,
        "unknown generator `places`",
        "places",
    ),
    // Arity.
    err(
        "query q = find(object(?x)):(<smell(?x, ?x) = ethanol>).",
        K::WrongArity,
        "feature `smell` takes 1 argument, given 2",
        "smell",
    ),
    err(
        "feature f(?x : object) by sniff(?x, ?x);",
        K::WrongArity,
        "template `sniff` takes 1 argument, given 2",
        "sniff",
    ),
    err(
        "feature m(?x : object) := (or for ?l in locations(?x, 3, 4) : <marked(?x)>);",
        K::WrongArity,
        "generator `locations` takes 1 or 2 arguments, given 3",
        "locations",
    ),
    err(
        "prior smell(?x, ?y) = ethanol : 0.1;",
        K::WrongArity,
        "feature `smell` takes 1 argument, given 2",
        "smell",
    ),
    // Unbound variables, in each place variables are bound.
    err(
        "go(?o : object){ robot-actions: (move-to(?l)) }\nfeature g(?x : object) by go(?x);",
        K::UnboundVariable,
        "variable `?l` is not bound here; bound: ?o",
        "?l",
    ),
    err(
        "feature g(?x : object) by look(?y);",
        K::UnboundVariable,
        "variable `?y` is not bound here; bound: ?x",
        "?y",
    ),
    err(
        "feature c(?x : object) = ?v := (and <shape(?y) = cup>);",
        K::UnboundVariable,
        "variable `?y` is not bound here; bound: ?x, ?v",
        "?y",
    ),
    err(
        "feature m(?x : object) := (or for ?l in locations(?x) : <shape(?k) = cup>);",
        K::UnboundVariable,
        "variable `?k` is not bound here; bound: ?x, ?l",
        "?k",
    ),
    err(
        "query q = find(object(?x)):(<marked(?y)>).",
        K::UnboundVariable,
        "variable `?y` is not bound here; bound: ?x",
        "?y",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?y) { otherwise: 0.1 };",
        K::UnboundVariable,
        "variable `?y` is not bound here; bound: ?x",
        "?y",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { otherwise: 0.1 };\nprior smell(?x) = none given marked(?x) { true: 0.5, false: 0.4 };",
        K::Invalid,
        "priors of `smell` are conditioned on different features, `shape` and `marked`",
        "smell",
    ),
    // Probabilities.
    err(
        "prior marked(?x) : 1.2;",
        K::ProbabilityOutOfRange,
        "probability 1.2 is outside [0, 1]",
        "1.2",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { cup: 1.5, otherwise: 0.1 };",
        K::ProbabilityOutOfRange,
        "probability 1.5 is outside [0, 1]",
        "1.5",
    ),
    err(
        "prior shape(?x) = cup : 0.6;\nprior shape(?x) = box : 0.5;",
        K::ProbabilityOutOfRange,
        "unconditional priors of `shape` sum to 1.1, more than 1",
        "shape",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3 };",
        K::UncoveredCase,
        "conditional prior of `smell` given `shape` does not cover `box`; add a case or `otherwise`",
        "shape",
    ),
    // Conditioning features.
    err(
        "prior smell(?x) = ethanol given container(?x) { true: 0.8, otherwise: 0.1 };",
        K::Invalid,
        "conditioning feature `container` must be a simple feature, but it is complex",
        "container",
    ),
    // Several conditioning facts: one value of each per case.
    err(
        "prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, cup: 0.5, otherwise: 0.1 };",
        K::WrongArity,
        "this case gives 1 value, but the prior is conditioned on 2 features",
        "cup: 0.5",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, (box, false): 0.1 };",
        K::UncoveredCase,
        "conditional prior of `smell` given `shape`, `marked` does not cover `(cup, false)`, `(box, true)`, `(garbage-can, true)`, `(garbage-can, false)`; add a case or `otherwise`",
        "shape",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, maybe): 0.8, otherwise: 0.1 };",
        K::UnknownValue,
        "unknown value `maybe` for feature `marked`",
        "maybe",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, (cup, true): 0.7, otherwise: 0.1 };",
        K::Duplicate,
        "case `(cup, true)` is given twice",
        "(cup, true): 0.7",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x), shape(?x) { otherwise: 0.1 };",
        K::Duplicate,
        "the prior is conditioned on `shape` twice",
        "shape",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, otherwise: 0.1 };\n\
         prior smell(?x) = none given shape(?x) { cup: 0.1, otherwise: 0.5 };",
        K::Invalid,
        "priors of `smell` are conditioned on different features, `shape`, `marked` and `shape`",
        "smell",
    ),
    // Cycles of conditioning (a chain without one is fine).
    err(
        "prior marked(?x) given smell(?x) { ethanol: 0.5, otherwise: 0.1 };\n\
         prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, otherwise: 0.1 };",
        K::PriorCycle,
        "the prior of `smell` is conditioned on itself: smell -> marked -> smell",
        "marked",
    ),
    err(
        "prior shape(?x) = cup given marked(?x) { true: 0.5, false: 0.2 };\n\
         prior marked(?x) given smell(?x) { ethanol: 0.5, otherwise: 0.1 };\n\
         prior smell(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.1 };",
        K::PriorCycle,
        "the prior of `shape` is conditioned on itself: shape -> marked -> smell -> shape",
        "marked",
    ),
    err(
        "feature smell3(?x : object) : {ethanol, garbage, none} by sniff(?x);\n\
         prior smell3(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.1 };\n\
         prior smell3(?x) = garbage given shape(?x) { cup: 0.5, otherwise: 0.1 };",
        K::ProbabilityOutOfRange,
        "priors of `smell3` sum to 1.3 when `shape` is `cup`, more than 1",
        "smell3",
    ),
    // Recursion.
    err(
        "feature a(?x : object) := (and <b(?x)>, <marked(?x)>);\n\
         feature b(?x : object) := (or <a(?x)>, <marked(?x)>);",
        K::RecursiveFeature,
        "complex feature `a` is defined in terms of itself: a -> b -> a",
        "a",
    ),
    err(
        "feature self(?x : object) := (and <self(?x)>);",
        K::RecursiveFeature,
        "complex feature `self` is defined in terms of itself: self -> self",
        "self",
    ),
    // Duplicates.
    err(
        "feature shape(?x : object) by look(?x);",
        K::Duplicate,
        "feature `shape` is declared twice",
        "shape",
    ),
    err(
        "look(?o : object){ robot-actions: (look-at(?o)) }",
        K::Duplicate,
        "template `look` is declared twice",
        "look",
    ),
    err(
        "query q = find(object(?x)):(<marked(?x)>).\nquery q = find(object(?x)):(<container(?x)>).",
        K::Duplicate,
        "query `q` is declared twice",
        "q",
    ),
    err(
        "prior shape(?x) = cup : 0.2;\nprior shape(?x) = cup : 0.3;",
        K::Duplicate,
        "duplicate prior for `shape` = `cup`",
        "shape",
    ),
    err(
        "prior marked(?x) : 0.2;\nprior marked(?x) = false : 0.7;",
        K::Duplicate,
        "duplicate prior for `marked`",
        "marked",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8, cup: 0.3, otherwise: 0.1 };",
        K::Duplicate,
        "case `cup` is given twice",
        "cup",
    ),
    err(
        "prior smell(?x) = ethanol given shape(?x) { otherwise: 0.8, otherwise: 0.3 };",
        K::Duplicate,
        "`otherwise` is given twice",
        "otherwise: 0.3",
    ),
    err(
        "feature g(?x : object, ?x : object) by look(?x);",
        K::Duplicate,
        "parameter `?x` is declared twice",
        "?x",
    ),
    err(
        "feature colour(?x : object) : {red, blue, red} by look(?x);",
        K::Duplicate,
        "value `red` is listed twice",
        "red",
    ),
    err(
        "feature m(?x : object) := (or for ?x in locations(?x) : <marked(?x)>);",
        K::Duplicate,
        "variable `?x` is already bound here",
        "?x",
    ),
    err(
        "cost look-at = 1;\ncost look-at = 2;",
        K::Duplicate,
        "cost of `look-at` is declared twice",
        "look-at",
    ),
    err(
        "domain a;\ndomain b;",
        K::Duplicate,
        "the domain name is declared twice",
        "b",
    ),
    err(
        "feature c(?x : object) = ?x := (<shape(?x) = cup>);",
        K::Duplicate,
        "value variable `?x` is also a parameter",
        "?x",
    ),
    // Invalid declarations.
    err(
        "prior container(?x) : 0.5;",
        K::Invalid,
        "prior on complex feature `container`: priors are given for simple features only",
        "container",
    ),
    err(
        "query q = find(object(?x)):(<container(?x) = false>).",
        K::Invalid,
        "complex feature `container` has no value parameter, so it cannot be asked for `false`",
        "false",
    ),
    err(
        "query q = find(object(?x)):(<shape(?x) = 3>).",
        K::Invalid,
        "number `3` cannot be a feature value",
        "3",
    ),
    err(
        "feature m(?x : object) := (or for ?l in locations(?x, 0) : <marked(?x)>);",
        K::Invalid,
        "the number of locations must be a positive integer, given 0",
        "0",
    ),
    err(
        "feature m(?x : object) := (or for ?l in locations(?x, 2.5) : <marked(?x)>);",
        K::Invalid,
        "the number of locations must be a positive integer, given 2.5",
        "2.5",
    ),
    err(
        "feature c(?x : object) = ?v := (<shape(?x) = ?x>);",
        K::Invalid,
        "variable `?x` cannot stand for a value here",
        "?x",
    ),
    err(
        "prior smell(?x) = ethanol given smell(?x) { otherwise: 0.1 };",
        K::Invalid,
        "the prior of `smell` cannot be conditioned on `smell` itself",
        "smell",
    ),
    // Sensors.
    err(
        "sensor lok { tpr: 0.9, fpr: 0.1 };",
        K::UnknownTemplate,
        "unknown template `lok`",
        "lok",
    ),
    err(
        "sensor look { tpr: 0.9, fpr: 1.1 };",
        K::ProbabilityOutOfRange,
        "probability 1.1 is outside [0, 1]",
        "1.1",
    ),
    err(
        "sensor look { tpr: 0.9, fpr: 0.1, undecided: 2 };",
        K::ProbabilityOutOfRange,
        "probability 2 is outside [0, 1]",
        "2",
    ),
    err(
        "sensor look { tpr: 0.9, fpr: 0.06 };",
        K::ProbabilityOutOfRange,
        "sensor `look` reads feature `shape` (3 values): tpr + 2·fpr = 1.02, more than 1",
        "{ tpr: 0.9, fpr: 0.06 }",
    ),
    err(
        "sensor sniff { tpr: 0.9, fpr: 0.1 };\nsensor sniff { tpr: 0.8, fpr: 0.1 };",
        K::Duplicate,
        "the sensor of template `sniff` is declared twice",
        "sniff",
    ),
    err(
        "sensor sniff { when distance <= 1 { tpr: 0.9, fpr: 0.1 }, when distance >= 1 { tpr: 0.8, fpr: 0.1 } };",
        K::OverlappingBands,
        "band `distance >= 1` overlaps band `distance <= 1` of sensor `sniff`",
        "distance >= 1",
    ),
    err(
        "sensor sniff { when distance <= 1 { tpr: 0.9, fpr: 0.1 }, when 2 <= distance { tpr: 0.8, fpr: 0.1 } };",
        K::UncoveredDistance,
        "sensor `sniff` gives no rates for distances `1 < distance < 2`",
        "sniff",
    ),
    err(
        "sensor sniff { when distance < 1 { tpr: 0.9, fpr: 0.1 } };",
        K::UncoveredDistance,
        "sensor `sniff` gives no rates for distances `distance >= 1`",
        "sniff",
    ),
    err(
        "sensor sniff { when 2 < distance < 1 { tpr: 0.9, fpr: 0.1 }, otherwise { tpr: 0.8, fpr: 0.1 } };",
        K::Invalid,
        "band `2 < distance < 1` holds no distance",
        "2 < distance < 1",
    ),
    err(
        "sensor sniff { otherwise { tpr: 0.9, fpr: 0.1 }, otherwise { tpr: 0.8, fpr: 0.1 } };",
        K::Duplicate,
        "sensor `sniff` has two `otherwise` cases",
        "otherwise { tpr: 0.8, fpr: 0.1 }",
    ),
    warn_k(
        "sensor sniff { tpr: 0.3, fpr: 0.3 };",
        K::UninformativeSensor,
        "sensor `sniff` is no better than chance: fpr 0.3 is not below tpr 0.3",
        "{ tpr: 0.3, fpr: 0.3 }",
    ),
    warn_k(
        "sensor sniff { tpr: 0.9, fpr: 0.1, undecided: 1 };",
        K::UninformativeSensor,
        "sensor `sniff` is always undecided",
        "{ tpr: 0.9, fpr: 0.1, undecided: 1 }",
    ),
    // Target.
    err(
        "target unique;\ntarget independent;",
        K::Duplicate,
        "the target model is declared twice",
        "target independent;",
    ),
    // Warnings.
    warn(
        "cost jump = 3;",
        "no template uses robot action `jump`, so its cost is never paid",
        "jump",
    ),
    warn(
        "unused(?o : object){ robot-actions: (look-at(?o)) }",
        "template `unused` is not used by any feature",
        "unused",
    ),
    // What the engine cannot bind, and the language's limits.
    err(
        "query q = find(object(?x)):(<shape(cup) = cup>).",
        K::WrongType,
        "`cup` is a constant where `shape` needs a variable: the first argument is the object the feature is about, bound by the query",
        "cup",
    ),
    err(
        "feature m(?x : object) := (or for ?l in locations(?x, 5000) : <marked(?x)>);",
        K::Limit,
        "5000 locations per object is past the limit of 1000 (MAX_LOCATIONS)",
        "5000",
    ),
];

fn diagnostics(src: &str) -> Result<(bool, Vec<Diagnostic>), Vec<Diagnostic>> {
    let file = parse(src)?;
    let (domain, diags) = check(&file);
    Ok((domain.is_some(), diags))
}

#[test]
fn base_is_clean() {
    let (ok, diags) = diagnostics(BASE).expect("BASE parses");
    assert!(ok && diags.is_empty(), "{diags:#?}");
}

#[test]
fn each_check_reports_kind_message_and_span() {
    let mut failures = Vec::new();
    for case in CASES {
        let src = format!("{BASE}{}\n", case.snippet);
        let diags = match diagnostics(&src) {
            Ok(r) => r,
            Err(syntax) => {
                failures.push(format!("{}\n  does not parse: {syntax:?}", case.snippet));
                continue;
            }
        };
        let (ok, diags) = diags;
        if diags.len() != 1 {
            failures.push(format!(
                "{}\n  expected exactly one diagnostic, got {}: {:#?}",
                case.snippet,
                diags.len(),
                diags
            ));
            continue;
        }
        let d = &diags[0];
        let text = src.get(d.span.start..d.span.end).unwrap_or("<bad span>");
        let snippet_start = BASE.len();
        if d.kind != case.kind
            || d.severity != case.severity
            || d.message != case.message
            || text != case.span_text
            || d.span.start < snippet_start
        {
            failures.push(format!(
                "{}\n  expected {:?} {:?} {:?} at {:?}\n  got      {:?} {:?} {:?} at {:?} ({:?})",
                case.snippet,
                case.severity,
                case.kind,
                case.message,
                case.span_text,
                d.severity,
                d.kind,
                d.message,
                text,
                d.span
            ));
        }
        // Errors reject the file; warnings do not.
        if ok != (case.severity == Severity::Warning) {
            failures.push(format!(
                "{}\n  domain produced: {ok}, severity {:?}",
                case.snippet, case.severity
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_diagnostic_kind_of_the_checker_has_a_case() {
    let kinds = [
        K::UnknownFeature,
        K::UnknownTemplate,
        K::UnknownValue,
        K::UnknownGenerator,
        K::WrongArity,
        K::UnboundVariable,
        K::ProbabilityOutOfRange,
        K::UncoveredCase,
        K::RecursiveFeature,
        K::PriorCycle,
        K::Duplicate,
        K::Invalid,
        K::Unused,
        K::OverlappingBands,
        K::UncoveredDistance,
        K::UninformativeSensor,
        K::WrongType,
        K::Limit,
    ];
    for k in kinds {
        assert!(CASES.iter().any(|c| c.kind == k), "no case for {k:?}");
    }
}

/// Declarations without parameters cannot be written in the grammar, but an
/// AST built by hand may hold them: the checker rejects them.
#[test]
fn features_and_templates_without_parameters_are_invalid() {
    let mut file = parse(BASE).expect("BASE parses");
    for item in &mut file.items {
        match item {
            Item::Template(t) if t.name.text == "look" => t.params.clear(),
            Item::Feature(f) if f.name.text == "marked" => {
                f.params.clear();
                if let FeatureBody::Simple { by, .. } = &mut f.body {
                    by.args.clear();
                }
            }
            _ => {}
        }
    }
    let (domain, diags) = check(&file);
    assert!(domain.is_none());
    let messages: Vec<(K, &str, &str)> = diags
        .iter()
        .map(|d| (d.kind, d.message.as_str(), &BASE[d.span.start..d.span.end]))
        .collect();
    assert!(
        messages.contains(&(K::Invalid, "template `look` has no parameters", "look")),
        "{messages:#?}"
    );
    assert!(
        messages.contains(&(K::Invalid, "feature `marked` has no parameters", "marked")),
        "{messages:#?}"
    );
}

#[test]
fn checking_continues_after_errors() {
    let src = format!(
        "{BASE}query q = find(object(?x)):(and <colour(?x)>, <shape(?y) = bowl>, <smell(?x) = beer>).\n\
         prior marked(?x) : 2;\n\
         feature a(?x : object) := (and <a(?x)>);\n"
    );
    let file = parse(&src).expect("parses");
    let (domain, diags) = check(&file);
    assert!(domain.is_none());
    let kinds: Vec<K> = diags.iter().map(|d| d.kind).collect();
    assert_eq!(
        kinds,
        [
            K::UnknownFeature,
            K::UnboundVariable,
            K::UnknownValue,
            K::UnknownValue,
            K::ProbabilityOutOfRange,
            K::RecursiveFeature,
        ],
        "{diags:#?}"
    );
    // Ordered by position.
    assert!(diags.windows(2).all(|w| w[0].span.start <= w[1].span.start));
}

#[test]
fn labels_and_help_point_at_the_declaration() {
    let src = format!("{BASE}feature shape(?x : object) by look(?x);\n");
    let (_, diags) = check(&parse(&src).unwrap());
    let d = &diags[0];
    assert_eq!(d.labels.len(), 1);
    let (span, note) = &d.labels[0];
    assert_eq!(note, "first declared here");
    assert_eq!(&src[span.start..span.end], "shape");
    assert!(span.start < BASE.len());

    let src = format!("{BASE}query q = find(object(?x)):(<shap(?x) = cup>).\n");
    let (_, diags) = check(&parse(&src).unwrap());
    assert_eq!(diags[0].help.as_deref(), Some("did you mean `shape`?"));

    let src = format!("{BASE}query q = find(object(?x)):(<marked(?x) = yes>).\n");
    let (_, diags) = check(&parse(&src).unwrap());
    assert_eq!(
        diags[0].help.as_deref(),
        Some("`marked` is boolean: its values are `true` and `false`")
    );
}
