//! Static checks and name resolution: [`crate::ast::File`] to [`crate::Domain`]. (owned by the checker work)
use crate::ast;
use crate::diag::Diagnostic;
use crate::model::Domain;

/// Checks a parsed file and resolves it into a [`Domain`].
///
/// Returns the domain when there is no error, and every diagnostic found
/// (warnings included) either way.
pub fn check(_file: &ast::File) -> (Option<Domain>, Vec<Diagnostic>) {
    todo!()
}
