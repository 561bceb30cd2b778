//! Instances with a `distances` matrix instead of coordinates (issue 14):
//! the matrix of a plane's straight lines gives what the coordinates give;
//! tiny cases solved by brute force over every order and by hand; the
//! engine, through the bridge, is told the matrix as path costs and
//! agrees with the reference policies; bad matrices are refused naming
//! the field.

use crate::common;

use common::{and, close, or, t};
use ferret_core::strategy::by_name;
use ferret_eval::bridge::{Bridge, engine_cost};
use ferret_eval::wire::{
    CandidateJson, DistancesJson, FeatureJson, InstanceJson, TestJson, TestsJson,
};
use ferret_eval::{
    Instance, InstanceErrorKind, Optimum, State, evaluate, lower_bound, policy, solve,
};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// Tests x0.. with these p and costs, each at its site in `matrix` (row
/// and column k + 1 for x_k), candidates K1.. with these features.
fn with_matrix(
    p: &[f64],
    cost: &[f64],
    matrix: Vec<Vec<f64>>,
    features: Vec<FeatureJson>,
) -> Instance {
    let tests: Vec<(String, TestJson)> = p
        .iter()
        .zip(cost)
        .enumerate()
        .map(|(i, (&p, &cost))| (format!("x{i}"), TestJson { p, cost, at: None }))
        .collect();
    let sites = tests.iter().map(|(n, _)| n.clone()).collect();
    Instance::from_wire(InstanceJson {
        start: None,
        distances: Some(DistancesJson { sites, matrix }),
        tests: TestsJson(tests),
        candidates: CandidateJson::numbered(features),
    })
    .expect("valid")
}

/// The same instance with its coordinates replaced by the matrix of
/// straight lines between them.
fn as_matrix(i: &Instance) -> Instance {
    i.as_matrix().expect("travel")
}

/// The strategies whose figures must not depend on how travel is given.
/// (`rollout` and `planner` plan on the engine's residual formula, which
/// knows the matrix's row from where the robot stands, not the legs after
/// it, where coordinates place every site: their figures differ.)
const SAME: [&str; 6] = [
    "paper",
    "paper-ordered",
    "nearest",
    "ratio",
    "infogain",
    "static-ratio",
];

/// A matrix equal to the straight lines gives the optimum (exactly: the
/// same legs), the lower bound, every reference policy and the engine's
/// strategies of the coordinates.
#[test]
fn the_straight_line_matrix_gives_what_the_coordinates_give() {
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let mut checked = 0;
    for fam in common::small_families(true) {
        for _ in 0..2 {
            let plane: Instance = fam.draw(&mut rng).unwrap();
            let matrix = as_matrix(&plane);
            let (a, b) = (solve(&plane).unwrap(), solve(&matrix).unwrap());
            let json = plane.to_json();
            assert_eq!(a.opt, b.opt, "{json}");
            assert!(
                close(a.lower_bound, b.lower_bound),
                "{} against {}\n{json}",
                a.lower_bound,
                b.lower_bound
            );
            assert_eq!(a.reference, b.reference, "{json}");
            for name in SAME {
                let (x, y) = (a.strategy(name).unwrap(), b.strategy(name).unwrap());
                assert!(close(x, y), "{name}: {x} against {y}\n{json}");
            }
            checked += 1;
        }
    }
    assert_eq!(checked, 48);
}

/// E[cost] of performing the tests in `order` until `formula` is decided
/// (an AND stops at a 0, an OR at a 1), travelling `matrix` legs from the
/// start (0) to each test's site (k + 1).
fn order_cost(order: &[usize], p: &[f64], cost: &[f64], matrix: &[Vec<f64>], and: bool) -> f64 {
    let (mut total, mut reach, mut at) = (0.0, 1.0, 0);
    for &k in order {
        total += reach * (matrix[at][k + 1] + cost[k]);
        reach *= if and { p[k] } else { 1.0 - p[k] };
        at = k + 1;
    }
    total
}

fn permutations(n: usize) -> Vec<Vec<usize>> {
    if n == 0 {
        return vec![vec![]];
    }
    let mut out = vec![];
    for rest in permutations(n - 1) {
        for k in 0..=rest.len() {
            let mut p = rest.clone();
            p.insert(k, n - 1);
            out.push(p);
        }
    }
    out
}

