//! The selection criteria on small hand-checked engine states: each
//! strategy's choice, `ratio`'s order and exact expected cost on the
//! issue's vectors, `utility`'s accept / give-up cases, the residual
//! formula's shape.

use std::sync::{Arc, Mutex};

use ferret_core::strategy::{self, Formula, LeafChoice, LeafPick, Ratio, Steer, Ties, Utility};
use ferret_core::{
    Decision, Engine, EngineConfig, FailedKind, ObjectPercept, Observation, Observed, Percept,
    Strategy, TieBreak, TraceEvent, Vec2,
};
use ferret_lang::Domain;

/// Five boolean tests x0..x4 on an object, each with its own action and
/// cost, and queries over them. Priors and costs are per vector: `tests`
/// gives (p, cost) for each test.
fn domain(tests: &[(f64, f64)], queries: &str) -> Domain {
    let mut text = String::new();
    for (i, (p, c)) in tests.iter().enumerate() {
        text.push_str(&format!(
            "t{i}(?o : object){{ robot-actions: (a{i}(?o)) }}\n\
             feature x{i}(?x : object) by t{i}(?x);\n\
             prior x{i}(?x) : {p};\n\
             cost a{i} = {c};\n"
        ));
    }
    text.push_str(queries);
    match Domain::parse(&text) {
        Ok(d) => d,
        Err(e) => panic!("the test domain does not check: {e:#?}\n{text}"),
    }
}

fn engine(d: &Domain, query: &str, strategy: Box<dyn Strategy>) -> Engine {
    let q = d.query(query).expect("query").clone();
    let config = EngineConfig {
        tie_break: TieBreak::First,
        ..EngineConfig::default()
    };
    Engine::builder(d.clone(), q)
        .config(config)
        .boxed_strategy(strategy)
        .build()
}

fn by_name(name: &str) -> Box<dyn Strategy> {
    strategy::by_name(name).unwrap_or_else(|| panic!("no strategy {name}"))
}

/// Runs one object `k` through the search with every test's true value
/// given by `truth`; returns the tests checked in order and their cost.
fn run(d: &Domain, query: &str, name: &str, truth: &[bool]) -> (Vec<String>, f64) {
    let mut e = engine(d, query, by_name(name));
    e.perceive([ObjectPercept::new("k", "thing").into()])
        .unwrap();
    let (mut order, mut cost) = (Vec::new(), 0.0);
    for _ in 0..32 {
        match e.next_decision() {
            Decision::Check(c) => {
                let i: usize = c.simple_feature[1..].parse().unwrap();
                order.push(c.simple_feature.clone());
                cost += c.cost;
                let seen = Observation::new(&c.simple_feature, &["k"], Observed::bool(truth[i]));
                e.report(c.action, [seen.into()]).unwrap();
            }
            _ => return (order, cost),
        }
    }
    panic!("no end")
}

/// The exact expected cost of strategy `name` on the single-object query:
/// the sum over all 2^N true assignments of P(x) · cost(x).
fn expected_cost(tests: &[(f64, f64)], query: &str, name: &str) -> f64 {
    let d = domain(tests, &format!("query q = find(object(?x)):{query}."));
    let n = tests.len();
    (0..1u32 << n)
        .map(|bits| {
            let truth: Vec<bool> = (0..n).map(|i| bits >> i & 1 == 1).collect();
            let p: f64 = (0..n)
                .map(|i| {
                    if truth[i] {
                        tests[i].0
                    } else {
                        1.0 - tests[i].0
                    }
                })
                .product();
            p * run(&d, "q", name, &truth).1
        })
        .sum()
}

const AND3: &str = "(and <x0(?x)>, <x1(?x)>, <x2(?x)>)";
const OR3: &str = "(or <x0(?x)>, <x1(?x)>, <x2(?x)>)";
const V3: [(f64, f64); 3] = [(0.9, 1.0), (0.5, 2.0), (0.2, 3.0)];

#[test]
fn ratio_orders_an_and_by_cost_over_one_minus_p_and_an_or_by_cost_over_p() {
    let d = domain(
        &V3,
        &format!("query and3 = find(object(?x)):{AND3}.\nquery or3 = find(object(?x)):{OR3}."),
    );
    // (strategy, query, true values, expected order)
    let table: &[(&str, &str, bool, &[&str])] = &[
        ("ratio", "and3", true, &["x2", "x1", "x0"]),
        ("lookahead", "and3", true, &["x2", "x1", "x0"]),
        ("paper-ordered", "and3", true, &["x2", "x1", "x0"]),
        ("paper", "and3", true, &["x0", "x1", "x2"]),
        ("nearest", "and3", true, &["x0", "x1", "x2"]),
        ("infogain", "and3", true, &["x2", "x1", "x0"]),
        ("ratio", "or3", false, &["x0", "x1", "x2"]),
        ("lookahead", "or3", false, &["x0", "x1", "x2"]),
        ("paper", "or3", false, &["x0", "x1", "x2"]),
    ];
    for &(name, query, value, want) in table {
        let (order, _) = run(&d, query, name, &[value; 3]);
        assert_eq!(order, want, "{name} on {query}");
    }
}

