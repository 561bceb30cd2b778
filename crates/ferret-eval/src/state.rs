//! Search states: a partial assignment σ ∈ {?, 0, 1}^N and the robot's
//! position, and their canonical form.
//!
//! **Canonical form.** A node is *decided* when σ fixes its value. What
//! the rest of the search depends on is only which nodes are decided (and
//! the position): a decided node whose parent is undecided has a value
//! forced by the parent's type (1 under an AND, 0 under an OR; a decided
//! candidate under the undecided root is 0), and nothing below a decided
//! node matters any more. So the canonical state is the *resolved mask*
//! R = the union of the test masks of the decided nodes. A test is
//! relevant exactly when it is not in R, and the search is over when
//! R holds every test. The canonical σ fills each maximal decided subtree
//! with its (forced) value, which reproduces R.
//!
//! (Resetting the leaves under a decided node to `?` instead, as is
//! sometimes described, would forget that the node is decided: in
//! `and(or(a, b), c)` after `a = 1`, σ = (?, ?, ?) would claim the `or`
//! is still open.)

use crate::instance::{Instance, NodeId, NodeKind, TestId};
use crate::limits::MAX_SHARED_KEY_TESTS;
use crate::wire::Point;

/// The value of one test in σ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TestValue {
    /// Not performed (or, in a canonical state, irrelevant and not filled in).
    Unknown,
    /// Performed, came out 1.
    True,
    /// Performed, came out 0.
    False,
}

/// The three-valued truth of a node under σ.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Truth {
    /// Decided 0.
    False,
    /// Decided 1.
    True,
    /// Not decided yet.
    Undecided,
}

/// Where the robot is: at the start, or where the last performed test
/// that has an `at` was performed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Position {
    /// At `start` (or anywhere: travel is not counted without `start`).
    Start,
    /// At this test's `at`.
    At(TestId),
}

/// A search state: σ, the robot's position, and what follows from them
/// (the truth of every node, which tests are still relevant).
#[derive(Clone, Debug)]
pub struct State<'a> {
    inst: &'a Instance,
    known: u64,
    value: u64,
    pos: u32,
    resolved: u64,
    truth: Vec<Truth>,
}

