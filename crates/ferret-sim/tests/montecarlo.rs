//! Seeded Monte-Carlo over the paper-protocol generator.

use ferret_core::CheckMode;
use ferret_core::strategy::by_name;
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, generate, run_episode, run_episode_with,
};

/// The share of `seeds` whose episode (scenario and episode from the same
/// seed) finds the right object, with the `strategy` engine strategy.
fn success_rate_with(config: &GeneratorConfig, seeds: std::ops::Range<u64>, strategy: &str) -> f64 {
    let n = seeds.end - seeds.start;
    let ok = seeds
        .filter(|&seed| {
            let s = by_name(strategy).expect("a core strategy");
            run_episode_with(&generate(config, seed), seed, &EpisodeOptions::fast(), s).success()
        })
        .count();
    ok as f64 / n as f64
}

/// The `paper-noise` generator with the paper-faithful engine: every
/// reading taken as the truth.
fn paper_faithful_noise() -> GeneratorConfig {
    GeneratorConfig {
        engine: EngineSettings {
            checks: CheckMode::Perfect,
            ..EngineSettings::default()
        },
        ..GeneratorConfig::paper_noise()
    }
}

#[test]
fn perfect_sensors_always_find_the_marked_gas_bottle() {
    let config = GeneratorConfig::default();
    for seed in 0..200 {
        let s = generate(&config, seed);
        let r = run_episode(&s, seed, &EpisodeOptions::fast());
        assert!(r.success(), "seed {seed}: {:?}", r.outcome);
    }
}

/// The paper: "the success of the approach ranged from 60% to 90%". This is
/// the paper-faithful engine ([`CheckMode::Perfect`]) under `paper-noise`.
#[test]
fn paper_noise_success_is_inside_the_papers_band() {
    let rate = success_rate_with(&paper_faithful_noise(), 1000..1400, "paper");
    assert!((0.6..=0.9).contains(&rate), "success rate {rate}");
}

/// The noise-aware engine (Bayes checks with the domain's sensor models,
/// the default settings) with the `blackwell` strategy and a unique target
/// finds the right object far more often than the paper's band under the
/// same `paper-noise` sensors: 391 of these 400 episodes (97.75 %) when
/// this test was written; the paper-faithful engine finds 351 (87.75 %).
#[test]
fn noise_aware_engine_succeeds_on_95_percent_under_paper_noise() {
    let config = GeneratorConfig {
        engine: EngineSettings {
            target: Some(TargetModel::Unique),
            ..EngineSettings::default()
        },
        ..GeneratorConfig::paper_noise()
    };
    assert_eq!(config.engine.checks, CheckMode::Bayes);
    let rate = success_rate_with(&config, 2000..2400, "blackwell");
    assert!(rate >= 0.95, "success rate {rate}");
}

#[test]
fn generated_scenarios_follow_the_protocol_and_are_deterministic() {
    let config = GeneratorConfig::default();
    for seed in 0..50 {
        let s = generate(&config, seed);
        let bottles = s
            .objects()
            .iter()
            .filter(|o| o.class == "gas-bottle")
            .count();
        assert!(
            (2..=5).contains(&bottles),
            "seed {seed}: {bottles} candidates"
        );
        assert_eq!(s.answers().len(), 1, "exactly one marked gas-bottle");
        assert_eq!(s.engine_settings().max_undecided, 3);
        let t = generate(&config, seed);
        assert_eq!(s.objects(), t.objects());
        assert_eq!(s.map(), t.map());
    }
}
