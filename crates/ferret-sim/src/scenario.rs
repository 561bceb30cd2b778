//! A validated scenario: the map, the objects with their ground truth, the
//! robot, the sensors, and the search to run.
//!
//! These are the simulator's own types. The TOML file format lives in
//! the `file` module (serde wire types) and is converted to them, with every
//! problem reported as a [`ScenarioError`] naming the file, the line and the
//! reason.

use std::collections::BTreeMap;
use std::sync::Arc;

use ferret_core::{Checks, EngineConfig};
use ferret_lang::Domain;
use ferret_lang::model::{Query, TargetModel};
use glam::Vec2;

use crate::map::{Grid, Nav};

/// A ready-to-run, validated scenario. Build one with [`crate::load`]
/// (TOML text), [`crate::load_file`], [`crate::builtin`] (the embedded paper
/// experiments) or [`crate::generate()`] (random, paper protocol); every
/// constructor validates, so a `Scenario` can always be run.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub(crate) name: String,
    pub(crate) description: String,
    pub(crate) domain: Arc<Domain>,
    pub(crate) query: Query,
    pub(crate) map: Grid,
    pub(crate) sectors: Vec<SectorSpec>,
    pub(crate) objects: Vec<ObjectSpec>,
    pub(crate) robot: RobotSpec,
    pub(crate) sensors: SensorModel,
    pub(crate) sensing: BTreeMap<String, Sensing>,
    pub(crate) engine: EngineSettings,
    pub(crate) nav: Nav,
}

/// The parts of a scenario before validation ([`Scenario::new`]).
#[derive(Clone, Debug)]
pub struct ScenarioParts {
    /// Its name, e.g. `gas-bottles`.
    pub name: String,
    /// One or two sentences for people.
    pub description: String,
    /// The checked domain the engine uses.
    pub domain: Arc<Domain>,
    /// The query to answer (resolved in `domain`).
    pub query: Query,
    /// The occupancy grid.
    pub map: Grid,
    /// Named map sectors (rooms, corridor) for exploration.
    pub sectors: Vec<SectorSpec>,
    /// The objects, with ground truth.
    pub objects: Vec<ObjectSpec>,
    /// The robot.
    pub robot: RobotSpec,
    /// The simulator's true sensor models (the engine knows nothing of them).
    pub sensors: SensorModel,
    /// How the simulator answers simple features; missing ones get the
    /// defaults of [`Sensing::default_for`].
    pub sensing: BTreeMap<String, Sensing>,
    /// Engine settings.
    pub engine: EngineSettings,
}

/// Which part of a scenario a validation problem is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    /// The scenario as a whole.
    Whole,
    /// The robot's start.
    Start,
    /// Object number `i` (0-based, in declaration order).
    Object(usize),
    /// Sector number `i`.
    Sector(usize),
    /// The sensor model field with this name (e.g. `camera.mark-miss`).
    Sensor(&'static str),
    /// The engine settings.
    Engine,
    /// The sensing rule of this feature.
    Sensing(String),
}

/// A validation problem: where, what kind, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Invalid {
    /// The part it is about.
    pub part: Part,
    /// The kind of problem.
    pub kind: ScenarioErrorKind,
    /// Why, in one sentence.
    pub message: String,
}

/// The robot primitives the simulator executes.
pub const PRIMITIVES: &[&str] = &[
    "move-to",
    "look-at",
    "approach",
    "smell",
    "look-around",
    "look-from",
];

