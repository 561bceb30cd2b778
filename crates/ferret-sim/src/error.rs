//! Why a scenario is refused: a validation problem ([`Invalid`], about a
//! part of the scenario) and its located form ([`ScenarioError`], about a
//! line of a file).

/// Which part of a scenario a validation problem is about.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    /// The scenario as a whole.
    Whole,
    /// The scenario's name.
    Name,
    /// The robot's start.
    Start,
    /// Object number `i` (0-based, in declaration order).
    Object(usize),
    /// Object number `i`'s property with this name (e.g. `shape`).
    Property(usize, String),
    /// Sector number `i`.
    Sector(usize),
    /// Rectangle number `j` of sector number `i`'s `area`.
    Area(usize, usize),
    /// The sensor model field with this name (e.g. `camera.mark-miss`).
    Sensor(&'static str),
    /// The engine settings.
    Engine,
    /// The sensing rule of this feature.
    Sensing(String),
    /// Relation number `i` (0-based, in declaration order).
    Relation(usize),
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
    /// A map row of the wrong width, an unknown map character, an empty map,
    /// a map text past [`crate::map::MAX_MAP_CELLS`].
    Map,
    /// An object, the start or a sector inside a wall or off the map;
    /// objects that overlap, or one covering the start.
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
    /// A probability outside [0, 1], a non-positive range, speed or size,
    /// an angle out of sense (`fov` past 360°), an object too big for the
    /// map.
    OutOfRange,
    /// Anything else: a duplicate id, an unknown sensor or profile, a
    /// property value the domain does not declare, an empty name or one
    /// holding a control character.
    Invalid,
    /// A file could not be read.
    Io,
    /// A file is not UTF-8 text.
    Encoding,
    /// A declared limit is passed (file size, map cells, objects): the
    /// message names the limit's constant.
    Limit,
}

/// A validation problem about `part`.
pub(crate) fn invalid(part: Part, kind: ScenarioErrorKind, message: impl Into<String>) -> Invalid {
    Invalid {
        part,
        kind,
        message: message.into(),
    }
}
