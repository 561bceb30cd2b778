//! A validated scenario: the map, the objects with their ground truth, the
//! robot, the sensors, and the search to run.
//!
//! These are the simulator's own types. The TOML file format lives in
//! [`crate::file`] and is converted to them, with every problem reported as
//! a [`ScenarioError`] naming the file, the line and the reason.

use std::collections::BTreeMap;
use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::Query;
use glam::Vec2;

use crate::map::Grid;

/// A ready-to-run scenario. Build one with [`crate::load`] (TOML text),
/// [`crate::builtin`] (the embedded paper experiments) or
/// [`crate::generate::generate`] (random, paper protocol).
#[derive(Clone, Debug)]
pub struct Scenario {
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
    /// How the simulator answers each simple feature of the domain.
    pub sensing: BTreeMap<String, Sensing>,
    /// Engine settings the scenario asks for.
    pub engine: EngineSettings,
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
}

impl Default for EngineSettings {
    fn default() -> EngineSettings {
        EngineSettings {
            viewpoint_radius: 1.0,
            max_undecided: 3,
            max_decisions: 500,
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
    /// Probability that a detected object's shape is reported as another
    /// shape (uniformly among the others in the scenario).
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
    /// Probability that a reading within reach gives the true smell
    /// (otherwise another smell, uniformly).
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
                misclassify: 0.0,
                mark_window: 60f32.to_radians(),
                mark_miss: 0.0,
                mark_false_positive: 0.0,
            },
            nose: NoseModel {
                reach: 0.6,
                accuracy: 1.0,
                undecided: 0.0,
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
    /// A probability outside [0, 1], a negative range, speed or size.
    OutOfRange,
    /// Anything else: a duplicate id, a feature with no sensing rule.
    Invalid,
}
