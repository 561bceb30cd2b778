//! The solver against brute force, bounds against policies, `ratio`
//! against the optimum at depth 2, and memoised evaluation against
//! walking the decision tree. Seeded `ChaCha8Rng` loops.

use crate::common;

use common::{brute_force, close};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::wire::{FeatureJson, InstanceJson};
use ferret_eval::{
    Instance, Optimum, STRATEGIES, State, TestId, certificate_cost, evaluate, evaluate_tree,
    lower_bound, policy, solve, strategy_cost,
};
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

/// Small random instances of every shape, with and without travel, with
/// some edge values (p of 0 or 1, cost 0) mixed in.
fn small_instances(seed: u64, count: usize, max_tests: usize) -> Vec<InstanceJson> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let shapes = common::SHAPES;
    (0..count)
        .map(|k| {
            let family = Family {
                tests: rng.random_range(1..=max_tests),
                shape: shapes[k % shapes.len()],
                travel: k % 2 == 1,
            };
            let mut w = family.wire(&mut rng);
            for (_, t) in &mut w.tests.0 {
                match rng.random_range(0..12) {
                    0 => t.p = 0.0,
                    1 => t.p = 1.0,
                    2 => t.cost = 0.0,
                    _ => {}
                }
            }
            w
        })
        .collect()
}

#[test]
fn dp_equals_brute_force_over_all_policies() {
    for (k, w) in small_instances(1, 240, 5).into_iter().enumerate() {
        let inst = Instance::from_wire(w.clone()).unwrap();
        let dp = Optimum::solve(&inst).unwrap().cost();
        let bf = brute_force(&w);
        assert!(
            close(dp, bf),
            "instance {k}: dp {dp} vs brute force {bf}\n{}",
            inst.to_json()
        );
    }
}

#[test]
fn lower_bound_below_optimum_below_every_strategy() {
    for (k, w) in small_instances(2, 200, 6).into_iter().enumerate() {
        let inst = Instance::from_wire(w).unwrap();
        let r = solve(&inst).unwrap();
        assert!(
            r.lower_bound <= r.opt + 1e-9,
            "instance {k}: bound {} > opt {}",
            r.lower_bound,
            r.opt
        );
        assert_eq!(
            r.strategies
                .iter()
                .map(|(n, _)| n.as_str())
                .collect::<Vec<_>>(),
            STRATEGIES
        );
        for (name, c) in &r.strategies {
            assert!(
                *c >= r.opt - 1e-9,
                "instance {k}: {name} {c} < opt {}",
                r.opt
            );
        }
    }
}

/// The subsets of tests whose values under `x` alone decide Φ.
fn decides(w: &InstanceJson, x: u64, subset: u64) -> bool {
    let names: Vec<&str> = w.tests.0.iter().map(|(n, _)| n.as_str()).collect();
    fn ev(f: &FeatureJson, names: &[&str], x: u64, s: u64) -> Option<bool> {
        match f {
            FeatureJson::Test(n) => {
                let i = names.iter().position(|m| m == n).unwrap();
                (s >> i & 1 == 1).then_some(x >> i & 1 == 1)
            }
            FeatureJson::And(k) | FeatureJson::Or(k) => {
                let is_and = matches!(f, FeatureJson::And(_));
                let v: Vec<_> = k.iter().map(|c| ev(c, names, x, s)).collect();
                if v.contains(&Some(!is_and)) {
                    Some(!is_and)
                } else if v.iter().all(|b| *b == Some(is_and)) {
                    Some(is_and)
                } else {
                    None
                }
            }
        }
    }
    let root = FeatureJson::Or(w.candidates.iter().map(|c| c.feature.clone()).collect());
    ev(&root, &names, x, subset).is_some()
}

