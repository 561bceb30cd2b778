//! The engine's errors: bad input, refused with the state unchanged.

use crate::decision::ActionId;

/// What kind of bad input an [`EngineError`] reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum EngineErrorKind {
    /// A report for an action that is not awaiting one.
    UnknownAction,
    /// A report for an action that was cancelled when the search ended
    /// (see [`crate::Found::cancelled`]).
    Cancelled,
    /// A check's report neither reads the checked fact nor says it stayed
    /// undecided (see [`crate::Check::answer`]).
    Unanswered,
    /// A percept names a feature the domain does not declare, or a
    /// complex feature where only simple features can be observed.
    UnknownFeature,
    /// A percept gives a feature the wrong number of arguments.
    WrongArity,
    /// A percept gives a value the feature cannot take.
    UnknownValue,
    /// A percept is about an object never perceived.
    UnknownObject,
    /// A probability outside `[0, 1]` (or NaN).
    ProbabilityOutOfRange,
    /// A position that is not finite.
    InvalidPosition,
    /// A travel cost that is negative, NaN or infinite
    /// ([`crate::Percept::PathCosts`]).
    InvalidCost,
    /// A percept is malformed in another way (an empty id, say).
    Invalid,
    /// The query given to the builder does not belong to the domain.
    InvalidQuery,
    /// The builder's settings make no sense (e.g. `max_undecided` of 0).
    InvalidConfig,
}

impl EngineErrorKind {
    /// The kebab-case word for it (`unknown-action`, `wrong-arity`, ...):
    /// the name the Python package and the serve protocol give it.
    pub fn name(self) -> &'static str {
        match self {
            EngineErrorKind::UnknownAction => "unknown-action",
            EngineErrorKind::Cancelled => "cancelled",
            EngineErrorKind::Unanswered => "unanswered",
            EngineErrorKind::UnknownFeature => "unknown-feature",
            EngineErrorKind::WrongArity => "wrong-arity",
            EngineErrorKind::UnknownValue => "unknown-value",
            EngineErrorKind::UnknownObject => "unknown-object",
            EngineErrorKind::ProbabilityOutOfRange => "probability-out-of-range",
            EngineErrorKind::InvalidPosition => "invalid-position",
            EngineErrorKind::InvalidCost => "invalid-cost",
            EngineErrorKind::Invalid => "invalid",
            EngineErrorKind::InvalidQuery => "invalid-query",
            EngineErrorKind::InvalidConfig => "invalid-config",
        }
    }
}

/// Bad input to the engine. The engine's state is unchanged when a call
/// returns one: percepts are validated as a whole before any is applied.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct EngineError {
    kind: EngineErrorKind,
    message: String,
    percept: Option<usize>,
    action: Option<ActionId>,
}

impl EngineError {
    pub(crate) fn percept(index: usize, kind: EngineErrorKind, what: String) -> EngineError {
        EngineError {
            kind,
            message: format!("percept {index}: {what}"),
            percept: Some(index),
            action: None,
        }
    }

    pub(crate) fn build(kind: EngineErrorKind, message: String) -> EngineError {
        EngineError {
            kind,
            message,
            percept: None,
            action: None,
        }
    }

    pub(crate) fn unknown_action(action: ActionId, pending: Option<ActionId>) -> EngineError {
        let message = match pending {
            Some(p) => format!("no action {action} awaits a report; the pending action is {p}"),
            None => format!("no action {action} awaits a report; no action is pending"),
        };
        EngineError {
            kind: EngineErrorKind::UnknownAction,
            message,
            percept: None,
            action: Some(action),
        }
    }

    pub(crate) fn cancelled(action: ActionId, object: &str) -> EngineError {
        EngineError {
            kind: EngineErrorKind::Cancelled,
            message: format!(
                "action {action} was cancelled when the search ended ({object} was found): its report is not needed"
            ),
            percept: None,
            action: Some(action),
        }
    }

    pub(crate) fn unanswered(action: ActionId, fact: String) -> EngineError {
        EngineError {
            kind: EngineErrorKind::Unanswered,
            message: format!(
                "the report of action {action} does not answer its check: expected an observation of {fact} (check.answer(value), or Observed::Undecided if the look could not decide)"
            ),
            percept: None,
            action: Some(action),
        }
    }

    /// The kind of error.
    pub fn kind(&self) -> EngineErrorKind {
        self.kind
    }

    /// The index of the offending percept in the batch, if a percept was at fault.
    pub fn percept_index(&self) -> Option<usize> {
        self.percept
    }

    /// The action id of a refused report.
    pub fn action(&self) -> Option<ActionId> {
        self.action
    }
}

#[cfg(test)]
mod names {
    use super::EngineErrorKind as K;

    /// Each name is the variant's Rust name in kebab-case: derived here a
    /// second way, from the `Debug` name.
    #[test]
    fn names_are_the_kebab_case_variants() {
        let all = [
            K::UnknownAction,
            K::Cancelled,
            K::Unanswered,
            K::UnknownFeature,
            K::WrongArity,
            K::UnknownValue,
            K::UnknownObject,
            K::ProbabilityOutOfRange,
            K::InvalidPosition,
            K::InvalidCost,
            K::Invalid,
            K::InvalidQuery,
            K::InvalidConfig,
        ];
        for k in all {
            let debug = format!("{k:?}");
            let mut kebab = String::new();
            for (i, c) in debug.chars().enumerate() {
                if c.is_ascii_uppercase() && i > 0 {
                    kebab.push('-');
                }
                kebab.push(c.to_ascii_lowercase());
            }
            assert_eq!(k.name(), kebab);
        }
    }
}
