//! What the checker accepts, the engine builds and runs: the deepest query
//! the checker lets through (`MAX_NESTING` levels, with a generator at the
//! bottom) and the largest generator (`MAX_LOCATIONS`) give a first check.

use ferret_core::{Decision, Engine, ObjectPercept};
use ferret_lang::{Domain, MAX_LOCATIONS, MAX_NESTING};

const BASE: &str = "\
look-for-mark(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
";

/// A chain of `n` features over a generator of `count` locations: the
/// query `<c{n-1}(?x)>` nests 2·n levels (each feature's use and its `and`,
/// the generator in c0 one more, less the missing `and` of c0).
fn chain(n: usize, count: u32) -> String {
    let mut s = format!(
        "{BASE}feature c0(?x : object) := (or for ?l in locations(?x, {count}) : <observed-mark(?x, ?l)>);\n"
    );
    for i in 1..n {
        s.push_str(&format!(
            "feature c{i}(?x : object) := (and <c{}(?x)>);\n",
            i - 1
        ));
    }
    s.push_str(&format!("query q = find(object(?x)):(<c{}(?x)>).", n - 1));
    s
}

fn first_decision(src: &str) -> Decision {
    let d = Domain::parse(src).expect("checks");
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q)
        .try_build()
        .expect("the engine takes it");
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    e.next_decision()
}

#[test]
fn the_deepest_accepted_query_runs() {
    // 2·32 = 64 = MAX_NESTING levels: accepted and run.
    assert_eq!(MAX_NESTING, 64);
    assert!(matches!(first_decision(&chain(32, 3)), Decision::Check(_)));
    // One feature more is refused by the checker, not by the engine.
    assert!(Domain::parse(&chain(33, 3)).is_err());
}

#[test]
fn the_largest_accepted_generator_runs() {
    let Decision::Check(c) = first_decision(&chain(1, MAX_LOCATIONS)) else {
        panic!("expected a check")
    };
    // A look at the object from one of its generated locations.
    assert_eq!(c.args.len(), 2);
    assert_eq!(c.args[0], "gb-1");
    assert!(c.args[1].starts_with("gb-1/l"), "{:?}", c.args);
    assert!(Domain::parse(&chain(1, MAX_LOCATIONS + 1)).is_err());
}

/// Two nested generators of `a` and `b` locations under one feature: the
/// tree has 1 (the candidate's root) + 1 (the outer generator's `or`, which
/// is also `c0`'s node) + a·(1 + b) nodes (each outer location an `or` over
/// `b` leaves).
fn nested(a: u32, b: u32) -> String {
    format!(
        "{BASE}feature c0(?x : object) := (or for ?l in locations(?x, {a}) : \
         (or for ?m in locations(?x, {b}) : <observed-mark(?x, ?m)>));\n\
         query q = find(object(?x)):(<c0(?x)>)."
    )
}

#[test]
fn the_largest_accepted_tree_is_built_with_the_nodes_the_checker_counted() {
    use ferret_lang::MAX_TREE_NODES;
    assert_eq!(MAX_TREE_NODES, 10_000);
    // 2 + 999·10 = 9 992 nodes: accepted, and the engine evaluates exactly
    // that many nodes when the first object is perceived.
    let d = Domain::parse(&nested(999, 9)).expect("checks");
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q)
        .try_build()
        .expect("the engine takes it");
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    assert_eq!(e.evaluations(), 2 + 999 * 10);
    assert!(matches!(e.next_decision(), Decision::Check(_)));
    // 2 + 1 000·10 = 10 002 nodes: refused by the checker.
    assert!(Domain::parse(&nested(1000, 9)).is_err());
}
