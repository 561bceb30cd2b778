//! `ferret.Engine`: the step API of `ferret_core::Engine` (perceive,
//! next_decision, report), its candidates and its trace.

use std::sync::{Mutex, MutexGuard};

use ferret_core::{EngineConfig, Truth};
use ferret_serve::wire::CandidateWire;
use pyo3::prelude::*;

use crate::decisions::decision;
use crate::domain::Domain;
use crate::errors::{EngineError, config_error, with_attrs};
use crate::guard::{detached, internal, unwinding};
use crate::names;
use crate::percepts::Point;

/// A candidate object and its current state.
#[pyclass(module = "ferret", frozen, get_all)]
pub struct Candidate {
    /// The object's id.
    pub id: String,
    /// P(this candidate is the object sought), as the strategies see it:
    /// Eq. (1) for independent candidates, its share of the match odds for
    /// a unique target.
    pub p: f64,
    /// P(it matches), Eq. (1) alone, whatever the target model.
    pub p_match: f64,
    /// `"candidate"` (undecided), `"matched"` or `"eliminated"`.
    pub state: String,
    /// Whether an undecided feature of it can still be checked.
    pub checkable: bool,
    /// Node evaluations spent on it so far.
    pub evaluations: u64,
}

/// Why through the wire form: one conversion, so an `Engine`'s candidates
/// and a served session's (`ferret.Client`) cannot differ.
impl From<CandidateWire> for Candidate {
    fn from(c: CandidateWire) -> Candidate {
        Candidate {
            id: c.id,
            p: c.p,
            p_match: c.p_match,
            state: c.state,
            checkable: c.checkable,
            evaluations: c.evaluations,
        }
    }
}

#[pymethods]
impl Candidate {
    fn __repr__(&self) -> String {
        format!(
            "Candidate({:?}, p={}, state={:?})",
            self.id, self.p, self.state
        )
    }
}

/// The reactive object-finding engine, driven step by step.
///
/// >>> import ferret
/// >>> engine = ferret.Engine(ferret.paper_domain(), "marked", seed=2)
/// >>> engine.perceive([ferret.ObjectPercept("gb-1", "gas-bottle")])
/// >>> d = engine.next_decision()  # a Check, Explore, Found, Accepted or Failed
/// >>> d.kind, d.candidate
/// ('check', 'gb-1')
/// >>> engine.report(d, [d.answer(True)])
/// True
///
/// `strategy` names the selection criterion (`paper`, `ratio`, ...; None:
/// the engine's default, the best measured one, `default_why` says why),
/// `checks` how a reading is weighed (`perfect`: the truth; `bayes`: evidence
/// under the domain's sensor models), `target` the target model
/// (`independent`, `unique`, or None: the domain's). `max_undecided` bounds
/// the undecided tries of one fact (None: the default 3), `record_trace`
/// turns the trace off for mass runs. Calls that do work release the GIL;
/// the engine may be used from any thread, one call at a time.
#[pyclass(module = "ferret")]
pub struct Engine {
    // Why a Mutex: a pyclass must be Sync, the engine is only Send; the lock
    // is also what lets a call run without the GIL.
    inner: Mutex<ferret_core::Engine>,
}

