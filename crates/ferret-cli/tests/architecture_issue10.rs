//! Two architecture invariants of issue 10 (ARCHITECTURE.md) that no other
//! test states as such: the engine stays geometry-free (coverage is a
//! number the world reports; ferret-core names nothing of the simulator's
//! map), and `CheckMode::Perfect` is still the paper's engine (it never
//! re-reads a decided fact, so it neither verifies an answer nor recovers
//! a rejected candidate, and answers at confidence 1 whatever
//! `accept_answer` and `recover_floor` say).

use std::collections::BTreeSet;
use std::fs;

use crate::common;
use common::{root, rs_files};

use ferret_core::{
    CheckMode, Decision, Engine, EngineConfig, ObjectPercept, Observed, Percept, TieBreak,
};
use ferret_lang::Domain;

/// The identifiers of `text`, comments left out (a doc comment may say
/// "the map frame"; code may not use the map).
fn identifiers(text: &str) -> BTreeSet<String> {
    text.lines()
        .map(|l| l.split_once("//").map_or(l, |(code, _)| code))
        .flat_map(|l| l.split(|c: char| !(c.is_alphanumeric() || c == '_')))
        .filter(|w| !w.is_empty())
        .map(str::to_owned)
        .collect()
}

/// Architecture invariant: the engine is geometry-free. Its code names none
/// of the simulator's geometry: the map, its cells and walls, line of
/// sight, paths, sector floors, the coverage plan. Coverage reaches it as a
/// number (`Percept::Coverage`), and so do path lengths, by place name
/// (`Percept::PathCosts`); that it cannot depend on ferret-sim is
/// `dependencies_run_one_way` in `architecture.rs`.
#[test]
fn the_engine_sees_no_map() {
    // The simulator's geometry, by the names ferret-sim gives it.
    // (`Viewpoint` is not among them: the engine's own observation
    // locations of an object are points, `belief::Viewpoint`.)
    const GEOMETRY: [&str; 16] = [
        "ferret_sim",
        "Grid",
        "Cell",
        "Nav",
        "PathCache",
        "Scenario",
        "World",
        "cell",
        "cells",
        "walls",
        "line_of_sight",
        "walk_cells",
        "cell_within_avoiding",
        "floors",
        "Plan",
        "Progress",
    ];
    let mut files = Vec::new();
    rs_files(&root().join("crates/ferret-core/src"), &mut files);
    assert!(files.len() > 20, "only {} files read", files.len());
    for path in files {
        let words = identifiers(&fs::read_to_string(&path).expect("a source file"));
        for word in GEOMETRY {
            assert!(
                !words.contains(word),
                "{} names the simulator's geometry: `{word}`",
                path.display()
            );
        }
    }
}

/// The reader of [`the_engine_sees_no_map`] finds a name in code and not in
/// a comment, so that test can fail.
#[test]
fn the_geometry_reader_sees_code_not_comments() {
    let words = identifiers("let g: Grid = x; // a World\n/// the Scenario\n");
    assert!(words.contains("Grid"));
    assert!(!words.contains("World"));
    assert!(!words.contains("Scenario"));
}

