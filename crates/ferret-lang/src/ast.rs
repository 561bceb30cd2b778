//! The syntax tree of a domain file, exactly as written.
//!
//! The tree keeps every construct the printer needs to write the file back
//! ([`crate::print`]), and a [`Span`] on each node for diagnostics. Names are
//! not resolved here: that is the job of [`crate::check`], which turns a
//! [`File`] into a [`crate::Domain`].

use std::fmt;

/// A byte range `start..end` in the source text.
///
/// Spans are location metadata: they never take part in equality, so that a
/// tree printed and parsed again compares equal to the original
/// (`parse(print(ast)) == ast`).
#[derive(Clone, Copy, Default, Eq)]
pub struct Span {
    /// Byte offset of the first byte.
    pub start: usize,
    /// Byte offset one past the last byte.
    pub end: usize,
}

impl Span {
    /// The span `start..end`.
    pub fn new(start: usize, end: usize) -> Span {
        Span { start, end }
    }
}

impl PartialEq for Span {
    fn eq(&self, _other: &Span) -> bool {
        // Why: spans are metadata, see the type's documentation.
        true
    }
}

impl std::hash::Hash for Span {
    fn hash<H: std::hash::Hasher>(&self, _state: &mut H) {
        // Consistent with `PartialEq`: every span is equal to every other.
    }
}

impl fmt::Debug for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}..{}", self.start, self.end)
    }
}

/// A whole domain file: a sequence of items in source order.
#[derive(Clone, Debug, PartialEq)]
pub struct File {
    /// The items, in the order they were written.
    pub items: Vec<Item>,
}

/// One top-level declaration.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `domain NAME;`
    Domain(DomainDecl),
    /// An observation-action template in the paper's syntax:
    /// `smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }`.
    Template(TemplateDecl),
    /// `feature ...;`: a simple or a complex feature.
    Feature(FeatureDecl),
    /// `prior ...;`: the prior of a simple feature's value.
    Prior(PriorDecl),
    /// `prior in-sector(?x, SECTOR) ...;`: how likely the object sought is
    /// in a map sector (a where-prior), which guides exploration.
    WherePrior(WherePriorDecl),
    /// `cost ACTION = NUMBER;`: the cost of one robot action.
    Cost(CostDecl),
    /// `query NAME = find(...):(...);`: a named query.
    Query(QueryDecl),
    /// `sensor TEMPLATE { tpr: ..., fpr: ..., undecided: ... };`: how
    /// reliable the readings of an observation-action template are.
    Sensor(SensorDecl),
    /// `target unique;` or `target independent;`: whether the candidates
    /// are independent or exactly one object in the world matches.
    Target(TargetDecl),
}

/// An identifier such as `smell-of`, `garbage-can` or `object`.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    /// The identifier as written.
    pub text: String,
    /// Where it was written.
    pub span: Span,
}

/// A variable such as `?obj`.
#[derive(Clone, Debug, PartialEq)]
pub struct Var {
    /// The name without the leading `?`.
    pub name: String,
    /// Where it was written, `?` included.
    pub span: Span,
}

/// A number literal such as `0.5` or `3`.
#[derive(Clone, Debug, PartialEq)]
pub struct Number {
    /// The value. Literals are non-negative decimals: never NaN or infinite.
    pub value: f64,
    /// Where it was written.
    pub span: Span,
}

/// A typed parameter `?obj : object`.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The variable.
    pub var: Var,
    /// Its type, e.g. `object` or `location`.
    pub ty: Name,
}

/// An argument: a variable, a symbol or a number.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// `?x`
    Var(Var),
    /// `cup`, `gb-1`
    Symbol(Name),
    /// `3`, `0.5`
    Number(Number),
}

/// A call-like form `name(arg, ...)`: a robot action in a template, a
/// template reference in a feature, or a generator in a quantified expression.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The called name.
    pub name: Name,
    /// The arguments; possibly empty.
    pub args: Vec<Term>,
    /// The whole form.
    pub span: Span,
}

/// `domain NAME;`
#[derive(Clone, Debug, PartialEq)]
pub struct DomainDecl {
    /// The domain's name.
    pub name: Name,
    /// The whole item.
    pub span: Span,
}

/// `NAME(params){ robot-actions: (a1; a2; ...) }`
#[derive(Clone, Debug, PartialEq)]
pub struct TemplateDecl {
    /// The template's name, e.g. `smell-of`.
    pub name: Name,
    /// Its parameters; at least one.
    pub params: Vec<Param>,
    /// The robot actions, executed in order; at least one.
    pub actions: Vec<Call>,
    /// The whole item.
    pub span: Span,
}

/// `feature NAME(params) ...;`
#[derive(Clone, Debug, PartialEq)]
pub struct FeatureDecl {
    /// The feature's name, e.g. `shape`.
    pub name: Name,
    /// Its parameters; at least one (the object).
    pub params: Vec<Param>,
    /// What the feature is.
    pub body: FeatureBody,
    /// The whole item.
    pub span: Span,
}

