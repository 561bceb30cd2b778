//! The relational series (issue 13): "the cup on a table in the kitchen
//! that contains tea", generated. The map, the domain and the query are
//! those of the built-in `kitchen-tea-cup` (a kitchen and a lounge behind a
//! wall with a door); each seed draws which furniture stands at each of
//! eight places (a table, a shelf, or nothing in the lounge), which of them
//! holds a cup and what the cup contains, which kitchen table holds the
//! answer, and where in the lounge the robot starts. Exactly one object
//! answers: every other cup of tea stands on a shelf or in the lounge, and
//! every other cup on a kitchen table holds coffee or water.
//!
//! [`RelationsQuery::HotDrink`] asks the same domain's `kitchen-hot-drink`
//! instead, "the cup of tea or coffee on a table in the kitchen", whose two
//! content leaves read one fact (issue 13's shared facts): the answer holds
//! tea or coffee, every other cup on a kitchen table holds water.
//!
//! ```
//! use ferret_sim::generate::relations::{RelationsConfig, generate_relations};
//!
//! let s = generate_relations(&RelationsConfig::default(), 7);
//! assert_eq!(s.name(), "relations-7");
//! assert_eq!(s.answers().len(), 1);
//! assert!(!s.relations().is_empty());
//! ```

use glam::Vec2;
use rand::{RngExt, SeedableRng};

use super::common::{self, Drawn};
use crate::error::{Invalid, Part, ScenarioErrorKind};
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;
use crate::settings::EngineSettings;
use crate::spec::RelationSpec;

/// The built-in scenario whose map, domain and query the series uses.
const BASE: &str = "kitchen-tea-cup";

/// Where furniture may stand and where its cup then stands, by room:
/// (room, furniture position, cup position).
const PLACES: &[(&str, [f32; 2], [f32; 2])] = &[
    ("kitchen", [1.25, 1.25], [2.25, 1.25]),
    ("kitchen", [1.25, 4.75], [2.25, 4.75]),
    ("kitchen", [4.25, 1.25], [3.25, 1.25]),
    ("kitchen", [4.25, 5.25], [3.25, 5.25]),
    ("lounge", [10.75, 1.25], [9.75, 1.25]),
    ("lounge", [10.75, 4.75], [9.75, 4.75]),
    ("lounge", [6.75, 1.25], [7.75, 1.25]),
    ("lounge", [6.75, 5.25], [7.75, 5.25]),
];

/// Where the robot may start, in the lounge.
const STARTS: &[[f32; 2]] = &[[8.25, 4.25], [9.25, 3.25], [7.25, 3.25]];

/// The contents a cup may hold; the answer holds the first (one of the first
/// two for [`RelationsQuery::HotDrink`], whose other cups on kitchen tables
/// hold the third).
const CONTENTS: &[&str] = &["tea", "coffee", "water"];

/// Which query of the base domain the series asks.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RelationsQuery {
    /// `kitchen-tea-cup`: the cup of tea on a table in the kitchen.
    #[default]
    TeaCup,
    /// `kitchen-hot-drink`: the cup of tea or coffee on a table in the
    /// kitchen; its content leaves share one fact.
    HotDrink,
}

impl RelationsQuery {
    /// The query's name in the base domain.
    pub fn name(self) -> &'static str {
        match self {
            RelationsQuery::TeaCup => "kitchen-tea-cup",
            RelationsQuery::HotDrink => "kitchen-hot-drink",
        }
    }
}

/// Mixed into the seed of the hot drink's own draws.
const SIDE_STREAM: u64 = 0x686f_742d_6472_696e;

/// How the relational series is generated.
#[derive(Clone, Debug, PartialEq)]
pub struct RelationsConfig {
    /// The chance that a piece of furniture other than the answer's table
    /// holds a cup.
    pub cup_chance: f64,
    /// The query asked.
    pub query: RelationsQuery,
    /// The true sensor model of the generated scenarios.
    pub sensors: TrueSensor,
    /// Engine settings.
    pub engine: EngineSettings,
}

impl Default for RelationsConfig {
    /// Perfect sensors, the default (noise-aware) engine, a cup on 70 % of
    /// the other furniture.
    fn default() -> RelationsConfig {
        RelationsConfig {
            cup_chance: 0.7,
            query: RelationsQuery::TeaCup,
            sensors: TrueSensor::perfect(),
            engine: EngineSettings::default(),
        }
    }
}

impl RelationsConfig {
    /// The default series with the `paper-noise` sensors.
    pub fn paper_noise() -> RelationsConfig {
        RelationsConfig {
            sensors: TrueSensor::paper_noise(),
            ..RelationsConfig::default()
        }
    }

