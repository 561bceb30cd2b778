//! Sector floors, from declared `area` rectangles or by nearness along
//! paths, and how a bad `area` or `[exploration]` is refused, at its line.

use ferret_sim::{Exploration, ScenarioErrorKind as K, load};

use crate::common;
use common::ROOM;

/// Cell index of column `x`, row `y` (from the bottom) on a map `w` wide.
fn cell(w: u32, x: u32, y: u32) -> u32 {
    y * w + x
}

/// ROOM (7 × 4 cells of 1 m): without `area`, the room's floor is its ten
/// inner cells, the object's own cell (4, 2) included; with
/// `area = [[0, 0, 4, 4]]`, the six whose centres have x ≤ 4.
#[test]
fn a_floor_is_the_reachable_cells_or_those_of_the_area() {
    let s = load(ROOM, "room.toml").expect("loads");
    let all: Vec<u32> = (1..=2)
        .flat_map(|y| (1..=5).map(move |x| cell(7, x, y)))
        .collect::<std::collections::BTreeSet<_>>()
        .into_iter()
        .collect();
    assert_eq!(s.floor(0), all);
    let text = ROOM.replace(
        "at = [3.5, 1.5]",
        "at = [3.5, 1.5]\narea = [[0.0, 0.0, 4.0, 4.0]]",
    );
    let s = load(&text, "room.toml").expect("loads");
    let left = [
        cell(7, 1, 1),
        cell(7, 2, 1),
        cell(7, 3, 1),
        cell(7, 1, 2),
        cell(7, 2, 2),
        cell(7, 3, 2),
    ];
    assert_eq!(s.floor(0), left);
    assert!(s.floor(1).is_empty(), "no such sector");
}

/// Two rooms of 1 m cells joined along the bottom row, a wall between
/// them; points `a` at (3.5, 3.5) (left room, top right) and `b` at
/// (6.5, 1.5) (bottom row, right). Path lengths worked out by hand on
/// 8 neighbours without corner cutting.
#[test]
fn without_an_area_a_cell_goes_to_the_nearest_point_by_path() {
    let map = "#########\n#...#...#\n#...#...#\n#.......#\n#########";
    let text = ROOM
        .replace("#######\n#.....#\n#.....#\n#######", map)
        .replace("at = [4.5, 2.5]", "at = [1.5, 3.5]")
        .replace(
            "[[sector]]\nname = \"room\"\nat = [3.5, 1.5]",
            "[[sector]]\nname = \"a\"\nat = [3.5, 3.5]\n[[sector]]\nname = \"b\"\nat = [6.5, 1.5]",
        );
    let s = load(&text, "two.toml").expect("loads");
    let (a, b) = (s.floor(0), s.floor(1));
    // (5, 3): 2 m from a as the crow flies, √5 m from b; but by path 6
    // from a (down 2, right 2, up 2: the wall forbids the diagonals) and
    // 1 + √2 from b. It belongs to b.
    assert!(b.contains(&cell(9, 5, 3)) && !a.contains(&cell(9, 5, 3)));
    // The left room's rows 2-3 (the object's cell (1, 3) included): at
    // most 2 + √2 from a, at least 3 + √2 from b.
    for x in 1..=3 {
        for y in 2..=3 {
            assert!(a.contains(&cell(9, x, y)), "({x}, {y})");
        }
    }
    // Bottom row: (3, 1) is 2 from a and 3 from b; (4, 1) is 3 from a
    // (down 2, right 1) and 2 from b.
    assert!(a.contains(&cell(9, 3, 1)) && !b.contains(&cell(9, 3, 1)));
    assert!(b.contains(&cell(9, 4, 1)) && !a.contains(&cell(9, 4, 1)));
    // Every floor cell is in exactly one sector: 6 + 6 room cells, 7 below.
    assert_eq!(a.len() + b.len(), 19);
    assert!(a.iter().all(|c| !b.contains(c)));
}

