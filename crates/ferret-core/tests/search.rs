//! The search loop: exploration, failure, retries of undecided checks,
//! termination under arbitrary answers, determinism, strategies.

use crate::common;

use common::{drive, engine, engine_with};
use ferret_core::{
    Decision, EngineConfig, FailedKind, Nearest, ObjectPercept, Observation, Observed, Percept,
    Truth, Vec2,
};
use proptest::prelude::*;

fn sector(name: &str, x: f32) -> Percept {
    Percept::Sector {
        name: name.into(),
        at: Vec2::new(x, 0.0),
    }
}

/// With no candidate, the robot explores unvisited sectors, nearest first,
/// and finds an object hidden in another one; with none left it fails.
#[test]
fn explores_unvisited_sectors_then_fails() {
    let mut e = engine("marked-gas-bottle", 0);
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        sector("kitchen", 10.0),
        sector("corridor", 3.0),
    ])
    .unwrap();
    let Decision::Explore(x) = e.next_decision() else {
        panic!()
    };
    assert_eq!(x.sector, "corridor");
    e.report(
        x.action,
        [Percept::Robot {
            at: Vec2::new(3.0, 0.0),
        }],
    )
    .unwrap();
    let Decision::Explore(x) = e.next_decision() else {
        panic!()
    };
    assert_eq!(x.sector, "kitchen");
    // The kitchen holds a marked gas bottle.
    let bottle = ObjectPercept::new("gb-7", "gas-bottle")
        .at(Vec2::new(11.0, 1.0))
        .with("shape", "gas-bottle");
    e.report(x.action, [bottle.into()]).unwrap();
    let (end, checks) = drive(
        &mut e,
        |c| {
            vec![
                Observation::new(
                    "observed-mark",
                    &[&c.args[0], &c.args[1]],
                    Observed::bool(true),
                )
                .into(),
            ]
        },
        |_| vec![],
        10,
    );
    assert_eq!(
        end,
        Decision::Found(ferret_core::Found {
            object: "gb-7".into(),
            cancelled: None,
            confidence: 1.0,
        })
    );
    assert_eq!(checks.len(), 1);

    let mut e = engine("marked-gas-bottle", 0);
    e.perceive([sector("hall", 1.0)]).unwrap();
    let (end, _) = drive(&mut e, |_| vec![], |_| vec![], 10);
    assert!(matches!(end, Decision::Failed(f) if f.kind == FailedKind::NoCandidate));
}

/// A leaf that keeps returning u is retried at most `max_undecided` times;
/// then the candidate is undecidable and the search ends.
#[test]
fn undecided_checks_are_retried_a_bounded_number_of_times() {
    for max in [1, 2, 5] {
        let config = EngineConfig {
            max_undecided: max,
            ..EngineConfig::default()
        };
        let mut e = engine_with("marked-gas-bottle", 0, config);
        e.perceive([ObjectPercept::new("gb-1", "gas-bottle")
            .with("shape", "gas-bottle")
            .into()])
            .unwrap();
        let (end, checks) = drive(
            &mut e,
            |c| {
                vec![
                    Observation::new(
                        "observed-mark",
                        &[&c.args[0], &c.args[1]],
                        Observed::Undecided,
                    )
                    .into(),
                ]
            },
            |_| vec![],
            100,
        );
        assert!(matches!(end, Decision::Failed(f) if f.kind == FailedKind::Undecidable));
        assert_eq!(
            checks.len() as u32,
            3 * max,
            "3 locations, {max} tries each"
        );
        assert_eq!(e.candidates().next().unwrap().truth, Truth::Undecided);
    }
}

/// A complete match at perception time is answered at once.
#[test]
fn complete_match_is_answered_without_checking() {
    let mut e = engine("ethanol-container", 0);
    e.perceive([ObjectPercept::new("cup-1", "cup")
        .with("shape", "cup")
        .with("smell", "ethanol")
        .into()])
        .unwrap();
    assert_eq!(
        e.next_decision(),
        Decision::Found(ferret_core::Found {
            object: "cup-1".into(),
            cancelled: None,
            confidence: 1.0,
        })
    );
    assert_eq!(e.observations(), 0);
}

/// The distance criterion checks the nearest observation location first.
#[test]
fn nearest_criterion_goes_to_the_closest_location() {
    let d = common::domain();
    let q = d.query("ethanol-container").unwrap().clone();
    let mut e = ferret_core::Engine::builder(d, q).strategy(Nearest).build();
    e.perceive([
        Percept::Robot { at: Vec2::ZERO },
        ObjectPercept::new("cup-far", "cup")
            .at(Vec2::new(9.0, 0.0))
            .with("shape", "cup")
            .into(),
        ObjectPercept::new("gc-near", "garbage-can")
            .at(Vec2::new(2.0, 0.0))
            .with("shape", "garbage-can")
            .into(),
    ])
    .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    assert_eq!(c.candidate, "gc-near");
    assert_eq!(e.strategy_name(), "nearest");
}

fn run_traced(seed: u64) -> Vec<String> {
    let mut e = engine("marked-gas-bottle", seed);
    e.perceive((1..=4).map(|i| {
        ObjectPercept::new(format!("gb-{i}"), "gas-bottle")
            .at(Vec2::new(i as f32, 2.0))
            .with("shape", "gas-bottle")
            .into()
    }))
    .unwrap();
    drive(
        &mut e,
        |c| {
            vec![
                Observation::new(
                    "observed-mark",
                    &[&c.args[0], &c.args[1]],
                    Observed::bool(c.args[1] == "gb-4/l2"),
                )
                .into(),
            ]
        },
        |_| vec![],
        50,
    );
    e.trace().iter().map(|t| t.to_json_line()).collect()
}

#[test]
fn same_seed_same_trace() {
    for seed in 0..10 {
        assert_eq!(run_traced(seed), run_traced(seed));
    }
    let distinct: std::collections::BTreeSet<Vec<String>> = (0..10).map(run_traced).collect();
    assert!(distinct.len() > 1, "tie-breaks depend on the seed");
}

#[test]
fn trace_snapshot() {
    insta::assert_snapshot!(run_traced(0).join("\n"));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    /// Whatever the world answers (0, 1 or u, objects appearing at random),
    /// the search ends within a bound and never panics.
    #[test]
    fn search_always_terminates(seed in 0u64..1000, answers in proptest::collection::vec(0u8..3, 64), objects in 1usize..6) {
        let mut e = engine("marked-gas-bottle", seed);
        e.perceive([ObjectPercept::new("gb-0", "gas-bottle").with("shape", "gas-bottle").into(), sector("s", 1.0)]).unwrap();
        let mut k = 0;
        let mut added = 1;
        let (end, checks) = drive(
            &mut e,
            |c| {
                k += 1;
                let value = match answers[k % answers.len()] {
                    0 => Observed::bool(false),
                    1 => Observed::bool(true),
                    _ => Observed::Undecided,
                };
                let mut p: Vec<Percept> = vec![Observation::new("observed-mark", &[&c.args[0], &c.args[1]], value).into()];
                if added < objects && answers[(k * 7) % answers.len()] == 0 {
                    p.push(ObjectPercept::new(format!("gb-{added}"), "gas-bottle").with("shape", "gas-bottle").into());
                    added += 1;
                }
                p
            },
            |_| vec![],
            1000,
        );
        prop_assert!(end.is_terminal());
        // 3 locations per bottle, at most 3 tries each.
        prop_assert!(checks.len() <= objects * 3 * 3);
    }
}
