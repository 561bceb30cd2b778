//! The lookahead's pool: a few candidates of the residual [`Formula`],
//! copied small, and the expected cost of finishing the search over them
//! by `ratio` re-planned on where the robot may be.
//!
//! # The value
//!
//! [`Pool::value`] estimates the expected cost of the rest of the search
//! from a point, with some leaves already decided ([`Given`]), by
//! simulating `ratio` *on the distribution of the robot's position* instead
//! of branching on every outcome:
//!
//! - the robot's whereabouts are a few places with probability mass (at
//!   the start, one place with mass 1);
//! - at each junction (Φ's top-level OR first) the next child is the one
//!   of best [`ratio_key`] with leaf costs = declared cost + *expected*
//!   travel from the whereabouts (the child's mega-test, as `ratio` would
//!   re-plan it), and it is run on them: a leaf costs, for each place,
//!   its mass × (travel from there + declared cost), and sends its mass
//!   on to its site, split p / 1 − p between "holds" and "fails";
//! - an AND goes on with the mass that held, an OR with the mass that
//!   failed; the search is over for the mass that verified a candidate.
//!
//! With fixed costs this is the expected cost of the depth-first order;
//! with travel it is the exact expected cost of a real policy (re-planning
//! from the mean travel rather than from the actual place), so it is
//! never below the optimum, and it sees what `ratio`'s mega-test ignores:
//! that after a check the robot is at its site, and the next check is
//! measured from there. A place is a leaf's site, so the whereabouts hold
//! at most one place per leaf run plus the start. Children are taken as
//! independent (Eq. 2), as `ratio`'s expected costs take them.
//!
//! Leaves outside the pool are left out. The pool's total probability of
//! failing, Π (1 − P_k), is a martingale under the outcomes of its own
//! checks, so the cost of what comes after the pool (the same for every
//! first check) does not change which check the lookahead prefers.

use glam::Vec2;

use super::formula::{Formula, FormulaKind, NodeId, ratio_key};
use ferret_lang::model::Junction;

/// Where the robot may be: places with their probability mass (not
/// normalised).
type Whereabouts = Vec<(Vec2, f64)>;

/// No parent: a top-level item.
const TOP: u32 = u32::MAX;

/// A leaf of the pool.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct PoolLeaf {
    /// P(leaf holds).
    pub p: f64,
    /// Its declared cost.
    pub cost: f64,
    /// Its site, if known.
    pub site: Option<Vec2>,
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
        self
    }

    fn get(&self, leaf: u32) -> Option<bool> {
        self.at[..self.n]
            .iter()
            .find(|(l, _)| *l == leaf)
            .map(|&(_, v)| v)
    }
}

/// A few candidates of a formula, copied into a small arena; see the
/// module docs.
#[derive(Clone, Debug)]
pub(crate) struct Pool {
    kinds: Vec<Kind>,
    parents: Vec<u32>,
    kids: Vec<u32>,
    /// Φ's top-level items (a candidate's root, or its children when the
    /// root is an OR), in the order of the candidates given.
    items: Vec<u32>,
    /// The pool node of each leaf copied, by formula node (sorted).
    leaf_of: Vec<(NodeId, u32)>,
}

/// The travel from `from` to `site` (0 without a site).
fn travel(from: Vec2, site: Option<Vec2>) -> f64 {
    site.map_or(0.0, |s| f64::from(from.distance(s)))
}

fn mass(w: &Whereabouts) -> f64 {
    w.iter().map(|e| e.1).sum()
}

impl Pool {
    /// The pool of `formula`'s candidates `candidates` (positions in
    /// [`Formula::candidates`]).
    pub fn new(formula: &Formula<'_>, candidates: &[usize]) -> Pool {
        let mut pool = Pool {
            kinds: Vec::new(),
            parents: Vec::new(),
            kids: Vec::new(),
            items: Vec::new(),
            leaf_of: Vec::new(),
        };
        for &k in candidates {
            for &item in formula.top_items(k) {
                let id = pool.copy(formula, item, TOP);
                pool.items.push(id);
            }
        }
        pool.leaf_of.sort_unstable();
        pool
    }

