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
//!   about the object, not about where it is seen from);
//! - `Relation { relation, symmetric }`: `<f(x, y) = true>` holds iff the
//!   scenario lists `relation(x, y)` (or `relation(y, x)` when symmetric).
//!
//! An atom is about the object its first argument names (the candidate, or
//! an object a generator or a complex feature's parameter binds).
//! Complex features are expanded with their arguments (and value variable)
//! bound; `and` / `or` are the Boolean connectives; a locations generator
//! (`for ?l in locations(?x)`) is evaluated once with `?l` bound to a
//! placeholder location, since every instance has the same truth; an
//! objects generator (`for ?y in objects(table)`) goes through every object
//! of the scenario of that class not already bound, perceived or not. The
//! object must also be of the query's class (`object` accepts every class).

use std::collections::BTreeMap;

use ferret_lang::model::{Expr, FeatureKind, Generator, Junction, Term};

use ferret_lang::Domain;
use ferret_lang::model::Query;

use crate::spec::{ObjectSpec, RelationSpec, Sensing};

/// What the ground truth is read against: the domain, the query, and the
/// sensing rule of each simple feature.
pub(crate) struct Truth<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The query.
    pub query: &'a Query,
    /// The sensing rules.
    pub sensing: &'a BTreeMap<String, Sensing>,
    /// Every object of the scenario.
    pub objects: &'a [ObjectSpec],
    /// The relations that hold.
    pub relations: &'a [RelationSpec],
}

/// Whether `object` answers the query, by ground truth.
pub(crate) fn matches(scenario: &Truth<'_>, object: &ObjectSpec) -> bool {
    let q = scenario.query;
    if q.class() != "object" && q.class() != object.class {
        return false;
    }
    let mut env = BTreeMap::new();
    env.insert(q.var().to_owned(), object.id.clone());
    eval(scenario, q.body(), &env, 0)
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

fn eval(s: &Truth<'_>, e: &Expr, env: &BTreeMap<String, String>, depth: u32) -> bool {
    if depth > MAX_DEPTH {
        return false;
    }
    match e {
        Expr::Junction(Junction::And, xs) => xs.iter().all(|x| eval(s, x, env, depth + 1)),
        Expr::Junction(Junction::Or, xs) => xs.iter().any(|x| eval(s, x, env, depth + 1)),
        Expr::Each(each) => match each.generator() {
            Generator::Locations { around, .. } => {
                let mut env = env.clone();
                let at = env.get(around).cloned().unwrap_or_default();
                env.insert(each.var().to_owned(), format!("{at}/l*"));
                eval(s, each.body(), &env, depth + 1)
            }
            Generator::Objects { class } => {
                let mut instances = s
                    .objects
                    .iter()
                    .filter(|o| class.as_ref().is_none_or(|c| *c == o.class))
                    .filter(|o| !env.values().any(|v| *v == o.id))
                    .map(|o| {
                        let mut env = env.clone();
                        env.insert(each.var().to_owned(), o.id.clone());
                        eval(s, each.body(), &env, depth + 1)
                    });
                match each.junction() {
                    Junction::And => instances.all(|b| b),
                    Junction::Or => instances.any(|b| b),
                }
            }
        },
        Expr::Atom(a) => {
            let f = s.domain.feature(a.feature());
            let value = resolve(a.value(), env);
            match &f.kind() {
                FeatureKind::Simple(_) => {
                    let args: Vec<String> = a.args().iter().map(|t| resolve(t, env)).collect();
                    simple(s, f.name(), &args, &value)
                }
                FeatureKind::Complex(c) => {
                    let mut inner = BTreeMap::new();
                    for (p, t) in f.params().iter().zip(a.args()) {
                        inner.insert(p.name().to_owned(), resolve(t, env));
                    }
                    match c.value_param() {
                        Some(v) => {
                            inner.insert(v.to_owned(), value);
                            eval(s, c.body(), &inner, depth + 1)
                        }
                        None => eval(s, c.body(), &inner, depth + 1) == (value == "true"),
                    }
                }
            }
        }
    }
}

/// The ground truth of `<feature(args) = value>`, about the object the
/// first argument names (none: false).
fn simple(s: &Truth<'_>, feature: &str, args: &[String], value: &str) -> bool {
    let Some(o) = args
        .first()
        .and_then(|id| s.objects.iter().find(|o| o.id == *id))
    else {
        return false;
    };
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
        Sensing::Relation {
            relation,
            symmetric,
        } => holds(args.get(1).is_some_and(|to| {
            crate::relations::holds(s.relations, relation, *symmetric, &o.id, to)
        })),
    }
}
