//! Seeded random instances in families (depth 2, depth 3, random trees,
//! with or without travel), for tests, benchmarks and evaluation sweeps.

use rand::{Rng, RngExt};

use crate::error::{InstanceError, InstanceErrorKind};
use crate::instance::Instance;
use crate::wire::{CandidateJson, FeatureJson, InstanceJson, TestJson, TestsJson};

/// The shape of the generated formula.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Depth 2: candidates, each an AND of tests (or a single test).
    OrOfAnds,
    /// Depth 2: one candidate, an AND of ORs of tests (or single tests).
    AndOfOrs,
    /// Depth 3: candidates, each an AND of tests and ORs of tests.
    Depth3,
    /// Candidates with random trees up to this depth (≥ 1) below the candidate.
    Random(u32),
}

/// A family of random instances.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Family {
    /// The number of tests, 1 to [`Instance::MAX_TESTS`] ([`Family::draw`]
    /// refuses others).
    pub tests: usize,
    /// The formula's shape.
    pub shape: Shape,
    /// Whether the robot travels: `start` at the origin and most tests
    /// (each with probability 0.8) at a point of [0, 10]².
    pub travel: bool,
}

impl Family {
    /// Draws one instance in wire form (p uniform in [0.05, 0.95], cost
    /// uniform in [1, 10]); tests are named `x0`, `x1`, ... and
    /// candidates `K1`, `K2`, ...
    pub fn wire<R: Rng + ?Sized>(&self, rng: &mut R) -> InstanceJson {
        let n = self.tests;
        let tests = (0..n)
            .map(|i| {
                let at = (self.travel && rng.random_bool(0.8))
                    .then(|| [rng.random_range(0.0..10.0), rng.random_range(0.0..10.0)]);
                let t = TestJson {
                    p: rng.random_range(0.05..0.95),
                    cost: rng.random_range(1.0..10.0),
                    at,
                };
                (format!("x{i}"), t)
            })
            .collect();
        let mut leaves: Vec<FeatureJson> =
            (0..n).map(|i| FeatureJson::test(format!("x{i}"))).collect();
        shuffle(rng, &mut leaves);
        let features = match self.shape {
            Shape::OrOfAnds => split(rng, leaves, 3)
                .into_iter()
                .map(junction(true))
                .collect(),
            Shape::AndOfOrs => {
                let groups = split(rng, leaves, 3)
                    .into_iter()
                    .map(junction(false))
                    .collect();
                vec![FeatureJson::And(groups)]
            }
            Shape::Depth3 => split(rng, leaves, 5)
                .into_iter()
                .map(|c| {
                    let parts = split(rng, c, 2).into_iter().map(junction(false)).collect();
                    junction(true)(parts)
                })
                .collect(),
            Shape::Random(depth) => split(rng, leaves, 4)
                .into_iter()
                .map(|c| {
                    let is_and = rng.random_bool(0.5);
                    random_tree(rng, c, depth.max(1), is_and)
                })
                .collect(),
        };
        InstanceJson {
            start: self.travel.then_some([0.0, 0.0]),
            distances: None,
            tests: TestsJson(tests),
            candidates: CandidateJson::numbered(features),
        }
    }

    /// Draws one validated instance; a family of no tests, or of more than
    /// an instance holds ([`Instance::MAX_TESTS`]), is an error.
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> Result<Instance, InstanceError> {
        if !(1..=Instance::MAX_TESTS).contains(&self.tests) {
            return Err(InstanceError::new(
                InstanceErrorKind::TooManyTests,
                format!(
                    "a family of {} tests: instances have 1 to {} tests (Instance::MAX_TESTS)",
                    self.tests,
                    Instance::MAX_TESTS
                ),
            ));
        }
        Instance::from_wire(self.wire(rng))
    }
}

fn shuffle<R: Rng + ?Sized, T>(rng: &mut R, v: &mut [T]) {
    for i in (1..v.len()).rev() {
        v.swap(i, rng.random_range(0..=i));
    }
}

/// Cuts `items` into consecutive groups of 1..=max_group (random sizes).
fn split<R: Rng + ?Sized, T>(rng: &mut R, items: Vec<T>, max_group: usize) -> Vec<Vec<T>> {
    let mut groups = vec![];
    let mut it = items.into_iter().peekable();
    while it.peek().is_some() {
        let k = rng.random_range(1..=max_group);
        groups.push(it.by_ref().take(k).collect());
    }
    groups
}

/// An AND (or OR) of the group, or its only member.
fn junction(is_and: bool) -> impl Fn(Vec<FeatureJson>) -> FeatureJson {
    move |mut g| {
        if g.len() == 1 {
            g.pop().expect("one")
        } else if is_and {
            FeatureJson::And(g)
        } else {
            FeatureJson::Or(g)
        }
    }
}

fn random_tree<R: Rng + ?Sized>(
    rng: &mut R,
    leaves: Vec<FeatureJson>,
    depth: u32,
    is_and: bool,
) -> FeatureJson {
    if leaves.len() == 1 || depth == 0 {
        return junction(is_and)(leaves);
    }
    let parts = split(rng, leaves, 3);
    let kids = parts
        .into_iter()
        .map(|p| random_tree(rng, p, depth - 1, !is_and))
        .collect();
    junction(is_and)(kids)
}
