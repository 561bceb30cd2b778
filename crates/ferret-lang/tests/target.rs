//! The target model: `target unique;` / `target independent;`, parsed,
//! printed, checked and resolved into [`TargetModel`].

use ferret_lang::ast::{Item, TargetKind};
use ferret_lang::model::{FeatureKind, TargetModel};
use ferret_lang::{DiagnosticKind as K, Domain, check, parse, print};

const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
feature shape(?x : object) : {cup, box} by look(?x);
query a-cup = find(object(?x)):(<shape(?x) = cup>).
";

fn domain(extra: &str) -> Domain {
    Domain::parse(&format!("{BASE}{extra}")).unwrap_or_else(|d| panic!("{d:#?}"))
}

#[test]
fn both_words_parse_and_resolve() {
    for (word, kind, model) in [
        ("unique", TargetKind::Unique, TargetModel::Unique),
        (
            "independent",
            TargetKind::Independent,
            TargetModel::Independent,
        ),
    ] {
        let src = format!("target {word};");
        let file = parse(&src).unwrap();
        let [Item::Target(t)] = file.items.as_slice() else {
            panic!("{file:#?}")
        };
        assert_eq!(t.kind, kind);
        assert_eq!(&src[t.kind_span.start..t.kind_span.end], word);
        assert_eq!((t.span.start, t.span.end), (0, src.len()));
        assert_eq!(domain(&src).target(), model);
        // Anywhere in the file, in any layout.
        let d = Domain::parse(&format!("target\n  {word} ;\n{BASE}")).unwrap();
        assert_eq!(d.target(), model);
    }
}

#[test]
fn without_a_target_item_the_candidates_are_independent() {
    assert_eq!(domain("").target(), TargetModel::Independent);
    assert_eq!(TargetModel::default(), TargetModel::Independent);
}

#[test]
fn targets_print_canonically_and_round_trip() {
    let file = parse("target   unique ;\ntarget/* c */independent;").unwrap();
    let printed = print(&file);
    assert_eq!(printed, "target unique;\ntarget independent;\n");
    assert_eq!(parse(&printed), Ok(file));
}

#[test]
fn a_second_target_is_a_duplicate_pointing_at_the_first() {
    let src = format!("{BASE}target unique;\ntarget unique;\n");
    let errs = Domain::parse(&src).unwrap_err();
    assert_eq!(errs.len(), 1, "{errs:#?}");
    let d = &errs[0];
    assert_eq!(d.kind, K::Duplicate);
    assert!(d.is_error());
    assert_eq!(d.message, "the target model is declared twice");
    let second = src.rfind("target unique;").unwrap();
    assert_eq!(
        (d.span.start, &src[d.span.start..d.span.end]),
        (second, "target unique;")
    );
    let [(first, note)] = d.labels.as_slice() else {
        panic!("{d:#?}")
    };
    assert_eq!(note, "first declared here");
    assert_eq!(first.start, BASE.len());
    assert_eq!(&src[first.start..first.end], "target unique;");
    assert_eq!(
        d.help.as_deref(),
        Some("keep one `target` item: `target unique;` or `target independent;`")
    );
}

#[test]
fn a_wrong_word_names_the_two_allowed_ones() {
    for (src, found, at) in [
        ("target several;", "`several`", 7),
        ("target Unique;", "`Unique`", 7),
        ("target 1;", "`1`", 7),
        ("target ?x;", "`?x`", 7),
        ("target ;", "`;`", 7),
        ("target", "end of input", 6),
    ] {
        let errs = parse(src).unwrap_err();
        assert_eq!(errs.len(), 1, "{src:?}: {errs:#?}");
        let d = &errs[0];
        assert_eq!(d.kind, K::Syntax);
        assert_eq!(
            d.message,
            format!("expected `unique` or `independent` after `target`, found {found}"),
            "for {src:?}"
        );
        assert_eq!(d.span.start, at, "for {src:?}");
        assert_eq!(
            d.help.as_deref(),
            Some(
                "`target unique;` says exactly one object in the world matches; \
                 `target independent;` (the default) looks for any object that matches"
            )
        );
    }
    let d = &parse("target unique").unwrap_err()[0];
    assert_eq!(
        d.message,
        "expected `;` after `target unique`, found end of input"
    );
}

#[test]
fn parsing_resumes_after_a_bad_target() {
    let src = "target several;\ncost a = ;\ntarget unique;\n";
    let messages: Vec<String> = parse(src)
        .unwrap_err()
        .into_iter()
        .map(|d| d.message)
        .collect();
    assert_eq!(
        messages,
        [
            "expected `unique` or `independent` after `target`, found `several`",
            "expected the cost (a number) after `=`, found `;`",
        ]
    );
}

#[test]
fn target_is_still_an_ordinary_identifier() {
    let src = "\
target(?o : object){ robot-actions: (target(?o)) }
feature target(?x : object) : {target, unique} by target(?x);
prior target(?x) = target : 0.3;
cost target = 2;
sensor target { tpr: 0.9, fpr: 0.05 };
query target = find(target(?x)):(<target(?x) = target>).
target unique;
";
    let d = Domain::parse(src).unwrap_or_else(|e| panic!("{e:#?}"));
    assert_eq!(d.target(), TargetModel::Unique);
    let t = d.template_id("target").unwrap();
    assert_eq!(d.template(t).actions()[0].name(), "target");
    let f = d.feature(d.feature_id("target").unwrap());
    let FeatureKind::Simple(s) = &f.kind() else {
        panic!("{f:#?}")
    };
    assert_eq!(s.values(), ["target", "unique"]);
    assert_eq!(d.query("target").unwrap().class(), "target");
    assert_eq!(d.cost("target"), 2.0);
    assert!(d.sensor(t).at(None).tpr == 0.9);
    // And the printed file reads back the same.
    let file = parse(src).unwrap();
    assert_eq!(parse(&print(&file)), Ok(file.clone()));
    assert!(check(&file).1.is_empty());
}
