//! The validated instance: tests, candidates and their feature trees,
//! flattened into an arena, plus the travel geometry the solver needs.

use std::collections::HashMap;
use std::path::Path;

use crate::error::{InstanceError, InstanceErrorKind as K};
use crate::limits::{
    MAX_JSON_BYTES, check_cost, check_depth, check_point, check_probability, check_text, test_field,
};
use crate::wire::{
    CandidateJson, DistancesJson, FeatureJson, InstanceJson, Point, TestJson, TestsJson,
};
use ferret_lang::SourceError;

/// A test, by its index in declaration order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct TestId(pub(crate) u32);

impl TestId {
    /// Its index in declaration order (`0..instance.tests().len()`).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A node of the formula arena ([`Instance::node`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct NodeId(pub(crate) u32);

impl NodeId {
    /// Its index in the arena (`0..instance.nodes().len()`; 0 is the root).
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A validated test.
#[derive(Clone, Debug, PartialEq)]
pub struct Test {
    name: String,
    p: f64,
    cost: f64,
    at: Option<Point>,
}

impl Test {
    /// Its name, as declared.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The probability that it comes out true, in `[0, 1]`.
    pub fn p(&self) -> f64 {
        self.p
    }
    /// Its cost (travel excluded), finite and non-negative.
    pub fn cost(&self) -> f64 {
        self.cost
    }
    /// Where it is performed, if anywhere in particular.
    pub fn at(&self) -> Option<Point> {
        self.at
    }
}

/// What a formula node is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NodeKind {
    /// A leaf: one test.
    Test(TestId),
    /// A conjunction of its children (at least two after flattening).
    And,
    /// A disjunction of its children. The root is the disjunction of the
    /// candidates.
    Or,
}

/// A node of the formula: the root (an OR over the candidates' roots),
/// a junction, or a leaf.
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub(crate) kind: NodeKind,
    pub(crate) parent: Option<NodeId>,
    pub(crate) children: Vec<NodeId>,
    pub(crate) mask: u64,
}

impl Node {
    /// What it is.
    pub fn kind(&self) -> NodeKind {
        self.kind
    }
    /// Its parent (`None` for the root).
    pub fn parent(&self) -> Option<NodeId> {
        self.parent
    }
    /// Its children in declaration order (none for a leaf).
    pub fn children(&self) -> &[NodeId] {
        &self.children
    }
    /// The tests under it, as a bit mask (bit `i` is test `i`).
    pub fn tests_mask(&self) -> u64 {
        self.mask
    }
}

/// A candidate: a name and the root of its (flattened) feature tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Candidate {
    name: String,
    root: NodeId,
}

impl Candidate {
    /// Its name, as declared.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The root node of its feature tree.
    pub fn root(&self) -> NodeId {
        self.root
    }
}

/// A validated instance: independent, perfect Bernoulli tests; candidates
/// whose feature trees are AND/OR formulas over them (a test may appear in
/// several leaves, of one candidate or of several: a *shared* test, one
/// fact that informs every leaf naming it); and, when `start` is given,
/// the plane in which the robot travels, or, when `distances` is, the
/// travel costs between the start and the tests' sites.
///
/// Nested junctions of the same type are flattened (`and(and(a, b), c)` is
/// `and(a, b, c)`) and junctions with one child are replaced by it; order
/// is preserved everywhere, since ties go to the first declared.
#[derive(Clone, Debug, PartialEq)]
pub struct Instance {
    start: Option<Point>,
    /// The tests with a site in `distances`, and its matrix, when given.
    distances: Option<(Vec<TestId>, Vec<Vec<f64>>)>,
    tests: Vec<Test>,
    candidates: Vec<Candidate>,
    nodes: Vec<Node>,
    leaves: Vec<Vec<NodeId>>,
    /// Whether some test has more than one leaf (a *shared* test): the
    /// solver then memoises on σ itself, not on the resolved mask.
    pub(crate) shared: bool,
    /// Mask of the tests some candidate uses.
    pub(crate) used: u64,
    /// Positions of the robot: 0 is `start`, then each located test in
    /// declaration order (in `distances.sites` order with a matrix).
    /// Without travel, one dummy position.
    pub(crate) positions: usize,
    /// The position performing test `i` leaves the robot at (`None`: it stays).
    pub(crate) moves_to: Vec<Option<u32>>,
    /// `dist[pos * n + i]`: travel from position `pos` to test `i`'s site
    /// (0 for a test without one).
    pub(crate) dist: Vec<f64>,
    points: Vec<Point>,
}

