//! `utility`, which may accept or give up, evaluated exactly.

use ferret_core::Strategy;
use ferret_core::strategy::{Steer, Utility};
use ferret_eval::{Instance, engine_stopping, solve};

/// K1 = f0(.6, 1) AND f1(.7, 2), K2 = f2(.9, 4) AND f3(.8, 3), K3 = f4(.5, 1).
const K123: &str = r#"{"tests": {"f0": {"p": 0.6, "cost": 1}, "f1": {"p": 0.7, "cost": 2},
  "f2": {"p": 0.9, "cost": 4}, "f3": {"p": 0.8, "cost": 3}, "f4": {"p": 0.5, "cost": 1}},
 "candidates": [{"name": "K1", "feature": {"and": [{"test": "f0"}, {"test": "f1"}]}},
                {"name": "K2", "feature": {"and": [{"test": "f2"}, {"test": "f3"}]}},
                {"name": "K3", "feature": {"test": "f4"}}]}"#;

#[test]
fn with_a_large_reward_utility_checks_to_the_end_like_ratio() {
    let inst = Instance::from_json(K123).unwrap();
    let report = solve(&inst).unwrap();
    let (name, cost, stopped) = &report.stopping[0];
    assert_eq!(name, "utility");
    assert_eq!(*stopped, 0.0);
    assert!(
        (cost - report.strategy("ratio").unwrap()).abs() < 1e-9,
        "{cost}"
    );
    assert!((cost - 3.898).abs() < 1e-9, "{cost}");
    assert!(report.to_json().contains("\"stopped\""));
}

#[test]
fn with_a_small_reward_utility_stops_and_spends_less() {
    let inst = Instance::from_json(K123).unwrap();
    let opt = ferret_eval::Optimum::solve(&inst).unwrap().cost();
    // R = 3: checking K2 (C = 4 + .9·3) is not worth its reward.
    let make = || -> Box<dyn Strategy> {
        Box::new(Steer::new(Utility {
            reward: 3.0,
            penalty: 3.0,
        }))
    };
    let s = engine_stopping(&inst, &make).unwrap();
    assert!(s.p_stopped > 0.0 && s.p_stopped <= 1.0, "{s:?}");
    assert!(
        s.cost < opt,
        "stopping early spends less than finishing: {s:?} vs {opt}"
    );
    // A reward too small for any check: it stops at once, for free.
    let never = || -> Box<dyn Strategy> {
        Box::new(Steer::new(Utility {
            reward: 0.1,
            penalty: 100.0,
        }))
    };
    let s = engine_stopping(&inst, &never).unwrap();
    assert_eq!((s.cost, s.p_stopped), (0.0, 1.0));
}
