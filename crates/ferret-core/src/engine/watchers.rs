//! The candidates whose trees go through each class of objects
//! (`for ?y in objects(CLASS)`), so that a newly perceived object grows
//! those trees only.

use std::collections::{BTreeMap, BTreeSet};

/// The candidates whose trees go through each class (`None`: every class),
/// each listed once, in candidate order.
#[derive(Clone, Debug, Default)]
pub(super) struct Watchers {
    by_class: BTreeMap<Option<String>, BTreeSet<u32>>,
}

impl Watchers {
    /// The candidates that go through class `class`, in candidate order.
    pub(super) fn of(&self, class: &str) -> Vec<u32> {
        let all: BTreeSet<u32> = self
            .by_class
            .get(&Some(class.to_string()))
            .into_iter()
            .chain(self.by_class.get(&None))
            .flatten()
            .copied()
            .collect();
        all.into_iter().collect()
    }

    /// Records that candidate `c` goes through `class` (`None`: every class).
    pub(super) fn add(&mut self, class: Option<&str>, c: u32) {
        self.by_class
            .entry(class.map(str::to_string))
            .or_default()
            .insert(c);
    }
}
