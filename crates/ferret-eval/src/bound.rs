//! The clairvoyant lower bound: E_x[cheapest certificate of Φ(x)].
//!
//! For each true assignment x (2^N of them, weighted by their
//! probability), the cheapest set of tests whose values under x alone
//! decide Φ(x), paying each test's cost and, with travel, the shortest
//! open path from `start` through the located tests of the set. Every
//! policy, on outcome x, performs such a set in some order, so this bounds
//! every policy's expected cost from below.
//!
//! With travel the shortest path over a set is exact (Held–Karp over the
//! located tests, precomputed once) when at most [`EXACT_ROUTE_TESTS`]
//! tests have an `at`; beyond that it is relaxed to the distance from
//! `start` to the farthest test of the set, which is still a lower bound.

use crate::error::{SolveError, SolveErrorKind};
use crate::instance::{Instance, NodeId, NodeKind};

/// With at most this many located tests, routes are exact in the bound.
pub const EXACT_ROUTE_TESTS: usize = 16;

/// The most tests the bound enumerates assignments of (2^N of them).
pub const MAX_BOUND_TESTS: usize = 30;

/// The most used tests the bound handles on an instance with shared
/// tests, where a certificate is found by trying every subset of tests
/// for every assignment (4^N checks): the per-node recursion would count
/// a shared test once per leaf.
pub const MAX_SHARED_BOUND_TESTS: usize = 10;

/// The clairvoyant lower bound on the expected cost of any policy.
pub fn lower_bound(inst: &Instance) -> Result<f64, SolveError> {
    let used: Vec<usize> = (0..inst.tests().len())
        .filter(|i| inst.used >> i & 1 == 1)
        .collect();
    if inst.shared && used.len() > MAX_SHARED_BOUND_TESTS {
        return Err(SolveError::new(
            SolveErrorKind::TooLarge,
            format!(
                "the lower bound of an instance with shared tests tries every set of tests for every assignment (4^N): {} used tests, at most {MAX_SHARED_BOUND_TESTS} fit (MAX_SHARED_BOUND_TESTS)",
                used.len()
            ),
        ));
    }
    if used.len() > MAX_BOUND_TESTS {
        return Err(SolveError::new(
            SolveErrorKind::TooLarge,
            format!(
                "the lower bound enumerates 2^N assignments: {} used tests, at most {MAX_BOUND_TESTS} fit",
                used.len()
            ),
        ));
    }
    let routes = Routes::new(inst);
    let mut total = 0.0;
    for bits in 0u64..(1u64 << used.len()) {
        let mut x = 0u64;
        let mut w = 1.0;
        for (k, &i) in used.iter().enumerate() {
            let p = inst.tests()[i].p();
            if bits >> k & 1 == 1 {
                x |= 1 << i;
                w *= p;
            } else {
                w *= 1.0 - p;
            }
        }
        if w == 0.0 {
            continue;
        }
        total += w * cheapest_certificate(inst, x, &routes);
    }
    Ok(total)
}

/// The cheapest certificate of Φ(x) for the true assignment `x` (bit i:
/// test i is 1), travel included when the instance has travel.
pub fn certificate_cost(inst: &Instance, x: u64) -> f64 {
    cheapest_certificate(inst, x, &Routes::new(inst))
}

fn cheapest_certificate(inst: &Instance, x: u64, routes: &Routes) -> f64 {
    if inst.shared {
        return by_subsets(inst, x, routes);
    }
    let root = inst.root();
    let val = eval(inst, root, x);
    let Some(routes) = routes.table.as_ref().map(|_| routes) else {
        return no_travel(inst, root, val, x);
    };
    let mut search = Search {
        inst,
        x,
        routes,
        best: f64::INFINITY,
    };
    search.go(&mut vec![(root, val)], 0.0, 0);
    search.best
}

/// The cheapest certificate by trying every set S of used tests: S
/// decides Φ under x when Φ is the same with every test outside S set to
/// 0 and to 1 (the formula is monotone), and costs its tests once each
/// plus the route over its located tests.
fn by_subsets(inst: &Instance, x: u64, routes: &Routes) -> f64 {
    let used = inst.used;
    let root = inst.root();
    let mut best = f64::INFINITY;
    let mut s = used;
    loop {
        let low = x & s;
        if eval(inst, root, low) == eval(inst, root, low | (used & !s)) {
            let (mut cost, mut located, mut radial) = (0.0, 0u64, 0.0f64);
            for i in crate::dp::tests_of(s) {
                cost += inst.test(i).cost();
                if let Some(b) = routes.bit.get(i.index()).copied().flatten() {
                    located |= 1 << b;
                    radial = radial.max(routes.radial[i.index()]);
                }
            }
            if inst.has_travel() {
                cost += routes.route(located, radial);
            }
            best = best.min(cost);
        }
        if s == 0 {
            return best;
        }
        s = (s - 1) & used;
    }
}

/// The value of a node under a full assignment.
fn eval(inst: &Instance, id: NodeId, x: u64) -> bool {
    let n = inst.node(id);
    match n.kind {
        NodeKind::Test(t) => x >> t.index() & 1 == 1,
        NodeKind::And => n.children.iter().all(|&c| eval(inst, c, x)),
        NodeKind::Or => n.children.iter().any(|&c| eval(inst, c, x)),
    }
}

/// Whether certifying `val` at a node needs every child (an AND at 1, an
/// OR at 0) rather than one child of that value.
fn needs_all(kind: NodeKind, val: bool) -> bool {
    matches!((kind, val), (NodeKind::And, true) | (NodeKind::Or, false))
}

