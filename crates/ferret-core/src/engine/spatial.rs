//! The candidates whose score depends on travel, in a grid of their
//! anchors, so that a decision scores only those whose
//! [`TravelBound`] reaches the best score found (issue 14: `ratio` at
//! 100 000 candidates with travel).
//!
//! Each bucket keeps the least base, the least cost per metre, the box of
//! its anchors and the largest reach of its members, which bound every
//! member's score from above wherever the robot stands; a decision looks
//! at the members of the buckets whose bound reaches the cut only. About
//! √n buckets of √n members each, so a decision at 100 000 candidates looks
//! at a few hundred buckets and the members of those near the robot.

use std::collections::BTreeMap;

use glam::Vec2;

use crate::paths::Undercut;
use crate::strategy::TravelBound;

/// Below this many members one bucket holds them all.
const ONE_CELL: usize = 256;

type BucketKey = (i32, i32);

/// What bounds every member of a bucket.
#[derive(Clone, Copy, Debug)]
struct Summary {
    base: f64,
    per_metre: f64,
    min: Vec2,
    max: Vec2,
    reach: f32,
}

impl Summary {
    /// At most every member's [`TravelBound::upper`] at `robot`, widened
    /// by `undercut`.
    fn upper(&self, robot: Vec2, undercut: Undercut) -> f64 {
        // The distance from the robot to the box, at most to any anchor.
        let bound = TravelBound {
            base: self.base,
            per_metre: self.per_metre,
            anchor: robot.clamp(self.min, self.max),
            reach: self.reach,
        };
        undercut.widen(bound).upper(robot)
    }
}

#[derive(Clone, Debug, Default)]
struct Bucket {
    members: Vec<u32>,
    /// `None` when a member came, left or changed since it was computed.
    summary: Option<Summary>,
}

/// The grid; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct BoundGrid {
    /// The side of a bucket; infinite while one bucket holds everything.
    side: f32,
    buckets: BTreeMap<BucketKey, Bucket>,
    /// Per candidate: its bucket and its bound.
    place: Vec<Option<(BucketKey, TravelBound)>>,
    len: usize,
    /// How many members the side was chosen for.
    sized_for: usize,
}

impl Default for BoundGrid {
    fn default() -> BoundGrid {
        BoundGrid {
            side: f32::INFINITY,
            buckets: BTreeMap::new(),
            place: Vec::new(),
            len: 0,
            sized_for: 0,
        }
    }
}

/// Where member `c` goes in its bucket: by base (bases are never NaN), then
/// candidate.
fn order(place: &[Option<(BucketKey, TravelBound)>], c: u32) -> (f64, u32) {
    (
        place[c as usize].map_or(f64::NEG_INFINITY, |(_, b)| b.base),
        c,
    )
}

/// A bound the grid can order: NaN parts count as the loosest bound.
fn clean(mut b: TravelBound) -> TravelBound {
    if b.base.is_nan() {
        b.base = f64::NEG_INFINITY;
    }
    // Infinite per metre is a fair bound, but ∞ · 0 is not a number.
    if b.per_metre.is_nan() || b.per_metre < 0.0 || b.per_metre.is_infinite() {
        b.per_metre = 0.0;
    }
    if !b.anchor.is_finite() {
        b.anchor = Vec2::ZERO;
        b.reach = f32::INFINITY;
    }
    if b.reach.is_nan() {
        b.reach = f32::INFINITY;
    }
    b
}

impl BoundGrid {
    /// How many candidates it holds.
    pub fn len(&self) -> usize {
        self.len
    }

    fn key(&self, at: Vec2) -> BucketKey {
        if self.side.is_infinite() {
            return (0, 0);
        }
        let k = |x: f32| (x / self.side).floor().clamp(-1e9, 1e9) as i32;
        (k(at.x), k(at.y))
    }

    /// Puts candidate `c` in with `bound` (replacing what it had). A
    /// bucket's members stay sorted by base, then candidate.
    pub fn insert(&mut self, c: u32, bound: TravelBound) {
        self.remove(c);
        let bound = clean(bound);
        let key = self.key(bound.anchor);
        let i = c as usize;
        if i >= self.place.len() {
            self.place.resize(i + 1, None);
        }
        self.place[i] = Some((key, bound));
        let place = &self.place;
        let bucket = self.buckets.entry(key).or_default();
        let at = bucket
            .members
            .partition_point(|&m| order(place, m) < (bound.base, c));
        bucket.members.insert(at, c);
        bucket.summary = None;
        self.len += 1;
    }

