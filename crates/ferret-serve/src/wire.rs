//! The protocol's message types as they travel (serde + JSON Schema), and
//! their conversions to and from ferret-core's types. Why separate types:
//! the engine's types stay free of any wire format, and the wire format
//! stays the documented one (docs/protocol.md, schemas/) when the engine
//! changes.

use std::collections::BTreeMap;

use ferret_core::{Decision, Observed, PathCosts, Percept, Place, PlaceCosts, Truth, Vec2};
use schemars::JsonSchema;
use serde::{Deserialize, Serialize};

/// A position `[x, y]` in metres, map frame.
pub type Point = [f64; 2];

fn vec2([x, y]: Point) -> Vec2 {
    // Why f32: the engine's geometry is f32; a value past its range becomes
    // infinite and the engine refuses it as an invalid position.
    Vec2::new(x as f32, y as f32)
}

fn point(v: Vec2) -> Point {
    [f64::from(v.x), f64::from(v.y)]
}

/// A feature's value: `true` / `false` for a boolean feature, else the
/// value's name.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(untagged)]
pub enum Value {
    /// A boolean feature's value.
    Bool(bool),
    /// A value name, e.g. `"cup"`.
    Name(String),
}

impl Value {
    fn text(&self) -> String {
        match self {
            Value::Bool(b) => b.to_string(),
            Value::Name(s) => s.clone(),
        }
    }

    fn of(text: &str) -> Value {
        match text {
            "true" => Value::Bool(true),
            "false" => Value::Bool(false),
            other => Value::Name(other.to_owned()),
        }
    }
}

/// One percept (internally tagged by `type`), as ferret's Python classes
/// name their fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "type", rename_all = "lowercase", deny_unknown_fields)]
pub enum PerceptWire {
    /// An object detected (or detected again).
    Object {
        /// A stable identifier, e.g. `gb-1`.
        id: String,
        /// Its class, e.g. `gas-bottle`.
        cls: String,
        /// Its position, if known.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<Point>,
        /// Simple features observed with the detection, `{"shape": "cup"}`.
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        properties: BTreeMap<String, Value>,
        /// Observation locations chosen by the world model (absent: the
        /// engine places them).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        viewpoints: Option<Vec<Point>>,
    },
    /// A map sector that exploration may visit.
    Sector {
        /// Its name.
        name: String,
        /// Where to go to explore it (absent: the map origin).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        at: Option<Point>,
    },
    /// The robot's position.
    Robot {
        /// Where it stands.
        at: Point,
    },
    /// The result of observing a simple feature.
    Observation {
        /// The simple feature.
        feature: String,
        /// Its arguments, the object's id first.
        args: Vec<String>,
        /// What was observed; `null` when the look could not decide.
        value: Option<Value>,
    },
    /// How much of a sector's floor has been seen, with an exploration.
    Coverage {
        /// The sector's name.
        sector: String,
        /// The fraction seen, in `[0, 1]`.
        coverage: f64,
    },
    /// What driving costs from `from` (the robot's position) to places the
    /// session knows, e.g. path lengths around walls: counted instead of
    /// straight lines while the robot stays at `from`.
    Paths {
        /// The robot's position they were measured from.
        from: Point,
        /// Observation location (`gb-1/l2`) → cost.
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        locations: BTreeMap<String, f64>,
        /// Object id → cost.
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        objects: BTreeMap<String, f64>,
        /// Sector name → cost.
        #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
        sectors: BTreeMap<String, f64>,
    },
    /// What driving from one place to another costs, wherever the robot
    /// is (path lengths around walls, a distance matrix): each leg held
    /// until it is given again; a leg given one way stands for the way
    /// back too, unless that is given.
    Legs {
        /// The legs.
        legs: LegList,
    },
    /// A graded belief about a simple feature (a detector's confidence).
    Belief {
        /// The simple feature.
        feature: String,
        /// Its arguments, the object's id first.
        args: Vec<String>,
        /// The value the probability is about.
        value: Value,
        /// P(feature = value), in `[0, 1]`.
        p: f64,
    },
}

