//! Coverage exploration on the simulator's side, with the engine as it is:
//! sector floors, the viewpoint plan, one leg per exploration and the
//! coverage each leg reports, and the occluded-target scenario in point
//! mode. (The end-to-end search that needs the engine to come back to a
//! partly covered sector is in `coverage_e2e.rs`.)

use ferret_core::{ActionId, Decision, Explore, Percept};
use ferret_sim::{
    EpisodeOptions, Exploration, Outcome, Scenario, SimEvent, World, load, load_file, run_episode,
};
use glam::Vec2;

use crate::common;

fn occluded() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/occluded.toml");
    load_file(std::path::Path::new(path)).expect("occluded.toml loads")
}

/// The explore decision the engine would send for sector `i`. Taken from
/// an engine's own first decision (on a room whose only object is hidden
/// from the start), so that fields the engine adds keep its values.
fn explore(s: &Scenario, i: usize, action: u32) -> Explore {
    let sector = &s.sectors()[i];
    let mut e = template();
    e.action = ActionId(action);
    e.sector = sector.name.clone();
    e.at = sector.at;
    e
}

/// ROOM made taller, with a wall stub hiding the bottle from the start.
fn stub_room() -> String {
    common::ROOM
        .replace(
            "#######\n#.....#\n#.....#\n#######",
            "#########\n#.......#\n#.......#\n#...#...#\n#########",
        )
        .replace("at = [3.5, 1.5]", "at = [4.5, 3.5]")
        .replace("at = [4.5, 2.5]", "at = [6.5, 1.5]")
}

fn template() -> Explore {
    let s = load(&stub_room(), "stub.toml").expect("loads");
    let mut engine = s.engine_builder(0, false).build();
    let mut world = World::new(&s, 0, false);
    engine.perceive(world.start()).expect("start percepts");
    match engine.next_decision() {
        Decision::Explore(e) => e,
        other => panic!("the engine explores first, not {other:?}"),
    }
}

/// The coverage percept among `percepts`.
fn coverage(percepts: &[Percept]) -> Option<f64> {
    percepts.iter().find_map(|p| match p {
        Percept::Coverage { coverage, .. } => Some(*coverage),
        _ => None,
    })
}

/// Whether the camera sees `to` from `from`: within range, no wall between.
fn sees(s: &Scenario, from: Vec2, to: Vec2) -> bool {
    from.distance(to) <= s.sensors().camera.range && s.map().line_of_sight(from, to)
}

/// The scenario is what it claims: the target is hidden from the start
/// and from every sector point, and in view from some other free cell of
/// its sector.
#[test]
fn the_occluded_target_is_hidden_from_every_sector_point_but_not_from_its_floor() {
    let s = occluded();
    let target = s.object("gb-3").expect("the target").at;
    assert_eq!(s.answers(), ["gb-3"]);
    assert!(!sees(&s, s.robot().start, target), "from the start");
    for sector in s.sectors() {
        assert!(!sees(&s, sector.at, target), "from {}", sector.name);
    }
    let from_floor = s
        .floor(0)
        .iter()
        .map(|&c| s.map().centre(c as usize))
        .filter(|&p| p != target)
        .any(|p| sees(&s, p, target));
    assert!(from_floor);
}

/// One look-around from the sector point (the old way) never perceives the
/// target: the search fails in every seed. This is what the end-to-end
/// coverage test would see if coverage exploration did nothing.
#[test]
fn point_exploration_never_finds_the_occluded_target() {
    let s = occluded().with_exploration(Exploration::Point);
    for seed in 1..=100 {
        let r = run_episode(&s, seed, &EpisodeOptions::fast());
        assert!(
            matches!(r.outcome, Outcome::Failed(_)),
            "seed {seed}: {:?}",
            r.outcome
        );
        assert_eq!(r.objects[2].perceived_at_decision, None, "seed {seed}");
        assert!(r.explorations >= 1, "seed {seed}");
    }
}

