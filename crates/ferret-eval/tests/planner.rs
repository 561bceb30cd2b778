//! The `planner` and `rollout` engine strategies, evaluated exactly
//! through the bridge.

use crate::common;

use common::{and, close, inst, t};
use ferret_core::{Decision, Percept};
use ferret_eval::bridge::{Bridge, engine_cost, engine_cost_with};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::planner::{Planner, PlannerConfig};
use ferret_eval::rollout::{Rollout, rollout_choice};
use ferret_eval::{Instance, Optimum, SolveOptions, State, evaluate, policy};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn small(rng: &mut ChaCha8Rng, travel: bool, per: usize) -> Vec<Instance> {
    let mut out = vec![];
    for fam in common::small_families(travel) {
        for _ in 0..per {
            out.push(fam.draw(rng).unwrap());
        }
    }
    out
}

/// With no candidate appearing mid-run, the planner is optimal; it plans
/// once per instance (clones share the plan across the bridge's engines).
#[test]
fn planner_is_optimal_and_plans_once() {
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    for travel in [false, true] {
        // Travel: the engine's positions are f32, so near-ties may resolve
        // differently by ~1e-7; without travel the figures agree to 1e-9.
        let tol = if travel { 1e-6 } else { 1e-9 };
        for (k, i) in small(&mut rng, travel, 2).into_iter().enumerate() {
            let opt = Optimum::solve(&i).unwrap().cost();
            let planner = Planner::new(PlannerConfig::default());
            let e = engine_cost_with(&i, SolveOptions::default(), &|| planner.boxed()).unwrap();
            let c = e.cost;
            assert!(
                (c - opt).abs() <= tol * (1.0 + opt),
                "travel {travel}, instance {k}: planner {c} vs optimum {opt}\n{}",
                i.to_json()
            );
            let s = planner.handle().stats();
            assert_eq!(s.replans, 1, "instance {k}: {s:?}");
            assert_eq!(s.budget_hits + s.too_large + s.fallback_decisions, 0);
            // The bridge asks once per canonical state it reaches; the
            // plan holds every state the programme solved, those among them.
            assert_eq!(s.decisions, e.states as u64, "{s:?}");
            assert!(s.plan_states >= s.decisions, "{s:?}");
            assert!(s.max_planning_time <= s.planning_time);
        }
    }
}

/// Refusing to plan (too many tests) falls back to ratio, recorded.
#[test]
fn planner_falls_back_to_ratio_when_too_large() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    for i in small(&mut rng, true, 1) {
        let planner = Planner::new(PlannerConfig {
            max_tests: 0,
            ..PlannerConfig::default()
        });
        let c = engine_cost(&i, &|| planner.boxed()).unwrap();
        let r = evaluate(&i, &mut |s| policy::ratio(s)).unwrap();
        assert!(close(c, r), "{c} vs ratio {r}");
        let s = planner.handle().stats();
        assert_eq!(s.too_large, 1, "{s:?}");
        assert_eq!(s.fallback_decisions, s.decisions);
    }
}

/// A zero budget: whether the plan was discarded depends on the clock,
/// but what follows from it does not.
#[test]
fn planner_budget_hit_is_recorded_and_falls_back() {
    let i = inst(
        &[0.9, 0.5, 0.2],
        &[1.0, 2.0, 3.0],
        vec![and(vec![t(0), t(1), t(2)])],
    );
    let planner = Planner::new(PlannerConfig {
        budget: std::time::Duration::ZERO,
        ..PlannerConfig::default()
    });
    let c = engine_cost(&i, &|| planner.boxed()).unwrap();
    let s = planner.handle().stats();
    if s.budget_hits > 0 {
        let r = evaluate(&i, &mut |s| policy::ratio(s)).unwrap();
        assert!(close(c, r), "{c} vs ratio {r}");
        assert_eq!(s.fallback_decisions, s.decisions);
        assert_eq!(s.replans, 1, "no retry until a new candidate: {s:?}");
    } else {
        assert!(close(c, 3.5), "{c}");
    }
    planner.handle().reset();
    assert_eq!(planner.handle().stats().decisions, 0);
}

