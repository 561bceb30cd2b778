//! Where-priors, `prior in-sector(?x, SECTOR) ...;`: what parses, what the
//! checker accepts (with the probabilities resolved, worked by hand) and
//! what it refuses (kind, message, the text under the span, line:column).

use ferret_lang::{Diagnostic, DiagnosticKind as K, Domain, parse, print};

/// A small valid domain every snippet is appended to: shape has priors
/// cup .5, box .3, so garbage-can gets the .2 left.
const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
feature shape(?x : object) : {cup, box, garbage-can} by look(?x);
feature colour(?x : object) : {red, blue} by look(?x);
feature marked(?x : object) by look(?x);
feature seen-at(?x : object, ?l : location) : {yes, no} by look(?x);
feature smell(?x : object) : {ethanol, none} by look(?x);
prior shape(?x) = cup : 0.5;
prior shape(?x) = box : 0.3;
prior smell(?x) = ethanol given shape(?x) { cup: 0.6, otherwise: 0.1 };
";

/// (snippet, per where-prior: sector, conditioned on shape?, P for cup,
/// box, garbage-can, and unknown shape). Expected values by hand.
#[test]
fn accepted_where_priors_resolve_as_written() {
    type Want = (&'static str, bool, [f64; 4]);
    let cases: &[(&str, &[Want])] = &[
        ("", &[]),
        (
            "prior in-sector(?x, kitchen) : 0.3;",
            &[("kitchen", false, [0.3, 0.3, 0.3, 0.3])],
        ),
        (
            // unknown: .5 · .6 + .3 · .2 + .2 · .2 = .4
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };",
            &[("kitchen", true, [0.6, 0.2, 0.2, 0.4])],
        ),
        (
            // unknown: .5 · .1 + .3 · .7 + .2 · .3 = .32
            "prior in-sector(?y, office) given shape(?y) { box: 0.7, garbage-can: 0.3, cup: 0.1 };",
            &[("office", true, [0.1, 0.7, 0.3, 0.32])],
        ),
        (
            // Sums per value: cup .6 + .4 = 1, box .2 + .4, garbage-can .2 + .4.
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };
             prior in-sector(?x, hall) : 0.4;",
            &[
                ("kitchen", true, [0.6, 0.2, 0.2, 0.4]),
                ("hall", false, [0.4, 0.4, 0.4, 0.4]),
            ],
        ),
        (
            // A sector's name may be any identifier, a feature's included.
            "prior in-sector(?x, shape) : 1;",
            &[("shape", false, [1.0; 4])],
        ),
    ];
    let shape = Domain::parse(BASE).unwrap().feature_id("shape");
    for (snippet, want) in cases {
        let src = format!("{BASE}{snippet}");
        let d = Domain::parse(&src).unwrap_or_else(|e| panic!("{snippet}: {e:#?}"));
        let got: Vec<(String, bool, [f64; 4])> = d
            .where_priors()
            .iter()
            .map(|w| {
                let p = |v| w.probability(v);
                (
                    w.sector().to_owned(),
                    w.on() == shape,
                    [p(Some(0)), p(Some(1)), p(Some(2)), p(None)],
                )
            })
            .collect();
        assert_eq!(got.len(), want.len(), "{snippet}");
        for ((gs, gon, gp), (ws, won, wp)) in got.iter().zip(want.iter()) {
            assert_eq!((gs.as_str(), gon), (*ws, won), "{snippet}");
            for (g, w) in gp.iter().zip(wp) {
                assert!((g - w).abs() < 1e-12, "{snippet}: {gp:?} vs {wp:?}");
            }
        }
    }
}

fn errors(src: &str) -> Vec<Diagnostic> {
    match Domain::parse(src) {
        Ok(_) => panic!("accepted: {src}"),
        Err(d) => d.into_iter().filter(Diagnostic::is_error).collect(),
    }
}

