//! Series 2 of the paper (`gen2`, `gen2-noise`): find an object shaped
//! like a garbage can or a cup that smells of ethanol (query
//! `ethanol-container`). The candidates, cups and garbage cans, are first
//! acquired by vision: at least one is in view from the start and at least
//! one is hidden at first behind the partition wall (or the wall stub, or
//! an object), so that it is perceived while the robot acts. The ethanol
//! is in exactly one candidate, drawn by the domain's smell prior given
//! the shape (a cup 0.6, a garbage can 0.2, relative weights), so that
//! conditioning the prior on the shape pays; the others smell of garbage
//! or of nothing (even odds, as the domain's prior shares what is left).
//! Distractors (boxes, gas bottles) are eliminated by shape.
//!
//! Every scenario is valid and solvable with perfect sensors, as in series
//! 1: every object reachable and approachable for the nose (clear zones),
//! and in sight from the start or from a sector's point.

use std::collections::BTreeMap;

use glam::Vec2;
use rand::RngExt;
use rand::rngs::ChaCha8Rng;

use super::common::{self, Drawn, one_of};
use super::open::{self, Layout, Offer};
use super::series1::GeneratorConfig;
use crate::error::Invalid;
use crate::scenario::Scenario;
use crate::spec::ObjectSpec;

/// The weight of a cup holding the ethanol, against a garbage can's: the
/// paper domain's `prior smell(?x) = ethanol given shape(?x)`.
pub const CUP_WEIGHT: f64 = 0.6;
/// The weight of a garbage can holding the ethanol.
pub const GARBAGE_CAN_WEIGHT: f64 = 0.2;

/// What a series-2 scenario holds, drawn before its layout so that
/// retried layouts keep the drawn shapes and target.
pub(super) struct Series2Draw {
    /// The candidates' shapes: `cup` or `garbage-can`.
    shapes: Vec<&'static str>,
    /// The candidate holding the ethanol.
    target: usize,
    /// The other candidates' smells (`garbage` or `none`), by candidate.
    smells: Vec<&'static str>,
    /// The distractors' classes: `box` or `gas-bottle`.
    distractors: Vec<&'static str>,
}

impl Series2Draw {
    /// Draws the shapes (even odds), the target (by shape weight), the
    /// other smells and the distractors.
    pub(super) fn new(candidates: usize, distractors: usize, rng: &mut ChaCha8Rng) -> Series2Draw {
        let shapes: Vec<&'static str> = (0..candidates)
            .map(|_| *one_of(&["cup", "garbage-can"], rng))
            .collect();
        let weight = |s: &str| {
            if s == "cup" {
                CUP_WEIGHT
            } else {
                GARBAGE_CAN_WEIGHT
            }
        };
        let total: f64 = shapes.iter().map(|s| weight(s)).sum();
        let mut u = rng.random_range(0.0..total);
        let mut target = candidates - 1;
        for (i, s) in shapes.iter().enumerate() {
            if u < weight(s) {
                target = i;
                break;
            }
            u -= weight(s);
        }
        let smells = (0..candidates)
            .map(|_| *one_of(&["garbage", "none"], rng))
            .collect();
        let distractors = (0..distractors)
            .map(|_| *one_of(&["box", "gas-bottle"], rng))
            .collect();
        Series2Draw {
            shapes,
            target,
            smells,
            distractors,
        }
    }

    /// The number of candidates.
    pub(super) fn candidates(&self) -> usize {
        self.shapes.len()
    }

    /// The number of objects.
    pub(super) fn objects(&self) -> usize {
        self.shapes.len() + self.distractors.len()
    }

    /// The class of object `i` (candidates first) and its id prefix and
    /// radius.
    fn class(&self, i: usize) -> (&'static str, &'static str, f32) {
        let class = self
            .shapes
            .get(i)
            .or_else(|| self.distractors.get(i - self.shapes.len()))
            .copied()
            .unwrap_or("box");
        let (prefix, radius) = match class {
            "cup" => ("cup", 0.05),
            "garbage-can" => ("gc", 0.25),
            "box" => ("box", 0.25),
            _ => ("gb", 0.15),
        };
        (class, prefix, radius)
    }

