//! The description language of ferret.
//!
//! PLACEHOLDER: crate docs are written when the parser and checker land.
#![deny(missing_docs)]

pub mod ast;
pub mod diag;
pub mod model;
mod check;
mod parse;
mod print;
mod render;

pub use check::check;
pub use diag::{Diagnostic, DiagnosticKind, Severity};
pub use model::Domain;
pub use parse::{parse, parse_query};
pub use print::{print, print_expr, print_query};
pub use render::line_col;
