//! Relations between objects: features of several objects, the `objects`
//! generator over perceived objects, and priors of relations, with and
//! without `given`.

use ferret_lang::model::{Expr, FeatureKind, Generator, Junction, ValuePrior};
use ferret_lang::{DiagnosticKind as K, Domain, check, parse};

/// A kitchen domain with a two-object relation.
const BASE: &str = "\
look(?o : object){ robot-actions: (look-at(?o)) }
look-at-support(?o : object, ?s : object){ robot-actions: (look-at(?s);look-at(?o)) }
feature shape(?x : object) : {cup, table, shelf} by look(?x);
feature room(?x : object) : {kitchen, lounge} by look(?x);
feature on(?x : object, ?y : object) by look-at-support(?x, ?y);
";

fn domain(extra: &str) -> Domain {
    let src = format!("{BASE}{extra}");
    Domain::parse(&src).unwrap_or_else(|d| panic!("{src}\n{d:#?}"))
}

/// The codes and messages of the errors `extra` gets.
fn errors(extra: &str) -> Vec<(K, String, String)> {
    let src = format!("{BASE}{extra}");
    let file = parse(&src).unwrap_or_else(|d| panic!("{src}\n{d:#?}"));
    let (domain, diags) = check(&file);
    assert!(domain.is_none(), "accepted: {src}");
    diags
        .into_iter()
        .filter(|d| d.is_error())
        .map(|d| (d.kind, d.message, src[d.span.start..d.span.end].to_string()))
        .collect()
}

#[test]
fn objects_generators_resolve_with_their_class() {
    let d = domain(
        "feature on-kitchen-table(?x : object) := (or for ?y in objects(table) : (and <on(?x, ?y)>, <room(?y) = kitchen>));\n\
         feature on-anything(?x : object) := (or for ?y in objects() : <on(?x, ?y)>);\n\
         feature on-any-object(?x : object) := (and for ?y in objects(object) : <on(?x, ?y)>);",
    );
    let cases = [
        ("on-kitchen-table", Junction::Or, Some("table")),
        ("on-anything", Junction::Or, None),
        ("on-any-object", Junction::And, None),
    ];
    for (name, junction, class) in cases {
        let FeatureKind::Complex(c) = d.feature(d.feature_id(name).unwrap()).kind() else {
            panic!("{name} is complex")
        };
        let Expr::Each(each) = c.body() else {
            panic!("{name}: {:?}", c.body())
        };
        assert_eq!(each.junction(), junction, "{name}");
        assert_eq!(each.var(), "y");
        assert_eq!(
            *each.generator(),
            Generator::Objects {
                class: class.map(str::to_string)
            },
            "{name}"
        );
        assert!(each.generator().yields_objects());
    }
}

#[test]
fn the_issue_query_checks_in_a_query_and_alone() {
    let q = "find(cup(?x)):(and <shape(?x) = cup>, (or for ?y in objects(table) : (and <on(?x, ?y)>, <room(?y) = kitchen>)))";
    let d = domain(&format!("query q = {q}."));
    assert_eq!(d.query("q").unwrap().class(), "cup");
    d.parse_query(q).expect("the same query alone");
}

#[test]
fn complex_features_of_two_objects_take_generated_objects() {
    let d = domain(
        "feature on-in(?x : object, ?y : object) = ?r := (and <on(?x, ?y)>, <room(?y) = ?r>);\n\
         query q = find(cup(?x)):(or for ?t in objects(table) : <on-in(?x, ?t) = kitchen>).",
    );
    assert!(d.query("q").is_some());
}