/// Normalised feature tree during validation.
enum Norm {
    Leaf(usize),
    And(Vec<Norm>),
    Or(Vec<Norm>),
}

impl Instance {
    /// The most tests an instance may have: the solver represents
    /// assignments as 64-bit masks. What the exact optimum solves is less:
    /// [`crate::MAX_SOLVE_STATES`].
    pub const MAX_TESTS: usize = crate::limits::MAX_TESTS;

    /// Reads, parses and validates an instance file, reading at most
    /// [`crate::MAX_JSON_BYTES`] bytes of it.
    pub fn from_file(path: &Path) -> Result<Instance, InstanceError> {
        let text = ferret_lang::read_bounded(path, MAX_JSON_BYTES as u64, "MAX_JSON_BYTES")
            .map_err(|e| {
                let kind = match e {
                    SourceError::TooLarge { .. } => K::TooLarge,
                    SourceError::Io { .. } | SourceError::NotUtf8 { .. } => K::Read,
                };
                InstanceError::new(kind, e.to_string())
            })?;
        Instance::from_json(&text)
    }

    /// Parses and validates an instance from JSON (at most
    /// [`crate::MAX_JSON_BYTES`] bytes, features nested at most
    /// [`crate::MAX_FEATURE_DEPTH`] levels; numbers within
    /// [`crate::MAX_COST`] and [`crate::MAX_COORDINATE`]).
    pub fn from_json(json: &str) -> Result<Instance, InstanceError> {
        check_text(json)?;
        let wire: InstanceJson =
            serde_json::from_str(json).map_err(|e| InstanceError::new(K::Json, e.to_string()))?;
        Instance::from_wire(wire)
    }

    /// Validates an instance in wire form.
    pub fn from_wire(wire: InstanceJson) -> Result<Instance, InstanceError> {
        let InstanceJson {
            start,
            distances,
            tests: TestsJson(wire_tests),
            candidates: wire_candidates,
        } = wire;
        if let Some(s) = start {
            check_point(s, "start")?;
        }
        if wire_tests.len() > Instance::MAX_TESTS {
            return Err(InstanceError::at(
                K::TooManyTests,
                "tests",
                format!(
                    "{} tests declared; an instance holds at most {} (Instance::MAX_TESTS; the exact optimum solves fewer: MAX_SOLVE_STATES)",
                    wire_tests.len(),
                    Instance::MAX_TESTS,
                ),
            ));
        }
        let mut index = HashMap::new();
        let mut tests = Vec::with_capacity(wire_tests.len());
        for (name, TestJson { p, cost, at }) in wire_tests {
            if name.is_empty() {
                return Err(InstanceError::new(K::EmptyName, "a test has an empty name"));
            }
            if index.insert(name.clone(), tests.len()).is_some() {
                return Err(InstanceError::new(
                    K::DuplicateTest,
                    format!("test `{name}` is declared twice"),
                ));
            }
            check_probability(p, &test_field(&name, "p"))?;
            check_cost(cost, &test_field(&name, "cost"))?;
            if let Some(a) = at {
                check_point(a, &test_field(&name, "at"))?;
            }
            tests.push(Test { name, p, cost, at });
        }
        let distances = match distances {
            Some(d) => Some(check_distances(d, start.is_some(), &tests, &index)?),
            None => None,
        };
        if wire_candidates.is_empty() {
            return Err(InstanceError::new(K::NoCandidates, "`candidates` is empty"));
        }
        let mut names = HashMap::new();
        let mut norms = Vec::with_capacity(wire_candidates.len());
        for CandidateJson { name, feature } in wire_candidates {
            if name.is_empty() {
                return Err(InstanceError::new(
                    K::EmptyName,
                    "a candidate has an empty name",
                ));
            }
            if names.insert(name.clone(), ()).is_some() {
                return Err(InstanceError::new(
                    K::DuplicateCandidate,
                    format!("candidate `{name}` is declared twice"),
                ));
            }
            let norm = normalise(&feature, &name, &index, 0)?;
            norms.push((name, norm));
        }
        let inst = Instance::build(start, distances, tests, norms);
        let leaves: usize = inst.leaves.iter().map(Vec::len).sum();
        if leaves > crate::limits::MAX_LEAVES {
            return Err(InstanceError::at(
                K::TooManyLeaves,
                "candidates",
                format!(
                    "the features have {leaves} leaves in all; at most {} (MAX_LEAVES): every search state evaluates each leaf",
                    crate::limits::MAX_LEAVES,
                ),
            ));
        }
        if inst.shared && inst.tests.len() > crate::limits::MAX_SHARED_KEY_TESTS {
            return Err(InstanceError::at(
                K::TooManyTests,
                "tests",
                format!(
                    "{} tests declared and some test appears in several leaves; an instance with shared tests holds at most {} (its search states are keyed by σ in 64 bits)",
                    inst.tests.len(),
                    crate::limits::MAX_SHARED_KEY_TESTS,
                ),
            ));
        }
        Ok(inst)
    }

