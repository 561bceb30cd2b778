//! `planner` and `rollout` on more open tests than an instance holds: they
//! decide by `ratio` instead of panicking, and the planner records it.

use ferret_core::{Decision, Engine, ObjectPercept};
use ferret_eval::{Planner, PlannerConfig, Rollout};
use ferret_lang::Domain;

fn engine(strategy: Box<dyn ferret_core::Strategy>) -> Engine {
    let d = Domain::parse(
        "v(?o : object){ robot-actions: (look-at(?o)) }
         feature x0(?x : object) by v(?x);
         feature x1(?x : object) by v(?x);
         query q = find(object(?x)):(and <x0(?x)>, <x1(?x)>).",
    )
    .unwrap();
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q).boxed_strategy(strategy).build();
    // 33 candidates of 2 open tests: 66 > the 64 tests an instance holds.
    e.perceive((0..33).map(|i| ObjectPercept::new(format!("o{i}"), "x").into()))
        .unwrap();
    e
}

#[test]
fn planner_falls_back_to_ratio_past_the_instance_size() {
    let planner = Planner::new(PlannerConfig::default());
    let handle = planner.handle();
    let mut e = engine(planner.boxed());
    assert!(matches!(e.next_decision(), Decision::Check(_)));
    let stats = handle.stats();
    assert_eq!(stats.too_large, 1);
    assert_eq!(stats.fallback_decisions, 1);
}

#[test]
fn rollout_falls_back_to_ratio_past_its_cap() {
    let mut e = engine(Rollout::default().boxed());
    assert!(matches!(e.next_decision(), Decision::Check(_)));
}
