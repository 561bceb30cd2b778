//! The open layout of the paper's experiment rooms, used by both series:
//! a bordered room, split in two by a partition wall with a door (two
//! sectors) or not (one), a wall stub and low furniture as occluders, the
//! start and the objects placed in clear zones, every object in sight
//! from the start or a sector point.

use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::common::{OBJECT_SPACING, border, clear_cells, pick};
use crate::map::{Cell, Grid};
use crate::spec::SectorSpec;

/// Object placements tried on one map before drawing another.
const PLACEMENTS: u32 = 10;

/// The map size and cell of an open layout, clamped to what the layout
/// can draw: width 16..=80, height 12..=80 cells, cells of 0.2..=2 m.
pub(super) fn open_size(width: usize, height: usize, cell: f32) -> (usize, usize, f32) {
    let cell = if cell.is_finite() {
        cell.clamp(0.2, 2.0)
    } else {
        0.5
    };
    (width.clamp(16, 80), height.clamp(12, 80), cell)
}

/// What an open layout is asked to hold.
pub(super) struct Open {
    /// Map width and height in cells, cell size in metres ([`open_size`]).
    pub size: (usize, usize, f32),
    /// Whether a partition wall splits the room in two (two sectors).
    pub partition: bool,
    /// No partition, stub or furniture: the fallback when nothing fits.
    pub plain: bool,
    /// Objects to place.
    pub objects: usize,
    /// The radius kept free around each object.
    pub clear: f32,
    /// The camera's range: every object is in sight from the start or a
    /// sector's point.
    pub range: f32,
}

/// A drawn open layout: the map, its sectors, the start and the objects'
/// positions.
pub(super) struct Layout {
    pub map: Grid,
    pub sectors: Vec<SectorSpec>,
    pub start: Vec2,
    pub objects: Vec<Vec2>,
}

/// A placement an open layout offers its caller: the map, the sectors,
/// the start and the objects' positions.
pub(super) struct Offer<'a> {
    pub map: &'a Grid,
    pub sectors: &'a [SectorSpec],
    pub start: Vec2,
    pub objects: &'a [Vec2],
}

