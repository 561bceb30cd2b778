//! CheckMode on what an engine is built from: the query must belong to the
//! domain (its fields are public, so it may not), the settings must make sense.

use ferret_lang::Domain;
use ferret_lang::model::{Expr, FeatureKind, Generator, Query, Term};

use crate::EngineConfig;
use crate::error::{EngineError, EngineErrorKind};

/// What a variable is bound to while walking an expression.
#[derive(Clone, Copy, PartialEq)]
enum Kind {
    Object,
    Location,
    Value,
}

/// The query resolves in the domain: every feature exists, arities match,
/// every variable is bound, generators range around objects.
pub(super) fn query(domain: &Domain, query: &Query) -> Result<(), EngineError> {
    let env = vec![(query.var.as_str(), Kind::Object)];
    expr(domain, &query.body, &env, 0).map_err(|what| {
        EngineError::build(
            EngineErrorKind::InvalidQuery,
            format!("query `{}` does not fit the domain: {what}", query.name),
        )
    })
}

fn expr(domain: &Domain, e: &Expr, env: &[(&str, Kind)], depth: u32) -> Result<(), String> {
    if depth > 64 {
        return Err("features nest more than 64 deep (a recursive feature?)".into());
    }
    match e {
        Expr::Junction(_, items) => items
            .iter()
            .try_for_each(|i| expr(domain, i, env, depth + 1)),
        Expr::Each(each) => {
            let Generator::Locations { around, count } = &each.generator;
            if kind(env, around)? != Kind::Object {
                return Err(format!(
                    "locations are generated around objects, not `?{around}`"
                ));
            }
            if *count == 0 {
                return Err("a generator of 0 locations".into());
            }
            let mut inner = env.to_vec();
            inner.push((each.var.as_str(), Kind::Location));
            expr(domain, &each.body, &inner, depth + 1)
        }
        Expr::Atom(atom) => {
            let Some(feature) = domain.features.get(atom.feature.0 as usize) else {
                return Err(format!("feature #{} is not in the domain", atom.feature.0));
            };
            if feature.params.len() != atom.args.len() || feature.params.is_empty() {
                return Err(format!(
                    "`{}` takes {} argument(s), given {}",
                    feature.name,
                    feature.params.len(),
                    atom.args.len()
                ));
            }
            let kinds = atom
                .args
                .iter()
                .map(|t| term_kind(env, t))
                .collect::<Result<Vec<_>, _>>()?;
            let value_kind = term_kind(env, &atom.value)?;
            match &feature.kind {
                FeatureKind::Simple(s) => {
                    if domain.templates.get(s.template.0 as usize).is_none() {
                        return Err(format!(
                            "`{}` is checked by a template not in the domain",
                            feature.name
                        ));
                    }
                    if value_kind != Kind::Value {
                        return Err(format!("the value of `{}` must be a symbol", feature.name));
                    }
                    Ok(())
                }
                FeatureKind::Complex(c) => {
                    let mut inner: Vec<(&str, Kind)> = feature
                        .params
                        .iter()
                        .map(|p| p.name.as_str())
                        .zip(kinds)
                        .collect();
                    if let Some(v) = &c.value_param {
                        inner.push((v.as_str(), Kind::Value));
                    }
                    expr(domain, &c.body, &inner, depth + 1)
                }
            }
        }
    }
}

fn kind(env: &[(&str, Kind)], var: &str) -> Result<Kind, String> {
    env.iter()
        .rev()
        .find(|(n, _)| *n == var)
        .map(|(_, k)| *k)
        .ok_or_else(|| format!("variable `?{var}` is not bound"))
}

fn term_kind(env: &[(&str, Kind)], t: &Term) -> Result<Kind, String> {
    match t {
        Term::Var(v) => kind(env, v),
        Term::Symbol(_) | Term::Number(_) => Ok(Kind::Value),
    }
}

/// The settings make sense.
pub(super) fn config(config: &EngineConfig) -> Result<(), EngineError> {
    match config.problem() {
        Some(p) => Err(EngineError::build(
            EngineErrorKind::InvalidConfig,
            format!("{} = {}", p.field, p.what),
        )),
        None => Ok(()),
    }
}

/// A setting of an [`EngineConfig`] outside its range.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ConfigProblem {
    /// The field, e.g. `reject` or `max_readings`.
    pub field: &'static str,
    /// Its value and why it is refused, e.g. `0.5 is outside [0, 0.5): ...`.
    pub what: String,
}

impl EngineConfig {
    /// The first setting outside its range, or `None` when every one makes
    /// sense. [`crate::EngineBuilder::try_build`] refuses such settings;
    /// a driver that reads them from a file can name the field itself.
    pub fn problem(&self) -> Option<ConfigProblem> {
        let c = self;
        let problems: [(&'static str, bool, String); 8] = [
            (
                "viewpoint_radius",
                c.viewpoint_radius.is_finite() && c.viewpoint_radius > 0.0,
                format!("{} must be a positive number of metres", c.viewpoint_radius),
            ),
            (
                "max_undecided",
                c.max_undecided > 0,
                "0 must be at least 1: no feature could ever be checked".into(),
            ),
            (
                "accept",
                c.accept > 0.5 && c.accept <= 1.0,
                format!(
                    "{} is outside (0.5, 1]: a feature must be more likely than not to be accepted",
                    c.accept
                ),
            ),
            (
                "reject",
                (0.0..0.5).contains(&c.reject),
                format!(
                    "{} is outside [0, 0.5): a feature must be less likely than not to be rejected",
                    c.reject
                ),
            ),
            (
                "max_readings",
                c.max_readings > 0,
                "0 must be at least 1: no feature could ever be read".into(),
            ),
            (
                "repeat_correlation",
                (0.0..1.0).contains(&c.repeat_correlation),
                format!(
                    "{} is outside [0, 1): a probability below 1 (at 1 a look from the same place could never tell anything new)",
                    c.repeat_correlation
                ),
            ),
            (
                "same_place",
                c.same_place.is_finite() && c.same_place >= 0.0,
                format!("{} must be a non-negative number of metres", c.same_place),
            ),
            (
                "explore_below",
                (0.0..=1.0).contains(&c.explore_below),
                format!("{} is outside [0, 1]: it is a probability", c.explore_below),
            ),
        ];
        problems
            .into_iter()
            .find(|(_, ok, _)| !ok)
            .map(|(field, _, what)| ConfigProblem { field, what })
    }
}