impl Scenario {
    /// Validates `parts`: placements, reachability, sensing rules, sensor
    /// probabilities, the primitives the domain's templates name, and that
    /// the engine accepts the query in the domain
    /// ([`ferret_core::EngineBuilder::try_build`]).
    pub fn new(parts: ScenarioParts) -> Result<Scenario, Invalid> {
        let mut parts = parts;
        crate::validate::fill_sensing(&parts.domain, &mut parts.sensing);
        crate::validate::check(&parts)?;
        let object_cells: Vec<usize> = parts
            .objects
            .iter()
            .filter_map(|o| parts.map.index_of(o.at))
            .collect();
        let nav = Nav::new(
            &parts.map,
            &object_cells,
            parts.map.index_of(parts.robot.start),
        );
        crate::validate::check_reachable(&parts, &nav)?;
        let ScenarioParts {
            name,
            description,
            domain,
            query,
            map,
            sectors,
            objects,
            robot,
            sensors,
            sensing,
            engine,
        } = parts;
        let scenario = Scenario {
            name,
            description,
            domain,
            query,
            map,
            sectors,
            objects,
            robot,
            sensors,
            sensing,
            engine,
            nav,
        };
        // The engine's own check: the query belongs to the domain and the
        // engine settings are acceptable, so `run_episode` cannot panic.
        if let Err(e) = scenario.engine_builder(0, false).try_build() {
            return Err(Invalid {
                part: Part::Whole,
                kind: ScenarioErrorKind::Domain,
                message: format!(
                    "the engine refuses the query `{}`: {e}",
                    scenario.query.name()
                ),
            });
        }
        Ok(scenario)
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The domain the engine uses.
    pub fn domain(&self) -> &Arc<Domain> {
        &self.domain
    }

    /// The query.
    pub fn query(&self) -> &Query {
        &self.query
    }

    /// The occupancy grid.
    pub fn map(&self) -> &Grid {
        &self.map
    }

    /// The sectors.
    pub fn sectors(&self) -> &[SectorSpec] {
        &self.sectors
    }

    /// The objects with their ground truth.
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.objects
    }

    /// The object called `id`.
    pub fn object(&self, id: &str) -> Option<&ObjectSpec> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// The robot.
    pub fn robot(&self) -> &RobotSpec {
        &self.robot
    }

    /// The true sensor model.
    pub fn sensors(&self) -> &SensorModel {
        &self.sensors
    }

    /// The sensing rule of each simple feature.
    pub fn sensing(&self) -> &BTreeMap<String, Sensing> {
        &self.sensing
    }

    /// The engine settings.
    pub fn engine_settings(&self) -> &EngineSettings {
        &self.engine
    }

    /// The same scenario with other sensors (e.g. for a noise sweep);
    /// refused like [`Scenario::new`] when the nose no longer reaches an
    /// object.
    pub fn with_sensors(&self, sensors: SensorModel) -> Result<Scenario, Invalid> {
        crate::validate::check_sensors(&sensors)?;
        crate::validate::check_nose_reach(
            &self.sensing,
            &sensors,
            &self.objects,
            &self.map,
            &self.nav,
        )?;
        let mut s = self.clone();
        s.sensors = sensors;
        Ok(s)
    }

    /// The same scenario with other engine settings.
    pub fn with_engine(&self, engine: EngineSettings) -> Result<Scenario, Invalid> {
        crate::validate::check_engine(&engine)?;
        let mut s = self.clone();
        s.engine = engine;
        Ok(s)
    }

    /// The ground truth: whether object `id` answers the query. See
    /// `truth.rs` in this crate for the exact definition.
    pub fn matches(&self, id: &str) -> bool {
        self.object(id)
            .is_some_and(|o| crate::truth::matches(self, o))
    }

    /// The ids of every object that answers the query, by ground truth.
    pub fn answers(&self) -> Vec<&str> {
        self.objects
            .iter()
            .filter(|o| crate::truth::matches(self, o))
            .map(|o| o.id.as_str())
            .collect()
    }
}

/// A named map sector.
#[derive(Clone, Debug, PartialEq)]
pub struct SectorSpec {
    /// Its name.
    pub name: String,
    /// Where the robot goes to explore it (a free, reachable cell centre).
    pub at: Vec2,
}

