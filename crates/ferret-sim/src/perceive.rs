//! Perception: what the camera and the nose of one episode perceive from
//! where the robot stands, with the episode's sensor noise and a cache of
//! line of sight through walls.

use std::collections::BTreeMap;

use ferret_core::{Check, ObjectPercept, Observed, Percept};
use ferret_lang::model::FeatureKind;
use glam::Vec2;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::event::{SimEvent, xy};
use crate::relations::holds;
use crate::scenario::Scenario;
use crate::sight::{angle_between, mark_faces, segment_hits_disc};
use crate::spec::{ObjectSpec, Sensing};

/// Mixed into the episode seed so that the world's noise and the engine's
/// tie-breaks, both ChaCha8 streams, are not the same stream.
const WORLD_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// Where the robot stands and looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Pose {
    /// Its position, metres.
    pub pos: Vec2,
    /// The map cell it is on.
    pub cell: u32,
    /// Its heading, radians.
    pub heading: f32,
}

/// What the camera does while perceiving.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum View {
    /// Driving: the field of view around the heading.
    Driving,
    /// Looking at something: the field of view around the heading, after
    /// turning towards it.
    Looking,
    /// Turning on the spot: all around.
    Around,
}

impl View {
    fn label(self) -> &'static str {
        match self {
            View::Driving => "driving",
            View::Looking => "looking",
            View::Around => "looking-around",
        }
    }
}

/// When and where an object was first perceived.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sighting {
    /// The decision during whose execution it was perceived, counted from 1
    /// (0: at the start, before any decision).
    pub decision: u32,
    /// Checks reported before it was perceived.
    pub observation: u32,
    /// Where the robot was.
    pub robot: Vec2,
}
/// The senses of one episode: they own the only source of sensor noise, a
/// [`ChaCha8Rng`] seeded from the episode seed, and remember what was
/// perceived when.
pub(crate) struct Senses<'s> {
    scenario: &'s Scenario,
    rng: ChaCha8Rng,
    record: bool,
    /// The decision being executed and the checks reported before it.
    step: (u32, u32),
    first_seen: Vec<Option<Sighting>>,
    /// Objects the vision system will never detect in this episode.
    undetectable: Vec<bool>,
    /// Line of sight through walls from cell centre to object: 0 unknown, 1 clear, 2 blocked.
    los: Vec<u8>,
    /// When recording: the truth of each fact sensed, by its name as the
    /// engine writes it (`feature(arg, ...)`); `None` when two readings of
    /// it sensed different truths (a mark seen from two poses, one each
    /// side of its window), so that no reading is labelled wrongly.
    truths: BTreeMap<String, Option<String>>,
}

