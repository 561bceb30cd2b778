//! The occupancy grid: cells, line of sight, and A* navigation.
//!
//! Coordinates are metres in the map frame: the origin is the bottom-left
//! corner of the map, x grows to the right (columns), y grows upwards; the
//! first row of the ASCII art is the top of the map.

use std::collections::HashMap;
use std::sync::Arc;

use glam::Vec2;

/// What a grid cell holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Cell {
    /// Free floor (`.` or a space in the art).
    Free,
    /// A wall or tall obstacle (`#`): blocks motion and sight.
    Wall,
    /// Low furniture (`x`, e.g. a table): blocks motion, not sight.
    Furniture,
}

impl Cell {
    /// The cell a map character stands for.
    pub fn from_char(c: char) -> Option<Cell> {
        match c {
            '.' | ' ' => Some(Cell::Free),
            '#' => Some(Cell::Wall),
            'x' => Some(Cell::Furniture),
            _ => None,
        }
    }

    /// The map character of the cell.
    pub fn to_char(self) -> char {
        match self {
            Cell::Free => '.',
            Cell::Wall => '#',
            Cell::Furniture => 'x',
        }
    }
}

/// An occupancy grid of square cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    width: usize,
    height: usize,
    cell: f32,
    /// Row-major from the bottom row (y = 0) upwards.
    cells: Vec<Cell>,
}

/// Why map art was refused: the 0-based art row and the reason.
#[derive(Clone, Debug, PartialEq)]
pub struct MapError {
    /// 0-based row of the art (top row first).
    pub row: usize,
    /// What is wrong.
    pub message: String,
}

impl Grid {
    /// Parses ASCII art (first line = top row). Leading and trailing blank
    /// lines are ignored; every row must have the same width.
    pub fn parse(art: &str, cell: f32) -> Result<Grid, MapError> {
        let rows: Vec<&str> = art.lines().collect();
        let first = rows.iter().position(|r| !r.trim().is_empty());
        let last = rows.iter().rposition(|r| !r.trim().is_empty());
        let (Some(first), Some(last)) = (first, last) else {
            return Err(MapError {
                row: 0,
                message: "the map is empty".into(),
            });
        };
        let rows = &rows[first..=last];
        let width = rows[0].trim_end().chars().count();
        if width.saturating_mul(rows.len()) > MAX_MAP_CELLS {
            return Err(MapError {
                row: first,
                message: format!(
                    "the map has {width} × {} cells, more than the limit MAX_MAP_CELLS = {MAX_MAP_CELLS}",
                    rows.len()
                ),
            });
        }
        let mut top_down = Vec::with_capacity(width * rows.len());
        for (r, row) in rows.iter().enumerate() {
            let row = row.trim_end();
            let w = row.chars().count();
            if w != width {
                return Err(MapError {
                    row: first + r,
                    message: format!(
                        "map row {} is {w} cells wide, the first row is {width}",
                        r + 1
                    ),
                });
            }
            for (c, ch) in row.chars().enumerate() {
                let Some(cell) = Cell::from_char(ch) else {
                    return Err(MapError {
                        row: first + r,
                        message: format!(
                            "unknown map character `{ch}` in row {}, column {} (use `.` free, `#` wall, `x` furniture)",
                            r + 1,
                            c + 1
                        ),
                    });
                };
                top_down.push(cell);
            }
        }
        Ok(Grid::from_rows_top_down(width, rows.len(), cell, top_down))
    }

    fn from_rows_top_down(width: usize, height: usize, cell: f32, top_down: Vec<Cell>) -> Grid {
        let mut cells = Vec::with_capacity(top_down.len());
        for r in (0..height).rev() {
            cells.extend_from_slice(&top_down[r * width..(r + 1) * width]);
        }
        Grid {
            width,
            height,
            cell,
            cells,
        }
    }

    /// A grid of `width` × `height` free cells.
    pub fn free(width: usize, height: usize, cell: f32) -> Grid {
        Grid {
            width,
            height,
            cell,
            cells: vec![Cell::Free; width * height],
        }
    }

