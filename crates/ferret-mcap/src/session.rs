//! [`SessionLog`]: one search written incrementally as an MCAP file.

use std::collections::BTreeMap;
use std::fs::File;
use std::io::{BufWriter, Seek, Write};
use std::path::{Path, PathBuf};

use ferret_core::trace::{CandidateRecord, DecisionRecord};
use ferret_core::{ActionId, Decision, Percept, TraceEvent, Truth};
use ferret_sim::SectorSpec;
use ferret_sim::map::Grid;
use foxglove::messages::{Log, log::Level};
use glam::Vec2;
use serde_json::json;

use crate::channels::{CANDIDATES, Channels, DECISIONS, ENGINE_RECORDS, PERCEPTS};
use crate::clock::Clock;
use crate::error::{LogError, LogErrorKind};
use crate::fate::Fate;
use crate::percepts::percept_json;
use crate::scene;
use crate::text::decision_text;
use crate::world::World;

/// The radius an object perceived without a world is drawn with, metres.
pub const PERCEIVED_RADIUS: f32 = 0.2;

/// A search's session log, written as it happens.
///
/// Fed by the engine's side of a search (its [`TraceEvent`]s through
/// [`SessionLog::record`], the percepts given through
/// [`SessionLog::percepts`]) and, when the caller has a world, by what only
/// the world knows (the map, the true objects, the robot's path, the
/// observation locations). The log's time is the decision step (see
/// [`crate::clock`]), so the same search gives the same file. The scene
/// topics are drawn whole once per step, at its end (and at
/// [`SessionLog::finish`]): a step's changes are one message per topic.
///
/// ```
/// use ferret_mcap::SessionLog;
/// use std::io::Cursor;
///
/// let scenario = ferret_sim::builtin("gas-bottles").expect("built in");
/// let report = ferret_sim::run_episode(&scenario, 2, &Default::default());
/// let mut log = SessionLog::new(Cursor::new(Vec::new()), Default::default())?;
/// ferret_mcap::record_episode(&mut log, &scenario, &report)?;
/// let bytes = log.finish()?.into_inner();
/// assert_eq!(&bytes[..8], mcap::MAGIC);
/// # Ok::<(), ferret_mcap::LogError>(())
/// ```
pub struct SessionLog<W: Write + Seek> {
    out: Channels<W>,
    path: Option<PathBuf>,
    clock: Clock,
    observation: u32,
    /// Decisions written to `/decisions` (from the trace or [`SessionLog::decision`]).
    logged: u32,
    /// Whether trace records were given: they then tell the decisions.
    traced: bool,
    /// The check last decided by [`SessionLog::decision`], until reported.
    pending_check: Option<ActionId>,
    world: World,
}

impl SessionLog<BufWriter<File>> {
    /// A log written to the file at `path` (created, or truncated), with
    /// `metadata` (e.g. scenario, seed, strategy) as its `ferret.session`
    /// metadata record.
    pub fn create(
        path: &Path,
        metadata: BTreeMap<String, String>,
    ) -> Result<SessionLog<BufWriter<File>>, LogError> {
        let file = File::create(path).map_err(|e| {
            LogError::new(
                LogErrorKind::Create,
                format!("cannot create the MCAP log: {e}"),
            )
            .at(path)
        })?;
        let mut log = SessionLog::new(BufWriter::new(file), metadata).map_err(|e| e.at(path))?;
        log.path = Some(path.to_owned());
        Ok(log)
    }
}

impl<W: Write + Seek> SessionLog<W> {
    /// A log written to `out`, with `metadata` as its `ferret.session`
    /// metadata record; every channel of [`crate::TOPICS`] is declared.
    pub fn new(out: W, metadata: BTreeMap<String, String>) -> Result<SessionLog<W>, LogError> {
        Ok(SessionLog {
            out: Channels::new(out, metadata)?,
            path: None,
            clock: Clock::default(),
            observation: 0,
            logged: 0,
            traced: false,
            pending_check: None,
            world: World::default(),
        })
    }

    /// The decision step the log is at.
    pub fn step(&self) -> u32 {
        self.clock.step()
    }

    /// Names the file in an error.
    fn located(&self, e: LogError) -> LogError {
        match &self.path {
            Some(p) if e.path.is_none() => e.at(p),
            _ => e,
        }
    }

    /// Draws each scene topic changed since last drawn, whole, at the
    /// current time.
    fn draw(&mut self) -> Result<(), LogError> {
        let t = self.clock.tick();
        for (topic, update) in self.world.redraw(t) {
            self.out.proto(topic, t, &update)?;
        }
        Ok(())
    }

    /// Moves the clock to `step`, first drawing what changed in the step
    /// that ends: the scene is drawn once per step, at the end of it.
    fn advance(&mut self, step: u32) -> Result<(), LogError> {
        if step > self.clock.step() {
            self.draw()?;
        }
        self.clock.reach(step);
        Ok(())
    }

