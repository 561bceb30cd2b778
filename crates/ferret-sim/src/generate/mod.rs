//! Random scenarios, one generator per module: [`series1`] (the paper's
//! first series: a marked gas bottle, `gen`), [`series2`] (the second: a
//! cup or garbage can smelling of ethanol, `gen2`) and [`houses`]
//! (procedural homes of 2–6 rooms with occluding furniture, either
//! series, `houses`) and [`relations`] (the cup on a table in the kitchen
//! that contains tea, `relations`). Each is deterministic: the same config and seed give
//! the same scenario, and every scenario it returns passed
//! [`Scenario::new`]. [`Generator`] names one of them with its config, for
//! the evaluation workloads:
//!
//! ```
//! use ferret_sim::{Generator, HouseConfig};
//!
//! let homes = Generator::Houses(HouseConfig::default());
//! let s = homes.generate(1234);
//! // The name says the series drawn: houses-s1-1234 or houses-s2-1234.
//! assert!(s.name().starts_with("houses-s"));
//! // Every room is a sector with its floor, and one object is the answer.
//! assert!(s.sectors().iter().all(|k| k.area.len() == 1));
//! assert_eq!(s.answers().len(), 1);
//! ```

mod common;
pub mod houses;
mod open;
mod plan;
pub mod relations;
pub mod series1;
pub mod series2;

pub use houses::{HouseConfig, generate_house, try_generate_house};
pub use relations::{RelationsConfig, RelationsQuery, generate_relations, try_generate_relations};
pub use series1::{GeneratorConfig, generate, try_generate};
pub use series2::{generate2, try_generate2};

use crate::error::Invalid;
use crate::scenario::Scenario;
use crate::sensor::TrueSensor;

/// A generator with its config: what a generated workload draws each
/// seed's scenario from.
#[derive(Clone, Debug, PartialEq)]
pub enum Generator {
    /// Series 1 in one open room ([`try_generate`]).
    Series1(GeneratorConfig),
    /// Series 2 in one open room ([`try_generate2`]).
    Series2(GeneratorConfig),
    /// Homes, either series ([`try_generate_house`]).
    Houses(HouseConfig),
    /// The relational series ([`try_generate_relations`]).
    Relations(RelationsConfig),
}

impl Generator {
    /// The scenario of `seed`, or why the config cannot make one.
    pub fn try_generate(&self, seed: u64) -> Result<Scenario, Invalid> {
        match self {
            Generator::Series1(c) => try_generate(c, seed),
            Generator::Series2(c) => try_generate2(c, seed),
            Generator::Houses(c) => try_generate_house(c, seed),
            Generator::Relations(c) => try_generate_relations(c, seed),
        }
    }

    /// The scenario of `seed`.
    ///
    /// # Panics
    ///
    /// When the config cannot make one, as [`generate`].
    pub fn generate(&self, seed: u64) -> Scenario {
        common::unwrap_generated(self.try_generate(seed))
    }

    /// The true sensors of its scenarios.
    pub fn sensors(&self) -> &TrueSensor {
        match self {
            Generator::Series1(c) | Generator::Series2(c) => &c.sensors,
            Generator::Houses(c) => &c.sensors,
            Generator::Relations(c) => &c.sensors,
        }
    }
}

impl Default for Generator {
    /// Series 1 with the default config (`gen`).
    fn default() -> Generator {
        Generator::Series1(GeneratorConfig::default())
    }
}