/// An object and its ground truth.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectSpec {
    /// Its id, e.g. `gb-1`.
    pub id: String,
    /// Its class as the vision system reports it, e.g. `gas-bottle`.
    pub class: String,
    /// Its position in metres (on a free cell).
    pub at: Vec2,
    /// Its radius in metres: it occludes the view of what lies behind it.
    pub radius: f32,
    /// Ground-truth properties by name: `shape`, `colour`, `content`,
    /// `smell`, or any other the scenario declares.
    pub properties: BTreeMap<String, String>,
    /// The direction the marked side faces, in radians from +x
    /// (counter-clockwise); `None` when the object carries no mark.
    pub mark: Option<f32>,
}

/// The robot.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotSpec {
    /// Start position in metres (a free cell).
    pub start: Vec2,
    /// Initial heading in radians.
    pub heading: f32,
    /// Speed in metres per second (time = path length / speed).
    pub speed: f32,
}

/// What the engine is configured with when running this scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineSettings {
    /// Radius of the circle on which observation locations are placed (metres).
    pub viewpoint_radius: f32,
    /// Tries of an undecided check before it is given up.
    pub max_undecided: u32,
    /// A bound on decisions per episode (a safety net, never reached normally).
    pub max_decisions: u32,
    /// How the engine weighs readings ([`ferret_core::Checks`]): the paper's
    /// perfect checks or Bayes' rule with the domain's sensor models.
    pub checks: Checks,
    /// [`ferret_core::EngineConfig::accept`].
    pub accept: f64,
    /// [`ferret_core::EngineConfig::reject`].
    pub reject: f64,
    /// [`ferret_core::EngineConfig::max_readings`].
    pub max_readings: u32,
    /// [`ferret_core::EngineConfig::repeat_correlation`].
    pub repeat_correlation: f64,
    /// [`ferret_core::EngineConfig::same_place`].
    pub same_place: f32,
    /// [`ferret_core::EngineConfig::target`]: `None` takes the domain's.
    pub target: Option<TargetModel>,
    /// [`ferret_core::EngineConfig::explore_below`].
    pub explore_below: f64,
}

impl Default for EngineSettings {
    fn default() -> EngineSettings {
        let core = EngineConfig::default();
        EngineSettings {
            viewpoint_radius: 1.0,
            max_undecided: 3,
            max_decisions: 500,
            checks: core.checks,
            accept: core.accept,
            reject: core.reject,
            max_readings: core.max_readings,
            repeat_correlation: core.repeat_correlation,
            same_place: core.same_place,
            target: core.target,
            explore_below: core.explore_below,
        }
    }
}

impl EngineSettings {
    /// The engine's settings for an episode (tracing as `record` says).
    pub fn engine_config(&self, record: bool) -> EngineConfig {
        EngineConfig {
            max_undecided: self.max_undecided,
            viewpoint_radius: self.viewpoint_radius,
            record_trace: record,
            checks: self.checks,
            accept: self.accept,
            reject: self.reject,
            max_readings: self.max_readings,
            repeat_correlation: self.repeat_correlation,
            same_place: self.same_place,
            target: self.target,
            explore_below: self.explore_below,
            ..EngineConfig::default()
        }
    }
}

/// How the simulator answers a simple feature of the domain.
#[derive(Clone, Debug, PartialEq)]
pub enum Sensing {
    /// A property read by the camera (e.g. `shape`, `colour`): the value of
    /// the object's property with this name.
    Camera {
        /// The property.
        property: String,
    },
    /// The mark detector: the feature's second argument is an observation
    /// location; the answer is whether the mark is seen from where the robot
    /// stands. Ground truth: the object carries a mark.
    Mark,
    /// A property read by the electronic nose (e.g. `smell`, `content`).
    Nose {
        /// The property.
        property: String,
    },
    /// A boolean property that holds when the object's property `property`
    /// equals `value` (e.g. `empty` when `content = none`), read by the camera
    /// from close by.
    CameraEquals {
        /// The property.
        property: String,
        /// The value that makes the feature hold.
        value: String,
    },
}