#[pymethods]
impl Engine {
    #[new]
    #[pyo3(signature = (domain, query, *, seed=0, strategy=None, checks="bayes", target=None, max_undecided=None, record_trace=true))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        domain: &Domain,
        query: &str,
        seed: u64,
        strategy: Option<&str>,
        checks: &str,
        target: Option<&str>,
        max_undecided: Option<u32>,
        record_trace: bool,
    ) -> PyResult<Engine> {
        let Some(q) = domain.inner.query(query) else {
            let names: Vec<&str> = domain.inner.queries().iter().map(|q| q.name()).collect();
            return Err(config_error(
                py,
                "query",
                format!(
                    "the domain declares no query `{query}`; declared: {}",
                    names.join(", ")
                ),
            ));
        };
        let defaults = EngineConfig::default();
        let config = EngineConfig {
            check_mode: names::checks(py, checks)?,
            target: names::target(py, target)?,
            max_undecided: max_undecided.unwrap_or(defaults.max_undecided),
            record_trace,
            ..defaults
        };
        let strategy = strategy.map(|s| names::strategy(py, s)).transpose()?;
        let built = unwinding(|| {
            let builder = ferret_core::Engine::builder(domain.inner.clone(), q.clone())
                .seed(seed)
                .config(config);
            match strategy {
                Some(s) => builder.boxed_strategy(s),
                None => builder,
            }
            .try_build()
        })
        .map_err(|m| internal("Engine()", &m))?;
        let engine = built.map_err(|e| engine_error(py, &e))?;
        Ok(Engine {
            inner: Mutex::new(engine),
        })
    }

    /// Records percepts (any iterable of ObjectPercept, Sector, RobotPose,
    /// Observation, Coverage, PathCosts, Legs, Belief). All are validated first: on an
    /// `EngineError` none is applied.
    fn perceive(&self, py: Python<'_>, percepts: &Bound<'_, PyAny>) -> PyResult<()> {
        let batch = crate::percepts::percepts(percepts)?;
        let result = detached(py, "perceive", || {
            self.lock().map(|mut e| e.perceive(batch))
        })?;
        result
            .map_err(|m| internal("perceive", &m))?
            .map_err(|e| engine_error(py, &e))
    }

    /// What to do next: a `Check` or `Explore` to execute and report, or
    /// `Found`, `Accepted`, `Failed` once the search has ended. Asking again
    /// before the report returns the same decision.
    fn next_decision(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = detached(py, "next_decision", || {
            self.lock().map(|mut e| e.next_decision())
        })?
        .map_err(|m| internal("next_decision", &m))?;
        decision(py, d)
    }

    /// Closes the pending action (its id, or the Check / Explore itself)
    /// with the percepts it produced. Returns the checked simple feature's
    /// truth (`True`, `False` or `UNDECIDED`), None after an exploration.
    #[pyo3(signature = (action, percepts=None))]
    fn report(
        &self,
        py: Python<'_>,
        action: &Bound<'_, PyAny>,
        percepts: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Py<PyAny>> {
        let id = action_id(action)?;
        let batch = match percepts {
            Some(p) => crate::percepts::percepts(p)?,
            None => Vec::new(),
        };
        let result = detached(py, "report", || {
            self.lock()
                .map(|mut e| e.report(ferret_core::ActionId(id), batch))
        })?
        .map_err(|m| internal("report", &m))?;
        match result.map_err(|e| engine_error(py, &e))? {
            None => Ok(py.None()),
            Some(Truth::True) => Ok(true.into_pyobject(py)?.to_owned().into_any().unbind()),
            Some(Truth::False) => Ok(false.into_pyobject(py)?.to_owned().into_any().unbind()),
            Some(Truth::Undecided) => Ok(crate::percepts::undecided(py)?.clone_ref(py).into_any()),
        }
    }

    /// The pending decision (a Check or Explore awaiting its report), or None.
    fn pending(&self, py: Python<'_>) -> PyResult<Option<Py<PyAny>>> {
        let d = self
            .lock()
            .map_err(|m| internal("pending", &m))?
            .pending()
            .cloned();
        d.map(|d| decision(py, d)).transpose()
    }

    /// Every object that became a candidate, in perception order
    /// (eliminated and matched ones included).
    fn candidates(&self) -> PyResult<Vec<Candidate>> {
        let e = self.lock().map_err(|m| internal("candidates", &m))?;
        Ok(e.candidates()
            .map(|c| CandidateWire::from(c).into())
            .collect())
    }

    /// The trace so far as a list of dicts: the JSON-lines records that
    /// `ferret run` writes, one per event.
    fn trace(&self, py: Python<'_>) -> PyResult<Vec<Py<PyAny>>> {
        crate::json::lines_to_python(py, &self.trace_json_lines()?)
    }

    /// The trace so far as JSON lines, each ending in a newline.
    fn trace_json_lines(&self) -> PyResult<String> {
        let e = self.lock().map_err(|m| internal("trace", &m))?;
        let mut s = String::new();
        for t in e.trace() {
            s.push_str(&t.to_json_line());
            s.push('\n');
        }
        Ok(s)
    }

    /// The observation locations of object `id` as `(name, (x, y) or None)`.
    fn viewpoints(&self, id: &str) -> PyResult<Vec<(String, Option<Point>)>> {
        let e = self.lock().map_err(|m| internal("viewpoints", &m))?;
        Ok(e.viewpoints(id)
            .into_iter()
            .map(|(n, at)| (n, at.map(|v| (f64::from(v.x), f64::from(v.y)))))
            .collect())
    }

    /// For python/bench/overhead.py: `iterations` decision + report cycles
    /// (each check answered undecided) inside Rust, with the GIL held, the
    /// reference the same cycles through Python are timed against.
    /// Returns how many cycles were checks.
    fn _rust_cycles(&self, iterations: u32) -> PyResult<u32> {
        let mut e = self.lock().map_err(|m| internal("_rust_cycles", &m))?;
        let mut checks = 0;
        for _ in 0..iterations {
            if let ferret_core::Decision::Check(c) = e.next_decision() {
                let answer = c.answer(ferret_core::Observed::Undecided);
                if e.report(c.action, [answer]).is_ok() {
                    checks += 1;
                }
            }
        }
        Ok(checks)
    }

    fn __repr__(&self) -> String {
        match self.lock() {
            Ok(e) => format!(
                "Engine(query={:?}, strategy={:?}, candidates={})",
                e.query().name(),
                e.strategy_name(),
                e.candidates().len()
            ),
            Err(_) => "Engine(<unusable after a panic>)".to_owned(),
        }
    }

    /// The selection criterion's name.
    #[getter]
    fn strategy(&self) -> PyResult<String> {
        let e = self.lock().map_err(|m| internal("strategy", &m))?;
        Ok(e.strategy_name().to_owned())
    }

    /// Why the strategy is the engine's default (None when one was named).
    #[getter]
    fn default_why(&self) -> PyResult<Option<String>> {
        let e = self.lock().map_err(|m| internal("default_why", &m))?;
        Ok(e.default_choice().map(|c| c.why.clone()))
    }

    /// Checks reported so far.
    #[getter]
    fn observations(&self) -> PyResult<u32> {
        Ok(self
            .lock()
            .map_err(|m| internal("observations", &m))?
            .observations())
    }

    /// Node evaluations so far, all candidates together.
    #[getter]
    fn evaluations(&self) -> PyResult<u64> {
        Ok(self
            .lock()
            .map_err(|m| internal("evaluations", &m))?
            .evaluations())
    }
}

