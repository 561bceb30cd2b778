//! Bad input gets a typed error and leaves the engine's state unchanged.

mod common;

use common::engine;
use ferret_core::{
    ActionId, Decision, EngineErrorKind, ObjectPercept, Observation, Observed, Percept, Vec2,
};

fn snapshot(e: &ferret_core::Engine) -> String {
    format!(
        "{:?} {:?} {} {}",
        e.candidates(),
        e.pending(),
        e.evaluations(),
        e.trace().len()
    )
}

#[test]
fn bad_percepts_are_refused_whole() {
    let good = || -> Percept {
        ObjectPercept::new("gb-9", "gas-bottle")
            .with("shape", "gas-bottle")
            .into()
    };
    let table: Vec<(&str, Percept, EngineErrorKind, &str)> = vec![
        (
            "unknown feature",
            Observation::new("colour", &["gb-1"], Observed::Value("red".into())).into(),
            EngineErrorKind::UnknownFeature,
            "unknown feature `colour`",
        ),
        (
            "complex feature observed",
            Observation::new("marked", &["gb-1"], Observed::bool(true)).into(),
            EngineErrorKind::UnknownFeature,
            "`marked` is a complex feature",
        ),
        (
            "wrong arity",
            Observation::new("observed-mark", &["gb-1"], Observed::bool(true)).into(),
            EngineErrorKind::WrongArity,
            "takes 2 argument(s), the percept gives 1",
        ),
        (
            "unknown value",
            ObjectPercept::new("gb-2", "x")
                .with("shape", "sphere")
                .into(),
            EngineErrorKind::UnknownValue,
            "`sphere` is not a value of `shape`",
        ),
        (
            "unknown object",
            Observation::new("smell", &["ghost"], Observed::Value("none".into())).into(),
            EngineErrorKind::UnknownObject,
            "object `ghost` was never perceived",
        ),
        (
            "probability out of range",
            Percept::Belief {
                feature: "smell".into(),
                args: vec!["gb-1".into()],
                value: "ethanol".into(),
                p: 1.5,
            },
            EngineErrorKind::ProbabilityOutOfRange,
            "probability 1.5",
        ),
        (
            "NaN probability",
            Percept::Belief {
                feature: "smell".into(),
                args: vec!["gb-1".into()],
                value: "ethanol".into(),
                p: f64::NAN,
            },
            EngineErrorKind::ProbabilityOutOfRange,
            "outside [0, 1]",
        ),
        (
            "position not finite",
            Percept::Robot {
                at: Vec2::new(f32::INFINITY, 0.0),
            },
            EngineErrorKind::InvalidPosition,
            "is not finite",
        ),
        (
            "empty id",
            ObjectPercept::new("", "cup").into(),
            EngineErrorKind::Invalid,
            "empty id",
        ),
    ];
    for (name, bad, kind, message) in table {
        let mut e = engine("marked-gas-bottle", 0);
        e.perceive([ObjectPercept::new("gb-1", "gas-bottle")
            .with("shape", "gas-bottle")
            .into()])
            .unwrap();
        let _ = e.next_decision();
        let before = snapshot(&e);
        // The good percept comes first: it must not be applied either.
        let err = e.perceive([good(), bad.clone()]).unwrap_err();
        assert_eq!(err.kind(), kind, "{name}: {err}");
        assert!(err.to_string().contains(message), "{name}: {err}");
        assert!(err.to_string().starts_with("percept 1: "), "{name}: {err}");
        assert_eq!(err.percept_index(), Some(1));
        assert_eq!(snapshot(&e), before, "{name}: state changed");
        // Through report, too: the pending action stays pending.
        let action = e.pending().and_then(Decision::action).unwrap();
        let err = e.report(action, [good(), bad]).unwrap_err();
        assert_eq!(err.kind(), kind, "{name} via report");
        assert_eq!(snapshot(&e), before, "{name}: state changed by report");
    }
}

#[test]
fn report_for_an_action_never_issued_is_refused() {
    let mut e = engine("marked", 0);
    let err = e.report(ActionId(7), []).unwrap_err();
    assert_eq!(err.kind(), EngineErrorKind::UnknownAction);
    assert_eq!(
        err.to_string(),
        "no action #7 awaits a report; no action is pending"
    );

    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    let before = snapshot(&e);
    let err = e.report(ActionId(c.action.0 + 1), []).unwrap_err();
    assert_eq!(err.action(), Some(ActionId(c.action.0 + 1)));
    assert!(
        err.to_string()
            .contains(&format!("the pending action is {}", c.action)),
        "{err}"
    );
    assert_eq!(snapshot(&e), before);
    // The right id still closes it, once.
    e.report(c.action, []).unwrap();
    assert_eq!(
        e.report(c.action, []).unwrap_err().kind(),
        EngineErrorKind::UnknownAction
    );
}

#[test]
fn asking_again_returns_the_pending_decision() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    let first = e.next_decision();
    assert_eq!(e.next_decision(), first);
    assert_eq!(
        e.trace()
            .iter()
            .filter(|t| matches!(t, ferret_core::TraceEvent::Decided { .. }))
            .count(),
        1
    );
}