impl<'a> State<'a> {
    /// Nothing known, the robot at the start.
    pub fn initial(inst: &'a Instance) -> State<'a> {
        State::from_raw(inst, 0, 0, 0)
    }

    /// σ given as masks (bit `i` of `known`: test `i` performed; of
    /// `value`: it came out 1) and a position index (0 = start).
    pub(crate) fn from_raw(inst: &'a Instance, known: u64, value: u64, pos: u32) -> State<'a> {
        let value = value & known;
        let nodes = inst.nodes();
        let mut truth = vec![Truth::Undecided; nodes.len()];
        for (i, node) in nodes.iter().enumerate().rev() {
            truth[i] = match node.kind {
                NodeKind::Test(t) => {
                    let bit = 1u64 << t.index();
                    match (known & bit != 0, value & bit != 0) {
                        (false, _) => Truth::Undecided,
                        (true, true) => Truth::True,
                        (true, false) => Truth::False,
                    }
                }
                NodeKind::And => junction(&node.children, &truth, Truth::False, Truth::True),
                NodeKind::Or => junction(&node.children, &truth, Truth::True, Truth::False),
            };
        }
        let mut resolved = inst.full() & !inst.used;
        if inst.shared {
            resolved |= inst.used & !live_tests(inst, &truth);
        } else {
            for (node, t) in nodes.iter().zip(&truth) {
                if *t != Truth::Undecided {
                    resolved |= node.mask;
                }
            }
        }
        if truth[0] != Truth::Undecided {
            resolved = inst.full();
        }
        State {
            inst,
            known,
            value,
            pos,
            resolved,
            truth,
        }
    }

    /// The canonical state of a resolved mask (see the module docs).
    pub(crate) fn from_canonical(inst: &'a Instance, resolved: u64, pos: u32) -> State<'a> {
        let nodes = inst.nodes();
        let mut value = 0;
        let full_node = |n: &crate::instance::Node| n.mask & !resolved == 0;
        for node in &nodes[1..] {
            let parent = &nodes[node.parent.expect("not the root").index()];
            let maximal = full_node(node) && (!full_node(parent) || parent.parent.is_none());
            if maximal && parent.kind == NodeKind::And {
                value |= node.mask;
            }
        }
        State::from_raw(inst, resolved & inst.used, value, pos)
    }

    /// This state's canonical form: same decided nodes, same position, σ
    /// filled in as described in the module docs.
    pub fn canonical(&self) -> State<'a> {
        State::from_canonical(self.inst, self.resolved, self.pos)
    }

    /// The memoisation key: (resolved mask, position index) on a
    /// read-once instance; on one with shared tests, σ itself packed as
    /// `known | value << 32` (the resolved mask is not enough there: in
    /// K1 = and(x, or(a, b)), K2 = and(y, a, b), x=1 y=0 and x=0 y=1
    /// resolve the same tests but leave `or(a, b)` and `and(a, b)`).
    pub fn key(&self) -> (u64, u32) {
        if self.inst.shared {
            (pack(self.known, self.value), self.pos)
        } else {
            (self.resolved, self.pos)
        }
    }

    /// The state of a key ([`State::key`]): the canonical state on a
    /// read-once instance, σ itself on one with shared tests.
    pub(crate) fn from_key(inst: &'a Instance, key: u64, pos: u32) -> State<'a> {
        if inst.shared {
            let (known, value) = unpack(key);
            State::from_raw(inst, known, value, pos)
        } else {
            State::from_canonical(inst, key, pos)
        }
    }

    /// The tests still relevant, as a mask.
    pub(crate) fn relevant_mask(&self) -> u64 {
        self.inst.full() & !self.resolved
    }

    /// The state after performing `test` and seeing `outcome` (σ[test ←
    /// outcome]; the robot moves to the test's `at` if it has one).
    pub fn after(&self, test: TestId, outcome: bool) -> State<'a> {
        let bit = 1u64 << test.index();
        let value = if outcome {
            self.value | bit
        } else {
            self.value & !bit
        };
        let pos = self.inst.moves_to[test.index()].unwrap_or(self.pos);
        State::from_raw(self.inst, self.known | bit, value, pos)
    }

    /// The instance this state belongs to.
    pub fn instance(&self) -> &'a Instance {
        self.inst
    }

    /// The value of a test in σ.
    pub fn value(&self, test: TestId) -> TestValue {
        let bit = 1u64 << test.index();
        if self.known & bit == 0 {
            TestValue::Unknown
        } else if self.value & bit != 0 {
            TestValue::True
        } else {
            TestValue::False
        }
    }

    /// The truth of a node under σ (Table 1 of the paper, without `u`).
    pub fn truth(&self, node: NodeId) -> Truth {
        self.truth[node.index()]
    }

    /// Whether the search is over: some candidate verified, or all eliminated.
    pub fn is_terminal(&self) -> bool {
        self.truth[0] != Truth::Undecided
    }

    /// Whether a test is relevant: not performed, used by a candidate, and
    /// no node above it (up to and including its candidate) decided.
    pub fn is_relevant(&self, test: TestId) -> bool {
        self.resolved & (1u64 << test.index()) == 0
    }

    /// The relevant tests, in declaration order.
    pub fn relevant(&self) -> impl Iterator<Item = TestId> + '_ {
        self.inst.test_ids().filter(|&t| self.is_relevant(t))
    }

    /// Where the robot is.
    pub fn position(&self) -> Position {
        if self.pos == 0 {
            return Position::Start;
        }
        let t = self.inst.moves_to.iter().position(|m| *m == Some(self.pos));
        Position::At(TestId(t.expect("a position belongs to a test") as u32))
    }

    /// The robot's point (`None` when travel is not counted, or counted by
    /// `distances`, which place nothing).
    pub fn point(&self) -> Option<Point> {
        self.inst.start()?;
        self.inst.point(self.pos as usize)
    }

    /// The index of the robot's position: 0 at the start, then one per
    /// test with a site ([`Instance::positions`]).
    pub(crate) fn position_index(&self) -> u32 {
        self.pos
    }

    /// The travel from here to where `test` is performed (0 for a test
    /// without a site, or without travel).
    pub fn travel(&self, test: TestId) -> f64 {
        self.inst.dist[self.pos as usize * self.inst.tests().len() + test.index()]
    }

    /// The cost of performing `test` next: travel plus its own cost.
    pub fn step_cost(&self, test: TestId) -> f64 {
        self.travel(test) + self.inst.test(test).cost()
    }

