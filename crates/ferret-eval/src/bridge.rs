//! The instance↔engine bridge: engine strategies evaluated exactly on
//! abstract instances, and engine states read back as instances.
//!
//! **Instance → engine** ([`Bridge`], [`engine_cost`]). An [`Instance`]
//! becomes a generated domain and a set of percepts, so that any
//! [`ferret_core::Strategy`] is evaluated *exactly* on it by the recursion
//! of [`crate::evaluate`] (memoised on the canonical state, no sampling):
//! at each canonical state σ a fresh engine is built (`TieBreak::First`,
//! no trace), fed percepts that represent the instance and σ, asked
//! `next_decision()`, and the chosen leaf is mapped back to its test.
//!
//! The encoding, for tests `t0, t1, ...` (declaration order) and
//! candidates `c0, c1, ...`:
//!
//! - every used test `i` is a boolean simple feature `t{i}` with
//!   `prior t{i} : p_i`, checked by a template `do-t{i}` whose single robot
//!   action `act-t{i}` has `cost act-t{i} = cost_i`. So the engine's
//!   `FeatureView::cost()` of that leaf is exactly the test's cost.
//! - with travel (`start` given), a test with `at` takes a second
//!   `object` parameter, bound in the query to a *site* object `s{i}` of
//!   class `site` perceived at `at`; candidates are perceived without a
//!   position, so the engine's `fact_site` (the first argument with a known
//!   position) is the site: `FeatureView::site()` is the test's `at`. The
//!   robot is perceived at σ's position (`Percept::Robot`). Without travel
//!   there are no sites and no robot position: no strategy sees travel.
//! - with `distances` instead of coordinates, a test with a site takes the
//!   same site object, perceived without a position, and the engine is told
//!   the matrix's row of σ's position as path costs to the sites
//!   (`Percept::PathCosts`), so its travel is the instance's. The engine
//!   keys path costs by the robot position they were measured at, so the
//!   robot is perceived at a stand-in point for each position, `(k, 0)`
//!   for position `k` (0 the start): a name, never a place, since every
//!   site has a path cost and nothing else is placed. The matrix's legs
//!   between sites are told as well (`Percept::PlaceCosts`), for the
//!   exact tail of `lookahead`, which plans past the next check.
//! - candidate `j` is a complex feature `k{j}(?x)` whose body is the
//!   candidate's (flattened) tree over the `t{i}(?x[, s{i}])` atoms, and the
//!   query is `find(cand(?x)):(or <k0(?x)>, <k1(?x)>, ...)` (just
//!   `<k0(?x)>` with one candidate; a candidate that is a single test is
//!   its atom, so that every leaf keeps its `t{i}` label). Site objects are of class `site`, so
//!   only the `cand` objects `c{j}` become candidates.
//! - object `c{j}` is told `t{i}(c{j}) = false` for every test `i` outside
//!   candidate `j`'s tree. A read-once monotone tree whose leaves are all 0
//!   is 0, so every `k{l}(c{j})`, `l ≠ j`, is decided 0 and closed: object
//!   `c{j}`'s tree reduces to exactly candidate `j`'s feature (its open
//!   leaves are exactly candidate `j`'s relevant tests), and its P(c) is
//!   that of candidate `j` (`1 − (1 − P_j)·1·…·1`, equal to P_j up to one
//!   rounding, which the engine's 1e-12 tie tolerance absorbs).
//! - σ's known values are told as `Observation`s of the owner's facts (the
//!   canonical σ, which fills decided subtrees with their forced values).
//!
//! Why this encoding: one engine query and one object per candidate is how
//! the engine sees a real search (candidates are objects, tests are facts of
//! them), and it needs nothing from the engine but its public percepts. The
//! price is N × (number of candidates) facts per engine, which is small
//! for the instances the exact recursion can handle anyway.
//!
//! **Engine → instance** ([`Residual`]). The reverse direction, for
//! strategies that plan on an abstract instance (`planner`, `rollout`): the
//! core's residual [`Formula`] of the candidates, with probability, cost and
//! site of every leaf, as an [`Instance`] whose `start` is the robot. Such
//! strategies are core [`LeafChoice`]s, used as engine strategies through
//! core's [`Steer`].

