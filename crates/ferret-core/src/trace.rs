//! The decision trace: one record per event, serialisable as JSON lines.
//!
//! These records are the engine's report to the outside world (the data of
//! the paper's Figure 3 chart), built from engine state at the moment of the
//! event; they are plain data, separate from the engine's internals.

use serde::Serialize;

use crate::decision::Decision;
use crate::truth::Truth;

/// One event of a search.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "event", rename_all = "kebab-case")]
pub enum TraceEvent {
    /// Percepts were applied.
    Perceived {
        /// Decisions made so far.
        step: u32,
        /// Objects perceived for the first time.
        new_objects: Vec<String>,
        /// Those of them that became candidates, with their P(c).
        new_candidates: Vec<CandidateRecord>,
        /// Candidates that stopped being candidates (eliminated or matched).
        decided: Vec<CandidateRecord>,
        /// Node evaluations the percepts caused.
        evaluations: u64,
    },
    /// The engine chose what to do.
    Decided {
        /// This decision's number, from 1.
        step: u32,
        /// Observations (checks) reported before it: the x-axis of Figure 3.
        observation: u32,
        /// In perception order, the candidates whose record (P(c), truth,
        /// checkable) may have changed since the previous `Decided` event
        /// (the first lists them all): those whose tree changed, and every
        /// one when a unique target's odds sum moved (every share moves
        /// with it). Every candidate with
        /// [`crate::EngineConfig::trace_all_candidates`].
        candidates: Vec<CandidateRecord>,
        /// What was decided.
        decision: DecisionRecord,
        /// Why: the strategy, its scores and how ties were broken.
        reason: String,
    },
    /// A check was reported.
    Checked {
        /// Decisions made so far.
        step: u32,
        /// The action.
        action: u32,
        /// This observation's number, from 1.
        observation: u32,
        /// The candidate.
        candidate: String,
        /// The simple feature checked.
        leaf: String,
        /// Its result.
        result: Truth,
        /// P(the simple feature holds | its readings) afterwards: with
        /// perfect checks 1 or 0 once read; under noisy checks the
        /// posterior that the thresholds decide on.
        posterior: f64,
        /// Decided readings of it so far.
        readings: u32,
        /// Table 1 upwards: each enclosing feature and its truth after folding.
        folded: Vec<FeatureRecord>,
        /// The candidate's P(c) afterwards (for a unique target, its share).
        p: f64,
        /// The candidate's truth afterwards.
        truth: Truth,
    },
    /// An exploration was reported done.
    Explored {
        /// Decisions made so far.
        step: u32,
        /// The action.
        action: u32,
        /// The sector, now visited.
        sector: String,
        /// The fraction of its floor seen so far: as reported with the
        /// exploration, 1 when none was reported.
        coverage: f64,
    },
    /// A reading was taken in: a check's observation, or a property that
    /// came with a perceived object (read in passing). One per reading,
    /// whether or not it changed anything, so that the sensor models can
    /// be estimated from logged runs (`ferret calibrate`).
    Read {
        /// Decisions made so far.
        step: u32,
        /// The observation-action template whose sensor took it.
        template: String,
        /// The fact read, e.g. `observed-mark(gb-1, gb-1/l2)`.
        fact: String,
        /// The value read; `None` for undecided (u).
        value: Option<String>,
        /// Metres from the robot to the object the fact is about, when
        /// both are known (the distance the sensor model's bands use).
        distance: Option<f64>,
        /// Whether it came with a perceived object rather than as an
        /// observation.
        passing: bool,
    },
}

impl TraceEvent {
    /// Decisions made before the event.
    pub fn step(&self) -> u32 {
        match self {
            TraceEvent::Perceived { step, .. }
            | TraceEvent::Decided { step, .. }
            | TraceEvent::Checked { step, .. }
            | TraceEvent::Explored { step, .. }
            | TraceEvent::Read { step, .. } => *step,
        }
    }

    /// The event as one line of JSON (no trailing newline).
    pub fn to_json_line(&self) -> String {
        // Serialising plain data with string keys cannot fail.
        serde_json::to_string(self).unwrap_or_default()
    }
}

/// A candidate and its probability at one moment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CandidateRecord {
    /// The object's id.
    pub object: String,
    /// P(c), Eq. (1).
    pub p: f64,
    /// Its truth: u while a candidate, 1 when matched, 0 when eliminated.
    pub truth: Truth,
    /// Whether it can still be checked (false once every undecided feature
    /// has used up its tries).
    pub checkable: bool,
}

/// A feature's truth at one moment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FeatureRecord {
    /// The feature's label.
    pub feature: String,
    /// Its truth.
    pub truth: Truth,
    /// Its probability.
    pub p: f64,
}

/// A decision, in trace form.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum DecisionRecord {
    /// A check.
    Check {
        /// The action id.
        action: u32,
        /// The candidate.
        candidate: String,
        /// The query feature chosen.
        feature: String,
        /// The chain of sub-features down to the leaf.
        path: Vec<String>,
        /// The simple feature checked and its arguments, as an observation names them.
        simple_feature: String,
        /// The arguments (object id first, then e.g. a location name).
        args: Vec<String>,
        /// The robot actions, written out.
        robot_actions: Vec<String>,
    },
    /// An exploration.
    Explore {
        /// The action id.
        action: u32,
        /// The sector.
        sector: String,
    },
    /// The answer.
    Found {
        /// The object.
        object: String,
        /// P(it is a complete match) ([`crate::Found::confidence`]).
        confidence: f64,
    },
    /// A candidate was answered unverified.
    Accepted {
        /// The object.
        object: String,
        /// Its P(c).
        p: f64,
    },
    /// The search failed.
    Failed {
        /// Why, in words.
        reason: String,
    },
}

/// A decision in trace form, as the engine's `Decided` event writes it: so
/// that whoever holds a [`Decision`] without the trace (a session log fed by
/// a server) words it the same way.
impl From<&Decision> for DecisionRecord {
    fn from(d: &Decision) -> DecisionRecord {
        match d {
            Decision::Check(c) => DecisionRecord::Check {
                action: c.action.0,
                candidate: c.candidate.clone(),
                feature: c.feature.clone(),
                path: c.path.clone(),
                simple_feature: c.simple_feature.clone(),
                args: c.args.clone(),
                robot_actions: c.robot_actions.iter().map(|a| a.to_string()).collect(),
            },
            Decision::Explore(e) => DecisionRecord::Explore {
                action: e.action.0,
                sector: e.sector.clone(),
            },
            Decision::Found(f) => DecisionRecord::Found {
                object: f.object.clone(),
                confidence: f.confidence,
            },
            Decision::Accepted(a) => DecisionRecord::Accepted {
                object: a.object.clone(),
                p: a.confidence,
            },
            Decision::Failed(f) => DecisionRecord::Failed {
                reason: f.kind.name().to_owned(),
            },
        }
    }
}
