//! The printer: canonical text, and `parse(&print(&ast)) == Ok(ast)` for
//! random trees, with the spans of the reparsed tree checked against the text.

use ferret_lang::ast::*;
use ferret_lang::{parse, print};
use proptest::prelude::*;

const SAMPLE: &str = r#"// The kitchen domain of the paper.
domain kitchen;
/* templates */
smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
look-from(?obj:object,?l:location){
    robot-actions: (goto(?l); look(?obj))
}
feature shape(?x : object) : {cup, garbage-can} by look-at(?x);
feature observed-mark(?x : object, ?l : location) by look-from(?x, ?l);
feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);
feature marked(?x : object) := (or for ?l in locations(?x, 3) : (<observed-mark(?x, ?l)>));
prior observed-mark(?x, ?l) : 0.50;
prior smell(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.05, };
prior smell(?x) = garbage given shape(?x),content( ?x ) { (garbage-can,tea): 0.7, ( cup ): 0.1, otherwise: 0 };
prior in-sector( ?x,kitchen ) given shape(?x) {cup:0.6, otherwise:0.2};
cost approach = 4;
target   unique ;
query tea-cup = find(object(?x)):(and <shape(?x) = cup>,<contains(?x) = tea>).
"#;

const SAMPLE_PRINTED: &str = "domain kitchen;
smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
look-from(?obj : object, ?l : location){ robot-actions: (goto(?l);look(?obj)) }
feature shape(?x : object) : {cup, garbage-can} by look-at(?x);
feature observed-mark(?x : object, ?l : location) by look-from(?x, ?l);
feature contains(?x : object) = ?v := (and <empty(?x) = false>, <content(?x) = ?v>);
feature marked(?x : object) := (or for ?l in locations(?x, 3) : (<observed-mark(?x, ?l)>));
prior observed-mark(?x, ?l) : 0.5;
prior smell(?x) = ethanol given shape(?x) { cup: 0.8, otherwise: 0.05 };
prior smell(?x) = garbage given shape(?x), content(?x) { (garbage-can, tea): 0.7, (cup): 0.1, otherwise: 0 };
prior in-sector(?x, kitchen) given shape(?x) { cup: 0.6, otherwise: 0.2 };
cost approach = 4;
target unique;
query tea-cup = find(object(?x)):(and <shape(?x) = cup>, <contains(?x) = tea>);
";

#[test]
fn the_sample_prints_canonically_and_round_trips() {
    let file = parse(SAMPLE).unwrap();
    let printed = print(&file);
    assert_eq!(printed, SAMPLE_PRINTED);
    let again = parse(&printed).unwrap();
    assert_eq!(again, file);
    assert_eq!(print(&again), printed);
    check_spans(&printed, &again);
}

#[test]
fn the_papers_template_prints_verbatim() {
    let src = "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }";
    assert_eq!(print(&parse(src).unwrap()), format!("{src}\n"));
}

#[test]
fn numbers_print_with_f64_display() {
    for (value, text) in [
        (4.0, "4"),
        (2.5, "2.5"),
        (0.1 + 0.2, "0.30000000000000004"),
        (1e21, "1000000000000000000000"),
        (1e-7, "0.0000001"),
    ] {
        let file = File {
            items: vec![Item::Cost(CostDecl {
                action: name("a"),
                cost: Number {
                    value,
                    span: Span::default(),
                },
                span: Span::default(),
            })],
        };
        let printed = print(&file);
        assert_eq!(printed, format!("cost a = {text};\n"));
        assert_eq!(parse(&printed), Ok(file));
    }
}

#[test]
fn spans_are_ignored_by_equality_but_not_by_the_parser() {
    // The parser fills in real spans: a name's span is never the default one
    // except at offset 0.
    let file = parse("domain   k;").unwrap();
    let Item::Domain(d) = &file.items[0] else {
        panic!()
    };
    assert_eq!((d.name.span.start, d.name.span.end), (9, 10));
    assert_eq!((d.span.start, d.span.end), (0, 11));
}

// ---- random trees -------------------------------------------------------

