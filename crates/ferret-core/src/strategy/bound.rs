//! [`TravelBound`]: what a candidate's score can be at most, wherever the
//! robot stands, so that the engine can skip candidates whose score depends
//! on travel without computing it (issue 14: `ratio` and `nearest` at
//! 100 000 candidates).

use glam::Vec2;

/// An upper bound on a candidate's score as a function of the robot's
/// position r: `−(base + per_metre · L(r))`, with
/// L(r) = max(0, |r − anchor| − reach) a lower bound on the travel to any
/// of the candidate's open checks (their sites lie within `reach` of
/// `anchor`; `reach` is infinite when some check has no site, which costs
/// no travel).
///
/// **Contract** (see [`super::Strategy::candidate_bound`]): for every robot
/// position, the score [`super::Strategy::best_candidate`] compares for
/// the candidate is at most [`TravelBound::upper`]. It holds for any
/// travel cost at least the straight-line distance (a path is never
/// shorter than the line).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TravelBound {
    /// The score's bound with no travel, negated (≥ 0 for costs ≥ 0).
    pub base: f64,
    /// How much each metre of travel lowers the bound (≥ 0).
    pub per_metre: f64,
    /// A point near the candidate's sites (the object's position).
    pub anchor: Vec2,
    /// Every site of an open check is within this distance of `anchor`.
    pub reach: f32,
}

impl TravelBound {
    /// A bound that ignores travel: the score is at most `−base` anywhere.
    pub fn fixed(base: f64) -> TravelBound {
        TravelBound {
            base,
            per_metre: 0.0,
            anchor: Vec2::ZERO,
            reach: f32::INFINITY,
        }
    }

    /// The bound on `sites` (the sites of the open checks, `None` for a
    /// check without one) around `anchor` (the first site when `None`).
    pub fn around(
        base: f64,
        per_metre: f64,
        anchor: Option<Vec2>,
        sites: impl IntoIterator<Item = Option<Vec2>>,
    ) -> TravelBound {
        let mut bound = TravelBound {
            base,
            per_metre,
            anchor: anchor.unwrap_or(Vec2::ZERO),
            reach: 0.0,
        };
        let mut anchored = anchor.is_some();
        for site in sites {
            match site {
                None => bound.reach = f32::INFINITY,
                Some(s) if !anchored => {
                    bound.anchor = s;
                    anchored = true;
                }
                Some(s) => bound.reach = bound.reach.max(bound.anchor.distance(s)),
            }
        }
        if !anchored {
            bound.reach = f32::INFINITY;
        }
        bound
    }

    /// The lower bound on travel from `robot`, L(r). The reach is widened
    /// by a little more than f32 rounding, so that L never exceeds the
    /// computed distance to a site.
    pub fn least_travel(&self, robot: Vec2) -> f64 {
        let reach = self.reach * (1.0 + 1e-5) + 1e-4;
        f64::from((robot.distance(self.anchor) - reach).max(0.0))
    }

    /// The bound on the score with the robot at `robot`.
    pub fn upper(&self, robot: Vec2) -> f64 {
        let travel = self.least_travel(robot);
        // ∞ per metre with no travel is no penalty, not NaN.
        let travel = if self.per_metre > 0.0 && travel > 0.0 {
            self.per_metre * travel
        } else {
            0.0
        };
        -(self.base + travel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// L(r) by hand: sites at (1, 0) and (3, 0) around the anchor (2, 0)
    /// reach 1; from (10, 0) the nearest site is 7 away and L ≈ 7; from
    /// inside the reach L is 0; a site-less check makes L 0 everywhere.
    #[test]
    fn least_travel_is_below_the_distance_to_every_site() {
        let sites = [Some(Vec2::new(1.0, 0.0)), Some(Vec2::new(3.0, 0.0))];
        let b = TravelBound::around(2.0, 0.5, Some(Vec2::new(2.0, 0.0)), sites);
        assert_eq!(b.reach, 1.0);
        let l = b.least_travel(Vec2::new(10.0, 0.0));
        assert!(l <= 7.0 && l > 7.0 - 1e-3, "{l}");
        assert_eq!(b.least_travel(Vec2::new(2.5, 0.0)), 0.0);
        assert!((b.upper(Vec2::new(10.0, 0.0)) - -(2.0 + 0.5 * l)).abs() < 1e-12);
        let free = TravelBound::around(2.0, 0.5, None, [Some(Vec2::ONE), None]);
        assert_eq!(free.least_travel(Vec2::splat(100.0)), 0.0);
        assert_eq!(TravelBound::fixed(3.0).upper(Vec2::splat(1e6)), -3.0);
    }
}
