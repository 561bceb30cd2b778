//! Indices into a checked domain and arguments in resolved form: the plain
//! data every other model type refers to.

/// Index of a feature in [`crate::Domain::features`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FeatureId(pub(crate) u32);

impl FeatureId {
    /// The index into [`crate::Domain::features`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// Index of a template in [`crate::Domain::templates`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct TemplateId(pub(crate) u32);

impl TemplateId {
    /// The index into [`crate::Domain::templates`].
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// An argument in resolved form.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// A variable, by name without `?`; always bound where it appears.
    Var(String),
    /// A symbol such as `cup`.
    Symbol(String),
    /// A number.
    Number(f64),
}
