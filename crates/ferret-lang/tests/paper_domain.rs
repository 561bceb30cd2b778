//! The bundled paper domain checks clean and resolves as the paper describes.

use ferret_lang::model::{
    self, DEFAULT_LOCATIONS, Expr, FeatureKind, Generator, Junction, SimpleFeature, Term,
    ValuePrior,
};
use ferret_lang::{Domain, check, parse};

const SRC: &str = include_str!("../../../domains/paper.fer");

fn domain() -> Domain {
    let file = parse(SRC).expect("domains/paper.fer parses");
    let (domain, diags) = check(&file);
    assert!(diags.is_empty(), "unexpected diagnostics: {diags:#?}");
    domain.expect("no error, so a domain")
}

fn simple<'d>(d: &'d Domain, name: &str) -> &'d SimpleFeature {
    let id = d
        .feature_id(name)
        .unwrap_or_else(|| panic!("feature {name}"));
    match &d.feature(id).kind() {
        FeatureKind::Simple(s) => s,
        FeatureKind::Complex(_) => panic!("{name} should be simple"),
    }
}

fn complex<'d>(d: &'d Domain, name: &str) -> &'d model::ComplexFeature {
    let id = d
        .feature_id(name)
        .unwrap_or_else(|| panic!("feature {name}"));
    match &d.feature(id).kind() {
        FeatureKind::Complex(c) => c,
        FeatureKind::Simple(_) => panic!("{name} should be complex"),
    }
}

#[test]
fn parses_and_checks_without_any_diagnostic() {
    let d = domain();
    assert_eq!(d.name(), Some("paper"));
    // Domain::parse agrees with parse + check.
    assert_eq!(Domain::parse(SRC).expect("Domain::parse"), d);
}

#[test]
fn has_the_papers_queries() {
    let d = domain();
    let names: Vec<&str> = d.queries().iter().map(|q| q.name()).collect();
    for q in [
        "marked",
        "marked-gas-bottle",
        "ethanol-container",
        "tea-cup",
    ] {
        assert!(names.contains(&q), "query {q} missing from {names:?}");
    }
    for q in d.queries() {
        assert_eq!(q.class(), "object");
        assert_eq!(q.var(), "x");
    }
    // tea-cup = (and <shape(?x) = cup>, <contains(?x) = tea>)
    let tea = d.query("tea-cup").unwrap();
    let Expr::Junction(Junction::And, items) = &tea.body() else {
        panic!("tea-cup is a conjunction: {:?}", tea.body())
    };
    assert_eq!(items.len(), 2);
    let Expr::Atom(contains) = &items[1] else {
        panic!("atom expected")
    };
    assert_eq!(contains.feature(), d.feature_id("contains").unwrap());
    assert_eq!(*contains.value(), Term::Symbol("tea".into()));
    // Example 2: (<marked(?x)>) is the atom itself, asking for true.
    let marked = d.query("marked").unwrap();
    let Expr::Atom(a) = &marked.body() else {
        panic!("plain parentheses are removed: {:?}", marked.body())
    };
    assert_eq!(a.feature(), d.feature_id("marked").unwrap());
    assert_eq!(*a.value(), Term::Symbol("true".into()));
    assert_eq!(a.args(), vec![Term::Var("x".into())]);
}

#[test]
fn marked_is_a_disjunction_over_three_generated_locations() {
    let d = domain();
    let marked = complex(&d, "marked");
    assert_eq!(marked.value_param(), None);
    let Expr::Each(each) = &marked.body() else {
        panic!("marked is an Each: {:?}", marked.body())
    };
    assert_eq!(each.junction(), Junction::Or);
    assert_eq!(
        *each.generator(),
        Generator::Locations {
            around: "x".into(),
            count: 3
        }
    );
    assert_eq!(DEFAULT_LOCATIONS, 3);
    let Expr::Atom(a) = each.body() else {
        panic!("atom expected")
    };
    assert_eq!(a.feature(), d.feature_id("observed-mark").unwrap());
    assert_eq!(
        a.args(),
        vec![Term::Var("x".into()), Term::Var(each.var().to_string())]
    );
    let om = simple(&d, "observed-mark");
    assert!(om.boolean());
    assert_eq!(om.values(), ["true", "false"]);
    assert_eq!(
        om.priors(),
        [ValuePrior::Fixed(0.5), ValuePrior::Fixed(0.5)]
    );
    let t = d.template(om.template());
    assert_eq!(t.name(), "look-for-mark");
    let actions: Vec<&str> = t.actions().iter().map(|a| a.name()).collect();
    assert_eq!(actions, ["move-to", "look-at"]);
}