fn name(text: &str) -> Name {
    Name {
        text: text.to_string(),
        span: Span::default(),
    }
}

fn var(n: &str) -> Var {
    Var {
        name: n.to_string(),
        span: Span::default(),
    }
}

/// Names, including contextual keywords (which are ordinary names outside
/// the positions where the grammar expects them).
const NAMES: &[&str] = &[
    "a",
    "cup",
    "gb-1",
    "smell-of",
    "x_y",
    "garbage-can",
    "object",
    "and",
    "or",
    "for",
    "in",
    "by",
    "given",
    "find",
    "robot-actions",
    "domain",
    "feature",
    "prior",
    "cost",
    "query",
    "otherwise",
    "a-",
    "Z9",
    "sensor",
    "when",
    "distance",
    "tpr",
    "target",
    "unique",
    "independent",
];
const VARS: &[&str] = &["x", "obj", "l", "v-1", "and"];
const ITEM_KEYWORDS: &[&str] = &["domain", "feature", "prior", "cost", "query", "sensor"];

fn any_name() -> impl Strategy<Value = Name> {
    prop::sample::select(NAMES).prop_map(name)
}

/// A template may not be named like an item keyword, nor a case value be
/// `otherwise` (which is the default case): those trees cannot be written.
fn template_name() -> impl Strategy<Value = Name> {
    prop::sample::select(NAMES)
        .prop_filter("item keyword", |n| !ITEM_KEYWORDS.contains(n))
        .prop_map(name)
}

fn case_value() -> impl Strategy<Value = Name> {
    prop::sample::select(NAMES)
        .prop_filter("otherwise", |n| *n != "otherwise")
        .prop_map(name)
}

fn any_var() -> impl Strategy<Value = Var> {
    prop::sample::select(VARS).prop_map(var)
}

fn any_number() -> impl Strategy<Value = Number> {
    prop_oneof![
        (0u32..1000).prop_map(f64::from),
        0.0f64..1.0,
        any::<f64>().prop_filter_map("finite", |v| v.is_finite().then_some(v.abs())),
    ]
    .prop_map(|value| Number {
        value,
        span: Span::default(),
    })
}

fn any_term() -> impl Strategy<Value = Term> {
    prop_oneof![
        any_var().prop_map(Term::Var),
        any_name().prop_map(Term::Symbol),
        any_number().prop_map(Term::Number),
    ]
}

fn any_call() -> impl Strategy<Value = Call> {
    (any_name(), prop::collection::vec(any_term(), 0..4)).prop_map(|(name, args)| Call {
        name,
        args,
        span: Span::default(),
    })
}

fn any_params() -> impl Strategy<Value = Vec<Param>> {
    prop::collection::vec(
        (any_var(), any_name()).prop_map(|(var, ty)| Param { var, ty }),
        1..4,
    )
}

fn any_junction() -> impl Strategy<Value = Junction> {
    prop_oneof![Just(Junction::And), Just(Junction::Or)]
}

fn any_expr() -> impl Strategy<Value = Expr> {
    let atom = (
        any_name(),
        prop::collection::vec(any_term(), 0..3),
        prop::option::of(any_term()),
    )
        .prop_map(|(feature, args, value)| {
            Expr::Atom(Atom {
                feature,
                args,
                value,
                span: Span::default(),
            })
        });
    atom.prop_recursive(3, 24, 4, |inner| {
        prop_oneof![
            (any_junction(), prop::collection::vec(inner.clone(), 1..4)).prop_map(|(op, items)| {
                Expr::Group {
                    op: Some(op),
                    items,
                    span: Span::default(),
                }
            }),
            inner.clone().prop_map(|e| Expr::Group {
                op: None,
                items: vec![e],
                span: Span::default(),
            }),
            (any_junction(), any_var(), any_call(), inner).prop_map(
                |(op, var, generator, body)| Expr::Each {
                    op,
                    var,
                    generator,
                    body: Box::new(body),
                    span: Span::default(),
                }
            ),
        ]
    })
}

