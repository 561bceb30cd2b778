//! Rust panics stop at the boundary: a panic inside a call becomes a
//! `ferret.InternalError`, never an abort of the interpreter, and never
//! PyO3's `PanicException` (a `BaseException` that `except Exception` misses).

use std::panic::{AssertUnwindSafe, catch_unwind};

use pyo3::prelude::*;

use crate::errors::InternalError;

/// Runs `f`; a panic in it is returned as `Err(message)`.
pub fn unwinding<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        if let Some(s) = payload.downcast_ref::<&str>() {
            (*s).to_owned()
        } else if let Some(s) = payload.downcast_ref::<String>() {
            s.clone()
        } else {
            "a panic without a message".to_owned()
        }
    })
}

/// The `InternalError` for a panic with `message` in `call`.
pub fn internal(call: &str, message: &str) -> PyErr {
    InternalError::new_err(format!(
        "ferret panicked in {call}: {message} (a bug in ferret; please report it)"
    ))
}

/// Runs `f` without the GIL, a panic in it raised as `InternalError`.
pub fn detached<T: Send>(py: Python<'_>, call: &str, f: impl FnOnce() -> T + Send) -> PyResult<T> {
    py.detach(|| unwinding(f)).map_err(|m| internal(call, &m))
}

/// Panics inside the guard, for the test that a panic is raised as
/// `ferret.InternalError` (there is no input that makes ferret panic).
#[pyfunction]
pub fn _panic_for_test(py: Python<'_>) -> PyResult<()> {
    detached(py, "_panic_for_test", || panic!("deliberate panic"))
}
