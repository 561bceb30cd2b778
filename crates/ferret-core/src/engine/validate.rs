//! Checks on what an engine is built from: the query must have been minted
//! by the domain (the checker already refused every query that does not fit
//! it), the settings must make sense.

use ferret_lang::Domain;
use ferret_lang::model::Query;

use crate::EngineConfig;
use crate::error::{EngineError, EngineErrorKind};

/// The query was checked against this domain (or one with the same
/// features and templates), so its feature ids mean the same here.
pub(super) fn query(domain: &Domain, query: &Query) -> Result<(), EngineError> {
    if domain.owns(query) {
        return Ok(());
    }
    Err(EngineError::build(
        EngineErrorKind::InvalidQuery,
        format!(
            "query `{}` was checked against another domain: take it from this domain's `query` or `parse_query`",
            query.name()
        ),
    ))
}

/// The settings make sense.
pub(super) fn config(config: &EngineConfig) -> Result<(), EngineError> {
    match config.problem() {
        Some(p) => Err(EngineError::build(
            EngineErrorKind::InvalidConfig,
            format!("{} = {}", p.field, p.what),
        )),
        None => Ok(()),
    }
}

/// A setting of an [`EngineConfig`] outside its range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigProblem {
    /// The field, e.g. `reject` or `max_readings`.
    pub field: &'static str,
    /// Its value and why it is refused, e.g. `0.5 is outside [0, 0.5): ...`.
    pub what: String,
}

impl EngineConfig {
    /// The first setting outside its range, or `None` when every one makes
    /// sense. [`crate::EngineBuilder::try_build`] refuses such settings;
    /// a driver that reads them from a file can name the field itself.
    pub fn problem(&self) -> Option<ConfigProblem> {
        let c = self;
        let problems: [(&'static str, bool, String); 8] = [
            (
                "viewpoint_radius",
                c.viewpoint_radius.is_finite() && c.viewpoint_radius > 0.0,
                format!("{} must be a positive number of metres", c.viewpoint_radius),
            ),
            (
                "max_undecided",
                c.max_undecided > 0,
                "0 must be at least 1: no feature could ever be checked".into(),
            ),
            (
                "accept",
                c.accept > 0.5 && c.accept <= 1.0,
                format!(
                    "{} is outside (0.5, 1]: a feature must be more likely than not to be accepted",
                    c.accept
                ),
            ),
            (
                "reject",
                (0.0..0.5).contains(&c.reject),
                format!(
                    "{} is outside [0, 0.5): a feature must be less likely than not to be rejected",
                    c.reject
                ),
            ),
            (
                "max_readings",
                c.max_readings > 0,
                "0 must be at least 1: no feature could ever be read".into(),
            ),
            (
                "repeat_correlation",
                (0.0..1.0).contains(&c.repeat_correlation),
                format!(
                    "{} is outside [0, 1): a probability below 1 (at 1 a look from the same place could never tell anything new)",
                    c.repeat_correlation
                ),
            ),
            (
                "same_place",
                c.same_place.is_finite() && c.same_place >= 0.0,
                format!("{} must be a non-negative number of metres", c.same_place),
            ),
            (
                "explore_below",
                (0.0..=1.0).contains(&c.explore_below),
                format!("{} is outside [0, 1]: it is a probability", c.explore_below),
            ),
        ];
        problems
            .into_iter()
            .find(|(_, ok, _)| !ok)
            .map(|(field, _, what)| ConfigProblem { field, what })
    }
}