fn any_rates() -> impl Strategy<Value = RatesDecl> {
    (any_number(), any_number(), prop::option::of(any_number())).prop_map(
        |(tpr, fpr, undecided)| RatesDecl {
            tpr,
            fpr,
            undecided,
            span: Span::default(),
        },
    )
}

fn any_bound() -> impl Strategy<Value = BoundDecl> {
    (any_number(), any::<bool>()).prop_map(|(metres, inclusive)| BoundDecl { metres, inclusive })
}

fn any_band() -> impl Strategy<Value = BandDecl> {
    prop_oneof![
        (any_bound(), any_bound()).prop_map(|(l, u)| (Some(l), Some(u))),
        any_bound().prop_map(|l| (Some(l), None)),
        any_bound().prop_map(|u| (None, Some(u))),
    ]
    .prop_map(|(lower, upper)| BandDecl {
        lower,
        upper,
        span: Span::default(),
    })
}

fn any_sensor() -> impl Strategy<Value = Item> {
    let body = prop_oneof![
        any_rates().prop_map(SensorBody::Fixed),
        prop::collection::vec(
            (prop::option::of(any_band()), any_rates()).prop_map(|(band, rates)| SensorCase {
                band,
                rates,
                span: Span::default(),
            }),
            1..4
        )
        .prop_map(SensorBody::Bands),
    ];
    (any_name(), body).prop_map(|(template, body)| {
        Item::Sensor(SensorDecl {
            template,
            body,
            span: Span::default(),
        })
    })
}

/// The right-hand side of a where-prior: `: P` or `given F(?vars) { ... }`.
fn any_where_body() -> impl Strategy<Value = PriorBody> {
    let d = Span::default();
    prop_oneof![
        any_number().prop_map(PriorBody::Fixed),
        (
            any_name(),
            prop::collection::vec(any_var(), 1..3),
            prop::collection::vec(
                (prop::option::of(case_value()), any_number()).prop_map(move |(value, p)| {
                    PriorCase {
                        values: value.map(|v| vec![v]),
                        p,
                        span: d,
                    }
                }),
                1..4
            )
        )
            .prop_map(|(feature, args, cases)| PriorBody::Given {
                on: vec![Condition { feature, args }],
                cases
            }),
    ]
}

fn any_item() -> impl Strategy<Value = Item> {
    let d = Span::default();
    prop_oneof![
        any_name().prop_map(move |name| Item::Domain(DomainDecl { name, span: d })),
        (
            template_name(),
            any_params(),
            prop::collection::vec(any_call(), 1..4)
        )
            .prop_map(move |(name, params, actions)| Item::Template(TemplateDecl {
                name,
                params,
                actions,
                span: d,
            })),
        (
            any_name(),
            any_params(),
            prop::option::of(prop::collection::vec(any_name(), 1..4)),
            any_call()
        )
            .prop_map(
                move |(name, params, values, by)| Item::Feature(FeatureDecl {
                    name,
                    params,
                    body: FeatureBody::Simple { values, by },
                    span: d,
                })
            ),
        (
            any_name(),
            any_params(),
            prop::option::of(any_var()),
            any_expr()
        )
            .prop_map(
                move |(name, params, value, expr)| Item::Feature(FeatureDecl {
                    name,
                    params,
                    body: FeatureBody::Complex { value, expr },
                    span: d,
                })
            ),
        (
            any_name(),
            prop::collection::vec(any_var(), 1..3),
            prop::option::of(any_name()),
            any_number()
        )
            .prop_map(move |(feature, args, value, p)| Item::Prior(PriorDecl {
                feature,
                args,
                value,
                body: PriorBody::Fixed(p),
                span: d,
            })),
        (
            any_name(),
            prop::collection::vec(any_var(), 0..3),
            prop::option::of(any_name()),
            // One or several conditioning facts; a case names one value
            // or a tuple of them (the parser takes any tuple, the checker
            // matches it against the facts).
            prop::collection::vec(
                (any_name(), prop::collection::vec(any_var(), 1..3))
                    .prop_map(|(feature, args)| Condition { feature, args }),
                1..4
            ),
            prop::collection::vec(
                (
                    prop::option::of(prop::collection::vec(case_value(), 1..4)),
                    any_number()
                )
                    .prop_map(move |(values, p)| { PriorCase { values, p, span: d } }),
                1..4
            )
        )
            .prop_map(move |(feature, args, value, on, cases)| {
                Item::Prior(PriorDecl {
                    feature,
                    args,
                    value,
                    body: PriorBody::Given { on, cases },
                    span: d,
                })
            }),
        (any_name(), any_number()).prop_map(move |(action, cost)| Item::Cost(CostDecl {
            action,
            cost,
            span: d,
        })),
        (any_name(), any_name(), any_var(), any_expr()).prop_map(
            move |(name, class, var, body)| Item::Query(QueryDecl {
                name,
                query: Query {
                    class,
                    var,
                    body,
                    span: d,
                },
                span: d,
            })
        ),
        (any_var(), any_name(), any_where_body()).prop_map(move |(var, sector, body)| {
            Item::WherePrior(WherePriorDecl {
                var,
                sector,
                body,
                keyword: d,
                span: d,
            })
        }),
        any_sensor(),
        prop_oneof![Just(TargetKind::Unique), Just(TargetKind::Independent)].prop_map(
            move |kind| Item::Target(TargetDecl {
                kind,
                kind_span: d,
                span: d,
            })
        ),
    ]
}

