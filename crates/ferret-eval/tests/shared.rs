//! Shared tests (a test in several leaves): the exact optimum, the lower
//! bound and the exact evaluation of every reference policy against a
//! brute force written here, independent of the crate's states.
//!
//! The brute force keeps the instance as generated (its own tree, never
//! flattened), decides the formula by three-valued evaluation of the
//! partial assignment, takes the optimum over every adaptive policy (any
//! unknown test may be chosen next, relevant or not), the bound by trying
//! every set of tests and every order of its located tests, and a policy's
//! cost by running it on every full assignment.

use ferret_eval::{Instance, Optimum, State, TestId, evaluate, lower_bound, policy};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const TOL: f64 = 1e-9;

/// A formula as written: leaves name tests by index.
#[derive(Clone, Debug)]
enum F {
    Leaf(usize),
    And(Vec<F>),
    Or(Vec<F>),
}

/// An instance as the brute force sees it.
#[derive(Clone, Debug)]
struct Brute {
    p: Vec<f64>,
    cost: Vec<f64>,
    start: Option<[f64; 2]>,
    at: Vec<Option<[f64; 2]>>,
    candidates: Vec<F>,
}

/// Three-valued value under σ (`known`, `value` bit masks): Some(v) when decided.
fn kleene(f: &F, known: u64, value: u64) -> Option<bool> {
    match f {
        F::Leaf(i) => (known >> i & 1 == 1).then_some(value >> i & 1 == 1),
        F::And(k) => junction(k, known, value, false),
        F::Or(k) => junction(k, known, value, true),
    }
}

fn junction(kids: &[F], known: u64, value: u64, absorbing: bool) -> Option<bool> {
    let mut all = true;
    for k in kids {
        match kleene(k, known, value) {
            Some(v) if v == absorbing => return Some(absorbing),
            Some(_) => {}
            None => all = false,
        }
    }
    all.then_some(!absorbing)
}

impl Brute {
    fn n(&self) -> usize {
        self.p.len()
    }

    fn phi(&self, known: u64, value: u64) -> Option<bool> {
        junction(&self.candidates, known, value, true)
    }

    fn dist(&self, from: [f64; 2], i: usize) -> f64 {
        match (self.start, self.at[i]) {
            (Some(_), Some(a)) => (from[0] - a[0]).hypot(from[1] - a[1]),
            _ => 0.0,
        }
    }

    fn moved(&self, from: [f64; 2], i: usize) -> [f64; 2] {
        match (self.start, self.at[i]) {
            (Some(_), Some(a)) => a,
            _ => from,
        }
    }

    fn origin(&self) -> [f64; 2] {
        self.start.unwrap_or([0.0, 0.0])
    }

    /// The optimum over every decision tree: no memo, every unknown test.
    fn optimum(&self) -> f64 {
        self.opt(0, 0, self.origin())
    }

