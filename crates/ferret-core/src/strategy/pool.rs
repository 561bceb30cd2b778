//! The lookahead's pool: a few candidates of the residual [`Formula`],
//! copied small, and the expected cost of finishing the search over them
//! by `ratio`, following the robot from site to site.
//!
//! # The value
//!
//! [`Pool::value`] is the exact expected cost of one policy from a place,
//! with some leaves already decided ([`Given`]): `ratio` played on where
//! the robot may be, without branching on every outcome.
//!
//! - The robot's *whereabouts* are a few places with probability mass (at
//!   the start, one place with mass 1). A place is where the robot is now
//!   or a leaf's site.
//! - The next candidate (Φ's top-level item) is the one of best
//!   [`ratio_key`] from the most probable place, its leaf costs the travel
//!   from there plus the declared cost: `ratio`'s choice, made once for all
//!   the places.
//! - It is then run from each place: its leaves in `ratio`'s order,
//!   re-planned at each junction from where the robot may be inside it; a
//!   leaf charges each place its mass × (travel from there + declared
//!   cost) and moves the mass to its site, split p / 1 − p between holding
//!   and failing. The mass that verifies the candidate ends the search;
//!   the rest, at the places where the candidate failed, goes on to the
//!   next candidate.
//!
//! So each check is measured from where the previous one left the robot,
//! which `ratio`'s mega-test (every check from here) ignores, and the
//! value, a real policy's cost, is never below the optimum. Children are
//! taken as independent (Eq. 2), as `ratio`'s expected costs take them.
//!
//! What one candidate costs from one place depends only on the two and on
//! the leaves decided in it, so it is computed once per decision
//! ([`Pool`] caches it by candidate variant and place): a value is then a
//! few look-ups per candidate.
//!
//! Leaves outside the pool are left out. The pool's total probability of
//! failing, Π (1 − P_k), is a martingale under the outcomes of its own
//! checks, so the cost of what comes after the pool (the same for every
//! first check) does not change which check the lookahead prefers.

use glam::Vec2;

use super::formula::{Formula, FormulaKind, NodeId, ratio_key};
use ferret_lang::model::Junction;

mod run;
mod whereabouts;

pub(crate) use whereabouts::Place;
use whereabouts::{Whereabouts, mass};

/// No parent: a top-level item.
const TOP: u32 = u32::MAX;

/// A leaf of the pool.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PoolLeaf {
    /// P(leaf holds).
    pub p: f64,
    /// Its declared cost.
    pub cost: f64,
    /// Its site's place, if it has a site.
    pub place: Option<Place>,
    /// What driving there from the robot costs ([`super::Leaf::travel`]:
    /// the world's path cost where it gave one).
    pub travel: f64,
    /// The formula's node.
    pub id: NodeId,
}

#[derive(Clone, Debug)]
enum Kind {
    Leaf(PoolLeaf),
    /// AND (true) or OR (false), children `kids[start..end]`.
    Junction(bool, u32, u32),
}

/// Up to two leaves decided by the lookahead's hypotheses.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Given {
    at: [(u32, bool); 2],
    n: usize,
}

impl Given {
    /// `self` and leaf `leaf` = `holds`.
    pub fn with(mut self, leaf: u32, holds: bool) -> Given {
        debug_assert!(self.n < 2, "the lookahead decides at most two leaves");
        self.at[self.n] = (leaf, holds);
        self.n += 1;
        // Sorted, so that equal hypotheses compare equal.
        if self.n == 2 && self.at[1].0 < self.at[0].0 {
            self.at.swap(0, 1);
        }
        self
    }

    fn get(&self, leaf: u32) -> Option<bool> {
        self.at[..self.n]
            .iter()
            .find(|(l, _)| *l == leaf)
            .map(|&(_, v)| v)
    }
}

/// A top-level item with some of its leaves decided.
#[derive(Clone, Copy, Debug)]
struct Variant {
    item: usize,
    given: Given,
    /// The item's truth under `given`.
    truth: Option<bool>,
}

/// Not computed yet, in [`Pool`]'s `runs`.
const NO_RUN: u32 = u32::MAX;

/// The most top-level items a pool holds; the candidates past it are left
/// out.
pub(crate) const MAX_ITEMS: usize = 64;

