//! Sector floors: the free cells each sector covers, from its declared
//! `area` rectangles or, without one, by nearness along paths to its point.
//! Computed once per scenario ([`crate::Scenario::new`]); coverage
//! exploration plans its viewpoints over them.

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use glam::Vec2;

use crate::error::{Invalid, Part, ScenarioErrorKind as K, invalid};
use crate::map::{Grid, Nav};
use crate::spec::{Area, SectorSpec};

/// The most `area` rectangles one sector may have: each is checked and
/// each floor cell tested against them, so their number bounds the work of
/// loading a scenario.
pub const MAX_AREA_RECTANGLES: usize = 64;

/// Every sector's `area` makes sense: finite corners, `min ≤ max`, inside
/// the map, each rectangle holding at least one free cell reachable from the
/// start, and the sector's point inside one of its rectangles (otherwise
/// exploring the sector would begin outside it).
pub(crate) fn check_areas(map: &Grid, nav: &Nav, sectors: &[SectorSpec]) -> Result<(), Invalid> {
    let size = map.size();
    for (i, s) in sectors.iter().enumerate() {
        if s.area.len() > MAX_AREA_RECTANGLES {
            return Err(invalid(
                Part::Area(i, MAX_AREA_RECTANGLES),
                K::OutOfRange,
                format!(
                    "sector `{}` has {} area rectangles, more than {MAX_AREA_RECTANGLES} (limit MAX_AREA_RECTANGLES): describe its floor with fewer",
                    s.name,
                    s.area.len()
                ),
            ));
        }
        for (j, a) in s.area.iter().enumerate() {
            let what = format!("sector `{}`: area rectangle {}", s.name, j + 1);
            let corners = format!("[{}, {}, {}, {}]", a.min.x, a.min.y, a.max.x, a.max.y);
            if !(a.min.is_finite() && a.max.is_finite()) {
                return Err(invalid(
                    Part::Area(i, j),
                    K::OutOfRange,
                    format!("{what} {corners} has a corner that is not a finite number"),
                ));
            }
            if a.min.x > a.max.x || a.min.y > a.max.y {
                return Err(invalid(
                    Part::Area(i, j),
                    K::OutOfRange,
                    format!(
                        "{what} {corners} has x0 > x1 or y0 > y1 (give [x0, y0, x1, y1], lower-left corner first)"
                    ),
                ));
            }
            if a.min.cmplt(Vec2::ZERO).any() || a.max.cmpgt(size).any() {
                return Err(invalid(
                    Part::Area(i, j),
                    K::OutOfRange,
                    format!(
                        "{what} {corners} reaches outside the map (0, 0)–({}, {}) m",
                        size.x, size.y
                    ),
                ));
            }
            if !cells_in(map, a).any(|c| nav.reachable[c]) {
                return Err(invalid(
                    Part::Area(i, j),
                    K::Unreachable,
                    format!(
                        "{what} {corners} holds no free cell centre reachable from the robot's start"
                    ),
                ));
            }
        }
        if !s.area.is_empty() && !s.area.iter().any(|a| a.contains(s.at)) {
            return Err(invalid(
                Part::Sector(i),
                K::Placement,
                format!(
                    "sector `{}`'s point ({}, {}) lies outside its area",
                    s.name, s.at.x, s.at.y
                ),
            ));
        }
    }
    Ok(())
}

/// The cells whose centres lie in `a` (clipped to the map).
fn cells_in<'g>(map: &'g Grid, a: &'g Area) -> impl Iterator<Item = usize> + 'g {
    let cell = map.cell_size();
    let lo = |v: f32| ((v / cell - 0.5).ceil().max(0.0)) as usize;
    let hi = |v: f32, n: usize| ((v / cell - 0.5).floor().max(-1.0) + 1.0).min(n as f32) as usize;
    let (x0, x1) = (lo(a.min.x), hi(a.max.x, map.width()));
    let (y0, y1) = (lo(a.min.y), hi(a.max.y, map.height()));
    (y0..y1)
        .flat_map(move |y| (x0..x1).map(move |x| y * map.width() + x))
        .filter(move |&c| a.contains(map.centre(c)))
}

