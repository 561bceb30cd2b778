//! The plain data of a scenario: the sectors, the objects with their ground
//! truth, the robot, the sensing rules, and the parts a scenario is built
//! from. Everything else in the crate stands on these.

use std::collections::BTreeMap;
use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::Query;
use glam::Vec2;

use crate::map::Grid;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;

/// The parts of a scenario before validation ([`crate::Scenario::new`]).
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
    /// The relations between objects that hold (objects on furniture, in
    /// containers, next to each other); every other relation does not.
    pub relations: Vec<RelationSpec>,
    /// The robot.
    pub robot: RobotSpec,
    /// The simulator's true sensor models (the engine knows nothing of them).
    pub sensors: TrueSensor,
    /// How the simulator answers simple features; missing ones get the
    /// defaults of [`Sensing::default_for`].
    pub sensing: BTreeMap<String, Sensing>,
    /// Engine settings.
    pub engine: EngineSettings,
}

/// A named map sector.
#[derive(Clone, Debug, PartialEq)]
pub struct SectorSpec {
    /// Its name.
    pub name: String,
    /// Where the robot goes to explore it (a free, reachable cell centre).
    pub at: Vec2,
    /// The floor it covers, as rectangles; empty: the free cells nearer
    /// (by path) to this sector's point than to any other sector's.
    pub area: Vec<Area>,
}

/// An axis-aligned rectangle of floor, in metres: the cells whose centres
/// lie inside it (bounds included) belong to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Area {
    /// Its lower-left corner.
    pub min: Vec2,
    /// Its upper-right corner.
    pub max: Vec2,
}

impl Area {
    /// Whether `p` lies inside (bounds included).
    pub fn contains(&self, p: Vec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// How the simulator executes an exploration of a sector.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Exploration {
    /// One look-around from the sector's point, reported without a
    /// coverage: the engine counts the sector as explored (the behaviour
    /// before coverage exploration).
    Point,
    /// Each exploration is one leg of a plan of viewpoints that together
    /// see the sector's visible floor, and reports the coverage reached
    /// ([`ferret_core::Percept::Coverage`]), so that a sector the robot has
    /// not seen enough of may be explored again.
    #[default]
    Coverage,
}

impl Exploration {
    /// Its name in scenario files: `point` or `coverage`.
    pub fn name(self) -> &'static str {
        match self {
            Exploration::Point => "point",
            Exploration::Coverage => "coverage",
        }
    }

    /// The mode called `name` in scenario files.
    pub fn from_name(name: &str) -> Option<Exploration> {
        match name {
            "point" => Some(Exploration::Point),
            "coverage" => Some(Exploration::Coverage),
            _ => None,
        }
    }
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

/// A relation that holds between two objects, e.g. `on(cup-1, table-1)`:
/// ground truth, as an object's properties are.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct RelationSpec {
    /// The relation's name, e.g. `on`: read by the features whose sensing
    /// rule is [`Sensing::Relation`] with this name.
    pub name: String,
    /// The object the relation is about, e.g. the cup.
    pub of: String,
    /// The object it relates it to, e.g. the table.
    pub to: String,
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
    /// A relation between the feature's first two arguments (objects), read
    /// by the camera with the first one in sight: true iff the scenario
    /// lists it ([`RelationSpec`]), misread as the camera misclassifies.
    Relation {
        /// The relation's name in the scenario's `[[relation]]` list.
        relation: String,
        /// Whether it holds both ways (`next-to`): listed once for a pair.
        symmetric: bool,
    },
}

impl Sensing {
    /// The default rule for a one-object simple feature of the paper domain:
    /// `shape` → camera, `observed-mark` → the mark detector, `smell` and
    /// `content` → the nose, `empty` → the camera telling whether `content`
    /// is `none`; any other feature → the camera reading the property of
    /// the same name.
    pub fn default_for(feature: &str) -> Sensing {
        Sensing::default_with(feature, false)
    }

    /// The default rule for a simple feature whose second parameter is an
    /// object (`relates`): the relation of the same name; otherwise
    /// [`Sensing::default_for`].
    pub fn default_with(feature: &str, relates: bool) -> Sensing {
        if relates {
            return Sensing::Relation {
                relation: feature.to_owned(),
                symmetric: false,
            };
        }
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
