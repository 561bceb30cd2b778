//! The engine's step state as plain data: the action in flight and what a
//! choice came to.

use crate::decision::{Check, Decision};

/// What an issued action is about.
pub(super) enum Target {
    /// A leaf of a candidate's tree, reading a fact.
    Leaf {
        candidate: u32,
        node: u32,
        fact: u32,
    },
    /// A sector to explore.
    Sector(u32),
}

/// The action in flight: the decision that issued it and its target.
pub(super) struct Pending {
    pub decision: Decision,
    pub target: Target,
}

/// What the choice came to.
pub(super) enum Chosen {
    /// Check a leaf.
    Check(Check, Target, String),
    /// The strategy ended the search: `Accepted` or `Failed(GaveUp)`.
    Stop(Decision, String),
}