use std::fmt::Write as _;
use std::sync::Arc;

use ferret_core::strategy::{
    Formula, FormulaKind, LeafChoice, LeafHandle, LeafPick, NodeId as FormulaNodeId, Ratio, Steer,
    Ties,
};
use ferret_core::{
    CheckMode, Decision, Engine, EngineConfig, ObjectPercept, Observation, Observed, PathCosts,
    Percept, Place, PlaceCosts, Strategy, TieBreak, Vec2,
};
use ferret_lang::Domain;
use ferret_lang::model::{Junction, Query};

use crate::dp::SolveOptions;
use crate::error::{SolveError, SolveErrorKind};
use crate::eval::{Evaluation, Stopping, evaluate_stopping, evaluate_with};
use crate::instance::{Instance, NodeId, NodeKind, TestId};
use crate::state::{State, TestValue};
use crate::wire::{CandidateJson, DistancesJson, FeatureJson, InstanceJson, TestJson, TestsJson};

/// A factory of fresh strategies: the bridge builds one engine, and so one
/// strategy, per state.
pub type StrategyFactory<'a> = &'a dyn Fn() -> Box<dyn Strategy>;

/// An instance encoded for the engine: the generated domain (parsed once)
/// and query, and how tests map to engine facts.
pub struct Bridge<'a> {
    inst: &'a Instance,
    domain: Arc<Domain>,
    query: Query,
    text: String,
    /// The candidate that uses each test (`None`: unused).
    owner: Vec<Option<usize>>,
    /// Whether test `i` has a site object (travel and `at`).
    sited: Vec<bool>,
}

fn bridge_error(msg: impl Into<String>) -> SolveError {
    SolveError::new(SolveErrorKind::InvalidChoice, msg)
}

/// A number in the domain language (decimal, no exponent, no sign).
fn num(x: f64) -> String {
    // Rust's `Display` for f64 never uses an exponent and round-trips.
    format!("{x}")
}

impl<'a> Bridge<'a> {
    /// Encodes `inst` (see the module docs).
    ///
    /// Refuses an instance with shared tests ([`SolveErrorKind::Unsupported`]):
    /// the encoding gives each test one owner candidate.
    pub fn new(inst: &'a Instance) -> Result<Bridge<'a>, SolveError> {
        if inst.has_shared_tests() {
            return Err(SolveError::new(
                SolveErrorKind::Unsupported,
                "the engine bridge encodes each test as a feature of one candidate; this instance has shared tests (a test in several leaves), so the engine strategies are not run on it",
            ));
        }
        let n = inst.tests().len();
        let mut owner = vec![None; n];
        for (j, c) in inst.candidates().iter().enumerate() {
            let mask = inst.node(c.root()).tests_mask();
            for (i, o) in owner.iter_mut().enumerate() {
                if mask & (1u64 << i) != 0 {
                    *o = Some(j);
                }
            }
        }
        let sited: Vec<bool> = inst.test_ids().map(|t| inst.has_site(t)).collect();
        let mut text = String::from("domain bridge;\n");
        for (i, t) in inst.tests().iter().enumerate() {
            if owner[i].is_none() {
                continue;
            }
            let (params, args, pvars) = if sited[i] {
                ("?x : object, ?s : object", "?x, ?s", "?x, ?s")
            } else {
                ("?x : object", "?x", "?x")
            };
            let _ = writeln!(
                text,
                "do-t{i}({params}){{ robot-actions: (act-t{i}({args})) }}\n\
                 cost act-t{i} = {};\n\
                 feature t{i}({params}) by do-t{i}({args});\n\
                 prior t{i}({pvars}) : {};",
                num(t.cost()),
                num(t.p())
            );
        }
        let mut ks = Vec::with_capacity(inst.candidates().len());
        for (j, c) in inst.candidates().iter().enumerate() {
            let mut body = String::new();
            write_expr(inst, c.root(), &sited, &mut body);
            if matches!(inst.node(c.root()).kind(), NodeKind::Test(_)) {
                // A single test: the atom itself (a complex feature would
                // rename the leaf).
                ks.push(body);
            } else {
                let _ = writeln!(text, "feature k{j}(?x : object) := {body};");
                ks.push(format!("<k{j}(?x)>"));
            }
        }
        let body = if ks.len() == 1 {
            ks[0].clone()
        } else {
            format!("(or {})", ks.join(", "))
        };
        let _ = writeln!(text, "query q = find(cand(?x)):{body}.");
        let domain = Domain::parse(&text).map_err(|d| {
            bridge_error(format!(
                "the generated domain does not check ({} diagnostics, first: {:?})\n{text}",
                d.len(),
                d.first()
            ))
        })?;
        let query = domain
            .query("q")
            .ok_or_else(|| bridge_error("the generated domain lost its query"))?
            .clone();
        Ok(Bridge {
            inst,
            domain: Arc::new(domain),
            query,
            text,
            owner,
            sited,
        })
    }

    /// The generated domain text.
    pub fn domain_text(&self) -> &str {
        &self.text
    }

    /// The generated domain.
    pub fn domain(&self) -> &Arc<Domain> {
        &self.domain
    }

    /// The instance.
    pub fn instance(&self) -> &'a Instance {
        self.inst
    }

