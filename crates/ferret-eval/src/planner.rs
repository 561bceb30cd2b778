//! The `planner` strategy: the conditional-planning competitor of the paper.
//!
//! At a decision it reads the residual formula of the candidates known at
//! that moment (core's [`Formula`] read as a [`Residual`]: leaves with
//! probability, declared cost and site, the robot as `start`), solves it
//! exactly with [`Optimum`] and keeps the optimal conditional plan (the
//! optimal test at every state the plan can reach). Later decisions follow
//! the plan as long as the state is one of the plan's: same leaves
//! (probability, cost, site unchanged), no new candidate, the robot at a
//! place the plan knows. Otherwise it replans from scratch, as a
//! conditional planner must when a new object is perceived.
//!
//! **Budget.** Planning is refused when the residual formula has more than
//! [`PlannerConfig::max_tests`] tests or does not fit
//! [`PlannerConfig::solve`]'s memory ("too large"), and a plan that took
//! longer than [`PlannerConfig::budget`] is discarded ("budget hit"; the
//! exact programme cannot be interrupted, so the check is made when it
//! returns). In both cases the decision falls back to `ratio` (the
//! depth-first algorithm on the residual formula), and so do the following
//! ones until a new candidate appears. Planning time only affects the
//! statistics, unless the budget is hit.
//!
//! **Statistics** are shared by every clone of a [`Planner`] and read
//! through [`PlannerHandle`] after an episode. Clones also share the plan,
//! so a fresh engine per state (the [`crate::bridge`]) replans only when the
//! candidate set changes, like one engine over an episode.
//!
//! ```
//! use ferret_eval::planner::{Planner, PlannerConfig};
//! use ferret_eval::{Instance, Optimum, bridge::engine_cost};
//!
//! let inst = Instance::from_json(r#"{
//!     "tests": {"x0": {"p": 0.9, "cost": 1}, "x1": {"p": 0.5, "cost": 2}, "x2": {"p": 0.2, "cost": 3}},
//!     "candidates": [{"name": "K", "feature": {"and": [{"test": "x0"}, {"test": "x1"}, {"test": "x2"}]}}]
//! }"#)?;
//! let planner = Planner::new(PlannerConfig::default());
//! let cost = engine_cost(&inst, &|| planner.boxed())?;
//! assert!((cost - Optimum::solve(&inst)?.cost()).abs() < 1e-9);
//! assert_eq!(planner.handle().stats().replans, 1);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use std::collections::{BTreeSet, HashMap};
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use ferret_core::Strategy;
use ferret_core::strategy::{Formula, LeafChoice, LeafPick, Ratio, Steer, Ties};

use crate::bridge::Residual;
use crate::dp::{Optimum, SolveOptions};
use crate::error::SolveError;
use crate::instance::{Instance, TestId};
use crate::policy;
use crate::state::State;
use crate::wire::Point;

/// Limits of the planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerConfig {
    /// The longest a plan may take; a slower plan is discarded (budget hit).
    pub budget: Duration,
    /// The most tests (open leaves) the planner attempts.
    pub max_tests: usize,
    /// The memory limits of the exact programme.
    pub solve: SolveOptions,
}

impl Default for PlannerConfig {
    /// 10 s, 20 tests, the programme's default memory (1 GiB).
    fn default() -> PlannerConfig {
        PlannerConfig {
            budget: Duration::from_secs(10),
            max_tests: 20,
            solve: SolveOptions::default(),
        }
    }
}

/// What the planner did, over every decision of every clone.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PlannerStats {
    /// Decisions made.
    pub decisions: u64,
    /// Plans computed from scratch (successful or not).
    pub replans: u64,
    /// Total time spent planning.
    pub planning_time: Duration,
    /// The longest single plan.
    pub max_planning_time: Duration,
    /// Plans discarded because they took longer than the budget.
    pub budget_hits: u64,
    /// Plans not attempted or refused: too many tests or beyond memory.
    pub too_large: u64,
    /// Decisions made by the fallback (`ratio`) instead of a plan.
    pub fallback_decisions: u64,
    /// States in the plans computed (sum over plans).
    pub plan_states: u64,
}