/// A pure AND (or OR) is decided along one branch, so an optimal policy is
/// an order: the optimum is the least E[cost] over every order, here over
/// an asymmetric matrix that breaks the triangle inequality (x0 → x2 costs
/// 9 direct, 4 through x1).
#[test]
fn tiny_matrix_instances_solve_to_the_best_order() {
    let p = [0.7, 0.4, 0.9];
    let cost = [1.0, 2.0, 0.5];
    let matrix = vec![
        vec![0.0, 3.0, 5.0, 6.0],
        vec![2.0, 0.0, 1.0, 9.0],
        vec![5.0, 4.0, 0.0, 3.0],
        vec![7.0, 2.5, 3.0, 0.0],
    ];
    for is_and in [true, false] {
        let leaves = vec![t(0), t(1), t(2)];
        let f = if is_and { and(leaves) } else { or(leaves) };
        let i = with_matrix(&p, &cost, matrix.clone(), vec![f]);
        let brute = permutations(3)
            .iter()
            .map(|o| order_cost(o, &p, &cost, &matrix, is_and))
            .fold(f64::INFINITY, f64::min);
        let opt = Optimum::solve(&i).unwrap().cost();
        assert!(close(opt, brute), "and {is_and}: {opt} against {brute}");
    }
}

/// The wall example of docs/instances.md, by hand: x0 a 9 m drive, x1 4,
/// 6 between them. x1 first: 4 + 1 + .5 · (6 + 1) = 8.5, the optimum and
/// `nearest`'s choice; `paper` (no travel; K1 first on a tie) 9 + 1 + .5 ·
/// 7 = 13.5. Lower bound: certificates {x1} 5, {x0} 10, {x1} 5 and both
/// (4 + 6 + 2 = 12) for x = 11, 10, 01, 00: 32 / 4 = 8.
#[test]
fn the_wall_example_by_hand() {
    let i = with_matrix(
        &[0.5, 0.5],
        &[1.0, 1.0],
        vec![
            vec![0.0, 9.0, 4.0],
            vec![9.0, 0.0, 6.0],
            vec![4.0, 6.0, 0.0],
        ],
        vec![t(0), t(1)],
    );
    let r = solve(&i).unwrap();
    assert!(close(r.opt, 8.5), "{}", r.opt);
    assert!(close(r.lower_bound, 8.0), "{}", r.lower_bound);
    assert!(close(r.strategy("nearest").unwrap(), 8.5));
    assert!(close(r.strategy("ratio").unwrap(), 8.5));
    assert!(close(r.strategy("paper").unwrap(), 13.5));
    assert!(r.engine);
    // `rollout` and `planner` plan on the first legs (10 and 5) and take
    // x1 first too.
    assert!(close(r.strategy("rollout").unwrap(), 8.5));
    assert!(close(r.strategy("planner").unwrap(), 8.5));
}

/// Without the triangle inequality the bound takes the shortest-path
/// closure through the sites, so it stays below every policy. K1 =
/// and(x0, x1), K2 = x2, each p .5, cost 1; start → x0 2, → x1 6, → x2 3;
/// x0 ↔ x1 10 but x0 → x2 → x1 1 + 2 = 3, so start → x1 closes to 5.
/// Cheapest certificates by hand, x = (x0, x1, x2): x2 = 1, {x2} 3 + 1 = 4
/// (four assignments); 110 {x0, x1} 2 + (2 + 3) = 7; 100 {x1, x2} 2 + (3 +
/// 2) = 7; 010 and 000 {x0, x2} 2 + (2 + 1) = 5: (16 + 7 + 7 + 5 + 5) / 8 =
/// 5. The matrix's own legs would give 110 2 + 12 = 14, more than a policy
/// that goes x0, x2, x1 pays (3 + 5 = 8): not a bound.
#[test]
fn the_bound_takes_the_shortest_path_closure() {
    let i = with_matrix(
        &[0.5, 0.5, 0.5],
        &[1.0, 1.0, 1.0],
        vec![
            vec![0.0, 2.0, 6.0, 3.0],
            vec![2.0, 0.0, 10.0, 1.0],
            vec![6.0, 10.0, 0.0, 2.0],
            vec![3.0, 1.0, 2.0, 0.0],
        ],
        vec![and(vec![t(0), t(1)]), t(2)],
    );
    let bound = lower_bound(&i).unwrap();
    assert!(close(bound, 5.0), "{bound}");
    assert!(bound <= Optimum::solve(&i).unwrap().cost());
}

