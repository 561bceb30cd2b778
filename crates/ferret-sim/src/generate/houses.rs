//! Procedural homes (`houses`, `houses-noise`): 2–6 rooms joined by
//! doors, sometimes along a corridor, each room a sector (its rectangle as
//! the sector's area, its point a free cell near its centre), with tall
//! furniture and shelves that block sight and low furniture that does
//! not. Each seed draws the series (half and half): series 1 (a marked gas
//! bottle, as [`super::generate`]) or series 2 (a cup or garbage can that
//! smells of ethanol, as [`super::generate2`]); the scenario's name says
//! which, e.g. `houses-s2-1234`.
//!
//! Objects stand anywhere on the rooms' floor, 60 % of them drawn among
//! the spots hidden from their room's point (behind a shelf, round
//! a corner), so that a look-around from the point misses them. Each one
//! stands in a clear zone (the viewpoint radius plus a margin, free), so
//! it is seen from the free cells around it in its room, its observation
//! locations are free, and the nose can reach it; [`Scenario::new`] checks
//! that every object and sector is reachable from the start.

use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::common::{self, CLEAR_MARGIN, Drawn, OBJECT_SPACING};
use super::plan::{Plan, Room, plan};
use super::series1::series1_objects;
use super::series2::Series2Draw;
use crate::error::Invalid;
use crate::map::{Cell, Grid};
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::{Area, SectorSpec};

/// The side of a cell of a generated home, metres.
pub const HOUSE_CELL: f32 = 0.5;
/// The share of objects drawn among the spots hidden from their room's
/// sector point (when there are such spots free).
pub const HIDDEN_SHARE: f64 = 0.6;

/// Settings of the home generator.
#[derive(Clone, Debug, PartialEq)]
pub struct HouseConfig {
    /// At least this many rooms, a corridor counting as one (clamped to 2..=6).
    pub min_rooms: usize,
    /// At most this many rooms (clamped to 2..=6).
    pub max_rooms: usize,
    /// The widest a home may be, in cells of [`HOUSE_CELL`] (clamped to
    /// 24..=80; 40 cells are 20 m).
    pub max_width: usize,
    /// The deepest a home may be, in cells (clamped to 18..=60).
    pub max_height: usize,
    /// At least this many candidates (clamped to 1..=8).
    pub min_candidates: usize,
    /// At most this many candidates.
    pub max_candidates: usize,
    /// At most this many distractors.
    pub max_distractors: usize,
    /// The true sensor model of the generated scenarios.
    pub sensors: TrueSensor,
    /// Engine settings.
    pub engine: EngineSettings,
}

impl Default for HouseConfig {
    /// Up to 40 × 30 cells of 0.5 m, 2–6 rooms, 2–5 candidates and up to
    /// 2 distractors, perfect sensors: one episode stays well under 1 ms.
    fn default() -> HouseConfig {
        HouseConfig {
            min_rooms: 2,
            max_rooms: 6,
            max_width: 40,
            max_height: 30,
            min_candidates: 2,
            max_candidates: 5,
            max_distractors: 2,
            sensors: TrueSensor::perfect(),
            engine: EngineSettings::default(),
        }
    }
}

impl HouseConfig {
    /// The default homes with the `paper-noise` sensors.
    pub fn paper_noise() -> HouseConfig {
        HouseConfig {
            sensors: TrueSensor::paper_noise(),
            ..HouseConfig::default()
        }
    }
}

/// What one home holds, drawn before any layout.
struct Draw {
    rooms: usize,
    candidates: usize,
    distractors: usize,
    /// Series 2's objects; `None`: series 1.
    series2: Option<Series2Draw>,
}

/// A random home; the same config and seed give the same scenario.
///
/// # Panics
///
/// As [`super::generate`]: on an invalid config or when no layout fits;
/// [`try_generate_house`] returns these as errors.
pub fn generate_house(config: &HouseConfig, seed: u64) -> Scenario {
    common::unwrap_generated(try_generate_house(config, seed))
}

/// A random home, or why `config` cannot make one (invalid sensors or
/// engine settings, or no layout fits). The series, the number of rooms
/// and the objects are drawn once; layouts are drawn until one fits,
/// without furniture after 100 tries.
pub fn try_generate_house(config: &HouseConfig, seed: u64) -> Result<Scenario, Invalid> {
    let mut rng = common::start(&config.sensors, &config.engine, seed)?;
    let series2 = rng.random_bool(0.5);
    let (lo, hi) = (config.min_rooms.clamp(2, 6), config.max_rooms.clamp(2, 6));
    let rooms = rng.random_range(lo.min(hi)..=hi);
    let (candidates, distractors) = common::draw_counts(
        (config.min_candidates, config.max_candidates),
        config.max_distractors,
        &mut rng,
    );
    let draw = Draw {
        rooms,
        candidates,
        distractors,
        series2: series2.then(|| Series2Draw::new(candidates, distractors, &mut rng)),
    };
    let (w, h) = size(config);
    let misfit = || {
        format!(
            "no home of {rooms} rooms with {candidates} candidates and {distractors} distractors fits in {w} × {h} cells of {HOUSE_CELL} m with clear zones of {} m (seed {seed})",
            clear(config)
        )
    };
    common::retry(misfit, |plain| {
        attempt_layout(config, seed, &draw, plain, &mut rng)
    })
}

