//! The simulator's own event records, and the episode log that interleaves
//! them with the engine's [`TraceEvent`]s.

use ferret_core::TraceEvent;
use glam::Vec2;
use serde::Serialize;

/// Something the simulated world did or sensed.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "kebab-case")]
pub enum SimEvent {
    /// The episode began.
    Start {
        /// The robot's start, metres.
        at: [f32; 2],
        /// Its heading, degrees.
        heading: f32,
        /// The sectors announced to the engine.
        sectors: Vec<String>,
    },
    /// A robot primitive was executed for an engine action.
    Executed {
        /// The engine's action id.
        action: u32,
        /// The primitive with its arguments, e.g. `move-to(gb-1/l1)`.
        primitive: String,
    },
    /// The robot drove.
    Moved {
        /// Where it started.
        from: [f32; 2],
        /// Where it stopped (the reachable cell nearest the goal).
        to: [f32; 2],
        /// The goal it was sent to.
        goal: [f32; 2],
        /// Path length, metres.
        length: f32,
        /// Time taken at the robot's speed, seconds.
        time: f32,
    },
    /// An object was detected for the first time.
    Detected {
        /// The object.
        object: String,
        /// Its class.
        class: String,
        /// Its position.
        at: [f32; 2],
        /// Where the robot was.
        robot: [f32; 2],
        /// Distance, metres.
        distance: f32,
        /// What the camera was doing: `driving`, `looking` or `looking-around`.
        during: &'static str,
        /// The properties reported with it (possibly misclassified).
        properties: Vec<(String, String)>,
    },
    /// One leg of a coverage exploration ended: the robot looked around
    /// at a viewpoint of the sector's plan (`"event": "leg"`; the engine's
    /// own `explored` event follows the report).
    Leg {
        /// The engine's action id.
        action: u32,
        /// The sector.
        sector: String,
        /// Which leg of this sector's exploration, from 1.
        leg: u32,
        /// The viewpoints in the sector's plan.
        viewpoints: u32,
        /// Where the robot looked around.
        at: [f32; 2],
        /// The fraction of the sector's visible floor seen so far by
        /// look-arounds, reported to the engine.
        coverage: f64,
    },
    /// A sensor reading answering a check.
    Reading {
        /// The engine's action id.
        action: u32,
        /// The simple feature.
        feature: String,
        /// Its arguments.
        args: Vec<String>,
        /// The value reported; `None` for undecided (u).
        value: Option<String>,
        /// Why, in words (e.g. `mark faces away`, `occluded`, `out of reach`).
        why: String,
    },
    /// The ground truth of the facts sensed in the episode, written once at
    /// its end: the labels of a labelled run (`ferret calibrate`).
    Truth {
        /// Each fact sensed, with the value a perfect sensor would have
        /// read where the robot stood. A fact whose readings sensed
        /// different truths (a mark read from both sides of its window)
        /// is left out.
        facts: Vec<FactTruth>,
    },
}

/// The truth of one fact.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FactTruth {
    /// The fact, as the engine's `read` records name it:
    /// `observed-mark(gb-1, gb-1/l2)`.
    pub fact: String,
    /// Its true value.
    pub value: String,
}

/// One entry of an episode's log: an engine event or a simulator event, in
/// the order they happened.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum LogEvent {
    /// From the engine's trace.
    Engine(TraceEvent),
    /// From the simulator.
    Sim(SimEvent),
}

impl LogEvent {
    /// The event as one line of JSON (no trailing newline).
    pub fn to_json_line(&self) -> String {
        match self {
            LogEvent::Engine(e) => e.to_json_line(),
            // Plain data with string keys: serialising cannot fail.
            LogEvent::Sim(e) => serde_json::to_string(e).unwrap_or_default(),
        }
    }
}

/// `[x, y]`, for output.
pub(crate) fn xy(p: Vec2) -> [f32; 2] {
    [p.x, p.y]
}