    /// Takes candidate `c` out, if it is in.
    pub fn remove(&mut self, c: u32) {
        let Some((key, _)) = self.place.get_mut(c as usize).and_then(Option::take) else {
            return;
        };
        self.len -= 1;
        let Some(bucket) = self.buckets.get_mut(&key) else {
            return;
        };
        if let Some(at) = bucket.members.iter().position(|&m| m == c) {
            bucket.members.remove(at);
        }
        bucket.summary = None;
        if bucket.members.is_empty() {
            self.buckets.remove(&key);
        }
    }

    /// Chooses the bucket side again when the membership grew or shrank
    /// much since it was chosen: √n buckets of √n members over the anchors'
    /// box.
    fn resize(&mut self) {
        let n = self.len;
        let fits = if self.sized_for == 0 {
            n < ONE_CELL
        } else {
            n <= 2 * self.sized_for && 4 * n >= self.sized_for
        };
        if fits {
            return;
        }
        let members: Vec<(u32, TravelBound)> = self
            .place
            .iter()
            .enumerate()
            .filter_map(|(c, p)| p.map(|(_, b)| (c as u32, b)))
            .collect();
        let (mut min, mut max) = (Vec2::splat(f32::INFINITY), Vec2::splat(f32::NEG_INFINITY));
        for (_, b) in &members {
            min = min.min(b.anchor);
            max = max.max(b.anchor);
        }
        let extent = (max - min).max(Vec2::ZERO);
        let root = (n as f32).sqrt().max(1.0);
        let side = (extent.x * extent.y / root)
            .sqrt()
            .max(extent.x.max(extent.y) / root);
        self.side = if n < ONE_CELL || !side.is_finite() || side <= 0.0 {
            f32::INFINITY
        } else {
            side.max(1e-3)
        };
        self.sized_for = n.max(1);
        self.buckets.clear();
        self.place.iter_mut().for_each(|p| *p = None);
        self.len = 0;
        for (c, b) in members {
            self.insert(c, b);
        }
    }

    /// Brings every bucket's summary up to date.
    fn summarise(&mut self) {
        self.resize();
        for bucket in self.buckets.values_mut() {
            if bucket.summary.is_some() {
                continue;
            }
            let mut s = Summary {
                base: f64::INFINITY,
                per_metre: f64::INFINITY,
                min: Vec2::splat(f32::INFINITY),
                max: Vec2::splat(f32::NEG_INFINITY),
                reach: 0.0,
            };
            for &c in &bucket.members {
                if let Some((_, b)) = self.place[c as usize] {
                    s.base = s.base.min(b.base);
                    s.per_metre = s.per_metre.min(b.per_metre);
                    s.min = s.min.min(b.anchor);
                    s.max = s.max.max(b.anchor);
                    s.reach = s.reach.max(b.reach);
                }
            }
            bucket.summary = Some(s);
        }
    }