    fn build(
        start: Option<Point>,
        distances: Option<(Vec<TestId>, Vec<Vec<f64>>)>,
        tests: Vec<Test>,
        norms: Vec<(String, Norm)>,
    ) -> Instance {
        let n = tests.len();
        let mut nodes = vec![Node {
            kind: NodeKind::Or,
            parent: None,
            children: vec![],
            mask: 0,
        }];
        let mut leaves = vec![vec![]; n];
        let mut candidates = Vec::with_capacity(norms.len());
        for (name, norm) in &norms {
            let root = push(&mut nodes, &mut leaves, norm, NodeId(0));
            nodes[0].children.push(root);
            candidates.push(Candidate {
                name: name.clone(),
                root,
            });
        }
        let used = nodes[0]
            .children
            .iter()
            .fold(0, |m, c| m | nodes[c.index()].mask);
        nodes[0].mask = full_mask(n);
        // Travel: position 0 is start, then each located test.
        let (positions, moves_to, points) = match (start, &distances) {
            (_, Some((sites, _))) => {
                let mut moves_to = vec![None; n];
                for (k, t) in sites.iter().enumerate() {
                    moves_to[t.index()] = Some(k as u32 + 1);
                }
                (sites.len() + 1, moves_to, Vec::new())
            }
            (None, None) => (1, vec![None; n], vec![[0.0, 0.0]]),
            (Some(s), None) => {
                let mut points = vec![s];
                let moves_to = tests
                    .iter()
                    .map(|t| {
                        t.at.map(|a| {
                            points.push(a);
                            (points.len() - 1) as u32
                        })
                    })
                    .collect();
                (points.len(), moves_to, points)
            }
        };
        let mut dist = vec![0.0; positions * n];
        if let Some((sites, matrix)) = &distances {
            for (pos, row) in matrix.iter().enumerate() {
                for (k, t) in sites.iter().enumerate() {
                    dist[pos * n + t.index()] = row[k + 1];
                }
            }
        } else if start.is_some() {
            for (pos, from) in points.iter().enumerate() {
                for (i, t) in tests.iter().enumerate() {
                    if let Some(to) = t.at {
                        dist[pos * n + i] = (from[0] - to[0]).hypot(from[1] - to[1]);
                    }
                }
            }
        }
        Instance {
            start,
            distances,
            tests,
            candidates,
            nodes,
            shared: leaves.iter().any(|l| l.len() > 1),
            leaves,
            used,
            positions,
            moves_to,
            dist,
            points,
        }
    }

