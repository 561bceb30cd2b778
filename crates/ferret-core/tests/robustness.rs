//! Edge cases of the engine's contract: queries that do not fit the domain,
//! argument resolution, viewpoints, terminal decisions, hopeless candidates.

use crate::common;

use common::{close, engine, engine_with, p_of};
use ferret_core::strategy::{Choice, Pick, Ties};
use ferret_core::{
    CheckMode, Decision, Engine, EngineConfig, EngineErrorKind, ObjectPercept, Observation,
    Observed, Percept, Strategy, TraceEvent, Vec2,
};
use ferret_lang::Domain;

#[test]
fn a_query_from_another_domain_is_refused_by_try_build() {
    // Feature #6 of `other` is `g`; in the test domain there is no such id
    // (and #0 is another feature), so the query must not be taken.
    let other = Domain::parse(
        "v(?o : object){ robot-actions: (look-at(?o)) }
         feature a(?x : object) by v(?x); feature b(?x : object) by v(?x);
         feature c(?x : object) by v(?x); feature d(?x : object) by v(?x);
         feature e(?x : object) by v(?x); feature f(?x : object) by v(?x);
         feature g(?x : object) by v(?x);
         query q = find(object(?x)):(<g(?x)>).",
    )
    .unwrap();
    let q = other.query("q").unwrap().clone();
    let err = Engine::builder(common::domain(), q)
        .try_build()
        .err()
        .unwrap();
    assert_eq!(err.kind(), EngineErrorKind::InvalidQuery);
    assert!(
        err.to_string()
            .contains("query `q` was checked against another domain"),
        "{err}"
    );
}

#[test]
fn a_query_of_an_identical_domain_parsed_again_is_taken() {
    // The fingerprint is of what the query's ids refer to, so parsing the
    // same text twice gives domains that own each other's queries.
    let q = common::domain().query("marked").unwrap().clone();
    assert!(Engine::builder(common::domain(), q).try_build().is_ok());
}

#[test]
fn settings_that_make_no_sense_are_refused() {
    let q = common::domain().query("marked").unwrap().clone();
    for (config, message) in [
        (
            EngineConfig {
                max_undecided: 0,
                ..EngineConfig::default()
            },
            "max_undecided = 0 must be at least 1",
        ),
        (
            EngineConfig {
                viewpoint_radius: f32::NAN,
                ..EngineConfig::default()
            },
            "viewpoint_radius = NaN must be a positive number of metres",
        ),
        (
            EngineConfig {
                viewpoint_radius: -1.0,
                ..EngineConfig::default()
            },
            "viewpoint_radius = -1 must be",
        ),
    ] {
        let err = Engine::builder(common::domain(), q.clone())
            .config(config)
            .try_build()
            .err()
            .unwrap();
        assert_eq!(err.kind(), EngineErrorKind::InvalidConfig);
        assert!(err.to_string().contains(message), "{err}");
    }
}

/// An object whose id looks like a location name does not capture the
/// location; arguments are resolved by their parameter's type.
#[test]
fn object_ids_do_not_capture_location_names() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    e.perceive([ObjectPercept::new("a/l1", "x").into()])
        .unwrap();
    let seen = Observation::new("observed-mark", &["a", "a/l1"], Observed::bool(true));
    e.perceive([seen.into()]).unwrap();
    assert_eq!(
        e.next_decision(),
        Decision::Found(ferret_core::Found {
            object: "a".into(),
            cancelled: None,
            confidence: 1.0,
        })
    );
}

/// A symbol in a query denotes the object of that name even when the object
/// is perceived after the candidate.
#[test]
fn query_symbols_denote_objects_perceived_later() {
    let d = Domain::parse(
        "v(?o : object, ?p : object){ robot-actions: (look-at(?o);look-at(?p)) }
         feature near(?x : object, ?y : object) by v(?x, ?y);
         query q = find(cup(?x)):(<near(?x, table-1)>).",
    )
    .unwrap();
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q).build();
    e.perceive([ObjectPercept::new("cup-1", "cup").into()])
        .unwrap();
    e.perceive([ObjectPercept::new("table-1", "table")
        .at(Vec2::new(2.0, 0.0))
        .into()])
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    assert_eq!(c.args, ["cup-1", "table-1"]);
    // The action knows where the table is, though the query was built before.
    assert_eq!(
        c.robot_actions[1].args[0].position(),
        Some(Vec2::new(2.0, 0.0))
    );
    let near = Observation::new("near", &["cup-1", "table-1"], Observed::bool(true));
    e.report(c.action, [near.into()]).unwrap();
    assert!(matches!(e.next_decision(), Decision::Found(_)));
}

