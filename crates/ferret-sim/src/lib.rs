//! A simulated robot world that drives the ferret engine through its public
//! step API, as a robot bridge will.
//!
//! The principal type is [`Scenario`]: a validated world (an occupancy
//! grid, named sectors, objects with their ground truth, the robot, the true
//! sensor models) plus the domain and query the engine is given. Load one
//! from TOML ([`load`], [`load_file`]; the format is in docs/scenarios.md),
//! take an embedded paper experiment ([`builtin`]) or generate one following
//! the paper's protocol ([`generate()`] for series 1, [`generate2`] for
//! series 2, [`generate_house`] for homes of several rooms; [`Generator`]
//! names one), then run an episode with [`run_episode`]:
//!
//! ```
//! use ferret_sim::{EpisodeOptions, Outcome, builtin, run_episode};
//!
//! let scenario = builtin("gas-bottles").expect("embedded");
//! let report = run_episode(&scenario, 7, &EpisodeOptions::default());
//! assert_eq!(report.outcome, Outcome::Found { object: "gb-3".into(), correct: true });
//! // The engine's trace and the simulator's events, as JSON lines.
//! assert!(report.to_json_lines().lines().count() > 10);
//! ```
//!
//! Collaborators: [`World`] (the robot, camera and nose of one episode; it
//! executes the robot actions of the engine's decisions and reports
//! percepts, and never decides anything), [`map::Grid`] (the occupancy grid,
//! line of sight and A* navigation), [`EpisodeReport`] (outcome, costs,
//! trajectory, sightings, the interleaved event log).
//!
//! **Exploration.** By default ([`Exploration::Coverage`]) the world plans,
//! per sector, viewpoints that together see its visible floor (greedy set
//! cover, cached in the scenario) and executes one leg per exploration,
//! reporting the coverage reached; the engine stays geometry-free.
//! [`Exploration::Point`] keeps one look-around from the sector's point.
//!
//! **Determinism.** The only randomness is a `ChaCha8Rng` seeded from the
//! episode seed: the same scenario and seed give the same percepts, hence a
//! byte-identical engine trace.
#![deny(missing_docs)]

mod builtin;
mod coverage;
mod domain_file;
mod engine_file;
mod episode;
mod error;
mod event;
mod file;
mod floor;
pub mod generate;
pub mod map;
mod mismatch;
mod names;
mod paths;
mod perceive;
mod placement;
mod primitives;
mod relations;
mod scenario;
mod sensor;
mod settings;
mod sight;
mod source;
mod spec;
mod truth;
mod validate;
mod world;

pub use builtin::{builtin, builtin_names, builtin_source};
pub use domain_file::PAPER_DOMAIN;
pub use engine_file::{MAX_ENGINE_COUNT, override_engine};
pub use episode::{
    EpisodeOptions, EpisodeReport, ObjectRecord, Outcome, Viewpoints, drive, run_episode,
    run_episode_with,
};
pub use error::{Invalid, Part, ScenarioError, ScenarioErrorKind};
pub use event::{FactTruth, LogEvent, SimEvent};
pub use file::{DEFAULT_RADIUS, DEFAULT_SPEED, load, load_file};
pub use floor::MAX_AREA_RECTANGLES;
pub use generate::{
    Generator, GeneratorConfig, HouseConfig, RelationsConfig, RelationsQuery, generate,
    generate_house, generate_relations, generate2, try_generate, try_generate_house,
    try_generate_relations, try_generate2,
};
pub use mismatch::{MAX_MISMATCH, MismatchError};
pub use perceive::Sighting;
pub use placement::MAX_OBJECTS;
pub use primitives::PRIMITIVES;
pub use relations::MAX_RELATIONS;
pub use scenario::Scenario;
pub use sensor::{CameraModel, NoseModel, PROFILES, TrueSensor};
pub use settings::EngineSettings;
pub use sight::{angle_between, mark_faces, segment_hits_disc};
pub use source::MAX_FILE_BYTES;
pub use spec::{
    Area, Exploration, ObjectSpec, RelationSpec, RobotSpec, ScenarioParts, SectorSpec, Sensing,
};
pub use validate::MAX_SENSOR_RANGE;
pub use world::World;