/// The engine is told the matrix: its strategies through the bridge agree
/// with the reference policies, which read the matrix, on random matrices
/// (asymmetric, no triangle inequality), and `nearest` at the start checks
/// the test the matrix makes cheapest.
#[test]
fn the_engine_sees_the_matrix_as_path_costs() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    for fam in common::small_families(true) {
        let plane: Instance = fam.draw(&mut rng).unwrap();
        let mut w = as_matrix(&plane).to_wire();
        // Scramble the legs: every entry off the diagonal drawn afresh.
        let d = w.distances.as_mut().unwrap();
        for (a, row) in d.matrix.iter_mut().enumerate() {
            for (b, x) in row.iter_mut().enumerate() {
                if a != b {
                    *x = rng.random_range(0.0..20.0);
                }
            }
        }
        let i = Instance::from_wire(w).unwrap();
        let json = i.to_json();
        for (name, reference) in [
            ("paper", policy::paper as fn(&State<'_>) -> _),
            ("paper-ordered", policy::paper_ordered),
            ("nearest", policy::nearest),
            ("ratio", policy::ratio),
        ] {
            let want = evaluate(&i, &mut |s| reference(s)).unwrap();
            let got = engine_cost(&i, &|| by_name(name).unwrap()).unwrap();
            assert!(
                close(got, want),
                "{name}: engine {got}, reference {want}\n{json}"
            );
        }
        let s = State::initial(&i);
        let b = Bridge::new(&i).unwrap();
        let picked = b.decide(&s, by_name("nearest").unwrap()).unwrap();
        assert_eq!(picked, policy::nearest(&s), "{json}");
    }
}

/// `to_wire` gives the matrix back, and reading it again gives the same
/// instance.
#[test]
fn a_matrix_instance_round_trips() {
    let i = with_matrix(
        &[0.5, 0.2],
        &[1.0, 3.0],
        vec![
            vec![0.0, 1.5, 2.0],
            vec![1.0, 0.0, 4.0],
            vec![2.0, 3.0, 0.0],
        ],
        vec![and(vec![t(0), t(1)])],
    );
    assert_eq!(Instance::from_json(&i.to_json()).unwrap(), i);
    assert!(i.has_travel() && i.start().is_none());
    assert_eq!(i.positions(), 3);
}

/// Bad matrices are refused, naming the field.
#[test]
fn bad_matrices_are_refused_naming_the_field() {
    let base = r#""tests": {"x0": {"p": 0.5, "cost": 1}, "x1": {"p": 0.5, "cost": 1}},
        "candidates": [{"name": "K", "feature": {"or": [{"test": "x0"}, {"test": "x1"}]}}]"#;
    let cases: &[(&str, InstanceErrorKind, &str)] = &[
        (
            r#""distances": {"sites": ["x0"], "matrix": [[0, 1, 2], [1, 0, 1], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidDistances,
            "distances.matrix",
        ),
        (
            r#""distances": {"sites": ["x0", "x1"], "matrix": [[0, 1, 2], [1, 0], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidDistances,
            "distances.matrix[1]",
        ),
        (
            r#""distances": {"sites": ["x0", "x1"], "matrix": [[0, 1, 2], [1, 0, -1], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidCost,
            "distances.matrix[1][2]",
        ),
        (
            r#""distances": {"sites": ["x0", "x1"], "matrix": [[0, 1, 2], [1, 0, 1e13], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidCost,
            "distances.matrix[1][2]",
        ),
        (
            r#""distances": {"sites": ["x0", "x1"], "matrix": [[0, 1, 2], [1, 3, 1], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidDistances,
            "distances.matrix[1][1]",
        ),
        (
            r#""distances": {"sites": ["x0", "x9"], "matrix": [[0, 1, 2], [1, 0, 1], [2, 1, 0]]}"#,
            InstanceErrorKind::UnknownTest,
            "distances.sites[1]",
        ),
        (
            r#""distances": {"sites": ["x0", "x0"], "matrix": [[0, 1, 2], [1, 0, 1], [2, 1, 0]]}"#,
            InstanceErrorKind::InvalidDistances,
            "distances.sites[1]",
        ),
        (
            r#""start": [0, 0], "distances": {"sites": ["x0"], "matrix": [[0, 1], [1, 0]]}"#,
            InstanceErrorKind::InvalidDistances,
            "start",
        ),
        (
            r#""distances": {"sites": [], "matrix": [[0]], "extra": 1}"#,
            InstanceErrorKind::Json,
            "",
        ),
    ];
    for (distances, kind, field) in cases {
        let json = format!("{{{distances}, {base}}}");
        let e = Instance::from_json(&json).unwrap_err();
        assert_eq!(e.kind(), *kind, "{distances}: {e}");
        if !field.is_empty() {
            assert_eq!(e.field(), Some(*field), "{distances}: {e}");
        }
    }
    // A test with `at` beside `distances`.
    let json = r#"{"distances": {"sites": ["x0"], "matrix": [[0, 1], [1, 0]]},
        "tests": {"x0": {"p": 0.5, "cost": 1, "at": [1, 0]}},
        "candidates": [{"name": "K", "feature": {"test": "x0"}}]}"#;
    let e = Instance::from_json(json).unwrap_err();
    assert_eq!(e.kind(), InstanceErrorKind::InvalidDistances, "{e}");
    assert_eq!(e.field(), Some("tests.x0.at"));
}

