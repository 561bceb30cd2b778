//! The exact optimum: a dynamic programme over canonical states.
//!
//! V(R, ℓ) = 0 when the search is over; otherwise the minimum over the
//! relevant tests f of d(ℓ, v_f) + c_f + p_f V(R ⊕ f=1, ℓ') + (1 − p_f) V(R ⊕ f=0, ℓ'),
//! where R is the resolved mask (see [`crate::State`]) and ℓ' is f's `at`
//! (or ℓ when f has none). There are at most 2^N × positions states.

use std::collections::HashMap;

use crate::error::{SolveError, SolveErrorKind};
use crate::instance::{Instance, TestId};
use crate::state::{State, step};

/// The most states the exact programme may have to visit, 2^22: an
/// instance whose bound 2^N × positions (N used tests; positions: the
/// start and each used test's `at`, with travel) is larger is refused
/// before any work, since each state weighs up to N tests. At the limit
/// the programme takes seconds (an OR of 22 tests, every state reached:
/// 7 s on 2 busy cores, `cargo bench -p ferret-eval --bench solve --
/// solve-limit`); each test past it doubles that, to minutes by 26. It
/// fits 22 tests without travel, 17 when every test has an `at`.
pub const MAX_SOLVE_STATES: u64 = 1 << 22;

/// The used tests N and the positions the programme tracks for them
/// (1 without travel, else 1 + the used tests with a site).
fn size(inst: &Instance) -> (u32, u64) {
    let used = inst.used.count_ones();
    let located = inst
        .test_ids()
        .filter(|&t| inst.used >> t.index() & 1 == 1 && inst.has_site(t))
        .count() as u64;
    (used, 1 + located)
}

/// The bound 2^N × positions on the states the programme visits
/// ([`MAX_SOLVE_STATES`]), saturating; 3^N × positions on an instance with
/// shared tests, whose states are σ itself ([`State::key`]).
pub fn state_bound(inst: &Instance) -> u64 {
    let (used, positions) = size(inst);
    let base: u64 = if inst.shared { 3 } else { 2 };
    base.checked_pow(used)
        .and_then(|s| s.checked_mul(positions))
        .unwrap_or(u64::MAX)
}

/// The tests still relevant at key `(key, pos)`, or `None` when the search
/// is over there.
pub(crate) fn open_tests(inst: &Instance, key: u64, pos: u32) -> Option<u64> {
    if !inst.shared {
        return (key != inst.full()).then_some(!key & inst.used);
    }
    let s = State::from_key(inst, key, pos);
    (!s.is_terminal()).then(|| s.relevant_mask())
}

/// The tests of a mask, in declaration order.
pub(crate) fn tests_of(mut rest: u64) -> impl Iterator<Item = TestId> {
    std::iter::from_fn(move || {
        (rest != 0).then(|| {
            let i = rest.trailing_zeros();
            rest &= rest - 1;
            TestId(i)
        })
    })
}

/// What [`MAX_SOLVE_STATES`] fits, in words.
pub(crate) fn what_fits() -> String {
    let fits = |positions: fn(u32) -> u64| {
        (0..64u32)
            .take_while(|&n| (1u64 << n).saturating_mul(positions(n)) <= MAX_SOLVE_STATES)
            .last()
            .unwrap_or(0)
    };
    format!(
        "at most {MAX_SOLVE_STATES} states (MAX_SOLVE_STATES): {} used tests without travel, {} when every test has an `at`",
        fits(|_| 1),
        fits(|n| 1 + u64::from(n))
    )
}

/// Refuses, before any work, an instance past [`MAX_SOLVE_STATES`].
pub(crate) fn check_size(inst: &Instance) -> Result<(), SolveError> {
    let bound = state_bound(inst);
    if bound <= MAX_SOLVE_STATES {
        return Ok(());
    }
    let (used, positions) = size(inst);
    let (base, shared) = if inst.shared {
        (
            3,
            " (shared tests: a state is σ itself, 3^N of them; 13 used tests without travel)",
        )
    } else {
        (2, "")
    };
    Err(SolveError::new(
        SolveErrorKind::TooLarge,
        format!(
            "{used} used tests and {positions} robot position(s): up to {base}^{used} x {positions} states{shared}, more than the exact optimum solves in seconds; it solves {}",
            what_fits()
        ),
    ))
}

/// Limits of the solver.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SolveOptions {
    /// Memory the memo table may take, in bytes. The table is a dense
    /// array of 2^N × positions `f64`s when that fits, else a hash map of
    /// the states actually reached, refused once it would outgrow this.
    pub memory_bytes: usize,
}

impl Default for SolveOptions {
    /// 1 GiB.
    fn default() -> SolveOptions {
        SolveOptions {
            memory_bytes: 1 << 30,
        }
    }
}

/// Bytes a hash-map entry takes, roughly (key, value, control, load).
const SPARSE_ENTRY_BYTES: usize = 48;

/// A memo table over (resolved mask, position).
pub(crate) enum Memo {
    Dense {
        values: Vec<f64>,
        positions: usize,
        filled: usize,
    },
    Sparse {
        map: HashMap<(u64, u32), f64>,
        cap: usize,
    },
}

impl Memo {
    pub(crate) fn new(inst: &Instance, dense: bool, opts: SolveOptions) -> Memo {
        let n = inst.tests().len() as u32;
        let positions = inst.positions();
        let cells = 1usize
            .checked_shl(n)
            .filter(|_| n < usize::BITS - 1)
            .and_then(|s| s.checked_mul(positions));
        match cells {
            Some(c) if dense && !inst.shared && c.saturating_mul(8) <= opts.memory_bytes => {
                Memo::Dense {
                    values: vec![f64::NAN; c],
                    positions,
                    filled: 0,
                }
            }
            _ => Memo::Sparse {
                map: HashMap::new(),
                cap: opts.memory_bytes / SPARSE_ENTRY_BYTES,
            },
        }
    }

