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

use crate::map::Nav;

/// The straight and diagonal steps of a shortest path, and its cost in the
/// A* metric (thousandths of a cell per straight step).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Steps {
    cost: u64,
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
/// by Dijkstra's search over [`Nav::neighbours`], stopped once every
/// target is settled. Among paths of equal cost the first found is kept:
/// equal costs in this metric have equal step counts (1000·s + 1414·d
/// fixes s and d below 500 diagonals), so the length does not depend on
/// which.
fn dijkstra(nav: &Nav, from: u32, targets: &[u32]) -> Vec<Option<Steps>> {
    let n = nav.blocked.len();
    let mut best: Vec<Option<Steps>> = vec![None; n];
    let mut done = vec![false; n];
    let mut left = targets.iter().filter(|&&t| (t as usize) < n).count();
    let mut wanted = vec![false; n];
    for &t in targets {
        if let Some(w) = wanted.get_mut(t as usize) {
            *w = true;
        }
    }
    let mut heap = BinaryHeap::new();
    if (from as usize) < n {
        best[from as usize] = Some(Steps {
            cost: 0,
            straight: 0,
            diagonal: 0,
        });
        heap.push(Reverse((0u64, from)));
    }
    while let Some(Reverse((cost, c))) = heap.pop() {
        let i = c as usize;
        if done[i] {
            continue;
        }
        done[i] = true;
        if wanted[i] {
            wanted[i] = false;
            left -= 1;
            if left == 0 {
                break;
            }
        }
        let here = best[i].expect("a cell on the heap has a path");
        for (next, step) in nav.neighbours(c) {
            let j = next as usize;
            let through = cost + step;
            if done[j] || best[j].is_some_and(|b| b.cost <= through) {
                continue;
            }
            let diagonal = step != crate::map::STRAIGHT;
            best[j] = Some(Steps {
                cost: through,
                straight: here.straight + u32::from(!diagonal),
                diagonal: here.diagonal + u32::from(diagonal),
            });
            heap.push(Reverse((through, next)));
        }
    }
    targets
        .iter()
        .map(|&t| {
            let i = t as usize;
            (i < n && done[i]).then(|| best[i]).flatten()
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
