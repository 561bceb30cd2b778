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
