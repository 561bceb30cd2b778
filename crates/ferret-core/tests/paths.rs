//! Travel costs from the world (`Percept::PathCosts`, issue 14): where the
//! world says driving costs more than the straight line (a wall), the
//! strategies and exploration count what it says, while the robot stays
//! where the costs were measured; straight lines otherwise. Every expected
//! choice below is worked out by hand from the step costs (travel + the
//! declared `approach` 3 + `smell` 5 = 8) and the priors.

use crate::common;

use common::{domain, engine_with};
use ferret_core::{
    Decision, Engine, EngineConfig, EngineErrorKind, ObjectPercept, PathCosts, Percept, TieBreak,
    Vec2, strategy,
};

fn config() -> EngineConfig {
    EngineConfig {
        tie_break: TieBreak::First,
        ..EngineConfig::default()
    }
}

fn engine(query: &str, strategy: &str) -> Engine {
    let d = domain();
    let q = d.query(query).expect("query exists").clone();
    Engine::builder(d, q)
        .config(config())
        .boxed_strategy(strategy::by_name(strategy).expect("a strategy"))
        .build()
}

fn robot(x: f32, y: f32) -> Percept {
    Percept::Robot {
        at: Vec2::new(x, y),
    }
}

/// A garbage can 2 m from the robot, behind a wall that makes it a 30 m
/// drive, and a cup 20 m away in the open.
fn wall_scene() -> Vec<Percept> {
    vec![
        robot(0.0, 0.0),
        ObjectPercept::new("gc-near", "garbage-can")
            .at(Vec2::new(2.0, 0.0))
            .with("shape", "garbage-can")
            .into(),
        ObjectPercept::new("cup-far", "cup")
            .at(Vec2::new(0.0, 20.0))
            .with("shape", "cup")
            .into(),
    ]
}

fn wall_costs(from: Vec2) -> Percept {
    PathCosts::new(from)
        .object("gc-near", 30.0)
        .object("cup-far", 20.0)
        .into()
}

fn checked(e: &mut Engine) -> String {
    match e.next_decision() {
        Decision::Check(c) => c.candidate,
        other => panic!("expected a check, got {other:?}"),
    }
}

/// The wall turns `nearest` and `ratio` to the far cup; without path costs
/// they take the can, the straight-line choice. `paper` weighs no travel.
///
/// P(smell = ethanol): can .3, cup .7. Straight lines: can 2 + 8 = 10,
/// cup 20 + 8 = 28; with the wall the can costs 30 + 8 = 38.
/// `nearest`: 10 < 28 (can); 38 > 28 (cup). `ratio` (C/P, one test each):
/// 10/.3 = 33.3 < 28/.7 = 40 (can); 38/.3 = 126.7 > 40 (cup).
#[test]
fn a_wall_turns_the_strategies_to_the_other_object() {
    let cases = [
        ("nearest", false, "gc-near"),
        ("nearest", true, "cup-far"),
        ("ratio", false, "gc-near"),
        ("ratio", true, "cup-far"),
        ("paper", false, "cup-far"),
        ("paper", true, "cup-far"),
    ];
    for (name, walls, want) in cases {
        let mut e = engine("ethanol-container", name);
        let mut percepts = wall_scene();
        if walls {
            percepts.push(wall_costs(Vec2::ZERO));
        }
        e.perceive(percepts).unwrap();
        assert_eq!(checked(&mut e), want, "{name}, path costs: {walls}");
    }
}