/// (tests, query, strategy, expected cost).
type Vector<'a> = (&'a [(f64, f64)], &'a str, &'a str, f64);

#[test]
fn exact_expected_costs_match_the_issue_vectors() {
    let k = [(0.6, 1.0), (0.7, 2.0), (0.9, 4.0), (0.8, 3.0), (0.5, 1.0)];
    let kq = "(or (and <x0(?x)>, <x1(?x)>), (and <x2(?x)>, <x3(?x)>), <x4(?x)>)";
    let w = [(0.9, 3.0), (0.9, 3.0), (0.8, 1.0)];
    let wq = "(or (and <x0(?x)>, <x1(?x)>), <x2(?x)>)";
    // (tests, query, strategy, expected cost)
    let table: &[Vector<'_>] = &[
        (&V3, AND3, "ratio", 3.5),
        (&V3, AND3, "paper", 4.15),
        (&V3, OR3, "ratio", 1.35),
        (&k, kq, "ratio", 3.898),
        (&k, kq, "paper", 7.358),
        (&w, wq, "ratio", 2.14),
        (&w, wq, "paper", 5.89),
        // Fixed costs: `lookahead` is `ratio`.
        (&V3, AND3, "lookahead", 3.5),
        (&V3, OR3, "lookahead", 1.35),
        (&k, kq, "lookahead", 3.898),
        (&w, wq, "lookahead", 2.14),
    ];
    for &(tests, query, name, want) in table {
        let got = expected_cost(tests, query, name);
        assert!(
            (got - want).abs() < 1e-9,
            "{name} on {query}: {got} != {want}"
        );
    }
}

#[test]
fn ratio_finishes_conjunctive_candidates_in_descending_p_over_cost() {
    // K3 (x4, 1/.5 = 2) before K1 (x0 then x1, 2.2/.42) before K2 (x3 then x2).
    let k = [(0.6, 1.0), (0.7, 2.0), (0.9, 4.0), (0.8, 3.0), (0.5, 1.0)];
    let d = domain(
        &k,
        "query q = find(object(?x)):(or (and <x0(?x)>, <x1(?x)>), (and <x2(?x)>, <x3(?x)>), <x4(?x)>).",
    );
    let truth = [true, false, true, true, false];
    let (order, cost) = run(&d, "q", "ratio", &truth);
    assert_eq!(order, ["x4", "x0", "x1", "x3", "x2"]);
    assert_eq!(cost, 1.0 + 1.0 + 2.0 + 3.0 + 4.0);
}

/// Objects `a` far and `b` near, each with one test of equal prior.
fn two_objects(name: &str) -> String {
    let d = domain(&[(0.9, 1.0)], "query one = find(object(?x)):(<x0(?x)>).");
    let mut e = engine(&d, "one", by_name(name));
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        ObjectPercept::new("a", "thing")
            .at(Vec2::new(10.0, 0.0))
            .into(),
        ObjectPercept::new("b", "thing")
            .at(Vec2::new(1.0, 0.0))
            .into(),
    ])
    .unwrap();
    match e.next_decision() {
        Decision::Check(c) => c.candidate,
        other => panic!("{other:?}"),
    }
}

#[test]
fn each_strategy_weighs_travel_as_documented() {
    // (strategy, candidate chosen): probabilities tie, so the paper's rules
    // take the first perceived; the cost-aware ones the near one.
    let table = [
        ("paper", "a"),
        ("paper-ordered", "a"),
        ("nearest", "b"),
        ("ratio", "b"),
        ("lookahead", "b"),
        ("infogain", "b"),
        ("utility", "b"),
        ("blackwell", "b"),
    ];
    for (name, want) in table {
        assert_eq!(two_objects(name), want, "{name}");
    }
    assert_eq!(strategy::NAMES.len(), table.len());
    for name in strategy::NAMES {
        assert_eq!(by_name(name).name(), *name);
    }
    assert!(strategy::by_name("no-such").is_none());
}

fn utility_decision(reward: f64, penalty: f64, p: f64, cost: f64) -> (Decision, Engine) {
    let d = domain(&[(p, cost)], "query one = find(object(?x)):(<x0(?x)>).");
    let rule = Utility { reward, penalty };
    let mut e = engine(&d, "one", Box::new(Steer::new(rule)));
    e.perceive([ObjectPercept::new("k", "thing").into()])
        .unwrap();
    (e.next_decision(), e)
}

