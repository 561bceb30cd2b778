//! The incremental candidate index: candidates ordered by the strategy's
//! [`crate::Strategy::candidate_key`], updated only for the candidates a
//! percept or report touched, so that the best candidate is found without
//! scanning all of them.

use std::cmp::Ordering;
use std::collections::BTreeSet;

use glam::Vec2;

use super::marks::Marks;
use super::spatial::BoundGrid;
use crate::paths::Undercut;
use crate::strategy::{Ties, TravelBound};

/// A key ordered from the highest down (total order on f64).
#[derive(Clone, Copy, Debug)]
struct Desc(f64);

impl PartialEq for Desc {
    fn eq(&self, other: &Desc) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}

impl Eq for Desc {}

impl PartialOrd for Desc {
    fn partial_cmp(&self, other: &Desc) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Desc {
    fn cmp(&self, other: &Desc) -> Ordering {
        other.0.total_cmp(&self.0)
    }
}

/// Where a candidate stands in the index.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Slot {
    /// Not checkable (decided, or nothing left to check).
    Out,
    /// Checkable, and the strategy gave no key: decisions must scan.
    Keyless,
    /// Checkable, with this key.
    Key(f64),
    /// Checkable, its score depending on travel, at most this bound.
    Bounded(TravelBound),
}

/// The index; see the module docs.
#[derive(Debug, Default)]
pub(crate) struct CandidateIndex {
    /// (key, candidate), best first; among equal keys, first perceived first.
    set: BTreeSet<(Desc, u32)>,
    slots: Vec<Slot>,
    keyless: usize,
    /// The [`Slot::Bounded`] candidates.
    grid: BoundGrid,
    stale: Marks,
    /// Every key must be recomputed.
    pub rebuild: bool,
}

impl CandidateIndex {
    /// Notes that candidate `c`'s key may have changed.
    pub fn touch(&mut self, c: u32) {
        self.stale.mark(c);
    }

    /// The candidates whose keys must be recomputed (all of the `n` ones
    /// after a rebuild request), clearing the request.
    pub fn take_stale(&mut self, n: usize) -> Vec<u32> {
        if self.rebuild {
            self.rebuild = false;
            self.stale.clear();
            return (0..n as u32).collect();
        }
        self.stale.take()
    }

    /// Puts candidate `c` in `slot`.
    pub fn set(&mut self, c: u32, slot: Slot) {
        let i = c as usize;
        if i >= self.slots.len() {
            self.slots.resize(i + 1, Slot::Out);
        }
        match self.slots[i] {
            Slot::Out => {}
            Slot::Keyless => self.keyless -= 1,
            Slot::Key(k) => {
                self.set.remove(&(Desc(k), c));
            }
            Slot::Bounded(_) => self.grid.remove(c),
        }
        let slot = match slot {
            // NaN counts as the worst, as in `Ties::best`; −0 is 0.
            Slot::Key(k) if k.is_nan() => Slot::Key(f64::NEG_INFINITY),
            Slot::Key(k) => Slot::Key(k + 0.0),
            other => other,
        };
        match slot {
            Slot::Out => {}
            Slot::Keyless => self.keyless += 1,
            Slot::Key(k) => {
                self.set.insert((Desc(k), c));
            }
            Slot::Bounded(b) => self.grid.insert(c, b),
        }
        self.slots[i] = slot;
    }

    /// Whether every checkable candidate has a key.
    pub fn complete(&self) -> bool {
        self.keyless == 0 && self.grid.len() == 0
    }

    /// Whether every checkable candidate has a key or a bound, and some a
    /// bound: a decision scores only those that can be best
    /// ([`CandidateIndex::reaching`]).
    pub fn bounded(&self) -> bool {
        self.keyless == 0 && self.grid.len() > 0
    }

    /// How many checkable candidates have a key.
    pub fn len(&self) -> usize {
        self.set.len()
    }

    /// How many checkable candidates have a key or a bound.
    pub fn indexed(&self) -> usize {
        self.set.len() + self.grid.len()
    }

    /// Every candidate that can be the best with the robot at `robot`,
    /// in perception order: those whose key, or bound, reaches `cut(the
    /// best score found)`, where the scores found are the best key and
    /// `score` of a likely best bounded candidate
    /// ([`BoundGrid::reaching`]).
    pub fn reaching(
        &mut self,
        robot: Vec2,
        undercut: Undercut,
        score: impl FnOnce(u32) -> f64,
        cut: impl Fn(f64) -> f64,
    ) -> Vec<u32> {
        let floor = self
            .set
            .iter()
            .next()
            .map_or(f64::NEG_INFINITY, |(k, _)| k.0);
        let mut out = Vec::new();
        let cut = self
            .grid
            .reaching(robot, undercut, floor, score, cut, &mut out);
        out.extend(
            self.set
                .iter()
                .take_while(|(k, _)| k.0 >= cut)
                .map(|&(_, c)| c),
        );
        out.sort_unstable();
        out
    }

    /// The best candidate, its key and how many tied for it, ties broken
    /// exactly as [`Ties::best`] breaks them among the candidates in
    /// perception order (only the tied prefix is enumerated).
    pub fn best(&self, ties: &mut Ties<'_>) -> Option<(u32, f64, usize)> {
        let &(Desc(max), first) = self.set.iter().next()?;
        let mut tied: Vec<u32> = self
            .set
            .iter()
            .take_while(|(k, _)| Ties::is_tied(max, k.0))
            .map(|&(_, c)| c)
            .collect();
        if tied.len() == 1 {
            return Some((first, max, 1));
        }
        tied.sort_unstable();
        let c = tied[ties.among(tied.len())];
        let score = match self.slots[c as usize] {
            Slot::Key(k) => k,
            _ => max,
        };
        Some((c, score, tied.len()))
    }
}
