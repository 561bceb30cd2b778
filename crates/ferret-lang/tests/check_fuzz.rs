//! The checker never panics, and what it accepts satisfies the model's
//! invariants, on random mutations of the paper domain that still parse.

use ferret_lang::model::{Domain, Expr, FeatureKind, ValuePrior};
use ferret_lang::{check, parse};
use proptest::prelude::*;

const PAPER: &str = include_str!("../../../domains/paper.fer");

/// The paper domain without comment lines, cut into identifier-like words
/// and single other characters (whitespace runs kept whole).
fn tokens() -> Vec<String> {
    let src: String = PAPER
        .lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .map(|l| format!("{l}\n"))
        .collect();
    let mut out: Vec<String> = Vec::new();
    let word = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '?' || c == '.';
    for c in src.chars() {
        let join = match out.last() {
            Some(last) => {
                let l = last.chars().next().unwrap();
                (word(l) && word(c)) || (l.is_whitespace() && c.is_whitespace())
            }
            None => false,
        };
        if join {
            out.last_mut().unwrap().push(c);
        } else {
            out.push(c.to_string());
        }
    }
    out
}

const VOCAB: &[&str] = &[
    "?y",
    "?x",
    "?l",
    "?v",
    "cup",
    "bowl",
    "true",
    "false",
    "0",
    "1.5",
    "0.5",
    "3",
    "marked",
    "shape",
    "smell",
    "contains",
    "container",
    "locations",
    "places",
    "otherwise",
    "given",
    "and",
    "or",
    ",",
    "(",
    ")",
    "<",
    ">",
    "=",
    ";",
    "feature",
    "prior",
    "query",
    "cost",
    "for",
    "in",
    ":",
    "target",
    "unique",
];

#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize),
    Duplicate(usize),
    CopyFrom(usize, usize),
    Insert(usize, usize),
    Swap(usize, usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::Delete),
        any::<usize>().prop_map(Mutation::Duplicate),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::CopyFrom(a, b)),
        (any::<usize>(), 0..VOCAB.len()).prop_map(|(a, b)| Mutation::Insert(a, b)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Mutation::Swap(a, b)),
    ]
}

fn apply(tokens: &[String], muts: &[Mutation]) -> String {
    let mut t = tokens.to_vec();
    for m in muts {
        if t.is_empty() {
            break;
        }
        let n = t.len();
        match *m {
            Mutation::Delete(i) => {
                t.remove(i % n);
            }
            Mutation::Duplicate(i) => {
                let x = t[i % n].clone();
                t.insert(i % n, x);
            }
            Mutation::CopyFrom(i, j) => t[i % n] = t[j % n].clone(),
            Mutation::Insert(i, v) => t.insert(i % n, format!(" {} ", VOCAB[v])),
            Mutation::Swap(i, j) => t.swap(i % n, j % n),
        }
    }
    t.concat()
}

/// Whole-line mutations: deleting or duplicating items makes for unknown
/// names and duplicates while keeping the file parseable.
fn apply_lines(muts: &[(bool, usize)]) -> String {
    let mut lines: Vec<&str> = PAPER.lines().collect();
    for &(dup, i) in muts {
        let n = lines.len();
        if dup {
            lines.insert(i % n, lines[i % n]);
        } else {
            lines.remove(i % n);
        }
    }
    lines.join("\n")
}

fn walk(e: &Expr, d: &Domain, f: &mut dyn FnMut(&ferret_lang::model::Atom, &Domain)) {
    match e {
        Expr::Atom(a) => f(a, d),
        Expr::Junction(_, items) => {
            assert!(!items.is_empty());
            for i in items {
                walk(i, d, f);
            }
        }
        Expr::Each(each) => walk(each.body(), d, f),
    }
}

/// The invariants `model.rs` promises of every checked domain.
fn assert_invariants(d: &Domain) {
    let atom_ok = |a: &ferret_lang::model::Atom, d: &Domain| {
        assert!(a.feature().index() < d.features().len());
        assert_eq!(a.args().len(), d.feature(a.feature()).params().len());
    };
    for q in d.queries() {
        walk(q.body(), d, &mut { atom_ok });
    }
    for f in d.features() {
        match &f.kind() {
            FeatureKind::Simple(s) => {
                assert!(s.template().index() < d.templates().len());
                assert_eq!(
                    s.template_args().len(),
                    d.template(s.template()).params().len()
                );
                assert_eq!(s.priors().len(), s.values().len());
                if s.boolean() {
                    assert_eq!(s.values(), ["true", "false"]);
                }
                for p in s.priors() {
                    match p {
                        ValuePrior::Fixed(p) => assert!((0.0..=1.0).contains(p), "{p}"),
                        ValuePrior::Given(g) => {
                            // Every conditioning fact is simple, its
                            // arguments are the feature's, and the table
                            // has one case per joint value.
                            let mut cases = 1;
                            for c in g.on() {
                                let FeatureKind::Simple(on) = &d.feature(c.feature()).kind() else {
                                    panic!("conditioning feature is complex")
                                };
                                cases *= on.values().len();
                                assert!(c.args().iter().all(|&i| i < f.params().len()));
                            }
                            assert!(!g.on().is_empty());
                            assert_eq!(g.cases().len(), cases);
                            assert!(g.cases().iter().all(|p| (0.0..=1.0).contains(p)));
                        }
                    }
                }
            }
            FeatureKind::Complex(c) => walk(c.body(), d, &mut { atom_ok }),
        }
    }
}

fn check_src(src: &str) {
    let Ok(file) = parse(src) else { return };
    let (domain, diags) = check(&file);
    assert_eq!(
        domain.is_some(),
        !diags.iter().any(|d| d.is_error()),
        "{diags:#?}"
    );
    for d in &diags {
        assert!(!d.message.is_empty());
        assert!(
            d.span.start <= d.span.end && d.span.end <= src.len(),
            "{d:?}"
        );
        for (span, _) in &d.labels {
            assert!(span.start <= span.end && span.end <= src.len(), "{d:?}");
        }
        // Rendering a checker diagnostic does not panic either.
        let _ = d.render("paper.fer", src);
    }
    if let Some(d) = &domain {
        assert_invariants(d);
    }
}

#[test]
fn the_unmutated_domain_satisfies_the_invariants() {
    let (d, diags) = check(&parse(PAPER).unwrap());
    assert!(diags.is_empty());
    assert_invariants(&d.unwrap());
    // The token split loses nothing but comments.
    assert!(parse(&tokens().concat()).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn check_never_panics_on_token_mutations(muts in prop::collection::vec(mutation(), 1..5)) {
        check_src(&apply(&tokens(), &muts));
    }

    #[test]
    fn check_never_panics_on_line_mutations(muts in prop::collection::vec((any::<bool>(), any::<usize>()), 1..6)) {
        check_src(&apply_lines(&muts));
    }
}

/// The mutations are not vacuous: many mutants parse, and many of those are
/// rejected by the checker.
#[test]
fn mutants_often_parse_and_fail_the_check() {
    let toks = tokens();
    let (mut parsed, mut rejected) = (0, 0);
    for i in 0..toks.len() {
        for m in [Mutation::CopyFrom(i, i * 31 + 7), Mutation::Delete(i)] {
            let src = apply(&toks, &[m]);
            if let Ok(file) = parse(&src) {
                parsed += 1;
                check_src(&src);
                if check(&file).0.is_none() {
                    rejected += 1;
                }
            }
        }
    }
    assert!(parsed > toks.len() / 4, "only {parsed} mutants parse");
    assert!(rejected >= 20, "only {rejected} of {parsed} rejected");
}
