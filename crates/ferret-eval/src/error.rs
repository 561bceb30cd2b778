//! Typed errors: a malformed or invalid instance, and a problem too large to solve.

use std::fmt;

/// What is wrong with an instance ([`InstanceError::kind`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum InstanceErrorKind {
    /// Not JSON, or JSON of the wrong shape (a missing field, an unknown
    /// field, a number where a string was expected...).
    Json,
    /// A test's probability `p` is outside `[0, 1]` (or NaN).
    ProbabilityOutOfRange,
    /// A test's cost is negative, NaN or infinite.
    InvalidCost,
    /// A coordinate of `start` or of a test's `at` is NaN or infinite.
    InvalidPosition,
    /// A test or candidate name is empty.
    EmptyName,
    /// Two tests have the same name.
    DuplicateTest,
    /// Two candidates have the same name.
    DuplicateCandidate,
    /// A feature names a test that `tests` does not declare.
    UnknownTest,
    /// An `and` or an `or` with no children.
    EmptyJunction,
    /// `candidates` is empty.
    NoCandidates,
    /// More tests than the solver represents ([`crate::Instance::MAX_TESTS`]),
    /// or none where some are needed (a generated family of 0 tests).
    TooManyTests,
    /// More leaves than [`crate::MAX_LEAVES`] (only shared tests allow
    /// more leaves than tests).
    TooManyLeaves,
    /// A feature nested deeper than [`crate::MAX_FEATURE_DEPTH`].
    TooDeep,
    /// `distances` is malformed: not square, not 0 on its diagonal, a site
    /// named twice, or given with coordinates (`start`, `at`).
    InvalidDistances,
    /// A text or file longer than [`crate::MAX_JSON_BYTES`].
    TooLarge,
    /// The file could not be read (missing, unreadable, not UTF-8).
    Read,
}

impl fmt::Display for InstanceErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            InstanceErrorKind::Json => "malformed JSON",
            InstanceErrorKind::ProbabilityOutOfRange => "probability out of range",
            InstanceErrorKind::InvalidCost => "invalid cost",
            InstanceErrorKind::InvalidPosition => "invalid position",
            InstanceErrorKind::EmptyName => "empty name",
            InstanceErrorKind::DuplicateTest => "duplicate test",
            InstanceErrorKind::DuplicateCandidate => "duplicate candidate",
            InstanceErrorKind::UnknownTest => "unknown test",
            InstanceErrorKind::EmptyJunction => "empty and/or",
            InstanceErrorKind::NoCandidates => "no candidates",
            InstanceErrorKind::TooManyTests => "too many tests",
            InstanceErrorKind::TooManyLeaves => "too many leaves",
            InstanceErrorKind::TooDeep => "nested too deep",
            InstanceErrorKind::InvalidDistances => "invalid distances",
            InstanceErrorKind::TooLarge => "instance too large",
            InstanceErrorKind::Read => "cannot read",
        };
        f.write_str(s)
    }
}

/// An instance that could not be read or does not validate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{kind}: {}{message}", field.as_ref().map_or(String::new(), |f| format!("{f}: ")))]
pub struct InstanceError {
    kind: InstanceErrorKind,
    field: Option<String>,
    message: String,
}

impl InstanceError {
    pub(crate) fn new(kind: InstanceErrorKind, message: impl Into<String>) -> InstanceError {
        InstanceError {
            kind,
            field: None,
            message: message.into(),
        }
    }

    /// An error about one field of the JSON (`tests.x0.p`, `start`).
    pub(crate) fn at(
        kind: InstanceErrorKind,
        field: impl Into<String>,
        message: impl Into<String>,
    ) -> InstanceError {
        InstanceError {
            kind,
            field: Some(field.into()),
            message: message.into(),
        }
    }

    /// The JSON field at fault, as a path (`tests.x0.p`, `start`,
    /// `tests."a b".at`), when the error is about one field.
    pub fn field(&self) -> Option<&str> {
        self.field.as_deref()
    }

    /// What kind of problem this is.
    pub fn kind(&self) -> InstanceErrorKind {
        self.kind
    }

    /// The problem in words, naming the test or candidate concerned
    /// (for [`InstanceErrorKind::Json`], serde_json's message with line and column).
    pub fn message(&self) -> &str {
        &self.message
    }
}

/// What went wrong while solving ([`SolveError::kind`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum SolveErrorKind {
    /// The state space does not fit the memory budget.
    TooLarge,
    /// A policy chose a test that is already known or can no longer
    /// matter (its value cannot change the outcome).
    InvalidChoice,
    /// The computation does not apply to this instance (the engine bridge
    /// on an instance with shared tests).
    Unsupported,
}

impl fmt::Display for SolveErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SolveErrorKind::TooLarge => "instance too large",
            SolveErrorKind::InvalidChoice => "invalid policy choice",
            SolveErrorKind::Unsupported => "unsupported",
        })
    }
}

/// The solver could not finish: the instance is too large for the memory
/// budget, or a policy under evaluation made an invalid choice.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{kind}: {message}")]
pub struct SolveError {
    kind: SolveErrorKind,
    message: String,
}

impl SolveError {
    pub(crate) fn new(kind: SolveErrorKind, message: impl Into<String>) -> SolveError {
        SolveError {
            kind,
            message: message.into(),
        }
    }

    /// What kind of problem this is.
    pub fn kind(&self) -> SolveErrorKind {
        self.kind
    }

    /// The problem in words (for [`SolveErrorKind::TooLarge`]: what was
    /// needed, the budget, and what would fit).
    pub fn message(&self) -> &str {
        &self.message
    }
}