/// Two explorations of the same, partly covered sector are two legs: the
/// first at the sector point reports less than the target, the second
/// goes elsewhere and reports more.
#[test]
fn a_partly_covered_sector_gets_a_second_leg_that_covers_more() {
    let s = occluded();
    let mut world = World::new(&s, 1, true);
    world.start();
    let first = world.execute_explore(&explore(&s, 0, 1));
    let at_first = world.position();
    let c1 = coverage(&first).expect("a coverage percept");
    assert_eq!(
        at_first,
        s.sectors()[0].at,
        "the first leg is the sector point"
    );
    assert!(c1 < 0.95, "the shelf hides the aisle: {c1}");
    let second = world.execute_explore(&explore(&s, 0, 2));
    let c2 = coverage(&second).expect("a coverage percept");
    assert_ne!(world.position(), at_first);
    assert!(c2 > c1, "{c2} after {c1}");
    assert_eq!(world.coverage_of(0), Some((2, c2)));
    let legs: Vec<(u32, u32)> = world
        .take_events()
        .iter()
        .filter_map(|e| match e {
            SimEvent::Leg { leg, action, .. } => Some((*action, *leg)),
            _ => None,
        })
        .collect();
    assert_eq!(legs, [(1, 1), (2, 2)]);
}

/// The target is perceived during a leg whose look-around (or the drive
/// to it) has it in view, and from a place that sees it, never through
/// the shelf.
#[test]
fn an_object_behind_the_shelf_is_perceived_only_from_where_it_is_in_view() {
    let s = occluded();
    let target = s.object("gb-3").expect("target").at;
    let (viewpoints, _) = s.coverage_viewpoints(0);
    assert!(viewpoints.iter().any(|&v| sees(&s, v, target)));
    for seed in 1..=20 {
        let mut world = World::new(&s, seed, false);
        world.start();
        let mut legs = 0;
        while world.sightings()[2].is_none() && legs < viewpoints.len() {
            legs += 1;
            world.execute_explore(&explore(&s, 0, legs as u32));
        }
        let seen = world.sightings()[2].expect("perceived within the plan");
        assert!(
            sees(&s, seen.robot, target),
            "seed {seed}: from {}",
            seen.robot
        );
        assert!(legs >= 2, "not from the sector point");
    }
}

/// In a room its point sees whole, coverage exploration is one leg that
/// reports full coverage, and the episode is the one point mode gives.
#[test]
fn a_sector_its_point_sees_whole_is_explored_as_before() {
    // No object in sight from the start: the engine must explore.
    let text = stub_room();
    let s = load(&text, "room.toml").expect("loads");
    assert_eq!(s.coverage_viewpoints(0), (vec![Vec2::new(4.5, 3.5)], 1));
    for seed in 0..10 {
        let c = run_episode(&s, seed, &EpisodeOptions::default());
        let p = run_episode(
            &s.with_exploration(Exploration::Point),
            seed,
            &EpisodeOptions::default(),
        );
        assert!(c.success() && c.explorations == 1, "seed {seed}");
        assert_eq!(
            (&c.outcome, c.path_length, &c.trajectory, c.observations),
            (&p.outcome, p.path_length, &p.trajectory, p.observations)
        );
        let reported: Vec<f64> = c
            .sim_events()
            .filter_map(|e| match e {
                SimEvent::Leg { coverage, .. } => Some(*coverage),
                _ => None,
            })
            .collect();
        assert_eq!(reported, [1.0]);
        assert!(!p.sim_events().any(|e| matches!(e, SimEvent::Leg { .. })));
    }
}

/// The paper scenarios: the start's look-around and one at the sector
/// point see 95 % of the room, so coverage exploration would not come
/// back, and the built-in files need no `mode = "point"`.
#[test]
fn the_paper_rooms_are_covered_by_the_start_and_the_sector_point() {
    for name in ferret_sim::builtin_names() {
        let s = ferret_sim::builtin(name).expect("embedded");
        assert_eq!(s.exploration(), Exploration::Coverage);
        let mut world = World::new(&s, 1, false);
        world.start();
        let c = coverage(&world.execute_explore(&explore(&s, 0, 1))).expect("coverage");
        assert!(c >= 0.95, "{name}: {c}");
    }
}

