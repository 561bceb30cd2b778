//! Printing an [`crate::ast::File`] back to source text. (owned by the parser work)
use crate::ast;

/// Prints a file so that `parse(&print(&file)) == Ok(file)`.
pub fn print(_file: &ast::File) -> String {
    todo!()
}
