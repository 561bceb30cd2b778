//! Line of sight is symmetric, also through exact cell corners: a segment
//! touching a wall cell's corner is blocked, in both directions.

use ferret_sim::map::{Cell, Grid};
use glam::Vec2;
use proptest::prelude::*;

fn grid(walls: &[(usize, usize)]) -> Grid {
    let mut g = Grid::free(3, 3, 1.0);
    for &(x, y) in walls {
        g.set(x, y, Cell::Wall);
    }
    g
}

/// Walls, two points, and whether each sees the other.
type Case = (&'static [(usize, usize)], Vec2, Vec2, bool);

#[test]
fn sight_through_a_corner_is_the_same_both_ways() {
    let (a, b) = (Vec2::new(0.5, 0.5), Vec2::new(1.5, 1.5));
    let (c, d) = (Vec2::new(0.5, 1.5), Vec2::new(1.5, 0.5));
    // (walls, a, b, clear)
    let cases: &[Case] = &[
        (&[], a, b, true),
        (&[(0, 1)], a, b, false),
        (&[(1, 0)], a, b, false),
        (&[(0, 1), (1, 0)], a, b, false),
        (&[(0, 0)], c, d, false),
        (&[(1, 1)], c, d, false),
        (&[(0, 0), (1, 1)], c, d, false),
        (&[(2, 2)], a, b, true),
        // dx = 3, dy = 1 from centre to centre passes through two corners.
        (&[(1, 1)], Vec2::new(0.5, 0.5), Vec2::new(2.5, 1.5), false),
        (&[(2, 0)], Vec2::new(0.5, 0.5), Vec2::new(2.5, 1.5), true),
    ];
    for (walls, a, b, clear) in cases {
        let g = grid(walls);
        assert_eq!(g.line_of_sight(*a, *b), *clear, "{walls:?}: {a} → {b}");
        assert_eq!(g.line_of_sight(*b, *a), *clear, "{walls:?}: {b} → {a}");
    }
}

fn coordinate(half_steps: u32, jitter: bool, size: usize) -> f32 {
    let x = half_steps as f32 * 0.5 + if jitter { 0.137 } else { 0.0 };
    x.min(size as f32 - 0.01)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// On random small grids, between random points (often on cell centres
    /// and corners, where ties happen), sight is symmetric.
    #[test]
    fn line_of_sight_is_symmetric(
        w in 1usize..6,
        h in 1usize..6,
        walls in proptest::collection::vec(0u8..4, 36),
        pts in proptest::collection::vec((0u32..12, any::<bool>(), 0u32..12, any::<bool>()), 2),
        free in (0.0f32..6.0, 0.0f32..6.0, 0.0f32..6.0, 0.0f32..6.0),
        exact in any::<bool>(),
    ) {
        let mut g = Grid::free(w, h, 1.0);
        for y in 0..h {
            for x in 0..w {
                if walls[y * 6 + x] == 0 {
                    g.set(x, y, Cell::Wall);
                }
            }
        }
        let (a, b) = if exact {
            let p = |(x, jx, y, jy): (u32, bool, u32, bool)| {
                Vec2::new(coordinate(x, jx, w), coordinate(y, jy, h))
            };
            (p(pts[0]), p(pts[1]))
        } else {
            (
                Vec2::new(free.0.min(w as f32 - 0.01), free.1.min(h as f32 - 0.01)),
                Vec2::new(free.2.min(w as f32 - 0.01), free.3.min(h as f32 - 0.01)),
            )
        };
        prop_assert_eq!(g.line_of_sight(a, b), g.line_of_sight(b, a), "{} ↔ {}", a, b);
    }
}
