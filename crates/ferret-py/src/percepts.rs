//! The percept classes a robot bridge reports with (`ObjectPercept`,
//! `Sector`, `RobotPose`, `Observation`, `Coverage`, `PathCosts`, `Legs`, `Belief`) and
//! `UNDECIDED`; each is converted to a `ferret_core::Percept` at the edge.

use std::collections::BTreeMap;

use ferret_core::{Observed, Percept, Place, Vec2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

/// A position in metres, map frame.
pub type Point = (f64, f64);

fn vec2((x, y): Point) -> Vec2 {
    // Why f32: the engine's geometry is f32; a value past its range becomes
    // infinite and the engine refuses it as an invalid position.
    Vec2::new(x as f32, y as f32)
}

/// `ferret.UNDECIDED`, made once, so that `is ferret.UNDECIDED` holds for
/// what the engine returns.
pub fn undecided(py: Python<'_>) -> PyResult<&Py<Undecided>> {
    static UNDECIDED: pyo3::sync::PyOnceLock<Py<Undecided>> = pyo3::sync::PyOnceLock::new();
    UNDECIDED.get_or_try_init(py, || Py::new(py, Undecided))
}

/// The type of `UNDECIDED`: an observation that could not decide.
#[pyclass(module = "ferret", frozen)]
pub struct Undecided;

#[pymethods]
impl Undecided {
    fn __repr__(&self) -> &'static str {
        "ferret.UNDECIDED"
    }
}

/// An object detected (or detected again) by the robot's perception.
///
/// `at` is its position `(x, y)` in metres; `properties` the simple features
/// observed with the detection, `{"shape": "gas-bottle"}`; `viewpoints` the
/// observation locations the world model chose (None: the engine places as
/// many as the domain's `locations(?x, N)` asks on a circle).
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct ObjectPercept {
    /// A stable identifier, e.g. `"gb-1"`.
    pub id: String,
    /// Its class, e.g. `"gas-bottle"`.
    pub cls: String,
    /// Its position, if known.
    pub at: Option<Point>,
    /// Observed properties as `(feature, value)` pairs, in order.
    pub properties: Vec<(String, String)>,
    /// Observation locations, if the world model chose them.
    pub viewpoints: Option<Vec<Point>>,
}

#[pymethods]
impl ObjectPercept {
    #[new]
    #[pyo3(signature = (id, cls, *, at=None, properties=None, viewpoints=None))]
    fn new(
        id: String,
        cls: String,
        at: Option<Point>,
        properties: Option<&Bound<'_, PyAny>>,
        viewpoints: Option<Vec<Point>>,
    ) -> PyResult<ObjectPercept> {
        let properties = match properties {
            None => Vec::new(),
            Some(p) => match p.cast::<PyDict>() {
                Ok(d) => d
                    .iter()
                    .map(|(k, v)| Ok((k.extract()?, v.extract()?)))
                    .collect::<PyResult<_>>()?,
                Err(_) => p.extract().map_err(|_| {
                    PyTypeError::new_err(
                        "properties: expected a dict {feature: value} or a list of (feature, value) string pairs",
                    )
                })?,
            },
        };
        Ok(ObjectPercept {
            id,
            cls,
            at,
            properties,
            viewpoints,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "ObjectPercept({:?}, {:?}, at={:?})",
            self.id, self.cls, self.at
        )
    }
}

/// A map sector (room, corridor) that exploration may visit; `at` is where
/// the robot goes to explore it (None: the map origin).
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct Sector {
    /// Its name; perceiving a known name again moves it.
    pub name: String,
    /// Where to go to explore it.
    pub at: Option<Point>,
}

#[pymethods]
impl Sector {
    #[new]
    #[pyo3(signature = (name, at=None))]
    fn new(name: String, at: Option<Point>) -> Sector {
        Sector { name, at }
    }

    fn __repr__(&self) -> String {
        format!("Sector({:?}, at={:?})", self.name, self.at)
    }
}

/// The robot's current position in metres.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct RobotPose {
    /// x, metres.
    pub x: f64,
    /// y, metres.
    pub y: f64,
}

#[pymethods]
impl RobotPose {
    #[new]
    fn new(x: f64, y: f64) -> RobotPose {
        RobotPose { x, y }
    }

