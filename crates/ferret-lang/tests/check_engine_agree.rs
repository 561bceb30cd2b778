//! What the engine cannot run is refused by the checker, with a span and a
//! reason: arguments of the wrong kind, constants where the engine binds a
//! perceived object, an unused value variable, queries nested past
//! `MAX_NESTING`, generators past `MAX_LOCATIONS`. (The engine's builder no
//! longer re-validates queries, so this is the only place they are refused.)

use ferret_lang::{Diagnostic, DiagnosticKind as K, Domain, MAX_LOCATIONS, MAX_NESTING};

/// The paper's shapes and marks, every snippet is appended to it.
const BASE: &str = "\
shape-of(?obj : object){ robot-actions: (look-at(?obj)) }
look-for-mark(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
feature shape(?x : object) : {gas-bottle, cup} by shape-of(?x);
feature observed-mark(?x : object, ?l : location) by look-for-mark(?x, ?l);
feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
";

fn errors(snippet: &str) -> (String, Vec<Diagnostic>) {
    let src = format!("{BASE}{snippet}\n");
    let diags = match Domain::parse(&src) {
        Ok(_) => Vec::new(),
        Err(d) => d.into_iter().filter(Diagnostic::is_error).collect(),
    };
    (src, diags)
}

#[test]
fn what_the_engine_cannot_bind_is_refused_with_its_place() {
    // (snippet, kind, words of the message, text under the span)
    let cases: &[(&str, K, &str, &str)] = &[
        (
            "query q = find(object(?x)):(<marked(gb-1)>).",
            K::WrongType,
            "`gb-1` is a constant where `marked` needs a variable: the first argument is the object the feature is about",
            "gb-1",
        ),
        (
            "query q = find(object(?x)):(<marked(wrong)>).",
            K::WrongType,
            "`wrong` is a constant where `marked` needs a variable",
            "wrong",
        ),
        (
            "query q = find(object(?x)):(<shape(gb-1) = cup>).",
            K::WrongType,
            "`gb-1` is a constant where `shape` needs a variable",
            "gb-1",
        ),
        (
            "query q = find(object(?x)):(<marked(3)>).",
            K::WrongType,
            "`3` is a constant where `marked` needs a variable: objects and locations are named",
            "3",
        ),
        (
            "query q = find(object(?x)):(<observed-mark(?x, gb-1-l2)>).",
            K::WrongType,
            "a location is one generated around an object",
            "gb-1-l2",
        ),
        (
            "feature near(?x : object, ?y : object) := (<shape(?y) = cup>);\n\
             query q = find(object(?x)):(<near(?x, table-1)>).",
            K::WrongType,
            "`table-1` is a constant where `near` needs a variable: a complex feature's arguments",
            "table-1",
        ),
        (
            "query q = find(object(?x)):(or for ?l in locations(?x) : <marked(?l)>).",
            K::WrongType,
            "`?l` is a location, but `marked` expects an object here",
            "?l",
        ),
        (
            "query q = find(object(?x)):(<observed-mark(?x, ?x)>).",
            K::WrongType,
            "`?x` is an object, but `observed-mark` expects a location here",
            "?x",
        ),
        (
            "query q = find(object(?x)):(or for ?l in locations(?x) : <shape(?l) = cup>).",
            K::WrongType,
            "`?l` is a location, but `shape` expects an object here",
            "?l",
        ),
        (
            "query q = find(object(?x)):(or for ?l in locations(?x) : (or for ?m in locations(?l) : <observed-mark(?x, ?m)>)).",
            K::WrongType,
            "`?l` is a location: locations are generated around an object",
            "?l",
        ),
        (
            "feature s(?x : object) = ?v := (and <shape(?x) = ?v>, <marked(?v)>);",
            K::WrongType,
            "`?v` is the feature's value variable: it can only be a value",
            "?v",
        ),
        (
            "feature s2(?x : object) = ?v := (<shape(?x) = cup>);",
            K::Invalid,
            "the value variable `?v` of `s2` is not used in its definition",
            "?v",
        ),
        (
            "feature m(?x : object) := (or for ?l in locations(?x, 4294967295) : <observed-mark(?x, ?l)>);",
            K::Limit,
            "4294967295 locations per object is past the limit of 1000 (MAX_LOCATIONS)",
            "4294967295",
        ),
    ];
    let mut failures = Vec::new();
    for &(snippet, kind, words, span_text) in cases {
        let (src, diags) = errors(snippet);
        let hit = diags.iter().find(|d| d.kind == kind);
        match hit {
            Some(d) if d.message.contains(words) && &src[d.span.start..d.span.end] == span_text => {
                if d.help.is_none() && kind == K::WrongType {
                    failures.push(format!("{snippet}: no help"));
                }
            }
            _ => failures.push(format!(
                "{snippet}\n  expected {kind:?} {words:?} at {span_text:?}\n  got {diags:#?}"
            )),
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_used_value_variable_and_typed_arguments_are_accepted() {
    for snippet in [
        "feature s(?x : object) = ?v := (and <shape(?x) = ?v>, <marked(?x)>);\n\
         query q = find(object(?x)):(<s(?x) = cup>).",
        "query q = find(object(?x)):(or for ?l in locations(?x) : <observed-mark(?x, ?l)>).",
        "query q = find(object(?x)):(or for ?l in locations(?x, 1000) : <observed-mark(?x, ?l)>).",
        // A symbol names an object as a later argument of a simple feature.
        "near-of(?o : object, ?p : object){ robot-actions: (look-at(?o);look-at(?p)) }\n\
         feature near(?x : object, ?y : object) by near-of(?x, ?y);\n\
         query q = find(cup(?x)):(<near(?x, table-1)>).",
    ] {
        let (_, diags) = errors(snippet);
        assert!(diags.is_empty(), "{snippet}: {diags:#?}");
    }
    assert_eq!(
        MAX_LOCATIONS, 1000,
        "the accepted case above sits at the limit"
    );
}

/// A chain of `n` complex features, each `(and <previous>)`, and a query of
/// the last: its nesting is 1 + 2·(n − 1) (one level per use of a complex
/// feature, one per `and`; the first feature's body is a simple atom).
fn chain(n: usize) -> String {
    let mut s = String::from("feature c0(?x : object) := (<shape(?x) = cup>);\n");
    for i in 1..n {
        s.push_str(&format!(
            "feature c{i}(?x : object) := (and <c{}(?x)>);\n",
            i - 1
        ));
    }
    s.push_str(&format!("query q = find(object(?x)):(<c{}(?x)>).", n - 1));
    s
}

#[test]
fn queries_nest_at_most_max_nesting_levels() {
    assert_eq!(MAX_NESTING, 64);
    // 32 features: 63 levels, accepted.
    let (_, diags) = errors(&chain(32));
    assert!(diags.is_empty(), "{diags:#?}");
    // 33 features: 65 levels, refused at the query and at the feature
    // whose use first crosses the limit (c32 is unusable in any query).
    let (src, diags) = errors(&chain(33));
    let at: Vec<(&str, &str)> = diags
        .iter()
        .map(|d| (&src[d.span.start..d.span.end], d.message.as_str()))
        .collect();
    assert_eq!(at.len(), 2, "{at:#?}");
    assert!(diags.iter().all(|d| d.kind == K::Limit));
    assert_eq!(at[0].0, "c32");
    assert!(at[0].1.contains("nests 65 levels deep"), "{}", at[0].1);
    assert_eq!(at[1].0, "q");
    assert!(
        at[1].1.contains("query `q` nests 65 levels deep once its complex features are expanded, past the limit of 64 (MAX_NESTING)"),
        "{}",
        at[1].1
    );
    // A long chain is refused once, not once per feature, and without
    // deep recursion in the checker (5 000 levels overflowed the engine).
    let (_, diags) = errors(&chain(5000));
    assert_eq!(diags.len(), 2, "{:#?}", &diags[..diags.len().min(3)]);
}

#[test]
fn a_query_parsed_alone_is_held_to_the_same_limits() {
    // c31's atom nests 63 levels; under an `and` and an `or`, 65.
    let d = Domain::parse(&format!("{BASE}{}", chain(32))).unwrap();
    let err = d
        .parse_query("find(object(?x)):(and (or <c31(?x)>, <marked(?x)>))")
        .unwrap_err();
    assert_eq!(err.len(), 1, "{err:#?}");
    assert_eq!(err[0].kind, K::Limit);
    assert!(
        err[0].message.contains("nests 65 levels"),
        "{}",
        err[0].message
    );
    let err = d
        .parse_query("find(object(?x)):(<marked(gb-1)>)")
        .unwrap_err();
    assert_eq!(err[0].kind, K::WrongType);
    assert!(d.parse_query("find(object(?x)):(<c31(?x)>)").is_ok());
}

/// Trees the engine would build per candidate, past `MAX_TREE_NODES`: a
/// feature doubled at each of 30 levels (2^31 leaves, 61 levels deep, so
/// within `MAX_NESTING`) and two nested generators of 1 000 locations
/// (10^6 leaves). Both used to pass the checker and exhaust memory at the
/// first percept; each is refused where the tree first grows too large.
#[test]
fn trees_past_max_tree_nodes_are_refused() {
    use ferret_lang::MAX_TREE_NODES;
    let mut doubling = String::from("feature d0(?x : object) := (and <marked(?x)>);\n");
    for i in 1..=30 {
        doubling += &format!(
            "feature d{i}(?x : object) := (and <d{p}(?x)>, <d{p}(?x)>);\n",
            p = i - 1
        );
    }
    doubling += "query q = find(object(?x)):(<d30(?x)>).";
    // marked: an `or` of 3 leaves, 4 nodes; d0: 5; d_i: 1 + 2·d_{i-1}, so
    // d_i = 6·2^i − 1: d10 = 6 143 is within the limit, d11 = 12 287 is not.
    let nested = "feature n(?x : object) := (or for ?l in locations(?x, 1000) : \
                  (or for ?m in locations(?x, 1000) : <observed-mark(?x, ?m)>));\n\
                  query q = find(object(?x)):(<n(?x)>).";
    // Each is refused twice: where a feature first grows too large and at
    // the query, with the node counts derived above (nested: 1 + 1 000 ·
    // (1 + 1 000) nodes under n, one more for the root).
    for (name, snippet, at, feature_nodes, query_nodes) in [
        (
            "doubling",
            doubling.as_str(),
            "d11",
            6 * (1u64 << 11),
            6 * (1u64 << 30),
        ),
        ("nested generators", nested, "n", 1_001_002, 1_001_002),
    ] {
        let (src, diags) = errors(snippet);
        let limit: Vec<(&str, &str)> = diags
            .iter()
            .filter(|d| d.kind == K::Limit)
            .map(|d| (&src[d.span.start..d.span.end], d.message.as_str()))
            .collect();
        let past = format!("past the limit of {MAX_TREE_NODES} (MAX_TREE_NODES)");
        assert_eq!(
            limit,
            [
                (at, format!("a use of feature `{at}` expands to {feature_nodes} tree nodes per candidate, {past}").as_str()),
                ("q", format!("query `q` expands to {query_nodes} tree nodes per candidate, {past}").as_str()),
            ],
            "{name}"
        );
    }
    // One level less of doubling is accepted: d10 under the query root is
    // 6 144 nodes.
    let mut ok = String::from("feature d0(?x : object) := (and <marked(?x)>);\n");
    for i in 1..=10 {
        ok += &format!(
            "feature d{i}(?x : object) := (and <d{p}(?x)>, <d{p}(?x)>);\n",
            p = i - 1
        );
    }
    ok += "query q = find(object(?x)):(<d10(?x)>).";
    assert_eq!(errors(&ok).1, vec![]);
}