    pub(crate) fn get(&self, key: (u64, u32)) -> Option<f64> {
        match self {
            Memo::Dense {
                values, positions, ..
            } => {
                let v = values[key.0 as usize * positions + key.1 as usize];
                (!v.is_nan()).then_some(v)
            }
            Memo::Sparse { map, .. } => map.get(&key).copied(),
        }
    }

    pub(crate) fn insert(
        &mut self,
        key: (u64, u32),
        v: f64,
        inst: &Instance,
    ) -> Result<(), SolveError> {
        match self {
            Memo::Dense {
                values,
                positions,
                filled,
            } => {
                values[key.0 as usize * *positions + key.1 as usize] = v;
                *filled += 1;
            }
            Memo::Sparse { map, cap } => {
                if map.len() >= *cap {
                    return Err(too_large(inst, *cap));
                }
                map.insert(key, v);
            }
        }
        Ok(())
    }

    pub(crate) fn len(&self) -> usize {
        match self {
            Memo::Dense { filled, .. } => *filled,
            Memo::Sparse { map, .. } => map.len(),
        }
    }
}

fn too_large(inst: &Instance, cap: usize) -> SolveError {
    let n = inst.tests().len();
    let p = inst.positions();
    SolveError::new(
        SolveErrorKind::TooLarge,
        format!(
            "{n} tests and {p} robot position(s): more than {cap} reachable states, beyond the memory budget \
             (a dense table of 2^{n} x {p} states needs {:.3e} bytes; {} tests fit a dense table at {p} position(s))",
            (2f64).powi(n as i32) * p as f64 * 8.0,
            fits(cap * SPARSE_ENTRY_BYTES, p)
        ),
    )
}

/// The largest N whose dense table fits `bytes` at `p` positions.
fn fits(bytes: usize, p: usize) -> i32 {
    (0..64)
        .take_while(|&n| (2f64).powi(n) * p as f64 * 8.0 <= bytes as f64)
        .last()
        .unwrap_or(0)
}

/// The exact optimum of an instance: the optimal expected cost, and the
/// optimal policy (the memo table of the programme).
pub struct Optimum<'a> {
    inst: &'a Instance,
    memo: Memo,
}

impl<'a> Optimum<'a> {
    /// Solves `inst` exactly with the default limits.
    pub fn solve(inst: &'a Instance) -> Result<Optimum<'a>, SolveError> {
        Optimum::solve_with(inst, SolveOptions::default())
    }

    /// Solves `inst` exactly within `opts`; an instance past
    /// [`MAX_SOLVE_STATES`] is refused before any work.
    pub fn solve_with(inst: &'a Instance, opts: SolveOptions) -> Result<Optimum<'a>, SolveError> {
        check_size(inst)?;
        let mut opt = Optimum {
            inst,
            memo: Memo::new(inst, true, opts),
        };
        let s = State::initial(inst);
        opt.v(s.key().0, s.key().1)?;
        Ok(opt)
    }

    /// The optimal expected cost from the initial state.
    pub fn cost(&self) -> f64 {
        let s = State::initial(self.inst);
        self.memo.get(s.key()).expect("solved")
    }

    /// The number of states whose value the programme computed.
    pub fn states(&self) -> usize {
        self.memo.len()
    }

    /// The optimal expected cost from `state` (solving more of the
    /// programme when `state` was not reached from the start).
    pub fn value(&mut self, state: &State<'_>) -> Result<f64, SolveError> {
        let (r, pos) = state.key();
        self.v(r, pos)
    }

    /// An optimal next test from `state` (`None` when the search is over);
    /// ties go to the first declared test.
    pub fn best_test(&mut self, state: &State<'_>) -> Result<Option<TestId>, SolveError> {
        let (r, pos) = state.key();
        let mut best: Option<(f64, TestId)> = None;
        for f in tests_of(open_tests(self.inst, r, pos).unwrap_or(0)) {
            let q = self.q(r, pos, f)?;
            if best.is_none_or(|(b, _)| q < b) {
                best = Some((q, f));
            }
        }
        Ok(best.map(|(_, f)| f))
    }

    /// The expected cost of performing `f` next, then acting optimally.
    fn q(&mut self, r: u64, pos: u32, f: TestId) -> Result<f64, SolveError> {
        let inst = self.inst;
        let n = inst.tests().len();
        let t = inst.test(f);
        let next = inst.moves_to[f.index()].unwrap_or(pos);
        let mut q = inst.dist[pos as usize * n + f.index()] + t.cost();
        let p = t.p();
        if p > 0.0 {
            q += p * self.v(step(inst, r, f, true), next)?;
        }
        if p < 1.0 {
            q += (1.0 - p) * self.v(step(inst, r, f, false), next)?;
        }
        Ok(q)
    }

    fn v(&mut self, r: u64, pos: u32) -> Result<f64, SolveError> {
        if let Some(v) = self.memo.get((r, pos)) {
            return Ok(v);
        }
        let Some(open) = open_tests(self.inst, r, pos) else {
            return Ok(0.0);
        };
        let mut best = f64::INFINITY;
        for f in tests_of(open) {
            best = best.min(self.q(r, pos, f)?);
        }
        self.memo.insert((r, pos), best, self.inst)?;
        Ok(best)
    }
}
