//! Ground truth: whether an object answers the query.
//!
//! The query's feature tree is evaluated on the object's ground-truth
//! properties, with the sensing rule of each simple feature telling what the
//! feature reads:
//!
//! - `Camera { property }` and `Nose { property }`: `<f(x) = v>` holds iff
//!   the object's property `property` equals `v`;
//! - `CameraEquals { property, value }`: `<f(x) = true>` holds iff the
//!   property equals `value` (`false`: iff it does not);
//! - `Mark`: `<f(x, l) = true>` holds iff the object carries a mark,
//!   whatever the location `l` (a location-parameterised mark feature is
//!   about the object, not about where it is seen from).
//!
//! Complex features are expanded with their arguments (and value variable)
//! bound; `and` / `or` are the Boolean connectives; a run-time generator
//! (`for ?l in locations(?x)`) is evaluated once with `?l` bound to a
//! placeholder location, since every instance has the same truth. The
//! object must also be of the query's class (`object` accepts every class).

use std::collections::BTreeMap;

use ferret_lang::model::{Expr, FeatureKind, Junction, Term};

use ferret_lang::Domain;
use ferret_lang::model::Query;

use crate::spec::{ObjectSpec, Sensing};

/// What the ground truth is read against: the domain, the query, and the
/// sensing rule of each simple feature.
pub(crate) struct Truth<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The query.
    pub query: &'a Query,
    /// The sensing rules.
    pub sensing: &'a BTreeMap<String, Sensing>,
}

/// Whether `object` answers the query, by ground truth.
pub(crate) fn matches(scenario: &Truth<'_>, object: &ObjectSpec) -> bool {
    let q = scenario.query;
    if q.class() != "object" && q.class() != object.class {
        return false;
    }
    let mut env = BTreeMap::new();
    env.insert(q.var().to_owned(), object.id.clone());
    eval(scenario, object, q.body(), &env, 0)
}

fn resolve(t: &Term, env: &BTreeMap<String, String>) -> String {
    match t {
        Term::Var(v) => env.get(v).cloned().unwrap_or_else(|| format!("?{v}")),
        Term::Symbol(s) => s.clone(),
        Term::Number(n) => n.to_string(),
    }
}

/// Complex features cannot recurse (the checker refuses it), but a depth
/// bound keeps this total.
const MAX_DEPTH: u32 = 64;

fn eval(
    s: &Truth<'_>,
    o: &ObjectSpec,
    e: &Expr,
    env: &BTreeMap<String, String>,
    depth: u32,
) -> bool {
    if depth > MAX_DEPTH {
        return false;
    }
    match e {
        Expr::Junction(Junction::And, xs) => xs.iter().all(|x| eval(s, o, x, env, depth + 1)),
        Expr::Junction(Junction::Or, xs) => xs.iter().any(|x| eval(s, o, x, env, depth + 1)),
        Expr::Each(each) => {
            let mut env = env.clone();
            env.insert(each.var().to_owned(), format!("{}/l*", o.id));
            eval(s, o, each.body(), &env, depth + 1)
        }
        Expr::Atom(a) => {
            let f = s.domain.feature(a.feature());
            let value = resolve(a.value(), env);
            match &f.kind() {
                FeatureKind::Simple(_) => simple(s, o, f.name(), &value),
                FeatureKind::Complex(c) => {
                    let mut inner = BTreeMap::new();
                    for (p, t) in f.params().iter().zip(a.args()) {
                        inner.insert(p.name().to_owned(), resolve(t, env));
                    }
                    match c.value_param() {
                        Some(v) => {
                            inner.insert(v.to_owned(), value);
                            eval(s, o, c.body(), &inner, depth + 1)
                        }
                        None => eval(s, o, c.body(), &inner, depth + 1) == (value == "true"),
                    }
                }
            }
        }
    }
}

/// The ground truth of `<feature(o, ...) = value>`.
fn simple(s: &Truth<'_>, o: &ObjectSpec, feature: &str, value: &str) -> bool {
    let default;
    let rule = match s.sensing.get(feature) {
        Some(r) => r,
        None => {
            default = Sensing::default_for(feature);
            &default
        }
    };
    let holds = |b: bool| b == (value == "true");
    match rule {
        Sensing::Camera { property } | Sensing::Nose { property } => {
            o.properties.get(property).is_some_and(|v| v == value)
        }
        Sensing::CameraEquals { property, value: v } => {
            holds(o.properties.get(property).is_some_and(|p| p == v))
        }
        Sensing::Mark => holds(o.mark.is_some()),
    }
}