/// The simulator's true sensor models. All probabilities are in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub struct SensorModel {
    /// The pan-tilt camera.
    pub camera: CameraModel,
    /// The electronic nose.
    pub nose: NoseModel,
}

/// The camera: detection, classification, mark detection.
#[derive(Clone, Debug, PartialEq)]
pub struct CameraModel {
    /// Range in metres.
    pub range: f32,
    /// Horizontal field of view in radians (the pan unit turns the camera,
    /// so `look-at` and `look-around` see all around; this bounds what is
    /// seen while driving, looking ahead).
    pub fov: f32,
    /// Probability of detecting a visible object at distance 0.
    pub detect_near: f64,
    /// Probability of detecting a visible object at `range`; linear in between.
    pub detect_far: f64,
    /// Probability that the vision system never detects an object in an
    /// episode, wherever it is seen from (drawn once per object and episode).
    pub miss_object: f64,
    /// Probability that a camera reading of a valued feature (e.g. the
    /// shape) is another of the feature's declared values, uniformly among
    /// them (and that a `camera-equals` reading is flipped).
    pub misclassify: f64,
    /// Half-width in radians of the angular window around the marked side's
    /// direction from which the mark can be seen.
    pub mark_window: f32,
    /// Probability of missing a mark that is in view.
    pub mark_miss: f64,
    /// Probability of seeing a mark that is not there (or not in view).
    pub mark_false_positive: f64,
}

/// The electronic nose.
#[derive(Clone, Debug, PartialEq)]
pub struct NoseModel {
    /// The nose reads only within this distance of the object (metres).
    pub reach: f32,
    /// Probability that a reading within reach gives the true value
    /// (otherwise another of the feature's declared values, uniformly).
    pub accuracy: f64,
    /// Probability that a reading within reach is undetermined (u).
    pub undecided: f64,
}

impl SensorModel {
    /// Perfect sensors: everything in range and in sight is detected and
    /// read correctly.
    pub fn perfect() -> SensorModel {
        SensorModel {
            camera: CameraModel {
                range: 8.0,
                fov: 120f32.to_radians(),
                detect_near: 1.0,
                detect_far: 1.0,
                miss_object: 0.0,
                misclassify: 0.0,
                mark_window: 80f32.to_radians(),
                mark_miss: 0.0,
                mark_false_positive: 0.0,
            },
            nose: NoseModel {
                reach: 0.8,
                accuracy: 1.0,
                undecided: 0.0,
            },
        }
    }
}

impl SensorModel {
    /// The `paper-noise` profile: a camera that sometimes misses objects
    /// (more often far away), misses marks and misreads shapes, and a nose
    /// that is sometimes wrong or undetermined. Calibrated so that the
    /// paper-faithful engine succeeds on 60%–90% of generated gas-bottle
    /// scenarios (docs/scenarios.md tells how).
    ///
    /// As the paper reports, its failures come from marks the vision system
    /// does not see (15 % of looks at a mark in view), objects it does not
    /// detect (detection falls from 90 % near to 30 % at range, on each
    /// look) and misread shapes (2 %); a mark is imagined on 0.2 % of looks.
    pub fn paper_noise() -> SensorModel {
        SensorModel::from_figures(&PAPER_NOISE)
    }

    /// `paper-noise-harsh`, the first calibration of `paper-noise`: as
    /// [`SensorModel::paper_noise`], but 5 % of objects are never detected
    /// in an episode, wherever they are seen from (so no engine can find
    /// more than about 95 % of the targets), and 1 % of looks see a mark
    /// that is not there.
    pub fn paper_noise_harsh() -> SensorModel {
        SensorModel::from_figures(&PAPER_NOISE_HARSH)
    }