    /// The members of `bucket`, best base first, each with its bound with
    /// no travel (−base) and at `robot`, widened by `undercut`.
    fn members<'g>(
        &'g self,
        bucket: &'g Bucket,
        robot: Vec2,
        undercut: Undercut,
    ) -> impl Iterator<Item = (u32, f64, f64)> + 'g {
        bucket.members.iter().filter_map(move |&c| {
            self.place[c as usize].map(|(_, b)| (c, -b.base, undercut.widen(b).upper(robot)))
        })
    }

    /// Every member whose bound at `robot` reaches the cut, in no order,
    /// appended to `out`; the cut, returned, is `cut(found)` where `found`
    /// is the better of `floor` (a score already found) and the exact
    /// `score` of the member with the highest bound in the bucket with the
    /// highest bound. Every bound is widened by `undercut`: how far the
    /// travel the strategies count may fall short of straight lines.
    pub fn reaching(
        &mut self,
        robot: Vec2,
        undercut: Undercut,
        floor: f64,
        score: impl FnOnce(u32) -> f64,
        cut: impl Fn(f64) -> f64,
        out: &mut Vec<u32>,
    ) -> f64 {
        self.summarise();
        let buckets: Vec<(f64, &Bucket)> = self
            .buckets
            .values()
            .map(|c| {
                (
                    c.summary
                        .map_or(f64::INFINITY, |s| s.upper(robot, undercut)),
                    c,
                )
            })
            .collect();
        let mut found = floor;
        let best = buckets.iter().max_by(|a, b| a.0.total_cmp(&b.0));
        if let Some(&(_, bucket)) = best {
            // Bases ascend, so −base (a member's bound with no travel)
            // descends: past the best bound so far, nothing can beat it.
            let mut top: Option<(u32, f64)> = None;
            for (c, no_travel, up) in self.members(bucket, robot, undercut) {
                if top.is_some_and(|(_, u)| no_travel < u) {
                    break;
                }
                if top.is_none_or(|(_, u)| up > u) {
                    top = Some((c, up));
                }
            }
            if let Some((c, _)) = top {
                found = found.max(score(c));
            }
        }
        let cut = cut(found);
        for &(upper, bucket) in &buckets {
            if upper < cut {
                continue;
            }
            for (c, no_travel, up) in self.members(bucket, robot, undercut) {
                if no_travel < cut {
                    break;
                }
                if up >= cut {
                    out.push(c);
                }
            }
        }
        cut
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against every member's own bound, on a grid big enough for buckets:
    /// the members reaching a cut are exactly those whose bound does.
    #[test]
    fn reaching_finds_exactly_the_members_above_the_cut() {
        let mut g = BoundGrid::default();
        let n = 2000u32;
        let bound = |c: u32| TravelBound {
            base: f64::from(c % 7),
            per_metre: 0.5 + f64::from(c % 3),
            anchor: Vec2::new((c % 50) as f32 * 0.7, (c / 50) as f32 * 1.3),
            reach: (c % 4) as f32 * 0.3,
        };
        for c in 0..n {
            g.insert(c, bound(c));
        }
        // Remove some, move others: the places must follow.
        for c in (0..n).step_by(5) {
            g.remove(c);
        }
        for c in (1..n).step_by(11) {
            let mut b = bound(c);
            b.anchor += Vec2::new(3.0, -2.0);
            g.insert(c, b);
        }
        let live = |c: u32| {
            (!c.is_multiple_of(5) || c % 11 == 1).then(|| {
                let mut b = bound(c);
                if c % 11 == 1 {
                    b.anchor += Vec2::new(3.0, -2.0);
                }
                b
            })
        };
        // Sized at the first look.
        g.reaching(
            Vec2::ZERO,
            Undercut::NONE,
            0.0,
            |_| 0.0,
            |c| c,
            &mut Vec::new(),
        );
        assert!(
            g.side.is_finite() && g.buckets.len() > 1,
            "sized into buckets"
        );
        let cases = [Vec2::ZERO, Vec2::new(20.0, 30.0), Vec2::new(-5.0, 60.0)]
            .into_iter()
            .flat_map(|robot| {
                let undercut = |scale, slack| Undercut { scale, slack };
                [Undercut::NONE, undercut(1.0, 4.5), undercut(0.25, 2.0)].map(|u| (robot, u))
            });
        for (robot, undercut) in cases {
            for cut in [-3.0, -10.0, -25.0, -60.0] {
                let mut got = Vec::new();
                let mut seeded = None;
                g.reaching(
                    robot,
                    undercut,
                    cut,
                    |c| {
                        seeded = Some(c);
                        f64::NEG_INFINITY
                    },
                    |f| f,
                    &mut got,
                );
                assert!(seeded.is_some(), "a member is scored");
                got.sort_unstable();
                let want: Vec<u32> = (0..n)
                    .filter(|&c| {
                        live(c).is_some_and(|b| {
                            // The widened bound by hand.
                            let d = f64::from(robot.distance(b.anchor) - b.reach);
                            let least = f64::from(undercut.scale) * d - f64::from(undercut.slack);
                            let travel = b.per_metre * least.max(0.0);
                            -(b.base + travel) >= cut
                        })
                    })
                    .collect();
                assert_eq!(got, want, "robot {robot}, {undercut:?}, cut {cut}");
            }
        }
        assert_eq!(g.len(), (0..n).filter(|&c| live(c).is_some()).count());
    }
}
