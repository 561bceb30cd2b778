//! `approach` brings the electronic nose within reach of the object, whatever
//! the cell size; a scenario where it cannot is refused when it loads.

use ferret_sim::{EpisodeOptions, Outcome, ScenarioErrorKind as K, SimEvent, load, run_episode};

use crate::common;
use common::BIG_CELLS;

#[test]
fn with_one_metre_cells_the_cup_with_ethanol_is_found() {
    let s = load(BIG_CELLS, "big-cells.toml").expect("loads");
    for seed in 0..10 {
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        assert_eq!(
            r.outcome,
            Outcome::Found {
                object: "cup-1".into(),
                correct: true
            },
            "seed {seed}"
        );
        let smelled = r.sim_events().any(|e| {
            matches!(e, SimEvent::Reading { feature, why, .. } if feature == "smell" && why == "smelled")
        });
        assert!(smelled, "seed {seed}: the nose read the cup");
    }
}

/// The cup stands among low furniture (it blocks motion, not sight): the
/// only free cell next to it is a diagonal one, 1.41 m from it.
#[test]
fn a_cup_approached_diagonally_is_smelled() {
    let text = BIG_CELLS.replace(
        "########\n#......#\n#......#\n#......#\n########",
        "########\n#..xxx.#\n#..x.x.#\n#...xx.#\n########",
    );
    let s = load(&text, "diagonal.toml").expect("loads");
    for seed in 0..5 {
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        assert!(r.success(), "seed {seed}: {:?}", r.outcome);
    }
}

/// The cup is reachable only from a diagonal neighbour, and the straight way
/// from there towards it crosses furniture: the nose can never reach it.
#[test]
fn an_object_the_nose_cannot_reach_is_refused_at_its_line() {
    let text = BIG_CELLS
        .replace(
            "########\n#......#\n#......#\n#......#\n########",
            "########\n#xxx...#\n#x.x...#\n#.xx...#\n########",
        )
        .replace("at = [4.5, 2.5]", "at = [2.2, 2.8]");
    let e = load(&text, "far.toml").expect_err("the nose cannot reach cup-1");
    assert_eq!((e.kind, e.line), (K::Unreachable, 16), "{e}");
    assert!(
        e.message.contains("`cup-1`") && e.message.contains("nose"),
        "{e}"
    );
    // With a longer reach it loads.
    let text = format!("{text}[sensors.nose]\nreach = 1.5\n");
    load(&text, "far.toml").expect("a nose reaching 1.5 m + 0.15 m");
}

/// A check read before is read from elsewhere: `approach` goes to the cell
/// within the nose's reach nearest the object that is farther than the
/// engine's `same-place` from every place in `Check::tried_from`, so that
/// the new reading is a fresh one (not a repeat of the last).
#[test]
fn a_smell_read_before_is_read_from_another_place() {
    let s = ferret_sim::builtin("ethanol").expect("embedded");
    let mut engine = s.engine_builder(3, false).build();
    let mut world = ferret_sim::World::new(&s, 3, false);
    engine.perceive(world.start()).expect("valid percepts");
    let check = loop {
        match engine.next_decision() {
            ferret_core::Decision::Check(c) if c.template == "smell-of" => break c,
            ferret_core::Decision::Check(c) => {
                let p = world.execute_check(&c);
                engine.report(c.action, p).expect("valid report");
            }
            ferret_core::Decision::Explore(x) => {
                let p = world.execute_explore(&x);
                engine.report(x.action, p).expect("valid report");
            }
            other => panic!("no smell check before {other:?}"),
        }
    };
    let object = s.object(&check.candidate).expect("an object").clone();
    let reach = s.sensors().nose.reach + object.radius;
    let same = s.engine_settings().config.same_place;
    world.execute_check(&check);
    let first = world.position();
    assert!(first.distance(object.at) <= reach, "{first}");
    let again = ferret_core::Check {
        tried_from: vec![first],
        ..check.clone()
    };
    world.execute_check(&again);
    let second = world.position();
    assert!(second.distance(first) > same, "{first} then {second}");
    assert!(second.distance(object.at) <= reach, "{second} out of reach");
    // Without a place to avoid it goes back where it first stood.
    world.execute_check(&check);
    assert_eq!(world.position(), first);
}
