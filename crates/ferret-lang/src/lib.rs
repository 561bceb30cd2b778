//! The description language of ferret: queries, observation-action
//! templates and domain files.
//!
//! The principal type is [`Domain`]: a checked, resolved domain that the
//! engine (`ferret-core`) consumes. It is made from text in two stages, each
//! of which reports every problem it finds as a [`Diagnostic`] instead of
//! stopping at the first:
//!
//! - [`parse`] turns a domain file into the syntax tree of [`ast`], with byte
//!   spans on every node; [`print()`] writes a tree back
//!   (`parse(&print(&ast)) == Ok(ast)`);
//! - [`check`] resolves names and runs the static checks (unknown feature or
//!   template, wrong arity, unbound variable, an argument of the wrong kind,
//!   probability outside [0, 1], uncovered conditional prior, recursive
//!   complex feature, overlapping or uncovered sensor bands, a limit of
//!   [`limits`] exceeded, ...), giving a
//!   [`Domain`] (see [`model`]; [`Domain::sensor`] gives a template's sensor
//!   model, perfect unless the file declares one, and [`Domain::target`]
//!   whether the candidates are independent or exactly one object matches,
//!   `target unique;`, and [`Domain::where_priors`] where the object sought
//!   is likely to be, `prior in-sector(?x, kitchen) ...;`).
//!
//! [`Diagnostic::render`] shows a diagnostic as `file:line:col` with the
//! offending line; [`Diagnostic::to_json`] is the machine-readable form. The
//! language itself is documented in `docs/language.md`.
//!
//! ```
//! use ferret_lang::{Domain, model::Expr};
//!
//! let domain = Domain::parse(r#"
//!     smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
//!     feature shape(?x : object) : {cup, garbage-can} by look(?x);
//!     look(?obj : object){ robot-actions: (look-at(?obj)) }
//!     feature smell(?x : object) : {ethanol, none} by smell-of(?x);
//!     prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3 };
//!     query q = find(object(?x)):(and <shape(?x) = cup>, <smell(?x) = ethanol>).
//! "#).expect("the domain checks");
//! let q = domain.query("q").unwrap();
//! assert!(matches!(q.body(), Expr::Junction(_, items) if items.len() == 2));
//!
//! // A mistake is reported with its place and a reason.
//! let src = "query q = find(object(?x)):(<colour(?x) = red>).";
//! let errors = Domain::parse(src).unwrap_err();
//! let text = errors[0].render("q.fer", src);
//! assert!(text.starts_with("q.fer:1:30: error[unknown-feature]: unknown feature `colour`"));
//! ```
#![deny(missing_docs)]

pub mod ast;
mod check;
pub mod diag;
pub mod limits;
pub mod model;
mod parse;
mod print;
mod render;
mod source;

pub use check::check;
pub use diag::{Diagnostic, DiagnosticKind, Severity};
pub use limits::{
    MAX_ACTION_COST, MAX_DIAGNOSTICS, MAX_IDENTIFIER_BYTES, MAX_LOCATIONS, MAX_NESTING,
    MAX_PRIOR_CASES, MAX_SOURCE_BYTES, MAX_TREE_NODES, MAX_VALUES, MAX_WHERE_PRIORS,
};
pub use model::Domain;
pub use parse::{parse, parse_query};
pub use print::{print, print_expr, print_query};
pub use render::{SourceText, line_col};
pub use source::{SourceError, read_bounded, read_source};
