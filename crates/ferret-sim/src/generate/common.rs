//! What the generators share: the bundled domain, the checks before
//! drawing, retried layouts and their error, clear zones around objects,
//! seeded picks among precomputed cells, the drawn counts and objects,
//! and the assembly of the validated scenario.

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
use crate::spec::{ObjectSpec, RelationSpec, RobotSpec, ScenarioParts, SectorSpec};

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
    pub relations: Vec<RelationSpec>,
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
        relations: drawn.relations,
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