// Why not a plain `Vec`: a percept is read as a whole before its fields
// (it is tagged by `type`), which loses the path to a bad leg; so a bad
// leg's error names its index.
/// The legs of a `legs` percept, in order.
#[derive(Clone, Debug, PartialEq, Serialize, JsonSchema)]
#[serde(transparent)]
pub struct LegList(pub Vec<LegWire>);

impl<'de> Deserialize<'de> for LegList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<LegList, D::Error> {
        let values = Vec::<serde_json::Value>::deserialize(d)?;
        values
            .into_iter()
            .enumerate()
            .map(|(k, v)| {
                serde_json::from_value(v)
                    .map_err(|e| serde::de::Error::custom(format!("legs[{k}]: {e}")))
            })
            .collect::<Result<_, _>>()
            .map(LegList)
    }
}

/// One leg of a `legs` percept.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LegWire {
    /// Where it starts.
    pub from: PlaceWire,
    /// Where it ends.
    pub to: PlaceWire,
    /// What driving it costs, in metres of straight-line travel: finite,
    /// at least 0, at most 10^12.
    pub cost: f64,
}

/// A place the session knows, by kind: `{"location": "gb-1/l2"}`,
/// `{"object": "gb-2"}` or `{"sector": "kitchen"}`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(rename_all = "lowercase", deny_unknown_fields)]
pub enum PlaceWire {
    /// An observation location of a perceived object.
    Location(String),
    /// A perceived object.
    Object(String),
    /// A perceived sector.
    Sector(String),
}

impl From<PlaceWire> for Place {
    fn from(p: PlaceWire) -> Place {
        match p {
            PlaceWire::Location(n) => Place::Location(n),
            PlaceWire::Object(n) => Place::Object(n),
            PlaceWire::Sector(n) => Place::Sector(n),
        }
    }
}

impl From<&Place> for PlaceWire {
    fn from(p: &Place) -> PlaceWire {
        match p {
            Place::Location(n) => PlaceWire::Location(n.clone()),
            Place::Object(n) => PlaceWire::Object(n.clone()),
            Place::Sector(n) => PlaceWire::Sector(n.clone()),
        }
    }
}

impl From<PerceptWire> for Percept {
    fn from(p: PerceptWire) -> Percept {
        match p {
            PerceptWire::Object {
                id,
                cls,
                at,
                properties,
                viewpoints,
            } => Percept::Object(ferret_core::ObjectPercept {
                id,
                class: cls,
                at: at.map(vec2),
                properties: properties.into_iter().map(|(k, v)| (k, v.text())).collect(),
                viewpoints: viewpoints.map(|v| v.into_iter().map(vec2).collect()),
            }),
            PerceptWire::Sector { name, at } => Percept::Sector {
                name,
                at: at.map_or(Vec2::ZERO, vec2),
            },
            PerceptWire::Robot { at } => Percept::Robot { at: vec2(at) },
            PerceptWire::Observation {
                feature,
                args,
                value,
            } => Percept::Observation(ferret_core::Observation {
                feature,
                args,
                value: value.map_or(Observed::Undecided, |v| Observed::Value(v.text())),
            }),
            PerceptWire::Coverage { sector, coverage } => Percept::Coverage { sector, coverage },
            PerceptWire::Paths {
                from,
                locations,
                objects,
                sectors,
            } => {
                let to = (locations.into_iter().map(|(n, c)| (Place::Location(n), c)))
                    .chain(objects.into_iter().map(|(n, c)| (Place::Object(n), c)))
                    .chain(sectors.into_iter().map(|(n, c)| (Place::Sector(n), c)))
                    .collect();
                Percept::PathCosts(PathCosts {
                    from: vec2(from),
                    to,
                })
            }
            PerceptWire::Legs { legs } => Percept::PlaceCosts(PlaceCosts {
                legs: legs
                    .0
                    .into_iter()
                    .map(|l| (l.from.into(), l.to.into(), l.cost))
                    .collect(),
            }),
            PerceptWire::Belief {
                feature,
                args,
                value,
                p,
            } => Percept::Belief {
                feature,
                args,
                value: value.text(),
                p,
            },
        }
    }
}

