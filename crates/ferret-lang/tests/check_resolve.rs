//! Resolution rules: priors filled per value, expressions simplified,
//! defaults applied.

use ferret_lang::model::{Expr, FeatureKind, Generator, Junction, SimpleFeature, Term, ValuePrior};
use ferret_lang::{DiagnosticKind as K, Domain};

const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
feature shape(?x : object) : {cup, box, garbage-can, bottle} by look(?x);
feature marked(?x : object) by look(?x);
";

fn domain(extra: &str) -> Domain {
    let src = format!("{BASE}{extra}");
    Domain::parse(&src).unwrap_or_else(|d| panic!("{src}\n{d:#?}"))
}

fn simple<'d>(d: &'d Domain, name: &str) -> &'d SimpleFeature {
    match &d.feature(d.feature_id(name).unwrap()).kind() {
        FeatureKind::Simple(s) => s,
        FeatureKind::Complex(_) => panic!("{name} is complex"),
    }
}

fn body<'d>(d: &'d Domain, name: &str) -> &'d Expr {
    match &d.feature(d.feature_id(name).unwrap()).kind() {
        FeatureKind::Complex(c) => c.body(),
        FeatureKind::Simple(_) => panic!("{name} is simple"),
    }
}

fn fixed(p: &ValuePrior) -> f64 {
    match p {
        ValuePrior::Fixed(p) => *p,
        ValuePrior::Given(g) => panic!("unconditional prior expected, got {g:?}"),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn boolean_features_default_to_one_half() {
    let d = domain("");
    let m = simple(&d, "marked");
    assert!(m.boolean());
    assert_eq!(m.values(), ["true", "false"]);
    assert_eq!(m.priors(), [ValuePrior::Fixed(0.5), ValuePrior::Fixed(0.5)]);
}

#[test]
fn boolean_prior_is_the_probability_of_true() {
    let d = domain("prior marked(?x) : 0.8;");
    let m = simple(&d, "marked");
    assert_eq!(fixed(&m.priors()[0]), 0.8);
    assert!(close(fixed(&m.priors()[1]), 0.2));
    let d = domain("prior marked(?x) = true : 0.8;");
    assert_eq!(simple(&d, "marked").priors()[0], ValuePrior::Fixed(0.8));
}

#[test]
fn boolean_prior_on_false_is_complemented() {
    let d = domain("prior marked(?x) = false : 0.9;");
    let m = simple(&d, "marked");
    assert!(close(fixed(&m.priors()[0]), 0.1));
    assert_eq!(fixed(&m.priors()[1]), 0.9);
}

#[test]
fn multi_valued_undeclared_values_share_the_remainder() {
    let d = domain("prior shape(?x) = cup : 0.4;\nprior shape(?x) = box : 0.2;");
    let s = simple(&d, "shape");
    let p: Vec<f64> = s.priors().iter().map(fixed).collect();
    assert_eq!(p[0], 0.4);
    assert_eq!(p[1], 0.2);
    assert!(close(p[2], 0.2) && close(p[3], 0.2), "{p:?}");
    // No prior at all: uniform.
    let d = domain("");
    let s = simple(&d, "shape");
    assert!(s.priors().iter().all(|p| close(fixed(p), 0.25)));
    // Priors summing to exactly 1 leave nothing for the others.
    let d = domain("prior shape(?x) = cup : 0.5;\nprior shape(?x) = box : 0.5;");
    let s = simple(&d, "shape");
    assert_eq!(fixed(&s.priors()[2]), 0.0);
}

#[test]
fn conditional_prior_fills_otherwise() {
    let d = domain(
        "feature smell(?x : object) : {ethanol, garbage} by look(?x);\n\
         prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3, otherwise: 0.05 };",
    );
    let s = simple(&d, "smell");
    let shape = d.feature_id("shape").unwrap();
    let ValuePrior::Given(g0) = &s.priors()[0] else {
        panic!("{:?}", s.priors()[0])
    };
    assert_eq!(g0.on()[0].feature(), shape);
    assert_eq!(g0.on()[0].args(), [0]);
    assert_eq!(g0.cases(), [0.8, 0.05, 0.3, 0.05]);
    // `garbage` has no prior: it gets what `ethanol` leaves, case by case.
    let ValuePrior::Given(g) = &s.priors()[1] else {
        panic!("{:?}", s.priors()[1])
    };
    let expected = [0.2, 0.95, 0.7, 0.95];
    assert!(
        g.cases()
            .iter()
            .zip(expected)
            .all(|(a, b)| (a - b).abs() < 1e-12),
        "{g:?}"
    );
}

/// Several conditioning facts: the table is row-major over the tuples
/// (the last fact fastest), `otherwise` fills the tuples not listed, and
/// the values without a prior share what is left tuple by tuple. A chain
/// (`marked` conditioned on `shape`, itself conditioning `smell`) is fine.
#[test]
fn conditional_prior_on_several_facts_fills_a_table() {
    let d = domain(
        "feature smell(?x : object) : {ethanol, garbage, none} by look(?x);\n\
         prior marked(?x) given shape(?x) { cup: 0.9, otherwise: 0.2 };\n\
         prior smell(?x) = ethanol given shape(?x), marked(?x) { (cup, true): 0.8, (bottle, false): 0.4, otherwise: 0.1 };",
    );
    let s = simple(&d, "smell");
    let ValuePrior::Given(g) = &s.priors()[0] else {
        panic!("{:?}", s.priors()[0])
    };
    let on: Vec<_> = g.on().iter().map(|c| c.feature()).collect();
    assert_eq!(
        on,
        [
            d.feature_id("shape").unwrap(),
            d.feature_id("marked").unwrap()
        ]
    );
    // Tuples in order: (cup, true), (cup, false), (box, true), ..., (bottle, false).
    let want = [0.8, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.4];
    assert_eq!(g.cases(), want);
    assert_eq!(g.case(&[3, 1], &[4, 2]), 0.4);
    // `garbage` and `none` share the rest of each tuple.
    for v in [1, 2] {
        let ValuePrior::Given(rest) = &s.priors()[v] else {
            panic!("{:?}", s.priors()[v])
        };
        assert_eq!(rest.on(), g.on());
        for (a, b) in rest.cases().iter().zip(want) {
            assert!(close(*a, (1.0 - b) / 2.0), "{rest:?}");
        }
    }
}

/// Cases of several values per tuple: the per-tuple sum is checked.
#[test]
fn several_conditional_priors_on_tuples_sum_to_at_most_one() {
    let src = format!(
        "{BASE}feature smell(?x : object) : {{ethanol, garbage, none}} by look(?x);\n\
         prior smell(?x) = ethanol given shape(?x), marked(?x) {{ (cup, true): 0.8, otherwise: 0.1 }};\n\
         prior smell(?x) = garbage given shape(?x), marked(?x) {{ (cup, true): 0.3, otherwise: 0.1 }};"
    );
    let diags = Domain::parse(&src).unwrap_err();
    let messages: Vec<&str> = diags.iter().map(|d| d.message.as_str()).collect();
    assert!(
        messages.contains(
            &"priors of `smell` sum to 1.1 when `(shape, marked)` is `(cup, true)`, more than 1"
        ),
        "{messages:#?}"
    );
}

#[test]
fn conditional_prior_on_boolean_complements_false() {
    let d = domain("prior marked(?x) given shape(?x) { cup: 0.8, box: 0.6, otherwise: 0.1 };");
    let m = simple(&d, "marked");
    let (ValuePrior::Given(t), ValuePrior::Given(f)) = (&m.priors()[0], &m.priors()[1]) else {
        panic!("{:?}", m.priors())
    };
    assert_eq!(t.cases(), [0.8, 0.6, 0.1, 0.1]);
    assert_eq!(f.on(), t.on());
    for (a, b) in t.cases().iter().zip(f.cases()) {
        assert!(close(a + b, 1.0));
    }
    // And on false: the true entry is the complement.
    let d = domain("prior marked(?x) = false given shape(?x) { cup: 0.25, otherwise: 0.5 };");
    let m = simple(&d, "marked");
    let (ValuePrior::Given(t), ValuePrior::Given(f)) = (&m.priors()[0], &m.priors()[1]) else {
        panic!("{:?}", m.priors())
    };
    assert_eq!(f.cases(), [0.25, 0.5, 0.5, 0.5]);
    assert_eq!(t.cases(), [0.75, 0.5, 0.5, 0.5]);
}

#[test]
fn conditional_prior_arguments_are_parameter_indices() {
    let d = domain(
        "seen(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }\n\
         feature visible(?x : object, ?l : location) by seen(?x, ?l);\n\
         prior visible(?x, ?l) given shape(?x) { cup: 0.9, otherwise: 0.5 };",
    );
    let ValuePrior::Given(g) = &simple(&d, "visible").priors()[0] else {
        panic!()
    };
    assert_eq!(g.on()[0].args(), [0]);
    let d = domain(
        "seen(?o : object, ?l : location){ robot-actions: (move-to(?l);look-at(?o)) }\n\
         feature visible(?l : location, ?x : object) by seen(?x, ?l);\n\
         prior visible(?l, ?x) given shape(?x) { cup: 0.9, otherwise: 0.5 };",
    );
    let ValuePrior::Given(g) = &simple(&d, "visible").priors()[0] else {
        panic!()
    };
    assert_eq!(g.on()[0].args(), [1]);
}

#[test]
fn expressions_lose_plain_parentheses_and_get_defaults() {
    let d = domain(
        "feature m(?x : object) := ((or for ?l in locations(?x) : (<marked(?x)>)));\n\
         feature n(?x : object) := (and for ?l in locations(?x, 5) : <marked(?x)>);\n\
         feature c(?x : object) := (or <shape(?x) = cup>, (and <marked(?x) = true>));",
    );
    let marked = d.feature_id("marked").unwrap();
    let is_atom = |e: &Expr| {
        matches!(e, Expr::Atom(a) if a.feature() == marked
            && a.args() == [Term::Var("x".into())]
            && *a.value() == Term::Symbol("true".into()))
    };
    let Expr::Each(e) = body(&d, "m") else {
        panic!("{:?}", body(&d, "m"))
    };
    assert_eq!(e.junction(), Junction::Or);
    assert_eq!(e.var(), "l");
    assert_eq!(
        *e.generator(),
        Generator::Locations {
            around: "x".into(),
            count: 3
        }
    );
    assert!(is_atom(e.body()), "{:?}", e.body());
    let Expr::Each(e) = body(&d, "n") else {
        panic!()
    };
    assert_eq!(e.junction(), Junction::And);
    assert_eq!(
        *e.generator(),
        Generator::Locations {
            around: "x".into(),
            count: 5
        }
    );
    let Expr::Junction(Junction::Or, items) = body(&d, "c") else {
        panic!()
    };
    assert!(
        matches!(&items[1], Expr::Junction(Junction::And, inner) if inner.len() == 1 && is_atom(&inner[0])),
        "{:?}",
        items[1]
    );
}

#[test]
fn valued_complex_features_check_values_through_their_parts() {
    let extra = "feature content(?x : object) : {tea, water} by look(?x);\n\
                 feature contains(?x : object) = ?v := (and <marked(?x) = false>, <content(?x) = ?v>);\n";
    let d = domain(extra);
    let q = d
        .parse_query("find(cup(?y)):(<contains(?y) = water>)")
        .unwrap();
    assert_eq!(q.class(), "cup");
    assert_eq!(q.var(), "y");
    let Expr::Atom(a) = &q.body() else { panic!() };
    assert_eq!(*a.value(), Term::Symbol("water".into()));
    let err = d
        .parse_query("find(object(?x)):(<contains(?x)>)")
        .unwrap_err();
    assert_eq!(err[0].kind, K::UnknownValue);
    assert_eq!(
        err[0].message,
        "unknown value `true` for feature `contains`"
    );
    let err = d
        .parse_query("find(object(?x)):(<contains(?y) = tea>)")
        .unwrap_err();
    assert_eq!(err[0].kind, K::UnboundVariable);
    assert_eq!(err[0].message, "variable `?y` is not bound here; bound: ?x");
}

#[test]
fn costs_and_domain_name() {
    let d = domain("domain test;\ncost look-at = 2.5;\ncost move-to = 10;");
    assert_eq!(d.name(), Some("test"));
    assert_eq!(d.cost("look-at"), 2.5);
    assert_eq!(d.cost("move-to"), 10.0);
    assert_eq!(d.cost("approach"), 0.0);
}

#[test]
fn domain_parse_returns_syntax_errors_and_check_errors() {
    let err = Domain::parse("feature (").unwrap_err();
    assert!(err.iter().all(|d| d.kind == K::Syntax), "{err:#?}");
    let err = Domain::parse(&format!("{BASE}cost jump = 1;\nprior marked(?x) : 3;")).unwrap_err();
    let kinds: Vec<K> = err.iter().map(|d| d.kind).collect();
    assert_eq!(kinds, [K::Unused, K::ProbabilityOutOfRange]);
    // Warnings alone do not reject a domain.
    assert!(Domain::parse(&format!("{BASE}cost jump = 1;")).is_ok());
}

/// Values without a prior share, case by case, what a conditional prior
/// leaves: every case of the conditioned feature is a distribution.
#[test]
fn undeclared_values_share_the_conditional_remainder_case_by_case() {
    let d = ferret_lang::Domain::parse(
        "view(?o : object){ robot-actions: (look-at(?o)) }
         feature shape(?x : object) : {cup, can, box} by view(?x);
         feature smell(?x : object) : {ethanol, garbage, none} by view(?x);
         prior smell(?x) = ethanol given shape(?x) { cup: 0.6, can: 0.2, otherwise: 0.1 };",
    )
    .unwrap();
    let id = d.feature_id("smell").unwrap();
    let ferret_lang::model::FeatureKind::Simple(s) = &d.feature(id).kind() else {
        panic!()
    };
    let cases = |i: usize| match &s.priors()[i] {
        ferret_lang::model::ValuePrior::Given(g) => g.cases().to_vec(),
        other => panic!("{other:?}"),
    };
    assert_eq!(cases(0), [0.6, 0.2, 0.1]);
    for i in [1, 2] {
        let c = cases(i);
        assert!(
            (c[0] - 0.2).abs() < 1e-12 && (c[1] - 0.4).abs() < 1e-12 && (c[2] - 0.45).abs() < 1e-12,
            "{c:?}"
        );
    }
}
