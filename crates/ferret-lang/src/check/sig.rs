//! The plain facts the resolution works on: each feature's signature, the
//! kind of each bound variable, the variables in scope and the values
//! asked of valued complex features. Below every other checking module.

use crate::ast::Span;
use crate::model;

/// The name of the generator over perceived objects (`objects(CLASS)`),
/// whose variable is an object; every other generator yields locations.
pub(super) const OBJECTS: &str = "objects";

/// What the engine binds a variable to, from a parameter's type: a
/// `location` is an observation location, any other type an object.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ArgKind {
    Object,
    Location,
}

impl ArgKind {
    /// The kind of a parameter declared with type `ty`.
    pub fn of_type(ty: &str) -> ArgKind {
        if ty == "location" {
            ArgKind::Location
        } else {
            ArgKind::Object
        }
    }

    pub(super) fn word(self) -> &'static str {
        match self {
            ArgKind::Object => "an object",
            ArgKind::Location => "a location",
        }
    }
}
/// What an expression needs to know about a feature.
pub(super) struct Sig {
    pub name: String,
    /// The kind of each parameter, in order.
    pub params: Vec<ArgKind>,
    pub kind: SigKind,
    /// Where the feature's name is declared, when known.
    pub decl: Option<Span>,
}

/// Simple (with its values) or complex (with or without a value parameter).
pub(super) enum SigKind {
    Simple { values: Vec<String>, boolean: bool },
    Complex { value_param: Option<String> },
}

impl Sig {
    /// The signature of a feature of a checked domain.
    pub fn of(f: &model::Feature) -> Sig {
        let kind = match &f.kind {
            model::FeatureKind::Simple(s) => SigKind::Simple {
                values: s.values.clone(),
                boolean: s.boolean,
            },
            model::FeatureKind::Complex(c) => SigKind::Complex {
                value_param: c.value_param.clone(),
            },
        };
        Sig {
            name: f.name.clone(),
            params: f.params.iter().map(|p| ArgKind::of_type(&p.ty)).collect(),
            kind,
            decl: None,
        }
    }
}

/// The variables bound at a point of an expression.
pub(super) struct Scope {
    /// Bound variables with their kinds, in binding order (parameters, then
    /// generator variables).
    pub vars: Vec<(String, ArgKind)>,
    /// The value variable of the complex feature being defined, if any.
    pub value_param: Option<String>,
}

impl Scope {
    pub(super) fn all(&self) -> Vec<String> {
        let mut all: Vec<String> = self.vars.iter().map(|(v, _)| v.clone()).collect();
        all.extend(self.value_param.iter().cloned());
        all
    }

    pub(super) fn binds(&self, v: &str) -> bool {
        self.kind(v).is_some() || self.value_param.as_deref() == Some(v)
    }

    /// The kind of the innermost binding of `v`, unless it is the value variable.
    pub(super) fn kind(&self, v: &str) -> Option<ArgKind> {
        self.vars
            .iter()
            .rev()
            .find(|(b, _)| b == v)
            .map(|(_, k)| *k)
    }
}

/// A symbol value asked of a valued complex feature; checked once the
/// values each valued complex feature accepts are known ([`value_domains`]).
pub(super) struct Pending {
    pub feature: usize,
    pub value: String,
    pub span: Span,
}