    /// Width in cells.
    pub fn width(&self) -> usize {
        self.width
    }

    /// Height in cells.
    pub fn height(&self) -> usize {
        self.height
    }

    /// The side of a cell in metres.
    pub fn cell_size(&self) -> f32 {
        self.cell
    }

    /// The map's size in metres.
    pub fn size(&self) -> Vec2 {
        Vec2::new(self.width as f32, self.height as f32) * self.cell
    }

    /// Number of cells.
    pub fn len(&self) -> usize {
        self.cells.len()
    }

    /// Whether the grid has no cell.
    pub fn is_empty(&self) -> bool {
        self.cells.is_empty()
    }

    /// The cell at column `x`, row `y` (from the bottom).
    pub fn get(&self, x: usize, y: usize) -> Option<Cell> {
        (x < self.width && y < self.height).then(|| self.cells[y * self.width + x])
    }

    /// Sets the cell at column `x`, row `y` (from the bottom); ignored off the map.
    pub fn set(&mut self, x: usize, y: usize, cell: Cell) {
        if x < self.width && y < self.height {
            self.cells[y * self.width + x] = cell;
        }
    }

    /// The cell with index `i` (row-major from the bottom).
    pub fn cell(&self, i: usize) -> Cell {
        self.cells[i]
    }

    /// Index of the cell containing `p`, if on the map.
    pub fn index_of(&self, p: Vec2) -> Option<usize> {
        if !p.is_finite() || p.x < 0.0 || p.y < 0.0 {
            return None;
        }
        let (x, y) = ((p.x / self.cell) as usize, (p.y / self.cell) as usize);
        // Lazily: far off the map, y · width overflows (found by fuzzing).
        (x < self.width && y < self.height).then(|| y * self.width + x)
    }

    /// The centre of cell `i`.
    pub fn centre(&self, i: usize) -> Vec2 {
        let (x, y) = (i % self.width, i / self.width);
        (Vec2::new(x as f32, y as f32) + 0.5) * self.cell
    }

    /// Whether nothing but walls stands between `a` and `b` (the cells
    /// crossed by the segment are walked exactly; furniture does not block).
    /// A segment passing exactly through a cell corner is blocked when
    /// either cell beside the corner is a wall (it touches the wall), so
    /// two walls meeting at a corner are closed. Symmetric:
    /// `line_of_sight(a, b) == line_of_sight(b, a)` (the walk always goes
    /// from the lesser point to the greater).
    pub fn line_of_sight(&self, a: Vec2, b: Vec2) -> bool {
        let (Some(_), Some(_)) = (self.index_of(a), self.index_of(b)) else {
            return false;
        };
        let (a, b) = if (a.x, a.y) <= (b.x, b.y) {
            (a, b)
        } else {
            (b, a)
        };
        walk_cells(a / self.cell, b / self.cell, |x, y| {
            x >= 0
                && y >= 0
                && self
                    .get(x as usize, y as usize)
                    .is_some_and(|c| c != Cell::Wall)
        })
    }
}

