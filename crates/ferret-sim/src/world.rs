//! The simulated world: the robot, its camera and nose, executing the robot
//! actions the engine asks for and reporting what the sensors perceive.

use ferret_core::{ActionArg, Check, Explore, Observation, PathCosts, Percept, RobotAction};
use glam::Vec2;

use crate::coverage::Progress;
use crate::event::{FactTruth, SimEvent, xy};
use crate::map::PathCache;
use crate::paths::{Goal, GoalCache, LengthCache, goal_cell, path_lengths};
use crate::perceive::{Pose, Senses, Sighting, View};
use crate::scenario::Scenario;
use crate::sensor::APPROACH_FRACTION;
use crate::spec::Exploration;

/// The simulated world of one episode: it owns the robot's state and its
/// senses, the only source of sensor noise (a ChaCha8 stream seeded from the
/// episode seed).
///
/// The world is passive: it executes the robot actions of the engine's
/// decisions ([`World::execute_check`], [`World::execute_explore`]) and
/// returns percepts for [`ferret_core::Engine::report`]; it never decides
/// anything.
pub struct World<'s> {
    scenario: &'s Scenario,
    senses: Senses<'s>,
    pos: Vec2,
    cell: u32,
    heading: f32,
    trajectory: Vec<Vec2>,
    path_length: f64,
    action_cost: f64,
    record: bool,
    events: Vec<SimEvent>,
    /// This episode's A* paths.
    paths: PathCache,
    /// This episode's path lengths and the cells places are driven to.
    lengths: LengthCache,
    goals: GoalCache,
    /// Where the robot looked around, in order (coverage counts these).
    looks: Vec<Vec2>,
    /// Per sector: what coverage exploration has seen and visited.
    progress: Vec<Option<Progress>>,
}