    /// The probability that a node comes out 1 given σ, by Eqs. (1)–(2)
    /// of the paper: exact on a read-once instance (independent tests);
    /// with shared tests it treats each leaf as independent, the paper's
    /// approximation (the policies that use it stay valid policies).
    pub fn probability(&self, node: NodeId) -> f64 {
        match self.truth(node) {
            Truth::True => return 1.0,
            Truth::False => return 0.0,
            Truth::Undecided => {}
        }
        let n = self.inst.node(node);
        match n.kind {
            NodeKind::Test(t) => self.inst.test(t).p(),
            NodeKind::And => n.children.iter().map(|&c| self.probability(c)).product(),
            NodeKind::Or => {
                1.0 - n
                    .children
                    .iter()
                    .map(|&c| 1.0 - self.probability(c))
                    .product::<f64>()
            }
        }
    }
}

fn junction(
    children: &[crate::instance::NodeId],
    truth: &[Truth],
    absorbing: Truth,
    neutral: Truth,
) -> Truth {
    let mut all = true;
    for c in children {
        let t = truth[c.index()];
        if t == absorbing {
            return absorbing;
        }
        all &= t == neutral;
    }
    if all { neutral } else { Truth::Undecided }
}

fn pack(known: u64, value: u64) -> u64 {
    known | value << MAX_SHARED_KEY_TESTS
}

fn unpack(key: u64) -> (u64, u64) {
    let low = (1u64 << MAX_SHARED_KEY_TESTS) - 1;
    (key & low, key >> MAX_SHARED_KEY_TESTS)
}

/// The tests with a *live* leaf: unknown, and no node from the leaf up to
/// the root decided. With shared tests a test is relevant exactly when
/// one of its leaves is live (another leaf may sit under a decided node).
fn live_tests(inst: &Instance, truth: &[Truth]) -> u64 {
    let nodes = inst.nodes();
    let mut live = vec![false; nodes.len()];
    let mut tests = 0;
    for (i, node) in nodes.iter().enumerate() {
        let above = node.parent.is_none_or(|p| live[p.index()]);
        live[i] = above && truth[i] == Truth::Undecided;
        if let (true, NodeKind::Test(t)) = (live[i], node.kind) {
            tests |= 1u64 << t.index();
        }
    }
    tests
}

/// The key after test `test` comes out `outcome` from key `key` at a
/// state whose successor position is handled by the caller: the resolved
/// mask's incremental update ([`resolve`]) on a read-once instance, σ
/// with the test set on one with shared tests.
pub(crate) fn step(inst: &Instance, key: u64, test: TestId, outcome: bool) -> u64 {
    if !inst.shared {
        return resolve(inst, key, test, outcome);
    }
    let (known, value) = unpack(key);
    let bit = 1u64 << test.index();
    pack(known | bit, if outcome { value | bit } else { value })
}

/// The resolved mask after test `test` comes out `outcome` in the
/// canonical state `resolved`: the leaf is decided; the value climbs while
/// it decides the parent (0 under an AND, 1 under an OR) or the parent has
/// no undecided child left.
pub(crate) fn resolve(inst: &Instance, mut resolved: u64, test: TestId, outcome: bool) -> u64 {
    let nodes = inst.nodes();
    let mut id = inst.leaf(test).expect("a relevant test has a leaf");
    loop {
        let node = &nodes[id.index()];
        resolved |= node.mask;
        let Some(parent) = node.parent else {
            return inst.full();
        };
        let p = &nodes[parent.index()];
        let decides = match p.kind {
            NodeKind::And => !outcome,
            NodeKind::Or => outcome,
            NodeKind::Test(_) => unreachable!("a leaf is nobody's parent"),
        };
        if decides || p.mask & !resolved == 0 {
            id = parent;
        } else {
            return resolved;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::generate::{Family, Shape};
    use rand::rngs::ChaCha8Rng;
    use rand::{RngExt, SeedableRng};

    /// The incremental transition of the programme (`resolve`) gives the
    /// same resolved mask as evaluating the raw σ from scratch.
    #[test]
    fn resolve_matches_the_raw_assignment() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        for k in 0..300 {
            let family = Family {
                tests: rng.random_range(1..=8),
                shape: [
                    Shape::OrOfAnds,
                    Shape::AndOfOrs,
                    Shape::Depth3,
                    Shape::Random(4),
                ][k % 4],
                travel: false,
            };
            let inst = family.draw(&mut rng).unwrap();
            let mut s = State::initial(&inst);
            while !s.is_terminal() {
                let rel: Vec<TestId> = s.relevant().collect();
                let f = rel[rng.random_range(0..rel.len())];
                let v = rng.random_bool(0.5);
                let r = resolve(&inst, s.key().0, f, v);
                s = s.after(f, v);
                assert_eq!(r, s.key().0, "instance {k}: {}", inst.to_json());
            }
        }
    }
}