impl<'s> Senses<'s> {
    /// The senses for an episode of `scenario` with `seed`; `record`: log
    /// detections and readings as [`SimEvent`]s.
    pub(crate) fn new(scenario: &'s Scenario, seed: u64, record: bool) -> Senses<'s> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ WORLD_SEED_MIX);
        let miss = scenario.sensors.camera.miss_object;
        let undetectable = scenario
            .objects
            .iter()
            .map(|_| rng.random::<f64>() < miss)
            .collect();
        Senses {
            scenario,
            rng,
            record,
            step: (0, 0),
            first_seen: vec![None; scenario.objects.len()],
            undetectable,
            los: vec![0; scenario.map.len() * scenario.objects.len()],
            truths: BTreeMap::new(),
        }
    }

    /// The truth of every fact sensed so far whose readings all sensed the
    /// same truth, by fact name (recorded only when logging).
    pub(crate) fn truths(&self) -> impl Iterator<Item = (&str, &str)> {
        self.truths
            .iter()
            .filter_map(|(f, t)| Some((f.as_str(), t.as_deref()?)))
    }

    fn note_truth(&mut self, feature: &str, args: &[String], truth: Option<String>) {
        if !self.record {
            return;
        }
        let Some(truth) = truth else {
            return;
        };
        let fact = format!("{feature}({})", args.join(", "));
        self.truths
            .entry(fact)
            .and_modify(|t| {
                if t.as_ref() != Some(&truth) {
                    *t = None;
                }
            })
            .or_insert(Some(truth));
    }

    /// When each object (in scenario order) was first perceived, if it was.
    pub(crate) fn sightings(&self) -> &[Option<Sighting>] {
        &self.first_seen
    }

    /// The decision being executed (from 1) and the checks reported before it.
    pub(crate) fn set_step(&mut self, decisions: u32, observations: u32) {
        self.step = (decisions, observations);
    }

    /// One camera frame: every object not yet perceived that is in view,
    /// in range and not occluded is detected with the distance-dependent
    /// probability; detections become object percepts.
    pub(crate) fn perceive(
        &mut self,
        at: Pose,
        view: View,
        out: &mut Vec<Percept>,
        events: &mut Vec<SimEvent>,
    ) {
        let mut robot_sent = false;
        for k in 0..self.scenario.objects.len() {
            if self.first_seen[k].is_some() || self.undetectable[k] || !self.in_view(at, k, view) {
                continue;
            }
            let o = &self.scenario.objects[k];
            let cam = &self.scenario.sensors.camera;
            let d = at.pos.distance(o.at);
            let p = cam.detect_near + (cam.detect_far - cam.detect_near) * f64::from(d / cam.range);
            if !self.chance(p) {
                continue;
            }
            if !robot_sent {
                out.push(Percept::Robot { at: at.pos });
                robot_sent = true;
            }
            self.first_seen[k] = Some(Sighting {
                decision: self.step.0,
                observation: self.step.1,
                robot: at.pos,
            });
            let percept = self.detection(k);
            if self.record {
                events.push(SimEvent::Detected {
                    object: o.id.clone(),
                    class: o.class.clone(),
                    at: xy(o.at),
                    robot: xy(at.pos),
                    distance: d,
                    during: view.label(),
                    properties: percept.properties.clone(),
                });
            }
            out.push(Percept::Object(percept));
        }
    }

    /// The object percept of a detection, with the camera-read properties.
    fn detection(&mut self, k: usize) -> ObjectPercept {
        let s = self.scenario;
        let o = &s.objects[k];
        let mut percept = ObjectPercept::new(o.id.clone(), o.class.clone()).at(o.at);
        for (feature, rule) in &s.sensing {
            let Sensing::Camera { property } = rule else {
                continue;
            };
            if !is_unary(s, feature) {
                continue;
            }
            if let Some(v) = self.camera_value(o, feature, property) {
                percept.properties.push((feature.clone(), v));
                let truth = o.properties.get(property).cloned();
                self.note_truth(feature, std::slice::from_ref(&o.id), truth);
            }
        }
        percept
    }

    /// Whether object `k` would be in view looking around from `at`: in
    /// range, no wall and no other object in between.
    pub(crate) fn sees(&mut self, at: Pose, k: usize) -> bool {
        self.in_view(at, k, View::Around)
    }

    /// Whether object `k` is in the camera's view from where the robot stands.
    fn in_view(&mut self, at: Pose, k: usize, view: View) -> bool {
        let o = &self.scenario.objects[k];
        let cam = &self.scenario.sensors.camera;
        let d = o.at - at.pos;
        if d.length() > cam.range {
            return false;
        }
        if view != View::Around && d.length_squared() > 1e-12 {
            let off = angle_between(d.to_angle(), at.heading);
            if off > cam.fov / 2.0 {
                return false;
            }
        }
        self.clear_view(at, k)
    }

    /// Line of sight from the robot to object `k`: no wall and no other
    /// object's disc in between.
    fn clear_view(&mut self, at: Pose, k: usize) -> bool {
        let s = self.scenario;
        let o = &s.objects[k];
        if !self.walls_clear(at, k) {
            return false;
        }
        !s.objects
            .iter()
            .enumerate()
            .any(|(j, other)| j != k && blocks(at.pos, o.at, other))
    }

    fn walls_clear(&mut self, at: Pose, k: usize) -> bool {
        let s = self.scenario;
        let object = s.objects[k].at;
        let centred = s.map.centre(at.cell as usize) == at.pos;
        if !centred {
            return s.map.line_of_sight(at.pos, object);
        }
        let slot = at.cell as usize * s.objects.len() + k;
        match self.los[slot] {
            1 => true,
            2 => false,
            _ => {
                let clear = s.map.line_of_sight(at.pos, object);
                self.los[slot] = if clear { 1 } else { 2 };
                clear
            }
        }
    }

    fn chance(&mut self, p: f64) -> bool {
        self.rng.random::<f64>() < p
    }

    /// A camera reading of `property` for `feature`: the true value, or with
    /// probability `misclassify` another of the feature's values; `None`
    /// when the true value is not one the domain knows.
    fn camera_value(&mut self, o: &ObjectSpec, feature: &str, property: &str) -> Option<String> {
        let p = self.scenario.sensors.camera.misclassify;
        self.noisy_value(o, feature, property, p)
    }

    fn noisy_value(
        &mut self,
        o: &ObjectSpec,
        feature: &str,
        property: &str,
        wrong: f64,
    ) -> Option<String> {
        let values = values_of(self.scenario, feature)?;
        let truth = o.properties.get(property)?;
        let t = values.iter().position(|v| v == truth)?;
        if values.len() > 1 && self.chance(wrong) {
            let mut i = self.rng.random_range(0..values.len() - 1);
            if i >= t {
                i += 1;
            }
            return Some(values[i].clone());
        }
        Some(truth.clone())
    }

    /// The observation of the checked feature, from where the robot stands.
    pub(crate) fn read(&mut self, at: Pose, check: &Check, events: &mut Vec<SimEvent>) -> Observed {
        let s = self.scenario;
        let id = check.args.first().map(String::as_str).unwrap_or_default();
        let (value, why, truth) = match (
            s.sensing.get(&check.simple_feature),
            s.objects.iter().position(|o| o.id == id),
        ) {
            (Some(rule), Some(k)) => self.sense(at, rule, check, k),
            (None, _) => (None, "no sensing rule".to_owned(), None),
            (_, None) => (None, "no such object".to_owned(), None),
        };
        self.note_truth(&check.simple_feature, &check.args, truth);
        if self.record {
            events.push(SimEvent::Reading {
                action: check.action.0,
                feature: check.simple_feature.clone(),
                args: check.args.clone(),
                value: value.clone(),
                why,
            });
        }
        value.map_or(Observed::Undecided, Observed::Value)
    }

    /// The reading of `check` by `rule` from `at`: the value (`None`:
    /// undecided), why, and the truth of what the sensor was pointed at
    /// (the value a perfect sensor would have read from there).
    fn sense(&mut self, at: Pose, rule: &Sensing, check: &Check, k: usize) -> Sensed {
        let s = self.scenario;
        let o = &s.objects[k];
        let feature = check.simple_feature.as_str();
        match rule {
            Sensing::Camera { property } => {
                let truth = o.properties.get(property).cloned();
                if !self.in_view(at, k, View::Around) {
                    return (None, "not in sight".into(), truth);
                }
                let v = self.camera_value(o, feature, property);
                let why = if v.is_some() {
                    "seen"
                } else {
                    "value unknown to the domain"
                };
                (v, why.into(), truth)
            }
            Sensing::CameraEquals { property, value } => {
                let truth = o.properties.get(property).is_some_and(|p| p == value);
                if !self.in_view(at, k, View::Around) {
                    return (None, "not in sight".into(), Some(bool_value(truth)));
                }
                let flip = self.chance(s.sensors.camera.misclassify);
                (
                    Some(bool_value(truth != flip)),
                    "seen".into(),
                    Some(bool_value(truth)),
                )
            }
            Sensing::Mark => self.sense_mark(at, k),
            Sensing::Relation {
                relation,
                symmetric,
            } => {
                let to = check.args.get(1).map(String::as_str).unwrap_or_default();
                let truth = holds(&s.relations, relation, *symmetric, &o.id, to);
                if !self.in_view(at, k, View::Around) {
                    return (None, "not in sight".into(), Some(bool_value(truth)));
                }
                let flip = self.chance(s.sensors.camera.misclassify);
                (
                    Some(bool_value(truth != flip)),
                    "seen".into(),
                    Some(bool_value(truth)),
                )
            }
            Sensing::Nose { property } => {
                let truth = o.properties.get(property).cloned();
                let nose = &s.sensors.nose;
                if at.pos.distance(o.at) > nose.reach + o.radius {
                    return (None, "out of reach".into(), truth);
                }
                if self.chance(nose.undecided) {
                    return (None, "undetermined reading".into(), truth);
                }
                let wrong = 1.0 - nose.accuracy;
                let v = self.noisy_value(o, feature, property, wrong);
                let why = if v.is_some() {
                    "smelled"
                } else {
                    "smell unknown to the domain"
                };
                (v, why.into(), truth)
            }
        }
    }

    /// The mark detector: u when the object is out of sight; otherwise the
    /// mark is seen when the marked side faces the robot (within the
    /// angular window), unless missed, or by a false positive. The truth
    /// is whether the mark faces the robot.
    fn sense_mark(&mut self, at: Pose, k: usize) -> Sensed {
        let o = &self.scenario.objects[k];
        let cam = &self.scenario.sensors.camera;
        let facing = o
            .mark
            .is_some_and(|m| mark_faces(o.at, m, at.pos, cam.mark_window));
        let truth = Some(bool_value(facing));
        if !self.in_view(at, k, View::Around) {
            return (None, "occluded or out of range".into(), truth);
        }
        let (miss, fp) = (cam.mark_miss, cam.mark_false_positive);
        if facing {
            let seen = !self.chance(miss);
            let why = if seen {
                "mark faces the robot"
            } else {
                "mark in view but missed"
            };
            (Some(bool_value(seen)), why.into(), truth)
        } else {
            let seen = self.chance(fp);
            let why = match (seen, o.mark.is_some()) {
                (true, _) => "false positive",
                (false, true) => "mark faces away",
                (false, false) => "no mark",
            };
            (Some(bool_value(seen)), why.into(), truth)
        }
    }
}

/// A reading: the value (`None`: undecided), why, and the truth sensed.
type Sensed = (Option<String>, String, Option<String>);

fn bool_value(b: bool) -> String {
    if b { "true" } else { "false" }.to_owned()
}

fn is_unary(s: &Scenario, feature: &str) -> bool {
    s.domain
        .feature_id(feature)
        .is_some_and(|id| s.domain.feature(id).params().len() == 1)
}

fn values_of<'d>(s: &'d Scenario, feature: &str) -> Option<&'d [String]> {
    let id = s.domain.feature_id(feature)?;
    match &s.domain.feature(id).kind() {
        FeatureKind::Simple(f) => Some(f.values()),
        FeatureKind::Complex(_) => None,
    }
}

/// Whether `other`'s disc lies across the segment from `a` to `b` (strictly
/// between the ends).
fn blocks(a: Vec2, b: Vec2, other: &ObjectSpec) -> bool {
    segment_hits_disc(a, b, other.at, other.radius)
}