/// Visits the cells that the segment from `a` to `b` (in cell units)
/// crosses, in order, until `visit` returns false; returns whether it never
/// did. Where the segment passes exactly through a cell corner, both cells
/// beside the corner are visited (x side first), then the diagonal one.
pub(crate) fn walk_cells(pa: Vec2, pb: Vec2, mut visit: impl FnMut(i64, i64) -> bool) -> bool {
    let (mut x, mut y) = (pa.x.floor() as i64, pa.y.floor() as i64);
    let (tx, ty) = (pb.x.floor() as i64, pb.y.floor() as i64);
    let d = pb - pa;
    let (sx, sy) = (d.x.signum() as i64, d.y.signum() as i64);
    let next = |p: f32, s: i64, c: i64| {
        if s > 0 {
            (c + 1) as f32 - p
        } else {
            p - c as f32
        }
    };
    let (dx, dy) = (d.x.abs().max(1e-9), d.y.abs().max(1e-9));
    let mut t_max_x = if d.x == 0.0 {
        f32::INFINITY
    } else {
        next(pa.x, sx, x) / dx
    };
    let mut t_max_y = if d.y == 0.0 {
        f32::INFINITY
    } else {
        next(pa.y, sy, y) / dy
    };
    let (t_dx, t_dy) = (1.0 / dx, 1.0 / dy);
    let steps = (tx - x).abs() + (ty - y).abs();
    for _ in 0..=steps {
        if !visit(x, y) {
            return false;
        }
        if x == tx && y == ty {
            return true;
        }
        if t_max_x == t_max_y {
            // Exactly through a corner: both cells beside it.
            if !visit(x + sx, y) || !visit(x, y + sy) {
                return false;
            }
            t_max_x += t_dx;
            t_max_y += t_dy;
            x += sx;
            y += sy;
        } else if t_max_x < t_max_y {
            t_max_x += t_dx;
            x += sx;
        } else {
            t_max_y += t_dy;
            y += sy;
        }
    }
    true
}

/// Navigation data of a scenario: which cells the robot may enter and
/// which it can reach from its start. It holds no cache: paths are cached
/// per episode ([`PathCache`], owned by the `World`), so that nothing one
/// episode, clone or thread computed can change another's answers, and
/// threads never contend for a lock.
#[derive(Clone, Debug)]
pub(crate) struct Nav {
    pub width: usize,
    pub cell: f32,
    /// Per cell: the robot may not enter it (wall, furniture, an object).
    pub blocked: Vec<bool>,
    /// Per cell: reachable from the start cell.
    pub reachable: Vec<bool>,
}

/// The cost of a straight step, in thousandths of a cell; path lengths in
/// metres are measured on the cells' centres.
pub(crate) const STRAIGHT: u64 = 1000;
/// The cost of a diagonal step: 1000 × √2, rounded down (an admissible
/// heuristic with the same figures).
pub(crate) const DIAGONAL: u64 = 1414;

/// The smallest cell size a map may have, metres.
pub const MIN_CELL: f32 = 0.01;
/// The most cells a map may have: the simulator keeps per-cell tables (a
/// line-of-sight cache per cell and object, navigation per cell), so a map
/// bounds an episode's memory.
pub const MAX_MAP_CELLS: usize = 250_000;
/// The largest cell size a map may have, metres.
pub const MAX_CELL: f32 = 100.0;

/// Why `cell` metres is no cell size, or `None` when it is one: the one
/// statement of the range, for files and for scenarios built in code.
pub(crate) fn cell_problem(cell: f32) -> Option<String> {
    (!(MIN_CELL..=MAX_CELL).contains(&cell))
        .then(|| format!("cell size {cell} m is outside {MIN_CELL}..={MAX_CELL} m"))
}

/// One episode's A* paths by (from, to). A cached path is the one A* would
/// compute again: the cache saves time, never changes a result.
pub(crate) type PathCache = HashMap<(u32, u32), Arc<[u32]>>;

impl Nav {
    /// Navigation over `grid` with `obstacles` (cells objects stand on) blocked,
    /// reachability computed from `start`.
    pub fn new(grid: &Grid, obstacles: &[usize], start: Option<usize>) -> Nav {
        let mut blocked: Vec<bool> = grid.cells.iter().map(|c| *c != Cell::Free).collect();
        for &o in obstacles {
            if let Some(b) = blocked.get_mut(o) {
                *b = true;
            }
        }
        let mut nav = Nav {
            width: grid.width,
            cell: grid.cell,
            reachable: vec![false; blocked.len()],
            blocked,
        };
        if let Some(s) = start {
            nav.flood(s);
        }
        nav
    }

    fn flood(&mut self, start: usize) {
        let mut stack = vec![start as u32];
        self.reachable[start] = true;
        while let Some(c) = stack.pop() {
            for (n, _) in self.neighbours(c) {
                if !self.reachable[n as usize] {
                    self.reachable[n as usize] = true;
                    stack.push(n);
                }
            }
        }
    }

