//! The floor plan of a generated home: rooms as rectangles of cells,
//! walls between them with doors (a binary split of the house, or a
//! corridor with rooms on both sides), tall furniture and shelves (walls
//! inside rooms: they block motion and sight) and low furniture (blocks
//! motion only). No furniture stands within one cell of a door, and the
//! free floor stays connected.

use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::common::{border, one_of};
use crate::map::{Cell, Grid};

/// The narrowest a room may be, in cells: wide enough for a clear zone
/// around an object beside a piece of furniture.
const MIN_ROOM: usize = 6;
/// Positions tried for one split or one piece of furniture.
const TRIES: u32 = 12;

/// Room names, drawn without replacement.
const NAMES: &[&str] = &[
    "kitchen",
    "living-room",
    "bedroom",
    "office",
    "bathroom",
    "hall",
    "dining-room",
    "study",
    "bedroom-2",
];

/// A rectangle of cells, bounds included.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Rect {
    pub x0: usize,
    pub y0: usize,
    pub x1: usize,
    pub y1: usize,
}

impl Rect {
    fn width(&self) -> usize {
        self.x1 + 1 - self.x0
    }

    fn height(&self) -> usize {
        self.y1 + 1 - self.y0
    }

    /// Whether cell (`x`, `y`) lies inside.
    pub fn contains(&self, x: usize, y: usize) -> bool {
        (self.x0..=self.x1).contains(&x) && (self.y0..=self.y1).contains(&y)
    }
}

/// A named room.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Room {
    pub name: String,
    pub rect: Rect,
}

/// A drawn floor plan.
pub(super) struct Plan {
    pub map: Grid,
    pub rooms: Vec<Room>,
    /// The door cells (free cells in walls).
    doors: Vec<(usize, usize)>,
}

