//! Seeded Monte-Carlo over the paper-protocol generator.

use ferret_sim::{EpisodeOptions, GeneratorConfig, generate, run_episode};

fn success_rate(config: &GeneratorConfig, seeds: std::ops::Range<u64>) -> f64 {
    let n = seeds.end - seeds.start;
    let ok = seeds
        .filter(|&seed| {
            run_episode(&generate(config, seed), seed, &EpisodeOptions::fast()).success()
        })
        .count();
    ok as f64 / n as f64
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

/// The paper: "the success of the approach ranged from 60% to 90%".
#[test]
fn paper_noise_success_is_inside_the_papers_band() {
    let rate = success_rate(&GeneratorConfig::paper_noise(), 1000..1400);
    assert!((0.6..=0.9).contains(&rate), "success rate {rate}");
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
