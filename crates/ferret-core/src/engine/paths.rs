//! Travel costs from the world ([`Percept::PathCosts`]): validated against
//! what the engine knows, then held until the robot moves.

use std::collections::{BTreeMap, BTreeSet};

use ferret_lang::MAX_ACTION_COST;
use glam::Vec2;

use super::Engine;
use crate::error::{EngineError, EngineErrorKind};
use crate::paths::{PathTable, PlaceKey, Undercut};
use crate::percept::{PathCosts, Percept, Place, PlaceCosts};

/// Why `cost` is not a travel cost the world may give, if it is not: a
/// cost is finite, at least 0 and at most an action's largest, so that
/// every sum of costs stays finite. The value is shown in full where that
/// is short, else in scientific notation (`1e300`, not 301 digits).
fn not_a_cost(cost: f64) -> Option<String> {
    if cost.is_finite() && (0.0..=MAX_ACTION_COST).contains(&cost) {
        return None;
    }
    let shown = if !cost.is_finite() || cost == 0.0 || (1e-4..1e15).contains(&cost.abs()) {
        cost.to_string()
    } else {
        format!("{cost:e}")
    };
    Some(format!(
        "{shown} is not a cost: a cost is finite, at least 0 and at most 1e12 (as an action's), so that every sum of costs stays finite"
    ))
}

impl Engine {
    /// Checks percept `i`, path costs: a finite `from`, every cost a cost
    /// ([`not_a_cost`]), every place one the engine knows or that an earlier
    /// percept of the batch makes known, none named twice.
    pub(super) fn validate_paths(
        &self,
        i: usize,
        paths: &PathCosts,
        batch: &[Percept],
    ) -> Result<(), EngineError> {
        let from = paths.from;
        if !from.is_finite() {
            return Err(EngineError::percept(
                i,
                EngineErrorKind::InvalidPosition,
                format!(
                    "path costs from ({}, {}): the position is not finite",
                    from.x, from.y
                ),
            ));
        }
        let mut seen = BTreeSet::new();
        for (k, (place, cost)) in paths.to.iter().enumerate() {
            let err = |kind, why: String| {
                Err(EngineError::percept(
                    i,
                    kind,
                    format!("path cost {k} (to {place}): {why}"),
                ))
            };
            if let Some(why) = not_a_cost(*cost) {
                return err(EngineErrorKind::InvalidCost, why);
            }
            if !seen.insert(place) {
                return err(
                    EngineErrorKind::Invalid,
                    "the place is named twice in one percept".into(),
                );
            }
            if let Some((kind, why)) = self.unknown_place(place, &batch[..i]) {
                return err(kind, why);
            }
        }
        Ok(())
    }

    /// Checks percept `i`, costs between places: every cost a cost
    /// ([`not_a_cost`]), both places of every leg known (or made known by an earlier
    /// percept of the batch), no leg named twice.
    pub(super) fn validate_place_costs(
        &self,
        i: usize,
        costs: &PlaceCosts,
        batch: &[Percept],
    ) -> Result<(), EngineError> {
        let mut seen = BTreeSet::new();
        for (k, (from, to, cost)) in costs.legs.iter().enumerate() {
            let err = |kind, why: String| {
                Err(EngineError::percept(
                    i,
                    kind,
                    format!("leg {k} (from {from} to {to}): {why}"),
                ))
            };
            if let Some(why) = not_a_cost(*cost) {
                return err(EngineErrorKind::InvalidCost, why);
            }
            if !seen.insert((from, to)) {
                return err(
                    EngineErrorKind::Invalid,
                    "the leg is named twice in one percept".into(),
                );
            }
            if from == to {
                return err(
                    EngineErrorKind::Invalid,
                    "a leg from a place to itself: staying costs nothing".into(),
                );
            }
            for place in [from, to] {
                if let Some((kind, why)) = self.unknown_place(place, &batch[..i]) {
                    return err(kind, why);
                }
            }
        }
        Ok(())
    }

    /// Holds validated legs, each replacing the same leg held before. A
    /// leg to a location that did not come to exist is dropped, as a path
    /// cost to it would be.
    pub(super) fn perceive_place_costs(&mut self, costs: &PlaceCosts) {
        for (from, to, cost) in &costs.legs {
            if let (Some(a), Some(b)) = (self.place_key(from), self.place_key(to)) {
                self.belief.legs.insert((a, b), *cost);
                self.belief.leg_places.extend([a, b]);
            }
        }
        // Why rebuild: a candidate the legs place gets no key from a
        // lookahead (`Lookahead::candidate_key`), so keys may change.
        self.index.rebuild = true;
    }

