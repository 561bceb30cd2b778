//! What the generators share: the bundled domain, the open layout of the
//! paper's rooms (a border, a partition wall with a door, a wall stub, low
//! furniture) used by both series, clear zones around objects, and
//! seeded picks among precomputed cells.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use ferret_lang::Domain;
use ferret_lang::model::Query;
use glam::Vec2;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::domain_file::PAPER_DOMAIN;
use crate::error::{Invalid, Part, ScenarioErrorKind};
use crate::map::{Cell, Grid};
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::{ObjectSpec, RobotSpec, ScenarioParts, SectorSpec};

/// The bundled paper domain, parsed once.
fn paper_domain() -> Option<Arc<Domain>> {
    static DOMAIN: OnceLock<Option<Arc<Domain>>> = OnceLock::new();
    DOMAIN
        .get_or_init(|| Domain::parse(PAPER_DOMAIN).ok().map(Arc::new))
        .clone()
}

/// The paper domain and its query `name`.
pub(super) fn paper_query(name: &str) -> Option<(Arc<Domain>, Query)> {
    let domain = paper_domain()?;
    let query = domain.query(name)?.clone();
    Some((domain, query))
}

/// The seeded RNG of a generator, after the sensors and engine settings
/// are checked (what [`crate::Scenario::new`] would refuse, refused first).
pub(super) fn start(
    sensors: &TrueSensor,
    engine: &EngineSettings,
    seed: u64,
) -> Result<ChaCha8Rng, Invalid> {
    crate::validate::check_sensors(sensors)?;
    crate::validate::check_engine(engine)?;
    Ok(ChaCha8Rng::seed_from_u64(seed))
}

/// The error of a generator that found no layout: `what` says what was
/// asked for, `last` the last refusal of [`crate::Scenario::new`].
fn no_layout(what: String, last: Option<Invalid>) -> Invalid {
    Invalid {
        part: Part::Whole,
        kind: ScenarioErrorKind::Invalid,
        message: format!(
            "{what}{}",
            last.map(|e| format!("; last refusal: {}", e.message))
                .unwrap_or_default()
        ),
    }
}

/// Distance kept free around every object, beyond the viewpoint radius.
pub(super) const CLEAR_MARGIN: f32 = 0.25;
/// Minimum distance between objects.
pub(super) const OBJECT_SPACING: f32 = 2.0;
/// Layout attempts before giving up partitions and furniture.
pub(super) const ATTEMPTS: u32 = 100;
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

/// Walls all around the map.
pub(super) fn border(map: &mut Grid) {
    let (w, h) = (map.width(), map.height());
    for x in 0..w {
        map.set(x, 0, Cell::Wall);
        map.set(x, h - 1, Cell::Wall);
    }
    for y in 0..h {
        map.set(0, y, Cell::Wall);
        map.set(w - 1, y, Cell::Wall);
    }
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

/// The centres of the free cells with only free cells within `clear`
/// metres, in index order.
pub(super) fn clear_cells(map: &Grid, clear: f32) -> Vec<Vec2> {
    (0..map.len())
        .filter(|&i| map.cell(i) == Cell::Free)
        .map(|i| map.centre(i))
        .filter(|&p| clear_around(map, p, clear))
        .collect()
}

/// A uniformly drawn point of `cells` at least `spacing` from every point
/// of `taken`, if there is one.
pub(super) fn pick<'a>(
    cells: &'a [Vec2],
    rng: &mut ChaCha8Rng,
    taken: &[Vec2],
    spacing: f32,
) -> Option<&'a Vec2> {
    let far = |p: &&Vec2| taken.iter().all(|t| t.distance(**p) >= spacing);
    let n = cells.iter().filter(far).count();
    if n == 0 {
        return None;
    }
    cells.iter().filter(far).nth(rng.random_range(0..n))
}

