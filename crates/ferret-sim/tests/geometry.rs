//! Line-of-sight and mark-visibility geometry, as table tests.

use ferret_sim::map::{Cell, Grid};
use ferret_sim::{angle_between, mark_faces, segment_hits_disc};
use glam::Vec2;

const ROOM: &str = "
#########
#.......#
#...#...#
#...#...#
#..xx...#
#.......#
#########
";

fn v(x: f32, y: f32) -> Vec2 {
    Vec2::new(x, y)
}

#[test]
fn line_of_sight_table() {
    let g = Grid::parse(ROOM, 1.0).expect("parses");
    assert_eq!((g.width(), g.height()), (9, 7));
    assert_eq!(g.get(4, 3), Some(Cell::Wall));
    assert_eq!(g.get(3, 2), Some(Cell::Furniture));
    let cases = [
        // (from, to, clear, why)
        (v(1.5, 1.5), v(7.5, 1.5), true, "open bottom row"),
        (v(1.5, 3.5), v(7.5, 3.5), false, "through the pillar"),
        (
            v(1.5, 4.5),
            v(7.5, 4.5),
            false,
            "through the pillar, upper cell",
        ),
        (v(1.5, 5.5), v(7.5, 5.5), true, "above the pillar"),
        (
            v(1.5, 2.5),
            v(7.5, 2.5),
            true,
            "over the furniture (low: does not block sight)",
        ),
        (
            v(2.5, 1.5),
            v(6.5, 5.5),
            false,
            "diagonal through the pillar",
        ),
        (
            v(1.5, 5.5),
            v(7.5, 5.2),
            true,
            "shallow diagonal passing above the pillar",
        ),
        (
            v(1.5, 5.5),
            v(7.5, 2.5),
            false,
            "steep diagonal crossing the pillar",
        ),
        (v(1.5, 1.5), v(1.5, 1.5), true, "same point"),
        (v(1.5, 1.5), v(0.5, 1.5), false, "into the border wall"),
        (v(1.5, 1.5), v(20.0, 1.5), false, "off the map"),
    ];
    for (a, b, clear, why) in cases {
        assert_eq!(g.line_of_sight(a, b), clear, "{why}: {a} -> {b}");
        assert_eq!(g.line_of_sight(b, a), clear, "{why} (reversed)");
    }
}

#[test]
fn mark_visibility_table() {
    let o = v(5.0, 5.0);
    let w = 60f32.to_radians();
    let cases = [
        // (mark direction in degrees, viewer, seen, why)
        (0.0, v(6.0, 5.0), true, "mark faces the viewer"),
        (0.0, v(4.0, 5.0), false, "mark on the far side"),
        (90.0, v(5.0, 7.0), true, "facing north, viewer north"),
        (
            90.0,
            v(6.0, 6.0),
            true,
            "45 degrees off: inside the 60 degree window",
        ),
        (90.0, v(6.0, 5.2), false, "about 79 degrees off: outside"),
        (350.0, v(6.0, 5.1), true, "window wraps around 0"),
        (180.0, v(5.0, 5.0), false, "viewer on the object"),
    ];
    for (deg, viewer, seen, why) in cases {
        let m = f32::to_radians(deg);
        assert_eq!(mark_faces(o, m, viewer, w), seen, "{why}");
    }
}

#[test]
fn angles_and_occluding_discs() {
    assert!((angle_between(0.1, std::f32::consts::TAU - 0.1) - 0.2).abs() < 1e-5);
    assert!((angle_between(3.0, -3.0) - (std::f32::consts::TAU - 6.0)).abs() < 1e-5);
    let cases = [
        (
            v(0.0, 0.0),
            v(4.0, 0.0),
            v(2.0, 0.1),
            0.2,
            true,
            "disc across the segment",
        ),
        (
            v(0.0, 0.0),
            v(4.0, 0.0),
            v(2.0, 0.5),
            0.2,
            false,
            "disc beside the segment",
        ),
        (
            v(0.0, 0.0),
            v(4.0, 0.0),
            v(5.0, 0.0),
            0.5,
            false,
            "disc beyond the end",
        ),
        (
            v(0.0, 0.0),
            v(4.0, 0.0),
            v(-1.0, 0.0),
            2.0,
            false,
            "disc behind the viewer",
        ),
    ];
    for (a, b, c, r, hit, why) in cases {
        assert_eq!(segment_hits_disc(a, b, c, r), hit, "{why}");
    }
}
