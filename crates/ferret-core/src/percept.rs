//! Percepts: what the robot's sensors and world model report to the engine.

use glam::Vec2;

/// One report from the robot's perception or world model.
///
/// Percepts are plain data so that a simulator, a log replayer and a robot
/// bridge produce them alike. They are accepted at any time by
/// [`crate::Engine::perceive`] and with the result of an action by
/// [`crate::Engine::report`].
#[derive(Clone, Debug, PartialEq)]
pub enum Percept {
    /// The robot's current position, in metres in the map frame.
    Robot {
        /// Position.
        at: Vec2,
    },
    /// A map sector (room, corridor, ...) that exploration may visit.
    Sector {
        /// The sector's name; perceiving a known name again updates its position.
        name: String,
        /// Where the robot goes to explore it.
        at: Vec2,
    },
    /// How much of a sector's floor the robot has seen so far, in `[0, 1]`,
    /// reported with an exploration: a sector explored to less than
    /// [`crate::EngineConfig::explore_coverage`] may be explored again. An
    /// exploration reported without one counts as complete (coverage 1).
    Coverage {
        /// The sector's name (a perceived sector).
        sector: String,
        /// The fraction of its visible free floor seen, in `[0, 1]`.
        coverage: f64,
    },
    /// What driving costs from the robot's position to the places the
    /// engine knows (e.g. path lengths around walls): while the robot's
    /// last perceived position is [`PathCosts::from`], the strategies and
    /// exploration count these instead of straight lines. A robot position
    /// elsewhere makes them stale (straight lines again) until the world
    /// sends fresh ones; each replaces the previous.
    PathCosts(PathCosts),
    /// What driving from one place to another costs, wherever the robot
    /// is (path lengths round walls, a distance matrix): each leg is held
    /// until the same leg is given again. The exact tail of `lookahead`
    /// counts these between the places its checks take the robot to,
    /// where it would count straight lines.
    PlaceCosts(PlaceCosts),
    /// An object was detected (or detected again).
    Object(ObjectPercept),
    /// The result of observing one simple feature of an object.
    Observation(Observation),
    /// A graded belief about a simple feature, e.g. a detector's confidence:
    /// it replaces the feature's prior for this object.
    Belief {
        /// The simple feature.
        feature: String,
        /// Its arguments; the first is the object's id.
        args: Vec<String>,
        /// The value the probability is about.
        value: String,
        /// P(feature = value), in `[0, 1]`.
        p: f64,
    },
}

/// Travel costs from one robot position ([`Percept::PathCosts`]).
///
/// ```
/// use ferret_core::{PathCosts, Percept, Vec2};
///
/// // From where the robot stands, the wall makes gb-1 (3 m away as the
/// // crow flies) a 9 m drive; the kitchen is 4 m away.
/// let costs: Percept = PathCosts::new(Vec2::new(1.0, 2.0))
///     .object("gb-1", 9.0)
///     .sector("kitchen", 4.0)
///     .into();
/// # let _ = costs;
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PathCosts {
    /// The robot's position they were measured from, in metres in the map
    /// frame: they hold while the robot's last perceived position is this
    /// one (the same `Vec2`, as the world sent it with `Percept::Robot`).
    pub from: Vec2,
    /// The cost of driving from `from` to each place, in the unit of
    /// straight-line travel (metres), finite, at least 0 and at most 10¹² (as an action's cost). A place of
    /// the engine's without an entry keeps its straight line; naming one
    /// twice is refused.
    pub to: Vec<(Place, f64)>,
}

impl PathCosts {
    /// No costs yet, measured from `from`.
    pub fn new(from: Vec2) -> PathCosts {
        PathCosts {
            from,
            to: Vec::new(),
        }
    }

    /// Adds the cost of driving to observation location `name` (`gb-1/l2`).
    pub fn location(mut self, name: impl Into<String>, cost: f64) -> PathCosts {
        self.to.push((Place::Location(name.into()), cost));
        self
    }

    /// Adds the cost of driving to the object `id`.
    pub fn object(mut self, id: impl Into<String>, cost: f64) -> PathCosts {
        self.to.push((Place::Object(id.into()), cost));
        self
    }

    /// Adds the cost of driving to sector `name`'s point.
    pub fn sector(mut self, name: impl Into<String>, cost: f64) -> PathCosts {
        self.to.push((Place::Sector(name.into()), cost));
        self
    }
}

impl From<PathCosts> for Percept {
    fn from(p: PathCosts) -> Percept {
        Percept::PathCosts(p)
    }
}

/// Travel costs between places ([`Percept::PlaceCosts`]), one per leg.
///
/// ```
/// use ferret_core::{PlaceCosts, Percept, Place};
///
/// // Round the wall, from gb-1's second location to gb-2 is 7 m.
/// let costs: Percept = PlaceCosts::new()
///     .leg(Place::Location("gb-1/l2".into()), Place::Object("gb-2".into()), 7.0)
///     .into();
/// # let _ = costs;
/// ```
#[derive(Clone, Debug, PartialEq, Default)]
pub struct PlaceCosts {
    /// The cost of driving from the first place to the second, in the unit
    /// of straight-line travel (metres), finite, at least 0 and at most 10¹². A leg is
    /// one way: the way back is a leg of its own, and when only one of the
    /// two is given it stands for both. Naming a leg twice in one percept,
    /// or a leg from a place to itself, is refused.
    pub legs: Vec<(Place, Place, f64)>,
}

impl PlaceCosts {
    /// No legs yet.
    pub fn new() -> PlaceCosts {
        PlaceCosts::default()
    }

