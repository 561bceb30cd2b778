//! Unlabelled calibration where the facts are tied together and read
//! adaptively, as a search reads them: in each world one object of several
//! carries a mark, which faces one or two of its three locations; the
//! reader goes through the objects' locations and stops once a mark is
//! seen twice, going round once more if it saw none. Whether a fact is read
//! again thus depends on what the other facts showed.
//!
//! The model of independent facts misreads the sensor here (which is what
//! the test shows first, so that it can tell the two apart); with the
//! feature declared held by one object per world (`EmOptions::unique`),
//! the rates come back within 0.03 and the bootstrap's intervals hold them.

use ferret_calibrate::{
    CalibrateErrorKind, Calibration, EmOptions, Episode, Holders, LEVEL, Method, Reading,
};
use ferret_lang::Domain;
use ferret_lang::model::Slot;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const DOMAIN: &str = "
    look(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
    feature observed-mark(?x : object, ?l : location) by look(?x, ?l);
    feature marked(?x : object) := (or for ?l in locations(?x) : <observed-mark(?x, ?l)>);
    feature size(?x : object) : {small, large} by look-size(?x);
    look-size(?obj : object){ robot-actions: (look-at(?obj)) }
    feature lit(?x : object) by look-lit(?x);
    look-lit(?obj : object){ robot-actions: (look-at(?obj)) }
    sensor look { tpr: 0.85, fpr: 0.002 };
";

const TPR: f64 = 0.70;
const FPR: f64 = 0.01;

/// One world: 2–5 objects, one marked, its mark facing the locations
/// within 80° of a drawn direction (locations 120° apart: one or two of
/// them); read as a search would.
fn world(rng: &mut ChaCha8Rng, name: String) -> Episode {
    let objects = rng.random_range(2..=5usize);
    let marked = rng.random_range(0..objects);
    let direction: f64 = rng.random_range(0.0..360.0);
    let faces = |o: usize, l: usize| {
        let d = (direction - 120.0 * l as f64).rem_euclid(360.0);
        o == marked && d.min(360.0 - d) <= 80.0
    };
    let mut readings = Vec::new();
    let mut read = |rng: &mut ChaCha8Rng, o: usize, l: usize| {
        let p = if faces(o, l) { TPR } else { FPR };
        let seen = rng.random::<f64>() < p;
        readings.push(Reading {
            template: "look".into(),
            fact: format!("observed-mark(o{o}, o{o}/l{})", l + 1),
            value: Some(seen.to_string()),
            distance: Some(1.0),
            at: String::new(),
        });
        seen
    };
    'search: for _round in 0..2 {
        for o in 0..objects {
            for l in 0..3 {
                // A mark seen is looked at again, and a third time if the
                // second look denies it; two sightings end the search.
                if read(rng, o, l) && (read(rng, o, l) || read(rng, o, l)) {
                    break 'search;
                }
            }
        }
    }
    Episode {
        name,
        readings,
        // The reader knows every object from the start, as a search that
        // perceived them all at once.
        candidates: (0..objects).map(|o| format!("o{o}")).collect(),
        ..Episode::default()
    }
}

fn worlds(seed: u64, n: usize) -> Vec<Episode> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|i| world(&mut rng, format!("world {i}")))
        .collect()
}

fn estimate(episodes: &[Episode], unique: Option<&str>, bootstrap: usize) -> (f64, f64, bool) {
    let domain = Domain::parse(DOMAIN).unwrap();
    let method = Method::Unlabelled(EmOptions {
        bootstrap,
        seed: 5,
        holders: Holders::Given(unique.into_iter().map(str::to_owned).collect()),
        ..EmOptions::default()
    });
    let c = Calibration::new(&domain, episodes, method).unwrap();
    let e = c.estimate("look", Slot::Otherwise).unwrap();
    let covered = bootstrap > 0 && e.tpr.contains(TPR) && e.fpr.contains(FPR);
    (e.tpr.value, e.fpr.value, covered)
}