/// The largest home of `config`, in cells, as clamped.
fn size(config: &HouseConfig) -> (usize, usize) {
    (
        config.max_width.clamp(24, 80),
        config.max_height.clamp(18, 60),
    )
}

fn clear(config: &HouseConfig) -> f32 {
    config.engine.config.viewpoint_radius + CLEAR_MARGIN
}

fn attempt_layout(
    config: &HouseConfig,
    seed: u64,
    draw: &Draw,
    plain: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Result<Scenario, Invalid>> {
    let query = common::paper_query(match draw.series2 {
        Some(_) => "ethanol-container",
        None => "marked-gas-bottle",
    })?;
    let Plan { map, rooms, .. } = plan(draw.rooms, size(config), HOUSE_CELL, plain, rng)?;
    let sectors: Vec<SectorSpec> = rooms
        .iter()
        .map(|r| sector(&map, r))
        .collect::<Option<_>>()?;
    let range = config.sensors.camera.range;
    let spots = spots(&map, &rooms, &sectors, clear(config), range);
    let start_cells = common::clear_cells(&map, 1.0);
    let start = *common::pick(&start_cells, rng, &[], 0.0)?;
    let hidden: Vec<Vec2> = spots.iter().filter(|s| s.1).map(|s| s.0).collect();
    let all: Vec<Vec2> = spots.iter().map(|s| s.0).collect();
    let mut taken = vec![start];
    for _ in 0..draw.candidates + draw.distractors {
        let hide = rng.random_bool(HIDDEN_SHARE);
        let at = match hide.then(|| common::pick(&hidden, rng, &taken, OBJECT_SPACING)) {
            Some(Some(&at)) => at,
            _ => *common::pick(&all, rng, &taken, OBJECT_SPACING)?,
        };
        taken.push(at);
    }
    let at = &taken[1..];
    let (objects, series, what) = match &draw.series2 {
        Some(d) => (
            d.place(at, rng),
            2,
            "the cup or garbage can that smells of ethanol",
        ),
        None => (
            series1_objects(at, draw.candidates, rng),
            1,
            "the marked gas-bottle",
        ),
    };
    let names: Vec<&str> = rooms.iter().map(|r| r.name.as_str()).collect();
    let drawn = Drawn {
        name: format!("houses-s{series}-{seed}"),
        description: format!(
            "Generated home (seed {seed}, series {series}): {} rooms ({}); find {what} among {} candidates and {} distractors.",
            rooms.len(),
            names.join(", "),
            draw.candidates,
            draw.distractors
        ),
        query,
        map,
        sectors,
        objects,
        relations: Vec::new(),
        start,
    };
    Some(common::finish(drawn, &config.sensors, &config.engine, rng))
}

/// A room's sector: its rectangle as the area, its point the free cell of
/// the room nearest its centre (ties: the lower index).
fn sector(map: &Grid, room: &Room) -> Option<SectorSpec> {
    let r = room.rect;
    let c = map.cell_size();
    let min = Vec2::new(r.x0 as f32, r.y0 as f32) * c;
    let max = Vec2::new((r.x1 + 1) as f32, (r.y1 + 1) as f32) * c;
    let centre = (min + max) / 2.0;
    let at = (0..map.len())
        .filter(|&i| map.cell(i) == Cell::Free && r.contains(i % map.width(), i / map.width()))
        .map(|i| map.centre(i))
        .min_by(|a, b| {
            a.distance_squared(centre)
                .total_cmp(&b.distance_squared(centre))
        })?;
    Some(SectorSpec {
        name: room.name.clone(),
        at,
        area: vec![Area { min, max }],
    })
}

/// The cells that may hold an object: free, clear within `clear` metres,
/// inside a room and at least 1 m from every sector point; each with
/// whether it is hidden from its room's point (out of the camera's
/// `range` or behind a wall or tall furniture).
fn spots(
    map: &Grid,
    rooms: &[Room],
    sectors: &[SectorSpec],
    clear: f32,
    range: f32,
) -> Vec<(Vec2, bool)> {
    let c = map.cell_size();
    common::clear_cells(map, clear)
        .into_iter()
        .filter(|p| sectors.iter().all(|s| s.at.distance(*p) >= 1.0))
        .filter_map(|p| {
            let (x, y) = ((p.x / c) as usize, (p.y / c) as usize);
            let k = rooms.iter().position(|r| r.rect.contains(x, y))?;
            let point = sectors[k].at;
            let seen = point.distance(p) <= range && map.line_of_sight(point, p);
            Some((p, !seen))
        })
        .collect()
}