/// Cheapest certificate of `val` at `id` without travel.
fn no_travel(inst: &Instance, id: NodeId, val: bool, x: u64) -> f64 {
    let n = inst.node(id);
    match n.kind {
        NodeKind::Test(t) => {
            if (x >> t.index() & 1 == 1) == val {
                inst.test(t).cost()
            } else {
                f64::INFINITY
            }
        }
        k => {
            let costs = n.children.iter().map(|&c| no_travel(inst, c, val, x));
            if needs_all(k, val) {
                costs.sum()
            } else {
                costs.fold(f64::INFINITY, f64::min)
            }
        }
    }
}

/// Shortest open paths from `start` over subsets of the located tests.
struct Routes {
    /// Bit of each test in located-subset masks.
    bit: Vec<Option<u32>>,
    /// `table[S]`: shortest path from start visiting S (exact), when exact.
    table: Option<Vec<f64>>,
    exact: bool,
    /// Distance from start to each test (for the relaxation).
    radial: Vec<f64>,
}

impl Routes {
    fn new(inst: &Instance) -> Routes {
        if !inst.has_travel() {
            return Routes {
                bit: vec![],
                table: None,
                exact: true,
                radial: vec![],
            };
        }
        let n = inst.tests().len();
        // The least travel between positions (a `distances` matrix's
        // shortest-path closure): a route over a set of sites never costs
        // less, whatever else the robot visits, so the bound holds and a
        // superset's route is no shorter than a subset's.
        let legs = inst.shortest_legs();
        let mut bit = vec![None; n];
        let mut pts: Vec<usize> = vec![];
        for t in inst.test_ids() {
            if inst.has_site(t) && inst.used >> t.index() & 1 == 1 {
                bit[t.index()] = Some(pts.len() as u32);
                pts.push(t.index());
            }
        }
        let from = |i: usize| inst.moves_to[i].expect("a located test") as usize;
        let d = |a: usize, j: usize| legs[a * n + j];
        let start = 0;
        let radial = (0..n).map(|i| d(start, i)).collect();
        let l = pts.len();
        if l > EXACT_ROUTE_TESTS {
            return Routes {
                bit,
                table: Some(vec![]),
                exact: false,
                radial,
            };
        }
        // Held–Karp: end[S * l + j] = shortest path from start over S ending at j ∈ S.
        let mut end = vec![f64::INFINITY; (1 << l) * l];
        let mut table = vec![0.0; 1 << l];
        for s in 1usize..(1 << l) {
            let mut best = f64::INFINITY;
            for j in 0..l {
                if s >> j & 1 == 0 {
                    continue;
                }
                let rest = s & !(1 << j);
                let e = if rest == 0 {
                    d(start, pts[j])
                } else {
                    (0..l)
                        .filter(|i| rest >> i & 1 == 1)
                        .map(|i| end[rest * l + i] + d(from(pts[i]), pts[j]))
                        .fold(f64::INFINITY, f64::min)
                };
                end[s * l + j] = e;
                best = best.min(e);
            }
            table[s] = best;
        }
        Routes {
            bit,
            table: Some(table),
            exact: true,
            radial,
        }
    }

    /// A lower bound on (exact when exact) the route over a located set.
    fn route(&self, located: u64, radial_max: f64) -> f64 {
        if self.exact {
            self.table.as_ref().expect("travel")[located as usize]
        } else {
            radial_max
        }
    }
}

/// Branch and bound over the minimal certificates, with travel.
struct Search<'a> {
    inst: &'a Instance,
    x: u64,
    routes: &'a Routes,
    best: f64,
}

impl Search<'_> {
    /// `todo`: obligations (node, value to certify); `cost`: tests' costs
    /// so far; `located`: located tests chosen so far (route mask).
    fn go(&mut self, todo: &mut Vec<(NodeId, bool)>, cost: f64, located: u64) {
        self.go_r(todo, cost, located, 0.0);
    }

    fn go_r(&mut self, todo: &mut Vec<(NodeId, bool)>, cost: f64, located: u64, radial: f64) {
        // The route over a subset never exceeds the route over a superset
        // (triangle inequality), so this is a valid bound for pruning.
        if cost + self.routes.route(located, radial) >= self.best {
            return;
        }
        let Some((id, val)) = todo.pop() else {
            self.best = cost + self.routes.route(located, radial);
            return;
        };
        let inst = self.inst;
        let n = inst.node(id);
        match n.kind {
            NodeKind::Test(t) => {
                let i = t.index();
                if (self.x >> i & 1 == 1) == val {
                    let (loc, rad) = match self.routes.bit[i] {
                        Some(b) => (located | 1 << b, radial.max(self.routes.radial[i])),
                        None => (located, radial),
                    };
                    self.go_r(todo, cost + inst.test(t).cost(), loc, rad);
                }
            }
            k if needs_all(k, val) => {
                let mark = todo.len();
                todo.extend(n.children.iter().map(|&c| (c, val)));
                self.go_r(todo, cost, located, radial);
                todo.truncate(mark);
            }
            _ => {
                // One child of value `val`; try the cheapest (without travel) first.
                let mut kids: Vec<(f64, NodeId)> = n
                    .children
                    .iter()
                    .filter(|&&c| eval(inst, c, self.x) == val)
                    .map(|&c| (no_travel(inst, c, val, self.x), c))
                    .collect();
                kids.sort_by(|a, b| a.0.total_cmp(&b.0));
                for (_, c) in kids {
                    todo.push((c, val));
                    self.go_r(todo, cost, located, radial);
                    todo.pop();
                }
            }
        }
        todo.push((id, val));
    }
}
