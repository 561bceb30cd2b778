//! Rendering diagnostics: ariadne text (snapshots) and JSON.

use ferret_lang::ast::Span;
use ferret_lang::{Diagnostic, DiagnosticKind, parse};
use proptest::prelude::*;
use serde_json::json;

const PAPER: &str = "domain kitchen;\n\
feature shape(?x : object) : {cup, garbage-can} by look-at(?x);\n\
query q = find(object(?x)):(and <colour(?x) = red>, <shape(?x) = cup>);\n";

fn span_of(src: &str, needle: &str) -> Span {
    let start = src.find(needle).expect("needle in source");
    Span::new(start, start + needle.len())
}

#[test]
fn a_syntax_error_renders_with_its_location() {
    let src = "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj;) }\n";
    let d = &parse(src).unwrap_err()[0];
    let text = d.render("paper.fer", src);
    assert!(text.starts_with(
        "paper.fer:1:67: error[syntax]: expected `)` after the arguments of `smell`, found `;`\n"
    ));
    insta::assert_snapshot!("syntax_error", text);
}

#[test]
fn a_checker_style_error_with_a_label_and_help() {
    let d = Diagnostic::error(
        DiagnosticKind::UnknownFeature,
        span_of(PAPER, "colour"),
        "unknown feature `colour`",
    )
    .with_label(span_of(PAPER, "shape"), "did you mean this feature?")
    .with_help("declare it with `feature colour(?x : object) : {...} by ...;`");
    let text = d.render("paper.fer", PAPER);
    assert!(text.starts_with("paper.fer:3:34: error[unknown-feature]: unknown feature `colour`\n"));
    insta::assert_snapshot!("unknown_feature", text);
}

#[test]
fn a_warning() {
    let d = Diagnostic::warning(
        DiagnosticKind::Unused,
        span_of(PAPER, "domain kitchen;"),
        "the domain declares no template",
    );
    let text = d.render("paper.fer", PAPER);
    assert!(text.starts_with("paper.fer:1:1: warning[unused]: the domain declares no template\n"));
    insta::assert_snapshot!("warning", text);
}

#[test]
fn an_error_at_the_end_of_input() {
    let src = "cost approach = 4";
    let d = &parse(src).unwrap_err()[0];
    insta::assert_snapshot!("end_of_input", d.render("costs.fer", src));
}

#[test]
fn columns_count_characters_not_bytes() {
    let src = "// café ☕\ncost é = 1;";
    let d = &parse(src).unwrap_err()[0];
    assert_eq!(d.message, "unexpected character `é`");
    let text = d.render("u.fer", src);
    assert!(text.starts_with("u.fer:2:6: error[syntax]"), "{text}");
    insta::assert_snapshot!("unicode", text);
    let j = d.to_json("u.fer", src);
    assert_eq!((&j["line"], &j["column"]), (&json!(2), &json!(6)));
    assert_eq!((&j["end_line"], &j["end_column"]), (&json!(2), &json!(7)));
}

#[test]
fn json_has_every_field() {
    let d = Diagnostic::error(
        DiagnosticKind::Duplicate,
        span_of(PAPER, "find(object(?x))"),
        "the query `q` is declared twice",
    )
    .with_label(Span::new(0, 6), "first declared here")
    .with_help("rename one of them");
    assert_eq!(
        d.to_json("paper.fer", PAPER),
        json!({
            "file": "paper.fer",
            "line": 3,
            "column": 11,
            "end_line": 3,
            "end_column": 27,
            "severity": "error",
            "code": "duplicate",
            "message": "the query `q` is declared twice",
            "labels": [{"line": 1, "column": 1, "message": "first declared here"}],
            "help": "rename one of them",
        })
    );
    let w = Diagnostic::warning(DiagnosticKind::Unused, Span::new(16, 95), "unused");
    let j = w.to_json("paper.fer", PAPER);
    assert_eq!(j["severity"], "warning");
    assert_eq!(j["help"], serde_json::Value::Null);
    assert_eq!(j["labels"], json!([]));
    // A span over several lines.
    assert_eq!((&j["line"], &j["column"]), (&json!(2), &json!(1)));
    assert_eq!((&j["end_line"], &j["end_column"]), (&json!(3), &json!(16)));
}

#[test]
fn spans_past_the_end_are_clamped() {
    let src = "domain k;\n";
    let d = Diagnostic::error(DiagnosticKind::Syntax, Span::new(500, 900), "far away")
        .with_label(Span::new(7, 3000), "also far");
    let j = d.to_json("k.fer", src);
    // At the end of the last line, not on the empty line after it.
    assert_eq!((&j["line"], &j["column"]), (&json!(1), &json!(10)));
    assert_eq!(
        j["labels"][0],
        json!({"line": 1, "column": 8, "message": "also far"})
    );
    let text = d.render("k.fer", src);
    assert!(
        text.starts_with("k.fer:1:10: error[syntax]: far away\n"),
        "{text}"
    );
    insta::assert_snapshot!("clamped", text);
    // An empty source, and a span inside a multi-byte character.
    let _ = d.render("empty.fer", "");
    let d = Diagnostic::error(DiagnosticKind::Syntax, Span::new(1, 2), "inside é");
    assert_eq!(d.to_json("e.fer", "é")["column"], json!(1));
    assert!(d.render("e.fer", "é").starts_with("e.fer:1:1: "));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn rendering_never_panics(
        src in "(.|\n){0,40}",
        start in 0usize..60,
        len in 0usize..60,
        label in (0usize..60, 0usize..60),
        help in prop::option::of("[a-z ]{0,10}"),
    ) {
        let mut d = Diagnostic::error(DiagnosticKind::Syntax, Span::new(start, start + len), "m")
            .with_label(Span::new(label.0, label.1), "l");
        d.help = help;
        let text = d.render("p.fer", &src);
        prop_assert!(text.starts_with("p.fer:"));
        let j = d.to_json("p.fer", &src);
        prop_assert!(j["line"].as_u64().unwrap() >= 1);
        prop_assert!(j["end_line"].as_u64() >= j["line"].as_u64());
    }
}
