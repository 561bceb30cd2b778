//! The domain's priors as a Bayesian network over facts: each fact's
//! conditional prior names its parents ([`crate::belief::Fact::parents`]),
//! and the checker refuses cycles, so the facts form a DAG. A [`Family`] is
//! an ancestral set of it, enumerated jointly: every assignment of its
//! facts' values with its posterior weight, Π P(fact | parents) ·
//! P(readings | fact).
//!
//! Limits: enumeration is exponential in the number of facts; callers stop
//! at [`MAX_JOINT_STATES`] assignments and approximate past it.

use ferret_lang::Domain;

use crate::belief::{BeliefState, simple};
use crate::evidence;

/// The most joint assignments one family is enumerated over (2^16).
pub(crate) const MAX_JOINT_STATES: u64 = 1 << 16;

/// An ancestral set of facts: with each fact, all the facts its prior is
/// conditioned on, directly or not.
#[derive(Clone, Debug)]
pub(crate) struct Family {
    /// The facts, each once.
    pub facts: Vec<u32>,
    /// For each, the positions of its parents in `facts`, in the order of
    /// its conditional prior.
    parents: Vec<Vec<usize>>,
    /// For each, how many values it takes.
    sizes: Vec<u32>,
}

impl Family {
    /// `roots` and all their ancestors (linked by [`BeliefState::link`]).
    pub fn closure(domain: &Domain, belief: &BeliefState, roots: &[u32]) -> Family {
        let mut facts: Vec<u32> = Vec::new();
        let mut todo: Vec<u32> = roots.to_vec();
        while let Some(f) = todo.pop() {
            if facts.contains(&f) {
                continue;
            }
            facts.push(f);
            todo.extend(&belief.facts[f as usize].parents);
        }
        let position = |f: &u32| facts.iter().position(|g| g == f);
        let parents = facts
            .iter()
            .map(|&f| {
                let ps = &belief.facts[f as usize].parents;
                ps.iter().filter_map(position).collect()
            })
            .collect();
        let sizes = facts
            .iter()
            .map(|&f| {
                simple(domain, belief.facts[f as usize].key.feature)
                    .values()
                    .len() as u32
            })
            .collect();
        Family {
            facts,
            parents,
            sizes,
        }
    }

    /// How many joint assignments there are, if at most [`MAX_JOINT_STATES`].
    pub fn states(&self) -> Option<u64> {
        self.sizes
            .iter()
            .try_fold(1u64, |acc, &s| acc.checked_mul(u64::from(s)))
            .filter(|&s| s <= MAX_JOINT_STATES)
    }

    /// The position of `fact` in [`Family::facts`].
    pub fn position(&self, fact: u32) -> Option<usize> {
        self.facts.iter().position(|&f| f == fact)
    }

    /// The values of the parents of the fact at position `k` under `assign`.
    pub fn parent_values(&self, k: usize, assign: &[u32]) -> Vec<u32> {
        self.parents[k].iter().map(|&p| assign[p]).collect()
    }

    /// Calls `visit` with every joint assignment (a value index per fact)
    /// of positive posterior weight, and that weight (unnormalised).
    pub fn for_each(
        &self,
        domain: &Domain,
        belief: &BeliefState,
        mut visit: impl FnMut(&[u32], f64),
    ) {
        let mut assign = vec![0u32; self.facts.len()];
        if self.sizes.contains(&0) {
            return;
        }
        loop {
            let mut w = 1.0;
            for (k, &f) in self.facts.iter().enumerate() {
                let on = self.parent_values(k, &assign);
                w *= belief.cpt(domain, f, assign[k], Some(&on)) * belief.likelihood(f, assign[k]);
                if w == 0.0 {
                    break;
                }
            }
            if w > 0.0 {
                visit(&assign, w);
            }
            // The next assignment: an odometer over the facts' values.
            let mut k = 0;
            while k < assign.len() {
                assign[k] += 1;
                if assign[k] < self.sizes[k] {
                    break;
                }
                assign[k] = 0;
                k += 1;
            }
            if k == assign.len() {
                return;
            }
        }
    }
}

/// A fact's probabilities, exact over the network of its conditioning
/// facts (here rather than in `belief.rs`: they enumerate [`Family`]s).
impl BeliefState {
    /// The prior probability that fact `fact` takes value `wanted`, its own
    /// readings aside: its conditional prior weighed by what is known of the
    /// facts it is conditioned on (their joint posterior, through the whole
    /// network of conditioning facts).
    pub fn prior(&self, domain: &Domain, fact: u32, wanted: u32) -> f64 {
        if self.facts[fact as usize].parents.is_empty() {
            self.cpt(domain, fact, wanted, None)
        } else {
            self.priors(domain, fact)
                .get(wanted as usize)
                .copied()
                .unwrap_or(0.0)
        }
    }

    /// P(fact `fact` takes value `wanted` | its readings and its ancestors'):
    /// the prior of [`BeliefState::prior`] updated by Bayes' rule; the prior
    /// itself before any reading.
    pub fn posterior(&self, domain: &Domain, fact: u32, wanted: u32) -> f64 {
        let Some(e) = &self.facts[fact as usize].evidence else {
            return self.prior(domain, fact, wanted);
        };
        evidence::posterior(&self.priors(domain, fact), &e.lik, wanted)
    }

    /// The prior of each value of `fact` (see [`BeliefState::prior`]).
    pub(crate) fn priors(&self, domain: &Domain, fact: u32) -> Vec<f64> {
        let f = &self.facts[fact as usize];
        let n = simple(domain, f.key.feature).values().len() as u32;
        if f.parents.is_empty() || f.belief.is_some() {
            return (0..n).map(|v| self.cpt(domain, fact, v, None)).collect();
        }
        // Exact over the parents' ancestral set: Σ P(parents | their
        // readings) · P(value | parents).
        let family = Family::closure(domain, self, &f.parents);
        if family.states().is_none() {
            // Past the cap: the parents as if independent (documented).
            return (0..n).map(|v| self.cpt(domain, fact, v, None)).collect();
        }
        let slots: Vec<usize> = f
            .parents
            .iter()
            .filter_map(|&p| family.position(p))
            .collect();
        let mut acc = vec![0.0; n as usize];
        let mut total = 0.0;
        family.for_each(domain, self, |assign, w| {
            let on: Vec<u32> = slots.iter().map(|&s| assign[s]).collect();
            total += w;
            for (v, a) in acc.iter_mut().enumerate() {
                *a += w * self.cpt(domain, fact, v as u32, Some(&on));
            }
        });
        if total > 0.0 && total.is_finite() {
            acc.iter().map(|a| a / total).collect()
        } else {
            (0..n).map(|v| self.cpt(domain, fact, v, None)).collect()
        }
    }
}