/// An open layout whose placement `accept` takes (every object is already
/// in sight, walls only, from the start or a sector point); `None` when
/// no placement of [`PLACEMENTS`] fits on the drawn map.
pub(super) fn open_layout(
    open: &Open,
    accept: impl Fn(&Offer<'_>) -> bool,
    rng: &mut ChaCha8Rng,
) -> Option<Layout> {
    let (w, h, cell) = open.size;
    let mut map = Grid::free(w, h, cell);
    border(&mut map);
    let partition = open.partition && !open.plain;
    let sectors_at = if partition {
        partition_wall(&mut map, rng)
    } else {
        vec![map.size() / 2.0]
    };
    if !open.plain {
        stub_wall(&mut map, rng);
        furniture(&mut map, rng);
    }
    // The cells that may hold the start and an object: precomputed once
    // per map, then sampled (no rejection sampling over the whole map).
    let start_cells = clear_cells(&map, 1.0);
    let object_cells = clear_cells(&map, open.clear);
    let sectors = sectors(&map, &sectors_at);
    let placed = (0..PLACEMENTS).find_map(|_| {
        let start = *pick(&start_cells, rng, &[], 0.0)?;
        let mut taken = vec![start];
        for _ in 0..open.objects {
            let at = *pick(&object_cells, rng, &taken, OBJECT_SPACING)?;
            taken.push(at);
        }
        let seen = |o: &Vec2| {
            std::iter::once(start)
                .chain(sectors.iter().map(|s| s.at))
                .any(|p| p.distance(*o) <= open.range && map.line_of_sight(p, *o))
        };
        let offer = Offer {
            map: &map,
            sectors: &sectors,
            start,
            objects: &taken[1..],
        };
        (taken[1..].iter().all(seen) && accept(&offer)).then_some(taken)
    })?;
    Some(Layout {
        start: placed[0],
        objects: placed[1..].to_vec(),
        map,
        sectors,
    })
}

/// Whether the camera sees the object `k` of `objects` (position, radius)
/// from `p`: within `range`, no wall and no other object's disc between.
pub(super) fn sees(map: &Grid, range: f32, p: Vec2, k: usize, objects: &[(Vec2, f32)]) -> bool {
    let o = objects[k].0;
    p.distance(o) <= range
        && map.line_of_sight(p, o)
        && objects
            .iter()
            .enumerate()
            .all(|(j, &(c, r))| j == k || !crate::sight::segment_hits_disc(p, o, c, r))
}

/// A wall across the room with a door 3 cells wide; returns the two
/// rooms' centres (the sectors' points).
fn partition_wall(map: &mut Grid, rng: &mut ChaCha8Rng) -> Vec<Vec2> {
    let (w, h) = (map.width(), map.height());
    let vertical = rng.random_bool(0.5);
    let (len, across) = if vertical { (h, w) } else { (w, h) };
    let at = rng.random_range(across / 3..=2 * across / 3);
    let door = rng.random_range(2..len - 5);
    for k in 1..len - 1 {
        if (door..door + 3).contains(&k) {
            continue;
        }
        if vertical {
            map.set(at, k, Cell::Wall);
        } else {
            map.set(k, at, Cell::Wall);
        }
    }
    let c = map.cell_size();
    let mid = len as f32 * c / 2.0;
    let (a, b) = (
        at as f32 * c / 2.0,
        (at as f32 + 1.0 + across as f32) * c / 2.0,
    );
    if vertical {
        vec![Vec2::new(a, mid), Vec2::new(b, mid)]
    } else {
        vec![Vec2::new(mid, a), Vec2::new(mid, b)]
    }
}

/// A short wall sticking out of the border: an occluder.
fn stub_wall(map: &mut Grid, rng: &mut ChaCha8Rng) {
    let (w, h) = (map.width(), map.height());
    let len = rng.random_range(3..=h / 2);
    let x = rng.random_range(3..w - 3);
    let from_bottom = rng.random_bool(0.5);
    for k in 1..=len {
        let y = if from_bottom { k } else { h - 1 - k };
        map.set(x, y, Cell::Wall);
    }
}

/// One to three blocks of low furniture: they block the robot, not sight.
fn furniture(map: &mut Grid, rng: &mut ChaCha8Rng) {
    let (w, h) = (map.width(), map.height());
    for _ in 0..rng.random_range(1..=3) {
        let (fw, fh) = (rng.random_range(1..=3), rng.random_range(1..=3));
        let (x0, y0) = (
            rng.random_range(2..w - 2 - fw),
            rng.random_range(2..h - 2 - fh),
        );
        for y in y0..y0 + fh {
            for x in x0..x0 + fw {
                if map.get(x, y) == Some(Cell::Free) {
                    map.set(x, y, Cell::Furniture);
                }
            }
        }
    }
}

/// The free cell whose centre is nearest `p` (ties: the lower index).
pub(super) fn nearest_free(map: &Grid, p: Vec2) -> Option<usize> {
    (0..map.len())
        .filter(|&i| map.cell(i) == Cell::Free)
        .min_by(|&a, &b| {
            map.centre(a)
                .distance_squared(p)
                .total_cmp(&map.centre(b).distance_squared(p))
        })
}

/// The sectors of an open layout: the nearest free cell centre to each
/// room centre.
fn sectors(map: &Grid, points: &[Vec2]) -> Vec<SectorSpec> {
    let names = ["room-a", "room-b"];
    points
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let best = nearest_free(map, *p)?;
            let name = if points.len() == 1 {
                "room"
            } else {
                names[k.min(1)]
            };
            Some(SectorSpec {
                name: name.to_owned(),
                at: map.centre(best),
                area: Vec::new(),
            })
        })
        .collect()
}