/// A decided item, in an [`Effect`].
const DEAD: u32 = u32::MAX;

/// What a hypothesis does to the pool: up to two (item, its variant or
/// [`DEAD`]), by item.
type Effect = [(u32, u32); 2];

/// A few candidates of a formula, copied into a small arena, with the
/// cache of the value; see the module docs.
#[derive(Clone, Debug)]
pub(crate) struct Pool {
    kinds: Vec<Kind>,
    parents: Vec<u32>,
    kids: Vec<u32>,
    /// Φ's top-level items (a candidate's root, or its children when the
    /// root is an OR), in the order of the candidates given.
    items: Vec<u32>,
    /// The position in `items` of each node's item.
    item_of: Vec<u32>,
    /// The pool node of each leaf copied, by formula node (sorted).
    leaf_of: Vec<(NodeId, u32)>,
    places: Vec<Vec2>,
    /// The items unconditioned (variant `i` is item `i`), then the
    /// conditioned variants met so far.
    variants: Vec<Variant>,
    /// By variant, the next conditioned variant of its item (0: none; the
    /// item's first is `next[item]`).
    next: Vec<u32>,
    /// By variant and place (`v · places + p`): `ratio`'s key of the
    /// variant from the place (NaN: not computed yet).
    keys: Vec<f64>,
    /// By variant and place: where in `run_store` its run is ([`NO_RUN`]).
    runs: Vec<u32>,
    /// Runs: the expected cost from a place (mass 1), and where it fails.
    run_store: Vec<(f64, Whereabouts)>,
    /// By place, the items unconditioned in ascending (key, position).
    orders: Vec<Option<Vec<u32>>>,
    /// Scratch space of [`Pool::value`], kept to save allocations.
    scratch: Scratch,
}

/// The buffers one value works in.
#[derive(Clone, Debug, Default)]
struct Scratch {
    w: Vec<(Place, f64)>,
    next: Vec<(Place, f64)>,
}

impl Pool {
    /// The pool of `formula`'s candidates `candidates` (positions in
    /// [`Formula::candidates`]), the robot at `robot`.
    pub fn new(formula: &Formula<'_>, candidates: &[usize], robot: Vec2) -> Pool {
        let mut pool = Pool {
            kinds: Vec::new(),
            parents: Vec::new(),
            kids: Vec::new(),
            items: Vec::new(),
            item_of: Vec::new(),
            leaf_of: Vec::new(),
            places: vec![robot],
            variants: Vec::new(),
            next: Vec::new(),
            keys: Vec::new(),
            runs: Vec::new(),
            run_store: Vec::new(),
            orders: Vec::new(),
            scratch: Scratch::default(),
        };
        // Why: growing the arena one push at a time costs more than copying.
        let size = |k: usize| {
            let end = formula
                .candidates()
                .get(k + 1)
                .map_or(formula.nodes().len(), |c| c.root.0 as usize);
            end - formula.candidates()[k].root.0 as usize
        };
        let nodes: usize = candidates.iter().map(|&k| size(k)).sum();
        pool.kinds.reserve(nodes);
        pool.parents.reserve(nodes);
        pool.item_of.reserve(nodes);
        pool.kids.reserve(nodes);
        pool.leaf_of.reserve(nodes);
        pool.places.reserve(nodes);
        for &k in candidates {
            // Why: value works on a bit set of the items.
            if pool.items.len() + formula.top_items(k).len() > MAX_ITEMS {
                continue;
            }
            for &item in formula.top_items(k) {
                let at = pool.items.len() as u32;
                let id = pool.copy(formula, item, TOP, at);
                pool.items.push(id);
            }
        }
        pool.leaf_of.sort_unstable();
        // Why: growing these one push at a time cost more than the values.
        let guess = pool.places.len() * (pool.items.len() + 4 * pool.leaf_of.len());
        pool.keys.reserve(guess);
        pool.runs.reserve(guess);
        pool.run_store
            .reserve(4 * pool.items.len() + pool.leaf_of.len());
        pool.variants
            .reserve(pool.items.len() + 4 * pool.leaf_of.len());
        pool.next.reserve(pool.items.len() + 4 * pool.leaf_of.len());
        pool.orders = vec![None; pool.places.len()];
        for item in 0..pool.items.len() {
            pool.push_variant(item, Given::default());
        }
        pool
    }

