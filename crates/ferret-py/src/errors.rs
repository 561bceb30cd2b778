//! The exception hierarchy: every error ferret raises is a
//! `ferret.FerretError`, so one `except` catches them all, and each kind of
//! failure has its own subclass carrying the fields a caller acts on.

use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(
    ferret,
    FerretError,
    PyException,
    "The base of every error ferret raises: catch it to catch them all."
);
create_exception!(
    ferret,
    DomainError,
    FerretError,
    "A domain text that does not parse or check, or a domain file that cannot be read.\n\n\
     `.diagnostics` lists each problem (`line`, `column`, `message`, `severity`, `code`);\n\
     `str(err)` is the rendered report, as `ferret check` prints it."
);
create_exception!(
    ferret,
    EngineError,
    FerretError,
    "Bad input refused by the engine; its state is unchanged.\n\n\
     `.kind` names the Rust `EngineErrorKind` in kebab-case (`unknown-action`,\n\
     `unknown-feature`, `invalid-position`, ...); `.percept_index` is the index of\n\
     the offending percept in the batch (or None); `.action` the refused action id."
);
create_exception!(
    ferret,
    ConfigError,
    FerretError,
    "A setting nobody knows or that makes no sense: an unknown strategy, checks or\n\
     target name, or a query the domain does not declare. `.setting` names it."
);
create_exception!(
    ferret,
    ScenarioError,
    FerretError,
    "A scenario that cannot be had: an unknown name, a generator seed that is not\n\
     a number, a TOML file that does not load. `.kind` names the problem, `.line`\n\
     the line of the file (0 when none)."
);
create_exception!(
    ferret,
    InternalError,
    FerretError,
    "A Rust panic inside ferret: a bug, raised as an exception instead of aborting\n\
     the interpreter. An engine that raised it refuses further calls."
);

/// A Python exception of type `T` with the attributes `attrs` set on it.
pub fn with_attrs<'py, T: pyo3::PyTypeInfo>(
    py: Python<'py>,
    message: String,
    attrs: &[(&str, Bound<'py, PyAny>)],
) -> PyErr {
    let err = PyErr::new::<T, _>(message);
    let value = err.value(py);
    for (name, v) in attrs {
        if let Err(e) = value.setattr(*name, v) {
            return e;
        }
    }
    err
}

/// A `ConfigError` about `setting`.
pub fn config_error(py: Python<'_>, setting: &str, message: String) -> PyErr {
    let name = pyo3::types::PyString::new(py, setting).into_any();
    with_attrs::<ConfigError>(py, message, &[("setting", name)])
}

/// Registers the exception types in the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("FerretError", py.get_type::<FerretError>())?;
    m.add("DomainError", py.get_type::<DomainError>())?;
    m.add("EngineError", py.get_type::<EngineError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("InternalError", py.get_type::<InternalError>())?;
    Ok(())
}