/// Path costs hold while the robot stays where they were measured (the
/// same position perceived again included); a move makes them stale, and
/// fresh ones from there count again. Costs measured from elsewhere never
/// count.
#[test]
fn path_costs_hold_until_the_robot_moves() {
    let fresh = |extra: Vec<Percept>| {
        let mut e = engine("ethanol-container", "nearest");
        e.perceive(wall_scene()).unwrap();
        e.perceive(extra).unwrap();
        checked(&mut e)
    };
    let at = Vec2::new(1.0, 0.0);
    let cases: Vec<(&str, Vec<Percept>, &str)> = vec![
        ("measured here", vec![wall_costs(Vec2::ZERO)], "cup-far"),
        (
            "the same position again",
            vec![wall_costs(Vec2::ZERO), robot(0.0, 0.0)],
            "cup-far",
        ),
        // From (1, 0) the can is 1 + 8 = 9 m against the cup's 20.02 + 8.
        (
            "moved: stale",
            vec![wall_costs(Vec2::ZERO), robot(1.0, 0.0)],
            "gc-near",
        ),
        (
            "moved, then fresh",
            vec![wall_costs(Vec2::ZERO), robot(1.0, 0.0), wall_costs(at)],
            "cup-far",
        ),
        // The robot is at (0, 0): costs measured at (1, 0) are not its.
        ("measured elsewhere", vec![wall_costs(at)], "gc-near"),
        // Costs before the robot's own percept in one batch: the robot
        // arrives where they were measured.
        (
            "costs first, then the robot there",
            vec![wall_costs(at), robot(1.0, 0.0)],
            "cup-far",
        ),
    ];
    for (why, extra, want) in cases {
        assert_eq!(fresh(extra), want, "{why}");
    }
}

/// A path cost to one observation location of a box: `nearest` goes to
/// the location cheapest to reach, not the nearest one. Locations 1 m
/// and 3 m away; the wall makes the first a 5 m drive.
#[test]
fn a_path_cost_chooses_between_locations() {
    let run = |costs: Option<Percept>| {
        let mut e = engine("marked", "nearest");
        let mut percepts = vec![
            robot(0.0, 0.0),
            ObjectPercept::new("box-1", "box")
                .at(Vec2::new(0.0, 1.0))
                .viewpoints(vec![Vec2::new(1.0, 0.0), Vec2::new(0.0, 3.0)])
                .into(),
        ];
        percepts.extend(costs);
        e.perceive(percepts).unwrap();
        match e.next_decision() {
            Decision::Check(c) => c.args[1].clone(),
            other => panic!("expected a check, got {other:?}"),
        }
    };
    assert_eq!(run(None), "box-1/l1");
    let costs = PathCosts::new(Vec2::ZERO)
        .location("box-1/l1", 5.0)
        .location("box-1/l2", 3.0);
    assert_eq!(run(Some(costs.into())), "box-1/l2");
}

/// The nearest sector by path: the near sector (2 m) is a 15 m drive
/// round a wall, the far one (10 m) 10 m.
#[test]
fn exploration_goes_to_the_sector_cheapest_to_reach() {
    let run = |costs: Option<Percept>| {
        let mut e = engine_with("marked-gas-bottle", 0, config());
        let mut percepts = vec![
            robot(0.0, 0.0),
            Percept::Sector {
                name: "near".into(),
                at: Vec2::new(2.0, 0.0),
            },
            Percept::Sector {
                name: "far".into(),
                at: Vec2::new(10.0, 0.0),
            },
        ];
        percepts.extend(costs);
        e.perceive(percepts).unwrap();
        match e.next_decision() {
            Decision::Explore(x) => x.sector,
            other => panic!("expected an exploration, got {other:?}"),
        }
    };
    assert_eq!(run(None), "near");
    let costs = PathCosts::new(Vec2::ZERO)
        .sector("near", 15.0)
        .sector("far", 10.0);
    assert_eq!(run(Some(costs.into())), "far");
}

/// A world may give a cost to a place it gives no position: an object
/// without one costs no travel by straight line (unknown), its path cost
/// when given. Can at 2 m: 10; the unplaced cup: 0 + 8 = 8 without, then
/// 5 + 8 = 13 with a path cost.
#[test]
fn a_path_cost_places_an_object_without_a_position() {
    let run = |costs: bool| {
        let mut e = engine("ethanol-container", "nearest");
        let mut percepts = vec![
            robot(0.0, 0.0),
            ObjectPercept::new("gc-near", "garbage-can")
                .at(Vec2::new(2.0, 0.0))
                .with("shape", "garbage-can")
                .into(),
            ObjectPercept::new("cup-x", "cup")
                .with("shape", "cup")
                .into(),
        ];
        if costs {
            percepts.push(PathCosts::new(Vec2::ZERO).object("cup-x", 5.0).into());
        }
        e.perceive(percepts).unwrap();
        checked(&mut e)
    };
    assert_eq!(run(false), "cup-x");
    assert_eq!(run(true), "gc-near");
}

