//! The grid's unit tests: cells of points, and path costs against the cell size.

use super::*;

/// Points far off the map are off it, not an overflow (a scenario with
/// an object at y = 3·10²⁵ m panicked here under the fuzzer).
#[test]
fn a_point_far_off_the_map_has_no_cell() {
    let g = Grid::free(8, 6, 0.5);
    for p in [
        Vec2::new(2.25, 3e25),
        Vec2::new(3e25, 2.25),
        Vec2::new(f32::MAX, f32::MAX),
        Vec2::new(4.0, 3.0),
    ] {
        assert_eq!(g.index_of(p), None, "{p}");
    }
    assert_eq!(g.index_of(Vec2::new(3.9, 2.9)), Some(5 * 8 + 7));
}

/// Step costs do not depend on the cell size: a tiny cell neither
/// rounds them to 0 (any path would do) nor a huge one overflows them.
#[test]
fn shortest_paths_do_not_depend_on_the_cell_size() {
    for cell in [0.0005, 0.01, 1.0, 1e6] {
        let mut g = Grid::free(9, 4, cell);
        for y in 0..3 {
            g.set(4, y, Cell::Wall);
        }
        let nav = Nav::new(&g, &[], Some(0));
        let path = nav.path(0, 8, &mut PathCache::default()).expect("a path");
        // Up to row 3 around the wall and down again: 9 cells, not more.
        assert_eq!(path.len(), 9, "cell {cell}: {path:?}");
    }
}
