//! P(candidate) under `CheckMode::Bayes` against brute force (issue 13):
//! random small domains whose query leaves share facts and whose priors are
//! conditioned on one or several earlier features (chains included), with
//! random noisy readings. The brute force enumerates every joint value of
//! all the domain's features, written here independently of the engine: the
//! prior tables and the sensors' likelihoods are the ones the test wrote
//! into the domain's source.

use crate::common;

use common::p_of;
use std::sync::{Arc, Mutex};

use ferret_core::strategy::{Choice, FeatureView, Strategy as Criterion};
use ferret_core::{CheckMode, Engine, EngineConfig, ObjectPercept, Observation, Observed};
use ferret_lang::Domain;
use proptest::prelude::*;

/// A random query over features `f0..fK`, asking values by index.
#[derive(Clone, Debug)]
enum Q {
    Leaf(usize, usize),
    And(Vec<Q>),
    Or(Vec<Q>),
}

/// One feature of a random domain.
#[derive(Debug)]
struct Feature {
    values: usize,
    parents: Vec<usize>,
    /// P(value | parents' values), one row per joint value of the parents
    /// (row-major, the last parent fastest).
    table: Vec<Vec<f64>>,
    tpr: f64,
    fpr: f64,
}

/// Draws numbers in [0, 1) from a list proptest generated, cyclically.
struct Draw<'a>(&'a [f64], usize);

impl Draw<'_> {
    fn next(&mut self) -> f64 {
        let x = self.0[self.1 % self.0.len()];
        self.1 += 1;
        x
    }
    fn below(&mut self, n: usize) -> usize {
        ((self.next() * n as f64) as usize).min(n - 1)
    }
}

fn features(k: usize, d: &mut Draw) -> Vec<Feature> {
    (0..k)
        .map(|i| {
            let values = 2 + d.below(2);
            // Up to two parents among the earlier features: a DAG, with
            // chains whenever a parent has parents of its own.
            let mut parents: Vec<usize> = (0..i).filter(|_| d.next() < 0.5).collect();
            parents.truncate(2);
            let rows: usize = parents.iter().map(|_| 3).product::<usize>().max(1);
            let table = (0..rows)
                .map(|_| {
                    let p0 = 0.05 + 0.9 * d.next();
                    if values == 2 {
                        vec![p0, 1.0 - p0]
                    } else {
                        let p1 = (1.0 - p0) * (0.1 + 0.8 * d.next());
                        vec![p0, p1, 1.0 - p0 - p1]
                    }
                })
                .collect();
            let tpr = 0.6 + 0.35 * d.next();
            let fpr = (1.0 - tpr) / (values - 1) as f64 * (0.05 + 0.9 * d.next());
            Feature {
                values,
                parents,
                table,
                tpr,
                fpr,
            }
        })
        .collect()
}

/// The row of `f`'s table for the parents' values in `assign`. Rows are
/// laid out for 3 values per parent, so that the layout does not depend on
/// the parents' actual value counts; unused rows are never read.
fn row<'a>(f: &'a Feature, assign: &[usize]) -> &'a [f64] {
    let index = f.parents.iter().fold(0, |acc, &p| acc * 3 + assign[p]);
    &f.table[index]
}

fn value(i: usize, j: usize) -> String {
    format!("f{i}v{j}")
}

