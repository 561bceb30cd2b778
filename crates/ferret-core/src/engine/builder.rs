//! Building an engine: the domain, the query, the seed, the strategy and
//! the settings, checked once.

use std::sync::Arc;

use ferret_lang::Domain;
use ferret_lang::model::{FeatureKind, Query};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

use super::{Engine, index, validate};
use crate::belief::BeliefState;
use crate::config::EngineConfig;
use crate::error::EngineError;
use crate::odds::OddsTally;
use crate::strategy::{self, Strategy};

/// Builds an [`Engine`]; see [`Engine::builder`].
pub struct EngineBuilder {
    domain: Arc<Domain>,
    query: Query,
    seed: u64,
    config: EngineConfig,
    /// `None`: the default ([`crate::strategy::default_strategy`]).
    strategy: Option<Box<dyn Strategy>>,
}

impl EngineBuilder {
    /// The seed of the engine's only source of randomness (tie-breaks). Default 0.
    pub fn seed(mut self, seed: u64) -> EngineBuilder {
        self.seed = seed;
        self
    }

    /// The selection criterion. Default: the best measured one for the
    /// search's situation, or the paper's rule under
    /// [`EngineConfig::paper`] ([`crate::strategy::default_choice`] says
    /// which and why; [`Engine::default_choice`] tells it afterwards).
    pub fn strategy(mut self, strategy: impl Strategy + 'static) -> EngineBuilder {
        self.strategy = Some(Box::new(strategy));
        self
    }

    /// A boxed selection criterion.
    pub fn boxed_strategy(mut self, strategy: Box<dyn Strategy>) -> EngineBuilder {
        self.strategy = Some(strategy);
        self
    }

    /// The settings.
    pub fn config(mut self, config: EngineConfig) -> EngineBuilder {
        self.config = config;
        self
    }

    /// The engine, with no percept yet.
    ///
    /// # Panics
    /// If the query was minted by another domain or the settings are
    /// invalid; [`EngineBuilder::try_build`] returns the reason instead. A
    /// query from [`Domain::query`] or [`Domain::parse_query`] of the same
    /// domain always belongs to it, and the checker has refused every query
    /// the engine could not run.
    pub fn build(self) -> Engine {
        match self.try_build() {
            Ok(engine) => engine,
            Err(e) => panic!("{e}"),
        }
    }

    /// The engine, or why the query or the settings are refused: a query
    /// checked against another domain ([`Domain::owns`]); a setting out of
    /// its range ([`EngineConfig::problem`]).
    pub fn try_build(self) -> Result<Engine, EngineError> {
        validate::query(&self.domain, &self.query)?;
        validate::config(&self.config)?;
        let leaf_costs = self
            .domain
            .features()
            .iter()
            .map(|f| match &f.kind() {
                FeatureKind::Simple(s) => {
                    let t = self.domain.template(s.template());
                    t.actions().iter().map(|a| self.domain.cost(a.name())).sum()
                }
                FeatureKind::Complex(_) => 0.0,
            })
            .collect();
        let belief = BeliefState {
            viewpoint_radius: self.config.viewpoint_radius,
            ..BeliefState::default()
        };
        let target = self.config.target.unwrap_or(self.domain.target());
        let (strategy, default_choice) = match self.strategy {
            Some(s) => (s, None),
            None => (
                strategy::default_strategy(&self.domain, &self.config),
                Some(strategy::default_choice(&self.domain, &self.config)),
            ),
        };
        Ok(Engine {
            domain: self.domain,
            query: self.query,
            config: self.config,
            strategy,
            default_choice,
            rng: ChaCha8Rng::seed_from_u64(self.seed),
            belief,
            candidates: Vec::new(),
            leaf_costs,
            pending: None,
            next_action: 1,
            found: None,
            found_traced: false,
            cancelled: None,
            accepted: None,
            failed: None,
            satisfied: Vec::new(),
            found_note: None,
            index: index::CandidateIndex::default(),
            target,
            odds: OddsTally::default(),
            decisions: 0,
            observations: 0,
            evaluations: 0,
            trace: Vec::new(),
            changed: Default::default(),
            adaptation: Default::default(),
            watchers: Default::default(),
        })
    }
}

impl Engine {
    /// Starts building an engine that answers `query` in `domain`.
    pub fn builder(domain: impl Into<Arc<Domain>>, query: Query) -> EngineBuilder {
        EngineBuilder {
            domain: domain.into(),
            query,
            seed: 0,
            config: EngineConfig::default(),
            strategy: None,
        }
    }
}
