//! The estimators on readings drawn directly from known rates, where their
//! model holds exactly: independent facts, independent readings given the
//! truth. Labelled intervals must cover the truth at their stated rate;
//! expectation-maximisation must find the rates without labels.

use ferret_calibrate::{Calibration, EmOptions, Episode, LEVEL, Method, Reading};
use ferret_lang::Domain;
use ferret_lang::model::Slot;
use rand::rngs::ChaCha8Rng;
use rand::{RngExt, SeedableRng};

const DOMAIN: &str = "
    look(?obj : object){ robot-actions: (look-at(?obj)) }
    feature marked(?x : object) by look(?x);
    sensor look { tpr: 0.9, fpr: 0.01 };
";

const TPR: f64 = 0.8;
const FPR: f64 = 0.05;
const UNDECIDED: f64 = 0.1;
const HOLDS: f64 = 0.4;

/// `facts` facts per episode, each read `reads` times; labelled or not.
fn draw(
    rng: &mut ChaCha8Rng,
    episodes: usize,
    facts: usize,
    reads: usize,
    labelled: bool,
) -> Vec<Episode> {
    (0..episodes)
        .map(|e| {
            let mut ep = Episode {
                name: format!("episode {e}"),
                ..Episode::default()
            };
            for f in 0..facts {
                let fact = format!("marked(o{f})");
                let holds = rng.random::<f64>() < HOLDS;
                for _ in 0..reads {
                    let value = if rng.random::<f64>() < UNDECIDED {
                        None
                    } else {
                        let p = if holds { TPR } else { FPR };
                        Some(
                            if rng.random::<f64>() < p {
                                "true"
                            } else {
                                "false"
                            }
                            .to_owned(),
                        )
                    };
                    ep.readings.push(Reading {
                        template: "look".into(),
                        fact: fact.clone(),
                        value,
                        distance: None,
                        at: String::new(),
                    });
                }
                if labelled {
                    ep.truths.insert(fact, holds.to_string());
                }
            }
            ep
        })
        .collect()
}

/// 400 data sets of 60 labelled facts read twice: each interval covers its
/// truth in 95 % of them, give or take what 400 trials allow (the binomial
/// standard deviation of a 95 % rate over 400 is 1.1 %; the band is ±3 %).
#[test]
fn labelled_intervals_cover_at_the_stated_rate() {
    let domain = Domain::parse(DOMAIN).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut tpr, mut fpr, mut undecided) = (0, 0, 0);
    let runs = 400;
    for _ in 0..runs {
        let data = draw(&mut rng, 6, 10, 2, true);
        let c = Calibration::new(&domain, &data, Method::Labelled).unwrap();
        let e = c.estimate("look", Slot::Otherwise).unwrap();
        tpr += usize::from(e.tpr.contains(TPR));
        fpr += usize::from(e.fpr.contains(FPR));
        undecided += usize::from(e.undecided.contains(UNDECIDED));
    }
    for (what, covered) in [("tpr", tpr), ("fpr", fpr), ("undecided", undecided)] {
        let rate = covered as f64 / runs as f64;
        assert!((rate - LEVEL).abs() <= 0.03, "{what}: covered in {rate}");
    }
}

/// Without labels, with three readings per fact (enough to tell the
/// sensor from the world), the rates come back within 0.03, and the
/// bootstrap's intervals hold them.
#[test]
fn unlabelled_rates_are_found_where_the_model_holds() {
    let domain = Domain::parse(DOMAIN).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let data = draw(&mut rng, 100, 10, 3, false);
    let method = Method::Unlabelled(EmOptions {
        bootstrap: 50,
        seed: 3,
        ..EmOptions::default()
    });
    let c = Calibration::new(&domain, &data, method).unwrap();
    // Four of ten objects a world hold the mark: by default calibrate
    // tests one holder per world, and the logs refute it by far.
    assert_eq!(c.tests.len(), 1, "{}", c.report());
    assert!(c.unique.is_empty(), "{}", c.report());
    assert!(c.tests[0].gain < -100.0, "{}", c.report());
    let e = c.estimate("look", Slot::Otherwise).unwrap();
    for (what, r, truth) in [
        ("tpr", e.tpr, TPR),
        ("fpr", e.fpr, FPR),
        ("undecided", e.undecided, UNDECIDED),
    ] {
        assert!(
            (r.value - truth).abs() <= 0.03,
            "{what}: {r:?}\n{}",
            c.report()
        );
        assert!(r.contains(truth), "{what}: {r:?}\n{}", c.report());
    }
    // The declared rates (0.9, 0.01 and, left out, 0 undecided) are refuted.
    assert_eq!(
        e.declared_outside(),
        ["tpr", "fpr", "undecided"],
        "{}",
        c.report()
    );
}

