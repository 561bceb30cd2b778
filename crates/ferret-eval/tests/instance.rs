//! Parsing and validation of instances: the issue's example, declaration
//! order, flattening, round trips, and one case per error kind.

use crate::common;

use common::{and, close, inst, or, t, wire};
use ferret_eval::{
    Instance, InstanceErrorKind as K, NodeKind, Optimum, SolveErrorKind, SolveOptions, State,
    evaluate, policy, solve,
};

const ISSUE_EXAMPLE: &str = r#"{"start": [0.0, 0.0],
 "tests": {"x0": {"p": 0.9, "cost": 3.0, "at": [4.0, 0.0]}, "x1": {"p": 0.9, "cost": 3.0}, "x2": {"p": 0.8, "cost": 1.0}},
 "candidates": [{"name": "K1", "feature": {"and": [{"test": "x0"}, {"test": "x1"}]}},
                {"name": "K2", "feature": {"test": "x2"}}]}"#;

#[test]
fn the_issue_example_parses_and_solves() {
    let i = Instance::from_json(ISSUE_EXAMPLE).unwrap();
    assert_eq!(i.start(), Some([0.0, 0.0]));
    assert_eq!(i.tests().len(), 3);
    assert_eq!(i.test(i.test_id("x0").unwrap()).at(), Some([4.0, 0.0]));
    assert_eq!(i.positions(), 2);
    // x2 first (1), then if it fails (.2): x1 (no travel, 3), then x0 (4 + 3):
    // 1 + .2·(3 + .9·7) = 2.86; x0 before x1 would cost 1 + .2·(7 + .9·3) = 2.94.
    let o = Optimum::solve(&i).unwrap().cost();
    assert!(close(o, 2.86), "{o}");
}

#[test]
fn declaration_order_of_tests_is_kept_and_breaks_ties() {
    let json = r#"{"tests": {"zeta": {"p": 0.5, "cost": 1}, "alpha": {"p": 0.5, "cost": 1}},
        "candidates": [{"name": "K", "feature": {"or": [{"test": "alpha"}, {"test": "zeta"}]}}]}"#;
    let i = Instance::from_json(json).unwrap();
    let names: Vec<&str> = i.tests().iter().map(|t| t.name()).collect();
    assert_eq!(names, ["zeta", "alpha"]);
    // `nearest` ties on step cost: the first declared test, zeta.
    assert_eq!(i.test(policy::nearest(&State::initial(&i))).name(), "zeta");
    // `paper` ties on probability among children: the first child, alpha.
    assert_eq!(i.test(policy::paper(&State::initial(&i))).name(), "alpha");
    // Serialising keeps the order too.
    let again = Instance::from_json(&i.to_json()).unwrap();
    assert_eq!(again, i);
    assert!(i.to_json().find("zeta").unwrap() < i.to_json().find("alpha").unwrap());
}

#[test]
fn nested_junctions_are_flattened_and_single_children_collapsed() {
    let i = inst(
        &[0.5; 5],
        &[1.0; 5],
        vec![and(vec![
            and(vec![t(0), t(1)]),
            or(vec![t(2)]),
            and(vec![or(vec![t(3), or(vec![t(4)])])]),
        ])],
    );
    let root = i.node(i.candidates()[0].root());
    assert_eq!(root.kind(), NodeKind::And);
    let kinds: Vec<NodeKind> = root.children().iter().map(|&c| i.node(c).kind()).collect();
    assert_eq!(
        kinds[..3],
        [0, 1, 2].map(|k| NodeKind::Test(i.test_id(&format!("x{k}")).unwrap()))
    );
    assert_eq!(kinds[3], NodeKind::Or);
    assert_eq!(i.node(root.children()[3]).children().len(), 2);
    let flat = inst(
        &[0.5; 5],
        &[1.0; 5],
        vec![and(vec![t(0), t(1), t(2), or(vec![t(3), t(4)])])],
    );
    assert_eq!(i.to_wire(), flat.to_wire());
}

#[test]
fn round_trip_through_json() {
    let i = Instance::from_json(ISSUE_EXAMPLE).unwrap();
    assert_eq!(Instance::from_json(&i.to_json()).unwrap(), i);
}

