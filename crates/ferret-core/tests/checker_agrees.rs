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

/// The engine of `src`'s query `q`, which must check and build, after it
/// perceived one object.
fn perceived(src: &str) -> Engine {
    let d = Domain::parse(src).expect("checks");
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q)
        .try_build()
        .expect("the engine takes it");
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    e
}

fn first_decision(src: &str) -> Decision {
    perceived(src).next_decision()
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
    let mut e = perceived(&nested(999, 9));
    assert_eq!(e.evaluations(), 2 + 999 * 10);
    assert!(matches!(e.next_decision(), Decision::Check(_)));
    // 2 + 1 000·10 = 10 002 nodes: refused by the checker.
    assert!(Domain::parse(&nested(1000, 9)).is_err());
}

mod random_domains {
    //! On random domains built from a small grammar (complex features over
    //! two simple ones, nested junctions, generators, features used inside
    //! features, now and then an argument of the wrong kind or a constant),
    //! whatever the checker accepts the engine builds, and it makes its first
    //! decisions for a perceived object without an error.

    use ferret_core::{Decision, Engine, ObjectPercept, Observed, Vec2};
    use ferret_lang::Domain;
    use proptest::prelude::*;
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    const SIMPLE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
look-from(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
feature shape(?x : object) : {a, b} by look(?x);
feature mark(?x : object, ?l : location) by look-from(?x, ?l);
";

    fn expr(rng: &mut ChaCha8Rng, features: usize, depth: u32) -> String {
        let pick = rng.random_range(0..if depth == 0 { 5 } else { 8 });
        match pick {
            0 => "<shape(?x) = a>".into(),
            1 => "<shape(?x) = b>".into(),
            2 if features > 0 => format!("<f{}(?x)>", rng.random_range(0..features)),
            3 => format!(
                "(or for ?l in locations(?x, {}) : <mark(?x, ?l)>)",
                rng.random_range(1..5u32)
            ),
            // Now and then what the engine cannot bind: the checker must
            // refuse it.
            4 => ["<mark(?x, ?x)>", "<shape(gb-1) = a>", "<shape(?x) = c>"][rng.random_range(0..3)]
                .into(),
            5.. if depth > 0 => {
                let n = rng.random_range(1..4);
                let items: Vec<String> = (0..n).map(|_| expr(rng, features, depth - 1)).collect();
                let junction = if rng.random() { "and" } else { "or" };
                format!("({junction} {})", items.join(", "))
            }
            _ => "<shape(?x) = a>".into(),
        }
    }

    fn domain(seed: u64) -> String {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut src = SIMPLE.to_owned();
        let features = rng.random_range(0..5);
        for i in 0..features {
            let e = expr(&mut rng, i, 2);
            src += &format!("feature f{i}(?x : object) := {e};\n");
        }
        let e = expr(&mut rng, features, 3);
        src += &format!("query q = find(object(?x)):{e}.\n");
        src
    }

    /// The generator makes domains the checker accepts often enough for the
    /// property to mean something (counted over fixed seeds).
    #[test]
    fn most_random_domains_check() {
        let accepted = (0..400)
            .filter(|&s| Domain::parse(&domain(s)).is_ok())
            .count();
        assert!(accepted >= 100, "only {accepted} of 400 check");
        assert!(
            accepted < 400,
            "no domain is refused: the hostile atoms never appear"
        );
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]
        #[test]
        fn what_the_checker_accepts_the_engine_runs(seed in any::<u64>()) {
            let src = domain(seed);
            let Ok(domain) = Domain::parse(&src) else { return Ok(()) };
            let query = domain.query("q").expect("the query").clone();
            let fail = |e: ferret_core::EngineError| TestCaseError::fail(format!("{e}\n{src}"));
            let mut e = Engine::builder(domain, query).try_build().map_err(fail)?;
            e.perceive([ObjectPercept::new("o-1", "thing").at(Vec2::ZERO).into()])
                .map_err(fail)?;
            for _ in 0..4 {
                match e.next_decision() {
                    Decision::Check(c) => e.report(c.action, [c.answer(Observed::Undecided)]),
                    Decision::Explore(x) => e.report(x.action, []),
                    _ => break,
                }
                .map_err(fail)?;
            }
        }
    }
}