#[test]
fn locations_follow_an_object_whose_position_is_learnt_later() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    assert!(e.viewpoints("a").iter().all(|(_, at)| at.is_none()));
    e.perceive([ObjectPercept::new("a", "x").at(Vec2::new(5.0, 0.0)).into()])
        .unwrap();
    let vs = e.viewpoints("a");
    assert_eq!(vs.len(), 3);
    for (name, at) in &vs {
        let at = at.unwrap_or_else(|| panic!("{name} has no position"));
        assert!(
            (at.distance(Vec2::new(5.0, 0.0)) - 1.0).abs() < 1e-5,
            "{name} at {at}"
        );
    }
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    // move-to(?l): the location checked, at the position listed for it.
    let listed = vs.iter().find(|(name, _)| *name == c.args[1]).unwrap().1;
    assert_eq!(c.robot_actions[0].args[0].position(), listed);
}

#[test]
fn generated_locations_face_the_robot_and_are_evenly_spread() {
    let mut e = engine("marked", 0);
    e.perceive([
        Percept::Robot {
            at: Vec2::new(0.0, 3.0),
        },
        ObjectPercept::new("a", "x").at(Vec2::ZERO).into(),
    ])
    .unwrap();
    let vs: Vec<Vec2> = e
        .viewpoints("a")
        .into_iter()
        .map(|(_, at)| at.unwrap())
        .collect();
    assert!(
        vs[0].distance(Vec2::new(0.0, 1.0)) < 1e-5,
        "the first faces the robot: {vs:?}"
    );
    for i in 0..3 {
        let d = vs[i].distance(vs[(i + 1) % 3]);
        assert!((d - 3f32.sqrt()).abs() < 1e-4, "{vs:?}");
    }
}

#[test]
fn generators_of_different_sizes_get_distinct_locations() {
    let d = Domain::parse(
        "look(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }
         feature seen(?x : object, ?l : location) by look(?x, ?l);
         feature two(?x : object) := (or for ?l in locations(?x, 2) : <seen(?x, ?l)>);
         feature four(?x : object) := (or for ?l in locations(?x, 4) : <seen(?x, ?l)>);
         query q = find(object(?x)):(and <two(?x)>, <four(?x)>).",
    )
    .unwrap();
    let q = d.query("q").unwrap().clone();
    let mut e = Engine::builder(d, q).build();
    e.perceive([ObjectPercept::new("a", "x").at(Vec2::ZERO).into()])
        .unwrap();
    let vs: Vec<Vec2> = e
        .viewpoints("a")
        .into_iter()
        .map(|(_, at)| at.unwrap())
        .collect();
    // Regenerated for the larger count: 4 points a quarter turn apart on
    // the default 1 m circle, from angle 0 (no robot to face).
    let want = [(1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0)];
    for (v, (x, y)) in vs.iter().zip(want) {
        assert!(v.distance(Vec2::new(x, y)) < 1e-6, "{vs:?}");
    }
}

#[test]
fn empty_viewpoints_and_unknown_locations_are_refused() {
    let mut e = engine("marked", 0);
    let err = e
        .perceive([ObjectPercept::new("a", "x").viewpoints(vec![]).into()])
        .unwrap_err();
    assert_eq!(err.kind(), EngineErrorKind::Invalid);
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    for bad in ["a/l9", "nowhere", "a/l0", "b/l1"] {
        let obs = Observation::new("observed-mark", &["a", bad], Observed::bool(true));
        let err = e.perceive([obs.into()]).unwrap_err();
        assert_eq!(err.kind(), EngineErrorKind::UnknownObject, "{bad}");
        assert!(
            err.to_string().contains("not an observation location"),
            "{err}"
        );
    }
}

/// The answer and a failure are each traced once, however often asked.
#[test]
fn terminal_decisions_are_traced_once() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    e.report(
        c.action,
        [Observation::new("observed-mark", &["a", &c.args[1]], Observed::bool(true)).into()],
    )
    .unwrap();
    for _ in 0..3 {
        assert!(matches!(e.next_decision(), Decision::Found(_)));
    }
    let decided = |e: &Engine| {
        e.trace()
            .iter()
            .filter(|t| matches!(t, TraceEvent::Decided { .. }))
            .count()
    };
    assert_eq!(decided(&e), 2);

    let mut e = engine("marked", 0);
    for _ in 0..3 {
        assert!(matches!(e.next_decision(), Decision::Failed(_)));
    }
    assert_eq!(decided(&e), 1);
    // New percepts may give it something to do again.
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    assert!(matches!(e.next_decision(), Decision::Check(_)));
}

