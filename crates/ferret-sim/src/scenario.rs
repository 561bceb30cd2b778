//! A validated scenario: the map, the objects with their ground truth, the
//! robot, the sensors, and the search to run.
//!
//! Its parts are the plain types of the `spec` module; the TOML file format
//! lives in the `file` module (serde wire types) and is converted to them,
//! with every problem reported as a [`crate::ScenarioError`] naming the file,
//! the line and the reason.

use std::collections::BTreeMap;
use std::sync::{Arc, OnceLock};

use ferret_lang::Domain;
use ferret_lang::model::Query;

use crate::coverage::Plan;
use crate::error::{Invalid, Part, ScenarioErrorKind};
use crate::map::{Grid, Nav};
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::{
    Exploration, ObjectSpec, RelationSpec, RobotSpec, ScenarioParts, SectorSpec, Sensing,
};
use crate::truth::Truth;

/// A ready-to-run, validated scenario. Build one with [`crate::load`]
/// (TOML text), [`crate::load_file`], [`crate::builtin`] (the embedded paper
/// experiments) or [`crate::generate()`] (random, paper protocol); every
/// constructor validates, so a `Scenario` can always be run.
#[derive(Clone, Debug)]
pub struct Scenario {
    pub(crate) name: String,
    pub(crate) description: String,
    pub(crate) domain: Arc<Domain>,
    pub(crate) query: Query,
    pub(crate) map: Grid,
    pub(crate) sectors: Vec<SectorSpec>,
    pub(crate) objects: Vec<ObjectSpec>,
    pub(crate) relations: Vec<RelationSpec>,
    pub(crate) robot: RobotSpec,
    pub(crate) sensors: TrueSensor,
    pub(crate) sensing: BTreeMap<String, Sensing>,
    pub(crate) engine: EngineSettings,
    pub(crate) nav: Nav,
    pub(crate) exploration: Exploration,
    /// Per sector: its floor cells (`floor.rs`), computed once.
    pub(crate) floors: Arc<Vec<Vec<u32>>>,
    /// Per sector: its coverage plan, computed the first time an episode
    /// explores it (geometry is static; clones with the same map, camera
    /// and coverage target share it).
    pub(crate) plans: Arc<Vec<OnceLock<Plan>>>,
}

impl Scenario {
    /// Validates `parts`: placements, reachability, sensing rules, sensor
    /// probabilities, the primitives the domain's templates name, and that
    /// the engine accepts the query in the domain
    /// ([`ferret_core::EngineBuilder::try_build`]).
    pub fn new(parts: ScenarioParts) -> Result<Scenario, Invalid> {
        let mut parts = parts;
        crate::validate::fill_sensing(&parts.domain, &mut parts.sensing);
        crate::validate::check(&parts)?;
        let object_cells: Vec<usize> = parts
            .objects
            .iter()
            .filter_map(|o| parts.map.index_of(o.at))
            .collect();
        let nav = Nav::new(
            &parts.map,
            &object_cells,
            parts.map.index_of(parts.robot.start),
        );
        crate::validate::check_reachable(&parts, &nav)?;
        crate::floor::check_areas(&parts.map, &nav, &parts.sectors)?;
        let floors = crate::floor::floors(&parts.map, &nav, &parts.sectors, &object_cells);
        let ScenarioParts {
            name,
            description,
            domain,
            query,
            map,
            sectors,
            objects,
            relations,
            robot,
            sensors,
            sensing,
            engine,
        } = parts;
        let scenario = Scenario {
            name,
            description,
            domain,
            query,
            map,
            sectors,
            objects,
            relations,
            robot,
            sensors,
            sensing,
            engine,
            nav,
            exploration: Exploration::default(),
            floors: Arc::new(floors),
            plans: Arc::new(Vec::new()),
        };
        let scenario = scenario.fresh_plans();
        // The engine's own check: the query belongs to the domain and the
        // engine settings are acceptable, so `run_episode` cannot panic.
        if let Err(e) = scenario.engine_builder(0, false).try_build() {
            return Err(Invalid {
                part: Part::Whole,
                kind: ScenarioErrorKind::Domain,
                message: format!(
                    "the engine refuses the query `{}`: {e}",
                    scenario.query.name()
                ),
            });
        }
        Ok(scenario)
    }

    /// Its name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its description.
    pub fn description(&self) -> &str {
        &self.description
    }

    /// The domain the engine uses.
    pub fn domain(&self) -> &Arc<Domain> {
        &self.domain
    }

    /// The query.
    pub fn query(&self) -> &Query {
        &self.query
    }

    /// The occupancy grid.
    pub fn map(&self) -> &Grid {
        &self.map
    }

    /// The sectors.
    pub fn sectors(&self) -> &[SectorSpec] {
        &self.sectors
    }

    /// The objects with their ground truth.
    pub fn objects(&self) -> &[ObjectSpec] {
        &self.objects
    }

    /// The object called `id`.
    pub fn object(&self, id: &str) -> Option<&ObjectSpec> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// The relations between objects that hold; every other does not.
    pub fn relations(&self) -> &[RelationSpec] {
        &self.relations
    }

    /// The robot.
    pub fn robot(&self) -> &RobotSpec {
        &self.robot
    }

    /// The true sensor model.
    pub fn sensors(&self) -> &TrueSensor {
        &self.sensors
    }

