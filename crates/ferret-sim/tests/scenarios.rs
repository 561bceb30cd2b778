//! The embedded paper scenarios, perception while moving, exploration,
//! determinism.

use ferret_core::TraceEvent;
use ferret_sim::{
    EpisodeOptions, EpisodeReport, Outcome, SimEvent, builtin, builtin_names, load, run_episode,
};

use crate::common;
use common::TWO_ROOMS;

fn found(object: &str) -> Outcome {
    Outcome::Found {
        object: object.into(),
        correct: true,
    }
}

fn run(name: &str, seed: u64) -> EpisodeReport {
    let s = builtin(name).expect("embedded scenario loads");
    run_episode(&s, seed, &EpisodeOptions::default())
}

#[test]
fn builtins_are_listed_and_load() {
    assert_eq!(
        builtin_names(),
        ["gas-bottles", "ethanol", "kitchen-tea-cup"]
    );
    for n in builtin_names() {
        assert!(builtin(n).is_some(), "{n}");
    }
    assert!(builtin("nope").is_none());
}

/// Figure 3 (left), for every tie-break: gb-1 alone at first with P = 7/8;
/// gb-2 and gb-3 perceived while driving to gb-1's first observation
/// location; gb-3 (the marked one) found.
#[test]
fn gas_bottles_reproduces_figure_3_story() {
    let s = builtin("gas-bottles").unwrap();
    assert_eq!(s.answers(), ["gb-3"]);
    for seed in 0..30 {
        let r = run("gas-bottles", seed);
        assert_eq!(r.outcome, found("gb-3"), "seed {seed}");
        // The start's readings (shapes seen in passing) come first.
        let first = r
            .trace()
            .find(|e| !matches!(e, TraceEvent::Read { .. }))
            .expect("a first event");
        let TraceEvent::Perceived { new_candidates, .. } = first else {
            panic!("first engine event is the start's perception: {first:?}")
        };
        let start: Vec<(&str, f64)> = new_candidates
            .iter()
            .map(|c| (c.object.as_str(), c.p))
            .collect();
        assert_eq!(start, [("gb-1", 0.875)], "seed {seed}");
        for id in ["gb-2", "gb-3"] {
            let o = r.objects.iter().find(|o| o.id == id).unwrap();
            assert_eq!(
                o.perceived_at_decision,
                Some(1),
                "{id} is seen during the first check, seed {seed}"
            );
            assert_eq!(o.perceived_at_observation, Some(0));
        }
        let detected_while_driving = r
            .sim_events()
            .filter(|e| matches!(e, SimEvent::Detected { object, during: "driving", .. } if object != "gb-1" && object != "box-1"))
            .count();
        assert_eq!(detected_while_driving, 2, "seed {seed}");
        assert!(
            r.observations >= 2 && r.observations <= 9,
            "seed {seed}: {}",
            r.observations
        );
        assert_eq!(
            r.viewpoints
                .iter()
                .find(|(o, _)| o == "gb-1")
                .map(|(_, v)| v.len()),
            Some(3)
        );
    }
}

/// Series 2: cups (P(ethanol) = 0.6) are smelled before garbage cans (0.2);
/// the ethanol is found in gc-2, which was hidden at first.
#[test]
fn ethanol_smells_cups_first_and_finds_the_right_object() {
    for seed in 0..30 {
        let r = run("ethanol", seed);
        assert_eq!(r.outcome, found("gc-2"), "seed {seed}");
        let smelled: Vec<String> = r
            .trace()
            .filter_map(|e| match e {
                TraceEvent::Checked { candidate, .. } => Some(candidate.clone()),
                _ => None,
            })
            .collect();
        let last_cup = smelled.iter().rposition(|c| c.starts_with("cup"));
        let first_can = smelled.iter().position(|c| c.starts_with("gc"));
        assert!(last_cup < first_can, "seed {seed}: {smelled:?}");
        assert_eq!(&smelled[..2], ["cup-1", "cup-2"], "seed {seed}");
        let gc2 = r.objects.iter().find(|o| o.id == "gc-2").unwrap();
        assert!(
            gc2.perceived_at_decision > Some(0),
            "gc-2 is hidden at first"
        );
    }
}

/// Both embedded scenarios with perfect sensors: the right object.
#[test]
fn builtins_find_the_right_object_with_perfect_sensors() {
    for name in builtin_names() {
        for seed in 0..20 {
            let r = run(name, seed);
            assert!(r.success(), "{name} seed {seed}: {:?}", r.outcome);
            let s = builtin(name).unwrap();
            assert_eq!(r.trajectory.first(), Some(&s.robot().start));
            // The path is the trajectory's polyline, measured again here;
            // the time is that length at the robot's speed.
            let polyline: f64 = r
                .trajectory
                .windows(2)
                .map(|w| f64::from(w[0].distance(w[1])))
                .sum();
            assert!(polyline > 0.0, "{name} seed {seed}: the robot moved");
            assert!(
                (r.path_length - polyline).abs() <= 1e-9 * polyline,
                "{name} seed {seed}: {} vs {polyline}",
                r.path_length
            );
            assert_eq!(r.travel_time, r.path_length / f64::from(s.robot().speed));
            // The action cost is the domain's cost of every primitive the
            // event log says was executed.
            let executed: f64 = r
                .sim_events()
                .filter_map(|e| match e {
                    SimEvent::Executed { primitive, .. } => {
                        let name = primitive.split('(').next().unwrap_or_default();
                        Some(s.domain().cost(name))
                    }
                    _ => None,
                })
                .sum();
            assert_eq!(r.action_cost, executed, "{name} seed {seed}");
        }
    }
}