/// One bad where-prior per row: the first error's kind, a part of its
/// message, and the text under its span.
#[test]
fn refused_where_priors_say_where_and_why() {
    let cases: &[(&str, K, &str, &str)] = &[
        (
            "prior in-sector(?x, kitchen) : 1.5;",
            K::ProbabilityOutOfRange,
            "probability 1.5 is outside [0, 1]",
            "1.5",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 2, otherwise: 0 };",
            K::ProbabilityOutOfRange,
            "probability 2 is outside [0, 1]",
            "2",
        ),
        (
            "prior in-sector(?x, kitchen) : 0.3;\nprior in-sector(?x, kitchen) : 0.2;",
            K::Duplicate,
            "the where-prior of sector `kitchen` is declared twice",
            "kitchen",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?y) { cup: 0.6, otherwise: 0.2 };",
            K::UnboundVariable,
            "`?y`",
            "?y",
        ),
        (
            "prior in-sector(?x, kitchen) given colour(?x) { reed: 0.6, otherwise: 0.2 };",
            K::UnknownValue,
            "unknown value `reed` for feature `colour`",
            "reed",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, cup: 0.2, otherwise: 0 };",
            K::Duplicate,
            "case `cup` is given twice",
            "cup",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6 };",
            K::UncoveredCase,
            "does not cover `box`, `garbage-can`",
            "shape",
        ),
        (
            "prior in-sector(?x, kitchen) given size(?x) { cup: 0.6 };",
            K::UnknownFeature,
            "unknown feature `size`",
            "size",
        ),
        (
            "prior in-sector(?x, kitchen) given marked(?x) { true: 0.6, false: 0.1 };",
            K::Invalid,
            "`marked` is boolean",
            "marked",
        ),
        (
            "prior in-sector(?x, kitchen) given seen-at(?x, ?x) { yes: 0.6, no: 0.1 };",
            K::Invalid,
            "`seen-at` takes several arguments",
            "seen-at",
        ),
        (
            "feature both(?x : object) := (and <shape(?x) = cup>, <marked(?x)>);
             prior in-sector(?x, kitchen) given both(?x) { true: 0.6 };",
            K::Invalid,
            "must be a simple feature",
            "both",
        ),
        (
            "prior in-sector(?x, kitchen) given smell(?x) { ethanol: 0.6, otherwise: 0.1 };",
            K::Invalid,
            "unconditional priors, but its prior is conditional",
            "smell",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.1 };
             prior in-sector(?x, hall) given colour(?x) { red: 0.6, otherwise: 0.1 };",
            K::Invalid,
            "conditioned on one feature: `colour` here, `shape` before",
            "colour",
        ),
        (
            // cup: .6 + .5 = 1.1 (box and garbage-can: .2 + .5, fine).
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };
             prior in-sector(?x, hall) : 0.5;",
            K::ProbabilityOutOfRange,
            "the where-priors for `shape` = `cup` sum to 1.1, past 1",
            "in-sector",
        ),
        (
            "prior in-sector(?x, a) given shape(?x) { otherwise: 0.6 };
             prior in-sector(?x, b) given shape(?x) { otherwise: 0.6 };",
            K::ProbabilityOutOfRange,
            "`shape` = `cup` sum to 1.2, past 1 (and for 2 other values)",
            "in-sector",
        ),
        (
            "prior in-sector(?x, a) : 0.7;\nprior in-sector(?x, b) : 0.4;",
            K::ProbabilityOutOfRange,
            "the where-priors over the sectors sum to 1.1, past 1",
            "in-sector",
        ),
        (
            "feature in-sector(?x : object) by look(?x);",
            K::Invalid,
            "`in-sector` is a built-in name",
            "in-sector",
        ),
    ];
    for (snippet, kind, message, span_text) in cases {
        let src = format!("{BASE}{snippet}");
        let errs = errors(&src);
        let e = &errs[0];
        assert_eq!(e.kind, *kind, "{snippet}: {errs:#?}");
        assert!(e.message.contains(message), "{snippet}: {}", e.message);
        assert_eq!(&src[e.span.start..e.span.end], *span_text, "{snippet}");
        // Rendered with its line and column.
        let (line, col) = ferret_lang::line_col(&src, e.span.start);
        let shown = e.render("d.fer", &src);
        assert!(
            shown.starts_with(&format!("d.fer:{line}:{col}: error")),
            "{shown}"
        );
    }
}

/// Syntax: what the parser refuses, with what it expected.
#[test]
fn malformed_where_priors_are_syntax_errors() {
    let cases: &[(&str, &str)] = &[
        (
            "prior in-sector(kitchen, ?x) : 0.3;",
            "expected the object variable",
        ),
        ("prior in-sector(?x) : 0.3;", "expected `,` and a sector"),
        ("prior in-sector(?x, ?y) : 0.3;", "expected a sector name"),
        ("prior in-sector(?x, kitchen, hall) : 0.3;", "expected `)`"),
        (
            "prior in-sector(?x, kitchen) = cup : 0.3;",
            "expected `:` or `given`",
        ),
        ("prior in-sector(?x, kitchen) : 0.3", "expected `;`"),
    ];
    for (src, want) in cases {
        let diags = parse(src).expect_err(src);
        assert_eq!(diags[0].kind, K::Syntax, "{src}");
        assert!(
            diags[0].message.contains(want),
            "{src}: {}",
            diags[0].message
        );
    }
}

/// Printed in canonical form and read back to the same tree.
#[test]
fn where_priors_print_and_parse_back() {
    let cases = [
        (
            "prior   in-sector( ?x ,kitchen ):0.3 ;",
            "prior in-sector(?x, kitchen) : 0.3;\n",
        ),
        (
            "prior in-sector(?x, kitchen) given shape(?x) {cup:0.6,otherwise:0.2};",
            "prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };\n",
        ),
    ];
    for (src, canonical) in cases {
        let file = parse(src).unwrap();
        assert_eq!(print(&file), canonical);
        assert_eq!(parse(canonical).unwrap(), file);
    }
}

/// Past `MAX_WHERE_PRIORS` a domain is refused, naming the limit.
#[test]
fn the_number_of_where_priors_is_limited() {
    let n = ferret_lang::MAX_WHERE_PRIORS;
    let ok: String = (0..n)
        .map(|i| format!("prior in-sector(?x, s{i}) : 0;\n"))
        .collect();
    assert!(Domain::parse(&format!("{BASE}{ok}")).is_ok());
    let over = format!("{BASE}{ok}prior in-sector(?x, last) : 0;\n");
    let errs = errors(&over);
    assert_eq!(errs[0].kind, K::Limit);
    assert!(
        errs[0].message.contains("MAX_WHERE_PRIORS"),
        "{}",
        errs[0].message
    );
}
