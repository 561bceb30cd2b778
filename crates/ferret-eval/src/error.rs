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
    /// A test appears twice in the candidates' features (instances are
    /// read-once: each test appears at most once).
    TestUsedTwice,
    /// An `and` or an `or` with no children.
    EmptyJunction,
    /// `candidates` is empty.
    NoCandidates,
    /// More tests than the solver represents ([`crate::Instance::MAX_TESTS`]).
    TooManyTests,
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
            InstanceErrorKind::TestUsedTwice => "test used twice",
            InstanceErrorKind::EmptyJunction => "empty and/or",
            InstanceErrorKind::NoCandidates => "no candidates",
            InstanceErrorKind::TooManyTests => "too many tests",
        };
        f.write_str(s)
    }
}

/// An instance that could not be read or does not validate.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{kind}: {message}")]
pub struct InstanceError {
    kind: InstanceErrorKind,
    message: String,
}

impl InstanceError {
    pub(crate) fn new(kind: InstanceErrorKind, message: impl Into<String>) -> InstanceError {
        InstanceError {
            kind,
            message: message.into(),
        }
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
}

impl fmt::Display for SolveErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            SolveErrorKind::TooLarge => "instance too large",
            SolveErrorKind::InvalidChoice => "invalid policy choice",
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