#[test]
fn smell_of_ethanol_is_conditioned_on_shape_cups_first() {
    let d = domain();
    let smell = simple(&d, "smell");
    let shape_id = d.feature_id("shape").unwrap();
    let shape = simple(&d, "shape");
    let i = smell.value_index("ethanol").unwrap();
    let ValuePrior::Given(g) = &smell.priors()[i] else {
        panic!("ethanol prior is conditional: {:?}", smell.priors()[i])
    };
    assert_eq!(g.on()[0].feature(), shape_id);
    assert_eq!(g.on()[0].args(), vec![0]);
    assert_eq!(g.cases().len(), shape.values().len());
    let cup = g.cases()[shape.value_index("cup").unwrap()];
    let can = g.cases()[shape.value_index("garbage-can").unwrap()];
    assert!(cup > can, "cup {cup} should exceed garbage-can {can}");
    // `otherwise` filled in for the other shapes.
    assert_eq!(g.cases()[shape.value_index("box").unwrap()], 0.05);
    // The conditioning feature's priors are unconditional: gas-bottle 0.7,
    // the other four shapes sharing the remaining 0.3.
    for (v, p) in shape.values().iter().zip(shape.priors()) {
        let want = if v == "gas-bottle" { 0.7 } else { 0.3 / 4.0 };
        let ValuePrior::Fixed(p) = p else {
            panic!("{v}: {p:?}")
        };
        assert!((p - want).abs() < 1e-12, "{v}: {p}");
    }
    let t = d.template(smell.template());
    assert_eq!(t.name(), "smell-of");
    let actions: Vec<&str> = t.actions().iter().map(|a| a.name()).collect();
    assert_eq!(actions, ["approach", "smell"]);
}

#[test]
fn tea_cup_parts_resolve() {
    let d = domain();
    let contains = complex(&d, "contains");
    assert_eq!(contains.value_param(), Some("v"));
    let Expr::Junction(Junction::And, items) = &contains.body() else {
        panic!("conjunction expected")
    };
    let Expr::Atom(empty) = &items[0] else {
        panic!()
    };
    assert_eq!(*empty.value(), Term::Symbol("false".into()));
    let Expr::Atom(content) = &items[1] else {
        panic!()
    };
    assert_eq!(*content.value(), Term::Var("v".into()));
    let e = simple(&d, "empty");
    assert_eq!(e.priors().len(), 2);
    assert_eq!(e.priors()[0], ValuePrior::Fixed(0.3));
    let ValuePrior::Fixed(f) = e.priors()[1] else {
        panic!()
    };
    assert!((f - 0.7).abs() < 1e-12);
    let c = simple(&d, "content");
    let ValuePrior::Fixed(tea) = c.priors()[c.value_index("tea").unwrap()] else {
        panic!()
    };
    assert_eq!(tea, 0.4);
    for other in ["coffee", "water", "ethanol"] {
        let ValuePrior::Fixed(p) = c.priors()[c.value_index(other).unwrap()] else {
            panic!()
        };
        assert!((p - 0.2).abs() < 1e-12, "{other}: {p}");
    }
}

#[test]
fn costs_are_given_for_the_robot_actions() {
    let d = domain();
    for a in ["move-to", "look-at", "approach", "smell"] {
        assert!(d.cost(a) > 0.0, "cost of {a}");
    }
    // Every action used by a template is one of the simulator's primitives.
    let primitives = ["move-to", "look-at", "approach", "smell", "look-around"];
    for t in d.templates() {
        for a in t.actions() {
            assert!(primitives.contains(&a.name()), "{}", a.name());
        }
    }
}

#[test]
fn queries_alone_resolve_against_the_domain() {
    let d = domain();
    let q = d
        .parse_query("find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).")
        .expect("tea-cup query alone");
    assert_eq!(q.name(), "query");
    assert_eq!(q.body(), d.query("tea-cup").unwrap().body());
    let err = d
        .parse_query("find(object(?x)):(<contains(?x) = beer>)")
        .unwrap_err();
    assert_eq!(err.len(), 1, "{err:#?}");
    assert_eq!(err[0].kind, ferret_lang::DiagnosticKind::UnknownValue);
    assert_eq!(
        err[0].message,
        "unknown value `beer` for feature `contains`"
    );
}

#[test]
fn the_sensors_are_the_believed_paper_noise_model() {
    let d = domain();
    let rates = |t: &str| {
        let id = d.template_id(t).unwrap();
        assert!(d.template(id).sensor().is_some(), "{t} has no sensor");
        let r = d.sensor(id).at(None);
        (r.tpr, r.fpr, r.undecided)
    };
    assert_eq!(rates("shape-of"), (0.98, 0.005, 0.0));
    assert_eq!(rates("look-for-mark"), (0.85, 0.002, 0.0));
    assert_eq!(rates("look-into"), (0.98, 0.02, 0.0));
    assert_eq!(rates("smell-of"), (0.9, 0.05, 0.1));
    assert_eq!(rates("content-of"), (0.9, 0.033333, 0.1));
}
