//! The simulated world: the robot, its camera and nose, executing the robot
//! actions the engine asks for and reporting what the sensors perceive.

use ferret_core::{
    ActionArg, Check, Explore, ObjectPercept, Observation, Observed, Percept, RobotAction,
};
use ferret_lang::model::FeatureKind;
use glam::Vec2;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

use crate::event::{SimEvent, xy};
use crate::map::PathCache;
use crate::scenario::{ObjectSpec, Scenario, Sensing};

/// Mixed into the episode seed so that the world's noise and the engine's
/// tie-breaks, both ChaCha8 streams, are not the same stream.
const WORLD_SEED_MIX: u64 = 0x9E37_79B9_7F4A_7C15;

/// How close `approach` drives to an object when its cell's neighbours are
/// out of the nose's reach: this fraction of the reach from its edge.
pub(crate) const APPROACH_FRACTION: f32 = 0.9;

/// What the camera does while perceiving.
#[derive(Clone, Copy, Debug, PartialEq)]
enum View {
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

/// The simulated world of one episode: it owns the robot's state and the
/// only source of sensor noise, a [`ChaCha8Rng`] seeded from the episode seed.
///
/// The world is passive: it executes the robot actions of the engine's
/// decisions ([`World::execute_check`], [`World::execute_explore`]) and
/// returns percepts for [`ferret_core::Engine::report`]; it never decides
/// anything.
pub struct World<'s> {
    scenario: &'s Scenario,
    rng: ChaCha8Rng,
    pos: Vec2,
    cell: u32,
    heading: f32,
    step: (u32, u32),
    first_seen: Vec<Option<Sighting>>,
    trajectory: Vec<Vec2>,
    path_length: f64,
    action_cost: f64,
    record: bool,
    events: Vec<SimEvent>,
    /// Objects the vision system will never detect in this episode.
    undetectable: Vec<bool>,
    /// Line of sight through walls from cell centre to object: 0 unknown, 1 clear, 2 blocked.
    los: Vec<u8>,
    /// This episode's A* paths.
    paths: PathCache,
}

impl<'s> World<'s> {
    /// A world for `scenario` with the robot at its start. `record` keeps
    /// the simulator's event log ([`World::take_events`]).
    pub fn new(scenario: &'s Scenario, seed: u64, record: bool) -> World<'s> {
        let start = scenario.robot.start;
        let cell = scenario.map.index_of(start).map_or(0, |c| c as u32);
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ WORLD_SEED_MIX);
        let miss = scenario.sensors.camera.miss_object;
        let undetectable = scenario
            .objects
            .iter()
            .map(|_| rng.random::<f64>() < miss)
            .collect();
        World {
            scenario,
            rng,
            undetectable,
            pos: start,
            cell,
            heading: scenario.robot.heading,
            step: (0, 0),
            first_seen: vec![None; scenario.objects.len()],
            trajectory: vec![start],
            path_length: 0.0,
            action_cost: 0.0,
            record,
            events: Vec::new(),
            los: vec![0; scenario.map.len() * scenario.objects.len()],
            paths: PathCache::default(),
        }
    }

