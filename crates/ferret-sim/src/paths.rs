//! What driving costs, as the world tells the engine
//! ([`ferret_core::Percept::PathCosts`]): the length of the shortest path
//! on the grid from the robot's cell to the cell the robot would drive to
//! for each place, so that the strategies weigh walls, not straight lines.
//!
//! Lengths are the A* metric ([`crate::map::Nav::path`]'s step costs: a
//! straight step, a diagonal one, no corner cutting), found for all the
//! places at once by one Dijkstra search from the robot's cell that stops
//! when every place asked is settled, and cached per episode by (from, to)
//! cell, as paths are: a cached length is the one the search would find
//! again, so the cache never changes a result.

use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

use glam::Vec2;

use crate::map::{DIAGONAL, Nav, STRAIGHT};

/// The straight and diagonal steps of a shortest path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Steps {
    straight: u32,
    diagonal: u32,
}

/// One episode's path lengths, metres, by (from, to) cell: `None` when `to`
/// cannot be reached from `from`.
pub(crate) type LengthCache = HashMap<(u32, u32), Option<f64>>;

/// The length in metres of a shortest path from cell `from` to each cell
/// of `targets`, `None` for one that cannot be reached; computed at most
/// once per (from, to) in `cache`.
pub(crate) fn path_lengths(
    nav: &Nav,
    from: u32,
    targets: &[u32],
    cache: &mut LengthCache,
) -> Vec<Option<f64>> {
    let missing: Vec<u32> = targets
        .iter()
        .copied()
        .filter(|t| !cache.contains_key(&(from, *t)))
        .collect();
    if !missing.is_empty() {
        let found = dijkstra(nav, from, &missing);
        for (t, steps) in missing.iter().zip(found) {
            let metres = steps.map(|s| {
                f64::from(nav.cell)
                    * (f64::from(s.straight) + f64::from(s.diagonal) * std::f64::consts::SQRT_2)
            });
            cache.insert((from, *t), metres);
        }
    }
    targets.iter().map(|t| cache[&(from, *t)]).collect()
}

/// Shortest paths from `from` to each of `targets` (`None`: unreachable),
/// by Dijkstra's search over [`Nav::neighbours`]' moves, stopped once every
/// target is settled. Among paths of equal cost the first found is kept:
/// equal costs in this metric have equal step counts (1000·s + 1414·d
/// fixes s and d below 500 diagonals), so the length does not depend on
/// which. Costs fit in `u32`: a path has fewer steps than the map has
/// cells ([`crate::map::MAX_MAP_CELLS`]), each at most 1414.
fn dijkstra(nav: &Nav, from: u32, targets: &[u32]) -> Vec<Option<Steps>> {
    let n = nav.blocked.len();
    let (w, h) = (nav.width as i64, (n / nav.width.max(1)) as i64);
    let blocked = &nav.blocked;
    let free =
        |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h && !blocked[(y * w + x) as usize];
    let mut cost = vec![u32::MAX; n];
    let mut diagonals = vec![0u32; n];
    let mut wanted = vec![false; n];
    let mut left = 0usize;
    for &t in targets {
        if let Some(w) = wanted.get_mut(t as usize)
            && !*w
        {
            *w = true;
            left += 1;
        }
    }
    // Why one u64 per entry: (cost, cell) packed compare in one step.
    let mut heap = BinaryHeap::new();
    if (from as usize) < n {
        cost[from as usize] = 0;
        heap.push(Reverse(u64::from(from)));
    }
    while left > 0
        && let Some(Reverse(entry)) = heap.pop()
    {
        let (c, at) = ((entry & 0xffff_ffff) as u32, (entry >> 32) as u32);
        let i = c as usize;
        if at > cost[i] {
            continue; // a stale entry: settled cheaper before
        }
        if wanted[i] {
            wanted[i] = false;
            left -= 1;
        }
        // Nav::neighbours' moves, unrolled (the search's inner loop): the
        // four straight steps into free cells, a diagonal one when it and
        // both straight cells beside it are free (no corner cutting).
        let (x, y) = (i as i64 % w, i as i64 / w);
        let (east, west, north, south) = (
            free(x + 1, y),
            free(x - 1, y),
            free(x, y + 1),
            free(x, y - 1),
        );
        let moves = [
            (east, 1, 0),
            (west, -1, 0),
            (north, 0, 1),
            (south, 0, -1),
            (east && north && free(x + 1, y + 1), 1, 1),
            (east && south && free(x + 1, y - 1), 1, -1),
            (west && north && free(x - 1, y + 1), -1, 1),
            (west && south && free(x - 1, y - 1), -1, -1),
        ];
        for (open, dx, dy) in moves {
            if !open {
                continue;
            }
            let diagonal = dx != 0 && dy != 0;
            let j = ((y + dy) * w + x + dx) as usize;
            let step = if diagonal { DIAGONAL } else { STRAIGHT } as u32;
            let through = at + step;
            if through < cost[j] {
                cost[j] = through;
                diagonals[j] = diagonals[i] + u32::from(diagonal);
                heap.push(Reverse(u64::from(through) << 32 | j as u64));
            }
        }
    }
    targets
        .iter()
        .map(|&t| {
            let i = t as usize;
            (i < n && cost[i] != u32::MAX).then(|| {
                let diagonal = diagonals[i];
                let straight =
                    ((u64::from(cost[i]) - u64::from(diagonal) * DIAGONAL) / STRAIGHT) as u32;
                Steps { straight, diagonal }
            })
        })
        .collect()
}

