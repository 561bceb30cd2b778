//! The checked, resolved form of a domain: what the engine consumes.
//!
//! A [`Domain`] is produced only by [`crate::check`] (or [`Domain::parse`]):
//! the fields of it and of every type here are private, read through
//! accessors, so nothing else can build or change one. Every reference in it
//! is known to resolve: feature and template ids are valid indices, arities
//! match, every variable is bound and of the kind its parameter needs, every
//! probability is in `[0, 1]`, every conditional prior covers every case, no
//! complex feature is defined in terms of itself, queries nest at most
//! [`crate::MAX_NESTING`] levels, and every sensor model's bands are
//! disjoint and cover every distance. A [`Query`] is minted only by its
//! domain ([`Domain::query`], [`Domain::parse_query`]) and carries its
//! fingerprint, so the engine can tell ([`Domain::owns`]) a query of another
//! domain.

use std::collections::BTreeMap;
use std::hash::{DefaultHasher, Hash, Hasher};

mod expr;
mod ids;
mod sensor;
mod where_prior;

pub use expr::{Atom, Each, Expr, Generator, Junction, Query};
pub use ids::{FeatureId, TemplateId, Term};
pub use sensor::{Band, Bound, Rates, SensorModel, Slot};
pub use where_prior::WherePrior;

/// The value every boolean feature takes when it holds.
pub const TRUE: &str = "true";
/// The value every boolean feature takes when it does not hold.
pub const FALSE: &str = "false";

/// Observation locations generated per object when a `locations(?x)`
/// generator gives no count: 3, as in the paper's experiments.
pub const DEFAULT_LOCATIONS: u32 = 3;

/// A checked domain: templates, features with their priors, action costs and
/// named queries.
///
/// Only the checker makes one ([`crate::check`], [`Domain::parse`]), and
/// nobody changes one afterwards, so the engine may rely on what the checker
/// verified. Neither building one by hand nor editing one compiles:
///
/// ```compile_fail
/// let domain = ferret_lang::Domain::parse("domain d;").unwrap();
/// let mut copy = domain.clone();
/// copy.features.clear(); // private: a checked domain cannot be edited
/// ```
///
/// ```compile_fail
/// let domain = ferret_lang::Domain { name: None, templates: vec![], features: vec![],
///     queries: vec![], costs: Default::default(), target: Default::default(),
///     where_priors: vec![], fingerprint: 0 };
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Domain {
    /// The name from `domain NAME;`, if any.
    pub(crate) name: Option<String>,
    /// Observation-action templates, indexed by [`TemplateId`].
    pub(crate) templates: Vec<Template>,
    /// Features, indexed by [`FeatureId`], in declaration order.
    pub(crate) features: Vec<Feature>,
    /// Named queries, in declaration order.
    pub(crate) queries: Vec<Query>,
    /// Cost of each robot action that has one, by action name.
    pub(crate) costs: BTreeMap<String, f64>,
    /// Whether the candidates are independent or exactly one object matches
    /// (`target independent;` / `target unique;`); [`TargetModel::Independent`],
    /// the paper's search, when the file has no `target` item.
    pub(crate) target: TargetModel,
    /// Where the object sought is likely to be (`prior in-sector(...)`),
    /// in declaration order.
    pub(crate) where_priors: Vec<WherePrior>,
    /// A digest of the features and templates, stamped on every query this
    /// domain mints (see [`Domain::owns`]).
    pub(crate) fingerprint: u64,
}

impl Domain {
    /// The name from `domain NAME;`, if any.
    pub fn name(&self) -> Option<&str> {
        self.name.as_deref()
    }

    /// Observation-action templates, indexed by [`TemplateId`].
    pub fn templates(&self) -> &[Template] {
        &self.templates
    }

    /// Features, indexed by [`FeatureId`], in declaration order.
    pub fn features(&self) -> &[Feature] {
        &self.features
    }

    /// Named queries, in declaration order.
    pub fn queries(&self) -> &[Query] {
        &self.queries
    }

    /// Cost of each robot action that has one, by action name.
    pub fn costs(&self) -> &BTreeMap<String, f64> {
        &self.costs
    }

    /// Whether the candidates are independent or exactly one object matches.
    pub fn target(&self) -> TargetModel {
        self.target
    }