impl PlannerStats {
    /// The fallback strategy's name.
    pub const FALLBACK: &'static str = "ratio";
}

/// A computed plan: the planned instance and its optimal test at every
/// state the plan can reach.
struct Plan {
    instance: Instance,
    /// Test index in `instance` of each leaf key (object, label).
    index: HashMap<(String, String), usize>,
    /// The optimal test at each reachable canonical state.
    policy: HashMap<(u64, u32), TestId>,
    /// The candidates planned for.
    objects: BTreeSet<String>,
}

#[derive(Default)]
struct Shared {
    stats: PlannerStats,
    plan: Option<Plan>,
    /// The candidates a plan failed for: fall back until a new one appears.
    failed: Option<BTreeSet<String>>,
}

/// The statistics of a [`Planner`] and its clones.
#[derive(Clone)]
pub struct PlannerHandle(Arc<Mutex<Shared>>);

impl PlannerHandle {
    /// A copy of the statistics so far.
    pub fn stats(&self) -> PlannerStats {
        lock(&self.0).stats.clone()
    }

    /// Forgets the statistics and the plan (for a new episode).
    pub fn reset(&self) {
        *lock(&self.0) = Shared::default();
    }
}

fn lock(m: &Mutex<Shared>) -> MutexGuard<'_, Shared> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// The conditional planner, as a core [`LeafChoice`]; [`Planner::boxed`]
/// is the engine strategy (`Steer::new(planner)`). Clones share the plan
/// and the statistics.
#[derive(Clone)]
pub struct Planner {
    config: PlannerConfig,
    shared: Arc<Mutex<Shared>>,
}

impl Planner {
    /// A planner with these limits and fresh statistics.
    pub fn new(config: PlannerConfig) -> Planner {
        Planner {
            config,
            shared: Arc::default(),
        }
    }

    /// Its limits.
    pub fn config(&self) -> &PlannerConfig {
        &self.config
    }

    /// The handle to its (shared) statistics.
    pub fn handle(&self) -> PlannerHandle {
        PlannerHandle(Arc::clone(&self.shared))
    }

    /// A clone as an engine strategy (named `planner`).
    pub fn boxed(&self) -> Box<dyn Strategy> {
        Box::new(Steer::new(self.clone()))
    }

    fn decide(&self, residual: &Residual, robot: Option<Point>) -> TestId {
        let mut shared = lock(&self.shared);
        shared.stats.decisions += 1;
        let objects: BTreeSet<String> =
            residual.leaves().iter().map(|l| l.object.clone()).collect();
        // A plan on path costs knew the legs from where the robot stood
        // then only: it is made again from where the robot stands now.
        if let Some(t) = shared
            .plan
            .as_ref()
            .filter(|plan| plan.instance.distances().is_none())
            .and_then(|plan| follow(plan, residual, robot, &objects))
        {
            return t;
        }
        let failed = shared.failed.as_ref().is_some_and(|f| objects.is_subset(f));
        if !failed {
            shared.plan = None;
            shared.failed = None;
            match self.plan(residual, &mut shared.stats) {
                Some(plan) => {
                    let t = follow(&plan, residual, robot, &objects);
                    shared.plan = Some(plan);
                    if let Some(t) = t {
                        return t;
                    }
                }
                None => shared.failed = Some(objects),
            }
        }
        shared.stats.fallback_decisions += 1;
        policy::ratio(&State::initial(residual.instance()))
    }