impl From<&Percept> for PerceptWire {
    fn from(p: &Percept) -> PerceptWire {
        match p {
            Percept::Object(o) => PerceptWire::Object {
                id: o.id.clone(),
                cls: o.class.clone(),
                at: o.at.map(point),
                properties: o
                    .properties
                    .iter()
                    .map(|(k, v)| (k.clone(), Value::of(v)))
                    .collect(),
                viewpoints: o
                    .viewpoints
                    .as_ref()
                    .map(|v| v.iter().copied().map(point).collect()),
            },
            Percept::Sector { name, at } => PerceptWire::Sector {
                name: name.clone(),
                at: Some(point(*at)),
            },
            Percept::Robot { at } => PerceptWire::Robot { at: point(*at) },
            Percept::Observation(o) => PerceptWire::Observation {
                feature: o.feature.clone(),
                args: o.args.clone(),
                value: match &o.value {
                    Observed::Value(v) => Some(Value::of(v)),
                    Observed::Undecided => None,
                },
            },
            Percept::Coverage { sector, coverage } => PerceptWire::Coverage {
                sector: sector.clone(),
                coverage: *coverage,
            },
            Percept::PathCosts(paths) => {
                let (mut locations, mut objects, mut sectors) =
                    (BTreeMap::new(), BTreeMap::new(), BTreeMap::new());
                for (place, cost) in &paths.to {
                    let (map, name) = match place {
                        Place::Location(n) => (&mut locations, n),
                        Place::Object(n) => (&mut objects, n),
                        Place::Sector(n) => (&mut sectors, n),
                    };
                    map.insert(name.clone(), *cost);
                }
                PerceptWire::Paths {
                    from: point(paths.from),
                    locations,
                    objects,
                    sectors,
                }
            }
            Percept::PlaceCosts(costs) => PerceptWire::Legs {
                legs: LegList(
                    costs
                        .legs
                        .iter()
                        .map(|(from, to, cost)| LegWire {
                            from: from.into(),
                            to: to.into(),
                            cost: *cost,
                        })
                        .collect(),
                ),
            },
            Percept::Belief {
                feature,
                args,
                value,
                p,
            } => PerceptWire::Belief {
                feature: feature.clone(),
                args: args.clone(),
                value: Value::of(value),
                p: *p,
            },
        }
    }
}

/// A primitive robot action with bound arguments.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct RobotActionWire {
    /// The primitive, e.g. `move-to`.
    pub name: String,
    /// The arguments as names (object ids, location names, symbols, numbers).
    pub args: Vec<String>,
    /// Each argument's position where it has one, else `null`.
    pub at: Vec<Option<Point>>,
}

/// A candidate left when the search failed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct LeftWire {
    /// The object's id.
    pub object: String,
    /// P(it is a complete match).
    pub p: f64,
    /// `decisive`, `below-floor` or `exhausted`.
    pub why: String,
}

/// What the engine asks next (tagged by `kind`), as ferret's Python
/// decision classes name their fields.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(tag = "kind", rename_all = "lowercase", deny_unknown_fields)]
pub enum DecisionWire {
    /// Check one undecided simple feature of a candidate, then `report`.
    Check {
        /// The action id to report under.
        action: u32,
        /// The candidate's id.
        candidate: String,
        /// The query's feature chosen, e.g. `marked(gb-1)`.
        feature: String,
        /// The sub-features chosen inside it, down to the leaf.
        path: Vec<String>,
        /// The simple feature instance checked.
        leaf: String,
        /// The simple feature's name (an observation's `feature`).
        simple_feature: String,
        /// Its arguments (an observation's `args`).
        args: Vec<String>,
        /// The observation-action template instantiated.
        template: String,
        /// The robot actions to execute, in order.
        robot_actions: Vec<RobotActionWire>,
        /// The declared cost of the robot actions.
        cost: f64,
        /// Where this fact was read before: prefer another place.
        tried_from: Vec<Point>,
    },
    /// Explore a sector, then `report` (with a coverage percept if known).
    Explore {
        /// The action id to report under.
        action: u32,
        /// The sector's name.
        sector: String,
        /// Where to go.
        at: Point,
        /// The fraction seen so far.
        coverage: f64,
        /// Explorations of it reported before.
        visits: u32,
    },
    /// The answer.
    Found {
        /// The object's id.
        object: String,
        /// P(it is a complete match).
        confidence: f64,
        /// The action in flight that this cancels, if any.
        cancelled: Option<u32>,
    },
    /// An answer accepted unverified.
    Accepted {
        /// The object's id.
        object: String,
        /// Its probability when accepted.
        confidence: f64,
    },
    /// The search ended without an answer.
    Failed {
        /// `no-candidate`, `undecidable` or `gave-up`.
        reason: String,
        /// The candidates left, in perception order.
        left: Vec<LeftWire>,
    },
}