    /// The where-priors (`prior in-sector(?x, SECTOR) ...;`), in
    /// declaration order: exploration weighs them against travel. Empty
    /// when the file has none (then the nearest sector is explored first).
    pub fn where_priors(&self) -> &[WherePrior] {
        &self.where_priors
    }

    /// Whether `query` was checked against this domain, or one with the same
    /// features and templates: only then do its feature ids mean the same
    /// features here. The engine refuses a query this does not hold for.
    ///
    /// ```
    /// use ferret_lang::Domain;
    /// let a = Domain::parse("v(?o : object){ robot-actions: (look(?o)) }
    ///     feature f(?x : object) by v(?x); query q = find(object(?x)):(<f(?x)>).").unwrap();
    /// let b = Domain::parse("v(?o : object){ robot-actions: (look(?o)) }
    ///     feature g(?x : object) by v(?x);").unwrap();
    /// let q = a.query("q").unwrap();
    /// assert!(a.owns(q));
    /// assert!(!b.owns(q));
    /// ```
    pub fn owns(&self, query: &Query) -> bool {
        query.fingerprint == self.fingerprint
    }

    /// The feature called `name`.
    pub fn feature_id(&self, name: &str) -> Option<FeatureId> {
        self.features
            .iter()
            .position(|f| f.name == name)
            .map(|i| FeatureId(i as u32))
    }

    /// The feature with id `id`.
    ///
    /// # Panics
    /// If `id` does not come from this domain.
    pub fn feature(&self, id: FeatureId) -> &Feature {
        &self.features[id.0 as usize]
    }

    /// The template with id `id`.
    ///
    /// # Panics
    /// If `id` does not come from this domain.
    pub fn template(&self, id: TemplateId) -> &Template {
        &self.templates[id.0 as usize]
    }

    /// The template called `name`.
    pub fn template_id(&self, name: &str) -> Option<TemplateId> {
        self.templates
            .iter()
            .position(|t| t.name == name)
            .map(|i| TemplateId(i as u32))
    }

    /// The sensor model of template `id`: its declared one, else
    /// [`SensorModel::PERFECT`] (the paper's behaviour).
    ///
    /// # Panics
    /// If `id` does not come from this domain.
    pub fn sensor(&self, id: TemplateId) -> &SensorModel {
        static PERFECT: SensorModel = SensorModel::PERFECT;
        self.template(id).sensor.as_ref().unwrap_or(&PERFECT)
    }

    /// The query called `name`.
    pub fn query(&self, name: &str) -> Option<&Query> {
        self.queries.iter().find(|q| q.name == name)
    }

    /// The cost of robot action `action`: its declared cost, else 0.
    pub fn cost(&self, action: &str) -> f64 {
        self.costs.get(action).copied().unwrap_or(0.0)
    }
}

/// What the search assumes about how many objects match the query
/// (`target independent;` or `target unique;`).
///
/// Let P_i be the probability, under the priors and what has been observed,
/// that candidate i matches the query, each candidate on its own.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TargetModel {
    /// The candidates are independent: each matches with its own P_i, and
    /// any number of them may match; the search is for any one that does.
    /// This is the paper's model, and the default.
    #[default]
    Independent,
    /// Exactly one object in the world matches: the probability that
    /// candidate i is the target is its match odds o_i = P_i / (1 − P_i)
    /// normalised over the live candidates, o_i / Σ_j o_j. That is the
    /// independent model conditioned on exactly one match (Blackwell's
    /// unique-target search); a candidate perceived later joins the sum,
    /// and one known to match (P_i = 1) is the target.
    Unique,
}

/// An observation-action template:
/// `smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }`.
#[derive(Clone, Debug, PartialEq)]
pub struct Template {
    /// The template's name.
    pub(crate) name: String,
    /// Its parameters.
    pub(crate) params: Vec<Param>,
    /// The robot actions, in execution order; every variable is a parameter.
    pub(crate) actions: Vec<ActionPattern>,
    /// The declared sensor model (`sensor NAME { ... };`); `None` means
    /// perfect: see [`Domain::sensor`].
    pub(crate) sensor: Option<SensorModel>,
}