fn any_file() -> impl Strategy<Value = File> {
    prop::collection::vec(any_item(), 0..6).prop_map(|items| File { items })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn print_then_parse_gives_the_tree_back(file in any_file()) {
        let printed = print(&file);
        let parsed = parse(&printed);
        prop_assert_eq!(parsed.as_ref(), Ok(&file), "printed:\n{}", printed);
        let parsed = parsed.unwrap();
        prop_assert_eq!(print(&parsed), printed.clone());
        check_spans(&printed, &parsed);
    }
}

// ---- span checks --------------------------------------------------------

/// Asserts that every span of `file` (parsed from `src`) covers exactly the
/// text of its node.
fn check_spans(src: &str, file: &File) {
    let at = |s: Span| &src[s.start..s.end];
    let name = |n: &Name| assert_eq!(at(n.span), n.text);
    let var = |v: &Var| assert_eq!(at(v.span), format!("?{}", v.name));
    let number = |n: &Number| assert_eq!(at(n.span).parse::<f64>().unwrap(), n.value);
    let term = |t: &Term| match t {
        Term::Var(v) => var(v),
        Term::Symbol(n) => name(n),
        Term::Number(n) => number(n),
    };
    let call = |c: &Call| {
        name(&c.name);
        c.args.iter().for_each(term);
        assert_eq!(c.span.start, c.name.span.start);
        assert!(at(c.span).ends_with(')'));
    };
    fn expr(src: &str, e: &Expr, term: &dyn Fn(&Term), call: &dyn Fn(&Call)) {
        let at = |s: Span| &src[s.start..s.end];
        match e {
            Expr::Atom(a) => {
                assert_eq!(at(a.feature.span), a.feature.text);
                a.args.iter().for_each(term);
                a.value.iter().for_each(term);
                let text = at(a.span);
                assert!(text.starts_with('<') && text.ends_with('>'), "{text}");
            }
            Expr::Group { op, items, span } => {
                let text = at(*span);
                assert!(text.starts_with('(') && text.ends_with(')'), "{text}");
                if let Some(op) = op {
                    let word = if *op == Junction::And {
                        "(and "
                    } else {
                        "(or "
                    };
                    assert!(text.starts_with(word));
                }
                items.iter().for_each(|e| expr(src, e, term, call));
            }
            Expr::Each {
                var,
                generator,
                body,
                span,
                ..
            } => {
                let text = at(*span);
                assert!(text.starts_with('(') && text.ends_with(')'), "{text}");
                assert_eq!(at(var.span), format!("?{}", var.name));
                call(generator);
                expr(src, body, term, call);
            }
        }
    }
    let params = |ps: &[Param]| {
        for p in ps {
            var(&p.var);
            name(&p.ty);
        }
    };
    let prior_body = |body: &PriorBody| match body {
        PriorBody::Fixed(n) => number(n),
        PriorBody::Given { on, cases } => {
            for c in on {
                name(&c.feature);
                c.args.iter().for_each(var);
            }
            for c in cases {
                c.values.iter().flatten().for_each(name);
                number(&c.p);
                let text = at(c.span);
                let first = match &c.values {
                    None => "otherwise",
                    Some(vs) if text.starts_with('(') || vs.is_empty() => "(",
                    Some(vs) => vs[0].text.as_str(),
                };
                assert!(text.starts_with(first), "{text}");
                assert_eq!(c.span.end, c.p.span.end);
            }
        }
    };
    for item in &file.items {
        match item {
            Item::Domain(d) => {
                name(&d.name);
                assert!(at(d.span).starts_with("domain ") && at(d.span).ends_with(';'));
            }
            Item::Template(t) => {
                name(&t.name);
                params(&t.params);
                t.actions.iter().for_each(call);
                assert_eq!(t.span.start, t.name.span.start);
                assert!(at(t.span).ends_with('}'));
            }
            Item::Feature(f) => {
                name(&f.name);
                params(&f.params);
                match &f.body {
                    FeatureBody::Simple { values, by } => {
                        values.iter().flatten().for_each(name);
                        call(by);
                    }
                    FeatureBody::Complex { value, expr: e } => {
                        value.iter().for_each(var);
                        expr(src, e, &term, &call);
                    }
                }
                assert!(at(f.span).starts_with("feature ") && at(f.span).ends_with(';'));
            }
            Item::Prior(p) => {
                name(&p.feature);
                p.args.iter().for_each(var);
                p.value.iter().for_each(name);
                prior_body(&p.body);
                assert!(at(p.span).starts_with("prior ") && at(p.span).ends_with(';'));
            }
            Item::WherePrior(w) => {
                var(&w.var);
                name(&w.sector);
                assert_eq!(at(w.keyword), "in-sector");
                prior_body(&w.body);
                assert!(at(w.span).starts_with("prior ") && at(w.span).ends_with(';'));
            }
            Item::Cost(c) => {
                name(&c.action);
                number(&c.cost);
                assert!(at(c.span).starts_with("cost ") && at(c.span).ends_with(';'));
            }
            Item::Query(q) => {
                name(&q.name);
                name(&q.query.class);
                var(&q.query.var);
                expr(src, &q.query.body, &term, &call);
                assert!(at(q.query.span).starts_with("find("));
                assert_eq!(q.query.span.end, body_end(&q.query.body));
                assert!(at(q.span).starts_with("query ") && at(q.span).ends_with(';'));
            }
            Item::Sensor(s) => {
                name(&s.template);
                let rates = |r: &RatesDecl| {
                    number(&r.tpr);
                    number(&r.fpr);
                    r.undecided.iter().for_each(number);
                    let text = at(r.span);
                    assert!(text.starts_with('{') && text.ends_with('}'), "{text}");
                };
                match &s.body {
                    SensorBody::Fixed(r) => rates(r),
                    SensorBody::Bands(cases) => {
                        for c in cases {
                            rates(&c.rates);
                            assert_eq!(c.span.end, c.rates.span.end);
                            match &c.band {
                                None => assert!(at(c.span).starts_with("otherwise ")),
                                Some(b) => {
                                    assert!(at(c.span).starts_with("when "));
                                    b.lower
                                        .iter()
                                        .chain(&b.upper)
                                        .for_each(|x| number(&x.metres));
                                    assert!(at(b.span).contains("distance"));
                                }
                            }
                        }
                    }
                }
                assert!(at(s.span).starts_with("sensor ") && at(s.span).ends_with(';'));
            }
            Item::Target(t) => {
                assert_eq!(at(t.kind_span), t.kind.word());
                assert_eq!(at(t.span), format!("target {};", t.kind.word()));
            }
        }
    }
}

fn body_end(e: &Expr) -> usize {
    match e {
        Expr::Atom(a) => a.span.end,
        Expr::Group { span, .. } | Expr::Each { span, .. } => span.end,
    }
}