fn clear_around(map: &Grid, p: Vec2, r: f32) -> bool {
    let c = map.cell_size();
    let n = (r / c).ceil() as i64 + 1;
    let (cx, cy) = ((p.x / c) as i64, (p.y / c) as i64);
    (-n..=n).all(|dy| {
        (-n..=n).all(|dx| {
            let (x, y) = (cx + dx, cy + dy);
            if x < 0 || y < 0 {
                return false;
            }
            let q = (Vec2::new(x as f32, y as f32) + 0.5) * c;
            // A cell counts when any part of it is within r of p.
            q.distance(p) > r + c * 0.71 || map.get(x as usize, y as usize) == Some(Cell::Free)
        })
    })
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

/// One of `items`, uniformly.
pub(super) fn one_of<'a, T>(items: &'a [T], rng: &mut ChaCha8Rng) -> &'a T {
    &items[rng.random_range(0..items.len())]
}

/// The colours objects are drawn in.
const COLOURS: &[&str] = &["blue", "red", "green", "grey"];

/// An object of `class` (its `shape` too) at `at`, in a drawn colour,
/// without a mark; the generator adds the other properties.
pub(super) fn object_spec(
    id: String,
    class: &str,
    at: Vec2,
    radius: f32,
    rng: &mut ChaCha8Rng,
) -> ObjectSpec {
    let colour = one_of(COLOURS, rng);
    let mut properties = BTreeMap::new();
    properties.insert("shape".to_owned(), class.to_owned());
    properties.insert("colour".to_owned(), (*colour).to_owned());
    ObjectSpec {
        id,
        class: class.to_owned(),
        at,
        radius,
        properties,
        mark: None,
    }
}

/// Draws layouts until one gives a valid scenario: `attempt(plain)` with
/// occluders for [`ATTEMPTS`] tries, then as many plain ones; `None` from
/// it means the drawn map held no placement. `misfit` says what did not
/// fit, in the error.
pub(super) fn retry(
    misfit: impl FnOnce() -> String,
    mut attempt: impl FnMut(bool) -> Option<Result<Scenario, Invalid>>,
) -> Result<Scenario, Invalid> {
    let mut last = None;
    for k in 0..ATTEMPTS * 2 {
        match attempt(k >= ATTEMPTS) {
            Some(Ok(s)) => return Ok(s),
            Some(Err(e)) => last = Some(e),
            None => {}
        }
    }
    Err(no_layout(misfit(), last))
}

/// A drawn scenario before its heading, sensors and engine settings.
pub(super) struct Drawn {
    pub name: String,
    pub description: String,
    pub query: (Arc<Domain>, Query),
    pub map: Grid,
    pub sectors: Vec<SectorSpec>,
    pub objects: Vec<ObjectSpec>,
    pub start: Vec2,
}

/// The validated scenario of `drawn`, the robot's heading drawn last.
pub(super) fn finish(
    drawn: Drawn,
    sensors: &TrueSensor,
    engine: &EngineSettings,
    rng: &mut ChaCha8Rng,
) -> Result<Scenario, Invalid> {
    let (domain, query) = drawn.query;
    Scenario::new(ScenarioParts {
        name: drawn.name,
        description: drawn.description,
        domain,
        query,
        map: drawn.map,
        sectors: drawn.sectors,
        objects: drawn.objects,
        robot: RobotSpec {
            start: drawn.start,
            heading: rng.random_range(0.0..std::f32::consts::TAU),
            speed: crate::file::DEFAULT_SPEED,
        },
        sensors: sensors.clone(),
        sensing: BTreeMap::new(),
        engine: engine.clone(),
    })
}

/// The numbers of candidates (uniform in `min..=max`, clamped to 1..=8)
/// and distractors (uniform in `0..=max_distractors`, at most 4).
pub(super) fn draw_counts(
    (min, max): (usize, usize),
    max_distractors: usize,
    rng: &mut ChaCha8Rng,
) -> (usize, usize) {
    let (lo, hi) = (min.clamp(1, 8), max.clamp(1, 8));
    (
        rng.random_range(lo.min(hi)..=hi),
        rng.random_range(0..=max_distractors.min(4)),
    )
}

/// The scenario, or a panic naming why the config made none.
pub(super) fn unwrap_generated(r: Result<Scenario, Invalid>) -> Scenario {
    match r {
        Ok(s) => s,
        Err(e) => panic!(
            "ferret_sim::generate: invalid generator config ({:?}, {:?}): {}",
            e.part, e.kind, e.message
        ),
    }
}