    fn copy(&mut self, formula: &Formula<'_>, id: NodeId, parent: u32, item: u32) -> u32 {
        let me = self.kinds.len() as u32;
        self.parents.push(parent);
        self.item_of.push(item);
        match &formula.node(id).kind {
            FormulaKind::Leaf(l) => {
                // One place per position: leaves at one site share it.
                let place = l
                    .site
                    .map(|s| match self.places.iter().position(|&q| q == s) {
                        Some(i) => i as Place,
                        None => {
                            self.places.push(s);
                            (self.places.len() - 1) as Place
                        }
                    });
                self.kinds.push(Kind::Leaf(PoolLeaf {
                    p: l.p,
                    cost: l.cost,
                    place,
                    travel: l.travel,
                    id,
                }));
                self.leaf_of.push((id, me));
            }
            FormulaKind::Junction(j, children) => {
                self.kinds.push(Kind::Junction(*j == Junction::And, 0, 0));
                let ids: Vec<u32> = children
                    .iter()
                    .map(|&c| self.copy(formula, c, me, item))
                    .collect();
                let start = self.kids.len() as u32;
                self.kids.extend(ids);
                self.kinds[me as usize] =
                    Kind::Junction(*j == Junction::And, start, self.kids.len() as u32);
            }
        }
        me
    }

    /// The pool node of formula leaf `id`, if it was copied.
    pub fn leaf_node(&self, id: NodeId) -> Option<u32> {
        self.leaf_of
            .binary_search_by_key(&id, |e| e.0)
            .ok()
            .map(|i| self.leaf_of[i].1)
    }

    /// The leaf at pool node `n`.
    pub fn leaf(&self, n: u32) -> &PoolLeaf {
        match &self.kinds[n as usize] {
            Kind::Leaf(l) => l,
            Kind::Junction(..) => panic!("pool node {n} is not a leaf"),
        }
    }

    /// Φ's top-level items in the pool, as pool nodes.
    pub fn items(&self) -> &[u32] {
        &self.items
    }

    /// The travel from place `from` to `leaf`'s site (0 without one): from
    /// where the robot is (place 0), what the formula says (the world's
    /// path cost where it gave one, round walls); between sites, the
    /// straight line.
    fn travel(&self, from: Place, leaf: &PoolLeaf) -> f64 {
        leaf.place.map_or(0.0, |p| {
            if from == 0 {
                leaf.travel
            } else {
                f64::from(self.places[from as usize].distance(self.places[p as usize]))
            }
        })
    }

    /// The cost of checking `leaf` from place `from`: travel + declared cost.
    pub fn step(&self, leaf: u32, from: Place) -> f64 {
        let l = self.leaf(leaf);
        self.travel(from, l) + l.cost
    }

    /// Where the robot is after checking `leaf` from place `from`.
    pub fn after(&self, leaf: u32, from: Place) -> Place {
        self.leaf(leaf).place.unwrap_or(from)
    }

    fn children(&self, n: u32) -> &[u32] {
        match self.kinds[n as usize] {
            Kind::Leaf(_) => &[],
            Kind::Junction(_, s, e) => &self.kids[s as usize..e as usize],
        }
    }

    /// The truth of node `n` under `given` (`None`: undecided).
    pub fn truth(&self, n: u32, given: Given) -> Option<bool> {
        match self.kinds[n as usize] {
            Kind::Leaf(_) => given.get(n),
            Kind::Junction(is_and, ..) => {
                // AND: false if a child is, true if all are; OR: the dual.
                let mut all = true;
                for &c in self.children(n) {
                    match self.truth(c, given) {
                        Some(v) if v != is_and => return Some(v),
                        Some(_) => {}
                        None => all = false,
                    }
                }
                all.then_some(is_and)
            }
        }
    }

    /// Whether leaf `n` may still change the outcome under `given`: it and
    /// every node above it are undecided.
    pub fn relevant(&self, n: u32, given: Given) -> bool {
        // Why: an item without a decided leaf is undecided, and so is every
        // node of it.
        if !given.at[..given.n]
            .iter()
            .any(|&(l, _)| self.item_of[l as usize] == self.item_of[n as usize])
        {
            return true;
        }
        let mut at = n;
        loop {
            if self.truth(at, given).is_some() {
                return false;
            }
            match self.parents[at as usize] {
                TOP => return true,
                p => at = p,
            }
        }
    }

