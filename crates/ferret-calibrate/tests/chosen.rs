//! The default unlabelled fit, whose holders are chosen from the logs
//! (`Holders::Chosen`), on logs at the edges of what it can take: a
//! feature read from more places than the run-level model sums over, a
//! valued feature of which one value was ever read, readings that all
//! stayed undecided, a single run. Each either calibrates, with every rate
//! a probability and the features it could not test left independent, or
//! is refused with a typed error; none panics.

use ferret_calibrate::{CalibrateErrorKind, Calibration, EmOptions, Episode, Method, Reading};
use ferret_lang::Domain;

const DOMAIN: &str = "
    look(?obj : object, ?loc : location){ robot-actions: (move-to(?loc);look-at(?obj)) }
    feature observed-mark(?x : object, ?l : location) by look(?x, ?l);
    feature size(?x : object) : {small, large} by look-size(?x);
    look-size(?obj : object){ robot-actions: (look-at(?obj)) }
    sensor look { tpr: 0.85, fpr: 0.002 };
";

fn reading(template: &str, fact: String, value: Option<&str>) -> Reading {
    Reading {
        template: template.into(),
        fact,
        value: value.map(str::to_owned),
        distance: Some(1.0),
        at: String::new(),
    }
}

fn run(name: usize, readings: Vec<Reading>) -> Episode {
    Episode {
        name: format!("run {name}"),
        readings,
        ..Episode::default()
    }
}

fn chosen(episodes: &[Episode]) -> Result<Calibration, ferret_calibrate::CalibrateError> {
    let domain = Domain::parse(DOMAIN).unwrap();
    let method = Method::Unlabelled(EmOptions {
        bootstrap: 5,
        seed: 3,
        ..EmOptions::default()
    });
    Calibration::new(&domain, episodes, method)
}

fn probabilities(c: &Calibration) {
    for e in c.estimates() {
        for r in [e.tpr, e.fpr, e.undecided] {
            assert!((0.0..=1.0).contains(&r.value), "{e:?}");
            assert!(r.low <= r.high, "{e:?}");
        }
    }
}

#[test]
fn a_feature_read_from_thirteen_places_stays_independent() {
    // One object looked at from 13 places (one more than the run-level
    // model takes), a mark seen from the first three; in every run.
    let episodes: Vec<Episode> = (0..20)
        .map(|i| {
            let readings = (0..13)
                .map(|l| {
                    let seen = if l < 3 { "true" } else { "false" };
                    reading("look", format!("observed-mark(o1, l{l})"), Some(seen))
                })
                .collect();
            run(i, readings)
        })
        .collect();
    let c = chosen(&episodes).expect("calibrates");
    assert!(c.unique.is_empty(), "{:?}", c.unique);
    assert!(
        c.tests.iter().all(|t| t.feature != "observed-mark"),
        "{:?}",
        c.tests
    );
    assert_eq!(c.untested.len(), 1, "{:?}", c.untested);
    assert_eq!(c.untested[0].feature, "observed-mark");
    assert!(
        c.untested[0].why.contains("more than 12 places"),
        "{:?}",
        c.untested
    );
    let report = c.report();
    assert!(
        report.contains("observed-mark: not tried, independent facts: an object's `observed-mark`"),
        "{report}"
    );
    assert!(!report.contains("as asked"), "{report}");
    probabilities(&c);
}

#[test]
fn a_valued_feature_of_which_one_value_was_read() {
    let episodes: Vec<Episode> = (0..30)
        .map(|i| {
            let readings = (0..3)
                .map(|o| reading("look-size", format!("size(o{o})"), Some("small")))
                .collect();
            run(i, readings)
        })
        .collect();
    let c = chosen(&episodes).expect("calibrates");
    probabilities(&c);
    // Each of the domain's values is tried, the better one reported, and
    // neither taken: three objects per world read small, which one holder
    // per world of `small` cannot explain, and no object reads large,
    // which "nobody holds it" explains as well as independent facts do
    // (a gain of about 0, under the margin).
    assert_eq!(c.tests.len(), 1, "{:?}", c.tests);
    assert!(c.tests[0].feature.starts_with("size="), "{:?}", c.tests);
    assert!(c.unique.is_empty(), "{:?} {:?}", c.unique, c.tests);
    assert!(c.untested.is_empty(), "{:?}", c.untested);
    assert!(!c.report().contains("as asked"), "{}", c.report());
}