impl<'s> World<'s> {
    /// A world for `scenario` with the robot at its start. `record` keeps
    /// the simulator's event log ([`World::take_events`]).
    pub fn new(scenario: &'s Scenario, seed: u64, record: bool) -> World<'s> {
        let start = scenario.robot.start;
        let cell = scenario.map.index_of(start).map_or(0, |c| c as u32);
        World {
            scenario,
            senses: Senses::new(scenario, seed, record),
            pos: start,
            cell,
            heading: scenario.robot.heading,
            trajectory: vec![start],
            path_length: 0.0,
            action_cost: 0.0,
            record,
            events: Vec::new(),
            paths: PathCache::default(),
            lengths: LengthCache::default(),
            goals: GoalCache::default(),
            looks: Vec::new(),
            progress: vec![None; scenario.sectors.len()],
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
        self.senses.sightings()
    }

    /// Tells the world which decision it is executing (from 1) and how many
    /// checks were reported before it, for [`Sighting`]s.
    pub fn set_step(&mut self, decisions: u32, observations: u32) {
        self.senses.set_step(decisions, observations);
    }

    /// The ground truth of the facts sensed so far (when recording): the
    /// episode's labels, as [`SimEvent::Truth`].
    pub fn truth_event(&self) -> SimEvent {
        SimEvent::Truth {
            facts: self
                .senses
                .truths()
                .map(|(fact, value)| FactTruth {
                    fact: fact.to_owned(),
                    value: value.to_owned(),
                })
                .collect(),
        }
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
            self.execute(check.action.0, action, &check.tried_from, &mut out);
        }
        out.push(Percept::Robot { at: self.pos });
        let pose = self.pose();
        let value = self.senses.read(pose, check, &mut self.events);
        out.push(Percept::Observation(Observation {
            feature: check.simple_feature.clone(),
            args: check.args.clone(),
            value,
        }));
        out
    }

    /// Explores a sector. In [`Exploration::Point`] mode: drives to its
    /// point and looks around. In [`Exploration::Coverage`] mode (the
    /// default), one leg of the sector's coverage plan: drives to the next
    /// viewpoint (its point on the first leg), perceiving on the way, looks
    /// around, and reports [`Percept::Coverage`]: the fraction of the
    /// sector's visible floor seen so far by the episode's look-arounds
    /// (the start's included; cells seen only while driving do not count).
    /// Once every useful viewpoint is visited, it looks around where it
    /// stands and reports the coverage reached.
    pub fn execute_explore(&mut self, explore: &Explore) -> Vec<Percept> {
        let sector = self
            .scenario
            .sectors
            .iter()
            .position(|s| s.name == explore.sector);
        match (self.scenario.exploration, sector) {
            (Exploration::Coverage, Some(i)) => self.explore_leg(i, explore),
            _ => self.explore_point(explore),
        }
    }

    /// What driving from where the robot stands costs, as the engine is
    /// told after every move ([`Percept::PathCosts`]): the length of the
    /// shortest path on the grid, in metres, from the robot's cell to the
    /// cell the robot would drive to for each place: every sector's point
    /// and each of `locations` (the reachable cell nearest to it, as
    /// `move-to` goes), every object perceived so far (the cell beside it
    /// nearest to it, as `approach` goes). A place the robot cannot reach
    /// is left out (the engine keeps its straight line). The world does not
    /// place observation locations (the engine does), so the caller names
    /// them ([`ferret_core::Engine::viewpoints`]).
    pub fn path_costs(&mut self, locations: &[(String, Vec2)]) -> Percept {
        let s = self.scenario;
        let mut places: Vec<(ferret_core::Place, u32)> = Vec::new();
        let mut goal = |place: ferret_core::Place, at: Vec2, how: Goal, goals: &mut GoalCache| {
            if let Some(c) = goal_cell(&s.nav, at, s.map.index_of(at), how, goals) {
                places.push((place, c));
            }
        };
        for sector in &s.sectors {
            let place = ferret_core::Place::Sector(sector.name.clone());
            goal(place, sector.at, Goal::Point, &mut self.goals);
        }
        for (o, seen) in s.objects.iter().zip(self.senses.sightings()) {
            if seen.is_some() {
                let place = ferret_core::Place::Object(o.id.clone());
                goal(place, o.at, Goal::Beside, &mut self.goals);
            }
        }
        for (name, at) in locations {
            let place = ferret_core::Place::Location(name.clone());
            goal(place, *at, Goal::Point, &mut self.goals);
        }
        let cells: Vec<u32> = places.iter().map(|(_, c)| *c).collect();
        let lengths = path_lengths(&s.nav, self.cell, &cells, &mut self.lengths);
        let to = places
            .into_iter()
            .zip(lengths)
            .filter_map(|((place, _), l)| Some((place, l?)))
            .collect();
        Percept::PathCosts(PathCosts { from: self.pos, to })
    }

    /// Coverage exploration's progress in sector number `i`: the legs
    /// executed and the coverage reached; `None` before its first leg.
    pub fn coverage_of(&self, i: usize) -> Option<(u32, f64)> {
        let p = self.progress.get(i)?.as_ref()?;
        let plan = self.scenario.plan(i)?;
        let mut p = p.clone();
        let range = self.scenario.sensors.camera.range;
        p.update(&self.scenario.map, range, plan, &self.looks);
        Some((p.legs, p.coverage(plan)))
    }

    fn explore_leg(&mut self, i: usize, explore: &Explore) -> Vec<Percept> {
        let s = self.scenario;
        let Some(plan) = s.plan(i) else {
            return self.explore_point(explore);
        };
        let range = s.sensors.camera.range;
        let mut out = Vec::new();
        let id = explore.action.0;
        let progress = self.progress[i].get_or_insert_with(|| Progress::new(plan));
        progress.update(&s.map, range, plan, &self.looks);
        let next = progress.next(plan, self.pos);
        let d = &s.domain;
        if let Some(k) = next {
            self.log_executed(id, || format!("move-to({})", explore.sector));
            let goal = if k == 0 {
                explore.at
            } else {
                plan.viewpoints[k].at
            };
            self.drive_to(goal, false, &mut out);
            self.action_cost += d.cost("move-to");
        }
        self.log_executed(id, || "look-around()".to_owned());
        self.perceive(View::Around, &mut out);
        self.action_cost += d.cost("look-around");
        let (pos, looks) = (self.pos, &self.looks);
        let progress = self.progress[i].get_or_insert_with(|| Progress::new(plan));
        progress.update(&s.map, range, plan, looks);
        progress.legs += 1;
        let (leg, coverage) = (progress.legs, progress.coverage(plan));
        if self.record {
            self.events.push(SimEvent::Leg {
                action: id,
                sector: explore.sector.clone(),
                leg,
                viewpoints: plan.viewpoints.len() as u32,
                at: xy(pos),
                coverage,
            });
        }
        out.push(Percept::Robot { at: pos });
        out.push(Percept::Coverage {
            sector: explore.sector.clone(),
            coverage,
        });
        out
    }

    /// One look-around from the sector's point, as before coverage
    /// exploration: no coverage is reported.
    fn explore_point(&mut self, explore: &Explore) -> Vec<Percept> {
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

    fn execute(&mut self, id: u32, action: &RobotAction, tried: &[Vec2], out: &mut Vec<Percept>) {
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
                self.approach(t, radius, tried, out);
                self.face(t);
            }
            ("look-at", Some(t)) => {
                if let Some(k) = action.args.first().and_then(|a| self.object_index(a)) {
                    self.get_in_view(t, k, out);
                }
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

    /// The index of the scenario object an argument names.
    fn object_index(&self, arg: &ActionArg) -> Option<usize> {
        match arg {
            ActionArg::Object { id, .. } => self.scenario.objects.iter().position(|o| o.id == *id),
            _ => None,
        }
    }

    /// Before `look-at(object k)` at `t`: when the object is not in view
    /// from here (out of range, behind a wall or another object), drives to
    /// the nearest reachable cell (as the crow flies, ties to the lower
    /// index) from which it is, as a robot repositions to get an image; stays
    /// when there is none, and the look comes back undecided.
    fn get_in_view(&mut self, t: Vec2, k: usize, out: &mut Vec<Percept>) {
        if self.senses.sees(self.pose(), k) {
            return;
        }
        let s = self.scenario;
        let range = s.sensors.camera.range;
        let mut cells: Vec<u32> = (0..s.map.len() as u32)
            .filter(|&c| s.nav.reachable[c as usize])
            .filter(|&c| s.map.centre(c as usize).distance(t) <= range)
            .collect();
        let here = self.pos;
        cells.sort_by(|&a, &b| {
            let (da, db) = (
                s.map.centre(a as usize).distance_squared(here),
                s.map.centre(b as usize).distance_squared(here),
            );
            da.total_cmp(&db).then(a.cmp(&b))
        });
        let heading = self.heading;
        let view = cells.into_iter().find(|&c| {
            let pose = Pose {
                pos: s.map.centre(c as usize),
                cell: c,
                heading,
            };
            self.senses.sees(pose, k)
        });
        if let Some(c) = view {
            self.drive_to_cell(t, c, out);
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
    ///
    /// When the check was read before (`tried`, [`ferret_core::Check::tried_from`]),
    /// the robot goes instead to the cell within reach nearest the object
    /// that is not within the engine's `same-place` of any of those places,
    /// if there is one: a reading from elsewhere is a fresh one.
    fn approach(&mut self, t: Vec2, radius: f32, tried: &[Vec2], out: &mut Vec<Percept>) {
        let s = self.scenario;
        let reach = s.sensors.nose.reach;
        let t_cell = s.map.index_of(t);
        let elsewhere = s.nav.cell_within_avoiding(
            t,
            t_cell,
            reach + radius,
            tried,
            s.engine_settings().config.same_place,
        );
        if let Some(cell) = elsewhere {
            self.drive_to_cell(t, cell, out);
            return;
        }
        let plan = s.nav.approach(
            t,
            t_cell,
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

    fn pose(&self) -> Pose {
        Pose {
            pos: self.pos,
            cell: self.cell,
            heading: self.heading,
        }
    }

    /// One camera frame from where the robot stands.
    fn perceive(&mut self, view: View, out: &mut Vec<Percept>) {
        let pose = self.pose();
        if view == View::Around && self.looks.last() != Some(&pose.pos) {
            self.looks.push(pose.pos);
        }
        self.senses.perceive(pose, view, out, &mut self.events);
    }
}
