//! `ferret.Domain`: a checked domain (templates, features, priors, queries),
//! and `ferret.DomainError` with its diagnostics.

use std::sync::Arc;

use ferret_lang::{Diagnostic as LangDiagnostic, Severity, SourceError};
use pyo3::prelude::*;
use pyo3::types::PyList;

use crate::errors::{DomainError, with_attrs};

/// One problem of a domain text: where (1-based `line`, `column`, counted
/// in characters) and why.
#[pyclass(module = "ferret", frozen, get_all)]
#[derive(Clone, serde::Deserialize)]
pub struct Diagnostic {
    /// 1-based line of the problem's first character.
    pub line: usize,
    /// 1-based column, in characters.
    pub column: usize,
    /// One sentence saying what is wrong.
    pub message: String,
    /// `"error"` or `"warning"`.
    pub severity: String,
    /// The stable kebab-case code, e.g. `"unknown-feature"`.
    pub code: String,
}

#[pymethods]
impl Diagnostic {
    fn __repr__(&self) -> String {
        format!(
            "Diagnostic(line={}, column={}, severity={:?}, code={:?}, message={:?})",
            self.line, self.column, self.severity, self.code, self.message
        )
    }
}

/// A checked domain, shared (cheaply cloned) by the engines built on it.
#[pyclass(module = "ferret", frozen)]
pub struct Domain {
    pub(crate) inner: Arc<ferret_lang::Domain>,
    // Why kept: a served session (`ferret.Client.open`) sends the text.
    text: Arc<str>,
}

#[pymethods]
impl Domain {
    /// Parses and checks a domain text; raises `DomainError` listing every
    /// problem found.
    #[staticmethod]
    fn parse(py: Python<'_>, text: &str) -> PyResult<Domain> {
        parse_named(py, text, "<string>")
    }

    /// Reads, parses and checks the domain file at `path` (a `str` or
    /// `os.PathLike`); raises `DomainError` if it cannot be read (missing,
    /// too large, not UTF-8) or does not check.
    #[staticmethod]
    fn load(py: Python<'_>, path: std::path::PathBuf) -> PyResult<Domain> {
        let name = path.display().to_string();
        let text = ferret_lang::read_source(&path).map_err(|e| {
            let why = match e {
                SourceError::Io { source, .. } => source.to_string(),
                SourceError::TooLarge { limit, name, .. } => {
                    format!("it is larger than the limit {name} = {limit} bytes")
                }
                SourceError::NotUtf8 { line, column, .. } => {
                    format!("line {line}, column {column} is not UTF-8 text")
                }
            };
            domain_error(py, format!("cannot read {name}: {why}"), Vec::new())
        })?;
        parse_named(py, &text, &name)
    }

    /// The names of the queries the domain declares, in order.
    fn queries(&self) -> Vec<String> {
        self.inner
            .queries()
            .iter()
            .map(|q| q.name().to_owned())
            .collect()
    }

    /// The text the domain was parsed from, as given: what
    /// `ferret.Client.open` sends to a server.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// The domain's name (`domain NAME;`), if it declares one.
    #[getter]
    fn name(&self) -> Option<String> {
        self.inner.name().map(str::to_owned)
    }

    fn __repr__(&self) -> String {
        let name = self
            .inner
            .name()
            .map_or("None".to_owned(), |n| format!("{n:?}"));
        format!("Domain(name={name}, queries={:?})", self.queries())
    }
}

/// The paper's domain (gas bottles, ethanol, the marks), bundled.
#[pyfunction]
pub fn paper_domain(py: Python<'_>) -> PyResult<Domain> {
    parse_named(py, ferret_sim::PAPER_DOMAIN, "paper.fer")
}

fn parse_named(py: Python<'_>, text: &str, file: &str) -> PyResult<Domain> {
    match ferret_lang::Domain::parse(text) {
        Ok(d) => Ok(Domain {
            inner: Arc::new(d),
            text: text.into(),
        }),
        Err(diags) => {
            let source = ferret_lang::SourceText::new(file, text);
            let report: String = diags.iter().map(|d| source.render(d)).collect();
            let list = diags.iter().map(|d| diagnostic(&source, d)).collect();
            Err(domain_error(py, report.trim_end().to_owned(), list))
        }
    }
}

fn diagnostic(source: &ferret_lang::SourceText<'_>, d: &LangDiagnostic) -> Diagnostic {
    let (line, column) = source.line_col(d.span.start);
    Diagnostic {
        line,
        column,
        message: d.message.clone(),
        severity: match d.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        }
        .to_owned(),
        code: d.kind.code().to_owned(),
    }
}

fn domain_error(py: Python<'_>, message: String, diagnostics: Vec<Diagnostic>) -> PyErr {
    let list = diagnostics
        .into_iter()
        .map(|d| Bound::new(py, d))
        .collect::<PyResult<Vec<_>>>()
        .and_then(|v| PyList::new(py, v));
    match list {
        Ok(list) => with_attrs::<DomainError>(py, message, &[("diagnostics", list.into_any())]),
        Err(e) => e,
    }
}