    /// The scenario.
    pub fn scenario(&self) -> &'s Scenario {
        self.scenario
    }

    /// The robot's position.
    pub fn position(&self) -> Vec2 {
        self.pos
    }

    /// The robot's heading, radians.
    pub fn heading(&self) -> f32 {
        self.heading
    }

    /// Every position the robot passed through, from the start.
    pub fn trajectory(&self) -> &[Vec2] {
        &self.trajectory
    }

    /// Metres driven so far.
    pub fn path_length(&self) -> f64 {
        self.path_length
    }

    /// The declared costs of the primitives executed so far.
    pub fn action_cost(&self) -> f64 {
        self.action_cost
    }

    /// When each object (in scenario order) was first perceived, if it was.
    pub fn sightings(&self) -> &[Option<Sighting>] {
        &self.first_seen
    }

    /// Tells the world which decision it is executing (from 1) and how many
    /// checks were reported before it, for [`Sighting`]s.
    pub fn set_step(&mut self, decisions: u32, observations: u32) {
        self.step = (decisions, observations);
    }

    /// Takes the simulator events recorded so far.
    pub fn take_events(&mut self) -> Vec<SimEvent> {
        std::mem::take(&mut self.events)
    }

    /// The percepts at the start: the robot's pose, the sectors, and what
    /// the robot sees looking around where it stands.
    pub fn start(&mut self) -> Vec<Percept> {
        let mut out = vec![Percept::Robot { at: self.pos }];
        out.extend(self.scenario.sectors.iter().map(|s| Percept::Sector {
            name: s.name.clone(),
            at: s.at,
        }));
        if self.record {
            self.events.push(SimEvent::Start {
                at: xy(self.pos),
                heading: self.heading.to_degrees(),
                sectors: self
                    .scenario
                    .sectors
                    .iter()
                    .map(|s| s.name.clone())
                    .collect(),
            });
        }
        self.perceive(View::Around, &mut out);
        out
    }

    /// Executes the robot actions of `check`, then reads the checked
    /// feature with the scenario's sensing rule. Returns every percept:
    /// objects perceived on the way, the robot's pose, and the observation.
    pub fn execute_check(&mut self, check: &Check) -> Vec<Percept> {
        let mut out = Vec::new();
        for action in &check.robot_actions {
            self.execute(check.action.0, action, &mut out);
        }
        out.push(Percept::Robot { at: self.pos });
        let value = self.read(check);
        out.push(Percept::Observation(Observation {
            feature: check.simple_feature.clone(),
            args: check.args.clone(),
            value,
        }));
        out
    }

    /// Explores a sector: drives there and looks around.
    pub fn execute_explore(&mut self, explore: &Explore) -> Vec<Percept> {
        let mut out = Vec::new();
        let id = explore.action.0;
        self.log_executed(id, || format!("move-to({})", explore.sector));
        self.drive_to(explore.at, false, &mut out);
        self.log_executed(id, || "look-around()".to_owned());
        self.perceive(View::Around, &mut out);
        let d = &self.scenario.domain;
        self.action_cost += d.cost("move-to") + d.cost("look-around");
        out.push(Percept::Robot { at: self.pos });
        out
    }

    fn log_executed(&mut self, action: u32, primitive: impl FnOnce() -> String) {
        if self.record {
            self.events.push(SimEvent::Executed {
                action,
                primitive: primitive(),
            });
        }
    }

    fn execute(&mut self, id: u32, action: &RobotAction, out: &mut Vec<Percept>) {
        self.log_executed(id, || action.to_string());
        self.action_cost += self.scenario.domain.cost(&action.name);
        let target = action.args.first().and_then(|a| self.target(a));
        match (action.name.as_str(), target) {
            ("move-to", Some(t)) => self.drive_to(t, false, out),
            ("look-from", Some(t)) => {
                self.drive_to(t, false, out);
                self.perceive(View::Around, out);
            }
            ("approach", Some(t)) => {
                let radius = action.args.first().map_or(0.0, |a| self.radius_of(a));
                self.approach(t, radius, out);
                self.face(t);
            }
            ("look-at", Some(t)) => {
                self.face(t);
                self.perceive(View::Looking, out);
            }
            ("look-around", _) => self.perceive(View::Around, out),
            // `smell` samples the air where the robot stands: the reading is
            // taken when the check is evaluated. Without a target there is
            // nothing to do.
            _ => {}
        }
    }

    /// Where an argument points: an object's true position (the robot's
    /// perception localises objects exactly), a location's position.
    fn target(&self, arg: &ActionArg) -> Option<Vec2> {
        match arg {
            ActionArg::Object { id, at } => self.scenario.object(id).map(|o| o.at).or(*at),
            ActionArg::Location { at, .. } => *at,
            ActionArg::Symbol(_) | ActionArg::Number(_) => None,
        }
    }

    /// The radius of the scenario object an argument names (0 otherwise).
    fn radius_of(&self, arg: &ActionArg) -> f32 {
        match arg {
            ActionArg::Object { id, .. } => self.scenario.object(id).map_or(0.0, |o| o.radius),
            _ => 0.0,
        }
    }

    /// Drives beside the object at `t` (radius `radius`) so that the nose
    /// reaches it ([`crate::map::Nav::approach`]): to the cell beside it
    /// nearest to it, then, when its centre is out of the nose's reach (big
    /// cells), straight on towards the object until within 90% of the
    /// reach of its edge. Without such a way (refused when the scenario
    /// loads), to the nearest cell beside it.
    fn approach(&mut self, t: Vec2, radius: f32, out: &mut Vec<Percept>) {
        let s = self.scenario;
        let reach = s.sensors.nose.reach;
        let plan = s.nav.approach(
            t,
            s.map.index_of(t),
            reach + radius,
            radius + APPROACH_FRACTION * reach,
        );
        let Some((cell, Some(p))) = plan else {
            self.drive_to(t, true, out);
            return;
        };
        self.drive_to_cell(t, cell, out);
        if self.cell != cell {
            return;
        }
        let (from, length) = (self.pos, self.pos.distance(p));
        self.face(p);
        self.pos = p;
        if let Some(c) = s.map.index_of(p) {
            self.cell = c as u32;
        }
        self.trajectory.push(p);
        self.path_length += f64::from(length);
        if self.record {
            self.events.push(SimEvent::Moved {
                from: xy(from),
                to: xy(p),
                goal: xy(t),
                length,
                time: length / s.robot.speed,
            });
        }
        self.perceive(View::Driving, out);
    }

    fn face(&mut self, t: Vec2) {
        let d = t - self.pos;
        if d.length_squared() > 1e-12 {
            self.heading = d.to_angle();
        }
    }

    /// Drives by A* to the reachable cell nearest `goal` (`beside`: other
    /// than the goal's own cell, to approach an object standing there),
    /// perceiving at every cell on the way.
    fn drive_to(&mut self, goal: Vec2, beside: bool, out: &mut Vec<Percept>) {
        let nav = &self.scenario.nav;
        let goal_cell = self.scenario.map.index_of(goal);
        let target = if beside {
            nav.nearest_beside(goal, goal_cell)
        } else {
            nav.nearest_reachable(goal, goal_cell)
        };
        let Some(target) = target else { return };
        self.drive_to_cell(goal, target, out);
    }

    /// Drives by A* to the centre of cell `target`, on the way to `goal`.
    fn drive_to_cell(&mut self, goal: Vec2, target: u32, out: &mut Vec<Percept>) {
        let nav = &self.scenario.nav;
        let Some(path) = nav.path(self.cell, target, &mut self.paths) else {
            return;
        };
        let from = self.pos;
        let mut length = 0.0f64;
        for &c in path.iter().skip(1) {
            let next = self.scenario.map.centre(c as usize);
            length += f64::from(self.pos.distance(next));
            self.face(next);
            self.pos = next;
            self.cell = c;
            self.trajectory.push(next);
            self.perceive(View::Driving, out);
        }
        if path.len() == 1 && self.pos != self.scenario.map.centre(target as usize) {
            // Started off-centre in the goal cell: step to its centre.
            let next = self.scenario.map.centre(target as usize);
            length += f64::from(self.pos.distance(next));
            self.pos = next;
            self.trajectory.push(next);
        }
        self.path_length += length;
        if self.record {
            let length = length as f32;
            self.events.push(SimEvent::Moved {
                from: xy(from),
                to: xy(self.pos),
                goal: xy(goal),
                length,
                time: length / self.scenario.robot.speed,
            });
        }
    }

    /// One camera frame: every object not yet perceived that is in view,
    /// in range and not occluded is detected with the distance-dependent
    /// probability; detections become object percepts.
    fn perceive(&mut self, view: View, out: &mut Vec<Percept>) {
        let mut robot_sent = false;
        for k in 0..self.scenario.objects.len() {
            if self.first_seen[k].is_some() || self.undetectable[k] || !self.in_view(k, view) {
                continue;
            }
            let o = &self.scenario.objects[k];
            let cam = &self.scenario.sensors.camera;
            let d = self.pos.distance(o.at);
            let p = cam.detect_near + (cam.detect_far - cam.detect_near) * f64::from(d / cam.range);
            if !self.chance(p) {
                continue;
            }
            if !robot_sent {
                out.push(Percept::Robot { at: self.pos });
                robot_sent = true;
            }
            self.first_seen[k] = Some(Sighting {
                decision: self.step.0,
                observation: self.step.1,
                robot: self.pos,
            });
            let percept = self.detection(k);
            if self.record {
                self.events.push(SimEvent::Detected {
                    object: o.id.clone(),
                    class: o.class.clone(),
                    at: xy(o.at),
                    robot: xy(self.pos),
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
            }
        }
        percept
    }

    /// Whether object `k` is in the camera's view from where the robot stands.
    fn in_view(&mut self, k: usize, view: View) -> bool {
        let o = &self.scenario.objects[k];
        let cam = &self.scenario.sensors.camera;
        let d = o.at - self.pos;
        if d.length() > cam.range {
            return false;
        }
        if view != View::Around && d.length_squared() > 1e-12 {
            let off = angle_between(d.to_angle(), self.heading);
            if off > cam.fov / 2.0 {
                return false;
            }
        }
        self.clear_view(k)
    }

    /// Line of sight from the robot to object `k`: no wall and no other
    /// object's disc in between.
    fn clear_view(&mut self, k: usize) -> bool {
        let s = self.scenario;
        let o = &s.objects[k];
        if !self.walls_clear(k) {
            return false;
        }
        !s.objects
            .iter()
            .enumerate()
            .any(|(j, other)| j != k && blocks(self.pos, o.at, other))
    }

    fn walls_clear(&mut self, k: usize) -> bool {
        let s = self.scenario;
        let at = s.objects[k].at;
        let centred = s.map.centre(self.cell as usize) == self.pos;
        if !centred {
            return s.map.line_of_sight(self.pos, at);
        }
        let slot = self.cell as usize * s.objects.len() + k;
        match self.los[slot] {
            1 => true,
            2 => false,
            _ => {
                let clear = s.map.line_of_sight(self.pos, at);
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
    fn read(&mut self, check: &Check) -> Observed {
        let s = self.scenario;
        let id = check.args.first().map(String::as_str).unwrap_or_default();
        let (value, why) = match (
            s.sensing.get(&check.simple_feature),
            s.objects.iter().position(|o| o.id == id),
        ) {
            (Some(rule), Some(k)) => self.sense(rule, check, k),
            (None, _) => (None, "no sensing rule".to_owned()),
            (_, None) => (None, "no such object".to_owned()),
        };
        if self.record {
            self.events.push(SimEvent::Reading {
                action: check.action.0,
                feature: check.simple_feature.clone(),
                args: check.args.clone(),
                value: value.clone(),
                why,
            });
        }
        value.map_or(Observed::Undecided, Observed::Value)
    }

    fn sense(&mut self, rule: &Sensing, check: &Check, k: usize) -> (Option<String>, String) {
        let s = self.scenario;
        let o = &s.objects[k];
        let feature = check.simple_feature.as_str();
        match rule {
            Sensing::Camera { property } => {
                if !self.in_view(k, View::Around) {
                    return (None, "not in sight".into());
                }
                let v = self.camera_value(o, feature, property);
                let why = if v.is_some() {
                    "seen"
                } else {
                    "value unknown to the domain"
                };
                (v, why.into())
            }
            Sensing::CameraEquals { property, value } => {
                if !self.in_view(k, View::Around) {
                    return (None, "not in sight".into());
                }
                let truth = o.properties.get(property).is_some_and(|p| p == value);
                let flip = self.chance(s.sensors.camera.misclassify);
                (Some(bool_value(truth != flip)), "seen".into())
            }
            Sensing::Mark => self.sense_mark(k),
            Sensing::Nose { property } => {
                let nose = &s.sensors.nose;
                if self.pos.distance(o.at) > nose.reach + o.radius {
                    return (None, "out of reach".into());
                }
                if self.chance(nose.undecided) {
                    return (None, "undetermined reading".into());
                }
                let wrong = 1.0 - nose.accuracy;
                let v = self.noisy_value(o, feature, property, wrong);
                let why = if v.is_some() {
                    "smelled"
                } else {
                    "smell unknown to the domain"
                };
                (v, why.into())
            }
        }
    }

    /// The mark detector: u when the object is out of sight; otherwise the
    /// mark is seen when the marked side faces the robot (within the
    /// angular window), unless missed, or by a false positive.
    fn sense_mark(&mut self, k: usize) -> (Option<String>, String) {
        let o = &self.scenario.objects[k];
        let cam = &self.scenario.sensors.camera;
        if !self.in_view(k, View::Around) {
            return (None, "occluded or out of range".into());
        }
        let facing = o
            .mark
            .is_some_and(|m| mark_faces(o.at, m, self.pos, cam.mark_window));
        let (miss, fp) = (cam.mark_miss, cam.mark_false_positive);
        if facing {
            let seen = !self.chance(miss);
            let why = if seen {
                "mark faces the robot"
            } else {
                "mark in view but missed"
            };
            (Some(bool_value(seen)), why.into())
        } else {
            let seen = self.chance(fp);
            let why = match (seen, o.mark.is_some()) {
                (true, _) => "false positive",
                (false, true) => "mark faces away",
                (false, false) => "no mark",
            };
            (Some(bool_value(seen)), why.into())
        }
    }
}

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

/// The absolute difference of two angles, in [0, π].
pub fn angle_between(a: f32, b: f32) -> f32 {
    let d = (a - b).rem_euclid(std::f32::consts::TAU);
    d.min(std::f32::consts::TAU - d)
}

/// Whether a mark on an object at `object`, facing direction `mark`
/// (radians), is turned towards a viewer at `viewer`: the direction from the
/// object to the viewer is within `window` of the mark's direction.
pub fn mark_faces(object: Vec2, mark: f32, viewer: Vec2, window: f32) -> bool {
    let d = viewer - object;
    d.length_squared() > 1e-12 && angle_between(d.to_angle(), mark) <= window
}

/// Whether `other`'s disc lies across the segment from `a` to `b` (strictly
/// between the ends).
fn blocks(a: Vec2, b: Vec2, other: &ObjectSpec) -> bool {
    segment_hits_disc(a, b, other.at, other.radius)
}

/// Whether the segment `a`–`b`, ends excluded, passes within `r` of `c`.
pub fn segment_hits_disc(a: Vec2, b: Vec2, c: Vec2, r: f32) -> bool {
    let ab = b - a;
    let len2 = ab.length_squared();
    if len2 <= 1e-12 {
        return false;
    }
    let t = (c - a).dot(ab) / len2;
    if t <= 0.0 || t >= 1.0 {
        return false;
    }
    (a + ab * t).distance(c) < r
}