/// Points at (1.5, 1.5) and (5.5, 1.5) of ROOM, the object at (5.5, 2.5):
/// the cell (3, 1) is 2 steps from each, and goes to the sector declared
/// first, whichever it is.
#[test]
fn a_tie_goes_to_the_first_declared_sector() {
    for (first, second) in [("w", "e"), ("e", "w")] {
        let at = |n: &str| if n == "w" { 1.5 } else { 5.5 };
        let text = ROOM.replace("at = [4.5, 2.5]", "at = [5.5, 2.5]").replace(
            "[[sector]]\nname = \"room\"\nat = [3.5, 1.5]",
            &format!(
                "[[sector]]\nname = \"{first}\"\nat = [{}, 1.5]\n[[sector]]\nname = \"{second}\"\nat = [{}, 1.5]",
                at(first),
                at(second)
            ),
        );
        let s = load(&text, "tie.toml").expect("loads");
        let middle = cell(7, 3, 1);
        assert!(s.floor(0).contains(&middle), "first declared: {first}");
        assert!(!s.floor(1).contains(&middle));
        // (2, 1) is 1 from w, 3 from e: w's, whatever the order.
        let w = if first == "w" { 0 } else { 1 };
        assert!(s.floor(w).contains(&cell(7, 2, 1)));
    }
}

/// A bad `area` or exploration mode is refused at its line with the
/// reason; ROOM's sector point is at line 14, so `area` is at line 15.
#[test]
fn bad_areas_and_modes_are_refused_at_their_line() {
    let with_area =
        |a: &str| ROOM.replace("at = [3.5, 1.5]", &format!("at = [3.5, 1.5]\narea = {a}"));
    let cases: Vec<(&str, String, K, usize, &str)> = vec![
        (
            "three numbers",
            with_area("[[0.0, 0.0, 4.0]]"),
            K::Toml,
            15,
            "four coordinates",
        ),
        (
            "min above max",
            with_area("[[4.0, 0.0, 0.0, 4.0]]"),
            K::OutOfRange,
            15,
            "x0 > x1",
        ),
        (
            "not finite",
            with_area("[[nan, 0.0, 4.0, 4.0]]"),
            K::OutOfRange,
            15,
            "not a finite number",
        ),
        (
            "off the map",
            with_area("[[0.0, 0.0, 9.0, 4.0]]"),
            K::OutOfRange,
            15,
            "outside the map",
        ),
        (
            "only walls",
            with_area("[[0.0, 0.0, 4.0, 4.0], [0.0, 0.0, 0.9, 0.9]]"),
            K::Unreachable,
            15,
            "area rectangle 2",
        ),
        (
            "too many rectangles",
            with_area(&format!(
                "[{}]",
                vec!["[0.0, 0.0, 7.0, 4.0]"; ferret_sim::MAX_AREA_RECTANGLES + 1].join(", ")
            )),
            K::OutOfRange,
            15,
            "limit MAX_AREA_RECTANGLES",
        ),
        (
            "point outside",
            with_area("[[0.0, 0.0, 2.0, 4.0]]"),
            K::Placement,
            14,
            "outside its area",
        ),
        (
            "unknown mode",
            format!("{ROOM}[exploration]\nmode = \"sweep\"\n"),
            K::Invalid,
            22,
            "modes: coverage, point",
        ),
        (
            "coverage target above 1",
            format!("{ROOM}[engine]\nexplore-coverage = 1.5\n"),
            K::OutOfRange,
            22,
            "explore-coverage = 1.5 is outside (0, 1]",
        ),
    ];
    for (what, text, kind, line, says) in cases {
        let e = load(&text, "bad.toml").expect_err(what);
        assert_eq!((e.kind, e.line), (kind, line), "{what}: {e}");
        assert!(e.message.contains(says), "{what}: {e}");
    }
}

#[test]
fn the_exploration_mode_is_read_and_can_be_overridden() {
    let s = load(
        &format!("{ROOM}[exploration]\nmode = \"point\"\n"),
        "p.toml",
    )
    .expect("loads");
    assert_eq!(s.exploration(), Exploration::Point);
    assert_eq!(
        load(ROOM, "r.toml").unwrap().exploration(),
        Exploration::Coverage
    );
    let c = s.with_exploration(Exploration::Coverage);
    assert_eq!(c.exploration(), Exploration::Coverage);
}
