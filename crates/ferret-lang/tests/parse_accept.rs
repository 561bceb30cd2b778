//! Accepted inputs: every construct of the grammar, the paper's strings
//! verbatim, and the exact spans of the nodes.

use ferret_lang::ast::{Expr, FeatureBody, Item, PriorBody, Term};
use ferret_lang::{parse, parse_query, print};

/// A file using every construct of the grammar (shared in spirit with the
/// other test files, which embed their own copy).
const SAMPLE: &str = r#"// The kitchen domain of the paper.
domain kitchen;

/* observation-action templates, in the paper's syntax */
look-at(?obj : object){ robot-actions: (approach(?obj);look(?obj)) }
smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
look-from(?obj : object, ?l : location){ robot-actions: (goto(?l); look(?obj)) }

feature shape(?x : object) : {cup, garbage-can, gas-bottle} by look-at(?x);
feature smell(?x : object) : {ethanol, none} by smell-of(?x);
feature empty(?x : object) by look-at(?x);
feature content(?x : object) : {tea, coffee} by smell-of(?x);
feature observed-mark(?x : object, ?l : location) by look-from(?x, ?l);
feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);

prior observed-mark(?x, ?l) : 0.5;
prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3, otherwise: 0.05 };

cost approach = 4;
cost smell = 2.5;

query tea-cup = find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).
query marked-thing = find(object(?x)):(<marked(?x)>);
"#;

/// (input, canonical print of what it parses to). The print is a function of
/// the tree only, so it pins down the parse.
const ACCEPTED: &[(&str, &str)] = &[
    ("", ""),
    ("  // only a comment\n/* and another */ ", ""),
    ("domain kitchen;", "domain kitchen;"),
    ("domain\n  kitchen // name\n ;", "domain kitchen;"),
    ("/*a*/domain/**/k/* b */;", "domain k;"),
    ("/* not /* nested */ domain k;", "domain k;"),
    // The paper's template, verbatim.
    (
        "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }",
        "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }",
    ),
    (
        "look-from ( ?o:object , ?l:location ) {\n  robot-actions :\n (\n goto(?l) ;\n look(?o, 2, high)\n )\n}",
        "look-from(?o : object, ?l : location){ robot-actions: (goto(?l);look(?o, 2, high)) }",
    ),
    (
        "beep-at(?o : object){ robot-actions: (beep()) }",
        "beep-at(?o : object){ robot-actions: (beep()) }",
    ),
    (
        "feature shape(?x : object) : {cup, garbage-can, gas-bottle} by shape-of(?x);",
        "feature shape(?x : object) : {cup, garbage-can, gas-bottle} by shape-of(?x);",
    ),
    (
        "feature shape(?x:object):{cup} by shape-of(?x,1.5);",
        "feature shape(?x : object) : {cup} by shape-of(?x, 1.5);",
    ),
    (
        "feature observed-mark(?x : object, ?l : location) by look-from(?x, ?l);",
        "feature observed-mark(?x : object, ?l : location) by look-from(?x, ?l);",
    ),
    (
        "feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);",
        "feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);",
    ),
    (
        "feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);",
        "feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);",
    ),
    (
        "feature m(?x : object):=(and for ?l in locations(?x,3):(or <a(?x,?l)>,<b(?l)=c>));",
        "feature m(?x : object) := (and for ?l in locations(?x, 3) : (or <a(?x, ?l)>, <b(?l) = c>));",
    ),
    (
        "feature f(?x : object) := (and (or <a(?x)>, <b(?x)>), ((<c(?x) = 3>)), <d()>);",
        "feature f(?x : object) := (and (or <a(?x)>, <b(?x)>), ((<c(?x) = 3>)), <d()>);",
    ),
    (
        "feature f(?x : object) := (and <a(?x)>);",
        "feature f(?x : object) := (and <a(?x)>);",
    ),
    (
        "feature f(?x : object) := <a(?x)>;",
        "feature f(?x : object) := <a(?x)>;",
    ),
    (
        "prior observed-mark(?x, ?l) : 0.5;",
        "prior observed-mark(?x, ?l) : 0.5;",
    ),
    (
        "prior smell(?x) = ethanol : 0.2;",
        "prior smell(?x) = ethanol : 0.2;",
    ),
    (
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3, otherwise: 0.05 };",
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8, garbage-can: 0.3, otherwise: 0.05 };",
    ),
    (
        "prior e(?x) given shape(?x) {cup:1,otherwise:0,};",
        "prior e(?x) given shape(?x) { cup: 1, otherwise: 0 };",
    ),
    (
        "prior e() given g(?x) { a: 1 };",
        "prior e() given g(?x) { a: 1 };",
    ),
    ("cost approach = 4;", "cost approach = 4;"),
    ("cost smell = 2.5;", "cost smell = 2.5;"),
    ("cost a = 007.50;", "cost a = 7.5;"),
    ("cost a = 0;", "cost a = 0;"),
    (
        "query tea-cup = find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).",
        "query tea-cup = find(object(?x)):(and <shape(?x) = cup>, <contains(?x) = tea>);",
    ),
    (
        "query m = find(object(?x)):(<marked(?x)>);",
        "query m = find(object(?x)):(<marked(?x)>);",
    ),
    (
        "query m = find ( cup ( ?x ) ) : ( or for ?l in locations ( ?x ) : < seen ( ?x , ?l ) > ) ;",
        "query m = find(cup(?x)):(or for ?l in locations(?x) : <seen(?x, ?l)>);",
    ),
    // Keywords are contextual: they are ordinary names elsewhere.
    (
        "feature by(?find : and) by by(?find, or, given);",
        "feature by(?find : and) by by(?find, or, given);",
    ),
    (
        "find-it(?x : object){ robot-actions: (find(?x);query(?x)) }",
        "find-it(?x : object){ robot-actions: (find(?x);query(?x)) }",
    ),
    (
        "feature f(?x : object) := (or <g(?x) = and>, <h(?x) = otherwise>);",
        "feature f(?x : object) := (or <g(?x) = and>, <h(?x) = otherwise>);",
    ),
    // Identifier characters: hyphens, underscores, digits; `a-b` is one name.
    (
        "cost gb-1_x-- = 1;\ncost a-b=2;",
        "cost gb-1_x-- = 1;\ncost a-b = 2;",
    ),
    (
        "t(?obj-1 : o_2){ robot-actions: (a-b(?obj-1, gb-1)) }",
        "t(?obj-1 : o_2){ robot-actions: (a-b(?obj-1, gb-1)) }",
    ),
    (
        "domain a;domain b;\r\n\tdomain c;",
        "domain a;\ndomain b;\ndomain c;",
    ),
];

