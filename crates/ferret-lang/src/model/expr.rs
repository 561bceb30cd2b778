//! Feature expressions and queries in resolved form.

use super::ids::{FeatureId, Term};

/// `and` or `or`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Junction {
    /// Conjunction.
    And,
    /// Disjunction.
    Or,
}

/// A resolved feature expression. Plain parentheses are gone.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `<f(args) = value>`.
    Atom(Atom),
    /// A conjunction or disjunction of at least one sub-expression.
    Junction(Junction, Vec<Expr>),
    /// A junction over bindings generated at run time.
    Each(Each),
}

/// `<f(args) = value>`, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The feature.
    pub(crate) feature: FeatureId,
    /// Its arguments, one per parameter.
    pub(crate) args: Vec<Term>,
    /// The required value: a symbol (`true` when left out) or, inside a
    /// valued complex feature, its value variable. For a simple feature a
    /// symbol value is one of its values; a complex feature without a value
    /// parameter is only ever asked for `true`.
    pub(crate) value: Term,
}

impl Atom {
    /// The feature.
    pub fn feature(&self) -> FeatureId {
        self.feature
    }

    /// Its arguments, one per parameter.
    pub fn args(&self) -> &[Term] {
        &self.args
    }

    /// The required value.
    pub fn value(&self) -> &Term {
        &self.value
    }
}

/// `(or for ?l in locations(?x, 3) : body)` or
/// `(or for ?y in objects(table) : body)`, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Each {
    /// How the instances combine.
    pub(crate) junction: Junction,
    /// The bound variable's name.
    pub(crate) var: String,
    /// Where the bindings come from.
    pub(crate) generator: Generator,
    /// The instantiated expression.
    pub(crate) body: Box<Expr>,
}

impl Each {
    /// How the instances combine.
    pub fn junction(&self) -> Junction {
        self.junction
    }

    /// The bound variable's name.
    pub fn var(&self) -> &str {
        &self.var
    }

    /// Where the bindings come from.
    pub fn generator(&self) -> &Generator {
        &self.generator
    }

    /// The instantiated expression.
    pub fn body(&self) -> &Expr {
        &self.body
    }
}

/// A run-time binding generator.
#[derive(Clone, Debug, PartialEq)]
pub enum Generator {
    /// `locations(?x)` / `locations(?x, N)`: N observation locations around
    /// the object bound to the variable `around`, determined when the object
    /// is perceived.
    Locations {
        /// The object variable.
        around: String,
        /// How many locations; [`crate::model::DEFAULT_LOCATIONS`] when not written.
        count: u32,
    },
    /// `objects(CLASS)` / `objects()`: every perceived object of a class
    /// (`None`: of any class), except those already bound to an object
    /// variable where the generator stands (the candidate itself, the
    /// feature's parameters, enclosing generators' objects), so that a
    /// relation never relates an object to itself. The set grows while the
    /// search runs: the engine adds one instance of the body for each new
    /// object it perceives.
    Objects {
        /// The class the objects must have; `None` for `objects()` or
        /// `objects(object)`.
        class: Option<String>,
    },
}

impl Generator {
    /// Whether the generated variable is an object (else a location).
    pub fn yields_objects(&self) -> bool {
        matches!(self, Generator::Objects { .. })
    }
}

/// A named query, `find(class(?var)):(body)`.
///
/// Only a [`crate::Domain`] mints one ([`crate::Domain::query`], [`crate::Domain::parse_query`]),
/// checked against it; one cannot be built or edited by hand:
///
/// ```compile_fail
/// let domain = ferret_lang::Domain::parse(
///     "v(?o : object){ robot-actions: (look(?o)) }
///      feature f(?x : object) by v(?x); query q = find(object(?x)):(<f(?x)>).",
/// ).unwrap();
/// let mut q = domain.query("q").unwrap().clone();
/// q.class = "box".into(); // private: a checked query cannot be edited
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The query's name (`query NAME = ...`); `"query"` for a query parsed alone.
    pub(crate) name: String,
    /// The class sought; `object` matches every class.
    pub(crate) class: String,
    /// The object variable.
    pub(crate) var: String,
    /// The description, whose only free variable is `var`.
    pub(crate) body: Expr,
    /// The fingerprint of the domain that checked it (see [`crate::Domain::owns`]).
    pub(crate) fingerprint: u64,
}

impl Query {
    /// The query's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The class sought; `object` matches every class.
    pub fn class(&self) -> &str {
        &self.class
    }

    /// The object variable.
    pub fn var(&self) -> &str {
        &self.var
    }

    /// The description, whose only free variable is [`Query::var`].
    pub fn body(&self) -> &Expr {
        &self.body
    }
}