#[test]
fn invalid_instances_are_refused_with_their_kind() {
    let tests = r#""tests": {"a": {"p": 0.5, "cost": 1}, "b": {"p": 0.5, "cost": 1}}"#;
    let cand = |f: &str| format!(r#"{{{tests}, "candidates": [{{"name": "K", "feature": {f}}}]}}"#);
    let cases: Vec<(String, K, &str)> = vec![
        ("not json".into(), K::Json, "expected"),
        (r#"{"tests": {}}"#.into(), K::Json, "candidates"),
        (cand(r#"{"test": "a", "extra": 1}"#), K::Json, "column"),
        (cand(r#"{"xor": []}"#), K::Json, "unknown field `xor`"),
        (
            r#"{"tests": {"a": {"p": 1.5, "cost": 1}}, "candidates": [{"name": "K", "feature": {"test": "a"}}]}"#.into(),
            K::ProbabilityOutOfRange,
            "tests.a.p: p = 1.5",
        ),
        (
            r#"{"tests": {"a": {"p": 0.5, "cost": -1}}, "candidates": [{"name": "K", "feature": {"test": "a"}}]}"#.into(),
            K::InvalidCost,
            "tests.a.cost: cost = -1 is negative",
        ),
        (
            r#"{"start": [0, 1e999], "tests": {"a": {"p": 0.5, "cost": 1}}, "candidates": [{"name": "K", "feature": {"test": "a"}}]}"#.into(),
            K::Json,
            "",
        ),
        (
            r#"{"tests": {"a": {"p": 0.5, "cost": 1}, "a": {"p": 0.5, "cost": 2}}, "candidates": [{"name": "K", "feature": {"test": "a"}}]}"#.into(),
            K::DuplicateTest,
            "`a`",
        ),
        (
            r#"{"tests": {"": {"p": 0.5, "cost": 1}}, "candidates": [{"name": "K", "feature": {"test": ""}}]}"#.into(),
            K::EmptyName,
            "test",
        ),
        (cand(r#"{"test": "c"}"#), K::UnknownTest, "`c`"),
        (cand(r#"{"or": []}"#), K::EmptyJunction, "`or`"),
        (cand(r#"{"and": [{"test": "a"}, {"and": []}]}"#), K::EmptyJunction, "`and`"),
        (format!(r#"{{{tests}, "candidates": []}}"#), K::NoCandidates, "empty"),
        (
            format!(
                r#"{{{tests}, "candidates": [{{"name": "K", "feature": {{"test": "a"}}}}, {{"name": "K", "feature": {{"test": "b"}}}}]}}"#
            ),
            K::DuplicateCandidate,
            "`K`",
        ),
    ];
    for (json, kind, needle) in cases {
        let e = Instance::from_json(&json).expect_err(&json);
        assert_eq!(e.kind(), kind, "{json}: {e}");
        assert!(e.to_string().contains(needle), "{json}: {e}");
    }
    // Non-finite values cannot be written in JSON; through the wire types they are refused.
    let mut w = wire(&[0.5], &[f64::NAN], vec![t(0)]);
    assert_eq!(
        Instance::from_wire(w.clone()).unwrap_err().kind(),
        K::InvalidCost
    );
    w.tests.0[0].1.cost = 1.0;
    w.tests.0[0].1.at = Some([f64::INFINITY, 0.0]);
    assert_eq!(
        Instance::from_wire(w.clone()).unwrap_err().kind(),
        K::InvalidPosition
    );
    w.tests.0[0].1.at = None;
    w.tests.0[0].1.p = f64::NAN;
    assert_eq!(
        Instance::from_wire(w).unwrap_err().kind(),
        K::ProbabilityOutOfRange
    );
    // Too many tests for the solver's masks: the message says what fits.
    let n = Instance::MAX_TESTS + 1;
    let e = Instance::from_wire(wire(&vec![0.5; n], &vec![1.0; n], vec![t(0)])).unwrap_err();
    assert_eq!(e.kind(), K::TooManyTests);
    assert!(e.message().contains("at most 64"), "{e}");
}

#[test]
fn unused_tests_are_never_performed() {
    let i = inst(&[0.5, 0.5], &[1.0, 1.0], vec![t(1)]);
    assert_eq!(i.leaf(i.test_id("x0").unwrap()), None);
    assert!(!State::initial(&i).is_relevant(i.test_id("x0").unwrap()));
    assert!(close(solve(&i).unwrap().opt, 1.0));
}

#[test]
fn a_state_space_beyond_the_budget_is_a_clear_error() {
    let i = inst(&[0.5; 12], &[1.0; 12], vec![and((0..12).map(t).collect())]);
    let opts = SolveOptions { memory_bytes: 4096 };
    let e = Optimum::solve_with(&i, opts).err().expect("too large");
    assert_eq!(e.kind(), SolveErrorKind::TooLarge);
    assert!(e.message().contains("12 tests"), "{e}");
    // Within the default budget it solves: an AND of 12 fair tests of cost
    // 1 costs 1 + .5 + ... + .5^11 = 2 (1 − .5^12) in any order.
    let o = Optimum::solve(&i).unwrap().cost();
    assert!(close(o, 2.0 * (1.0 - 0.5f64.powi(12))), "{o}");
}

#[test]
fn a_policy_choosing_an_irrelevant_test_is_an_error() {
    let i = inst(&[0.5, 0.5], &[1.0, 1.0], vec![and(vec![t(0), t(1)])]);
    let x0 = i.test_id("x0").unwrap();
    let e = evaluate(&i, &mut |_| x0).unwrap_err();
    assert_eq!(e.kind(), SolveErrorKind::InvalidChoice);
    assert!(e.message().contains("`x0`"), "{e}");
}

#[test]
fn report_json_is_ordered_and_complete() {
    let i = Instance::from_json(ISSUE_EXAMPLE).unwrap();
    let r = solve(&i).unwrap();
    let json = r.to_json();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(close(v["opt"].as_f64().unwrap(), r.opt));
    assert!(close(v["lower_bound"].as_f64().unwrap(), r.lower_bound));
    assert_eq!(v["states"].as_u64().unwrap() as usize, r.states);
    // The engine's default is named, and priced among the strategies.
    assert_eq!(v["default"], "lookahead");
    assert!(v["strategies"]["lookahead"].as_f64().is_some(), "{json}");
    let mut last = json.find("\"strategies\"").unwrap();
    for name in ferret_eval::STRATEGIES {
        assert!(
            close(
                v["strategies"][name].as_f64().unwrap(),
                r.strategy(name).unwrap()
            ),
            "{name}"
        );
        let at = json.find(&format!("\"{name}\":")).unwrap();
        assert!(at > last, "{name} out of order in {json}");
        last = at;
    }
}

/// Found by the `instance` fuzz target (docs/reliability.md): serde_json's
/// default float reader is off by one unit in the last place on some
/// decimals (`0.9888888888888889` read as `...888`), so an instance did not
/// load as written, and writing it back and reading it again changed it. The expected values are Rust's own
/// correctly rounded `str::parse::<f64>`, a second reader.
#[test]
fn probabilities_and_costs_load_as_the_nearest_double_and_round_trip_exactly() {
    let texts = [
        "0.98888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888888",
        "0.9888888888888888",
        "0.9888888888888889",
        "0.1000000000000000055511151231257827021181583404541015625",
        "0.30000000000000004",
        "2.2250738585072011e-308",
    ];
    for p in texts {
        let json = format!(
            r#"{{"tests": {{"x0": {{"p": {p}, "cost": {p}}}}}, "candidates": [{{"name": "K", "feature": {{"test": "x0"}}}}]}}"#
        );
        let expected: f64 = p.parse().unwrap();
        let i = Instance::from_json(&json).unwrap();
        let test = i.test(i.test_id("x0").unwrap());
        assert_eq!(test.p().to_bits(), expected.to_bits(), "p = {p}");
        assert_eq!(test.cost().to_bits(), expected.to_bits(), "cost = {p}");
        let written = i.to_json();
        let again = Instance::from_json(&written).unwrap();
        assert_eq!(again.to_json(), written, "p = {p}");
        let back = again.test(again.test_id("x0").unwrap());
        assert_eq!(
            back.p().to_bits(),
            expected.to_bits(),
            "p = {p} after a round trip"
        );
    }
}

/// A test may appear in several leaves, of one candidate or of several
/// (a shared test); every leaf is kept, in declaration order.
#[test]
fn shared_tests_are_accepted_with_every_leaf() {
    let cases = [
        (
            r#"[{"name": "K", "feature": {"and": [{"test": "a"}, {"or": [{"test": "a"}, {"test": "b"}]}]}}]"#,
            2,
            1,
        ),
        (
            r#"[{"name": "K", "feature": {"test": "a"}}, {"name": "L", "feature": {"and": [{"test": "a"}, {"test": "b"}]}}]"#,
            2,
            1,
        ),
        (
            r#"[{"name": "K", "feature": {"test": "a"}}, {"name": "L", "feature": {"test": "b"}}]"#,
            1,
            1,
        ),
    ];
    for (cands, a_leaves, b_leaves) in cases {
        let json = format!(
            r#"{{"tests": {{"a": {{"p": 0.5, "cost": 1}}, "b": {{"p": 0.5, "cost": 1}}}}, "candidates": {cands}}}"#
        );
        let i = Instance::from_json(&json).unwrap_or_else(|e| panic!("{json}: {e}"));
        let (a, b) = (i.test_id("a").unwrap(), i.test_id("b").unwrap());
        assert_eq!(i.leaves(a).len(), a_leaves, "{json}");
        assert_eq!(i.leaves(b).len(), b_leaves, "{json}");
        assert_eq!(i.leaf(a), i.leaves(a).first().copied(), "{json}");
        assert_eq!(i.has_shared_tests(), a_leaves > 1, "{json}");
        // Round trip keeps both leaves.
        assert_eq!(Instance::from_json(&i.to_json()).unwrap(), i, "{json}");
    }
}

/// An instance with shared tests holds at most 32 tests (its states are
/// keyed by σ in 64 bits); a read-once one keeps the limit of 64.
#[test]
fn shared_tests_limit_the_instance_to_32_tests() {
    for (n, shared, ok) in [(32, true, true), (33, true, false), (33, false, true)] {
        let tests: Vec<String> = (0..n)
            .map(|i| format!(r#""t{i}": {{"p": 0.5, "cost": 1}}"#))
            .collect();
        let second = if shared { "t0" } else { "t1" };
        let json = format!(
            r#"{{"tests": {{{}}}, "candidates": [{{"name": "K", "feature": {{"test": "t0"}}}}, {{"name": "L", "feature": {{"test": "{second}"}}}}]}}"#,
            tests.join(", ")
        );
        match Instance::from_json(&json) {
            Ok(_) => assert!(ok, "{n} {shared}"),
            Err(e) => {
                assert!(!ok, "{n} {shared}: {e}");
                assert_eq!(e.kind(), K::TooManyTests);
                assert!(e.to_string().contains("at most 32"), "{e}");
            }
        }
    }
}

/// Shared tests allow more leaves than tests; the features may have at
/// most MAX_LEAVES = 256 leaves in all (256 accepted, 257 refused).
#[test]
fn the_leaves_of_all_features_are_bounded() {
    assert_eq!(ferret_eval::MAX_LEAVES, 256);
    for (leaves, ok) in [(256, true), (257, false)] {
        let kids = vec![r#"{"test": "a"}"#; leaves].join(", ");
        let json = format!(
            r#"{{"tests": {{"a": {{"p": 0.5, "cost": 1}}}}, "candidates": [{{"name": "K", "feature": {{"or": [{kids}]}}}}]}}"#
        );
        match Instance::from_json(&json) {
            Ok(i) => assert!(ok && i.leaves(i.test_id("a").unwrap()).len() == leaves),
            Err(e) => {
                assert!(!ok, "{leaves}: {e}");
                assert_eq!(e.kind(), K::TooManyLeaves);
                assert!(e.to_string().contains("257 leaves"), "{e}");
            }
        }
    }
}
