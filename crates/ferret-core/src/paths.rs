//! The travel costs the world gave ([`crate::Percept::PathCosts`]), as the
//! belief holds them: pure data, keyed by the engine's own indices, valid
//! only at the robot position they were measured from.
//!
//! Why the engine keeps them instead of measuring: it knows no map (the
//! world's business, see ARCHITECTURE.md), only points in the plane, so a
//! straight line is all it can compute; a world that knows the walls says
//! what driving really costs, and the engine counts that where it has it.

use std::collections::BTreeMap;

use glam::Vec2;

/// A place the engine knows, resolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum PlaceKey {
    /// Observation location `index` of object `object`.
    Location { object: u32, index: u32 },
    /// Object `object` itself.
    Object(u32),
    /// Sector `sector` (its index in perception order).
    Sector(u32),
}

/// The costs of one [`crate::PathCosts`] percept.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct PathTable {
    /// The robot position they were measured from.
    pub from: Vec2,
    /// What driving from `from` to each place costs.
    pub costs: BTreeMap<PlaceKey, f64>,
}

impl PathTable {
    /// The cost of driving to `place` from `robot`: the world's, when it
    /// measured it from there; `None` otherwise (the caller falls back to
    /// the straight line).
    pub fn cost(&self, robot: Vec2, place: PlaceKey) -> Option<f64> {
        if robot != self.from {
            return None;
        }
        self.costs.get(&place).copied()
    }
}