    fn __repr__(&self) -> String {
        format!("RobotPose({}, {})", self.x, self.y)
    }
}

/// The reading of one simple feature: `feature(args) = value`, with `value`
/// `True`, `False`, a value name (`"cup"`) or `ferret.UNDECIDED`.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Observation {
    /// The simple feature, e.g. `"observed-mark"`.
    pub feature: String,
    /// Its arguments: the object's id first, then e.g. a location name.
    pub args: Vec<String>,
    /// `True`, `False`, a string or `UNDECIDED`.
    pub value: Py<PyAny>,
}

#[pymethods]
impl Observation {
    #[new]
    fn new(feature: String, args: Vec<String>, value: Bound<'_, PyAny>) -> PyResult<Observation> {
        observed(&value)?;
        Ok(Observation {
            feature,
            args,
            value: value.unbind(),
        })
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let value = self
            .value
            .bind(py)
            .repr()
            .map_or_else(|_| "?".to_owned(), |r| r.to_string());
        format!("Observation({:?}, {:?}, {value})", self.feature, self.args)
    }
}

/// How much of a sector's floor has been seen, in [0, 1], reported with an
/// exploration: a sector seen below the engine's `explore_coverage` may be
/// explored again. An exploration reported without one counts as complete.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct Coverage {
    /// The sector's name.
    pub sector: String,
    /// The fraction seen, in [0, 1].
    pub coverage: f64,
}

#[pymethods]
impl Coverage {
    #[new]
    fn new(sector: String, coverage: f64) -> Coverage {
        Coverage { sector, coverage }
    }

    fn __repr__(&self) -> String {
        format!("Coverage({:?}, {})", self.sector, self.coverage)
    }
}

/// What driving costs from `from_` (the robot's position, metres) to
/// places the engine knows, e.g. path lengths around walls: observation
/// locations (`"gb-1/l2"`), objects (by id) and sectors (by name), each a
/// cost in metres, finite, at least 0 and at most 1e12. The engine counts them instead of
/// straight lines while the robot stays at `from_`; a `RobotPose` elsewhere
/// makes them stale until fresh ones come.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct PathCosts {
    /// The robot's position they were measured from.
    pub from_: Point,
    /// Observation location → cost.
    pub locations: BTreeMap<String, f64>,
    /// Object id → cost.
    pub objects: BTreeMap<String, f64>,
    /// Sector name → cost.
    pub sectors: BTreeMap<String, f64>,
}

#[pymethods]
impl PathCosts {
    #[new]
    #[pyo3(signature = (from_, locations=None, objects=None, sectors=None))]
    fn new(
        from_: Point,
        locations: Option<BTreeMap<String, f64>>,
        objects: Option<BTreeMap<String, f64>>,
        sectors: Option<BTreeMap<String, f64>>,
    ) -> PathCosts {
        PathCosts {
            from_,
            locations: locations.unwrap_or_default(),
            objects: objects.unwrap_or_default(),
            sectors: sectors.unwrap_or_default(),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "PathCosts({:?}, locations={:?}, objects={:?}, sectors={:?})",
            self.from_, self.locations, self.objects, self.sectors
        )
    }
}

/// A place by kind and name: `("location", "gb-1/l2")`, `("object",
/// "gb-2")` or `("sector", "kitchen")`.
pub type PlacePair = (String, String);

/// What driving from one place to another costs, wherever the robot is
/// (path lengths round walls, a distance matrix): legs `(from_, to, cost)`,
/// each place a pair `(kind, name)` with kind `"location"`, `"object"` or
/// `"sector"`, each cost in metres, finite, at least 0 and at most 1e12. Each leg is held
/// until it is given again; one given one way stands for the way back too,
/// unless that is given. The exact tail of `lookahead` counts them where it
/// would count straight lines.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct Legs {
    /// The legs, `(from_, to, cost)`.
    pub legs: Vec<(PlacePair, PlacePair, f64)>,
}