    /// Back to wire form (flattened as validated; `to_wire` of
    /// `from_wire(w)` is `w` when `w` was already flat).
    pub fn to_wire(&self) -> InstanceJson {
        InstanceJson {
            start: self.start,
            distances: self
                .distances
                .as_ref()
                .map(|(sites, matrix)| DistancesJson {
                    sites: sites
                        .iter()
                        .map(|t| self.tests[t.index()].name.clone())
                        .collect(),
                    matrix: matrix.clone(),
                }),
            tests: TestsJson(
                self.tests
                    .iter()
                    .map(|t| {
                        let w = TestJson {
                            p: t.p,
                            cost: t.cost,
                            at: t.at,
                        };
                        (t.name.clone(), w)
                    })
                    .collect(),
            ),
            candidates: self
                .candidates
                .iter()
                .map(|c| CandidateJson {
                    name: c.name.clone(),
                    feature: self.feature_json(c.root),
                })
                .collect(),
        }
    }

    /// The same instance with its coordinates replaced by the matrix of
    /// the straight lines between them (`distances`, sites in test order):
    /// the same costs, given as a robot that knows its map gives them.
    /// `None` without coordinates (no `start`).
    pub fn as_matrix(&self) -> Option<Instance> {
        let mut w = self.to_wire();
        let start = w.start.take()?;
        let mut sites = Vec::new();
        let mut points = vec![start];
        for (name, t) in &mut w.tests.0 {
            if let Some(at) = t.at.take() {
                sites.push(name.clone());
                points.push(at);
            }
        }
        let matrix = points
            .iter()
            .map(|a| {
                points
                    .iter()
                    .map(|b| (a[0] - b[0]).hypot(a[1] - b[1]))
                    .collect()
            })
            .collect();
        w.distances = Some(DistancesJson { sites, matrix });
        Some(Instance::from_wire(w).expect("the matrix of a valid instance is valid"))
    }

    /// The instance as JSON (the wire form of [`Instance::to_wire`]).
    pub fn to_json(&self) -> String {
        serde_json::to_string(&self.to_wire()).expect("an instance serialises")
    }

    fn feature_json(&self, id: NodeId) -> FeatureJson {
        let node = self.node(id);
        let kids = || {
            node.children
                .iter()
                .map(|&c| self.feature_json(c))
                .collect()
        };
        match node.kind {
            NodeKind::Test(t) => FeatureJson::Test(self.tests[t.index()].name.clone()),
            NodeKind::And => FeatureJson::And(kids()),
            NodeKind::Or => FeatureJson::Or(kids()),
        }
    }

