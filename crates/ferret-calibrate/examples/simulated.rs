//! Calibration measured on simulated runs (docs/calibrate.md): worlds of a
//! generated series whose true sensors differ from what the domain
//! declares; sensor models estimated from labelled and from unlabelled
//! runs, set against the simulator's true rates; then the search on
//! held-out worlds with the declared and with the calibrated models.
//!
//! ```text
//! cargo run --release -p ferret-calibrate --example simulated -- \
//!     [series] [labelled runs] [unlabelled runs] [search episodes] [first seed]
//! ```
//!
//! series: `gen` (series 1), `gen2` (series 2) or `houses`; defaults
//! `gen 200 1000 2000 600000`; a sixth argument `matched` runs the true
//! sensors as declared (the `paper-noise` profile) instead. Calibration runs use seeds from the first
//! seed, the unlabelled ones the next, the search the ones after.
//!
//! ```text
//! cargo run --release -p ferret-calibrate --example simulated -- \
//!     coverage [series] [data sets] [runs per set] [first seed]
//! ```
//!
//! measures instead how often the default fit's intervals hold the true
//! rates, and how often it fitted the unique feature per run (defaults
//! `gen 100 400 900000`).

use std::sync::Arc;

use ferret_calibrate::{Calibration, EmOptions, Episode, Holders, Method, episodes};
use ferret_lang::Domain;
use ferret_lang::model::Slot;
use ferret_sim::{
    EpisodeOptions, Generator, GeneratorConfig, HouseConfig, Outcome, Scenario, TrueSensor, World,
    drive,
};
use rayon::prelude::*;

/// The issue's mismatch: the camera misses 30 % of the marks in view (the
/// domain believes 15 %) and imagines one on 1 % of looks (0.2 %).
fn sensors() -> TrueSensor {
    let mut s = TrueSensor::paper_noise();
    if std::env::args().nth(6).as_deref() == Some("matched") {
        return s;
    }
    s.camera.mark_miss = 0.30;
    s.camera.mark_false_positive = 0.01;
    s
}

fn generator(series: &str) -> Generator {
    let sensors = sensors();
    match series {
        "gen2" => Generator::Series2(GeneratorConfig {
            sensors,
            ..GeneratorConfig::paper_noise()
        }),
        "houses" => Generator::Houses(HouseConfig {
            sensors,
            ..HouseConfig::paper_noise()
        }),
        _ => Generator::Series1(GeneratorConfig {
            sensors,
            ..GeneratorConfig::paper_noise()
        }),
    }
}

/// One episode with the default engine (its measured default strategy).
fn episode(s: &Scenario, seed: u64, record: bool) -> ferret_sim::EpisodeReport {
    let mut engine = s.engine_builder(seed, record).build();
    let mut world = World::new(s, seed, record);
    let options = EpisodeOptions {
        record,
        ..EpisodeOptions::default()
    };
    drive(&mut engine, &mut world, seed, &options)
}

fn logs(g: &Generator, seeds: std::ops::Range<u64>) -> Vec<Episode> {
    seeds
        .into_par_iter()
        .flat_map_iter(|seed| {
            let s = g.generate(seed);
            let log = episode(&s, seed, true).to_json_lines();
            episodes(&format!("seed {seed}"), &log).expect("the simulator's log reads")
        })
        .collect()
}

fn search(g: &Generator, domain: Option<&Arc<Domain>>, adapt: f64, seeds: std::ops::Range<u64>) {
    let n = (seeds.end - seeds.start) as f64;
    let runs: Vec<(u8, u32)> = seeds
        .into_par_iter()
        .map(|seed| {
            let mut s = g.generate(seed);
            if let Some(d) = domain {
                s = s
                    .with_domain(d.clone())
                    .expect("the calibrated domain fits the world");
            }
            if adapt > 0.0 {
                let mut e = s.engine_settings().clone();
                e.config.adapt_sensors = adapt;
                s = s.with_engine(e).expect("adaptation is a valid setting");
            }
            let r = episode(&s, seed, false);
            let kind = match r.outcome {
                Outcome::Found { correct: true, .. } | Outcome::Accepted { correct: true, .. } => 0,
                Outcome::Found { .. } | Outcome::Accepted { .. } => 1,
                _ => 2,
            };
            (kind, r.observations)
        })
        .collect();
    let count = |k: u8| runs.iter().filter(|r| r.0 == k).count() as f64;
    let observations: f64 = runs.iter().map(|r| f64::from(r.1)).sum();
    println!(
        "  found {:.2} %, wrong {:.2} %, failed {:.2} %, observations {:.2}",
        100.0 * count(0) / n,
        100.0 * count(1) / n,
        100.0 * count(2) / n,
        observations / n
    );
}

