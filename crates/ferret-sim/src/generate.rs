//! Random scenarios following the paper's protocol: find a marked gas
//! bottle among up to 5 candidates, with 3 observation locations per
//! candidate chosen at run time (the domain's default), random layouts and
//! occlusions (a partition wall with a door, a wall stub, low furniture).
//!
//! Every generated scenario is valid and solvable with perfect sensors:
//! all objects and sectors are reachable; every object stands in a clear
//! zone (nothing within the viewpoint radius plus a margin, no other
//! object within 2 m), so its observation locations are free and see it;
//! and every object is in sight (within range, no wall between) from the
//! start or from a sector's exploration point.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use ferret_lang::Domain;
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

/// Settings of the random generator.
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratorConfig {
    /// At least this many candidate gas bottles (clamped to 1..=8).
    pub min_candidates: usize,
    /// At most this many candidate gas bottles; the paper used up to 5.
    pub max_candidates: usize,
    /// At most this many distractors (boxes, cups), eliminated by shape.
    pub max_distractors: usize,
    /// Map width in cells (clamped to 16..=80).
    pub width: usize,
    /// Map height in cells (clamped to 12..=80).
    pub height: usize,
    /// Cell size in metres.
    pub cell: f32,
    /// The true sensor model of the generated scenarios.
    pub sensors: TrueSensor,
    /// Engine settings (viewpoint radius, tries).
    pub engine: EngineSettings,
}

impl Default for GeneratorConfig {
    fn default() -> GeneratorConfig {
        GeneratorConfig {
            min_candidates: 2,
            max_candidates: 5,
            max_distractors: 2,
            width: 26,
            height: 18,
            cell: 0.5,
            sensors: TrueSensor::perfect(),
            engine: EngineSettings::default(),
        }
    }
}

impl GeneratorConfig {
    /// The default layout with the `paper-noise` sensors.
    pub fn paper_noise() -> GeneratorConfig {
        GeneratorConfig {
            sensors: TrueSensor::paper_noise(),
            ..GeneratorConfig::default()
        }
    }
}

/// The bundled paper domain, parsed once.
fn paper_domain() -> Option<Arc<Domain>> {
    static DOMAIN: OnceLock<Option<Arc<Domain>>> = OnceLock::new();
    DOMAIN
        .get_or_init(|| Domain::parse(PAPER_DOMAIN).ok().map(Arc::new))
        .clone()
}

/// Distance kept free around every object, beyond the viewpoint radius.
const CLEAR_MARGIN: f32 = 0.25;
/// Minimum distance between objects.
const OBJECT_SPACING: f32 = 2.0;
/// Layout attempts before giving up partitions and furniture.
const ATTEMPTS: u32 = 100;
/// Object placements tried on one map before drawing another.
const PLACEMENTS: u32 = 10;

/// What a generated scenario is drawn to hold, before any layout.
struct Draw {
    candidates: usize,
    distractors: usize,
    partition: bool,
}

/// A random scenario; the same config and seed give the same scenario.
///
/// # Panics
///
/// When `config` is invalid (a probability outside [0, 1], a non-positive
/// viewpoint radius, ...) or no layout fits in the map; the message names
/// the problem. [`try_generate`] returns these as errors instead.
pub fn generate(config: &GeneratorConfig, seed: u64) -> Scenario {
    match try_generate(config, seed) {
        Ok(s) => s,
        Err(e) => panic!(
            "ferret_sim::generate: invalid generator config ({:?}, {:?}): {}",
            e.part, e.kind, e.message
        ),
    }
}

/// A random scenario, or why `config` cannot make one: the sensors or the
/// engine settings are invalid (what [`Scenario::new`] refuses), or no
/// layout fits in the map. The same config and seed give the same result.
pub fn try_generate(config: &GeneratorConfig, seed: u64) -> Result<Scenario, Invalid> {
    crate::validate::check_sensors(&config.sensors)?;
    crate::validate::check_engine(&config.engine)?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // What the protocol draws is drawn once; only positions are retried,
    // so that the realised counts and partition rate are the drawn ones.
    let (lo, hi) = (
        config.min_candidates.clamp(1, 8),
        config.max_candidates.clamp(1, 8),
    );
    let draw = Draw {
        candidates: rng.random_range(lo.min(hi)..=hi),
        distractors: rng.random_range(0..=config.max_distractors.min(4)),
        partition: rng.random_bool(0.8),
    };
    let mut last = None;
    for attempt in 0..ATTEMPTS * 2 {
        // After ATTEMPTS layouts, give up the occluders (not the counts).
        let plain = attempt >= ATTEMPTS;
        match attempt_layout(config, seed, &draw, plain, &mut rng) {
            Some(Ok(s)) => return Ok(s),
            Some(Err(e)) => last = Some(e),
            None => {}
        }
    }
    Err(Invalid {
        part: Part::Whole,
        kind: ScenarioErrorKind::Invalid,
        message: format!(
            "no layout of {} candidates and up to {} distractors fits in {} × {} cells of {} m with clear zones of {} m (seed {seed}){}",
            config.max_candidates,
            config.max_distractors,
            config.width,
            config.height,
            config.cell,
            config.engine.config.viewpoint_radius + CLEAR_MARGIN,
            last.map(|e: Invalid| format!("; last refusal: {}", e.message))
                .unwrap_or_default()
        ),
    })
}

