//! Exact policy evaluation: the programme of [`crate::Optimum`] with the
//! policy's choice in place of the minimum. No sampling.

use crate::dp::{Memo, SolveOptions};
use crate::error::{SolveError, SolveErrorKind};
use crate::instance::{Instance, TestId};
use crate::state::{State, step};

/// The exact expected cost of a policy, and how many states it reached.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Evaluation {
    /// The expected cost.
    pub cost: f64,
    /// The number of distinct canonical states (memoised evaluation) or
    /// policy calls (tree evaluation) it took.
    pub states: usize,
}

/// The exact expected cost of `policy` from the initial state.
///
/// Memoised on [`State::key`] (the canonical state, or σ itself on an
/// instance with shared tests): the policy is called once per key, with
/// the [`State`] of that key, so
/// it must be deterministic and depend only on what the canonical state
/// shows (the residual formula, the position). Every policy of
/// [`crate::policy`] does. Otherwise use [`evaluate_tree`].
///
/// Fails when the policy chooses a test that is not relevant
/// ([`SolveErrorKind::InvalidChoice`]).
pub fn evaluate(
    inst: &Instance,
    policy: &mut dyn FnMut(&State<'_>) -> TestId,
) -> Result<f64, SolveError> {
    evaluate_with(inst, SolveOptions::default(), policy).map(|e| e.cost)
}

/// [`evaluate`] within limits, also counting the states reached.
pub fn evaluate_with(
    inst: &Instance,
    opts: SolveOptions,
    policy: &mut dyn FnMut(&State<'_>) -> TestId,
) -> Result<Evaluation, SolveError> {
    let mut e = Memoised {
        inst,
        memo: Memo::new(inst, false, opts),
        policy,
    };
    let s = State::initial(inst);
    let cost = e.v(s.key().0, s.key().1)?;
    Ok(Evaluation {
        cost,
        states: e.memo.len(),
    })
}

struct Memoised<'a, 'p> {
    inst: &'a Instance,
    memo: Memo,
    policy: &'p mut dyn FnMut(&State<'_>) -> TestId,
}

impl Memoised<'_, '_> {
    fn v(&mut self, r: u64, pos: u32) -> Result<f64, SolveError> {
        let inst = self.inst;
        if !inst.has_shared_tests() && r == inst.full() {
            return Ok(0.0);
        }
        if let Some(v) = self.memo.get((r, pos)) {
            return Ok(v);
        }
        let state = State::from_key(inst, r, pos);
        if state.is_terminal() {
            return Ok(0.0);
        }
        let f = (self.policy)(&state);
        check_choice(&state, f)?;
        let t = inst.test(f);
        let next = inst.moves_to[f.index()].unwrap_or(pos);
        let mut q = state.step_cost(f);
        if t.p() > 0.0 {
            q += t.p() * self.v(step(inst, r, f, true), next)?;
        }
        if t.p() < 1.0 {
            q += (1.0 - t.p()) * self.v(step(inst, r, f, false), next)?;
        }
        self.memo.insert((r, pos), q, inst)?;
        Ok(q)
    }
}

fn check_choice(state: &State<'_>, f: TestId) -> Result<(), SolveError> {
    let inst = state.instance();
    if f.index() >= inst.tests().len() {
        return Err(SolveError::new(
            SolveErrorKind::InvalidChoice,
            format!("the policy chose test #{}, which does not exist", f.index()),
        ));
    }
    if !state.is_relevant(f) {
        return Err(SolveError::new(
            SolveErrorKind::InvalidChoice,
            format!(
                "the policy chose test `{}`, which is already known or can no longer matter",
                inst.test(f).name()
            ),
        ));
    }
    Ok(())
}

/// The exact expected cost of `policy`, walking its whole decision tree
/// with the actual σ (no memoisation, no canonical form): for policies
/// whose choice depends on more than the canonical state. At most 2^N
/// leaves; the policy is called in depth-first order, the 1-branch first.
pub fn evaluate_tree(
    inst: &Instance,
    policy: &mut dyn FnMut(&State<'_>) -> TestId,
) -> Result<Evaluation, SolveError> {
    fn go(
        state: &State<'_>,
        policy: &mut dyn FnMut(&State<'_>) -> TestId,
        calls: &mut usize,
    ) -> Result<f64, SolveError> {
        if state.is_terminal() {
            return Ok(0.0);
        }
        *calls += 1;
        let f = policy(state);
        check_choice(state, f)?;
        let p = state.instance().test(f).p();
        let mut q = state.step_cost(f);
        if p > 0.0 {
            q += p * go(&state.after(f, true), policy, calls)?;
        }
        if p < 1.0 {
            q += (1.0 - p) * go(&state.after(f, false), policy, calls)?;
        }
        Ok(q)
    }
    let mut calls = 0;
    let cost = go(&State::initial(inst), policy, &mut calls)?;
    Ok(Evaluation {
        cost,
        states: calls,
    })
}

/// The exact outcome of a policy that may end the search before the
/// formula is decided (accept an unverified candidate, give up): the
/// `utility` criterion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Stopping {
    /// The expected cost of the tests it performs (travel included).
    pub cost: f64,
    /// The probability that it ends the search itself, before the formula
    /// is decided.
    pub p_stopped: f64,
    /// The number of distinct states it was asked about.
    pub states: usize,
}

/// The exact [`Stopping`] outcome of `policy`, which answers `None` to end
/// the search: the same recursion as [`evaluate`], with a stop worth 0
/// further cost. Memoised on the state's key, so the policy must depend
/// only on what the state shows.
pub fn evaluate_stopping(
    inst: &Instance,
    policy: &mut dyn FnMut(&State<'_>) -> Option<TestId>,
) -> Result<Stopping, SolveError> {
    fn go(
        state: &State<'_>,
        policy: &mut dyn FnMut(&State<'_>) -> Option<TestId>,
        memo: &mut std::collections::HashMap<(u64, u32), (f64, f64)>,
    ) -> Result<(f64, f64), SolveError> {
        if state.is_terminal() {
            return Ok((0.0, 0.0));
        }
        if let Some(&v) = memo.get(&state.key()) {
            return Ok(v);
        }
        let v = match policy(state) {
            None => (0.0, 1.0),
            Some(f) => {
                check_choice(state, f)?;
                let p = state.instance().test(f).p();
                let (mut cost, mut stopped) = (state.step_cost(f), 0.0);
                for (outcome, w) in [(true, p), (false, 1.0 - p)] {
                    if w > 0.0 {
                        let (c, s) = go(&state.after(f, outcome), policy, memo)?;
                        cost += w * c;
                        stopped += w * s;
                    }
                }
                (cost, stopped)
            }
        };
        memo.insert(state.key(), v);
        Ok(v)
    }
    let mut memo = std::collections::HashMap::new();
    let (cost, p_stopped) = go(&State::initial(inst), policy, &mut memo)?;
    Ok(Stopping {
        cost,
        p_stopped,
        states: memo.len(),
    })
}
