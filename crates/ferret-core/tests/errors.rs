//! Bad input gets a typed error and leaves the engine's state unchanged.

use crate::common;

use common::engine;
use ferret_core::{
    ActionId, Decision, EngineErrorKind, ObjectPercept, Observation, Observed, Percept, Vec2,
};

fn snapshot(e: &ferret_core::Engine) -> String {
    format!(
        "{:?} {:?} {} {}",
        e.candidates().collect::<Vec<_>>(),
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
    e.report(c.action, [c.answer(Observed::Undecided)]).unwrap();
    assert_eq!(
        e.report(c.action, [c.answer(true)]).unwrap_err().kind(),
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

/// A check's report must read the checked fact or say it stayed
/// undecided: anything else is refused, naming the fact expected, and
/// changes nothing.
#[test]
fn a_report_that_does_not_answer_its_check_is_refused() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    let fact = format!("observed-mark(gb-1, {})", c.args[1]);
    let other = if c.args[1] == "gb-1/l1" {
        "gb-1/l2"
    } else {
        "gb-1/l1"
    };
    let table: Vec<(&str, Vec<Percept>)> = vec![
        ("nothing", vec![]),
        ("only the robot", vec![Percept::Robot { at: Vec2::ZERO }]),
        (
            "another location",
            vec![Observation::new("observed-mark", &["gb-1", other], Observed::bool(true)).into()],
        ),
    ];
    for (name, percepts) in table {
        let before = snapshot(&e);
        let err = e.report(c.action, percepts).unwrap_err();
        assert_eq!(err.kind(), EngineErrorKind::Unanswered, "{name}");
        assert_eq!(err.action(), Some(c.action), "{name}");
        assert!(
            err.to_string().contains(&format!(
                "action {} does not answer its check: expected an observation of {fact}",
                c.action
            )),
            "{name}: {err}"
        );
        assert_eq!(snapshot(&e), before, "{name}: state changed");
    }
    // Undecided is an answer: the try is counted and the action closed.
    assert_eq!(
        e.report(c.action, [c.answer(Observed::Undecided)]),
        Ok(Some(ferret_core::Truth::Undecided))
    );
    assert_eq!(e.observations(), 1);
}

/// `Check::answer` builds the observation of the checked fact, typed.
#[test]
fn a_check_answers_itself() {
    let mut e = engine("ethanol-container", 0);
    e.perceive([ObjectPercept::new("cup-1", "cup").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    let args: Vec<&str> = c.args.iter().map(String::as_str).collect();
    let by_hand =
        |value: Observed| -> Percept { Observation::new(&c.simple_feature, &args, value).into() };
    assert_eq!(c.answer(true), by_hand(Observed::Value("true".into())));
    assert_eq!(c.answer(false), by_hand(Observed::Value("false".into())));
    assert_eq!(c.answer("cup"), by_hand(Observed::Value("cup".into())));
    assert_eq!(
        c.answer(String::from("box")),
        by_hand(Observed::Value("box".into()))
    );
    assert_eq!(c.answer(Observed::Undecided), by_hand(Observed::Undecided));
}

/// A complete match perceived while a check is in flight ends the search:
/// `Found` names the cancelled action, and its late report gets an error of
/// its own kind.
#[test]
fn a_late_report_on_a_cancelled_action_says_so() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    // The mark is seen by another sensor before the robot reports.
    e.perceive([c.answer(true)]).unwrap();
    // The test domain declares no sensor model: a reading is certain.
    let found = ferret_core::Found {
        object: "gb-1".into(),
        cancelled: Some(c.action),
        confidence: 1.0,
    };
    assert_eq!(e.next_decision(), Decision::Found(found.clone()));
    assert_eq!(e.next_decision(), Decision::Found(found), "asked again");
    let err = e.report(c.action, [c.answer(true)]).unwrap_err();
    assert_eq!(err.kind(), EngineErrorKind::Cancelled);
    assert_eq!(
        err.to_string(),
        format!(
            "action {} was cancelled when the search ended (gb-1 was found): its report is not needed",
            c.action
        )
    );
    // Another id is still unknown, not cancelled.
    let err = e.report(ActionId(c.action.0 + 1), []).unwrap_err();
    assert_eq!(err.kind(), EngineErrorKind::UnknownAction);
}

/// Found with nothing in flight cancels nothing.
#[test]
fn found_on_a_report_cancels_nothing() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("gb-1", "gas-bottle").into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    e.report(c.action, [c.answer(true)]).unwrap();
    assert_eq!(
        e.next_decision(),
        Decision::Found(ferret_core::Found {
            object: "gb-1".into(),
            cancelled: None,
            confidence: 1.0,
        })
    );
}

/// The engine can move between threads (a service, a Python binding).
#[test]
fn the_engine_is_send() {
    fn send<T: Send>(_: &T) {}
    let e = engine("marked", 0);
    send(&e);
    let moved = std::thread::spawn(move || e.observations()).join().unwrap();
    assert_eq!(moved, 0);
}
