//! Shared helpers: a small DSL for formulas over tests `x0, x1, ...`, and
//! a brute-force solver independent of the crate's canonical form.

use ferret_eval::Instance;
use ferret_eval::generate::{Family, Shape};
use ferret_eval::wire::{CandidateJson, FeatureJson, InstanceJson, TestJson, TestsJson};

pub const TOL: f64 = 1e-9;

pub fn t(i: usize) -> FeatureJson {
    FeatureJson::test(format!("x{i}"))
}
pub fn and(kids: Vec<FeatureJson>) -> FeatureJson {
    FeatureJson::And(kids)
}
pub fn or(kids: Vec<FeatureJson>) -> FeatureJson {
    FeatureJson::Or(kids)
}

/// Tests x0.. with these p and costs (no travel), candidates K1.. with these features.
pub fn wire(p: &[f64], cost: &[f64], features: Vec<FeatureJson>) -> InstanceJson {
    InstanceJson {
        start: None,
        distances: None,
        tests: TestsJson(
            p.iter()
                .zip(cost)
                .enumerate()
                .map(|(i, (&p, &cost))| (format!("x{i}"), TestJson { p, cost, at: None }))
                .collect(),
        ),
        candidates: CandidateJson::numbered(features),
    }
}

/// Small families, shape-major: every shape, 1 to 6 tests.
/// The four shapes the random instances of the tests are drawn in.
pub const SHAPES: [Shape; 4] = [
    Shape::OrOfAnds,
    Shape::AndOfOrs,
    Shape::Depth3,
    Shape::Random(3),
];

pub fn small_families(travel: bool) -> Vec<Family> {
    let shapes = SHAPES;
    shapes
        .into_iter()
        .flat_map(|shape| {
            (1..=6).map(move |tests| Family {
                tests,
                shape,
                travel,
            })
        })
        .collect()
}

pub fn inst(p: &[f64], cost: &[f64], features: Vec<FeatureJson>) -> Instance {
    Instance::from_wire(wire(p, cost, features)).expect("valid")
}

pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOL * (1.0 + b.abs())
}

/// Three-valued evaluation of a wire feature under σ (tests by index).
fn eval(f: &FeatureJson, sigma: &[Option<bool>], index: &dyn Fn(&str) -> usize) -> Option<bool> {
    match f {
        FeatureJson::Test(n) => sigma[index(n)],
        FeatureJson::And(k) => {
            let v: Vec<_> = k.iter().map(|c| eval(c, sigma, index)).collect();
            if v.contains(&Some(false)) {
                Some(false)
            } else if v.iter().all(|x| *x == Some(true)) {
                Some(true)
            } else {
                None
            }
        }
        FeatureJson::Or(k) => {
            let v: Vec<_> = k.iter().map(|c| eval(c, sigma, index)).collect();
            if v.contains(&Some(true)) {
                Some(true)
            } else if v.iter().all(|x| *x == Some(false)) {
                Some(false)
            } else {
                None
            }
        }
    }
}

/// The minimum expected cost over *all* adaptive policies, by enumerating
/// decision trees on the raw σ: every unknown test may be chosen next,
/// relevant or not. Uses the wire form only (not the crate's arena).
pub fn brute_force(w: &InstanceJson) -> f64 {
    let names: Vec<&str> = w.tests.0.iter().map(|(n, _)| n.as_str()).collect();
    let index = |n: &str| names.iter().position(|m| *m == n).expect("declared");
    let root = FeatureJson::Or(w.candidates.iter().map(|c| c.feature.clone()).collect());
    let tests: Vec<&TestJson> = w.tests.0.iter().map(|(_, t)| t).collect();
    fn go(
        root: &FeatureJson,
        tests: &[&TestJson],
        start: Option<[f64; 2]>,
        sigma: &mut Vec<Option<bool>>,
        pos: Option<[f64; 2]>,
        index: &dyn Fn(&str) -> usize,
    ) -> f64 {
        if eval(root, sigma, index).is_some() {
            return 0.0;
        }
        let mut best = f64::INFINITY;
        for i in 0..tests.len() {
            if sigma[i].is_some() {
                continue;
            }
            let t = tests[i];
            let (travel, next) = match (start, t.at) {
                (Some(_), Some(a)) => {
                    let from = pos.expect("travel");
                    ((from[0] - a[0]).hypot(from[1] - a[1]), Some(a))
                }
                _ => (0.0, pos),
            };
            let mut q = travel + t.cost;
            for (v, w) in [(true, t.p), (false, 1.0 - t.p)] {
                if w > 0.0 {
                    sigma[i] = Some(v);
                    q += w * go(root, tests, start, sigma, next, index);
                }
            }
            sigma[i] = None;
            best = best.min(q);
        }
        best
    }
    let mut sigma = vec![None; tests.len()];
    go(&root, &tests, w.start, &mut sigma, w.start, &index)
}