#[test]
fn one_holder_per_world_undoes_the_bias_of_adaptive_reading() {
    let episodes = worlds(17, 800);
    let (tpr, _, _) = estimate(&episodes, None, 0);
    assert!(
        TPR - tpr > 0.04,
        "independent facts: tpr {tpr} (the reading biases it low)"
    );
    let (tpr, fpr, covered) = estimate(&episodes, Some("observed-mark"), 40);
    assert!((tpr - TPR).abs() <= 0.03, "tpr {tpr} against {TPR}");
    assert!((fpr - FPR).abs() <= 0.03, "fpr {fpr} against {FPR}");
    assert!(covered, "the intervals hold the truth");
}

/// A valued feature: one object per world smells of ethanol, the others
/// of garbage or of nothing; the nose reads the truth with probability
/// 0.8 and each wrong value with 0.1. The reader smells each object once,
/// again while it reads ethanol, and stops at two ethanol readings in a
/// row; having found none it goes round once more.
#[test]
fn one_value_held_by_one_object_per_world() {
    const DOMAIN: &str = "
        smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
        feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);
        sensor smell-of { tpr: 0.9, fpr: 0.05 };
    ";
    const VALUES: [&str; 3] = ["ethanol", "garbage", "none"];
    let (tpr, fpr) = (0.8, 0.1);
    let mut rng = ChaCha8Rng::seed_from_u64(23);
    let episodes: Vec<Episode> = (0..800)
        .map(|i| {
            let objects = rng.random_range(2..=5usize);
            let target = rng.random_range(0..objects);
            let truth: Vec<usize> = (0..objects)
                .map(|o| {
                    if o == target {
                        0
                    } else {
                        rng.random_range(1..3)
                    }
                })
                .collect();
            let mut readings = Vec::new();
            let mut smell = |rng: &mut ChaCha8Rng, o: usize| {
                let u: f64 = rng.random();
                let v = if u < tpr {
                    truth[o]
                } else {
                    let wrong: Vec<usize> = (0..3).filter(|&v| v != truth[o]).collect();
                    wrong[usize::from(u >= tpr + fpr)]
                };
                readings.push(Reading {
                    template: "smell-of".into(),
                    fact: format!("smell(o{o})"),
                    value: Some(VALUES[v].into()),
                    distance: None,
                    at: String::new(),
                });
                v == 0
            };
            'search: for _round in 0..2 {
                for o in 0..objects {
                    if smell(&mut rng, o) && smell(&mut rng, o) {
                        break 'search;
                    }
                }
            }
            Episode {
                name: format!("world {i}"),
                readings,
                candidates: (0..objects).map(|o| format!("o{o}")).collect(),
                ..Episode::default()
            }
        })
        .collect();
    let domain = Domain::parse(DOMAIN).unwrap();
    let fit = |unique: Option<&str>| {
        let method = Method::Unlabelled(EmOptions {
            bootstrap: 40,
            seed: 9,
            holders: Holders::Given(unique.into_iter().map(str::to_owned).collect()),
            ..EmOptions::default()
        });
        let c = Calibration::new(&domain, &episodes, method).unwrap();
        c.estimate("smell-of", Slot::Otherwise).unwrap().clone()
    };
    let independent = fit(None);
    let one = fit(Some("smell=ethanol"));
    // Independent facts read the nose low, outside its own interval.
    assert!(
        !independent.tpr.contains(tpr) && independent.tpr.value < tpr,
        "independent facts: {:?}",
        independent.tpr
    );
    for (what, r, truth) in [("tpr", one.tpr, tpr), ("fpr", one.fpr, fpr)] {
        assert!(
            (r.value - truth).abs() <= 0.03,
            "{what}: {r:?} against {truth}"
        );
        assert!(r.contains(truth), "{what}: {r:?} against {truth}");
    }
}