/// A model by distance band is calibrated band by band: readings near and
/// far drawn with different rates come back in their bands, and the patch
/// keeps the bands, with a band nobody read left as declared.
#[test]
fn bands_are_calibrated_apart_and_patched_in_place() {
    let source = "
        smell-of(?obj : object){ robot-actions: (approach(?obj);smell(?obj)) }
        feature smell(?x : object) : {ethanol, garbage, none} by smell-of(?x);
        sensor smell-of {
          when distance <= 0.6 { tpr: 0.9, fpr: 0.05, undecided: 0.1 },
          when 0.6 < distance <= 1.5 { tpr: 0.7, fpr: 0.1, undecided: 0.2 },
          otherwise { tpr: 0.5, fpr: 0.2, undecided: 0.4 }
        };
    ";
    let domain = Domain::parse(source).unwrap();
    let values = ["ethanol", "garbage", "none"];
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut ep = Episode::default();
    // Near: right 80 % of the time; at 1 m: right 60 %; never beyond 1.5 m.
    for (distance, right) in [(0.3, 0.8), (1.0, 0.6)] {
        for f in 0..400 {
            let truth = f % 3;
            let read = if rng.random::<f64>() < right {
                truth
            } else {
                (truth + 1 + rng.random_range(0..2)) % 3
            };
            let fact = format!("smell(o{f}-{distance})");
            ep.truths.insert(fact.clone(), values[truth].into());
            ep.readings.push(Reading {
                template: "smell-of".into(),
                fact,
                value: Some(values[read].into()),
                distance: Some(distance),
                at: String::new(),
            });
        }
    }
    let c = Calibration::new(&domain, &[ep], Method::Labelled).unwrap();
    let near = c.estimate("smell-of", Slot::Band(0)).unwrap();
    let mid = c.estimate("smell-of", Slot::Band(1)).unwrap();
    assert!(c.estimate("smell-of", Slot::Otherwise).is_none());
    assert_eq!(
        (near.band.as_str(), mid.band.as_str()),
        ("distance <= 0.6", "0.6 < distance <= 1.5")
    );
    assert!(
        (near.tpr.value - 0.8).abs() < 0.05 && (mid.tpr.value - 0.6).abs() < 0.06,
        "{}",
        c.report()
    );
    // A wrong value is one of two: fpr = (1 - right) / 2.
    assert!(
        (near.fpr.value - 0.1).abs() < 0.03 && (mid.fpr.value - 0.2).abs() < 0.04,
        "{}",
        c.report()
    );
    let patched = c.patch(&domain, source).unwrap();
    let d = Domain::parse(&patched).unwrap();
    let s = d.sensor(d.template_id("smell-of").unwrap());
    assert_eq!(s.bands().len(), 2, "{patched}");
    assert!(
        (s.at(Some(0.3)).tpr - near.tpr.value).abs() < 1e-6,
        "{patched}"
    );
    assert!(
        (s.at(Some(1.0)).tpr - mid.tpr.value).abs() < 1e-4,
        "{patched}"
    );
    assert_eq!(
        s.at(Some(3.0)).tpr,
        0.5,
        "the band nobody read is as declared: {patched}"
    );
    assert!(patched.contains("// no reading: as declared"), "{patched}");
}
