//! Hostile instances: every limit of the format is refused at load, with
//! the field and the limit named, and an instance past what the exact
//! optimum solves is refused before any work.

use crate::common;

use common::{or, t, wire};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{
    Instance, InstanceErrorKind as K, MAX_SOLVE_STATES, Optimum, SolveErrorKind, solve, state_bound,
};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

/// One test `a` (p, cost, at) under `start`, one candidate using it.
fn one_test(start: &str, test: &str) -> String {
    format!(
        r#"{{{start}"tests": {{"a": {test}}}, "candidates": [{{"name": "K", "feature": {{"test": "a"}}}}]}}"#
    )
}

#[test]
fn numbers_past_the_limits_are_refused_with_their_field() {
    let cases: &[(&str, &str, K, &str, &str)] = &[
        (
            "",
            r#"{"p": -0.0, "cost": 1}"#,
            K::ProbabilityOutOfRange,
            "tests.a.p",
            "negative zero",
        ),
        (
            "",
            r#"{"p": 1.0000001, "cost": 1}"#,
            K::ProbabilityOutOfRange,
            "tests.a.p",
            "outside [0, 1]",
        ),
        (
            "",
            r#"{"p": 0.5, "cost": -0.0}"#,
            K::InvalidCost,
            "tests.a.cost",
            "negative zero",
        ),
        (
            "",
            r#"{"p": 0.5, "cost": 1.7e308}"#,
            K::InvalidCost,
            "tests.a.cost",
            "MAX_COST",
        ),
        (
            "",
            r#"{"p": 0.5, "cost": 1000000000001}"#,
            K::InvalidCost,
            "tests.a.cost",
            "MAX_COST",
        ),
        (
            r#""start": [0, 0], "#,
            r#"{"p": 0.5, "cost": 1, "at": [1e308, -1e308]}"#,
            K::InvalidPosition,
            "tests.a.at",
            "MAX_COORDINATE",
        ),
        (
            r#""start": [-1000000.5, 0], "#,
            r#"{"p": 0.5, "cost": 1}"#,
            K::InvalidPosition,
            "start",
            "MAX_COORDINATE",
        ),
    ];
    for &(start, test, kind, field, why) in cases {
        let json = one_test(start, test);
        let e = Instance::from_json(&json).expect_err(&json);
        assert_eq!(e.kind(), kind, "{json}: {e}");
        assert_eq!(e.field(), Some(field), "{json}: {e}");
        assert!(e.to_string().contains(why), "{json}: {e}");
    }
    // At the limits, the instance loads and every figure is finite.
    let json = one_test(
        r#""start": [-1000000, 1000000], "#,
        r#"{"p": 0.5, "cost": 1000000000000, "at": [1000000, -1000000]}"#,
    );
    let r = solve(&Instance::from_json(&json).unwrap()).unwrap();
    // One test: its cost plus the diagonal of the 2e6 square.
    let want = 1e12 + (8e12f64).sqrt();
    assert!((r.opt - want).abs() <= 1e-3, "{}", r.opt);
    assert!(
        r.strategies.iter().all(|(_, c)| (c - r.opt).abs() <= 1e-3),
        "{r:?}"
    );
}