#[test]
fn utility_checks_accepts_or_gives_up_as_documented() {
    // (R, F, p, c, expected): check when R·p − c beats accepting;
    // accept when P ≥ F/(R+F) and checking is not worth more; else give up.
    let table = [
        (100.0, 100.0, 0.9, 1.0, "check"), // EU 89 > A 80
        (1.0, 100.0, 0.2, 3.0, "give-up"), // R·p < c, A < 0
        (1.0, 0.1, 0.9, 3.0, "accept"),    // R·p < c, A = .89 ≥ 0
        (10.0, 1.0, 0.9, 5.0, "accept"),   // EU 4 < A 8.9
        (10.0, 10.0, 0.5, 1.0, "check"),   // EU 4 > A 0
    ];
    for (r, f, p, c, want) in table {
        let (decision, mut e) = utility_decision(r, f, p, c);
        let got = match &decision {
            Decision::Check(_) => "check",
            Decision::Accepted(a) => {
                assert_eq!(a.object, "k");
                assert!((a.confidence - p).abs() < 1e-12);
                "accept"
            }
            Decision::Failed(f) if f.kind == FailedKind::GaveUp => "give-up",
            other => panic!("{other:?}"),
        };
        assert_eq!(got, want, "R {r} F {f} p {p} c {c}");
        if want != "check" {
            assert!(decision.is_terminal() && decision.action().is_none());
            assert_eq!(e.next_decision(), decision, "a stop is final");
            let decided = e
                .trace()
                .iter()
                .filter(|t| matches!(t, TraceEvent::Decided { .. }))
                .count();
            assert_eq!(decided, 1, "traced once");
        }
    }
}

/// A probe: records the formula it is shown, then defers to `ratio`.
struct Probe(Arc<Mutex<Vec<String>>>);

impl LeafChoice for Probe {
    fn name(&self) -> &str {
        "probe"
    }
    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let mut s = formula.to_string();
        for (_, l) in formula.leaves() {
            s.push_str(&format!(
                " [{} p={} c={} site={:?} h={}]",
                l.label,
                l.p,
                l.cost,
                l.site,
                l.handle.id()
            ));
        }
        self.0.lock().unwrap().push(s);
        Ratio.choose_leaf(formula, ties)
    }
}

#[test]
fn the_formula_is_the_flattened_undecided_checkable_part() {
    let tests = [(0.9, 1.0), (0.5, 2.0), (0.2, 3.0), (0.6, 1.0), (0.7, 4.0)];
    let d = domain(
        &tests,
        "query q = find(object(?x)):(and <x0(?x)>, (and <x1(?x)>, (or <x2(?x)>, (or <x3(?x)>, <x4(?x)>)))).",
    );
    let seen = Arc::new(Mutex::new(Vec::new()));
    let mut e = engine(&d, "q", Box::new(Steer::new(Probe(seen.clone()))));
    e.perceive([ObjectPercept::new("k", "thing").into()])
        .unwrap();
    // Ratio order: x0 (1/.1 = 10), x1 (4), OR (...): x1 first.
    let mut answers = vec![("x1", true), ("x0", true), ("x3", false)];
    answers.reverse();
    while let Decision::Check(c) = e.next_decision() {
        let Some((want, value)) = answers.pop() else {
            break;
        };
        assert_eq!(c.simple_feature, want);
        let o = Observation::new(&c.simple_feature, &["k"], Observed::bool(value));
        e.report(c.action, [o.into()]).unwrap();
    }
    let seen = seen.lock().unwrap();
    let first = seen[0].split(" [").next().unwrap();
    assert_eq!(first, "k: (and x0(k), x1(k), (or x2(k), x3(k), x4(k)))");
    assert!(
        seen[0].contains("[x2(k) p=0.2 c=3 site=None h=5]"),
        "{}",
        seen[0]
    );
    let after: Vec<&str> = seen.iter().map(|s| s.split(" [").next().unwrap()).collect();
    assert_eq!(
        after,
        [
            "k: (and x0(k), x1(k), (or x2(k), x3(k), x4(k)))",
            "k: (and x0(k), (or x2(k), x3(k), x4(k)))",
            "k: (or x2(k), x3(k), x4(k))",
            "k: (or x2(k), x4(k))",
        ]
    );
}

#[test]
fn ratio_handles_degenerate_ratios_without_nan() {
    use ferret_core::strategy::ratio_key;
    // (cost, q, key): free first, impossible last, never NaN.
    let table = [
        (0.0, 0.0, 0.0),
        (0.0, 0.5, 0.0),
        (1.0, 0.0, f64::INFINITY),
        (1.0, -0.0, f64::INFINITY),
        (2.0, 0.5, 4.0),
    ];
    for (c, q, want) in table {
        assert_eq!(ratio_key(c, q), want, "ratio_key({c}, {q})");
    }
    // In an AND a certain test (p = 1, q = 0) goes last, a free one first;
    // in an OR an impossible one (p = 0) goes last.
    let tests = [(1.0, 1.0), (0.5, 1.0), (0.5, 0.0), (0.0, 1.0)];
    let d = domain(
        &tests,
        "query and = find(object(?x)):(and <x0(?x)>, <x1(?x)>, <x2(?x)>).\n\
         query or = find(object(?x)):(or <x3(?x)>, <x1(?x)>).",
    );
    assert_eq!(run(&d, "and", "ratio", &[true; 4]).0, ["x2", "x1", "x0"]);
    assert_eq!(run(&d, "or", "ratio", &[false; 4]).0, ["x1", "x3"]);
}