    /// Where the robot starts, when the instance gives coordinates.
    pub fn start(&self) -> Option<Point> {
        self.start
    }
    /// The travel costs the instance gives instead of coordinates: the
    /// tests with a site, in the matrix's order after the start, and the
    /// matrix (see [`DistancesJson`]).
    pub fn distances(&self) -> Option<(&[TestId], &[Vec<f64>])> {
        self.distances
            .as_ref()
            .map(|(sites, matrix)| (&sites[..], &matrix[..]))
    }
    /// Whether performing `test` takes the robot to a site of its own
    /// (`at` with travel, or a row of `distances`).
    pub fn has_site(&self, test: TestId) -> bool {
        self.moves_to[test.index()].is_some()
    }
    /// The tests, in declaration order (index = [`TestId::index`]).
    pub fn tests(&self) -> &[Test] {
        &self.tests
    }
    /// One test.
    pub fn test(&self, id: TestId) -> &Test {
        &self.tests[id.index()]
    }
    /// The test of that name.
    pub fn test_id(&self, name: &str) -> Option<TestId> {
        self.tests
            .iter()
            .position(|t| t.name == name)
            .map(|i| TestId(i as u32))
    }
    /// All test ids, in declaration order.
    pub fn test_ids(&self) -> impl Iterator<Item = TestId> + '_ {
        (0..self.tests.len() as u32).map(TestId)
    }
    /// The candidates, in declaration order.
    pub fn candidates(&self) -> &[Candidate] {
        &self.candidates
    }
    /// The formula arena, in pre-order (a parent before its children).
    pub fn nodes(&self) -> &[Node] {
        &self.nodes
    }
    /// One node.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id.index()]
    }
    /// The root: the disjunction of the candidates.
    pub fn root(&self) -> NodeId {
        NodeId(0)
    }
    /// The first leaf of a test in declaration order (`None` when no
    /// candidate uses it: such a test is never worth performing). A shared
    /// test has more: [`Instance::leaves`].
    pub fn leaf(&self, test: TestId) -> Option<NodeId> {
        self.leaves[test.index()].first().copied()
    }
    /// Every leaf of a test, in declaration order (empty when unused).
    pub fn leaves(&self, test: TestId) -> &[NodeId] {
        &self.leaves[test.index()]
    }
    /// Whether some test appears in more than one leaf. Such an instance
    /// is not read-once: Eq. (2) is no longer exact on it, the solver
    /// memoises on σ (at most 3^N states) and the engine bridge refuses it.
    pub fn has_shared_tests(&self) -> bool {
        self.shared
    }
    /// Whether travel is counted (`start` or `distances` is given).
    pub fn has_travel(&self) -> bool {
        self.start.is_some() || self.distances.is_some()
    }
    /// The number of distinct robot positions the solver tracks: 1 without
    /// travel, else 1 (start) + the number of tests with a site.
    pub fn positions(&self) -> usize {
        self.positions
    }
    /// The point of a position index, when the instance gives coordinates
    /// (`[0, 0]` without travel).
    pub(crate) fn point(&self, pos: usize) -> Option<Point> {
        self.points.get(pos).copied()
    }
    /// `legs[pos * n + i]`: the least travel from position `pos` to test
    /// `i`'s site through any sequence of sites: the given travel on a
    /// plane (the triangle inequality holds); with `distances`, which need
    /// not satisfy it, their shortest-path closure (Floyd–Warshall through
    /// the sites; the robot never goes back to the start), so that a route
    /// through other sites costs no less.
    pub(crate) fn shortest_legs(&self) -> std::borrow::Cow<'_, [f64]> {
        if self.distances.is_none() {
            return std::borrow::Cow::Borrowed(&self.dist);
        }
        let (p, n) = (self.positions, self.tests.len());
        // d[a][b]: position to position.
        let mut d = vec![0.0; p * p];
        for a in 0..p {
            for (i, to) in self.moves_to.iter().enumerate() {
                if let Some(b) = to {
                    d[a * p + *b as usize] = self.dist[a * n + i];
                }
            }
        }
        for k in 1..p {
            for a in 0..p {
                for b in 0..p {
                    let via = d[a * p + k] + d[k * p + b];
                    if via < d[a * p + b] {
                        d[a * p + b] = via;
                    }
                }
            }
        }
        let mut legs = self.dist.clone();
        for a in 0..p {
            for (i, to) in self.moves_to.iter().enumerate() {
                if let Some(b) = to {
                    legs[a * n + i] = d[a * p + *b as usize];
                }
            }
        }
        std::borrow::Cow::Owned(legs)
    }
    /// The mask of every test.
    pub(crate) fn full(&self) -> u64 {
        full_mask(self.tests.len())
    }
}