#[pymethods]
impl Legs {
    #[new]
    fn new(legs: &Bound<'_, PyAny>) -> PyResult<Legs> {
        let type_name = |o: &Bound<'_, PyAny>| {
            o.get_type()
                .name()
                .map_or_else(|_| "?".to_owned(), |n| n.to_string())
        };
        if legs.cast::<PyString>().is_ok() {
            return Err(PyTypeError::new_err(
                "legs is an iterable of legs (from_, to, cost), not a str",
            ));
        }
        let items = legs.try_iter().map_err(|_| {
            PyTypeError::new_err(format!(
                "legs is an iterable of legs (from_, to, cost), not {}",
                type_name(legs)
            ))
        })?;
        let mut out = Vec::new();
        for (k, item) in items.enumerate() {
            let item = item?;
            let parts: Vec<Bound<'_, PyAny>> = match item.try_iter() {
                Ok(it) if item.cast::<PyString>().is_err() => it.collect::<PyResult<_>>()?,
                _ => Vec::new(),
            };
            let [from, to, cost] = parts.as_slice() else {
                return Err(PyTypeError::new_err(format!(
                    "leg {k}: a leg is (from_, to, cost), not {} {}",
                    type_name(&item),
                    item.repr()
                        .map_or_else(|_| "?".to_owned(), |r| r.to_string())
                )));
            };
            let pair = |end: &str, p: &Bound<'_, PyAny>| -> PyResult<PlacePair> {
                let bad = || {
                    PyTypeError::new_err(format!(
                        "leg {k}: {end} is a place (kind, name) of two str, not {}",
                        p.repr().map_or_else(|_| "?".to_owned(), |r| r.to_string())
                    ))
                };
                let (kind, name): (String, String) = p.extract().map_err(|_| bad())?;
                if Place::of_kind(&kind, "").is_none() {
                    return Err(PyValueError::new_err(format!(
                        "leg {k}: {end} is a place (kind, name) with kind 'location', 'object' or 'sector', not {kind:?}"
                    )));
                }
                Ok((kind, name))
            };
            let (from, to) = (pair("from_", from)?, pair("to", to)?);
            if cost.is_instance_of::<pyo3::types::PyBool>() {
                return Err(PyTypeError::new_err(format!(
                    "leg {k}: cost is a number of metres, not bool"
                )));
            }
            let cost: f64 = cost.extract().map_err(|_| {
                PyTypeError::new_err(format!(
                    "leg {k}: cost is a number of metres, not {}",
                    type_name(cost)
                ))
            })?;
            out.push((from, to, cost));
        }
        Ok(Legs { legs: out })
    }

    fn __repr__(&self) -> String {
        format!("Legs({:?})", self.legs)
    }
}

/// A graded belief about a simple feature (a detector's confidence):
/// P(feature(args) = value) = p replaces the feature's prior for the object.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct Belief {
    /// The simple feature.
    pub feature: String,
    /// Its arguments; the object's id first.
    pub args: Vec<String>,
    /// The value the probability is about (`"true"` for a boolean feature).
    pub value: String,
    /// The probability, in [0, 1].
    pub p: f64,
}