    /// 8-connected free neighbours of `c` with step costs in thousandths
    /// of a cell ([`STRAIGHT`], [`DIAGONAL`]: independent of the cell size,
    /// so nothing overflows or rounds to 0); a diagonal step needs both
    /// orthogonal cells free (no corner cutting).
    pub(crate) fn neighbours(
        &self,
        c: u32,
    ) -> std::iter::Take<std::array::IntoIter<(u32, u64), 8>> {
        let mut out = [(0u32, 0u64); 8];
        let mut n = 0;
        let w = self.width as i64;
        let h = (self.blocked.len() / self.width) as i64;
        let (x, y) = (c as i64 % w, c as i64 / w);
        let free = |x: i64, y: i64| {
            x >= 0 && y >= 0 && x < w && y < h && !self.blocked[(y * w + x) as usize]
        };
        let (ortho, diag) = (STRAIGHT, DIAGONAL);
        for (dx, dy) in [
            (1, 0),
            (-1, 0),
            (0, 1),
            (0, -1),
            (1, 1),
            (1, -1),
            (-1, 1),
            (-1, -1),
        ] {
            let (nx, ny) = (x + dx, y + dy);
            if !free(nx, ny) {
                continue;
            }
            if dx != 0 && dy != 0 && !(free(x + dx, y) && free(x, y + dy)) {
                continue;
            }
            out[n] = (
                (ny * w + nx) as u32,
                if dx != 0 && dy != 0 { diag } else { ortho },
            );
            n += 1;
        }
        out.into_iter().take(n)
    }

    fn centre(&self, i: u32) -> Vec2 {
        let w = self.width as u32;
        (Vec2::new((i % w) as f32, (i / w) as f32) + 0.5) * self.cell
    }

    /// The reachable cell nearest to `p` (`p`'s own cell when reachable);
    /// ties go to the lower index. A pure function of `p`: nothing is
    /// cached, since two points in one blocked cell may have different
    /// nearest reachable cells.
    pub fn nearest_reachable(&self, p: Vec2, p_cell: Option<usize>) -> Option<u32> {
        if let Some(c) = p_cell
            && self.reachable[c]
        {
            return Some(c as u32);
        }
        (0..self.reachable.len() as u32)
            .filter(|&i| self.reachable[i as usize])
            .min_by(|&a, &b| {
                let (da, db) = (
                    self.centre(a).distance_squared(p),
                    self.centre(b).distance_squared(p),
                );
                da.total_cmp(&db).then(a.cmp(&b))
            })
    }

    /// The reachable cell nearest to `p` other than `p`'s own cell, for
    /// approaching an object standing there.
    pub fn nearest_beside(&self, p: Vec2, p_cell: Option<usize>) -> Option<u32> {
        (0..self.reachable.len() as u32)
            .filter(|&i| self.reachable[i as usize] && Some(i as usize) != p_cell)
            .min_by(|&a, &b| {
                let (da, db) = (
                    self.centre(a).distance_squared(p),
                    self.centre(b).distance_squared(p),
                );
                da.total_cmp(&db).then(a.cmp(&b))
            })
    }

