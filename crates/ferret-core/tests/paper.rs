//! Tests that reproduce the paper, named after what they reproduce.

use crate::common;

use common::{close, drive, engine, p_of, snapshot};
use ferret_core::{Decision, ObjectPercept, Observation, Observed, Percept, TraceEvent, Vec2};

fn mark(object: &str, location: &str, seen: bool) -> Percept {
    Observation::new("observed-mark", &[object, location], Observed::bool(seen)).into()
}

fn gas_bottle(id: &str, x: f32, y: f32) -> Percept {
    ObjectPercept::new(id, "gas-bottle")
        .at(Vec2::new(x, y))
        .with("shape", "gas-bottle")
        .into()
}

/// Example 2: marked(box-1) is an OR over 4 observation locations, marked(gb-1)
/// over 2, every observed-mark at 1/2: P(box-1) = 15/16, P(gb-1) = 3/4, and
/// box-1 is the best candidate.
#[test]
fn example_2_box_is_more_likely_marked_than_gas_bottle() {
    let ring = |n: usize| (0..n).map(|k| Vec2::new(k as f32, 1.0)).collect::<Vec<_>>();
    for seed in 0..20 {
        let mut e = engine("marked", seed);
        e.perceive([
            ObjectPercept::new("gb-1", "gas-bottle")
                .viewpoints(ring(2))
                .into(),
            ObjectPercept::new("box-1", "box")
                .viewpoints(ring(4))
                .into(),
        ])
        .unwrap();
        assert!(close(p_of(&e, "box-1"), 15.0 / 16.0));
        assert!(close(p_of(&e, "gb-1"), 3.0 / 4.0));
        let Decision::Check(c) = e.next_decision() else {
            panic!("expected a check")
        };
        assert_eq!(c.candidate, "box-1", "seed {seed}");
        assert_eq!(c.simple_feature, "observed-mark");
    }
}

