//! A set of marked candidates, kept as a list in marking order with a flag
//! per candidate, so that marking is O(1) and taking the set is O(marked):
//! the index's stale keys and the trace's changed candidates.

use crate::odds::OddsTally;

/// Candidates marked since the set was last taken.
#[derive(Debug, Default)]
pub(super) struct Marks {
    list: Vec<u32>,
    marked: Vec<bool>,
}

impl Marks {
    /// Marks candidate `c` (once, however often it is marked).
    pub fn mark(&mut self, c: u32) {
        let i = c as usize;
        if i >= self.marked.len() {
            self.marked.resize(i + 1, false);
        }
        if !self.marked[i] {
            self.marked[i] = true;
            self.list.push(c);
        }
    }

    /// The marked candidates, in marking order, leaving none marked.
    pub fn take(&mut self) -> Vec<u32> {
        let list = std::mem::take(&mut self.list);
        for &c in &list {
            self.marked[c as usize] = false;
        }
        list
    }

    /// Unmarks every candidate.
    pub fn clear(&mut self) {
        self.take();
    }
}

/// What changed since the last `Decided` event, so that it lists only that.
#[derive(Debug, Default)]
pub(super) struct Changed {
    /// Candidates whose tree changed.
    pub candidates: Marks,
    /// The unique-target odds sum when last recorded.
    pub odds: OddsTally,
}