#[test]
fn readings_that_all_stayed_undecided() {
    let episodes: Vec<Episode> = (0..10)
        .map(|i| {
            let readings = (0..4)
                .map(|l| reading("look", format!("observed-mark(o1, l{l})"), None))
                .collect();
            run(i, readings)
        })
        .collect();
    // The facts resolve, so it calibrates; nothing was read, so the two
    // models explain the readings alike and the mark is not taken.
    let c = chosen(&episodes).expect("calibrates");
    probabilities(&c);
    assert!(c.unique.is_empty(), "{:?}", c.unique);
    let test = mark_test(&c);
    assert!(test.gain.abs() < 1e-6 && !test.chosen(), "{test:?}");
}

#[test]
fn a_single_run_and_no_run() {
    let one = [run(
        0,
        vec![
            reading("look", "observed-mark(o1, l1)".into(), Some("true")),
            reading("look", "observed-mark(o2, l1)".into(), Some("false")),
        ],
    )];
    let c = chosen(&one).expect("calibrates");
    probabilities(&c);
    let e = chosen(&[]).expect_err("nothing to calibrate from");
    assert_eq!(e.kind, CalibrateErrorKind::NoReadings, "{e}");
}

/// Two marked objects in every world, each mark seen three times: one
/// holder per world is wrong here. With `long`, the first run also reads
/// one fact 800 times, true and false in turn.
fn two_marked(long: bool) -> Vec<Episode> {
    (0..30)
        .map(|i| {
            let mut readings: Vec<Reading> = ["o1", "o2"]
                .iter()
                .flat_map(|o| {
                    (0..3).map(move |_| {
                        reading("look", format!("observed-mark({o}, l1)"), Some("true"))
                    })
                })
                .collect();
            // o3 from two places, so that the run-level model has two.
            for l in ["l1", "l2"] {
                readings.push(reading(
                    "look",
                    format!("observed-mark(o3, {l})"),
                    Some("false"),
                ));
            }
            if long && i == 0 {
                readings.extend((0..800).map(|k| {
                    let seen = if k % 2 == 0 { "true" } else { "false" };
                    reading("look", "observed-mark(o9, l1)".into(), Some(seen))
                }));
            }
            run(i, readings)
        })
        .collect()
}

fn mark_test(c: &Calibration) -> ferret_calibrate::UniqueTest {
    c.tests
        .iter()
        .find(|t| t.feature == "observed-mark")
        .expect("the mark is tried")
        .clone()
}

#[test]
fn two_holders_per_world_refute_one() {
    let c = chosen(&two_marked(false)).expect("calibrates");
    let test = mark_test(&c);
    assert!(test.gain < 0.0 && !test.chosen(), "{test:?}");
    // The price: ½ · (places − 1) · ln(runs that read the feature).
    assert!((test.price - 0.5 * 30f64.ln()).abs() < 1e-12, "{test:?}");
    assert!(c.unique.is_empty(), "{:?}", c.unique);
    probabilities(&c);
}

#[test]
fn a_fact_read_hundreds_of_times_keeps_the_likelihoods_finite() {
    // The 800 readings' likelihood as a product is below 1e-300 and once
    // underflowed to 0: independent facts scored −∞, and one holder per
    // world won by an infinite margin whatever the rest of the logs said.
    let c = chosen(&two_marked(true)).expect("calibrates");
    let test = mark_test(&c);
    assert!(test.gain.is_finite(), "{test:?}");
    assert!(c.untested.is_empty(), "{:?}", c.untested);
    probabilities(&c);
}