#[test]
fn same_seed_gives_identical_json_lines() {
    for name in builtin_names() {
        for seed in [0, 1, 99] {
            let (a, b) = (run(name, seed), run(name, seed));
            assert_eq!(a.to_json_lines(), b.to_json_lines(), "{name} {seed}");
            assert_eq!(a, b);
        }
    }
    let noisy = builtin("gas-bottles")
        .unwrap()
        .with_sensors(ferret_sim::TrueSensor::paper_noise())
        .unwrap();
    for seed in 0..10 {
        let a = run_episode(&noisy, seed, &EpisodeOptions::default());
        let b = run_episode(&noisy, seed, &EpisodeOptions::default());
        assert_eq!(a.to_json_lines(), b.to_json_lines());
    }
}

#[test]
fn fast_runs_record_nothing_and_agree_with_recorded_runs() {
    let s = builtin("gas-bottles").unwrap();
    for seed in 0..10 {
        let fast = run_episode(&s, seed, &EpisodeOptions::fast());
        let full = run_episode(&s, seed, &EpisodeOptions::default());
        assert!(fast.events.is_empty());
        assert_eq!(
            (fast.outcome, fast.observations, fast.path_length),
            (full.outcome, full.observations, full.path_length)
        );
    }
}

/// No candidate is in sight from the start: the engine explores, and
/// reaching the other room's sector perceives the hidden object.
#[test]
fn exploration_reaches_an_object_hidden_in_another_sector() {
    let s = load(TWO_ROOMS, "two-rooms.toml").expect("loads");
    for seed in 0..10 {
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        assert_eq!(r.outcome, found("gb-1"), "seed {seed}");
        assert!(r.explorations >= 1);
        let o = &r.objects[0];
        assert!(o.perceived_at_decision >= Some(1), "hidden from the start");
        let explored = r.trace().any(|e| matches!(e, TraceEvent::Explored { .. }));
        assert!(explored);
        let from = o.perceived_from.unwrap();
        assert!(
            from.x > 3.0,
            "seen at or through the door, not from the start: {from}"
        );
    }
}

/// Perception while moving: objects entering view on the way to an
/// observation location are reported with that check and become candidates.
#[test]
fn perception_while_moving_adds_candidates() {
    let r = run("gas-bottles", 3);
    let mut events = r.trace();
    let first_check_perception = events.find_map(|e| match e {
        TraceEvent::Perceived {
            step: 1,
            new_candidates,
            ..
        } => Some(new_candidates.clone()),
        _ => None,
    });
    let mut ids: Vec<String> = first_check_perception
        .unwrap()
        .iter()
        .map(|c| c.object.clone())
        .collect();
    ids.sort();
    assert_eq!(ids, ["gb-2", "gb-3"]);
}

/// On a hand-made map of 1 m cells the path length is known by hand: from
/// the start (1.5, 1.5) to (3.5, 1.5), two straight steps, 2 m; to
/// (3.5, 2.5), one straight step and one diagonal, 1 + √2 m (A* on 8
/// neighbours). Time = length / speed (0.4 m/s).
#[test]
fn a_drive_on_a_hand_made_map_has_the_length_and_time_of_its_cells() {
    let s = load(common::ROOM, "room.toml").expect("loads");
    assert_eq!(s.robot().speed, 0.4);
    let cases = [
        (
            glam::Vec2::new(3.5, 1.5),
            2.0,
            vec![(1.5, 1.5), (2.5, 1.5), (3.5, 1.5)],
        ),
        (
            glam::Vec2::new(3.5, 2.5),
            1.0 + std::f64::consts::SQRT_2,
            vec![],
        ),
    ];
    for (at, length, cells) in cases {
        let mut world = ferret_sim::World::new(&s, 1, true);
        world.start();
        world.take_events();
        let explore = ferret_core::Explore {
            action: ferret_core::ActionId(1),
            sector: "room".into(),
            at,
            coverage: 0.0,
            visits: 0,
        };
        world.execute_explore(&explore);
        assert!(
            (world.path_length() - length).abs() < 1e-6,
            "to {at}: {} m, expected {length} m",
            world.path_length()
        );
        assert_eq!(world.position(), at);
        if !cells.is_empty() {
            let visited: Vec<(f32, f32)> = world.trajectory().iter().map(|p| (p.x, p.y)).collect();
            assert_eq!(visited, cells);
        }
        let moved: Vec<(f32, f32)> = world
            .take_events()
            .iter()
            .filter_map(|e| match e {
                SimEvent::Moved { length, time, .. } => Some((*length, *time)),
                _ => None,
            })
            .collect();
        assert_eq!(moved.len(), 1, "one drive");
        let (l, t) = moved[0];
        assert!((f64::from(l) - length).abs() < 1e-6);
        assert!((f64::from(t) - length / 0.4).abs() < 1e-5, "time {t}");
    }
}