/// A conjunction with a feature given up can never hold: its other features
/// are not checked in vain.
#[test]
fn a_candidate_with_a_given_up_conjunct_is_not_checked_further() {
    let mut e = engine_with(
        "ethanol-container",
        0,
        EngineConfig {
            max_undecided: 1,
            ..EngineConfig::default()
        },
    );
    e.perceive([ObjectPercept::new("c", "x").with("smell", "ethanol").into()])
        .unwrap();
    // Only the shape is left: one undecided look gives it up.
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    assert_eq!(c.simple_feature, "shape");
    e.report(
        c.action,
        [Observation::new("shape", &["c"], Observed::Undecided).into()],
    )
    .unwrap();
    assert!(matches!(
        e.next_decision(),
        Decision::Failed(f) if f.kind == ferret_core::FailedKind::Undecidable
    ));
    assert_eq!(e.observations(), 1);
}

#[test]
fn perceived_lists_each_decided_candidate_once() {
    let mut e = engine("marked", 0);
    e.perceive([ObjectPercept::new("a", "x").into()]).unwrap();
    let seen = || -> Percept {
        Observation::new("observed-mark", &["a", "a/l1"], Observed::bool(true)).into()
    };
    e.perceive([seen()]).unwrap();
    e.perceive([seen(), Percept::Robot { at: Vec2::ZERO }])
        .unwrap();
    let decided: Vec<usize> = e
        .trace()
        .iter()
        .filter_map(|t| match t {
            TraceEvent::Perceived { decided, .. } => Some(decided.len()),
            _ => None,
        })
        .collect();
    // The second batch decides nothing new: no event repeats `a`.
    assert_eq!(decided, [0, 1]);
}

/// A graded belief replaces a prior; the smell prior conditioned on an
/// unknown shape is the average of its cases weighted by the shape prior.
/// Under the paper's checks the two leaves are combined by Eq. (2) as if
/// independent; under Bayes (issue 13) exactly, over the shape they share.
#[test]
fn beliefs_and_marginal_conditional_priors() {
    // Table: check mode -> (P before the belief, P after it), by hand.
    // Perfect, before: container 1 - (1 - 1/4)^2 = 7/16, smell (.7 + .3 + .05 + .05) / 4.
    // Perfect, after: shape = cup .9, the 3 others .1 / 3 each; Eq. (2) over the two leaves.
    let container = 1.0 - (1.0 - 0.1 / 3.0) * (1.0 - 0.9);
    let smell = 0.9 * 0.7 + 0.1 / 3.0 * (0.3 + 0.05 + 0.05);
    // Bayes: P(cup)·.7 + P(garbage-can)·.3, the other shapes not containers.
    let cases = [
        (
            CheckMode::Perfect,
            7.0 / 16.0 * (0.7 + 0.3 + 0.05 + 0.05) / 4.0,
            container * smell,
        ),
        (
            CheckMode::Bayes,
            0.25 * 0.7 + 0.25 * 0.3,
            0.9 * 0.7 + 0.1 / 3.0 * 0.3,
        ),
    ];
    for (check_mode, before, after) in cases {
        let config = EngineConfig {
            check_mode,
            ..EngineConfig::default()
        };
        let mut e = engine_with("ethanol-container", 0, config);
        e.perceive([ObjectPercept::new("c", "x").into()]).unwrap();
        assert!(
            close(p_of(&e, "c"), before),
            "{check_mode:?}: {}",
            p_of(&e, "c")
        );
        let belief = Percept::Belief {
            feature: "shape".into(),
            args: vec!["c".into()],
            value: "cup".into(),
            p: 0.9,
        };
        e.perceive([belief]).unwrap();
        assert!(
            close(p_of(&e, "c"), after),
            "{check_mode:?}: {}",
            p_of(&e, "c")
        );
    }
}

/// A strategy that answers out of range cannot make the engine panic.
#[test]
fn an_out_of_range_pick_is_clamped() {
    struct Wild;
    impl Strategy for Wild {
        fn score(&mut self, _: &Choice<'_, '_>) -> f64 {
            0.0
        }
        fn best_candidate(
            &mut self,
            _: &[ferret_core::strategy::CandidateView<'_>],
            _: &mut Ties<'_>,
        ) -> Pick {
            Pick {
                index: 99,
                score: 0.0,
                tied: 1,
            }
        }
    }
    let d = common::domain();
    let q = d.query("marked").unwrap().clone();
    let mut e = Engine::builder(d, q).strategy(Wild).build();
    e.perceive([
        ObjectPercept::new("a", "x").into(),
        ObjectPercept::new("b", "x").into(),
    ])
    .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    assert_eq!(c.candidate, "b");
}
