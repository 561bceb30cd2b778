//! Relations kept reactive: the candidates whose trees go through a class
//! of objects (`for ?y in objects(CLASS)`), and, when an object of that
//! class is perceived, its instance added to each of those trees only.

use std::collections::BTreeMap;

use super::Engine;
use crate::truth::Truth;

/// The candidates whose trees go through each class (`None`: every class),
/// each listed once, in candidate order.
#[derive(Clone, Debug, Default)]
pub(super) struct Watchers {
    by_class: BTreeMap<Option<String>, Vec<u32>>,
}

impl Watchers {
    /// The candidates that go through class `class`, those of every class after.
    fn of(&self, class: &str) -> Vec<u32> {
        let mut all: Vec<u32> = self
            .by_class
            .get(&Some(class.to_string()))
            .into_iter()
            .chain(self.by_class.get(&None))
            .flatten()
            .copied()
            .collect();
        all.sort_unstable();
        all.dedup();
        all
    }
}

impl Engine {
    /// Records which classes candidate `c`'s tree goes through.
    pub(super) fn watch(&mut self, c: u32) {
        let tree = &self.candidates[c as usize].tree;
        for class in tree.watched_classes() {
            let list = self
                .watchers
                .by_class
                .entry(class.map(str::to_string))
                .or_default();
            if !list.contains(&c) {
                list.push(c);
            }
        }
    }

    /// Adds newly perceived object `object`'s instance to every other
    /// candidate's tree that goes through its class; returns the candidates
    /// grown with their truth before.
    pub(super) fn grow_trees(&mut self, object: u32) -> Vec<(u32, Truth)> {
        let class = self.belief.objects[object as usize].class.clone();
        let own = self.belief.objects[object as usize].candidate;
        let mut grown = Vec::new();
        for c in self.watchers.of(&class) {
            if Some(c) == own {
                continue;
            }
            let cand = &mut self.candidates[c as usize];
            let before = cand.tree.root().truth;
            let evaluations =
                cand.tree
                    .grow(&self.domain, &self.config, &mut self.belief, c, object);
            if evaluations == 0 {
                continue;
            }
            cand.evaluations += evaluations;
            self.evaluations += evaluations;
            // Generators inside the new instances may go through other classes.
            self.watch(c);
            self.retally(c);
            self.index.touch(c);
            grown.push((c, before));
        }
        grown
    }
}
