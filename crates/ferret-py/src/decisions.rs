//! The decisions `Engine.next_decision()` returns (`Check`, `Explore`,
//! `Found`, `Accepted`, `Failed`), converted from `ferret_core::Decision`;
//! each has `.kind`, its name as a string, so a caller may `match` on
//! either the class or the kind.

use ferret_core::{Decision, FailedKind, LeftWhy};
use pyo3::prelude::*;

use crate::percepts::{Observation, Point};

fn point(v: ferret_core::Vec2) -> Point {
    (f64::from(v.x), f64::from(v.y))
}

/// A primitive robot action with bound arguments, e.g. `move-to(gb-1/l2)`.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct RobotAction {
    /// The primitive, e.g. `"move-to"`.
    pub name: String,
    /// The arguments as names: object ids, location names, symbols, numbers.
    pub args: Vec<String>,
    /// Each argument's position `(x, y)` where it has one (an object or a
    /// location whose object's position is known), else None.
    pub at: Vec<Option<Point>>,
}

#[pymethods]
impl RobotAction {
    fn __repr__(&self) -> String {
        format!("RobotAction({:?}, {:?})", self.name, self.args)
    }

    fn __str__(&self) -> String {
        format!("{}({})", self.name, self.args.join(", "))
    }
}

/// Check one undecided simple feature of a candidate: execute
/// `robot_actions`, then `engine.report(check.action, [check.answer(value)])`.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Check {
    /// `"check"`.
    pub kind: &'static str,
    /// The action id to report under.
    pub action: u32,
    /// The candidate object's id.
    pub candidate: String,
    /// The chosen undecided feature of the query, e.g. `"marked(gb-1)"`.
    pub feature: String,
    /// The chain of sub-features down to the simple feature checked.
    pub path: Vec<String>,
    /// The simple feature instance checked, e.g. `"observed-mark(gb-1, gb-1/l1)"`.
    pub leaf: String,
    /// The simple feature's name, e.g. `"observed-mark"`.
    pub simple_feature: String,
    /// Its arguments as names, as an `Observation` names them.
    pub args: Vec<String>,
    /// The observation-action template instantiated.
    pub template: String,
    /// The robot actions to execute, in order.
    pub robot_actions: Vec<RobotAction>,
    /// The declared cost of the robot actions (travel excluded).
    pub cost: f64,
    /// Where this fact was read before (prefer another place), metres.
    pub tried_from: Vec<Point>,
}

#[pymethods]
impl Check {
    /// The observation that answers this check: `value` is `True`, `False`,
    /// a value name or `ferret.UNDECIDED` when the look could not decide.
    fn answer(&self, value: Bound<'_, PyAny>) -> PyResult<Observation> {
        crate::percepts::observed(&value)?;
        Ok(Observation {
            feature: self.simple_feature.clone(),
            args: self.args.clone(),
            value: value.unbind(),
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "Check(action={}, candidate={:?}, leaf={:?}, template={:?})",
            self.action, self.candidate, self.leaf, self.template
        )
    }
}

/// No candidate can be checked: explore `sector` at `at`, then report,
/// with a `Coverage` percept if the robot measures how much it saw.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Explore {
    /// `"explore"`.
    pub kind: &'static str,
    /// The action id to report under.
    pub action: u32,
    /// The sector's name.
    pub sector: String,
    /// Where to go.
    pub at: Point,
    /// The fraction of the sector seen so far (0 before the first visit).
    pub coverage: f64,
    /// How many explorations of it were reported before.
    pub visits: u32,
}

#[pymethods]
impl Explore {
    fn __repr__(&self) -> String {
        format!(
            "Explore(action={}, sector={:?}, at={:?}, coverage={}, visits={})",
            self.action, self.sector, self.at, self.coverage, self.visits
        )
    }
}

/// The answer: `object` completely matches the query.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Found {
    /// `"found"`.
    pub kind: &'static str,
    /// The object's id.
    pub object: String,
    /// P(the object is a complete match), every reading weighed by its
    /// sensor model (1 under `checks="perfect"`).
    pub confidence: f64,
    /// The action that was in flight and is now cancelled, if any.
    pub cancelled: Option<u32>,
}