#[test]
fn a_node_with_two_keys_says_so() {
    let json = r#"{"tests": {"a": {"p": 0.5, "cost": 1}, "b": {"p": 0.5, "cost": 1}},
        "candidates": [{"name": "K", "feature": {"and": [{"test": "a"}], "or": [{"test": "b"}]}}]}"#;
    let e = Instance::from_json(json).unwrap_err();
    assert_eq!(e.kind(), K::Json);
    assert!(e.message().contains("both `and` and `or`"), "{e}");
    assert!(e.message().contains("line 2"), "{e}");
    let empty = one_test("", r#"{"p": 0.5, "cost": 1}"#)
        .replace(r#""feature": {"test": "a"}"#, r#""feature": {}"#);
    let e = Instance::from_json(&empty).unwrap_err();
    assert!(e.message().contains("empty feature node"), "{e}");
}

/// A feature of `depth` single-child junctions, alternating, over test `a`.
fn nested(depth: usize) -> String {
    let mut f = r#"{"test": "a"}"#.to_string();
    for d in 0..depth {
        let key = if d % 2 == 0 { "and" } else { "or" };
        f = format!(r#"{{"{key}": [{f}]}}"#);
    }
    format!(
        r#"{{"tests": {{"a": {{"p": 0.5, "cost": 1}}}}, "candidates": [{{"name": "K", "feature": {f}}}]}}"#
    )
}

#[test]
fn nesting_is_limited_and_the_limit_is_named() {
    let max = ferret_eval::MAX_FEATURE_DEPTH;
    // At the limit it loads (and flattens to the test itself).
    let i = Instance::from_json(&nested(max)).unwrap();
    assert_eq!(i.nodes().len(), 2);
    // One more, and far past serde's 128 levels: the same error, not "recursion limit".
    for depth in [max + 1, 200, 5000] {
        let e = Instance::from_json(&nested(depth)).unwrap_err();
        assert_eq!(e.kind(), K::TooDeep, "{depth}: {e}");
        assert!(e.message().contains("MAX_FEATURE_DEPTH"), "{e}");
        assert!(!e.message().contains("recursion"), "{e}");
    }
    // Built in code (no text), the same limit holds.
    let mut f = t(0);
    for _ in 0..=max {
        f = or(vec![f]);
    }
    let e = Instance::from_wire(wire(&[0.5], &[1.0], vec![f])).unwrap_err();
    assert_eq!(e.kind(), K::TooDeep, "{e}");
}

#[test]
fn texts_and_files_past_the_byte_limit_are_refused() {
    let padded = format!(
        "{}{}",
        one_test("", r#"{"p": 0.5, "cost": 1}"#),
        " ".repeat(ferret_eval::MAX_JSON_BYTES)
    );
    let e = Instance::from_json(&padded).unwrap_err();
    assert_eq!(e.kind(), K::TooLarge);
    assert!(e.message().contains("MAX_JSON_BYTES"), "{e}");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let big = dir.join("limits-big.json");
    std::fs::write(&big, &padded).unwrap();
    assert_eq!(Instance::from_file(&big).unwrap_err().kind(), K::TooLarge);
    if std::path::Path::new("/dev/zero").exists() {
        let e = Instance::from_file("/dev/zero".as_ref()).unwrap_err();
        assert_eq!(e.kind(), K::TooLarge, "{e}");
    }
    let e = Instance::from_file(&dir.join("limits-missing.json")).unwrap_err();
    assert_eq!(e.kind(), K::Read, "{e}");
    let ok = dir.join("limits-ok.json");
    std::fs::write(&ok, one_test("", r#"{"p": 0.5, "cost": 2}"#)).unwrap();
    assert_eq!(Instance::from_file(&ok).unwrap().tests()[0].cost(), 2.0);
}

#[test]
fn the_optimum_refuses_past_its_state_limit_before_any_work() {
    // MAX_SOLVE_STATES = 2^22: an OR of 22 tests without travel is at the
    // limit, 23 past it; with travel, 17 located tests (2^17 x 18) fit, 18
    // (2^18 x 19) do not.
    assert_eq!(MAX_SOLVE_STATES, 1 << 22);
    let or_of = |n: usize, travel: bool| {
        let mut w = wire(
            &vec![0.5; n],
            &vec![1.0; n],
            vec![or((0..n).map(t).collect())],
        );
        if travel {
            w.start = Some([0.0, 0.0]);
            for (k, (_, test)) in w.tests.0.iter_mut().enumerate() {
                test.at = Some([k as f64, 1.0]);
            }
        }
        Instance::from_wire(w).unwrap()
    };
    assert_eq!(state_bound(&or_of(22, false)), 1 << 22);
    assert_eq!(state_bound(&or_of(17, true)), (1 << 17) * 18);
    for (n, travel) in [(23, false), (18, true), (64, false)] {
        let i = or_of(n, travel);
        assert!(state_bound(&i) > MAX_SOLVE_STATES);
        // Without the check this takes minutes; refused at once.
        let e = Optimum::solve(&i).err().expect("too large");
        assert_eq!(e.kind(), SolveErrorKind::TooLarge);
        assert!(e.message().contains("MAX_SOLVE_STATES"), "{e}");
        assert!(
            e.message()
                .contains("22 used tests without travel, 17 when every test has an `at`"),
            "{e}"
        );
        assert_eq!(solve(&i).unwrap_err().kind(), SolveErrorKind::TooLarge);
    }
}

#[test]
fn a_family_out_of_range_is_an_error_not_a_panic() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for tests in [0, Instance::MAX_TESTS + 1, 1000] {
        let f = Family {
            tests,
            shape: Shape::OrOfAnds,
            travel: false,
        };
        let e = f.draw(&mut rng).unwrap_err();
        assert_eq!(e.kind(), K::TooManyTests, "{tests}: {e}");
        assert!(e.message().contains("MAX_TESTS"), "{e}");
    }
    let f = Family {
        tests: Instance::MAX_TESTS,
        shape: Shape::Depth3,
        travel: true,
    };
    assert_eq!(f.draw(&mut rng).unwrap().tests().len(), 64);
}
