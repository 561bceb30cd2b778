//! Generators over perceived objects (`for ?y in objects(CLASS)`): a tree
//! instantiates the body once per object of the class perceived so far and
//! keeps a [`super::Watch`], so that a newly perceived object adds its own
//! instance to every tree that goes through its class ([`Tree::grow`]),
//! evaluating only the new nodes and their ancestors: the paper's
//! reactivity, kept for relations.

use ferret_lang::Domain;
use ferret_lang::model::Each;

use super::{Bound, Builder, Tree, Watch};
use crate::belief::{ArgKey, BeliefState};
use crate::config::{CheckMode, EngineConfig};

impl Watch {
    /// Whether a new instance is due for perceived object `object` of class `class`.
    fn takes(&self, object: u32, class: &str) -> bool {
        self.class.as_deref().is_none_or(|c| c == class) && !self.bound.contains(&object)
    }
}

impl Builder<'_> {
    /// Instantiates `for ?y in objects(class) : body` under `parent` for
    /// every perceived object of `class` not bound in `env`, and records the
    /// generator's watch.
    pub(super) fn objects(
        &mut self,
        each: &Each,
        class: Option<&str>,
        env: &[(String, Bound)],
        parent: u32,
    ) -> u32 {
        let n = self.push(String::new(), parent);
        self.nodes[n as usize].grows = true;
        let bound: Vec<u32> = env
            .iter()
            .filter_map(|(_, b)| match b {
                Bound::Arg(a) => self.belief.arg_object(a),
                Bound::Value(_) => None,
            })
            .collect();
        let watch = Watch {
            node: n,
            class: class.map(str::to_string),
            bound,
            env: env.to_vec(),
            var: each.var().to_string(),
            body: each.body().clone(),
        };
        let objects: Vec<u32> = (0..self.belief.objects.len() as u32)
            .filter(|&o| watch.takes(o, &self.belief.objects[o as usize].class))
            .collect();
        let children: Vec<u32> = objects
            .into_iter()
            .map(|o| self.instance(&watch, o))
            .collect();
        self.nodes[n as usize].label = self.junction_label(each.junction(), &children);
        self.nodes[n as usize].kind = super::NodeKind::Junction(each.junction(), children);
        self.watches.push(watch);
        n
    }

    /// The body of `watch` for object `object`, under the watch's node.
    fn instance(&mut self, watch: &Watch, object: u32) -> u32 {
        let mut inner = watch.env.clone();
        let name = self.belief.objects[object as usize].name;
        inner.push((watch.var.clone(), Bound::Arg(ArgKey::Name(name))));
        self.expr(&watch.body, &inner, watch.node)
    }
}

impl Tree {
    /// Adds the instance of newly perceived object `object` to every
    /// generator of the tree that goes through its class, evaluates the new
    /// nodes and re-evaluates their ancestors. Returns the number of node
    /// evaluations (0 when no generator takes the object).
    pub fn grow(
        &mut self,
        domain: &Domain,
        config: &EngineConfig,
        belief: &mut BeliefState,
        candidate: u32,
        object: u32,
    ) -> u64 {
        let class = belief.objects[object as usize].class.clone();
        let due: Vec<usize> = (0..self.watches.len())
            .filter(|&w| self.watches[w].takes(object, &class))
            .collect();
        if due.is_empty() {
            return 0;
        }
        let mut b = Builder {
            domain,
            belief,
            candidate,
            nodes: std::mem::take(&mut self.nodes),
            watches: Vec::new(),
        };
        let mut grown = Vec::with_capacity(due.len());
        for w in due {
            let watch = &self.watches[w];
            let first = b.nodes.len() as u32;
            let child = b.instance(watch, object);
            let node = watch.node as usize;
            if let super::NodeKind::Junction(j, children) = &mut b.nodes[node].kind {
                children.push(child);
                let (j, children) = (*j, children.clone());
                b.nodes[node].label = b.junction_label(j, &children);
            }
            grown.push((first, b.nodes.len() as u32, watch.node));
        }
        self.nodes = b.nodes;
        // Generators inside the new instances watch from now on.
        self.watches.extend(b.watches);
        // The new leaves may share facts with the old ones (a fact of the
        // candidate in every instance): how the root is computed is decided
        // again over the grown tree.
        if config.check_mode == CheckMode::Bayes && config.exact_probabilities {
            self.inference = super::Inference::of(self, domain, belief);
        }
        let mut evaluations = 0;
        for (first, end, node) in grown {
            // Parents precede children: the reverse order is bottom-up.
            for n in (first..end).rev() {
                self.eval(domain, config, belief, n);
                evaluations += 1;
            }
            evaluations += self.propagate(domain, config, belief, node);
        }
        evaluations
    }

    /// The classes the tree's generators go through (`None`: every class).
    pub fn watched_classes(&self) -> impl Iterator<Item = Option<&str>> {
        self.watches.iter().map(|w| w.class.as_deref())
    }
}