    /// The sensing rule of each simple feature.
    pub fn sensing(&self) -> &BTreeMap<String, Sensing> {
        &self.sensing
    }

    /// The engine settings.
    pub fn engine_settings(&self) -> &EngineSettings {
        &self.engine
    }

    /// The same scenario with other sensors (e.g. for a noise sweep);
    /// refused like [`Scenario::new`] when the nose no longer reaches an
    /// object.
    pub fn with_sensors(&self, sensors: TrueSensor) -> Result<Scenario, Invalid> {
        crate::validate::check_sensors(&sensors)?;
        crate::validate::check_nose_reach(
            &self.sensing,
            &sensors,
            &self.objects,
            &self.map,
            &self.nav,
        )?;
        let mut s = self.clone();
        s.sensors = sensors;
        // The camera's range changes what each viewpoint sees.
        Ok(s.fresh_plans())
    }

    /// The same world searched with another domain, such as the scenario's
    /// own with calibrated sensor models (`ferret calibrate --patch`): the
    /// engine believes the new domain's models, the world keeps its true
    /// sensors. The query is the one of the same name in `domain`; the
    /// whole scenario is validated again, as by [`Scenario::new`].
    pub fn with_domain(&self, domain: Arc<Domain>) -> Result<Scenario, Invalid> {
        let name = self.query.name();
        let Some(query) = domain.query(name).cloned() else {
            return Err(Invalid {
                part: Part::Whole,
                kind: ScenarioErrorKind::Domain,
                message: format!("the domain has no query `{name}`, the scenario's"),
            });
        };
        let parts = ScenarioParts {
            name: self.name.clone(),
            description: self.description.clone(),
            domain,
            query,
            map: self.map.clone(),
            sectors: self.sectors.clone(),
            objects: self.objects.clone(),
            relations: self.relations.clone(),
            robot: self.robot.clone(),
            sensors: self.sensors.clone(),
            sensing: self.sensing.clone(),
            engine: self.engine.clone(),
        };
        Ok(Scenario::new(parts)?.with_exploration(self.exploration))
    }

    /// The same scenario with other engine settings.
    pub fn with_engine(&self, engine: EngineSettings) -> Result<Scenario, Invalid> {
        crate::validate::check_engine(&engine)?;
        let mut s = self.clone();
        s.engine = engine;
        // The coverage target (`explore_coverage`) shapes the plans.
        Ok(s.fresh_plans())
    }

    /// How explorations are executed: by default
    /// [`Exploration::Coverage`]; a scenario file may say
    /// `[exploration] mode = "point"`.
    pub fn exploration(&self) -> Exploration {
        self.exploration
    }

    /// The same scenario with explorations executed in `mode` (e.g. to
    /// compare coverage exploration with one look-around per sector).
    pub fn with_exploration(&self, mode: Exploration) -> Scenario {
        let mut s = self.clone();
        s.exploration = mode;
        s
    }

    /// The floor of sector number `i` (in declaration order): the indices
    /// of its cells in [`Scenario::map`], sorted; empty for no such sector.
    /// From its `area` when it declares one, otherwise the floor cells
    /// nearer by path to its point than to any other sector's (ties to the
    /// first declared); floor cells are the free cells reachable from the
    /// start and the cells objects stand on.
    pub fn floor(&self, i: usize) -> &[u32] {
        self.floors.get(i).map_or(&[], Vec::as_slice)
    }

    /// Where coverage exploration of sector number `i` looks around, in
    /// plan order (its point first), and how many of them reach the
    /// coverage target (`explore_coverage`); the rest continue towards
    /// its whole visible floor. Computed on first use, then cached.
    pub fn coverage_viewpoints(&self, i: usize) -> (Vec<glam::Vec2>, usize) {
        self.plan(i).map_or((Vec::new(), 0), |p| {
            (p.viewpoints.iter().map(|v| v.at).collect(), p.first)
        })
    }

    /// Sector number `i`'s coverage plan, computed on first use.
    pub(crate) fn plan(&self, i: usize) -> Option<&Plan> {
        let (cell, sector) = (self.plans.get(i)?, self.sectors.get(i)?);
        Some(cell.get_or_init(|| {
            Plan::new(
                &self.map,
                &self.nav,
                self.sensors.camera.range,
                self.floor(i),
                sector.at,
                self.engine.config.explore_coverage,
            )
        }))
    }

    /// The same scenario with its coverage plans not computed yet.
    fn fresh_plans(mut self) -> Scenario {
        self.plans = Arc::new((0..self.sectors.len()).map(|_| OnceLock::new()).collect());
        self
    }

    /// The ground truth: whether object `id` answers the query. See
    /// `truth.rs` in this crate for the exact definition.
    pub fn matches(&self, id: &str) -> bool {
        self.object(id)
            .is_some_and(|o| crate::truth::matches(&self.truth(), o))
    }

    fn truth(&self) -> Truth<'_> {
        Truth {
            domain: &self.domain,
            query: &self.query,
            sensing: &self.sensing,
            objects: &self.objects,
            relations: &self.relations,
        }
    }

    /// The ids of every object that answers the query, by ground truth.
    pub fn answers(&self) -> Vec<&str> {
        let truth = self.truth();
        self.objects
            .iter()
            .filter(|o| crate::truth::matches(&truth, o))
            .map(|o| o.id.as_str())
            .collect()
    }
}