    /// Plans on `residual`, or `None` (too large, over budget: recorded).
    fn plan(&self, residual: &Residual, stats: &mut PlannerStats) -> Option<Plan> {
        stats.replans += 1;
        let inst = residual.instance();
        if inst.tests().len() > self.config.max_tests {
            stats.too_large += 1;
            return None;
        }
        let started = Instant::now();
        let policy = match optimal_policy(inst, self.config.solve) {
            Ok(p) => p,
            Err(_) => {
                stats.too_large += 1;
                return None;
            }
        };
        let took = started.elapsed();
        stats.planning_time += took;
        stats.max_planning_time = stats.max_planning_time.max(took);
        if took > self.config.budget {
            stats.budget_hits += 1;
            return None;
        }
        stats.plan_states += policy.len() as u64;
        let index = residual
            .leaves()
            .iter()
            .enumerate()
            .map(|(i, l)| ((l.object.clone(), l.label.clone()), i))
            .collect();
        Some(Plan {
            instance: inst.clone(),
            index,
            policy,
            objects: residual.leaves().iter().map(|l| l.object.clone()).collect(),
        })
    }
}

/// The optimal test at every state reachable under the optimal policy
/// (ties: first declared), from the initial state of `inst`.
pub fn optimal_policy(
    inst: &Instance,
    opts: SolveOptions,
) -> Result<HashMap<(u64, u32), TestId>, SolveError> {
    let mut opt = Optimum::solve_with(inst, opts)?;
    let mut policy = HashMap::new();
    let mut stack = vec![State::initial(inst)];
    while let Some(s) = stack.pop() {
        if s.is_terminal() || policy.contains_key(&s.key()) {
            continue;
        }
        let Some(f) = opt.best_test(&s)? else {
            continue;
        };
        policy.insert(s.key(), f);
        let p = inst.test(f).p();
        if p < 1.0 {
            stack.push(s.after(f, false));
        }
        if p > 0.0 {
            stack.push(s.after(f, true));
        }
    }
    Ok(policy)
}

/// The plan's test for the current residual formula, if the state is one
/// of the plan's; mapped back to the residual's test.
fn follow(
    plan: &Plan,
    residual: &Residual,
    robot: Option<Point>,
    objects: &BTreeSet<String>,
) -> Option<TestId> {
    if !objects.is_subset(&plan.objects) {
        return None;
    }
    let cur = residual.instance();
    let planned = &plan.instance;
    let mut open = 0u64;
    let mut back = HashMap::new();
    for (i, l) in residual.leaves().iter().enumerate() {
        let &j = plan.index.get(&(l.object.clone(), l.label.clone()))?;
        let (a, b) = (&cur.tests()[i], &planned.tests()[j]);
        if a.p() != b.p() || a.cost() != b.cost() || a.at() != b.at() {
            return None;
        }
        open |= 1u64 << j;
        back.insert(j, i);
    }
    let resolved = planned.full() & !open;
    let pos = match (planned.start(), robot) {
        (None, _) => 0,
        (Some(start), Some(r)) if start == r => 0,
        (Some(start), Some(r)) => {
            // A real robot stops near a site, not on it: take the planned
            // position nearest to where it is (exact for abstract instances).
            let d = |p: Point| (p[0] - r[0]).hypot(p[1] - r[1]);
            let nearest = planned
                .tests()
                .iter()
                .enumerate()
                .filter_map(|(i, t)| Some((d(t.at()?), planned.moves_to[i]?)))
                .min_by(|a, b| a.0.total_cmp(&b.0));
            match nearest {
                Some((dist, p)) if dist < d(start) => p,
                _ => 0,
            }
        }
        (Some(_), None) => return None,
    };
    let &t = plan.policy.get(&(resolved, pos))?;
    back.get(&t.index()).map(|&i| TestId(i as u32))
}

impl LeafChoice for Planner {
    fn name(&self) -> &str {
        "planner"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        let Some(residual) = Residual::from_formula(formula) else {
            // More open tests than an instance holds: far past any plan.
            {
                let mut shared = lock(&self.shared);
                shared.stats.too_large += 1;
                shared.stats.fallback_decisions += 1;
            }
            return Ratio.choose_leaf(formula, ties);
        };
        let robot = formula.robot().map(|r| [r.x as f64, r.y as f64]);
        let t = self.decide(&residual, robot);
        LeafPick::new(residual.leaf(t).handle)
    }
}
