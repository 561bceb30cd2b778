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

/// `utility` with reward R and penalty F on K123, evaluated exactly.
fn utility(reward: f64, penalty: f64) -> ferret_eval::Stopping {
    let inst = Instance::from_json(K123).unwrap();
    let make = || -> Box<dyn Strategy> { Box::new(Steer::new(Utility { reward, penalty })) };
    engine_stopping(&inst, &make).unwrap()
}

#[test]
fn with_a_small_reward_utility_stops_where_its_rule_says() {
    // Mega-tests (C, P), ANDs in ascending C/(1 − p): K1 = f0, f1:
    // (1 + .6·2, .42) = (2.2, .42); K2 = f3, f2: (3 + .8·4, .72) = (6.2, .72);
    // K3 = (1, .5). With R = 3 only K3 is worth checking (R·P > C: 1.5 > 1),
    // so checking is worth EU = 1.5 − 1 = .5. Accepting K2 (the most
    // probable) is worth A = 3·.72 − F·.28.
    let cases = [
        // F = 3: A = 1.32 ≥ EU: it accepts K2 at once, for free.
        (3.0, 0.0, 1.0),
        // F = 7: A = .2 < EU: it checks f4 (cost 1); true (.5) verifies K3;
        // false (.5) leaves EU = 0 ≤ A = .2: it accepts K2. Stops with .5.
        (7.0, 1.0, 0.5),
        // F = 30: A = −6.24: it checks f4; when false, EU = 0 and A < 0: it
        // gives up. Stops with .5, after the same cost.
        (30.0, 1.0, 0.5),
    ];
    for (penalty, cost, p_stopped) in cases {
        let s = utility(3.0, penalty);
        assert!((s.cost - cost).abs() < 1e-9, "F = {penalty}: {s:?}");
        assert!(
            (s.p_stopped - p_stopped).abs() < 1e-9,
            "F = {penalty}: {s:?}"
        );
    }
    // A reward too small for any check and a large penalty: A < 0 and EU =
    // 0, so it gives up at once, for free.
    let s = utility(0.1, 100.0);
    assert_eq!((s.cost, s.p_stopped), (0.0, 1.0));
}
