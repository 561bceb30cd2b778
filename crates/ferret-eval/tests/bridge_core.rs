//! The core strategies (`ferret_core::strategy::by_name`) evaluated exactly
//! through the bridge, against the reference policies on abstract states.

use ferret_core::strategy::by_name;
use ferret_eval::bridge::engine_cost;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Instance, State, TestId, evaluate, policy};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn instances(seed: u64, travel: bool) -> Vec<Instance> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut out = vec![];
    for shape in [Shape::OrOfAnds, Shape::AndOfOrs, Shape::Depth3] {
        for tests in 1..=6 {
            for _ in 0..3 {
                out.push(
                    Family {
                        tests,
                        shape,
                        travel,
                    }
                    .draw(&mut rng)
                    .unwrap(),
                );
            }
        }
    }
    out
}

fn mismatches(name: &str, reference: fn(&State<'_>) -> TestId, travel: bool) -> Vec<String> {
    let mut bad = vec![];
    for (k, i) in instances(31, travel).into_iter().enumerate() {
        let r = evaluate(&i, &mut |s| reference(s)).unwrap();
        let e = engine_cost(&i, &|| by_name(name).unwrap()).unwrap();
        if (e - r).abs() > 1e-9 * (1.0 + r.abs()) {
            bad.push(format!("#{k}: engine {e} reference {r} {}", i.to_json()));
        }
    }
    bad
}

/// Each core strategy with a reference counterpart agrees with it exactly
/// (1e-9), with and without travel, depth 2 and 3, N ≤ 6.
#[test]
fn core_strategies_equal_the_reference_policies() {
    for travel in [false, true] {
        for (name, f) in [
            ("paper", policy::paper as fn(&State<'_>) -> TestId),
            ("paper-ordered", policy::paper_ordered),
            ("nearest", policy::nearest),
            ("ratio", policy::ratio),
        ] {
            let bad = mismatches(name, f, travel);
            assert!(bad.is_empty(), "{name} travel={travel}: {bad:#?}");
        }
    }
}

/// `infogain` has no reference: it runs exactly, above the optimum.
/// (`utility` may stop or accept before the search is over, which the
/// instance's cost model has no outcome for: not evaluated here.)
#[test]
fn infogain_runs_exactly() {
    for travel in [false, true] {
        for i in instances(32, travel) {
            let opt = ferret_eval::Optimum::solve(&i).unwrap().cost();
            let c = engine_cost(&i, &|| by_name("infogain").unwrap()).unwrap();
            assert!(c >= opt - 1e-9, "infogain: {c} < {opt}");
        }
    }
}