/// Candidate keys count path costs: `nearest` keys candidates whose costs
/// do not move with the robot (none has a position), and new path costs
/// re-key them all, those no report touched included. Three unplaced
/// cans, 8 each without travel, so the first is checked (and found
/// without ethanol); then costs b 1, c 0.5: c (8.5) before b (9), where
/// stale keys (8 and 8) would give b.
#[test]
fn path_costs_re_key_untouched_candidates() {
    let mut e = engine("ethanol-container", "nearest");
    let can = |id: &str| -> Percept {
        ObjectPercept::new(id, "garbage-can")
            .with("shape", "garbage-can")
            .into()
    };
    e.perceive([robot(0.0, 0.0), can("a"), can("b"), can("c")])
        .unwrap();
    let Decision::Check(first) = e.next_decision() else {
        panic!("expected a check")
    };
    assert_eq!(first.candidate, "a");
    e.report(first.action, [first.answer("none")]).unwrap();
    e.perceive([PathCosts::new(Vec2::ZERO)
        .object("b", 1.0)
        .object("c", 0.5)
        .into()])
        .unwrap();
    assert_eq!(checked(&mut e), "c");
}

/// Bad path costs are refused whole, naming the entry, and change nothing.
#[test]
fn bad_path_costs_are_refused_naming_the_entry() {
    let o = Vec2::ZERO;
    let cases: Vec<(Percept, EngineErrorKind, &str)> = vec![
        (
            PathCosts::new(o).object("gc-near", -1.0).into(),
            EngineErrorKind::InvalidCost,
            "path cost 0 (to object `gc-near`): -1 is not a cost",
        ),
        (
            PathCosts::new(o)
                .object("gc-near", 1.0)
                .object("cup-far", f64::NAN)
                .into(),
            EngineErrorKind::InvalidCost,
            "path cost 1 (to object `cup-far`): NaN is not a cost",
        ),
        (
            PathCosts::new(o).object("gc-near", f64::INFINITY).into(),
            EngineErrorKind::InvalidCost,
            "inf is not a cost",
        ),
        (
            PathCosts::new(o).object("gc-near", 1.5e12).into(),
            EngineErrorKind::InvalidCost,
            "1500000000000 is not a cost: a cost is finite, at least 0 and at most 1e12",
        ),
        (
            PathCosts::new(o).object("gb-9", 1.0).into(),
            EngineErrorKind::UnknownObject,
            "path cost 0 (to object `gb-9`): object `gb-9` was never perceived",
        ),
        (
            PathCosts::new(o).location("gc-near/l1", 1.0).into(),
            EngineErrorKind::UnknownObject,
            "`gc-near/l1` is not an observation location of a perceived object",
        ),
        (
            PathCosts::new(o).sector("attic", 1.0).into(),
            EngineErrorKind::Invalid,
            "path cost 0 (to sector `attic`): sector `attic` was never perceived",
        ),
        (
            PathCosts::new(o)
                .object("cup-far", 1.0)
                .object("cup-far", 2.0)
                .into(),
            EngineErrorKind::Invalid,
            "path cost 1 (to object `cup-far`): the place is named twice",
        ),
        (
            PathCosts::new(Vec2::new(f32::NAN, 0.0))
                .object("cup-far", 1.0)
                .into(),
            EngineErrorKind::InvalidPosition,
            "path costs from (NaN, 0)",
        ),
    ];
    for (bad, kind, message) in cases {
        let mut e = engine("ethanol-container", "nearest");
        e.perceive(wall_scene()).unwrap();
        // A good percept first: the batch is refused whole.
        let err = e
            .perceive([wall_costs(Vec2::ZERO), bad.clone()])
            .unwrap_err();
        assert_eq!(err.kind(), kind, "{bad:?}: {err}");
        assert_eq!(err.percept_index(), Some(1), "{bad:?}");
        assert!(err.to_string().contains(message), "{bad:?}: {err}");
        assert_eq!(checked(&mut e), "gc-near", "{bad:?} changed the engine");
    }
}

