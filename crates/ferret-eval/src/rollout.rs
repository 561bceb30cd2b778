//! The `rollout` strategy: an h-step exact lookahead (expectimax over the
//! outcomes of the next h tests) whose leaves are valued by the exact
//! expected cost of `ratio` from there.
//!
//! Q_h(s, f) = c(s, f) + p_f V_{h−1}(s[f←1]) + (1 − p_f) V_{h−1}(s[f←0]),
//! V_k(s) = 0 when the search is over, V_0(s) = the exact expected cost of
//! the reference [`policy::ratio`] from s (memoised on the canonical
//! state), V_k(s) = min_f Q_k(s, f); the choice is argmin_f Q_h(s, f), ties
//! to the first declared test. With exact leaf values this is a policy
//! improvement step over `ratio`: its expected cost is at most ratio's.
//!
//! As an engine strategy ([`Rollout`]) it works on the residual formula
//! of the candidates known at the decision (core's
//! [`ferret_core::strategy::Formula`] read as a [`crate::bridge::Residual`],
//! costs from the robot's position); on abstract states,
//! [`rollout_choice`] is the same rule.

use std::collections::HashMap;

use ferret_core::Strategy;
use ferret_core::strategy::{Formula, LeafChoice, LeafPick, Ratio, Steer, Ties};

use crate::bridge::Residual;
use crate::instance::TestId;
use crate::policy;
use crate::state::State;

/// The default horizon.
pub const DEFAULT_HORIZON: usize = 2;

/// The rollout criterion, as a core [`LeafChoice`]; [`Rollout::boxed`] is
/// the engine strategy (`Steer::new(rollout)`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rollout {
    /// How many tests ahead to look (0: `ratio` itself).
    pub horizon: usize,
}

impl Default for Rollout {
    fn default() -> Rollout {
        Rollout {
            horizon: DEFAULT_HORIZON,
        }
    }
}

impl Rollout {
    /// A lookahead of `horizon` tests.
    pub fn new(horizon: usize) -> Rollout {
        Rollout { horizon }
    }

    /// As an engine strategy (named `rollout`).
    pub fn boxed(self) -> Box<dyn Strategy> {
        Box::new(Steer::new(self))
    }
}

/// The largest residual formula (in open tests) `rollout` looks ahead on;
/// a larger one is decided by core's [`Ratio`].
pub const MAX_ROLLOUT_TESTS: usize = 16;

impl LeafChoice for Rollout {
    fn name(&self) -> &str {
        "rollout"
    }

    fn choose_leaf(&mut self, formula: &Formula<'_>, ties: &mut Ties<'_>) -> LeafPick {
        // The exact value of `ratio` at the leaves is exponential in the
        // residual's size: past the cap, decide by `ratio` itself.
        let Some(residual) = Residual::from_formula(formula)
            .filter(|r| r.instance().tests().len() <= MAX_ROLLOUT_TESTS)
        else {
            return Ratio.choose_leaf(formula, ties);
        };
        let t = rollout_choice(&State::initial(residual.instance()), self.horizon);
        LeafPick::new(residual.leaf(t).handle)
    }
}

/// The exact expected cost of `ratio` from `state`, memoised in `memo`.
pub fn ratio_value(state: &State<'_>, memo: &mut HashMap<(u64, u32), f64>) -> f64 {
    if state.is_terminal() {
        return 0.0;
    }
    if let Some(&v) = memo.get(&state.key()) {
        return v;
    }
    let f = policy::ratio(state);
    let v = q(state, f, &mut |s| ratio_value(s, memo));
    memo.insert(state.key(), v);
    v
}

fn q(state: &State<'_>, f: TestId, v: &mut dyn FnMut(&State<'_>) -> f64) -> f64 {
    let p = state.instance().test(f).p();
    let mut c = state.step_cost(f);
    if p > 0.0 {
        c += p * v(&state.after(f, true));
    }
    if p < 1.0 {
        c += (1.0 - p) * v(&state.after(f, false));
    }
    c
}

fn value(state: &State<'_>, h: usize, memo: &mut HashMap<(u64, u32), f64>) -> f64 {
    if state.is_terminal() {
        0.0
    } else if h == 0 {
        ratio_value(state, memo)
    } else {
        best(state, h, memo).1
    }
}

fn best(state: &State<'_>, h: usize, memo: &mut HashMap<(u64, u32), f64>) -> (TestId, f64) {
    let mut out: Option<(TestId, f64)> = None;
    for f in state.relevant() {
        let c = q(state, f, &mut |s| value(s, h - 1, memo));
        if out.is_none_or(|(_, b)| c < b) {
            out = Some((f, c));
        }
    }
    out.expect("the search is not over")
}

/// The rollout's test at `state` with horizon `h` (h = 0: `ratio`).
///
/// Panics when the search is over.
pub fn rollout_choice(state: &State<'_>, h: usize) -> TestId {
    if h == 0 {
        return policy::ratio(state);
    }
    best(state, h, &mut HashMap::new()).0
}