    /// Where `approach` takes the robot to bring a sensor within `within`
    /// metres of the point `at` (an object's centre, standing on its own
    /// cell): the reachable cell beside it nearest to it
    /// ([`Nav::nearest_beside`]) when its centre is close enough (`None`:
    /// stay on the centre); otherwise the first reachable cell next to it
    /// (nearest first) from whose centre the robot can drive straight
    /// towards `at` to the point `stop` metres from it, crossing only free
    /// cells or `at`'s own cell (and touching nothing else at a corner).
    /// `None` when no cell will do.
    pub fn approach(
        &self,
        at: Vec2,
        at_cell: Option<usize>,
        within: f32,
        stop: f32,
    ) -> Option<(u32, Option<Vec2>)> {
        let nearest = self.nearest_beside(at, at_cell)?;
        if self.centre(nearest).distance(at) <= within {
            return Some((nearest, None));
        }
        let w = self.width as i64;
        let h = (self.blocked.len() / self.width) as i64;
        let own = at_cell.map(|c| c as i64);
        let open = |x: i64, y: i64| {
            x >= 0
                && y >= 0
                && x < w
                && y < h
                && (!self.blocked[(y * w + x) as usize] || Some(y * w + x) == own)
        };
        let mut next_to: Vec<u32> = Vec::new();
        if let Some(c) = own {
            let (x, y) = (c % w, c / w);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let (nx, ny) = (x + dx, y + dy);
                    if (dx, dy) != (0, 0)
                        && nx >= 0
                        && ny >= 0
                        && nx < w
                        && ny < h
                        && self.reachable[(ny * w + nx) as usize]
                    {
                        next_to.push((ny * w + nx) as u32);
                    }
                }
            }
        }
        next_to.sort_by(|&a, &b| {
            let (da, db) = (
                self.centre(a).distance_squared(at),
                self.centre(b).distance_squared(at),
            );
            da.total_cmp(&db).then(a.cmp(&b))
        });
        next_to.dedup();
        std::iter::once(nearest)
            .chain(next_to.into_iter().filter(|&c| c != nearest))
            .find_map(|c| {
                let from = self.centre(c);
                let p = at + (from - at).normalize_or_zero() * stop;
                let inside = p.distance(at) <= within;
                let clear = walk_cells(from / self.cell, p / self.cell, &open);
                (inside && clear).then_some((c, Some(p)))
            })
    }

    /// The reachable cell other than `at`'s own whose centre is within
    /// `within` of `at`, nearest to it (ties to the lower index), and farther
    /// than `radius` from every point of `avoid`; `None` when `avoid` is
    /// empty or no cell qualifies.
    pub fn cell_within_avoiding(
        &self,
        at: Vec2,
        at_cell: Option<usize>,
        within: f32,
        avoid: &[Vec2],
        radius: f32,
    ) -> Option<u32> {
        if avoid.is_empty() || !within.is_finite() {
            return None;
        }
        let w = self.width as i64;
        let h = (self.blocked.len() / self.width) as i64;
        let span = (within / self.cell).ceil() as i64 + 1;
        let (cx, cy) = ((at.x / self.cell) as i64, (at.y / self.cell) as i64);
        let mut best: Option<(f32, u32)> = None;
        for y in (cy - span).max(0)..=(cy + span).min(h - 1) {
            for x in (cx - span).max(0)..=(cx + span).min(w - 1) {
                let c = (y * w + x) as u32;
                if !self.reachable[c as usize] || Some(c as usize) == at_cell {
                    continue;
                }
                let d = self.centre(c).distance(at);
                let fresh = avoid.iter().all(|a| a.distance(self.centre(c)) > radius);
                if d <= within && fresh && best.is_none_or(|(bd, bc)| (d, c) < (bd, bc)) {
                    best = Some((d, c));
                }
            }
        }
        best.map(|(_, c)| c)
    }

    /// The cells of a shortest path from `from` to `to` (both included), or
    /// `None` when `to` cannot be reached. Cached in `cache` per (from, to).
    pub fn path(&self, from: u32, to: u32, cache: &mut PathCache) -> Option<Arc<[u32]>> {
        if let Some(p) = cache.get(&(from, to)) {
            return Some(p.clone());
        }
        let w = self.width as u32;
        let (gx, gy) = (to % w, to / w);
        let heuristic = move |&c: &u32| {
            let (dx, dy) = ((c % w).abs_diff(gx), (c / w).abs_diff(gy));
            let (lo, hi) = (u64::from(dx.min(dy)), u64::from(dx.max(dy)));
            lo * DIAGONAL + (hi - lo) * STRAIGHT
        };
        let (cells, _) = pathfinding::directed::astar::astar(
            &from,
            |&c| self.neighbours(c),
            heuristic,
            |&c| c == to,
        )?;
        let cells: Arc<[u32]> = cells.into();
        cache.insert((from, to), cells.clone());
        Some(cells)
    }
}

#[cfg(test)]
mod tests;