impl From<&Decision> for DecisionWire {
    fn from(d: &Decision) -> DecisionWire {
        match d {
            Decision::Check(c) => DecisionWire::Check {
                action: c.action.0,
                candidate: c.candidate.clone(),
                feature: c.feature.clone(),
                path: c.path.clone(),
                leaf: c.leaf.clone(),
                simple_feature: c.simple_feature.clone(),
                args: c.args.clone(),
                template: c.template.clone(),
                robot_actions: c
                    .robot_actions
                    .iter()
                    .map(|a| RobotActionWire {
                        name: a.name.clone(),
                        args: a.args.iter().map(ToString::to_string).collect(),
                        at: a.args.iter().map(|x| x.position().map(point)).collect(),
                    })
                    .collect(),
                cost: c.cost,
                tried_from: c.tried_from.iter().copied().map(point).collect(),
            },
            Decision::Explore(e) => DecisionWire::Explore {
                action: e.action.0,
                sector: e.sector.clone(),
                at: point(e.at),
                coverage: e.coverage,
                visits: e.visits,
            },
            Decision::Found(f) => DecisionWire::Found {
                object: f.object.clone(),
                confidence: f.confidence,
                cancelled: f.cancelled.map(|a| a.0),
            },
            Decision::Accepted(a) => DecisionWire::Accepted {
                object: a.object.clone(),
                confidence: a.confidence,
            },
            Decision::Failed(f) => DecisionWire::Failed {
                reason: f.kind.name().to_owned(),
                left: f
                    .left
                    .iter()
                    .map(|l| LeftWire {
                        object: l.object.clone(),
                        p: l.p,
                        why: l.why.name().to_owned(),
                    })
                    .collect(),
            },
        }
    }
}

/// A candidate and its state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, JsonSchema)]
#[serde(deny_unknown_fields)]
pub struct CandidateWire {
    /// The object's id.
    pub id: String,
    /// P(it is the object sought), as the strategies see it.
    pub p: f64,
    /// P(it matches), Eq. (1) alone.
    pub p_match: f64,
    /// `candidate` (undecided), `matched` or `eliminated`.
    pub state: String,
    /// Whether an undecided feature of it can still be checked.
    pub checkable: bool,
    /// Node evaluations spent on it so far.
    pub evaluations: u64,
}

impl From<ferret_core::CandidateSummary<'_>> for CandidateWire {
    fn from(c: ferret_core::CandidateSummary<'_>) -> CandidateWire {
        CandidateWire {
            id: c.object.to_owned(),
            p: c.target_share,
            p_match: c.p_match,
            state: match c.truth {
                Truth::Undecided => "candidate",
                Truth::True => "matched",
                Truth::False => "eliminated",
            }
            .to_owned(),
            checkable: c.checkable,
            evaluations: c.evaluations,
        }
    }
}

/// What the engine made of a report: `true`, `false`, or `null`
/// (undecided, or after an exploration).
pub fn reading(t: Option<Truth>) -> Option<Value> {
    match t {
        Some(Truth::True) => Some(Value::Bool(true)),
        Some(Truth::False) => Some(Value::Bool(false)),
        Some(Truth::Undecided) | None => None,
    }
}
