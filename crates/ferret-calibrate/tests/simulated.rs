//! Calibration on simulated runs whose true rates are known: the
//! simulator's sensors are set apart from what the domain declares (the
//! camera misses 30 % of the marks in view, the domain believes 15 %), and
//! the estimates must find the simulator's rates, not the declared ones.
//!
//! The true rates, from the simulator's sensor model (ferret-sim's
//! perceive.rs): a mark in view and facing the robot is read `true` with
//! probability 1 − `mark_miss`, one not facing it with probability
//! `mark_false_positive`; a shape is misread with probability
//! `misclassify`, as any other value equally, so the rate of each wrong
//! value is `misclassify / (n − 1)`.

use ferret_calibrate::{Calibration, EmOptions, Episode, Holders, Method, episodes};
use ferret_lang::model::Slot;
use ferret_sim::{EpisodeOptions, GeneratorConfig, TrueSensor, run_episode, try_generate};

const MARK_MISS: f64 = 0.30;
const MARK_FALSE_POSITIVE: f64 = 0.01;
const MISCLASSIFY: f64 = 0.04;

fn mismatched() -> GeneratorConfig {
    let mut sensors = TrueSensor::paper_noise();
    sensors.camera.mark_miss = MARK_MISS;
    sensors.camera.mark_false_positive = MARK_FALSE_POSITIVE;
    sensors.camera.misclassify = MISCLASSIFY;
    GeneratorConfig {
        sensors,
        ..GeneratorConfig::paper_noise()
    }
}

/// The logs of `runs` episodes from `first`, as `ferret run` writes them.
fn logs(first: u64, runs: u64) -> (Vec<Episode>, std::sync::Arc<ferret_lang::Domain>) {
    let config = mismatched();
    let mut out = Vec::new();
    let mut domain = None;
    for seed in first..first + runs {
        let s = try_generate(&config, seed).expect("a generated world");
        let r = run_episode(&s, seed, &EpisodeOptions::default());
        out.extend(episodes(&format!("seed {seed}"), &r.to_json_lines()).expect("a log"));
        domain.get_or_insert_with(|| s.domain().clone());
    }
    (out, domain.expect("a run"))
}

fn shape_values(domain: &ferret_lang::Domain) -> f64 {
    let id = domain.feature_id("shape").expect("shape");
    match domain.feature(id).kind() {
        ferret_lang::model::FeatureKind::Simple(s) => s.values().len() as f64,
        _ => unreachable!("shape is simple"),
    }
}

#[test]
fn labelled_runs_give_the_simulators_rates() {
    let (logs, domain) = logs(0, 200);
    let c = Calibration::new(&domain, &logs, Method::Labelled).expect("a calibration");
    let mark = c
        .estimate("look-for-mark", Slot::Otherwise)
        .expect("marks read");
    let shape = c
        .estimate("shape-of", Slot::Otherwise)
        .expect("shapes read");
    let wrong_shape = MISCLASSIFY / (shape_values(&domain) - 1.0);
    for (what, r, truth) in [
        ("mark tpr", mark.tpr, 1.0 - MARK_MISS),
        ("mark fpr", mark.fpr, MARK_FALSE_POSITIVE),
        ("shape tpr", shape.tpr, 1.0 - MISCLASSIFY),
        ("shape fpr", shape.fpr, wrong_shape),
    ] {
        assert!(
            (r.value - truth).abs() <= 0.03,
            "{what}: {r:?} against {truth}\n{}",
            c.report()
        );
        assert!(
            r.contains(truth),
            "{what}: {r:?} against {truth}\n{}",
            c.report()
        );
    }
    // The declared mark detector (tpr .85) is refuted by the data.
    assert!(mark.declared_outside().contains(&"tpr"), "{}", c.report());
    // The patched domain is the domain with the estimates.
    let patched = c.patch(&domain, ferret_sim::PAPER_DOMAIN).expect("a patch");
    let d = ferret_lang::Domain::parse(&patched).expect("the patched domain checks");
    let m = d.sensor(d.template_id("look-for-mark").unwrap()).at(None);
    assert!((m.tpr - mark.tpr.value).abs() < 1e-6, "{patched}");
}