    /// Records of the engine's trace, in order, each as [`SessionLog::record`]
    /// (e.g. `log.records(&engine.take_trace())` after every engine call).
    pub fn records<'a>(
        &mut self,
        events: impl IntoIterator<Item = &'a TraceEvent>,
    ) -> Result<(), LogError> {
        events.into_iter().try_for_each(|e| self.record(e))
    }

    /// One record of the engine's trace: written to `/engine/records` as its
    /// JSON line; a decision also goes to `/decisions` in words; every
    /// candidate record (new, decided, listed with a decision, or checked)
    /// to `/candidates`; the objects' fates change on `/objects`.
    pub fn record(&mut self, event: &TraceEvent) -> Result<(), LogError> {
        self.record_inner(event).map_err(|e| self.located(e))
    }

    fn record_inner(&mut self, event: &TraceEvent) -> Result<(), LogError> {
        let step = event.step();
        self.traced = true;
        self.advance(step)?;
        let t = self.clock.tick();
        self.out.json(ENGINE_RECORDS, t, &event.to_json_line())?;
        match event {
            TraceEvent::Perceived {
                new_objects,
                new_candidates,
                decided,
                ..
            } => {
                for o in new_objects {
                    self.world.set_fate(o, Fate::Perceived, None);
                }
                for c in new_candidates.iter().chain(decided) {
                    self.candidate(c)?;
                }
            }
            TraceEvent::Decided {
                step,
                observation,
                candidates,
                decision,
                reason,
            } => {
                self.observation = *observation;
                if *step > self.logged {
                    let text = decision_text(
                        *step,
                        *observation,
                        Some(candidates),
                        decision,
                        Some(reason),
                    );
                    self.log_decision(decision, text)?;
                }
                for c in candidates {
                    self.candidate(c)?;
                }
                self.decided(decision);
            }
            TraceEvent::Checked {
                observation,
                candidate,
                p,
                truth,
                ..
            } => {
                self.observation = *observation;
                self.candidate_p(candidate, *p, *truth)?;
            }
            TraceEvent::Explored { .. } | TraceEvent::Read { .. } => {}
        }
        Ok(())
    }

    /// Writes decision number `logged + 1` to `/decisions`.
    fn log_decision(&mut self, decision: &DecisionRecord, text: String) -> Result<(), LogError> {
        let level = match decision {
            DecisionRecord::Failed { .. } => Level::Warning,
            _ => Level::Info,
        };
        let t = self.clock.tick();
        let log = Log {
            timestamp: Some(scene::timestamp(t)),
            level: level as i32,
            message: text,
            name: "ferret".to_owned(),
            ..Log::default()
        };
        self.out.proto(DECISIONS, t, &log)?;
        self.logged += 1;
        Ok(())
    }

    /// What a decision changes in the scene: a check fills its location,
    /// an answer is found.
    fn decided(&mut self, decision: &DecisionRecord) {
        match decision {
            DecisionRecord::Check { args, .. } => {
                for location in args.iter().skip(1) {
                    self.world.check_at(location);
                }
            }
            DecisionRecord::Found { object, .. } | DecisionRecord::Accepted { object, .. } => {
                self.world.set_fate(object, Fate::Found, None);
            }
            DecisionRecord::Explore { .. } | DecisionRecord::Failed { .. } => {}
        }
    }

    /// A decision, for a caller that does not feed the engine's trace
    /// (an engine without `record_trace`): written to `/decisions` in words
    /// (without the candidates' P and the strategy's reason, which only the
    /// trace has), and the scene changed as [`SessionLog::record`] would.
    /// Ignored once trace records are given (they tell the decisions), so
    /// feeding both logs each decision once.
    pub fn decision(&mut self, decision: &Decision) -> Result<(), LogError> {
        if self.traced {
            return Ok(());
        }
        let record = DecisionRecord::from(decision);
        let step = self.logged + 1;
        let result = self.advance(step).and_then(|()| {
            let text = decision_text(step, self.observation, None, &record, None);
            self.log_decision(&record, text)
        });
        self.decided(&record);
        self.pending_check = match decision {
            Decision::Check(c) => Some(c.action),
            _ => None,
        };
        result.map_err(|e| self.located(e))
    }

    fn candidate(&mut self, c: &CandidateRecord) -> Result<(), LogError> {
        self.candidate_p(&c.object, c.p, c.truth)
    }

    /// A `/candidates` sample, and the object's fate.
    fn candidate_p(&mut self, object: &str, p: f64, truth: Truth) -> Result<(), LogError> {
        let t = self.clock.tick();
        let sample = json!({
            "object": object,
            "p": p,
            "truth": truth,
            "step": self.clock.step(),
            "observation": self.observation,
        });
        self.out.json(CANDIDATES, t, &sample.to_string())?;
        self.world.set_fate(object, Fate::of_truth(truth), Some(p));
        Ok(())
    }

    /// The percepts given to the engine by a perceive call, written to
    /// `/percepts`. Without a world they also draw the scene: the robot's
    /// reported positions, the objects where perceived, the sectors, and the
    /// observation locations an object comes with (named as the engine names
    /// them, `ID/l1`, `ID/l2`, ...).
    pub fn perceived(&mut self, percepts: &[Percept]) -> Result<(), LogError> {
        self.percepts_inner(None, None, percepts)
            .map_err(|e| self.located(e))
    }

    /// The results of action `action` reported to the engine (`result`:
    /// the truth the engine made of a check's reading, if known), written to
    /// `/percepts` and drawn as [`SessionLog::perceived`] does.
    pub fn reported(
        &mut self,
        action: ActionId,
        percepts: &[Percept],
        result: Option<Truth>,
    ) -> Result<(), LogError> {
        if !self.traced && self.pending_check == Some(action) {
            self.observation += 1;
            self.pending_check = None;
        }
        self.percepts_inner(Some(action), result, percepts)
            .map_err(|e| self.located(e))
    }

    fn percepts_inner(
        &mut self,
        action: Option<ActionId>,
        result: Option<Truth>,
        percepts: &[Percept],
    ) -> Result<(), LogError> {
        let t = self.clock.tick();
        let all: Vec<_> = percepts.iter().map(percept_json).collect();
        let action = action.map(|a| a.0);
        let message = json!({
            "step": self.clock.step(),
            "action": action,
            "result": result,
            "percepts": all,
        });
        self.out.json(PERCEPTS, t, &message.to_string())?;
        for p in percepts {
            match p {
                Percept::Robot { at } => self.world.drive(&[*at]),
                Percept::Sector { name, at } => self.world.add_sectors(&[SectorSpec {
                    name: name.clone(),
                    at: *at,
                    area: Vec::new(),
                }]),
                Percept::Object(o) => {
                    if let Some(at) = o.at
                        && !self.world.placed(&o.id)
                    {
                        self.world.place(&o.id, at, PERCEIVED_RADIUS);
                    }
                    self.world.set_fate(&o.id, Fate::Perceived, None);
                    // The engine keeps an object's first locations and
                    // names them `ID/l1`, `ID/l2`, ... (ferret-core's
                    // belief::location_name).
                    if let Some(vs) = &o.viewpoints
                        && !self.world.has_viewpoints(&o.id)
                    {
                        let named: Vec<(String, Option<Vec2>)> = vs
                            .iter()
                            .enumerate()
                            .map(|(k, at)| (format!("{}/l{}", o.id, k + 1), Some(*at)))
                            .collect();
                        self.world.add_viewpoints(&o.id, &named);
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }

    /// The world's map: floor, walls, furniture and sectors, on `/map`.
    pub fn map(&mut self, grid: &Grid, sectors: &[SectorSpec]) -> Result<(), LogError> {
        self.world.set_grid(grid);
        self.world.add_sectors(sectors);
        Ok(())
    }

    /// Objects where the world has them, as `(id, position, radius)` (a
    /// simulated world knows every object, perceived or not), drawn on
    /// `/objects` in their fate's colour.
    pub fn objects<'a>(
        &mut self,
        objects: impl IntoIterator<Item = (&'a str, Vec2, f32)>,
    ) -> Result<(), LogError> {
        for (id, at, radius) in objects {
            self.world.place(id, at, radius);
        }
        Ok(())
    }

    /// The robot drove through `points` (in order): `/robot/path` shows the
    /// whole path so far and the robot at its end.
    pub fn robot_path(&mut self, points: &[Vec2]) -> Result<(), LogError> {
        self.world.drive(points);
        Ok(())
    }

    /// The observation locations of `object` (named as the engine names
    /// them, e.g. `gb-1/l2`), drawn on `/observations`; one a check was
    /// decided at is filled.
    pub fn viewpoints(
        &mut self,
        object: &str,
        viewpoints: &[(String, Option<Vec2>)],
    ) -> Result<(), LogError> {
        self.world.add_viewpoints(object, viewpoints);
        Ok(())
    }

    /// Writes the summary and footer and returns the output: a log is
    /// complete (readable with its index) only once finished.
    pub fn finish(mut self) -> Result<W, LogError> {
        self.draw().map_err(|e| self.located(e))?;
        let path = self.path.clone();
        let mut out = self.out.finish().map_err(|e| match &path {
            Some(p) => e.at(p),
            None => e,
        })?;
        out.flush().map_err(|e| {
            let e = LogError::new(
                LogErrorKind::Write,
                format!("cannot write the MCAP log: {e}"),
            );
            match &path {
                Some(p) => e.at(p),
                None => e,
            }
        })?;
        Ok(out)
    }
}
