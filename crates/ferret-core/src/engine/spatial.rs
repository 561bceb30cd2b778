//! The candidates whose score depends on travel, in a grid of their
//! anchors, so that a decision scores only those whose
//! [`TravelBound`] reaches the best score found (issue 14: `ratio` at
//! 100 000 candidates with travel).
//!
//! Each bucket keeps the least base, the least cost per metre, the box of
//! its anchors and the largest reach of its members, which bound every
//! member's score from above wherever the robot stands; a decision looks
//! at the members of the buckets whose bound reaches the cut only. About
//! [`MEMBERS`] members per bucket. A decision visits the buckets in rings
//! around the robot's and stops at the first ring that no member can
//! reach from the robot (the grid's least base and cost per metre and
//! largest reach, at the ring's least distance), so at 100 000 candidates
//! it looks at the few buckets near the robot; where the rings would
//! cover more keys than there are buckets (a sparse grid, a robot far
//! away) it looks at every bucket instead.

use std::collections::BTreeMap;

use glam::Vec2;

use crate::paths::Undercut;
use crate::strategy::TravelBound;

/// Below this many members one bucket holds them all.
const ONE_CELL: usize = 256;

/// About how many members a bucket holds once there are several.
const MEMBERS: usize = 64;

/// Bucket keys stay this far inside i32, so that ring arithmetic on them
/// cannot overflow, and a key at the limit (an anchor beyond 10⁹ sides)
/// sends the decision to the look at every bucket.
const KEY_LIMIT: i32 = 1 << 30;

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
    /// The summary of `members` (their places in `place`).
    fn of(members: &[u32], place: &[Option<(BucketKey, TravelBound)>]) -> Summary {
        let mut s = Summary {
            base: f64::INFINITY,
            per_metre: f64::INFINITY,
            min: Vec2::splat(f32::INFINITY),
            max: Vec2::splat(f32::NEG_INFINITY),
            reach: 0.0,
        };
        for &c in members {
            if let Some((_, b)) = place[c as usize] {
                s.base = s.base.min(b.base);
                s.per_metre = s.per_metre.min(b.per_metre);
                s.min = s.min.min(b.anchor);
                s.max = s.max.max(b.anchor);
                s.reach = s.reach.max(b.reach);
            }
        }
        s
    }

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
    /// At most every member's base and cost per metre, at least every
    /// member's reach, and the box of the bucket keys, since the last
    /// resize (not tightened when members leave: still bounds).
    least_base: f64,
    least_per_metre: f64,
    most_reach: f32,
    keys_min: BucketKey,
    keys_max: BucketKey,
    /// How many buckets the last decision looked at (for the tests).
    looked_at: usize,
}

