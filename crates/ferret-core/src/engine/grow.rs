//! Relations kept reactive: the candidates whose trees go through a class
//! of objects (`for ?y in objects(CLASS)`), and, when an object of that
//! class is perceived, its instance added to each of those trees only.

use super::Engine;
use crate::truth::Truth;

impl Engine {
    /// Records which classes candidate `c`'s tree goes through.
    pub(super) fn watch(&mut self, c: u32) {
        let tree = &self.candidates[c as usize].tree;
        for class in tree.watched_classes() {
            self.watchers.add(class, c);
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
            let watches = cand.tree.watches.len();
            let evaluations =
                cand.tree
                    .grow(&self.domain, &self.config, &mut self.belief, c, object);
            if evaluations == 0 {
                continue;
            }
            cand.evaluations += evaluations;
            self.evaluations += evaluations;
            // Generators inside the new instances may go through other classes.
            if self.candidates[c as usize].tree.watches.len() > watches {
                self.watch(c);
            }
            self.retally(c);
            self.index.touch(c);
            grown.push((c, before));
        }
        grown
    }
}