    fn from_figures(f: &NoiseFigures) -> SensorModel {
        let mut m = SensorModel::perfect();
        m.camera.detect_near = f.detect_near;
        m.camera.detect_far = f.detect_far;
        m.camera.misclassify = f.misclassify;
        m.camera.miss_object = f.miss_object;
        m.camera.mark_miss = f.mark_miss;
        m.camera.mark_false_positive = f.mark_false_positive;
        m.nose.accuracy = f.nose_accuracy;
        m.nose.undecided = f.nose_undecided;
        m
    }

    /// The profile called `name` (one of [`PROFILES`]).
    pub fn profile(name: &str) -> Option<SensorModel> {
        match name {
            "perfect" => Some(SensorModel::perfect()),
            "paper-noise" => Some(SensorModel::paper_noise()),
            "paper-noise-harsh" => Some(SensorModel::paper_noise_harsh()),
            _ => None,
        }
    }
}

/// The names of the sensor profiles.
pub const PROFILES: &[&str] = &["perfect", "paper-noise", "paper-noise-harsh"];

struct NoiseFigures {
    detect_near: f64,
    detect_far: f64,
    misclassify: f64,
    miss_object: f64,
    mark_miss: f64,
    mark_false_positive: f64,
    nose_accuracy: f64,
    nose_undecided: f64,
}

const PAPER_NOISE: NoiseFigures = NoiseFigures {
    detect_near: 0.9,
    detect_far: 0.3,
    misclassify: 0.02,
    miss_object: 0.0,
    mark_miss: 0.15,
    mark_false_positive: 0.002,
    nose_accuracy: 0.9,
    nose_undecided: 0.1,
};

/// The first calibration of `paper-noise`, kept as `paper-noise-harsh`:
/// 5 % of objects are never detected in an episode and 1 % of looks see a
/// mark that is not there.
const PAPER_NOISE_HARSH: NoiseFigures = NoiseFigures {
    miss_object: 0.05,
    mark_false_positive: 0.01,
    ..PAPER_NOISE
};

impl Sensing {
    /// The default rule for a simple feature of the paper domain:
    /// `shape` → camera, `observed-mark` → the mark detector, `smell` and
    /// `content` → the nose, `empty` → the camera telling whether `content`
    /// is `none`; any other feature → the camera reading the property of
    /// the same name.
    pub fn default_for(feature: &str) -> Sensing {
        match feature {
            "observed-mark" => Sensing::Mark,
            "smell" | "content" => Sensing::Nose {
                property: feature.to_owned(),
            },
            "empty" => Sensing::CameraEquals {
                property: "content".into(),
                value: "none".into(),
            },
            _ => Sensing::Camera {
                property: feature.to_owned(),
            },
        }
    }
}

/// Why a scenario was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct ScenarioError {
    /// The file name as given.
    pub file: String,
    /// 1-based line (0 when the problem is not tied to a line).
    pub line: usize,
    /// The kind of problem.
    pub kind: ScenarioErrorKind,
    /// What is wrong and why, in one sentence.
    pub message: String,
}

/// What kind of problem a [`ScenarioError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ScenarioErrorKind {
    /// Not valid TOML, or a field of the wrong type, missing or unknown.
    Toml,
    /// A map row of the wrong width, an unknown map character, an empty map.
    Map,
    /// An object, the start or a sector inside a wall or off the map.
    Placement,
    /// A sector or object the robot cannot reach from its start.
    Unreachable,
    /// The domain does not check, or the query is not in it.
    Domain,
    /// A template names a robot primitive the simulator does not implement.
    UnknownPrimitive,
    /// A template calls a robot primitive with arguments it does not accept:
    /// the wrong number, a variable of the wrong type, a constant.
    PrimitiveArguments,
    /// A probability outside [0, 1], a negative range, speed or size.
    OutOfRange,
    /// Anything else: a duplicate id, an unknown sensor or profile.
    Invalid,
    /// A file could not be read.
    Io,
}
