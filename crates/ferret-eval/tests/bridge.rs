//! The instance→engine bridge: engine strategies evaluated exactly, and
//! cross-checked against the reference policies on abstract states.

use crate::common;

use common::{and, close, inst, or, t};
use ferret_core::{Nearest, Probability, Strategy};
use ferret_eval::bridge::{Bridge, engine_cost};
use ferret_eval::generate::{Family, Shape};
use ferret_eval::{Instance, State, evaluate, policy};
use rand::SeedableRng;
use rand::rngs::ChaCha8Rng;

fn paper() -> Box<dyn Strategy> {
    Box::new(Probability)
}

fn families() -> Vec<Family> {
    [false, true]
        .into_iter()
        .flat_map(common::small_families)
        .collect()
}

#[test]
fn issue_vectors_through_the_engine() {
    // AND of three: paper 4.15.
    let i = inst(
        &[0.9, 0.5, 0.2],
        &[1.0, 2.0, 3.0],
        vec![and(vec![t(0), t(1), t(2)])],
    );
    let c = engine_cost(&i, &paper).unwrap();
    assert!(close(c, 4.15), "{c}");
    // K1/K2/K3: paper 7.358.
    let i = inst(
        &[0.6, 0.7, 0.9, 0.8, 0.5],
        &[1.0, 2.0, 4.0, 3.0, 1.0],
        vec![and(vec![t(0), t(1)]), and(vec![t(2), t(3)]), t(4)],
    );
    let c = engine_cost(&i, &paper).unwrap();
    assert!(close(c, 7.358), "{c}");
    // (x0 ∧ x1) ∨ x2: paper 5.89.
    let i = inst(
        &[0.9, 0.9, 0.8],
        &[3.0, 3.0, 1.0],
        vec![or(vec![and(vec![t(0), t(1)]), t(2)])],
    );
    let c = engine_cost(&i, &paper).unwrap();
    assert!(close(c, 5.89), "{c}");
    // The same as two candidates K1 = x0 ∧ x1, K2 = x2.
    let i = inst(
        &[0.9, 0.9, 0.8],
        &[3.0, 3.0, 1.0],
        vec![and(vec![t(0), t(1)]), t(2)],
    );
    let c = engine_cost(&i, &paper).unwrap();
    assert!(close(c, 5.89), "{c}");
}

#[test]
fn engine_paper_equals_reference_paper() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for (k, fam) in families().into_iter().enumerate() {
        for r in 0..3 {
            let i = fam.draw(&mut rng).unwrap();
            let reference = evaluate(&i, &mut |s| policy::paper(s)).unwrap();
            let engine = engine_cost(&i, &paper).unwrap();
            assert!(
                close(engine, reference),
                "family {k} draw {r}: engine {engine} vs reference {reference}\n{}",
                i.to_json()
            );
        }
    }
}

/// The engine's view of the bridged instance: every open leaf has the
/// test's cost and `at`, every candidate the instance's P(c).
#[test]
fn engine_view_matches_the_instance() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for fam in families() {
        let i = fam.draw(&mut rng).unwrap();
        let b = Bridge::new(&i).unwrap();
        let s = State::initial(&i);
        let e = b.engine(&s, paper()).unwrap();
        let cands = e.candidates();
        assert_eq!(cands.len(), i.candidates().len());
        for (c, ic) in cands.zip(i.candidates()) {
            let p = s.probability(ic.root());
            assert!(
                (c.target_share - p).abs() < 1e-12,
                "{} vs {p}",
                c.target_share
            );
        }
    }
}

#[test]
fn engine_nearest_runs_exactly() {
    // The engine's `Nearest` is the distance criterion alone (no declared
    // cost): it is a valid policy, bounded below by the optimum.
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let fam = Family {
        tests: 5,
        shape: Shape::Depth3,
        travel: true,
    };
    for _ in 0..5 {
        let i: Instance = fam.draw(&mut rng).unwrap();
        let opt = ferret_eval::Optimum::solve(&i).unwrap().cost();
        let c = engine_cost(&i, &|| Box::new(Nearest)).unwrap();
        assert!(c >= opt - 1e-9);
    }
}

/// Records every open leaf's (probability, cost, site) at the first decision.
/// What a recording strategy saw of one leaf: label, probability, cost, site.
type Seen = (String, f64, f64, Option<[f32; 2]>);

struct Recorder(std::sync::Arc<std::sync::Mutex<Vec<Seen>>>);

impl Strategy for Recorder {
    fn score(&mut self, _: &ferret_core::strategy::Choice<'_, '_>) -> f64 {
        0.0
    }
    fn best_candidate(
        &mut self,
        candidates: &[ferret_core::strategy::CandidateView<'_>],
        ties: &mut ferret_core::strategy::Ties<'_>,
    ) -> ferret_core::strategy::Pick {
        fn walk(
            f: &ferret_core::strategy::FeatureView<'_>,
            out: &mut Vec<(String, f64, f64, Option<[f32; 2]>)>,
        ) {
            if f.junction().is_none() {
                out.push((
                    f.label().to_owned(),
                    f.probability(),
                    f.cost(),
                    f.site().map(|s| [s.x, s.y]),
                ));
            }
            for c in f.open_children() {
                walk(&c, out);
            }
        }
        for c in candidates {
            walk(&c.root(), &mut self.0.lock().unwrap());
        }
        ties.best(&vec![0.0; candidates.len()])
    }
}

#[test]
fn engine_leaves_have_the_tests_cost_probability_and_site() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    for fam in families() {
        let i = fam.draw(&mut rng).unwrap();
        let b = Bridge::new(&i).unwrap();
        let s = State::initial(&i);
        let seen = std::sync::Arc::new(std::sync::Mutex::new(vec![]));
        let mut e = b.engine(&s, Box::new(Recorder(seen.clone()))).unwrap();
        let _ = e.next_decision();
        let seen = seen.lock().unwrap();
        assert_eq!(seen.len(), s.relevant().count(), "{}", b.domain_text());
        for (label, p, cost, site) in seen.iter() {
            // Labels are `t{i}(c{j}[, s{i}])`.
            let idx: usize = label[1..label.find('(').unwrap()].parse().unwrap();
            let test = &i.tests()[idx];
            assert_eq!(*p, test.p(), "{label}");
            assert_eq!(*cost, test.cost(), "{label}");
            let want = if i.has_travel() {
                test.at().map(|a| [a[0] as f32, a[1] as f32])
            } else {
                None
            };
            assert_eq!(*site, want, "{label}");
        }
    }
}