#[test]
fn accepted_inputs_parse_to_the_expected_tree() {
    for (src, canonical) in ACCEPTED {
        let file = parse(src).unwrap_or_else(|e| panic!("rejected {src:?}: {e:#?}"));
        let expected = if canonical.is_empty() {
            String::new()
        } else {
            format!("{canonical}\n")
        };
        assert_eq!(print(&file), expected, "for input {src:?}");
        // The canonical form is itself accepted, and a fixed point.
        let again = parse(&expected).unwrap_or_else(|e| panic!("rejected {expected:?}: {e:#?}"));
        assert_eq!(again, file, "for input {src:?}");
        assert_eq!(print(&again), expected);
    }
}

#[test]
fn the_sample_file_parses_with_every_item_kind() {
    let file = parse(SAMPLE).unwrap_or_else(|e| panic!("{e:#?}"));
    let kinds: Vec<&str> = file
        .items
        .iter()
        .map(|i| match i {
            Item::Domain(_) => "domain",
            Item::Template(_) => "template",
            Item::Feature(_) => "feature",
            Item::Prior(_) => "prior",
            Item::WherePrior(_) => "where-prior",
            Item::Cost(_) => "cost",
            Item::Query(_) => "query",
            Item::Sensor(_) => "sensor",
            Item::Target(_) => "target",
        })
        .collect();
    assert_eq!(
        kinds,
        [
            "domain", "template", "template", "template", "feature", "feature", "feature",
            "feature", "feature", "feature", "feature", "prior", "prior", "cost", "cost", "query",
            "query"
        ]
    );
    // Every item's span covers exactly its text.
    let starts = [
        "domain kitchen;",
        "look-at(?obj : object){ robot-actions: (approach(?obj);look(?obj)) }",
        "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }",
    ];
    for (item, text) in file.items.iter().zip(starts) {
        let span = match item {
            Item::Domain(d) => d.span,
            Item::Template(t) => t.span,
            _ => unreachable!("the first three items are a domain and templates"),
        };
        assert_eq!(&SAMPLE[span.start..span.end], text);
    }
    let Item::Query(q) = &file.items[15] else {
        panic!("item 15 is a query")
    };
    assert_eq!(
        &SAMPLE[q.span.start..q.span.end],
        "query tea-cup = find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>)."
    );
    assert_eq!(
        &SAMPLE[q.query.span.start..q.query.span.end],
        "find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>)"
    );
}

#[test]
fn the_papers_queries_parse_alone() {
    let cases = [
        (
            "find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).",
            "find(object(?x)):(and <shape(?x) = cup>, <contains(?x) = tea>)",
        ),
        (
            "find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>)",
            "find(object(?x)):(and <shape(?x) = cup>, <contains(?x) = tea>)",
        ),
        (
            "find(object(?x)):(<marked(?x)>)",
            "find(object(?x)):(<marked(?x)>)",
        ),
        (
            "  find(object(?x)):(<marked(?x)>)  . // done\n",
            "find(object(?x)):(<marked(?x)>)",
        ),
    ];
    for (src, canonical) in cases {
        let q = parse_query(src).unwrap_or_else(|e| panic!("rejected {src:?}: {e:#?}"));
        let file = parse(&format!("query q = {canonical};")).unwrap();
        let Item::Query(decl) = &file.items[0] else {
            panic!("not a query")
        };
        assert_eq!(decl.query, q, "for {src:?}");
    }
}