/// Places made known earlier in the same batch may be given costs: an
/// object, one of its locations, a sector.
#[test]
fn path_costs_may_name_places_perceived_in_the_same_batch() {
    let mut e = engine("marked", "nearest");
    e.perceive([
        robot(0.0, 0.0),
        Percept::Sector {
            name: "hall".into(),
            at: Vec2::new(4.0, 0.0),
        },
        ObjectPercept::new("box-1", "box")
            .at(Vec2::new(0.0, 1.0))
            .viewpoints(vec![Vec2::new(1.0, 0.0), Vec2::new(0.0, 3.0)])
            .into(),
        PathCosts::new(Vec2::ZERO)
            .object("box-1", 2.0)
            .location("box-1/l2", 0.5)
            .sector("hall", 4.0)
            .into(),
    ])
    .unwrap();
    let Decision::Check(c) = e.next_decision() else {
        panic!("expected a check")
    };
    assert_eq!(c.args[1], "box-1/l2");
}

/// Bad legs between places (`Percept::PlaceCosts`) are refused whole,
/// naming the leg, and change nothing.
#[test]
fn bad_legs_are_refused_naming_the_leg() {
    use ferret_core::{Place, PlaceCosts};
    let obj = |id: &str| Place::Object(id.into());
    let good = PlaceCosts::new().leg(obj("gc-near"), obj("cup-far"), 4.0);
    let cases: Vec<(PlaceCosts, EngineErrorKind, &str)> = vec![
        (
            PlaceCosts::new().leg(obj("gc-near"), obj("cup-far"), -1.0),
            EngineErrorKind::InvalidCost,
            "leg 0 (from object `gc-near` to object `cup-far`): -1 is not a cost",
        ),
        (
            good.clone().leg(obj("cup-far"), obj("gc-near"), f64::NAN),
            EngineErrorKind::InvalidCost,
            "leg 1 (from object `cup-far` to object `gc-near`): NaN is not a cost",
        ),
        (
            PlaceCosts::new().leg(obj("gc-near"), obj("cup-far"), 1e300),
            EngineErrorKind::InvalidCost,
            "leg 0 (from object `gc-near` to object `cup-far`): 1e300 is not a cost: a cost is finite, at least 0 and at most 1e12",
        ),
        (
            PlaceCosts::new().leg(obj("gc-near"), obj("cup-far"), -1e-300),
            EngineErrorKind::InvalidCost,
            "-1e-300 is not a cost",
        ),
        (
            PlaceCosts::new().leg(obj("gc-near"), obj("gb-9"), 1.0),
            EngineErrorKind::UnknownObject,
            "leg 0 (from object `gc-near` to object `gb-9`): object `gb-9` was never perceived",
        ),
        (
            PlaceCosts::new().leg(Place::Location("cup-far/l1".into()), obj("gc-near"), 1.0),
            EngineErrorKind::UnknownObject,
            "`cup-far/l1` is not an observation location of a perceived object",
        ),
        (
            PlaceCosts::new().leg(obj("gc-near"), Place::Sector("attic".into()), 1.0),
            EngineErrorKind::Invalid,
            "sector `attic` was never perceived",
        ),
        (
            good.clone().leg(obj("gc-near"), obj("cup-far"), 5.0),
            EngineErrorKind::Invalid,
            "leg 1 (from object `gc-near` to object `cup-far`): the leg is named twice",
        ),
    ];
    for (bad, kind, message) in cases {
        let mut e = engine("ethanol-container", "lookahead");
        e.perceive(wall_scene()).unwrap();
        let before = checked(&mut e);
        let mut e = engine("ethanol-container", "lookahead");
        e.perceive(wall_scene()).unwrap();
        // A good percept first: the batch is refused whole.
        let err = e
            .perceive([good.clone().into(), bad.clone().into()])
            .unwrap_err();
        assert_eq!(err.kind(), kind, "{bad:?}: {err}");
        assert_eq!(err.percept_index(), Some(1), "{bad:?}");
        assert!(err.to_string().contains(message), "{bad:?}: {err}");
        assert_eq!(checked(&mut e), before, "{bad:?} changed the engine");
    }
}