/// Figure 3: gb-1 is perceived alone and gets 3 observation locations
/// (P = 7/8); gb-2 and gb-3 are perceived while the robot moves to the first
/// one; gb-1's first look finds no mark, so P(gb-1) = 3/4 while gb-2 and gb-3
/// enter at 7/8; gb-2 is randomly selected; the search goes on until gb-3 is
/// found at the fifth observation.
///
/// The mark of gb-3 faces its third observation location. Seed 11 makes the
/// random tie-breaks fall as in the paper's run (gb-2 first); the other
/// seeds are checked for the invariant part of the story below.
#[test]
fn figure_3_marked_gas_bottle_found_at_fifth_observation() {
    let mut e = engine("marked-gas-bottle", FIGURE_3_SEED);
    e.perceive([
        Percept::Robot {
            at: Vec2::new(0.0, 0.0),
        },
        gas_bottle("gb-1", 3.0, 0.0),
    ])
    .unwrap();
    assert_eq!(e.viewpoints("gb-1").len(), 3);
    assert!(close(p_of(&e, "gb-1"), 7.0 / 8.0));

    // Observation 1: gb-1 from its first location, the others seen on the way.
    let Decision::Check(first) = e.next_decision() else {
        panic!()
    };
    assert_eq!(first.candidate, "gb-1");
    let loc = first.args[1].clone();
    let on_the_way = vec![
        Percept::Robot {
            at: Vec2::new(2.0, 0.0),
        },
        gas_bottle("gb-2", 5.0, 2.0),
        gas_bottle("gb-3", 6.0, -2.0),
        mark("gb-1", &loc, false),
    ];
    e.report(first.action, on_the_way).unwrap();
    assert!(close(p_of(&e, "gb-1"), 3.0 / 4.0));
    assert!(close(p_of(&e, "gb-2"), 7.0 / 8.0));
    assert!(close(p_of(&e, "gb-3"), 7.0 / 8.0));

    // The rest, with the mark of gb-3 visible from gb-3/l3 only.
    let (end, checks) = drive(
        &mut e,
        |c| vec![mark(&c.args[0], &c.args[1], c.args[1] == "gb-3/l3")],
        |_| vec![],
        20,
    );
    assert_eq!(
        end,
        Decision::Found(ferret_core::Found {
            object: "gb-3".into(),
            cancelled: None,
            confidence: 1.0,
        })
    );
    let order: Vec<&str> = checks.iter().map(|c| c.candidate.as_str()).collect();
    assert_eq!(
        order[0], "gb-2",
        "gb-2 is randomly selected after the first look"
    );
    assert_eq!(
        e.observations(),
        5,
        "gb-3 is found at the fifth observation: {order:?}"
    );

    // The default trace lists, at each decision, only the bottles whose P
    // changed since the decision before (all three at observation 1, where
    // gb-2 and gb-3 were perceived; then the one just checked).
    let listed: Vec<(u32, Vec<(String, f64)>)> = e
        .trace()
        .iter()
        .filter_map(|ev| match ev {
            TraceEvent::Decided {
                observation,
                candidates,
                ..
            } => Some((
                *observation,
                candidates.iter().map(|c| (c.object.clone(), c.p)).collect(),
            )),
            _ => None,
        })
        .collect();
    let one = |id: &str, p: f64| vec![(id.to_owned(), p)];
    let all = |ps: [f64; 3]| {
        ["gb-1", "gb-2", "gb-3"]
            .iter()
            .zip(ps)
            .map(|(id, p)| (id.to_string(), p))
            .collect::<Vec<_>>()
    };
    let expected_listed = vec![
        (0, one("gb-1", 0.875)),
        (1, all([0.75, 0.875, 0.875])),
        (2, one("gb-2", 0.75)),
        (3, one("gb-3", 0.75)),
        (4, one("gb-2", 0.5)),
        (5, one("gb-3", 1.0)),
    ];
    assert_eq!(listed, expected_listed);

    // The chart of Figure 3 (right): P of each bottle per observation
    // number, each bottle's last listed P carried forward.
    let mut last: Vec<(String, f64)> = Vec::new();
    let series: Vec<(u32, Vec<f64>)> = listed
        .into_iter()
        .map(|(observation, records)| {
            for (id, p) in records {
                match last.iter_mut().find(|(known, _)| *known == id) {
                    Some(entry) => entry.1 = p,
                    None => last.push((id, p)),
                }
            }
            (observation, last.iter().map(|(_, p)| *p).collect())
        })
        .collect();
    let expected: Vec<(u32, Vec<f64>)> = vec![
        (0, vec![0.875]),
        (1, vec![0.75, 0.875, 0.875]),
        (2, vec![0.75, 0.75, 0.875]),
        (3, vec![0.75, 0.75, 0.75]),
        (4, vec![0.75, 0.5, 0.75]),
        // The answer: gb-3 is a complete match after the fifth observation.
        (5, vec![0.75, 0.5, 1.0]),
    ];
    assert_eq!(series, expected);
    assert_eq!(order, ["gb-2", "gb-3", "gb-2", "gb-3"]);
}

const FIGURE_3_SEED: u64 = 11;

/// The invariant part of Figure 3's story, for every seed: gb-3 is found,
/// never after more than 3 + 3 + 3 checks, and no gas bottle is looked
/// at from the same location twice.
#[test]
fn figure_3_story_holds_for_every_tie_break() {
    for seed in 0..200 {
        let mut e = engine("marked-gas-bottle", seed);
        e.perceive([
            Percept::Robot { at: Vec2::ZERO },
            gas_bottle("gb-1", 3.0, 0.0),
        ])
        .unwrap();
        let mut perceived_others = false;
        let (end, checks) = drive(
            &mut e,
            |c| {
                let mut p = vec![mark(&c.args[0], &c.args[1], c.args[1] == "gb-3/l3")];
                if !perceived_others {
                    perceived_others = true;
                    p.push(gas_bottle("gb-2", 5.0, 2.0));
                    p.push(gas_bottle("gb-3", 6.0, -2.0));
                }
                p
            },
            |_| vec![],
            20,
        );
        assert_eq!(
            end,
            Decision::Found(ferret_core::Found {
                object: "gb-3".into(),
                cancelled: None,
                confidence: 1.0,
            }),
            "seed {seed}"
        );
        assert!(checks.len() <= 9, "seed {seed}: {} checks", checks.len());
        let mut seen = std::collections::BTreeSet::new();
        for c in &checks {
            assert!(
                seen.insert(c.args.clone()),
                "seed {seed}: {:?} checked twice",
                c.args
            );
        }
    }
}