    /// The percepts that represent the instance at `state`: the robot (with
    /// travel), the sites, the path costs to them (with `distances`), the
    /// candidates, and what σ and the encoding fix.
    pub fn percepts(&self, state: &State<'_>) -> Vec<Percept> {
        let inst = self.inst;
        let mut out = Vec::new();
        // With `distances`, a stand-in point per position (module docs).
        let stand_in = Vec2::new(state.position_index() as f32, 0.0);
        if let Some(p) = state.point() {
            out.push(Percept::Robot { at: vec2(p) });
        } else if inst.distances().is_some() {
            out.push(Percept::Robot { at: stand_in });
        }
        let mut paths = PathCosts::new(stand_in);
        for (i, t) in inst.tests().iter().enumerate() {
            if !self.sited[i] {
                continue;
            }
            let mut site = ObjectPercept::new(format!("s{i}"), "site");
            match t.at() {
                Some(at) => site = site.at(vec2(at)),
                None => paths = paths.object(format!("s{i}"), state.travel(TestId(i as u32))),
            }
            out.push(site.into());
        }
        if !paths.to.is_empty() {
            out.push(paths.into());
        }
        // With `distances`, the legs between the sites too, so that a
        // strategy that plans past the next check counts the matrix there.
        if let Some((sites, matrix)) = inst.distances() {
            let mut legs = PlaceCosts::new();
            for (a, ta) in sites.iter().enumerate() {
                for (b, tb) in sites.iter().enumerate() {
                    if a != b {
                        legs = legs.leg(
                            Place::Object(format!("s{}", ta.index())),
                            Place::Object(format!("s{}", tb.index())),
                            matrix[a + 1][b + 1],
                        );
                    }
                }
            }
            if !legs.legs.is_empty() {
                out.push(legs.into());
            }
        }
        for j in 0..inst.candidates().len() {
            out.push(ObjectPercept::new(format!("c{j}"), "cand").into());
        }
        for j in 0..inst.candidates().len() {
            let object = format!("c{j}");
            for (i, owner) in self.owner.iter().enumerate() {
                let Some(owner) = *owner else { continue };
                let value = if owner != j {
                    Some(false)
                } else {
                    match state.value(TestId(i as u32)) {
                        TestValue::Unknown => None,
                        TestValue::True => Some(true),
                        TestValue::False => Some(false),
                    }
                };
                if let Some(v) = value {
                    let site = format!("s{i}");
                    let args: Vec<&str> = if self.sited[i] {
                        vec![&object, &site]
                    } else {
                        vec![&object]
                    };
                    let feature = format!("t{i}");
                    out.push(Observation::new(&feature, &args, Observed::bool(v)).into());
                }
            }
        }
        out
    }