/// Where the robot drives to reach a place, as the world's primitives do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Goal {
    /// `move-to` a point (a location, a sector's point): the reachable
    /// cell nearest to it ([`Nav::nearest_reachable`]).
    Point,
    /// `approach` an object standing on its cell: the reachable cell
    /// beside it nearest to it ([`Nav::nearest_beside`]).
    Beside,
}

/// One episode's goal cells, by (goal, point bits): a pure function of the
/// scenario's fixed geometry, cached because finding one scans the map.
pub(crate) type GoalCache = HashMap<(Goal, u32, u32), Option<u32>>;

/// The cell the robot drives to for `goal` at `at`.
pub(crate) fn goal_cell(
    nav: &Nav,
    at: Vec2,
    at_cell: Option<usize>,
    goal: Goal,
    cache: &mut GoalCache,
) -> Option<u32> {
    *cache
        .entry((goal, at.x.to_bits(), at.y.to_bits()))
        .or_insert_with(|| match goal {
            Goal::Point => nav.nearest_reachable(at, at_cell),
            Goal::Beside => nav.nearest_beside(at, at_cell),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{Cell, Grid, PathCache};

    /// Every length is the length of A*'s path, measured on the cells'
    /// centres, on a map with a wall: brute force over every pair of cells
    /// of a small grid.
    #[test]
    fn lengths_are_the_lengths_of_a_star_paths() {
        let mut g = Grid::free(7, 5, 0.5);
        for y in 0..4 {
            g.set(3, y, Cell::Wall);
        }
        g.set(5, 2, Cell::Wall);
        let nav = Nav::new(&g, &[], Some(0));
        let cells: Vec<u32> = (0..35).filter(|&c| !nav.blocked[c as usize]).collect();
        let (mut lengths, mut paths) = (LengthCache::default(), PathCache::default());
        for &from in &cells {
            let got = path_lengths(&nav, from, &cells, &mut lengths);
            for (&to, got) in cells.iter().zip(got) {
                let path = nav.path(from, to, &mut paths).expect("connected");
                let want: f64 = path
                    .windows(2)
                    .map(|w| f64::from(g.centre(w[0] as usize).distance(g.centre(w[1] as usize))))
                    .sum();
                let got = got.expect("reachable");
                assert!(
                    (got - want).abs() < 1e-5,
                    "{from} → {to}: {got} against {want}"
                );
                // Alone, the search stops early: the same length.
                let alone = path_lengths(&nav, from, &[to, to], &mut LengthCache::default());
                assert_eq!(alone, vec![Some(got), Some(got)], "{from} → {to} alone");
            }
        }
        // By hand, from (0, 0) to (6, 0), 3 m apart: through the wall's gap
        // at (3, 4), entered and left straight (no corner cutting past
        // (3, 3)): to (2, 4) 2 diagonal + 2 straight steps, 2 straight to
        // (4, 4), then round (5, 2) 4 straight + 1 diagonal; 0.5 m a cell.
        let across = path_lengths(&nav, 0, &[6], &mut lengths)[0].unwrap();
        let by_hand = 0.5 * (8.0 + 3.0 * std::f64::consts::SQRT_2);
        assert!(
            (across - by_hand).abs() < 1e-9,
            "{across} against {by_hand}"
        );
    }

    /// A walled-in cell cannot be reached: no length.
    #[test]
    fn an_unreachable_cell_has_no_length() {
        let mut g = Grid::free(5, 5, 1.0);
        for (x, y) in [(3, 0), (3, 1), (4, 1)] {
            g.set(x, y, Cell::Wall);
        }
        let nav = Nav::new(&g, &[], Some(0));
        let got = path_lengths(&nav, 0, &[4, 24], &mut LengthCache::default());
        assert_eq!(got[0], None);
        assert!(got[1].is_some());
    }
}