    /// This series asking `query` instead.
    pub fn asking(self, query: RelationsQuery) -> RelationsConfig {
        RelationsConfig { query, ..self }
    }
}

/// The scenario of `seed`.
///
/// # Panics
///
/// When the config cannot make one (sensors or engine settings out of
/// range, a cup chance outside [0, 1]).
pub fn generate_relations(config: &RelationsConfig, seed: u64) -> Scenario {
    common::unwrap_generated(try_generate_relations(config, seed))
}

/// The scenario of `seed`, or why the config cannot make one.
pub fn try_generate_relations(config: &RelationsConfig, seed: u64) -> Result<Scenario, Invalid> {
    let mut rng = common::start(&config.sensors, &config.engine, seed)?;
    let mut side = rand::rngs::ChaCha8Rng::seed_from_u64(seed ^ SIDE_STREAM);
    if !(0.0..=1.0).contains(&config.cup_chance) {
        return Err(Invalid {
            part: Part::Whole,
            kind: ScenarioErrorKind::OutOfRange,
            message: format!("cup chance {} is outside [0, 1]", config.cup_chance),
        });
    }
    // The embedded scenario always loads (a test holds it).
    let base = crate::builtin(BASE).expect("the built-in kitchen-tea-cup loads");
    let kitchen: Vec<usize> = (0..PLACES.len())
        .filter(|&i| PLACES[i].0 == "kitchen")
        .collect();
    let answer = *common::one_of(&kitchen, &mut rng);
    let mut objects = Vec::new();
    let mut relations = Vec::new();
    let (mut tables, mut shelves, mut cups) = (0, 0, 0);
    for (i, &(room, at, cup_at)) in PLACES.iter().enumerate() {
        // The answer's place has a table; a lounge place may stay empty.
        let kind = if i == answer {
            "table"
        } else {
            match rng.random_range(0..if room == "lounge" { 3 } else { 2 }) {
                0 => "table",
                1 => "shelf",
                _ => continue,
            }
        };
        let count = if kind == "table" {
            &mut tables
        } else {
            &mut shelves
        };
        *count += 1;
        let id = format!("{kind}-{count}");
        let radius = if kind == "table" { 0.3 } else { 0.2 };
        let mut support = common::object_spec(id.clone(), kind, Vec2::from(at), radius, &mut rng);
        support
            .properties
            .insert("room".to_owned(), room.to_owned());
        objects.push(support);
        if i != answer && !rng.random_bool(config.cup_chance) {
            continue;
        }
        // Only the answer is a cup that answers on a kitchen table. The
        // draws from `rng` are the tea-cup series' whatever the query, so
        // that both series place the same furniture and cups seed for seed
        // (paired); the hot drink's own choices come from `side`.
        let content = if i == answer {
            match config.query {
                RelationsQuery::TeaCup => CONTENTS[0],
                RelationsQuery::HotDrink => *common::one_of(&CONTENTS[..2], &mut side),
            }
        } else if kind == "table" && room == "kitchen" {
            let drawn = *common::one_of(&CONTENTS[1..], &mut rng);
            match config.query {
                RelationsQuery::TeaCup => drawn,
                RelationsQuery::HotDrink => CONTENTS[2],
            }
        } else {
            *common::one_of(CONTENTS, &mut rng)
        };
        cups += 1;
        let cup_id = format!("cup-{cups}");
        let mut cup =
            common::object_spec(cup_id.clone(), "cup", Vec2::from(cup_at), 0.05, &mut rng);
        cup.properties
            .insert("content".to_owned(), content.to_owned());
        objects.push(cup);
        relations.push(RelationSpec {
            name: "on".to_owned(),
            of: cup_id,
            to: id,
        });
    }
    let start = Vec2::from(*common::one_of(STARTS, &mut rng));
    let (name, what) = match config.query {
        RelationsQuery::TeaCup => ("relations", "contains tea"),
        RelationsQuery::HotDrink => ("relations-shared", "contains tea or coffee"),
    };
    let query = base
        .domain()
        .query(config.query.name())
        .expect("the built-in kitchen-tea-cup declares both queries")
        .clone();
    let drawn = Drawn {
        name: format!("{name}-{seed}"),
        description: format!(
            "Generated (seed {seed}): find the cup on a table in the kitchen that {what} among {cups} cups on {tables} tables and {shelves} shelves."
        ),
        query: (base.domain().clone(), query),
        map: base.map().clone(),
        sectors: base.sectors().to_vec(),
        objects,
        relations,
        start,
    };
    common::finish(drawn, &config.sensors, &config.engine, &mut rng)
}