/// The two kinds of feature.
#[derive(Clone, Debug, PartialEq)]
pub enum FeatureBody {
    /// `feature shape(?x : object) : {cup, box} by look-at(?x);`
    /// A simple feature, checked by instantiating a template.
    Simple {
        /// The values it can take; `None` for a boolean feature.
        values: Option<Vec<Name>>,
        /// The observation-action template and its arguments.
        by: Call,
    },
    /// `feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);`
    /// A complex feature: an expression over other features.
    Complex {
        /// The value variable bound by a query atom's value (`?v` above);
        /// `None` for a boolean complex feature.
        value: Option<Var>,
        /// The defining expression.
        expr: Expr,
    },
}

/// `and` or `or`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Junction {
    /// Holds when every sub-feature holds.
    And,
    /// Holds when at least one sub-feature holds.
    Or,
}

/// A feature expression, as in queries and complex feature bodies.
#[derive(Clone, Debug, PartialEq)]
pub enum Expr {
    /// `<shape(?x) = cup>` or `<marked(?x)>`.
    Atom(Atom),
    /// `(and e1, e2, ...)`, `(or e1, ...)`, or `(e)`: parentheses around one
    /// expression (the paper writes `(<marked(?x)>)`).
    Group {
        /// The junction; `None` only for plain parentheses around exactly one item.
        op: Option<Junction>,
        /// The sub-expressions; exactly one when `op` is `None`, at least one otherwise.
        items: Vec<Expr>,
        /// The whole group.
        span: Span,
    },
    /// `(or for ?l in locations(?x, 3) : <observed-mark(?x, ?l)>)`: the
    /// junction of `body` over bindings of `var` generated at run time.
    Each {
        /// The junction that combines the instances.
        op: Junction,
        /// The bound variable.
        var: Var,
        /// The generator, e.g. `locations(?x)` or `locations(?x, 3)`.
        generator: Call,
        /// The expression instantiated once per binding.
        body: Box<Expr>,
        /// The whole form.
        span: Span,
    },
}

/// `<feature(args) = value>`; a value left out means `true`.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The feature.
    pub feature: Name,
    /// Its arguments.
    pub args: Vec<Term>,
    /// The required value, if written.
    pub value: Option<Term>,
    /// The whole atom, angle brackets included.
    pub span: Span,
}

/// `prior FEATURE(?vars) [= VALUE] : P;` or
/// `prior FEATURE(?vars) [= VALUE] given OTHER(?vars) { v1: p1, ..., otherwise: p };`
/// or, on several facts, `... given A(?vars), B(?vars) { (a1, b1): p1, ..., otherwise: p };`
#[derive(Clone, Debug, PartialEq)]
pub struct PriorDecl {
    /// The simple feature whose value the prior is about.
    pub feature: Name,
    /// The feature's arguments, all variables.
    pub args: Vec<Var>,
    /// The value; `None` means `true`.
    pub value: Option<Name>,
    /// The probability or the table of conditional probabilities.
    pub body: PriorBody,
    /// The whole item.
    pub span: Span,
}

/// The built-in name of where-priors, `prior in-sector(?x, kitchen) ...;`:
/// no feature may take it.
pub const IN_SECTOR: &str = "in-sector";

/// `prior in-sector(?x, SECTOR) : P;` or
/// `prior in-sector(?x, SECTOR) given FEATURE(?x) { v1: p1, ..., otherwise: p };`:
/// the probability that the object sought lies in sector `SECTOR`,
/// possibly given the value of one of its features.
#[derive(Clone, Debug, PartialEq)]
pub struct WherePriorDecl {
    /// The object variable.
    pub var: Var,
    /// The sector: a symbol, resolved at run time against the sectors the
    /// robot perceives (sectors are not declared in a domain).
    pub sector: Name,
    /// The probability or the table of conditional probabilities.
    pub body: PriorBody,
    /// The word `in-sector`.
    pub keyword: Span,
    /// The whole item.
    pub span: Span,
}

/// The right-hand side of a prior.
#[derive(Clone, Debug, PartialEq)]
pub enum PriorBody {
    /// `: 0.5`
    Fixed(Number),
    /// `given shape(?x) { cup: 0.8, garbage-can: 0.3, otherwise: 0.1 }` or
    /// `given shape(?x), content(?x) { (cup, tea): 0.6, otherwise: 0.05 }`
    Given {
        /// The facts the prior is conditioned on, at least one.
        on: Vec<Condition>,
        /// One probability per joint value of `on`.
        cases: Vec<PriorCase>,
    },
}

/// `shape(?x)` after `given`: one conditioning fact.
#[derive(Clone, Debug, PartialEq)]
pub struct Condition {
    /// The simple feature conditioned on.
    pub feature: Name,
    /// Its arguments, all variables of the prior.
    pub args: Vec<Var>,
}