fn source(fs: &[Feature], q: &Q) -> String {
    let mut src = String::new();
    for (i, f) in fs.iter().enumerate() {
        let values: Vec<String> = (0..f.values).map(|j| value(i, j)).collect();
        src.push_str(&format!(
            "t{i}(?o : object){{ robot-actions: (look-at(?o)) }}\n\
             feature f{i}(?x : object) : {{{}}} by t{i}(?x);\n\
             sensor t{i} {{ tpr: {}, fpr: {} }};\n",
            values.join(", "),
            f.tpr,
            f.fpr
        ));
        // Every value but the last gets a prior; the last takes what is left.
        for j in 0..f.values - 1 {
            if f.parents.is_empty() {
                src.push_str(&format!(
                    "prior f{i}(?x) = {} : {};\n",
                    value(i, j),
                    f.table[0][j]
                ));
                continue;
            }
            let on: Vec<String> = f.parents.iter().map(|p| format!("f{p}(?x)")).collect();
            let mut cases = Vec::new();
            let mut tuple = vec![0usize; fs.len()];
            let sizes: Vec<usize> = f.parents.iter().map(|&p| fs[p].values).collect();
            let mut digits = vec![0usize; sizes.len()];
            loop {
                for (k, &p) in f.parents.iter().enumerate() {
                    tuple[p] = digits[k];
                }
                let names: Vec<String> = f.parents.iter().map(|&p| value(p, tuple[p])).collect();
                let label = match names.as_slice() {
                    [one] => one.clone(),
                    many => format!("({})", many.join(", ")),
                };
                cases.push(format!("{label}: {}", row(f, &tuple)[j]));
                // Next tuple, last parent fastest.
                let mut k = digits.len();
                loop {
                    if k == 0 {
                        break;
                    }
                    k -= 1;
                    digits[k] += 1;
                    if digits[k] < sizes[k] {
                        break;
                    }
                    digits[k] = 0;
                    if k == 0 {
                        k = usize::MAX;
                        break;
                    }
                }
                if k == usize::MAX {
                    break;
                }
            }
            src.push_str(&format!(
                "prior f{i}(?x) = {} given {} {{ {} }};\n",
                value(i, j),
                on.join(", "),
                cases.join(", ")
            ));
        }
    }
    src.push_str(&format!(
        "query q = find(object(?x)):{}.\n",
        match q {
            Q::Leaf(..) => format!("({})", expr(q)),
            _ => expr(q),
        }
    ));
    src
}

fn expr(q: &Q) -> String {
    match q {
        Q::Leaf(i, j) => format!("<f{i}(?x) = {}>", value(*i, *j)),
        Q::And(items) | Q::Or(items) => {
            let op = if matches!(q, Q::And(_)) { "and" } else { "or" };
            let items: Vec<String> = items.iter().map(expr).collect();
            format!("({op} {})", items.join(", "))
        }
    }
}

fn holds(q: &Q, assign: &[usize]) -> bool {
    match q {
        Q::Leaf(i, j) => assign[*i] == *j,
        Q::And(items) => items.iter().all(|q| holds(q, assign)),
        Q::Or(items) => items.iter().any(|q| holds(q, assign)),
    }
}

/// Clamps the query's leaves to the domain's features and values.
fn clamp(q: Q, fs: &[Feature]) -> Q {
    match q {
        Q::Leaf(i, j) => {
            let i = i % fs.len();
            Q::Leaf(i, j % fs[i].values)
        }
        Q::And(items) => Q::And(items.into_iter().map(|q| clamp(q, fs)).collect()),
        Q::Or(items) => Q::Or(items.into_iter().map(|q| clamp(q, fs)).collect()),
    }
}

fn features_of(q: &Q, out: &mut Vec<usize>) {
    match q {
        Q::Leaf(i, _) => out.push(*i),
        Q::And(items) | Q::Or(items) => items.iter().for_each(|q| features_of(q, out)),
    }
}

/// P(query | readings) by enumerating every joint value of every feature.
fn brute_force(fs: &[Feature], q: &Q, readings: &[(usize, usize)]) -> f64 {
    let mut assign = vec![0usize; fs.len()];
    let (mut total, mut yes) = (0.0, 0.0);
    loop {
        let mut w = 1.0;
        for (i, f) in fs.iter().enumerate() {
            w *= row(f, &assign)[assign[i]];
        }
        for &(i, read) in readings {
            w *= if assign[i] == read {
                fs[i].tpr
            } else {
                fs[i].fpr
            };
        }
        total += w;
        if holds(q, &assign) {
            yes += w;
        }
        let mut k = 0;
        while k < fs.len() {
            assign[k] += 1;
            if assign[k] < fs[k].values {
                break;
            }
            assign[k] = 0;
            k += 1;
        }
        if k == fs.len() {
            return yes / total;
        }
    }
}

