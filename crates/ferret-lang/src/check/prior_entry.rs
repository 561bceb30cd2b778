//! A checked `prior` item, as the resolution of priors and their filling
//! both see it (plain data, below both).

use super::sig::{Sig, SigKind};
use crate::ast;
use crate::model::GivenPrior;

/// One checked `prior` item.
pub(super) struct Entry<'a> {
    pub(super) decl: &'a ast::PriorDecl,
    pub(super) feature: usize,
    /// Index of the value in the feature's values (for a boolean feature
    /// always the `true` entry).
    pub(super) value: usize,
    /// A boolean feature's `= false` prior: the `true` entry is its complement.
    pub(super) negated: bool,
    /// `None` when the right-hand side has an error.
    pub(super) body: Option<Body>,
}

pub(super) enum Body {
    Fixed(f64),
    Given(GivenPrior),
}

pub(super) fn simple_values(sig: &Sig) -> Option<(&[String], bool)> {
    match &sig.kind {
        SigKind::Simple { values, boolean } => Some((values, *boolean)),
        SigKind::Complex { .. } => None,
    }
}