impl Template {
    /// The template's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its parameters.
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// The robot actions, in execution order.
    pub fn actions(&self) -> &[ActionPattern] {
        &self.actions
    }

    /// The declared sensor model; `None` means perfect (see [`Domain::sensor`]).
    pub fn sensor(&self) -> Option<&SensorModel> {
        self.sensor.as_ref()
    }
}

/// A typed parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The variable's name, without `?`.
    pub(crate) name: String,
    /// The type, e.g. `object` or `location`.
    pub(crate) ty: String,
}

impl Param {
    /// The variable's name, without `?`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The type, e.g. `object` or `location`.
    pub fn ty(&self) -> &str {
        &self.ty
    }
}

/// One robot action of a template, e.g. `approach(?obj)`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActionPattern {
    /// The primitive robot action.
    pub(crate) name: String,
    /// Its arguments; variables are template parameters.
    pub(crate) args: Vec<Term>,
}

impl ActionPattern {
    /// The primitive robot action.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its arguments; variables are template parameters.
    pub fn args(&self) -> &[Term] {
        &self.args
    }
}

/// A feature: simple (checked by a template) or complex (an expression).
#[derive(Clone, Debug, PartialEq)]
pub struct Feature {
    /// The feature's name.
    pub(crate) name: String,
    /// Its parameters; the first is the object the feature is about.
    pub(crate) params: Vec<Param>,
    /// Simple or complex.
    pub(crate) kind: FeatureKind,
}

impl Feature {
    /// The feature's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Its parameters; the first is the object the feature is about.
    pub fn params(&self) -> &[Param] {
        &self.params
    }

    /// Simple or complex.
    pub fn kind(&self) -> &FeatureKind {
        &self.kind
    }
}

/// The two kinds of feature.
#[derive(Clone, Debug, PartialEq)]
pub enum FeatureKind {
    /// Checked in the world by an observation action.
    Simple(SimpleFeature),
    /// An `and` / `or` of other features.
    Complex(ComplexFeature),
}

/// A simple feature.
#[derive(Clone, Debug, PartialEq)]
pub struct SimpleFeature {
    /// The values it can take. For a boolean feature exactly
    /// `[TRUE, FALSE]`, in that order.
    pub(crate) values: Vec<String>,
    /// Whether the feature was declared boolean (no value list).
    pub(crate) boolean: bool,
    /// The template that checks it.
    pub(crate) template: TemplateId,
    /// The template's arguments; variables are the feature's parameters.
    pub(crate) template_args: Vec<Term>,
    /// The prior of each value, index for index with `values`.
    pub(crate) priors: Vec<ValuePrior>,
}

impl SimpleFeature {
    /// The values it can take; for a boolean feature `[TRUE, FALSE]`.
    pub fn values(&self) -> &[String] {
        &self.values
    }

    /// Whether the feature was declared boolean (no value list).
    pub fn boolean(&self) -> bool {
        self.boolean
    }

    /// The template that checks it.
    pub fn template(&self) -> TemplateId {
        self.template
    }

    /// The template's arguments; variables are the feature's parameters.
    pub fn template_args(&self) -> &[Term] {
        &self.template_args
    }

    /// The prior of each value, index for index with [`SimpleFeature::values`].
    pub fn priors(&self) -> &[ValuePrior] {
        &self.priors
    }

    /// Index of `value` in [`SimpleFeature::values`].
    pub fn value_index(&self, value: &str) -> Option<usize> {
        self.values.iter().position(|v| v == value)
    }
}

/// The prior probability that a simple feature takes one value.
///
/// The checker fills one entry per value: values without a declared prior
/// share what the declared priors leave, equally (for a boolean feature
/// without any prior: 1/2 each). When the declared conditional priors of a
/// feature are all conditioned on the same feature, the share is computed
/// case by case (a [`ValuePrior::Given`]), so that every case sums to 1;
/// otherwise it is what the unconditional ones leave. Every conditional
/// prior of one feature names the same conditioning facts. For a boolean feature
/// the `false` entry is always the complement of the `true` entry.
#[derive(Clone, Debug, PartialEq)]
pub enum ValuePrior {
    /// An unconditional probability.
    Fixed(f64),
    /// A probability conditioned on other simple features (one or several).
    Given(GivenPrior),
}