fn attempt_layout(
    config: &GeneratorConfig,
    seed: u64,
    draw: &Draw,
    plain: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Result<Scenario, Invalid>> {
    let domain = paper_domain()?;
    let query = domain.query("marked-gas-bottle")?.clone();
    let (w, h) = (config.width.clamp(16, 80), config.height.clamp(12, 80));
    let cell = if config.cell.is_finite() {
        config.cell.clamp(0.2, 2.0)
    } else {
        0.5
    };
    let mut map = Grid::free(w, h, cell);
    border(&mut map);
    let partition = draw.partition && !plain;
    let sectors_at = if partition {
        partition_wall(&mut map, rng)
    } else {
        vec![map.size() / 2.0]
    };
    if !plain {
        stub_wall(&mut map, rng);
        furniture(&mut map, rng);
    }
    let clear = config.engine.config.viewpoint_radius + CLEAR_MARGIN;
    // The cells that may hold the start and an object: precomputed once
    // per map, then sampled (no rejection sampling over the whole map).
    let start_cells = clear_cells(&map, 1.0);
    let object_cells = clear_cells(&map, clear);
    let sectors = sectors(&map, &sectors_at);
    let (candidates, distractors) = (draw.candidates, draw.distractors);
    let placed = (0..PLACEMENTS).find_map(|_| {
        let start = *pick(&start_cells, rng, &[], 0.0)?;
        let mut taken = vec![start];
        for _ in 0..candidates + distractors {
            let at = *pick(&object_cells, rng, &taken, OBJECT_SPACING)?;
            taken.push(at);
        }
        let seen = |o: &Vec2| {
            std::iter::once(start)
                .chain(sectors.iter().map(|s| s.at))
                .any(|p| p.distance(*o) <= config.sensors.camera.range && map.line_of_sight(p, *o))
        };
        taken[1..].iter().all(seen).then_some(taken)
    })?;
    let start = placed[0];
    let objects: Vec<ObjectSpec> = placed[1..]
        .iter()
        .enumerate()
        .map(|(i, &at)| object(i, candidates, at, rng))
        .collect();
    let mut objects = objects;
    let marked = rng.random_range(0..candidates);
    objects[marked].mark = Some(rng.random_range(0.0..std::f32::consts::TAU));
    let parts = ScenarioParts {
        name: format!("generated-{seed}"),
        description: format!(
            "Generated (seed {seed}): find the marked gas-bottle among {candidates} candidates and {distractors} distractors."
        ),
        domain,
        query,
        map,
        sectors,
        objects,
        robot: RobotSpec {
            start,
            heading: rng.random_range(0.0..std::f32::consts::TAU),
            speed: crate::file::DEFAULT_SPEED,
        },
        sensors: config.sensors.clone(),
        sensing: BTreeMap::new(),
        engine: config.engine.clone(),
    };
    Some(Scenario::new(parts))
}

fn border(map: &mut Grid) {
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
fn clear_cells(map: &Grid, clear: f32) -> Vec<Vec2> {
    (0..map.len())
        .filter(|&i| map.cell(i) == Cell::Free)
        .map(|i| map.centre(i))
        .filter(|&p| clear_around(map, p, clear))
        .collect()
}

/// A uniformly drawn point of `cells` at least `spacing` from every point
/// of `taken`, if there is one.
fn pick<'a>(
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

fn object(i: usize, candidates: usize, at: Vec2, rng: &mut ChaCha8Rng) -> ObjectSpec {
    let (id, class) = if i < candidates {
        (format!("gb-{}", i + 1), "gas-bottle")
    } else if rng.random_bool(0.5) {
        (format!("box-{}", i + 1 - candidates), "box")
    } else {
        (format!("cup-{}", i + 1 - candidates), "cup")
    };
    let colour = ["blue", "red", "green", "grey"][rng.random_range(0..4)];
    let mut properties = BTreeMap::new();
    properties.insert("shape".to_owned(), class.to_owned());
    properties.insert("colour".to_owned(), colour.to_owned());
    ObjectSpec {
        id,
        class: class.to_owned(),
        at,
        radius: if class == "cup" { 0.05 } else { 0.15 },
        properties,
        mark: None,
    }
}

/// The sectors: the nearest free cell centre to each room centre.
fn sectors(map: &Grid, points: &[Vec2]) -> Vec<SectorSpec> {
    let names = ["room-a", "room-b"];
    points
        .iter()
        .enumerate()
        .filter_map(|(k, p)| {
            let best = (0..map.len())
                .filter(|&i| map.cell(i) == Cell::Free)
                .min_by(|&a, &b| {
                    map.centre(a)
                        .distance_squared(*p)
                        .total_cmp(&map.centre(b).distance_squared(*p))
                })?;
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