/// Shortest open path from `start` through `pts`, over all orders.
fn route(start: [f64; 2], pts: &[[f64; 2]]) -> f64 {
    fn go(from: [f64; 2], rest: &mut Vec<[f64; 2]>) -> f64 {
        if rest.is_empty() {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for i in 0..rest.len() {
            let p = rest.remove(i);
            best = best.min((from[0] - p[0]).hypot(from[1] - p[1]) + go(p, rest));
            rest.insert(i, p);
        }
        best
    }
    go(start, &mut pts.to_vec())
}

#[test]
fn certificates_match_enumeration_of_all_subsets_and_orders() {
    for (k, w) in small_instances(3, 120, 5).into_iter().enumerate() {
        let inst = Instance::from_wire(w.clone()).unwrap();
        let n = w.tests.0.len();
        let mut expected_bound = 0.0;
        for x in 0u64..(1 << n) {
            let mut best = f64::INFINITY;
            for s in 0u64..(1 << n) {
                if !decides(&w, x, s) {
                    continue;
                }
                let chosen: Vec<_> = (0..n)
                    .filter(|i| s >> i & 1 == 1)
                    .map(|i| &w.tests.0[i].1)
                    .collect();
                let mut c: f64 = chosen.iter().map(|t| t.cost).sum();
                if let Some(start) = w.start {
                    let pts: Vec<_> = chosen.iter().filter_map(|t| t.at).collect();
                    c += route(start, &pts);
                }
                best = best.min(c);
            }
            let got = certificate_cost(&inst, x);
            assert!(
                close(got, best),
                "instance {k}, x = {x:b}: {got} vs {best}\n{}",
                inst.to_json()
            );
            let weight: f64 = (0..n)
                .map(|i| {
                    let p = w.tests.0[i].1.p;
                    if x >> i & 1 == 1 { p } else { 1.0 - p }
                })
                .product();
            if weight > 0.0 {
                expected_bound += weight * best;
            }
        }
        let lb = lower_bound(&inst).unwrap();
        assert!(
            close(lb, expected_bound),
            "instance {k}: bound {lb} vs {expected_bound}"
        );
    }
}

#[test]
fn ratio_is_optimal_at_depth_two_with_fixed_costs() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for k in 0..300 {
        let shape = [Shape::OrOfAnds, Shape::AndOfOrs][k % 2];
        let mut w = Family {
            tests: rng.random_range(1..=8),
            shape,
            travel: false,
        }
        .wire(&mut rng);
        // Also mix disjunctive candidates into the OR of ANDs (still depth 2 once flattened).
        if shape == Shape::OrOfAnds && k % 4 == 0 && w.candidates.len() >= 2 {
            let a = w.candidates.pop().unwrap().feature;
            let b = w.candidates.pop().unwrap().feature;
            if let (FeatureJson::Test(_), FeatureJson::Test(_)) = (&a, &b) {
                w.candidates.push(ferret_eval::wire::CandidateJson {
                    name: "Kor".into(),
                    feature: FeatureJson::Or(vec![b, a]),
                });
            } else {
                w.candidates.push(ferret_eval::wire::CandidateJson {
                    name: "Ka".into(),
                    feature: a,
                });
                w.candidates.push(ferret_eval::wire::CandidateJson {
                    name: "Kb".into(),
                    feature: b,
                });
            }
        }
        let inst = Instance::from_wire(w).unwrap();
        let opt = Optimum::solve(&inst).unwrap().cost();
        let ratio = evaluate(&inst, &mut |s| policy::ratio(s)).unwrap();
        let stat = strategy_cost(&inst, "static-ratio", Default::default())
            .unwrap()
            .unwrap();
        assert!(
            close(ratio, opt),
            "instance {k}: ratio {ratio} vs opt {opt}\n{}",
            inst.to_json()
        );
        assert!(
            close(stat, opt),
            "instance {k}: static-ratio {stat} vs opt {opt}\n{}",
            inst.to_json()
        );
    }
}

type PolicyFn<'a> = dyn Fn(&State<'_>) -> TestId + 'a;

#[test]
fn memoised_evaluation_equals_the_decision_tree_walk() {
    for (k, w) in small_instances(5, 120, 6).into_iter().enumerate() {
        let inst = Instance::from_wire(w).unwrap();
        let plan = policy::StaticRatio::new(&inst);
        let policies: [(&str, &PolicyFn); 5] = [
            ("paper", &policy::paper),
            ("paper-ordered", &policy::paper_ordered),
            ("nearest", &policy::nearest),
            ("ratio", &policy::ratio),
            ("static-ratio", &|s| plan.choose(s)),
        ];
        for (name, p) in policies {
            let memo = evaluate(&inst, &mut |s| p(s)).unwrap();
            let tree = evaluate_tree(&inst, &mut |s| p(s)).unwrap().cost;
            assert!(
                close(memo, tree),
                "instance {k}, {name}: memoised {memo} vs tree {tree}"
            );
        }
    }
}

#[test]
fn canonical_form_commutes_with_transitions() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for (k, w) in small_instances(7, 150, 7).into_iter().enumerate() {
        let inst = Instance::from_wire(w).unwrap();
        let mut s = State::initial(&inst);
        while !s.is_terminal() {
            let rel: Vec<TestId> = s.relevant().collect();
            let c = s.canonical();
            assert_eq!(c.key(), s.key(), "instance {k}");
            assert_eq!(c.relevant().collect::<Vec<_>>(), rel, "instance {k}");
            assert_eq!(c.truth(inst.root()), s.truth(inst.root()), "instance {k}");
            for cand in inst.candidates() {
                assert_eq!(c.truth(cand.root()), s.truth(cand.root()), "instance {k}");
                assert!(
                    close(c.probability(cand.root()), s.probability(cand.root())),
                    "instance {k}"
                );
            }
            let f = rel[rng.random_range(0..rel.len())];
            let v = rng.random_bool(0.5);
            assert_eq!(c.after(f, v).key(), s.after(f, v).key(), "instance {k}");
            s = s.after(f, v);
        }
    }
}