/// Each sector's floor, as sorted cell indices. The floor cells of a map
/// are the free cells reachable from the start and the cells objects stand
/// on (`objects`: each has a reachable neighbour, checked before). A sector
/// with an `area` gets the floor cells whose centres lie in it; one without
/// gets those nearer, by path length, to its point than to any other
/// sector's point (ties to the first declared); an object's cell goes with
/// its nearest reachable neighbour.
pub(crate) fn floors(
    map: &Grid,
    nav: &Nav,
    sectors: &[SectorSpec],
    objects: &[usize],
) -> Vec<Vec<u32>> {
    let owner = nearest_sector(map, nav, sectors);
    let mut object_owner: Vec<(usize, usize)> = Vec::new();
    for &o in objects {
        if let Some(s) = neighbour_owner(nav, &owner, o) {
            object_owner.push((o, s));
        }
    }
    sectors
        .iter()
        .enumerate()
        .map(|(i, s)| {
            let mut cells: Vec<u32> = if s.area.is_empty() {
                let mut v: Vec<u32> = (0..owner.len())
                    .filter(|&c| owner[c].is_some_and(|(k, _)| k == i))
                    .map(|c| c as u32)
                    .collect();
                v.extend(
                    object_owner
                        .iter()
                        .filter(|&&(_, k)| k == i)
                        .map(|&(c, _)| c as u32),
                );
                v
            } else {
                // Each cell once, whatever the overlap of the rectangles.
                let is_floor = |c: usize| nav.reachable[c] || objects.contains(&c);
                (0..map.len())
                    .filter(|&c| is_floor(c))
                    .filter(|&c| s.area.iter().any(|a| a.contains(map.centre(c))))
                    .map(|c| c as u32)
                    .collect()
            };
            cells.sort_unstable();
            cells.dedup();
            cells
        })
        .collect()
}

/// Per reachable cell: the sector whose point is nearest along paths, with
/// that path length (thousandths of a cell). A multi-source Dijkstra over
/// the navigation graph: ties pop the lower sector index first.
fn nearest_sector(map: &Grid, nav: &Nav, sectors: &[SectorSpec]) -> Vec<Option<(usize, u64)>> {
    let mut owner: Vec<Option<(usize, u64)>> = vec![None; nav.reachable.len()];
    let mut heap = BinaryHeap::new();
    for (i, s) in sectors.iter().enumerate() {
        if let Some(c) = map.index_of(s.at).filter(|&c| nav.reachable[c]) {
            heap.push(Reverse((0u64, i, c as u32)));
        }
    }
    while let Some(Reverse((d, i, c))) = heap.pop() {
        if owner[c as usize].is_some() {
            continue;
        }
        owner[c as usize] = Some((i, d));
        for (n, step) in nav.neighbours(c) {
            if owner[n as usize].is_none() {
                heap.push(Reverse((d + step, i, n)));
            }
        }
    }
    owner
}

/// The sector of the reachable neighbour of cell `c` nearest a sector point
/// (ties to the lower sector).
fn neighbour_owner(nav: &Nav, owner: &[Option<(usize, u64)>], c: usize) -> Option<usize> {
    let w = nav.width as i64;
    let h = (nav.reachable.len() / nav.width) as i64;
    let (x, y) = (c as i64 % w, c as i64 / w);
    let mut best: Option<(u64, usize)> = None;
    for dy in -1..=1 {
        for dx in -1..=1 {
            let (nx, ny) = (x + dx, y + dy);
            if (dx, dy) == (0, 0) || nx < 0 || ny < 0 || nx >= w || ny >= h {
                continue;
            }
            if let Some((k, d)) = owner[(ny * w + nx) as usize] {
                let key = (d, k);
                if best.is_none_or(|b| key < b) {
                    best = Some(key);
                }
            }
        }
    }
    best.map(|(_, k)| k)
}