    /// The radius of object `i`.
    pub(super) fn radius(&self, i: usize) -> f32 {
        self.class(i).2
    }

    /// The objects at `at` (candidates first), in drawn colours; cups hold
    /// a drawn drink, or the ethanol.
    pub(super) fn place(&self, at: &[Vec2], rng: &mut ChaCha8Rng) -> Vec<ObjectSpec> {
        let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
        at.iter()
            .enumerate()
            .map(|(i, &at)| {
                let (class, prefix, radius) = self.class(i);
                let n = counts.entry(class).or_default();
                *n += 1;
                let mut o = common::object_spec(format!("{prefix}-{n}"), class, at, radius, rng);
                let smell = match i {
                    i if i == self.target => "ethanol",
                    i if i < self.shapes.len() => self.smells[i],
                    _ => "none",
                };
                o.properties.insert("smell".into(), smell.into());
                if class == "cup" {
                    let drink = if smell == "ethanol" {
                        "ethanol"
                    } else {
                        *one_of(&["tea", "coffee", "water"], rng)
                    };
                    o.properties.insert("content".into(), drink.into());
                }
                o
            })
            .collect()
    }
}

/// A random series-2 scenario; the same config and seed give the same
/// scenario.
///
/// # Panics
///
/// As [`super::generate`]: on an invalid config or when no layout fits;
/// [`try_generate2`] returns these as errors.
pub fn generate2(config: &GeneratorConfig, seed: u64) -> Scenario {
    common::unwrap_generated(try_generate2(config, seed))
}

/// A random series-2 scenario, or why `config` cannot make one (as
/// [`super::try_generate`]). The counts are drawn as in series 1, the
/// candidates being cups and garbage cans; there is always a partition
/// wall, which gives up only, with the other occluders, when no layout
/// with them fits.
pub fn try_generate2(config: &GeneratorConfig, seed: u64) -> Result<Scenario, Invalid> {
    let mut rng = common::start(&config.sensors, &config.engine, seed)?;
    let (candidates, distractors) = config.draw_counts(&mut rng);
    let draw = Series2Draw::new(candidates, distractors, &mut rng);
    common::retry(
        || config.misfit(seed),
        |plain| attempt_layout(config, seed, &draw, plain, &mut rng),
    )
}

fn attempt_layout(
    config: &GeneratorConfig,
    seed: u64,
    draw: &Series2Draw,
    plain: bool,
    rng: &mut ChaCha8Rng,
) -> Option<Result<Scenario, Invalid>> {
    let query = common::paper_query("ethanol-container")?;
    let open = config.open(true, plain, draw.objects());
    let c = draw.candidates();
    let range = config.sensors.camera.range;
    // Every object in full view (other objects hide too) from the start or
    // a sector point; some candidates in view at the start, some hidden at
    // first (a plain room hides nothing, so it only needs the first).
    let accept = |offer: &Offer<'_>| {
        let discs: Vec<(Vec2, f32)> = offer
            .objects
            .iter()
            .enumerate()
            .map(|(i, &at)| (at, draw.radius(i)))
            .collect();
        let sees = |p: Vec2, k: usize| open::sees(offer.map, range, p, k, &discs);
        let points: Vec<Vec2> = std::iter::once(offer.start)
            .chain(offer.sectors.iter().map(|s| s.at))
            .collect();
        let from_start: Vec<bool> = (0..c).map(|k| sees(offer.start, k)).collect();
        (0..discs.len()).all(|k| points.iter().any(|&p| sees(p, k)))
            && from_start.iter().any(|&v| v)
            && (plain || from_start.iter().any(|&v| !v))
    };
    let Layout {
        map,
        sectors,
        start,
        objects,
    } = open::open_layout(&open, accept, rng)?;
    let drawn = Drawn {
        name: format!("gen2-{seed}"),
        description: format!(
            "Generated (seed {seed}): find the cup or garbage can that smells of ethanol among {c} candidates and {} distractors.",
            draw.objects() - c
        ),
        query,
        objects: draw.place(&objects, rng),
        relations: Vec::new(),
        map,
        sectors,
        start,
    };
    Some(common::finish(drawn, &config.sensors, &config.engine, rng))
}