/// `given shape(?x) { cup: 0.8, otherwise: 0.1 }` or
/// `given shape(?x), content(?x) { (cup, tea): 0.6, otherwise: 0.05 }`, resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct GivenPrior {
    /// The conditioning facts, in the order written: simple features of
    /// the same object(s), themselves possibly conditioned (a chain), never
    /// back on the conditioned feature (the checker refuses cycles).
    pub(crate) on: Vec<Condition>,
    /// The probability for each joint value of the conditioning facts
    /// (`otherwise` already spread over the missing ones), row-major: the
    /// last conditioning fact's value varies fastest (see [`GivenPrior::case`]).
    pub(crate) cases: Vec<f64>,
}

/// One conditioning fact of a [`GivenPrior`]: `shape(?x)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Condition {
    /// The conditioning simple feature.
    pub(crate) feature: FeatureId,
    /// Its arguments: indices into the conditioned feature's parameters.
    pub(crate) args: Vec<usize>,
}

impl Condition {
    /// The conditioning simple feature.
    pub fn feature(&self) -> FeatureId {
        self.feature
    }

    /// Its arguments: indices into the conditioned feature's parameters.
    pub fn args(&self) -> &[usize] {
        &self.args
    }
}

impl GivenPrior {
    /// The conditioning facts, in the order written.
    pub fn on(&self) -> &[Condition] {
        &self.on
    }

    /// The probability for each joint value of [`GivenPrior::on`],
    /// row-major (index with [`GivenPrior::case`]).
    pub fn cases(&self) -> &[f64] {
        &self.cases
    }

    /// The probability when the conditioning facts take the values (value
    /// indices) `values`, one per fact in order; 0 for a tuple of the wrong
    /// length or out of range. `sizes` are the facts' value counts.
    ///
    /// ```
    /// let d = ferret_lang::Domain::parse("t(?o : object){ robot-actions: (look(?o)) }
    ///     feature a(?x : object) : {p, q} by t(?x);
    ///     feature b(?x : object) : {r, s, u} by t(?x);
    ///     feature c(?x : object) by t(?x);
    ///     prior c(?x) given a(?x), b(?x) { (q, s): 0.9, otherwise: 0.1 };").unwrap();
    /// let c = d.feature(d.feature_id("c").unwrap());
    /// let ferret_lang::model::FeatureKind::Simple(c) = c.kind() else { unreachable!() };
    /// let ferret_lang::model::ValuePrior::Given(g) = &c.priors()[0] else { unreachable!() };
    /// assert_eq!(g.case(&[1, 1], &[2, 3]), 0.9);
    /// assert_eq!(g.case(&[1, 2], &[2, 3]), 0.1);
    /// ```
    pub fn case(&self, values: &[u32], sizes: &[u32]) -> f64 {
        if values.len() != sizes.len() || values.iter().zip(sizes).any(|(v, n)| v >= n) {
            return 0.0;
        }
        let index = values
            .iter()
            .zip(sizes)
            .fold(0usize, |acc, (&v, &n)| acc * n as usize + v as usize);
        self.cases.get(index).copied().unwrap_or(0.0)
    }
}

/// A complex feature.
#[derive(Clone, Debug, PartialEq)]
pub struct ComplexFeature {
    /// The value variable (`?v` in `contains(?x) = ?v := ...`), bound to the
    /// value a query atom asks for; `None` for a boolean complex feature.
    pub(crate) value_param: Option<String>,
    /// The definition; its free variables are the parameters and `value_param`.
    pub(crate) body: Expr,
}

impl ComplexFeature {
    /// The value variable, `None` for a boolean complex feature.
    pub fn value_param(&self) -> Option<&str> {
        self.value_param.as_deref()
    }

    /// The definition.
    pub fn body(&self) -> &Expr {
        &self.body
    }
}

/// The digest [`Domain::owns`] compares: what a query's ids refer to (the
/// features and the templates they are checked by). `DefaultHasher::new()`
/// has fixed keys, so equal domains get equal fingerprints in every process.
pub(crate) fn fingerprint(features: &[Feature], templates: &[Template]) -> u64 {
    let mut h = DefaultHasher::new();
    format!("{features:?}{templates:?}").hash(&mut h);
    h.finish()
}