impl Default for BoundGrid {
    fn default() -> BoundGrid {
        BoundGrid {
            side: f32::INFINITY,
            buckets: BTreeMap::new(),
            place: Vec::new(),
            len: 0,
            sized_for: 0,
            least_base: f64::INFINITY,
            least_per_metre: f64::INFINITY,
            most_reach: 0.0,
            keys_min: (i32::MAX, i32::MAX),
            keys_max: (i32::MIN, i32::MIN),
            looked_at: 0,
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
        let limit = KEY_LIMIT as f32;
        let k = |x: f32| (x / self.side).floor().clamp(-limit, limit) as i32;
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
        self.least_base = self.least_base.min(bound.base);
        self.least_per_metre = self.least_per_metre.min(bound.per_metre);
        self.most_reach = self.most_reach.max(bound.reach);
        self.keys_min = (self.keys_min.0.min(key.0), self.keys_min.1.min(key.1));
        self.keys_max = (self.keys_max.0.max(key.0), self.keys_max.1.max(key.1));
        let place = &self.place;
        let bucket = self.buckets.entry(key).or_default();
        let at = bucket
            .members
            .partition_point(|&m| order(place, m) < (bound.base, c));
        bucket.members.insert(at, c);
        bucket.summary = None;
        self.len += 1;
        // Why here as well as before a decision: until a decision sizes
        // the grid, one bucket holds everything, and a sorted insert costs
        // the bucket's length (100 000 candidates perceived at once took a
        // second before the first decision). Growth only, so the inserts
        // of a resize do not resize again.
        if self.len > 2 * self.sized_for && (self.sized_for > 0 || self.len >= ONE_CELL) {
            self.resize();
        }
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
    /// much since it was chosen: n / [`MEMBERS`] buckets over the anchors'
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
        let count = (n / MEMBERS).max(1) as f32;
        let side = (extent.x * extent.y / count)
            .sqrt()
            .max(extent.x.max(extent.y) / count);
        self.side = if n < ONE_CELL || !side.is_finite() || side <= 0.0 {
            f32::INFINITY
        } else {
            side.max(1e-3)
        };
        self.sized_for = n.max(1);
        self.buckets.clear();
        self.place.iter_mut().for_each(|p| *p = None);
        self.len = 0;
        let fresh = BoundGrid::default();
        self.least_base = fresh.least_base;
        self.least_per_metre = fresh.least_per_metre;
        self.most_reach = fresh.most_reach;
        self.keys_min = fresh.keys_min;
        self.keys_max = fresh.keys_max;
        for (c, b) in members {
            self.insert(c, b);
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

    /// The bound of the bucket at `key` at `robot` (its summary brought up
    /// to date), or `None` when there is no such bucket.
    fn visit(&mut self, key: BucketKey, robot: Vec2, undercut: Undercut) -> Option<f64> {
        let bucket = self.buckets.get_mut(&key)?;
        let place = &self.place;
        let summary = *bucket
            .summary
            .get_or_insert_with(|| Summary::of(&bucket.members, place));
        Some(summary.upper(robot, undercut))
    }

    /// Every bucket's bound at `robot`, in `visited` (replacing what it
    /// held): the look at every bucket.
    fn visit_all(&mut self, robot: Vec2, undercut: Undercut, visited: &mut Vec<(f64, BucketKey)>) {
        visited.clear();
        let place = &self.place;
        for (&key, bucket) in &mut self.buckets {
            let summary = *bucket
                .summary
                .get_or_insert_with(|| Summary::of(&bucket.members, place));
            visited.push((summary.upper(robot, undercut), key));
        }
    }

    /// At least the bound of every member of a bucket at Chebyshev
    /// distance `ring` or more from the robot's bucket. Such a bucket's
    /// anchors are at least `ring − 1` sides from the robot; one side less
    /// for the rounding of keys.
    fn ring_bound(&self, ring: i64, robot: Vec2, undercut: Undercut) -> f64 {
        let least = (ring - 2).max(0) as f32 * self.side;
        let bound = TravelBound {
            base: self.least_base,
            per_metre: self.least_per_metre,
            anchor: robot + Vec2::new(least, 0.0),
            reach: self.most_reach,
        };
        undercut.widen(bound).upper(robot)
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
        self.resize();
        let mut visited: Vec<(f64, BucketKey)> = Vec::with_capacity(64);
        let limit = i64::from(KEY_LIMIT) - 1;
        let here = self.key(robot);
        let inside = |k: BucketKey| i64::from(k.0).abs() < limit && i64::from(k.1).abs() < limit;
        let ringed = self.side.is_finite()
            && !self.buckets.is_empty()
            && inside(here)
            && inside(self.keys_min)
            && inside(self.keys_max)
            && robot.is_finite();
        // The rings that can hold buckets: from the box of keys' nearest
        // to its farthest Chebyshev distance from the robot's key.
        let (h, lo, hi) = (
            (i64::from(here.0), i64::from(here.1)),
            (i64::from(self.keys_min.0), i64::from(self.keys_min.1)),
            (i64::from(self.keys_max.0), i64::from(self.keys_max.1)),
        );
        let gap = |p: i64, a: i64, b: i64| (a - p).max(p - b).max(0);
        let first = gap(h.0, lo.0, hi.0).max(gap(h.1, lo.1, hi.1));
        let last = (h.0 - lo.0)
            .abs()
            .max((hi.0 - h.0).abs())
            .max((h.1 - lo.1).abs().max((hi.1 - h.1).abs()));
        let mut ring = first;
        let mut keys_seen: u64 = 0;
        let budget = self.buckets.len() as u64;
        // Visits ring `ring`, the part of it inside the box of keys; false
        // when the rings cost more than a look at every bucket would.
        let mut visit_ring =
            |grid: &mut BoundGrid, ring: i64, visited: &mut Vec<(f64, BucketKey)>| {
                let (x0, x1) = ((h.0 - ring).max(lo.0), (h.0 + ring).min(hi.0));
                let (y0, y1) = ((h.1 - ring + 1).max(lo.1), (h.1 + ring - 1).min(hi.1));
                let mut at = |x: i64, y: i64, visited: &mut Vec<(f64, BucketKey)>| {
                    keys_seen += 1;
                    let key = (x as i32, y as i32);
                    if let Some(b) = grid.visit(key, robot, undercut) {
                        visited.push((b, key));
                    }
                };
                // The ring's two rows (one at ring 0), then its two columns
                // between them.
                let rows = [h.1 - ring, h.1 + ring];
                let rows = &rows[..if ring == 0 { 1 } else { 2 }];
                for &y in rows {
                    if (lo.1..=hi.1).contains(&y) {
                        for x in x0..=x1 {
                            at(x, y, visited);
                        }
                    }
                }
                if ring > 0 {
                    for x in [h.0 - ring, h.0 + ring] {
                        if (lo.0..=hi.0).contains(&x) {
                            for y in y0..=y1 {
                                at(x, y, visited);
                            }
                        }
                    }
                }
                keys_seen <= budget
            };
        let best_of = |visited: &[(f64, BucketKey)]| {
            visited.iter().copied().max_by(|a, b| a.0.total_cmp(&b.0))
        };
        let mut all = !ringed;
        if ringed {
            // The seed: rings until no bucket beyond can beat the best seen.
            while ring <= last {
                if best_of(&visited)
                    .is_some_and(|(b, _)| b >= self.ring_bound(ring, robot, undercut))
                {
                    break;
                }
                if !visit_ring(self, ring, &mut visited) {
                    all = true;
                    break;
                }
                ring += 1;
            }
        }
        if all {
            self.visit_all(robot, undercut, &mut visited);
        }
        let mut found = floor;
        if let Some((_, key)) = best_of(&visited) {
            let bucket = &self.buckets[&key];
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
        if !all {
            // Then the rings that members reaching the cut may be in.
            while ring <= last && self.ring_bound(ring, robot, undercut) >= cut {
                if !visit_ring(self, ring, &mut visited) {
                    self.visit_all(robot, undercut, &mut visited);
                    break;
                }
                ring += 1;
            }
        }
        self.looked_at = visited.len();
        for &(upper, key) in &visited {
            if upper < cut {
                continue;
            }
            let bucket = &self.buckets[&key];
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
mod tests;