/// One engine over an episode: a candidate perceived mid-run makes the
/// planner replan from scratch.
#[test]
fn planner_replans_when_a_candidate_appears() {
    // K1 = x0 ∧ x1, K2 = x2 ∧ x3; K2 is perceived after the first check.
    let i = inst(
        &[0.6, 0.7, 0.9, 0.8],
        &[1.0, 2.0, 4.0, 3.0],
        vec![and(vec![t(0), t(1)]), and(vec![t(2), t(3)])],
    );
    let b = Bridge::new(&i).unwrap();
    let all = b.percepts(&State::initial(&i));
    let about_c1 = |p: &Percept| match p {
        Percept::Object(o) => o.id == "c1",
        Percept::Observation(o) => o.args[0] == "c1",
        _ => false,
    };
    let (later, now): (Vec<Percept>, Vec<Percept>) = all.into_iter().partition(about_c1);
    let planner = Planner::new(PlannerConfig::default());
    let mut e =
        ferret_core::Engine::builder(b.domain().clone(), b.domain().query("q").unwrap().clone())
            .boxed_strategy(planner.boxed())
            .build();
    e.perceive(now).unwrap();
    let Decision::Check(first) = e.next_decision() else {
        panic!("a check")
    };
    assert_eq!(planner.handle().stats().replans, 1);
    let seen = ferret_core::Observation::new(
        &first.simple_feature,
        &first.args.iter().map(String::as_str).collect::<Vec<_>>(),
        ferret_core::Observed::bool(true),
    );
    e.report(first.action, [seen.into()]).unwrap();
    e.perceive(later).unwrap();
    let Decision::Check(_) = e.next_decision() else {
        panic!("a check")
    };
    let s = planner.handle().stats();
    assert_eq!(s.replans, 2, "{s:?}");
    assert_eq!(s.decisions, 2);
}

/// Same instance, same choices: the planner's and rollout's costs are
/// reproducible bit for bit.
#[test]
fn planner_and_rollout_are_deterministic() {
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    for i in small(&mut rng, true, 1).into_iter().take(12) {
        let p1 = Planner::new(PlannerConfig::default());
        let p2 = Planner::new(PlannerConfig::default());
        let a = engine_cost(&i, &|| p1.boxed()).unwrap();
        let b = engine_cost(&i, &|| p2.boxed()).unwrap();
        assert_eq!(a.to_bits(), b.to_bits());
        let a = engine_cost(&i, &|| Rollout::new(2).boxed()).unwrap();
        let b = engine_cost(&i, &|| Rollout::new(2).boxed()).unwrap();
        assert_eq!(a.to_bits(), b.to_bits());
    }
}

/// rollout(0) is ratio; rollout(h) never costs more than ratio, and the
/// engine's rollout equals the rule on abstract states.
#[test]
fn rollout_improves_on_ratio() {
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    for travel in [false, true] {
        let fam = Family {
            tests: 6,
            shape: Shape::Depth3,
            travel,
        };
        let (mut sum_ratio, mut sum_roll, mut n) = (0.0, 0.0, 0.0);
        for k in 0..25 {
            let i = fam.draw(&mut rng).unwrap();
            let opt = Optimum::solve(&i).unwrap().cost();
            let r = evaluate(&i, &mut |s| policy::ratio(s)).unwrap();
            let r0 = engine_cost(&i, &|| Rollout::new(0).boxed()).unwrap();
            assert!((r0 - r).abs() <= 1e-6 * (1.0 + r), "{r0} vs {r}");
            let h2 = engine_cost(&i, &|| Rollout::new(2).boxed()).unwrap();
            let abstract2 = evaluate(&i, &mut |s| rollout_choice(s, 2)).unwrap();
            assert!(
                (h2 - abstract2).abs() <= 1e-6 * (1.0 + h2),
                "instance {k}: engine rollout {h2} vs abstract {abstract2}"
            );
            assert!(h2 <= r + 1e-9, "instance {k}: rollout {h2} > ratio {r}");
            assert!(h2 >= opt - 1e-9);
            let h3 = evaluate(&i, &mut |s| rollout_choice(s, 3)).unwrap();
            assert!(h3 <= r + 1e-9 && h3 >= opt - 1e-9);
            sum_ratio += r / opt;
            sum_roll += h2 / opt;
            n += 1.0;
        }
        assert!(
            sum_roll / n <= sum_ratio / n,
            "travel {travel}: rollout {} vs ratio {}",
            sum_roll / n,
            sum_ratio / n
        );
    }
}