    /// Whether the search over the pool is over under `given`: an item
    /// holds, or every item fails.
    pub fn over(&self, given: Given) -> bool {
        // Only an item with a decided leaf can be decided.
        let mut failed = 0;
        for (k, &(l, _)) in given.at[..given.n].iter().enumerate() {
            let i = self.item_of[l as usize];
            if given.at[..k]
                .iter()
                .any(|&(e, _)| self.item_of[e as usize] == i)
            {
                continue;
            }
            match self.truth(self.items[i as usize], given) {
                Some(true) => return true,
                Some(false) => failed += 1,
                None => {}
            }
        }
        failed == self.items.len()
    }

    /// The variant of item `item` under `given` (its leaves' part of it).
    fn variant(&mut self, item: usize, given: Given) -> usize {
        let mut own = Given::default();
        for &(leaf, v) in &given.at[..given.n] {
            if self.item_of[leaf as usize] as usize == item {
                own = own.with(leaf, v);
            }
        }
        if own.n == 0 {
            return item;
        }
        // The item's conditioned variants are chained from `next[item]`.
        let mut at = item;
        while self.next[at] != 0 {
            at = self.next[at] as usize;
            if self.variants[at].given == own {
                return at;
            }
        }
        let v = self.push_variant(item, own);
        self.next[at] = v as u32;
        v
    }

    fn push_variant(&mut self, item: usize, given: Given) -> usize {
        let truth = self.truth(self.items[item], given);
        self.variants.push(Variant { item, given, truth });
        self.next.push(0);
        let n = self.places.len();
        self.keys.extend(std::iter::repeat_n(f64::NAN, n));
        self.runs.extend(std::iter::repeat_n(NO_RUN, n));
        self.variants.len() - 1
    }

    /// `ratio`'s key of variant `v` from place `p`.
    fn key_at(&mut self, v: usize, p: Place) -> f64 {
        let at = v * self.places.len() + p as usize;
        let k = self.keys[at];
        if !k.is_nan() {
            return k;
        }
        let Variant { item, given, .. } = self.variants[v];
        let (c, q) = self.mega(self.items[item], &[(p, 1.0)], 1.0, given);
        let k = ratio_key(c, q);
        self.keys[at] = k;
        k
    }

    /// Runs variant `v` from place `p` (mass 1), once.
    fn run_at(&mut self, v: usize, p: Place) -> &(f64, Whereabouts) {
        let at = v * self.places.len() + p as usize;
        if self.runs[at] == NO_RUN {
            let Variant { item, given, .. } = self.variants[v];
            let (mut held, mut failed) = (Whereabouts::default(), Whereabouts::default());
            let c = self.run(self.items[item], &[(p, 1.0)], given, &mut held, &mut failed);
            self.runs[at] = self.run_store.len() as u32;
            self.run_store.push((c, failed));
        }
        &self.run_store[self.runs[at] as usize]
    }

    /// `ratio`'s key of item `item` (a position in [`Pool::items`]) from
    /// place `p` under `given`.
    pub fn key(&mut self, item: usize, p: Place, given: Given) -> f64 {
        let v = self.variant(item, given);
        self.key_at(v, p)
    }

    /// The unconditioned items from place `p`, in ascending (key,
    /// position).
    fn order_at(&mut self, p: Place) -> &[u32] {
        if self.orders[p as usize].is_none() {
            let keys: Vec<f64> = (0..self.items.len()).map(|i| self.key_at(i, p)).collect();
            let mut order: Vec<u32> = (0..self.items.len() as u32).collect();
            order.sort_by(|&a, &b| {
                keys[a as usize]
                    .total_cmp(&keys[b as usize])
                    .then(a.cmp(&b))
            });
            self.orders[p as usize] = Some(order);
        }
        self.orders[p as usize].as_deref().expect("just sorted")
    }