#[pymethods]
impl Found {
    fn __repr__(&self) -> String {
        format!(
            "Found(object={:?}, confidence={})",
            self.object, self.confidence
        )
    }
}

/// An answer the strategy accepted without verifying it.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Accepted {
    /// `"accepted"`.
    pub kind: &'static str,
    /// The object's id.
    pub object: String,
    /// Its probability when accepted.
    pub confidence: f64,
}

#[pymethods]
impl Accepted {
    fn __repr__(&self) -> String {
        format!(
            "Accepted(object={:?}, confidence={})",
            self.object, self.confidence
        )
    }
}

/// A candidate left when the search failed.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone)]
pub struct LeftCandidate {
    /// The object's id.
    pub object: String,
    /// P(it is a complete match).
    pub p: f64,
    /// Why it was not checked further: `"decisive"`, `"below-floor"` or `"exhausted"`.
    pub why: &'static str,
}

#[pymethods]
impl LeftCandidate {
    fn __repr__(&self) -> String {
        format!(
            "LeftCandidate({:?}, p={}, why={:?})",
            self.object, self.p, self.why
        )
    }
}

/// The search ended without an answer.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Failed {
    /// `"failed"`.
    pub kind: &'static str,
    /// Why: `"no-candidate"`, `"undecidable"` or `"gave-up"`.
    pub reason: &'static str,
    /// The candidates left, in perception order.
    pub left: Vec<LeftCandidate>,
}

#[pymethods]
impl Failed {
    fn __repr__(&self) -> String {
        format!("Failed(reason={:?}, left={})", self.reason, self.left.len())
    }
}

/// The reason word of a failure.
pub fn failed_reason(kind: FailedKind) -> &'static str {
    match kind {
        FailedKind::NoCandidate => "no-candidate",
        FailedKind::Undecidable => "undecidable",
        FailedKind::GaveUp => "gave-up",
    }
}

fn left_why(why: LeftWhy) -> &'static str {
    match why {
        LeftWhy::Decisive => "decisive",
        LeftWhy::BelowFloor => "below-floor",
        LeftWhy::Exhausted => "exhausted",
    }
}

/// The Python object of a core failure.
pub fn failed(f: &ferret_core::Failed) -> Failed {
    Failed {
        kind: "failed",
        reason: failed_reason(f.kind),
        left: f
            .left
            .iter()
            .map(|l| LeftCandidate {
                object: l.object.clone(),
                p: l.p,
                why: left_why(l.why),
            })
            .collect(),
    }
}

/// The Python object of a core decision.
pub fn decision(py: Python<'_>, d: Decision) -> PyResult<Py<PyAny>> {
    Ok(match d {
        Decision::Check(c) => Py::new(
            py,
            Check {
                kind: "check",
                action: c.action.0,
                robot_actions: c
                    .robot_actions
                    .iter()
                    .map(|a| RobotAction {
                        name: a.name.clone(),
                        args: a.args.iter().map(ToString::to_string).collect(),
                        at: a.args.iter().map(|x| x.position().map(point)).collect(),
                    })
                    .collect(),
                candidate: c.candidate,
                feature: c.feature,
                path: c.path,
                leaf: c.leaf,
                simple_feature: c.simple_feature,
                args: c.args,
                template: c.template,
                cost: c.cost,
                tried_from: c.tried_from.into_iter().map(point).collect(),
            },
        )?
        .into_any(),
        Decision::Explore(e) => Py::new(
            py,
            Explore {
                kind: "explore",
                action: e.action.0,
                sector: e.sector,
                at: point(e.at),
                coverage: e.coverage,
                visits: e.visits,
            },
        )?
        .into_any(),
        Decision::Found(f) => Py::new(
            py,
            Found {
                kind: "found",
                object: f.object,
                confidence: f.confidence,
                cancelled: f.cancelled.map(|a| a.0),
            },
        )?
        .into_any(),
        Decision::Accepted(a) => Py::new(
            py,
            Accepted {
                kind: "accepted",
                object: a.object,
                confidence: a.confidence,
            },
        )?
        .into_any(),
        Decision::Failed(f) => Py::new(py, failed(&f))?.into_any(),
    })
}