/// `cup: 0.8`, `(cup, tea): 0.6` or `otherwise: 0.1` in a conditional prior.
#[derive(Clone, Debug, PartialEq)]
pub struct PriorCase {
    /// The value of each conditioning fact, in order (one value is written
    /// bare, several in parentheses); `None` for `otherwise`.
    pub values: Option<Vec<Name>>,
    /// The probability in that case.
    pub p: Number,
    /// The whole case.
    pub span: Span,
}

/// `cost ACTION = NUMBER;`
#[derive(Clone, Debug, PartialEq)]
pub struct CostDecl {
    /// The robot action, e.g. `approach`.
    pub action: Name,
    /// Its cost, in the domain's cost unit (seconds, say).
    pub cost: Number,
    /// The whole item.
    pub span: Span,
}

/// `query NAME = find(object(?x)):(...);`
#[derive(Clone, Debug, PartialEq)]
pub struct QueryDecl {
    /// The query's name.
    pub name: Name,
    /// The query itself.
    pub query: Query,
    /// The whole item.
    pub span: Span,
}

/// `find(CLASS(?x)):(EXPR)`, the paper's query syntax.
#[derive(Clone, Debug, PartialEq)]
pub struct Query {
    /// The class of object sought; `object` matches any class.
    pub class: Name,
    /// The variable naming the sought object.
    pub var: Var,
    /// The description. The paper always writes a parenthesised form:
    /// `(and ...)` or `(<marked(?x)>)`.
    pub body: Expr,
    /// The whole query.
    pub span: Span,
}

/// `target unique;` or `target independent;`
#[derive(Clone, Debug, PartialEq)]
pub struct TargetDecl {
    /// The word after `target`.
    pub kind: TargetKind,
    /// Where the word was written.
    pub kind_span: Span,
    /// The whole item.
    pub span: Span,
}

/// The word of a `target` item.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TargetKind {
    /// `independent`: any object that matches will do (the paper's search).
    Independent,
    /// `unique`: exactly one object in the world matches.
    Unique,
}

impl TargetKind {
    /// The word as written in a domain file: `independent` or `unique`.
    pub fn word(self) -> &'static str {
        match self {
            TargetKind::Independent => "independent",
            TargetKind::Unique => "unique",
        }
    }
}

/// `sensor TEMPLATE { tpr: P, fpr: P[, undecided: P] };` or
/// `sensor TEMPLATE { when BAND { ... }, ..., otherwise { ... } };`
#[derive(Clone, Debug, PartialEq)]
pub struct SensorDecl {
    /// The observation-action template whose readings are described.
    pub template: Name,
    /// The rates, fixed or by distance band.
    pub body: SensorBody,
    /// The whole item.
    pub span: Span,
}

/// The right-hand side of a sensor declaration.
#[derive(Clone, Debug, PartialEq)]
pub enum SensorBody {
    /// `{ tpr: 0.9, fpr: 0.05, undecided: 0.1 }`: the same rates everywhere.
    Fixed(RatesDecl),
    /// `{ when distance <= 0.6 { ... }, otherwise { ... } }`: rates by
    /// distance band; at least one case.
    Bands(Vec<SensorCase>),
}

/// `when BAND { rates }` or `otherwise { rates }`.
#[derive(Clone, Debug, PartialEq)]
pub struct SensorCase {
    /// The band; `None` for `otherwise`.
    pub band: Option<BandDecl>,
    /// The rates in that band.
    pub rates: RatesDecl,
    /// The whole case.
    pub span: Span,
}

/// A distance band: `distance <= 0.6`, `distance > 2`, `0.6 < distance <= 2`.
///
/// At least one bound is present in a tree the parser produced.
#[derive(Clone, Debug, PartialEq)]
pub struct BandDecl {
    /// The lower bound, written `L < distance`, `L <= distance`,
    /// `distance > L` or `distance >= L`.
    pub lower: Option<BoundDecl>,
    /// The upper bound, written `distance < U` or `distance <= U`.
    pub upper: Option<BoundDecl>,
    /// The whole condition, from its first to its last token.
    pub span: Span,
}

/// One bound of a band, in metres.
#[derive(Clone, Debug, PartialEq)]
pub struct BoundDecl {
    /// The distance in metres.
    pub metres: Number,
    /// Whether the bound itself is in the band (`<=`, `>=`) or not (`<`, `>`).
    pub inclusive: bool,
}

/// `{ tpr: 0.9, fpr: 0.05, undecided: 0.1 }`; the fields may come in any
/// order, and are printed in this one.
#[derive(Clone, Debug, PartialEq)]
pub struct RatesDecl {
    /// `tpr: P`, required.
    pub tpr: Number,
    /// `fpr: P`, required.
    pub fpr: Number,
    /// `undecided: P`; 0 when left out.
    pub undecided: Option<Number>,
    /// From `{` to `}`.
    pub span: Span,
}