    /// The engine's key of a known place; `None` for a location that does
    /// not exist.
    fn place_key(&self, place: &Place) -> Option<PlaceKey> {
        let belief = &self.belief;
        Some(match place {
            Place::Object(id) => PlaceKey::Object(belief.object(id)?),
            Place::Location(name) => {
                let (object, index) = belief.parse_location(name)?;
                let have = belief.objects[object as usize].viewpoints.len() as u32;
                (index < have).then_some(PlaceKey::Location { object, index })?
            }
            Place::Sector(name) => {
                let s = belief.sectors.iter().position(|s| &s.name == name)?;
                PlaceKey::Sector(s as u32)
            }
        })
    }

    /// Why `place` is not one the engine knows (nor `earlier` percepts of
    /// the batch make known), or `None` when it is.
    fn unknown_place(
        &self,
        place: &Place,
        earlier: &[Percept],
    ) -> Option<(EngineErrorKind, String)> {
        let new_object = |id: &str| {
            earlier
                .iter()
                .any(|p| matches!(p, Percept::Object(o) if o.id == id))
        };
        match place {
            Place::Object(id) => {
                (!self.belief.by_id.contains_key(id) && !new_object(id)).then(|| {
                    (
                        EngineErrorKind::UnknownObject,
                        format!("object `{id}` was never perceived"),
                    )
                })
            }
            Place::Location(name) => {
                let exists = match self.belief.parse_location(name) {
                    Some((o, k)) => (k as usize) < self.belief.objects[o as usize].viewpoints.len(),
                    // A location of an object new in this batch: its
                    // locations are placed when it is perceived, so only the
                    // name is checked (as for observations).
                    None => name.rsplit_once("/l").is_some_and(|(o, k)| {
                        new_object(o) && k.parse::<u32>().is_ok_and(|k| k >= 1)
                    }),
                };
                (!exists).then(|| {
                    (
                        EngineErrorKind::UnknownObject,
                        format!("`{name}` is not an observation location of a perceived object"),
                    )
                })
            }
            Place::Sector(name) => {
                let known = self.belief.sectors.iter().any(|s| &s.name == name)
                    || earlier
                        .iter()
                        .any(|p| matches!(p, Percept::Sector { name: n, .. } if n == name));
                (!known).then(|| {
                    (
                        EngineErrorKind::Invalid,
                        format!("sector `{name}` was never perceived"),
                    )
                })
            }
        }
    }

    /// Holds validated path costs, replacing any held before. A location
    /// that did not come to exist (an object new in the batch placed fewer)
    /// is dropped, as an observation of it would be.
    pub(super) fn perceive_paths(&mut self, paths: &PathCosts) {
        let costs: BTreeMap<PlaceKey, f64> = paths
            .to
            .iter()
            .filter_map(|(place, cost)| Some((self.place_key(place)?, *cost)))
            .collect();
        self.belief.paths = Some(PathTable {
            from: paths.from,
            costs,
            undercut: Undercut::NONE,
        });
        self.measure_undercut();
        // Why rebuild: a candidate key may count travel to a place without
        // a position (one only a path cost places), so keys may change.
        self.index.rebuild = true;
    }

    /// Measures how far the held costs undercut straight lines
    /// ([`Undercut`]) to the places' positions now (objects perceived since
    /// may have moved their places).
    pub(super) fn measure_undercut(&mut self) {
        let belief = &self.belief;
        let Some(table) = &belief.paths else {
            return;
        };
        let pairs = table.costs.iter().map(|(&place, &cost)| {
            let at = match place {
                PlaceKey::Object(o) => belief.objects[o as usize].at,
                PlaceKey::Location { object, index } => belief.viewpoint(object, index),
                PlaceKey::Sector(s) => Some(belief.sectors[s as usize].at),
            };
            // As `BeliefState::leg` measures the line, in f32.
            (at.map(|at| f64::from(table.from.distance(at))), cost)
        });
        let undercut = Undercut::of(pairs);
        if let Some(table) = &mut self.belief.paths {
            table.undercut = undercut;
        }
    }

    /// The robot is perceived at `at`: path costs measured elsewhere are
    /// stale, and travel falls back to straight lines until fresh ones come.
    pub(super) fn robot_moved(&mut self, at: Vec2) {
        if self.belief.paths.as_ref().is_some_and(|t| t.from != at) {
            self.belief.paths = None;
            self.index.rebuild = true;
        }
    }
}