/// The second series: find an object shaped like a garbage can or a cup
/// that smells of ethanol. With the smell prior conditioned on the shape,
/// cups are always smelled before garbage cans.
#[test]
fn second_series_cups_are_smelled_before_garbage_cans() {
    for seed in 0..50 {
        let mut e = engine("ethanol-container", seed);
        let objects = [
            ("gc-1", "garbage-can"),
            ("cup-1", "cup"),
            ("gc-2", "garbage-can"),
            ("box-1", "box"),
            ("cup-2", "cup"),
        ];
        e.perceive(objects.iter().enumerate().map(|(i, (id, shape))| {
            ObjectPercept::new(*id, "object")
                .at(Vec2::new(i as f32, 0.0))
                .with("shape", *shape)
                .into()
        }))
        .unwrap();
        // box-1 does not match; the others are candidates.
        assert_eq!(
            e.candidates()
                .filter(|c| c.truth == ferret_core::Truth::Undecided)
                .count(),
            4
        );
        assert!(close(p_of(&e, "cup-1"), 0.7) && close(p_of(&e, "gc-1"), 0.3));
        // Only gc-2 contains ethanol: every object is smelled, cups first.
        let (end, checks) = drive(
            &mut e,
            |c| {
                let smell = if c.args[0] == "gc-2" {
                    "ethanol"
                } else {
                    "none"
                };
                vec![Observation::new("smell", &[&c.args[0]], Observed::Value(smell.into())).into()]
            },
            |_| vec![],
            20,
        );
        assert_eq!(
            end,
            Decision::Found(ferret_core::Found {
                object: "gc-2".into(),
                cancelled: None,
                confidence: 1.0,
            }),
            "seed {seed}"
        );
        let order: Vec<&str> = checks.iter().map(|c| c.candidate.as_str()).collect();
        let last_cup = order.iter().rposition(|o| o.starts_with("cup")).unwrap();
        let first_can = order.iter().position(|o| o.starts_with("gc")).unwrap();
        assert!(last_cup < first_can, "seed {seed}: {order:?}");
        assert!(checks.iter().all(|c| {
            c.robot_actions
                .iter()
                .map(|a| a.name.as_str())
                .eq(["approach", "smell"])
        }));
    }
}

/// The reactive claim: a candidate perceived in the middle of a search is
/// added without re-evaluating the others. Counted in node evaluations.
#[test]
fn reactive_new_candidate_touches_only_itself() {
    let mut e = engine("marked-gas-bottle", 1);
    e.perceive((1..=4).map(|i| gas_bottle(&format!("gb-{i}"), i as f32, 0.0)))
        .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    e.report(c.action, [mark(&c.args[0], &c.args[1], false)])
        .unwrap();
    let before = snapshot(&e);
    let total_before = e.evaluations();

    e.perceive([gas_bottle("gb-5", 9.0, 0.0)]).unwrap();
    let after = snapshot(&e);
    for (b, a) in before.iter().zip(&after) {
        assert_eq!(
            b.evaluations, a.evaluations,
            "{} was re-evaluated",
            b.object
        );
        assert_eq!(b.p, a.p);
    }
    let new = after.last().unwrap();
    assert_eq!(new.object, "gb-5");
    // The new tree: root, shape leaf, marked, 3 observed-mark leaves.
    assert_eq!(new.evaluations, 6);
    assert_eq!(e.evaluations() - total_before, 6);

    // And a report touches only the checked candidate's path.
    let Decision::Check(c) = e.next_decision() else {
        panic!()
    };
    let before = snapshot(&e);
    e.report(c.action, [mark(&c.args[0], &c.args[1], false)])
        .unwrap();
    for (b, a) in before.iter().zip(snapshot(&e)) {
        let expected = if a.object == c.candidate { 3 } else { 0 }; // leaf, marked, root
        assert_eq!(a.evaluations - b.evaluations, expected, "{}", a.object);
    }
}