/// A home of `rooms` rooms (a corridor counting as one) in at most
/// `max_w` × `max_h` cells of `cell` metres, furnished unless `plain`;
/// `None` when the drawn size cannot be split so (the caller draws again).
pub(super) fn plan(
    rooms: usize,
    (max_w, max_h): (usize, usize),
    cell: f32,
    plain: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Plan> {
    let n = rooms;
    let w = rng.random_range((20 + 3 * n).min(max_w)..=(26 + 3 * n).min(max_w));
    let h = rng.random_range((16 + 2 * n).min(max_h)..=(20 + 2 * n).min(max_h));
    let mut plan = Plan {
        map: Grid::free(w, h, cell),
        rooms: vec![],
        doors: vec![],
    };
    border(&mut plan.map);
    let whole = Rect {
        x0: 1,
        y0: 1,
        x1: w - 2,
        y1: h - 2,
    };
    let rects = if n >= 3 && rng.random_bool(0.4) {
        plan.corridor(whole, n, rng)?
    } else {
        plan.split_into(vec![whole], n, None, 1.0, rng)?
    };
    let mut names: Vec<&str> = NAMES.to_vec();
    for (rect, corridor) in rects {
        let name = if corridor {
            "corridor"
        } else {
            names.remove(rng.random_range(0..names.len()))
        };
        plan.rooms.push(Room {
            name: name.to_owned(),
            rect,
        });
    }
    if !plain {
        let rooms: Vec<Rect> = plan
            .rooms
            .iter()
            .filter(|r| r.name != "corridor")
            .map(|r| r.rect)
            .collect();
        for room in rooms {
            plan.furnish(room, rng);
        }
    }
    Some(plan)
}

impl Plan {
    /// Splits the largest rectangle until there are `n` (`vertical`: only
    /// along that axis, `Some(true)`: walls of constant x); each new wall
    /// gets a door with probability `door`. Every rectangle is a room, not
    /// a corridor.
    fn split_into(
        &mut self,
        mut rects: Vec<Rect>,
        n: usize,
        vertical: Option<bool>,
        door: f64,
        rng: &mut ChaCha8Rng,
    ) -> Option<Vec<(Rect, bool)>> {
        while rects.len() < n {
            let k = (0..rects.len())
                .max_by_key(|&k| (rects[k].width() * rects[k].height(), usize::MAX - k))?;
            let (a, b) = self.split(rects[k], vertical, door, rng)?;
            rects[k] = a;
            rects.push(b);
        }
        Some(rects.into_iter().map(|r| (r, false)).collect())
    }

    /// A wall across `r` (along its longer side unless `vertical` says)
    /// at a drawn position clear of the doors around `r`, with a door of
    /// 2 or 3 cells with probability `door`; the two halves.
    fn split(
        &mut self,
        r: Rect,
        vertical: Option<bool>,
        door: f64,
        rng: &mut ChaCha8Rng,
    ) -> Option<(Rect, Rect)> {
        let vertical = vertical.unwrap_or(r.width() >= r.height());
        let (lo, hi) = if vertical { (r.x0, r.x1) } else { (r.y0, r.y1) };
        if hi < lo + 2 * MIN_ROOM {
            return None;
        }
        // A wall must not end against a door of the walls around r.
        let touches_door = |c: usize| {
            self.doors.iter().any(|&(x, y)| {
                if vertical {
                    x.abs_diff(c) <= 1 && (y + 1 == r.y0 || y == r.y1 + 1)
                } else {
                    y.abs_diff(c) <= 1 && (x + 1 == r.x0 || x == r.x1 + 1)
                }
            })
        };
        let c = (0..TRIES)
            .map(|_| rng.random_range(lo + MIN_ROOM..=hi - MIN_ROOM))
            .find(|&c| !touches_door(c))?;
        let (from, to) = if vertical { (r.y0, r.y1) } else { (r.x0, r.x1) };
        let wall: Vec<(usize, usize)> = (from..=to)
            .map(|k| if vertical { (c, k) } else { (k, c) })
            .collect();
        for &(x, y) in &wall {
            self.map.set(x, y, Cell::Wall);
        }
        if rng.random_bool(door) {
            self.door(&wall, rng);
        }
        Some(if vertical {
            (Rect { x1: c - 1, ..r }, Rect { x0: c + 1, ..r })
        } else {
            (Rect { y1: c - 1, ..r }, Rect { y0: c + 1, ..r })
        })
    }

    /// A door of 2 or 3 cells at a drawn place of `wall` (a straight run
    /// of wall cells, in order).
    fn door(&mut self, wall: &[(usize, usize)], rng: &mut ChaCha8Rng) {
        let width = rng.random_range(2..=3).min(wall.len());
        let at = rng.random_range(0..=wall.len() - width);
        for &(x, y) in &wall[at..at + width] {
            self.map.set(x, y, Cell::Free);
            self.doors.push((x, y));
        }
    }

    /// A corridor 3 cells wide across the house (constant y), rooms on
    /// both sides each with a door onto it (and sometimes one to the
    /// next room); `n` rectangles, the corridor marked.
    fn corridor(&mut self, r: Rect, n: usize, rng: &mut ChaCha8Rng) -> Option<Vec<(Rect, bool)>> {
        let (lo, hi) = (r.y0 + MIN_ROOM + 1, (r.y1 + 1).checked_sub(MIN_ROOM + 4)?);
        if hi < lo {
            return None;
        }
        let cy = rng.random_range(lo..=hi);
        let below = Rect { y1: cy - 2, ..r };
        let above = Rect { y0: cy + 4, ..r };
        let corridor = Rect {
            y0: cy,
            y1: cy + 2,
            ..r
        };
        for x in r.x0..=r.x1 {
            self.map.set(x, cy - 1, Cell::Wall);
            self.map.set(x, cy + 3, Cell::Wall);
        }
        let a = rng.random_range(1..=n - 2);
        let mut out = vec![(corridor, true)];
        for (strip, count, wall_y) in [(below, a, cy - 1), (above, n - 1 - a, cy + 3)] {
            for (room, _) in self.split_into(vec![strip], count, Some(true), 0.3, rng)? {
                let wall: Vec<(usize, usize)> = (room.x0..=room.x1).map(|x| (x, wall_y)).collect();
                self.door(&wall, rng);
                out.push((room, false));
            }
        }
        Some(out)
    }

    /// Two or three pieces of tall furniture (shelves, cabinets) and up to
    /// two of low furniture (tables, sofas, beds) in `room`.
    fn furnish(&mut self, room: Rect, rng: &mut ChaCha8Rng) {
        let tall = rng.random_range(2..=3);
        let low = rng.random_range(0..=2);
        for k in 0..tall + low {
            let (cell, (a, b)) = if k < tall {
                (Cell::Wall, *one_of(&[(1, 4), (1, 5), (1, 6), (2, 3)], rng))
            } else {
                (
                    Cell::Furniture,
                    *one_of(&[(2, 2), (2, 3), (1, 3), (2, 4)], rng),
                )
            };
            let (fw, fh) = if rng.random_bool(0.5) { (a, b) } else { (b, a) };
            if fw > room.width() || fh > room.height() {
                continue;
            }
            for _ in 0..TRIES {
                let x0 = rng.random_range(room.x0..=room.x1 + 1 - fw);
                let y0 = rng.random_range(room.y0..=room.y1 + 1 - fh);
                let piece = Rect {
                    x0,
                    y0,
                    x1: x0 + fw - 1,
                    y1: y0 + fh - 1,
                };
                if self.place(piece, cell) {
                    break;
                }
            }
        }
    }

    /// Puts `cell` on every cell of `piece` when they are all free, none
    /// is within one cell of a door, and the free floor stays connected;
    /// whether it did.
    fn place(&mut self, piece: Rect, cell: Cell) -> bool {
        let near_door = self.doors.iter().any(|&(x, y)| {
            x + 2 > piece.x0 && x < piece.x1 + 2 && y + 2 > piece.y0 && y < piece.y1 + 2
        });
        let cells =
            || (piece.y0..=piece.y1).flat_map(move |y| (piece.x0..=piece.x1).map(move |x| (x, y)));
        if near_door || cells().any(|(x, y)| self.map.get(x, y) != Some(Cell::Free)) {
            return false;
        }
        for (x, y) in cells() {
            self.map.set(x, y, cell);
        }
        if connected(&self.map) {
            return true;
        }
        for (x, y) in cells() {
            self.map.set(x, y, Cell::Free);
        }
        false
    }
}

/// Whether every free cell can be reached from every other by steps
/// between side-adjacent free cells (stricter than the robot's moves).
pub(super) fn connected(map: &Grid) -> bool {
    let free: Vec<usize> = (0..map.len())
        .filter(|&i| map.cell(i) == Cell::Free)
        .collect();
    let Some(&first) = free.first() else {
        return true;
    };
    let w = map.width();
    let mut seen = vec![false; map.len()];
    let mut stack = vec![first];
    seen[first] = true;
    let mut count = 0;
    while let Some(i) = stack.pop() {
        count += 1;
        let (x, y) = (i % w, i / w);
        let next = [
            (x.wrapping_sub(1), y),
            (x + 1, y),
            (x, y.wrapping_sub(1)),
            (x, y + 1),
        ];
        for (nx, ny) in next {
            if map.get(nx, ny) == Some(Cell::Free) {
                let j = ny * w + nx;
                if !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    count == free.len()
}
