//! Unit tests of the fit: by-hand quantiles and likelihoods, and the
//! accelerated fit against plain EM steps.

use super::*;
use crate::log::{Episode, Reading};

/// Worlds of 2–4 objects, one of which smells of ethanol, the others
/// of garbage or nothing, each smelled three times (tpr 0.8, 0.1 per
/// wrong value).
fn noses(seed: u64) -> Data {
    let domain = ferret_lang::Domain::parse(
        "smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
         feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);",
    )
    .unwrap();
    let values = ["ethanol", "garbage", "none"];
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let episodes: Vec<Episode> = (0..150)
        .map(|i| {
            let n = rng.random_range(2..=4usize);
            let mut readings = Vec::new();
            for o in 0..n {
                let truth = if o == 0 { 0 } else { rng.random_range(1..3) };
                for _ in 0..3 {
                    let u: f64 = rng.random();
                    let wrong: Vec<usize> = (0..3).filter(|&v| v != truth).collect();
                    let v = if u < 0.8 {
                        truth
                    } else {
                        wrong[usize::from(u >= 0.9)]
                    };
                    readings.push(Reading {
                        template: "smell-of".into(),
                        fact: format!("smell(o{o})"),
                        value: Some(values[v].into()),
                        distance: None,
                        at: String::new(),
                    });
                }
            }
            Episode {
                name: format!("world {i}"),
                readings,
                ..Episode::default()
            }
        })
        .collect();
    Data::resolve(&domain, &episodes).unwrap()
}

/// The accelerated fit ends where plain EM steps end, in fewer steps,
/// with and without the run-level model (whose one place makes the
/// set sizes a single frequency of 1, which the jump must accept).
#[test]
fn the_accelerated_fit_ends_where_plain_em_does() {
    let data = noses(4);
    let ones = vec![1.0; data.facts.len()];
    let start = [Params {
        tpr: 0.9,
        fpr: 0.05,
    }];
    let groups = [Groups::new(&data, 0, 0, "smell").unwrap()];
    for unique in [&[][..], &groups[..]] {
        let fast = fit(&data, &ones, &start, unique, None, 20_000);
        let mut theta = Theta {
            params: start.to_vec(),
            freq: vec![vec![1.0 / 3.0; 3]],
            shapes: unique.iter().map(Groups::start).collect(),
        };
        let mut plain = 0;
        loop {
            let (next, _, _) = step(&data, &ones, unique, &theta);
            plain += 1;
            let done = next.distance(&theta) < 1e-12;
            theta = next;
            if done {
                break;
            }
        }
        for (a, b) in fast.params.iter().zip(&theta.params) {
            assert!((a.tpr - b.tpr).abs() < 1e-8, "{a:?} against {b:?}");
            assert!((a.fpr - b.fpr).abs() < 1e-8, "{a:?} against {b:?}");
        }
        assert!(
            fast.iterations * 2 < plain,
            "{} steps accelerated, {plain} plain ({} run-level models)",
            fast.iterations,
            unique.len()
        );
    }
}

/// The draws 1, 2, ..., 5: the q quantile sits at position 6q, kept
/// between the first and the last (by hand).
#[test]
fn quantiles_by_hand() {
    let v = [1.0, 2.0, 3.0, 4.0, 5.0];
    for (q, want) in [
        (0.0, 1.0),
        (0.1, 1.0),
        (0.25, 1.5),
        (0.5, 3.0),
        (0.6, 3.6),
        (0.875, 5.0),
        (1.0, 5.0),
    ] {
        assert!((quantile(&v, q) - want).abs() < 1e-12, "q = {q}");
    }
    // 100 draws 0..99: the 95 % interval from the 2.525th and the
    // 98.475th (1-based), 1.525 and 97.475.
    let w: Vec<f64> = (0..100).map(f64::from).collect();
    assert!((quantile(&w, 0.025) - 1.525).abs() < 1e-9);
    assert!((quantile(&w, 0.975) - 97.475).abs() < 1e-9);
    assert_eq!((quantile(&[], 0.025), quantile(&[], 0.975)), (0.0, 1.0));
}

/// The likelihood the engine uses (evidence.rs), case by case.
#[test]
fn the_likelihood_is_the_engines() {
    let p = Params {
        tpr: 0.85,
        fpr: 0.002,
    };
    let b = Some(0);
    assert_eq!(likelihood(p, b, 0, 0), 0.85);
    assert_eq!(likelihood(p, b, 0, 1), 0.002);
    assert!((likelihood(p, b, 1, 0) - 0.15).abs() < 1e-15);
    assert_eq!(likelihood(p, b, 1, 1), 0.998);
    assert_eq!(likelihood(p, None, 2, 2), 0.85);
    assert_eq!(likelihood(p, None, 2, 1), 0.002);
}

/// ln P(the readings) of one step, by hand: a world where `a` is looked
/// at once from one place and read `false`, `b` a candidate never looked
/// at; and one where `c`, the only object, is read `true` twice. tpr 0.7,
/// fpr 0.01, each value's frequency ½; for the run-level model none 0.2
/// and a set of one place.
#[test]
fn log_likelihoods_by_hand() {
    let domain = ferret_lang::Domain::parse(
        "look(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
         feature observed-mark(?x : object, ?l : location) by look(?x, ?l);",
    )
    .unwrap();
    let read = |fact: &str, value: &str| Reading {
        template: "look".into(),
        fact: fact.into(),
        value: Some(value.into()),
        distance: None,
        at: String::new(),
    };
    let episodes = [
        Episode {
            readings: vec![read("observed-mark(a, a/l1)", "false")],
            candidates: vec!["a".into(), "b".into()],
            ..Episode::default()
        },
        Episode {
            readings: vec![
                read("observed-mark(c, c/l1)", "true"),
                read("observed-mark(c, c/l1)", "true"),
            ],
            ..Episode::default()
        },
    ];
    let data = Data::resolve(&domain, &episodes).unwrap();
    let ones = vec![1.0; data.facts.len()];
    let params = vec![Params {
        tpr: 0.7,
        fpr: 0.01,
    }];
    let groups = [Groups::new(
        &data,
        0,
        data.features[0].true_index.unwrap(),
        "observed-mark",
    )
    .unwrap()];
    let shape = Shape {
        none: 0.2,
        sizes: vec![1.0],
    };
    for (unique, shapes, want) in [
        (
            &[][..],
            vec![],
            (0.5f64 * 0.3 + 0.5 * 0.99).ln() + (0.5f64 * 0.49 + 0.5 * 0.0001).ln(),
        ),
        (
            &groups[..],
            vec![shape],
            // a holds (0.4), b holds (0.4), none (0.2); c holds (0.8) or none.
            (0.4f64 * 0.3 + 0.4 * 0.99 + 0.2 * 0.99).ln() + (0.8f64 * 0.49 + 0.2 * 0.0001).ln(),
        ),
    ] {
        let theta = Theta {
            params: params.clone(),
            freq: vec![vec![0.5; 2]],
            shapes,
        };
        let (_, _, ll) = step(&data, &ones, unique, &theta);
        assert!(
            (ll - want).abs() < 1e-12,
            "{} run-level models: {ll} against {want}",
            unique.len()
        );
    }
}