/// What `unique` takes, and the error for what it does not.
#[test]
fn unique_names_a_simple_feature_read_and_its_value() {
    let mut episodes = worlds(3, 20);
    episodes[0].readings.push(Reading {
        template: "look-size".into(),
        fact: "size(o0)".into(),
        value: Some("small".into()),
        distance: None,
        at: "log:1".into(),
    });
    let domain = Domain::parse(DOMAIN).unwrap();
    for (name, says) in [
        ("colour", "the domain has no feature `colour`"),
        ("marked", "`marked` is a complex feature"),
        (
            "size",
            "`size` has 2 values: name the one a single object has, as `size=small`",
        ),
        (
            "size=huge",
            "`huge` is not a value of `size` (values: small, large)",
        ),
        ("lit", "`lit` is never read in the logs"),
    ] {
        let method = Method::Unlabelled(EmOptions {
            bootstrap: 0,
            holders: Holders::Given(vec![name.to_owned()]),
            ..EmOptions::default()
        });
        let e = Calibration::new(&domain, &episodes, method).unwrap_err();
        assert_eq!(e.kind, CalibrateErrorKind::Unique, "{name}: {e}");
        assert!(e.message.contains(says), "{name}: {e}");
    }
    let method = Method::Unlabelled(EmOptions {
        bootstrap: 0,
        holders: Holders::Given(vec!["observed-mark".into(), "observed-mark=false".into()]),
        ..EmOptions::default()
    });
    let e = Calibration::new(&domain, &episodes, method).unwrap_err();
    assert!(e.message.contains("named twice"), "{e}");
    // An object read from 13 places: 2^13 sets a run is too many.
    let mut many = worlds(3, 1);
    many[0].readings = (1..=13)
        .map(|l| Reading {
            template: "look".into(),
            fact: format!("observed-mark(o0, o0/l{l})"),
            value: Some("false".into()),
            distance: None,
            at: String::new(),
        })
        .collect();
    let method = Method::Unlabelled(EmOptions {
        bootstrap: 0,
        holders: Holders::Given(vec!["observed-mark".into()]),
        ..EmOptions::default()
    });
    let e = Calibration::new(&domain, &many, method).unwrap_err();
    assert!(
        e.message.contains(
            "read from more than 12 places: the model sums over every set of them, and takes at most 12"
        ),
        "{e}"
    );
}

/// How often the bootstrap intervals of the run-level fit hold the truth:
/// 200 data sets of 400 worlds read as above, 100 resamples each; the
/// claim is 95 % give or take 5. A measurement of 15–20 minutes on 2 cores,
/// run with `cargo test -p ferret-calibrate --release --test integration
/// -- --ignored coverage`. It passes (2026-12-18: tpr covered in 93 %,
/// fpr in 97.5 %, mean tpr 0.7037; 88 % before the candidates, the prior
/// on `none` and the quantile rule were mended): docs/calibrate.md says
/// what is left.
#[test]
#[ignore = "a measurement of minutes"]
fn coverage_of_the_run_level_intervals() {
    use rayon::prelude::*;
    let sets = 200;
    let hits: Vec<(bool, bool, f64)> = (0..sets)
        .into_par_iter()
        .map(|k| {
            let episodes = worlds(1000 + k, 400);
            let domain = Domain::parse(DOMAIN).unwrap();
            let method = Method::Unlabelled(EmOptions {
                bootstrap: 100,
                seed: k,
                holders: Holders::Given(vec!["observed-mark".into()]),
                ..EmOptions::default()
            });
            let c = Calibration::new(&domain, &episodes, method).unwrap();
            let e = c.estimate("look", Slot::Otherwise).unwrap();
            (e.tpr.contains(TPR), e.fpr.contains(FPR), e.tpr.value)
        })
        .collect();
    let rate = |f: &dyn Fn(&(bool, bool, f64)) -> bool| {
        hits.iter().filter(|h| f(h)).count() as f64 / sets as f64
    };
    let (tpr, fpr) = (rate(&|h| h.0), rate(&|h| h.1));
    let mean = hits.iter().map(|h| h.2).sum::<f64>() / sets as f64;
    eprintln!("coverage over {sets} data sets: tpr {tpr}, fpr {fpr}; mean tpr {mean:.4}");
    // 200 trials: the binomial standard deviation of 95 % is 1.5 %.
    for (what, r) in [("tpr", tpr), ("fpr", fpr)] {
        assert!((r - LEVEL).abs() <= 0.05, "{what}: covered in {r}");
    }
}