/// When every useful viewpoint is visited, a further exploration looks
/// around where the robot stands and reports the same coverage.
#[test]
fn an_exhausted_plan_looks_around_in_place() {
    let s = occluded();
    let (viewpoints, first) = s.coverage_viewpoints(0);
    assert!(first >= 2 && first <= viewpoints.len());
    let mut world = World::new(&s, 3, false);
    world.start();
    let mut last = 0.0;
    for k in 0..viewpoints.len() {
        last = coverage(&world.execute_explore(&explore(&s, 0, k as u32 + 1))).unwrap();
    }
    assert_eq!(
        last, 1.0,
        "the plan ends when all the visible floor is seen"
    );
    let (at, path) = (world.position(), world.path_length());
    let again = coverage(&world.execute_explore(&explore(&s, 0, 99))).unwrap();
    assert_eq!(
        (again, world.position(), world.path_length()),
        (last, at, path)
    );
}

/// On generated layouts (a partition with a door, wall stubs, furniture),
/// every sector's plan starts at its point, and visiting its viewpoints one
/// leg at a time reports a coverage that never falls, stays in [0, 1],
/// passes the target within the first `first` legs, and ends at 1: the
/// plan's viewpoints see its whole visible floor.
#[test]
fn legs_on_generated_layouts_cover_the_visible_floor() {
    let config = ferret_sim::GeneratorConfig::default();
    let target = 0.95;
    for seed in 0..40 {
        let s = ferret_sim::generate(&config, seed);
        for (i, sector) in s.sectors().iter().enumerate() {
            let (viewpoints, first) = s.coverage_viewpoints(i);
            assert_eq!(viewpoints.first(), Some(&sector.at), "seed {seed}");
            assert!(first >= 1 && first <= viewpoints.len(), "seed {seed}");
            let mut world = World::new(&s, seed, false);
            let mut last = 0.0;
            let mut reached_at = None;
            for leg in 1..=viewpoints.len() {
                let c = coverage(&world.execute_explore(&explore(&s, i, leg as u32)))
                    .expect("a coverage percept");
                assert!(
                    (0.0..=1.0).contains(&c) && c >= last,
                    "seed {seed}: {c} after {last}"
                );
                if c >= target && reached_at.is_none() {
                    reached_at = Some(leg);
                }
                last = c;
            }
            assert_eq!(last, 1.0, "seed {seed}, sector {}", sector.name);
            assert!(
                reached_at.is_some_and(|l| l <= first),
                "seed {seed}: {reached_at:?} > {first}"
            );
        }
    }
}

/// A leg is logged as a `leg` event (not the engine's `explored`), with
/// the sector, the leg, the plan's size, where and the coverage.
#[test]
fn a_leg_is_a_leg_event_in_the_json_log() {
    let s = occluded();
    let mut world = World::new(&s, 1, true);
    world.start();
    world.take_events();
    world.execute_explore(&explore(&s, 0, 5));
    let legs: Vec<String> = world
        .take_events()
        .into_iter()
        .filter(|e| matches!(e, SimEvent::Leg { .. }))
        .map(|e| ferret_sim::LogEvent::Sim(e).to_json_line())
        .collect();
    assert_eq!(legs.len(), 1);
    let v: serde_json::Value = serde_json::from_str(&legs[0]).expect("JSON");
    assert_eq!(v["event"], "leg");
    assert_eq!(
        (v["action"].as_u64(), v["leg"].as_u64()),
        (Some(5), Some(1))
    );
    assert_eq!(v["sector"], "room");
    assert_eq!(
        v["viewpoints"].as_u64(),
        Some(s.coverage_viewpoints(0).0.len() as u64)
    );
    assert_eq!(v["at"], serde_json::json!([4.25, 2.25]));
    let c = v["coverage"].as_f64().expect("a number");
    assert!(c > 0.5 && c < 0.95, "{c}");
}