/// A marked gas bottle; every template has an imperfect sensor model,
/// which the paper-faithful engine ignores.
const DOMAIN: &str = r#"
shape-of(?o : object){ robot-actions: (look-at(?o)) }
look-for-mark(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature shape(?x : object) : {gas-bottle, box} by shape-of(?x);
prior shape(?x) = gas-bottle : 0.7;
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
prior observed-mark(?x, ?l) : 0.5;
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
sensor shape-of { tpr: 0.98, fpr: 0.005 };
sensor look-for-mark { tpr: 0.85, fpr: 0.002 };
query marked-gas-bottle = find(object(?x)):(and <shape(?x) = gas-bottle>, <marked(?x)>).
"#;

/// What one search did: its decisions in order, and whether a fact that
/// already had a decided reading was checked again.
#[derive(Debug, PartialEq)]
struct Run {
    decisions: Vec<Decision>,
    reread: bool,
}

/// Drives a search on objects `a` and `b`, answering the k-th check with
/// symbol `readings[k % len]`: 0 undecided, 1 the feature holds (shape
/// gas-bottle, mark seen), 2 it does not (shape box, no mark).
fn run(config: EngineConfig, readings: &[u8]) -> Run {
    let d = Domain::parse(DOMAIN).expect("domain checks");
    let q = d.query("marked-gas-bottle").expect("query").clone();
    let mut e: Engine = Engine::builder(d, q).seed(3).config(config).build();
    e.perceive(["a", "b"].map(|id| Percept::from(ObjectPercept::new(id, "thing"))))
        .expect("percepts");
    let mut decided = BTreeSet::new();
    let mut out = Run {
        decisions: Vec::new(),
        reread: false,
    };
    // 2 objects, 4 facts each, at most 10 decided readings and 3 undecided
    // tries per fact: far more than any search here can take.
    for k in 0..200 {
        let d = e.next_decision();
        out.decisions.push(d.clone());
        let Decision::Check(c) = d else {
            assert!(d.is_terminal(), "{d:?}");
            return out;
        };
        let fact = (c.simple_feature.clone(), c.args.clone());
        out.reread |= decided.contains(&fact);
        let symbol = readings[k % readings.len()];
        let value = match (c.simple_feature.as_str(), symbol) {
            (_, 0) => Observed::Undecided,
            ("shape", s) => Observed::Value(if s == 1 { "gas-bottle" } else { "box" }.into()),
            (_, s) => Observed::bool(s == 1),
        };
        if symbol != 0 {
            decided.insert(fact);
        }
        e.report(c.action, [c.answer(value)]).expect("report");
    }
    panic!("the search did not end: {readings:?}")
}

/// Every sequence of `len` symbols of {0, 1, 2}, in order.
fn sequences(len: u32) -> impl Iterator<Item = Vec<u8>> {
    (0..3u32.pow(len)).map(move |mut n| {
        (0..len)
            .map(|_| {
                let s = (n % 3) as u8;
                n /= 3;
                s
            })
            .collect()
    })
}

/// Architecture invariant: `CheckMode::Perfect` is the paper's engine.
/// Over every sequence of 6 readings (729 searches), it never checks a
/// fact again once it has a decided reading (so it never re-opens a leaf,
/// neither to verify an answer nor to recover a candidate), its answers
/// come at confidence 1, and it makes exactly the same decisions whether
/// answer-level acceptance and recovery are on (the defaults) or off
/// (`accept_answer` 0, `recover_floor` 1). The same readings under
/// `CheckMode::Bayes` do re-read decided facts, so the check can fail.
#[test]
fn perfect_checks_never_reopen_verify_or_recover() {
    let perfect = EngineConfig {
        tie_break: TieBreak::First,
        ..EngineConfig::paper()
    };
    let off = EngineConfig {
        accept_answer: 0.0,
        recover_floor: 1.0,
        ..perfect.clone()
    };
    let bayes = EngineConfig {
        check_mode: CheckMode::Bayes,
        ..perfect.clone()
    };
    assert!(perfect.accept_answer > 0.0 && perfect.recover_floor < 1.0);
    let (mut found, mut bayes_rereads) = (0, 0);
    for readings in sequences(6) {
        let on = run(perfect.clone(), &readings);
        assert!(!on.reread, "{readings:?}: a decided fact was read again");
        for d in &on.decisions {
            if let Decision::Found(f) = d {
                assert_eq!(f.confidence, 1.0, "{readings:?}");
                found += 1;
            }
        }
        assert_eq!(on, run(off.clone(), &readings), "{readings:?}");
        bayes_rereads += usize::from(run(bayes.clone(), &readings).reread);
    }
    assert!(found > 0, "no search found the object");
    assert!(
        bayes_rereads > 0,
        "Bayes never re-read a fact: the check is vacuous"
    );
}