impl Engine {
    /// The engine, or why it cannot be used (a panic in an earlier call).
    fn lock(&self) -> Result<MutexGuard<'_, ferret_core::Engine>, String> {
        self.inner
            .lock()
            .map_err(|_| "the engine is unusable after an earlier panic".to_owned())
    }
}

/// An action id from an int or from the Check / Explore that issued it.
fn action_id(action: &Bound<'_, PyAny>) -> PyResult<u32> {
    if let Ok(c) = action.cast::<crate::decisions::Check>() {
        return Ok(c.get().action);
    }
    if let Ok(x) = action.cast::<crate::decisions::Explore>() {
        return Ok(x.get().action);
    }
    action.extract::<u32>().map_err(|_| {
        pyo3::exceptions::PyTypeError::new_err(
            "action: expected an action id (a non-negative int) or the Check / Explore to report on",
        )
    })
}

/// The `ferret.EngineError` of a core error.
fn engine_error(py: Python<'_>, e: &ferret_core::EngineError) -> PyErr {
    let attrs = (|| -> PyResult<_> {
        Ok([
            ("kind", e.kind().name().into_pyobject(py)?.into_any()),
            (
                "percept_index",
                e.percept_index().into_pyobject(py)?.into_any(),
            ),
            (
                "action",
                e.action().map(|a| a.0).into_pyobject(py)?.into_any(),
            ),
        ])
    })();
    match attrs {
        Ok(a) => with_attrs::<EngineError>(py, e.to_string(), &a),
        Err(err) => err,
    }
}
