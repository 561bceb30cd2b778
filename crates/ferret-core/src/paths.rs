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

use crate::strategy::TravelBound;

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
    /// How far the costs fall short of the straight lines from `from` to
    /// their places.
    pub undercut: Undercut,
}

/// How far a world's path costs may fall short of straight lines: every
/// cost is at least `scale` · line − `slack`, the places without a cost
/// keeping their line (`scale` ≤ 1, `slack` ≥ 0).
///
/// Why: travel bounds assume a drive costs at least its straight line
/// ([`crate::strategy::TravelBound`]); a world's costs may undercut it (a
/// cost to the cell beside an object, or in another unit), so the bounds
/// are weakened by this much while the costs are held.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Undercut {
    pub scale: f32,
    pub slack: f32,
}

impl Undercut {
    /// Costs that never undercut the line.
    pub const NONE: Undercut = Undercut {
        scale: 1.0,
        slack: 0.0,
    };

    /// The undercut of costs given as (straight line, cost) pairs, a line
    /// `None` where the place has no position: of a few scales, the one
    /// that weakens the bound least at the lines' mean length, each with
    /// the least slack that makes it hold.
    pub fn of(pairs: impl Iterator<Item = (Option<f64>, f64)> + Clone) -> Undercut {
        if pairs.clone().any(|(line, _)| line.is_none()) {
            return Undercut {
                scale: 1.0,
                slack: f32::INFINITY,
            };
        }
        let pairs = pairs.map(|(line, cost)| (line.unwrap_or(0.0), cost));
        let (n, total) = pairs
            .clone()
            .fold((0usize, 0.0), |(n, t), (l, _)| (n + 1, t + l));
        if n == 0 {
            return Undercut::NONE;
        }
        let mean = total / n as f64;
        let least_ratio = pairs
            .clone()
            .filter(|&(l, _)| l > 0.0)
            .map(|(l, c)| c / l)
            .fold(1.0f64, f64::min);
        let slack_at = |scale: f64| {
            pairs
                .clone()
                .map(|(l, c)| scale * l - c)
                .fold(0.0f64, f64::max)
        };
        [1.0, 0.75, 0.5, 0.25, least_ratio]
            .into_iter()
            .filter(|&k| k > 0.0 && k <= 1.0)
            .map(|k| (k, slack_at(k)))
            .max_by(|a, b| (a.0 * mean - a.1).total_cmp(&(b.0 * mean - b.1)))
            .map_or(
                Undercut {
                    scale: 1.0,
                    slack: f32::INFINITY,
                },
                |(k, d)| Undercut {
                    scale: k as f32,
                    // Rounded up, so that the bound holds in f32.
                    slack: (d * (1.0 + 1e-6) + 1e-6) as f32,
                },
            )
    }

    /// `bound` weakened to hold for travel that undercuts straight lines
    /// so: at distance D beyond the reach, travel is at least
    /// scale · D − slack = scale · (D − slack / scale).
    pub fn widen(&self, bound: TravelBound) -> TravelBound {
        if *self == Undercut::NONE {
            return bound;
        }
        TravelBound {
            per_metre: bound.per_metre * f64::from(self.scale),
            reach: bound.reach + self.slack / self.scale,
            ..bound
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: lines 10 and 4 with costs 5 and 4 (mean line 7). Scale 1
    /// needs slack 5 (7 − 5 = 2 at the mean), 0.75 needs 2.5 (2.75), 0.5
    /// needs none (3.5), 0.25 none (1.75): 0.5 it is. A place without a
    /// position leaves no bound on travel; no costs, no undercut.
    #[test]
    fn the_undercut_weakens_the_bound_least_at_the_mean_line() {
        let u = Undercut::of([(Some(10.0), 5.0), (Some(4.0), 4.0)].into_iter());
        assert_eq!(u.scale, 0.5);
        assert!(u.slack < 1e-5, "{u:?}");
        let u = Undercut::of([(Some(10.0), 12.0), (None, 1.0)].into_iter());
        assert_eq!(u.slack, f32::INFINITY);
        assert_eq!(Undercut::of(std::iter::empty()), Undercut::NONE);
        // Costs above the line undercut nothing.
        let u = Undercut::of([(Some(3.0), 3.5), (Some(0.0), 0.0)].into_iter());
        assert_eq!(u.scale, 1.0);
        assert!(u.slack < 1e-5, "{u:?}");
    }
}