    /// A fresh engine at `state` with `strategy` (`TieBreak::First`, perfect
    /// checks, no trace).
    pub fn engine(
        &self,
        state: &State<'_>,
        strategy: Box<dyn Strategy>,
    ) -> Result<Engine, SolveError> {
        let config = EngineConfig {
            tie_break: TieBreak::First,
            record_trace: false,
            // The instance's tests are perfect: the paper-faithful engine.
            check_mode: CheckMode::Perfect,
            ..EngineConfig::default()
        };
        let mut engine = Engine::builder(Arc::clone(&self.domain), self.query.clone())
            .config(config)
            .boxed_strategy(strategy)
            .try_build()
            .map_err(|e| bridge_error(format!("the engine refused the bridge's query: {e}")))?;
        engine
            .perceive(self.percepts(state))
            .map_err(|e| bridge_error(format!("the engine refused the bridge's percepts: {e}")))?;
        Ok(engine)
    }

    /// The test the strategy checks at `state` (not terminal).
    pub fn decide(
        &self,
        state: &State<'_>,
        strategy: Box<dyn Strategy>,
    ) -> Result<TestId, SolveError> {
        self.decide_or_stop(state, strategy)?.ok_or_else(|| {
            bridge_error("the engine ended the search in a state where it is not over")
        })
    }

    /// Like [`Bridge::decide`], but a strategy that accepts an unverified
    /// candidate or gives up (`utility`) answers `None`.
    pub fn decide_or_stop(
        &self,
        state: &State<'_>,
        strategy: Box<dyn Strategy>,
    ) -> Result<Option<TestId>, SolveError> {
        let mut engine = self.engine(state, strategy)?;
        match engine.next_decision() {
            Decision::Check(check) => {
                let i: usize = check
                    .simple_feature
                    .strip_prefix('t')
                    .and_then(|s| s.parse().ok())
                    .filter(|&i| i < self.owner.len())
                    .ok_or_else(|| {
                        bridge_error(format!("the engine checked `{}`", check.simple_feature))
                    })?;
                let want = self.owner[i].map(|j| format!("c{j}"));
                if want.as_deref() != Some(check.candidate.as_str()) {
                    return Err(bridge_error(format!(
                        "the engine checked t{i} of {}, which is not its owner",
                        check.candidate
                    )));
                }
                Ok(Some(TestId(i as u32)))
            }
            Decision::Accepted(_) => Ok(None),
            Decision::Failed(f) if f.kind == ferret_core::FailedKind::GaveUp => Ok(None),
            other => Err(bridge_error(format!(
                "the engine answered {other:?} in a state where the search is not over"
            ))),
        }
    }
}

fn vec2(p: [f64; 2]) -> Vec2 {
    Vec2::new(p[0] as f32, p[1] as f32)
}

fn write_expr(inst: &Instance, id: NodeId, sited: &[bool], out: &mut String) {
    let node = inst.node(id);
    match node.kind() {
        NodeKind::Test(t) => {
            let i = t.index();
            if sited[i] {
                let _ = write!(out, "<t{i}(?x, s{i})>");
            } else {
                let _ = write!(out, "<t{i}(?x)>");
            }
        }
        NodeKind::And | NodeKind::Or => {
            out.push_str(if node.kind() == NodeKind::And {
                "(and "
            } else {
                "(or "
            });
            for (k, &c) in node.children().iter().enumerate() {
                if k > 0 {
                    out.push_str(", ");
                }
                write_expr(inst, c, sited, out);
            }
            out.push(')');
        }
    }
}

/// The exact expected cost of the engine driven by the strategies `make`
/// builds, on `inst` (default limits).
pub fn engine_cost(inst: &Instance, make: StrategyFactory<'_>) -> Result<f64, SolveError> {
    engine_cost_with(inst, SolveOptions::default(), make).map(|e| e.cost)
}

/// [`engine_cost`] within limits, also counting the states (engines built).
pub fn engine_cost_with(
    inst: &Instance,
    opts: SolveOptions,
    make: StrategyFactory<'_>,
) -> Result<Evaluation, SolveError> {
    let bridge = Bridge::new(inst)?;
    let mut failure: Option<SolveError> = None;
    let result = evaluate_with(inst, opts, &mut |s| {
        if failure.is_some() {
            return s.relevant().next().expect("not terminal");
        }
        match bridge.decide(s, make()) {
            Ok(t) => t,
            Err(e) => {
                failure = Some(e);
                s.relevant().next().expect("not terminal")
            }
        }
    });
    match failure {
        Some(e) => Err(e),
        None => result,
    }
}

