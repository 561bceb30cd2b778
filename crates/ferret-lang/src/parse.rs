//! Parsing source text into an [`crate::ast::File`]. (owned by the parser work)
use crate::ast;
use crate::diag::Diagnostic;

/// Parses a whole domain file.
pub fn parse(_src: &str) -> Result<ast::File, Vec<Diagnostic>> {
    todo!()
}

/// Parses a query alone, such as `find(object(?x)):(<marked(?x)>)`; a trailing `.` is allowed.
pub fn parse_query(_src: &str) -> Result<ast::Query, Vec<Diagnostic>> {
    todo!()
}
