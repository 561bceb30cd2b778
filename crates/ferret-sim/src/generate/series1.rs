//! Series 1 of the paper (`gen`, `gen-noise`): find a marked gas bottle
//! among up to 5 candidates, with 3 observation locations per candidate
//! chosen at run time (the domain's default), random layouts and
//! occlusions (a partition wall with a door, a wall stub, low furniture).
//!
//! Every generated scenario is valid and solvable with perfect sensors:
//! all objects and sectors are reachable; every object stands in a clear
//! zone (nothing within the viewpoint radius plus a margin, no other
//! object within 2 m), so its observation locations are free and see it;
//! and every object is in sight (within range, no wall between) from the
//! start or from a sector's exploration point.

use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::common::{self, CLEAR_MARGIN, Drawn};
use super::open::{self, Layout, Open};
use crate::error::Invalid;
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::ObjectSpec;

/// Settings of the random generators of one open room (series 1, and
/// series 2 with cups and garbage cans as the candidates).
#[derive(Clone, Debug, PartialEq)]
pub struct GeneratorConfig {
    /// At least this many candidates (clamped to 1..=8).
    pub min_candidates: usize,
    /// At most this many candidates; the paper used up to 5.
    pub max_candidates: usize,
    /// At most this many distractors, eliminated by shape.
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

    /// The candidate and distractor counts drawn for one scenario.
    pub(super) fn draw_counts(&self, rng: &mut ChaCha8Rng) -> (usize, usize) {
        common::draw_counts(
            (self.min_candidates, self.max_candidates),
            self.max_distractors,
            rng,
        )
    }

    /// Why no layout fits, for [`common::no_layout`].
    pub(super) fn misfit(&self, seed: u64) -> String {
        format!(
            "no layout of {} candidates and up to {} distractors fits in {} × {} cells of {} m with clear zones of {} m (seed {seed})",
            self.max_candidates,
            self.max_distractors,
            self.width,
            self.height,
            self.cell,
            self.clear()
        )
    }

    /// The open layout of this config holding `objects` objects.
    pub(super) fn open(&self, partition: bool, plain: bool, objects: usize) -> Open {
        Open {
            size: open::open_size(self.width, self.height, self.cell),
            partition,
            plain,
            objects,
            clear: self.clear(),
            range: self.sensors.camera.range,
        }
    }

    /// The radius kept free around every object.
    fn clear(&self) -> f32 {
        self.engine.config.viewpoint_radius + CLEAR_MARGIN
    }
}

/// What a generated scenario is drawn to hold, before any layout.
struct Draw {
    candidates: usize,
    distractors: usize,
    partition: bool,
}

/// A random series-1 scenario; the same config and seed give the same
/// scenario.
///
/// # Panics
///
/// When `config` is invalid (a probability outside [0, 1], a non-positive
/// viewpoint radius, ...) or no layout fits in the map; the message names
/// the problem. [`try_generate`] returns these as errors instead.
pub fn generate(config: &GeneratorConfig, seed: u64) -> Scenario {
    common::unwrap_generated(try_generate(config, seed))
}

/// A random series-1 scenario, or why `config` cannot make one: the
/// sensors or the engine settings are invalid (what [`Scenario::new`]
/// refuses), or no layout fits in the map. The same config and seed give
/// the same result.
pub fn try_generate(config: &GeneratorConfig, seed: u64) -> Result<Scenario, Invalid> {
    let mut rng = common::start(&config.sensors, &config.engine, seed)?;
    // What the protocol draws is drawn once; only positions are retried,
    // so that the realised counts and partition rate are the drawn ones.
    let (candidates, distractors) = config.draw_counts(&mut rng);
    let draw = Draw {
        candidates,
        distractors,
        partition: rng.random_bool(0.8),
    };
    common::retry(
        || config.misfit(seed),
        |plain| attempt_layout(config, seed, &draw, plain, &mut rng),
    )
}

fn attempt_layout(
    config: &GeneratorConfig,
    seed: u64,
    draw: &Draw,
    plain: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Result<Scenario, Invalid>> {
    let query = common::paper_query("marked-gas-bottle")?;
    let open = config.open(draw.partition, plain, draw.candidates + draw.distractors);
    let Layout {
        map,
        sectors,
        start,
        objects,
    } = open::open_layout(&open, |_| true, rng)?;
    let (candidates, distractors) = (draw.candidates, draw.distractors);
    let drawn = Drawn {
        name: format!("generated-{seed}"),
        description: format!(
            "Generated (seed {seed}): find the marked gas-bottle among {candidates} candidates and {distractors} distractors."
        ),
        query,
        objects: series1_objects(&objects, candidates, rng),
        relations: Vec::new(),
        map,
        sectors,
        start,
    };
    Some(common::finish(drawn, &config.sensors, &config.engine, rng))
}

/// The objects of a series-1 scenario at `at`: the first `candidates` gas
/// bottles, one of them (drawn) marked on a drawn side, then boxes and
/// cups.
pub(super) fn series1_objects(
    at: &[Vec2],
    candidates: usize,
    rng: &mut ChaCha8Rng,
) -> Vec<ObjectSpec> {
    let mut objects: Vec<ObjectSpec> = at
        .iter()
        .enumerate()
        .map(|(i, &at)| object(i, candidates, at, rng))
        .collect();
    let marked = rng.random_range(0..candidates);
    objects[marked].mark = Some(rng.random_range(0.0..std::f32::consts::TAU));
    objects
}

fn object(i: usize, candidates: usize, at: Vec2, rng: &mut ChaCha8Rng) -> ObjectSpec {
    let (id, class) = if i < candidates {
        (format!("gb-{}", i + 1), "gas-bottle")
    } else if rng.random_bool(0.5) {
        (format!("box-{}", i + 1 - candidates), "box")
    } else {
        (format!("cup-{}", i + 1 - candidates), "cup")
    };
    let radius = if class == "cup" { 0.05 } else { 0.15 };
    common::object_spec(id, class, at, radius, rng)
}