/// The exact outcome of an engine strategy that may end the search itself
/// (`utility`: accept or give up): the expected cost of its tests and the
/// probability that it stops before the formula is decided.
pub fn engine_stopping(inst: &Instance, make: StrategyFactory<'_>) -> Result<Stopping, SolveError> {
    let bridge = Bridge::new(inst)?;
    let mut failure: Option<SolveError> = None;
    let result = evaluate_stopping(inst, &mut |s| {
        if failure.is_some() {
            return None;
        }
        match bridge.decide_or_stop(s, make()) {
            Ok(t) => t,
            Err(e) => {
                failure = Some(e);
                None
            }
        }
    });
    match failure {
        Some(e) => Err(e),
        None => result,
    }
}

/// The residual formula of an engine state, read from a core [`Formula`],
/// as an [`Instance`]: candidate `k` is the formula's candidate `k`; each
/// leaf a test (in the formula's leaf order) with its probability, declared
/// cost and site; `start` is the robot when it is known and some leaf has a
/// site.
#[derive(Clone, Debug)]
pub struct Residual {
    instance: Instance,
    leaves: Vec<ResidualLeaf>,
}

/// Where a test of a [`Residual`] is in the engine.
#[derive(Clone, Debug, PartialEq)]
pub struct ResidualLeaf {
    /// The candidate's position in [`Formula::candidates`].
    pub candidate: usize,
    /// The object's id.
    pub object: String,
    /// The leaf's label (unique within its candidate, suffixed `#k` on repeats).
    pub label: String,
    /// The engine leaf it stands for.
    pub handle: LeafHandle,
}

impl Residual {
    /// Reads the residual formula `formula`; `None` when it has more tests
    /// than an [`Instance`] holds.
    ///
    /// When the engine counts a path cost the world gave for some leaf
    /// (its [`ferret_core::strategy::Leaf::travel`] is not the straight
    /// line from the robot to its site), the instance gives `distances`
    /// instead of coordinates: from the start, each leaf's travel as the
    /// engine counts it; between two sites, the straight line when both
    /// have a position, else 0. The engine knows costs from where the
    /// robot stands only, so the legs after the first are its fallback.
    pub fn from_formula(formula: &Formula<'_>) -> Option<Residual> {
        let robot = formula.robot();
        let mut tests: Vec<(String, TestJson)> = Vec::new();
        let mut leaves: Vec<ResidualLeaf> = Vec::new();
        let mut names: Vec<Option<usize>> = vec![None; formula.nodes().len()];
        let mut any_site = false;
        // (travel from the robot, site) of each test, for `distances`.
        let mut legs: Vec<(f64, Option<Vec2>)> = Vec::new();
        let straight = |site: Option<Vec2>| match (robot, site) {
            (Some(r), Some(s)) => f64::from(r.distance(s)),
            _ => 0.0,
        };
        let mut given = false;
        for (id, l) in formula.leaves() {
            let k = formula.node(id).candidate;
            let object = formula.candidates()[k].object;
            let mut label = l.label.to_owned();
            let mut n = 1;
            while leaves.iter().any(|r| r.candidate == k && r.label == label) {
                n += 1;
                label = format!("{}#{n}", l.label);
            }
            let at = l.site.map(|s| [s.x as f64, s.y as f64]);
            any_site |= at.is_some() && robot.is_some();
            given |= l.travel != straight(l.site);
            legs.push((l.travel, l.site));
            names[id.0 as usize] = Some(tests.len());
            tests.push((
                format!("{k}:{object}:{label}"),
                TestJson {
                    p: l.p.clamp(0.0, 1.0),
                    cost: l.cost.max(0.0),
                    at,
                },
            ));
            leaves.push(ResidualLeaf {
                candidate: k,
                object: object.to_owned(),
                label,
                handle: l.handle,
            });
        }
        let features = formula
            .candidates()
            .iter()
            .enumerate()
            .map(|(k, c)| CandidateJson {
                name: format!("{k}:{}", c.object),
                feature: read(formula, c.root, &names, &tests),
            })
            .collect();
        let mut start = robot.filter(|_| any_site).map(|r| [r.x as f64, r.y as f64]);
        let mut distances = None;
        if given {
            distances = Some(residual_distances(&tests, &legs));
            start = None;
        }
        if start.is_none() {
            for (_, t) in &mut tests {
                t.at = None;
            }
        }
        let wire = InstanceJson {
            start,
            distances,
            tests: TestsJson(tests),
            candidates: features,
        };
        // Why fallible: an instance holds at most `MAX_TESTS` tests; a
        // larger residual is for the caller's fallback, not a panic.
        let instance = Instance::from_wire(wire).ok()?;
        Some(Residual { instance, leaves })
    }