/// Without labels the shapes' rates come out within the issue's ±0.05; the
/// mark detector's true-positive rate does not (docs/calibrate.md, "What
/// the unlabelled estimate cannot see"): the engine reads the locations of
/// one object one after the other, depending on what the others showed,
/// and the facts of one object are not independent (at most one side
/// carries the mark), which the model of independent facts cannot know.
/// The test holds what is claimed, and that the mark's tpr is below the
/// truth, as measured, so that a change that mends it is noticed; and that
/// the run-level model (`EmOptions::unique`) mends it.
#[test]
fn unlabelled_runs_give_the_shapes_rates_near_enough() {
    let (logs, domain) = logs(1000, 300);
    let method = Method::Unlabelled(EmOptions {
        bootstrap: 0,
        holders: Holders::Given(Vec::new()),
        ..EmOptions::default()
    });
    let c = Calibration::new(&domain, &logs, method).expect("a calibration");
    let mark = c
        .estimate("look-for-mark", Slot::Otherwise)
        .expect("marks read");
    let shape = c
        .estimate("shape-of", Slot::Otherwise)
        .expect("shapes read");
    let wrong_shape = MISCLASSIFY / (shape_values(&domain) - 1.0);
    for (what, r, truth) in [
        ("mark fpr", mark.fpr, MARK_FALSE_POSITIVE),
        ("shape tpr", shape.tpr, 1.0 - MISCLASSIFY),
        ("shape fpr", shape.fpr, wrong_shape),
    ] {
        assert!(
            (r.value - truth).abs() <= 0.05,
            "{what}: {r:?} against {truth}\n{}",
            c.report()
        );
    }
    assert!(mark.tpr.value < 1.0 - MARK_MISS, "{}", c.report());
    // With the mark held by one object per world (as the generator makes
    // them), the same runs give the mark detector's rates within ±0.05;
    // and by default calibrate finds that model in the logs, and no other.
    let given = Method::Unlabelled(EmOptions {
        bootstrap: 0,
        holders: Holders::Given(vec!["observed-mark".to_owned()]),
        ..EmOptions::default()
    });
    let chosen = Method::Unlabelled(EmOptions {
        bootstrap: 0,
        ..EmOptions::default()
    });
    for method in [given, chosen] {
        let c = Calibration::new(&domain, &logs, method).expect("a calibration");
        assert_eq!(c.unique, ["observed-mark"], "{}", c.report());
        let mark = c
            .estimate("look-for-mark", Slot::Otherwise)
            .expect("marks read");
        for (what, r, truth) in [
            ("mark tpr", mark.tpr, 1.0 - MARK_MISS),
            ("mark fpr", mark.fpr, MARK_FALSE_POSITIVE),
        ] {
            assert!(
                (r.value - truth).abs() <= 0.05,
                "one holder per world, {what}: {r:?} against {truth}\n{}",
                c.report()
            );
        }
    }
}

/// The candidates a simulator log names: every object whose mark was
/// looked at is among them (the engine checks candidates only), and some
/// searches end with candidates never looked at (what `--unique` counts
/// as possible holders beside the objects read).
#[test]
fn simulator_logs_name_their_candidates() {
    let (logs, _) = logs(300, 40);
    let mut unread = 0;
    for e in &logs {
        let looked: std::collections::BTreeSet<&str> = e
            .readings
            .iter()
            .filter(|r| r.template == "look-for-mark")
            .filter_map(|r| r.fact.strip_prefix("observed-mark(")?.split(',').next())
            .collect();
        assert!(!e.candidates.is_empty(), "{}: no candidate", e.name);
        for o in &looked {
            assert!(
                e.candidates.iter().any(|c| c == o),
                "{}: {o} was looked at but is not a candidate ({:?})",
                e.name,
                e.candidates
            );
        }
        unread += e
            .candidates
            .iter()
            .filter(|c| !looked.contains(c.as_str()))
            .count();
    }
    assert!(unread > 0, "every candidate of 40 searches was looked at");
}