    /// Adds the cost of driving from `from` to `to`.
    pub fn leg(mut self, from: Place, to: Place, cost: f64) -> PlaceCosts {
        self.legs.push((from, to, cost));
        self
    }
}

impl From<PlaceCosts> for Percept {
    fn from(p: PlaceCosts) -> Percept {
        Percept::PlaceCosts(p)
    }
}

/// A place the robot drives to, by the name the engine knows it by.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Place {
    /// An observation location, `OBJECT/lK` (a perceived object's): where a
    /// check with that location argument takes the robot.
    Location(String),
    /// A perceived object, by id: where a check of the object with no
    /// location argument (`shape(cup-1)`) takes the robot.
    Object(String),
    /// A perceived sector, by name: where exploring it takes the robot.
    Sector(String),
}

impl Place {
    /// The place's kind as the wire and the Python package name it:
    /// `location`, `object` or `sector`.
    pub fn kind(&self) -> &'static str {
        match self {
            Place::Location(_) => "location",
            Place::Object(_) => "object",
            Place::Sector(_) => "sector",
        }
    }

    /// Its name: the location's, the object's id or the sector's.
    pub fn name(&self) -> &str {
        match self {
            Place::Location(n) | Place::Object(n) | Place::Sector(n) => n,
        }
    }

    /// The place of kind `kind` ([`Place::kind`]) named `name`; `None` for
    /// another kind.
    ///
    /// ```
    /// use ferret_core::Place;
    /// let p = Place::of_kind("location", "gb-1/l2").unwrap();
    /// assert_eq!((p.kind(), p.name()), ("location", "gb-1/l2"));
    /// assert_eq!(Place::of_kind("room", "kitchen"), None);
    /// ```
    pub fn of_kind(kind: &str, name: impl Into<String>) -> Option<Place> {
        let name = name.into();
        match kind {
            "location" => Some(Place::Location(name)),
            "object" => Some(Place::Object(name)),
            "sector" => Some(Place::Sector(name)),
            _ => None,
        }
    }
}

impl std::fmt::Display for Place {
    /// `location gb-1/l2`, `object gb-1`, `sector kitchen`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} `{}`", self.kind(), self.name())
    }
}

/// A detected object.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct ObjectPercept {
    /// A stable identifier, e.g. `gb-1`.
    pub id: String,
    /// The object's class; a query `find(object(?x))` accepts every class,
    /// `find(cup(?x))` only `cup`.
    pub class: String,
    /// Its position in metres, if known.
    pub at: Option<Vec2>,
    /// Properties observed with the detection, as `(simple feature, value)`;
    /// e.g. `("shape", "gas-bottle")`. Each is about this object alone.
    pub properties: Vec<(String, String)>,
    /// Observation locations chosen by the world model. When `None`, the
    /// engine places the number a `locations(?x, N)` generator asks for on a
    /// circle around the object (see [`crate::EngineConfig::viewpoint_radius`]).
    /// Only the first detection of an object sets its locations.
    pub viewpoints: Option<Vec<Vec2>>,
}

impl ObjectPercept {
    /// An object of `class` called `id`, with nothing else known.
    pub fn new(id: impl Into<String>, class: impl Into<String>) -> ObjectPercept {
        ObjectPercept {
            id: id.into(),
            class: class.into(),
            ..ObjectPercept::default()
        }
    }

    /// Sets the position.
    pub fn at(mut self, at: Vec2) -> ObjectPercept {
        self.at = Some(at);
        self
    }

    /// Adds an observed property.
    pub fn with(mut self, feature: impl Into<String>, value: impl Into<String>) -> ObjectPercept {
        self.properties.push((feature.into(), value.into()));
        self
    }

    /// Sets the observation locations.
    pub fn viewpoints(mut self, viewpoints: Vec<Vec2>) -> ObjectPercept {
        self.viewpoints = Some(viewpoints);
        self
    }
}

impl From<ObjectPercept> for Percept {
    fn from(o: ObjectPercept) -> Percept {
        Percept::Object(o)
    }
}

/// The outcome of observing a simple feature instance.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation {
    /// The simple feature, e.g. `observed-mark`.
    pub feature: String,
    /// Its arguments as names: the object's id first, then e.g. an
    /// observation location's name (`gb-1/l2`).
    pub args: Vec<String>,
    /// What was observed.
    pub value: Observed,
}

impl Observation {
    /// `feature(args) = value`.
    pub fn new(feature: &str, args: &[&str], value: Observed) -> Observation {
        Observation {
            feature: feature.to_owned(),
            args: args.iter().map(|a| (*a).to_owned()).collect(),
            value,
        }
    }
}

impl From<Observation> for Percept {
    fn from(o: Observation) -> Percept {
        Percept::Observation(o)
    }
}

/// An observed value, or none.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Observed {
    /// The feature has this value (`true` / `false` for a boolean feature).
    Value(String),
    /// The observation could not decide (occlusion, sensor failure): u.
    Undecided,
}

impl Observed {
    /// `true` or `false`.
    pub fn bool(b: bool) -> Observed {
        Observed::Value(if b { "true" } else { "false" }.to_owned())
    }
}

impl From<bool> for Observed {
    fn from(b: bool) -> Observed {
        Observed::bool(b)
    }
}

impl From<&str> for Observed {
    fn from(value: &str) -> Observed {
        Observed::Value(value.to_owned())
    }
}

impl From<String> for Observed {
    fn from(value: String) -> Observed {
        Observed::Value(value)
    }
}