#[pymethods]
impl Belief {
    #[new]
    fn new(
        feature: String,
        args: Vec<String>,
        value: Bound<'_, PyAny>,
        p: f64,
    ) -> PyResult<Belief> {
        let value = match observed(&value)? {
            Observed::Value(v) => v,
            Observed::Undecided => {
                return Err(PyTypeError::new_err(
                    "Belief value: a belief is about a value (True, False or a string), not UNDECIDED",
                ));
            }
        };
        Ok(Belief {
            feature,
            args,
            value,
            p,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Belief({:?}, {:?}, {:?}, {})",
            self.feature, self.args, self.value, self.p
        )
    }
}

/// A reading's value: `True`, `False`, a string or `UNDECIDED`.
pub fn observed(value: &Bound<'_, PyAny>) -> PyResult<Observed> {
    if value.is_instance_of::<Undecided>() {
        return Ok(Observed::Undecided);
    }
    if let Ok(b) = value.extract::<bool>() {
        return Ok(Observed::bool(b));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(Observed::Value(s.to_str()?.to_owned()));
    }
    let ty = value
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    Err(PyTypeError::new_err(format!(
        "an observed value is True, False, a string or ferret.UNDECIDED, not {ty}"
    )))
}

/// The core percept of one Python percept object.
pub fn percept(obj: &Bound<'_, PyAny>) -> PyResult<Percept> {
    if let Ok(o) = obj.cast::<ObjectPercept>() {
        let o = o.get();
        return Ok(Percept::Object(ferret_core::ObjectPercept {
            id: o.id.clone(),
            class: o.cls.clone(),
            at: o.at.map(vec2),
            properties: o.properties.clone(),
            viewpoints: o
                .viewpoints
                .as_ref()
                .map(|v| v.iter().copied().map(vec2).collect()),
        }));
    }
    if let Ok(s) = obj.cast::<Sector>() {
        let s = s.get();
        return Ok(Percept::Sector {
            name: s.name.clone(),
            at: s.at.map_or(Vec2::ZERO, vec2),
        });
    }
    if let Ok(r) = obj.cast::<RobotPose>() {
        let r = r.get();
        return Ok(Percept::Robot {
            at: vec2((r.x, r.y)),
        });
    }
    if let Ok(o) = obj.cast::<Observation>() {
        let o = o.get();
        return Ok(Percept::Observation(ferret_core::Observation {
            feature: o.feature.clone(),
            args: o.args.clone(),
            value: observed(o.value.bind(obj.py()))?,
        }));
    }
    if let Ok(c) = obj.cast::<Coverage>() {
        let c = c.get();
        return Ok(Percept::Coverage {
            sector: c.sector.clone(),
            coverage: c.coverage,
        });
    }
    if let Ok(c) = obj.cast::<PathCosts>() {
        let c = c.get();
        let entries = |map: &BTreeMap<String, f64>, place: fn(String) -> Place| {
            map.iter()
                .map(move |(n, cost)| (place(n.clone()), *cost))
                .collect::<Vec<_>>()
        };
        let mut to = entries(&c.locations, Place::Location);
        to.extend(entries(&c.objects, Place::Object));
        to.extend(entries(&c.sectors, Place::Sector));
        return Ok(Percept::PathCosts(ferret_core::PathCosts {
            from: vec2(c.from_),
            to,
        }));
    }
    if let Ok(l) = obj.cast::<Legs>() {
        let legs = l
            .get()
            .legs
            .iter()
            .map(|((fk, fname), (tk, tname), cost)| {
                // The constructor checked the kinds.
                let from = Place::of_kind(fk, fname.as_str()).expect("a place kind");
                let to = Place::of_kind(tk, tname.as_str()).expect("a place kind");
                (from, to, *cost)
            })
            .collect();
        return Ok(Percept::PlaceCosts(ferret_core::PlaceCosts { legs }));
    }
    if let Ok(b) = obj.cast::<Belief>() {
        let b = b.get();
        return Ok(Percept::Belief {
            feature: b.feature.clone(),
            args: b.args.clone(),
            value: b.value.clone(),
            p: b.p,
        });
    }
    let ty = obj
        .get_type()
        .name()
        .map_or_else(|_| "?".to_owned(), |n| n.to_string());
    Err(PyTypeError::new_err(format!(
        "expected ObjectPercept, Sector, RobotPose, Observation, Coverage, PathCosts, Legs or Belief, not {ty}"
    )))
}

/// Whether `obj` is one percept (not a batch of them).
fn is_percept(obj: &Bound<'_, PyAny>) -> bool {
    obj.is_instance_of::<ObjectPercept>()
        || obj.is_instance_of::<Sector>()
        || obj.is_instance_of::<RobotPose>()
        || obj.is_instance_of::<Observation>()
        || obj.is_instance_of::<Coverage>()
        || obj.is_instance_of::<PathCosts>()
        || obj.is_instance_of::<Legs>()
        || obj.is_instance_of::<Belief>()
}

/// The core percepts of an iterable of Python percepts; a wrong item is a
/// `TypeError` naming its index.
pub fn percepts(items: &Bound<'_, PyAny>) -> PyResult<Vec<Percept>> {
    if items.cast::<PyString>().is_ok() || is_percept(items) {
        return Err(PyTypeError::new_err(
            "percepts: expected a list of percepts (wrap a single percept in [ ])",
        ));
    }
    let iter = items
        .try_iter()
        .map_err(|_| PyTypeError::new_err("percepts: expected an iterable of percepts"))?;
    iter.enumerate()
        .map(|(i, item)| {
            let item = item?;
            percept(&item)
                .map_err(|e| PyTypeError::new_err(format!("percept {i}: {}", e.value(item.py()))))
        })
        .collect()
}