/// Four unplaced cups, P(ethanol) .7 each; path costs a 1, b 5, c 6, d 6;
/// legs b–c and b–d 100, c–d 1, a to the others 50.
fn four_cups() -> (Vec<Percept>, Percept) {
    use ferret_core::{Place, PlaceCosts};
    let mut scene = vec![robot(0.0, 0.0)];
    for id in ["a", "b", "c", "d"] {
        scene.push(ObjectPercept::new(id, "cup").with("shape", "cup").into());
    }
    scene.push(
        PathCosts::new(Vec2::ZERO)
            .object("a", 1.0)
            .object("b", 5.0)
            .object("c", 6.0)
            .object("d", 6.0)
            .into(),
    );
    let o = |id: &str| Place::Object(id.into());
    let legs = PlaceCosts::new()
        .leg(o("b"), o("c"), 100.0)
        .leg(o("b"), o("d"), 100.0)
        .leg(o("c"), o("d"), 1.0)
        .leg(o("a"), o("b"), 50.0)
        .leg(o("a"), o("c"), 50.0)
        .leg(o("a"), o("d"), 50.0);
    (scene, legs.into())
}

/// Legs that come after a decision decide the next one as if they had
/// come with the scene: the engine re-keys the candidates no report
/// touched (a lookahead gives the ones legs place no key, so that all of
/// them reach its exact tail). The second method: a fresh engine told the
/// same things at once.
#[test]
fn legs_given_after_a_decision_decide_as_legs_given_at_once() {
    let (scene, legs) = four_cups();
    let mut later = engine("ethanol-container", "lookahead");
    later.perceive(scene.clone()).unwrap();
    let Decision::Check(first) = later.next_decision() else {
        panic!("expected a check")
    };
    let none = first.answer(ferret_core::Observed::Value("none".into()));
    later.report(first.action, [none.clone()]).unwrap();
    later.perceive([legs.clone()]).unwrap();
    let mut at_once = engine("ethanol-container", "lookahead");
    let mut all = scene;
    all.extend([legs, none]);
    at_once.perceive(all).unwrap();
    assert_eq!(checked(&mut later), checked(&mut at_once));
}

/// Two places at one position keep their own legs: cups a and b at
/// (5, 0), c at (0, 5), all 5 m from the robot; legs a→c 100, b→c 1, a→b
/// 0 (each standing for the way back). Each check costs 8 (approach 3 +
/// smell 5), P(ethanol) .7, the search stops at the first cup with it:
/// a, b, c costs 13 + .3 · 8 + .09 · 9 = 16.21; c, b, a 13 + .3 · 9 + .09 ·
/// 8 = 16.42; b, a, c 13 + 2.4 + .09 · 108 = 25.12; every other order
/// drives the 100 m leg at weight .3. So a first (merged by position, the
/// two places shared a's legs and the engine checked c first).
#[test]
fn two_places_at_one_position_keep_their_own_legs() {
    use ferret_core::{Place, PlaceCosts};
    let o = |id: &str| Place::Object(id.into());
    let mut e = engine("ethanol-container", "lookahead");
    e.perceive([
        robot(0.0, 0.0),
        ObjectPercept::new("a", "cup")
            .at(Vec2::new(5.0, 0.0))
            .with("shape", "cup")
            .into(),
        ObjectPercept::new("b", "cup")
            .at(Vec2::new(5.0, 0.0))
            .with("shape", "cup")
            .into(),
        ObjectPercept::new("c", "cup")
            .at(Vec2::new(0.0, 5.0))
            .with("shape", "cup")
            .into(),
        PlaceCosts::new()
            .leg(o("a"), o("c"), 100.0)
            .leg(o("b"), o("c"), 1.0)
            .leg(o("a"), o("b"), 0.0)
            .into(),
    ])
    .unwrap();
    assert_eq!(checked(&mut e), "a");
}

/// A leg from a place to itself is refused: staying costs nothing.
#[test]
fn a_leg_from_a_place_to_itself_is_refused() {
    use ferret_core::{Place, PlaceCosts};
    let mut e = engine("ethanol-container", "lookahead");
    e.perceive(wall_scene()).unwrap();
    let here = Place::Object("gc-near".into());
    let err = e
        .perceive([PlaceCosts::new().leg(here.clone(), here, 5.0).into()])
        .unwrap_err();
    assert_eq!(err.kind(), EngineErrorKind::Invalid);
    assert!(
        err.to_string().contains(
            "leg 0 (from object `gc-near` to object `gc-near`): a leg from a place to itself"
        ),
        "{err}"
    );
}