/// A test left out of `sites` is performed from anywhere: no travel, the
/// robot stays. K = and(x0, x1), x1 siteless: x1 first (0 + .5) then x0
/// (3 + 1 with p .5): .5 + .5 · 4 = 2.5; x0 first: 4 + .5 · .5 = 4.25.
#[test]
fn a_test_without_a_site_adds_no_travel() {
    let json = r#"{"distances": {"sites": ["x0"], "matrix": [[0, 3], [3, 0]]},
        "tests": {"x0": {"p": 0.5, "cost": 1}, "x1": {"p": 0.5, "cost": 0.5}},
        "candidates": [{"name": "K", "feature": {"and": [{"test": "x0"}, {"test": "x1"}]}}]}"#;
    let i = Instance::from_json(json).unwrap();
    assert!(close(Optimum::solve(&i).unwrap().cost(), 2.5));
    assert_eq!(i.positions(), 2);
}

/// With the matrix's legs between sites told (`Percept::PlaceCosts`),
/// `lookahead`'s exact tail plays the optimum on matrix instances of up to
/// 10 tests, as it does with coordinates: the matrix of the straight lines,
/// scrambled ones (asymmetric, no triangle inequality) and ones with zeros
/// off the diagonal (a site at no cost from the start or from another is
/// still a place of its own, with legs of its own), against ferret-eval's
/// optimum (a second programme, over its own states). And `ratio`, which
/// counts only the next leg, is above it on some.
#[test]
fn with_a_matrix_and_few_leaves_lookahead_is_the_optimum() {
    use ferret_eval::generate::Family;
    let shapes = common::SHAPES;
    let mut rng = ChaCha8Rng::seed_from_u64(20_261_219);
    let (mut checked, mut ratio_above) = (0, 0);
    for shape in shapes {
        for tests in 1..=10 {
            let fam = Family {
                tests,
                shape,
                travel: true,
            };
            for legs in ["lines", "scrambled", "zeros"] {
                let mut w = as_matrix(&fam.draw(&mut rng).unwrap()).to_wire();
                let d = w.distances.as_mut().unwrap();
                for (a, row) in d.matrix.iter_mut().enumerate() {
                    for (b, x) in row.iter_mut().enumerate() {
                        match legs {
                            "scrambled" if a != b => *x = rng.random_range(0.0..20.0),
                            "zeros" if a != b && rng.random_bool(0.4) => *x = 0.0,
                            _ => {}
                        }
                    }
                }
                let i = Instance::from_wire(w).unwrap();
                let opt = Optimum::solve(&i).unwrap().cost();
                let look = engine_cost(&i, &|| by_name("lookahead").unwrap()).unwrap();
                assert!(
                    (look - opt).abs() <= 1e-9 * (1.0 + opt),
                    "{shape:?}, {tests} tests, {legs}: lookahead {look}, optimum {opt}\n{}",
                    i.to_json()
                );
                checked += 1;
                let ratio = engine_cost(&i, &|| by_name("ratio").unwrap()).unwrap();
                if ratio > opt * (1.0 + 1e-4) {
                    ratio_above += 1;
                }
            }
        }
    }
    assert_eq!(checked, 120);
    assert!(ratio_above > 0, "ratio was optimal everywhere");
    // The reviewer's case: x0 at no cost from the start, 100 from x0 to
    // x1 but 0 back, 10 to x1 from the start. Checking x1 first (10 + 1,
    // then 0 + 1 half the time) costs 11.5; checking x0 first (0 + 1, then
    // 100 + 1 half the time) 51.5.
    let i = Instance::from_json(
        r#"{"distances":{"sites":["x0","x1"],"matrix":[[0,0,10],[100,0,100],[100,0,0]]},
            "tests":{"x0":{"p":0.5,"cost":1},"x1":{"p":0.5,"cost":1}},
            "candidates":[{"name":"K","feature":{"or":[{"test":"x0"},{"test":"x1"}]}}]}"#,
    )
    .unwrap();
    let look = engine_cost(&i, &|| by_name("lookahead").unwrap()).unwrap();
    assert!((look - 11.5).abs() < 1e-9, "{look}");
}
