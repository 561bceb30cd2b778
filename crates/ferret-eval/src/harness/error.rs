//! The harness's errors.

use std::fmt;

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HarnessErrorKind {
    /// A workload name nobody knows.
    UnknownWorkload,
    /// A strategy name nobody knows.
    UnknownStrategy,
    /// A `--shard` that is not `i/n` with `0 <= i < n`.
    BadShard,
    /// A `--checks` or `--target` value nobody knows, or engine settings a
    /// scenario refuses.
    BadSetting,
    /// A `--mismatch` list that is empty, holds something other than a
    /// number from 0 to `ferret_sim::MAX_MISMATCH`, or a factor twice.
    BadMismatch,
    /// No workload, no strategy or no checks.
    Empty,
    /// A scenario file (`--scenario`) could not be read or is refused.
    Scenario,
    /// The thread pool could not be built.
    Threads,
    /// An instance could not be solved or evaluated.
    Solve,
    /// A shard file could not be read or parsed, or shards overlap.
    Shard,
    /// An output could not be written or rendered.
    Output,
    /// A numeric setting of [`super::Config`] outside its range (the
    /// message gives the range and the limit's name).
    OutOfRange(Setting),
}

impl HarnessErrorKind {
    /// Whether the sweep's own description was refused (an unknown name, a
    /// bad shard or setting, nothing to run, a number out of range), as
    /// opposed to a failure while running it: a driver reports the first as
    /// bad input.
    pub fn is_bad_input(self) -> bool {
        match self {
            HarnessErrorKind::UnknownWorkload
            | HarnessErrorKind::UnknownStrategy
            | HarnessErrorKind::BadShard
            | HarnessErrorKind::BadSetting
            | HarnessErrorKind::BadMismatch
            | HarnessErrorKind::Empty
            | HarnessErrorKind::Scenario
            | HarnessErrorKind::OutOfRange(_) => true,
            HarnessErrorKind::Threads
            | HarnessErrorKind::Solve
            | HarnessErrorKind::Shard
            | HarnessErrorKind::Output => false,
        }
    }
}

/// A numeric setting of a sweep, as [`HarnessErrorKind::OutOfRange`] names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Setting {
    /// [`super::Config::episodes`] (`--episodes`).
    Episodes,
    /// [`super::Config::family_tests`] (`--tests`).
    FamilyTests,
    /// [`super::Config::threads`] (`--threads`).
    Threads,
}

impl Setting {
    /// The `ferret eval` option that sets it (`--episodes`, `--tests`, `--threads`).
    pub fn option(self) -> &'static str {
        match self {
            Setting::Episodes => "--episodes",
            Setting::FamilyTests => "--tests",
            Setting::Threads => "--threads",
        }
    }
}

/// An error of the harness, with a message meant for people.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct HarnessError {
    kind: HarnessErrorKind,
    message: String,
}

impl HarnessError {
    pub(crate) fn new(kind: HarnessErrorKind, message: impl Into<String>) -> HarnessError {
        HarnessError {
            kind,
            message: message.into(),
        }
    }

    /// What went wrong.
    pub fn kind(&self) -> HarnessErrorKind {
        self.kind
    }

    /// The message.
    pub fn message(&self) -> &str {
        &self.message
    }
}

impl fmt::Display for HarnessError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for HarnessError {}