    fn copy(&mut self, formula: &Formula<'_>, id: NodeId, parent: u32) -> u32 {
        let me = self.kinds.len() as u32;
        self.parents.push(parent);
        match &formula.node(id).kind {
            FormulaKind::Leaf(l) => {
                self.kinds.push(Kind::Leaf(PoolLeaf {
                    p: l.p,
                    cost: l.cost,
                    site: l.site,
                    id,
                }));
                self.leaf_of.push((id, me));
            }
            FormulaKind::Junction(j, children) => {
                self.kinds.push(Kind::Junction(*j == Junction::And, 0, 0));
                let ids: Vec<u32> = children
                    .iter()
                    .map(|&c| self.copy(formula, c, me))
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

    /// Every leaf of the pool, as pool nodes.
    pub fn leaves(&self) -> impl Iterator<Item = u32> + '_ {
        self.leaf_of.iter().map(|e| e.1)
    }

    /// Φ's top-level items in the pool.
    pub fn items(&self) -> &[u32] {
        &self.items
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
        let mut all_fail = true;
        for &i in &self.items {
            match self.truth(i, given) {
                Some(true) => return true,
                Some(false) => {}
                None => all_fail = false,
            }
        }
        all_fail
    }

    /// The mega-test (C, P) of node `n` with leaf costs = declared cost +
    /// expected travel from `from` (total mass `m` > 0), a decided leaf
    /// free: `ratio`'s plan of `n` from there.
    fn mega(&self, n: u32, from: &Whereabouts, m: f64, given: Given) -> (f64, f64) {
        match self.kinds[n as usize] {
            Kind::Leaf(l) => match given.get(n) {
                Some(v) => (0.0, if v { 1.0 } else { 0.0 }),
                None => {
                    let t: f64 = from.iter().map(|&(x, w)| w * travel(x, l.site)).sum();
                    (t / m + l.cost, l.p)
                }
            },
            Kind::Junction(is_and, ..) => {
                let mut m2: Vec<(f64, f64)> = self
                    .children(n)
                    .iter()
                    .map(|&c| self.mega(c, from, m, given))
                    .collect();
                let key = |e: &(f64, f64)| ratio_key(e.0, if is_and { 1.0 - e.1 } else { e.1 });
                m2.sort_by(|a, b| key(a).total_cmp(&key(b)));
                let (mut c, mut reach) = (0.0, 1.0);
                for (mc, mp) in m2 {
                    c += reach * mc;
                    reach *= if is_and { mp } else { 1.0 - mp };
                }
                (c, if is_and { reach } else { 1.0 - reach })
            }
        }
    }

    /// Runs node `n` on whereabouts `w`: its expected cost and the
    /// whereabouts of the mass for which it holds and fails.
    fn run(&self, n: u32, w: Whereabouts, given: Given) -> (f64, Whereabouts, Whereabouts) {
        match self.kinds[n as usize] {
            Kind::Leaf(l) => match given.get(n) {
                Some(true) => (0.0, w, Vec::new()),
                Some(false) => (0.0, Vec::new(), w),
                None => {
                    let m = mass(&w);
                    let c = w.iter().map(|&(x, q)| q * travel(x, l.site)).sum::<f64>() + m * l.cost;
                    match l.site {
                        Some(s) => (c, vec![(s, m * l.p)], vec![(s, m * (1.0 - l.p))]),
                        None => {
                            let held = w.iter().map(|&(x, q)| (x, q * l.p)).collect();
                            let failed = w.iter().map(|&(x, q)| (x, q * (1.0 - l.p))).collect();
                            (c, held, failed)
                        }
                    }
                }
            },
            Kind::Junction(is_and, ..) => self.replan(is_and, self.children(n), w, given),
        }
    }

    /// Runs the junction of `children` (AND when `is_and`) on `w`, choosing
    /// each next child by `ratio` from where the robot may be then.
    fn replan(
        &self,
        is_and: bool,
        children: &[u32],
        w: Whereabouts,
        given: Given,
    ) -> (f64, Whereabouts, Whereabouts) {
        let mut left: Vec<u32> = children.to_vec();
        let mut on = w;
        let mut out = Whereabouts::new();
        let mut cost = 0.0;
        while !left.is_empty() {
            let m = mass(&on);
            if m <= 0.0 {
                break;
            }
            // The first of the best keys: declaration order breaks ties.
            let mut best = (f64::INFINITY, 0);
            for (i, &c) in left.iter().enumerate() {
                let (mc, mp) = self.mega(c, &on, m, given);
                let k = ratio_key(mc, if is_and { 1.0 - mp } else { mp });
                if i == 0 || k < best.0 {
                    best = (k, i);
                }
            }
            let next = left.remove(best.1);
            let (c, held, failed) = self.run(next, on, given);
            cost += c;
            if is_and {
                out.extend(failed);
                on = held;
            } else {
                out.extend(held);
                on = failed;
            }
        }
        if is_and {
            (cost, on, out)
        } else {
            (cost, out, on)
        }
    }

    /// The expected cost of finishing the search over the pool from
    /// `from` under `given` (see the module docs); 0 when it is over.
    pub fn value(&self, from: Vec2, given: Given) -> f64 {
        if self.over(given) {
            return 0.0;
        }
        self.replan(false, &self.items, vec![(from, 1.0)], given).0
    }

    /// The first `limit` relevant leaves under `given` of `ratio`'s order of
    /// node `n` from `from` (costs: travel from there + declared cost).
    pub fn first_leaves(&self, n: u32, from: Vec2, given: Given, limit: usize, out: &mut Vec<u32>) {
        if out.len() >= limit || self.truth(n, given).is_some() {
            return;
        }
        match self.kinds[n as usize] {
            Kind::Leaf(_) => out.push(n),
            Kind::Junction(is_and, ..) => {
                let here = vec![(from, 1.0)];
                let mut order: Vec<(f64, u32)> = self
                    .children(n)
                    .iter()
                    .map(|&c| {
                        let (mc, mp) = self.mega(c, &here, 1.0, given);
                        (ratio_key(mc, if is_and { 1.0 - mp } else { mp }), c)
                    })
                    .collect();
                order.sort_by(|a, b| a.0.total_cmp(&b.0));
                for (_, c) in order {
                    self.first_leaves(c, from, given, limit, out);
                }
            }
        }
    }

    /// `ratio`'s key of node `n` from `from` under `given` (C/P).
    pub fn key(&self, n: u32, from: Vec2, given: Given) -> f64 {
        let (c, p) = self.mega(n, &vec![(from, 1.0)], 1.0, given);
        ratio_key(c, p)
    }
}

#[cfg(test)]
mod tests {
    use std::sync::{Arc, Mutex};

    use ferret_lang::Domain;
    use glam::Vec2;

    use super::{Given, Pool};
    use crate::strategy::{Formula, LeafChoice, LeafPick, Ratio, Steer, Ties};
    use crate::{Decision, Engine, ObjectPercept, Percept};

    /// One candidate `k`: (or (and f0, f1), g), each check at its own site
    /// object: f0 at (0, 4), f1 at (3, 4), g at (0, 20); p = 0.5, cost 1.
    const DOMAIN: &str = "\
        t0(?x : object, ?s : object){ robot-actions: (a0(?x, ?s)) }\n\
        t1(?x : object, ?s : object){ robot-actions: (a1(?x, ?s)) }\n\
        t2(?x : object, ?s : object){ robot-actions: (a2(?x, ?s)) }\n\
        cost a0 = 1; cost a1 = 1; cost a2 = 1;\n\
        feature f0(?x : object, ?s : object) by t0(?x, ?s);\n\
        feature f1(?x : object, ?s : object) by t1(?x, ?s);\n\
        feature g(?x : object, ?s : object) by t2(?x, ?s);\n\
        prior f0(?x, ?s) : 0.5; prior f1(?x, ?s) : 0.5; prior g(?x, ?s) : 0.5;\n\
        query q = find(cand(?x)):(or (and <f0(?x, s0)>, <f1(?x, s1)>), <g(?x, s2)>).";

    /// What the probe reads off the pool, by formula leaf label.
    type Reads = Arc<Mutex<Vec<(String, f64)>>>;

    /// Values of the pool of the whole formula under a few hypotheses,
    /// then defers to `ratio`.
    struct Probe(Reads);

    impl LeafChoice for Probe {
        fn name(&self) -> &str {
            "probe"
        }
        fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
            let pool = Pool::new(formula, &[0]);
            let node = |label: &str| {
                let (id, _) = formula
                    .leaves()
                    .find(|(_, l)| l.label.starts_with(label))
                    .unwrap();
                pool.leaf_node(id).unwrap()
            };
            let (f0, f1, g) = (node("f0"), node("f1"), node("g"));
            let none = Given::default();
            let robot = formula.robot().unwrap();
            let mut reads = self.0.lock().unwrap();
            reads.push(("root".into(), pool.value(robot, none)));
            reads.push(("f0=0".into(), pool.value(robot, none.with(f0, false))));
            reads.push(("f0=1".into(), pool.value(robot, none.with(f0, true))));
            reads.push(("g=1".into(), pool.value(robot, none.with(g, true))));
            let f1_open = |given: Given| if pool.relevant(f1, given) { 1.0 } else { 0.0 };
            reads.push(("f1 open | f0=0".into(), f1_open(none.with(f0, false))));
            reads.push(("f1 open | f0=1".into(), f1_open(none.with(f0, true))));
            Ratio.choose_leaf(formula, ties)
        }
    }

    fn reads() -> Vec<(String, f64)> {
        let d = Domain::parse(DOMAIN).expect("the test domain checks");
        let q = d.query("q").unwrap().clone();
        let out: Reads = Arc::default();
        let mut e = Engine::builder(d, q)
            .strategy(Steer::new(Probe(out.clone())))
            .build();
        let site = |id: &str, x: f32, y: f32| ObjectPercept::new(id, "site").at(Vec2::new(x, y));
        e.perceive([
            Percept::Robot { at: Vec2::ZERO },
            ObjectPercept::new("k", "cand").into(),
            site("s0", 0.0, 4.0).into(),
            site("s1", 3.0, 4.0).into(),
            site("s2", 0.0, 20.0).into(),
        ])
        .unwrap();
        assert!(matches!(e.next_decision(), Decision::Check(_)));
        out.lock().unwrap().clone()
    }

    #[test]
    fn the_value_follows_the_robot_to_each_site() {
        // By hand. From the origin, ratio plans (and f0, f1) first (C = 5 +
        // 0.5·6 = 8 over P = 0.25: 32) before g (21 / 0.5 = 42), f0 first
        // inside it (5 / 0.5 = 10 against 6 / 0.5 = 12). Runs:
        // f0 fails (0.5): 5, then g from (0, 4): 16 + 1;
        // f0 holds, f1 fails (0.25): 5, f1 from (0, 4): 3 + 1, g from
        // (3, 4): √265 + 1; both hold (0.25): 5 + 4.
        let root = 0.5 * 22.0 + 0.25 * (9.0 + 265f64.sqrt() + 1.0) + 0.25 * 9.0;
        // f0 = 0: only g, from the origin. f0 = 1: f1 (6 / 0.5 = 12) then,
        // if it fails, g from (3, 4).
        let f0_holds = 6.0 + 0.5 * (265f64.sqrt() + 1.0);
        let want = [
            ("root", root),
            ("f0=0", 21.0),
            ("f0=1", f0_holds),
            ("g=1", 0.0),
            ("f1 open | f0=0", 0.0),
            ("f1 open | f0=1", 1.0),
        ];
        let got = reads();
        assert_eq!(got.len(), want.len());
        for ((label, v), (wl, w)) in got.iter().zip(want) {
            assert_eq!(label, wl);
            // Positions are f32 in the engine.
            assert!((v - w).abs() < 1e-5, "{label}: {v} != {w}");
        }
        // ratio's mega-test measures every check from the origin: 8 +
        // 0.75·21 = 23.75, more than the policy it plans really costs.
        assert!(root < 23.75);
    }
}