    /// The instance.
    pub fn instance(&self) -> &Instance {
        &self.instance
    }

    /// Where a test is in the engine.
    pub fn leaf(&self, t: TestId) -> &ResidualLeaf {
        &self.leaves[t.index()]
    }

    /// Every test's place, by test index.
    pub fn leaves(&self) -> &[ResidualLeaf] {
        &self.leaves
    }
}

/// The `distances` of a residual whose travel came from path costs: a site
/// for every test with travel or a position; from the start, the travel;
/// between sites, the straight line when both are placed, else 0 (costs
/// capped at [`crate::MAX_COST`], as an instance holds them).
fn residual_distances(tests: &[(String, TestJson)], legs: &[(f64, Option<Vec2>)]) -> DistancesJson {
    let sited: Vec<usize> = (0..legs.len())
        .filter(|&i| legs[i].0 > 0.0 || legs[i].1.is_some())
        .collect();
    let cap = |c: f64| c.clamp(0.0, crate::MAX_COST);
    let between = |a: Option<Vec2>, b: Option<Vec2>| match (a, b) {
        (Some(a), Some(b)) => cap(f64::from(a.distance(b))),
        _ => 0.0,
    };
    let mut matrix = vec![
        std::iter::once(0.0)
            .chain(sited.iter().map(|&i| cap(legs[i].0)))
            .collect::<Vec<f64>>(),
    ];
    for &a in &sited {
        let mut row = vec![0.0];
        row.extend(sited.iter().map(|&b| {
            if a == b {
                0.0
            } else {
                between(legs[a].1, legs[b].1)
            }
        }));
        matrix.push(row);
    }
    DistancesJson {
        sites: sited.iter().map(|&i| tests[i].0.clone()).collect(),
        matrix,
    }
}

/// The wire form of formula node `id`; `names` maps leaf nodes to tests.
fn read(
    formula: &Formula<'_>,
    id: FormulaNodeId,
    names: &[Option<usize>],
    tests: &[(String, TestJson)],
) -> FeatureJson {
    match &formula.node(id).kind {
        FormulaKind::Leaf(_) => {
            let i = names[id.0 as usize].expect("every leaf is a test");
            FeatureJson::Test(tests[i].0.clone())
        }
        FormulaKind::Junction(j, children) => {
            let kids = children
                .iter()
                .map(|&c| read(formula, c, names, tests))
                .collect();
            match j {
                Junction::And => FeatureJson::And(kids),
                Junction::Or => FeatureJson::Or(kids),
            }
        }
    }
}

/// A policy on abstract states applied, as a [`LeafChoice`], to the
/// residual formula of the engine's candidates (costs from the robot's
/// position): e.g. [`crate::policy::ratio`] as the engine strategy `ratio`.
/// A residual too large for an [`Instance`] is decided by core's [`Ratio`].
#[derive(Clone, Copy)]
pub struct ResidualPolicy {
    name: &'static str,
    policy: fn(&State<'_>) -> TestId,
}

impl ResidualPolicy {
    /// `policy` under `name`.
    pub fn new(name: &'static str, policy: fn(&State<'_>) -> TestId) -> ResidualPolicy {
        ResidualPolicy { name, policy }
    }

    /// As an engine strategy ([`Steer`]).
    pub fn boxed(self) -> Box<dyn Strategy> {
        Box::new(Steer::new(self))
    }
}

impl LeafChoice for ResidualPolicy {
    fn name(&self) -> &str {
        self.name
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let Some(residual) = Residual::from_formula(formula) else {
            return Ratio.choose_leaf(formula, ties);
        };
        let t = (self.policy)(&State::initial(residual.instance()));
        LeafPick::new(residual.leaf(t).handle)
    }
}