/// The `Debug` form of the tree shows every span (`start..end`), so this
/// pins down the spans of all nodes of the paper's query.
#[test]
fn spans_of_the_papers_query_are_exact() {
    let src = "find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).";
    let q = parse_query(src).unwrap();
    let expected = "Query { class: Name { text: \"object\", span: 5..11 }, \
        var: Var { name: \"x\", span: 12..14 }, \
        body: Group { op: Some(And), items: [\
        Atom(Atom { feature: Name { text: \"shape\", span: 23..28 }, \
        args: [Var(Var { name: \"x\", span: 29..31 })], \
        value: Some(Symbol(Name { text: \"cup\", span: 35..38 })), span: 22..39 }), \
        Atom(Atom { feature: Name { text: \"contains\", span: 41..49 }, \
        args: [Var(Var { name: \"x\", span: 50..52 })], \
        value: Some(Symbol(Name { text: \"tea\", span: 56..59 })), span: 40..60 })], \
        span: 17..61 }, span: 0..61 }";
    assert_eq!(format!("{q:?}"), expected);
    assert_eq!(&src[17..61], "(and <shape(?x) = cup>,<contains(?x) = tea>)");
}

#[test]
fn spans_of_the_papers_template_are_exact() {
    let src = "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }";
    let file = parse(src).unwrap();
    let Item::Template(t) = &file.items[0] else {
        panic!("not a template")
    };
    let slice = |s: ferret_lang::ast::Span| &src[s.start..s.end];
    assert_eq!(slice(t.span), src);
    assert_eq!(slice(t.name.span), "smell-of");
    assert_eq!(slice(t.params[0].var.span), "?obj");
    assert_eq!(t.params[0].var.name, "obj");
    assert_eq!(slice(t.params[0].ty.span), "object");
    assert_eq!(slice(t.actions[0].span), "approach(?obj)");
    assert_eq!(slice(t.actions[1].span), "smell(?obj)");
    let Term::Var(v) = &t.actions[1].args[0] else {
        panic!("not a var")
    };
    assert_eq!(slice(v.span), "?obj");
}

#[test]
fn spans_of_features_priors_and_costs_are_exact() {
    let src = "feature marked(?x : object) := (or for ?l in locations(?x, 3) : <seen(?x, ?l)>);\n\
               prior smell(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.05 };\n\
               cost smell = 2.5;";
    let file = parse(src).unwrap();
    let slice = |s: ferret_lang::ast::Span| &src[s.start..s.end];
    let Item::Feature(f) = &file.items[0] else {
        panic!()
    };
    assert_eq!(
        slice(f.span),
        "feature marked(?x : object) := (or for ?l in locations(?x, 3) : <seen(?x, ?l)>);"
    );
    let FeatureBody::Complex { value: None, expr } = &f.body else {
        panic!()
    };
    let Expr::Each {
        var,
        generator,
        body,
        span,
        ..
    } = expr
    else {
        panic!()
    };
    assert_eq!(
        slice(*span),
        "(or for ?l in locations(?x, 3) : <seen(?x, ?l)>)"
    );
    assert_eq!(slice(var.span), "?l");
    assert_eq!(slice(generator.span), "locations(?x, 3)");
    let Term::Number(n) = &generator.args[1] else {
        panic!()
    };
    assert_eq!((slice(n.span), n.value), ("3", 3.0));
    let Expr::Atom(a) = &**body else { panic!() };
    assert_eq!(slice(a.span), "<seen(?x, ?l)>");

    let Item::Prior(p) = &file.items[1] else {
        panic!()
    };
    assert_eq!(
        slice(p.span),
        "prior smell(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.05 };"
    );
    assert_eq!(slice(p.value.as_ref().unwrap().span), "ethanol");
    let PriorBody::Given { on, cases, .. } = &p.body else {
        panic!()
    };
    assert_eq!(slice(on[0].feature.span), "shape");
    assert_eq!(slice(cases[0].span), "cup: 0.8");
    assert_eq!(slice(cases[1].span), "otherwise: 0.05");
    assert_eq!(cases[1].values, None);
    assert_eq!(slice(cases[1].p.span), "0.05");

    let Item::Cost(c) = &file.items[2] else {
        panic!()
    };
    assert_eq!(slice(c.span), "cost smell = 2.5;");
    assert_eq!((slice(c.cost.span), c.cost.value), ("2.5", 2.5));
}

#[test]
fn numbers_keep_their_exact_value() {
    for (text, value) in [
        ("0", 0.0),
        ("1", 1.0),
        ("0.1", 0.1),
        ("123456789.000001", 123456789.000001),
        ("0.30000000000000004", 0.30000000000000004),
    ] {
        let file = parse(&format!("cost a = {text};")).unwrap();
        let Item::Cost(c) = &file.items[0] else {
            panic!()
        };
        assert_eq!(c.cost.value, value, "for {text}");
    }
}
