//! A validated scenario: the map, the objects with their ground truth, the
//! robot, the sensors, and the search to run.
//!
//! Its parts are the plain types of the `spec` module; the TOML file format
//! lives in the `file` module (serde wire types) and is converted to them,
//! with every problem reported as a [`crate::ScenarioError`] naming the file,
//! the line and the reason.

use std::collections::BTreeMap;
use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::Query;

use crate::error::{Invalid, Part, ScenarioErrorKind};
use crate::map::{Grid, Nav};
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::{ObjectSpec, RobotSpec, ScenarioParts, SectorSpec, Sensing};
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
    pub(crate) robot: RobotSpec,
    pub(crate) sensors: TrueSensor,
    pub(crate) sensing: BTreeMap<String, Sensing>,
    pub(crate) engine: EngineSettings,
    pub(crate) nav: Nav,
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
        let ScenarioParts {
            name,
            description,
            domain,
            query,
            map,
            sectors,
            objects,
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
            robot,
            sensors,
            sensing,
            engine,
            nav,
        };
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
        Ok(s)
    }

    /// The same scenario with other engine settings.
    pub fn with_engine(&self, engine: EngineSettings) -> Result<Scenario, Invalid> {
        crate::validate::check_engine(&engine)?;
        let mut s = self.clone();
        s.engine = engine;
        Ok(s)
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
