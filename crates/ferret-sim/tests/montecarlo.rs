//! Seeded Monte-Carlo over the paper-protocol generator.

use ferret_core::strategy::by_name;
use ferret_core::{CheckMode, EngineConfig};
use ferret_lang::model::TargetModel;
use ferret_sim::{
    EngineSettings, EpisodeOptions, GeneratorConfig, generate, run_episode, run_episode_with,
};

/// How many of `seeds` give an episode (scenario and episode from the same
/// seed) that finds the right object, with the `strategy` engine strategy.
fn successes(config: &GeneratorConfig, seeds: std::ops::Range<u64>, strategy: &str) -> u64 {
    let ok = seeds
        .filter(|&seed| {
            let s = by_name(strategy).expect("a core strategy");
            run_episode_with(&generate(config, seed), seed, &EpisodeOptions::fast(), s).success()
        })
        .count();
    ok as u64
}

/// The `paper-noise` generator with the paper-faithful engine: every
/// reading taken as the truth.
fn paper_faithful_noise() -> GeneratorConfig {
    GeneratorConfig {
        engine: EngineSettings {
            config: EngineConfig::paper(),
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
/// What it guards: `paper-noise` was calibrated to land in this band
/// (docs/scenarios.md, "How `paper-noise` was chosen"), so the test holds
/// that calibration and the paper-faithful engine against drift; it does
/// not confirm the band independently.
#[test]
fn paper_noise_success_is_inside_the_papers_band() {
    let rate = successes(&paper_faithful_noise(), 1000..1400, "paper") as f64 / 400.0;
    assert!((0.6..=0.9).contains(&rate), "success rate {rate}");
}

/// The noise-aware engine (Bayes checks with the domain's sensor models,
/// the default settings) with the `blackwell` strategy and a unique target
/// finds the right object more often than the paper reports for its own
/// (60 %–90 %): the claim of docs/scenarios.md. The test derives its bound
/// from the paper, not from a measured run: the 95 % Wilson interval of the
/// success count on these 400 generated scenarios must lie wholly above
/// 90 %, the top of the paper's band; and on the same seeds it must beat
/// the paper-faithful engine (paired, common random numbers). When written:
/// 391 of 400 (interval from 95.8 %), against 351 for the paper-faithful
/// engine.
#[test]
fn noise_aware_engine_succeeds_beyond_the_papers_band_under_paper_noise() {
    let config = GeneratorConfig {
        engine: EngineSettings {
            config: EngineConfig {
                target: Some(TargetModel::Unique),
                ..EngineConfig::default()
            },
            ..EngineSettings::default()
        },
        ..GeneratorConfig::paper_noise()
    };
    assert_eq!(config.engine.config.check_mode, CheckMode::Bayes);
    let seeds = 2000..2400;
    let n = seeds.end - seeds.start;
    let aware = successes(&config, seeds.clone(), "blackwell");
    let faithful = successes(&paper_faithful_noise(), seeds, "paper");
    let low = wilson_low(aware, n);
    assert!(low > 0.9, "{aware} of {n}: the interval starts at {low}");
    assert!(aware > faithful, "{aware} vs paper-faithful {faithful}");
}

/// The lower end of the 95 % Wilson score interval of `k` successes in `n`.
fn wilson_low(k: u64, n: u64) -> f64 {
    let (n, p, z) = (n as f64, k as f64 / n as f64, 1.96f64);
    let centre = p + z * z / (2.0 * n);
    let half = z * ((p * (1.0 - p) + z * z / (4.0 * n)) / n).sqrt();
    (centre - half) / (1.0 + z * z / n)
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
        assert_eq!(s.engine_settings().config.max_undecided, 3);
        let t = generate(&config, seed);
        assert_eq!(s.objects(), t.objects());
        assert_eq!(s.map(), t.map());
    }
}