    /// The expected cost of finishing the search over the pool from place
    /// `from` under `given` (see the module docs); 0 when it is over.
    pub fn value(&mut self, from: Place, given: Given) -> f64 {
        // The items with a decided leaf: decided, or a variant of their own.
        let mut effect: Effect = [(DEAD, DEAD); 2];
        let mut n = 0;
        for &(leaf, _) in &given.at[..given.n] {
            let i = self.item_of[leaf as usize];
            if effect[..n].iter().any(|e| e.0 == i) {
                continue;
            }
            let v = self.variant(i as usize, given);
            effect[n] = match self.variants[v].truth {
                Some(true) => return 0.0,
                Some(false) => (i, DEAD),
                None => (i, v as u32),
            };
            n += 1;
        }
        let mut sc = std::mem::take(&mut self.scratch);
        let cost = self.value_in(from, &effect[..n], &mut sc);
        self.scratch = sc;
        cost
    }

    fn value_in(&mut self, from: Place, effect: &[(u32, u32)], sc: &mut Scratch) -> f64 {
        // Untaken items are read off `orders`; the special ones (a variant
        // of their own) are compared apart.
        let mut untaken: u64 = if self.items.len() == 64 {
            u64::MAX
        } else {
            (1u64 << self.items.len()) - 1
        };
        let mut special = [(0usize, 0usize); 2];
        let mut specials = 0;
        for &(i, v) in effect {
            untaken &= !(1u64 << i);
            if v != DEAD {
                special[specials] = (i as usize, v as usize);
                specials += 1;
            }
        }
        sc.w.clear();
        sc.w.push((from, 1.0));
        let mut cost = 0.0;
        while (untaken != 0 || specials > 0) && mass(&sc.w) > 0.0 {
            // The most probable place (the first of equal masses).
            let anchor =
                sc.w.iter()
                    .fold(
                        (0, f64::NEG_INFINITY),
                        |b, &(p, m)| if m > b.1 { (p, m) } else { b },
                    )
                    .0;
            // The least (key, position): the first untaken item in the
            // place's order, against each special variant.
            let mut best: Option<(f64, usize, usize)> = None;
            if untaken != 0 {
                let first = self
                    .order_at(anchor)
                    .iter()
                    .find(|&&i| untaken & (1u64 << i) != 0)
                    .map(|&i| i as usize);
                if let Some(i) = first {
                    best = Some((self.key_at(i, anchor), i, i));
                }
            }
            for &(i, v) in &special[..specials] {
                let k = self.key_at(v, anchor);
                if best.is_none_or(|b| k < b.0 || (k == b.0 && i < b.1)) {
                    best = Some((k, i, v));
                }
            }
            let (_, i, v) = best.expect("an item is left");
            match special[..specials].iter().position(|e| e.0 == i) {
                Some(s) => {
                    special[s] = special[specials - 1];
                    specials -= 1;
                }
                None => untaken &= !(1u64 << i),
            }
            sc.next.clear();
            for &(p, m) in &sc.w {
                let (c, failed) = self.run_at(v, p);
                cost += m * c;
                for &(q, u) in failed.as_slice() {
                    match sc.next.iter_mut().find(|e| e.0 == q) {
                        Some(e) => e.1 += m * u,
                        None => sc.next.push((q, m * u)),
                    }
                }
            }
            std::mem::swap(&mut sc.w, &mut sc.next);
        }
        cost
    }

    /// The first `limit` relevant leaves under `given` of `ratio`'s order of
    /// node `n` from place `from`.
    pub fn first_leaves(
        &self,
        n: u32,
        from: Place,
        given: Given,
        limit: usize,
        out: &mut Vec<u32>,
    ) {
        if out.len() >= limit || self.truth(n, given).is_some() {
            return;
        }
        match self.kinds[n as usize] {
            Kind::Leaf(_) => out.push(n),
            Kind::Junction(is_and, ..) => {
                let kids = self.children(n);
                let mut small = [(0.0, 0); 8];
                let mut large = Vec::new();
                let order: &mut [(f64, u32)] = if kids.len() <= small.len() {
                    &mut small[..kids.len()]
                } else {
                    large.resize(kids.len(), (0.0, 0));
                    &mut large
                };
                for (e, &c) in order.iter_mut().zip(kids) {
                    let (mc, mp) = self.mega(c, &[(from, 1.0)], 1.0, given);
                    *e = (ratio_key(mc, if is_and { 1.0 - mp } else { mp }), c);
                }
                order.sort_by(|a, b| a.0.total_cmp(&b.0));
                for &(_, c) in order.iter() {
                    self.first_leaves(c, from, given, limit, out);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests;