/// The number of values of simple feature `f` (2 for any other).
fn values(domain: &Domain, f: &str) -> f64 {
    domain
        .feature_id(f)
        .map(|id| match domain.feature(id).kind() {
            ferret_lang::model::FeatureKind::Simple(s) => s.values().len() as f64,
            _ => 2.0,
        })
        .unwrap_or(2.0)
}

/// How often the default unlabelled fit's intervals hold the true rates
/// of the mark detector (series 1) or the nose (series 2), and how often
/// it chose to fit that feature alone per run: `sets` data sets of `runs`
/// unlabelled runs each, from seed `first` on, the default 200 resamples
/// each.
fn coverage(series: &str, sets: u64, runs: u64, first: u64) {
    let g = generator(series);
    let domain = g.generate(first).domain().clone();
    let (template, unique, tpr, fpr) = if series == "gen2" {
        let nose = sensors().nose;
        let wrong = (1.0 - nose.accuracy) / (values(&domain, "smell") - 1.0);
        ("smell-of", "smell=ethanol", nose.accuracy, wrong)
    } else {
        let cam = sensors().camera;
        let (tpr, fpr) = (1.0 - cam.mark_miss, cam.mark_false_positive);
        ("look-for-mark", "observed-mark", tpr, fpr)
    };
    println!(
        "coverage, series {series}: {sets} sets of {runs} unlabelled runs from seed {first}, the default fit (one holder per world expected for `{unique}`), {template} true tpr {tpr:.4} fpr {fpr:.5}"
    );
    let (mut hits, mut sum, mut chosen) = ([0u32; 2], 0.0, 0);
    for k in 0..sets {
        let start = first + k * runs;
        let u = logs(&g, start..start + runs);
        // The default: calibrate chooses the features fitted per run.
        let options = EmOptions {
            seed: k,
            ..EmOptions::default()
        };
        let c = Calibration::new(&domain, &u, Method::Unlabelled(options))
            .expect("unlabelled calibration");
        let e = c
            .estimate(template, Slot::Otherwise)
            .expect("the template is read");
        let inside = [e.tpr.contains(tpr), e.fpr.contains(fpr)];
        chosen += u32::from(c.unique == [unique]);
        for (h, i) in hits.iter_mut().zip(inside) {
            *h += u32::from(i);
        }
        sum += e.tpr.value;
        println!(
            "  set {k} ({}): tpr {:.4} [{:.4}, {:.4}] {}, fpr {:.5} [{:.5}, {:.5}] {}",
            c.unique.join(", "),
            e.tpr.value,
            e.tpr.low,
            e.tpr.high,
            inside[0],
            e.fpr.value,
            e.fpr.low,
            e.fpr.high,
            inside[1]
        );
    }
    let n = sets as f64;
    println!(
        "covered: tpr {:.3}, fpr {:.3} of {sets} sets; mean tpr {:.4}; `{unique}` alone chosen in {chosen}",
        f64::from(hits[0]) / n,
        f64::from(hits[1]) / n,
        sum / n
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |i: usize, default: u64| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(default);
    let series = args.first().map(String::as_str).unwrap_or("gen");
    if series == "coverage" {
        let series = args.get(1).map(String::as_str).unwrap_or("gen");
        return coverage(series, arg(2, 100), arg(3, 400), arg(4, 900_000));
    }
    let (labelled, unlabelled, searches, first) =
        (arg(1, 200), arg(2, 1000), arg(3, 2000), arg(4, 600_000));
    let g = generator(series);
    let domain = g.generate(first).domain().clone();
    let values = |f: &str| values(&domain, f);
    let cam = sensors().camera;
    let nose = sensors().nose;
    let truth = [
        (
            "look-for-mark",
            1.0 - cam.mark_miss,
            cam.mark_false_positive,
        ),
        (
            "shape-of",
            1.0 - cam.misclassify,
            cam.misclassify / (values("shape") - 1.0),
        ),
        (
            "smell-of",
            nose.accuracy,
            (1.0 - nose.accuracy) / (values("smell") - 1.0),
        ),
    ];
    let compare = |c: &Calibration| {
        print!("{}", c.report());
        for (t, tpr, fpr) in truth {
            if let Some(e) = c.estimate(t, Slot::Otherwise) {
                println!(
                    "  {t}: tpr {:.4} (true {tpr:.4}, off {:+.4}, in interval: {}), fpr {:.5} (true {fpr:.5}, off {:+.5}, in interval: {})",
                    e.tpr.value,
                    e.tpr.value - tpr,
                    e.tpr.contains(tpr),
                    e.fpr.value,
                    e.fpr.value - fpr,
                    e.fpr.contains(fpr)
                );
            }
        }
    };
    println!("series {series}: {labelled} labelled runs from seed {first}");
    let l = logs(&g, first..first + labelled);
    let lc = Calibration::new(&domain, &l, Method::Labelled).expect("labelled calibration");
    compare(&lc);
    let u0 = first + labelled;
    println!("{unlabelled} unlabelled runs from seed {u0}");
    let u = logs(&g, u0..u0 + unlabelled);
    println!("independent facts (`--independent`):");
    let independent = EmOptions {
        holders: Holders::Given(Vec::new()),
        ..EmOptions::default()
    };
    let uc = Calibration::new(&domain, &u, Method::Unlabelled(independent))
        .expect("unlabelled calibration");
    compare(&uc);
    println!("the same runs, one holder per world where the logs favour it (the default):");
    let uh = Calibration::new(&domain, &u, Method::Unlabelled(EmOptions::default()))
        .expect("unlabelled calibration");
    compare(&uh);
    // Series 1 holds one marked gas bottle per world, series 2 one
    // container of ethanol; the homes draw one of the two.
    let unique: &[&str] = match series {
        "gen2" => &["smell=ethanol"],
        "houses" => &["observed-mark", "smell=ethanol"],
        _ => &["observed-mark"],
    };
    let unique = unique.join(" --unique ");
    println!("the same runs, `--unique {unique}`:");
    let options = EmOptions {
        holders: Holders::Given(unique.split(" --unique ").map(str::to_owned).collect()),
        ..EmOptions::default()
    };
    let uu =
        Calibration::new(&domain, &u, Method::Unlabelled(options)).expect("unlabelled calibration");
    compare(&uu);
    let e0 = u0 + unlabelled;
    let patched = |c: &Calibration| {
        let text = c.patch(&domain, ferret_sim::PAPER_DOMAIN).expect("a patch");
        Arc::new(Domain::parse(&text).expect("the patch checks"))
    };
    println!("search on {searches} worlds from seed {e0}, declared models:");
    search(&g, None, 0.0, e0..e0 + searches);
    for strength in [5.0, 20.0] {
        println!("declared models, adapting within each search (adapt-sensors = {strength}):");
        search(&g, None, strength, e0..e0 + searches);
    }
    println!("calibrated from the {labelled} labelled runs:");
    search(&g, Some(&patched(&lc)), 0.0, e0..e0 + searches);
    println!("calibrated from the {unlabelled} unlabelled runs, independent facts:");
    search(&g, Some(&patched(&uc)), 0.0, e0..e0 + searches);
    let sorted = |c: &Calibration| {
        let mut u = c.unique.clone();
        u.sort();
        u
    };
    if sorted(&uh) == sorted(&uu) {
        println!(
            "calibrated from the {unlabelled} unlabelled runs, chosen: the same features as `--unique {unique}`"
        );
    } else {
        println!(
            "calibrated from the {unlabelled} unlabelled runs, chosen ({}):",
            uh.unique.join(", ")
        );
        search(&g, Some(&patched(&uh)), 0.0, e0..e0 + searches);
    }
    println!("calibrated from the {unlabelled} unlabelled runs, `--unique {unique}`:");
    search(&g, Some(&patched(&uu)), 0.0, e0..e0 + searches);
}