    fn opt(&self, known: u64, value: u64, at: [f64; 2]) -> f64 {
        if self.phi(known, value).is_some() {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for i in (0..self.n()).filter(|i| known >> i & 1 == 0) {
            let (bit, p, next) = (1u64 << i, self.p[i], self.moved(at, i));
            let mut q = self.dist(at, i) + self.cost[i];
            if p > 0.0 {
                q += p * self.opt(known | bit, value | bit, next);
            }
            if p < 1.0 {
                q += (1.0 - p) * self.opt(known | bit, value, next);
            }
            best = best.min(q);
        }
        best
    }

    /// Every full assignment with its probability.
    fn assignments(&self) -> Vec<(u64, f64)> {
        (0..1u64 << self.n())
            .map(|x| {
                let w = (0..self.n())
                    .map(|i| {
                        if x >> i & 1 == 1 {
                            self.p[i]
                        } else {
                            1.0 - self.p[i]
                        }
                    })
                    .product();
                (x, w)
            })
            .filter(|&(_, w)| w > 0.0)
            .collect()
    }

    /// E_x[min over sets S deciding Φ under x of cost(S) + shortest route].
    fn lower_bound(&self) -> f64 {
        let all = (1u64 << self.n()) - 1;
        let mut total = 0.0;
        for (x, w) in self.assignments() {
            let mut best = f64::INFINITY;
            for s in 0..=all {
                if self.phi(s, x & s).is_none() {
                    continue;
                }
                let tests: Vec<usize> = (0..self.n()).filter(|i| s >> i & 1 == 1).collect();
                let own: f64 = tests.iter().map(|&i| self.cost[i]).sum();
                best = best.min(own + self.shortest_route(&tests));
            }
            total += w * best;
        }
        total
    }

    /// The shortest open route from the start through the located tests
    /// of `tests`, over every order.
    fn shortest_route(&self, tests: &[usize]) -> f64 {
        let located: Vec<usize> = tests
            .iter()
            .copied()
            .filter(|&i| self.start.is_some() && self.at[i].is_some())
            .collect();
        let mut best = f64::INFINITY;
        permutations(&located, &mut vec![], &mut |order| {
            let (mut at, mut d) = (self.origin(), 0.0);
            for &i in order {
                d += self.dist(at, i);
                at = self.moved(at, i);
            }
            best = best.min(d);
        });
        best
    }

    /// Whether test `i` is relevant under σ: unknown, and some leaf of it
    /// has no decided node above it up to the candidate and Φ is open.
    fn relevant(&self, known: u64, value: u64, i: usize) -> bool {
        fn live(f: &F, known: u64, value: u64, i: usize) -> bool {
            if kleene(f, known, value).is_some() {
                return false;
            }
            match f {
                F::Leaf(j) => *j == i,
                F::And(k) | F::Or(k) => k.iter().any(|c| live(c, known, value, i)),
            }
        }
        self.phi(known, value).is_none() && self.candidates.iter().any(|c| live(c, known, value, i))
    }

    /// A policy's expected cost, running it on every full assignment;
    /// checks on the way that the crate's relevance is the brute force's.
    fn policy_cost(&self, inst: &Instance, policy: &dyn Fn(&State<'_>) -> TestId) -> f64 {
        let mut total = 0.0;
        for (x, w) in self.assignments() {
            let (mut s, mut known, mut at, mut cost) =
                (State::initial(inst), 0u64, self.origin(), 0.0);
            while self.phi(known, x & known).is_none() {
                let mine: Vec<usize> = (0..self.n())
                    .filter(|&i| self.relevant(known, x & known, i))
                    .collect();
                let theirs: Vec<usize> = s.relevant().map(|t| t.index()).collect();
                assert_eq!(mine, theirs, "relevance under known {known:b}, x {x:b}");
                let i = policy(&s).index();
                assert!(known >> i & 1 == 0);
                cost += self.dist(at, i) + self.cost[i];
                at = self.moved(at, i);
                known |= 1 << i;
                s = s.after(inst.test_ids().nth(i).expect("a test"), x >> i & 1 == 1);
            }
            assert!(s.is_terminal(), "Φ decided but the state is not terminal");
            total += w * cost;
        }
        total
    }

    fn json(&self) -> String {
        fn feature(f: &F) -> String {
            match f {
                F::Leaf(i) => format!(r#"{{"test": "x{i}"}}"#),
                F::And(k) => format!(
                    r#"{{"and": [{}]}}"#,
                    k.iter().map(feature).collect::<Vec<_>>().join(", ")
                ),
                F::Or(k) => format!(
                    r#"{{"or": [{}]}}"#,
                    k.iter().map(feature).collect::<Vec<_>>().join(", ")
                ),
            }
        }
        let tests: Vec<String> = (0..self.n())
            .map(|i| {
                let at = self.at[i].map_or(String::new(), |a| {
                    format!(r#", "at": [{}, {}]"#, a[0], a[1])
                });
                format!(
                    r#""x{i}": {{"p": {}, "cost": {}{at}}}"#,
                    self.p[i], self.cost[i]
                )
            })
            .collect();
        let cands: Vec<String> = self
            .candidates
            .iter()
            .enumerate()
            .map(|(k, f)| format!(r#"{{"name": "K{}", "feature": {}}}"#, k + 1, feature(f)))
            .collect();
        let start = self.start.map_or(String::new(), |s| {
            format!(r#""start": [{}, {}], "#, s[0], s[1])
        });
        format!(
            r#"{{{start}"tests": {{{}}}, "candidates": [{}]}}"#,
            tests.join(", "),
            cands.join(", ")
        )
    }
}

fn permutations(rest: &[usize], prefix: &mut Vec<usize>, visit: &mut dyn FnMut(&[usize])) {
    if rest.is_empty() {
        visit(prefix);
        return;
    }
    for k in 0..rest.len() {
        let mut others = rest.to_vec();
        let i = others.remove(k);
        prefix.push(i);
        permutations(&others, prefix, visit);
        prefix.pop();
    }
}

/// A random tree over tests `0..n`, leaves drawn with replacement (so
/// tests are shared within and across candidates).
fn tree(rng: &mut ChaCha8Rng, n: usize, depth: usize) -> F {
    if depth == 0 || rng.random_bool(0.35) {
        return F::Leaf(rng.random_range(0..n));
    }
    let kids = (0..rng.random_range(1..=3))
        .map(|_| tree(rng, n, depth - 1))
        .collect();
    if rng.random_bool(0.5) {
        F::And(kids)
    } else {
        F::Or(kids)
    }
}

fn draw(seed: u64) -> Brute {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let n = rng.random_range(1..=6usize);
    let travel = rng.random_bool(0.3);
    let coord = |rng: &mut ChaCha8Rng| f64::from(rng.random_range(-3..=3i32));
    Brute {
        p: (0..n)
            .map(|_| f64::from(rng.random_range(0..=10u32)) / 10.0)
            .collect(),
        cost: (0..n)
            .map(|_| f64::from(rng.random_range(0..=8u32)) / 2.0)
            .collect(),
        start: travel.then(|| [coord(&mut rng), coord(&mut rng)]),
        at: (0..n)
            .map(|_| (travel && rng.random_bool(0.6)).then(|| [coord(&mut rng), coord(&mut rng)]))
            .collect(),
        candidates: (0..rng.random_range(1..=3))
            .map(|_| tree(&mut rng, n, 3))
            .collect(),
    }
}

type Named = (&'static str, fn(&State<'_>) -> TestId);

const POLICIES: [Named; 4] = [
    ("paper", policy::paper),
    ("paper-ordered", policy::paper_ordered),
    ("nearest", policy::nearest),
    ("ratio", policy::ratio),
];

/// Compares the crate with the brute force on one instance.
fn agree(b: &Brute) -> Result<(), TestCaseError> {
    let json = b.json();
    let inst =
        Instance::from_json(&json).map_err(|e| TestCaseError::fail(format!("{e}\n{json}")))?;
    let opt = Optimum::solve(&inst)
        .map_err(|e| TestCaseError::fail(e.to_string()))?
        .cost();
    let want = b.optimum();
    prop_assert!(
        (opt - want).abs() < TOL,
        "optimum {opt} vs brute force {want}\n{json}"
    );
    let lb = lower_bound(&inst).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let want_lb = b.lower_bound();
    prop_assert!(
        (lb - want_lb).abs() < TOL,
        "lower bound {lb} vs brute force {want_lb}\n{json}"
    );
    prop_assert!(lb <= opt + TOL, "bound {lb} above optimum {opt}\n{json}");
    for (name, f) in POLICIES {
        let got = evaluate(&inst, &mut |s| f(s)).map_err(|e| TestCaseError::fail(e.to_string()))?;
        let want = b.policy_cost(&inst, &f);
        prop_assert!(
            (got - want).abs() < TOL,
            "{name}: evaluate {got} vs brute force {want}\n{json}"
        );
        prop_assert!(
            got >= opt - TOL,
            "{name} {got} beats the optimum {opt}\n{json}"
        );
    }
    let plan = policy::StaticRatio::new(&inst);
    let got =
        evaluate(&inst, &mut |s| plan.choose(s)).map_err(|e| TestCaseError::fail(e.to_string()))?;
    let want = b.policy_cost(&inst, &|s| plan.choose(s));
    prop_assert!(
        (got - want).abs() < TOL,
        "static-ratio: evaluate {got} vs brute force {want}\n{json}"
    );
    Ok(())
}

#[test]
fn random_instances_with_shared_tests_agree_with_brute_force() {
    let config = Config {
        cases: 300,
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    let mut shared = 0;
    runner
        .run(&any::<u64>(), |seed| {
            let b = draw(seed);
            agree(&b)
        })
        .unwrap();
    // The generator does produce shared tests (not only read-once instances).
    for seed in 0..300 {
        let b = draw(seed);
        if Instance::from_json(&b.json()).unwrap().has_shared_tests() {
            shared += 1;
        }
    }
    assert!(shared > 100, "only {shared} of 300 draws share a test");
}

/// K1 = x0, K2 = and(x0, x1): Φ = x0, so the optimum performs x0 alone
/// (cost c0 = 2) and every certificate contains x0 (bound 2); `nearest`
/// performs the cheaper x1 first (1), which never decides Φ, then x0: 3;
/// `paper` takes K1 (P = .3 against .3 · .5) and its x0: 2.
#[test]
fn a_test_shared_by_two_candidates_by_hand() {
    let b = Brute {
        p: vec![0.3, 0.5],
        cost: vec![2.0, 1.0],
        start: None,
        at: vec![None, None],
        candidates: vec![F::Leaf(0), F::And(vec![F::Leaf(0), F::Leaf(1)])],
    };
    let inst = Instance::from_json(&b.json()).unwrap();
    assert!(inst.has_shared_tests());
    assert!((Optimum::solve(&inst).unwrap().cost() - 2.0).abs() < TOL);
    assert!((lower_bound(&inst).unwrap() - 2.0).abs() < TOL);
    assert!((evaluate(&inst, &mut |s| policy::nearest(s)).unwrap() - 3.0).abs() < TOL);
    assert!((evaluate(&inst, &mut |s| policy::paper(s)).unwrap() - 2.0).abs() < TOL);
    agree(&b).unwrap();
}

/// Why states are keyed by σ on shared instances: in K1 = and(x, or(a, b)),
/// K2 = and(y, a, b), the outcomes x=1 y=0 and x=0 y=1 resolve the same
/// tests but leave or(a, b) and and(a, b), which a resolved-mask key would
/// confuse; the brute force and the programme agree on the whole instance.
#[test]
fn outcomes_resolving_the_same_tests_differently_are_distinct_states() {
    let b = Brute {
        p: vec![0.5, 0.5, 0.5, 0.5],
        cost: vec![1.0, 1.0, 0.0, 0.0],
        start: None,
        at: vec![None; 4],
        candidates: vec![
            F::And(vec![F::Leaf(2), F::Or(vec![F::Leaf(0), F::Leaf(1)])]),
            F::And(vec![F::Leaf(3), F::Leaf(0), F::Leaf(1)]),
        ],
    };
    agree(&b).unwrap();
    // By hand: x2 and x3 are free and come first. (1,1): or(a, b) ∨ and(a, b)
    // = or(a, b): 1 + .5 = 1.5. (1,0): or(a, b): 1.5. (0,1): and(a, b):
    // 1 + .5 = 1.5. (0,0): nothing left: 0. Total .75 · 1.5 = 1.125.
    let inst = Instance::from_json(&b.json()).unwrap();
    assert!((Optimum::solve(&inst).unwrap().cost() - 1.125).abs() < TOL);
}

/// An OR of `n` candidates over tests t0.., the first test also in the
/// last candidate (so shared).
fn shared_or(n: usize) -> Instance {
    let tests: Vec<String> = (0..n)
        .map(|i| format!(r#""t{i}": {{"p": 0.5, "cost": 1}}"#))
        .collect();
    let mut cands: Vec<String> = (0..n)
        .map(|i| format!(r#"{{"name": "K{i}", "feature": {{"test": "t{i}"}}}}"#))
        .collect();
    cands.push(r#"{"name": "L", "feature": {"test": "t0"}}"#.to_string());
    let json = format!(
        r#"{{"tests": {{{}}}, "candidates": [{}]}}"#,
        tests.join(", "),
        cands.join(", ")
    );
    Instance::from_json(&json).unwrap()
}

/// States are σ on a shared instance: the bound is 3^N, so 13 used tests
/// fit MAX_SOLVE_STATES = 2^22 (3^13 = 1 594 323) and 14 do not
/// (3^14 = 4 782 969), refused before any work with the reason.
#[test]
fn the_state_bound_of_a_shared_instance_is_three_to_the_n() {
    use ferret_eval::{SolveErrorKind, state_bound};
    assert_eq!(state_bound(&shared_or(13)), 1_594_323);
    assert_eq!(state_bound(&shared_or(14)), 4_782_969);
    let e = Optimum::solve(&shared_or(14)).err().expect("refused");
    assert_eq!(e.kind(), SolveErrorKind::TooLarge);
    assert!(e.to_string().contains("3^14"), "{e}");
    // An OR of 3 independent fair tests of cost 1: 1 + .5 + .25.
    let opt = Optimum::solve(&shared_or(3)).unwrap().cost();
    assert!((opt - 1.75).abs() < TOL, "{opt}");
}

/// The engine bridge refuses shared tests by name; `solve` then reports
/// the reference policies with `engine` false.
#[test]
fn the_engine_bridge_refuses_shared_tests_and_solve_falls_back() {
    use ferret_eval::{Bridge, SolveErrorKind, solve};
    let inst = shared_or(3);
    let e = Bridge::new(&inst).err().expect("refused");
    assert_eq!(e.kind(), SolveErrorKind::Unsupported);
    assert!(e.to_string().contains("shared tests"), "{e}");
    let r = solve(&inst).unwrap();
    assert!(!r.engine);
    assert_eq!(
        r.strategy("ratio"),
        r.reference
            .iter()
            .find(|(n, _)| n == "ratio")
            .map(|(_, c)| *c)
    );
}