fn query() -> impl Strategy<Value = Q> {
    let leaf = (0usize..4, 0usize..3).prop_map(|(i, j)| Q::Leaf(i, j));
    leaf.prop_recursive(3, 8, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Q::And),
            prop::collection::vec(inner, 2..4).prop_map(Q::Or),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn p_candidate_is_exact(
        k in 1usize..5,
        numbers in prop::collection::vec(0.0f64..1.0, 64),
        q in query(),
        picks in prop::collection::vec((0usize..16, 0usize..3), 0..5),
    ) {
        let mut draw = Draw(&numbers, 0);
        let fs = features(k, &mut draw);
        let q = clamp(q, &fs);
        let src = source(&fs, &q);
        let d = Domain::parse(&src).unwrap_or_else(|e| panic!("{src}\n{e:#?}"));
        // Readings of the query's features and of those they are
        // conditioned on (the engine does not use readings of facts outside
        // a candidate's network: docs/language.md).
        let mut closure = Vec::new();
        features_of(&q, &mut closure);
        let mut at = 0;
        while at < closure.len() {
            for &p in &fs[closure[at]].parents {
                if !closure.contains(&p) {
                    closure.push(p);
                }
            }
            at += 1;
        }
        closure.sort_unstable();
        closure.dedup();
        let readings: Vec<(usize, usize)> = picks
            .iter()
            .map(|&(i, v)| {
                let i = closure[i % closure.len()];
                (i, v % fs[i].values)
            })
            .collect();
        let config = EngineConfig {
            check_mode: CheckMode::Bayes,
            // No leaf is decided: P(candidate) is the posterior itself.
            accept: 1.0,
            reject: 0.0,
            max_readings: 100,
            ..EngineConfig::default()
        };
        let qq = d.query("q").unwrap().clone();
        let mut e = Engine::builder(d, qq).seed(0).config(config.clone()).build();
        e.perceive([ObjectPercept::new("a", "thing").into()]).unwrap();
        for &(i, v) in &readings {
            let name = format!("f{i}");
            let obs = Observation::new(&name, &["a"], Observed::from(value(i, v)));
            e.perceive([obs.into()]).unwrap();
        }
        let want = brute_force(&fs, &q, &readings);
        let got = p_of(&e, "a");
        prop_assert!((got - want).abs() < 1e-9, "{src}\nreadings {readings:?}: engine {got}, brute force {want}");
        // Every feature and sub-feature, as a strategy reads it.
        let seen = Arc::new(Mutex::new(Vec::new()));
        let (d, qq) = (e.domain().clone(), e.query().clone());
        let mut e = Engine::builder(d, qq)
            .seed(0)
            .config(config)
            .strategy(Recorder(seen.clone()))
            .build();
        e.perceive([ObjectPercept::new("a", "thing").into()]).unwrap();
        for &(i, v) in &readings {
            let name = format!("f{i}");
            let obs = Observation::new(&name, &["a"], Observed::from(value(i, v)));
            e.perceive([obs.into()]).unwrap();
        }
        e.next_decision();
        let seen = seen.lock().unwrap().clone();
        // The root's features are the query's top-level items.
        let top = match &q {
            Q::And(items) => items.clone(),
            other => vec![other.clone()],
        };
        let mut want = Vec::new();
        for item in &top {
            expected(&fs, item, &readings, &mut want);
        }
        prop_assert_eq!(seen.len(), want.len(), "{}", src);
        for (k, (got, want)) in seen.iter().zip(&want).enumerate() {
            prop_assert!((got - want).abs() < 1e-9, "{src}\nreadings {readings:?}: node {k} (preorder under the root): engine {got}, brute force {want}");
        }
    }
}

/// P(sub-query | readings) by brute force for `q` and every node under
/// it, in preorder.
fn expected(fs: &[Feature], q: &Q, readings: &[(usize, usize)], out: &mut Vec<f64>) {
    out.push(brute_force(fs, q, readings));
    if let Q::And(items) | Q::Or(items) = q {
        for item in items {
            expected(fs, item, readings, out);
        }
    }
}

/// A strategy that records, at the choice of a candidate, the probability
/// of every node under the candidate's root, in preorder.
struct Recorder(Arc<Mutex<Vec<f64>>>);

fn preorder(f: &FeatureView<'_>, out: &mut Vec<f64>) {
    out.push(f.probability());
    for child in f.open_children() {
        preorder(&child, out);
    }
}

impl Criterion for Recorder {
    fn score(&mut self, choice: &Choice<'_, '_>) -> f64 {
        if let Choice::Candidate(c) = choice {
            let mut out = Vec::new();
            for feature in c.root().open_children() {
                preorder(&feature, &mut out);
            }
            *self.0.lock().unwrap() = out;
        }
        0.0
    }
}