/// Validates `distances`: no coordinates beside it, its sites declared
/// tests named once, the matrix square over the start and the sites,
/// every entry a cost, 0 on the diagonal.
fn check_distances(
    d: DistancesJson,
    start: bool,
    tests: &[Test],
    index: &HashMap<String, usize>,
) -> Result<(Vec<TestId>, Vec<Vec<f64>>), InstanceError> {
    let bad = |field: String, msg: String| Err(InstanceError::at(K::InvalidDistances, field, msg));
    if start {
        return bad(
            "start".into(),
            "`distances` replaces coordinates: give `start` and `at`, or `distances`, not both"
                .into(),
        );
    }
    if let Some(t) = tests.iter().find(|t| t.at.is_some()) {
        return bad(
            test_field(&t.name, "at"),
            "`distances` replaces coordinates: a test's site is a row of `distances.sites`, not an `at`".into(),
        );
    }
    let mut sites = Vec::with_capacity(d.sites.len());
    for (k, name) in d.sites.iter().enumerate() {
        let Some(&i) = index.get(name) else {
            return Err(InstanceError::at(
                K::UnknownTest,
                format!("distances.sites[{k}]"),
                format!("test `{name}`, which `tests` does not declare"),
            ));
        };
        if sites.contains(&TestId(i as u32)) {
            return bad(
                format!("distances.sites[{k}]"),
                format!("test `{name}` is named twice: a test has one site"),
            );
        }
        sites.push(TestId(i as u32));
    }
    let size = sites.len() + 1;
    if d.matrix.len() != size {
        return bad(
            "distances.matrix".into(),
            format!(
                "{} rows; a matrix over the start and {} sites has {size} (row and column 0 are the start)",
                d.matrix.len(),
                sites.len()
            ),
        );
    }
    for (a, row) in d.matrix.iter().enumerate() {
        if row.len() != size {
            return bad(
                format!("distances.matrix[{a}]"),
                format!(
                    "{} entries; the matrix is square, {size} × {size}",
                    row.len()
                ),
            );
        }
        for (b, &c) in row.iter().enumerate() {
            let field = format!("distances.matrix[{a}][{b}]");
            check_cost(c, &field)?;
            if a == b && c != 0.0 {
                return bad(field, format!("{c}: a site is 0 from itself"));
            }
        }
    }
    Ok((sites, d.matrix))
}

pub(crate) fn full_mask(n: usize) -> u64 {
    if n == 64 { u64::MAX } else { (1u64 << n) - 1 }
}

fn normalise(
    f: &FeatureJson,
    candidate: &str,
    index: &HashMap<String, usize>,
    depth: usize,
) -> Result<Norm, InstanceError> {
    let (children, is_and) = match f {
        FeatureJson::Test(name) => {
            let &i = index.get(name).ok_or_else(|| {
                InstanceError::new(
                    K::UnknownTest,
                    format!(
                        "candidate `{candidate}` uses test `{name}`, which `tests` does not declare"
                    ),
                )
            })?;
            return Ok(Norm::Leaf(i));
        }
        FeatureJson::And(c) => (c, true),
        FeatureJson::Or(c) => (c, false),
    };
    check_depth(depth + 1, candidate)?;
    if children.is_empty() {
        let which = if is_and { "and" } else { "or" };
        return Err(InstanceError::new(
            K::EmptyJunction,
            format!("candidate `{candidate}` has an empty `{which}`"),
        ));
    }
    let mut flat = Vec::with_capacity(children.len());
    for c in children {
        match normalise(c, candidate, index, depth + 1)? {
            Norm::And(g) if is_and => flat.extend(g),
            Norm::Or(g) if !is_and => flat.extend(g),
            other => flat.push(other),
        }
    }
    Ok(if flat.len() == 1 {
        flat.pop().expect("one child")
    } else if is_and {
        Norm::And(flat)
    } else {
        Norm::Or(flat)
    })
}

fn push(nodes: &mut Vec<Node>, leaves: &mut [Vec<NodeId>], norm: &Norm, parent: NodeId) -> NodeId {
    let id = NodeId(nodes.len() as u32);
    let (kind, kids) = match norm {
        Norm::Leaf(i) => (NodeKind::Test(TestId(*i as u32)), &[][..]),
        Norm::And(k) => (NodeKind::And, &k[..]),
        Norm::Or(k) => (NodeKind::Or, &k[..]),
    };
    nodes.push(Node {
        kind,
        parent: Some(parent),
        children: vec![],
        mask: 0,
    });
    let mut mask = 0;
    if let Norm::Leaf(i) = norm {
        leaves[*i].push(id);
        mask = 1u64 << i;
    }
    for k in kids {
        let c = push(nodes, leaves, k, id);
        mask |= nodes[c.index()].mask;
        nodes[id.index()].children.push(c);
    }
    nodes[id.index()].mask = mask;
    id
}
