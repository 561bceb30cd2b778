//! Diagnostics: what is wrong with a source text, where, and why.
//!
//! Parsing and checking never stop at the first problem and never panic:
//! they return every [`Diagnostic`] they found, up to
//! [`crate::MAX_DIAGNOSTICS`] (then one more says how many were left out). [`Diagnostic::render`] shows
//! one as `file:line:col` with the offending line and a caret (ariadne,
//! without colour so the text is stable); [`Diagnostic::to_json`] gives the
//! machine-readable form used by `ferret check --json`.

use crate::ast::Span;
use crate::limits::MAX_DIAGNOSTICS;

/// How serious a diagnostic is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Severity {
    /// The file is rejected.
    Error,
    /// The file is accepted, but something is probably not what was meant.
    Warning,
}

/// What kind of problem a diagnostic reports.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum DiagnosticKind {
    /// The text does not follow the grammar.
    Syntax,
    /// A feature is used but never declared.
    UnknownFeature,
    /// A feature names a template that is never declared.
    UnknownTemplate,
    /// A value is not among the values the feature declares.
    UnknownValue,
    /// A generator other than `locations` is used.
    UnknownGenerator,
    /// A feature, template or generator is given the wrong number of arguments.
    WrongArity,
    /// A variable is used where it is not bound.
    UnboundVariable,
    /// An argument of the wrong kind: a location where an object is
    /// expected (or the reverse), a constant or the value variable where
    /// the engine needs a variable bound to an object or location.
    WrongType,
    /// A declared limit of the language is exceeded (the message names it).
    Limit,
    /// A probability is outside `[0, 1]`, or the priors of one feature sum past 1.
    ProbabilityOutOfRange,
    /// A conditional prior leaves a value of its conditioning feature uncovered.
    UncoveredCase,
    /// A complex feature is defined in terms of itself, directly or not.
    RecursiveFeature,
    /// Conditional priors condition a feature on itself through others
    /// (the message spells the cycle out): the priors would not be a
    /// network the engine can evaluate.
    PriorCycle,
    /// A name is declared twice.
    Duplicate,
    /// A declaration is well formed but cannot be used as written
    /// (e.g. a prior on a complex feature, a negated complex feature).
    Invalid,
    /// Something unused or suspicious; never an error.
    Unused,
    /// Two distance bands of one sensor share some distances.
    OverlappingBands,
    /// A sensor's bands leave some distances without rates, and it has no
    /// `otherwise` case.
    UncoveredDistance,
    /// A sensor no better than chance (`fpr >= tpr`) or always undecided;
    /// never an error.
    UninformativeSensor,
}

impl DiagnosticKind {
    /// A stable kebab-case code, used in JSON output.
    pub fn code(self) -> &'static str {
        match self {
            DiagnosticKind::Syntax => "syntax",
            DiagnosticKind::UnknownFeature => "unknown-feature",
            DiagnosticKind::UnknownTemplate => "unknown-template",
            DiagnosticKind::UnknownValue => "unknown-value",
            DiagnosticKind::UnknownGenerator => "unknown-generator",
            DiagnosticKind::WrongArity => "wrong-arity",
            DiagnosticKind::UnboundVariable => "unbound-variable",
            DiagnosticKind::ProbabilityOutOfRange => "probability-out-of-range",
            DiagnosticKind::UncoveredCase => "uncovered-case",
            DiagnosticKind::RecursiveFeature => "recursive-feature",
            DiagnosticKind::PriorCycle => "prior-cycle",
            DiagnosticKind::Duplicate => "duplicate",
            DiagnosticKind::Invalid => "invalid",
            DiagnosticKind::Unused => "unused",
            DiagnosticKind::OverlappingBands => "overlapping-bands",
            DiagnosticKind::UncoveredDistance => "uncovered-distance",
            DiagnosticKind::UninformativeSensor => "uninformative-sensor",
            DiagnosticKind::WrongType => "wrong-type",
            DiagnosticKind::Limit => "limit",
        }
    }
}

/// One problem found in a source text.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    /// Error or warning.
    pub severity: Severity,
    /// The kind of problem.
    pub kind: DiagnosticKind,
    /// One sentence saying what is wrong, e.g. "unknown feature `colour`".
    pub message: String,
    /// The primary location.
    pub span: Span,
    /// Secondary locations with a short note each (e.g. "first declared here").
    pub labels: Vec<(Span, String)>,
    /// A hint on how to fix it, if there is a useful one.
    pub help: Option<String>,
}

impl Diagnostic {
    /// An error of `kind` at `span`.
    pub fn error(kind: DiagnosticKind, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Error,
            kind,
            message: message.into(),
            span,
            labels: Vec::new(),
            help: None,
        }
    }

    /// A warning of `kind` at `span`.
    pub fn warning(kind: DiagnosticKind, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(kind, span, message)
        }
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, note: impl Into<String>) -> Diagnostic {
        self.labels.push((span, note.into()));
        self
    }

    /// Adds a help line.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// Whether this diagnostic rejects the file.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Keeps the first [`MAX_DIAGNOSTICS`] of `diags`, in their order, and when
/// there were more ends the list with one `limit` diagnostic, at the first
/// one left out, saying how many (and how many of them errors). It is an
/// error when any diagnostic was, so a capped list fails exactly when the
/// full one would, and a warning otherwise.
pub(crate) fn cap(diags: &mut Vec<Diagnostic>) {
    if diags.len() <= MAX_DIAGNOSTICS {
        return;
    }
    let any_error = diags.iter().any(Diagnostic::is_error);
    let hidden = &diags[MAX_DIAGNOSTICS..];
    let errors = hidden.iter().filter(|d| d.is_error()).count();
    let message = format!(
        "{} more diagnostics ({errors} of them errors) not shown: past the limit of {MAX_DIAGNOSTICS} (MAX_DIAGNOSTICS)",
        hidden.len()
    );
    let span = hidden[0].span;
    diags.truncate(MAX_DIAGNOSTICS);
    diags.push(if any_error {
        Diagnostic::error(DiagnosticKind::Limit, span, message)
    } else {
        Diagnostic::warning(DiagnosticKind::Limit, span, message)
    });
}
