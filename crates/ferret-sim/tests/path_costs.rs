//! The world tells the engine what driving costs (issue 14): after every
//! move, the path lengths round walls and furniture to the sectors, the
//! objects perceived and their observation locations
//! (`Percept::PathCosts`), so that a strategy weighing travel goes to what
//! is near by path, not as the crow flies.

use ferret_core::{Percept, Place, strategy};
use ferret_sim::{EpisodeOptions, Outcome, World, load, run_episode_with};

/// Two cups that smell of ethanol, both in view from the start. cup-a is
/// 2 m away as the crow flies, behind a row of low furniture (`x`: it
/// blocks the robot, not the camera) that the robot must drive round, by
/// the gap at the far end; cup-b is 2.5 m away in the open. Cells of 0.5
/// m, y growing up the page from the bottom wall: the robot starts in
/// column 6, y row 3; cup-a stands in column 10, y row 3, cup-b in column
/// 6, y row 8; the furniture fills column 8 from the bottom wall to y row
/// 8, the gap is y row 9.
const WALL: &str = r#"
name = "wall"
description = "Two ethanol cups: the nearer one as the crow flies is behind low furniture."
query = "ethanol-container"
cell = 0.5
map = """
##############
#............#
#.......x....#
#.......x....#
#.......x....#
#.......x....#
#.......x....#
#.......x....#
#.......x....#
#.......x....#
##############
"""

[robot]
start = [3.25, 1.75]
heading = 0
speed = 0.4

[[sector]]
name = "room"
at = [3.25, 2.75]

[[object]]
id = "cup-a"
class = "cup"
at = [5.25, 1.75]
radius = 0.05
shape = "cup"
colour = "white"
smell = "ethanol"

[[object]]
id = "cup-b"
class = "cup"
at = [3.25, 4.25]
radius = 0.05
shape = "cup"
colour = "red"
smell = "ethanol"

[sensors]
profile = "perfect"

[engine]
checks = "perfect"
"#;

fn options(path_costs: bool) -> EpisodeOptions {
    EpisodeOptions {
        path_costs,
        ..EpisodeOptions::fast()
    }
}

/// `nearest` smells the cup nearest by path, cup-b, when the world gives
/// path costs, and the one nearest as the crow flies, cup-a, when it does
/// not; the drive is shorter with path costs.
#[test]
fn nearest_goes_round_the_furniture_only_without_path_costs() {
    let s = load(WALL, "wall.toml").expect("loads");
    let run = |costs: bool| {
        let strategy = strategy::by_name("nearest").unwrap();
        run_episode_with(&s, 1, &options(costs), strategy)
    };
    let (with, without) = (run(true), run(false));
    let found = |r: &ferret_sim::EpisodeReport| match &r.outcome {
        Outcome::Found { object, .. } => object.clone(),
        other => panic!("{other:?}"),
    };
    assert_eq!(found(&with), "cup-b");
    assert_eq!(found(&without), "cup-a");
    assert!(
        with.path_length < without.path_length,
        "{} m with path costs, {} m without",
        with.path_length,
        without.path_length
    );
}

/// The costs the world gives: from where the robot stands, to the sector
/// and to each object perceived, at least the straight line to the cell
/// the robot would drive to; cup-a's (round the furniture) is more than
/// twice its straight line.
#[test]
fn the_world_gives_path_lengths_to_what_it_reported() {
    let s = load(WALL, "wall.toml").expect("loads");
    let mut world = World::new(&s, 1, false);
    let start = world.start();
    assert!(
        start
            .iter()
            .filter(|p| matches!(p, Percept::Object(_)))
            .count()
            == 2,
        "both cups in view: {start:?}"
    );
    let Percept::PathCosts(costs) = world.path_costs(&[]) else {
        panic!("path costs")
    };
    assert_eq!(costs.from, world.position());
    let cost = |place: Place| {
        costs
            .to
            .iter()
            .find(|(p, _)| *p == place)
            .map(|(_, c)| *c)
            .unwrap_or_else(|| panic!("{place} has no cost: {costs:?}"))
    };
    let a = cost(Place::Object("cup-a".into()));
    let b = cost(Place::Object("cup-b".into()));
    let room = cost(Place::Sector("room".into()));
    // cup-b: the cell beside it nearest to it (lowest index among the
    // four at 0.5 m) is y row 7 of its column, 4 cells straight on from
    // the start's cell: 2 m.
    assert!((b - 2.0).abs() < 1e-9, "cup-b {b}");
    // The room's point is in the start's column, y row 5: 1 m.
    assert!((room - 1.0).abs() < 1e-9, "room {room}");
    // cup-a: up to y row 9 past the furniture and back down to the cell
    // beside it: at least 6 rows each way, 6 m, against 2 m as the crow
    // flies.
    assert!(a >= 6.0, "cup-a {a}: round the furniture");
    assert_eq!(costs.to.len(), 3, "{costs:?}");
}