#[test]
fn bad_generators_and_relation_arguments_are_refused_with_a_code() {
    let cases: &[(&str, K, &str, &str)] = &[
        (
            "query q = find(cup(?x)):(or for ?y in objects(table, shelf) : <on(?x, ?y)>).",
            K::WrongArity,
            "generator `objects` takes 0 or 1 arguments, given 2",
            "objects",
        ),
        (
            "query q = find(cup(?x)):(or for ?y in objects(?x) : <on(?x, ?y)>).",
            K::WrongType,
            "`?x` is not a class: `objects` takes the class of the objects to go through",
            "?x",
        ),
        (
            "query q = find(cup(?x)):(or for ?y in objects(3) : <on(?x, ?y)>).",
            K::WrongType,
            "`3` is not a class: `objects` takes the class of the objects to go through",
            "3",
        ),
        (
            "query q = find(cup(?x)):(or for ?y in tables() : <on(?x, ?y)>).",
            K::UnknownGenerator,
            "unknown generator `tables`",
            "tables",
        ),
        // A relation needs both its objects.
        (
            "query q = find(cup(?x)):(or for ?y in objects(table) : <on(?x)>).",
            K::WrongArity,
            "feature `on` takes 2 arguments, given 1",
            "on",
        ),
        // The generated variable is bound only inside the body.
        (
            "query q = find(cup(?x)):(and (or for ?y in objects(table) : <on(?x, ?y)>), <room(?y) = kitchen>).",
            K::UnboundVariable,
            "variable `?y` is not bound here; bound: ?x",
            "?y",
        ),
        // An object is not a location, nor a location an object.
        (
            "feature seen(?x : object, ?l : location) by look(?x);\n\
             query q = find(cup(?x)):(or for ?y in objects(table) : <seen(?x, ?y)>).",
            K::WrongType,
            "`?y` is an object, but `seen` expects a location here",
            "?y",
        ),
        (
            "query q = find(cup(?x)):(or for ?l in locations(?x) : <on(?x, ?l)>).",
            K::WrongType,
            "`?l` is a location, but `on` expects an object here",
            "?l",
        ),
        (
            "query q = find(cup(?x)):(or for ?x in objects(table) : <on(?x, ?x)>).",
            K::Duplicate,
            "variable `?x` is already bound here",
            "?x",
        ),
        // Locations are generated around objects, generated ones included.
        (
            "query q = find(cup(?x)):(or for ?y in objects(table) : (or for ?l in locations(?l) : <on(?x, ?y)>)).",
            K::UnboundVariable,
            "variable `?l` is not bound here; bound: ?x, ?y",
            "?l",
        ),
    ];
    for (extra, kind, message, span) in cases {
        let got = errors(extra);
        assert!(
            got.iter()
                .any(|(k, m, s)| k == kind && m == message && s == span),
            "{extra}\nwanted {kind:?} {message:?} at {span:?}, got {got:#?}"
        );
    }
}

#[test]
fn locations_around_a_generated_object_check() {
    domain(
        "feature seen(?x : object, ?l : location) by look(?x);\n\
         query q = find(cup(?x)):(or for ?y in objects(table) : (or for ?l in locations(?y) : <seen(?y, ?l)>)).",
    );
}

#[test]
fn relations_take_priors_unconditional_and_given_the_support() {
    let d = domain(
        "prior shape(?x) = table : 0.5;\n\
         prior on(?x, ?y) given shape(?y) { table: 0.3, shelf: 0.2, otherwise: 0.01 };\n\
         feature under(?x : object, ?y : object) by look-at-support(?x, ?y);\n\
         prior under(?x, ?y) : 0.1;",
    );
    let simple = |name: &str| match d.feature(d.feature_id(name).unwrap()).kind() {
        FeatureKind::Simple(s) => s.clone(),
        FeatureKind::Complex(_) => panic!("{name} is simple"),
    };
    // Boolean: [true, false]; false the complement case by case.
    let on = simple("on");
    let ValuePrior::Given(t) = &on.priors()[0] else {
        panic!("{:?}", on.priors())
    };
    assert_eq!(t.on().len(), 1, "one conditioning fact");
    assert_eq!(t.on()[0].feature(), d.feature_id("shape").unwrap());
    // Conditioned on the second object, the support.
    assert_eq!(t.on()[0].args(), [1]);
    // shape's values: cup, table, shelf.
    assert_eq!(t.cases(), [0.01, 0.3, 0.2]);
    let ValuePrior::Given(f) = &on.priors()[1] else {
        panic!()
    };
    let complement: Vec<f64> = [0.99, 0.7, 0.8].to_vec();
    for (a, b) in f.cases().iter().zip(&complement) {
        assert!((a - b).abs() < 1e-12, "{:?}", f.cases());
    }
    let under = simple("under");
    assert_eq!(under.priors()[0], ValuePrior::Fixed(0.1));
}
