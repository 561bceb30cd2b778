//! The series-2 generator (`gen2`, `gen2-noise`): valid, solvable
//! scenarios of the paper's second series, the ethanol in exactly one
//! candidate drawn by the shape prior, some candidates hidden at first.

use crate::generate_support;

use ferret_core::EngineConfig;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, Outcome, TrueSensor, generate2, run_episode,
    try_generate2,
};
use generate_support::{art, sees};
use proptest::prelude::*;

fn is_candidate(class: &str) -> bool {
    class == "cup" || class == "garbage-can"
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn every_scenario_is_valid_with_one_target_and_some_hidden(seed in any::<u64>()) {
        let s = try_generate2(&GeneratorConfig::default(), seed)
            .unwrap_or_else(|e| panic!("seed {seed}: {}", e.message));
        prop_assert_eq!(s.name(), format!("gen2-{seed}"));
        prop_assert_eq!(s.query().name(), "ethanol-container");
        let answers = s.answers();
        prop_assert_eq!(answers.len(), 1);
        let target = s.object(answers[0]).expect("an object");
        prop_assert!(is_candidate(&target.class));
        prop_assert_eq!(target.properties.get("smell").map(String::as_str), Some("ethanol"));
        let start = s.robot().start;
        let mut from_start = vec![];
        for (k, o) in s.objects().iter().enumerate() {
            let smell = o.properties.get("smell").map(String::as_str);
            if o.id != target.id {
                prop_assert!(matches!(smell, Some("garbage" | "none")), "{}: {smell:?}", o.id);
            }
            let seen = std::iter::once(start)
                .chain(s.sectors().iter().map(|k| k.at))
                .any(|p| sees(&s, p, k));
            prop_assert!(seen, "{} in sight from neither the start nor a sector point:\n{}", o.id, art(&s));
            if is_candidate(&o.class) {
                from_start.push(sees(&s, start, k));
            }
        }
        prop_assert!(from_start.iter().any(|&v| v), "no candidate in view at the start");
        if s.sectors().len() == 2 {
            prop_assert!(from_start.iter().any(|&v| !v), "no candidate hidden at first");
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_scenario(seed in any::<u64>()) {
        let config = GeneratorConfig::paper_noise();
        let (a, b) = (generate2(&config, seed), generate2(&config, seed));
        prop_assert_eq!(a.map(), b.map());
        prop_assert_eq!(a.sectors(), b.sectors());
        prop_assert_eq!(a.objects(), b.objects());
        prop_assert_eq!(a.robot(), b.robot());
        prop_assert_eq!(a.sensors(), &TrueSensor::paper_noise());
        let c = generate2(&config, seed.wrapping_add(1));
        prop_assert!(a.objects() != c.objects() || a.map() != c.map());
    }
}

/// With perfect sensors, the paper's engine finds the right candidate in
/// every scenario (each candidate is in sight from the start or a sector
/// point, and approachable for the nose).
#[test]
fn perfect_sensors_find_the_ethanol_every_time() {
    // Both engines: the noise-aware one does not trust a shape seen once in
    // passing (the domain's camera model) and looks at it again, from
    // wherever the object is in view (`look-at` repositions when it is not;
    // before it did, 9.6 % of the tuning seeds failed so).
    for config in [EngineConfig::paper(), EngineConfig::default()] {
        every_seed_finds_the_ethanol(config);
    }
}

fn every_seed_finds_the_ethanol(engine: EngineConfig) {
    let config = GeneratorConfig {
        engine: EngineSettings {
            config: engine,
            ..EngineSettings::default()
        },
        ..GeneratorConfig::default()
    };
    for seed in 0..100 {
        let s = generate2(&config, seed);
        let target = s.answers()[0].to_owned();
        let report = run_episode(&s, seed, &EpisodeOptions::fast());
        assert_eq!(
            report.outcome,
            Outcome::Found {
                object: target,
                correct: true
            },
            "seed {seed}"
        );
    }
}

/// The share of targets that are cups, by exact enumeration: the number
/// of candidates uniform in 2..=5, each a cup with probability 1/2, the
/// target a cup with probability 0.6 k / (0.6 k + 0.2 (n - k)) given k cups.
fn cup_share() -> f64 {
    let choose = |n: u32, k: u32| (1..=k).fold(1.0, |a, i| a * f64::from(n + 1 - i) / f64::from(i));
    let mut p = 0.0;
    for n in 2..=5u32 {
        for k in 0..=n {
            let shapes = choose(n, k) / 2f64.powi(n as i32);
            let cup = 0.6 * f64::from(k) / (0.6 * f64::from(k) + 0.2 * f64::from(n - k));
            p += 0.25 * shapes * cup;
        }
    }
    p
}

/// Over 1000 seeds the target is a cup as often as the prior says (a
/// share of 1000 draws has a standard error under 1.6 points: ±5 points
/// asked), half the candidates are cups, and (nearly) every room has
/// its partition wall.
#[test]
fn targets_are_drawn_by_the_shape_prior() {
    const SEEDS: u64 = 1000;
    let config = GeneratorConfig::default();
    let (mut cups, mut candidates, mut cup_candidates, mut plain) = (0u32, 0u32, 0u32, 0u32);
    for seed in 0..SEEDS {
        let s = generate2(&config, seed);
        let target = s.object(s.answers()[0]).expect("an object");
        cups += u32::from(target.class == "cup");
        plain += u32::from(s.sectors().len() == 1);
        for o in s.objects().iter().filter(|o| is_candidate(&o.class)) {
            candidates += 1;
            cup_candidates += u32::from(o.class == "cup");
        }
    }
    let expected = cup_share();
    // By hand for 2 candidates: 1/4 · 0 + 1/2 · 0.6/0.8 + 1/4 · 1 = 0.625;
    // more candidates give more cups among them.
    assert!((0.62..=0.70).contains(&expected), "{expected}");
    let share = f64::from(cups) / SEEDS as f64;
    assert!(
        (share - expected).abs() <= 0.05,
        "cups hold the ethanol in {share}, expected {expected}"
    );
    // The partition wall is given up only when no layout with it fits.
    assert!(plain <= 10, "{plain} of {SEEDS} rooms without a partition");
    let half = f64::from(cup_candidates) / f64::from(candidates);
    assert!(
        (0.46..=0.54).contains(&half),
        "cups are {half} of the candidates"
    );
}
