//! Snapshots of checker diagnostics as a user sees them.

use ferret_lang::{Diagnostic, check, parse};

const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
sniff(?o : object){ robot-actions: (approach(?o);smell(?o)) }
feature shape(?x : object) : {cup, box, garbage-can} by look(?x);
feature smell(?x : object) : {ethanol, none} by sniff(?x);
feature marked(?x : object) by look(?x);
";

fn rendered(extra: &str) -> String {
    let src = format!("{BASE}{extra}");
    let file = parse(&src).expect("parses");
    let (domain, diags) = check(&file);
    assert!(!diags.is_empty(), "expected diagnostics for {extra}");
    assert_eq!(
        domain.is_none(),
        diags.iter().any(Diagnostic::is_error),
        "a domain exactly when there is no error"
    );
    diags
        .iter()
        .map(|d| d.render("test.fer", &src))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn unknown_feature_with_suggestion() {
    insta::assert_snapshot!(rendered(
        "query q = find(object(?x)):(and <shap(?x) = cup>, <marked(?x)>).\n"
    ));
}

#[test]
fn arity_with_declaration_label() {
    insta::assert_snapshot!(rendered(
        "query q = find(object(?x)):(<smell(?x, ?x) = ethanol>).\n"
    ));
}

#[test]
fn uncovered_conditional_prior() {
    insta::assert_snapshot!(rendered(
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8 };\n"
    ));
}

#[test]
fn recursive_features() {
    insta::assert_snapshot!(rendered(
        "feature a(?x : object) := (and <b(?x)>, <marked(?x)>);\n\
         feature b(?x : object) := (or <a(?x)>, <shape(?x) = cup>);\n"
    ));
}

#[test]
fn unused_cost_warning() {
    insta::assert_snapshot!(rendered("cost look-at = 2;\ncost jmup = 1;\n"));
}
